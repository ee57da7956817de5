/* clirun.h: running the simple command from a test (prefix cr_). A scratch folder per test,
 * the command run as a child process with its standard output and error captured, and the
 * small file helpers such tests need. The functions down to cr_write return a status and never
 * assert, so that a fixture's setup or a child process may call them; the ones after them fail
 * the test through cmocka. */
#ifndef SIMPLE_CLIRUN_H
#define SIMPLE_CLIRUN_H

#include <stddef.h>
#include <stdlib.h>
#include <sys/types.h>

#include "testutil.h"

typedef struct {
    char dir[256];      /* the scratch folder (mkdtemp), removed with all it holds by cr_free */
    const char *cwd;    /* the runs' working folder; NULL: the test's own */
    double timeout;     /* seconds a run may take before it is killed; 0: no limit */
    size_t mem_limit;   /* the runs' address space in bytes (RLIMIT_AS); 0: no limit */
    int status;         /* exit status of the last run; 128 + the signal when one killed it */
    int timed_out;      /* 1 when the last run was killed for running past timeout */
    char *out;          /* its standard output (malloc'd, "" when empty) */
    char *err;          /* its standard error */
    char paths[4][512]; /* cr_path's buffers */
} cr_run;

/* The simple binary to run: $SIMPLE_BINARY when set (ctest sets it), else the one the build
 * names. Inline: the build defines SIMPLE_BINARY for the test executables, not for this
 * library. */
static inline const char *cr_binary(void)
{
    const char *b = getenv("SIMPLE_BINARY");
    return b && *b ? b : SIMPLE_BINARY;
}

/* A scratch folder named after tag; NULL when it cannot be made. */
cr_run *cr_new(const char *tag);
/* Removes the folder and frees r. 0, or -1 when the folder could not be removed. */
int cr_free(cr_run *r);
/* Starts `binary subcommand args...` (no subcommand when it is NULL; args NULL-terminated) in
 * r->cwd, under r->mem_limit, its standard output and error going to .stdout and .stderr in
 * r->dir (hidden names: a listing that skips dot files does not see them while it runs). The
 * process id, or -1 when it could not be started. */
pid_t cr_spawn(cr_run *r, const char *binary, const char *subcommand, const char *const *args);
/* Waits for pid (at most r->timeout seconds: then it is killed and r->timed_out set), reads its
 * streams into r->out and r->err and removes their files, so that r->dir holds only what the
 * test and the command put there. 0, or -1 when it timed out or could not be read back. */
int cr_finish(cr_run *r, pid_t pid);
/* cr_spawn, then cr_finish. */
int cr_exec(cr_run *r, const char *binary, const char *subcommand, const char *const *args);
/* The same for a shell command line (/bin/sh -c command): for pipes, `cd`, `env -u`. */
int cr_shell(cr_run *r, const char *command);
/* The file's contents (malloc'd, NUL-terminated), or NULL with errno set. */
char *cr_slurp(const char *path);
/* Writes text to path; 0 or -1. */
int cr_write(const char *path, const char *text);

/* Fails the test when rc, what one of the runs above returned, is not 0, saying whether the
 * run timed out. */
void cr_assert_ran(const cr_run *r, int rc);
/* cr_exec, failing the test when the command could not be run (cr_assert_ran). */
void cr_do(cr_run *r, const char *binary, const char *subcommand, const char *const *args);
/* cr_do with the arguments written out: CR_DO(r, binary, subcommand, "a", "b"). */
#define CR_DO(r, binary, subcommand, ...)                                                    \
    do {                                                                                     \
        const char *cr_args_[] = {__VA_ARGS__, NULL};                                        \
        cr_do((r), (binary), (subcommand), cr_args_);                                        \
    } while (0)
/* Exit status `status` and, when err is not NULL, standard error exactly err; otherwise both
 * streams are printed and the test fails. */
void cr_expect(const cr_run *r, int status, const char *err);
/* r->dir/name, in r's buffer `slot` (0 to 3): valid until that slot is used again. */
const char *cr_path(cr_run *r, const char *name, int slot);
/* cr_write, failing the test when the file cannot be written. */
void cr_put(const char *path, const char *text);
/* The names in folder dir but . and .., sorted, one a line ("" when empty); malloc'd. */
char *cr_list(const char *dir);
/* A cmocka teardown for a fixture whose state is a cr_run: cr_free, failing when it fails. */
int cr_teardown(void **state);

#endif

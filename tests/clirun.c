/* clirun.c: running the simple command from a test (see clirun.h). */
#include "clirun.h"

#include <dirent.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

cr_run *cr_new(const char *tag)
{
    cr_run *r = calloc(1, sizeof *r);
    if (!r)
        return NULL;
    const char *t = getenv("TMPDIR");
    snprintf(r->dir, sizeof r->dir, "%s/simple-%s-XXXXXX", t && *t ? t : "/tmp", tag);
    if (!mkdtemp(r->dir)) {
        free(r);
        return NULL;
    }
    return r;
}

int cr_free(cr_run *r)
{
    if (!r)
        return 0;
    char cmd[400];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", r->dir);
    int rc = system(cmd) == 0 ? 0 : -1;
    free(r->out);
    free(r->err);
    free(r);
    return rc;
}

char *cr_slurp(const char *path)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return NULL;
    fseek(f, 0, SEEK_END);
    long n = ftell(f);
    fseek(f, 0, SEEK_SET);
    char *buf = n >= 0 ? malloc((size_t)n + 1) : NULL;
    if (buf) {
        size_t got = fread(buf, 1, (size_t)n, f);
        buf[got] = '\0';
    }
    fclose(f);
    return buf;
}

int cr_write(const char *path, const char *text)
{
    FILE *f = fopen(path, "w");
    if (!f)
        return -1;
    fputs(text, f);
    return fclose(f) == 0 ? 0 : -1;
}

/* The capture file of stream `name` (stdout or stderr) in r->dir. */
static void cr_capture_path(const cr_run *r, const char *name, char *buf, size_t size)
{
    snprintf(buf, size, "%s/.%s", r->dir, name);
}

/* Forks argv[0] (a NULL-terminated argv) as cr_spawn says. */
static pid_t cr_start(const cr_run *r, const char *const *argv)
{
    char out[300], err[300];
    cr_capture_path(r, "stdout", out, sizeof out);
    cr_capture_path(r, "stderr", err, sizeof err);
    fflush(stdout);
    fflush(stderr);
    pid_t pid = fork();
    if (pid != 0)
        return pid;
    if (!freopen(out, "w", stdout) || !freopen(err, "w", stderr) ||
        (r->cwd && chdir(r->cwd) != 0))
        _exit(127);
    if (r->mem_limit) {
        struct rlimit rl = {(rlim_t)r->mem_limit, (rlim_t)r->mem_limit};
        setrlimit(RLIMIT_AS, &rl);
    }
    execv(argv[0], (char *const *)argv);
    _exit(127);
}

pid_t cr_spawn(cr_run *r, const char *binary, const char *subcommand, const char *const *args)
{
    const char *argv[64] = {binary};
    int n = 1;
    if (subcommand)
        argv[n++] = subcommand;
    for (int i = 0; args[i] && n < 63; i++)
        argv[n++] = args[i];
    argv[n] = NULL;
    return cr_start(r, argv);
}

int cr_finish(cr_run *r, pid_t pid)
{
    if (pid < 0)
        return -1;
    int st = 0;
    r->timed_out = 0;
    if (r->timeout > 0) {
        struct timespec tick = {0, 1000000};
        for (long waited = 0;; waited++) {
            pid_t w = waitpid(pid, &st, WNOHANG);
            if (w == pid)
                break;
            if (w != 0)
                return -1;
            if (waited > (long)(r->timeout * 1000)) {
                kill(pid, SIGKILL);
                waitpid(pid, &st, 0);
                r->timed_out = 1;
                break;
            }
            nanosleep(&tick, NULL);
        }
    } else if (waitpid(pid, &st, 0) != pid) {
        return -1;
    }
    r->status = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
    char out[300], err[300];
    cr_capture_path(r, "stdout", out, sizeof out);
    cr_capture_path(r, "stderr", err, sizeof err);
    free(r->out);
    free(r->err);
    r->out = cr_slurp(out);
    r->err = cr_slurp(err);
    unlink(out);
    unlink(err);
    return r->out && r->err && !r->timed_out ? 0 : -1;
}

int cr_exec(cr_run *r, const char *binary, const char *subcommand, const char *const *args)
{
    return cr_finish(r, cr_spawn(r, binary, subcommand, args));
}

int cr_shell(cr_run *r, const char *command)
{
    const char *argv[] = {"/bin/sh", "-c", command, NULL};
    return cr_finish(r, cr_start(r, argv));
}

void cr_assert_ran(const cr_run *r, int rc)
{
    if (rc == 0)
        return;
    if (r->timed_out)
        print_error("simple did not finish in %g s\n", r->timeout);
    else
        print_error("simple could not be run, or its output read back\n");
    fail();
}

void cr_do(cr_run *r, const char *binary, const char *subcommand, const char *const *args)
{
    cr_assert_ran(r, cr_exec(r, binary, subcommand, args));
}

void cr_expect(const cr_run *r, int status, const char *err)
{
    if (r->status != status || (err && strcmp(r->err, err) != 0)) {
        print_error("exit status %d (expected %d)\n---- stderr\n%s---- expected stderr\n%s"
                    "---- stdout\n%s----\n",
                    r->status, status, r->err, err ? err : "(any)\n", r->out);
        fail();
    }
}

const char *cr_path(cr_run *r, const char *name, int slot)
{
    assert_true(slot >= 0 && slot < 4);
    char path[sizeof r->paths[0]]; /* r->dir and r->paths share r: no snprintf between them */
    snprintf(path, sizeof path, "%s/%s", r->dir, name);
    memcpy(r->paths[slot], path, sizeof path);
    return r->paths[slot];
}

void cr_put(const char *path, const char *text)
{
    if (cr_write(path, text) != 0) {
        print_error("cannot write %s\n", path);
        fail();
    }
}

char *cr_list(const char *dir)
{
    struct dirent **names;
    int n = scandir(dir, &names, NULL, alphasort);
    assert_true(n >= 0);
    size_t len = 1;
    for (int i = 0; i < n; i++)
        len += strlen(names[i]->d_name) + 1;
    char *s = malloc(len);
    assert_non_null(s);
    s[0] = '\0';
    for (int i = 0; i < n; i++) {
        if (strcmp(names[i]->d_name, ".") != 0 && strcmp(names[i]->d_name, "..") != 0) {
            strcat(s, names[i]->d_name);
            strcat(s, "\n");
        }
        free(names[i]);
    }
    free(names);
    return s;
}

int cr_teardown(void **state) { return cr_free(*state); }

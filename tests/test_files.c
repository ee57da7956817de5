/* test_files.c: the one growth helper and the one file reader and writer (engine/arena.c's
 * sd_grow_array, engine/files.c). Growth: doubling from 16, new elements zeroed, a need past
 * what memory can hold refused with the array untouched. Reading: a whole file, byte for byte,
 * NUL-terminated, and the exact message for a missing one. Writing: nothing at the target until
 * the file is complete, nothing at all when it is not kept, an empty name and a folder refused,
 * the file's mode an ordinary one, no temporary left by a process killed while writing; a
 * target that is not a regular file (a pipe, a device, standard output) written through,
 * never replaced, and a link to a regular file refused. */
#include "testutil.h"

#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "clirun.h"
#include "simple.h"

static int setup(void **state)
{
    *state = cr_new("files");
    return *state ? 0 : -1;
}

static void test_grow(void **state)
{
    (void)state;
    int *a = NULL, cap = 0;
    assert_int_equal(SD_GROW(a, cap, 1), 0);
    assert_int_equal(cap, 16);
    for (int i = 0; i < 16; i++)
        assert_int_equal(a[i], 0);
    a[3] = 7;
    assert_int_equal(SD_GROW(a, cap, 16), 0); /* room already: nothing moves */
    assert_int_equal(cap, 16);
    assert_int_equal(SD_GROW(a, cap, 40), 0);
    assert_int_equal(cap, 64);
    assert_int_equal(a[3], 7);
    for (int i = 16; i < 64; i++)
        assert_int_equal(a[i], 0);
    int *before = a;
    assert_int_equal(SD_GROW(a, cap, -1), 0); /* nothing needed */
    double *big = NULL;
    int bigcap = 0;
    assert_int_equal(sd_grow_array((void **)&big, &bigcap, INT32_MAX, SIZE_MAX / 4), -1);
    assert_null(big);
    assert_int_equal(bigcap, 0);
    assert_ptr_equal(a, before);
    free(a);
}

static void test_read(void **state)
{
    cr_run *r = *state;
    const char *path = cr_path(r, "f.bin", 0);
    FILE *f = fopen(path, "wb");
    assert_non_null(f);
    for (int i = 0; i < 200000; i++)
        fputc(i % 251, f); /* more than one chunk, a NUL among the bytes */
    fclose(f);
    sd_diags *d = sd_diags_new();
    char *text = NULL;
    size_t len = 0;
    assert_int_equal(sd_read_file(path, &text, &len, d), SD_OK);
    assert_int_equal(len, 200000);
    for (int i = 0; i < 200000; i++)
        assert_int_equal((unsigned char)text[i], i % 251);
    assert_int_equal(text[len], '\0');
    free(text);

    assert_int_equal(sd_read_file(cr_path(r, "none", 1), &text, &len, d), SD_EIO);
    assert_null(text);
    char want[600];
    snprintf(want, sizeof want, "%s: error: cannot open file: No such file or directory",
             cr_path(r, "none", 1));
    assert_int_equal(sd_diags_count(d), 1);
    assert_string_equal(sd_diags_message(d, 0), want);
    sd_diags_free(d);
}

static void test_write(void **state)
{
    cr_run *r = *state;
    sd_diags *d = sd_diags_new();
    const char *path = cr_path(r, "out.txt", 0);
    sd_outfile *o = sd_outfile_open(path, d);
    assert_non_null(o);
    fputs("half", sd_outfile_stream(o));
    fflush(sd_outfile_stream(o));
    /* nothing at the target yet: an unnamed file (O_TMPFILE), or a named one beside it */
    char *list = cr_list(r->dir);
    assert_true(strcmp(list, "") == 0 || strncmp(list, "out.txt.tmp-", 12) == 0);
    free(list);
    fputs(" and whole\n", sd_outfile_stream(o));
    assert_int_equal(sd_outfile_close(o, 1, d), SD_OK);
    char *text = cr_slurp(path);
    assert_string_equal(text, "half and whole\n");
    free(text);
    struct stat st;
    assert_int_equal(stat(path, &st), 0);
    mode_t mask = umask(0);
    umask(mask);
    assert_int_equal(st.st_mode & 0777, 0666 & ~mask);

    /* not kept: the old file stays as it was, no temporary file is left */
    o = sd_outfile_open(path, d);
    assert_non_null(o);
    fputs("never", sd_outfile_stream(o));
    assert_int_equal(sd_outfile_close(o, 0, d), SD_OK);
    text = cr_slurp(path);
    assert_string_equal(text, "half and whole\n");
    free(text);
    list = cr_list(r->dir);
    assert_string_equal(list, "out.txt\n");
    free(list);

    assert_int_equal(sd_write_file(path, "new\n", 4, d), SD_OK);
    text = cr_slurp(path);
    assert_string_equal(text, "new\n");
    free(text);
    assert_int_equal(sd_diags_count(d), 0);

    assert_null(sd_outfile_open("", d));
    assert_int_equal(sd_write_file(r->dir, "x", 1, d), SD_EIO);
    assert_int_equal(sd_diags_count(d), 2);
    assert_string_equal(sd_diags_message(d, 0), "simple: error: no output file name given");
    char want[600];
    snprintf(want, sizeof want, "%s: error: the output is a folder, not a file", r->dir);
    assert_string_equal(sd_diags_message(d, 1), want);
    sd_diags_free(d);
}

/* Reads what comes out of the FIFO at path into a string (the reader a write-through needs),
 * in a child process; its pid. */
static pid_t fifo_reader(const char *fifo, const char *into)
{
    pid_t pid = fork();
    if (pid == 0) {
        FILE *in = fopen(fifo, "r"), *out = fopen(into, "w");
        int c;
        while (in && out && (c = fgetc(in)) != EOF)
            fputc(c, out);
        _exit(in && out && fclose(out) == 0 ? 0 : 1);
    }
    return pid;
}

/* What is not a regular file is written through, never replaced by a regular file (a pipe,
 * /dev/null, standard output by "-" and /dev/stdout, a link to a pipe: each was renamed over
 * before); a link to a regular file, a link to nothing and a socket are refused; a target
 * that became a folder while the file was being written is not replaced. */
static void test_write_through(void **state)
{
    cr_run *r = *state;
    char target[600], link[600], fifo[600], fifolink[600], late[600], got[600], want[1200];
    snprintf(target, sizeof target, "%s/target.txt", r->dir);
    snprintf(link, sizeof link, "%s/link.txt", r->dir);
    snprintf(fifo, sizeof fifo, "%s/fifo", r->dir);
    snprintf(fifolink, sizeof fifolink, "%s/fifolink", r->dir);
    snprintf(late, sizeof late, "%s/late.txt", r->dir);
    snprintf(got, sizeof got, "%s/../got-%ld.txt", r->dir, (long)getpid());
    cr_put(target, "keep me");
    assert_int_equal(symlink(target, link), 0);
    assert_int_equal(symlink("nothing-here", late), 0);
    assert_int_equal(mkfifo(fifo, 0600), 0);
    assert_int_equal(symlink(fifo, fifolink), 0);
    sd_diags *d = sd_diags_new();
    assert_int_equal(sd_outfile_check(target, d), 0);
    assert_int_equal(sd_outfile_check(fifo, d), 0);
    assert_int_equal(sd_outfile_check("/dev/null", d), 0);
    assert_int_equal(sd_outfile_check("-", d), 0);
    assert_int_equal(sd_diags_count(d), 0);

    /* a pipe and a link to it: what a reader gets is the output; the pipe stays a pipe */
    const char *pipes[] = {fifo, fifolink};
    for (int i = 0; i < 2; i++) {
        pid_t pid = fifo_reader(fifo, got);
        assert_true(pid > 0);
        assert_int_equal(sd_write_file(pipes[i], "through\n", 8, d), SD_OK);
        int status;
        assert_int_equal(waitpid(pid, &status, 0), pid);
        assert_true(WIFEXITED(status) && WEXITSTATUS(status) == 0);
        char *text = cr_slurp(got);
        assert_string_equal(text, "through\n");
        free(text);
        struct stat st;
        assert_int_equal(lstat(fifo, &st), 0);
        assert_true(S_ISFIFO(st.st_mode));
        unlink(got);
    }
    /* /dev/null stays a device */
    assert_int_equal(sd_write_file("/dev/null", "x", 1, d), SD_OK);
    struct stat st;
    assert_int_equal(stat("/dev/null", &st), 0);
    assert_true(S_ISCHR(st.st_mode));
    /* "-" and /dev/stdout are this process's standard output, which stays open */
    fflush(stdout);
    int saved = dup(1);
    FILE *cap = fopen(got, "w+");
    assert_non_null(cap);
    assert_int_equal(dup2(fileno(cap), 1), 1);
    assert_int_equal(sd_write_file("-", "dash ", 5, d), SD_OK);
    assert_int_equal(sd_write_file("/dev/stdout", "stdout\n", 7, d), SD_OK);
    assert_int_equal(write(1, "open\n", 5), 5);
    dup2(saved, 1);
    close(saved);
    fclose(cap);
    char *text = cr_slurp(got);
    assert_string_equal(text, "dash stdout\nopen\n");
    free(text);
    unlink(got);
    assert_int_equal(sd_diags_count(d), 0);

    /* refused: a link to a regular file (the file it names is not replaced through it), a link
     * to nothing */
    assert_int_equal(sd_write_file(link, "x", 1, d), SD_EIO);
    assert_int_equal(sd_outfile_check(late, d), -1);
    assert_int_equal(sd_diags_count(d), 2);
    snprintf(want, sizeof want,
             "%s: error: exists and is not a regular file (a symbolic link): not replaced", link);
    assert_string_equal(sd_diags_message(d, 0), want);
    snprintf(want, sizeof want,
             "%s: error: is a symbolic link to nothing: not written through", late);
    assert_string_equal(sd_diags_message(d, 1), want);
    text = cr_slurp(target);
    assert_string_equal(text, "keep me");
    free(text);
    assert_int_equal(unlink(late), 0);

    /* the target becomes a folder while the file is written: it is not put in place */
    sd_outfile *o = sd_outfile_open(late, d);
    assert_non_null(o);
    fputs("late", sd_outfile_stream(o));
    assert_int_equal(mkdir(late, 0700), 0);
    assert_int_equal(sd_outfile_close(o, 1, d), SD_EIO);
    snprintf(want, sizeof want, "%s: error: the output is a folder, not a file", late);
    assert_string_equal(sd_diags_message(d, 2), want);
    assert_int_equal(rmdir(late), 0);
    char *list = cr_list(r->dir);
    /* no temporary file left */
    assert_string_equal(list, "fifo\nfifolink\nlink.txt\ntarget.txt\n");
    free(list);
    sd_diags_free(d);
}

/* A process killed while it writes leaves no temporary beside the target (kill -9 left a
 * 16-30 MB out.csv.tmpXXXXXX that no later run removed): the file is unnamed until it is
 * complete; and a named temporary of a process that has died (where O_TMPFILE cannot be had)
 * is removed by the next open of that output. */
static void test_write_killed(void **state)
{
    cr_run *r = *state;
    const char *path = cr_path(r, "out.csv", 0);
    pid_t pid = fork();
    if (pid == 0) {
        sd_outfile *o = sd_outfile_open(path, NULL);
        if (!o)
            _exit(3);
        for (int i = 0; i < 100000; i++)
            fprintf(sd_outfile_stream(o), "%d,%ld\n", i, (long)i * i);
        fflush(sd_outfile_stream(o));
        raise(SIGKILL);
        _exit(4);
    }
    int status;
    assert_int_equal(waitpid(pid, &status, 0), pid);
    assert_true(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL);
    char *list = cr_list(r->dir);
    assert_string_equal(list, "");
    free(list);

    /* a named temporary of the dead child, one of a live process (ours), and another file */
    char stale[700], live[700], other[700];
    snprintf(stale, sizeof stale, "%s.tmp-%ld-a1b2c3", path, (long)pid);
    snprintf(live, sizeof live, "%s.tmp-%ld-d4e5f6", path, (long)getpid());
    snprintf(other, sizeof other, "%s.tmp-notes", path);
    cr_put(stale, "half");
    cr_put(live, "being written");
    cr_put(other, "mine");
    sd_diags *d = sd_diags_new();
    assert_int_equal(sd_write_file(path, "whole\n", 6, d), SD_OK);
    assert_int_equal(sd_diags_count(d), 0);
    list = cr_list(r->dir);
    char want[800];
    snprintf(want, sizeof want, "out.csv\nout.csv.tmp-%ld-d4e5f6\nout.csv.tmp-notes\n",
             (long)getpid()); /* the stale one gone, the live one and the other kept */
    assert_string_equal(list, want);
    free(list);
    sd_diags_free(d);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_grow),
        cmocka_unit_test_setup_teardown(test_read, setup, cr_teardown),
        cmocka_unit_test_setup_teardown(test_write, setup, cr_teardown),
        cmocka_unit_test_setup_teardown(test_write_through, setup, cr_teardown),
        cmocka_unit_test_setup_teardown(test_write_killed, setup, cr_teardown),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

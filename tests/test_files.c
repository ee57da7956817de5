/* test_files.c: the one growth helper and the one file reader and writer (engine/arena.c's
 * sd_grow_array, engine/files.c). Growth: doubling from 16, new elements zeroed, a need past
 * what memory can hold refused with the array untouched. Reading: a whole file, byte for byte,
 * NUL-terminated, and the exact message for a missing one. Writing: nothing at the target until
 * the file is complete, nothing at all when it is not kept, an empty name and a folder refused,
 * the file's mode an ordinary one; a target that is not a regular file (a link, a pipe) never
 * replaced, neither when it is one at the open nor when it became one while the file was
 * written. */
#include "testutil.h"

#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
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
    char *list = cr_list(r->dir); /* only the temporary file, beside the target */
    assert_int_equal(strncmp(list, "out.txt.tmp", 11), 0);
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

/* What is not a regular file is never replaced: a link (nor written through), a pipe, and a
 * target that became a folder while the file was being written. */
static void test_write_refuses(void **state)
{
    cr_run *r = *state;
    char target[600], link[600], fifo[600], late[600], want[1200];
    snprintf(target, sizeof target, "%s/target.txt", r->dir);
    snprintf(link, sizeof link, "%s/link.txt", r->dir);
    snprintf(fifo, sizeof fifo, "%s/fifo", r->dir);
    snprintf(late, sizeof late, "%s/late.txt", r->dir);
    cr_put(target, "keep me");
    assert_int_equal(symlink(target, link), 0);
    assert_int_equal(mkfifo(fifo, 0600), 0);
    sd_diags *d = sd_diags_new();
    assert_int_equal(sd_outfile_check(target, d), 0);
    assert_int_equal(sd_outfile_check(late, d), 0); /* absent */
    assert_int_equal(sd_diags_count(d), 0);
    assert_int_equal(sd_write_file(link, "x", 1, d), SD_EIO);
    assert_int_equal(sd_outfile_check(fifo, d), -1);
    assert_null(sd_outfile_open(fifo, d));
    assert_int_equal(sd_diags_count(d), 3);
    snprintf(want, sizeof want,
             "%s: error: exists and is not a regular file (a symbolic link): not replaced", link);
    assert_string_equal(sd_diags_message(d, 0), want);
    snprintf(want, sizeof want,
             "%s: error: exists and is not a regular file (a device, pipe or socket): not "
             "replaced",
             fifo);
    assert_string_equal(sd_diags_message(d, 1), want);
    assert_string_equal(sd_diags_message(d, 2), want);
    char *text = cr_slurp(target);
    assert_string_equal(text, "keep me");
    free(text);

    /* the target becomes a folder while the file is written: the rename is refused */
    sd_outfile *o = sd_outfile_open(late, d);
    assert_non_null(o);
    fputs("late", sd_outfile_stream(o));
    assert_int_equal(mkdir(late, 0700), 0);
    assert_int_equal(sd_outfile_close(o, 1, d), SD_EIO);
    snprintf(want, sizeof want, "%s: error: the output is a folder, not a file", late);
    assert_string_equal(sd_diags_message(d, 3), want);
    assert_int_equal(rmdir(late), 0);
    char *list = cr_list(r->dir);
    assert_string_equal(list, "fifo\nlink.txt\ntarget.txt\n"); /* no temporary file left */
    free(list);
    sd_diags_free(d);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_grow),
        cmocka_unit_test_setup_teardown(test_read, setup, cr_teardown),
        cmocka_unit_test_setup_teardown(test_write, setup, cr_teardown),
        cmocka_unit_test_setup_teardown(test_write_refuses, setup, cr_teardown),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

/* test_bounds.c: search bounds (engine/bounds.c), the parameter lines of Vensim's optimization
 * control files: the forms Vensim writes (bounds, a starting value, a tolerance, constants as
 * bounds, subscripts with commas), options and comments in a file, and the exact message and
 * position of every bad line. */
#include "testutil.h"

#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "simple.h"

/* Parses text, which must succeed. */
static sd_bound parse_ok(const char *text)
{
    sd_diags *d = sd_diags_new();
    sd_bound b;
    int rc = sd_bound_parse(text, "b.voc", 3, &b, d);
    if (rc != SD_OK)
        sd_diags_print(d, stderr);
    assert_int_equal(rc, SD_OK);
    sd_diags_free(d);
    return b;
}

/* Parses text, which must fail with exactly message. */
static void parse_fails(const char *text, const char *message)
{
    sd_diags *d = sd_diags_new();
    sd_bound b;
    assert_int_equal(sd_bound_parse(text, "b.voc", 3, &b, d), SD_EMODEL);
    assert_true(sd_diags_errors(d) >= 1);
    if (strcmp(sd_diags_message(d, 0), message) != 0)
        fail_msg("got  '%s'\nwant '%s'", sd_diags_message(d, 0), message);
    assert_null(b.name);
    sd_diags_free(d);
}

static void test_forms(void **state)
{
    (void)state;
    sd_bound b = parse_ok("-30 <= mount position[m1,z] <= -20");
    assert_string_equal(b.name, "mount position[m1,z]");
    assert_close(b.min, -30, 0);
    assert_close(b.max, -20, 0);
    assert_true(isnan(b.initial));
    assert_null(b.min_name);
    assert_null(b.tolerance);
    assert_int_equal(b.line, 3);
    sd_bound_clear(&b);

    b = parse_ok("  0.1<=Capacity Adjustment Time=2.5<=1e1 | rel=0.001 ");
    assert_string_equal(b.name, "Capacity Adjustment Time");
    assert_close(b.min, 0.1, 0);
    assert_close(b.initial, 2.5, 0);
    assert_close(b.max, 10, 0);
    assert_string_equal(b.tolerance, "rel=0.001");
    sd_bound_clear(&b);

    /* a bound that is a model constant; the commas of a subscript are part of the name */
    b = parse_ok("lowest <= \"a, b\"[e1, e2] <= 4");
    assert_string_equal(b.name, "\"a, b\"[e1, e2]");
    assert_string_equal(b.min_name, "lowest");
    assert_true(isnan(b.min));
    assert_close(b.max, 4, 0);
    sd_bound_clear(&b);
}

static void test_errors(void **state)
{
    (void)state;
    parse_fails("mount position[m1, z] <= 3", "b.voc:3:27: error: expected 'MIN <= NAME <= MAX': "
                                              "no second '<='");
    parse_fails("  x = 3", "b.voc:3:3: error: expected 'MIN <= NAME <= MAX'");
    parse_fails("1 <= x <= 2 <= 3", "b.voc:3:13: error: a third '<=': one constant a line");
    parse_fails(" <= x <= 2", "b.voc:3:1: error: no lower bound before '<='");
    parse_fails("1 <=  <= 2", "b.voc:3:5: error: no constant's name between the '<='s");
    parse_fails("1 <= x <= ", "b.voc:3:11: error: no upper bound after '<='");
    parse_fails("1 <= x = two <= 2", "b.voc:3:9: error: in 'x': the starting value 'two' is not a "
                                     "number");
    parse_fails("5 <= x <= 2", "b.voc:3:1: error: in 'x': the lower bound 5 is above the upper "
                               "bound 2");
    parse_fails("1 <= x = 3 <= 2", "b.voc:3:9: error: in 'x': the starting value 3 lies outside "
                                   "[1, 2]");
}

static char g_dir[64];

static const char *file_with(const char *text)
{
    static char path[128];
    snprintf(path, sizeof path, "%s/b.voc", g_dir);
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fputs(text, f);
    fclose(f);
    return path;
}

static void test_file(void **state)
{
    (void)state;
    strcpy(g_dir, "/tmp/test_bounds_XXXXXX");
    assert_non_null(mkdtemp(g_dir));
    const char *path = file_with(":OPTIMIZER=Powell\n"
                                 "{ a comment\n  over two lines }\n"
                                 "\n"
                                 "-12 <= mount position[m1, x] <= -8 {inline}\n"
                                 ":MAX_ITERATIONS=1000\r\n"
                                 "8<=mount position[m2, x]<=12\r\n");
    sd_diags *d = sd_diags_new();
    sd_bounds *b = sd_bounds_read(path, d);
    assert_non_null(b);
    assert_int_equal(b->n, 2);
    assert_string_equal(b->b[0].name, "mount position[m1, x]");
    assert_int_equal(b->b[0].line, 5);
    assert_close(b->b[1].max, 12, 0);
    assert_int_equal(b->b[1].line, 7);
    assert_int_equal(b->noptions, 2);
    assert_string_equal(b->options[0], "OPTIMIZER=Powell");
    assert_string_equal(b->options[1], "MAX_ITERATIONS=1000");
    sd_bounds_free(b);

    /* every bad line is reported, at its line */
    path = file_with("1 <= a <= 2\nb <= 3\n1 <= c\n");
    assert_null(sd_bounds_read(path, d));
    assert_int_equal(sd_diags_errors(d), 2);
    char want[256];
    snprintf(want, sizeof want, "%s:2:7: error: expected 'MIN <= NAME <= MAX': no second '<='",
             path);
    assert_string_equal(sd_diags_message(d, 0), want);
    snprintf(want, sizeof want, "%s:3:7: error: expected 'MIN <= NAME <= MAX': no second '<='",
             path);
    assert_string_equal(sd_diags_message(d, 1), want);
    sd_diags_free(d);

    d = sd_diags_new();
    path = file_with("1 <= a <= 2\n{ never closed\n");
    assert_null(sd_bounds_read(path, d));
    snprintf(want, sizeof want, "%s:2: error: a comment '{' is not closed", path);
    assert_string_equal(sd_diags_message(d, 0), want);
    sd_diags_free(d);
    unlink(path);
    rmdir(g_dir);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_forms),
        cmocka_unit_test(test_errors),
        cmocka_unit_test(test_file),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

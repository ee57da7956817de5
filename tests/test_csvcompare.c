/* test_csvcompare.c: the reference-output reader and comparer used by the conformance test.
 * Small tables written here in each of the layouts the suite uses (CRLF, CR only, LF, tab,
 * comma, quoted names, blank cells), the name rules, the tolerance edges, and the comparison
 * of a hand-built run. One real suite file is read too when the suite is present. */
#include "testutil.h"

#include <stdlib.h>
#include <string.h>

#include "csvcompare.h"

/* Parses a string literal, failing the test with the reader's reason on error. */
static void parse_ok(const char *text, cc_table *t)
{
    char err[256] = "";
    int rc = cc_table_parse(text, strlen(text), t, err, sizeof err);
    if (rc != 0)
        print_error("parse failed: %s\n", err);
    assert_int_equal(rc, 0);
}

static double cell(const cc_table *t, int row, int col)
{
    return t->values[(size_t)row * (size_t)t->ncols + (size_t)col];
}

static void test_crlf_tab_quoted_blank(void **state)
{
    (void)state;
    cc_table t;
    parse_ok("Time\t\"Inflow A[Entry 1,Column 1]\"\tSAVEPER\tStock\r\n"
             "0\t0.01\t1\t100\r\n"
             "1\t\t\t101.5\r\n"
             "2\t0.03\t\t-2.5e-3\r\n",
             &t);
    assert_int_equal(t.ncols, 4);
    assert_int_equal(t.nrows, 3);
    assert_string_equal(t.names[0], "Time");
    assert_string_equal(t.names[1], "Inflow A[Entry 1,Column 1]");
    assert_string_equal(t.names[3], "Stock");
    assert_close(cell(&t, 1, 0), 1.0, 0);
    assert_close(cell(&t, 1, 1), 0.01, 0); /* blank: the value above */
    assert_close(cell(&t, 2, 2), 1.0, 0);  /* blank twice running */
    assert_close(cell(&t, 2, 1), 0.03, 0);
    assert_close(cell(&t, 2, 3), -0.0025, 0);
    cc_table_free(&t);
}

static void test_cr_only_comma(void **state)
{
    (void)state;
    cc_table t;
    parse_ok("Time,FlowA,StockA,test abs\r0,1,-10,10\r1,1,-9,9\r2,1,-8,8", &t);
    assert_int_equal(t.ncols, 4);
    assert_int_equal(t.nrows, 3);
    assert_string_equal(t.names[3], "test abs");
    assert_close(cell(&t, 2, 0), 2.0, 0);
    assert_close(cell(&t, 2, 2), -8.0, 0);
    cc_table_free(&t);
}

static void test_lf_empty_lines_trailing_cells(void **state)
{
    (void)state;
    cc_table t;
    /* Blank lines between rows, a trailing separator, a quoted number, spaces around cells. */
    parse_ok("\n\ntime, a ,b\n\n0.000, 1 ,\"2\",\n\n0.500,,4\n", &t);
    assert_int_equal(t.ncols, 3);
    assert_int_equal(t.nrows, 2);
    assert_string_equal(t.names[1], "a");
    assert_close(cell(&t, 0, 2), 2.0, 0);
    assert_close(cell(&t, 1, 0), 0.5, 0);
    assert_close(cell(&t, 1, 1), 1.0, 0);
    cc_table_free(&t);
}

static void test_blank_in_first_row_is_nan(void **state)
{
    (void)state;
    cc_table t;
    parse_ok("Time\ta\tb\n0\t\t5\n1\t2\t\n", &t);
    assert_true(isnan(cell(&t, 0, 1)));
    assert_close(cell(&t, 1, 1), 2.0, 0);
    assert_close(cell(&t, 1, 2), 5.0, 0);
    cc_table_free(&t);
}

static void test_parse_errors(void **state)
{
    (void)state;
    static const struct {
        const char *text;
        const char *reason;
    } cases[] = {
        {"", "no header line"},
        {"\r\n\r\n", "no header line"},
        {"Time,a,b\n0,1,2\n1,abc,2\n", "line 3, column 'a': 'abc' is not a number"},
        {"Time\ta\r\n0\t?\?\?\r\n", "line 2, column 'a': '?\?\?' is not a number"},
        {"Time,a\r\n\r\n,1\r\n", "line 3: no time"},
        {"Time,a\n0,1,7\n", "line 2: 3 cells, the header has 2"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        cc_table t;
        char err[256] = "";
        int rc = cc_table_parse(cases[i].text, strlen(cases[i].text), &t, err, sizeof err);
        assert_int_equal(rc, -1);
        assert_string_equal(err, cases[i].reason);
        assert_int_equal(t.ncols, 0);
        assert_null(t.values);
    }
}

static void test_read_missing_file(void **state)
{
    (void)state;
    cc_table t;
    char err[256];
    assert_int_equal(cc_table_read("/nonexistent/output.tab", &t, err, sizeof err), -1);
    assert_string_equal(err, "/nonexistent/output.tab: No such file or directory");
}

static void test_normalise(void **state)
{
    (void)state;
    static const struct {
        const char *in;
        const char *out;
    } cases[] = {
        {"\"Heat Loss\"", "heat loss"},
        {"heat_loss", "heat loss"},
        {"Teacup  Temperature", "teacup temperature"},
        {"  Teacup__ _Temperature  ", "teacup temperature"},
        {"a[b1, c2]", "a[b1,c2]"},
        {"A[B1,C2]", "a[b1,c2]"},
        {"a [ b1 , c2 ]", "a[b1,c2]"},
        {"\"Inflow A[Entry 1,Column 1]\"", "inflow a[entry 1,column 1]"},
        {"Inflow_A[Entry_1, Column_1]", "inflow a[entry 1,column 1]"},
        {"Stock with \\n Newline Character", "stock with newline character"},
        {"Stock with   Newline Character", "stock with newline character"},
        {"size of one\ntime lynx harvest", "size of one time lynx harvest"},
        {"hares.Hare Density", "hares.hare density"},
        /* Commas outside brackets keep their space: it is part of the name. */
        {"Flow w/ division, lists, and INITIAL(construction functions)",
         "flow w/ division, lists, and initial(construction functions)"},
        {"", ""},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        char out[128];
        cc_normalise(cases[i].in, out);
        assert_string_equal(out, cases[i].out);
    }
}

static void test_skip_column(void **state)
{
    (void)state;
    static const struct {
        const char *name;
        int skip;
    } cases[] = {
        {"SAVEPER", 1},      {"INITIAL TIME", 1}, {"final_time", 1},   {"Time  Step", 1},
        {"#feedback", 1},    {"$dollar", 1},      {"", 1},             {"saveper2", 0},
        {"time", 0},         {"Aux with $peC", 0}, {"Stock", 0},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        char out[64];
        cc_normalise(cases[i].name, out);
        if (cc_skip_column(out) != cases[i].skip)
            print_error("'%s' skip should be %d\n", cases[i].name, cases[i].skip);
        assert_int_equal(cc_skip_column(out), cases[i].skip);
    }
}

static void test_tolerances(void **state)
{
    (void)state;
    /* Suite: absolute 2e-3. */
    assert_true(cc_close_suite(10.0, 10.0019));
    assert_false(cc_close_suite(10.0, 10.0021));
    assert_true(cc_close_suite(-0.5, -0.5015));
    assert_false(cc_close_suite(50000.0, 50000.01)); /* absolute, however large the value */
    /* Both below 3e-6: not compared, whatever the relative difference. */
    assert_true(cc_close_suite(2.9e-6, -2.9e-6));
    assert_true(cc_close_strict(2.9e-6, -2.9e-6));
    assert_true(cc_close_strict(0.0, 2.5e-6));
    /* Strict: 1e-5 + 1e-5 |a|. */
    assert_true(cc_close_strict(0.50001, 0.5));   /* tolerance 1.5e-5 */
    assert_false(cc_close_strict(0.50002, 0.5));
    assert_true(cc_close_suite(0.50002, 0.5));
    assert_true(cc_close_strict(1000.01, 1000.0)); /* tolerance 0.01001 ... */
    assert_false(cc_close_suite(1000.01, 1000.0)); /* ... wider than the suite's here */
    assert_false(cc_close_strict(1000.0199, 1000.0));
    /* NaN never passes; equal infinities do. */
    assert_false(cc_close_suite(1.0, NAN));
    assert_false(cc_close_strict(NAN, NAN));
    assert_true(cc_close_suite(INFINITY, INFINITY));
    assert_false(cc_close_suite(INFINITY, 1e300));
}

/* The reference every comparison test uses: a at every time, b blank after the first row,
 * SAVEPER (skipped), and c with no value in row 0. */
static const char reference[] = "Time\t\"Heat Loss\"\tb[x1, y2]\tSAVEPER\tc\r"
                                "0\t1\t3\t1\t\r"
                                "1\t2\t\t\t7\r"
                                "2\t4\t\t\t7\r";

/* A run at dt 0.5 with other spellings, another column order and an extra column. */
typedef struct {
    const char *names[4];
    double times[5];
    double values[5 * 4];
} fake_run;

static void make_run(fake_run *f, cc_run *run)
{
    static const fake_run base = {
        {"extra", "C", "B[X1,Y2]", "heat_loss"},
        {0, 0.5, 1.0000000000000002, 1.5, 2},
        {
            9, 0, 3, 1,       /* t=0 */
            9, 5, 3, 1.5,     /* t=0.5 */
            9, 7, 3, 2,       /* t=1 */
            9, 7, 3, 3,       /* t=1.5 */
            9, 7, 3, 4.001,   /* t=2 */
        },
    };
    *f = base;
    run->nvars = 4;
    run->names = f->names;
    run->nrows = 5;
    run->times = f->times;
    run->values = f->values;
}

static void test_compare_pass_and_strict(void **state)
{
    (void)state;
    cc_table t;
    parse_ok(reference, &t);
    fake_run f;
    cc_run run;
    make_run(&f, &run);
    cc_result res;
    assert_int_equal(cc_compare(&t, &run, &res), 0);
    assert_true(res.pass_suite);
    assert_false(res.pass_strict); /* 4.001 against 4 */
    assert_string_equal(res.reason, "strict: 'Heat Loss' at time 2: expected 4, got 4.001");
    assert_int_equal(res.cells, 3 * 3 - 1); /* c has no value at time 0 */

    f.values[4 * 4 + 3] = 4.0;
    assert_int_equal(cc_compare(&t, &run, &res), 0);
    assert_true(res.pass_suite);
    assert_true(res.pass_strict);
    assert_string_equal(res.reason, "");
    cc_table_free(&t);
}

static void test_compare_failures(void **state)
{
    (void)state;
    cc_table t;
    parse_ok(reference, &t);
    fake_run f;
    cc_run run;
    cc_result res;

    make_run(&f, &run);
    f.values[2 * 4 + 2] = 3.5; /* b at t=1 */
    f.values[4 * 4 + 1] = 6;   /* c at t=2 */
    assert_int_equal(cc_compare(&t, &run, &res), 0);
    assert_false(res.pass_suite);
    assert_false(res.pass_strict);
    assert_string_equal(res.reason,
                        "'b[x1, y2]' at time 1: expected 3, got 3.5 (2 of 3 columns differ)");

    make_run(&f, &run);
    f.values[3] = NAN; /* a NaN in the run fails however near the tolerance */
    assert_int_equal(cc_compare(&t, &run, &res), 0);
    assert_false(res.pass_suite);
    assert_string_equal(res.reason,
                        "'Heat Loss' at time 0: expected 1, got nan (1 of 3 columns differ)");

    make_run(&f, &run);
    f.names[1] = "d";
    assert_int_equal(cc_compare(&t, &run, &res), 0);
    assert_false(res.pass_suite);
    assert_string_equal(res.reason, "no column 'c' in the run");
    f.names[3] = "heat_gain";
    assert_int_equal(cc_compare(&t, &run, &res), 0);
    assert_string_equal(res.reason, "no column 'Heat Loss' in the run (2 of 3 columns missing)");

    make_run(&f, &run);
    run.nrows = 3; /* stops at t=1 */
    assert_int_equal(cc_compare(&t, &run, &res), 0);
    assert_false(res.pass_suite);
    assert_string_equal(res.reason, "no run row at time 2 (the run saved 3 rows, time 0 to 1)");

    run.nrows = 0;
    assert_int_equal(cc_compare(&t, &run, &res), 0);
    assert_false(res.pass_suite);
    assert_string_equal(res.reason, "the run saved no rows");
    cc_table_free(&t);
}

/* Vensim writes :NA: as an empty cell (tests/na): a blank cell is met by the value above or by
 * a run's :NA:, and by nothing else. */
static void test_compare_na_blank(void **state)
{
    (void)state;
    cc_table t;
    parse_ok("Time\tv\n0\t0\n1\t5\n2\t\n", &t);
    const char *names[] = {"v"};
    double times[] = {0, 1, 2};
    double values[] = {0, 5, CC_VENSIM_NA};
    cc_run run = {1, names, 3, times, values};
    cc_result res;
    assert_int_equal(cc_compare(&t, &run, &res), 0);
    assert_true(res.pass_suite);
    assert_true(res.pass_strict);
    values[2] = 5; /* the value above: also what a blank means */
    assert_int_equal(cc_compare(&t, &run, &res), 0);
    assert_true(res.pass_strict);
    values[2] = 6;
    assert_int_equal(cc_compare(&t, &run, &res), 0);
    assert_false(res.pass_suite);
    assert_string_equal(res.reason, "'v' at time 2: expected 5, got 6 (1 of 1 columns differ)");
    values[1] = CC_VENSIM_NA; /* a written value is not met by :NA: */
    assert_int_equal(cc_compare(&t, &run, &res), 0);
    assert_false(res.pass_suite);
    cc_table_free(&t);
}

/* Vensim prints times to 6 digits: 10.03125 comes as 10.0312, and must still find its row
 * (the nearest one, not merely the first inside the tolerance). */
static void test_compare_rounded_times(void **state)
{
    (void)state;
    cc_table t;
    parse_ok("Time,x\n10,1\n10.0312,2\n10.0625,3\n", &t);
    const char *names[] = {"x"};
    double times[] = {10, 10.03125, 10.0312501, 10.0625};
    double values[] = {1, 2, 99, 3};
    cc_run run = {1, names, 4, times, values};
    cc_result res;
    assert_int_equal(cc_compare(&t, &run, &res), 0);
    assert_string_equal(res.reason, "");
    assert_true(res.pass_strict);

    /* A row missing by more than the tolerance is not matched with its neighbour. */
    double sparse[] = {10, 10.0315, 10.0625, 10.1};
    run.times = sparse;
    assert_int_equal(cc_compare(&t, &run, &res), 0);
    assert_false(res.pass_suite);
    assert_string_equal(res.reason,
                        "no run row at time 10.0312 (the run saved 4 rows, time 10 to 10.1)");
    cc_table_free(&t);
}

/* A real CR-only suite file, when the suite is there: tests/abs/output.csv. */
static void test_real_suite_file(void **state)
{
    (void)state;
    const char *dir = getenv("SIMPLE_CONFORMANCE_DIR");
#ifdef SIMPLE_CONFORMANCE_DIR
    if (!dir)
        dir = SIMPLE_CONFORMANCE_DIR;
#endif
    if (!dir)
        dir = "../shared/conformance";
    char path[1024];
    snprintf(path, sizeof path, "%s/tests/abs/output.csv", dir);
    FILE *f = fopen(path, "rb");
    if (!f) {
        printf("%s not found: skipped\n", path);
        skip();
    }
    fclose(f);
    cc_table t;
    char err[256];
    assert_int_equal(cc_table_read(path, &t, err, sizeof err), 0);
    assert_int_equal(t.ncols, 4);
    assert_int_equal(t.nrows, 21);
    assert_string_equal(t.names[3], "test abs");
    assert_close(cell(&t, 0, 2), -10.0, 0);
    assert_close(cell(&t, 20, 0), 20.0, 0);
    assert_close(cell(&t, 20, 3), 10.0, 0);
    cc_table_free(&t);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_crlf_tab_quoted_blank),
        cmocka_unit_test(test_cr_only_comma),
        cmocka_unit_test(test_lf_empty_lines_trailing_cells),
        cmocka_unit_test(test_blank_in_first_row_is_nan),
        cmocka_unit_test(test_parse_errors),
        cmocka_unit_test(test_read_missing_file),
        cmocka_unit_test(test_normalise),
        cmocka_unit_test(test_skip_column),
        cmocka_unit_test(test_tolerances),
        cmocka_unit_test(test_compare_pass_and_strict),
        cmocka_unit_test(test_compare_failures),
        cmocka_unit_test(test_compare_na_blank),
        cmocka_unit_test(test_compare_rounded_times),
        cmocka_unit_test(test_real_suite_file),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

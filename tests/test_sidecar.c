/* test_sidecar.c: the sidecar of a results table (engine/sidecar.c): written as a run's rows go
 * by, with the exact records (a field's tab escaped, a constant left out by --vars kept, a
 * variable that changed not), read back against the table it describes (model, name, notes,
 * units, values), and ignored with a note when it does not describe the table (another run's
 * row count, other columns, not a sidecar at all) or is not there. simple run's own sidecar is
 * checked in test_cli.c and test_present.c. */
#include "testutil.h"

#include <stdlib.h>
#include <string.h>

#include "clirun.h"
#include "simple.h"

static int setup(void **state)
{
    *state = cr_new("sidecar");
    return *state ? 0 : -1;
}

static const char *const run_columns[] = {"time", "speed", "pos"};

/* run.csv's sidecar as a run of three rows of four variables writes it: speed and pos in the
 * file, mass a constant left out, changing a variable left out that changed. */
static void write_run(const char *csv, long rows)
{
    sd_sidecar *s = sd_sidecar_new("models/cart.xmile", "Cart\twith a tab");
    assert_non_null(s);
    assert_int_equal(sd_sidecar_add_note(s, "method", "rk4"), SD_OK);
    assert_int_equal(sd_sidecar_add_note(s, "set", "mass=2"), SD_OK);
    const char *names[] = {"pos", "mass", "speed", "changing"};
    const char *units[] = {"m", "kg", "m/s", NULL};
    int cols[] = {2, 0};
    assert_int_equal(sd_sidecar_variables(s, 4, names, units, cols, 2, "time", "s"), SD_OK);
    double row[4][4] = {{0, 2, 1, 5}, {1, 2, 2, 6}, {4, 2, 3, 5}, {9, 2, 4, 5}};
    for (long i = 0; i < rows; i++)
        sd_sidecar_row(s, row[i]);
    sd_diags *d = sd_diags_new();
    assert_int_equal(sd_sidecar_write(s, csv, d), SD_OK);
    assert_int_equal(sd_diags_count(d), 0);
    sd_diags_free(d);
    sd_sidecar_free(s);
}

static void test_write_and_read(void **state)
{
    cr_run *r = *state;
    const char *csv = cr_path(r, "run.csv", 0);
    write_run(csv, 3);
    char *meta = cr_slurp(cr_path(r, "run.csv.meta", 1));
    assert_non_null(meta);
    assert_string_equal(meta, "# simple run: the model, settings and units behind run.csv (for "
                              "simple plot and simple report)\n"
                              "simple-meta\t1\n"
                              "rows\t3\n"
                              "model\tmodels/cart.xmile\n"
                              "name\tCart\\twith a tab\n"
                              "note\tmethod\trk4\n"
                              "note\tset\tmass=2\n"
                              "column\ttime\ts\n"
                              "column\tspeed\tm/s\n"
                              "column\tpos\tm\n"
                              "value\tmass\t2\tkg\n");
    free(meta);

    sd_diags *d = sd_diags_new();
    sd_sidecar *s = NULL;
    assert_int_equal(sd_sidecar_read(csv, run_columns, 3, 3, d, &s), SD_OK);
    assert_non_null(s);
    assert_int_equal(sd_diags_count(d), 0);
    assert_string_equal(sd_sidecar_model(s), "models/cart.xmile");
    assert_string_equal(sd_sidecar_name(s), "Cart\twith a tab");
    int n;
    const sd_sidecar_note *notes = sd_sidecar_notes(s, &n);
    assert_int_equal(n, 2);
    assert_string_equal(notes[1].key, "set");
    assert_string_equal(notes[1].value, "mass=2");
    assert_string_equal(sd_sidecar_units(s, 0), "s");
    assert_string_equal(sd_sidecar_units(s, 1), "m/s");
    assert_string_equal(sd_sidecar_units(s, 2), "m");
    assert_null(sd_sidecar_units(s, 3));
    double v;
    assert_int_equal(sd_sidecar_value(s, "Mass", &v), 0); /* any spelling */
    assert_close(v, 2, 0);
    assert_int_equal(sd_sidecar_value(s, "speed", &v), -1); /* a column, not a value */
    assert_int_equal(sd_sidecar_value(s, "changing", &v), -1);
    sd_sidecar_free(s);

    /* no sidecar: none, and nothing said */
    assert_int_equal(sd_sidecar_read(cr_path(r, "other.csv", 2), run_columns, 3, 3, d, &s),
                     SD_OK);
    assert_null(s);
    assert_int_equal(sd_diags_count(d), 0);
    sd_diags_free(d);
}

/* A sidecar that does not describe the table is ignored, with a note at its record. */
static void test_stale(void **state)
{
    cr_run *r = *state;
    const char *csv = cr_path(r, "run.csv", 0);
    char want[1024];
    write_run(csv, 3);
    sd_diags *d = sd_diags_new();
    sd_sidecar *s = NULL;
    /* one more row in the file than the sidecar counted: another run's sidecar */
    assert_int_equal(sd_sidecar_read(csv, run_columns, 3, 4, d, &s), SD_OK);
    assert_null(s);
    assert_int_equal(sd_diags_errors(d), 0);
    snprintf(want, sizeof want,
             "%s.meta:3: note: does not describe %s (its row count is not the file's (a "
             "sidecar of an earlier run?)): ignored",
             csv, csv);
    assert_string_equal(sd_diags_message(d, 0), want);
    /* other columns */
    static const char *const other[] = {"time", "speed", "position"};
    assert_int_equal(sd_sidecar_read(csv, other, 3, 3, d, &s), SD_OK);
    assert_null(s);
    snprintf(want, sizeof want,
             "%s.meta:10: note: does not describe %s (its columns are not the file's): ignored",
             csv, csv);
    assert_string_equal(sd_diags_message(d, 1), want);
    /* fewer columns in the sidecar than in the file */
    static const char *const more[] = {"time", "speed", "pos", "extra"};
    assert_int_equal(sd_sidecar_read(csv, more, 4, 3, d, &s), SD_OK);
    assert_null(s);
    snprintf(want, sizeof want,
             "%s.meta:11: note: does not describe %s (its columns are not the file's): ignored",
             csv, csv);
    assert_string_equal(sd_diags_message(d, 2), want);
    /* not a sidecar */
    cr_put(cr_path(r, "run.csv.meta", 1), "# a comment\ntime,speed,pos\n");
    assert_int_equal(sd_sidecar_read(csv, run_columns, 3, 3, d, &s), SD_OK);
    assert_null(s);
    snprintf(want, sizeof want,
             "%s.meta:2: note: does not describe %s (not a sidecar of simple run (its first "
             "line is not 'simple-meta 1')): ignored",
             csv, csv);
    assert_string_equal(sd_diags_message(d, 3), want);
    /* a value that is not a number */
    cr_put(cr_path(r, "run.csv.meta", 1), "simple-meta\t1\nrows\t3\ncolumn\ttime\t\n"
                                         "column\tspeed\t\ncolumn\tpos\t\nvalue\tmass\tx\t\n");
    assert_int_equal(sd_sidecar_read(csv, run_columns, 3, 3, d, &s), SD_OK);
    assert_null(s);
    snprintf(want, sizeof want,
             "%s.meta:6: note: does not describe %s (a value that is not a number): ignored",
             csv, csv);
    assert_string_equal(sd_diags_message(d, 4), want);
    /* records of a later version are skipped; no model recorded reads as "?" */
    cr_put(cr_path(r, "run.csv.meta", 1), "simple-meta\t1\r\nrows\t3\r\nlater\tthing\r\n"
                                         "column\ttime\t\r\ncolumn\tspeed\t\r\ncolumn\tpos\t\r\n");
    assert_int_equal(sd_sidecar_read(csv, run_columns, 3, 3, d, &s), SD_OK);
    assert_non_null(s);
    assert_string_equal(sd_sidecar_model(s), "?");
    assert_null(sd_sidecar_name(s));
    assert_null(sd_sidecar_units(s, 1));
    sd_sidecar_free(s);
    assert_int_equal(sd_diags_count(d), 5);
    assert_int_equal(sd_diags_errors(d), 0);
    sd_diags_free(d);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(test_write_and_read, setup, cr_teardown),
        cmocka_unit_test_setup_teardown(test_stale, setup, cr_teardown),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

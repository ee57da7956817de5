/* test_peaks.c: the summary of a run (engine/peaks.c): largest and smallest values with the
 * first time each was reached, NaN skipped, constants left out of the table, the screenful's
 * limit; `simple summary` on a results file written here and on a run of the SIMPLE template,
 * whose corner, envelope and mount table (mountlib/template.c) is checked against the columns
 * of the same results file read back independently.
 */
#include "testutil.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "clirun.h"
#include "simple.h"

#define TEMPLATE SIMPLE_SOURCE_DIR "/models/simple/simple.xmile"

static void test_rows(void **state)
{
    (void)state;
    sd_peaks *p = sd_peaks_new(3);
    assert_non_null(p);
    const double rows[][3] = {{1, 5, NAN}, {3, 5, 2}, {-2, 5, 2}, {3, 5, -1}};
    for (int r = 0; r < 4; r++)
        sd_peaks_row(p, 0.5 * r, rows[r]);
    assert_int_equal(sd_peaks_rows(p), 4);
    assert_close(sd_peaks_start(p), 0, 0);
    assert_close(sd_peaks_end(p), 1.5, 0);
    const sd_peak *a = sd_peaks_get(p, 0), *c = sd_peaks_get(p, 2);
    assert_close(a->max, 3, 0);
    assert_close(a->t_max, 0.5, 0); /* the first time it was reached */
    assert_close(a->min, -2, 0);
    assert_close(a->t_min, 1, 0);
    assert_close(a->last, 3, 0);
    assert_close(c->max, 2, 0); /* the NaN of the first row is no peak */
    assert_close(c->t_max, 0.5, 0);
    assert_close(c->min, -1, 0);
    assert_null(sd_peaks_get(p, 3));

    const char *names[] = {"a", "b", "c[x]"};
    char *text = NULL;
    size_t size = 0;
    FILE *f = open_memstream(&text, &size);
    assert_int_equal(sd_peaks_print(p, names, 20, f), 5);
    fclose(f);
    assert_string_equal(text, "Peaks from time 0 to 1.5 (largest and smallest, and when):\n"
                              "  variable       largest  at              smallest  at\n"
                              "  a                    3  0.5                   -2  1\n"
                              "  c[x]                 2  0.5                   -1  1.5\n"
                              "  (1 column that did not change is not listed)\n");
    free(text);
    f = open_memstream(&text, &size);
    assert_int_equal(sd_peaks_print(p, names, 1, f), 5);
    fclose(f);
    assert_non_null(strstr(text, "  ... and 1 more (simple summary FILE --vars NAMES shows any "
                                 "of them)\n"));
    free(text);
    sd_peaks_free(p);
}

static void test_summary_file(void **state)
{
    (void)state;
    cr_run *r = cr_new("peaks");
    assert_non_null(r);
    const char *b = cr_binary(), *file = cr_path(r, "r.csv", 0);
    cr_put(file, "time,\"v[a,x]\",v[b],w\n0,1,0,7\n0.25,4,-3,7\n0.5,2,1,7\n");
    CR_DO(r, b, "summary", file, "--vars", "v");
    cr_expect(r, 0, "");
    char want[1400];
    snprintf(want, sizeof want,
             "%s: 3 rows of 2 columns\n\n"
             "Peaks from time 0 to 0.5 (largest and smallest, and when):\n"
             "  variable       largest  at              smallest  at\n"
             "  v[a,x]               4  0.25                   1  0\n"
             "  v[b]                 1  0.5                   -3  0.25\n",
             file);
    assert_string_equal(r->out, want);
    CR_DO(r, b, "summary", file, "--vars", "vv[b]");
    snprintf(want, sizeof want, "%s:1: error: no column 'vv[b]'; did you mean 'v[b]'?\n", file);
    cr_expect(r, 2, want);
    assert_int_equal(cr_free(r), 0);
}

/* The column of a CSV header line called name (0 first), or -1; quoted cells unquoted. */
static int header_column(const char *header, const char *name)
{
    int col = 0;
    for (const char *p = header; *p && *p != '\n'; col++) {
        int quoted = *p == '"';
        const char *start = p + quoted;
        const char *end = quoted ? strchr(start, '"') : start + strcspn(start, ",\n");
        if ((size_t)(end - start) == strlen(name) && strncmp(start, name, strlen(name)) == 0)
            return col;
        p = end + quoted;
        if (*p == ',')
            p++;
    }
    return -1;
}

static void test_template_table(void **state)
{
    (void)state;
    cr_run *r = cr_new("peaks-template");
    assert_non_null(r);
    r->timeout = 120;
    const char *b = cr_binary(), *out = cr_path(r, "t.csv", 0);
    CR_DO(r, b, "run", TEMPLATE, "--stop", "0.1", "-o", out, "--vars",
          "point acceleration,excursion max,excursion min,mount active,mount deflection,"
          "bottoming count,topping count");
    cr_expect(r, 0, "");
    const char *run = strstr(r->out, "\nPeak accelerations at the corners (g, largest / "
                                     "smallest), over 0.1 s:\n");
    assert_non_null(run);
    char *table = strdup(run);
    char *inertia = strstr(table, "\nInertia about G"); /* a run's own, after the table */
    assert_non_null(inertia);
    inertia[0] = '\0';
    /* the same table from simple summary on the file */
    CR_DO(r, b, "summary", out);
    cr_expect(r, 0, "");
    const char *again = strstr(r->out, "\nPeak accelerations at the corners");
    assert_non_null(again);
    assert_string_equal(again, table);
    /* m1's CT range and p1's z peaks against the file's own columns */
    char *text = cr_slurp(out);
    assert_non_null(text);
    int dz = header_column(text, "point acceleration[p1,z]");
    int dc = header_column(text, "mount deflection[m1,ct]");
    assert_true(dz > 0 && dc > 0);
    double zmax = -INFINITY, zmin = INFINITY, cmax = -INFINITY, cmin = INFINITY;
    for (const char *line = strchr(text, '\n') + 1; *line; line = strchr(line, '\n') + 1) {
        const char *p = line;
        for (int c = 0; c <= (dz > dc ? dz : dc); c++) {
            double v = strtod(p, NULL);
            if (c == dz) {
                zmax = fmax(zmax, v);
                zmin = fmin(zmin, v);
            }
            if (c == dc) {
                cmax = fmax(cmax, v);
                cmin = fmin(cmin, v);
            }
            p = strchr(p, ',') + 1;
        }
    }
    free(text);
    char want[200];
    const char *p1 = strstr(table, "\n  p1 ");
    assert_non_null(p1);
    snprintf(want, sizeof want, " %6.2f / %6.2f\n", zmax, zmin);
    const char *eol = strchr(p1 + 1, '\n');
    assert_non_null(eol); /* the z pair ends p1's line */
    assert_int_equal(strncmp(eol + 1 - strlen(want), want, strlen(want)), 0);
    snprintf(want, sizeof want, "  m1   CT %+.3f to %+.3f   bottomed 0, topped 0\n", cmin, cmax);
    assert_non_null(strstr(table, want));
    free(table);
    assert_int_equal(cr_free(r), 0);
}

/* A run of more than a second shows its progress on a terminal (script(1) gives it one), and
 * clears it; the same run into a pipe shows none. */
static void test_progress(void **state)
{
    (void)state;
    cr_run *r = cr_new("peaks-progress");
    assert_non_null(r);
    r->timeout = 300;
    char cmd[2048];
    snprintf(cmd, sizeof cmd,
             "script -qec \"'%s' run '%s' --stop 6 --native off -q --vars 'cg acceleration' "
             "-o '%s/p.csv'\" /dev/null",
             cr_binary(), TEMPLATE, r->dir);
    cr_assert_ran(r, cr_shell(r, cmd));
    assert_int_equal(r->status, 0);
    const char *p = strstr(r->out, "\rrun: time ");
    assert_non_null(p);
    assert_non_null(strstr(p, " of 6 ("));
    assert_non_null(strstr(p, " steps/s, about "));
    assert_non_null(strstr(r->out, "\r\033[K")); /* cleared before the summary line */
    assert_non_null(strstr(r->out, "rows of 3 variables, time 0 to 6"));
    snprintf(cmd, sizeof cmd,
             "'%s' run '%s' --stop 6 --native off -q --vars 'cg acceleration' -o '%s/p.csv' "
             "2>&1 | cat",
             cr_binary(), TEMPLATE, r->dir);
    cr_assert_ran(r, cr_shell(r, cmd));
    assert_int_equal(r->status, 0);
    assert_null(strstr(r->out, "run: time"));
    assert_int_equal(cr_free(r), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_rows),
        cmocka_unit_test(test_summary_file),
        cmocka_unit_test(test_template_table),
        cmocka_unit_test(test_progress),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

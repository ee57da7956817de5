/* test_vget.c: Vensim's GET XLS and GET DIRECT functions (engine/vget.c, read by mdl.c) and
 * data variables read from data files (sd_model_load_data), through the public API: small
 * models and data files written here, in a scratch folder, every value worked out by hand.
 *
 *   constants   a row for one range, a table for two, '*' down a column, a scalar, a
 *               definition of some elements only, a named range of the right shape
 *   data        times across a row and down a column, named ranges; missing times and values
 *               dropped and interpolated over; :HOLD BACKWARD:, :LOOK FORWARD:, :RAW:; held
 *               before the first and after the last time
 *   lookups     GET ... LOOKUPS as name(...) and name = ...
 *   subscripts  GET DIRECT SUBSCRIPT's elements, with a prefix
 *   errors      a missing sheet, an empty cell, a shape that does not fit, times that do not
 *               increase, too many ranges: FILE:LINE:COLUMN naming the function and the file
 *   data files  columns named as the variable's elements, a blank cell the value above, the
 *               keyword's type; a variable no file has
 *   convert     the tables of LOOK FORWARD and RAW data written as simple:type, read back
 */
#include "testutil.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "clirun.h"
#include "rows.h"
#include "simple.h"
#include "xlsx.h"

#define CONTROL(start, stop, dt)                                                             \
    "FINAL TIME = " #stop " ~~|\nINITIAL TIME = " #start " ~~|\n"                            \
    "TIME STEP = " #dt " ~~|\nSAVEPER = TIME STEP ~~|\n"                                     \
    "\\\\\\---/// Sketch information - do not modify anything except names\n"
#define MDL(eqs) "{UTF-8}\n" eqs CONTROL(0, 6, 0.5)

#define NA (-1.298074214633707e33)

static int setup(void **state)
{
    *state = cr_new("vget");
    return *state ? 0 : -1;
}

/* The model text written as m.mdl in the scratch folder, loaded (with the data files, when
 * given) and run; fails the test with the diagnostics when either fails. */
static void run(cr_run *c, const char *text, const char *const *data, int ndata, tr_rows *r)
{
    memset(r, 0, sizeof *r);
    const char *path = cr_path(c, "m.mdl", 3);
    cr_put(path, text);
    sd_diags *d = sd_diags_new();
    int rc = sd_model_load_data(path, data, ndata, d, &r->m);
    if (rc != SD_OK)
        sd_diags_print(d, stderr);
    assert_int_equal(rc, SD_OK);
    sd_sim_options o;
    sd_sim_options_default(&o);
    sd_sim *s = sd_sim_new(r->m, &o, d);
    assert_non_null(s);
    tr_run(s, r);
    sd_sim_free(s);
    sd_diags_free(d);
}

/* The row at time t (rows every 0.5 from 0). */
static double at(const tr_rows *r, double t, const char *name)
{
    return tr_at(r, (int)(t * 2 + 0.5), name);
}

/* Loading text as m.mdl fails with exactly message among its diagnostics; message's "%s" is
 * the scratch folder. */
static void fails_with(cr_run *c, const char *text, const char *message)
{
    const char *path = cr_path(c, "m.mdl", 3);
    cr_put(path, text);
    char want[1500];
    snprintf(want, sizeof want, message, c->dir, c->dir);
    sd_diags *d = sd_diags_new();
    sd_model *m = NULL;
    sd_model_load(path, d, &m);
    int found = 0;
    for (int i = 0; i < sd_diags_count(d); i++)
        found |= strcmp(sd_diags_message(d, i), want) == 0;
    if (m || !found) {
        print_error("expected the load to fail with\n  %s\ngot%s:\n", want, m ? " a model" : "");
        sd_diags_print(d, stderr);
    }
    assert_null(m);
    assert_true(found);
    sd_diags_free(d);
}

static void test_constants(void **state)
{
    cr_run *c = *state;
    cr_put(cr_path(c, "c.csv", 0), "x,1,2,3\ny,4,5,6\n");
    tr_rows r;
    run(c,
        MDL("d: a1, a2, a3 ~~|\nrr: r1, r2 ~~|\n"
            "row[d]= GET DIRECT CONSTANTS('c.csv', ',', 'B1') ~~|\n"
            "table[rr, d]= GET DIRECT CONSTANTS('c.csv', ',', 'B1') ~~|\n"
            "down[rr]= GET DIRECT CONSTANTS('c.csv', ',', 'C1*') ~~|\n"
            "one= GET XLS CONSTANTS('c.csv', ',', 'D2') ~~|\n"
            "dd: a2, a3 ~~|\n"
            "part[a1]= 9 ~~|\npart[dd]= GET DIRECT CONSTANTS('c.csv', ',', 'C2') ~~|\n"),
        NULL, 0, &r);
    assert_close(tr_at(&r, 0, "row[a1]"), 1, 0);
    assert_close(tr_at(&r, 0, "row[a3]"), 3, 0);
    assert_close(tr_at(&r, 0, "table[r1,a2]"), 2, 0);
    assert_close(tr_at(&r, 0, "table[r2,a1]"), 4, 0);
    assert_close(tr_at(&r, 0, "table[r2,a3]"), 6, 0);
    assert_close(tr_at(&r, 0, "down[r1]"), 2, 0); /* C1, then C2 below it */
    assert_close(tr_at(&r, 0, "down[r2]"), 5, 0);
    assert_close(tr_at(&r, 0, "one"), 6, 0);
    assert_close(tr_at(&r, 0, "part[a1]"), 9, 0);
    assert_close(tr_at(&r, 0, "part[a2]"), 5, 0);
    assert_close(tr_at(&r, 0, "part[a3]"), 6, 0);
    tr_free(&r);
}

static void test_data(void **state)
{
    cr_run *c = *state;
    /* times across row 1 from B; element 1's 2 is missing, the time of column E too */
    cr_put(cr_path(c, "d.tab", 0), "time\t0\t2\t4\t\t5\nv\t10\t\t30\t99\t40\nw\t1\t2\t3\t4\t5\n");
    /* times down column A */
    cr_put(cr_path(c, "down.csv", 0), "t,a,b\n0,1,5\n4,3,\n");
    tr_rows r;
    run(c,
        MDL("e: e1, e2 ~~|\n"
            "lin:= GET DIRECT DATA('d.tab', 'Sheet1', '1', 'B2') ~~|\n"
            "back :HOLD BACKWARD: := GET DIRECT DATA('d.tab', 'Sheet1', '1', 'B2') ~~|\n"
            "fwd :LOOK FORWARD: := GET XLS DATA('d.tab', 'Sheet1', '1', 'B2') ~~|\n"
            "raw :RAW: := GET DIRECT DATA('d.tab', 'Sheet1', '1', 'B2') ~~|\n"
            "two[e]:= GET DIRECT DATA('d.tab', 'x', '1', 'B2') ~~|\n"
            "col[e]:= GET DIRECT DATA('down.csv', ',', 'A', 'B2') ~~|\n"
            "out= lin ~~|\n"),
        NULL, 0, &r);
    /* lin: (0, 10), (4, 30), (5, 40), the point at time 2 missing */
    assert_close(at(&r, 0, "lin"), 10, 0);
    assert_close(at(&r, 1, "lin"), 15, 1e-12);
    assert_close(at(&r, 2, "lin"), 20, 1e-12);
    assert_close(at(&r, 4.5, "lin"), 35, 1e-12);
    assert_close(at(&r, 6, "lin"), 40, 0); /* held after the last */
    assert_close(at(&r, 3.5, "back"), 10, 0);
    assert_close(at(&r, 4, "back"), 30, 0);
    assert_close(at(&r, 0.5, "fwd"), 30, 0);
    assert_close(at(&r, 4, "fwd"), 30, 0);
    assert_close(at(&r, 4.5, "fwd"), 40, 0);
    assert_close(at(&r, 0, "raw"), 10, 0);
    assert_close(at(&r, 1, "raw"), NA, 0); /* no point at 1: :NA: */
    assert_close(at(&r, 5, "raw"), 40, 0);
    assert_close(at(&r, 6, "raw"), NA, 0);
    assert_close(at(&r, 1, "two[e1]"), 15, 1e-12);
    assert_close(at(&r, 1, "two[e2]"), 1.5, 1e-12); /* row 3: (0,1), (2,2), (4,3), (5,5) */
    assert_close(at(&r, 5, "two[e2]"), 5, 0);
    assert_close(at(&r, 2, "col[e1]"), 2, 1e-12); /* (0, 1), (4, 3) down column B */
    assert_close(at(&r, 2, "col[e2]"), 5, 0);     /* one point: 5 throughout */
    tr_free(&r);
}

static void test_lookups_and_subscripts(void **state)
{
    cr_run *c = *state;
    cr_put(cr_path(c, "down.csv", 0), "t,a,b\n0,1,5\n4,3,\n");
    cr_put(cr_path(c, "names.csv", 0), "north,2\n,south\n");
    tr_rows r;
    run(c,
        MDL("e: e1, e2 ~~|\n"
            "lk( GET DIRECT LOOKUPS('down.csv', ',', 'A', 'B2')) ~~|\n"
            "lk2[e]= GET XLS LOOKUPS('down.csv', ',', 'A', 'B2') ~~|\n"
            "place: GET DIRECT SUBSCRIPT('names.csv', ',', 'A1', 'B2', 'p ') ~~|\n"
            "v[place]= 1, 2, 3 ~~|\n"
            "y= lk(3) + lk2[e2](1) ~~|\n"),
        NULL, 0, &r);
    assert_close(tr_at(&r, 0, "y"), 2.5 + 5, 1e-12);
    assert_close(tr_at(&r, 0, "v[p north]"), 1, 0); /* across, then down; empty cells left */
    assert_close(tr_at(&r, 0, "v[p 2]"), 2, 0);
    assert_close(tr_at(&r, 0, "v[p south]"), 3, 0);
    tr_free(&r);
}

/* A workbook written here: named ranges, a time range across, constants by name. */
static void test_xlsx(void **state)
{
    cr_run *c = *state;
    const tx_sheet sheets[] = {
        {"Sheet1", "<row r=\"1\"><c r=\"B1\"><v>0</v></c><c r=\"C1\"><v>2</v></c></row>"
                   "<row r=\"2\"><c r=\"A2\" t=\"s\"><v>0</v></c><c r=\"B2\"><v>1</v></c>"
                   "<c r=\"C2\"><v>3</v></c></row>"
                   "<row r=\"3\"><c r=\"B3\"><v>5</v></c><c r=\"C3\"><v>7</v></c></row>"},
    };
    assert_int_equal(tx_write(cr_path(c, "in.xlsx", 0), sheets, 1, "<si><t>label</t></si>",
                              "<definedName name=\"time\">Sheet1!$B$1:$C$1</definedName>"
                              "<definedName name=\"vals\" localSheetId=\"0\">Sheet1!$B$2:$C$3"
                              "</definedName>"
                              "<definedName name=\"first\">Sheet1!$B$2:$B$3</definedName>",
                              NULL),
                     0);
    tr_rows r;
    run(c,
        MDL("e: e1, e2 ~~|\n"
            "series[e]:= GET DIRECT DATA('in.xlsx', 'sheet1', 'time', 'vals') ~~|\n"
            "k[e]= GET DIRECT CONSTANTS('in.xlsx', 'Sheet1', 'first*') ~~|\n"
            "m[e, e]= GET DIRECT CONSTANTS('in.xlsx', 'Sheet1', 'vals') ~~|\n"),
        NULL, 0, &r);
    assert_close(at(&r, 1, "series[e1]"), 2, 1e-12); /* (0, 1), (2, 3) */
    assert_close(at(&r, 1, "series[e2]"), 6, 1e-12); /* (0, 5), (2, 7) */
    assert_close(tr_at(&r, 0, "k[e2]"), 5, 0);
    assert_close(tr_at(&r, 0, "m[e2,e1]"), 5, 0);
    tr_free(&r);
    fails_with(c,
               MDL("e: e1, e2 ~~|\nk[e]= GET DIRECT CONSTANTS('in.xlsx', 'Sheet1', 'first') ~~|\n"),
               "%s/m.mdl:3:7: error: in 'k': GET DIRECT CONSTANTS: %s/in.xlsx: the named range "
               "'first' is 2 x 1 cells, but the subscripts ask for 1 x 2 (a '*' after the name "
               "reads it the other way)");
    fails_with(c, MDL("k= GET DIRECT CONSTANTS('in.xlsx', 'Sheet2', 'B2') ~~|\n"),
               "%s/m.mdl:2:4: error: in 'k': GET DIRECT CONSTANTS: %s/in.xlsx: no sheet 'Sheet2' "
               "(the workbook's sheets: 'Sheet1')");
    fails_with(c, MDL("k= GET DIRECT CONSTANTS('in.xlsx', 'Sheet1', 'A2') ~~|\n"),
               "%s/m.mdl:2:4: error: in 'k': GET DIRECT CONSTANTS: %s/in.xlsx: cell A2 holds "
               "'label', not a number");
}

static void test_errors(void **state)
{
    cr_run *c = *state;
    cr_put(cr_path(c, "c.csv", 0), "x,1,,3\n");
    cr_put(cr_path(c, "t.csv", 0), "0,2,1\n5,6,7\n");
    fails_with(c, MDL("d: a1, a2, a3 ~~|\nrow[d]= GET DIRECT CONSTANTS('c.csv', ',', 'B1') ~~|\n"),
               "%s/m.mdl:3:9: error: in 'row': GET DIRECT CONSTANTS: %s/c.csv: cell C1 is empty");
    fails_with(c, MDL("v:= GET DIRECT DATA('t.csv', ',', '1', 'A2') ~~|\n"),
               "%s/m.mdl:2:5: error: in 'v': GET DIRECT DATA: %s/t.csv: the times do not "
               "increase at cell C1 (1 after 2)");
    fails_with(c, MDL("d: a1, a2 ~~|\nv[d, d]:= GET DIRECT DATA('t.csv', ',', '1', 'A2') ~~|\n"),
               "%s/m.mdl:3:11: error: in 'v': GET DIRECT DATA reads one range beside the times: "
               "2 of the subscripts here are ranges (define the variable in pieces with at "
               "most 1)");
    fails_with(c, MDL("v:= GET DIRECT DATA('none.csv', ',', '1', 'A2') ~~|\n"),
               "%s/m.mdl:2:5: error: in 'v': GET DIRECT DATA: %s/none.csv: cannot open file: No "
               "such file or directory");
}

static void test_data_files(void **state)
{
    cr_run *c = *state;
    const char *file = cr_path(c, "run.tab", 1);
    cr_put(file, "Time\tx\ty[e1]\ty[e2]\tother\n0\t1\t2\t3\t0\n1\t3\t\t5\t0\n6\t13\t4\t15\t0\n");
    const char *files[] = {cr_path(c, "empty.csv", 2), file};
    cr_put(files[0], "Time,z\n0,1\n");
    tr_rows r;
    run(c, MDL("e: e1, e2 ~~|\nx ~~|\ny[e] :HOLD BACKWARD: ~~|\nsum= x + y[e1] ~~|\n"), files, 2,
        &r);
    assert_close(at(&r, 0.5, "x"), 2, 1e-12);    /* interpolated between (0,1) and (1,3) */
    assert_close(at(&r, 3.5, "x"), 8, 1e-12);
    assert_close(at(&r, 1, "y[e1]"), 2, 0);      /* blank: the value above */
    assert_close(at(&r, 0.5, "y[e2]"), 3, 0);    /* held back */
    assert_close(at(&r, 6, "y[e2]"), 15, 0);
    assert_close(at(&r, 0.5, "sum"), 4, 1e-12);
    tr_free(&r);
    /* without a file that has it: the error of a data variable */
    const char *path = cr_path(c, "m.mdl", 3);
    cr_put(path, MDL("w ~~|\n"));
    sd_diags *d = sd_diags_new();
    sd_model *m = NULL;
    assert_int_equal(sd_model_load_data(path, files, 2, d, &m), SD_EMODEL);
    char want[1200];
    snprintf(want, sizeof want,
             "%s:2:1: error: in 'w': a data variable (no equation), and no data file given has "
             "its values (no column 'w')",
             path);
    if (sd_diags_errors(d) != 1)
        sd_diags_print(d, stderr);
    assert_int_equal(sd_diags_errors(d), 1);
    assert_string_equal(sd_diags_message(d, 0), want);
    sd_diags_free(d);
}

/* simple convert writes the tables that look forward and raw data as simple:type, and the file
 * reads back to the same values. */
static void test_convert(void **state)
{
    cr_run *c = *state;
    cr_put(cr_path(c, "d.csv", 0), "time,0,2,4\nv,10,20,30\n");
    const char *path = cr_path(c, "m.mdl", 3);
    cr_put(path, MDL("fwd :LOOK FORWARD: := GET DIRECT DATA('d.csv', ',', '1', 'B2') ~~|\n"
                     "raw :RAW: := GET DIRECT DATA('d.csv', ',', '1', 'B2') ~~|\n"));
    const char *xml = cr_path(c, "m.xmile", 2);
    FILE *out = fopen(xml, "w");
    assert_non_null(out);
    sd_diags *d = sd_diags_new();
    int rc = sd_model_convert(path, out, d);
    fclose(out);
    if (rc != SD_OK)
        sd_diags_print(d, stderr);
    assert_int_equal(rc, SD_OK);
    sd_diags_free(d);
    char *text = cr_slurp(xml);
    assert_non_null(text);
    assert_non_null(strstr(text, "type=\"discrete\" simple:type=\"forward\""));
    assert_non_null(strstr(text, "type=\"discrete\" simple:type=\"raw\""));
    free(text);
    tr_rows r;
    memset(&r, 0, sizeof r);
    d = sd_diags_new();
    assert_int_equal(sd_model_load(xml, d, &r.m), SD_OK);
    sd_sim_options o;
    sd_sim_options_default(&o);
    sd_sim *s = sd_sim_new(r.m, &o, d);
    tr_run(s, &r);
    assert_close(at(&r, 0.5, "fwd"), 20, 0);
    assert_close(at(&r, 2, "raw"), 20, 0);
    assert_close(at(&r, 2.5, "raw"), NA, 0);
    sd_sim_free(s);
    sd_diags_free(d);
    tr_free(&r);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(test_constants, setup, cr_teardown),
        cmocka_unit_test_setup_teardown(test_data, setup, cr_teardown),
        cmocka_unit_test_setup_teardown(test_lookups_and_subscripts, setup, cr_teardown),
        cmocka_unit_test_setup_teardown(test_xlsx, setup, cr_teardown),
        cmocka_unit_test_setup_teardown(test_errors, setup, cr_teardown),
        cmocka_unit_test_setup_teardown(test_data_files, setup, cr_teardown),
        cmocka_unit_test_setup_teardown(test_convert, setup, cr_teardown),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

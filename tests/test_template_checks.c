/* test_template_checks.c: the values a SIMPLE template model should not run with
 * (mountlib/template.c, sd_template_check...): a weight that is not positive refused with its
 * reason, a damping of 15 (1500 % of critical) warned of, a heavy cabinet that starts beyond
 * its mounts' stroke warned of after the run (the base CT curve's stroke, 2.5 in, is the
 * reference: the shipped part's), an acceleration column given where a velocity goes.
 */
#include "testutil.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "clirun.h"
#include "shock.h"
#include "testmodel.h"

#define TEMPLATE SIMPLE_SOURCE_DIR "/models/simple/simple.xmile"

static void test_constants(void **state)
{
    (void)state;
    sd_model *m = tm_load(TEMPLATE);
    sd_sim_options o;
    sd_sim_options_default(&o);
    sd_diags *d = sd_diags_new();
    sd_sim *s = sd_sim_new(m, &o, d);
    assert_non_null(s);
    assert_int_equal(sd_template_check(m, s, "t.xmile", d), SD_OK);
    assert_int_equal(sd_diags_count(d), 0); /* the shipped values are sensible */

    assert_int_equal(sd_sim_set(s, "cabinet weight", -350, d), SD_OK);
    assert_int_equal(sd_template_check(m, s, "t.xmile", d), SD_EMODEL);
    assert_int_equal(sd_diags_count(d), 1);
    assert_string_equal(sd_diags_message(d, 0),
                        "t.xmile: error: cabinet weight = -350 lbf: a weight must be positive");
    sd_diags_free(d);

    d = sd_diags_new();
    sd_sim_reset(s);
    assert_int_equal(sd_sim_set(s, "percent Cr[base, ct]", 15, d), SD_OK);
    assert_int_equal(sd_template_check(m, s, "t.xmile", d), SD_OK);
    assert_int_equal(sd_diags_count(d), 1);
    assert_int_equal(sd_diags_errors(d), 0);
    assert_string_equal(sd_diags_message(d, 0),
                        "t.xmile: warning: percent Cr[base,ct] = 15 is 1500 % of critical "
                        "damping: percent Cr is a fraction of critical (0.15 for 15 %); "
                        "isolators are damped about 0.05 to 0.3");
    sd_diags_free(d);
    sd_sim_free(s);

    /* another model: nothing applies */
    static const char other[] =
        "<?xml version=\"1.0\" encoding=\"utf-8\"?>\n"
        "<xmile version=\"1.0\" xmlns=\"http://docs.oasis-open.org/xmile/ns/XMILE/v1.0\">\n"
        "<header><name>m</name></header>\n"
        "<sim_specs><start>0</start><stop>1</stop><dt>0.5</dt></sim_specs>\n"
        "<model><variables><aux name=\"cabinet weight\"><eqn>-1</eqn></aux></variables>"
        "</model></xmile>\n";
    sd_model *m2 = tm_load_buffer(other, sizeof other - 1, "m.xmile");
    d = sd_diags_new();
    s = sd_sim_new(m2, &o, d);
    assert_int_equal(sd_template_check(m2, s, "m.xmile", d), SD_OK);
    assert_int_equal(sd_diags_count(d), 0);
    sd_diags_free(d);
    sd_sim_free(s);
    sd_model_free(m2);
    sd_model_free(m);
}

static void test_inputs(void **state)
{
    (void)state;
    sd_diags *d = sd_diags_new();
    assert_int_equal(sd_template_check_input("input vz", "velocity [in/s]", "f.csv", d), 0);
    assert_int_equal(sd_template_check_input("input vz", "vz (in/s)", "f.csv", d), 0);
    assert_int_equal(sd_template_check_input("input wz", "accel [g]", "f.csv", d), 0);
    assert_int_equal(sd_template_check_input("input vz", "", "f.csv", d), 0);
    assert_int_equal(sd_diags_count(d), 0);
    assert_int_equal(sd_template_check_input("Input_VY", "a (in/s^2)", "f.csv", d), 1);
    assert_int_equal(sd_template_check_input("input vx", "X [G]", "f.csv", d), 1);
    assert_int_equal(sd_template_check_input("input vz", "Acceleration", "f.csv", d), 1);
    assert_int_equal(sd_diags_count(d), 3);
    assert_int_equal(sd_diags_errors(d), 0);
    assert_string_equal(sd_diags_message(d, 2),
                        "f.csv:1: warning: input vz takes a foundation velocity (in/s), and the "
                        "column 'Acceleration' looks like an acceleration: make a velocity record "
                        "from it with simple input import f.csv --column 'Acceleration' --units "
                        "g|in/s2 -o velocity.csv");
    sd_diags_free(d);
}

/* The number of times needle occurs in text. */
static int occurrences(const char *text, const char *needle)
{
    int n = 0;
    for (const char *p = text; (p = strstr(p, needle)); p += strlen(needle))
        n++;
    return n;
}

static void test_command_line(void **state)
{
    (void)state;
    cr_run *r = cr_new("template-checks");
    assert_non_null(r);
    const char *b = cr_binary(), *out = cr_path(r, "o.csv", 0);
    /* 5000 lbf on the base mounts: 1250 lbf each on the shipped base CT curve, whose points
     * (2.5 in, 732.205 lbf) and (2.6 in, 3487.9 lbf) put it at 2.5 + 0.1 * 517.795 / 2755.695
     * = 2.519 in, past the 2.5 in stroke, for the mounts nearest the CG */
    CR_DO(r, b, "run", TEMPLATE, "--stop", "0.002", "--set", "cabinet weight=5000", "-o", out,
          "--vars", "cg acceleration");
    cr_expect(r, 0, NULL);
    assert_int_equal(occurrences(r->err, "in at rest, beyond the 2.5 in compression stroke of "
                                         "its type (stroke compression[base])"),
                     4);
    assert_non_null(strstr(r->err, "warning: mount deflection[m1,ct] = 2.519 in at rest"));
    CR_DO(r, b, "run", TEMPLATE, "--stop", "0.002", "-o", out, "--vars", "cg acceleration");
    cr_expect(r, 0, "");
    CR_DO(r, b, "run", TEMPLATE, "--stop", "0.002", "--set", "cabinet weight=-350", "-o", out);
    cr_expect(r, 2, TEMPLATE ": error: cabinet weight = -350 lbf: a weight must be positive\n");
    const char *rec = cr_path(r, "a.csv", 1);
    cr_put(rec, "time,accel [g]\n0,0\n0.001,1\n0.002,0\n");
    char gf[700];
    snprintf(gf, sizeof gf, "input vz=%s", rec);
    CR_DO(r, b, "modes", TEMPLATE, "--gf", gf);
    cr_expect(r, 0, NULL);
    assert_non_null(strstr(r->err, "warning: input vz takes a foundation velocity (in/s), and "
                                   "the column 'accel [g]' looks like an acceleration"));
    assert_int_equal(cr_free(r), 0);
}

/* --input RECORD: its columns into the inputs it names, the others held at 0: the same run, to
 * the bit, as the same points given one by one with --gf (the engine's other reader). */
static void test_input_record(void **state)
{
    (void)state;
    cr_run *r = cr_new("template-input");
    assert_non_null(r);
    const char *b = cr_binary();
    const char *rec = cr_path(r, "rec.csv", 0);
    cr_put(rec, "time,input vz,WX [rad/s]\ns,in/s,rad/s\n0,0,0\n0.002,120,0.5\n0.1,0,0\n");
    const char *vz = cr_path(r, "vz.csv", 1);
    cr_put(vz, "0,0\n0.002,120\n0.1,0\n");
    const char *wx = cr_path(r, "wx.csv", 2);
    cr_put(wx, "0,0\n0.002,0.5\n0.1,0\n");
    const char *zero = cr_path(r, "zero.csv", 3);
    cr_put(zero, "0,0\n0.1,0\n");
    char gf[6][700];
    const char *names[] = {"input vx", "input vy", "input vz", "input wx", "input wy", "input wz"};
    for (int k = 0; k < 6; k++)
        snprintf(gf[k], sizeof gf[k], "%s=%s", names[k], k == 2 ? vz : k == 3 ? wx : zero);
    char a[700], c[700];
    snprintf(a, sizeof a, "%s/a.csv", r->dir);
    snprintf(c, sizeof c, "%s/c.csv", r->dir);
    CR_DO(r, b, "run", TEMPLATE, "--stop", "0.03", "--input", rec, "-o", a, "-q", "--vars",
          "cg acceleration,angular acceleration");
    char want[900];
    snprintf(want, sizeof want,
             "%s: note: --input: input vx, input vy, input wy, input wz not in the record: held "
             "at 0\n",
             rec);
    cr_expect(r, 0, want);
    CR_DO(r, b, "run", TEMPLATE, "--stop", "0.03", "--gf", gf[0], "--gf", gf[1], "--gf", gf[2],
          "--gf", gf[3], "--gf", gf[4], "--gf", gf[5], "-o", c, "-q", "--vars",
          "cg acceleration,angular acceleration");
    cr_expect(r, 0, "");
    char *ta = cr_slurp(a), *tc = cr_slurp(c);
    assert_non_null(ta);
    assert_non_null(tc);
    assert_string_equal(ta, tc);
    free(ta);
    free(tc);

    cr_put(rec, "time,vz,vq\n0,0,0\n1,1,1\n");
    CR_DO(r, b, "run", TEMPLATE, "--input", rec, "-o", a);
    snprintf(want, sizeof want,
             "%s:1: error: --input: column 'vq' is none of vx, vy, vz, wx, wy, wz; did you mean "
             "'vx'?\n",
             rec);
    cr_expect(r, 2, want);
    cr_put(rec, "time,vz\ns,g\n0,0\n0.001,1\n");
    CR_DO(r, b, "run", TEMPLATE, "--input", rec, "--stop", "0.001", "-o", a, "-q");
    cr_expect(r, 0, NULL);
    assert_non_null(strstr(r->err, "warning: input vz takes a foundation velocity (in/s), and the "
                                   "column 'vz [g]' looks like an acceleration"));
    assert_int_equal(cr_free(r), 0);
}

/* The second row's cell of column col (0 first) of a CSV text: the run's first values. */
static double first_value(const char *text, int col)
{
    const char *p = strchr(text, '\n');
    assert_non_null(p);
    p++;
    for (int c = 0; c < col; c++) {
        p = strchr(p, ',');
        assert_non_null(p);
        p++;
    }
    return strtod(p, NULL);
}

/* The inertia: a uniform box of the cabinet's weight and envelope unless Ix, Iy, Iz are given,
 * and the summary says which. */
static void test_inertia(void **state)
{
    (void)state;
    cr_run *r = cr_new("template-inertia");
    assert_non_null(r);
    const char *b = cr_binary();
    char out[700];
    snprintf(out, sizeof out, "%s/i.csv", r->dir);
    const double g = 386.0886, m = 700 / g;
    CR_DO(r, b, "run", TEMPLATE, "--stop", "0.001", "--set", "cabinet weight=700", "--set",
          "Iy=500", "-o", out, "--vars",
          "inertia[x, x],inertia[y, y],inertia[z, z],inertia from box");
    cr_expect(r, 0, "");
    char *text = cr_slurp(out);
    assert_non_null(text);
    assert_close_rel(first_value(text, 1), m * (34.0 * 34 + 60.0 * 60) / 12, 1e-14);
    assert_close(first_value(text, 2), 500, 0);
    assert_close_rel(first_value(text, 3), m * (24.0 * 24 + 34.0 * 34) / 12, 1e-14);
    assert_close(first_value(text, 4), 1, 0);
    assert_close(first_value(text, 5), 0, 0);
    free(text);
    char want[300];
    snprintf(want, sizeof want,
             "\nInertia about G (lbf in s^2): Ix %.6g (the box's), Iy 500 (provided), Iz %.6g "
             "(the box's)\n  the box: a uniform 24 x 34 x 60 in cabinet (cabinet width, depth, "
             "height) of its weight; set Ix, Iy, Iz above 0 to give your own\n",
             m * (34.0 * 34 + 60.0 * 60) / 12, m * (24.0 * 24 + 34.0 * 34) / 12);
    assert_non_null(strstr(r->out, want));
    assert_int_equal(cr_free(r), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_constants),
        cmocka_unit_test(test_inputs),
        cmocka_unit_test(test_command_line),
        cmocka_unit_test(test_input_record),
        cmocka_unit_test(test_inertia),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

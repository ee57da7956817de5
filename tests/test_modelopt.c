/* test_modelopt.c: the model options every subcommand that takes a MODEL shares
 * (tools/cli/modelopt.c): --gf in simple modes against the same points written into the model
 * file, --set and --gf checked by simple check, --set as the base of every case of simple
 * batch and every run of simple sensitivity (the decay model's exact solution the reference).
 */
#include "testutil.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "clirun.h"

#define TEMPLATE SIMPLE_SOURCE_DIR "/models/simple/simple.xmile"
#define DECAY SIMPLE_SOURCE_DIR "/models/examples/decay.xmile"

/* The text after the first line (the line that names the model file). */
static const char *after_first_line(const char *text)
{
    const char *nl = strchr(text, '\n');
    return nl ? nl + 1 : text;
}

/* The value of row `row`'s column `col` (0 first) of a CSV text with a header. */
static double csv_cell(const char *text, int row, int col)
{
    const char *p = text;
    for (int r = 0; r <= row && p; r++)
        p = strchr(p, '\n'), p = p ? p + 1 : NULL;
    assert_non_null(p);
    for (int c = 0; c < col; c++) {
        p = strchr(p, ',');
        assert_non_null(p);
        p++;
    }
    return strtod(p, NULL);
}

static void test_modes_gf(void **state)
{
    (void)state;
    cr_run *r = cr_new("modelopt-modes");
    assert_non_null(r);
    const char *b = cr_binary();
    /* the template with a linear base CT curve written into the file itself */
    char *model = cr_slurp(TEMPLATE);
    assert_non_null(model);
    const char *old = "<xpts>-2.175,-1.975,-1.875,-1.40625,-0.9375,-0.46875,0,0.3125,0.625,1.25,"
                      "1.875,2.5,2.6,2.8</xpts>\n                        <ypts>-9505.83,-3994.43,"
                      "-1238.73,-850.745,-514.959,-231.378,0,131.185,251.038,456.752,617.141,"
                      "732.205,3487.9,8999.3</ypts>";
    char *at = strstr(model, old);
    assert_non_null(at); /* the base CT curve as the template ships it */
    const char *lin = "<xpts>-3,0,3</xpts><ypts>-3000,0,3000</ypts>";
    size_t n = strlen(model), head = (size_t)(at - model);
    char *edited = malloc(n + strlen(lin) + 1);
    assert_non_null(edited);
    memcpy(edited, model, head);
    strcpy(edited + head, lin);
    strcat(edited, at + strlen(old));
    const char *edited_path = cr_path(r, "linear.xmile", 0);
    cr_put(edited_path, edited);
    free(edited);
    free(model);
    const char *curve = cr_path(r, "linear.csv", 1);
    cr_put(curve, "deflection,force\n-3,-3000\n0,0\n3,3000\n");

    CR_DO(r, b, "modes", edited_path);
    cr_expect(r, 0, "");
    char *want = strdup(after_first_line(r->out));
    char gf[700];
    snprintf(gf, sizeof gf, "LD curve[base, ct]=%s", curve);
    CR_DO(r, b, "modes", TEMPLATE, "--gf", gf);
    cr_expect(r, 0, "");
    assert_string_equal(after_first_line(r->out), want);
    /* and the curve made a difference: the template's own modes are other numbers */
    CR_DO(r, b, "modes", TEMPLATE);
    cr_expect(r, 0, "");
    assert_string_not_equal(after_first_line(r->out), want);
    free(want);
    assert_int_equal(cr_free(r), 0);
}

static void test_check(void **state)
{
    (void)state;
    cr_run *r = cr_new("modelopt-check");
    assert_non_null(r);
    const char *b = cr_binary();
    CR_DO(r, b, "check", TEMPLATE, "--set", "cabinet wieght=400");
    cr_expect(r, 2, TEMPLATE ": error: --set: unknown variable 'cabinet wieght'; did you mean "
                             "'cabinet weight'?\n");
    CR_DO(r, b, "check", TEMPLATE, "--set", "cabinet weight=400");
    cr_expect(r, 0, "");
    assert_non_null(strstr(r->out, TEMPLATE ": ok, "));
    const char *curve = cr_path(r, "c.csv", 0);
    cr_put(curve, "0,0\n1,10\n");
    char gf[700];
    snprintf(gf, sizeof gf, "input wz2=%s", curve);
    CR_DO(r, b, "check", TEMPLATE, "--gf", gf);
    cr_expect(r, 2, "simple: error: --gf: 'input wz2' is not a graphical function of " TEMPLATE
                    "; did you mean 'input wz'?\n");
    CR_DO(r, b, "check", "--set", "a=1");
    cr_expect(r, 2, "simple: error: check: no model given (see simple check --help)\n");
    assert_int_equal(cr_free(r), 0);
}

/* decay.xmile: Amount(t) = Initial Amount * exp(-t / Lifetime), run to 20. */
static void test_studies_set(void **state)
{
    (void)state;
    cr_run *r = cr_new("modelopt-studies");
    assert_non_null(r);
    const char *b = cr_binary();
    const char *cases = cr_path(r, "cases.csv", 0);
    cr_put(cases, "case,Lifetime\nbase,\nfast,2\n");
    const char *dir = cr_path(r, "batch", 1);
    CR_DO(r, b, "batch", DECAY, "--cases", cases, "-o", dir, "--jobs", "2", "--set",
          "Initial Amount=50");
    cr_expect(r, 0, "");
    char path[600];
    snprintf(path, sizeof path, "%s/summary.csv", dir);
    char *text = cr_slurp(path);
    assert_non_null(text);
    /* columns: case, max/min of Amount, Decay, Initial Amount, Lifetime, Exact Amount */
    assert_close(csv_cell(text, 0, 1), 50, 1e-12);   /* base: max(Amount) */
    assert_close(csv_cell(text, 0, 5), 50, 1e-12);   /* max(Initial Amount) */
    assert_close(csv_cell(text, 0, 10), 50 * exp(-20.0 / 5), 1e-9); /* min(Exact Amount) */
    assert_close(csv_cell(text, 1, 10), 50 * exp(-20.0 / 2), 1e-9);
    free(text);

    const char *control = cr_path(r, "l.vsc", 2);
    cr_put(control, "6,U,1,,0\nLifetime=RANDOM_UNIFORM(4,6)\n");
    dir = cr_path(r, "sens", 1);
    CR_DO(r, b, "sensitivity", DECAY, "--control", control, "-o", dir, "--jobs", "2", "--set",
          "Initial Amount=50");
    cr_expect(r, 0, "");
    snprintf(path, sizeof path, "%s/stats.csv", dir);
    text = cr_slurp(path);
    assert_non_null(text);
    assert_close(csv_cell(text, 0, 1), 50, 1e-12); /* mean(Amount) at time 0 */
    assert_close(csv_cell(text, 0, 2), 0, 1e-12);  /* sd(Amount) at time 0 */
    free(text);
    CR_DO(r, b, "sensitivity", DECAY, "--control", control, "-o", dir, "--set",
          "Initial Amout=50");
    cr_expect(r, 2, NULL);
    assert_non_null(strstr(r->err, "unknown variable 'Initial Amout'; did you mean 'Initial "
                                   "Amount'?"));
    /* simple synthesize reads the same table: a --gf that is no graphical function is said */
    const char *curve = cr_path(r, "c.csv", 2);
    cr_put(curve, "0,0\n1,1\n");
    char gf[700];
    snprintf(gf, sizeof gf, "input wz2=%s", curve);
    CR_DO(r, b, "synthesize", TEMPLATE, "--payoff",
          SIMPLE_SOURCE_DIR "/models/examples/calibration.vpd", "--gf", gf, "-o",
          cr_path(r, "syn.csv", 0));
    cr_expect(r, 2, "simple: error: --gf: 'input wz2' is not a graphical function of " TEMPLATE
                    "; did you mean 'input wz'?\n");
    assert_int_equal(cr_free(r), 0);
}

/* simple design takes --gf too: on a linear base CT curve of 1000 lbf/in, each base mount's
 * CT deflection at rest is its CT load / 1000; --input, which the design analysis would not
 * use, is refused. */
static void test_design_gf(void **state)
{
    (void)state;
    cr_run *r = cr_new("modelopt-design");
    assert_non_null(r);
    const char *b = cr_binary();
    const char *curve = cr_path(r, "linear.csv", 0);
    cr_put(curve, "deflection,force\n-3,-3000\n0,0\n3,3000\n");
    char gf[700];
    snprintf(gf, sizeof gf, "LD curve[base, ct]=%s", curve);
    CR_DO(r, b, "design", TEMPLATE, "--gf", gf);
    cr_expect(r, 0, NULL);
    const char *m1 = strstr(r->out, "\nm1 ");
    assert_non_null(m1);
    char type[32], part[32];
    double roll, shear, ct, defl;
    assert_int_equal(sscanf(m1, " m1 %31s %31s %lf %lf %lf %lf in", type, part, &roll, &shear,
                            &ct, &defl),
                     6);
    assert_string_equal(type, "base");
    assert_close(defl, ct / 1000, 1e-4); /* both printed to 4 digits */
    const char *rec = cr_path(r, "rec.csv", 1);
    cr_put(rec, "time,vz\n0,0\n1,1\n");
    CR_DO(r, b, "design", TEMPLATE, "--input", rec);
    cr_expect(r, 2, "simple: error: design: --input changes nothing the design analysis computes "
                    "(the static state, the modes, a velocity step's sway): give it to simple "
                    "run\n");
    assert_int_equal(cr_free(r), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_modes_gf),
        cmocka_unit_test(test_check),
        cmocka_unit_test(test_studies_set),
        cmocka_unit_test(test_design_gf),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

/* test_suggest.c: "did you mean" (engine/suggest.c) and what the engine says of a name it does
 * not find: the edit distance on canonical names with a swap as one edit, the limits of a slip,
 * the messages of sd_model_unknown, --set, --gf and a table's columns on the SIMPLE template
 * and small models, text after a subscript's ']', and the method names a model or --method may
 * give.
 */
#include "testutil.h"

#include <stdlib.h>
#include <string.h>

#include "clirun.h"
#include "simple.h"
#include "testmodel.h"

#define TEMPLATE SIMPLE_SOURCE_DIR "/models/simple/simple.xmile"

static void test_distance(void **state)
{
    (void)state;
    assert_int_equal(sd_name_distance("cabinet wieght", "cabinet weight"), 1); /* a swap */
    assert_int_equal(sd_name_distance("Cabinet_Weight", "cabinet  weight"), 0);
    assert_int_equal(sd_name_distance("kitten", "sitting"), 3);
    assert_int_equal(sd_name_distance("", "abc"), 3);
    assert_int_equal(sd_name_distance("ab", "ba"), 1);
    assert_int_equal(sd_name_distance("ca", "abc"), 3); /* OSA: no edit of a swapped pair */
}

static void test_suggest(void **state)
{
    (void)state;
    const char *commands[] = {"run", "check", "info", "modes", "srs", "summary"};
    assert_string_equal(sd_suggest("rnu", commands, 6), "run");
    assert_string_equal(sd_suggest("chekc", commands, 6), "check");
    assert_string_equal(sd_suggest("sumary", commands, 6), "summary");
    assert_null(sd_suggest("frobnicate", commands, 6));
    assert_null(sd_suggest("xyz", commands, 6)); /* two edits from srs: too many for 3 letters */
    assert_null(sd_suggest("run", commands, 0));
    /* a one-letter name changed whole is another name */
    const char *cols[] = {"time", "x", "y"};
    assert_null(sd_suggest("z", cols, 3));
    assert_string_equal(sd_suggest("tiem", cols, 3), "time");
    /* the first of equally near candidates */
    const char *opts[] = {"--stop", "--start", "--step"};
    assert_string_equal(sd_suggest("--stpo", opts, 3), "--stop");
    assert_string_equal(sd_suggest("--ste", opts, 3), "--step");
    /* a long name allows three slips, not four */
    const char *vars[] = {"point relative displacement"};
    assert_string_equal(sd_suggest("pont relativ displacment", vars, 1),
                        "point relative displacement");
    assert_null(sd_suggest("pnt reltiv displcmnt", vars, 1));
}

static void test_canonical_tail(void **state)
{
    (void)state;
    char a[128], b[128];
    assert_string_equal(sd_canonical_name("Mount Position[M1, X]", a, sizeof a),
                        "mount_position[m1,x]");
    assert_string_equal(sd_canonical_name("mount position[m1,x]  ", b, sizeof b),
                        "mount_position[m1,x]");
    assert_string_not_equal(sd_canonical_name("mount position[m1,x]junk", b, sizeof b), a);
    assert_string_not_equal(sd_canonical_name("mount position[m1,x]]", b, sizeof b), a);
}

/* The one diagnostic of d, which must be the only one. */
static void assert_message(sd_diags *d, const char *want)
{
    assert_int_equal(sd_diags_count(d), 1);
    assert_string_equal(sd_diags_message(d, 0), want);
}

static void test_template_names(void **state)
{
    (void)state;
    sd_model *m = tm_load(TEMPLATE);
    char why[1200];
    assert_string_equal(sd_model_unknown(m, "cabinet wieght", why, sizeof why),
                        "unknown variable 'cabinet wieght'; did you mean 'cabinet weight'?");
    assert_string_equal(sd_model_unknown(m, "cg accelration[z]", why, sizeof why),
                        "unknown variable 'cg accelration[z]'; did you mean "
                        "'cg acceleration[z]'?");
    assert_string_equal(sd_model_unknown(m, "mount position[m1,q]", why, sizeof why),
                        "'mount position' has no element [m1,q]; did you mean "
                        "'mount position[m1,x]'?");
    assert_string_equal(sd_model_unknown(m, "mount position[m1,x]junk", why, sizeof why),
                        "'mount position[m1,x]junk': nothing may follow the ']' of a "
                        "subscript ('junk')");
    assert_string_equal(sd_model_unknown(m, "cabinet weight[x]", why, sizeof why),
                        "'cabinet weight[x]' is not an array: 'cabinet weight' names it");
    assert_string_equal(sd_model_unknown(m, "flux capacitor", why, sizeof why),
                        "unknown variable 'flux capacitor'");
    int count;
    assert_int_equal(sd_model_find_columns(m, "mount position[m1,x]junk", &count), -1);
    assert_true(sd_model_find_columns(m, "mount position[m1, x] ", &count) >= 0);

    sd_sim_options o;
    sd_sim_options_default(&o);
    sd_diags *d = sd_diags_new();
    sd_sim *s = sd_sim_new(m, &o, d);
    assert_non_null(s);
    assert_int_equal(sd_sim_set(s, "cabinet wieght", 400, d), SD_EMODEL);
    assert_message(d, TEMPLATE ": error: --set: unknown variable 'cabinet wieght'; did you mean "
                              "'cabinet weight'?");
    sd_diags_free(d);
    d = sd_diags_new();
    assert_int_equal(sd_sim_set(s, "mount position[m1,x]junk", 9, d), SD_EMODEL);
    assert_message(d, TEMPLATE ": error: --set: 'mount position[m1,x]junk': nothing may follow "
                              "the ']' of a subscript ('junk')");
    sd_diags_free(d);
    sd_sim_free(s);

    double x[] = {0, 1}, y[] = {0, 0};
    d = sd_diags_new();
    assert_int_equal(sd_model_replace_gf(m, "input wz2", x, y, 2, d), SD_EMODEL);
    assert_message(d, "simple: error: --gf: 'input wz2' is not a graphical function of " TEMPLATE
                      "; did you mean 'input wz'?");
    sd_diags_free(d);
    d = sd_diags_new();
    assert_int_equal(sd_model_replace_gf(m, "LD curve[base, ct]x", x, y, 2, d), SD_EMODEL);
    assert_message(d, "simple: error: --gf: 'LD curve[base, ct]x' names no element of "
                      "'LD curve'");
    sd_diags_free(d);
    d = sd_diags_new();
    assert_int_equal(sd_model_replace_gf(m, "LD curve[base, ct]", x, y, 2, d), SD_OK);
    assert_int_equal(sd_diags_count(d), 0);
    sd_diags_free(d);
    sd_model_free(m);
}

static void test_columns(void **state)
{
    (void)state;
    cr_run *r = cr_new("suggest");
    assert_non_null(r);
    const char *path = cr_path(r, "rec.csv", 0);
    cr_put(path, "time,acceleration [g],velocity [in/s]\n0,0,0\n0.001,1,0.2\n");
    sd_diags *d = sd_diags_new();
    sd_csv *t = sd_csv_read(path, d);
    assert_non_null(t);
    assert_int_equal(sd_csv_column(t, "Acceleration  [G]", path, d), 1);
    assert_int_equal(sd_csv_column(t, "acceleraton [g]", path, d), -1);
    char want[700];
    snprintf(want, sizeof want,
             "%s:1: error: no column 'acceleraton [g]'; did you mean 'acceleration [g]'?", path);
    assert_message(d, want);
    sd_diags_free(d);
    d = sd_diags_new();
    assert_int_equal(sd_csv_column(t, "force", path, d), -1);
    snprintf(want, sizeof want,
             "%s:1: error: no column 'force' (the columns are 'time', 'acceleration [g]', "
             "'velocity [in/s]')",
             path);
    assert_message(d, want);
    sd_diags_free(d);
    sd_csv_free(t);
    assert_int_equal(cr_free(r), 0);
}

static void test_methods(void **state)
{
    (void)state;
    assert_int_equal(sd_method_parse("rk4"), SD_RK4);
    assert_int_equal(sd_method_parse("RK4"), SD_RK4);
    assert_int_equal(sd_method_parse("Euler"), SD_EULER);
    assert_int_equal(sd_method_parse("RK2_Heun"), SD_RK2_HEUN);
    assert_int_equal(sd_method_parse("CVODE Adams"), SD_CVODE_ADAMS);
    assert_int_equal(sd_method_parse("Gear"), SD_CVODE);
    assert_int_equal(sd_method_parse("RK4 Auto"), SD_RK45);
    assert_int_equal(sd_method_parse("rk4auto"), SD_RK45);
    assert_int_equal(sd_method_parse("heun"), -1);
    assert_int_equal(sd_method_parse(""), -1);
    /* and a model's method, read by the same function */
    static const char model[] =
        "<?xml version=\"1.0\" encoding=\"utf-8\"?>\n"
        "<xmile version=\"1.0\" xmlns=\"http://docs.oasis-open.org/xmile/ns/XMILE/v1.0\">\n"
        "<header><name>m</name></header>\n"
        "<sim_specs method=\"RK2_Heun\"><start>0</start><stop>1</stop><dt>0.5</dt></sim_specs>\n"
        "<model><variables><aux name=\"a\"><eqn>1</eqn></aux></variables></model></xmile>\n";
    sd_model *m = tm_load_buffer(model, sizeof model - 1, "m.xmile");
    sd_specs sp;
    sd_model_specs(m, &sp);
    assert_int_equal(sp.method, SD_RK2_HEUN);
    sd_model_free(m);
}

/* The command line's slips, as a user meets them: a subcommand's or an option's name, a
 * variable of --set and --vars, text after a ']', an option given twice, --method in the
 * model's spellings, --version. */
static void test_command_line(void **state)
{
    (void)state;
    cr_run *r = cr_new("suggest-cli");
    assert_non_null(r);
    const char *b = cr_binary();
    CR_DO(r, b, "rnu", TEMPLATE);
    cr_expect(r, 2, NULL);
    assert_non_null(strstr(r->err, "simple: error: unknown command 'rnu'; did you mean 'run'?\n"));
    CR_DO(r, b, "run", TEMPLATE, "--stpo", "1");
    cr_expect(r, 2, "simple: error: run: unknown option '--stpo'; did you mean '--stop'? (see "
                    "simple run --help)\n");
    CR_DO(r, b, "run", TEMPLATE, "--set", "cabinet wieght=400");
    cr_expect(r, 2, TEMPLATE ": error: --set: unknown variable 'cabinet wieght'; did you mean "
                             "'cabinet weight'?\n");
    CR_DO(r, b, "run", TEMPLATE, "--vars", "cg acceleraton[z]");
    cr_expect(r, 2, "simple: error: run: --vars: unknown variable 'cg acceleraton[z]'; did you "
                    "mean 'cg acceleration[z]'?\n");
    CR_DO(r, b, "run", TEMPLATE, "--vars", "cg acceleration[z]x");
    cr_expect(r, 2, "simple: error: run: --vars: 'cg acceleration[z]x': nothing may follow the "
                    "']' of a subscript ('x')\n");
    CR_DO(r, b, "run", TEMPLATE, "--stop", "0.01", "--stop", "0.02");
    cr_expect(r, 2, "simple: error: run: --stop given twice ('0.01', then '0.02'); it takes one "
                    "value\n");

#ifdef SIMPLE_SHOCK
    const char *rec = cr_path(r, "rec.csv", 0);
    cr_put(rec, "time,acc[x]\n0,0\n0.001,1\n0.002,0\n0.003,0\n");
    CR_DO(r, b, "srs", rec, "--column", "acc[x]", "--column", "time");
    cr_expect(r, 2, "simple: error: srs: --column given twice ('acc[x]', then 'time'); it takes "
                    "one value\n");
    CR_DO(r, b, "srs", rec, "--column", "acc[x] junk");
    char want[700];
    snprintf(want, sizeof want,
             "%s:1: error: no column 'acc[x] junk': nothing may follow the ']' of a subscript "
             "('junk')\n",
             rec);
    cr_expect(r, 2, want);
    CR_DO(r, b, "srs", rec, "--column", "ac[x]");
    snprintf(want, sizeof want, "%s:1: error: no column 'ac[x]'; did you mean 'acc[x]'?\n", rec);
    cr_expect(r, 2, want);
#endif

    const char *out = cr_path(r, "out.csv", 1);
    CR_DO(r, b, "run", TEMPLATE, "--method", "RK4", "--stop", "0.002", "-o", out, "--vars",
          "cabinet weight");
    cr_expect(r, 0, "");
    assert_non_null(strstr(r->out, "(rk4)"));
    CR_DO(r, b, "run", TEMPLATE, "--method", "Gear", "--stop", "0.002", "-o", out, "--vars",
          "cabinet weight");
    cr_expect(r, 0, "");
    assert_non_null(strstr(r->out, "(cvode)"));
    CR_DO(r, b, "run", TEMPLATE, "--method", "heun");
    cr_expect(r, 2, "simple: error: run: unknown method 'heun' (euler, rk2, rk2-heun, rk4, "
                    "rk45, cvode, cvode-adams)\n");
    const char *none[] = {"--version", NULL};
    cr_do(r, b, NULL, none);
    cr_expect(r, 0, "");
    assert_string_equal(r->out, "simple " SIMPLE_VERSION "\n");
    assert_int_equal(cr_free(r), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_distance),       cmocka_unit_test(test_suggest),
        cmocka_unit_test(test_canonical_tail), cmocka_unit_test(test_template_names),
        cmocka_unit_test(test_columns),        cmocka_unit_test(test_methods),
        cmocka_unit_test(test_command_line),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

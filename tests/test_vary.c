/* test_vary.c: what a study (sensitivity, batch, calibration) asks of a simulation that it runs
 * again and again with other values: sd_sim_vary, sd_sim_set_gf, sd_sim_set_column,
 * sd_sim_reset, and the model queries sd_model_constant, sd_model_var_is_output and
 * sd_model_gf_points.
 *
 *   closure    a small model whose constant reaches the run through the initial values (a
 *              product fixed at the start, an INIT, a table looked up at it): native code
 *              with the constant declared varying is bit for bit the interpreter's for other
 *              values, and one compiled object serves them all
 *   template   the SIMPLE template with the sensitivity example's parameters and a mount's
 *              load-deflection curve declared varying: the same, on a fresh cache folder
 *   tables     sd_sim_set_gf changes one simulation's table, not the model's nor another
 *              simulation's; sd_sim_reset puts constants and tables back
 *   errors     what sd_sim_vary refuses, word for word
 *   queries    constants' model values, the template's outputs, a table's points
 */
#include "testutil.h"

#include <dirent.h>
#include <stdlib.h>
#include <string.h>

#include "clirun.h"
#include "rows.h"
#include "simple.h"
#include "testmodel.h"

#define VY_TEMPLATE SIMPLE_SOURCE_DIR "/models/simple/simple.xmile"

static const char VY_MODEL[] =
    "<xmile version=\"1.0\" xmlns=\"http://docs.oasis-open.org/xmile/ns/XMILE/v1.0\">\n"
    "<header><name>vary</name></header>\n"
    "<sim_specs><start>0</start><stop>2</stop><dt>0.01</dt></sim_specs>\n"
    "<model><variables>\n"
    "<aux name=\"k\"><eqn>2</eqn></aux>\n"
    "<aux name=\"gain\"><eqn>k * 3</eqn></aux>\n"
    "<aux name=\"first\"><eqn>INIT(k * TIME + 1)</eqn></aux>\n"
    "<aux name=\"shape\"><eqn>curve(k)</eqn></aux>\n"
    "<gf name=\"curve\"><xscale min=\"0\" max=\"4\"/><ypts>0,1,4,9,16</ypts></gf>\n"
    "<stock name=\"s\"><eqn>k</eqn><inflow>f</inflow></stock>\n"
    "<flow name=\"f\"><eqn>gain * first - s + shape + curve(TIME)</eqn></flow>\n"
    "<aux name=\"out\" access=\"output\"><eqn>s * 2</eqn></aux>\n"
    "</variables></model></xmile>\n";

/* ---- a fresh cache folder for a test, and the environment put back ---- */

typedef struct {
    char *saved[2]; /* SIMPLE_CACHE_DIR and SIMPLE_NATIVE before the test (malloc'd) or NULL */
    cr_run *dir;    /* the test's cache folder */
} vy_fixture;

static const char *const VY_VARS[2] = {"SIMPLE_CACHE_DIR", "SIMPLE_NATIVE"};

static int vy_setup(void **state)
{
    vy_fixture *fx = calloc(1, sizeof *fx);
    if (!fx)
        return -1;
    for (int i = 0; i < 2; i++) {
        const char *v = getenv(VY_VARS[i]);
        fx->saved[i] = v ? strdup(v) : NULL;
    }
    fx->dir = cr_new("vary-cache");
    if (!fx->dir || setenv("SIMPLE_CACHE_DIR", fx->dir->dir, 1) != 0)
        return -1;
    unsetenv("SIMPLE_NATIVE");
    *state = fx;
    return 0;
}

static int vy_teardown(void **state)
{
    vy_fixture *fx = *state;
    for (int i = 0; i < 2; i++) {
        if (fx->saved[i])
            setenv(VY_VARS[i], fx->saved[i], 1);
        else
            unsetenv(VY_VARS[i]);
        free(fx->saved[i]);
    }
    int rc = cr_free(fx->dir);
    free(fx);
    return rc;
}

/* How many files of the folder end in suffix. */
static int vy_count(const char *dir, const char *suffix)
{
    DIR *d = opendir(dir);
    assert_non_null(d);
    int n = 0;
    size_t k = strlen(suffix);
    for (struct dirent *e; (e = readdir(d));) {
        size_t len = strlen(e->d_name);
        n += len > k && strcmp(e->d_name + len - k, suffix) == 0;
    }
    closedir(d);
    return n;
}

/* ---- runs ---- */

typedef struct {
    const char *name; /* a constant */
    double value;     /* its value for the run */
} vy_set;

static sd_sim *vy_sim(const sd_model *m, int native, double stop)
{
    sd_diags *d = sd_diags_new();
    sd_sim_options o;
    sd_sim_options_default(&o);
    o.native = native;
    o.stop = stop;
    sd_sim *s = sd_sim_new(m, &o, d);
    if (!s)
        sd_diags_print(d, stderr);
    sd_diags_free(d);
    assert_non_null(s);
    return s;
}

static void vy_ok(int rc, sd_diags *d)
{
    if (rc != SD_OK)
        sd_diags_print(d, stderr);
    assert_int_equal(rc, SD_OK);
}

/* Sets the constants, and table `gf` (when not NULL) to the n points x, y, then runs into
 * *out (emptied first). */
static void vy_run(sd_sim *s, const vy_set *sets, int nsets, const char *gf, const double *x,
                   const double *y, int n, tr_flat *out)
{
    sd_diags *d = sd_diags_new();
    sd_sim_reset(s);
    for (int i = 0; i < nsets; i++)
        vy_ok(sd_sim_set(s, sets[i].name, sets[i].value, d), d);
    if (gf)
        vy_ok(sd_sim_set_gf(s, gf, x, y, n, d), d);
    free(out->v);
    memset(out, 0, sizeof *out);
    vy_ok(sd_sim_run(s, tr_keep_flat, out, d), d);
    sd_diags_free(d);
}

/* The native run of `nat` equals the interpreted run of `vm`, bit for bit, and was native. */
static void vy_same(sd_sim *nat, const tr_flat *a, const tr_flat *b, const char *label)
{
    const char *why;
    int used = sd_sim_native_used(nat, &why);
    if (!used)
        print_error("%s: no native code (%s)\n", label, why);
    assert_true(used);
    if (!tr_same_flat(a, b))
        print_error("%s: native code and the interpreter differ\n", label);
    assert_true(tr_same_flat(a, b));
}

static void test_closure(void **state)
{
    vy_fixture *fx = *state;
    sd_model *m = tm_load_buffer(VY_MODEL, sizeof VY_MODEL - 1, "vary.xmile");
    sd_sim *nat = vy_sim(m, SD_NATIVE_ON, NAN), *vm = vy_sim(m, SD_NATIVE_OFF, NAN);
    sd_diags *d = sd_diags_new();
    vy_ok(sd_sim_vary(nat, "k", d), d);
    vy_ok(sd_sim_vary(nat, "curve", d), d);
    static const double x[] = {0, 1, 5}, y1[] = {3, 2, 1}, y2[] = {-1, 0, 7};
    const struct {
        double k;         /* k's value */
        const double *y;  /* the table's new y (x above), or NULL: the model's */
    } cases[] = {{2, NULL}, {2.5, NULL}, {-1, y1}, {0.25, y2}, {2, NULL}};
    tr_flat a = {0}, b = {0}, first = {0};
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        vy_set set = {"k", cases[i].k};
        const char *gf = cases[i].y ? "curve" : NULL;
        vy_run(nat, &set, 1, gf, x, cases[i].y, 3, &a);
        vy_run(vm, &set, 1, gf, x, cases[i].y, 3, &b);
        char label[64];
        snprintf(label, sizeof label, "case %zu (k = %g)", i, cases[i].k);
        vy_same(nat, &a, &b, label);
        if (i == 0) {
            first.v = malloc(a.n * sizeof(double));
            assert_non_null(first.v);
            memcpy(first.v, a.v, a.n * sizeof(double));
            first.n = first.cap = a.n;
            first.ncols = a.ncols;
        } else if (i == 1) {
            assert_false(tr_same_flat(&a, &first)); /* k did reach the run */
        }
    }
    /* the last case is the first again, after tables and k changed in between */
    assert_true(tr_same_flat(&a, &first));
    /* one object served every case */
    assert_int_equal(vy_count(fx->dir->dir, ".so"), 1);
    assert_int_equal(vy_count(fx->dir->dir, ".c"), 0); /* the cache keeps no source */
    free(a.v);
    free(b.v);
    free(first.v);
    sd_diags_free(d);
    sd_sim_free(nat);
    sd_sim_free(vm);
    sd_model_free(m);
}

/* The parameters of models/examples/sosu.vsc, and the base mounts' CT curve. */
static const char *const VY_SOSU[] = {
    "mount scale factor[base, roll]", "mount scale factor[base, shear]",
    "mount scale factor[base, ct]",   "mount scale factor[sway, roll]",
    "mount scale factor[sway, shear]", "mount scale factor[sway, ct]",
    "percent Cr[base, roll]",         "percent Cr[base, shear]",
    "percent Cr[base, ct]",           "percent Cr[sway, roll]",
    "percent Cr[sway, shear]",        "percent Cr[sway, ct]",
    "cg offset[x]",                   "cg offset[y]",
    "cg offset[z]",                   "Ix",
    "Iy",                             "Iz",
    "Pxy",                            "Pxz",
    "Pyz",                            "cabinet weight",
    "cg ref[x]",                      "cg ref[y]",
    "cg ref[z]",                      "dsf rotation scale",
    "rotation input scale[y]",        "input scale[z]",
};
#define VY_NSOSU ((int)(sizeof VY_SOSU / sizeof VY_SOSU[0]))

static void test_template(void **state)
{
    vy_fixture *fx = *state;
    sd_model *m = tm_load(VY_TEMPLATE);
    sd_sim *nat = vy_sim(m, SD_NATIVE_ON, 0.05), *vm = vy_sim(m, SD_NATIVE_OFF, 0.05);
    sd_diags *d = sd_diags_new();
    for (int i = 0; i < VY_NSOSU; i++)
        vy_ok(sd_sim_vary(nat, VY_SOSU[i], d), d);
    vy_ok(sd_sim_vary(nat, "LD curve[base, ct]", d), d);
    const double *cx, *cy;
    int n = sd_model_gf_points(m, "LD curve[base, ct]", &cx, &cy);
    assert_true(n >= 2);
    double *y = malloc((size_t)n * sizeof *y);
    assert_non_null(y);
    vy_set sets[VY_NSOSU];
    tr_flat a = {0}, b = {0};
    for (int run = 0; run < 3; run++) {
        /* each parameter 1 + 0.1 run times its model value, or 0.1 run in for a zero one */
        for (int i = 0; i < VY_NSOSU; i++) {
            int count, col = sd_model_find_columns(m, VY_SOSU[i], &count);
            double base;
            assert_true(sd_model_constant(m, col, &base));
            sets[i].name = VY_SOSU[i];
            sets[i].value = base != 0 ? base * (1 + 0.1 * run) : 0.1 * run;
            /* the moments of inertia are 0 in the model (the box's): given, they must be a
             * cabinet's, not 0.1 */
            if (base == 0 && VY_SOSU[i][0] == 'I' && run > 0)
                sets[i].value = 300 * (1 + 0.1 * run);
        }
        for (int k = 0; k < n; k++)
            y[k] = cy[k] * (1 + 0.05 * run);
        vy_run(nat, sets, VY_NSOSU, "LD curve[base, ct]", cx, y, n, &a);
        vy_run(vm, sets, VY_NSOSU, "LD curve[base, ct]", cx, y, n, &b);
        char label[32];
        snprintf(label, sizeof label, "template run %d", run);
        vy_same(nat, &a, &b, label);
    }
    assert_int_equal(vy_count(fx->dir->dir, ".so"), 1);
    free(y);
    free(a.v);
    free(b.v);
    sd_diags_free(d);
    sd_sim_free(nat);
    sd_sim_free(vm);
    sd_model_free(m);
}

/* The value of column `name` in the last row of a run. */
static double vy_last(const sd_model *m, const tr_flat *f, const char *name)
{
    int col = sd_model_find_var(m, name);
    assert_true(col >= 0);
    size_t row = (size_t)f->ncols + 1;
    return f->v[f->n - row + 1 + (size_t)col];
}

static void test_tables(void **state)
{
    (void)state;
    sd_model *m = tm_load_buffer(VY_MODEL, sizeof VY_MODEL - 1, "vary.xmile");
    sd_sim *s1 = vy_sim(m, SD_NATIVE_OFF, NAN), *s2 = vy_sim(m, SD_NATIVE_OFF, NAN);
    sd_diags *d = sd_diags_new();
    static const double x[] = {0, 4}, y[] = {10, 10};
    tr_flat a = {0}, b = {0};
    /* shape = curve(k) = curve(2) = 4 in the model; 10 with the flat table */
    vy_ok(sd_sim_set_gf(s1, "curve", x, y, 2, d), d);
    free(a.v);
    memset(&a, 0, sizeof a);
    vy_ok(sd_sim_run(s1, tr_keep_flat, &a, d), d);
    vy_ok(sd_sim_run(s2, tr_keep_flat, &b, d), d);
    assert_close(vy_last(m, &a, "shape"), 10, 0);
    assert_close(vy_last(m, &b, "shape"), 4, 0);
    const double *px, *py;
    assert_int_equal(sd_model_gf_points(m, "curve", &px, &py), 5);
    assert_close(py[2], 4, 0);
    /* reset: the model's table and constants again */
    vy_ok(sd_sim_set(s1, "k", 3, d), d);
    sd_sim_reset(s1);
    free(a.v);
    memset(&a, 0, sizeof a);
    vy_ok(sd_sim_run(s1, tr_keep_flat, &a, d), d);
    assert_true(tr_same_flat(&a, &b));
    /* sd_sim_set_column sets what sd_sim_set sets */
    int col = sd_model_find_var(m, "k");
    assert_int_equal(sd_sim_set_column(s1, col, 3), SD_OK);
    assert_int_equal(sd_sim_set(s2, "k", 3, d), SD_OK);
    free(a.v);
    free(b.v);
    memset(&a, 0, sizeof a);
    memset(&b, 0, sizeof b);
    vy_ok(sd_sim_run(s1, tr_keep_flat, &a, d), d);
    vy_ok(sd_sim_run(s2, tr_keep_flat, &b, d), d);
    assert_true(tr_same_flat(&a, &b));
    assert_close(vy_last(m, &a, "gain"), 9, 0);
    assert_int_equal(sd_sim_set_column(s1, sd_model_find_var(m, "gain"), 1), SD_EMODEL);
    assert_int_equal(sd_sim_set_column(s1, -1, 1), SD_EMODEL);
    free(a.v);
    free(b.v);
    sd_diags_free(d);
    sd_sim_free(s1);
    sd_sim_free(s2);
    sd_model_free(m);
}

static void test_errors(void **state)
{
    (void)state;
    sd_model *m = tm_load_buffer(VY_MODEL, sizeof VY_MODEL - 1, "vary.xmile");
    sd_sim *s = vy_sim(m, SD_NATIVE_OFF, NAN);
    sd_diags *d = sd_diags_new();
    assert_int_equal(sd_sim_vary(s, "gain", d), SD_EMODEL);
    assert_int_equal(sd_sim_vary(s, "nothing", d), SD_EMODEL);
    static const double x[] = {1, 1}, y[] = {0, 0};
    assert_int_equal(sd_sim_set_gf(s, "curve", x, y, 2, d), SD_EMODEL);
    assert_int_equal(sd_sim_set_gf(s, "gain", x, y, 2, d), SD_EMODEL);
    assert_int_equal(sd_diags_count(d), 4);
    assert_string_equal(sd_diags_message(d, 0),
                        "vary.xmile:6:1: error: in 'gain': not a constant (its equation is "
                        "'k * 3'): only constants and graphical functions can change from run "
                        "to run");
    assert_string_equal(sd_diags_message(d, 1),
                        "vary.xmile: error: no constant or graphical function 'nothing' in the "
                        "model");
    assert_string_equal(sd_diags_message(d, 2),
                        "simple: error: x values of 'curve' must increase (point 2: 1 after 1)");
    assert_string_equal(sd_diags_message(d, 3),
                        "simple: error: 'gain' is not a graphical function of vary.xmile");
    sd_diags_free(d);
    sd_sim_free(s);
    sd_model_free(m);
}

static void test_queries(void **state)
{
    (void)state;
    sd_model *m = tm_load(VY_TEMPLATE);
    double v = 0;
    assert_true(sd_model_constant(m, sd_model_find_var(m, "cabinet weight"), &v));
    assert_close(v, 350, 0);
    assert_true(sd_model_constant(m, sd_model_find_var(m, "cg ref[z]"), &v));
    assert_close(v, 28, 0);
    assert_true(sd_model_constant(m, sd_model_find_var(m, "cg offset[y]"), &v));
    assert_close(v, 0, 0);
    assert_false(sd_model_constant(m, sd_model_find_var(m, "mass"), &v));
    assert_false(sd_model_constant(m, -1, &v));
    assert_true(sd_model_var_is_output(m, sd_model_find_var(m, "point acceleration[p7, z]")));
    assert_true(sd_model_var_is_output(m, sd_model_find_var(m, "excursion max[x]")));
    assert_false(sd_model_var_is_output(m, sd_model_find_var(m, "mass")));
    assert_false(sd_model_var_is_output(m, sd_model_find_var(m, "mount force[m1, ct]")));
    const double *x, *y;
    assert_int_equal(sd_model_gf_points(m, "cabinet weight", &x, &y), -1);
    assert_true(sd_model_gf_points(m, "LD curve[sway, roll]", &x, &y) >= 2);
    sd_model_free(m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(test_closure, vy_setup, vy_teardown),
        cmocka_unit_test_setup_teardown(test_template, vy_setup, vy_teardown),
        cmocka_unit_test(test_tables),
        cmocka_unit_test(test_errors),
        cmocka_unit_test(test_queries),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

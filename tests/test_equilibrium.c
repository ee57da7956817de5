/* test_equilibrium.c: the static-equilibrium solve (simple:solve, simple:steady). A mass on a
 * hardening spring under gravity must start at rest where k x + a x^3 = W, found here by
 * bisection independently of the engine; with no input it then stays there. */
#include "testutil.h"

#include <stdlib.h>
#include <string.h>

#include "simple.h"
#include "testmodel.h"

#define HEAD                                                                                   \
    "<xmile xmlns=\"http://docs.oasis-open.org/xmile/ns/XMILE/v1.0\" "                         \
    "xmlns:simple=\"urn:simple:xmile\" version=\"1.0\">\n"                                     \
    "<header><vendor>SIMPLE tests</vendor></header>\n"                                         \
    "<sim_specs><start>0</start><stop>2</stop><dt>0.001</dt></sim_specs>\n"

/* Deflection x (down positive) of a spring F = k x + a x^3 carrying W; velocity v. */
static const char spring[] = HEAD
    "<model><variables>\n"
    "<aux name=\"static deflection\" simple:solve=\"true\"><eqn>0</eqn></aux>\n"
    "<stock name=\"deflection\"><eqn>static_deflection</eqn><inflow>rate</inflow></stock>\n"
    "<flow name=\"rate\"><eqn>velocity</eqn></flow>\n"
    "<stock name=\"velocity\" simple:steady=\"true\"><eqn>0</eqn><inflow>accel</inflow></stock>\n"
    "<flow name=\"accel\"><eqn>(weight - k * deflection - a * deflection^3) / mass</eqn></flow>\n"
    "<aux name=\"weight\"><eqn>350</eqn></aux>\n"
    "<aux name=\"mass\"><eqn>weight / 386.0886</eqn></aux>\n"
    "<aux name=\"k\"><eqn>1200</eqn></aux>\n"
    "<aux name=\"a\"><eqn>900</eqn></aux>\n"
    "</variables></model></xmile>\n";

typedef struct {
    int col;      /* the column kept */
    double lo, hi;/* its smallest and largest values */
    double first; /* its first value */
    int rows;
} span;

static int keep_span(void *user, double time, const double *values, int n)
{
    (void)time;
    (void)n;
    span *s = user;
    double x = values[s->col];
    if (s->rows++ == 0)
        s->first = s->lo = s->hi = x;
    s->lo = fmin(s->lo, x);
    s->hi = fmax(s->hi, x);
    return 0;
}

/* k x + a x^3 = W by bisection. */
static double root(double k, double a, double w)
{
    double lo = 0, hi = w / k;
    for (int i = 0; i < 200; i++) {
        double mid = 0.5 * (lo + hi);
        if (k * mid + a * mid * mid * mid < w)
            lo = mid;
        else
            hi = mid;
    }
    return 0.5 * (lo + hi);
}

static void run_spring(const char *model, int method, double *first, double *lo, double *hi)
{
    sd_model *m = tm_load_buffer(model, strlen(model), "spring.xmile");
    sd_diags *d = sd_diags_new();
    sd_sim_options o;
    sd_sim_options_default(&o);
    o.method = method;
    sd_sim *s = sd_sim_new(m, &o, d);
    assert_non_null(s);
    span sp = {sd_model_find_var(m, "deflection"), 0, 0, 0, 0};
    int rc = sd_sim_run(s, keep_span, &sp, d);
    if (rc != SD_OK)
        sd_diags_print(d, stderr);
    assert_int_equal(rc, SD_OK);
    *first = sp.first;
    *lo = sp.lo;
    *hi = sp.hi;
    sd_sim_free(s);
    sd_model_free(m);
    sd_diags_free(d);
}

static void test_starts_at_rest(void **state)
{
    (void)state;
    double x = root(1200, 900, 350);
    const int methods[] = {SD_EULER, SD_RK2, SD_RK4, SD_CVODE};
    for (size_t i = 0; i < sizeof methods / sizeof methods[0]; i++) {
        double first, lo, hi;
        run_spring(spring, methods[i], &first, &lo, &hi);
        assert_close_rel(first, x, 1e-10);
        /* no input: it stays where it started (drift below 1e-6 in over 2 s) */
        assert_true(hi - lo < 1e-6);
    }
}

static void test_count_mismatch(void **state)
{
    (void)state;
    static const char bad[] = HEAD
        "<model><variables>\n"
        "<aux name=\"guess\" simple:solve=\"true\"><eqn>0</eqn></aux>\n"
        "<aux name=\"guess two\" simple:solve=\"true\"><eqn>0</eqn></aux>\n"
        "<stock name=\"v\" simple:steady=\"true\"><eqn>guess + guess_two</eqn>"
        "<inflow>f</inflow></stock>\n"
        "<flow name=\"f\"><eqn>1 - v</eqn></flow>\n"
        "</variables></model></xmile>\n";
    sd_diags *d = sd_diags_new();
    sd_model *m = NULL;
    assert_int_equal(sd_model_load_buffer(bad, strlen(bad), "bad.xmile", d, &m), SD_EMODEL);
    assert_int_equal(sd_diags_errors(d), 1);
    assert_string_equal(sd_diags_message(d, 0),
                        "bad.xmile: error: the equilibrium solve has 2 unknowns (simple:solve) "
                        "but 1 steady stock value (simple:steady): it needs as many of each");
    sd_diags_free(d);
}

static void test_no_solution(void **state)
{
    (void)state;
    /* v' = 1 + x^2 can never be zero */
    static const char none[] = HEAD
        "<model><variables>\n"
        "<aux name=\"x\" simple:solve=\"true\"><eqn>0</eqn></aux>\n"
        "<stock name=\"v\" simple:steady=\"true\"><eqn>0</eqn><inflow>f</inflow></stock>\n"
        "<flow name=\"f\"><eqn>1 + x^2</eqn></flow>\n"
        "</variables></model></xmile>\n";
    sd_diags *d = sd_diags_new();
    sd_model *m = NULL;
    assert_int_equal(sd_model_load_buffer(none, strlen(none), "none.xmile", d, &m), SD_OK);
    sd_sim *s = sd_sim_new(m, NULL, d);
    assert_int_equal(sd_sim_run(s, NULL, NULL, d), SD_ERUN);
    assert_non_null(strstr(sd_diags_message(d, 0), "static-equilibrium solve did not converge"));
    sd_sim_free(s);
    sd_model_free(m);
    sd_diags_free(d);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_starts_at_rest),
        cmocka_unit_test(test_count_mismatch),
        cmocka_unit_test(test_no_solution),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

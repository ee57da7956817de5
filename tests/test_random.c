/* test_random.c: the random blocks (RANDOM, UNIFORM, NORMAL, LOGNORMAL, EXPRND, POISSON)
 * through the public API, on small models written out here.
 *
 *   moments        100 000 draws of each, seeded and not: mean and variance within three
 *                  standard errors of the distribution's, the support respected, LOGNORMAL's
 *                  parameters those of the logarithm, no correlation between calls or steps
 *   streams        the unseeded stream is GSL's MT19937 seeded with --seed, the seeded one
 *                  SplitMix64 keyed by the seed, both recomputed here value by value
 *   reproducible   same seed, same rows (new simulation or the same one run again); another
 *                  seed, other rows
 *   seeded         a seeded call's numbers do not depend on the simulation's seed or method;
 *                  Runge-Kutta stages draw nothing, so every method sees the same numbers
 *   held           under RK4 a stock fed by NORMAL(...) grows each step by exactly what RK4
 *                  makes of the saved value held through the four stages; a stock initialised
 *                  from a random auxiliary starts at the first row's value; RK45 holds the
 *                  value over each save interval
 *   errors         a fifth NORMAL argument is refused at load, a negative sd fails the run
 *   threads        simulations of one model in parallel threads reproduce the serial rows
 */
#include "testutil.h"

#include <pthread.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_rng.h>

#include "rows.h"
#include "simple.h"
#include "testmodel.h"

/* ---- models and runs ---- */

/* An XMILE model around `variables` (start 0, stop 10, dt 1: runs override them). */
static sd_model *load_vars(const char *variables)
{
    static const char head[] =
        "<xmile xmlns=\"http://docs.oasis-open.org/xmile/ns/XMILE/v1.0\" version=\"1.0\">\n"
        "<header><vendor>SIMPLE tests</vendor></header>\n"
        "<sim_specs><start>0</start><stop>10</stop><dt>1</dt></sim_specs>\n"
        "<model><variables>\n";
    static const char tail[] = "</variables></model></xmile>\n";
    size_t len = strlen(head) + strlen(variables) + strlen(tail);
    char *text = malloc(len + 1);
    assert_non_null(text);
    strcpy(text, head);
    strcat(text, variables);
    strcat(text, tail);
    sd_model *m = tm_load_buffer(text, len, "random.xmile");
    free(text);
    return m;
}

/* Every saved row of a run: time, then the values. */
typedef tr_flat rows; /* tests/rows.c keeps the rows, without cmocka */

static size_t nrows(const rows *r) { return r->ncols ? r->n / (size_t)(1 + r->ncols) : 0; }
static double at(const rows *r, size_t k, int col) { return r->v[k * (size_t)(1 + r->ncols) + 1 + (size_t)col]; }
static double time_at(const rows *r, size_t k) { return r->v[k * (size_t)(1 + r->ncols)]; }

/* How a run is set up. */
typedef struct {
    int method;         /* an sd_method */
    unsigned long seed; /* --seed */
    double stop, dt;
    double saveper;     /* NaN: every dt */
} run_opts;

/* Runs s into r (emptied first); returns the run's status. No cmocka here: threads call it. */
static int run_sim(sd_sim *s, rows *r, sd_diags *d)
{
    r->n = 0;
    r->overflow = 0;
    return sd_sim_run(s, tr_keep_flat, r, d);
}

/* A new simulation of m under o, run once into r; returns the status (SD_EMODEL when the
 * simulation could not be made). Thread-safe. */
static int run_once(const sd_model *m, const run_opts *o, rows *r)
{
    sd_sim_options so;
    sd_sim_options_default(&so);
    so.method = o->method;
    so.seed = o->seed;
    so.stop = o->stop;
    so.dt = o->dt;
    so.saveper = o->saveper;
    sd_diags *d = sd_diags_new();
    sd_sim *s = d ? sd_sim_new(m, &so, d) : NULL;
    int rc = s ? run_sim(s, r, d) : SD_EMODEL;
    sd_sim_free(s);
    sd_diags_free(d);
    return rc;
}

/* run_once, asserting success. */
static void run_ok(const sd_model *m, const run_opts *o, rows *r)
{
    assert_int_equal(run_once(m, o, r), SD_OK);
    assert_false(r->overflow);
}

static int col_of(const sd_model *m, const char *name)
{
    int c = sd_model_find_var(m, name);
    if (c < 0)
        print_error("no variable '%s'\n", name);
    assert_true(c >= 0);
    return c;
}

/* ---- moments ---- */

enum { NDRAWS = 100000 };

/* A distribution as the model calls it, with its mean, variance and central fourth moment. */
typedef struct {
    const char *var;      /* auxiliary holding the call */
    const char *eqn;      /* the call */
    double mean, var_, mu4;
    double lo, hi;        /* support: lo <= x < hi (hi = INFINITY: unbounded) */
    int integer;          /* values are whole numbers */
} dist;

/* Central fourth moment of the lognormal with log-mean mu and log-sd s, from its raw moments
 * E[X^k] = exp(k mu + k^2 s^2 / 2). */
static double lognormal_mu4(double mu, double s)
{
    double m[5];
    for (int k = 1; k <= 4; k++)
        m[k] = exp(k * mu + k * k * s * s / 2);
    return m[4] - 4 * m[1] * m[3] + 6 * m[1] * m[1] * m[2] - 3 * pow(m[1], 4);
}

static void test_moments(void **state)
{
    (void)state;
    const double lmean = exp(1 + 0.125), lvar = (exp(0.25) - 1) * exp(2 + 0.25),
                 lmu4 = lognormal_mu4(1, 0.5);
    const dist dists[] = {
        {"u", "RANDOM(2, 5)", 3.5, 0.75, 81.0 / 80, 2, 5, 0},
        {"w", "UNIFORM(-1, 3)", 1, 16.0 / 12, 256.0 / 80, -1, 3, 0},
        {"n", "NORMAL(3, 2)", 3, 4, 3 * 16, -INFINITY, INFINITY, 0},
        {"l", "LOGNORMAL(1, 0.5)", lmean, lvar, lmu4, 0, INFINITY, 0},
        {"e", "EXPRND(2)", 2, 4, 9 * 16, 0, INFINITY, 0},
        {"p", "POISSON(4)", 4, 4, 4 * (1 + 3 * 4), 0, INFINITY, 1},
        {"q", "POISSON(50)", 50, 50, 50 * (1 + 3 * 50), 0, INFINITY, 1},
        {"us", "RANDOM(2, 5, 3)", 3.5, 0.75, 81.0 / 80, 2, 5, 0},
        {"ws", "UNIFORM(-1, 3, 13)", 1, 16.0 / 12, 256.0 / 80, -1, 3, 0},
        {"ns", "NORMAL(3, 2, 7)", 3, 4, 3 * 16, -INFINITY, INFINITY, 0},
        {"ls", "LOGNORMAL(1, 0.5, 9)", lmean, lvar, lmu4, 0, INFINITY, 0},
        {"es", "EXPRND(2, 5)", 2, 4, 9 * 16, 0, INFINITY, 0},
        {"ps", "POISSON(4, 11)", 4, 4, 4 * (1 + 3 * 4), 0, INFINITY, 1},
        {"qs", "POISSON(50, 17)", 50, 50, 50 * (1 + 3 * 50), 0, INFINITY, 1},
    };
    const int nd = (int)(sizeof dists / sizeof dists[0]);
    char vars[4096];
    size_t len = 0;
    for (int i = 0; i < nd; i++)
        len += (size_t)snprintf(vars + len, sizeof vars - len, "<aux name=\"%s\"><eqn>%s</eqn></aux>\n",
                                dists[i].var, dists[i].eqn);
    assert_true(len < sizeof vars);
    sd_model *m = load_vars(vars);
    rows r = {0};
    run_ok(m, &(run_opts){SD_EULER, 12345, NDRAWS - 1, 1, NAN}, &r);
    assert_int_equal(nrows(&r), NDRAWS);

    const double N = NDRAWS;
    for (int i = 0; i < nd; i++) {
        const dist *ds = &dists[i];
        int c = col_of(m, ds->var);
        double sum = 0;
        for (size_t k = 0; k < NDRAWS; k++) {
            double x = at(&r, k, c);
            if (!(x >= ds->lo && x < ds->hi) || (ds->integer && x != floor(x))) {
                print_error("%s = %s: %.17g at row %zu is outside its support\n", ds->var, ds->eqn,
                            x, k);
                fail();
            }
            sum += x;
        }
        double mean = sum / N, ss = 0;
        for (size_t k = 0; k < NDRAWS; k++)
            ss += (at(&r, k, c) - mean) * (at(&r, k, c) - mean);
        double var = ss / (N - 1);
        double se_mean = sqrt(ds->var_ / N);
        double se_var = sqrt((ds->mu4 - ds->var_ * ds->var_) / N);
        if (fabs(mean - ds->mean) > 3 * se_mean || fabs(var - ds->var_) > 3 * se_var) {
            print_error("%s: mean %.6g (expected %.6g +- %.3g), variance %.6g (expected %.6g "
                        "+- %.3g)\n",
                        ds->eqn, mean, ds->mean, 3 * se_mean, var, ds->var_, 3 * se_var);
            fail();
        }
    }

    /* LOGNORMAL's mean and sd are those of the logarithm */
    const char *logs[] = {"l", "ls"};
    for (int i = 0; i < 2; i++) {
        int c = col_of(m, logs[i]);
        double sum = 0, ss = 0;
        for (size_t k = 0; k < NDRAWS; k++)
            sum += log(at(&r, k, c));
        double mean = sum / N;
        for (size_t k = 0; k < NDRAWS; k++)
            ss += (log(at(&r, k, c)) - mean) * (log(at(&r, k, c)) - mean);
        assert_close(mean, 1, 3 * 0.5 / sqrt(N));
        assert_close(ss / (N - 1), 0.25, 3 * sqrt(2 * pow(0.5, 4) / N));
    }

    /* Uncorrelated: the seeded and the unseeded stream, and each stream from step to step
     * (the correlation coefficient of independent samples has standard error 1 / sqrt(N)). */
    const char *pairs[][2] = {{"n", "ns"}, {"u", "us"}, {"us", "ws"}, {"n", "u"}};
    for (int i = 0; i < 4; i++) {
        int a = col_of(m, pairs[i][0]), b = col_of(m, pairs[i][1]);
        double ma = 0, mb = 0, sab = 0, saa = 0, sbb = 0;
        for (size_t k = 0; k < NDRAWS; k++)
            ma += at(&r, k, a) / N, mb += at(&r, k, b) / N;
        for (size_t k = 0; k < NDRAWS; k++) {
            double x = at(&r, k, a) - ma, y = at(&r, k, b) - mb;
            sab += x * y, saa += x * x, sbb += y * y;
        }
        assert_close(sab / sqrt(saa * sbb), 0, 3 / sqrt(N));
    }
    const char *lagged[] = {"n", "ns", "us", "ps"};
    for (int i = 0; i < 4; i++) {
        int c = col_of(m, lagged[i]);
        double mc = 0, s01 = 0, s00 = 0;
        for (size_t k = 0; k < NDRAWS; k++)
            mc += at(&r, k, c) / N;
        for (size_t k = 0; k + 1 < NDRAWS; k++)
            s01 += (at(&r, k, c) - mc) * (at(&r, k + 1, c) - mc);
        for (size_t k = 0; k < NDRAWS; k++)
            s00 += (at(&r, k, c) - mc) * (at(&r, k, c) - mc);
        assert_close(s01 / s00, 0, 3 / sqrt(N));
    }
    free(r.v);
    sd_model_free(m);
}

/* ---- the streams, recomputed ---- */

static uint64_t splitmix_mix(uint64_t z)
{
    z = (z ^ (z >> 30)) * UINT64_C(0xbf58476d1ce4e5b9);
    z = (z ^ (z >> 27)) * UINT64_C(0x94d049bb133111eb);
    return z ^ (z >> 31);
}

static void test_streams(void **state)
{
    (void)state;
    sd_model *m = load_vars("<aux name=\"x\"><eqn>RANDOM(0, 1)</eqn></aux>\n"
                            "<aux name=\"y\"><eqn>RANDOM(0, 1, 5)</eqn></aux>\n"
                            "<aux name=\"z\"><eqn>RANDOM(10, 20, -3)</eqn></aux>\n");
    rows r = {0};
    run_ok(m, &(run_opts){SD_EULER, 42, 99, 1, NAN}, &r);
    assert_int_equal(nrows(&r), 100);
    int x = col_of(m, "x"), y = col_of(m, "y"), z = col_of(m, "z");

    /* unseeded: the simulation's MT19937, seeded with --seed */
    gsl_rng *g = gsl_rng_alloc(gsl_rng_mt19937);
    assert_non_null(g);
    gsl_rng_set(g, 42);
    /* seeded: SplitMix64's n-th output from key mix64(seed), high 53 bits as [0, 1) */
    const uint64_t gamma = UINT64_C(0x9e3779b97f4a7c15);
    uint64_t ky = splitmix_mix(5), kz = splitmix_mix((uint64_t)(int64_t)-3);
    for (size_t k = 0; k < nrows(&r); k++) {
        double u = gsl_rng_uniform(g);
        double uy = (double)(splitmix_mix(ky + (k + 1) * gamma) >> 11) * 0x1p-53;
        double uz = (double)(splitmix_mix(kz + (k + 1) * gamma) >> 11) * 0x1p-53;
        assert_true(at(&r, k, x) == u);
        assert_true(at(&r, k, y) == uy);
        assert_true(at(&r, k, z) == 10 * (1 - uz) + 20 * uz);
    }
    gsl_rng_free(g);
    free(r.v);
    sd_model_free(m);
}

/* ---- reproducibility ---- */

static const char mixed_vars[] =
    "<aux name=\"x\"><eqn>NORMAL(0, 1)</eqn></aux>\n"
    "<aux name=\"y\"><eqn>RANDOM(0, 1)</eqn></aux>\n"
    "<aux name=\"z\"><eqn>POISSON(3)</eqn></aux>\n"
    "<aux name=\"e\"><eqn>EXPRND(1.5, 21)</eqn></aux>\n"
    "<stock name=\"S\"><eqn>LOGNORMAL(0, 1)</eqn><inflow>f</inflow></stock>\n"
    "<flow name=\"f\"><eqn>x + z - 0.01 * S</eqn></flow>\n";

static void test_reproducible(void **state)
{
    (void)state;
    sd_model *m = load_vars(mixed_vars);
    const run_opts o42 = {SD_RK4, 42, 200, 0.5, NAN}, o43 = {SD_RK4, 43, 200, 0.5, NAN};
    rows a = {0}, b = {0}, c = {0};
    run_ok(m, &o42, &a);
    run_ok(m, &o42, &b);
    assert_true(tr_same_flat(&a, &b));

    /* the same simulation run again starts over: stream reseeded, held values forgotten */
    sd_sim_options so;
    sd_sim_options_default(&so);
    so.method = SD_RK4, so.seed = 42, so.stop = 200, so.dt = 0.5;
    sd_diags *d = sd_diags_new();
    sd_sim *s = sd_sim_new(m, &so, d);
    assert_non_null(s);
    for (int i = 0; i < 2; i++) {
        assert_int_equal(run_sim(s, &b, d), SD_OK);
        assert_true(tr_same_flat(&a, &b));
    }
    sd_sim_free(s);
    sd_diags_free(d);

    /* another seed: every unseeded column differs almost everywhere, the seeded one not */
    run_ok(m, &o43, &c);
    assert_int_equal(nrows(&c), nrows(&a));
    const char *unseeded[] = {"x", "y", "S"};
    for (int i = 0; i < 3; i++) {
        int col = col_of(m, unseeded[i]);
        size_t differ = 0;
        for (size_t k = 0; k < nrows(&a); k++)
            differ += at(&a, k, col) != at(&c, k, col);
        assert_true(differ > nrows(&a) * 9 / 10);
    }
    int e = col_of(m, "e");
    for (size_t k = 0; k < nrows(&a); k++)
        assert_true(at(&a, k, e) == at(&c, k, e));
    free(a.v);
    free(b.v);
    free(c.v);
    sd_model_free(m);
}

/* ---- seeded calls, and methods ---- */

static void test_seeded_independent(void **state)
{
    (void)state;
    sd_model *m = load_vars("<aux name=\"x\"><eqn>NORMAL(0, 1, 99)</eqn></aux>\n"
                            "<aux name=\"x2\"><eqn>NORMAL(0, 1, 99)</eqn></aux>\n"
                            "<aux name=\"x3\"><eqn>NORMAL(0, 1, 98)</eqn></aux>\n"
                            "<aux name=\"p\"><eqn>POISSON(30, 5)</eqn></aux>\n"
                            "<aux name=\"z\"><eqn>NORMAL(0, 1)</eqn></aux>\n"
                            "<stock name=\"S\"><eqn>0</eqn><inflow>f</inflow></stock>\n"
                            "<flow name=\"f\"><eqn>x + p + z + S * 0.001</eqn></flow>\n");
    int x = col_of(m, "x"), x2 = col_of(m, "x2"), x3 = col_of(m, "x3"), p = col_of(m, "p"),
        z = col_of(m, "z");
    rows ref = {0}, r = {0};
    run_ok(m, &(run_opts){SD_EULER, 1, 300, 1, NAN}, &ref);
    size_t n = nrows(&ref);
    assert_int_equal(n, 301);

    /* the simulation's seed moves the unseeded call only */
    run_ok(m, &(run_opts){SD_EULER, 2, 300, 1, NAN}, &r);
    size_t zdiff = 0;
    for (size_t k = 0; k < n; k++) {
        assert_true(at(&r, k, x) == at(&ref, k, x));
        assert_true(at(&r, k, p) == at(&ref, k, p));
        zdiff += at(&r, k, z) != at(&ref, k, z);
    }
    assert_true(zdiff > n * 9 / 10);

    /* the same seed gives the same numbers in two calls, another seed others */
    size_t x3diff = 0;
    for (size_t k = 0; k < n; k++) {
        assert_true(at(&ref, k, x2) == at(&ref, k, x));
        x3diff += at(&ref, k, x3) != at(&ref, k, x);
    }
    assert_int_equal(x3diff, n);

    /* Runge-Kutta stages draw nothing: every fixed-step method sees the same numbers, the
     * simulation's stream included */
    const int methods[] = {SD_RK2, SD_RK2_HEUN, SD_RK4};
    for (int i = 0; i < 3; i++) {
        run_ok(m, &(run_opts){methods[i], 1, 300, 1, NAN}, &r);
        assert_int_equal(nrows(&r), n);
        for (size_t k = 0; k < n; k++) {
            assert_true(at(&r, k, x) == at(&ref, k, x));
            assert_true(at(&r, k, p) == at(&ref, k, p));
            assert_true(at(&r, k, z) == at(&ref, k, z));
        }
    }
    free(ref.v);
    free(r.v);
    sd_model_free(m);
}

/* ---- values held within a step ---- */

static const char held_vars[] =
    "<aux name=\"a\"><eqn>NORMAL(0, 1)</eqn></aux>\n"
    "<aux name=\"b\"><eqn>UNIFORM(-1, 1, 4) + TIME</eqn></aux>\n"
    "<stock name=\"S\"><eqn>0</eqn><inflow>f</inflow></stock>\n"
    "<flow name=\"f\"><eqn>a</eqn></flow>\n"
    "<stock name=\"U\"><eqn>0</eqn><inflow>g</inflow></stock>\n"
    "<flow name=\"g\"><eqn>b</eqn></flow>\n"
    "<stock name=\"T\"><eqn>a</eqn></stock>\n";

static void test_held_rk4(void **state)
{
    (void)state;
    sd_model *m = load_vars(held_vars);
    int a = col_of(m, "a"), S = col_of(m, "S"), T = col_of(m, "T"), b = col_of(m, "b"),
        U = col_of(m, "U");
    const double dt = 0.25;
    rows r = {0};
    run_ok(m, &(run_opts){SD_RK4, 9, 20, dt, NAN}, &r);
    size_t n = nrows(&r);
    assert_int_equal(n, 81);
    size_t changed = 0;
    for (size_t k = 0; k + 1 < n; k++) {
        /* RK4's arithmetic with all four stages at the saved value: any draw inside the step
         * would change k2, k3 or k4 */
        double k1 = at(&r, k, a), k2 = k1, k3 = k1, k4 = k1;
        assert_true(at(&r, k + 1, S) == at(&r, k, S) + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4));
        /* b moves with TIME inside the step (the stages see t + dt/2 and t + dt), its random
         * part does not */
        double u = at(&r, k, b) - time_at(&r, k);
        double t = time_at(&r, k);
        double g1 = u + t, g2 = u + (t + dt / 2), g4 = u + (t + dt);
        assert_close(at(&r, k + 1, U) - at(&r, k, U), dt / 6 * (g1 + 4 * g2 + g4), 1e-12);
        changed += at(&r, k + 1, a) != at(&r, k, a);
    }
    assert_int_equal(changed, n - 1);
    /* the stock initialised from a starts at the value the first row shows, and keeps it */
    for (size_t k = 0; k < n; k++)
        assert_true(at(&r, k, T) == at(&r, 0, a));
    free(r.v);
    sd_model_free(m);
}

/* RK45 marches over the DT grid too: a number is drawn at each grid point and holds until the
 * next, which the adaptive steps integrate as a constant. */
static void test_held_rk45(void **state)
{
    (void)state;
    sd_model *m = load_vars(held_vars);
    int a = col_of(m, "a"), S = col_of(m, "S");
    rows r = {0};
    run_ok(m, &(run_opts){SD_RK45, 9, 20, 0.1, 0.1}, &r);
    size_t n = nrows(&r);
    assert_int_equal(n, 201);
    for (size_t k = 0; k + 1 < n; k++) {
        assert_close(time_at(&r, k + 1) - time_at(&r, k), 0.1, 1e-12);
        assert_close(at(&r, k + 1, S) - at(&r, k, S), 0.1 * at(&r, k, a), 1e-9);
        assert_true(at(&r, k + 1, a) != at(&r, k, a));
    }
    free(r.v);
    sd_model_free(m);
}

/* ---- errors ---- */

static void test_errors(void **state)
{
    (void)state;
    static const char *const bad[][2] = {
        {"NORMAL(0, 1, 1, -1, 1)", "NORMAL takes 2 to 3 arguments, not 5"},
        {"POISSON()", "POISSON takes 1 to 2 arguments, not 0"},
        {"RANDOM(1)", "RANDOM takes 2 to 3 arguments, not 1"},
    };
    for (int i = 0; i < 3; i++) {
        char text[1024];
        snprintf(text, sizeof text,
                 "<xmile xmlns=\"http://docs.oasis-open.org/xmile/ns/XMILE/v1.0\" "
                 "version=\"1.0\"><header><vendor>t</vendor></header><sim_specs><start>0</start>"
                 "<stop>1</stop><dt>1</dt></sim_specs><model><variables><aux name=\"x\"><eqn>%s"
                 "</eqn></aux></variables></model></xmile>",
                 bad[i][0]);
        sd_diags *d = sd_diags_new();
        sd_model *m = NULL;
        assert_int_equal(sd_model_load_buffer(text, strlen(text), "bad.xmile", d, &m), SD_EMODEL);
        assert_null(m);
        assert_int_equal(sd_diags_errors(d), 1);
        const char *msg = sd_diags_message(d, 0);
        if (!strstr(msg, bad[i][1])) {
            print_error("'%s' does not say '%s'\n", msg, bad[i][1]);
            fail();
        }
        sd_diags_free(d);
    }

    /* parameters outside the domain give NaN, which the run reports */
    static const char *const nan_eqns[] = {"NORMAL(0, -1)", "EXPRND(-2, 3)", "POISSON(-1)",
                                           "LOGNORMAL(0, -0.5)", "RANDOM(0, 1, INF)"};
    for (int i = 0; i < 5; i++) {
        char vars[256];
        snprintf(vars, sizeof vars, "<aux name=\"x\"><eqn>%s</eqn></aux>\n", nan_eqns[i]);
        sd_model *m = load_vars(vars);
        rows r = {0};
        assert_int_equal(run_once(m, &(run_opts){SD_EULER, 1, 5, 1, NAN}, &r), SD_ERUN);
        free(r.v);
        sd_model_free(m);
    }
}

/* ---- threads ---- */

enum { NTHREADS = 4 };

typedef struct {
    const sd_model *m;
    run_opts o;
    const rows *expect; /* the serial run with the same options */
    int rc;             /* the run's status */
    int same;           /* rows bitwise equal to expect */
} job;

static void *run_job(void *arg)
{
    job *j = arg;
    rows r = {0};
    j->rc = run_once(j->m, &j->o, &r);
    j->same = tr_same_flat(&r, j->expect);
    free(r.v);
    return NULL;
}

static void test_threads(void **state)
{
    (void)state;
    sd_model *m = load_vars(mixed_vars);
    const run_opts o[2] = {{SD_RK4, 7, 2000, 0.25, NAN}, {SD_RK4, 8, 2000, 0.25, NAN}};
    rows ref[2] = {{0}, {0}};
    for (int i = 0; i < 2; i++)
        run_ok(m, &o[i], &ref[i]);
    assert_false(tr_same_flat(&ref[0], &ref[1]));

    job jobs[NTHREADS];
    pthread_t th[NTHREADS];
    for (int t = 0; t < NTHREADS; t++) {
        jobs[t] = (job){m, o[t % 2], &ref[t % 2], -1, 0};
        assert_int_equal(pthread_create(&th[t], NULL, run_job, &jobs[t]), 0);
    }
    for (int t = 0; t < NTHREADS; t++)
        assert_int_equal(pthread_join(th[t], NULL), 0);
    for (int t = 0; t < NTHREADS; t++) {
        assert_int_equal(jobs[t].rc, SD_OK);
        assert_true(jobs[t].same);
    }
    free(ref[0].v);
    free(ref[1].v);
    sd_model_free(m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_moments),
        cmocka_unit_test(test_streams),
        cmocka_unit_test(test_reproducible),
        cmocka_unit_test(test_seeded_independent),
        cmocka_unit_test(test_held_rk4),
        cmocka_unit_test(test_held_rk45),
        cmocka_unit_test(test_errors),
        cmocka_unit_test(test_threads),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

/* test_compiler.c: the compiler seen through the public API. Small XMILE models are loaded from
 * buffers, run, and every saved row is checked against values worked out by hand or a closed
 * form written here (never against another run of the engine). Covers INIT, PREVIOUS, IF,
 * LOOKUP, evaluation order, constants and sd_sim_set, non-negative stocks and flows, STEP,
 * PULSE and RAMP under RK4, the Vensim dialect, save intervals and the number of rows.
 */
#include "testutil.h"

#include "rows.h"

#include <stdlib.h>
#include <string.h>

#include "simple.h"
#include "testmodel.h"

#define NS "http://docs.oasis-open.org/xmile/ns/XMILE/v1.0"
#define HEAD_VENDOR(vendor)                                                                  \
    "<xmile xmlns=\"" NS "\" xmlns:isee=\"http://iseesystems.com/XMILE\" version=\"1.0\">\n" \
    "<header><vendor>" vendor "</vendor></header>\n"
#define HEAD HEAD_VENDOR("SIMPLE tests")
#define VARS(body) "<model><variables>\n" body "</variables></model></xmile>\n"
/* sim_specs with Euler, or with a named method */
#define SPECS(start, stop, dt)                                                               \
    "<sim_specs><start>" #start "</start><stop>" #stop "</stop><dt>" #dt "</dt></sim_specs>\n"
#define SPECS_M(method, start, stop, dt)                                                     \
    "<sim_specs method=\"" method "\"><start>" #start "</start><stop>" #stop "</stop><dt>" #dt \
    "</dt></sim_specs>\n"
#define AUX(name, eqn) "<aux name=\"" name "\"><eqn>" eqn "</eqn></aux>\n"
#define FLOW(name, eqn) "<flow name=\"" name "\"><eqn>" eqn "</eqn></flow>\n"

/* ---- running a model and keeping every row ---- */

typedef tr_rows run_t; /* tests/rows.c keeps the rows */

static sd_model *load(const char *text)
{
    return tm_load_buffer(text, strlen(text), "test.xmile");
}

/* Runs s, appending its rows to r (which must have r->m set); returns the status. */
static int run_sim_rc(sd_sim *s, run_t *r, sd_diags *d)
{
    r->ncols = sd_model_var_count(r->m);
    r->nrows = 0;
    return sd_sim_run(s, tr_keep_row, r, d);
}

/* Loads text and runs it with its own specs (method < 0) or with the given method. */
static void run_method(const char *text, int method, run_t *r)
{
    memset(r, 0, sizeof *r);
    r->m = load(text);
    sd_sim_options o;
    sd_sim_options_default(&o);
    o.method = method;
    sd_sim *s = sd_sim_new(r->m, &o, NULL);
    assert_non_null(s);
    tr_run(s, r);
    sd_sim_free(s);
}

static void run_text(const char *text, run_t *r) { run_method(text, -1, r); }

/* Whether some diagnostic contains text. */
static int diags_have(const sd_diags *d, const char *text)
{
    for (int i = 0; i < sd_diags_count(d); i++)
        if (strstr(sd_diags_message(d, i), text))
            return 1;
    return 0;
}

/* ---- INIT ---- */

static void test_init_of_aux(void **state)
{
    (void)state;
    static const char text[] = HEAD SPECS(0, 5, 1)
        VARS(AUX("x", "TIME * 2 + 1") AUX("ix", "INIT(x)") AUX("twice", "INIT(x) * 2 + x"));
    run_t r;
    run_text(text, &r);
    assert_int_equal(r.nrows, 6);
    for (int i = 0; i < r.nrows; i++) {
        double t = i;
        assert_close(r.time[i], t, 1e-12);
        assert_close(tr_at(&r, i, "x"), 2 * t + 1, 1e-12);
        assert_close(tr_at(&r, i, "ix"), 1, 0);
        assert_close(tr_at(&r, i, "twice"), 2 + 2 * t + 1, 1e-12);
    }
    tr_free(&r);
}

/* INIT of a stock is its initial value even as the stock grows; INIT(TIME) is the start. */
static void test_init_of_stock(void **state)
{
    (void)state;
    static const char text[] = HEAD SPECS(2, 6, 0.5)
        VARS("<stock name=\"s\"><eqn>3</eqn><inflow>f</inflow></stock>\n"
             FLOW("f", "2") AUX("is", "INIT(s)") AUX("it", "INIT(TIME)")
             AUX("growth", "s - INIT(s)"));
    run_t r;
    run_text(text, &r);
    assert_int_equal(r.nrows, 9);
    for (int i = 0; i < r.nrows; i++) {
        double t = 2 + 0.5 * i;
        assert_close(r.time[i], t, 1e-12);
        assert_close(tr_at(&r, i, "s"), 3 + 2 * (t - 2), 1e-12);
        assert_close(tr_at(&r, i, "is"), 3, 0);
        assert_close(tr_at(&r, i, "it"), 2, 0);
        assert_close(tr_at(&r, i, "growth"), 2 * (t - 2), 1e-12);
    }
    tr_free(&r);
}

/* ---- PREVIOUS ---- */

/* Euler, dt = 1, from 1: PREVIOUS(x) is x(t - 1) = (t-1)^2, and x(1) = 1 at the start;
 * PREVIOUS(x, 42) is 42 at the start. */
static void test_previous_euler(void **state)
{
    (void)state;
    static const char text[] = HEAD SPECS(1, 6, 1)
        VARS(AUX("x", "TIME ^ 2") AUX("p", "PREVIOUS(x)") AUX("pi", "PREVIOUS(x, 42)")
             AUX("pt", "PREVIOUS(TIME)"));
    run_t r;
    run_text(text, &r);
    assert_int_equal(r.nrows, 6);
    for (int i = 0; i < r.nrows; i++) {
        double t = 1 + i;
        assert_close(tr_at(&r, i, "x"), t * t, 1e-12);
        assert_close(tr_at(&r, i, "p"), i == 0 ? 1.0 : (t - 1) * (t - 1), 1e-12);
        assert_close(tr_at(&r, i, "pi"), i == 0 ? 42.0 : (t - 1) * (t - 1), 1e-12);
        assert_close(tr_at(&r, i, "pt"), i == 0 ? 1.0 : t - 1, 1e-12);
    }
    tr_free(&r);
}

/* A loop through PREVIOUS is not circular: x = PREVIOUS(x, init) + 1 counts up from init + 1. */
static void test_previous_breaks_loop(void **state)
{
    (void)state;
    static const char text[] = HEAD SPECS(0, 5, 1)
        VARS(AUX("x", "PREVIOUS(x, 0) + 1") AUX("y", "PREVIOUS(y, 1) + 1")
             AUX("a", "PREVIOUS(b, 0) + 1") AUX("b", "a * 2"));
    run_t r;
    run_text(text, &r);
    assert_int_equal(r.nrows, 6);
    double a = 0, b = 0;
    for (int i = 0; i < r.nrows; i++) {
        assert_close(tr_at(&r, i, "x"), i + 1, 0);  /* 1, 2, 3, ... */
        assert_close(tr_at(&r, i, "y"), i + 2, 0);  /* 2, 3, 4, ...: PREVIOUS(y, 1) is 1 at 0 */
        a = b + 1;                               /* b one step earlier, 0 at the start */
        b = 2 * a;
        assert_close(tr_at(&r, i, "a"), a, 0);      /* 1, 3, 7, 15, ... */
        assert_close(tr_at(&r, i, "b"), b, 0);
    }
    tr_free(&r);
}

/* PREVIOUS is one DT earlier, not one save interval earlier. */
static void test_previous_with_saveper(void **state)
{
    (void)state;
    static const char text[] = HEAD
        "<sim_specs isee:save_interval=\"1\"><start>0</start><stop>3</stop><dt>0.25</dt>"
        "</sim_specs>\n" VARS(AUX("pt", "PREVIOUS(TIME)"));
    run_t r;
    run_text(text, &r);
    assert_int_equal(r.nrows, 4);
    assert_close(tr_at(&r, 0, "pt"), 0, 0);
    for (int i = 1; i < r.nrows; i++)
        assert_close(tr_at(&r, i, "pt"), i - 0.25, 1e-12);
    tr_free(&r);
}

/* Under RK4 PREVIOUS still holds the value at the previous saved step's start, through all
 * four stages: s' = TIME gives s = t^2/2 (exact for RK4), PREVIOUS(s) = (t - dt)^2 / 2; and a
 * flow PREVIOUS(TIME) is held at t - dt within a step, so q gains dt * (t_k - dt) per step. */
static void test_previous_rk4(void **state)
{
    (void)state;
    static const char text[] = HEAD SPECS_M("RK4", 0, 4, 0.5)
        VARS("<stock name=\"s\"><eqn>0</eqn><inflow>f</inflow></stock>\n"
             "<stock name=\"q\"><eqn>0</eqn><inflow>g</inflow></stock>\n"
             FLOW("f", "TIME") FLOW("g", "PREVIOUS(TIME)") AUX("x", "TIME ^ 2")
             AUX("px", "PREVIOUS(x)") AUX("ps", "PREVIOUS(s)"));
    run_t r;
    run_text(text, &r);
    assert_int_equal(r.nrows, 9);
    const double dt = 0.5;
    double q = 0;
    for (int i = 0; i < r.nrows; i++) {
        double t = dt * i, tp = i == 0 ? 0 : t - dt;
        assert_close(tr_at(&r, i, "s"), t * t / 2, 1e-12);
        assert_close(tr_at(&r, i, "px"), tp * tp, 1e-12);
        assert_close(tr_at(&r, i, "ps"), tp * tp / 2, 1e-12);
        assert_close(tr_at(&r, i, "g"), tp, 1e-12);
        assert_close(tr_at(&r, i, "q"), q, 1e-12);
        q += dt * tp; /* the flow is constant through the step's stages */
    }
    tr_free(&r);
}

/* ---- IF THEN ELSE ---- */

/* Only the branch taken is evaluated: 1/x with x = 0 in the other branch is no error. */
static void test_if_untaken_branch(void **state)
{
    (void)state;
    static const char text[] = HEAD SPECS(0, 4, 1)
        VARS(AUX("x", "0") AUX("a", "IF x > 0 THEN 1 / x ELSE 0")
             AUX("b", "IF_THEN_ELSE(x > 0, 1 / x, 0)")
             AUX("c", "IF x = 0 THEN -1 ELSE LN(x)")
             AUX("d", "IF TIME > 2 THEN SQRT(TIME - 2) ELSE -5")
             AUX("e", "IF_THEN_ELSE(TIME &lt; 2, 7, SQRT(TIME - 2))"));
    run_t r;
    run_text(text, &r);
    assert_int_equal(r.nrows, 5);
    for (int i = 0; i < r.nrows; i++) {
        double t = i;
        assert_close(tr_at(&r, i, "a"), 0, 0);
        assert_close(tr_at(&r, i, "b"), 0, 0);
        assert_close(tr_at(&r, i, "c"), -1, 0);
        assert_close(tr_at(&r, i, "d"), t > 2 ? sqrt(t - 2) : -5, 1e-12);
        assert_close(tr_at(&r, i, "e"), t < 2 ? 7 : sqrt(t - 2), 1e-12);
    }
    tr_free(&r);

    /* the same division outside an IF does stop the run, so the above is not vacuous */
    static const char bad[] = HEAD SPECS(0, 4, 1) VARS(AUX("x", "0") AUX("a", "1 / x"));
    run_t r2 = {0};
    r2.m = load(bad);
    sd_diags *d = sd_diags_new();
    sd_sim *s = sd_sim_new(r2.m, NULL, d);
    assert_non_null(s);
    assert_int_equal(run_sim_rc(s, &r2, d), SD_ERUN);
    assert_true(diags_have(d, "infinity"));
    sd_sim_free(s);
    sd_diags_free(d);
    tr_free(&r2);
}

/* INIT and PREVIOUS in the branch not taken must not stop the run either.
 * ENGINE BUG (found by this test): both are lowered to hidden variables that are computed
 * whatever the condition, so 1/x with x = 0 is evaluated and the run fails with
 * "in 'INIT(a)#1': value is +infinity at time 0" (PREVIOUS: "in 'PREVIOUS_ARG(a)#1'"). */
static void test_if_untaken_init_previous(void **state)
{
    (void)state;
    static const char text[] = HEAD SPECS(0, 3, 1)
        VARS(AUX("x", "0") AUX("a", "IF x > 0 THEN INIT(1 / x) ELSE 1")
             AUX("b", "IF x > 0 THEN PREVIOUS(1 / x) ELSE 2"));
    run_t r = {0};
    r.m = load(text);
    sd_diags *d = sd_diags_new();
    sd_sim *s = sd_sim_new(r.m, NULL, d);
    assert_non_null(s);
    int rc = run_sim_rc(s, &r, d);
    if (rc != SD_OK)
        sd_diags_print(d, stderr);
    assert_int_equal(rc, SD_OK);
    assert_int_equal(r.nrows, 4);
    for (int i = 0; i < r.nrows; i++) {
        assert_close(tr_at(&r, i, "a"), 1, 0);
        assert_close(tr_at(&r, i, "b"), 2, 0);
    }
    sd_sim_free(s);
    sd_diags_free(d);
    tr_free(&r);
}

static void test_if_nested(void **state)
{
    (void)state;
    static const char text[] = HEAD SPECS(0, 6, 0.5)
        VARS(AUX("a", "IF TIME &lt; 2 THEN 10 ELSE IF TIME &lt; 4 THEN 20 ELSE 30")
             AUX("b", "IF_THEN_ELSE(TIME &lt; 2, 10, IF_THEN_ELSE(TIME &lt; 4, 20, 30))")
             AUX("c", "IF TIME >= 1 THEN (IF TIME >= 3 THEN TIME * 100 ELSE TIME * 10) ELSE -TIME")
             AUX("d", "1 + (IF TIME > 5 AND TIME &lt; 6 THEN 1 ELSE 0) * 2"));
    run_t r;
    run_text(text, &r);
    assert_int_equal(r.nrows, 13);
    for (int i = 0; i < r.nrows; i++) {
        double t = 0.5 * i;
        double want = t < 2 ? 10 : t < 4 ? 20 : 30;
        assert_close(tr_at(&r, i, "a"), want, 0);
        assert_close(tr_at(&r, i, "b"), want, 0);
        assert_close(tr_at(&r, i, "c"), t >= 1 ? (t >= 3 ? 100 * t : 10 * t) : -t, 1e-12);
        assert_close(tr_at(&r, i, "d"), (t > 5 && t < 6) ? 3 : 1, 0);
    }
    tr_free(&r);
}

/* ---- LOOKUP and graphical functions ---- */

/* The table with points (0,0) (1,10) (2,20) (3,15) (4,5), by its type. */
static double table_ref(double x, const char *type)
{
    static const double xs[] = {0, 1, 2, 3, 4}, ys[] = {0, 10, 20, 15, 5};
    if (x < 0)
        return strcmp(type, "extrapolate") == 0 ? 10 * x : 0;
    if (x >= 4)
        return strcmp(type, "extrapolate") == 0 ? 5 - 10 * (x - 4) : 5;
    int i = (int)floor(x);
    if (strcmp(type, "discrete") == 0)
        return ys[i];
    return ys[i] + (ys[i + 1] - ys[i]) * (x - xs[i]);
}

#define TABLE_YPTS "<ypts>0,10,20,15,5</ypts>"

static void test_lookup_forms(void **state)
{
    (void)state;
    static const char text[] = HEAD SPECS(-1.5, 6, 0.25)
        VARS("<gf name=\"tbl\"><xscale min=\"0\" max=\"4\"/>" TABLE_YPTS "</gf>\n"
             "<gf name=\"tblx\"><xpts>0,1,2,3,4</xpts>" TABLE_YPTS "</gf>\n"
             "<gf name=\"ext\" type=\"extrapolate\"><xscale min=\"0\" max=\"4\"/>" TABLE_YPTS
             "</gf>\n"
             "<gf name=\"disc\" type=\"discrete\"><xscale min=\"0\" max=\"4\"/>" TABLE_YPTS
             "</gf>\n"
             AUX("l1", "LOOKUP(tbl, TIME)") AUX("l2", "tbl(TIME)") AUX("l3", "tblx(TIME)")
             AUX("l4", "LOOKUP(ext, TIME)") AUX("l5", "disc(TIME)")
             "<aux name=\"emb\"><eqn>TIME / 2 + 1</eqn><gf><xscale min=\"0\" max=\"4\"/>"
             TABLE_YPTS "</gf></aux>\n"
             "<aux name=\"embx\"><eqn>TIME</eqn><gf type=\"extrapolate\"><xpts>0,1,2,3,4</xpts>"
             TABLE_YPTS "</gf></aux>\n"
             AUX("callemb", "emb(TIME)") AUX("l6", "LOOKUP(tbl, 2.5) + tbl(-3)"));
    run_t r;
    run_text(text, &r);
    assert_int_equal(r.nrows, 31);
    for (int i = 0; i < r.nrows; i++) {
        double t = -1.5 + 0.25 * i;
        assert_close(r.time[i], t, 1e-12);
        assert_close(tr_at(&r, i, "l1"), table_ref(t, "continuous"), 1e-12);
        assert_close(tr_at(&r, i, "l2"), table_ref(t, "continuous"), 1e-12);
        assert_close(tr_at(&r, i, "l3"), table_ref(t, "continuous"), 1e-12);
        assert_close(tr_at(&r, i, "l4"), table_ref(t, "extrapolate"), 1e-12);
        assert_close(tr_at(&r, i, "l5"), table_ref(t, "discrete"), 1e-12);
        assert_close(tr_at(&r, i, "emb"), table_ref(t / 2 + 1, "continuous"), 1e-12);
        assert_close(tr_at(&r, i, "embx"), table_ref(t, "extrapolate"), 1e-12);
        /* an aux with an equation and a table is also callable with its own argument */
        assert_close(tr_at(&r, i, "callemb"), table_ref(t, "continuous"), 1e-12);
        assert_close(tr_at(&r, i, "l6"), 17.5 + 0, 1e-12);
    }
    /* standalone tables are not output columns */
    assert_int_equal(sd_model_find_var(r.m, "tbl"), -1);
    tr_free(&r);
}

/* Unevenly spaced <xpts>, which an <xscale> cannot express. */
static void test_lookup_xpts_uneven(void **state)
{
    (void)state;
    static const char text[] = HEAD SPECS(0, 1, 1)
        VARS("<gf name=\"u\"><xpts>0,0.5,2,10</xpts><ypts>1,2,5,-3</ypts></gf>\n"
             AUX("a", "u(0.25)") AUX("b", "u(1)") AUX("c", "u(6)") AUX("d", "u(10)")
             AUX("e", "u(11)") AUX("f", "u(-1)"));
    run_t r;
    run_text(text, &r);
    assert_close(tr_at(&r, 0, "a"), 1.5, 1e-12);
    assert_close(tr_at(&r, 0, "b"), 2 + 3 * (0.5 / 1.5), 1e-12);
    assert_close(tr_at(&r, 0, "c"), 5 - 8 * (4.0 / 8.0), 1e-12);
    assert_close(tr_at(&r, 0, "d"), -3, 0);
    assert_close(tr_at(&r, 0, "e"), -3, 0);
    assert_close(tr_at(&r, 0, "f"), 1, 0);
    tr_free(&r);
}

/* ---- evaluation order ---- */

static void test_order_reverse_auxes(void **state)
{
    (void)state;
    static const char text[] = HEAD SPECS(0, 3, 1)
        VARS(AUX("d", "c + 1") AUX("c", "b * 2") AUX("b", "a + 3") AUX("a", "TIME")
             AUX("k2", "k1 * 10") AUX("k1", "k0 + 1") AUX("k0", "4"));
    run_t r;
    run_text(text, &r);
    for (int i = 0; i < r.nrows; i++) {
        double t = i;
        assert_close(tr_at(&r, i, "d"), (t + 3) * 2 + 1, 1e-12);
        assert_close(tr_at(&r, i, "k2"), 50, 0);
    }
    tr_free(&r);
}

/* Initial values that depend on other stocks, on auxiliaries listed later, and on a flow
 * (which is computed at the initial time from the initial stocks). */
static void test_order_initial_values(void **state)
{
    (void)state;
    static const char text[] = HEAD SPECS(0, 3, 1)
        VARS("<stock name=\"s3\"><eqn>f * 10</eqn></stock>\n"
             "<stock name=\"s2\"><eqn>s1 * 2 + k</eqn></stock>\n"
             "<stock name=\"s4\"><eqn>a1</eqn></stock>\n"
             "<stock name=\"s1\"><eqn>k + 1</eqn><inflow>f</inflow></stock>\n"
             AUX("a1", "s2 - s1") FLOW("f", "s1 / 2") AUX("k", "3"));
    run_t r;
    run_text(text, &r);
    assert_int_equal(r.nrows, 4);
    /* s1(0) = 4, s2 = 11, f(0) = 2, s3 = 20, a1(0) = 7, s4 = 7; s1 grows by half a step */
    assert_close(tr_at(&r, 0, "s1"), 4, 0);
    assert_close(tr_at(&r, 0, "s2"), 11, 0);
    assert_close(tr_at(&r, 0, "s3"), 20, 0);
    assert_close(tr_at(&r, 0, "s4"), 7, 0);
    assert_close(tr_at(&r, 0, "a1"), 7, 0);
    for (int i = 0; i < r.nrows; i++) {
        double s1 = 4 * pow(1.5, i);
        assert_close(tr_at(&r, i, "s1"), s1, 1e-12);
        assert_close(tr_at(&r, i, "f"), s1 / 2, 1e-12);
        assert_close(tr_at(&r, i, "s3"), 20, 0);  /* no flows: stays */
        assert_close(tr_at(&r, i, "a1"), 11 - s1, 1e-12);
    }
    tr_free(&r);
}

/* ---- constants and sd_sim_set ---- */

static const char const_model[] = HEAD SPECS(0, 4, 1)
    VARS("<stock name=\"s\"><eqn>c</eqn><inflow>f</inflow></stock>\n"
         FLOW("f", "a2") AUX("c", "5") AUX("a2", "2 * c") AUX("ic", "INIT(c) + 1"));

static void check_const_run(const run_t *r, double c)
{
    assert_int_equal(r->nrows, 5);
    for (int i = 0; i < r->nrows; i++) {
        assert_close(tr_at(r, i, "c"), c, 0);
        assert_close(tr_at(r, i, "a2"), 2 * c, 0);
        assert_close(tr_at(r, i, "ic"), c + 1, 0);
        assert_close(tr_at(r, i, "s"), c + 2 * c * i, 1e-12);
    }
}

static void test_set_constant(void **state)
{
    (void)state;
    run_t r = {0}, r2 = {0};
    r.m = load(const_model);
    r2.m = r.m;
    sd_diags *d = sd_diags_new();
    sd_sim *s = sd_sim_new(r.m, NULL, d);
    sd_sim *s2 = sd_sim_new(r.m, NULL, d);
    assert_non_null(s);
    assert_non_null(s2);

    tr_run(s, &r);
    check_const_run(&r, 5);
    assert_int_equal(sd_sim_set(s, "C", 7, d), SD_OK); /* any spelling of the name */
    for (int k = 0; k < 3; k++) {                    /* repeated runs agree */
        tr_run(s, &r);
        check_const_run(&r, 7);
    }
    /* the second simulation of the same model does not see the first's override */
    tr_run(s2, &r2);
    check_const_run(&r2, 5);
    assert_int_equal(sd_sim_set(s2, "c", -1.5, d), SD_OK);
    tr_run(s2, &r2);
    check_const_run(&r2, -1.5);
    tr_run(s, &r);
    check_const_run(&r, 7);
    assert_int_equal(sd_diags_errors(d), 0);

    /* not constants: an aux with an expression, a stock, a flow naming a variable */
    assert_int_equal(sd_sim_set(s, "a2", 1, d), SD_EMODEL);
    assert_true(diags_have(d, "a2"));
    assert_true(diags_have(d, "not a constant (its equation is '2 * c')"));
    assert_int_equal(sd_sim_set(s, "s", 1, d), SD_EMODEL);
    assert_int_equal(sd_sim_set(s, "f", 1, d), SD_EMODEL);
    assert_int_equal(sd_sim_set(s, "nosuch", 1, d), SD_EMODEL);
    assert_true(diags_have(d, "unknown variable 'nosuch'"));
    assert_int_equal(sd_diags_errors(d), 4);
    /* the failed calls changed nothing */
    tr_run(s, &r);
    check_const_run(&r, 7);

    sd_sim_free(s);
    sd_sim_free(s2);
    free(r2.time);
    free(r2.vals);
    tr_free(&r);
    sd_diags_free(d);
}

/* A constant written with a sign ("-5") is a number too, and a constant flow can be set.
 * ENGINE BUG (found by this test): a negative constant such as <eqn>-5</eqn> parses as
 * NEG(5), not as a number, so it is not a constant and sd_sim_set refuses it. */
static void test_set_negative_constant(void **state)
{
    (void)state;
    static const char text[] = HEAD SPECS(0, 2, 1)
        VARS(AUX("neg", "-5") AUX("twice", "neg * 2")
             "<stock name=\"s\"><eqn>0</eqn><inflow>f</inflow></stock>\n" FLOW("f", "3"));
    run_t r = {0};
    r.m = load(text);
    sd_diags *d = sd_diags_new();
    sd_sim *s = sd_sim_new(r.m, NULL, d);
    assert_non_null(s);
    tr_run(s, &r);
    assert_close(tr_at(&r, 0, "twice"), -10, 0);
    assert_close(tr_at(&r, 2, "s"), 6, 0);
    assert_int_equal(sd_sim_set(s, "f", 4, d), SD_OK);
    tr_run(s, &r);
    assert_close(tr_at(&r, 2, "s"), 8, 0);
    int rc = sd_sim_set(s, "neg", 2, d);
    if (rc != SD_OK)
        sd_diags_print(d, stderr);
    assert_int_equal(rc, SD_OK);
    tr_run(s, &r);
    assert_close(tr_at(&r, 0, "twice"), 4, 0);
    sd_sim_free(s);
    sd_diags_free(d);
    tr_free(&r);
}

/* ---- non-negative stocks and flows ---- */

/* Euler: a non-negative stock's net flow is limited to -stock/DT, so the stock reaches 0 and
 * stays; its flows still show their computed values. */
static void test_non_negative_stock(void **state)
{
    (void)state;
    static const char text[] = HEAD SPECS(0, 6, 1)
        VARS("<stock name=\"a\"><eqn>10</eqn><outflow>out</outflow><non_negative/></stock>\n"
             "<stock name=\"b\"><eqn>10</eqn><outflow>out</outflow></stock>\n"
             "<stock name=\"c\"><eqn>1</eqn><inflow>in</inflow><outflow>out</outflow>"
             "<non_negative>true</non_negative></stock>\n"
             "<stock name=\"d\"><eqn>10</eqn><outflow>out</outflow>"
             "<non_negative>false</non_negative></stock>\n"
             FLOW("out", "4") FLOW("in", "1"));
    run_t r;
    run_text(text, &r);
    static const double a[] = {10, 6, 2, 0, 0, 0, 0};
    static const double c[] = {1, 0, 0, 0, 0, 0, 0}; /* net -3 limited to -1, then to 0 */
    assert_int_equal(r.nrows, 7);
    for (int i = 0; i < r.nrows; i++) {
        assert_close(tr_at(&r, i, "a"), a[i], 0);
        assert_close(tr_at(&r, i, "b"), 10 - 4.0 * i, 0);
        assert_close(tr_at(&r, i, "c"), c[i], 0);
        assert_close(tr_at(&r, i, "d"), 10 - 4.0 * i, 0);
        assert_close(tr_at(&r, i, "out"), 4, 0);
        assert_close(tr_at(&r, i, "in"), 1, 0);
    }
    tr_free(&r);

    /* dt 0.5: the limit is -stock/DT = -2 * stock */
    static const char half[] = HEAD SPECS(0, 2, 0.5)
        VARS("<stock name=\"a\"><eqn>3</eqn><outflow>out</outflow><non_negative/></stock>\n"
             FLOW("out", "4"));
    run_text(half, &r);
    static const double h[] = {3, 1, 0, 0, 0};
    assert_int_equal(r.nrows, 5);
    for (int i = 0; i < r.nrows; i++)
        assert_close(tr_at(&r, i, "a"), h[i], 0);
    tr_free(&r);
}

/* A non-negative flow is clamped at 0 (and shows 0); without the flag it goes negative. */
static void test_non_negative_flow(void **state)
{
    (void)state;
    static const char text[] = HEAD SPECS(0, 6, 1)
        VARS("<stock name=\"s\"><eqn>0</eqn><inflow>f</inflow><inflow>g</inflow></stock>\n"
             "<flow name=\"f\"><eqn>TIME - 3</eqn><non_negative/></flow>\n"
             FLOW("g", "TIME - 3"));
    run_t r;
    run_text(text, &r);
    double s = 0;
    for (int i = 0; i < r.nrows; i++) {
        double t = i, f = t > 3 ? t - 3 : 0;
        assert_close(tr_at(&r, i, "f"), f, 0);
        assert_close(tr_at(&r, i, "g"), t - 3, 0);
        assert_close(tr_at(&r, i, "s"), s, 1e-12);
        s += f + (t - 3);
    }
    tr_free(&r);

    /* a non-negative flow written as a negative number (passes today because "-2" is not
     * taken for a constant; it must keep passing once it is: see test_set_negative_constant) */
    static const char neg[] = HEAD SPECS(0, 2, 1)
        VARS("<stock name=\"s\"><eqn>5</eqn><inflow>f</inflow></stock>\n"
             "<flow name=\"f\"><eqn>-2</eqn><non_negative/></flow>\n");
    run_text(neg, &r);
    for (int i = 0; i < r.nrows; i++) {
        assert_close(tr_at(&r, i, "f"), 0, 0);
        assert_close(tr_at(&r, i, "s"), 5, 0);
    }
    tr_free(&r);
}

/* A constant non-negative flow set below 0 with sd_sim_set must still be clamped.
 * ENGINE BUG (found by this test): constants skip both programs, so the set value reaches
 * the flow and the stock without the clamp. */
static void test_non_negative_constant_flow_set(void **state)
{
    (void)state;
    static const char text[] = HEAD SPECS(0, 2, 1)
        VARS("<stock name=\"s\"><eqn>5</eqn><inflow>f</inflow></stock>\n"
             "<flow name=\"f\"><eqn>3</eqn><non_negative/></flow>\n");
    run_t r = {0};
    r.m = load(text);
    sd_sim *s = sd_sim_new(r.m, NULL, NULL);
    assert_non_null(s);
    assert_int_equal(sd_sim_set(s, "f", -2, NULL), SD_OK);
    tr_run(s, &r);
    assert_close(tr_at(&r, 0, "f"), 0, 0);
    assert_close(tr_at(&r, 2, "s"), 5, 0);
    sd_sim_free(s);
    tr_free(&r);
}

/* <behavior><non_negative/> makes every stock and flow non-negative unless a variable says
 * <non_negative>false</non_negative>: the conformance suite's tests/non_negative_all model,
 * with its values worked out by hand (they agree with the suite's output.tab). */
#define NN_ALL_VARS                                                                          \
    VARS(FLOW("OutFlow", "Time-20")                                                          \
         "<stock name=\"TestStock0\"><outflow>OutFlow</outflow><eqn>25</eqn></stock>\n"      \
         FLOW("if_else", "IF Time &gt; 10 THEN Time ELSE -Time")                             \
         "<stock name=\"TestStock2\"><outflow>if_else</outflow><eqn>10</eqn></stock>\n"      \
         "<stock name=\"TestStock3\"><outflow>if_else</outflow><eqn>10</eqn>"                \
         "<non_negative>false</non_negative></stock>\n"                                      \
         "<flow name=\"neg\"><eqn>-1</eqn><non_negative>false</non_negative></flow>\n")

static void check_nn_all(const run_t *r)
{
    assert_int_equal(r->nrows, 51);
    double s0 = 25, s2 = 10, s3 = 10;
    for (int i = 0; i < r->nrows; i++) {
        double t = i;
        double out = t > 20 ? t - 20 : 0, ie = t > 10 ? t : 0; /* flows clamped at 0 */
        assert_close(tr_at(r, i, "OutFlow"), out, 0);
        assert_close(tr_at(r, i, "if_else"), ie, 0);
        assert_close(tr_at(r, i, "neg"), -1, 0);
        assert_close(tr_at(r, i, "TestStock0"), s0, 0);
        assert_close(tr_at(r, i, "TestStock2"), s2, 0);
        assert_close(tr_at(r, i, "TestStock3"), s3, 0);
        s0 = s0 - out < 0 ? 0 : s0 - out;
        s2 = s2 - ie < 0 ? 0 : s2 - ie;
        s3 -= ie;
    }
    /* spot values of output.tab */
    assert_close(tr_at(r, 12, "TestStock2"), 0, 0);
    assert_close(tr_at(r, 12, "TestStock3"), -1, 0);
    assert_close(tr_at(r, 25, "TestStock0"), 15, 0);
    assert_close(tr_at(r, 28, "TestStock0"), 0, 0);
}

static void test_non_negative_behavior(void **state)
{
    (void)state;
    static const char all[] = HEAD SPECS(0, 50, 1)
        "<behavior><non_negative/></behavior>\n" NN_ALL_VARS;
    static const char kinds[] = HEAD SPECS(0, 50, 1)
        "<behavior><flow><non_negative/></flow><stock><non_negative/></stock></behavior>\n"
        NN_ALL_VARS;
    run_t r;
    run_text(all, &r);
    check_nn_all(&r);
    tr_free(&r);
    run_text(kinds, &r);
    check_nn_all(&r);
    tr_free(&r);

    /* no <behavior>: nothing is non-negative */
    static const char none[] = HEAD SPECS(0, 4, 1)
        VARS("<stock name=\"s\"><eqn>1</eqn><outflow>o</outflow></stock>\n" FLOW("o", "TIME - 1"));
    run_text(none, &r);
    double s = 1;
    for (int i = 0; i < r.nrows; i++) {
        assert_close(tr_at(&r, i, "o"), i - 1.0, 0);
        assert_close(tr_at(&r, i, "s"), s, 0);
        s -= i - 1.0;
    }
    assert_true(tr_at(&r, 4, "s") < 0);
    tr_free(&r);

    /* only stocks: the flow is not clamped */
    static const char stocks[] = HEAD SPECS(0, 4, 1)
        "<behavior><stock><non_negative/></stock></behavior>\n"
        VARS("<stock name=\"s\"><eqn>1</eqn><outflow>o</outflow></stock>\n" FLOW("o", "TIME - 1"));
    run_text(stocks, &r);
    static const double sv[] = {1, 2, 2, 1, 0}; /* at t = 3 the outflow 2 is limited to 1 */
    for (int i = 0; i < r.nrows; i++) {
        assert_close(tr_at(&r, i, "o"), i - 1.0, 0);
        assert_close(tr_at(&r, i, "s"), sv[i], 0);
    }
    tr_free(&r);
}

/* ---- STEP, PULSE and RAMP under RK4 ---- */

/* With RK4 and dt = 1, STEP(1, 0.5) is 0 through the step from 0 (0 + DT/2 is not past 0.5)
 * and 1 from the step at 1 on, for all four stages of each step: the stock gains exactly
 * h * dt per step after the switch. Evaluated at the stage times instead, the first step
 * would see the step at its midpoints and gain 5/6. */
static void test_step_held_rk4(void **state)
{
    (void)state;
    static const char text[] = HEAD SPECS_M("RK4", 0, 5, 1)
        VARS("<stock name=\"s\"><eqn>0</eqn><inflow>f</inflow></stock>\n"
             "<stock name=\"s2\"><eqn>0</eqn><inflow>f2</inflow></stock>\n"
             FLOW("f", "STEP(1, 0.5)") FLOW("f2", "STEP(3, 2)"));
    run_t r;
    run_text(text, &r);
    assert_int_equal(r.nrows, 6);
    for (int i = 0; i < r.nrows; i++) {
        double t = i;
        assert_close(tr_at(&r, i, "f"), t >= 1 ? 1 : 0, 0);
        assert_close(tr_at(&r, i, "s"), t >= 1 ? t - 1 : 0, 1e-12);
        assert_close(tr_at(&r, i, "f2"), t >= 2 ? 3 : 0, 0);
        assert_close(tr_at(&r, i, "s2"), t >= 2 ? 3 * (t - 2) : 0, 1e-12);
    }
    tr_free(&r);
}

/* PULSE(3, 2) with dt 0.5 is 6 through the whole step from 2 and 0 elsewhere; RAMP(1, 1) is
 * held at max(0, t_k - 1) through the step from t_k, so r(t) = dt * sum over steps before t
 * of max(0, t_k - 1) = (t - 1)(t - 1 - dt) / 2 for t >= 1 (not the exact (t - 1)^2 / 2). */
static void test_pulse_ramp_held_rk4(void **state)
{
    (void)state;
    static const char text[] = HEAD SPECS_M("RK4", 0, 4, 0.5)
        VARS("<stock name=\"p\"><eqn>0</eqn><inflow>pf</inflow></stock>\n"
             "<stock name=\"r\"><eqn>0</eqn><inflow>rf</inflow></stock>\n"
             FLOW("pf", "PULSE(3, 2)") FLOW("rf", "RAMP(1, 1)"));
    run_t r;
    run_text(text, &r);
    assert_int_equal(r.nrows, 9);
    const double dt = 0.5;
    for (int i = 0; i < r.nrows; i++) {
        double t = dt * i;
        assert_close(tr_at(&r, i, "pf"), fabs(t - 2) < 1e-9 ? 6 : 0, 0);
        assert_close(tr_at(&r, i, "p"), t > 2 + 1e-9 ? 3 : 0, 1e-12);
        assert_close(tr_at(&r, i, "rf"), t > 1 ? t - 1 : 0, 1e-12);
        assert_close(tr_at(&r, i, "r"), t >= 1 ? (t - 1) * (t - 1 - dt) / 2 : 0, 1e-12);
    }
    tr_free(&r);
}

/* TIME itself is not held: RK4 integrates s' = TIME exactly, s = t^2 / 2, and s' = TIME^3
 * exactly too (RK4 is exact for cubics: Simpson's rule per step). */
static void test_time_not_held_rk4(void **state)
{
    (void)state;
    static const char text[] = HEAD SPECS_M("RK4", 0, 3, 0.25)
        VARS("<stock name=\"s\"><eqn>0</eqn><inflow>f</inflow></stock>\n"
             "<stock name=\"c\"><eqn>0</eqn><inflow>g</inflow></stock>\n"
             FLOW("f", "TIME") FLOW("g", "TIME ^ 3"));
    run_t r;
    run_text(text, &r);
    assert_int_equal(r.nrows, 13);
    for (int i = 0; i < r.nrows; i++) {
        double t = 0.25 * i;
        assert_close(tr_at(&r, i, "s"), t * t / 2, 1e-12);
        assert_close(tr_at(&r, i, "c"), t * t * t * t / 4, 1e-12);
    }
    tr_free(&r);
}

/* ---- the Vensim dialect ---- */

#define DIALECT_VARS                                                                         \
    VARS(AUX("m7", "-7") AUX("i1", "INT(-2.5)") AUX("i2", "INT(2.5)")                        \
         AUX("r1", "m7 MOD 3") AUX("r2", "-7 MOD 3") AUX("r3", "MODULO(m7, 3)")              \
         AUX("r4", "7 MOD -3") AUX("r5", "MODULO(7.5, 2)"))

static void test_dialect(void **state)
{
    (void)state;
    static const char xmile[] = HEAD SPECS(0, 1, 1) DIALECT_VARS;
    static const char ventana[] = HEAD_VENDOR("Ventana Systems, Inc.") SPECS(0, 1, 1)
        DIALECT_VARS;
    static const char vensim_product[] =
        "<xmile xmlns=\"" NS "\" version=\"1.0\">\n"
        "<header><vendor>xmutil</vendor><product version=\"1\">Vensim DSS</product></header>\n"
        SPECS(0, 1, 1) DIALECT_VARS;
    run_t r;
    run_text(xmile, &r); /* floor and floored remainder */
    assert_close(tr_at(&r, 0, "i1"), -3, 0);
    assert_close(tr_at(&r, 0, "i2"), 2, 0);
    assert_close(tr_at(&r, 0, "r1"), 2, 0);
    assert_close(tr_at(&r, 0, "r2"), 2, 0); /* unary minus binds tighter: (-7) MOD 3 */
    assert_close(tr_at(&r, 0, "r3"), 2, 0);
    assert_close(tr_at(&r, 0, "r4"), -2, 0);
    assert_close(tr_at(&r, 0, "r5"), 1.5, 0);
    tr_free(&r);
    for (int k = 0; k < 2; k++) { /* truncation and truncated remainder */
        run_text(k == 0 ? ventana : vensim_product, &r);
        assert_close(tr_at(&r, 0, "i1"), -2, 0);
        assert_close(tr_at(&r, 0, "i2"), 2, 0);
        assert_close(tr_at(&r, 0, "r1"), -1, 0);
        assert_close(tr_at(&r, 0, "r2"), -1, 0);
        assert_close(tr_at(&r, 0, "r3"), -1, 0);
        assert_close(tr_at(&r, 0, "r4"), 1, 0);
        assert_close(tr_at(&r, 0, "r5"), 1.5, 0);
        tr_free(&r);
    }
}

/* ---- save intervals, dt and rows ---- */

static void check_times(const run_t *r, const double *want, int n)
{
    assert_int_equal(r->nrows, n);
    for (int i = 0; i < n; i++)
        assert_close(r->time[i], want[i], 1e-9);
}

static void test_saveper_sources(void **state)
{
    (void)state;
    static const double every2[] = {0, 2, 4, 6, 8, 10};
    static const double every1[] = {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10};
    /* xmutil's SAVEPER auxiliary, as a number and as an expression of constants */
    static const char aux[] = HEAD SPECS(0, 10, 0.5)
        VARS(AUX("SAVEPER", "2") AUX("x", "TIME"));
    static const char auxexpr[] = HEAD SPECS(0, 10, 0.5)
        VARS(AUX("SAVEPER", "TIME_STEP * 4") AUX("TIME STEP", "0.5") AUX("x", "TIME"));
    /* isee:save_interval on sim_specs */
    static const char isee[] = HEAD
        "<sim_specs isee:save_interval=\"2\"><start>0</start><stop>10</stop><dt>0.5</dt>"
        "</sim_specs>\n" VARS(AUX("x", "TIME"));
    /* sim_specs wins over the auxiliary */
    static const char both[] = HEAD
        "<sim_specs isee:save_interval=\"1\"><start>0</start><stop>10</stop><dt>0.5</dt>"
        "</sim_specs>\n" VARS(AUX("SAVEPER", "2") AUX("x", "TIME"));
    run_t r;
    run_text(aux, &r);
    check_times(&r, every2, 6);
    for (int i = 0; i < r.nrows; i++)
        assert_close(tr_at(&r, i, "x"), every2[i], 1e-12);
    tr_free(&r);
    run_text(auxexpr, &r);
    check_times(&r, every2, 6);
    tr_free(&r);
    run_text(isee, &r);
    check_times(&r, every2, 6);
    sd_specs sp;
    sd_model_specs(r.m, &sp);
    assert_close(sp.saveper, 2, 0);
    tr_free(&r);
    run_text(both, &r);
    check_times(&r, every1, 11);
    tr_free(&r);

    /* a SAVEPER that is a constant can be set like any other */
    memset(&r, 0, sizeof r);
    r.m = load(aux);
    sd_sim *s = sd_sim_new(r.m, NULL, NULL);
    assert_non_null(s);
    assert_int_equal(sd_sim_set(s, "saveper", 5, NULL), SD_OK);
    tr_run(s, &r);
    static const double every5[] = {0, 5, 10};
    check_times(&r, every5, 3);
    sd_sim_free(s);
    tr_free(&r);
}

static void test_reciprocal_dt(void **state)
{
    (void)state;
    static const char text[] = HEAD
        "<sim_specs><start>0</start><stop>1</stop><dt reciprocal=\"true\">4</dt></sim_specs>\n"
        VARS("<stock name=\"s\"><eqn>0</eqn><inflow>f</inflow></stock>\n" FLOW("f", "DT"));
    run_t r;
    run_text(text, &r);
    sd_specs sp;
    sd_model_specs(r.m, &sp);
    assert_close(sp.dt, 0.25, 0);
    static const double want[] = {0, 0.25, 0.5, 0.75, 1};
    check_times(&r, want, 5);
    for (int i = 0; i < r.nrows; i++) {
        assert_close(tr_at(&r, i, "f"), 0.25, 0);
        assert_close(tr_at(&r, i, "s"), 0.0625 * i, 1e-15);
    }
    tr_free(&r);
}

static void test_row_count(void **state)
{
    (void)state;
    run_t r;
    static const char q[] = HEAD SPECS(0, 10, 0.25) VARS(AUX("x", "TIME"));
    run_text(q, &r);
    assert_int_equal(r.nrows, 41);
    for (int i = 0; i < r.nrows; i++)
        assert_close(r.time[i], 0.25 * i, 1e-12);
    tr_free(&r);

    static const char s1[] = HEAD
        "<sim_specs isee:save_interval=\"1\"><start>0</start><stop>10</stop><dt>0.25</dt>"
        "</sim_specs>\n" VARS(AUX("x", "TIME"));
    run_text(s1, &r);
    assert_int_equal(r.nrows, 11);
    for (int i = 0; i < r.nrows; i++)
        assert_close(tr_at(&r, i, "x"), i, 1e-12);
    tr_free(&r);

    /* 3 does not divide 10: the final time is still a row */
    static const char s3[] = HEAD
        "<sim_specs isee:save_interval=\"3\"><start>0</start><stop>10</stop><dt>1</dt>"
        "</sim_specs>\n" VARS(AUX("x", "TIME"));
    static const double t3[] = {0, 3, 6, 9, 10};
    run_text(s3, &r);
    check_times(&r, t3, 5);
    assert_close(tr_at(&r, 4, "x"), 10, 0);
    tr_free(&r);

    /* dt 0.1 accumulates rounding, and still makes 11 rows ending at 1 */
    static const char tenth[] = HEAD SPECS(0, 1, 0.1) VARS(AUX("x", "TIME"));
    run_text(tenth, &r);
    assert_int_equal(r.nrows, 11);
    assert_close(r.time[10], 1, 1e-12);
    tr_free(&r);

    /* options override the model; RK4 saves the same rows */
    memset(&r, 0, sizeof r);
    r.m = load(q);
    sd_sim_options o;
    sd_sim_options_default(&o);
    o.saveper = 2.5;
    o.method = SD_RK4;
    sd_sim *s = sd_sim_new(r.m, &o, NULL);
    assert_non_null(s);
    tr_run(s, &r);
    static const double t25[] = {0, 2.5, 5, 7.5, 10};
    check_times(&r, t25, 5);
    sd_sim_free(s);
    tr_free(&r);
}

/* Runge-Kutta stages see the unlimited flows; the stock is clamped once the step is taken,
 * so a non-negative stock empties in one step as under Euler instead of shrinking forever. */
static void test_non_negative_stock_rk4(void **state)
{
    (void)state;
    static const char text[] = HEAD SPECS(0, 3, 1)
        VARS("<stock name=\"a\"><eqn>1</eqn><outflow>out</outflow><non_negative/></stock>\n"
             FLOW("out", "4"));
    run_t r;
    run_method(text, SD_RK4, &r);
    static const double a[] = {1, 0, 0, 0};
    assert_int_equal(r.nrows, 4);
    for (int i = 0; i < r.nrows; i++)
        assert_close(tr_at(&r, i, "a"), a[i], 0);
    tr_free(&r);
}

/* An adaptive run saves every point of the save grid and then the stop time itself, when the
 * stop time is off the grid (stop 1.1, save every 0.25). */
static void test_adaptive_stop_off_grid(void **state)
{
    (void)state;
    static const char text[] = HEAD SPECS(0, 1.1, 0.25)
        VARS("<stock name=\"a\"><eqn>0</eqn><inflow>in</inflow></stock>\n" FLOW("in", "1"));
    static const double t[] = {0, 0.25, 0.5, 0.75, 1.0, 1.1};
    for (int method = SD_RK45; method <= SD_CVODE_ADAMS; method++) {
        run_t r;
        run_method(text, method, &r);
        check_times(&r, t, 6);
        assert_close(tr_at(&r, 5, "a"), 1.1, 1e-9);
        tr_free(&r);
    }
}

/* The model's name is its header's <name>, trimmed; a model without one has none. */
static void test_model_name(void **state)
{
    (void)state;
    static const char named[] =
        "<xmile xmlns=\"" NS "\" version=\"1.0\">\n"
        "<header><name>\n  Teacup &amp; saucer </name><vendor>SIMPLE tests</vendor></header>\n"
        SPECS(0, 1, 1) VARS(AUX("a", "1"));
    static const char unnamed[] = HEAD SPECS(0, 1, 1) VARS(AUX("a", "1"));
    sd_model *m = load(named);
    assert_non_null(m);
    assert_string_equal(sd_model_name(m), "Teacup & saucer");
    sd_model_free(m);
    m = load(unnamed);
    assert_non_null(m);
    assert_null(sd_model_name(m));
    sd_model_free(m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_init_of_aux),
        cmocka_unit_test(test_init_of_stock),
        cmocka_unit_test(test_previous_euler),
        cmocka_unit_test(test_previous_breaks_loop),
        cmocka_unit_test(test_previous_with_saveper),
        cmocka_unit_test(test_previous_rk4),
        cmocka_unit_test(test_if_untaken_branch),
        cmocka_unit_test(test_if_untaken_init_previous),
        cmocka_unit_test(test_if_nested),
        cmocka_unit_test(test_lookup_forms),
        cmocka_unit_test(test_lookup_xpts_uneven),
        cmocka_unit_test(test_order_reverse_auxes),
        cmocka_unit_test(test_order_initial_values),
        cmocka_unit_test(test_set_constant),
        cmocka_unit_test(test_set_negative_constant),
        cmocka_unit_test(test_non_negative_stock),
        cmocka_unit_test(test_non_negative_stock_rk4),
        cmocka_unit_test(test_adaptive_stop_off_grid),
        cmocka_unit_test(test_non_negative_flow),
        cmocka_unit_test(test_non_negative_constant_flow_set),
        cmocka_unit_test(test_non_negative_behavior),
        cmocka_unit_test(test_step_held_rk4),
        cmocka_unit_test(test_pulse_ramp_held_rk4),
        cmocka_unit_test(test_time_not_held_rk4),
        cmocka_unit_test(test_dialect),
        cmocka_unit_test(test_saveper_sources),
        cmocka_unit_test(test_reciprocal_dt),
        cmocka_unit_test(test_row_count),
        cmocka_unit_test(test_model_name),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

/* test_delays.c: the delay and smooth builtins (SMTH1, SMTH3, SMTHN, DELAY1, DELAY3, DELAYN,
 * TREND, FORCST, DELAY) through the public API. Small XMILE models are loaded from buffers and
 * run; every saved row is checked against a value computed here: the Euler recurrence of the
 * structure the builtin stands for (fed with the input column the run wrote), a closed form
 * under RK4 with a small step, or another builtin that must give the identical number.
 */
#include "testutil.h"

#include "rows.h"

#include <stdlib.h>
#include <string.h>

#include "simple.h"
#include "testmodel.h"

#define NS "http://docs.oasis-open.org/xmile/ns/XMILE/v1.0"
#define HEAD                                                                                 \
    "<xmile xmlns=\"" NS "\" version=\"1.0\">\n"                                             \
    "<header><vendor>SIMPLE tests</vendor></header>\n"
#define VARS(body) "<model><variables>\n" body "</variables></model></xmile>\n"
#define SPECS_M(method, start, stop, dt)                                                     \
    "<sim_specs method=\"" method "\"><start>" #start "</start><stop>" #stop "</stop><dt>" #dt \
    "</dt></sim_specs>\n"
#define SPECS(start, stop, dt) SPECS_M("Euler", start, stop, dt)
#define AUX(name, eqn) "<aux name=\"" name "\"><eqn>" eqn "</eqn></aux>\n"
#define STOCK(name, eqn, inflow)                                                             \
    "<stock name=\"" name "\"><eqn>" eqn "</eqn><inflow>" inflow "</inflow></stock>\n"
#define FLOW(name, eqn) "<flow name=\"" name "\"><eqn>" eqn "</eqn></flow>\n"

/* ---- running a model and keeping every row ---- */

typedef tr_rows run_t; /* tests/rows.c keeps the rows */

/* Loads text and runs it with its own specs, or with step dt when dt > 0. */
static void run_dt(const char *text, double dt, run_t *r)
{
    memset(r, 0, sizeof *r);
    r->m = tm_load_buffer(text, strlen(text), "test.xmile");
    sd_sim_options o;
    sd_sim_options_default(&o);
    if (dt > 0)
        o.dt = dt;
    sd_sim *s = sd_sim_new(r->m, &o, NULL);
    assert_non_null(s);
    tr_run(s, r);
    sd_sim_free(s);
}

static void run_text(const char *text, run_t *r) { run_dt(text, 0, r); }

/* Asserts that columns a and b hold the identical number in every row. */
static void assert_same_columns(const run_t *r, const char *a, const char *b)
{
    for (int i = 0; i < r->nrows; i++)
        if (tr_at(r, i, a) != tr_at(r, i, b)) {
            print_error("row %d (time %g): %s = %.17g but %s = %.17g\n", i, r->time[i], a,
                        tr_at(r, i, a), b, tr_at(r, i, b));
            fail();
        }
}

/* ---- SMTH1, SMTH3, SMTHN ---- */

/* SMTH1 is S(n+1) = S(n) + dt (x(n) - S(n)) / T from x's initial value, whatever x does. */
static void test_smth1_euler_recurrence(void **state)
{
    (void)state;
    static const char text[] = HEAD SPECS(0, 20, 0.25)
        VARS(AUX("x", "STEP(1, 2) + RAMP(0.5, 6) - STEP(4, 12)") AUX("s", "SMTH1(x, 3)"));
    run_t r;
    run_text(text, &r);
    assert_int_equal(r.nrows, 81);
    double s = tr_at(&r, 0, "x");
    for (int i = 0; i < r.nrows; i++) {
        assert_close(tr_at(&r, i, "s"), s, 1e-12);
        s += 0.25 * (tr_at(&r, i, "x") - s) / 3;
    }
    tr_free(&r);
}

/* The error of a smoothed step against 1 - exp(-t/T) under RK4 falls as dt^4. */
static void test_smth1_rk4_closed_form(void **state)
{
    (void)state;
    static const char text[] = HEAD SPECS_M("RK4", 0, 10, 0.125)
        VARS(AUX("x", "1") AUX("s", "SMTH1(x, 2, 0)"));
    double worst[2] = {0, 0};
    for (int k = 0; k < 2; k++) {
        run_t r;
        run_dt(text, k ? 0.0625 : 0.125, &r);
        for (int i = 0; i < r.nrows; i++) {
            double e = fabs(tr_at(&r, i, "s") - (1 - exp(-r.time[i] / 2)));
            worst[k] = e > worst[k] ? e : worst[k];
        }
        tr_free(&r);
    }
    assert_true(worst[0] < 1e-6);
    assert_in_range((long)(worst[0] / worst[1] + 0.5), 12, 20); /* 2^4 = 16 */
}

/* Three stages of T/3 each: the step response is the Erlang-3 distribution function. */
static void test_smth3_closed_form(void **state)
{
    (void)state;
    static const char text[] = HEAD SPECS_M("RK4", 0, 20, 0.015625)
        VARS(AUX("x", "1") AUX("s", "SMTH3(x, 6, 0)"));
    run_t r;
    run_text(text, &r);
    for (int i = 0; i < r.nrows; i++) {
        double u = r.time[i] / 2;
        assert_close(tr_at(&r, i, "s"), 1 - exp(-u) * (1 + u + u * u / 2), 1e-9);
    }
    tr_free(&r);
}

static void test_smthn_equals_smth1_smth3(void **state)
{
    (void)state;
    static const char text[] = HEAD SPECS(0, 30, 0.5)
        VARS(AUX("x", "STEP(1, 1) + RAMP(0.5, 3) - STEP(10, 20)") AUX("T", "4 + STEP(2, 10)")
             AUX("a3", "SMTH3(x, T)") AUX("b3", "SMTHN(x, T, 3)")
             AUX("c3", "SMTH3(x, T, 2)") AUX("d3", "SMTHN(x, T, 3, 2)")
             AUX("a1", "SMTH1(x, T)") AUX("b1", "SMTHN(x, T, 1)")
             AUX("e3", "SMTHN(x, T, 2.6)") AUX("f3", "SMTHN(x, T, (1 + 2) * 1)"));
    run_t r;
    run_text(text, &r);
    assert_same_columns(&r, "a3", "b3");
    assert_same_columns(&r, "c3", "d3");
    assert_same_columns(&r, "a1", "b1");
    assert_same_columns(&r, "a3", "e3"); /* the order is rounded */
    assert_same_columns(&r, "a3", "f3"); /* and may be an expression of numbers */
    assert_close(tr_at(&r, 0, "c3"), 2, 0);
    assert_true(tr_at(&r, 60, "a3") != tr_at(&r, 60, "a1"));
    tr_free(&r);
}

/* SMTHN is n stages of T/n with the given initial value: the Euler recurrence of each. */
static void test_smthn_recurrence(void **state)
{
    (void)state;
    static const char text[] = HEAD SPECS(0, 12, 0.25)
        VARS(AUX("x", "STEP(3, 1)") AUX("s", "SMTHN(x, 2, 4, 5)"));
    run_t r;
    run_text(text, &r);
    double st[4] = {5, 5, 5, 5};
    for (int i = 0; i < r.nrows; i++) {
        assert_close(tr_at(&r, i, "s"), st[3], 1e-12);
        double in = tr_at(&r, i, "x"), next[4];
        for (int k = 0; k < 4; k++)
            next[k] = st[k] + 0.25 * ((k ? st[k - 1] : in) - st[k]) / 0.5;
        memcpy(st, next, sizeof st);
    }
    tr_free(&r);
}

/* A smooth is a stock, so it breaks a feedback loop: a = 10 - S, S' = (a - S) / 2. */
static void test_smooth_in_loop(void **state)
{
    (void)state;
    static const char text[] = HEAD SPECS(0, 10, 0.5) VARS(AUX("a", "10 - SMTH1(a, 2, 0)"));
    run_t r;
    run_text(text, &r);
    double s = 0;
    for (int i = 0; i < r.nrows; i++) {
        assert_close(tr_at(&r, i, "a"), 10 - s, 1e-12);
        s += 0.5 * ((10 - s) - s) / 2;
    }
    tr_free(&r);
}

/* ---- DELAY1, DELAY3, DELAYN ---- */

/* DELAY1 of a pulse: S(n+1) = S(n) + dt (x(n) - S(n) / T), the value S / T, and all of the
 * pulse's volume comes out. */
static void test_delay1_pulse(void **state)
{
    (void)state;
    static const char text[] = HEAD SPECS(0, 100, 0.25)
        VARS(AUX("x", "PULSE(10, 2)") AUX("y", "DELAY1(x, 4)"));
    run_t r;
    run_text(text, &r);
    double s = 0, in = 0, out = 0;
    for (int i = 0; i < r.nrows; i++) {
        assert_close(tr_at(&r, i, "y"), s / 4, 1e-12);
        in += 0.25 * tr_at(&r, i, "x");
        out += 0.25 * tr_at(&r, i, "y");
        s += 0.25 * (tr_at(&r, i, "x") - s / 4);
    }
    assert_close(in, 10, 1e-12);
    assert_close(out, 10, 1e-9);
    assert_close(tr_at(&r, 8, "y"), 0, 0); /* nothing before the pulse */
    assert_true(tr_at(&r, 9, "y") > 0);
    tr_free(&r);
}

/* DELAY3 of a unit pulse at t0 is the Erlang-3 density with mean T: h(u) = u^2 e^(-u/tau) /
 * (2 tau^3), tau = T/3. The pulse lasts one dt, so the response is h at the pulse's middle
 * up to dt^2. */
static void test_delay3_erlang_rk4(void **state)
{
    (void)state;
    static const char text[] = HEAD SPECS_M("RK4", 0, 30, 0.0078125)
        VARS(AUX("x", "PULSE(1, 1)") AUX("y", "DELAY3(x, 6)"));
    const double dt = 0.0078125, tau = 2;
    run_t r;
    run_text(text, &r);
    double peak = 0;
    for (int i = 0; i < r.nrows; i++) {
        double u = r.time[i] - 1 - dt / 2;
        if (r.time[i] <= 1) {
            assert_close(tr_at(&r, i, "y"), 0, 0);
            continue;
        }
        if (u < 0.5)
            continue; /* within a step or two of the pulse the shape is still the pulse's */
        double h = u * u * exp(-u / tau) / (2 * tau * tau * tau);
        assert_close(tr_at(&r, i, "y"), h, 2e-6);
        peak = h > peak ? h : peak;
    }
    assert_close(peak, exp(-2), 1e-5); /* h(2 tau) */
    tr_free(&r);
}

static void test_delayn_equals_delay1_delay3(void **state)
{
    (void)state;
    static const char text[] = HEAD SPECS(0, 30, 0.25)
        VARS(AUX("x", "STEP(3, 2) + RAMP(1, 5) - STEP(20, 15)") AUX("T", "2 + STEP(1, 6)")
             AUX("a1", "DELAY1(x, T)") AUX("b1", "DELAYN(x, T, 1)")
             AUX("c1", "DELAY1(x, T, 5)") AUX("d1", "DELAYN(x, T, 1, 5)")
             AUX("a3", "DELAY3(x, T)") AUX("b3", "DELAYN(x, T, 3)")
             AUX("c3", "DELAY3(x, T, 5)") AUX("d3", "DELAYN(x, T, 3, 5)"));
    run_t r;
    run_text(text, &r);
    assert_same_columns(&r, "a1", "b1");
    assert_same_columns(&r, "c1", "d1");
    assert_same_columns(&r, "a3", "b3");
    assert_same_columns(&r, "c3", "d3");
    assert_true(tr_at(&r, 40, "a1") != tr_at(&r, 40, "a3"));
    tr_free(&r);
}

/* DELAYN as the Euler recurrence of its n stocks, each draining at S_k / (T/n), starting at
 * initial * T/n. */
static void test_delayn_recurrence(void **state)
{
    (void)state;
    static const char text[] = HEAD SPECS(0, 20, 0.5)
        VARS(AUX("x", "STEP(2, 1) + RAMP(0.25, 4)") AUX("y", "DELAYN(x, 6, 4, 1.5)"));
    run_t r;
    run_text(text, &r);
    const double dl = 6.0 / 4;
    double st[4] = {1.5 * dl, 1.5 * dl, 1.5 * dl, 1.5 * dl};
    for (int i = 0; i < r.nrows; i++) {
        assert_close(tr_at(&r, i, "y"), st[3] / dl, 1e-12);
        double next[4];
        for (int k = 0; k < 4; k++)
            next[k] = st[k] + 0.5 * ((k ? st[k - 1] / dl : tr_at(&r, i, "x")) - st[k] / dl);
        memcpy(st, next, sizeof st);
    }
    tr_free(&r);
}

/* The initial-value arguments, and the defaults (input's initial value). With dt = T/3 under
 * Euler, DELAY3 shifts its contents one stage a step: the input appears after three steps. */
static void test_initial_values(void **state)
{
    (void)state;
    static const char text[] = HEAD SPECS(0, 5, 1)
        VARS(AUX("x", "1") AUX("r", "3 + TIME")
             AUX("s1", "SMTH1(x, 2, 5)") AUX("s3", "SMTH3(x, 2, 5)") AUX("sn", "SMTHN(x, 2, 4, 5)")
             AUX("d1", "DELAY1(x, 2, 7)") AUX("d3", "DELAY3(x, 3, 7)")
             AUX("dn", "DELAYN(x, 4, 2, 7)") AUX("s1r", "SMTH1(r, 2)")
             AUX("d1r", "DELAY1(r, 2)") AUX("d3r", "DELAY3(r, 3)") AUX("k3", "DELAY3(3, 2)"));
    run_t r;
    run_text(text, &r);
    assert_close(tr_at(&r, 0, "s1"), 5, 0);
    assert_close(tr_at(&r, 0, "s3"), 5, 0);
    assert_close(tr_at(&r, 0, "sn"), 5, 0);
    assert_close(tr_at(&r, 0, "d1"), 7, 0);
    assert_close(tr_at(&r, 0, "dn"), 7, 0);
    static const double d3[] = {7, 7, 7, 1, 1, 1};
    for (int i = 0; i < 6; i++)
        assert_close(tr_at(&r, i, "d3"), d3[i], 1e-12);
    assert_close(tr_at(&r, 1, "d1"), 7 + (1 - 7) / 2.0, 1e-12); /* S = 14 + (1 - 7) */
    assert_close(tr_at(&r, 0, "s1r"), 3, 0);
    assert_close(tr_at(&r, 0, "d1r"), 3, 0);
    assert_close(tr_at(&r, 0, "d3r"), 3, 0);
    for (int i = 0; i < r.nrows; i++)
        assert_close(tr_at(&r, i, "k3"), 3, 1e-12); /* a constant input is in equilibrium */
    tr_free(&r);
}

/* An argument that is itself a delay is evaluated once, like a variable holding it. */
static void test_nested(void **state)
{
    (void)state;
    static const char text[] = HEAD SPECS(0, 20, 0.5)
        VARS(AUX("x", "STEP(2, 1)") AUX("d", "DELAY1(x, 2)") AUX("a", "SMTH1(d, 3)")
             AUX("b", "SMTH1(DELAY1(x, 2), 3)") AUX("c", "DELAY3(SMTH1(d, 3) * 2, 1 + 1) / 2")
             AUX("e", "DELAY3(a * 2, 2) / 2"));
    run_t r;
    run_text(text, &r);
    assert_same_columns(&r, "a", "b");
    assert_same_columns(&r, "c", "e");
    tr_free(&r);
}

static void test_order_errors(void **state)
{
    (void)state;
    tm_load_fails(HEAD SPECS(0, 5, 1)
                  VARS(AUX("x", "1") AUX("s", "SMTHN(x, 2, RANDOM(1, 3))")),
                  "SMTHN's order must be a number known at the initial time (constants and "
                  "time functions)");
    tm_load_fails(HEAD SPECS(0, 5, 1) VARS(AUX("x", "1") AUX("s", "DELAYN(x, 2, 0)")),
                  "DELAYN's order must be at least 1, not 0");
    tm_load_fails(HEAD SPECS(0, 5, 1) VARS(AUX("x", "1") AUX("s", "DELAYN(x, 2, 1001)")),
                  "DELAYN's order is 1001, more than the limit delay-order=1000 (raise it with "
                  "--limit delay-order=N)");
    /* the order is its value at the initial time: TIME there is 0 */
    tm_load_fails(HEAD SPECS(0, 5, 1) VARS(AUX("x", "1") AUX("s", "DELAYN(x, 2, TIME)")),
                  "DELAYN's order must be at least 1, not 0");
    tm_load_fails(HEAD SPECS(0, 5, 1) VARS(AUX("x", "1") AUX("s", "SMTH1(x)")),
                  "SMTH1 takes 2 to 3 arguments, not 1");
}

/* A negative delay or averaging time, or PULSE interval, has no meaning (accepted before:
 * the delay's stocks ran away, PULSE pulsed once): refused where it is written as a number,
 * and when it is computed, the run stops naming the variable the moment it is negative. */
static void test_negative_times(void **state)
{
    (void)state;
    static const struct {
        const char *eqn;  /* the call */
        const char *arg;  /* the argument refused, where the message points */
        const char *want; /* the message */
    } cases[] = {
        {"DELAY1(x, -3)", "-3", "DELAY1's delay time must not be negative, not -3"},
        {"DELAY3(x, 2 - 5)", "2 - 5", "DELAY3's delay time must not be negative, not -3"},
        {"DELAYN(x, -1, 4)", "-1", "DELAYN's delay time must not be negative, not -1"},
        {"SMTH1(x, -0.5)", "-0.5", "SMTH1's averaging time must not be negative, not -0.5"},
        {"TREND(x, -1)", "-1", "TREND's averaging time must not be negative, not -1"},
        {"PULSE(1, 2, -1)", "-1", "PULSE's interval must not be negative, not -1"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        char text[1024], want[400];
        snprintf(text, sizeof text, HEAD SPECS(0, 5, 1) VARS(AUX("x", "1") "%s"),
                 "<aux name=\"d\"><eqn>");
        snprintf(text + strlen(text) - strlen("</variables></model></xmile>\n"), 400,
                 "%s</eqn></aux>\n</variables></model></xmile>\n", cases[i].eqn);
        /* line 6, after '<aux name="d"><eqn>' (19 characters) */
        snprintf(want, sizeof want, "test.xmile:6:%d: error: in 'd': %s",
                 20 + (int)(strstr(cases[i].eqn, cases[i].arg) - cases[i].eqn), cases[i].want);
        sd_diags *d = sd_diags_new();
        sd_model *m = NULL;
        assert_int_equal(sd_model_load_buffer(text, strlen(text), "test.xmile", d, &m),
                         SD_EMODEL);
        if (sd_diags_count(d) != 1 || strcmp(sd_diags_message(d, 0), want) != 0) {
            sd_diags_print(d, stderr);
            fail_msg("%s: expected %s", cases[i].eqn, want);
        }
        sd_diags_free(d);
    }
    /* computed: 5.5 - TIME turns negative after time 5 (at 5 it is 0.5, not 0, which would
     * divide by zero first). DELAY1's output is the outflow, NaN at once; SMTH1's is the stock,
     * which takes the NaN flow one step later. */
    static const struct {
        const char *eqn;  /* the call */
        const char *when; /* the message's end */
    } computed[] = {
        {"DELAY1(x, t)", "in 'd': value is NaN at time 6"},
        {"SMTH1(x, t)", "in 'd': value is NaN at time 7"},
        {"PULSE(1, 1, t)", "in 'd': value is NaN at time 6"},
    };
    for (size_t i = 0; i < sizeof computed / sizeof computed[0]; i++) {
        char text[1024];
        snprintf(text, sizeof text,
                 HEAD SPECS(0, 10, 1) VARS(AUX("x", "1") AUX("t", "5.5 - TIME") "<aux name=\"d\">"
                                                                            "<eqn>%s</eqn></aux>"),
                 computed[i].eqn);
        sd_model *m = tm_load_buffer(text, strlen(text), "test.xmile");
        sd_diags *d = sd_diags_new();
        sd_sim *s = sd_sim_new(m, NULL, d);
        assert_non_null(s);
        assert_int_equal(sd_sim_run(s, NULL, NULL, d), SD_ERUN);
        if (sd_diags_count(d) != 1 || !strstr(sd_diags_message(d, 0), computed[i].when)) {
            sd_diags_print(d, stderr);
            fail_msg("%s", computed[i].eqn);
        }
        sd_sim_free(s);
        sd_model_free(m);
        sd_diags_free(d);
    }
}

/* ---- TREND, FORCST ---- */

/* For a ramp x = a + b t the smooth settles at x - b T, so TREND tends to b / (x - b T). */
static void test_trend_ramp(void **state)
{
    (void)state;
    static const char text[] = HEAD SPECS(0, 60, 0.5)
        VARS(AUX("x", "10 + 2 * TIME") AUX("tr", "TREND(x, 3)"));
    run_t r;
    run_text(text, &r);
    assert_close(tr_at(&r, 0, "tr"), 0, 0); /* the smooth starts at x */
    int last = r.nrows - 1;
    assert_close(r.time[last], 60, 0);
    assert_close_rel(tr_at(&r, last, "tr"), 2 / (10 + 2 * 60.0 - 6), 1e-7);
    /* and it is already close ten averaging times in */
    assert_close_rel(tr_at(&r, 60, "tr"), 2 / (10 + 2 * 30.0 - 6), 1e-3);
    tr_free(&r);
}

/* The initial trend g sets the smooth's start to x / (1 + g T): with g = b / (x0 - b T) it
 * starts settled, so the trend is b / (x - b T) from the first row. FORCST extrapolates x by
 * the trend over the horizon. */
static void test_trend_initial_and_forcst(void **state)
{
    (void)state;
    static const char text[] = HEAD SPECS(0, 20, 0.5)
        VARS(AUX("x", "10 + 2 * TIME") AUX("tr", "TREND(x, 3, 0.5)")
             AUX("f", "FORCST(x, 3, 5, 0.5)") AUX("f0", "FORCST(x, 3, 5)"));
    run_t r;
    run_text(text, &r);
    for (int i = 0; i < r.nrows; i++) {
        double x = 10 + 2 * r.time[i], g = 2 / (x - 6);
        assert_close(tr_at(&r, i, "x"), x, 1e-12);
        assert_close(tr_at(&r, i, "tr"), g, 1e-12);
        assert_close(tr_at(&r, i, "f"), x * (1 + 5 * g), 1e-10);
    }
    assert_close(tr_at(&r, 0, "tr"), 0.5, 1e-15);
    assert_close(tr_at(&r, 0, "f0"), 10, 0); /* no trend yet */
    assert_close(tr_at(&r, 1, "f0"), 11 * (1 + 5 * (11 - 10.0) / (10.0 * 3)), 1e-12);
    tr_free(&r);
}

/* ---- DELAY ---- */

/* The pipeline delay of a ramp is the ramp shifted by the delay time; before that it is the
 * initial value, by default the input's own. A delay between samples interpolates, exactly
 * for a ramp. */
static void test_delay_ramp(void **state)
{
    (void)state;
    static const char text[] = HEAD SPECS(0, 12, 0.5)
        VARS(AUX("x", "1 + 2 * TIME") AUX("y", "DELAY(x, 3)") AUX("z", "DELAY(x, 3, -5)")
             AUX("w", "DELAY(x, 2.25)") AUX("T", "3 + STEP(1, 8)") AUX("v", "DELAY(x, T)"));
    run_t r;
    run_text(text, &r);
    assert_int_equal(r.nrows, 25);
    for (int i = 0; i < r.nrows; i++) {
        double t = r.time[i];
        assert_close(tr_at(&r, i, "y"), t >= 3 ? 1 + 2 * (t - 3) : 1, 1e-12);
        assert_close(tr_at(&r, i, "z"), t >= 3 ? 1 + 2 * (t - 3) : -5, 1e-12);
        assert_close(tr_at(&r, i, "w"), t >= 2.25 ? 1 + 2 * (t - 2.25) : 1, 1e-12);
        double dl = t >= 8 ? 4 : 3; /* the delay time may vary */
        assert_close(tr_at(&r, i, "v"), t >= dl ? 1 + 2 * (t - dl) : 1, 1e-12);
    }
    tr_free(&r);
}

/* Under RK4 the stages between samples read the interpolated history: a stock integrating
 * DELAY(TIME, 1) is (t - 1)^2 / 2 after t = 1, exactly, as the integrand is piecewise linear
 * with its kink on a step. */
static void test_delay_rk4(void **state)
{
    (void)state;
    static const char text[] = HEAD SPECS_M("RK4", 0, 6, 0.25)
        VARS(STOCK("s", "0", "f") FLOW("f", "DELAY(TIME, 1)"));
    run_t r;
    run_text(text, &r);
    for (int i = 0; i < r.nrows; i++) {
        double t = r.time[i];
        assert_close(tr_at(&r, i, "s"), t > 1 ? (t - 1) * (t - 1) / 2 : 0, 1e-12);
        assert_close(tr_at(&r, i, "f"), t > 1 ? t - 1 : 0, 1e-12);
    }
    tr_free(&r);
}

/* Each run starts afresh: a second run of the same simulation repeats the first. */
static void test_delay_rerun(void **state)
{
    (void)state;
    static const char text[] = HEAD SPECS(0, 10, 1)
        VARS(AUX("x", "TIME * TIME") AUX("y", "DELAY(x, 2, 7)"));
    sd_diags *d = sd_diags_new();
    run_t r;
    memset(&r, 0, sizeof r);
    r.m = tm_load_buffer(text, strlen(text), "test.xmile");
    r.ncols = sd_model_var_count(r.m);
    sd_sim *s = sd_sim_new(r.m, NULL, d);
    assert_non_null(s);
    for (int k = 0; k < 2; k++) {
        r.nrows = 0;
        assert_int_equal(sd_sim_run(s, tr_keep_row, &r, d), SD_OK);
        assert_int_equal(r.nrows, 11);
        for (int i = 0; i < r.nrows; i++)
            assert_close(tr_at(&r, i, "y"), i >= 2 ? (i - 2.0) * (i - 2.0) : 7, 0);
    }
    sd_sim_free(s);
    sd_diags_free(d);
    tr_free(&r);
}

/* The history is as long as the delay needs: a delay of 10 time units at DT 0.001 (10 000
 * steps, ten times what a fixed ring of 1024 samples held) is the input shifted by 10, by
 * DELAY and by Vensim's DELAY FIXED (as xmutil writes it, once held to 4096 steps),
 * exactly at each step for TIME^2 and for SIN(TIME) (their samples are read back unchanged),
 * and the initial value before that. */
static void test_delay_long(void **state)
{
    (void)state;
    static const char text[] = HEAD SPECS(0, 25, 0.001)
        VARS(AUX("x", "TIME * TIME") AUX("y", "DELAY(x, 10)") AUX("s", "SIN(TIME)")
             AUX("z", "DELAY(s, 10, -1)") AUX("f", "DELAY_FIXED(s, 10, -1)"));
    run_t r;
    run_text(text, &r);
    assert_int_equal(r.nrows, 25001);
    for (int i = 0; i < r.nrows; i++) {
        double t = r.time[i];
        int back = i - 10000; /* the row 10 time units earlier */
        assert_close(tr_at(&r, i, "y"), back >= 0 ? tr_at(&r, back, "x") : 0, 0);
        assert_close(tr_at(&r, i, "z"), back >= 0 ? tr_at(&r, back, "s") : -1, 0);
        assert_close(tr_at(&r, i, "f"), back >= 0 ? tr_at(&r, back, "s") : -1, 0);
        if (back >= 0)
            assert_close(tr_at(&r, i, "y"), (t - 10) * (t - 10), 1e-9);
    }
    tr_free(&r);
}

/* A delay time that jumps up reaches back into the history: x(t - 12) from time 15 in a run
 * short enough for the whole history to be kept; in a long run, a jump past what the ring
 * keeps (4096 steps at least, twice the initial delay) stops the run naming the variable
 * instead of giving a value from another time. */
static void test_delay_jump(void **state)
{
    (void)state;
    static const char text[] = HEAD SPECS(0, 30, 0.25)
        VARS(AUX("x", "1 + 2 * TIME") AUX("T", "2 + STEP(10, 15)") AUX("y", "DELAY(x, T)"));
    run_t r;
    run_text(text, &r);
    for (int i = 0; i < r.nrows; i++) {
        double t = r.time[i], d = t >= 15 ? 12 : 2;
        assert_close(tr_at(&r, i, "y"), t >= d ? 1 + 2 * (t - d) : 1, 1e-12);
    }
    tr_free(&r);

    static const char lost[] = HEAD SPECS(0, 20, 0.001)
        VARS(AUX("x", "TIME") AUX("T", "1 + STEP(9, 15)") AUX("y", "DELAY(x, T)"));
    sd_diags *d = sd_diags_new();
    sd_model *m = tm_load_buffer(lost, strlen(lost), "test.xmile");
    sd_sim *s = sd_sim_new(m, NULL, d);
    assert_non_null(s);
    assert_int_equal(sd_sim_run(s, NULL, NULL, d), SD_ERUN);
    assert_int_equal(sd_diags_count(d), 1);
    assert_non_null(strstr(sd_diags_message(d, 0), "in 'y': value is NaN at time 15"));
    sd_sim_free(s);
    sd_model_free(m);
    sd_diags_free(d);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_smth1_euler_recurrence),
        cmocka_unit_test(test_smth1_rk4_closed_form),
        cmocka_unit_test(test_smth3_closed_form),
        cmocka_unit_test(test_smthn_equals_smth1_smth3),
        cmocka_unit_test(test_smthn_recurrence),
        cmocka_unit_test(test_smooth_in_loop),
        cmocka_unit_test(test_delay1_pulse),
        cmocka_unit_test(test_delay3_erlang_rk4),
        cmocka_unit_test(test_delayn_equals_delay1_delay3),
        cmocka_unit_test(test_delayn_recurrence),
        cmocka_unit_test(test_initial_values),
        cmocka_unit_test(test_nested),
        cmocka_unit_test(test_order_errors),
        cmocka_unit_test(test_negative_times),
        cmocka_unit_test(test_trend_ramp),
        cmocka_unit_test(test_trend_initial_and_forcst),
        cmocka_unit_test(test_delay_ramp),
        cmocka_unit_test(test_delay_rk4),
        cmocka_unit_test(test_delay_rerun),
        cmocka_unit_test(test_delay_long),
        cmocka_unit_test(test_delay_jump),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

/* test_blocks.c: the scalar builtin blocks (blocks/) against values worked out by hand or
 * read from the conformance suite's expected outputs, and the registry's promises about them.
 *
 * The lowering blocks (init, previous, lookup, if_then_else) need the compiler and are not
 * covered here.
 */
#include "testutil.h"

#include "block.h"

#include <ctype.h>
#include <string.h>

/* The evaluating blocks this file covers, by canonical name. */
static const char *const scalar_blocks[] = {
    "abs",  "sqrt",  "exp",   "ln",   "log10", "sin",       "cos",      "tan",  "arcsin", "arccos",
    "arctan", "sinh", "cosh", "tanh", "int",   "min",       "max",      "pi",   "inf",    "time",
    "dt",   "starttime", "stoptime", "step", "ramp", "pulse", "safediv", "modulo", "integer",
};
#define N_SCALAR ((int)(sizeof scalar_blocks / sizeof scalar_blocks[0]))

/* Those whose value moves with the run's clock even for constant arguments (DT, STARTTIME and
 * STOPTIME do not: they are fixed for a run). */
static const char *const time_varying[] = {"time", "step", "ramp", "pulse"};

/* Context of an evaluation at step time st and stage time t, with step dt; the run goes from
 * 0 to 30. */
static bk_ctx at(double st, double t, double dt)
{
    bk_ctx c = {.time = t, .step_time = st, .dt = dt, .start = 0, .stop = 30};
    return c;
}

/* Evaluates block `name` on n arguments, failing the test when the block is missing, lowers
 * instead, or does not accept n arguments. */
static double call_n(const bk_ctx *c, const char *name, const double *args, int n)
{
    const bk_block *b = bk_find(name);

    assert_non_null(b);
    assert_non_null(b->eval);
    assert_in_range(n, b->min_args, b->max_args);
    return b->eval(c, args, n);
}

static const double no_args[1];
#define CALL(c, name, ...)                                                                     \
    call_n((c), (name), (const double[]){__VA_ARGS__},                                       \
           (int)(sizeof((const double[]){__VA_ARGS__}) / sizeof(double)))
#define CALL0(c, name) call_n((c), (name), no_args, 0)

/* A context for the blocks that ignore time. */
static const bk_ctx *plain_ctx(void)
{
    static const bk_ctx c = {.time = 0, .step_time = 0, .dt = 1, .start = 0, .stop = 1};
    return &c;
}
#define F1(name, x) CALL(plain_ctx(), (name), (x))
#define F2(name, a, b) CALL(plain_ctx(), (name), (a), (b))

static const double PI_ = 3.141592653589793; /* the double nearest pi */

/* ---- registry ---- */

static void test_registry_entries(void **state)
{
    (void)state;
    for (int k = 0; k < N_SCALAR; k++) {
        const char *name = scalar_blocks[k];
        const bk_block *b = bk_find(name);
        char upper[32];
        size_t len = strlen(name);

        assert_non_null(b);
        assert_string_equal(b->name, name);
        for (const char *p = b->name; *p; p++)
            assert_true(islower((unsigned char)*p) || isdigit((unsigned char)*p) || *p == '_');
        assert_true(b->min_args >= 0);
        assert_true(b->min_args <= b->max_args);
        assert_true((b->eval != NULL) != (b->lower != NULL));
        /* The synopsis starts with the name as users write it: "ABS(x): ..." */
        assert_non_null(b->synopsis);
        assert_true(len < sizeof upper);
        for (size_t i = 0; i <= len; i++)
            upper[i] = (char)toupper((unsigned char)name[i]);
        assert_memory_equal(b->synopsis, upper, len);
        assert_true(b->synopsis[len] == '(' || b->synopsis[len] == ':');
    }
    assert_null(bk_find("ABS")); /* canonical names only */
    assert_null(bk_find("no_such_block"));
    assert_null(bk_find(""));
}

static void test_registry_flags_and_arity(void **state)
{
    (void)state;
    for (int k = 0; k < N_SCALAR; k++) {
        const bk_block *b = bk_find(scalar_blocks[k]);
        int tv = 0;
        for (size_t j = 0; j < sizeof time_varying / sizeof time_varying[0]; j++)
            tv |= strcmp(time_varying[j], b->name) == 0;
        assert_int_equal((b->flags & BK_TIME_VARYING) != 0, tv);
    }
    assert_int_equal(bk_find("pi")->max_args, 0);
    assert_int_equal(bk_find("min")->min_args, 2);
    assert_int_equal(bk_find("ramp")->min_args, 2);
    assert_int_equal(bk_find("ramp")->max_args, 3);
    assert_int_equal(bk_find("pulse")->max_args, 3);
    assert_int_equal(bk_find("safediv")->max_args, 3);
    assert_int_equal(bk_find("modulo")->max_args, 2);
}

static void test_registry_all(void **state)
{
    int count = -1;
    const bk_block *const *all = bk_all(&count);

    (void)state;
    assert_non_null(all);
    assert_true(count >= N_SCALAR);
    /* Every entry is findable under its own name, and no name is listed twice. */
    for (int i = 0; i < count; i++) {
        assert_non_null(all[i]->name);
        assert_ptr_equal(bk_find(all[i]->name), all[i]);
        for (int j = i + 1; j < count; j++)
            assert_string_not_equal(all[i]->name, all[j]->name);
    }
    for (int k = 0; k < N_SCALAR; k++) {
        int seen = 0;
        for (int i = 0; i < count; i++)
            seen += all[i] == bk_find(scalar_blocks[k]);
        assert_int_equal(seen, 1);
    }
}

/* ---- mathematical functions ---- */

static void test_abs_sqrt(void **state)
{
    (void)state;
    assert_close(F1("abs", -2.5), 2.5, 0);
    assert_close(F1("abs", 3), 3, 0);
    assert_close(F1("abs", -10), 10, 0); /* tests/abs starts at StockA = -10 */
    assert_false(signbit(F1("abs", -0.0)));
    assert_true(isnan(F1("abs", NAN)));
    assert_close(F1("sqrt", 16), 4, 0);
    assert_close(F1("sqrt", 0.25), 0.5, 0);
    assert_close(F1("sqrt", 2), 1.4142135623730951, 1e-16);
    assert_true(isnan(F1("sqrt", -1))); /* not hidden: the engine stops on it */
}

static void test_exp_logs(void **state)
{
    (void)state;
    assert_close(F1("exp", 0), 1, 0);
    assert_close_rel(F1("exp", 1), 2.718281828459045, 1e-15);
    assert_close_rel(F1("exp", -2), 0.1353352832366127, 1e-15);
    assert_true(isinf(F1("exp", 1000)));
    assert_close(F1("ln", 1), 0, 0);
    assert_close(F1("ln", 2.718281828459045), 1, 1e-15);
    assert_close(F1("ln", 0.0001), -9.210340371976182, 1e-14); /* 4 * ln(10) */
    assert_true(isinf(F1("ln", 0)) && F1("ln", 0) < 0);
    assert_true(isnan(F1("ln", -1)));
    assert_close(F1("log10", 1000), 3, 0);
    assert_close(F1("log10", 0.001), -3, 1e-15);
    assert_close(F1("log10", 2), 0.3010299956639812, 1e-16);
    assert_true(isinf(F1("log10", 0)) && F1("log10", 0) < 0);
    assert_true(isnan(F1("log10", -5)));
}

static void test_trig(void **state)
{
    (void)state;
    /* Known angles, in radians. */
    assert_close(F1("sin", PI_ / 6), 0.5, 1e-15);
    assert_close(F1("sin", PI_ / 2), 1, 1e-15);
    assert_close(F1("sin", PI_), 0, 1e-15);
    assert_close(F1("cos", PI_ / 3), 0.5, 1e-15);
    assert_close(F1("cos", PI_), -1, 1e-15);
    assert_close(F1("cos", 0), 1, 0);
    assert_close(F1("tan", PI_ / 4), 1, 1e-15);
    assert_close(F1("tan", -PI_ / 4), -1, 1e-15);
    /* tests/trig/output.csv at StockA = -10 (six digits there). */
    assert_close(F1("sin", -10), 0.544021, 1e-6);
    assert_close(F1("cos", -10), -0.839072, 1e-6);
    assert_close(F1("tan", -10), -0.648361, 1e-6);
    /* and the inverses of those: back into their principal ranges, 10 - 3 pi, 4 pi - 10 and
     * 3 pi - 10, which the file gives as 0.575222, 2.56637 and -0.575222. */
    assert_close(F1("arcsin", F1("sin", -10)), 10 - 3 * PI_, 1e-14);
    assert_close(F1("arccos", F1("cos", -10)), 4 * PI_ - 10, 1e-14);
    assert_close(F1("arctan", F1("tan", -10)), 3 * PI_ - 10, 1e-14);
    assert_close(F1("arcsin", F1("sin", -10)), 0.575222, 1e-6);
    assert_close(F1("arccos", F1("cos", -10)), 2.56637, 1e-5);
    /* Inverses at known values. */
    assert_close(F1("arcsin", 0.5), 0.5235987755982988, 1e-15); /* pi/6 */
    assert_close(F1("arcsin", -1), -1.5707963267948966, 1e-15);
    assert_close(F1("arccos", 0.5), 1.0471975511965976, 1e-15); /* pi/3 */
    assert_close(F1("arccos", -1), PI_, 1e-15);
    assert_close(F1("arccos", 1), 0, 0);
    assert_close(F1("arctan", 1), 0.7853981633974483, 1e-15); /* pi/4 */
    assert_close(F1("arctan", -INFINITY), -1.5707963267948966, 1e-15);
    assert_true(isnan(F1("arcsin", 1.5)));
    assert_true(isnan(F1("arccos", -2)));
}

static void test_hyperbolic(void **state)
{
    (void)state;
    /* (e - 1/e) / 2, (e + 1/e) / 2 and their ratio. */
    assert_close(F1("sinh", 1), 1.1752011936438014, 1e-15);
    assert_close(F1("cosh", 1), 1.5430806348152437, 1e-15);
    assert_close(F1("cosh", -1), 1.5430806348152437, 1e-15);
    assert_close(F1("tanh", 1), 0.7615941559557649, 1e-15);
    assert_close(F1("sinh", 0), 0, 0);
    assert_close(F1("cosh", 0), 1, 0);
    assert_close(F1("tanh", -50), -1, 1e-15); /* saturates, never overflows */
    assert_true(isinf(F1("cosh", 1000)));
}

static void test_int(void **state)
{
    (void)state;
    assert_close(F1("int", 2.7), 2, 0);
    assert_close(F1("int", 3), 3, 0);
    assert_close(F1("int", 0), 0, 0);
    assert_close(F1("int", -2.5), -3, 0); /* floor, not truncation */
    assert_close(F1("int", -3), -3, 0);
    assert_close(F1("int", -0.1), -1, 0);
    /* tests/builtin_int: INT(TIME) at -19.875 is -20, at 19.875 is 19. */
    assert_close(F1("int", -19.875), -20, 0);
    assert_close(F1("int", 19.875), 19, 0);
    assert_close(F1("int", 1e300), 1e300, 0);
}

/* Vensim's INTEGER truncates towards zero (and the Vensim dialect's INT with it). */
static void test_integer(void **state)
{
    (void)state;
    assert_close(F1("integer", 2.7), 2, 0);
    assert_close(F1("integer", -2.5), -2, 0);
    assert_close(F1("integer", -9.9), -9, 0); /* tests/rounding, from Vensim */
    assert_close(F1("integer", -0.1), 0, 0);
    assert_close(F1("integer", 3), 3, 0);
}

static void test_min_max(void **state)
{
    (void)state;
    assert_close(F2("min", 1, 2), 1, 0);
    assert_close(F2("min", 2, 1), 1, 0);
    assert_close(F2("min", -3, -7), -7, 0);
    assert_close(F2("max", -3, -7), -3, 0);
    assert_close(F2("max", 0, 5), 5, 0); /* tests/builtin_max: MAX(Time, 5) at 0 */
    assert_close(F2("min", 2, 5), 2, 0); /* tests/builtin_min: MIN(Time, 5) at 2 */
    assert_close(F2("max", -INFINITY, 1), 1, 0);
    /* NaN is kept, unlike fmin/fmax. */
    assert_true(isnan(F2("min", NAN, 1)));
    assert_true(isnan(F2("min", 1, NAN)));
    assert_true(isnan(F2("max", NAN, 1)));
    assert_true(isnan(F2("max", 1, NAN)));
}

static void test_constants(void **state)
{
    (void)state;
    assert_close(CALL0(plain_ctx(), "pi"), 3.141592653589793, 0); /* tests/pi */
    assert_true(isinf(CALL0(plain_ctx(), "inf")));
    assert_true(CALL0(plain_ctx(), "inf") > 0);
}

static void test_time_functions(void **state)
{
    bk_ctx c = {.time = 2.5, .step_time = 2, .dt = 0.25, .start = -1, .stop = 9};

    (void)state;
    assert_close(CALL0(&c, "time"), 2.5, 0); /* the stage's own time, not the step's */
    assert_close(CALL0(&c, "dt"), 0.25, 0);
    assert_close(CALL0(&c, "starttime"), -1, 0);
    assert_close(CALL0(&c, "stoptime"), 9, 0);
}

/* ---- test inputs ---- */

static void test_step(void **state)
{
    (void)state;
    /* tests/input_functions: STEP(1, 1) with DT = 1/16. */
    bk_ctx c = at(0.9375, 0.9375, 0.0625);
    assert_close(CALL(&c, "step", 1, 1), 0, 0);
    c = at(1, 1, 0.0625);
    assert_close(CALL(&c, "step", 1, 1), 1, 0);
    c = at(1.0625, 1.0625, 0.0625);
    assert_close(CALL(&c, "step", 1, 1), 1, 0);
    c = at(20, 20, 0.0625);
    assert_close(CALL(&c, "step", 1, 1), 1, 0);
    c = at(0, 0, 1);
    assert_close(CALL(&c, "step", -2, 0), -2, 0);

    /* Within a Runge-Kutta step the value holds at the step's start. */
    c = at(0.9375, 0.96875, 0.0625);
    assert_close(CALL(&c, "step", 1, 1), 0, 0);

    /* Ten steps of 0.1 end at 0.9999999999999999, which is meant as 1. */
    double t = 0, prev = 0;
    for (int k = 0; k < 10; k++) {
        prev = t;
        t += 0.1;
    }
    assert_true(t < 1.0);
    c = at(t, t, 0.1);
    assert_close(CALL(&c, "step", 5, 1), 5, 0);
    c = at(prev, prev, 0.1);
    assert_close(CALL(&c, "step", 5, 1), 0, 0);

    /* A start between grid points takes effect at the nearest step time: 1.1 with DT 0.25
     * is nearest to 1.0 (and 1.2 to 1.25). */
    c = at(0.75, 0.75, 0.25);
    assert_close(CALL(&c, "step", 1, 1.1), 0, 0);
    c = at(1.0, 1.0, 0.25);
    assert_close(CALL(&c, "step", 1, 1.1), 1, 0);
    assert_close(CALL(&c, "step", 1, 1.2), 0, 0);

    assert_true(isnan(CALL(&c, "step", 1, NAN)));
}

static void test_ramp(void **state)
{
    (void)state;
    /* tests/input_functions: RAMP(1, 14, 17), DT = 1/16, exact in binary. */
    static const double t[] = {0, 13.9375, 14, 14.0625, 15.5, 16.9375, 17, 17.0625, 25};
    static const double want[] = {0, 0, 0, 0.0625, 1.5, 2.9375, 3, 3, 3};
    for (size_t i = 0; i < sizeof t / sizeof t[0]; i++) {
        bk_ctx c = at(t[i], t[i], 0.0625);
        assert_close(CALL(&c, "ramp", 1, 14, 17), want[i], 0);
    }

    /* No end: rises for ever. */
    bk_ctx c = at(0.5, 0.5, 0.5);
    assert_close(CALL(&c, "ramp", 2, 1), 0, 0);
    c = at(3, 3, 0.5);
    assert_close(CALL(&c, "ramp", 2, 1), 4, 0);
    c = at(100, 100, 0.5);
    assert_close(CALL(&c, "ramp", 2, 1), 198, 0);

    /* Negative slope, held at the end: -0.5 * (4 - 2). */
    c = at(10, 10, 0.5);
    assert_close(CALL(&c, "ramp", -0.5, 2, 4), -1, 0);
    /* An end before the start never rises. */
    assert_close(CALL(&c, "ramp", 1, 5, 3), 0, 0);

    /* Held within a Runge-Kutta step: the stage at 14.09375 still sees 14.0625. */
    c = at(14.0625, 14.09375, 0.0625);
    assert_close(CALL(&c, "ramp", 1, 14, 17), 0.0625, 0);

    assert_true(isnan(CALL(&c, "ramp", NAN, 14, 17)));
    assert_true(isnan(CALL(&c, "ramp", 1, 14, NAN)));
}

static void test_pulse_suite(void **state)
{
    (void)state;
    /* tests/input_functions: pulse(DT, 3, 2) with DT = 1/16 from 0 to 25 is 1 at 3, 5, ...,
     * 25 and 0 at every other saved time. */
    const double dt = 0.0625;
    int pulses = 0;
    for (int k = 0; k <= 400; k++) {
        double t = k * dt;
        bk_ctx c = at(t, t, dt);
        int on = t >= 3 && fmod(t - 3, 2) == 0;
        assert_close(CALL(&c, "pulse", dt, 3, 2), on ? 1.0 : 0.0, 0);
        pulses += on;
    }
    assert_int_equal(pulses, 12);
}

static void test_pulse(void **state)
{
    (void)state;
    /* Once: volume 10 over DT 0.5 is a height of 20 for the one step at 2. */
    static const double t[] = {0, 1.5, 2, 2.5, 4, 6};
    static const double want[] = {0, 0, 20, 0, 0, 0};
    for (size_t i = 0; i < sizeof t / sizeof t[0]; i++) {
        bk_ctx c = at(t[i], t[i], 0.5);
        assert_close(CALL(&c, "pulse", 10, 2), want[i], 0);
        assert_close(CALL(&c, "pulse", 10, 2, 0), want[i], 0); /* interval 0 = once */
        assert_close(CALL(&c, "pulse", 10, 2, -1), want[i], 0);
    }

    /* Repeating every 1.5 from 1, DT 0.5: at 1, 2.5, 4, 5.5 and not in between. */
    static const double rt[] = {0.5, 1, 1.5, 2, 2.5, 3, 3.5, 4, 5.5, 6};
    static const double rwant[] = {0, 4, 0, 0, 4, 0, 0, 4, 4, 0};
    for (size_t i = 0; i < sizeof rt / sizeof rt[0]; i++) {
        bk_ctx c = at(rt[i], rt[i], 0.5);
        assert_close(CALL(&c, "pulse", 2, 1, 1.5), rwant[i], 0);
    }

    /* Held within a Runge-Kutta step. */
    bk_ctx c = at(2, 2.25, 0.5);
    assert_close(CALL(&c, "pulse", 10, 2), 20, 0);
    c = at(1.5, 1.75, 0.5);
    assert_close(CALL(&c, "pulse", 10, 2), 0, 0);

    /* DT 0.1 accumulated by addition (0.30000000000000004, 0.9999999999999999, ...): every
     * pulse still lands on exactly one step, the one meant (steps 10, 20, 30, 40), so the
     * volume delivered is exact: pulses of 1 at 1, 2, 3, 4 over 0..5 deliver 4. */
    double time = 0, delivered = 0;
    int steps_on = 0;
    for (int k = 0; k < 50; k++) {
        c = at(time, time, 0.1);
        double v = CALL(&c, "pulse", 1, 1, 1);
        if (k % 10 == 0 && k > 0) {
            assert_close(v, 10, 1e-12);
            steps_on++;
        } else {
            assert_close(v, 0, 0);
        }
        delivered += v * 0.1;
        time += 0.1;
    }
    assert_int_equal(steps_on, 4);
    assert_close(delivered, 4, 1e-12);

    /* An interval shorter than DT pulses at every step from first on. */
    for (int k = 0; k < 5; k++) {
        c = at(k * 0.25, k * 0.25, 0.25);
        assert_close(CALL(&c, "pulse", 1, 0.25, 0.1), k >= 1 ? 4.0 : 0.0, 0);
    }

    c = at(2, 2, 0.5);
    assert_true(isnan(CALL(&c, "pulse", NAN, 2)));
    assert_true(isnan(CALL(&c, "pulse", 1, 2, NAN)));
}

/* ---- division ---- */

static void test_safediv(void **state)
{
    (void)state;
    /* tests/xidz_zidz: numerator 11, zero 0, alternate 4. */
    assert_close(CALL(plain_ctx(), "safediv", 11, 0, 4), 4, 0);
    assert_close(F2("safediv", 11, 0), 0, 0);
    assert_close(F2("safediv", 11, -0.0), 0, 0);
    assert_close(F2("safediv", 1, 4), 0.25, 0);
    assert_close(CALL(plain_ctx(), "safediv", 1, 4, 9), 0.25, 0);
    assert_close(F2("safediv", -3, 2), -1.5, 0);
    assert_close(F2("safediv", 0, 0), 0, 0);
}

static void test_modulo(void **state)
{
    (void)state;
    assert_close(F2("modulo", 10, 3), 1, 0); /* tests/lookups_funcnames */
    assert_close(F2("modulo", -1, 3), 2, 0); /* floored: the sign of b */
    assert_close(F2("modulo", -10, 3), 2, 0);
    assert_close(F2("modulo", 1, -3), -2, 0);
    assert_close(F2("modulo", -1, -3), -1, 0);
    assert_close(F2("modulo", 7.5, 2), 1.5, 0);
    assert_close(F2("modulo", -7.5, 2), 0.5, 0);
    assert_close(F2("modulo", -9.9, 3), 2.1, 1e-12); /* -9.9 + 4 * 3 */
    assert_close(F2("modulo", 6, 3), 0, 0);
    assert_close(F2("modulo", -6, 3), 0, 0);
    assert_close(F2("modulo", 0.5, 0.25), 0, 0);
    assert_true(isnan(F2("modulo", 5, 0)));
    assert_true(isnan(F2("modulo", 5, -0.0)));
}

/* ---- Vensim's scalar functions ---- */

/* Vensim's PULSE(start, width): 1 from start for width (at least a step), read at the step's
 * start time. tests/input_functions' PULSE(3, 2) at DT 1/16. */
static void test_vensim_pulse(void **state)
{
    (void)state;
    assert_ptr_equal(bk_find_vensim("pulse"), bk_find("vensim_pulse"));
    assert_ptr_not_equal(bk_find("pulse"), bk_find("vensim_pulse")); /* XMILE's is another */
    int on = 0;
    for (int k = 0; k <= 160; k++) {
        double t = k / 16.0;
        bk_ctx c = at(t, t + 0.5 / 16, 1 / 16.0); /* a stage inside the step: same value */
        double v = CALL(&c, "vensim_pulse", 3, 2);
        assert_close(v, t >= 3 && t < 5 ? 1 : 0, 0);
        on += v == 1;
    }
    assert_int_equal(on, 32); /* two time units of steps of 1/16 */
    /* a width below one step (0 included) is one step */
    bk_ctx c = at(22, 22, 1);
    assert_close(CALL(&c, "vensim_pulse", 22, 0), 1, 0);
    c = at(23, 23, 1);
    assert_close(CALL(&c, "vensim_pulse", 22, 0), 0, 0);
    /* rounding in the time does not move an edge: 0.1 * 30 is 3.0000000000000004 */
    c = at(0.1 * 30, 0.1 * 30, 0.1);
    assert_close(CALL(&c, "vensim_pulse", 3, 1), 1, 0);
    c = at(0.1 * 40 - 1e-15, 0.1 * 40, 0.1);
    assert_close(CALL(&c, "vensim_pulse", 3, 1), 0, 0);
    assert_true(isnan(CALL(&c, "vensim_pulse", NAN, 1)));
}

/* PULSE TRAIN(start, width, interval, end): tests/input_functions' PULSE TRAIN(7, 1, 2, 12),
 * 1 from 7 to 7.9375 at DT 1/16, again from 9 and from 11, not from 13 (after the end). */
static void test_pulse_train(void **state)
{
    (void)state;
    for (int k = 0; k <= 320; k++) {
        double t = k / 16.0;
        bk_ctx c = at(t, t, 1 / 16.0);
        int want = (t >= 7 && t < 8) || (t >= 9 && t < 10) || (t >= 11 && t < 12);
        assert_close(CALL(&c, "pulse_train", 7, 1, 2, 12), want, 0);
    }
    /* interval 0: one pulse */
    bk_ctx c = at(5, 5, 1);
    assert_close(CALL(&c, "pulse_train", 5, 1, 0, 100), 1, 0);
    c = at(6, 6, 1);
    assert_close(CALL(&c, "pulse_train", 5, 1, 0, 100), 0, 0);
}

/* QUANTUM(x, q), ZIDZ, XIDZ, POWER, LOG, GAME: tests/subscripted_round, xidz_zidz, power, log. */
static void test_vensim_arithmetic(void **state)
{
    (void)state;
    assert_close(F2("quantum", 4, 3), 3, 0);
    assert_close(F2("quantum", -4, 3), -3, 0); /* towards zero */
    assert_close(F2("quantum", -3, 4), 0, 0);
    assert_close(F2("quantum", 3, 2), 2, 0);
    assert_close(F2("quantum", 9.4, 3), 9, 0);
    assert_close(F2("quantum", 9.4, -3), 9.4, 0); /* q <= 0: x itself */
    assert_close(F2("quantum", 3, 0), 3, 0);
    assert_true(isnan(F2("quantum", 3, NAN)));
    assert_close(F2("zidz", 11, 0), 0, 0);
    assert_close(F2("zidz", 1, 4), 0.25, 0);
    assert_close(CALL(plain_ctx(), "xidz", 11, 0, 4), 4, 0);
    assert_close(CALL(plain_ctx(), "xidz", 12, 4, 9), 3, 0);
    assert_close(F2("power", 2, 3), 8, 0);
    assert_close_rel(F2("power", -2.3, 3), -12.167, 1e-14);
    assert_close_rel(F2("power", 2.5, -3.3), 0.0486181, 1e-6); /* tests/power */
    assert_close_rel(F2("log", 71, 3), 3.88006, 1e-6);          /* tests/log */
    assert_close(F2("log", 1000, 10), 3, 1e-15);
    assert_true(isnan(F2("log", -1, 10)));
    assert_close(F1("game", 7.25), 7.25, 0);
}

/* GET TIME VALUE(relative_to, offset, measure) for the model's own time (tests/get_time_value:
 * (0, (dim - 20) / 3, 0) at time -10 for the first element is -16.3333). */
static void test_get_time_value(void **state)
{
    (void)state;
    bk_ctx c = {.time = -10, .step_time = -10, .dt = 0.25, .start = -10, .stop = 50};
    assert_close(CALL(&c, "get_time_value", 0, (1 - 20) / 3.0, 0), -16.333333333333333, 1e-12);
    c.time = 5;
    assert_close(CALL(&c, "get_time_value", 0, 2, 0), 7, 0);
    assert_close(CALL(&c, "get_time_value", 1, 2, 0), -8, 0); /* from the initial time */
    assert_true(isnan(CALL(&c, "get_time_value", 0, 0, 3)));  /* a calendar month: unknown */
    assert_true(isnan(CALL(&c, "get_time_value", 2, 0, 0)));  /* the computer's clock */
}

/* Vensim's names: a block whose vensim name it is comes first, others are found by name. */
static void test_vensim_names(void **state)
{
    (void)state;
    assert_ptr_equal(bk_find_vensim("trend"), bk_find("vensim_trend"));
    assert_ptr_equal(bk_find_vensim("abs"), bk_find("abs"));
    assert_ptr_equal(bk_find_vensim("smooth"), bk_find("smooth"));
    assert_null(bk_find_vensim("no_such_block"));
    int count;
    const bk_block *const *all = bk_all(&count);
    for (int i = 0; i < count; i++)
        if (all[i]->vensim) /* a Vensim-only meaning hides an XMILE block of that name */
            assert_non_null(bk_find(all[i]->vensim));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_registry_entries),
        cmocka_unit_test(test_registry_flags_and_arity),
        cmocka_unit_test(test_registry_all),
        cmocka_unit_test(test_abs_sqrt),
        cmocka_unit_test(test_exp_logs),
        cmocka_unit_test(test_trig),
        cmocka_unit_test(test_hyperbolic),
        cmocka_unit_test(test_int),
        cmocka_unit_test(test_integer),
        cmocka_unit_test(test_min_max),
        cmocka_unit_test(test_constants),
        cmocka_unit_test(test_time_functions),
        cmocka_unit_test(test_step),
        cmocka_unit_test(test_ramp),
        cmocka_unit_test(test_pulse_suite),
        cmocka_unit_test(test_pulse),
        cmocka_unit_test(test_safediv),
        cmocka_unit_test(test_modulo),
        cmocka_unit_test(test_vensim_pulse),
        cmocka_unit_test(test_pulse_train),
        cmocka_unit_test(test_vensim_arithmetic),
        cmocka_unit_test(test_get_time_value),
        cmocka_unit_test(test_vensim_names),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

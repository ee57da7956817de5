/* test_arrays.c: arrays through the public API, on the example models in models/examples/arrays.
 * Each model is loaded from its file and run; its values are checked against numbers found
 * independently of the engine's array code: by hand here, by a closed form, by the recurrence
 * the model stands for written out in C, or by an unrolled scalar version of the same model (a
 * second XMILE text here, with variables a_North, a_South, ... in place of a[North], a[South])
 * whose run must give the same numbers. Also: output column names and their order, finding an
 * array's columns by its name, overriding one element of a constant array. Tests marked ENGINE
 * BUG fail on purpose until the engine is fixed; each names the smallest model that shows it.
 */
#include "testutil.h"

#include "rows.h"

#include <stdlib.h>
#include <string.h>

#include "simple.h"
#include "testmodel.h"

#define EXAMPLES SIMPLE_SOURCE_DIR "/models/examples/arrays/"

#define NS "http://docs.oasis-open.org/xmile/ns/XMILE/v1.0"
#define HEAD                                                                                 \
    "<xmile xmlns=\"" NS "\" version=\"1.0\">\n"                                             \
    "<header><vendor>SIMPLE tests</vendor></header>\n"
#define VARS(body) "<model><variables>\n" body "</variables></model></xmile>\n"
#define SPECS(method, start, stop, dt)                                                       \
    "<sim_specs method=\"" method "\"><start>" #start "</start><stop>" #stop "</stop><dt>" #dt \
    "</dt></sim_specs>\n"
#define AUX(name, eqn) "<aux name=\"" name "\"><eqn>" eqn "</eqn></aux>\n"
#define FLOW(name, eqn) "<flow name=\"" name "\"><eqn>" eqn "</eqn></flow>\n"
#define STOCK_IN(name, eqn, in)                                                              \
    "<stock name=\"" name "\"><eqn>" eqn "</eqn><inflow>" in "</inflow></stock>\n"
#define STOCK_OUT(name, eqn, out)                                                            \
    "<stock name=\"" name "\"><eqn>" eqn "</eqn><outflow>" out "</outflow></stock>\n"
#define STOCK_IO(name, eqn, in, out)                                                         \
    "<stock name=\"" name "\"><eqn>" eqn "</eqn><inflow>" in "</inflow><outflow>" out        \
    "</outflow></stock>\n"

/* ---- running a model and keeping every row ---- */

typedef tr_rows run_t; /* tests/rows.c keeps the rows */

/* Loads a model (from the file path, or from text when text is not NULL) and asserts success;
 * the model is owned by r. */
static void load(const char *path, const char *text, run_t *r)
{
    memset(r, 0, sizeof *r);
    r->m = text ? tm_load_buffer(text, strlen(text), "unrolled.xmile") : tm_load(path);
    r->ncols = sd_model_var_count(r->m);
}

/* Runs r's model with method (or the model's own when method < 0); set, when not NULL, names
 * a constant given the value setv for this run. */
static void run_loaded(run_t *r, int method, const char *set, double setv)
{
    sd_diags *d = sd_diags_new();
    sd_sim_options o;
    sd_sim_options_default(&o);
    o.method = method;
    sd_sim *s = sd_sim_new(r->m, &o, d);
    assert_non_null(s);
    if (set)
        assert_int_equal(sd_sim_set(s, set, setv, d), SD_OK);
    sd_diags_free(d);
    tr_run(s, r);
    sd_sim_free(s);
}

static void run_file(const char *file, run_t *r)
{
    load(file, NULL, r);
    run_loaded(r, -1, NULL, 0);
}

static void run_text(const char *text, int method, run_t *r)
{
    load(NULL, text, r);
    run_loaded(r, method, NULL, 0);
}

/* Value of `name` in the row at time t (which must be saved). */
static double at_time(const run_t *r, double t, const char *name)
{
    for (int i = 0; i < r->nrows; i++)
        if (fabs(r->time[i] - t) < 1e-9)
            return tr_at(r, i, name);
    print_error("no row at time %g\n", t);
    fail();
    return NAN;
}

/* |a - e| within rel of |e| (or of 1 near zero). */
static void assert_near(double a, double e, double rel, const char *what, double time)
{
    if (!(fabs(a - e) <= rel * fmax(1.0, fabs(e)))) {
        print_error("%s at time %g = %.17g, expected %.17g\n", what, time, a, e);
        fail();
    }
}

/* The scalar name standing for an element's column: "People[North,Young]" becomes
 * "People North Young" (the scalar model names it People_North_Young). */
static void unrolled_name(const char *name, char *out, size_t size)
{
    size_t k = 0;
    for (const char *p = name; *p && k + 1 < size; p++) {
        if (*p == ']')
            continue;
        out[k++] = (*p == '[' || *p == ',') ? ' ' : *p;
    }
    out[k] = '\0';
}

/* Asserts that every column of the arrayed run has its scalar twin in the unrolled run and
 * that the two agree in every row: bitwise when rel is 0, else within rel. Returns how many
 * columns were not bitwise equal. */
static int assert_unrolled(const run_t *arr, const run_t *sc, double rel)
{
    assert_int_equal(arr->nrows, sc->nrows);
    assert_int_equal(arr->ncols, sc->ncols);
    int inexact = 0;
    for (int c = 0; c < arr->ncols; c++) {
        const char *name = sd_model_var_name(arr->m, c);
        char twin[512];
        unrolled_name(name, twin, sizeof twin);
        int k = tr_col(sc, twin);
        int exact = 1;
        for (int i = 0; i < arr->nrows; i++) {
            double a = arr->vals[(size_t)i * (size_t)arr->ncols + (size_t)c];
            double b = sc->vals[(size_t)i * (size_t)sc->ncols + (size_t)k];
            assert_true(arr->time[i] == sc->time[i]);
            if (a == b)
                continue;
            exact = 0;
            if (!(fabs(a - b) <= rel * fmax(fabs(b), 1e-300))) {
                print_error("time %g: %s = %.17g but unrolled %s = %.17g\n", arr->time[i],
                            name, a, twin, b);
                fail();
            }
        }
        inexact += !exact;
    }
    return inexact;
}

/* ---- regional_population.xmile: 1-D apply-to-all stock and flow ---- */

static const char population_unrolled[] =
    HEAD SPECS("Euler", 0, 10, 0.25) VARS(
        STOCK_IO("Population North", "initial_population_North", "births_North", "deaths_North")
        STOCK_IO("Population South", "initial_population_South", "births_South", "deaths_South")
        STOCK_IO("Population East", "initial_population_East", "births_East", "deaths_East")
        FLOW("births North", "Population_North * birth_rate_North")
        FLOW("births South", "Population_South * birth_rate_South")
        FLOW("births East", "Population_East * birth_rate_East")
        FLOW("deaths North", "Population_North * death_rate_North")
        FLOW("deaths South", "Population_South * death_rate_South")
        FLOW("deaths East", "Population_East * death_rate_East")
        AUX("birth rate North", "0.03") AUX("birth rate South", "0.02")
        AUX("birth rate East", "0.05") AUX("death rate North", "0.01")
        AUX("death rate South", "0.01") AUX("death rate East", "0.01")
        AUX("initial population North", "1000") AUX("initial population South", "2000")
        AUX("initial population East", "500")
        AUX("total population", "Population_North + Population_South + Population_East"));

static void test_regional_population(void **state)
{
    (void)state;
    run_t r, u;
    run_file(EXAMPLES "regional_population.xmile", &r);
    run_text(population_unrolled, -1, &u);
    assert_int_equal(assert_unrolled(&r, &u, 0), 0); /* bitwise */
    /* Euler: P(n) = P0 (1 + DT (b - d))^n */
    const char *reg[] = {"North", "South", "East"};
    const double p0[] = {1000, 2000, 500}, b[] = {0.03, 0.02, 0.05};
    assert_int_equal(r.nrows, 41);
    for (int i = 0; i < r.nrows; i++) {
        double total = 0;
        for (int k = 0; k < 3; k++) {
            char name[64];
            snprintf(name, sizeof name, "Population[%s]", reg[k]);
            double e = p0[k] * pow(1 + 0.25 * (b[k] - 0.01), i);
            assert_near(tr_at(&r, i, name), e, 1e-12, name, r.time[i]);
            total += e;
        }
        assert_near(tr_at(&r, i, "total population"), total, 1e-12, "total", r.time[i]);
    }
    assert_close(at_time(&r, 10, "Population[North]"), 1220.794236486794, 1e-9);
    assert_close(at_time(&r, 10, "Population[South]"), 2210.066020258137, 1e-9);
    assert_close(at_time(&r, 10, "Population[East]"), 744.4318667941106, 1e-9);

    /* one element of a non-apply-to-all constant array set for a run: South's births now
     * equal its deaths, so South stays at exactly 2000 and the others do not change */
    run_loaded(&r, -1, "birth rate[South]", 0.01);
    for (int i = 0; i < r.nrows; i++) {
        assert_true(tr_at(&r, i, "Population[South]") == 2000);
        assert_true(tr_at(&r, i, "Population[North]") == tr_at(&u, i, "Population North"));
    }
    /* an array's name sets every element: North's births now equal its deaths */
    run_loaded(&r, -1, "death rate", 0.03);
    for (int i = 0; i < r.nrows; i++) {
        assert_true(tr_at(&r, i, "Population[North]") == 1000);
        assert_true(tr_at(&r, i, "deaths[East]") == tr_at(&r, i, "Population[East]") * 0.03);
    }
    tr_free(&r);
    tr_free(&u);
}

/* ---- region_age.xmile: 2-D, column names and order ---- */

#define CHAIN(R)                                                                             \
    STOCK_IO("People " R " Young", "initial_people_" R "_Young", "entering_" R "_Young",     \
             "leaving_" R "_Young")                                                          \
    STOCK_IO("People " R " Adult", "initial_people_" R "_Adult", "entering_" R "_Adult",     \
             "leaving_" R "_Adult")                                                          \
    STOCK_IO("People " R " Old", "initial_people_" R "_Old", "entering_" R "_Old",           \
             "leaving_" R "_Old")                                                            \
    FLOW("entering " R " Young",                                                             \
         "birth_rate_" R " * (People_" R "_Young + People_" R "_Adult + People_" R "_Old)")  \
    FLOW("entering " R " Adult", "leaving_" R "_Young")                                      \
    FLOW("entering " R " Old", "leaving_" R "_Adult")                                        \
    FLOW("leaving " R " Young", "People_" R "_Young / residence_time_Young")                 \
    FLOW("leaving " R " Adult", "People_" R "_Adult / residence_time_Adult")                 \
    FLOW("leaving " R " Old", "People_" R "_Old / residence_time_Old")                       \
    AUX("people by region " R, "People_" R "_Young + People_" R "_Adult + People_" R "_Old")

static const char region_age_unrolled[] =
    HEAD SPECS("Euler", 0, 20, 1) VARS(
        CHAIN("North") CHAIN("South")
        AUX("residence time Young", "15") AUX("residence time Adult", "45")
        AUX("residence time Old", "20") AUX("birth rate North", "0.02")
        AUX("birth rate South", "0.035")
        AUX("initial people North Young", "300") AUX("initial people North Adult", "500")
        AUX("initial people North Old", "200") AUX("initial people South Young", "600")
        AUX("initial people South Adult", "700") AUX("initial people South Old", "100")
        AUX("people by age Young", "People_North_Young + People_South_Young")
        AUX("people by age Adult", "People_North_Adult + People_South_Adult")
        AUX("people by age Old", "People_North_Old + People_South_Old"));

static void test_region_age(void **state)
{
    (void)state;
    run_t r, u;
    load(EXAMPLES "region_age.xmile", NULL, &r);
    load(NULL, region_age_unrolled, &u);
    /* the same numbers as the unrolled model under a fixed-step and an adaptive method too */
    int methods[] = {SD_RK4, SD_RK45, -1};
    for (int k = 0; k < 3; k++) {
        run_loaded(&r, methods[k], NULL, 0);
        run_loaded(&u, methods[k], NULL, 0);
        assert_int_equal(assert_unrolled(&r, &u, 0), 0);
    }

    /* columns: name[e1,e2], row-major (the last dimension fastest), consecutive */
    static const char *names[] = {"People[North,Young]", "People[North,Adult]",
                                  "People[North,Old]",   "People[South,Young]",
                                  "People[South,Adult]", "People[South,Old]"};
    int count = 0;
    int first = sd_model_find_columns(r.m, "People", &count);
    assert_int_equal(count, 6);
    assert_true(first >= 0);
    for (int k = 0; k < 6; k++) {
        assert_string_equal(sd_model_var_name(r.m, first + k), names[k]);
        assert_string_equal(sd_model_var_kind(r.m, first + k), "stock");
    }
    assert_int_equal(sd_model_find_var(r.m, "people[south, old]"), first + 5);
    assert_int_equal(sd_model_find_columns(r.m, "People[South,Adult]", &count), first + 4);
    assert_int_equal(count, 1);
    first = sd_model_find_columns(r.m, "people_by_age", &count);
    assert_int_equal(count, 3);
    assert_string_equal(sd_model_var_name(r.m, first), "people by age[Young]");
    assert_string_equal(sd_model_var_name(r.m, first + 2), "people by age[Old]");
    assert_int_equal(sd_model_find_columns(r.m, "People[South,Middle]", &count), -1);
    assert_int_equal(count, 0);

    /* year 1 by hand */
    assert_close(tr_at(&r, 1, "People[North,Young]"), 300 + 0.02 * 1000 - 20, 1e-12);
    assert_close(tr_at(&r, 1, "People[North,Adult]"), 500 + 20 - 500.0 / 45, 1e-12);
    assert_close(tr_at(&r, 1, "People[North,Old]"), 200 + 500.0 / 45 - 10, 1e-12);
    assert_close(tr_at(&r, 1, "People[South,Young]"), 600 + 0.035 * 1400 - 40, 1e-12);
    assert_close(tr_at(&r, 0, "people by age[Adult]"), 1200, 0);
    tr_free(&r);
    tr_free(&u);
}

/* ---- cube_3d.xmile: 3-D ---- */

static void test_cube_3d(void **state)
{
    (void)state;
    static const char *plant[] = {"Alpha", "Beta"};
    static const char *product[] = {"Bolts", "Nuts", "Gears"};
    run_t r;
    run_file(EXAMPLES "cube_3d.xmile", &r);
    int count = 0;
    int first = sd_model_find_columns(r.m, "code", &count);
    assert_int_equal(count, 24);
    double total = 0;
    for (int p = 1; p <= 2; p++)
        for (int q = 1; q <= 3; q++)
            for (int s = 1; s <= 4; s++) {
                char name[64], out[64];
                snprintf(name, sizeof name, "code[%s,%s,%d]", plant[p - 1], product[q - 1], s);
                snprintf(out, sizeof out, "Output[%s,%s,%d]", plant[p - 1], product[q - 1], s);
                /* row-major: plant slowest, shift fastest */
                assert_string_equal(sd_model_var_name(r.m, first + (p - 1) * 12 + (q - 1) * 4 +
                                                               (s - 1)),
                                    name);
                double code = 100 * p + 10 * q + s;
                total += code;
                for (int i = 0; i < r.nrows; i++) {
                    assert_true(tr_at(&r, i, name) == code);
                    assert_near(tr_at(&r, i, out), r.time[i] * code / 100, 1e-12, out, r.time[i]);
                }
            }
    assert_close(total, 4140, 0);
    int last = r.nrows - 1;
    assert_close(tr_at(&r, last, "code total"), total, 0);
    assert_close(tr_at(&r, last, "one code"), 234, 0);
    assert_close(tr_at(&r, last, "Output[Beta,Gears,4]"), 11.7, 1e-12);
    for (int p = 1; p <= 2; p++)
        for (int q = 1; q <= 3; q++) {
            char name[64];
            snprintf(name, sizeof name, "code over shifts[%s,%s]", plant[p - 1], product[q - 1]);
            assert_close(tr_at(&r, last, name), 400 * p + 40 * q + 10, 0);
        }
    for (int s = 1; s <= 4; s++) {
        char name[64];
        snprintf(name, sizeof name, "code over plants and products[%d]", s);
        assert_close(tr_at(&r, last, name), 6 * s + 1020, 0);
    }
    for (int q = 1; q <= 3; q++) {
        char name[64];
        snprintf(name, sizeof name, "second shift[%s]", product[q - 1]);
        assert_close(tr_at(&r, last, name), 5 * (100 + 10 * q + 2) / 100.0, 1e-12);
    }
    tr_free(&r);
}

/* ---- dynamic_index.xmile, dynamic_index_nan.xmile ---- */

static double square_or(int index, double invalid)
{
    return index >= 1 && index <= 5 ? (double)index * index : invalid;
}

static void test_dynamic_index(void **state)
{
    (void)state;
    run_t r;
    run_file(EXAMPLES "dynamic_index.xmile", &r);
    assert_int_equal(r.nrows, 15);
    for (int i = 0; i < r.nrows; i++) {
        double t = r.time[i];
        int k = (int)floor(t);
        assert_close(tr_at(&r, i, "step index"), k, 0);
        assert_close(tr_at(&r, i, "next square"), square_or(k + 1, 0), 0);
        assert_close(tr_at(&r, i, "back two"), square_or(k - 2, 0), 0);
        assert_close(tr_at(&r, i, "fractional"), square_or((int)floor(t / 2 + 1), 0), 0);
        for (int s = 1; s <= 5; s++) {
            char name[32];
            snprintf(name, sizeof name, "window[%d]", s);
            assert_close(tr_at(&r, i, name), square_or(s + k, 0), 0);
        }
    }
    tr_free(&r);
}

static void test_dynamic_index_nan(void **state)
{
    (void)state;
    run_t r;
    run_file(EXAMPLES "dynamic_index_nan.xmile", &r);
    assert_int_equal(r.nrows, 8);
    for (int i = 0; i < r.nrows; i++) {
        int k = (int)r.time[i];
        assert_close(tr_at(&r, i, "guarded next square"), square_or(k + 1, -1), 0);
        assert_close(tr_at(&r, i, "in range"), k + 1 <= 5, 0);
    }
    tr_free(&r);

    /* read unguarded, the NaN reaches a variable and stops the run, naming it and the time */
    static const char text[] =
        "<xmile xmlns=\"" NS "\" version=\"1.0\">\n<header><vendor>SIMPLE tests</vendor>"
        "<options><uses_arrays maximum_dimensions=\"1\" invalid_index_value=\"NaN\"/></options>"
        "</header>\n" SPECS("Euler", 0, 7, 1)
        "<dimensions><dim name=\"Slot\" size=\"5\"/></dimensions>\n" VARS(
            "<aux name=\"squares\"><dimensions><dim name=\"Slot\"/></dimensions>"
            "<eqn>Slot * Slot</eqn></aux>\n" AUX("pick", "squares[INT(TIME) + 1]"));
    sd_diags *d = sd_diags_new();
    sd_model *m = NULL;
    assert_int_equal(sd_model_load_buffer(text, strlen(text), "nan.xmile", d, &m), SD_OK);
    sd_sim *s = sd_sim_new(m, NULL, d);
    assert_non_null(s);
    memset(&r, 0, sizeof r);
    r.ncols = sd_model_var_count(m);
    assert_int_equal(sd_sim_run(s, tr_keep_row, &r, d), SD_ERUN);
    assert_int_equal(sd_diags_errors(d), 1);
    assert_non_null(strstr(sd_diags_message(d, 0), "in 'pick': value is NaN at time 5"));
    assert_int_equal(r.nrows, 5); /* times 0 to 4 were saved */
    free(r.time);
    free(r.vals);
    sd_sim_free(s);
    sd_model_free(m);
    sd_diags_free(d);
}

/* ---- lookup_by_index.xmile, element_gf.xmile: arrayed graphical functions ---- */

static double mill(double x) { return x <= 0 ? 100 : x >= 10 ? 0 : 100 - 10 * x; }

/* LOOKUP(table[k], x) picks one element's table of an array of tables, by a computed index
 * (out of range: 0), and LOOKUP(table[Sector], x) in an apply-to-all equation each element's
 * own. */
static void test_lookup_by_index(void **state)
{
    (void)state;
    run_t r;
    run_file(EXAMPLES "lookup_by_index.xmile", &r);
    static const double chosen[] = {4, 8, 60};
    for (int i = 0; i < r.nrows; i++) {
        double t = r.time[i];
        int k = 1 + (int)floor(t) % 3;
        assert_close(tr_at(&r, i, "k"), k, 0);
        assert_close(tr_at(&r, i, "chosen price"), chosen[k - 1], 1e-12);
        assert_close(tr_at(&r, i, "no such table"), 0, 0);
        assert_close(tr_at(&r, i, "price by sector[Farm]"), t, 1e-12);
        assert_close(tr_at(&r, i, "price by sector[Mine]"), 2 * t, 1e-12);
        assert_close(tr_at(&r, i, "price by sector[Mill]"), mill(t), 1e-12);
    }
    tr_free(&r);
}

static double farm_response(double x)
{
    if (x >= 4)
        return 16;
    int j = (int)floor(x);
    return j * j + (x - j) * ((j + 1) * (j + 1) - j * j);
}

static void test_element_gf(void **state)
{
    (void)state;
    run_t r;
    run_file(EXAMPLES "element_gf.xmile", &r);
    assert_int_equal(r.nrows, 21);
    /* the table array has no output columns of its own */
    int count = 0;
    assert_int_equal(sd_model_find_columns(r.m, "price table", &count), -1);
    assert_int_equal(r.ncols, 6);
    for (int i = 0; i < r.nrows; i++) {
        double t = r.time[i];
        assert_close(tr_at(&r, i, "price by sector[Farm]"), t, 1e-12);
        assert_close(tr_at(&r, i, "price by sector[Mine]"), 2 * t, 1e-12);
        assert_close(tr_at(&r, i, "price by sector[Mill]"), mill(t), 1e-12);
        assert_close(tr_at(&r, i, "response[Farm]"), farm_response(t), 1e-12);
        assert_close(tr_at(&r, i, "response[Mine]"), 5, 0);
        double x = 10 - t;
        assert_close(tr_at(&r, i, "response[Mill]"), x >= 6 ? 3 : x >= 3 ? 2 : 1, 0);
    }
    tr_free(&r);
}

/* ---- array_functions.xmile ---- */

typedef struct {
    double sum, mean, min, max, prod, sd;
} stats_t;

static stats_t stats(const double *x, int n)
{
    stats_t s = {0, 0, x[0], x[0], 1, 0};
    for (int i = 0; i < n; i++) {
        s.sum += x[i];
        s.prod *= x[i];
        s.min = fmin(s.min, x[i]);
        s.max = fmax(s.max, x[i]);
    }
    s.mean = s.sum / n;
    double ss = 0;
    for (int i = 0; i < n; i++)
        ss += (x[i] - s.mean) * (x[i] - s.mean);
    s.sd = sqrt(ss / n);
    return s;
}

static void test_array_functions(void **state)
{
    (void)state;
    static const double primes[] = {2, 3, 5, 7, 11};
    static const double sales[3][4] = {{10, 12, 9, 15}, {20, 18, 25, 21}, {5, 7, 6, 8}};
    static const char *store[] = {"Downtown", "Airport", "Mall"};
    run_t r;
    run_file(EXAMPLES "array_functions.xmile", &r);
    stats_t p = stats(primes, 5);
    assert_close(p.sd, 3.2, 1e-15);
    for (int i = 0; i < r.nrows; i++) {
        double t = r.time[i];
        assert_close(tr_at(&r, i, "prime sum"), 28, 0);
        assert_close(tr_at(&r, i, "prime mean"), 5.6, 1e-15);
        assert_close(tr_at(&r, i, "prime min"), 2, 0);
        assert_close(tr_at(&r, i, "prime max"), 11, 0);
        assert_close(tr_at(&r, i, "prime product"), 2310, 0);
        assert_close(tr_at(&r, i, "prime stddev"), 3.2, 1e-14);
        assert_close(tr_at(&r, i, "prime count"), 5, 0);
        assert_close(tr_at(&r, i, "growing sum"), 28 * t, 1e-12);
        assert_close(tr_at(&r, i, "growing max"), 11 * t, 1e-12);
        double all[12], total = 0;
        for (int s = 0; s < 3; s++) {
            stats_t st = stats(sales[s], 4);
            char name[64];
#define CHECK_STORE(fn, field, tol)                                                          \
    snprintf(name, sizeof name, "store " fn "[%s]", store[s]);                               \
    assert_close(tr_at(&r, i, name), st.field, tol)
            CHECK_STORE("total", sum, 0);
            CHECK_STORE("mean", mean, 1e-14);
            CHECK_STORE("min", min, 0);
            CHECK_STORE("max", max, 0);
            CHECK_STORE("product", prod, 0);
            CHECK_STORE("stddev", sd, 1e-13);
#undef CHECK_STORE
            for (int q = 0; q < 4; q++) {
                snprintf(name, sizeof name, "store share[%s,%d]", store[s], q + 1);
                assert_close(tr_at(&r, i, name), sales[s][q] / st.sum, 1e-15);
                all[s * 4 + q] = sales[s][q];
                total += sales[s][q];
            }
        }
        for (int q = 0; q < 4; q++) {
            char name[64];
            double col[3] = {sales[0][q], sales[1][q], sales[2][q]};
            stats_t st = stats(col, 3);
            snprintf(name, sizeof name, "quarter total[%d]", q + 1);
            assert_close(tr_at(&r, i, name), st.sum, 0);
            snprintf(name, sizeof name, "quarter max[%d]", q + 1);
            assert_close(tr_at(&r, i, name), st.max, 0);
        }
        assert_close(tr_at(&r, i, "sales total"), total, 0);
        assert_close(tr_at(&r, i, "sales total"), 156, 0);
        assert_close(tr_at(&r, i, "sales count"), 12, 0);
        assert_close(tr_at(&r, i, "sales stddev"), stats(all, 12).sd, 1e-13);
    }
    assert_close(tr_at(&r, 0, "store stddev[Downtown]"), sqrt(5.25), 1e-14);
    tr_free(&r);
}

/* ---- subrange.xmile ---- */

static void test_subrange(void **state)
{
    (void)state;
    run_t r;
    run_file(EXAMPLES "subrange.xmile", &r);
    /* the subrange's own order, West then South */
    int count = 0;
    int first = sd_model_find_columns(r.m, "coastal population", &count);
    assert_int_equal(count, 2);
    assert_string_equal(sd_model_var_name(r.m, first), "coastal population[West]");
    assert_string_equal(sd_model_var_name(r.m, first + 1), "coastal population[South]");
    for (int i = 0; i < r.nrows; i++) {
        double t = r.time[i];
        assert_close(tr_at(&r, i, "coastal population[West]"), 400 + 4 * t, 1e-12);
        assert_close(tr_at(&r, i, "coastal population[South]"), 200 + 2 * t, 1e-12);
        assert_true(tr_at(&r, i, "coastal population[West]") == tr_at(&r, i, "Population[West]"));
        assert_true(tr_at(&r, i, "coastal population[South]") == tr_at(&r, i, "Population[South]"));
        assert_close(tr_at(&r, i, "coastal total"), 600 + 6 * t, 1e-12);
        assert_close(tr_at(&r, i, "coastal history[West,1]"), 41, 0);
        assert_close(tr_at(&r, i, "coastal history[West,2]"), 42, 0);
        assert_close(tr_at(&r, i, "coastal history[South,1]"), 21, 0);
        assert_close(tr_at(&r, i, "coastal history[South,2]"), 22, 0);
        assert_close(tr_at(&r, i, "coast position[West]"), 1, 0);
        assert_close(tr_at(&r, i, "coast position[South]"), 2, 0);
    }
    assert_close(at_time(&r, 10, "coastal total"), 660, 1e-12);
    tr_free(&r);
}

/* ---- transpose.xmile ---- */

static void test_transpose(void **state)
{
    (void)state;
    static const char *col[] = {"A", "B", "C"};
    run_t r;
    run_file(EXAMPLES "transpose.xmile", &r);
    int count = 0;
    int first = sd_model_find_columns(r.m, "flipped", &count);
    assert_int_equal(count, 6);
    assert_string_equal(sd_model_var_name(r.m, first), "flipped[A,1]");
    assert_string_equal(sd_model_var_name(r.m, first + 1), "flipped[A,2]");
    assert_string_equal(sd_model_var_name(r.m, first + 5), "flipped[C,2]");
    for (int i = 0; i < r.nrows; i++) {
        double t = r.time[i], total = 0;
        for (int row = 1; row <= 2; row++)
            for (int c = 1; c <= 3; c++) {
                char m[32], f[32], g[32], w[32];
                snprintf(m, sizeof m, "matrix[%d,%s]", row, col[c - 1]);
                snprintf(f, sizeof f, "flipped[%s,%d]", col[c - 1], row);
                snprintf(g, sizeof g, "gap[%s,%d]", col[c - 1], row);
                snprintf(w, sizeof w, "weighted[%s,%d]", col[c - 1], row);
                double v = 10 * row + c + t;
                assert_close(tr_at(&r, i, m), v, 0);
                assert_close(tr_at(&r, i, f), v, 0);
                assert_close(tr_at(&r, i, g), 0, 0);
                assert_close(tr_at(&r, i, w), v * c, 0);
                total += v;
            }
        assert_close(tr_at(&r, i, "transpose total"), total, 1e-12);
    }
    tr_free(&r);
}

/* ---- dimension_position.xmile ---- */

static void test_dimension_position(void **state)
{
    (void)state;
    static const char *reg[] = {"North", "South", "East", "West"};
    run_t r;
    run_file(EXAMPLES "dimension_position.xmile", &r);
    for (int i = 0; i < r.nrows; i++)
        for (int k = 1; k <= 4; k++) {
            char name[64];
            snprintf(name, sizeof name, "growth[%s]", reg[k - 1]);
            assert_close(tr_at(&r, i, name), k * 0.01, 1e-17);
            snprintf(name, sizeof name, "Capital[%s]", reg[k - 1]);
            assert_near(tr_at(&r, i, name), 100 * pow(1 + k * 0.01, i), 1e-13, name, r.time[i]);
            snprintf(name, sizeof name, "only south[%s]", reg[k - 1]);
            assert_close(tr_at(&r, i, name), k == 2, 0);
            snprintf(name, sizeof name, "reverse order[%s]", reg[k - 1]);
            assert_close(tr_at(&r, i, name), 5 - k, 0);
        }
    assert_close(at_time(&r, 5, "Capital[West]"), 121.66529024, 1e-9);
    tr_free(&r);
}

/* ---- dim_elem.xmile ---- */

static void test_dim_elem(void **state)
{
    (void)state;
    static const char *demand[] = {"Low", "Medium", "High"};
    run_t r;
    run_file(EXAMPLES "dim_elem.xmile", &r);
    /* Season's elements in the columns are Low, High although Demand has them too */
    assert_string_equal(sd_model_var_name(r.m, tr_col(&r, "tariff[High,Low]")),
                        "tariff[High,Low]");
    for (int i = 0; i < r.nrows; i++) {
        double t = r.time[i];
        assert_close(tr_at(&r, i, "peak"), 23 + t / 10, 1e-12);
        assert_close(tr_at(&r, i, "off peak"), 11 + t / 10, 1e-12);
        for (int d = 1; d <= 3; d++) {
            char name[64];
            snprintf(name, sizeof name, "high season[%s]", demand[d - 1]);
            assert_close(tr_at(&r, i, name), 20 + d + t / 10, 1e-12);
            snprintf(name, sizeof name, "tariff[Low,%s]", demand[d - 1]);
            assert_close(tr_at(&r, i, name), 10 + d + t / 10, 1e-12);
            snprintf(name, sizeof name, "bonus[High,%s]", demand[d - 1]);
            assert_close(tr_at(&r, i, name), d == 1 ? 5 : 1, 0);
        }
        assert_close(tr_at(&r, i, "bonus total"), 10, 0);
        assert_close(tr_at(&r, i, "high low bonus"), 5, 0);
    }
    tr_free(&r);
}

/* ---- stock_element_init.xmile ---- */

static const char water_unrolled[] =
    HEAD SPECS("RK4", 0, 8, 0.125) VARS(
        STOCK_OUT("Water Upper", "60", "draining_Upper")
        STOCK_OUT("Water Middle", "base_level * 2", "draining_Middle")
        STOCK_OUT("Water Lower", "Water_Upper / 4", "draining_Lower")
        FLOW("draining Upper", "(Water_Upper - base_level) / drain_time")
        FLOW("draining Middle", "(Water_Middle - base_level) / drain_time")
        FLOW("draining Lower", "(Water_Lower - base_level) / drain_time")
        AUX("base level", "10") AUX("drain time", "4")
        AUX("total water", "Water_Upper + Water_Middle + Water_Lower"));

static void test_stock_element_init(void **state)
{
    (void)state;
    run_t r, u;
    run_file(EXAMPLES "stock_element_init.xmile", &r);
    run_text(water_unrolled, -1, &u);
    assert_int_equal(assert_unrolled(&r, &u, 0), 0);
    assert_close(tr_at(&r, 0, "Water[Upper]"), 60, 0);
    assert_close(tr_at(&r, 0, "Water[Middle]"), 20, 0);
    assert_close(tr_at(&r, 0, "Water[Lower]"), 15, 0);
    static const char *tank[] = {"Water[Upper]", "Water[Middle]", "Water[Lower]"};
    static const double w0[] = {60, 20, 15};
    for (int i = 0; i < r.nrows; i++)
        for (int k = 0; k < 3; k++) /* RK4 with DT 1/8 against the exact exponential */
            assert_near(tr_at(&r, i, tank[k]), 10 + (w0[k] - 10) * exp(-r.time[i] / 4), 1e-7,
                        tank[k], r.time[i]);
    tr_free(&r);
    tr_free(&u);
}

/* ---- module_array.xmile ---- */

static void test_module_array(void **state)
{
    (void)state;
    static const char *line[] = {"Assembly", "Paint", "Pack"};
    static const double share[] = {0.5, 0.3, 0.2};
    run_t r;
    run_file(EXAMPLES "module_array.xmile", &r);
    int count = 0;
    int first = sd_model_find_columns(r.m, "East plant.backlog", &count);
    assert_int_equal(count, 3);
    assert_string_equal(sd_model_var_name(r.m, first), "East plant.backlog[Assembly]");
    double b[3] = {0, 0, 0}, dt = 0.25;
    assert_int_equal(r.nrows, 49);
    for (int i = 0; i < r.nrows; i++) {
        double t = i * dt, demand = 10 + t, total = 0;
        for (int k = 0; k < 3; k++) {
            char east[64], west[64];
            snprintf(east, sizeof east, "East plant.backlog[%s]", line[k]);
            snprintf(west, sizeof west, "West plant.backlog[%s]", line[k]);
            assert_near(tr_at(&r, i, east), b[k], 1e-12, east, t);
            /* each instance has its own stock: West, fed twice the demand, is exactly twice */
            assert_true(tr_at(&r, i, west) == 2 * tr_at(&r, i, east));
            /* the arrayed input, and an arrayed variable of a module read outside it */
            snprintf(east, sizeof east, "East plant.share[%s]", line[k]);
            assert_true(tr_at(&r, i, east) == share[k]);
            snprintf(west, sizeof west, "west shipments[%s]", line[k]);
            assert_near(tr_at(&r, i, west), 2 * b[k] / (k + 1), 1e-12, west, t);
            total += b[k];
        }
        assert_near(tr_at(&r, i, "East plant.total backlog"), total, 1e-12, "total", t);
        assert_near(tr_at(&r, i, "all backlog"), 3 * total, 1e-12, "all backlog", t);
        for (int k = 0; k < 3; k++)
            b[k] += dt * (demand * share[k] - b[k] / (k + 1));
    }
    tr_free(&r);
}

/* ---- macro_array.xmile: a macro with a stock, one instance per element ---- */

/* perceived price under Euler: L(n+1) = L(n) + DT (p(n) - L(n)) / T, p = 100 + STEP(10 m, 2) */
static void check_perceived(const run_t *r, const char *fmt)
{
    static const char *market[] = {"Domestic", "Export", "Online"};
    static const double adj[] = {1, 2, 4};
    double l[3] = {100, 100, 100}, dt = 0.5;
    assert_int_equal(r->nrows, 21);
    for (int i = 0; i < r->nrows; i++) {
        double t = i * dt;
        for (int m = 0; m < 3; m++) {
            char name[64];
            snprintf(name, sizeof name, fmt, market[m]);
            assert_near(tr_at(r, i, name), l[m], 1e-12, name, t);
        }
        for (int m = 0; m < 3; m++) {
            double p = 100 + (t + dt / 2 > 2 ? 10.0 * (m + 1) : 0);
            l[m] += dt * (p - l[m]) / adj[m];
        }
    }
}

/* A macro called in an apply-to-all equation: every element gets its own copy of the macro's
 * variables (its own stock), and the arguments are read element by element. */
static void test_macro_array(void **state)
{
    (void)state;
    run_t r;
    run_file(EXAMPLES "macro_array.xmile", &r);
    check_perceived(&r, "perceived price[%s]");
    tr_free(&r);
}

#define MACRO_ELEMENT(e, t)                                                                  \
    "<element subscript=\"" e "\"><eqn>EXP_SMOOTH(price[" e "], " t ")</eqn></element>"

static void test_macro_per_element(void **state)
{
    (void)state;
    static const char text[] =
        HEAD SPECS("Euler", 0, 10, 0.5)
        "<dimensions><dim name=\"Market\"><elem name=\"Domestic\"/><elem name=\"Export\"/>"
        "<elem name=\"Online\"/></dim></dimensions>\n"
        "<model><variables>\n"
        "<aux name=\"price\"><dimensions><dim name=\"Market\"/></dimensions>"
        "<eqn>100 + STEP(10 * Market, 2)</eqn></aux>\n"
        "<aux name=\"perceived\"><dimensions><dim name=\"Market\"/></dimensions>"
        MACRO_ELEMENT("Domestic", "1") MACRO_ELEMENT("Export", "2")
        MACRO_ELEMENT("Online", "4") "</aux>\n"
        "</variables></model>\n"
        "<macro name=\"EXP SMOOTH\"><parm>input</parm><parm>time</parm><eqn>level</eqn>"
        "<variables>" STOCK_IN("level", "input", "adjusting")
        FLOW("adjusting", "(input - level) / time") "</variables></macro></xmile>\n";
    run_t r;
    run_text(text, -1, &r);
    check_perceived(&r, "perceived[%s]");
    tr_free(&r);
}

/* ---- smooth_delay_array.xmile: arrayed SMTH1 and DELAY1 ---- */

#define CHANNEL(C, n, T)                                                                     \
    AUX("orders " C, "10 * " n " + STEP(5 * " n ", 1)") AUX("lag time " C, T)               \
    AUX("smoothed orders " C, "SMTH1(orders_" C ", lag_time_" C ")")                         \
    AUX("delayed orders " C, "DELAY1(orders_" C ", lag_time_" C ")")                         \
    AUX("started low " C, "DELAY1(orders_" C ", lag_time_" C ", 0)")

static const char smooth_unrolled[] =
    HEAD SPECS("Euler", 0, 12, 0.25) VARS(CHANNEL("Retail", "1", "1")
                                              CHANNEL("Wholesale", "2", "2")
                                                  CHANNEL("Direct", "3", "4"));

static void test_smooth_delay_array(void **state)
{
    (void)state;
    static const char *ch[] = {"Retail", "Wholesale", "Direct"};
    static const double lag[] = {1, 2, 4};
    run_t r, u;
    load(EXAMPLES "smooth_delay_array.xmile", NULL, &r);
    load(NULL, smooth_unrolled, &u);
    /* the same numbers as the scalar builtins, under Euler and under RK4 */
    int methods[] = {-1, SD_RK4};
    for (int k = 0; k < 2; k++) {
        run_loaded(&r, methods[k], NULL, 0);
        run_loaded(&u, methods[k], NULL, 0);
        assert_int_equal(assert_unrolled(&r, &u, 0), 0);
    }
    /* and the recurrences, under Euler */
    run_loaded(&r, -1, NULL, 0);
    double dt = 0.25;
    for (int c = 0; c < 3; c++) {
        double s = 10 * (c + 1), low = 0;
        for (int i = 0; i < r.nrows; i++) {
            double t = i * dt, x = 10 * (c + 1) + (t + dt / 2 > 1 ? 5 * (c + 1) : 0);
            char name[64];
            snprintf(name, sizeof name, "smoothed orders[%s]", ch[c]);
            assert_near(tr_at(&r, i, name), s, 1e-12, name, t);
            snprintf(name, sizeof name, "delayed orders[%s]", ch[c]);
            assert_near(tr_at(&r, i, name), s, 1e-12, name, t);
            snprintf(name, sizeof name, "started low[%s]", ch[c]);
            assert_near(tr_at(&r, i, name), low / lag[c], 1e-12, name, t);
            s += dt * (x - s) / lag[c];
            low += dt * (x - low / lag[c]);
        }
    }
    tr_free(&r);
    tr_free(&u);
}

/* ---- every example that loads has a doc and loads without a warning ---- */

static void test_examples_documented(void **state)
{
    (void)state;
    static const char *files[] = {
        "regional_population", "region_age", "cube_3d", "dynamic_index", "dynamic_index_nan",
        "lookup_by_index", "element_gf", "array_functions", "subrange", "transpose",
        "dimension_position", "dim_elem", "stock_element_init", "module_array", "macro_array",
        "smooth_delay_array"};
    int failed = 0;
    for (size_t f = 0; f < sizeof files / sizeof *files; f++) {
        char path[512];
        snprintf(path, sizeof path, EXAMPLES "%s.xmile", files[f]);
        sd_diags *d = sd_diags_new();
        sd_model *m = NULL;
        /* a model that does not load fails its own test; here only its doc counts */
        if (sd_model_load(path, d, &m) == SD_OK) {
            int docs = 0;
            for (int i = 0; i < sd_model_var_count(m); i++)
                docs += sd_model_var_doc(m, i) != NULL;
            if (docs == 0) {
                print_error("%s has no <doc>\n", files[f]);
                failed++;
            }
            assert_int_equal(sd_diags_count(d), 0); /* not even a warning */
        }
        sd_model_free(m);
        sd_diags_free(d);
    }
    assert_int_equal(failed, 0);
}

/* ---- errors ---- */

static void test_array_errors(void **state)
{
    (void)state;
    /* a Dim.elem subscript in the other dimension's position */
    tm_load_fails(HEAD SPECS("Euler", 0, 1, 1)
                  "<dimensions><dim name=\"S\"><elem name=\"Low\"/><elem name=\"High\"/>"
                  "</dim><dim name=\"D\"><elem name=\"Low\"/><elem name=\"High\"/></dim>"
                  "</dimensions>\n" VARS(
                      "<aux name=\"t\"><dimensions><dim name=\"S\"/><dim name=\"D\"/>"
                      "</dimensions><eqn>S + D</eqn></aux>\n" AUX("x", "t[D.High, S.Low]")),
                  "unknown variable 'D.High'");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_regional_population),
        cmocka_unit_test(test_region_age),
        cmocka_unit_test(test_cube_3d),
        cmocka_unit_test(test_dynamic_index),
        cmocka_unit_test(test_dynamic_index_nan),
        cmocka_unit_test(test_lookup_by_index),
        cmocka_unit_test(test_element_gf),
        cmocka_unit_test(test_array_functions),
        cmocka_unit_test(test_subrange),
        cmocka_unit_test(test_transpose),
        cmocka_unit_test(test_dimension_position),
        cmocka_unit_test(test_dim_elem),
        cmocka_unit_test(test_stock_element_init),
        cmocka_unit_test(test_module_array),
        cmocka_unit_test(test_macro_array),
        cmocka_unit_test(test_macro_per_element),
        cmocka_unit_test(test_smooth_delay_array),
        cmocka_unit_test(test_examples_documented),
        cmocka_unit_test(test_array_errors),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

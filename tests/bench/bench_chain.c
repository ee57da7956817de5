/* bench_chain.c: how fast the engine compiles and runs a large model, and how much memory each
 * variable costs. It writes, in memory, three models of N stages each, compiles them and runs
 * them under Euler for about 2e7 / N steps, so that every size does a comparable amount of work:
 *
 *   chain    N scalar stages: stock s_i with inflow f_i = (a_{i-1} - s_i) / tau, auxiliary
 *            a_i = gain * s_i, a_0 = input; every s_i starts at 1.
 *   array    the same three variables apply-to-all over a dimension D of N elements, each
 *            element on its own: f[D] = (a_0 - a[D]) / tau, a[D] = gain * s[D], s[D] = D.
 *   coupled  as array, but each element reads its neighbour through a dynamic subscript, a
 *            chain written as an array: f[D] = (a[MAX(D - 1, 1)] - s[D]) / tau.
 *
 * Every model computes 3N elements per evaluation (N auxiliaries, N flows, N derivatives), and
 * the benchmark counts them itself: evals/s = (steps + 1) * 3N / run time, the steps + 1 being
 * Euler's one evaluation at the start of each step and one at the stop time. It prints next to
 * it the ratio of sd_sim_evaluations to that count (1 plus the initial values' share when the
 * engine counts elements; about 1/N of that when it counts an array as one variable).
 *
 * It uses only the public header; it is a benchmark, not a test, and never fails on speed or
 * memory, only when the engine reports an error or computes a wrong answer: s_1 of the chain
 * against its closed form, every element of array against its closed form, every element of
 * coupled against the Euler recurrence computed here (and its first two against closed forms).
 */
#include "simple.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#define BC_TARGET_EVALS 50e6     /* evaluations per second per core wanted at BC_TARGET_N */
#define BC_TARGET_BYTES 200.0    /* bytes per variable wanted at BC_TARGET_N */
#define BC_TARGET_N 100000       /* the size both targets apply to ("the 100 000 chain") */
#define BC_WORK 2e7              /* steps = max(10, BC_WORK / N) */
#define BC_STOP 10.0             /* final time; start is 0 */
#define BC_TAU 1.0               /* time constant of each stage */
#define BC_INPUT 2.0             /* a_0 */
#define BC_INIT 1.0              /* initial value of every stock of the chain */
#define BC_TOL 1e-8              /* relative tolerance of the result checks */

/* The models; bc_kind_name[k] is how the table and -m name them. */
typedef enum { BC_CHAIN, BC_ARRAY, BC_COUPLED, BC_NKINDS } bc_kind;
static const char *const bc_kind_name[BC_NKINDS] = {"chain", "array", "coupled"};

/* A growing text buffer. */
typedef struct {
    char *text; /* NUL-terminated; owned, freed by the caller */
    size_t len; /* bytes used, without the NUL */
    size_t cap; /* bytes allocated */
    int failed; /* 1 once an allocation failed: later appends do nothing */
} bc_buf;

static void bc_append(bc_buf *b, const char *fmt, ...)
{
    va_list ap;
    if (b->failed)
        return;
    for (;;) {
        size_t room = b->cap - b->len;
        va_start(ap, fmt);
        int n = vsnprintf(b->text ? b->text + b->len : NULL, room, fmt, ap);
        va_end(ap);
        if (n < 0) {
            b->failed = 1;
            return;
        }
        if ((size_t)n < room) {
            b->len += (size_t)n;
            return;
        }
        size_t cap = b->cap ? b->cap * 2 : 1 << 16;
        while (cap - b->len <= (size_t)n)
            cap *= 2;
        char *t = realloc(b->text, cap);
        if (!t) {
            b->failed = 1;
            return;
        }
        b->text = t;
        b->cap = cap;
    }
}

/* Model `kind` with n stages as XMILE text; the caller frees b->text. Returns 0, or -1 when
 * out of memory. */
static int bc_model(bc_buf *b, bc_kind kind, long n, double dt)
{
    bc_append(b, "<?xml version=\"1.0\" encoding=\"utf-8\"?>\n"
                 "<xmile version=\"1.0\" xmlns=\"http://docs.oasis-open.org/xmile/ns/XMILE/v1.0\">\n"
                 "<header><name>%s</name><vendor>SIMPLE project</vendor>"
                 "<product version=\"0.1.0\">bench_chain</product></header>\n"
                 "<sim_specs method=\"Euler\"><start>0</start><stop>%.17g</stop>"
                 "<dt>%.17g</dt></sim_specs>\n",
               bc_kind_name[kind], BC_STOP, dt);
    if (kind != BC_CHAIN)
        bc_append(b, "<dimensions><dim name=\"D\" size=\"%ld\"/></dimensions>\n", n);
    bc_append(b,
              "<model><variables>\n"
              "<aux name=\"tau\"><eqn>%.17g</eqn></aux>\n"
              "<aux name=\"gain\"><eqn>1</eqn></aux>\n"
              "<aux name=\"a_0\"><eqn>%.17g</eqn></aux>\n",
              BC_TAU, BC_INPUT);
    if (kind == BC_CHAIN) {
        for (long i = 1; i <= n; i++)
            bc_append(b,
                      "<stock name=\"s_%ld\"><eqn>%.17g</eqn><inflow>f_%ld</inflow></stock>\n"
                      "<flow name=\"f_%ld\"><eqn>(a_%ld - s_%ld) / tau</eqn></flow>\n"
                      "<aux name=\"a_%ld\"><eqn>gain * s_%ld</eqn></aux>\n",
                      i, BC_INIT, i, i, i - 1, i, i, i);
    } else {
        const char *dim = "<dimensions><dim name=\"D\"/></dimensions>";
        bc_append(b,
                  "<stock name=\"s\">%s<eqn>D</eqn><inflow>f</inflow></stock>\n"
                  "<flow name=\"f\">%s<eqn>%s</eqn></flow>\n"
                  "<aux name=\"a\">%s<eqn>gain * s[D]</eqn></aux>\n",
                  dim, dim,
                  kind == BC_ARRAY ? "(a_0 - a[D]) / tau" : "(a[MAX(D - 1, 1)] - s[D]) / tau",
                  dim);
    }
    bc_append(b, "</variables></model>\n</xmile>\n");
    return b->failed ? -1 : 0;
}

static double bc_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* What the row callback keeps: the last saved row's time and the checked columns. */
typedef struct {
    int first;    /* first checked output column: s_1 of the chain, s[1] of the arrays */
    int count;    /* checked columns: 1 for the chain, N for the arrays */
    int rows;     /* rows seen */
    int short_row; /* 1 when a row had fewer values than first + count */
    double time;  /* time of the last row */
    double *vals; /* count values of the last row */
} bc_rows;

static int bc_on_row(void *user, double time, const double *values, int nvalues)
{
    bc_rows *r = user;
    r->rows++;
    r->time = time;
    if (r->first + r->count > nvalues) {
        r->short_row = 1;
        return 1;
    }
    memcpy(r->vals, values + r->first, (size_t)r->count * sizeof(double));
    return 0;
}

static int bc_close(double got, double want)
{
    return fabs(got - want) <= BC_TOL * fmax(1.0, fabs(want)); /* false for NaN */
}

/* Checks the final values r->vals of model kind (n stages, `steps` Euler steps of dt) against
 * closed forms or the Euler recurrence. Returns 0, or -1 after printing the first wrong one. */
static int bc_check(bc_kind kind, long n, long steps, double dt, const bc_rows *r)
{
    if (r->short_row || r->rows < 1 || fabs(r->time - BC_STOP) > 1e-9 * BC_STOP) {
        fprintf(stderr, "bench_chain: %s (N = %ld): last row at t = %.17g (%d rows%s), "
                        "expected t = %g\n",
                bc_kind_name[kind], n, r->time, r->rows, r->short_row ? ", too short" : "",
                BC_STOP);
        return -1;
    }
    double q = pow(1 - dt / BC_TAU, (double)steps); /* Euler's decay over the whole run */
    double *ref = NULL;
    if (kind == BC_COUPLED) {
        /* The recurrence with the engine's operations in its order: a = gain s,
         * f_k = (a_{max(k-1,1)} - s_k) / tau, s += dt f; it is a chain whose first stage feeds
         * itself, so s_1 stays 1 and s_2 = 1 + (2 - 1) q. */
        ref = malloc(2 * (size_t)n * sizeof(double));
        if (!ref) {
            fprintf(stderr, "bench_chain: out of memory checking %s (N = %ld)\n",
                    bc_kind_name[kind], n);
            return -1;
        }
        double *s = ref, *a = ref + n;
        for (long k = 0; k < n; k++)
            s[k] = (double)(k + 1);
        for (long st = 0; st < steps; st++) {
            for (long k = 0; k < n; k++)
                a[k] = 1.0 * s[k];
            for (long k = 0; k < n; k++)
                s[k] += dt * ((a[k > 0 ? k - 1 : 0] - s[k]) / BC_TAU);
        }
    }
    int rc = 0;
    for (long k = 0; k < r->count && rc == 0; k++) {
        double got = r->vals[k], want, closed = NAN;
        const char *what;
        switch (kind) {
        case BC_CHAIN: /* s_1 = input + (init - input) q */
            want = BC_INPUT + (BC_INIT - BC_INPUT) * q;
            what = "closed form";
            break;
        case BC_ARRAY: /* s[k] = input + (k - input) q */
            want = BC_INPUT + ((double)(k + 1) - BC_INPUT) * q;
            what = "closed form";
            break;
        default:
            want = ref[k];
            what = "Euler recurrence";
            if (k == 0)
                closed = 1.0;
            else if (k == 1)
                closed = 1.0 + q;
            break;
        }
        if (!bc_close(got, want) || (!isnan(closed) && !bc_close(got, closed))) {
            char also[64] = "";
            if (!isnan(closed))
                snprintf(also, sizeof also, ", closed form %.17g", closed);
            fprintf(stderr,
                    "bench_chain: wrong result (%s, N = %ld): s%s%ld%s = %.17g at t = %g, "
                    "expected %.17g (%s%s)\n",
                    bc_kind_name[kind], n, kind == BC_CHAIN ? "_" : "[", k + 1,
                    kind == BC_CHAIN ? "" : "]", got, r->time, want, what, also);
            rc = -1;
        }
    }
    free(ref);
    return rc;
}

/* Results of one model and size. */
typedef struct {
    bc_kind kind;
    long n;           /* stages */
    int vars;         /* output variables (an array's elements count one each) */
    long steps;       /* Euler steps */
    double compile_s; /* sd_model_load_buffer wall time */
    double run_s;     /* sd_sim_run wall time */
    double evals;     /* element evaluations the benchmark counts: (steps + 1) * 3N */
    double engine;    /* sd_sim_evaluations */
    double bytes;     /* (model + simulation memory) / variables */
} bc_result;

/* Builds, compiles, runs and checks model kind with n stages. Returns 0, or -1 after printing
 * why. */
static int bc_run(bc_kind kind, long n, bc_result *res)
{
    long steps = (long)(BC_WORK / (double)n);
    if (steps < 10)
        steps = 10;
    double dt = BC_STOP / (double)steps;
    bc_buf b = {0};
    if (bc_model(&b, kind, n, dt) != 0) {
        fprintf(stderr, "bench_chain: out of memory writing the %s model (N = %ld)\n",
                bc_kind_name[kind], n);
        free(b.text);
        return -1;
    }

    int rc = -1;
    sd_diags *d = sd_diags_new();
    sd_model *m = NULL;
    sd_sim *s = NULL;
    bc_rows rows = {0};
    if (!d) {
        fprintf(stderr, "bench_chain: out of memory\n");
        goto done;
    }
    double t0 = bc_now();
    int st = sd_model_load_buffer(b.text, b.len, "chain.xmile", d, &m);
    res->compile_s = bc_now() - t0;
    if (st != SD_OK) {
        sd_diags_print(d, stderr);
        fprintf(stderr, "bench_chain: the %s model (N = %ld) did not compile (status %d)\n",
                bc_kind_name[kind], n, st);
        goto done;
    }

    sd_sim_options o;
    sd_sim_options_default(&o);
    o.start = 0;
    o.stop = BC_STOP;
    o.dt = dt;
    o.saveper = BC_STOP; /* two rows: the start and the end */
    o.method = SD_EULER;
    s = sd_sim_new(m, &o, d);
    if (!s) {
        sd_diags_print(d, stderr);
        fprintf(stderr, "bench_chain: could not create the simulation (%s, N = %ld)\n",
                bc_kind_name[kind], n);
        goto done;
    }
    if (kind == BC_CHAIN) {
        rows.first = sd_model_find_var(m, "s_1");
        rows.count = 1;
    } else {
        rows.first = sd_model_find_columns(m, "s", &rows.count);
    }
    if (rows.first < 0 || rows.count != (kind == BC_CHAIN ? 1 : n)) {
        fprintf(stderr, "bench_chain: the compiled %s model has no %s (found %d columns)\n",
                bc_kind_name[kind], kind == BC_CHAIN ? "variable s_1" : "array s of N columns",
                rows.count);
        goto done;
    }
    rows.vals = malloc((size_t)rows.count * sizeof(double));
    if (!rows.vals) {
        fprintf(stderr, "bench_chain: out of memory\n");
        goto done;
    }
    t0 = bc_now();
    st = sd_sim_run(s, bc_on_row, &rows, d);
    res->run_s = bc_now() - t0;
    if (st != SD_OK) {
        sd_diags_print(d, stderr);
        fprintf(stderr, "bench_chain: the run failed (%s, N = %ld, status %d)\n",
                bc_kind_name[kind], n, st);
        goto done;
    }
    if (bc_check(kind, n, steps, dt, &rows) != 0)
        goto done;

    res->kind = kind;
    res->n = n;
    res->vars = sd_model_var_count(m);
    res->steps = steps;
    res->evals = (double)(steps + 1) * 3.0 * (double)n;
    res->engine = sd_sim_evaluations(s);
    res->bytes = res->vars > 0
                     ? (double)(sd_model_memory(m) + sd_sim_memory(s)) / (double)res->vars
                     : 0;
    rc = 0;
done:
    free(rows.vals);
    sd_sim_free(s);
    sd_model_free(m);
    sd_diags_free(d);
    free(b.text);
    return rc;
}

/* ---- the tiers: interpreting, a first run in an empty cache, a warm run ---- */

/* One run of m (kind, n stages, dt) with native code in `mode`: its wall time, or a negative
 * number after printing why it failed or computed a wrong answer. */
static double bc_time_run(const sd_model *m, bc_kind kind, long n, long steps, double dt,
                          int mode, int *native)
{
    sd_diags *d = sd_diags_new();
    sd_sim_options o;
    sd_sim_options_default(&o);
    o.start = 0;
    o.stop = BC_STOP;
    o.dt = dt;
    o.saveper = BC_STOP;
    o.method = SD_EULER;
    o.native = mode;
    sd_sim *s = sd_sim_new(m, &o, d);
    bc_rows rows = {0};
    double took = -1;
    if (s) {
        if (kind == BC_CHAIN) {
            rows.first = sd_model_find_var(m, "s_1");
            rows.count = 1;
        } else {
            rows.first = sd_model_find_columns(m, "s", &rows.count);
        }
        rows.vals = malloc((size_t)rows.count * sizeof(double));
        double t0 = bc_now();
        int st = rows.vals ? sd_sim_run(s, bc_on_row, &rows, d) : SD_ENOMEM;
        took = bc_now() - t0;
        if (native)
            *native = sd_sim_native_used(s, NULL);
        if (st != SD_OK || bc_check(kind, n, steps, dt, &rows) != 0) {
            sd_diags_print(d, stderr);
            took = -1;
        }
    }
    free(rows.vals);
    sd_sim_free(s); /* a compilation still under way goes on alone */
    sd_diags_free(d);
    return took;
}

enum { BC_REPEATS = 3 };

/* The speed of a run as a user meets it, for model kind with n stages: the interpreter's
 * time (best of BC_REPEATS), a first run with AUTO in an empty cache folder (best of
 * BC_REPEATS, each in a folder of its own, each compilation waited for before the next
 * measurement), and a warm run (AUTO, the object in the cache, best of BC_REPEATS). Prints
 * one line; 0 when both targets are met (or the second does not apply), 1 when one is
 * missed, -1 on a failure. */
static int bc_tiers(bc_kind kind, long n)
{
    long steps = (long)(BC_WORK / (double)n);
    if (steps < 10)
        steps = 10;
    double dt = BC_STOP / (double)steps;
    bc_buf b = {0};
    sd_diags *d = sd_diags_new();
    sd_model *m = NULL;
    if (bc_model(&b, kind, n, dt) != 0 ||
        sd_model_load_buffer(b.text, b.len, "chain.xmile", d, &m) != SD_OK) {
        sd_diags_print(d, stderr);
        free(b.text);
        sd_diags_free(d);
        return -1;
    }
    free(b.text);
    sd_diags_free(d);
    const char *old = getenv("SIMPLE_CACHE_DIR");
    char *saved = old ? strdup(old) : NULL;
    double vm = 1e30, first = 1e30, warm = 1e30;
    int ok = 1, switched = 0, native = 0;
    char dirs[BC_REPEATS][64];
    for (int r = 0; r < BC_REPEATS && ok; r++) {
        double t = bc_time_run(m, kind, n, steps, dt, SD_NATIVE_OFF, NULL);
        ok = t >= 0;
        vm = t < vm ? t : vm;
    }
    for (int r = 0; r < BC_REPEATS && ok; r++) {
        snprintf(dirs[r], sizeof dirs[r], "/tmp/simple-bench-tiers-XXXXXX");
        if (!mkdtemp(dirs[r]) || setenv("SIMPLE_CACHE_DIR", dirs[r], 1) != 0) {
            ok = 0;
            break;
        }
        int used = 0;
        double t = bc_time_run(m, kind, n, steps, dt, SD_NATIVE_AUTO, &used);
        ok = t >= 0;
        switched |= used;
        first = t < first ? t : first;
        /* an ON run waits for the compilation the first run started (not timed) */
        ok = ok && bc_time_run(m, kind, n, steps, dt, SD_NATIVE_ON, NULL) >= 0;
    }
    for (int r = 0; r < BC_REPEATS && ok; r++) {
        int used = 0;
        double t = bc_time_run(m, kind, n, steps, dt, SD_NATIVE_AUTO, &used);
        ok = t >= 0;
        native |= used;
        warm = t < warm ? t : warm;
    }
    for (int r = 0; r < BC_REPEATS; r++) {
        char cmd[256];
        if (strncmp(dirs[r], "/tmp/simple-bench-tiers-", 24) == 0 && !strchr(dirs[r], 'X')) {
            snprintf(cmd, sizeof cmd, "rm -rf '%s'", dirs[r]);
            if (system(cmd) != 0)
                fprintf(stderr, "bench_chain: could not remove %s\n", dirs[r]);
        }
    }
    if (saved)
        setenv("SIMPLE_CACHE_DIR", saved, 1);
    else
        unsetenv("SIMPLE_CACHE_DIR");
    free(saved);
    sd_model_free(m);
    if (!ok)
        return -1;
    double r1 = first / vm, r2 = vm / warm;
    int met1 = r1 <= 1.25, applies = vm > 0.2, met2 = !applies || r2 >= 3;
    printf("%-8s %9ld %10.3f %10.3f %10.3f %8.2f %-7s %8.2f %-12s%s\n", bc_kind_name[kind], n, vm,
           first, warm, r1, met1 ? "met" : "MISSED", r2,
           !applies ? "(n/a)" : met2 ? "met" : "MISSED",
           native ? (switched ? "  (switched mid-run)" : "") : "  (no native code)");
    fflush(stdout);
    return met1 && met2 ? 0 : 1;
}

static void bc_usage(FILE *out)
{
    fprintf(out,
            "usage: bench_chain [--tiers] [-m chain|array|coupled]... [N]...\n"
            "Compiles and runs models of N stages (default: 10 1000 100000) under Euler and\n"
            "prints compile time, evaluations per second and bytes per variable: a chain of\n"
            "scalar stages, the same stage as an apply-to-all array over N elements, and that\n"
            "array coupled through a dynamic subscript (-m picks models; default: all three).\n"
            "--tiers: instead, each model interpreted, as a first run in an empty cache and\n"
            "warm, and the ratios against their targets.\n"
            "Exits 1 when a model fails to compile or run or computes a wrong answer.\n");
}

int main(int argc, char **argv)
{
    long sizes[32];
    int nsizes = 0, tiers = 0;
    int want[BC_NKINDS] = {0}, anykind = 0;
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "-h") == 0 || strcmp(argv[i], "--help") == 0) {
            bc_usage(stdout);
            return 0;
        }
        if (strcmp(argv[i], "--tiers") == 0) {
            tiers = 1;
            continue;
        }
        if (strcmp(argv[i], "-m") == 0) {
            int k = BC_NKINDS;
            if (i + 1 < argc)
                for (k = 0; k < BC_NKINDS; k++)
                    if (strcmp(argv[i + 1], bc_kind_name[k]) == 0)
                        break;
            if (k == BC_NKINDS) {
                fprintf(stderr, "bench_chain: -m wants chain, array or coupled\n");
                bc_usage(stderr);
                return 2;
            }
            want[k] = anykind = 1;
            i++;
            continue;
        }
        char *end;
        long n = strtol(argv[i], &end, 10);
        if (*argv[i] == '\0' || *end != '\0' || n < 1 || n > 100000000 ||
            nsizes == (int)(sizeof sizes / sizeof sizes[0])) {
            fprintf(stderr, "bench_chain: bad size '%s'\n", argv[i]);
            bc_usage(stderr);
            return 2;
        }
        sizes[nsizes++] = n;
    }
    if (nsizes == 0) {
        sizes[nsizes++] = 10;
        sizes[nsizes++] = 1000;
        sizes[nsizes++] = BC_TARGET_N;
    }
    if (!anykind)
        for (int k = 0; k < BC_NKINDS; k++)
            want[k] = 1;

    if (tiers) {
        printf("a run as a user meets it (Euler, about %.0e/N steps; seconds, best of %d):\n"
               "interpreted, a first run with --native auto in an empty cache (compiling in\n"
               "the background), a warm run (the object in the cache); targets: first <= 1.25 x\n"
               "interpreted; interpreted >= 3 x warm for runs longer than 0.2 s\n",
               BC_WORK, BC_REPEATS);
        printf("%-8s %9s %10s %10s %10s %8s %-7s %8s\n", "model", "N", "interp", "first",
               "warm", "first/i", "", "i/warm");
        int worst = 0;
        for (int k = 0; k < BC_NKINDS; k++)
            for (int i = 0; want[k] && i < nsizes; i++) {
                int rc = bc_tiers((bc_kind)k, sizes[i]);
                worst = rc < 0 ? -1 : (worst < 0 ? worst : (rc > worst ? rc : worst));
            }
        printf("tiers: %s\n", worst == 0 ? "every target met" : worst > 0 ? "a target MISSED"
                                                                         : "FAILED");
        return worst < 0 ? 1 : 0;
    }
    printf("N stages, Euler, about %.0e/N steps:\n"
           "  chain    s_i' = f_i = (a_{i-1} - s_i)/tau, a_i = gain * s_i (scalars)\n"
           "  array    s[D]' = f[D] = (a_0 - a[D])/tau, a[D] = gain * s[D], D of N elements\n"
           "  coupled  s[D]' = f[D] = (a[MAX(D - 1, 1)] - s[D])/tau, a[D] = gain * s[D]\n"
           "evals/s: (steps + 1) x 3N element evaluations (a, f, d/dt s), counted here, per\n"
           "second of run; engine/own = sd_sim_evaluations / that count; variables = output\n"
           "columns (one per array element)\n\n",
           BC_WORK);
    printf("%-8s %9s %10s %10s %9s %9s %11s %10s %10s\n", "model", "N", "variables",
           "compile s", "run s", "steps", "evals/s", "engine/own", "bytes/var");
    int failed = 0;
    int seen[BC_NKINDS] = {0};
    double speed[BC_NKINDS] = {0}, bytes[BC_NKINDS] = {0};
    for (int k = 0; k < BC_NKINDS; k++) {
        if (!want[k])
            continue;
        for (int i = 0; i < nsizes; i++) {
            bc_result r = {0};
            if (bc_run((bc_kind)k, sizes[i], &r) != 0) {
                failed = 1;
                continue;
            }
            double rate = r.run_s > 0 ? r.evals / r.run_s : 0;
            double ratio = r.evals > 0 ? r.engine / r.evals : 0;
            printf("%-8s %9ld %10d %10.4f %9.3f %9ld %11.3e %10.4f %10.1f%s\n",
                   bc_kind_name[k], r.n, r.vars, r.compile_s, r.run_s, r.steps, rate, ratio,
                   r.bytes, ratio < 0.99 ? "  (engine undercounts)" : "");
            fflush(stdout);
            if (r.n == BC_TARGET_N) {
                seen[k] = 1;
                speed[k] = rate;
                bytes[k] = r.bytes;
            }
        }
    }
    printf("\ntargets at N = %d:\n", BC_TARGET_N);
    for (int k = 0; k < BC_NKINDS; k++) {
        if (!want[k])
            continue;
        if (!seen[k]) {
            printf("  %-8s (not run at N = %d)\n", bc_kind_name[k], BC_TARGET_N);
            continue;
        }
        printf("  %-8s evals/s   >= %.0e per core  %11.3e  %s\n", bc_kind_name[k],
               BC_TARGET_EVALS, speed[k], speed[k] >= BC_TARGET_EVALS ? "met" : "MISSED");
        printf("  %-8s bytes/var <= %-5.0f           %11.1f  %s\n", bc_kind_name[k],
               BC_TARGET_BYTES, bytes[k], bytes[k] <= BC_TARGET_BYTES ? "met" : "MISSED");
    }
    if (failed)
        printf("\nbench_chain: FAILED (a model did not compile or run, or computed a wrong "
               "answer; see above)\n");
    return failed ? 1 : 0;
}

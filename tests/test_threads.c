/* test_threads.c: the engine's promise that a compiled model is read-only, so that many
 * simulations can run it at once, and that reading and compiling keep no shared state.
 *
 * Every result computed in a thread is compared bitwise with the same run done serially in
 * the main thread first. The chain runs in threads once more as native code (engine/native.h)
 * against the interpreter's serial results, the threads compiling into one fresh cache folder
 * at once. Threads never call cmocka (it is not thread-safe): they count their
 * mismatches and the main thread asserts on the counts. Run under valgrind --tool=helgrind by
 * hand to look for races the comparison cannot see.
 */
#include "testutil.h"

#include <pthread.h>
#include <stdlib.h>
#include <string.h>

#include "clirun.h"
#include "rows.h"
#include "simple.h"
#include "testmodel.h"

#define PREDATOR_PREY SIMPLE_SOURCE_DIR "/models/examples/predator_prey.xmile"
#define BAD_NAMES SIMPLE_SOURCE_DIR "/tests/data/models/bad_names.xmile"

enum {
    NTHREADS = 8,   /* concurrent simulations */
    NSETTINGS = 8,  /* distinct sd_sim_set values; thread t starts at setting t */
    ROUNDS = 40,    /* runs per thread (SIMPLE_THREAD_ROUNDS overrides: fewer under helgrind) */
    NLOADERS = 2,   /* concurrent loads */
    LOAD_ROUNDS = 8,
    CHAIN = 50,     /* stocks in the generated chain */
};

/* ---- results: every saved row, kept whole for a bitwise comparison ---- */

typedef tr_flat result; /* tests/rows.c keeps the rows, without cmocka */

/* One run of m with constant `name` set to value (no set when name is NULL) into r.
 * Returns the run's status, or SD_EMODEL when the set or the simulation failed. Safe to call
 * from any thread: everything it touches is its own, except the shared model. */
static int run_mode(const sd_model *m, const char *name, double value, int native, result *r)
{
    sd_diags *d = sd_diags_new();
    sd_sim_options o;
    sd_sim_options_default(&o);
    o.native = native;
    sd_sim *s = d ? sd_sim_new(m, &o, d) : NULL;
    int rc = s ? SD_OK : SD_EMODEL;
    if (rc == SD_OK && name)
        rc = sd_sim_set(s, name, value, d);
    r->n = 0;
    r->overflow = 0;
    if (rc == SD_OK)
        rc = sd_sim_run(s, tr_keep_flat, r, d);
    if (rc == SD_OK && native == SD_NATIVE_ON && !sd_sim_native_used(s, NULL))
        rc = SD_ERUN; /* a silent fallback would prove nothing */
    sd_sim_free(s);
    sd_diags_free(d);
    return rc;
}

/* run_mode with the engine's default (AUTO: the interpreter, for runs this short) */
static int run_once(const sd_model *m, const char *name, double value, result *r)
{
    return run_mode(m, name, value, SD_NATIVE_AUTO, r);
}

/* ---- the models ---- */

/* A chain of CHAIN stocks: s0 starts at 100 * gain and drains at rate k into s1, which drains
 * into s2, and so on; the last stock only fills. Written out here so that its size is known. */
static char *chain_text(void)
{
    size_t cap = 64 * 1024, n = 0;
    char *buf = malloc(cap);
    assert_non_null(buf);
#define PUT(...) (n += (size_t)snprintf(buf + n, cap - n, __VA_ARGS__), assert_true(n < cap))
    PUT("<xmile xmlns=\"http://docs.oasis-open.org/xmile/ns/XMILE/v1.0\" version=\"1.0\">\n"
        "<header><vendor>SIMPLE tests</vendor></header>\n"
        "<sim_specs method=\"RK4\"><start>0</start><stop>40</stop><dt>0.125</dt></sim_specs>\n"
        "<model><variables>\n"
        "<aux name=\"k\"><eqn>0.3</eqn></aux>\n<aux name=\"gain\"><eqn>1</eqn></aux>\n");
    for (int i = 0; i < CHAIN; i++) {
        PUT("<stock name=\"s%d\"><eqn>%s</eqn>", i, i == 0 ? "100 * gain" : "0");
        if (i > 0)
            PUT("<inflow>f%d</inflow>", i - 1);
        if (i < CHAIN - 1)
            PUT("<outflow>f%d</outflow>", i);
        PUT("</stock>\n");
        if (i < CHAIN - 1)
            PUT("<flow name=\"f%d\"><eqn>k * s%d</eqn></flow>\n", i, i);
    }
    PUT("</variables></model></xmile>\n");
#undef PUT
    return buf;
}

/* ---- many simulations of one model ---- */

typedef struct {
    const sd_model *m;        /* shared */
    const char *name;         /* the constant each setting changes */
    const double *values;     /* NSETTINGS values */
    const result *reference;  /* NSETTINGS serial results */
    int first;                /* this thread's first setting */
    int nruns;                /* runs to do */
    int native;               /* sd_native of the threads' runs */
    int runs, failures;       /* out: runs done, runs that differ or fail */
} sim_job;

/* Runs per thread: ROUNDS, or $SIMPLE_THREAD_ROUNDS when set (read before any thread starts). */
static int rounds(void)
{
    const char *s = getenv("SIMPLE_THREAD_ROUNDS");
    int n = s ? atoi(s) : 0;
    return n > 0 ? n : ROUNDS;
}

static void *sim_worker(void *arg)
{
    sim_job *j = arg;
    result r = {0};
    for (int k = 0; k < j->nruns; k++) {
        int set = (j->first + k) % NSETTINGS; /* threads run different settings at once */
        int rc = run_mode(j->m, j->name, j->values[set], j->native, &r);
        j->runs++;
        if (rc != SD_OK || !tr_same_flat(&r, &j->reference[set]))
            j->failures++;
    }
    free(r.v);
    return NULL;
}

/* Serial references first (interpreted), then NTHREADS threads running every setting
 * concurrently, interpreted or as native code (native: an sd_native). */
static void check_concurrent_sims(const sd_model *m, const char *name, const double *values,
                                  int native)
{
    result ref[NSETTINGS] = {{0}};
    for (int i = 0; i < NSETTINGS; i++) {
        assert_int_equal(run_once(m, name, values[i], &ref[i]), SD_OK);
        assert_true(ref[i].n > 0);
        if (i > 0) /* the settings must matter, or the comparison proves little */
            assert_false(tr_same_flat(&ref[i], &ref[0]));
    }
    /* serial repeat: a run is a pure function of the model and the settings */
    result again = {0};
    assert_int_equal(run_once(m, name, values[3], &again), SD_OK);
    assert_true(tr_same_flat(&again, &ref[3]));
    free(again.v);

    pthread_t tid[NTHREADS];
    sim_job jobs[NTHREADS];
    int nruns = rounds();
    for (int t = 0; t < NTHREADS; t++) {
        jobs[t] = (sim_job){.m = m, .name = name, .values = values, .reference = ref,
                            .first = t % NSETTINGS, .nruns = nruns, .native = native};
        assert_int_equal(pthread_create(&tid[t], NULL, sim_worker, &jobs[t]), 0);
    }
    for (int t = 0; t < NTHREADS; t++) {
        assert_int_equal(pthread_join(tid[t], NULL), 0);
        if (jobs[t].failures)
            print_error("thread %d: %d of %d runs differ from the serial run\n", t,
                        jobs[t].failures, jobs[t].runs);
        assert_int_equal(jobs[t].failures, 0);
        assert_int_equal(jobs[t].runs, nruns);
    }
    for (int i = 0; i < NSETTINGS; i++)
        free(ref[i].v);
}

static void test_predator_prey_threads(void **state)
{
    (void)state;
    static const double births[NSETTINGS] = {1, 0.9, 0.8, 1.1, 1.2, 0.75, 1.05, 0.95};
    sd_model *m = tm_load(PREDATOR_PREY);
    check_concurrent_sims(m, "Hare Birth Rate", births, SD_NATIVE_AUTO);
    sd_model_free(m);
}

static void test_chain_threads(void **state)
{
    (void)state;
    static const double rates[NSETTINGS] = {0.3, 0.1, 0.2, 0.25, 0.35, 0.4, 0.15, 0.05};
    char *text = chain_text();
    sd_model *m = tm_load_buffer(text, strlen(text), "chain.xmile");
    free(text);
    assert_int_equal(sd_model_var_count(m), 2 + CHAIN + CHAIN - 1);
    check_concurrent_sims(m, "k", rates, SD_NATIVE_AUTO);

    /* as native code, eight threads compiling the eight settings into one empty cache */
    cr_run *cache = cr_new("threads-cache");
    assert_non_null(cache);
    const char *old = getenv("SIMPLE_CACHE_DIR");
    char *saved = old ? strdup(old) : NULL;
    assert_int_equal(setenv("SIMPLE_CACHE_DIR", cache->dir, 1), 0);
    check_concurrent_sims(m, "k", rates, SD_NATIVE_ON);
    if (saved)
        setenv("SIMPLE_CACHE_DIR", saved, 1);
    else
        unsetenv("SIMPLE_CACHE_DIR");
    free(saved);
    assert_int_equal(cr_free(cache), 0);

    /* the chain conserves its content: sum of the stocks = 100 * gain at every row */
    result r = {0};
    assert_int_equal(run_once(m, "gain", 2, &r), SD_OK);
    int cols = sd_model_var_count(m);
    int first = sd_model_find_var(m, "s0");
    assert_true(first >= 0);
    for (size_t row = 0; row < r.n; row += 1 + (size_t)cols) {
        double sum = 0;
        for (int i = 0; i < CHAIN; i++) {
            char name[16];
            snprintf(name, sizeof name, "s%d", i);
            sum += r.v[row + 1 + (size_t)sd_model_find_var(m, name)];
        }
        assert_close(sum, 200, 1e-10);
    }
    free(r.v);
    sd_model_free(m);
}

/* ---- concurrent loading and compiling ---- */

typedef struct {
    const char *path;         /* model file */
    const result *reference;  /* serial run of a serial load (NULL: the load must fail) */
    const char *messages;     /* expected diagnostics, one a line, when the load must fail */
    int check;                /* 0: only load (and run), nothing to compare with yet */
    int failures;             /* out */
} load_job;

static char *all_messages(const sd_diags *d)
{
    size_t cap = 1, n = 0;
    for (int i = 0; i < sd_diags_count(d); i++)
        cap += strlen(sd_diags_message(d, i)) + 1;
    char *s = malloc(cap);
    if (!s)
        return NULL;
    s[0] = '\0';
    for (int i = 0; i < sd_diags_count(d); i++) {
        const char *msg = sd_diags_message(d, i);
        memcpy(s + n, msg, strlen(msg));
        n += strlen(msg);
        s[n++] = '\n';
    }
    s[n] = '\0';
    return s;
}

static void *load_worker(void *arg)
{
    load_job *j = arg;
    result r = {0};
    for (int k = 0; k < LOAD_ROUNDS; k++) {
        sd_diags *d = sd_diags_new();
        sd_model *m = NULL;
        int rc = sd_model_load(j->path, d, &m);
        if (!j->check) {
            if (m)
                run_once(m, NULL, 0, &r);
        } else if (j->reference) {
            if (rc != SD_OK || run_once(m, NULL, 0, &r) != SD_OK ||
                !tr_same_flat(&r, j->reference))
                j->failures++;
        } else {
            char *msgs = all_messages(d);
            if (rc != SD_EMODEL || m || !msgs || strcmp(msgs, j->messages) != 0)
                j->failures++;
            free(msgs);
        }
        sd_model_free(m);
        sd_diags_free(d);
    }
    free(r.v);
    return NULL;
}

/* First in the file, so that the first loads of the process (and libxml2's initialisation)
 * happen in two threads at once. Each pair of threads loads a good and a bad model.
 * Helgrind reports races inside libxml2 2.9's xmlInitParser here (and nothing once one load
 * has been done serially): the engine calls it from every read, and 2.9 wants it called once
 * from the main thread first. */
static void test_concurrent_loads(void **state)
{
    (void)state;
    pthread_t tid[2 * NLOADERS];
    load_job jobs[2 * NLOADERS];
    result ref = {0};
    char *bad_msgs = NULL;

    /* the threads start before any serial load; the references are compared afterwards */
    for (int t = 0; t < 2 * NLOADERS; t++) {
        jobs[t] = (load_job){.path = t % 2 ? BAD_NAMES : PREDATOR_PREY};
        assert_int_equal(pthread_create(&tid[t], NULL, load_worker, &jobs[t]), 0);
    }
    for (int t = 0; t < 2 * NLOADERS; t++)
        assert_int_equal(pthread_join(tid[t], NULL), 0);

    /* serial references, then the same work again in threads, now with the comparison */
    sd_model *m = tm_load(PREDATOR_PREY);
    assert_int_equal(run_once(m, NULL, 0, &ref), SD_OK);
    sd_model_free(m);
    sd_diags *d = sd_diags_new();
    assert_int_equal(sd_model_load(BAD_NAMES, d, &m), SD_EMODEL);
    assert_null(m);
    bad_msgs = all_messages(d);
    assert_non_null(bad_msgs);
    assert_non_null(strstr(bad_msgs, "in 'a': unknown variable 'nosuch'"));
    assert_non_null(strstr(bad_msgs, "in 'b': ABS takes 1 argument, not 2"));
    sd_diags_free(d);

    for (int t = 0; t < 2 * NLOADERS; t++) {
        jobs[t] = (load_job){.path = t % 2 ? BAD_NAMES : PREDATOR_PREY,
                             .reference = t % 2 ? NULL : &ref,
                             .messages = bad_msgs,
                             .check = 1};
        assert_int_equal(pthread_create(&tid[t], NULL, load_worker, &jobs[t]), 0);
    }
    for (int t = 0; t < 2 * NLOADERS; t++) {
        assert_int_equal(pthread_join(tid[t], NULL), 0);
        if (jobs[t].failures)
            print_error("loader %d (%s): %d of %d loads differ\n", t, jobs[t].path,
                        jobs[t].failures, LOAD_ROUNDS);
        assert_int_equal(jobs[t].failures, 0);
    }
    free(bad_msgs);
    free(ref.v);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_concurrent_loads),
        cmocka_unit_test(test_predator_prey_threads),
        cmocka_unit_test(test_chain_threads),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

/* test_tiers.c: a run gives the same rows, bit for bit, whichever way it is evaluated: by the
 * interpreter alone, by the interpreter until native code compiled in the background takes
 * over at a step's start (AUTO with an empty cache), or by native code from the first step
 * (AUTO with the object in the cache). White-box: the simulation's switch_at makes the
 * take-over happen at a chosen step, waiting for the compiler there, so that the switch is
 * tested mid-run every time rather than whenever the compiler happens to finish.
 *
 * And loops over elements written as C loops (test_loops: every loop, however short), against
 * the interpreter; and a program the generator is sure to refuse starting no background job
 * (test_too_big). No timing is checked here: how much faster each tier is, tools/bench says.
 */
#include "testutil.h"

#include <glob.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "clirun.h"
#include "rows.h"
#include "sim.h"
#include "testmodel.h"

#define TT_MODELS SIMPLE_SOURCE_DIR "/models"

typedef struct {
    const char *path;  /* the model */
    double stop;       /* a run long enough for AUTO to want native code */
    double saveper;    /* rows kept few */
    int method;        /* an sd_method */
    long switch_at;    /* the official evaluation native code takes over at */
} tt_case;

/* One run of m as c says, in mode, into *out (emptied first); switch_at as c says when set. */
static sd_sim *tt_run(const sd_model *m, const tt_case *c, int mode, long switch_at,
                      tr_flat *out)
{
    sd_sim_options o;
    sd_sim_options_default(&o);
    o.stop = c->stop;
    o.saveper = c->saveper;
    o.method = c->method;
    o.native = mode;
    sd_diags *d = sd_diags_new();
    sd_sim *s = sd_sim_new(m, &o, d);
    assert_non_null(s);
    s->switch_at = switch_at;
    s->native_look = 0; /* every run wants native code, however short */
    free(out->v);
    memset(out, 0, sizeof *out);
    int rc = sd_sim_run(s, tr_keep_flat, out, d);
    if (rc != SD_OK || sd_diags_count(d) > 0)
        sd_diags_print(d, stderr);
    assert_int_equal(rc, SD_OK);
    assert_int_equal(sd_diags_count(d), 0);
    sd_diags_free(d);
    return s;
}

static void test_switch(void **state)
{
    (void)state;
    static const tt_case cases[] = {
        {TT_MODELS "/examples/teacup.xmile", 2000, 20, SD_EULER, 1000},
        {TT_MODELS "/examples/teacup.xmile", 200, 10, SD_RK4, 10},
        {TT_MODELS "/examples/predator_prey.xmile", NAN, NAN, SD_RK45, 50},
        {TT_MODELS "/examples/arrays/smooth_delay_array.xmile", NAN, NAN, SD_RK2, 5},
        {TT_MODELS "/simple/simple.xmile", 0.3, 1e-3, SD_RK2, 700},
    };
    const char *saved = getenv("SIMPLE_CACHE_DIR");
    char *keep = saved ? strdup(saved) : NULL;
    unsetenv("SIMPLE_NATIVE");
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        const tt_case *c = &cases[i];
        sd_model *m = tm_load(c->path);
        cr_run *dir = cr_new("tiers-cache");
        assert_non_null(dir);
        assert_int_equal(setenv("SIMPLE_CACHE_DIR", dir->dir, 1), 0);
        tr_flat vm = {0}, mid = {0}, warm = {0};
        sd_sim_free(tt_run(m, c, SD_NATIVE_OFF, -1, &vm));
        /* an empty cache: interpreted, then native from evaluation switch_at on */
        sd_sim *s = tt_run(m, c, SD_NATIVE_AUTO, c->switch_at, &mid);
        const char *why;
        int used = sd_sim_native_used(s, &why);
        if (!used || s->switched_at != c->switch_at)
            print_error("%s (%s): native %d (%s), switched at %ld, not %ld\n", c->path,
                        sd_method_name((sd_method)c->method), used, why, s->switched_at,
                        c->switch_at);
        assert_true(used);
        assert_int_equal(s->switched_at, c->switch_at);
        sd_sim_free(s);
        /* the object is in the cache now: native from the first evaluation */
        s = tt_run(m, c, SD_NATIVE_AUTO, -1, &warm);
        assert_true(sd_sim_native_used(s, NULL));
        assert_int_equal(s->switched_at, -1);
        sd_sim_free(s);
        int same_mid = tr_same_flat(&vm, &mid), same_warm = tr_same_flat(&vm, &warm);
        print_message("%s %s  %s (%zu values; switched at evaluation %ld)\n",
                      same_mid && same_warm ? "SAME" : "DIFF",
                      sd_method_name((sd_method)c->method), c->path, vm.n, c->switch_at);
        assert_true(vm.n > 0);
        assert_true(same_mid);
        assert_true(same_warm);
        free(vm.v);
        free(mid.v);
        free(warm.v);
        assert_int_equal(cr_free(dir), 0);
        sd_model_free(m);
    }
    if (keep)
        setenv("SIMPLE_CACHE_DIR", keep, 1);
    else
        unsetenv("SIMPLE_CACHE_DIR");
    free(keep);
}

/* Loops over elements written as C loops (the generator unrolls the short ones the shipped
 * models have): every model with arrays or loops we have, with every loop of at least one
 * element a C loop, native code against the interpreter bit for bit. */
static void test_loops(void **state)
{
    (void)state;
    static const char *const patterns[] = {
        TT_MODELS "/examples/arrays/*.xmile", TT_MODELS "/examples/*.xmile",
        SIMPLE_SOURCE_DIR "/tests/data/native/*.xmile", SIMPLE_SOURCE_DIR "/tests/data/models/*.xmile",
        TT_MODELS "/simple/simple.xmile"};
    const char *saved = getenv("SIMPLE_CACHE_DIR");
    char *keep = saved ? strdup(saved) : NULL;
    cr_run *dir = cr_new("loops-cache");
    assert_non_null(dir);
    assert_int_equal(setenv("SIMPLE_CACHE_DIR", dir->dir, 1), 0);
    int cases = 0, failed = 0;
    for (size_t p = 0; p < sizeof patterns / sizeof patterns[0]; p++) {
        glob_t g;
        if (glob(patterns[p], 0, NULL, &g) != 0)
            continue;
        for (size_t i = 0; i < g.gl_pathc; i++) {
            sd_diags *d = sd_diags_new();
            sd_model *m = NULL;
            if (sd_model_load(g.gl_pathv[i], d, &m) != SD_OK) {
                sd_diags_free(d);
                continue;
            }
            tr_flat vm = {0}, nat = {0};
            int rc[2];
            for (int k = 0; k < 2; k++) {
                sd_sim_options o;
                sd_sim_options_default(&o);
                o.native = k ? SD_NATIVE_ON : SD_NATIVE_OFF;
                if (strstr(g.gl_pathv[i], "simple.xmile"))
                    o.stop = 0.05;
                sd_sim *s = sd_sim_new(m, &o, d);
                assert_non_null(s);
                s->loop_min = 1;
                rc[k] = sd_sim_run(s, tr_keep_flat, k ? &nat : &vm, d);
                if (k && rc[0] == SD_OK && !sd_sim_native_used(s, NULL)) {
                    const char *why;
                    sd_sim_native_used(s, &why);
                    print_message("NOT NATIVE  %s: %s\n", g.gl_pathv[i], why);
                    failed++;
                }
                sd_sim_free(s);
            }
            cases++;
            if (rc[0] != rc[1] || (rc[0] == SD_OK && !tr_same_flat(&vm, &nat))) {
                print_message("DIFF  %s\n", g.gl_pathv[i]);
                failed++;
            }
            free(vm.v);
            free(nat.v);
            sd_model_free(m);
            sd_diags_free(d);
        }
        globfree(&g);
    }
    print_message("loops: %d models with every loop a C loop, %d failed\n", cases, failed);
    assert_true(cases > 20);
    assert_int_equal(failed, 0);
    assert_int_equal(cr_free(dir), 0);
    if (keep)
        setenv("SIMPLE_CACHE_DIR", keep, 1);
    else
        unsetenv("SIMPLE_CACHE_DIR");
    free(keep);
}

/* A chain of n first-order stages as XMILE (as tests/bench/bench_chain.c writes it): stock s_i
 * with inflow f_i = (a_{i-1} - s_i) / tau, a_i = gain * s_i, a_0 = 1. Malloc'd. */
static char *tt_chain(long n, size_t *len)
{
    size_t cap = 400 + (size_t)n * 400, k = 0;
    char *b = malloc(cap);
    assert_non_null(b);
    k += (size_t)snprintf(b + k, cap - k,
                          "<xmile version=\"1.0\" xmlns=\"http://docs.oasis-open.org/xmile/ns/"
                          "XMILE/v1.0\"><header><vendor>t</vendor><product version=\"1\">t"
                          "</product></header><sim_specs method=\"Euler\"><start>0</start>"
                          "<stop>1</stop><dt>0.5</dt></sim_specs><model><variables>"
                          "<aux name=\"tau\"><eqn>2</eqn></aux><aux name=\"gain\"><eqn>0.5"
                          "</eqn></aux><aux name=\"a_0\"><eqn>1</eqn></aux>");
    for (long i = 1; i <= n; i++)
        k += (size_t)snprintf(b + k, cap - k,
                              "<stock name=\"s_%ld\"><eqn>0</eqn><inflow>f_%ld</inflow></stock>"
                              "<flow name=\"f_%ld\"><eqn>(a_%ld - s_%ld) / tau</eqn></flow>"
                              "<aux name=\"a_%ld\"><eqn>gain * s_%ld</eqn></aux>",
                              i, i, i, i - 1, i, i, i);
    k += (size_t)snprintf(b + k, cap - k, "</variables></model></xmile>");
    *len = k;
    return b;
}

/* A program the generator is sure to refuse (a 100 000-stage scalar chain, past
 * SIM_NATIVE_MAX): AUTO starts no background job for it, which would only take a core from
 * the run to find that out, and says why; the generator itself agrees that it is too big. A
 * 100-stage chain is not refused. */
static void test_too_big(void **state)
{
    (void)state;
    const char *saved = getenv("SIMPLE_CACHE_DIR");
    char *keep = saved ? strdup(saved) : NULL;
    cr_run *dir = cr_new("big-cache");
    assert_non_null(dir);
    assert_int_equal(setenv("SIMPLE_CACHE_DIR", dir->dir, 1), 0);
    unsetenv("SIMPLE_NATIVE");
    const long sizes[] = {100000, 100};
    for (int k = 0; k < 2; k++) {
        size_t len;
        char *text = tt_chain(sizes[k], &len);
        sd_diags *d = sd_diags_new();
        sd_model *m = NULL;
        assert_int_equal(sd_model_load_buffer(text, len, "chain.xmile", d, &m), SD_OK);
        free(text);
        assert_int_equal(nt_sure_too_big(&m->flow_prog, SIM_NATIVE_MAX), k == 0);
        sd_sim_options o;
        sd_sim_options_default(&o);
        o.native = SD_NATIVE_AUTO;
        sd_sim *s = sd_sim_new(m, &o, d);
        assert_non_null(s);
        s->native_look = 0;
        assert_int_equal(sd_sim_run(s, NULL, NULL, d), SD_OK);
        const char *why;
        sd_sim_native_used(s, &why);
        if (k == 0) {
            assert_false(s->job.started);
            assert_string_equal(why, "the program is too big to compile");
            /* what the generator says of it */
            nt_run run = {s->v, &s->ctx, s->gfs, NULL, NULL, s->loop_min};
            nt_key key;
            nt_source src;
            assert_int_equal(nt_key_of(m, &run, &key), 0);
            assert_int_equal(nt_generate(m, &run, &key, SIM_NATIVE_MAX, &src), NT_TOO_BIG);
            nt_source_free(&src);
        } else {
            assert_true(s->job.started); /* compiling in the background */
        }
        sd_sim_free(s);
        sd_diags_free(d);
        sd_model_free(m);
    }
    assert_int_equal(cr_free(dir), 0);
    if (keep)
        setenv("SIMPLE_CACHE_DIR", keep, 1);
    else
        unsetenv("SIMPLE_CACHE_DIR");
    free(keep);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_switch),
        cmocka_unit_test(test_loops),
        cmocka_unit_test(test_too_big),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

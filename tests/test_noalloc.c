/* test_noalloc.c: the step loop never allocates. This test binary interposes malloc, calloc
 * and realloc (forwarding to glibc's own entry points) and counts calls made while
 * sd_sim_run steps a model with the fixed-step methods and rk45, interpreted and as native
 * code. CVODE is left out: SUNDIALS allocates its own workspace when a run is set up; so does
 * native code (the generator's text), which is why its count starts at the first row. */
#include "testutil.h"

#include <stdlib.h>
#include <string.h>

#include "simple.h"

static long allocations; /* test-only counter: this process runs one test at a time */

#if !TU_ASAN /* AddressSanitizer's allocator cannot be interposed: the tests skip there */
extern void *__libc_malloc(size_t size);
extern void *__libc_calloc(size_t n, size_t size);
extern void *__libc_realloc(void *p, size_t size);

void *malloc(size_t size)
{
    allocations++;
    return __libc_malloc(size);
}

void *calloc(size_t n, size_t size)
{
    allocations++;
    return __libc_calloc(n, size);
}

void *realloc(void *p, size_t size)
{
    allocations++;
    return __libc_realloc(p, size);
}
#endif

static const char model[] =
    "<xmile xmlns=\"http://docs.oasis-open.org/xmile/ns/XMILE/v1.0\" version=\"1.0\">\n"
    "<header><vendor>SIMPLE tests</vendor></header>\n"
    "<sim_specs><start>0</start><stop>50</stop><dt>0.01</dt></sim_specs>\n"
    "<model><variables>\n"
    "<stock name=\"prey\"><eqn>10</eqn><inflow>births</inflow><outflow>eaten</outflow></stock>\n"
    "<stock name=\"predators\"><eqn>5</eqn><inflow>fed</inflow><outflow>deaths</outflow>"
    "<non_negative/></stock>\n"
    "<flow name=\"births\"><eqn>0.5 * prey * season(TIME)</eqn></flow>\n"
    "<flow name=\"eaten\"><eqn>0.02 * prey * predators + PULSE(1, 5, 10)</eqn></flow>\n"
    "<flow name=\"fed\"><eqn>0.01 * prey * predators</eqn></flow>\n"
    "<flow name=\"deaths\"><eqn>IF predators > 1 THEN 0.3 * predators ELSE STEP(0.1, 20)"
    "</eqn></flow>\n"
    "<aux name=\"memory\"><eqn>PREVIOUS(prey) + INIT(predators)</eqn></aux>\n"
    "<gf name=\"season\"><xscale min=\"0\" max=\"50\"/><ypts>1,0.8,1.2,0.9,1</ypts></gf>\n"
    "</variables></model></xmile>\n";

/* Notes the allocation count at the first row (user: a long, -1 until then). */
static int note_first_row(void *user, double time, const double *values, int n)
{
    long *at_first_row = user;
    (void)time;
    (void)values;
    (void)n;
    if (*at_first_row < 0)
        *at_first_row = allocations;
    return 0;
}

static void test_step_loop_does_not_allocate(void **state)
{
    (void)state;
    tu_skip_asan("malloc cannot be counted under its allocator");
    sd_diags *d = sd_diags_new();
    sd_model *m = NULL;
    assert_int_equal(sd_model_load_buffer(model, strlen(model), "noalloc.xmile", d, &m), SD_OK);
    const int methods[] = {SD_EULER, SD_RK2, SD_RK2_HEUN, SD_RK4, SD_RK45};
    for (int native = 0; native < 2; native++)
        for (size_t i = 0; i < sizeof methods / sizeof methods[0]; i++) {
            sd_sim_options o;
            sd_sim_options_default(&o);
            o.method = methods[i];
            o.native = native ? SD_NATIVE_ON : SD_NATIVE_OFF;
            sd_sim *s = sd_sim_new(m, &o, d);
            assert_non_null(s);
            long before = allocations, at_first_row = -1;
            int rc = sd_sim_run(s, note_first_row, &at_first_row, d);
            long during = allocations - (native ? at_first_row : before);
            if (rc != SD_OK)
                sd_diags_print(d, stderr);
            assert_int_equal(rc, SD_OK);
            assert_true(sd_sim_evaluations(s) > 5000);
            const char *why;
            if (native && !sd_sim_native_used(s, &why))
                fail_msg("native code not used: %s", why);
            print_message("  method %d%s: %ld allocations in the run%s\n", methods[i],
                          native ? " (native code)" : "", during,
                          native ? " after its first row" : "");
            assert_int_equal(during, 0);
            sd_sim_free(s);
        }
    sd_model_free(m);
    sd_diags_free(d);
}

/* The counter counts: a sanity check that the interposition is in effect. */
static void test_counter_works(void **state)
{
    (void)state;
    tu_skip_asan("malloc cannot be counted under its allocator");
    long before = allocations;
    void *volatile p = malloc(16); /* volatile: the pair must not be optimised away */
    assert_true(allocations == before + 1);
    free(p);
}

/* DELAY keeps its history in a buffer of the simulation's (bk_buffer), sized at the initial
 * time for the delay time then: the steps after that allocate nothing, and a second run of the
 * same simulation, which reuses the buffer, allocates nothing at all. The delay (5 time units
 * at DT 0.001) spans more steps than the ring's smallest size. */
static void test_delay_allocates_at_the_start_only(void **state)
{
    (void)state;
    static const char text[] =
        "<xmile xmlns=\"http://docs.oasis-open.org/xmile/ns/XMILE/v1.0\" version=\"1.0\">\n"
        "<header><vendor>SIMPLE tests</vendor></header>\n"
        "<sim_specs><start>0</start><stop>20</stop><dt>0.001</dt></sim_specs>\n"
        "<model><variables>\n"
        "<aux name=\"x\"><eqn>SIN(TIME)</eqn></aux>\n"
        "<aux name=\"T\"><eqn>5 - TIME / 10</eqn></aux>\n"
        "<aux name=\"y\"><eqn>DELAY(x, T)</eqn></aux>\n"
        "</variables></model></xmile>\n";
    sd_diags *d = sd_diags_new();
    sd_model *m = NULL;
    assert_int_equal(sd_model_load_buffer(text, strlen(text), "delay.xmile", d, &m), SD_OK);
    for (int native = 0; native < 2; native++) {
        sd_sim_options o;
        sd_sim_options_default(&o);
        o.native = native ? SD_NATIVE_ON : SD_NATIVE_OFF;
        sd_sim *s = sd_sim_new(m, &o, d);
        assert_non_null(s);
        long at_first_row = -1;
        assert_int_equal(sd_sim_run(s, note_first_row, &at_first_row, d), SD_OK);
        assert_int_equal(allocations - at_first_row, 0);
        long before = allocations;
        at_first_row = -1;
        assert_int_equal(sd_sim_run(s, note_first_row, &at_first_row, d), SD_OK);
        print_message("  DELAY%s: %ld allocations in a second run\n",
                      native ? " (native code)" : "", allocations - before);
        if (!native)
            assert_int_equal(allocations - before, 0);
        else
            assert_int_equal(allocations - at_first_row, 0);
        sd_sim_free(s);
    }
    sd_model_free(m);
    sd_diags_free(d);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_counter_works),
        cmocka_unit_test(test_step_loop_does_not_allocate),
        cmocka_unit_test(test_delay_allocates_at_the_start_only),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

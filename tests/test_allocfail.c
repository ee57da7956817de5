/* test_allocfail.c: allocation-failure injection. The k-th allocation (malloc, calloc,
 * realloc, strdup through them) fails, for every k from 1 to the number a whole load, compile
 * and run of a small model makes; each such load or run must end with SD_ENOMEM or an error
 * that says why (never a crash, never SD_OK with wrong values), and leave no block allocated:
 * the count of live blocks returns to what it was. The counters replace libc's allocator for
 * this process only (as test_noalloc does); under AddressSanitizer, whose allocator cannot be
 * replaced, the tests skip themselves and say so. */
#include "testutil.h"

#include <malloc.h>
#include <stdlib.h>
#include <string.h>

#include "simple.h"

static long fail_at;   /* the allocation number that fails; 0: none (test-only state) */
static long count;     /* allocations asked for since the counter was reset */
static long live;      /* blocks allocated and not freed */

#if !TU_ASAN
extern void *__libc_malloc(size_t size);
extern void *__libc_calloc(size_t n, size_t size);
extern void *__libc_realloc(void *p, size_t size);
extern void __libc_free(void *p);

static int fails(void) { return ++count == fail_at; }

void *malloc(size_t size)
{
    if (fails())
        return NULL;
    void *p = __libc_malloc(size);
    live += p != NULL;
    return p;
}

void *calloc(size_t n, size_t size)
{
    if (fails())
        return NULL;
    void *p = __libc_calloc(n, size);
    live += p != NULL;
    return p;
}

void *realloc(void *p, size_t size)
{
    if (fails())
        return NULL;
    void *q = __libc_realloc(p, size);
    if (!p && q)
        live++;
    else if (p && !q && size == 0)
        live--;
    return q;
}

void free(void *p)
{
    live -= p != NULL;
    __libc_free(p);
}
#endif

/* stocks, flows, a graphical function, a delay, a macro-free array, a module-free model: the
 * stages of a load (XML, equations, names, arrays, order, code) and of a run (state, delays) */
static const char model[] =
    "<xmile xmlns=\"http://docs.oasis-open.org/xmile/ns/XMILE/v1.0\" version=\"1.0\">\n"
    "<sim_specs><start>0</start><stop>4</stop><dt>0.5</dt></sim_specs>\n"
    "<dimensions><dim name=\"r\"><elem name=\"a\"/><elem name=\"b\"/></dim></dimensions>\n"
    "<model><variables>\n"
    "<stock name=\"s\"><eqn>10</eqn><inflow>f</inflow></stock>\n"
    "<flow name=\"f\"><eqn>g(TIME) - 0.1 * s + SMTH1(s, 2)</eqn></flow>\n"
    "<aux name=\"v\"><dimensions><dim name=\"r\"/></dimensions><eqn>s * 2</eqn></aux>\n"
    "<aux name=\"t\"><eqn>SUM(v[*]) + DELAY1(f, 1)</eqn></aux>\n"
    "<gf name=\"g\"><xscale min=\"0\" max=\"4\"/><ypts>1,3,2</ypts></gf>\n"
    "</variables></model></xmile>\n";

typedef struct {
    double last[8]; /* the last row's values */
    int n;          /* how many */
} rows;

static int keep_last(void *user, double time, const double *values, int n)
{
    rows *r = user;
    (void)time;
    r->n = n < 8 ? n : 8;
    memcpy(r->last, values, (size_t)r->n * sizeof *values);
    return 0;
}

/* Loads, compiles and runs the model once; the status of the first stage that failed, with
 * *said set when that failure came with an error in the diagnostics. */
static int load_and_run(rows *r, int *said)
{
    *said = 0;
    sd_diags *d = sd_diags_new();
    if (!d)
        return SD_ENOMEM;
    sd_model *m = NULL;
    int rc = sd_model_load_buffer(model, strlen(model), "alloc.xmile", d, &m);
    if (rc == SD_OK) {
        sd_sim_options o;
        sd_sim_options_default(&o);
        o.native = SD_NATIVE_OFF;
        sd_sim *s = sd_sim_new(m, &o, d);
        rc = s ? sd_sim_run(s, keep_last, r, d) : SD_ENOMEM;
        if (!s && sd_diags_errors(d))
            rc = SD_ERUN;
        sd_sim_free(s);
    }
    *said = sd_diags_errors(d) > 0;
    sd_model_free(m);
    sd_diags_free(d);
    return rc;
}

static void test_every_allocation_fails(void **state)
{
    (void)state;
    tu_skip_asan("its allocator cannot be replaced to fail an allocation");
    rows want = {0}, got;
    int said;
    /* once whole, which also makes libxml2's once-per-process tables */
    assert_int_equal(load_and_run(&want, &said), SD_OK);
    fail_at = 0;
    count = 0;
    long before = live;
    assert_int_equal(load_and_run(&want, &said), SD_OK);
    long total = count;
    assert_int_equal(live, before);
    assert_true(total > 50); /* the counter sees the engine's allocations */
    assert_int_equal(want.n, 5); /* s, f, v[a], v[b], t */
    long clean = 0, recovered = 0;
    for (long k = 1; k <= total; k++) {
        memset(&got, 0, sizeof got);
        count = 0;
        fail_at = k;
        before = live;
        int rc = load_and_run(&got, &said);
        fail_at = 0;
        if (live != before)
            fail_msg("allocation %ld of %ld failing: %ld blocks leaked (status %d)", k, total,
                     live - before, rc);
        if (rc == SD_OK) {
            /* a failure the program could do without (a cache, a message): the same answer */
            for (int i = 0; i < want.n; i++)
                assert_close(got.last[i], want.last[i], 0);
            recovered++;
        } else if (rc != SD_ENOMEM && !said) {
            fail_msg("allocation %ld of %ld failing: status %d without a message", k, total, rc);
        } else {
            clean++;
        }
    }
    print_message("%ld allocations failed one at a time: %ld clean failures, %ld runs that did "
                  "without\n", total, clean, recovered);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_every_allocation_fails),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

/* rows.c: keeping every row of a run (see rows.h). */
#include "testutil.h"

#include <stdlib.h>
#include <string.h>

#include "rows.h"

int tr_keep_row(void *user, double time, const double *values, int n)
{
    tr_rows *r = user;
    assert_int_equal(n, r->ncols);
    if (r->nrows == r->cap) {
        r->cap = r->cap ? 2 * r->cap : 256;
        r->time = realloc(r->time, (size_t)r->cap * sizeof(double));
        r->vals = realloc(r->vals, (size_t)r->cap * (size_t)(n ? n : 1) * sizeof(double));
        assert_non_null(r->time);
        assert_non_null(r->vals);
    }
    r->time[r->nrows] = time;
    memcpy(r->vals + (size_t)r->nrows * (size_t)n, values, (size_t)n * sizeof(double));
    r->nrows++;
    return 0;
}

void tr_run(sd_sim *s, tr_rows *r)
{
    sd_diags *d = sd_diags_new();
    r->ncols = sd_model_var_count(r->m);
    r->nrows = 0;
    int rc = sd_sim_run(s, tr_keep_row, r, d);
    if (rc != SD_OK)
        sd_diags_print(d, stderr);
    sd_diags_free(d); /* before the assert, which does not return */
    assert_int_equal(rc, SD_OK);
}

void tr_free(tr_rows *r)
{
    sd_model_free(r->m);
    free(r->time);
    free(r->vals);
    memset(r, 0, sizeof *r);
}

int tr_col(const tr_rows *r, const char *name)
{
    int c = sd_model_find_var(r->m, name);
    if (c < 0)
        print_error("no output column '%s'\n", name);
    assert_true(c >= 0);
    return c;
}

double tr_at(const tr_rows *r, int i, const char *name)
{
    int c = tr_col(r, name);
    assert_true(i >= 0 && i < r->nrows);
    return r->vals[(size_t)i * (size_t)r->ncols + (size_t)c];
}

int tr_keep_flat(void *user, double time, const double *values, int n)
{
    tr_flat *r = user;
    size_t need = r->n + 1 + (size_t)n;
    if (need > r->cap) {
        size_t cap = r->cap ? r->cap : 4096;
        while (cap < need)
            cap *= 2;
        double *v = realloc(r->v, cap * sizeof(double));
        if (!v) {
            r->overflow = 1;
            return 1;
        }
        r->v = v;
        r->cap = cap;
    }
    r->ncols = n;
    r->v[r->n++] = time;
    memcpy(r->v + r->n, values, (size_t)n * sizeof(double));
    r->n += (size_t)n;
    return 0;
}

int tr_same_flat(const tr_flat *a, const tr_flat *b)
{
    return a->n == b->n && !a->overflow && !b->overflow &&
           memcmp(a->v, b->v, a->n * sizeof(double)) == 0;
}

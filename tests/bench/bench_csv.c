/* bench_csv.c: how fast results are written. The SIMPLE template (models/simple/simple.xmile,
 * or the model given) is run once with every variable saved, its rows kept in memory; then the
 * rows are written to a CSV file through sd_table, as `simple run` writes them, best of 3, and
 * read back to check that every value is the same double. Prints
 *
 *   values=N bytes=B seconds=S values_per_s=R exact=1
 *
 * It is a benchmark, not a test: it fails only when the run fails or a value does not read
 * back exactly. The target (20 million values a second) is tools/bench's to judge.
 */
#include "simple.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

typedef struct {
    double *v;  /* rows of (time, values) */
    size_t n;   /* doubles kept */
    size_t cap; /* doubles allocated */
    int ncols;  /* values per row */
} bv_rows;

static int bv_keep(void *user, double time, const double *values, int n)
{
    bv_rows *r = user;
    if (r->n + (size_t)n + 1 > r->cap) {
        size_t cap = r->cap ? 2 * r->cap : 1 << 20;
        while (cap < r->n + (size_t)n + 1)
            cap *= 2;
        double *v = realloc(r->v, cap * sizeof *v);
        if (!v)
            return 1;
        r->v = v;
        r->cap = cap;
    }
    r->v[r->n++] = time;
    memcpy(r->v + r->n, values, (size_t)n * sizeof *values);
    r->n += (size_t)n;
    r->ncols = n;
    return 0;
}

static double bv_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int main(int argc, char **argv)
{
    const char *path = argc > 1 ? argv[1] : "models/simple/simple.xmile";
    sd_diags *d = sd_diags_new();
    sd_model *m = NULL;
    if (sd_model_load(path, d, &m) != SD_OK) {
        sd_diags_print(d, stderr);
        return 1;
    }
    sd_sim *s = sd_sim_new(m, NULL, d);
    bv_rows rows = {0};
    if (!s || sd_sim_run(s, bv_keep, &rows, d) != SD_OK) {
        sd_diags_print(d, stderr);
        return 1;
    }
    int ncols = rows.ncols;
    size_t nrows = rows.n / ((size_t)ncols + 1);
    const char **names = malloc((size_t)ncols * sizeof *names);
    for (int i = 0; i < ncols; i++)
        names[i] = sd_model_var_name(m, i);
    char dir[] = "/tmp/simple-bench-csv-XXXXXX", out[64];
    if (!mkdtemp(dir))
        return 1;
    snprintf(out, sizeof out, "%s/out.csv", dir);
    double best = 1e30;
    for (int rep = 0; rep < 3; rep++) {
        double t0 = bv_now();
        sd_table *t = sd_table_open(out, d);
        if (!t) {
            sd_diags_print(d, stderr);
            return 1;
        }
        sd_table_header(t, "time", names, ncols);
        for (size_t r = 0; r < nrows; r++) {
            const double *row = rows.v + r * ((size_t)ncols + 1);
            sd_table_row(t, row[0], row + 1, NULL, ncols);
        }
        if (sd_table_close(t, 1, d) != SD_OK) {
            sd_diags_print(d, stderr);
            return 1;
        }
        double took = bv_now() - t0;
        if (took < best)
            best = took;
    }
    struct stat st;
    stat(out, &st);
    /* every value back, bit for bit (-0 is written as 0) */
    sd_csv *in = sd_csv_read(out, d);
    int exact = in && in->nrows == (int)nrows && in->ncols == ncols + 1;
    for (size_t r = 0; exact && r < nrows; r++)
        for (int c = 0; c <= ncols && exact; c++) {
            double want = rows.v[r * ((size_t)ncols + 1) + (size_t)c];
            want = want == 0 ? 0.0 : want;
            exact = memcmp(&in->cols[c][r], &want, sizeof want) == 0;
        }
    sd_csv_free(in);
    unlink(out);
    rmdir(dir);
    double values = (double)nrows * (ncols + 1);
    printf("values=%.0f bytes=%lld seconds=%.4f values_per_s=%.4g exact=%d\n", values,
           (long long)st.st_size, best, values / best, exact);
    free(names);
    free(rows.v);
    sd_sim_free(s);
    sd_model_free(m);
    sd_diags_free(d);
    return exact ? 0 : 1;
}

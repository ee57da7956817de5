/* sensitivity.c: a Monte Carlo sensitivity study (see studies.h).
 *
 * As Vensim does, a base run with the model's own values comes first: it gives the save times
 * every run must have, and it compiles the native code that every run then shares (the
 * runner's simulations declare the parameters varying, so one object serves every value).
 * Then each run sets its parameters (sd_sample_row) and keeps the chosen columns at every save
 * time in its own record. The statistics at each save time are computed afterwards, from the
 * runs in run order, over the runs that did not fail: the same numbers for any number of
 * threads or ranks.
 */
#include <math.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>

#include "studies.h"

typedef struct {
    const sd_sample *sample; /* the values of each run */
    const int *cols;         /* columns kept */
    int ncols;
    int nrows;               /* rows a run keeps: the base run's */
} se_study;

/* Where a run's rows go. */
typedef struct {
    const se_study *st;  /* the study */
    double *rec;         /* the run's record: nrows * ncols values */
    int row;             /* rows seen */
} se_sink;

static int se_keep(void *user, double time, const double *values, int n)
{
    (void)time;
    (void)n;
    se_sink *k = user;
    const se_study *st = k->st;
    if (k->row < st->nrows) {
        double *dst = k->rec + (size_t)k->row * (size_t)st->ncols;
        for (int v = 0; v < st->ncols; v++)
            dst[v] = values[st->cols[v]];
    }
    k->row++;
    return 0;
}

/* Sets run k's values on s (values: scratch for them). */
static void se_set(const sd_sample *sample, long k, sd_sim *s, double *values)
{
    sd_sample_row(sample, k, values);
    for (int p = 0; p < sd_sample_params(sample); p++) {
        if (isnan(values[p]))
            continue; /* the model's value, which sd_sim_reset put back */
        int count, first = sd_sample_columns(sample, p, &count);
        for (int i = 0; i < count; i++)
            sd_sim_set_column(s, first + i, values[p]);
    }
}

static int se_task(void *user, sd_sim *s, long k, void *record, sd_diags *d)
{
    const se_study *st = user;
    int np = sd_sample_params(st->sample);
    double *values = malloc((size_t)(np ? np : 1) * sizeof *values);
    if (!values)
        return SD_ENOMEM;
    se_set(st->sample, k, s, values);
    free(values);
    se_sink sink = {st, record, 0};
    int rc = sd_sim_run(s, se_keep, &sink, d);
    if (rc == SD_OK && sink.row != st->nrows) {
        sd_diags_add(d, NULL, 0, 0, "the run saved %d rows, the base run %d", sink.row,
                     st->nrows);
        rc = SD_ERUN;
    }
    if (rc != SD_OK) /* nothing of a failed run counts: no partial peaks either */
        for (size_t i = 0; i < (size_t)st->nrows * (size_t)st->ncols; i++)
            ((double *)record)[i] = NAN;
    return rc;
}

/* The base run's save times. */
typedef struct {
    double *t;   /* times (malloc'd) */
    int n, cap;  /* used, allocated */
    int failed;  /* out of memory */
} se_times;

static int se_time(void *user, double time, const double *values, int n)
{
    (void)values;
    (void)n;
    se_times *t = user;
    if (SD_GROW(t->t, t->cap, t->n + 1) != 0) {
        t->failed = 1;
        return 1;
    }
    t->t[t->n++] = time;
    return 0;
}

void sd_sens_free(sd_sens_result *r)
{
    if (!r)
        return;
    for (long k = 0; r->messages && k < r->nruns; k++)
        free(r->messages[k]);
    free(r->messages);
    free(r->params);
    free(r->cols);
    free(r->times);
    free(r->series);
    free(r->peaks);
    free(r->status);
    free(r->stats);
    free(r);
}

enum { SE_BLOCK = 8 }; /* save times whose statistics are computed together */

/* Part of the statistics: blocks first, first + step, ... of SE_BLOCK save times. */
typedef struct {
    sd_sens_result *r; /* the study */
    int first, step;   /* its blocks */
    int failed;        /* out of memory */
} se_part;

/* The statistics of a part's blocks: the block of every run that did not fail copied side by
 * side (each run's block is contiguous), so that one cell's values are contiguous and the
 * copies stay in the cache. Each cell is computed alone: who computes it does not matter. */
static void *se_stats_part(void *arg)
{
    se_part *part = arg;
    sd_sens_result *r = part->r;
    int nv = r->nvars, nr = r->nrows;
    size_t ok = (size_t)(r->nruns - r->nfailed), cells = (size_t)SE_BLOCK * (size_t)nv;
    double *x = malloc((cells * ok + 1) * sizeof *x);
    double *scratch = malloc((ok + 1) * sizeof *scratch);
    if (!x || !scratch) {
        part->failed = 1;
        free(x);
        free(scratch);
        return NULL;
    }
    for (int i0 = part->first * SE_BLOCK; i0 < nr; i0 += part->step * SE_BLOCK) {
        int rows = nr - i0 < SE_BLOCK ? nr - i0 : SE_BLOCK;
        size_t n = 0, width = (size_t)rows * (size_t)nv;
        for (long k = 0; k < r->nruns; k++) {
            if (r->status[k] != SD_OK)
                continue;
            const double *src = r->series + ((size_t)k * (size_t)nr + (size_t)i0) * (size_t)nv;
            for (size_t c = 0; c < width; c++)
                x[c * ok + n] = src[c];
            n++;
        }
        for (size_t c = 0; c < width; c++)
            sd_stats(x + c * ok, (int)ok, scratch,
                     r->stats + ((size_t)i0 * (size_t)nv + c) * SD_NSTATS);
    }
    free(x);
    free(scratch);
    return NULL;
}

/* Every save time's statistics, on `jobs` threads (this one among them). */
static int se_all_stats(sd_sens_result *r, int jobs)
{
    se_part *parts = jobs > 1 ? calloc((size_t)jobs, sizeof *parts) : NULL;
    pthread_t *threads = jobs > 1 ? calloc((size_t)jobs, sizeof *threads) : NULL;
    int *started = jobs > 1 ? calloc((size_t)jobs, sizeof *started) : NULL;
    if (!parts || !threads || !started) { /* one thread, or no room for more: this one */
        free(parts);
        free(threads);
        free(started);
        se_part all = {r, 0, 1, 0};
        se_stats_part(&all);
        return all.failed ? SD_ENOMEM : SD_OK;
    }
    for (int i = 0; i < jobs; i++)
        parts[i] = (se_part){r, i, jobs, 0};
    for (int i = 1; i < jobs; i++)
        started[i] = pthread_create(&threads[i], NULL, se_stats_part, &parts[i]) == 0;
    se_stats_part(&parts[0]);
    int rc = SD_OK;
    for (int i = 0; i < jobs; i++) {
        if (i > 0 && started[i])
            pthread_join(threads[i], NULL);
        else if (i > 0)
            se_stats_part(&parts[i]); /* a thread that did not start: its share here */
        if (parts[i].failed)
            rc = SD_ENOMEM;
    }
    free(parts);
    free(threads);
    free(started);
    return rc;
}

/* Every run's parameters (the model's value where the run keeps it), peaks and statistics,
 * from the gathered records. */
static int se_summarise(const sd_sample *sample, sd_sens_result *r, int jobs)
{
    int np = r->nparams, nv = r->nvars, nr = r->nrows;
    for (long k = 0; k < r->nruns; k++) {
        double *p = r->params + (size_t)k * (size_t)np;
        sd_sample_row(sample, k, p);
        for (int j = 0; j < np; j++)
            if (isnan(p[j]))
                p[j] = sd_sample_base(sample, j);
        const double *run = r->series + (size_t)k * (size_t)nr * (size_t)nv;
        for (int v = 0; v < nv; v++) {
            double *pk = r->peaks + ((size_t)k * (size_t)nv + (size_t)v) * 3;
            if (r->status[k] != SD_OK || nr == 0) {
                pk[0] = pk[1] = pk[2] = NAN;
                continue;
            }
            double hi = run[v], lo = run[v], big = fabs(run[v]), at = r->times[0];
            for (int i = 1; i < nr; i++) {
                double x = run[(size_t)i * (size_t)nv + (size_t)v];
                hi = x > hi ? x : hi;
                lo = x < lo ? x : lo;
                if (fabs(x) > big) {
                    big = fabs(x);
                    at = r->times[i];
                }
            }
            pk[0] = hi;
            pk[1] = lo;
            pk[2] = at;
        }
    }
    return se_all_stats(r, jobs);
}

int sd_sensitivity(const sd_sample *sample, sd_runner *runner, const sd_sens_options *o,
                   sd_sens_result **out, sd_diags *d)
{
    *out = NULL;
    sd_sim *base = sd_runner_sim(runner, 0);
    const sd_model *m = sd_sample_model(sample);
    sd_sens_result *r = calloc(1, sizeof *r);
    if (!r || !base) {
        free(r);
        return SD_ENOMEM;
    }
    if ((r->nvars = sd_study_columns(m, o->cols, o->ncols, &r->cols)) < 0) {
        sd_sens_free(r);
        return SD_ENOMEM;
    }
    /* the base run */
    se_times t = {0};
    int rc = sd_runner_reset(runner, base, d);
    if (rc == SD_OK)
        rc = sd_sim_run(base, se_time, &t, d);
    if (t.failed)
        rc = SD_ENOMEM;
    if (rc != SD_OK) {
        if (rc == SD_ERUN)
            sd_diags_add(d, NULL, 0, 0, "the base run, with the model's own values, failed: no "
                                        "study without it");
        free(t.t);
        sd_sens_free(r);
        return rc;
    }
    r->times = t.t;
    r->nrows = t.n;
    r->nruns = sd_sample_runs(sample);
    r->nparams = sd_sample_params(sample);
    se_study st = {sample, r->cols, r->nvars, r->nrows};
    size_t per_run = (size_t)r->nrows * (size_t)r->nvars;
    size_t runs = (size_t)r->nruns;
    r->series = malloc((runs * per_run > 0 ? runs * per_run : 1) * sizeof(double));
    r->status = calloc(runs ? runs : 1, sizeof *r->status);
    r->messages = calloc(runs ? runs : 1, sizeof *r->messages);
    r->params = malloc((runs * (size_t)r->nparams + 1) * sizeof *r->params);
    r->peaks = malloc((runs * (size_t)r->nvars * 3 + 1) * sizeof *r->peaks);
    r->stats = malloc(((size_t)r->nrows * (size_t)r->nvars * SD_NSTATS + 1) * sizeof *r->stats);
    if (!r->series || !r->status || !r->messages || !r->params || !r->peaks || !r->stats) {
        sd_diags_add(d, NULL, 0, 0, "out of memory: keeping %ld runs x %d save times x %d "
                                    "variables takes %.3g GB (fewer variables or a longer save "
                                    "interval)", r->nruns, r->nrows, r->nvars,
                     (double)(runs * per_run) * 8e-9);
        sd_sens_free(r);
        return SD_ENOMEM;
    }
    rc = sd_runner_map(runner, r->nruns, per_run * sizeof(double), r->series, r->status,
                       r->messages, se_task, &st, o->progress, o->progress_user);
    if (rc != SD_OK) {
        sd_sens_free(r);
        return rc;
    }
    r->complete = sd_mpi_rank() == 0;
    if (r->complete) {
        for (long k = 0; k < r->nruns; k++)
            r->nfailed += r->status[k] != SD_OK;
        rc = se_summarise(sample, r, sd_runner_jobs(runner));
        if (rc != SD_OK) {
            sd_sens_free(r);
            return rc;
        }
    }
    *out = r;
    return SD_OK;
}

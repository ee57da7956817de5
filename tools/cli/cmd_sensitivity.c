/* cmd_sensitivity.c: `simple sensitivity MODEL --control FILE.vsc [options]`: a Monte Carlo
 * sensitivity study (studies/studies.h) and its files, stats.csv and runs.csv, in a folder
 * (../shared/spec/cli.md). Under mpirun the runs are shared among the ranks and rank 0 writes
 * the files; the others print nothing. */
#include <math.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include <gsl/gsl_errno.h>

#include "cli.h"
#include "studies.h"

typedef struct {
    const char *model;   /* MODEL */
    const char *control; /* --control */
    int runs;            /* --runs; 0: the control file's */
    double seed;         /* --seed; NaN: the control file's */
    int method;          /* --method, an sd_sens_method; -1: the control file's */
    int jobs;            /* --jobs; 0: every core */
    const char *vars;    /* --vars */
    int keep;            /* --keep-runs */
    const char *out;     /* -o */
    sd_sim_options opt;  /* --stop, --dt, --saveper, --native */
    cli_model_args mo;   /* --set, --gf, --data, --mount, --mount-path, as simple run */
} sens_args;

static int sens_method(const cli_opt *o, const char *val, void *dest, const char *who,
                       sd_diags *d)
{
    int k = strlen(val) == 1 ? sd_sens_method_parse(val[0]) : -1;
    if (k < 0) {
        sd_diags_add(d, NULL, 0, 0, "%s: %s takes M, U, L, G or F, not '%s'", who, o->name, val);
        return -1;
    }
    *(int *)dest = k;
    return 0;
}

#define SENS_OPT(field) offsetof(sens_args, field)
static const cli_opt sens_opts[] = {
    {"--control", "F", "the control file (.vsc)", cli_file, SENS_OPT(control)},
    {"--runs", "N", "override the control file's first line:\n"
                    "M multivariate, U one parameter at a time, L Latin hypercube,\n"
                    "G Latin grid, F values from a tab-separated file",
     cli_count, SENS_OPT(runs), 1, 1e9, "needs a whole number of at least 1",
     .label = "--runs N, --seed S, --method M"},
    {"--seed", "S", NULL, cli_real, SENS_OPT(seed), .refusal = "needs a number"},
    {"--method", "M", NULL, sens_method, SENS_OPT(method)},
    {"--jobs", "N", "threads (default: every core; under mpirun, per rank)", cli_count,
     SENS_OPT(jobs), 1, 1e6, "needs a whole number of at least 1"},
    {"--vars", "NAMES", "comma-separated variables to keep (default: the model's outputs,\n"
                        "marked access=\"output\", or all)",
     cli_text, SENS_OPT(vars)},
    {"--keep-runs", NULL, "also write every run's results into DIR/runs/", cli_flag,
     SENS_OPT(keep)},
    {"-o", "DIR", "the folder (default: MODEL's name with _sensitivity)", cli_file,
     SENS_OPT(out)},
    CLI_MODEL_OPTS(sens_args, mo)
    {"--stop", "T", "override the model's sim_specs", cli_real, SENS_OPT(opt.stop),
     .refusal = "needs a number", .label = "--stop, --dt, --saveper"},
    {"--dt", "DT", NULL, cli_real, SENS_OPT(opt.dt), .refusal = "needs a number"},
    {"--saveper", "T", NULL, cli_real, SENS_OPT(opt.saveper), .refusal = "needs a number"},
    {"--native", "M", "native code for the runs (default auto: compiled once, shared by\n"
                      "every run, as the varied constants are not built into it)",
     cli_native, SENS_OPT(opt.native)},
};

static const cli_cmd sens_cmd = {
    .name = "sensitivity",
    .synopsis =
        "usage: simple sensitivity MODEL --control FILE.vsc [--runs N] [--seed S]\n"
        "                  [--method M|U|L|G|F] [--jobs N] [--vars NAMES] [--keep-runs]\n"
        "                  [-o DIR] [--stop T] [--dt DT] [--saveper T] [--native auto|on|off]\n"
        "                  " CLI_MODEL_USAGE("                  ") "\n"
        "\n"
        "Runs MODEL again and again with the constants a Vensim sensitivity control file\n"
        "varies: an optional first line runs,method,seed,file,warnings (e.g. 200,M,1234,,0),\n"
        "then one name=DISTRIBUTION(arguments) a line, # for comments (docs/sensitivity.md).\n"
        "Writes in DIR:\n"
        "  stats.csv   per save time: time, then for each variable V mean(V), sd(V), min(V),\n"
        "              p2.5(V), p25(V), p50(V), p75(V), p97.5(V), max(V), over the runs that\n"
        "              did not fail\n"
        "  runs.csv    per run: run, each parameter's value, max(V), min(V), tmax(V) (the time\n"
        "              of the largest |V|) per variable, status (ok, or why the run failed)\n"
        "  runs/       with --keep-runs: every run's results, run_001.csv ...\n",
    .epilog =
        "Run k's values depend only on the seed and k: the files are the same for any --jobs or\n"
        "number of MPI ranks (mpirun -np 4 simple sensitivity ...). Exit status: 0 done (failed\n"
        "runs are in runs.csv), 1 every run failed, 2 bad model, control file or usage.\n",
    .opts = sens_opts,
    .nopts = CLI_NOPTS(sens_opts),
    .col = 18,
    .operand = "model",
    .operand_dest = offsetof(sens_args, model),
};

/* Header names "FN(V)" for each variable and each of k functions. */
static char **sn_names(const sd_model *m, const int *cols, int nv, const char *const *fns,
                       int k, const char *first, const char *const *extra, int nextra,
                       const char *last, int *n)
{
    *n = 1 + nextra + nv * k + (last ? 1 : 0);
    char **names = calloc((size_t)*n, sizeof *names);
    if (!names)
        return NULL;
    int j = 0;
    names[j++] = strdup(first);
    for (int i = 0; i < nextra; i++)
        names[j++] = strdup(extra[i]);
    for (int v = 0; v < nv; v++)
        for (int f = 0; f < k; f++)
            names[j++] = cli_strf("%s(%s)", fns[f], sd_model_var_name(m, cols[v]));
    if (last)
        names[j++] = strdup(last);
    for (int i = 0; i < *n; i++)
        if (!names[i]) {
            for (int q = 0; q < *n; q++)
                free(names[q]);
            free(names);
            return NULL;
        }
    return names;
}

static void sn_free_names(char **names, int n)
{
    for (int i = 0; names && i < n; i++)
        free(names[i]);
    free(names);
}

/* DIR/stats.csv. */
static int sn_write_stats(const char *dir, const sd_model *m, const sd_sens_result *r,
                          sd_diags *d)
{
    const char *fns[SD_NSTATS];
    for (int s = 0; s < SD_NSTATS; s++)
        fns[s] = sd_stat_name(s);
    int n, rc = SD_ENOMEM;
    char **names = sn_names(m, r->cols, r->nvars, fns, SD_NSTATS, "time", NULL, 0, NULL, &n);
    char *path = cli_join(dir, "stats.csv");
    sd_table *t = names && path ? sd_table_open(path, d) : NULL;
    if (t) {
        sd_table_cells(t, (const char *const *)names, n);
        char time[40];
        for (int i = 0; i < r->nrows; i++) {
            sd_format_double(time, sizeof time, r->times[i]);
            sd_table_text_row(t, time, r->stats + (size_t)i * (size_t)r->nvars * SD_NSTATS,
                              r->nvars * SD_NSTATS);
        }
        rc = sd_table_close(t, 1, d);
    }
    sn_free_names(names, n);
    free(path);
    return rc;
}

/* A row of text cells: first, the n numbers (NaN as an empty cell), last. cells holds n + 2
 * pointers, buf n numbers' text. */
static void sn_cells(sd_table *t, const char *first, const double *v, int n, const char *last,
                     const char **cells, char (*buf)[40])
{
    cells[0] = first;
    for (int i = 0; i < n; i++) {
        if (isnan(v[i]))
            buf[i][0] = '\0';
        else
            sd_format_double(buf[i], sizeof buf[i], v[i]);
        cells[i + 1] = buf[i];
    }
    cells[n + 1] = last;
    sd_table_cells(t, cells, n + 2);
}

/* DIR/runs.csv. */
static int sn_write_runs(const char *dir, const sd_model *m, const sd_sample *sample,
                         const sd_sens_result *r, sd_diags *d)
{
    static const char *const fns[3] = {"max", "min", "tmax"};
    int np = r->nparams, n, rc = SD_ENOMEM;
    const char **params = malloc((size_t)(np ? np : 1) * sizeof *params);
    if (!params)
        return SD_ENOMEM;
    for (int p = 0; p < np; p++)
        params[p] = sd_sample_name(sample, p);
    char **names = sn_names(m, r->cols, r->nvars, fns, 3, "run", params, np, "status", &n);
    char *path = cli_join(dir, "runs.csv");
    const char **cells = malloc((size_t)n * sizeof *cells);
    char(*buf)[40] = malloc((size_t)n * sizeof *buf);
    double *row = malloc((size_t)n * sizeof *row);
    sd_table *t = names && path && cells && buf && row ? sd_table_open(path, d) : NULL;
    if (t) {
        sd_table_cells(t, (const char *const *)names, n);
        char run[40];
        for (long k = 0; k < r->nruns; k++) {
            snprintf(run, sizeof run, "%ld", k + 1);
            memcpy(row, r->params + (size_t)k * (size_t)np, (size_t)np * sizeof *row);
            memcpy(row + np, r->peaks + (size_t)k * (size_t)r->nvars * 3,
                   (size_t)r->nvars * 3 * sizeof *row);
            sn_cells(t, run, row, n - 2,
                     r->status[k] == SD_OK ? "ok" : r->messages[k] ? r->messages[k] : "failed",
                     cells, buf);
        }
        rc = sd_table_close(t, 1, d);
    }
    sn_free_names(names, n);
    free(params);
    free(path);
    free(cells);
    free(buf);
    free(row);
    return rc;
}

/* DIR/runs/run_K.csv for every run that did not fail. */
static int sn_write_series(const char *dir, const sd_model *m, const sd_sens_result *r,
                           sd_diags *d)
{
    char *made = cli_join(dir, "runs");
    if (!made)
        return SD_ENOMEM;
    if (cli_make_dir(made, d) != SD_OK) {
        free(made);
        return SD_EIO;
    }
    const char **names = malloc((size_t)(r->nvars ? r->nvars : 1) * sizeof *names);
    if (!names) {
        free(made);
        return SD_ENOMEM;
    }
    for (int v = 0; v < r->nvars; v++)
        names[v] = sd_model_var_name(m, r->cols[v]);
    int width = snprintf(NULL, 0, "%ld", r->nruns), rc = SD_OK;
    for (long k = 0; k < r->nruns && rc == SD_OK; k++) {
        if (r->status[k] != SD_OK)
            continue;
        char file[64];
        snprintf(file, sizeof file, "run_%0*ld.csv", width, k + 1);
        char *path = cli_join(made, file);
        sd_table *t = path ? sd_table_open(path, d) : NULL;
        free(path);
        if (!t)
            rc = SD_EIO;
        else {
            sd_table_header(t, "time", names, r->nvars);
            for (int i = 0; i < r->nrows; i++)
                sd_table_row(t, r->times[i],
                             r->series + ((size_t)k * (size_t)r->nrows + (size_t)i) *
                                             (size_t)r->nvars,
                             NULL, r->nvars);
            rc = sd_table_close(t, 1, d);
        }
    }
    free(names);
    free(made);
    return rc;
}

/* The screen's summary: counts, then each variable's 95 % band over the run. */
static void sn_print(const char *model, const sd_model *m, const sd_sample *sample,
                     const sd_sens_result *r, const char *dir)
{
    static const char *const methods[] = {"multivariate", "univariate", "Latin hypercube",
                                          "Latin grid", "from a file"};
    printf("%s: %ld runs (%s, seed %lld) of %d parameter%s: %ld ok, %ld failed; %d variable%s "
           "at %d save times -> %s/\n",
           model, r->nruns, methods[sd_sample_method(sample)],
           (long long)sd_sample_seed(sample), r->nparams, r->nparams == 1 ? "" : "s",
           r->nruns - r->nfailed, r->nfailed, r->nvars, r->nvars == 1 ? "" : "s", r->nrows, dir);
    if (r->nfailed == r->nruns || r->nrows == 0)
        return;
    printf("95 %% band over the run (the lowest 2.5th and the highest 97.5th percentile, and "
           "when):\n");
    int width = 8;
    for (int v = 0; v < r->nvars && v < 40; v++) {
        int w = (int)strlen(sd_model_var_name(m, r->cols[v]));
        width = w > width ? w : width;
    }
    printf("  %-*s  %12s %10s  %12s %10s\n", width, "variable", "p2.5 low", "time",
           "p97.5 high", "time");
    for (int v = 0; v < r->nvars && v < 40; v++) {
        double lo = INFINITY, hi = -INFINITY, tlo = NAN, thi = NAN;
        for (int i = 0; i < r->nrows; i++) {
            const double *s = r->stats + ((size_t)i * (size_t)r->nvars + (size_t)v) * SD_NSTATS;
            if (s[SD_STAT_P2_5] < lo) {
                lo = s[SD_STAT_P2_5];
                tlo = r->times[i];
            }
            if (s[SD_STAT_P97_5] > hi) {
                hi = s[SD_STAT_P97_5];
                thi = r->times[i];
            }
        }
        const char *units = sd_model_var_units(m, r->cols[v]);
        printf("  %-*s  %12.5g %10.5g  %12.5g %10.5g%s%s\n", width,
               sd_model_var_name(m, r->cols[v]), lo, tlo, hi, thi, units ? "  " : "",
               units ? units : "");
    }
    if (r->nvars > 40)
        printf("  ... and %d more variables in stats.csv\n", r->nvars - 40);
}

/* The control file read, the command line's overrides applied (it wins over the first
 * line), the seed chosen when the file says 0. SD_OK or a status, with the reasons in d. */
static int sn_control(const sens_args *a, sd_control **out, sd_diags *d)
{
    int rc = sd_control_read(a->control, out, d);
    if (rc != SD_OK)
        return rc;
    sd_control *c = *out;
    if (a->runs > 0)
        c->runs = a->runs;
    if (a->method >= 0) {
        c->method = (sd_sens_method)a->method;
        if (c->method == SD_SENS_FROM_FILE && !c->file) {
            sd_diags_add(d, a->control, 0, 0, "the F method needs the sample's file (the first "
                                              "line's fourth field)");
            return SD_EMODEL;
        }
    }
    if (!isnan(a->seed)) {
        if (a->seed != floor(a->seed) || fabs(a->seed) > 9e15) {
            sd_diags_add(d, NULL, 0, 0, "sensitivity: --seed needs a whole number");
            return SD_EMODEL;
        }
        c->seed = (int64_t)a->seed;
    }
    if (c->seed == 0) {
        /* Vensim: seed 0 asks for a seed nobody chose; it is printed, so that the study can
         * be made again */
        int64_t s = (int64_t)(time(NULL) ^ ((int64_t)getpid() << 16)) & INT64_C(0x7fffffff);
        c->seed = s ? s : 1;
        if (sd_mpi_share(&c->seed) != SD_OK)
            return SD_ERUN;
    }
    return SD_OK;
}

int cmd_sensitivity(int argc, char **argv)
{
    int early;
    sd_diags *d = cli_start(&sens_cmd, argc, argv, &early);
    if (!d)
        return early;
    if (sd_mpi_init(&argc, &argv) != SD_OK) {
        fprintf(stderr, "simple: error: sensitivity: MPI did not start\n");
        sd_diags_free(d);
        return CLI_RUN_FAILED;
    }
    gsl_set_error_handler_off(); /* a GSL failure is a status, never an abort */
    int root = sd_mpi_rank() == 0;
    sens_args a = {.seed = NAN, .method = -1};
    sd_sim_options_default(&a.opt);
    int status = CLI_BAD_INPUT;
    sd_model *m = NULL;
    sd_control *c = NULL;
    sd_sample *sample = NULL;
    sd_runner *runner = NULL;
    sd_sens_result *r = NULL;
    cli_progress *bar = NULL;
    int *cols = NULL, ncols = 0;
    char *dir = NULL;
    cli_mounts *mounts = NULL;
    cli_model_use use = {&a.mo, NULL, NULL, NULL, "sensitivity"};
    if (cli_parse(&sens_cmd, argc, argv, 1, 0, NULL, &a, d) != 0)
        goto done;
    if (!a.model) {
        sd_diags_add(d, NULL, 0, 0, "sensitivity: no model given (see simple sensitivity "
                                    "--help)");
        goto done;
    }
    if (!a.control) {
        sd_diags_add(d, NULL, 0, 0, "sensitivity: --control FILE.vsc is needed");
        goto done;
    }
    if ((status = cli_model_load(&a.mo, a.model, "sensitivity", &m, &mounts, d)) != CLI_OK)
        goto done;
    status = CLI_BAD_INPUT;
    use.mounts = mounts;
    use.m = m;
    use.path = a.model;
    int rc = sn_control(&a, &c, d);
    if (rc == SD_OK)
        rc = sd_sample_new(c, m, &sample, d);
    if (rc != SD_OK) {
        status = cli_status(rc);
        goto done;
    }
    if (a.vars && cli_pick_columns(m, a.vars, "sensitivity", &cols, &ncols, d) != 0)
        goto done;
    if (root && !(dir = cli_study_dir(a.out, a.model, "_sensitivity", d)))
        goto done;
    sd_runner_options ro = {.jobs = a.jobs, .sim = a.opt,
                            .vary = sd_sample_vary_names(sample),
                            .nvary = sd_sample_params(sample),
                            .prepare = cli_model_prepare, .prepare_user = &use};
    ro.sim.expected_runs = (double)sd_sample_runs(sample);
    if ((rc = sd_runner_new(m, &ro, &runner, d)) != SD_OK) {
        status = cli_status(rc);
        goto done;
    }
    cli_catch_signals();
    bar = root ? cli_progress_new("runs") : NULL;
    sd_sens_options o = {cols, ncols, cli_progress_update, bar};
    rc = sd_sensitivity(sample, runner, &o, &r, d);
    cli_progress_free(bar);
    if (rc != SD_OK) {
        status = cli_study_status(rc, a.model, d);
        goto done;
    }
    status = r->nfailed == r->nruns ? CLI_RUN_FAILED : CLI_OK;
    if (root) {
        int wrc = cli_make_dir(dir, d);
        if (wrc == SD_OK)
            wrc = sn_write_stats(dir, m, r, d);
        if (wrc == SD_OK)
            wrc = sn_write_runs(dir, m, sample, r, d);
        if (wrc == SD_OK && a.keep)
            wrc = sn_write_series(dir, m, r, d);
        if (wrc != SD_OK)
            status = cli_status(wrc);
        else
            sn_print(a.model, m, sample, r, dir);
        if (r->nfailed > 0)
            sd_diags_note(d, a.model, 0, 0, "%ld of %ld runs failed (their status is in "
                                            "runs.csv)", r->nfailed, r->nruns);
    }

done:
    if (root)
        sd_diags_print(d, stderr);
    sd_diags_free(d);
    sd_sens_free(r);
    sd_runner_free(runner);
    sd_sample_free(sample);
    sd_control_free(c);
    sd_model_free(m);
    cli_mounts_free(mounts);
    cli_model_args_free(&a.mo);
    free(cols);
    free(dir);
    sd_mpi_finalize();
    return status;
}

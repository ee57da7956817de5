/* cmd_run.c: `simple run MODEL [options]`: simulate and write a CSV or TSV of the results.
 * Options on the command line win over the model's sim_specs (../shared/spec/cli.md). */
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "cli.h"

typedef struct {
    const char *model;      /* MODEL */
    const char *out;        /* -o */
    const char *vars;       /* --vars */
    cli_model_args mo;      /* --set, --gf, --data, --mount, --mount-path */
    const char *plot;       /* --plot DIR */
    int quiet;              /* -q: no summary after the run */
    sd_sim_options opt;     /* --start ... --native */
} run_args;

static int run_method(const cli_opt *o, const char *val, void *dest, const char *who,
                      sd_diags *d)
{
    (void)o;
    int m = sd_method_parse(val);
    if (m < 0) {
        sd_diags_add(d, NULL, 0, 0,
                     "%s: unknown method '%s' (euler, rk2, rk2-heun, rk4, rk45, cvode, "
                     "cvode-adams)",
                     who, val);
        return -1;
    }
    *(int *)dest = m;
    return 0;
}

static int run_seed(const cli_opt *o, const char *val, void *dest, const char *who, sd_diags *d)
{
    char *end;
    errno = 0;
    unsigned long long s = strtoull(val, &end, 10);
    if (end == val || *end || errno || val[0] == '-') {
        sd_diags_add(d, NULL, 0, 0, "%s: %s needs a non-negative integer, not '%s'", who,
                     o->name, val);
        return -1;
    }
    *(unsigned long *)dest = (unsigned long)s;
    return 0;
}

#define RUN_OPT(field) offsetof(run_args, opt.field)
static const cli_opt run_opts[] = {
    {"-o", "OUT", "output file: .csv (comma) or .tsv/.tab (tab); default MODEL's name\n"
                  "with .csv, in the current folder. Beside it, OUT.meta records the\n"
                  "model, the settings and each column's units (for simple plot and\n"
                  "simple report)",
     cli_file, offsetof(run_args, out)},
    {"--vars", "NAMES", "comma-separated variables to write, in that order (default: all)",
     cli_text, offsetof(run_args, vars)},
    CLI_MODEL_OPTS(run_args, mo)
    {"--start", "T", "override the model's sim_specs", cli_real, RUN_OPT(start),
     .refusal = "needs a number", .label = "--start, --stop, --dt, --saveper", .col = 37},
    {"--stop", "T", NULL, cli_real, RUN_OPT(stop), .refusal = "needs a number"},
    {"--dt", "DT", NULL, cli_real, RUN_OPT(dt), .refusal = "needs a number"},
    {"--saveper", "T", NULL, cli_real, RUN_OPT(saveper), .refusal = "needs a number"},
    {"--method", "M", "fixed step: euler, rk2 (explicit midpoint, as Vensim), rk2-heun,\n"
                      "rk4; adaptive: rk45 (Dormand-Prince), cvode (CVODE BDF, for stiff\n"
                      "models), cvode-adams (CVODE Adams); adaptive runs report at every\n"
                      "save time (--saveper, default DT)",
     run_method, RUN_OPT(method)},
    {"--rtol", "R", "tolerances of the adaptive methods (default 1e-10, 1e-12)", cli_positive,
     RUN_OPT(rtol), .refusal = "needs a positive number", .label = "--rtol, --atol"},
    {"--atol", "A", NULL, cli_positive, RUN_OPT(atol), .refusal = "needs a positive number"},
    {"--seed", "N", "seed of the random stream", run_seed, RUN_OPT(seed)},
    {"-q", NULL, "quiet: no summary of the peaks after the run (the first line stays)",
     cli_flag, offsetof(run_args, quiet)},
    {"--native", "M", "compile the run to native code with the system's C compiler: auto\n"
                      "(default: use code already compiled for these constants, or\n"
                      "compile when that costs less than interpreting the run;\n"
                      "$SIMPLE_NATIVE may say on or off instead), on, off. Results are\n"
                      "the same to the last bit. Compiled code is kept in\n"
                      "$SIMPLE_CACHE_DIR, else ~/.cache/simple, for the next run",
     cli_native, RUN_OPT(native)},
#ifdef SIMPLE_REPORT
    {"--plot", "DIR", "after the run, draw the default plots into folder DIR as PNG (for\n"
                      "the SIMPLE template: CG and corner accelerations, relative\n"
                      "displacements with the excursion envelope, each active mount's force\n"
                      "against deflection with its strokes; else one plot per variable)",
     cli_text, offsetof(run_args, plot)},
#endif
};

#ifdef SIMPLE_REPORT
#define RUN_PLOT_USAGE " [--plot DIR]"
#else
#define RUN_PLOT_USAGE ""
#endif

static const cli_cmd run_cmd = {
    .name = "run",
    .synopsis =
        "usage: simple run MODEL [-o OUT] [--vars NAMES] [--set NAME=VALUE]... [--gf NAME=CSV]...\n"
        "                  [--data FILE]... [--start T] [--stop T] [--dt DT] [--saveper T]\n"
        "                  [--method euler|rk2|rk2-heun|rk4|rk45|cvode|cvode-adams]\n"
        "                  [--rtol R] [--atol A]\n"
        "                  [--seed N]" CLI_MODEL_MOUNT_USAGE("                  ") "\n"
        "                  [--native auto|on|off] [--limit NAME=N]..." RUN_PLOT_USAGE "\n"
        "\n"
        "Simulates MODEL (.xmile, .stmx, .itmx, or Vensim's .mdl) and writes one row per save\n"
        "step.\n",
    .epilog = "Exit status: 0 done, 1 the run failed (NaN, solver), 2 bad model, data or usage.\n",
    .opts = run_opts,
    .nopts = CLI_NOPTS(run_opts),
    .col = 18,
    .operand = "model",
    .operand_dest = offsetof(run_args, model),
};

typedef struct {
    sd_table *table; /* where rows go */
    const int *pick;  /* columns to write, or NULL for all */
    int npick;
    long rows;        /* rows written */
    double last_time; /* time of the last row */
    sd_sidecar *meta; /* the sidecar, which keeps the values that never change */
    double *first;    /* every column of the first row (the state at rest), for the checks
                         after the run; allocated before it */
    int nfirst;
    sd_peaks *peaks;  /* the summary of the saved columns; NULL: none (--quiet) */
    double *saved;    /* npick: a row's saved columns, for peaks */
    /* progress on a terminal, for a run of more than about a second */
    int tty;          /* stderr is a terminal */
    int drawn;        /* a progress line is on the screen */
    double t0, next;  /* the wall clock at the start, and when to draw next (s) */
    double start, stop, dt; /* the run's times, for "time reached" and "steps per second" */
} run_sink;

/* The wall clock, in seconds. */
static double run_clock(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* After a second, at most ten times a second: time reached, steps per second, time left. */
static void run_progress(run_sink *k, double time)
{
    double now = run_clock(), spent = now - k->t0;
    if (now < k->next || spent < 1)
        return;
    k->next = now + 0.1;
    double done = (time - k->start) / (k->stop - k->start);
    double steps = k->dt > 0 ? (time - k->start) / k->dt : (double)k->rows;
    double left = done > 0 ? spent * (1 - done) / done : 0;
    fprintf(stderr, "\rrun: time %g of %g (%.0f %%), %.3g steps/s, about %.0f s left\033[K", time,
            k->stop, 100 * done, steps / spent, left);
    k->drawn = 1;
}

static int write_row(void *user, double time, const double *values, int n)
{
    run_sink *k = user;
    sd_table_row(k->table, time, values, k->pick, k->pick ? k->npick : n);
    if (k->meta)
        sd_sidecar_row(k->meta, values);
    if (k->rows == 0 && k->first)
        memcpy(k->first, values, (size_t)(n < k->nfirst ? n : k->nfirst) * sizeof *values);
    if (k->peaks) {
        if (k->pick) {
            for (int i = 0; i < k->npick; i++)
                k->saved[i] = values[k->pick[i]];
            sd_peaks_row(k->peaks, time, k->saved);
        } else {
            sd_peaks_row(k->peaks, time, values);
        }
    }
    k->rows++;
    k->last_time = time;
    if (k->tty)
        run_progress(k, time);
    return cli_interrupted();
}

/* The model loaded, the parts (--mount) and points (--gf) put in, the simulation made with the
 * constants set (--set). CLI_OK, or a status with the reasons in d. */
static int run_prepare(const run_args *a, sd_model **m, sd_sim **s, cli_mounts **mounts,
                       sd_diags *d)
{
    int rc = cli_model_load(&a->mo, a->model, "run", m, mounts, d);
    if (rc != CLI_OK)
        return rc;
    *s = sd_sim_new(*m, &a->opt, d);
    if (!*s)
        return CLI_BAD_INPUT;
    return cli_model_settle(&a->mo, *mounts, *m, a->model, *s, "run", d);
}

/* The sidecar: the model, the settings as the run uses them, and every variable's name and
 * units (the columns' in the file's order). NULL when out of memory. */
static sd_sidecar *run_sidecar(const sd_model *m, const run_args *a, const int *pick, int npick)
{
    sd_specs sp;
    sd_model_specs(m, &sp);
    sd_sidecar *meta = sd_sidecar_new(a->model, sd_model_name(m));
    int nvars = sd_model_var_count(m);
    const char **names = malloc((size_t)(nvars ? nvars : 1) * sizeof *names);
    const char **units = malloc((size_t)(nvars ? nvars : 1) * sizeof *units);
    int *cols = malloc((size_t)(nvars ? nvars : 1) * sizeof *cols);
    int rc = meta && names && units && cols ? SD_OK : SD_ENOMEM;
    char num[40];
    const struct {
        const char *key; /* the note */
        double value;    /* the option, else the model's */
    } specs[] = {
        {"start", isnan(a->opt.start) ? sp.start : a->opt.start},
        {"stop", isnan(a->opt.stop) ? sp.stop : a->opt.stop},
        {"dt", isnan(a->opt.dt) ? sp.dt : a->opt.dt},
        {"saveper", isnan(a->opt.saveper) ? sp.saveper : a->opt.saveper},
    };
    if (rc == SD_OK)
        rc = sd_sidecar_add_note(meta, "method",
                          sd_method_name(a->opt.method >= 0 ? (sd_method)a->opt.method
                                                            : sp.method));
    for (size_t k = 0; k < sizeof specs / sizeof specs[0] && rc == SD_OK; k++) {
        if (specs[k].value == 0 && strcmp(specs[k].key, "saveper") == 0)
            continue; /* every DT */
        sd_format_double(num, sizeof num, specs[k].value);
        rc = sd_sidecar_add_note(meta, specs[k].key, num);
    }
    if (rc == SD_OK && a->opt.seed != 0) {
        snprintf(num, sizeof num, "%lu", a->opt.seed);
        rc = sd_sidecar_add_note(meta, "seed", num);
    }
    for (int i = 0; i < a->mo.mounts.n && rc == SD_OK; i++)
        rc = sd_sidecar_add_note(meta, "mount", a->mo.mounts.v[i]);
    for (int i = 0; i < a->mo.gfs.n && rc == SD_OK; i++)
        rc = sd_sidecar_add_note(meta, "gf", a->mo.gfs.v[i]);
    for (int i = 0; i < a->mo.sets.n && rc == SD_OK; i++)
        rc = sd_sidecar_add_note(meta, "set", a->mo.sets.v[i]);
    if (rc == SD_OK) {
        for (int i = 0; i < nvars; i++) {
            names[i] = sd_model_var_name(m, i);
            units[i] = sd_model_var_units(m, i);
            cols[i] = i;
        }
        rc = sd_sidecar_variables(meta, nvars, names, units, pick ? pick : cols,
                               pick ? npick : nvars, "time", sp.time_units);
    }
    free(names);
    free(units);
    free(cols);
    if (rc != SD_OK) {
        sd_sidecar_free(meta);
        return NULL;
    }
    return meta;
}

/* Runs s into the table at out, the columns pick (NULL: all), and its sidecar meta beside it;
 * the status, *sink filled. */
static int run_write(sd_sim *s, const sd_model *m, const char *model, const char *out,
                     const int *pick, int npick, sd_sidecar *meta, run_sink *sink, sd_diags *d)
{
    cli_catch_signals(); /* before the temporary file exists, so that a signal cannot strand it */
    sd_table *table = sd_table_open(out, d);
    int ncols = pick ? npick : sd_model_var_count(m);
    const char **names = malloc((size_t)(ncols ? ncols : 1) * sizeof(char *));
    if (!table || !names) {
        if (table)
            sd_table_close(table, 0, d);
        free(names);
        return CLI_BAD_INPUT;
    }
    for (int i = 0; i < ncols; i++)
        names[i] = sd_model_var_name(m, pick ? pick[i] : i);
    sd_table_header(table, "time", names, ncols);
    free(names);
    int nvars = sd_model_var_count(m);
    sink->table = table;
    sink->pick = pick;
    sink->npick = npick;
    sink->meta = meta;
    sink->first = calloc((size_t)nvars + 1, sizeof(double));
    sink->nfirst = nvars;
    sink->saved = calloc((size_t)npick + 1, sizeof(double));
    sink->tty = isatty(STDERR_FILENO);
    sink->t0 = run_clock();
    int rc = sink->first && sink->saved ? sd_sim_run(s, write_row, sink, d) : SD_ENOMEM;
    if (sink->drawn)
        fprintf(stderr, "\r\033[K"); /* the progress line goes */
#ifdef SIMPLE_SHOCK
    if (rc == SD_OK && sink->rows > 0) /* a cabinet that starts on its stops */
        sd_template_check_start(m, sink->first, nvars, model, d);
#endif
    free(sink->saved);
    sink->saved = NULL; /* the first row stays, for the summary (run_summary) */
    if (rc == SD_OK && cli_interrupted()) {
        sd_diags_add(d, model, 0, 0, "interrupted at time %g: no output written",
                     sink->last_time);
        rc = SD_ERUN;
    }
    int crc = sd_table_close(table, rc == SD_OK, d);
    if (rc == SD_OK && crc == SD_OK && meta)
        crc = sd_sidecar_write(meta, out, d);
    return cli_status(rc != SD_OK ? rc : crc);
}

/* After the run: the peaks of the saved columns, up to a screenful, and for the SIMPLE
 * template its table of corners, envelope and mounts. */
static void run_summary(const sd_model *m, const int *pick, int ncols, const sd_peaks *p,
                        const double *first)
{
    const char **names = malloc((size_t)(ncols ? ncols : 1) * sizeof *names);
    if (!names)
        return;
    for (int i = 0; i < ncols; i++)
        names[i] = sd_model_var_name(m, pick ? pick[i] : i);
    printf("\n");
    sd_peaks_print(p, names, CLI_SCREENFUL, stdout);
#ifdef SIMPLE_SHOCK
    sd_template_summary(p, names, ncols, stdout);
    sd_template_inertia(m, first, sd_model_var_count(m), stdout);
#else
    (void)first;
#endif
    free(names);
}

int cmd_run(int argc, char **argv)
{
    int early;
    sd_diags *d = cli_start(&run_cmd, argc, argv, &early);
    if (!d)
        return early;
    run_args a = {0};
    sd_model *m = NULL;
    sd_sim *s = NULL;
    cli_mounts *mounts = NULL;
    char *out_default = NULL, *meta_path = NULL;
    sd_sidecar *meta = NULL;
    int *pick = NULL, npick = 0;
    int status = CLI_BAD_INPUT;
    sd_sim_options_default(&a.opt);
    if (cli_parse(&run_cmd, argc, argv, 1, 0, NULL, &a, d) != 0)
        goto done;
    if (!a.model) {
        sd_diags_add(d, NULL, 0, 0, "run: no model given (see simple run --help)");
        goto done;
    }
    if ((status = run_prepare(&a, &m, &s, &mounts, d)) != CLI_OK)
        goto done;
    status = CLI_BAD_INPUT;
    if (cli_pick_columns(m, a.vars, "run", &pick, &npick, d) != 0)
        goto done;
    const char *out = a.out ? a.out : (out_default = cli_default_output(a.model, ".csv"));
    if (!out)
        goto done;
    if (!(meta_path = sd_sidecar_path(out)) || !(meta = run_sidecar(m, &a, pick, npick))) {
        status = CLI_RUN_FAILED;
        goto done;
    }
    /* refused before the run, not after it: a results file, sidecar or plot folder that
     * cannot be written */
    struct stat st;
    /* a pipe, a device or standard output has no beside for a sidecar, nor a file to plot */
    int beside = sd_outfile_is_file(out);
    if (!beside) {
        sd_sidecar_free(meta);
        meta = NULL;
    }
    if (!beside && a.plot && sd_outfile_check(out, NULL) == 0) {
        sd_diags_add(d, out, 0, 0, "--plot reads the results file, and this output is not one");
        goto done;
    }
    if (sd_outfile_check(out, d) != 0 || (beside && sd_outfile_check(meta_path, d) != 0) ||
        sd_sim_check_output(s, pick ? npick : sd_model_var_count(m), out, d) != SD_OK)
        goto done;
    if (a.plot && stat(a.plot, &st) == 0 && !S_ISDIR(st.st_mode)) {
        sd_diags_add(d, a.plot, 0, 0, "--plot needs a folder, and this is a file");
        goto done;
    }
    sd_specs sp;
    sd_model_specs(m, &sp);
    int ncols = pick ? npick : sd_model_var_count(m);
    run_sink sink = {0};
    sink.start = isnan(a.opt.start) ? sp.start : a.opt.start;
    sink.stop = isnan(a.opt.stop) ? sp.stop : a.opt.stop;
    sink.dt = isnan(a.opt.dt) ? sp.dt : a.opt.dt;
    if (!a.quiet && !(sink.peaks = sd_peaks_new(ncols))) {
        status = CLI_RUN_FAILED;
        goto done;
    }
    status = run_write(s, m, a.model, out, pick, npick, meta, &sink, d);
    if (status == CLI_OK) {
        int method = a.opt.method >= 0 ? a.opt.method : (int)sp.method;
        printf("%s: %ld rows of %d variables, time %g to %g (%s%s) -> %s\n", a.model, sink.rows,
               ncols, sink.start, sink.last_time, sd_method_name((sd_method)method),
               sd_sim_native_used(s, NULL) ? ", native code" : "", out);
        if (sink.peaks)
            run_summary(m, pick, ncols, sink.peaks, sink.first);
    }
    sd_peaks_free(sink.peaks);
    free(sink.first);
    if (status == CLI_OK && a.plot)
        status = cli_plot_defaults(out, a.plot, d);

done:
    sd_diags_print(d, stderr);
    sd_diags_free(d);
    sd_sim_free(s);
    sd_model_free(m);
    free(pick);
    free(out_default);
    free(meta_path);
    sd_sidecar_free(meta);
    cli_model_args_free(&a.mo);
    cli_mounts_free(mounts);
    return status;
}

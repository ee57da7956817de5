/* cmd_batch.c: `simple batch MODEL --cases FILE.csv [options]`: every case of a CSV file run
 * in parallel (studies/studies.h), and DIR/summary.csv with each case's peaks and the worst case
 * of every column (../shared/spec/cli.md). The columns mount:TYPE and gf:NAME are expanded
 * here: a part through the mount library (mountopt.c, with the toolkit), points through the
 * engine's reader of --gf files. */
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_errno.h>

#include "cli.h"
#include "studies.h"

typedef struct {
    const char *model;      /* MODEL */
    const char *cases;      /* --cases */
    int jobs;               /* --jobs; 0: every core */
    const char *vars;       /* --vars */
    const char *out;        /* -o */
    cli_model_args mo;      /* --set, --gf, --data, --mount, --mount-path, as simple run */
    sd_sim_options opt;     /* --stop, --dt, --saveper, --native */
} batch_args;

#define BATCH_OPT(field) offsetof(batch_args, field)
static const cli_opt batch_opts[] = {
    {"--cases", "FILE", "the cases (.csv)", cli_file, BATCH_OPT(cases)},
    {"--jobs", "N", "threads (default: every core; under mpirun, per rank)", cli_count,
     BATCH_OPT(jobs), 1, 1e6, "needs a whole number of at least 1"},
    {"--vars", "NAMES", "comma-separated variables to keep (default: the model's outputs,\n"
                        "marked access=\"output\", or all)",
     cli_text, BATCH_OPT(vars)},
    {"-o", "DIR", "the folder (default: MODEL's name with _batch)", cli_file, BATCH_OPT(out)},
    CLI_MODEL_OPTS(batch_args, mo)
    {"--stop", "T", "override the model's sim_specs", cli_real, BATCH_OPT(opt.stop),
     .refusal = "needs a number", .label = "--stop, --dt, --saveper"},
    {"--dt", "DT", NULL, cli_real, BATCH_OPT(opt.dt), .refusal = "needs a number"},
    {"--saveper", "T", NULL, cli_real, BATCH_OPT(opt.saveper), .refusal = "needs a number"},
    {"--native", "M", "native code for the cases (default auto: compiled once for all)",
     cli_native, BATCH_OPT(opt.native)},
};

#ifdef SIMPLE_SHOCK
#define BATCH_MOUNT_COLUMN                                                                      \
    "  mount:TYPE    a mount library part put into the SIMPLE template's mount type TYPE, as\n" \
    "                --mount TYPE=PART: its curves, damping, stiffness deflections, strokes\n"
#else
#define BATCH_MOUNT_COLUMN ""
#endif

static const cli_cmd batch_cmd = {
    .name = "batch",
    .synopsis =
        "usage: simple batch MODEL --cases FILE.csv [--jobs N] [--vars NAMES] [-o DIR]\n"
        "                  [--stop T] [--dt DT] [--saveper T] [--native auto|on|off]\n"
        "                  " CLI_MODEL_USAGE("                  ") "\n"
        "\n"
        "Runs every case of FILE.csv: a header row 'case' then one column per override, then a\n"
        "row per case, its name then the overrides (an empty cell keeps the model's value):\n"
        "  NAME          a constant or an element, as --set takes it: a number\n"
        BATCH_MOUNT_COLUMN
        "  gf:NAME       a CSV file of x,y points for graphical function NAME, as --gf (a path\n"
        "                relative to FILE.csv's folder)\n"
        "Writes DIR/summary.csv: a row per case with max(V) and min(V) of every variable\n"
        "kept, and status (ok, or why the case failed); then the row 'worst' (the largest\n"
        "max, the smallest min of each column) and the row 'worst case' (whose they are).\n",
    .epilog = "Exit status: 0 done (failed cases are in summary.csv), 1 every case failed, 2 bad\n"
              "model, cases file or usage.\n",
    .opts = batch_opts,
    .nopts = CLI_NOPTS(batch_opts),
    .col = 18,
    .operand = "model",
    .operand_dest = offsetof(batch_args, model),
};

/* What the expansion of mount: and gf: columns needs. */
typedef struct {
    const sd_model *m;      /* the model */
    const char *mount_path; /* --mount-path */
    cli_mounts *lib;        /* the mount library, opened at the first mount: cell */
} bc_expand;

/* A setting from cli_mount_settings, into the case's settings. */
typedef struct {
    sd_case_settings *set; /* the case's */
    const char *where;     /* the cell */
    sd_diags *d;           /* where messages go */
} bc_to;

static int bc_constant(void *user, const char *name, double value)
{
    bc_to *t = user;
    return sd_case_constant(t->set, name, value, t->where, t->d);
}

static int bc_table(void *user, const char *name, const double *x, const double *y, int n)
{
    bc_to *t = user;
    return sd_case_table(t->set, name, x, y, n, t->where, t->d);
}

static int bc_expand_cell(void *user, const char *prefix, const char *name, const char *cell,
                          const char *where, const char *dir, sd_case_settings *out, sd_diags *d)
{
    bc_expand *e = user;
    bc_to to = {out, where, d};
    if (strcmp(prefix, "mount") == 0) {
        char who[600];
        snprintf(who, sizeof who, "%s: mount:%s", where, name);
        return cli_mount_settings(&e->lib, e->mount_path, e->m, name, cell, who, bc_constant,
                                  bc_table, &to, d);
    }
    if (strcmp(prefix, "gf") == 0) {
        char *path = cell[0] == '/' ? strdup(cell) : cli_join(dir, cell);
        double *x = NULL, *y = NULL;
        int n = 0;
        int rc = !path ? SD_ENOMEM
                       : sd_points_read(path, &x, &y, &n, d) != 0
                             ? SD_EMODEL
                             : sd_case_table(out, name, x, y, n, where, d);
        free(path);
        free(x);
        free(y);
        return rc;
    }
    sd_diags_add(d, where, 0, 0, "unknown column '%s:%s' (a column is a constant, mount:TYPE "
                                 "or gf:NAME)", prefix, name);
    return SD_EMODEL;
}

/* DIR/summary.csv. */
static int bc_write(const char *dir, const sd_model *m, const sd_cases *c,
                    const sd_batch_result *r, sd_diags *d)
{
    int nv = r->nvars, n = 2 + 2 * nv, rc = SD_ENOMEM;
    char **names = calloc((size_t)n, sizeof *names);
    const char **cells = malloc((size_t)n * sizeof *cells);
    char(*buf)[40] = malloc((size_t)n * sizeof *buf);
    double *worst = malloc((size_t)(2 * nv + 1) * sizeof *worst);
    int *whose = malloc((size_t)(2 * nv + 1) * sizeof *whose);
    char *path = cli_join(dir, "summary.csv");
    int ok = names && cells && buf && worst && whose && path;
    if (ok) {
        names[0] = strdup("case");
        names[n - 1] = strdup("status");
        for (int v = 0; v < nv; v++) {
            names[1 + 2 * v] = cli_strf("max(%s)", sd_model_var_name(m, r->cols[v]));
            names[2 + 2 * v] = cli_strf("min(%s)", sd_model_var_name(m, r->cols[v]));
        }
        for (int i = 0; i < n; i++)
            ok &= names[i] != NULL;
    }
    sd_table *t = ok ? sd_table_open(path, d) : NULL;
    if (t) {
        sd_table_cells(t, (const char *const *)names, n);
        for (int j = 0; j < 2 * nv; j++) {
            worst[j] = NAN;
            whose[j] = -1;
        }
        for (int i = 0; i < r->ncases; i++) {
            const double *pk = r->peaks + (size_t)i * (size_t)nv * 2;
            cells[0] = sd_cases_name(c, i);
            for (int j = 0; j < 2 * nv; j++) {
                if (isnan(pk[j])) {
                    buf[j][0] = '\0';
                } else {
                    sd_format_double(buf[j], sizeof buf[j], pk[j]);
                    /* even columns are maxima: the largest is the worst; odd ones minima */
                    if (whose[j] < 0 || (j % 2 == 0 ? pk[j] > worst[j] : pk[j] < worst[j])) {
                        worst[j] = pk[j];
                        whose[j] = i;
                    }
                }
                cells[1 + j] = buf[j];
            }
            cells[n - 1] = r->status[i] == SD_OK ? "ok" : r->messages[i] ? r->messages[i]
                                                                          : "failed";
            sd_table_cells(t, cells, n);
        }
        cells[0] = "worst";
        for (int j = 0; j < 2 * nv; j++) {
            if (whose[j] < 0)
                buf[j][0] = '\0';
            else
                sd_format_double(buf[j], sizeof buf[j], worst[j]);
            cells[1 + j] = buf[j];
        }
        cells[n - 1] = "";
        sd_table_cells(t, cells, n);
        cells[0] = "worst case";
        for (int j = 0; j < 2 * nv; j++)
            cells[1 + j] = whose[j] < 0 ? "" : sd_cases_name(c, whose[j]);
        sd_table_cells(t, cells, n);
        rc = sd_table_close(t, 1, d);
    }
    for (int i = 0; names && i < n; i++)
        free(names[i]);
    free(names);
    free(cells);
    free(buf);
    free(worst);
    free(whose);
    free(path);
    return rc;
}

int cmd_batch(int argc, char **argv)
{
    int early;
    sd_diags *d = cli_start(&batch_cmd, argc, argv, &early);
    if (!d)
        return early;
    if (sd_mpi_init(&argc, &argv) != SD_OK) {
        fprintf(stderr, "simple: error: batch: MPI did not start\n");
        sd_diags_free(d);
        return CLI_RUN_FAILED;
    }
    gsl_set_error_handler_off(); /* a GSL failure is a status, never an abort */
    int root = sd_mpi_rank() == 0;
    batch_args a = {0};
    sd_sim_options_default(&a.opt);
    int status = CLI_BAD_INPUT;
    sd_model *m = NULL;
    sd_cases *c = NULL;
    sd_runner *runner = NULL;
    sd_batch_result *r = NULL;
    cli_progress *bar = NULL;
    bc_expand ex = {0};
    int *cols = NULL, ncols = 0;
    char *dir = NULL;
    cli_mounts *mounts = NULL;
    cli_model_use use = {&a.mo, NULL, NULL, NULL, "batch"};
    if (cli_parse(&batch_cmd, argc, argv, 1, 0, NULL, &a, d) != 0)
        goto done;
    if (!a.model) {
        sd_diags_add(d, NULL, 0, 0, "batch: no model given (see simple batch --help)");
        goto done;
    }
    if (!a.cases) {
        sd_diags_add(d, NULL, 0, 0, "batch: --cases FILE.csv is needed");
        goto done;
    }
    if ((status = cli_model_load(&a.mo, a.model, "batch", &m, &mounts, d)) != CLI_OK)
        goto done;
    status = CLI_BAD_INPUT;
    use.mounts = mounts;
    use.m = m;
    use.path = a.model;
    ex.m = m;
    ex.mount_path = a.mo.mount_path;
    int rc = sd_cases_read(a.cases, m, bc_expand_cell, &ex, &c, d);
    if (rc != SD_OK) {
        status = cli_status(rc);
        goto done;
    }
    if (a.vars && cli_pick_columns(m, a.vars, "batch", &cols, &ncols, d) != 0)
        goto done;
    if (root && !(dir = cli_study_dir(a.out, a.model, "_batch", d)))
        goto done;
    int nvary;
    const char *const *vary = sd_cases_vary(c, &nvary);
    sd_runner_options ro = {.jobs = a.jobs, .sim = a.opt, .vary = vary, .nvary = nvary,
                            .prepare = cli_model_prepare, .prepare_user = &use};
    ro.sim.expected_runs = sd_cases_count(c);
    if ((rc = sd_runner_new(m, &ro, &runner, d)) != SD_OK) {
        status = cli_status(rc);
        goto done;
    }
    cli_catch_signals();
    bar = root ? cli_progress_new("cases") : NULL;
    sd_batch_options o = {cols, ncols, cli_progress_update, bar};
    rc = sd_batch(c, runner, &o, &r, d);
    cli_progress_free(bar);
    if (rc != SD_OK) {
        status = cli_study_status(rc, a.model, d);
        goto done;
    }
    status = r->nfailed == r->ncases ? CLI_RUN_FAILED : CLI_OK;
    if (root) {
        int wrc = cli_make_dir(dir, d);
        if (wrc == SD_OK)
            wrc = bc_write(dir, m, c, r, d);
        if (wrc != SD_OK)
            status = cli_status(wrc);
        else
            printf("%s: %d cases: %d ok, %d failed; %d variables -> %s/summary.csv\n", a.model,
                   r->ncases, r->ncases - r->nfailed, r->nfailed, r->nvars, dir);
        if (r->nfailed > 0)
            sd_diags_note(d, a.model, 0, 0, "%d of %d cases failed (their status is in "
                                            "summary.csv)", r->nfailed, r->ncases);
    }

done:
    if (root)
        sd_diags_print(d, stderr);
    sd_diags_free(d);
    sd_batch_free(r);
    sd_runner_free(runner);
    sd_cases_free(c);
    cli_mounts_free(ex.lib);
    cli_mounts_free(mounts);
    cli_model_args_free(&a.mo);
    sd_model_free(m);
    free(cols);
    free(dir);
    sd_mpi_finalize();
    return status;
}

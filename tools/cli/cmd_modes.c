/* cmd_modes.c: `simple modes MODEL [options]`: the model linearised at its initial state, and
 * the modes of the linear system (engine/simple.h): oscillatory pairs with frequency, damping
 * and shape, real modes with their time constants, zero modes. The screen gets the summary, -o
 * a CSV table with one row per mode. Works on any model: nothing here assumes mechanics.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>

#include <gsl/gsl_errno.h>

#include "cli.h"
#include "simple.h"

typedef struct {
    const char *model;    /* MODEL */
    const char *out;      /* -o */
    cli_model_args mo;    /* --set, --gf, --data, --mount, --mount-path, as simple run */
    sd_modes_options opt; /* --eps, --zero-tol */
} modes_args;

static const cli_opt modes_opts[] = {
    CLI_MODEL_OPTS(modes_args, mo)
    {"--eps", "E", "relative step: stock y is moved by E * max(|y|, 1) (default 1e-6)",
     cli_between, offsetof(modes_args, opt.eps), 0, 1, "needs a relative step between 0 and 1"},
    {"--zero-tol", "Z", "a mode with |lambda| <= Z * the largest |lambda| is a zero mode\n"
                        "(default 1e-8)",
     cli_between, offsetof(modes_args, opt.zero_tol), 0, 1,
     "needs a relative tolerance between 0 and 1"},
    {"-o", "OUT", "also write one row per mode to OUT (.csv, or .tsv/.tab): kind,\n"
                  "frequencies, damping ratio, time constant, eigenvalue, then the\n"
                  "shape's magnitude for each stock and its phase (degrees) for each",
     cli_file, offsetof(modes_args, out)},
};

static const cli_cmd modes_cmd = {
    .name = "modes",
    .synopsis =
        "usage: simple modes MODEL [--eps E] [--zero-tol Z] [-o OUT]\n"
        "                    " CLI_MODEL_USAGE("                    ") "\n"
        "\n"
        "Linearises MODEL at its initial state (the values a run starts from, after the model's\n"
        "static-equilibrium solve if it has one): the Jacobian J[i][j] = d(dy_i/dt)/d(y_j) of the\n"
        "stocks' rates of change by central finite differences, then its eigenvalues and\n"
        "eigenvectors. Prints the oscillatory modes (each complex pair once, by frequency) with\n"
        "the undamped natural frequency |lambda|/(2 pi), the damped frequency Im(lambda)/(2 pi),\n"
        "the damping ratio -Re(lambda)/|lambda| and the mode shape; then the real modes (time\n"
        "constant -1/lambda: decay when lambda < 0, growth when lambda > 0); then the zero modes\n"
        "(integrators, rigid-body modes). A shape is the eigenvector scaled so that its largest\n"
        "component is 1, listed as the stocks whose component exceeds 0.01 in magnitude, with\n"
        "the phase in degrees relative to the largest (real modes: signed values).\n"
        "Frequencies are in Hz when the model's time unit is the second (or not given), else in\n"
        "cycles per time unit. A state that is not an equilibrium is linearised all the same.\n",
    .epilog =
        "Exit status: 0 done (a model with no stocks has no modes), 1 the linearisation failed\n"
        "(a rate of change is NaN or infinite), 2 bad model or usage.\n",
    .opts = modes_opts,
    .nopts = CLI_NOPTS(modes_opts),
    .col = 18,
    .operand = "model",
    .operand_dest = offsetof(modes_args, model),
};

/* The arguments, checked: a model, and an output that is not a folder. */
static int mc_parse(int argc, char **argv, modes_args *a, sd_diags *d)
{
    sd_modes_options_default(&a->opt);
    if (cli_parse(&modes_cmd, argc, argv, 1, 0, NULL, a, d) != 0)
        return -1;
    if (!a->model) {
        sd_diags_add(d, NULL, 0, 0, "modes: no model given (see simple modes --help)");
        return -1;
    }
    struct stat st;
    if (a->out && stat(a->out, &st) == 0 && S_ISDIR(st.st_mode)) {
        sd_diags_add(d, a->out, 0, 0, "the output is a folder, not a file");
        return -1;
    }
    return 0;
}

/* 1 when the model's time unit is the second (or unstated): frequencies are then in Hz. */
static int mc_seconds(const char *units)
{
    static const char *const names[] = {"s", "sec", "secs", "second", "seconds"};
    if (!units || !*units)
        return 1;
    for (size_t k = 0; k < sizeof names / sizeof names[0]; k++)
        if (strcasecmp(units, names[k]) == 0)
            return 1;
    return 0;
}

/* ---- the CSV table ---- */

/* Writes the table (one row per mode) through sd_table: a temporary file beside path, renamed
 * into place when complete. */
static int mc_write(const char *path, const sd_model *m, const sd_modes *r, int hz,
                    const char *tu, sd_diags *d)
{
    const char *freq_unit = hz ? "Hz" : "cycles per time unit";
    int ncols = 6 + 2 * r->nstocks;
    char **names = calloc((size_t)ncols, sizeof *names);
    double *row = calloc((size_t)ncols, sizeof *row);
    sd_table *t = names && row ? sd_table_open(path, d) : NULL;
    int rc = SD_EIO;
    if (!t)
        goto out;
    names[0] = cli_strf("frequency (%s)", freq_unit);
    names[1] = cli_strf("damped frequency (%s)", freq_unit);
    names[2] = cli_strf("damping ratio");
    names[3] = cli_strf("time constant (%s)", tu);
    names[4] = cli_strf("eigenvalue re");
    names[5] = cli_strf("eigenvalue im");
    for (int i = 0; i < r->nstocks; i++) {
        names[6 + i] = cli_strf("%s", sd_model_stock_name(m, i));
        names[6 + r->nstocks + i] = cli_strf("%s phase (deg)", sd_model_stock_name(m, i));
    }
    for (int i = 0; i < ncols; i++)
        if (!names[i]) {
            sd_table_close(t, 0, d);
            goto out;
        }
    sd_table_header(t, "kind", (const char *const *)names, ncols);
    for (int k = 0; k < r->nmodes; k++) {
        const sd_mode *md = &r->modes[k];
        double head[6] = {md->freq, md->damped_freq, md->zeta, md->tau, md->re, md->im};
        memcpy(row, head, sizeof head);
        memcpy(row + 6, md->mag, (size_t)r->nstocks * sizeof(double));
        memcpy(row + 6 + r->nstocks, md->phase, (size_t)r->nstocks * sizeof(double));
        sd_table_text_row(t, sd_mode_kind_name(md->kind), row, ncols);
    }
    rc = sd_table_close(t, 1, d);
out:
    for (int i = 0; names && i < ncols; i++)
        free(names[i]);
    free(names);
    free(row);
    return rc;
}

/* ---- the summary ---- */

/* The stocks of a mode's shape above 0.01: "name mag @ phase" for a pair, signed values for a
 * real or zero mode. */
static void mc_print_shape(const sd_model *m, const sd_modes *r, const sd_mode *md)
{
    printf("        shape:");
    int first = 1;
    for (int i = 0; i < r->nstocks; i++) {
        if (!(md->mag[i] > 0.01))
            continue;
        printf("%s %s ", first ? "" : ",", sd_model_stock_name(m, i));
        if (md->kind == SD_MODE_OSCILLATORY)
            printf("%.4g @ %.1f deg", md->mag[i], md->phase[i] == -0.0 ? 0.0 : md->phase[i]);
        else
            printf("%.4g", fabs(md->phase[i]) > 90 ? -md->mag[i] : md->mag[i]);
        first = 0;
    }
    printf("\n");
}

static void mc_print(const char *path, const sd_model *m, const sd_modes *r, int hz,
                     const char *tu, double eps)
{
    const char *fu = hz ? "Hz" : "cycles per time unit";
    int worst = 0;
    for (int i = 1; i < r->nstocks; i++)
        if (fabs(r->dydt[i]) > fabs(r->dydt[worst]))
            worst = i;
    printf("%s: %d stock%s, linearised at time %g (relative step %g)\n", path, r->nstocks,
           r->nstocks == 1 ? "" : "s", r->t, eps);
    if (r->dydt[worst] == 0)
        printf("the state is an equilibrium (every rate of change is 0)\n");
    else if (fabs(r->dydt[worst]) < 1e-9)
        printf("the state is an equilibrium to within rounding (the largest rate of change is "
               "d(%s)/dt = %g)\n",
               sd_model_stock_name(m, worst), r->dydt[worst]);
    else
        printf("the state is not an equilibrium: the largest rate of change is d(%s)/dt = %g\n",
               sd_model_stock_name(m, worst), r->dydt[worst]);

    int k = 0;
    printf("oscillatory modes: %d pair%s", r->nosc, r->nosc == 1 ? "" : "s");
    if (r->nosc)
        printf(" (frequencies in %s)\n"
               "  mode  frequency       damped freq.      damping ratio  eigenvalue", fu);
    printf("\n");
    for (; k < r->nosc; k++) {
        const sd_mode *md = &r->modes[k];
        printf("  %4d  %-14.7g  %-16.7g  %-13.6g  %.7g +/- %.7gi\n", k + 1, md->freq,
               md->damped_freq, md->zeta, md->re, md->im);
        mc_print_shape(m, r, md);
    }
    printf("real modes: %d", r->nreal);
    if (r->nreal)
        printf(" (times in %s)\n  mode  eigenvalue      time constant", tu);
    printf("\n");
    for (; k < r->nosc + r->nreal; k++) {
        const sd_mode *md = &r->modes[k];
        printf("  %4d  %-14.7g  %-14.7g  %s\n", k + 1, md->re, fabs(md->tau),
               md->re < 0 ? "decay" : "growth (e-folding time)");
        mc_print_shape(m, r, md);
    }
    printf("zero modes: %d", r->nzero);
    if (r->nzero)
        printf(" (|eigenvalue| <= %g)", r->zero_tol);
    printf("\n");
    if (r->nzero > 6) {
        /* many integrators (a displacement per mount, say): their shapes would bury the rest */
        printf("  (stocks that only integrate others, or directions free to drift; their shapes are "
               "in the -o table)\n");
        return;
    }
    for (; k < r->nmodes; k++) {
        const sd_mode *md = &r->modes[k];
        printf("  %4d  eigenvalue %.3g%+.3gi\n", k + 1, md->re, md->im);
        mc_print_shape(m, r, md);
    }
}

int cmd_modes(int argc, char **argv)
{
    int early;
    sd_diags *d = cli_start(&modes_cmd, argc, argv, &early);
    if (!d)
        return early;
    gsl_set_error_handler_off(); /* a failed eigen solve is a status, not an abort */
    modes_args a = {0};
    sd_model *m = NULL;
    sd_sim *s = NULL;
    sd_modes *r = NULL;
    cli_mounts *mounts = NULL;
    int status = CLI_BAD_INPUT;
    if (mc_parse(argc, argv, &a, d) != 0)
        goto done;
    if ((status = cli_model_load(&a.mo, a.model, "modes", &m, &mounts, d)) != CLI_OK)
        goto done;
    status = CLI_BAD_INPUT;
    sd_sim_options so;
    sd_sim_options_default(&so);
    s = sd_sim_new(m, &so, d);
    if (!s || cli_model_settle(&a.mo, mounts, m, a.model, s, "modes", d) != CLI_OK)
        goto done;
    int rc = sd_modes_compute(s, &a.opt, d, &r);
    if (rc == SD_ENOMEM)
        sd_diags_add(d, a.model, 0, 0, "modes: out of memory");
    if (rc != SD_OK) {
        status = cli_status(rc);
        goto done;
    }
    sd_specs sp;
    sd_model_specs(m, &sp);
    int hz = mc_seconds(sp.time_units);
    const char *tu = sp.time_units && *sp.time_units ? sp.time_units : "s";
    if (r->nstocks == 0)
        printf("%s: no stocks: nothing to linearise, no modes\n", a.model);
    else
        mc_print(a.model, m, r, hz, tu, a.opt.eps);
    rc = a.out ? mc_write(a.out, m, r, hz, tu, d) : SD_OK;
    if (rc == SD_OK && a.out)
        printf("-> %s\n", a.out);
    status = cli_status(rc);

done:
    sd_diags_print(d, stderr);
    sd_modes_free(r);
    sd_sim_free(s);
    sd_model_free(m);
    sd_diags_free(d);
    cli_model_args_free(&a.mo);
    cli_mounts_free(mounts);
    return status;
}

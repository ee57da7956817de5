/* cmd_synthesize.c: `simple synthesize MODEL --payoff FILE.vpd [options]`: a "measured" record
 * with a known answer, the payoff's variables from a run of MODEL with noise of sigma 1/weight
 * (sd_synthetic, studies/studies.h), for trying a calibration (docs/calibration.md). The record
 * is written whole or not at all. */
#include <stddef.h>
#include <stdlib.h>

#include <gsl/gsl_errno.h>

#include "cli.h"
#include "studies.h"

typedef struct {
    const char *model;   /* MODEL */
    const char *payoff;  /* --payoff */
    int seed;            /* --seed */
    cli_model_args mo;   /* --set, --gf, --data, --mount, --mount-path, --input, as run */
    const char *out;     /* -o */
    sd_sim_options opt;  /* --start ... --native */
} syn_args;

#define SYN_OPT(field) offsetof(syn_args, opt.field)
static const cli_opt syn_opts[] = {
    {"--payoff", "F", "the payoff definition (.vpd) the record is for: each element's\n"
                      "variable, under its data column's name, with Gaussian noise of\n"
                      "standard deviation 1 / its weight",
     cli_file, offsetof(syn_args, payoff)},
    {"--seed", "N", "the noise's seed (default 1)", cli_count,
     offsetof(syn_args, seed), 0, 2147483647, "needs a whole number, 0 or more"},
    CLI_MODEL_OPTS(syn_args, mo)
    {"-o", "OUT", "the record, .csv or .tsv (default MODEL's name with _synthetic.csv)",
     cli_file, offsetof(syn_args, out)},
    {"--start", "T", "override the model's sim_specs", cli_real, SYN_OPT(start),
     .refusal = "needs a number", .label = "--start, --stop, --dt"},
    {"--stop", "T", NULL, cli_real, SYN_OPT(stop), .refusal = "needs a number"},
    {"--dt", "DT", NULL, cli_real, SYN_OPT(dt), .refusal = "needs a number"},
    {"--saveper", "T", "the record's interval, a multiple of DT (default the model's save\n"
                       "interval)",
     cli_real, SYN_OPT(saveper), .refusal = "needs a number"},
    {"--native", "M", "native code for the run: auto (default), on, off", cli_native,
     SYN_OPT(native)},
};

static const cli_cmd syn_cmd = {
    .name = "synthesize",
    .synopsis =
        "usage: simple synthesize MODEL --payoff FILE.vpd [--seed N]\n"
        "                  [--start T] [--stop T] [--dt DT] [--saveper T]\n"
        "                  [--native auto|on|off] [-o OUT]\n"
        "                  " CLI_MODEL_USAGE("                  ") "\n"
        "\n"
        "Writes a synthetic \"measured\" record for simple calibrate: MODEL run with the --set\n"
        "values, and at each saved row every payoff element's variable plus Gaussian noise of\n"
        "standard deviation 1 / weight, the error a weight of 1/sigma stands for. Calibrating\n"
        "against it from other values shows what the channels identify, and how well the\n"
        "intervals hold the values that made it (docs/calibration.md).\n",
    .epilog = "Exit status: 0 done, 1 the run failed, 2 bad model, payoff file or usage.\n",
    .opts = syn_opts,
    .nopts = CLI_NOPTS(syn_opts),
    .col = 18,
    .operand = "model",
    .operand_dest = offsetof(syn_args, model),
};

/* The record into out, whole or not at all. */
static int syn_write(const char *out, const sd_csv *t, sd_diags *d)
{
    sd_table *tb = sd_table_open(out, d);
    double *row = malloc((size_t)t->ncols * sizeof *row);
    if (!tb || !row) {
        free(row);
        if (tb)
            sd_table_close(tb, 0, d);
        return tb ? SD_ENOMEM : SD_EIO;
    }
    sd_table_header(tb, t->names[0], (const char *const *)t->names + 1, t->ncols - 1);
    for (int k = 0; k < t->nrows; k++) {
        for (int c = 1; c < t->ncols; c++)
            row[c - 1] = t->cols[c][k];
        sd_table_row(tb, t->cols[0][k], row, NULL, t->ncols - 1);
    }
    free(row);
    return sd_table_close(tb, 1, d);
}

int cmd_synthesize(int argc, char **argv)
{
    int early;
    sd_diags *d = cli_start(&syn_cmd, argc, argv, &early);
    if (!d)
        return early;
    gsl_set_error_handler_off();
    syn_args a = {.seed = 1};
    sd_sim_options_default(&a.opt);
    int status = CLI_BAD_INPUT;
    sd_model *m = NULL;
    sd_payoff *p = NULL;
    sd_sim *s = NULL;
    sd_csv *t = NULL;
    char *out_default = NULL;
    cli_mounts *mounts = NULL;
    if (cli_parse(&syn_cmd, argc, argv, 1, 0, NULL, &a, d) != 0)
        goto done;
    if (!a.model || !a.payoff) {
        sd_diags_add(d, NULL, 0, 0, "synthesize: %s", !a.model
                                                          ? "no model given (see simple "
                                                            "synthesize --help)"
                                                          : "--payoff FILE.vpd is needed");
        goto done;
    }
    const char *out = a.out ? a.out : (out_default = cli_default_output(a.model,
                                                                        "_synthetic.csv"));
    if (!out || cli_model_load(&a.mo, a.model, "synthesize", &m, &mounts, d) != CLI_OK ||
        sd_payoff_read(a.payoff, &p, d) != SD_OK || !(s = sd_sim_new(m, &a.opt, d)) ||
        cli_model_settle(&a.mo, mounts, m, a.model, s, "synthesize", d) != CLI_OK ||
        sd_outfile_check(out, d) != 0)
        goto done;
    int rc = sd_synthetic(m, p, s, (unsigned long)a.seed, &t, d);
    if (rc == SD_OK)
        rc = syn_write(out, t, d);
    status = cli_status(rc);
    if (status == CLI_OK)
        printf("%s: %d rows of %d variable%s with noise of sigma 1/weight (seed %d), time %g to "
               "%g -> %s\n", a.model, t->nrows, p->n, p->n == 1 ? "" : "s", a.seed,
               t->cols[0][0], t->cols[0][t->nrows - 1], out);

done:
    sd_diags_print(d, stderr);
    sd_diags_free(d);
    sd_csv_free(t);
    sd_sim_free(s);
    sd_payoff_free(p);
    sd_model_free(m);
    free(out_default);
    cli_model_args_free(&a.mo);
    cli_mounts_free(mounts);
    return status;
}

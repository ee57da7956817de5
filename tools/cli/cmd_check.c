/* cmd_check.c: `simple check MODEL...`: read and compile only, print every diagnostic. */
#include "cli.h"

#include <stddef.h>
#include <stdlib.h>

typedef struct {
    cli_strings models; /* MODEL... */
    cli_model_args mo;  /* --set, --gf, --data, --mount, --mount-path, as simple run */
} check_args;

static int check_operand(void *args, const char *arg, const char *who, sd_diags *d)
{
    return cli_list(NULL, arg, &((check_args *)args)->models, who, d);
}

static const cli_opt check_opts[] = {CLI_MODEL_OPTS(check_args, mo)};

static const cli_cmd check_cmd = {
    .name = "check",
    .synopsis = "usage: simple check MODEL... " CLI_MODEL_USAGE("                   ") "\n"
                "Parses and compiles each MODEL and prints every error and warning as\n"
                "FILE:LINE:COLUMN: error: MESSAGE. Exit status 0 when all compile, else 2.\n"
                "The model options, as simple run takes them, are applied to each MODEL and\n"
                "checked as a run would check them (a name that is not there, say).\n",
    .epilog = "",
    .opts = check_opts,
    .nopts = CLI_NOPTS(check_opts),
    .col = 18,
    .operand_hook = check_operand,
};

int cmd_check(int argc, char **argv)
{
    if (argc < 2) {
        cli_print_help(&check_cmd, stderr);
        return CLI_BAD_INPUT;
    }
    int early;
    sd_diags *d = cli_start(&check_cmd, argc, argv, &early);
    if (!d)
        return early;
    check_args a = {0};
    const cli_strings *models = &a.models;
    int bad = cli_parse(&check_cmd, argc, argv, 1, 0, NULL, &a, d) != 0;
    if (!bad && models->n == 0) {
        sd_diags_add(d, NULL, 0, 0, "check: no model given (see simple check --help)");
        bad = 1;
    }
    if (bad) {
        sd_diags_print(d, stderr);
        sd_diags_free(d);
        free(a.models.v);
        cli_model_args_free(&a.mo);
        return CLI_BAD_INPUT;
    }
    sd_diags_free(d);
    int status = CLI_OK;
    for (int i = 0; i < models->n; i++) {
        d = sd_diags_new();
        if (!d) {
            status = CLI_RUN_FAILED;
            break;
        }
        sd_model *m = NULL;
        cli_mounts *mounts = NULL;
        int rc = cli_model_load(&a.mo, models->v[i], "check", &m, &mounts, d);
        /* constants are set in a simulation: made only when there are some, so that a plain
         * check stays a compile */
        if (rc == CLI_OK && (a.mo.sets.n > 0 || a.mo.mounts.n > 0)) {
            sd_sim_options so;
            sd_sim_options_default(&so);
            sd_sim *s = sd_sim_new(m, &so, d);
            rc = s ? cli_model_settle(&a.mo, mounts, m, models->v[i], s, "check", d) : CLI_BAD_INPUT;
            sd_sim_free(s);
        }
        sd_diags_print(d, stderr);
        if (rc == CLI_OK)
            printf("%s: ok, %d variables\n", models->v[i], sd_model_var_count(m));
        else
            status = rc;
        sd_model_free(m);
        cli_mounts_free(mounts);
        sd_diags_free(d);
    }
    free(a.models.v);
    cli_model_args_free(&a.mo);
    return status;
}

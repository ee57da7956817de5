/* cmd_convert.c: `simple convert MODEL [-o OUT]`: a model (Vensim's .mdl, or XMILE) written as
 * XMILE that SIMPLE reads back to the same model. The work is the engine's sd_model_convert;
 * this file reads the options, opens the output (a temporary file renamed into place when the
 * model was written whole, or standard output) and reports. */
#include "cli.h"

#include <stdlib.h>
#include <string.h>

typedef struct {
    const char *model; /* MODEL */
    const char *out;   /* -o; NULL: the default name */
} convert_args;

static const cli_opt convert_opts[] = {
    {"-o", "OUT", "the XMILE file to write, - for standard output; default MODEL's name\n"
                  "with .xmile, in the current folder",
     cli_file, offsetof(convert_args, out)},
};

static const cli_cmd convert_cmd = {
    .name = "convert",
    .synopsis = "usage: simple convert MODEL [-o OUT]\n"
                "Writes MODEL (a Vensim .mdl, or XMILE) as XMILE. The file reads back to the same\n"
                "model: `simple run` on it gives the results of the original to the last bit.\n",
    .epilog = "The model is compiled first: a model with errors is not written (exit status 2).\n",
    .opts = convert_opts,
    .nopts = CLI_NOPTS(convert_opts),
    .col = 11,
    .operand = "model",
    .operand_dest = offsetof(convert_args, model),
};

/* Converts a.model into the file a.out (through a temporary file) or onto standard output. */
static int cv_write(const convert_args *a, sd_diags *d)
{
    if (strcmp(a->out, "-") == 0) {
        int rc = sd_model_convert(a->model, stdout, d);
        if (fflush(stdout) != 0 && rc == SD_OK) {
            sd_diags_add(d, NULL, 0, 0, "convert: standard output could not be written");
            rc = SD_EIO;
        }
        return rc;
    }
    sd_outfile *o = sd_outfile_open(a->out, d);
    if (!o)
        return SD_EIO;
    int rc = sd_model_convert(a->model, sd_outfile_stream(o), d);
    int crc = sd_outfile_close(o, rc == SD_OK, d);
    return rc == SD_OK ? crc : rc;
}

int cmd_convert(int argc, char **argv)
{
    int early;
    sd_diags *d = cli_start(&convert_cmd, argc, argv, &early);
    if (!d)
        return early;
    convert_args a = {0};
    char *dflt = NULL;
    int rc = SD_EMODEL;
    if (cli_parse(&convert_cmd, argc, argv, 1, 0, NULL, &a, d) != 0)
        goto out;
    if (!a.model) {
        sd_diags_add(d, NULL, 0, 0, "convert: no model given (see simple convert --help)");
        goto out;
    }
    if (!a.out && !(a.out = dflt = cli_default_output(a.model, ".xmile"))) {
        rc = SD_ENOMEM;
        goto out;
    }
    rc = cv_write(&a, d);
    if (rc == SD_OK && strcmp(a.out, "-") != 0)
        fprintf(stderr, "%s -> %s\n", a.model, a.out);
out:
    sd_diags_print(d, stderr);
    sd_diags_free(d);
    free(dflt);
    return cli_status(rc);
}

/* cmd_plot.c: `simple plot FILE --vars NAMES -o OUT.png|OUT.svg|OUT.pdf`: reads the options
 * from its table, reads the results (and, for a sensitivity band, the measured data) and
 * hands them to the presentation library (report/report.h), which draws. */
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "report.h"

typedef struct {
    const char *file;   /* FILE */
    const char *out;    /* -o */
    const char *vars;   /* --vars */
    const char *x;      /* --x */
    const char *title;  /* --title */
    const char *data;   /* --data */
    const char *column; /* --column */
    const char *label;  /* --data-label */
    int log;            /* --log: SD_PLOT_LOG_* bits, SD_PLOT_LOG_DEFAULT when not given */
    int size[2];        /* --size: width and height in pixels, 0 when not given */
    int panels;         /* --panels */
} plot_args;

/* --log x|y|xy|none into SD_PLOT_LOG_* bits. */
static int plot_log(const cli_opt *o, const char *val, void *dest, const char *who, sd_diags *d)
{
    static const struct {
        const char *name; /* the value */
        int bits;         /* its axes */
    } axes[] = {{"x", SD_PLOT_LOG_X},
                {"y", SD_PLOT_LOG_Y},
                {"xy", SD_PLOT_LOG_X | SD_PLOT_LOG_Y},
                {"yx", SD_PLOT_LOG_X | SD_PLOT_LOG_Y},
                {"none", 0}};
    for (size_t k = 0; k < sizeof axes / sizeof axes[0]; k++)
        if (strcmp(val, axes[k].name) == 0) {
            *(int *)dest = axes[k].bits;
            return 0;
        }
    return cli_refuse(o, val, who, d);
}

/* --size WIDTHxHEIGHT, from 200x150 to 10000x10000 pixels. */
static int plot_size(const cli_opt *o, const char *val, void *dest, const char *who,
                     sd_diags *d)
{
    char *end;
    long w = strtol(val, &end, 10), h = *end == 'x' ? strtol(end + 1, &end, 10) : 0;
    if (*end || w < 200 || h < 150 || w > 10000 || h > 10000)
        return cli_refuse(o, val, who, d);
    ((int *)dest)[0] = (int)w;
    ((int *)dest)[1] = (int)h;
    return 0;
}

#define PLOT_ARG(field) offsetof(plot_args, field)
static const cli_opt plot_opts[] = {
    {"--vars", "NAMES", "comma-separated columns; an array's name for all its elements\n"
                        "(default: the spectra's maximax columns, the transmissibility, every\n"
                        "variable of a stats file, the moving stocks of a modes table, or every\n"
                        "column of a small file)",
     cli_text, PLOT_ARG(vars)},
    {"--x", "NAME", "plot against this column instead of the first (force against\n"
                    "deflection)",
     cli_text, PLOT_ARG(x)},
    {"--log", "AXES", "logarithmic x, y or both axes; none for linear (default: log-log for\n"
                      "spectra and transmissibility, linear otherwise)",
     plot_log, PLOT_ARG(log), .refusal = "takes x, y, xy or none"},
    {"--panels", NULL, "one panel per variable, stacked, instead of all on one", cli_flag,
     PLOT_ARG(panels)},
    {"--title", "TEXT", "the figure's title (default: the file's name)", cli_text,
     PLOT_ARG(title)},
    {"--data", "FILE", "measured data drawn over a stats file's band: its first column is\n"
                       "time, --column NAME the values",
     cli_file, PLOT_ARG(data)},
    {"--column", "NAME", NULL, cli_text, PLOT_ARG(column)},
    {"--data-label", "TEXT", "the data's legend (default: measured: NAME), e.g. base run",
     cli_text, PLOT_ARG(label)},
    {"--size", "WxH", "pixels of a PNG (default 1200x800; SVG and PDF the same at 72 dpi)",
     plot_size, PLOT_ARG(size),
     .refusal = "takes WIDTHxHEIGHT in pixels, from 200x150 to 10000x10000"},
    {"-o", "OUT", "the plot; its extension says the format", cli_file, PLOT_ARG(out)},
};

static const cli_cmd plot_cmd = {
    .name = "plot",
    .synopsis =
        "usage: simple plot FILE [--vars NAMES] [--x NAME] [--log x|y|xy|none] [--panels]\n"
        "                   [--title TEXT] [--data FILE --column NAME [--data-label TEXT]]\n"
        "                   [--size WxH]\n"
        "                   -o OUT.png|OUT.svg|OUT.pdf\n"
        "\n"
        "Plots columns of a results file: what simple run, srs, transmissibility, modes -o or\n"
        "sensitivity (stats.csv) wrote. Axis labels carry the units that simple run leaves in\n"
        "FILE.meta beside its results.\n",
    .epilog =
        "What a file holds is told from its columns: a stats file draws for each variable the\n"
        "2.5-97.5 % band, the 25-75 % band darker and the median as a line; a modes table one\n"
        "panel per mode with a bar per stock (below 0: against the largest component).\n"
        "Exit status: 0 done, 2 bad data or usage.\n",
    .opts = plot_opts,
    .nopts = CLI_NOPTS(plot_opts),
    .col = 18,
    .operand = "file",
    .operand_dest = PLOT_ARG(file),
};

static int plot_parse(int argc, char **argv, plot_args *a, sd_diags *d)
{
    a->log = SD_PLOT_LOG_DEFAULT;
    if (cli_parse(&plot_cmd, argc, argv, 1, 0, NULL, a, d) != 0)
        return -1;
    if (!a->file || !a->out) {
        sd_diags_add(d, NULL, 0, 0, "plot: %s (see simple plot --help)",
                     !a->file ? "no results file given" : "-o OUT is required");
        return -1;
    }
    if ((a->column || a->label) && !a->data) {
        sd_diags_add(d, NULL, 0, 0, "plot: --%s goes with --data FILE",
                     a->column ? "column" : "data-label");
        return -1;
    }
    return 0;
}

int cmd_plot(int argc, char **argv)
{
    int early;
    sd_diags *d = cli_start(&plot_cmd, argc, argv, &early);
    if (!d)
        return early;
    plot_args a = {0};
    sd_results *r = NULL, *data = NULL;
    int status = CLI_BAD_INPUT;
    if (plot_parse(argc, argv, &a, d) != 0)
        goto done;
    int rc = sd_results_read(a.file, d, &r);
    if (rc == SD_OK && a.data)
        rc = sd_results_read(a.data, d, &data);
    if (rc == SD_OK) {
        sd_plot_options o;
        sd_plot_options_default(&o);
        o.vars = a.vars;
        o.x = a.x;
        o.log = a.log;
        o.panels = a.panels;
        o.title = a.title;
        o.data = data;
        o.data_column = a.column;
        o.data_label = a.label;
        o.width = a.size[0];
        o.height = a.size[1];
        rc = sd_plot(r, &o, a.out, d);
    }
    status = cli_status(rc);
    if (rc == SD_OK)
        printf("%s: %s plot -> %s\n", a.file, sd_results_kind_name(sd_results_kind_of(r)),
               a.out);
done:
    sd_diags_print(d, stderr);
    sd_diags_free(d);
    sd_results_free(r);
    sd_results_free(data);
    return status;
}

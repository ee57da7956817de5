/* cmd_report.c: `simple report RESULTS... -o OUT.html`: reads the options from its table and
 * the results files (with their sidecars), and hands them to the presentation library
 * (report/report.h), which writes the page. */
#include <stdlib.h>

#include "cli.h"
#include "report.h"

typedef struct {
    cli_strings files;  /* RESULTS..., in order */
    const char *out;    /* -o */
    const char *title;  /* --title */
    int buckets;        /* --buckets, 0 when not given */
} report_args;

/* Every operand is one more results file. */
static int report_file(void *args, const char *arg, const char *who, sd_diags *d)
{
    report_args *a = args;
    return cli_list(NULL, arg, &a->files, who, d);
}

#define REPORT_ARG(field) offsetof(report_args, field)
static const cli_opt report_opts[] = {
    {"-o", "OUT.html", "the report", cli_file, REPORT_ARG(out)},
    {"--title", "TEXT", "its heading (default: SIMPLE report)", cli_text, REPORT_ARG(title)},
    {"--buckets", "N", "points across a chart: long runs are cut into N buckets that each keep\n"
                       "their first, last, smallest and largest values, so no peak is lost\n"
                       "(default 1000)",
     cli_count, REPORT_ARG(buckets), 10, 100000, "takes a whole number from 10 to 100000"},
};

static const cli_cmd report_cmd = {
    .name = "report",
    .synopsis =
        "usage: simple report RESULTS... -o OUT.html [--title TEXT] [--buckets N]\n"
        "\n"
        "Writes one self-contained HTML file of the runs' results (simple run's files, with the\n"
        "FILE.meta sidecar beside each): the model, its changed parameters and input, a table of\n"
        "peaks with their times, for the SIMPLE template the excursion envelope and the bottoming\n"
        "and topping counts, then interactive charts (zoom, values on hover, series on and off).\n"
        "The page carries its chart library (dygraphs, from libjs-dygraphs) inside: it opens\n"
        "offline, in any browser, and can be mailed as it is.\n",
    .epilog = "Environment: SIMPLE_DYGRAPHS_JS, another dygraph.min.js (its dygraph.min.css "
              "beside it).\n"
              "Exit status: 0 done, 2 bad data or usage.\n",
    .opts = report_opts,
    .nopts = CLI_NOPTS(report_opts),
    .col = 18,
    .operand_hook = report_file,
};

int cmd_report(int argc, char **argv)
{
    int early;
    sd_diags *d = cli_start(&report_cmd, argc, argv, &early);
    if (!d)
        return early;
    report_args a = {0};
    sd_results **r = NULL;
    int status = CLI_BAD_INPUT, nread = 0;
    if (cli_parse(&report_cmd, argc, argv, 1, 0, NULL, &a, d) != 0)
        goto done;
    if (a.files.n == 0 || !a.out) {
        sd_diags_add(d, NULL, 0, 0, "report: %s (see simple report --help)",
                     a.files.n == 0 ? "no results file given" : "-o OUT.html is required");
        goto done;
    }
    if (!(r = calloc((size_t)a.files.n, sizeof *r))) {
        status = CLI_RUN_FAILED;
        goto done;
    }
    int rc = SD_OK;
    for (; nread < a.files.n && rc == SD_OK; nread++)
        rc = sd_results_read(a.files.v[nread], d, &r[nread]);
    if (rc == SD_OK) {
        sd_report_options o;
        sd_report_options_default(&o);
        o.title = a.title;
        o.buckets = a.buckets;
        rc = sd_report((const sd_results *const *)r, a.files.n, &o, a.out, d);
    }
    status = cli_status(rc);
    if (rc == SD_OK)
        printf("report of %d run%s -> %s\n", a.files.n, a.files.n == 1 ? "" : "s", a.out);
done:
    sd_diags_print(d, stderr);
    sd_diags_free(d);
    for (int i = 0; r && i < nread; i++)
        sd_results_free(r[i]);
    free(r);
    free(a.files.v);
    return status;
}

/* cmd_summary.c: `simple summary RESULTS [--vars NAMES]`: the summary `simple run` prints after
 * a run, for any results file (CSV or TSV, the time first): each column's largest and smallest
 * value and when, up to a screenful, and for the SIMPLE template's results its table of
 * corners, envelope and mounts (engine peaks.c, mountlib/template.c). */
#include <stdlib.h>
#include <string.h>

#include "cli.h"

typedef struct {
    const char *file; /* RESULTS */
    const char *vars; /* --vars */
    int all;          /* --all */
} summary_args;

static const cli_opt summary_opts[] = {
    {"--vars", "NAMES", "comma-separated columns to summarise, in that order (an array's name\n"
                        "stands for all its elements; default: every column)",
     cli_text, offsetof(summary_args, vars)},
    {"--all", NULL, "every column, not only a screenful", cli_flag, offsetof(summary_args, all)},
};

static const cli_cmd summary_cmd = {
    .name = "summary",
    .synopsis = "usage: simple summary RESULTS.csv [--vars NAMES] [--all]\n"
                "\n"
                "Prints what simple run prints after a run: the largest and smallest value of\n"
                "each column of RESULTS (a CSV or TSV results file, time first) and the times\n"
                "they were reached, up to a screenful; for the SIMPLE template's results, the\n"
                "peak accelerations at the corners, the excursion envelope and each active\n"
                "mount's CT deflection with its bottoming and topping counts, as far as the\n"
                "file has their columns.\n",
    .epilog = "Exit status: 0 done, 2 a file that cannot be read or a column that is not there.\n",
    .opts = summary_opts,
    .nopts = CLI_NOPTS(summary_opts),
    .col = 18,
    .operand = "results file",
    .operand_dest = offsetof(summary_args, file),
};

/* The columns (not the time) --vars names, into cols (t->ncols room): how many, or -1 with the
 * reasons in d. An array's name stands for every column "name[...]". */
static int sm_columns(const sd_csv *t, const char *file, const char *vars, int *cols,
                      sd_diags *d)
{
    int n = 0, bad = 0;
    char *copy = strdup(vars);
    if (!copy)
        return -1;
    for (char *at = copy, *tok; (tok = sd_next_name(&at));) {
        char want[512], have[512];
        sd_canonical_name(tok, want, sizeof want);
        size_t len = strlen(want);
        int found = 0;
        for (int c = 1; c < t->ncols && n < t->ncols; c++) {
            sd_canonical_name(t->names[c], have, sizeof have);
            if (strcmp(have, want) == 0 || (!strchr(want, '[') &&
                                            strncmp(have, want, len) == 0 && have[len] == '[')) {
                cols[n++] = c;
                found = 1;
            }
        }
        if (!found && sd_csv_column(t, tok, file, d) < 0)
            bad = 1;
    }
    free(copy);
    return bad ? -1 : n;
}

int cmd_summary(int argc, char **argv)
{
    int early;
    sd_diags *d = cli_start(&summary_cmd, argc, argv, &early);
    if (!d)
        return early;
    summary_args a = {0};
    sd_csv *t = NULL;
    sd_peaks *p = NULL;
    int *cols = NULL;
    double *row = NULL;
    const char **names = NULL;
    int status = CLI_BAD_INPUT;
    if (cli_parse(&summary_cmd, argc, argv, 1, 0, NULL, &a, d) != 0)
        goto done;
    if (!a.file) {
        sd_diags_add(d, NULL, 0, 0, "summary: no results file given (see simple summary --help)");
        goto done;
    }
    if (!(t = sd_csv_read_flags(a.file, SD_CSV_EMPTY, d)))
        goto done;
    if (t->ncols < 2) {
        sd_diags_add(d, a.file, 1, 0, "a results file has the time, then at least one column");
        goto done;
    }
    status = CLI_RUN_FAILED;
    cols = malloc((size_t)t->ncols * sizeof *cols);
    row = malloc((size_t)t->ncols * sizeof *row);
    names = malloc((size_t)t->ncols * sizeof *names);
    if (!cols || !row || !names)
        goto done;
    int n = t->ncols - 1;
    for (int c = 0; c < n; c++)
        cols[c] = c + 1;
    if (a.vars && (n = sm_columns(t, a.file, a.vars, cols, d)) < 0) {
        status = CLI_BAD_INPUT;
        goto done;
    }
    if (!(p = sd_peaks_new(n)))
        goto done;
    for (int c = 0; c < n; c++)
        names[c] = t->names[cols[c]];
    for (int r = 0; r < t->nrows; r++) {
        for (int c = 0; c < n; c++)
            row[c] = t->cols[cols[c]][r];
        sd_peaks_row(p, t->cols[0][r], row);
    }
    printf("%s: %d rows of %d column%s\n\n", a.file, t->nrows, n, n == 1 ? "" : "s");
    sd_peaks_print(p, names, a.all ? n : CLI_SCREENFUL, stdout);
#ifdef SIMPLE_SHOCK
    sd_template_summary(p, names, n, stdout);
#endif
    status = CLI_OK;
done:
    sd_diags_print(d, stderr);
    sd_diags_free(d);
    sd_csv_free(t);
    sd_peaks_free(p);
    free(cols);
    free(row);
    free(names);
    return status;
}

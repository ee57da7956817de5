/* plotopt.c: the --plot DIR option of `simple run`: after the run, its results file is read
 * back as `simple plot` reads one and the default plots are drawn into a folder (the
 * presentation library, report/report.h, does the drawing). Built with that library. */
#include "report.h"

#include <stdio.h>

#include "cli.h"

/* Tells the user of each plot written. */
static void po_written(void *user, const char *path, const char *what)
{
    (void)user;
    printf("  %s: %s\n", path, what);
}

int cli_plot_defaults(const char *results, const char *dir, sd_diags *d)
{
    sd_results *r = NULL;
    int rc = sd_results_read(results, d, &r);
    if (rc == SD_OK) {
        printf("plots in %s:\n", dir);
        rc = sd_plot_defaults(r, dir, po_written, NULL, d);
    }
    sd_results_free(r);
    return rc < 0 ? cli_status(rc) : CLI_OK;
}

/* peaks.c: the summary of a run or a results file: for each column its largest and smallest
 * value and the first time each was reached, and its last value, kept row by row as the rows
 * come (no allocation after sd_peaks_new, so that a run's row callback may feed it), and the
 * table printed, up to a screenful. Knows nothing of any model: the SIMPLE template's own
 * table is the toolkit's (sd_template_summary). */
#include "simple.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

struct sd_peaks {
    int ncols;       /* columns */
    long rows;       /* rows seen */
    double first_t;  /* the first row's time */
    double last_t;   /* the last row's time */
    sd_peak *col;    /* ncols */
};

sd_peaks *sd_peaks_new(int ncols)
{
    sd_peaks *p = calloc(1, sizeof *p);
    if (!p || !(p->col = calloc((size_t)(ncols > 0 ? ncols : 1), sizeof *p->col))) {
        free(p);
        return NULL;
    }
    p->ncols = ncols;
    for (int i = 0; i < ncols; i++)
        p->col[i] = (sd_peak){NAN, NAN, NAN, NAN, NAN};
    return p;
}

void sd_peaks_free(sd_peaks *p)
{
    if (!p)
        return;
    free(p->col);
    free(p);
}

void sd_peaks_row(sd_peaks *p, double time, const double *values)
{
    if (p->rows++ == 0)
        p->first_t = time;
    p->last_t = time;
    for (int i = 0; i < p->ncols; i++) {
        double v = values[i];
        sd_peak *c = &p->col[i];
        c->last = v;
        if (isnan(v))
            continue; /* a missing value is no peak */
        if (!(v <= c->max)) { /* NaN at first: the first value wins */
            c->max = v;
            c->t_max = time;
        }
        if (!(v >= c->min)) {
            c->min = v;
            c->t_min = time;
        }
    }
}

long sd_peaks_rows(const sd_peaks *p) { return p->rows; }
double sd_peaks_start(const sd_peaks *p) { return p->first_t; }
double sd_peaks_end(const sd_peaks *p) { return p->last_t; }

const sd_peak *sd_peaks_get(const sd_peaks *p, int i)
{
    return i >= 0 && i < p->ncols ? &p->col[i] : NULL;
}

/* 1 when column c changed during the run (a constant has no peak worth a line). */
static int pk_changed(const sd_peak *c) { return !(c->max == c->min); }

int sd_peaks_print(const sd_peaks *p, const char *const *names, int max_lines, FILE *out)
{
    if (p->rows == 0 || p->ncols == 0)
        return 0;
    int width = 8, changing = 0, shown = 0;
    for (int i = 0; i < p->ncols; i++)
        if (pk_changed(&p->col[i]) && changing++ < max_lines) {
            int n = (int)strlen(names[i]);
            width = n > width ? n : width;
        }
    width = width > 40 ? 40 : width;
    char t0[32], t1[32];
    sd_format_double(t0, sizeof t0, p->first_t);
    sd_format_double(t1, sizeof t1, p->last_t);
    int lines = 1;
    fprintf(out, "Peaks from time %s to %s (largest and smallest, and when):\n", t0, t1);
    if (changing > 0) {
        fprintf(out, "  %-*s  %12s  %-10s  %12s  %s\n", width, "variable", "largest", "at",
                "smallest", "at");
        lines++;
    }
    for (int i = 0; i < p->ncols && shown < max_lines; i++) {
        const sd_peak *c = &p->col[i];
        if (!pk_changed(c))
            continue;
        char at_max[32] = "-", at_min[32] = "-";
        if (!isnan(c->max)) { /* six digits: a time summed step by step shows its ulps */
            snprintf(at_max, sizeof at_max, "%.6g", c->t_max);
            snprintf(at_min, sizeof at_min, "%.6g", c->t_min);
        }
        /* -0 as 0, as a results file writes it */
        fprintf(out, "  %-*s  %12.6g  %-10s  %12.6g  %s\n", width, names[i],
                c->max == 0 ? 0.0 : c->max, at_max, c->min == 0 ? 0.0 : c->min, at_min);
        shown++;
        lines++;
    }
    if (shown < changing) {
        fprintf(out, "  ... and %d more (simple summary FILE --vars NAMES shows any of them)\n",
                changing - shown);
        lines++;
    }
    if (changing < p->ncols) {
        fprintf(out, "  (%d column%s that did not change %s not listed)\n", p->ncols - changing,
                p->ncols - changing == 1 ? "" : "s", p->ncols - changing == 1 ? "is" : "are");
        lines++;
    }
    return lines;
}

/* internal.h: what the files of the presentation library (report/) share and nothing outside
 * sees: its archive exports only report.h's sd_ names, so these pr_, fg_ names stay inside.
 *
 * util.c: names (lists, array elements, canonical comparison) and colours. groups.c: which
 * columns go in which plot (the default set, shared by the PNG plots and the report's charts).
 * figure.c: the figure model and its rendering by PLplot (the only file that includes
 * plplot.h).
 */
#ifndef SIMPLE_REPORT_INTERNAL_H
#define SIMPLE_REPORT_INTERNAL_H

#include <stdio.h>

#include "report.h"

/* ---- results.c ---- */

/* The line of r's header row in its file, for messages about its columns. */
int pr_header_line(const sd_results *r);

/* ---- util.c ---- */

/* The canonical form of a name (sd_canonical_name) into a buffer of PR_NAME bytes. */
#define PR_NAME 512
/* 1 when a and b are the same name in any spelling. */
int pr_same_name(const char *a, const char *b);
/* Splits "point acceleration[p1,x]" into the base name (before '[', blanks trimmed) and the
 * subscripts ("p1,x"; "" for a scalar). 0, or -1 when a buffer is too small. */
int pr_split_element(const char *name, char *base, size_t bsize, char *subs, size_t ssize);
/* Columns of r that name stands for: the column itself, else every element of the array
 * called name (base name match), in file order, the first column excluded. Writes at most cap
 * and returns how many match (0: none). */
int pr_match_columns(const sd_results *r, const char *name, int *cols, int cap);

/* The palette colour (0xRRGGBB) of a series key, the same for the same key in every plot
 * and chart. keys[0..n-1] get distinct colours as far as the palette allows: a key whose
 * colour an earlier key of the same plot took gets the next free one. */
void pr_colours(const char *const *keys, int n, unsigned *rgb);
#define PR_INK 0x202020u  /* axes, text, measured data */
#define PR_GRID 0xd8d8d8u /* grid lines */
#define PR_MARK 0xc0392bu /* strokes and envelope lines */
/* rgb mixed with white: f = 0 gives rgb, 1 gives white. */
unsigned pr_tint(unsigned rgb, double f);

/* Text of r's first column for an axis: "time (s)", "frequency (Hz)". */
void pr_axis_label(const sd_results *r, int col, char *buf, size_t size);

/* ---- groups.c: what goes in which plot ---- */

#define PR_MAX_LINES 32
#define PR_MAX_MARKS 6
#define PR_MAX_PANELS 24

typedef struct {
    double at;        /* where: an x value (vertical) or a y value */
    int vertical;     /* 1: a vertical line x = at; 0: horizontal y = at */
    char label[96];   /* its legend entry */
} pr_mark;

typedef struct {
    char title[160];             /* the panel's own title ("" for none) */
    char xlabel[96], ylabel[96]; /* axis labels in place of the columns' names ("": those) */
    int xcol;                    /* the x column: 0 (time, frequency) or a variable */
    int ycols[PR_MAX_LINES];     /* the curves */
    int ny;
    pr_mark marks[PR_MAX_MARKS]; /* lines at fixed values: strokes, the envelope */
    int nmarks;
} pr_panel;

typedef struct {
    char stem[64];                    /* file name without extension: "cg-acceleration" */
    char title[200];                  /* the figure's title */
    char what[200];                   /* one line on what it shows, for the user */
    pr_panel panels[PR_MAX_PANELS];
    int npanels;
} pr_group;

/* The default set of r (sd_plot_defaults, the report's charts): *out malloc'd, *n groups. */
int pr_default_groups(const sd_results *r, pr_group **out, int *n, sd_diags *d);

/* The legend key of column c among the panel's curves: what tells it from the others (the
 * subscripts "p1,x" when all share one array, else the whole name). */
void pr_series_key(const sd_results *r, const int *cols, int n, int i, char *buf, size_t size);
/* The legend texts and colours of the curves cols[0..n) of one panel: keys from the panel's
 * own columns, or, for a panel of one curve, from all the figure's (all[0..nall), may be
 * NULL), so that a lone curve keeps the colour it has among the others. */
#define PR_KEY 96
void pr_curve_keys(const sd_results *r, const int *cols, int n, const int *all, int nall,
                   char (*keys)[PR_KEY], unsigned *rgb);
/* The y axis label of a panel of these columns: the shared array's name (or the one
 * variable's) with the shared units in parentheses. */
void pr_values_label(const sd_results *r, const int *cols, int n, char *buf, size_t size);

/* ---- figure.c: figures and their rendering ---- */

#define FG_MAX_LINES 40
#define FG_MAX_BANDS 4
#define FG_MAX_BARS 64
#define FG_TEXT 200

typedef struct {
    const double *x, *y; /* n points; NaN (or <= 0 on a log axis) breaks the line */
    long n;
    char label[96];      /* legend entry ("" for none) */
    unsigned rgb;
    int dashed;          /* 1: a dashed line */
    double width;        /* pen width (1 thin ... 3 bold) */
} fg_line;

typedef struct {
    const double *x, *lo, *hi; /* the band between lo and hi over x, n points */
    long n;
    char label[96];
    unsigned rgb;              /* its fill */
} fg_band;

typedef struct {
    char label[64]; /* under the bar */
    double value;   /* its height, signed */
    unsigned rgb;
} fg_bar;

typedef struct {
    char title[FG_TEXT], xlabel[FG_TEXT], ylabel[FG_TEXT];
    int logx, logy;
    int pad_x;                   /* 1: leave a margin beyond the x data (x is a variable) */
    fg_line lines[FG_MAX_LINES];
    int nlines;
    fg_band bands[FG_MAX_BANDS]; /* drawn first, in order */
    int nbands;
    pr_mark marks[PR_MAX_MARKS]; /* drawn over the bands, under the lines, in PR_MARK */
    int nmarks;
    fg_bar bars[FG_MAX_BARS];    /* a bar chart instead of x-y axes when nbars > 0 */
    int nbars;
} fg_panel;

typedef struct {
    char title[FG_TEXT];
    fg_panel panels[PR_MAX_PANELS];
    int npanels;
    int columns;       /* panels per row; 0: one column */
    int width, height; /* pixels */
} fg_figure;

/* Draws f into path (.png, .svg or .pdf). SD_OK, SD_EMODEL (bad extension, a device that is
 * not installed), SD_EIO. */
int fg_render(const fg_figure *f, const char *path, sd_diags *d);

#endif

/* report.h: the one public header of SIMPLE's presentation library (library simple_report,
 * prefix sd_), built on the engine's public face, simple.h, and on nothing else of it.
 *
 * Results files in, pictures and pages out. A results file is what `simple run`, `srs`,
 * `transmissibility`, `modes` or `sensitivity` wrote, read together with the sidecar
 * (FILE.meta, simple.h's sd_sidecar) in which `simple run` leaves the model, its settings and
 * every column's units.
 * Plots are drawn by PLplot's cairo devices (PNG, SVG, PDF); a report is one HTML file with
 * its chart library inlined, so that it opens offline. Nothing here prints or exits: problems
 * go to an sd_diags with the file and line. Every output is written through the engine's
 * sd_outfile: whole or not at all, and never over what is not a regular file (a folder, a
 * link, a device).
 *
 * PLplot keeps process-wide state, so plots are drawn one at a time (a lock inside); reading
 * results, the sidecar and the report may run in any number of threads.
 */
#ifndef SIMPLE_REPORT_H
#define SIMPLE_REPORT_H

#include "simple.h"

/* ---- results files ---- */

typedef struct sd_results sd_results; /* a results file in memory, read-only once read */

/* What a file holds, known from its columns' names. */
typedef enum {
    SD_RESULTS_HISTORY = 0,      /* a first column (time, usually) and variables: simple run */
    SD_RESULTS_SRS,              /* "frequency [Hz]" then spectra: simple srs */
    SD_RESULTS_TRANSMISSIBILITY, /* "frequency (Hz)", "transmissibility", ...: simple
                                    transmissibility */
    SD_RESULTS_STATS,            /* time, then mean(V) ... p2.5(V) p25(V) p50(V) p75(V)
                                    p97.5(V) ...: simple sensitivity's stats.csv */
    SD_RESULTS_MODES,            /* "kind", frequencies, then a shape column per stock: simple
                                    modes -o */
} sd_results_kind;

/* "history", "srs", "transmissibility", "stats", "modes". */
const char *sd_results_kind_name(sd_results_kind kind);

/* Reads a CSV or TSV file with a header row through the engine's table reader (the separator
 * is the header's: tab, comma or semicolon; lines starting with '#' are skipped; an empty cell
 * reads as NaN; the first column may hold text, as simple modes' "kind" does) and, when
 * FILE.meta is beside it and describes it, that sidecar. SD_OK with *out to free with
 * sd_results_free; SD_EMODEL when the file cannot be read as a table of at least two columns
 * and one row (the reasons at FILE:LINE:COLUMN in d), SD_ENOMEM. A sidecar that does not match
 * the file is ignored with a note in d (sd_sidecar_read). */
int sd_results_read(const char *path, sd_diags *d, sd_results **out);
void sd_results_free(sd_results *r);

const char *sd_results_path(const sd_results *r);
sd_results_kind sd_results_kind_of(const sd_results *r);
long sd_results_rows(const sd_results *r);
int sd_results_columns(const sd_results *r);              /* the first column included */
const char *sd_results_name(const sd_results *r, int c); /* as in the header */
/* The column's units: from the sidecar, else from a "[unit]" or "(unit)" at the end of its
 * name (simple srs, modes); NULL when unknown. */
const char *sd_results_units(const sd_results *r, int c);
const double *sd_results_values(const sd_results *r, int c); /* rows values; NaN when empty */
/* The text of row i's first cell when that column holds text (simple modes), else NULL. */
const char *sd_results_label(const sd_results *r, long row);
/* The column called name in any spelling (case, spaces, underscores), or -1. */
int sd_results_find(const sd_results *r, const char *name);
/* The value a variable kept through the whole run: a column that never changes, or one of
 * the sidecar's unchanging values (constants that --vars left out). 0, or -1 when unknown. */
int sd_results_constant(const sd_results *r, const char *name, double *value);

/* The sidecar that describes the file (the model, the run's settings: sd_sidecar_model,
 * sd_sidecar_notes, ...), NULL without one. */
const sd_sidecar *sd_results_sidecar(const sd_results *r);

/* ---- decimation ---- */

/* The samples to keep of y[0..n-1] so that a plot nbuckets wide loses no peak: the rows are
 * cut into nbuckets runs of equal count, and each run keeps its first and last sample and
 * those where y is smallest and largest (NaN ignored), in row order, each row once. Writes
 * the kept indices to keep (room for 4 * nbuckets) and returns their count; when n <= 4 *
 * nbuckets every row is kept (keep may then be NULL to ask). */
long sd_decimate(const double *y, long n, long nbuckets, long *keep);
/* The same over several series sharing one x (a chart's rows): a row is kept when any
 * series keeps it. keep needs room for (2 + 2 * nseries) * nbuckets. */
long sd_decimate_rows(const double *const *ys, int nseries, long n, long nbuckets, long *keep);

/* ---- plots ---- */

enum { SD_PLOT_LOG_X = 1, SD_PLOT_LOG_Y = 2, SD_PLOT_LOG_DEFAULT = -1 };

typedef struct {
    const char *vars;        /* comma-separated names, an array's name for all its elements
                                (as simple run --vars); NULL: the kind's default */
    const char *x;           /* plot against this column instead of the first (--x) */
    int log;                 /* SD_PLOT_LOG_X | SD_PLOT_LOG_Y bits, or SD_PLOT_LOG_DEFAULT:
                                log-log for spectra and transmissibility, linear otherwise */
    int panels;              /* 1: one panel per variable, stacked */
    const char *title;       /* NULL: the file's name */
    const sd_results *data;  /* measured data drawn over a stats band (--data), or NULL */
    const char *data_column; /* its column (--column) */
    const char *data_label;  /* its legend (--data-label); NULL: "measured: COLUMN" */
    int width, height;       /* pixels of a PNG (SVG, PDF: as many points, 72 dpi); 0: 1200 x 800 */
} sd_plot_options;

void sd_plot_options_default(sd_plot_options *o);

/* Draws r as o says into path, its format from the extension: .png, .svg or .pdf.
 * SD_OK; SD_EMODEL for a bad name, option or extension (messages in d); SD_EIO. */
int sd_plot(const sd_results *r, const sd_plot_options *o, const char *path, sd_diags *d);

/* Told of each file the default set writes, with what it shows. */
typedef void (*sd_plot_written_fn)(void *user, const char *path, const char *what);

/* The default plots of a run's results into folder dir (made when missing), as PNG: for the
 * SIMPLE template the CG and corner accelerations, the points' relative displacements with
 * the excursion envelope, and each active mount's CT force against its deflection with its
 * strokes; for any other results one plot per variable (an array's elements together), the
 * first SD_PLOT_DEFAULT_MAX of them. Returns how many files were written (>= 0) or a negative
 * status with messages in d. */
#define SD_PLOT_DEFAULT_MAX 12
int sd_plot_defaults(const sd_results *r, const char *dir, sd_plot_written_fn written, void *user,
                     sd_diags *d);

/* ---- the report ---- */

typedef struct {
    const char *title;   /* the page's heading; NULL: "SIMPLE report" */
    const char *script;  /* the chart library (dygraph.min.js); NULL: $SIMPLE_DYGRAPHS_JS, else
                            the Debian package's (the build's SIMPLE_DYGRAPHS_DIR) */
    const char *style;   /* its style sheet (dygraph.css); NULL: beside the script */
    int buckets;         /* decimation buckets of a chart (its width in pixels); 0: 1000 */
} sd_report_options;

void sd_report_options_default(sd_report_options *o);

/* One self-contained HTML file of the n results: per file its model, settings and input,
 * a table of peaks with their times, the excursion envelope and bottoming counts (for the
 * template), then interactive charts of the default plots' groups, decimated so that no peak
 * is lost. SD_OK, SD_EMODEL, SD_EIO (the chart library unreadable, say), SD_ENOMEM. */
int sd_report(const sd_results *const *r, int n, const sd_report_options *o, const char *path,
              sd_diags *d);

#endif

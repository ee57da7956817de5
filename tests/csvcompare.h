/* csvcompare.h: reading a reference output (output.tab / output.csv) and comparing a run with
 * it by the rules of the conformance suite (spec/conformance.md in the shared folder): any
 * line ending, tab or comma, blank cell = the value above, rows matched by time, names
 * normalised, the suite tolerance and a strict one. Test-only code: it knows nothing of the
 * engine, so it can be tested on its own (tests/test_csvcompare.c) and fed by any runner. */
#ifndef SIMPLE_CSVCOMPARE_H
#define SIMPLE_CSVCOMPARE_H

#include <stddef.h>

/* An output table. Column 0 is time. */
typedef struct {
    int ncols;      /* columns, time included */
    int nrows;      /* data rows (the header is not one) */
    char **names;   /* ncols header cells as written, quotes removed (malloc'd) */
    double *values; /* nrows * ncols, row-major; NaN where no value was ever given */
    unsigned char *blank; /* nrows * ncols: 1 where the cell was blank (its value is the one
                             above) */
} cc_table;

/* A run to compare, as the caller collected it; nothing here is owned by csvcompare. */
typedef struct {
    int nvars;                /* output variables */
    const char *const *names; /* nvars display names, any spelling */
    int nrows;                /* saved rows */
    const double *times;      /* nrows times, ascending */
    const double *values;     /* nrows * nvars, row-major */
} cc_run;

typedef struct {
    int pass_suite;   /* every compared cell within the suite tolerance */
    int pass_strict;  /* ... and within the strict one */
    int cells;        /* cells compared (skipped ones not counted) */
    char reason[512]; /* one line on the first failure (suite, else strict), "" when none */
} cc_result;

/* Parses buf (len bytes) into *t. Returns 0, or -1 with a one-line reason in err ("line 3:
 * 'abc' is not a number"); on failure *t is empty. The caller frees *t with cc_table_free. */
int cc_table_parse(const char *buf, size_t len, cc_table *t, char *err, size_t errlen);
/* The same from a file; err names the file when it cannot be read. */
int cc_table_read(const char *path, cc_table *t, char *err, size_t errlen);
void cc_table_free(cc_table *t);

/* Writes the comparable form of name into out, which must hold strlen(name) + 1 bytes:
 * lower case, quotes removed, runs of spaces, underscores, tabs, newlines and the escape "\n"
 * made one space, no space at either end nor next to '[' or inside brackets next to ',' or
 * ']'. So "Heat_Loss" and "heat  loss", "A[B1, C2]" and "a[b1,c2]" compare equal. */
void cc_normalise(const char *name, char *out);
/* Nonzero for a (normalised) expected column that is not compared: the time specs and names
 * beginning with '#' or '$'. */
int cc_skip_column(const char *normalised);

/* The two tolerances, expected e against actual a; cells where both are below 3e-6 in
 * magnitude always pass. NaN never passes. */
#define CC_SUITE_TOL 2e-3
#define CC_TINY 3e-6
/* Vensim's :NA:, which it writes as an empty cell: a blank cell is also met by a run's :NA: */
#define CC_VENSIM_NA (-1.298074214633707e33)
int cc_close_suite(double e, double a);
int cc_close_strict(double e, double a);

/* Compares run with expected: every expected column (bar the skipped ones) must be in the run,
 * every expected row must have a run row at the same time, every cell must agree. Returns 0,
 * or -1 when out of memory (then res->reason says so and nothing passes). */
int cc_compare(const cc_table *expected, const cc_run *run, cc_result *res);

#endif

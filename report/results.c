/* results.c: a results file in memory. Reads the CSV or TSV files the subcommands write
 * (numbers, a text first column, empty cells as NaN) through the engine's table reader
 * (sd_csv_read_flags), with the sidecar FILE.meta that simple run leaves beside its results
 * (sd_sidecar_read), and tells what kind of file it is from its columns' names. It does not
 * plot or check the numbers' meaning. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "internal.h"

struct sd_results {
    char *path;       /* the file, for messages and titles */
    sd_results_kind kind;
    sd_csv *t;        /* the table: names, values (NaN for an empty cell), the rows' labels */
    char **units;     /* t->ncols: each column's units, NULL when unknown */
    sd_sidecar *side; /* the sidecar that describes the file, or NULL */
};

const char *sd_results_kind_name(sd_results_kind kind)
{
    static const char *const names[] = {"history", "srs", "transmissibility", "stats", "modes"};
    return (unsigned)kind < sizeof names / sizeof names[0] ? names[kind] : "?";
}

void sd_results_free(sd_results *r)
{
    if (!r)
        return;
    for (int c = 0; r->units && c < r->t->ncols; c++)
        free(r->units[c]);
    free(r->units);
    sd_csv_free(r->t);
    sd_sidecar_free(r->side);
    free(r->path);
    free(r);
}

/* ---- reading the table ---- */

/* The table, through the engine's reader with a text first column and empty cells allowed;
 * and what a plot needs more: a column to plot against the first, and a row. */
static int rs_read_table(sd_results *r, sd_diags *d)
{
    if (!(r->t = sd_csv_read_flags(r->path, SD_CSV_EMPTY | SD_CSV_LABELS, d)))
        return SD_EMODEL;
    if (r->t->ncols < 2) {
        sd_diags_add(d, r->path, r->t->header_line, 0,
                     "one column only: nothing to plot against it");
        return SD_EMODEL;
    }
    if (r->t->nrows == 0) {
        sd_diags_add(d, r->path, r->t->header_line, 0, "no rows of values after the header");
        return SD_EMODEL;
    }
    return SD_OK;
}

/* ---- what kind of file ---- */

static int rs_starts(const char *s, const char *prefix)
{
    return strncmp(s, prefix, strlen(prefix)) == 0;
}

static sd_results_kind rs_kind(const sd_results *r)
{
    char first[PR_NAME], c[PR_NAME];
    sd_canonical_name(r->t->names[0], first, sizeof first);
    int maximax = 0, transmissibility = 0, freq = 0, p50 = 0;
    for (int k = 1; k < r->t->ncols; k++) {
        sd_canonical_name(r->t->names[k], c, sizeof c);
        maximax |= strstr(c, "maximax") != NULL;
        transmissibility |= strcmp(c, "transmissibility") == 0;
        freq |= rs_starts(c, "frequency");
        /* the raw name: the canonical form of "p50(x[e])" drops what follows the ']' */
        const char *raw = r->t->names[k];
        p50 |= rs_starts(raw, "p50(") && raw[strlen(raw) - 1] == ')';
    }
    if (strcmp(first, "kind") == 0 && freq)
        return SD_RESULTS_MODES;
    if (rs_starts(first, "frequency") && maximax)
        return SD_RESULTS_SRS;
    if (rs_starts(first, "frequency") && transmissibility)
        return SD_RESULTS_TRANSMISSIBILITY;
    if (p50)
        return SD_RESULTS_STATS;
    return SD_RESULTS_HISTORY;
}

/* Units written in a column's name, as simple srs ("accel maximax [g] z=0.05") and simple
 * modes and transmissibility ("frequency (Hz)") write them. Element names ("a[x]") are not
 * units, so a history's names are left alone, and a modes file's stock names too. */
static char *rs_units_in_name(const char *name, sd_results_kind kind)
{
    if (kind == SD_RESULTS_HISTORY || kind == SD_RESULTS_STATS)
        return NULL;
    char open = kind == SD_RESULTS_SRS ? '[' : '(', close = kind == SD_RESULTS_SRS ? ']' : ')';
    const char *a = strrchr(name, open), *b = a ? strchr(a, close) : NULL;
    if (!a || !b || b == a + 1)
        return NULL;
    char *u = malloc((size_t)(b - a));
    if (u) {
        memcpy(u, a + 1, (size_t)(b - a - 1));
        u[b - a - 1] = '\0';
    }
    return u;
}

/* ---- the sidecar ---- */

/* The sidecar (sd_sidecar_read), when there is one that describes this file: the columns'
 * units are then its units, and the run's facts and constants are known. */
static int rs_read_sidecar(sd_results *r, sd_diags *d)
{
    int rc = sd_sidecar_read(r->path, (const char *const *)r->t->names, r->t->ncols,
                             r->t->nrows, d, &r->side);
    for (int c = 0; rc == SD_OK && r->side && c < r->t->ncols; c++) {
        const char *u = sd_sidecar_units(r->side, c);
        free(r->units[c]);
        if (!(r->units[c] = u ? strdup(u) : NULL) && u)
            rc = SD_ENOMEM;
    }
    return rc;
}

int sd_results_read(const char *path, sd_diags *d, sd_results **out)
{
    *out = NULL;
    sd_results *r = calloc(1, sizeof *r);
    if (!r || !(r->path = strdup(path))) {
        free(r);
        return SD_ENOMEM;
    }
    int rc = rs_read_table(r, d);
    if (rc == SD_OK) {
        r->kind = rs_kind(r);
        if (!(r->units = calloc((size_t)r->t->ncols, sizeof *r->units)))
            rc = SD_ENOMEM;
        for (int c = 0; rc == SD_OK && c < r->t->ncols; c++)
            r->units[c] = rs_units_in_name(r->t->names[c], r->kind);
    }
    if (rc == SD_OK)
        rc = rs_read_sidecar(r, d);
    if (rc != SD_OK) {
        if (rc == SD_ENOMEM)
            sd_diags_add(d, path, 0, 0, "out of memory reading the file");
        sd_results_free(r);
        return rc;
    }
    *out = r;
    return SD_OK;
}

/* ---- what a reader asks ---- */

const char *sd_results_path(const sd_results *r) { return r->path; }
int pr_header_line(const sd_results *r) { return r->t->header_line; }
sd_results_kind sd_results_kind_of(const sd_results *r) { return r->kind; }
long sd_results_rows(const sd_results *r) { return r->t->nrows; }
int sd_results_columns(const sd_results *r) { return r->t->ncols; }

const char *sd_results_name(const sd_results *r, int c)
{
    return c >= 0 && c < r->t->ncols ? r->t->names[c] : NULL;
}

const char *sd_results_units(const sd_results *r, int c)
{
    return c >= 0 && c < r->t->ncols ? r->units[c] : NULL;
}

const double *sd_results_values(const sd_results *r, int c)
{
    return c >= 0 && c < r->t->ncols ? r->t->cols[c] : NULL;
}

const char *sd_results_label(const sd_results *r, long row)
{
    return r->t->labels && row >= 0 && row < r->t->nrows ? r->t->labels[row] : NULL;
}

int sd_results_find(const sd_results *r, const char *name)
{
    for (int c = 0; c < r->t->ncols; c++)
        if (pr_same_name(r->t->names[c], name))
            return c;
    return -1;
}

int sd_results_constant(const sd_results *r, const char *name, double *value)
{
    int c = sd_results_find(r, name);
    if (c > 0) {
        const double *v = r->t->cols[c];
        for (long i = 1; i < r->t->nrows; i++)
            if (!(v[i] == v[0]))
                return -1;
        *value = v[0];
        return isnan(v[0]) ? -1 : 0;
    }
    return r->side ? sd_sidecar_value(r->side, name, value) : -1;
}

const sd_sidecar *sd_results_sidecar(const sd_results *r) { return r->side; }

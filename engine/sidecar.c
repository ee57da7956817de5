/* sidecar.c: the sidecar FILE.meta beside a results table FILE (simple.h), so that the results
 * stay an ordinary CSV that any program reads while the plots and the report still know the
 * model, the settings and every column's units. Written while a run's rows go by (it keeps the
 * values of the variables that never change), read back against the table it must describe.
 * The format, one record a line, fields separated by tabs (a tab, newline, carriage return or
 * backslash inside a field is written \t, \n, \r, \\), lines starting with '#' ignored:
 *
 *     simple-meta  1                      the format and its version: always first
 *     rows         N                      data rows of FILE (a stale sidecar is told by it)
 *     model        PATH                   the model as simple run was given it
 *     name         NAME                   its <header><name>, when it has one
 *     note         KEY  VALUE             a setting: method, start, stop, dt, saveper, set,
 *                                         gf, mount, seed, in the order given
 *     column       NAME  UNITS            each column of FILE in order, the first included
 *     value        NAME  VALUE  UNITS     a variable not in FILE that kept VALUE all run
 *
 * A reader skips records it does not know, so later versions may add some. What the columns
 * mean is the caller's; this file neither reads nor writes the table itself.
 */
#include "simple.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

/* A sidecar, written or read: the run's variables, those in the file as its columns. A read
 * sidecar has the file's columns, then the values, as its variables. */
struct sd_sidecar {
    char *model, *name;        /* the model file, its header name (or NULL) */
    sd_sidecar_note *notes;    /* the settings, owned */
    int nnotes, cap_notes;
    int nvars, cap_vars;       /* variables in each row */
    char **names, **units;     /* nvars each; units[i] may be NULL */
    double *first_row;         /* nvars: the values of the first row */
    unsigned char *varies;     /* nvars: 1 once a row differed from the first */
    unsigned char *in_file;    /* nvars: 1 when the variable is a column */
    int *cols;                 /* the variables that are columns of the file, in order */
    int ncols, cap_cols;
    char *first, *first_units; /* the file's first column */
    long rows;                 /* rows seen, or as the sidecar says */
};

static char *sc_dup(const char *s) { return s ? strdup(s) : NULL; }

sd_sidecar *sd_sidecar_new(const char *model, const char *name)
{
    sd_sidecar *s = calloc(1, sizeof *s);
    if (!s)
        return NULL;
    s->model = sc_dup(model);
    s->name = sc_dup(name);
    if (!s->model || (name && !s->name)) {
        sd_sidecar_free(s);
        return NULL;
    }
    return s;
}

void sd_sidecar_free(sd_sidecar *s)
{
    if (!s)
        return;
    for (int i = 0; i < s->nnotes; i++) {
        free((char *)s->notes[i].key);
        free((char *)s->notes[i].value);
    }
    free(s->notes);
    for (int i = 0; i < s->nvars; i++) {
        free(s->names[i]);
        free(s->units[i]);
    }
    free(s->names);
    free(s->units);
    free(s->first_row);
    free(s->varies);
    free(s->in_file);
    free(s->cols);
    free(s->first);
    free(s->first_units);
    free(s->model);
    free(s->name);
    free(s);
}

int sd_sidecar_add_note(sd_sidecar *s, const char *key, const char *value)
{
    if (SD_GROW(s->notes, s->cap_notes, s->nnotes + 1) != 0)
        return SD_ENOMEM;
    sd_sidecar_note *n = &s->notes[s->nnotes];
    n->key = strdup(key);
    n->value = strdup(value);
    if (!n->key || !n->value) {
        free((char *)n->key);
        free((char *)n->value);
        return SD_ENOMEM;
    }
    s->nnotes++;
    return SD_OK;
}

/* One more variable (copied), its first value v, in the file or not. SD_OK or SD_ENOMEM. */
static int sc_add_var(sd_sidecar *s, const char *name, const char *units, double v, int in_file)
{
    int cap = s->cap_vars;
    if (SD_GROW(s->names, cap, s->nvars + 1) != 0)
        return SD_ENOMEM;
    cap = s->cap_vars;
    if (SD_GROW(s->units, cap, s->nvars + 1) != 0)
        return SD_ENOMEM;
    cap = s->cap_vars;
    if (SD_GROW(s->first_row, cap, s->nvars + 1) != 0)
        return SD_ENOMEM;
    cap = s->cap_vars;
    if (SD_GROW(s->varies, cap, s->nvars + 1) != 0)
        return SD_ENOMEM;
    cap = s->cap_vars;
    if (SD_GROW(s->in_file, cap, s->nvars + 1) != 0)
        return SD_ENOMEM;
    s->cap_vars = cap;
    int i = s->nvars;
    s->names[i] = strdup(name);
    s->units[i] = units && *units ? strdup(units) : NULL;
    if (!s->names[i] || (units && *units && !s->units[i])) {
        free(s->names[i]);
        free(s->units[i]);
        return SD_ENOMEM;
    }
    s->first_row[i] = v;
    s->varies[i] = 0;
    s->in_file[i] = (unsigned char)in_file;
    s->nvars++;
    return SD_OK;
}

/* Variable i becomes the file's next column. SD_OK or SD_ENOMEM. */
static int sc_add_col(sd_sidecar *s, int i)
{
    if (SD_GROW(s->cols, s->cap_cols, s->ncols + 1) != 0)
        return SD_ENOMEM;
    s->cols[s->ncols++] = i;
    s->in_file[i] = 1;
    return SD_OK;
}

int sd_sidecar_variables(sd_sidecar *s, int nvars, const char *const *names,
                         const char *const *units, const int *cols, int ncols,
                         const char *first, const char *first_units)
{
    free(s->first);
    free(s->first_units);
    s->first = sc_dup(first);
    s->first_units = sc_dup(first_units);
    if (!s->first || (first_units && !s->first_units))
        return SD_ENOMEM;
    for (int i = 0; i < nvars; i++)
        if (sc_add_var(s, names[i], units ? units[i] : NULL, 0, 0) != SD_OK)
            return SD_ENOMEM;
    for (int k = 0; k < ncols; k++)
        if (cols[k] >= 0 && cols[k] < nvars && sc_add_col(s, cols[k]) != SD_OK)
            return SD_ENOMEM;
    return SD_OK;
}

void sd_sidecar_row(sd_sidecar *s, const double *values)
{
    if (s->rows++ == 0) {
        memcpy(s->first_row, values, (size_t)s->nvars * sizeof *values);
        return;
    }
    for (int i = 0; i < s->nvars; i++)
        s->varies[i] |= !(values[i] == s->first_row[i]);
}

char *sd_sidecar_path(const char *results_path)
{
    size_t n = strlen(results_path);
    char *p = malloc(n + 6);
    if (p) {
        memcpy(p, results_path, n);
        memcpy(p + n, ".meta", 6);
    }
    return p;
}

/* ---- writing ---- */

/* A field, escaped so that it holds no tab or line break. */
static void sc_put(FILE *f, const char *s)
{
    for (; s && *s; s++) {
        const char *e = *s == '\t' ? "\\t" : *s == '\n' ? "\\n" : *s == '\r' ? "\\r"
                      : *s == '\\' ? "\\\\" : NULL;
        if (e)
            fputs(e, f);
        else
            fputc(*s, f);
    }
}

/* A record of one to three fields. */
static void sc_record(FILE *f, const char *key, const char *a, const char *b, const char *c)
{
    fputs(key, f);
    const char *fields[3] = {a, b, c};
    for (int k = 0; k < 3 && fields[k]; k++) {
        fputc('\t', f);
        sc_put(f, fields[k]);
    }
    fputc('\n', f);
}

int sd_sidecar_write(const sd_sidecar *s, const char *results_path, sd_diags *d)
{
    char *path = sd_sidecar_path(results_path);
    if (!path)
        return SD_ENOMEM;
    sd_outfile *o = sd_outfile_open(path, d);
    free(path);
    if (!o)
        return SD_EIO;
    FILE *f = sd_outfile_stream(o);
    const char *base = strrchr(results_path, '/');
    fputs("# simple run: the model, settings and units behind ", f);
    sc_put(f, base ? base + 1 : results_path);
    fputs(" (for simple plot and simple report)\n", f);
    fprintf(f, "simple-meta\t1\nrows\t%ld\n", s->rows);
    sc_record(f, "model", s->model, NULL, NULL);
    if (s->name)
        sc_record(f, "name", s->name, NULL, NULL);
    for (int i = 0; i < s->nnotes; i++)
        sc_record(f, "note", s->notes[i].key, s->notes[i].value, NULL);
    sc_record(f, "column", s->first ? s->first : "", s->first_units ? s->first_units : "",
              NULL);
    for (int k = 0; k < s->ncols; k++) {
        int i = s->cols[k];
        sc_record(f, "column", s->names[i], s->units[i] ? s->units[i] : "", NULL);
    }
    char num[40];
    for (int i = 0; s->rows > 0 && i < s->nvars; i++) {
        if (s->in_file[i] || s->varies[i] || isnan(s->first_row[i]))
            continue;
        sd_format_double(num, sizeof num, s->first_row[i]);
        sc_record(f, "value", s->names[i], num, s->units[i] ? s->units[i] : "");
    }
    return sd_outfile_close(o, 1, d);
}

/* ---- reading ---- */

/* Undoes sc_put's escapes in place. */
static void sc_unescape(char *s)
{
    char *w = s;
    for (char *p = s; *p; p++) {
        if (*p == '\\' && p[1]) {
            p++;
            *w++ = *p == 't' ? '\t' : *p == 'n' ? '\n' : *p == 'r' ? '\r' : *p;
        } else {
            *w++ = *p;
        }
    }
    *w = '\0';
}

/* Cuts a line into its tab-separated fields, unescaped; returns the count (<= max). */
static int sc_fields(char *line, char **f, int max)
{
    int n = 0;
    for (char *p = line; n < max;) {
        f[n++] = p;
        char *t = strchr(p, '\t');
        if (!t)
            break;
        *t = '\0';
        p = t + 1;
    }
    for (int i = 0; i < n; i++)
        sc_unescape(f[i]);
    return n;
}

/* Reads the records of text into s, checking them against the table's columns and rows. NULL
 * when they describe it, else why not, with *line the record that says so; SD_ENOMEM in *rc. */
static const char *sc_parse(sd_sidecar *s, char *text, const char *const *columns, int ncolumns,
                            long rows, int *line, int *rc)
{
    int lineno = 0, version = 0, rows_line = 0;
    long said_rows = -1;
    *rc = SD_OK;
    for (char *at = text, *next; *at && *rc == SD_OK; at = next) {
        next = at + strcspn(at, "\r\n");
        if (*next == '\r' && next[1] == '\n')
            *next++ = '\0';
        if (*next)
            *next++ = '\0';
        *line = ++lineno;
        if (!*at || at[0] == '#')
            continue;
        char *f[5];
        int n = sc_fields(at, f, 5);
        if (!version) {
            if (n < 2 || strcmp(f[0], "simple-meta") != 0 || strcmp(f[1], "1") != 0)
                return "not a sidecar of simple run (its first line is not 'simple-meta 1')";
            version = 1;
        } else if (strcmp(f[0], "rows") == 0 && n == 2) {
            said_rows = strtol(f[1], NULL, 10);
            rows_line = lineno;
        } else if ((strcmp(f[0], "model") == 0 || strcmp(f[0], "name") == 0) && n == 2) {
            char **slot = f[0][0] == 'm' ? &s->model : &s->name;
            free(*slot);
            if (!(*slot = strdup(f[1])))
                *rc = SD_ENOMEM;
        } else if (strcmp(f[0], "note") == 0 && n == 3) {
            *rc = sd_sidecar_add_note(s, f[1], f[2]);
        } else if (strcmp(f[0], "column") == 0 && n >= 2) {
            int k = s->ncols + (s->first != NULL); /* the column of the file this one is */
            if (k >= ncolumns || strcmp(f[1], columns[k]) != 0)
                return "its columns are not the file's";
            const char *units = n >= 3 && *f[2] ? f[2] : NULL;
            if (k == 0) {
                s->first = strdup(f[1]);
                s->first_units = sc_dup(units);
                if (!s->first || (units && !s->first_units))
                    *rc = SD_ENOMEM;
            } else if ((*rc = sc_add_var(s, f[1], units, NAN, 1)) == SD_OK) {
                *rc = sc_add_col(s, s->nvars - 1);
            }
        } else if (strcmp(f[0], "value") == 0 && n >= 3) {
            char *end;
            double v = strtod(f[2], &end);
            if (end == f[2] || *end || !isfinite(v))
                return "a value that is not a number";
            *rc = sc_add_var(s, f[1], n >= 4 ? f[3] : NULL, v, 0);
        }
        /* other records: from a later version, skipped */
    }
    if (*rc != SD_OK)
        return NULL;
    if (!version || s->ncols + (s->first != NULL) != ncolumns)
        return "its columns are not the file's";
    if (said_rows != rows) {
        *line = rows_line;
        return "its row count is not the file's (a sidecar of an earlier run?)";
    }
    s->rows = rows;
    if (!s->model && !(s->model = strdup("?")))
        *rc = SD_ENOMEM;
    return NULL;
}

int sd_sidecar_read(const char *results_path, const char *const *columns, int ncolumns,
                    long rows, sd_diags *d, sd_sidecar **out)
{
    *out = NULL;
    char *path = sd_sidecar_path(results_path);
    struct stat st;
    if (!path)
        return SD_ENOMEM;
    if (stat(path, &st) != 0) { /* none: the table is read without */
        free(path);
        return SD_OK;
    }
    /* one that cannot be read is ignored, as one that does not describe the table */
    sd_diags *why = sd_diags_new();
    char *text = NULL;
    size_t len;
    int rc = why ? sd_read_file(path, &text, &len, why) : SD_ENOMEM;
    if (rc != SD_OK && rc != SD_ENOMEM) {
        const char *m = sd_diags_message(why, 0), *e = m ? strstr(m, ": error: ") : NULL;
        sd_diags_note(d, path, 0, 0, "%s: ignored", e ? e + 9 : "cannot be read");
        rc = SD_OK;
    }
    sd_diags_free(why);
    sd_sidecar *s = text ? calloc(1, sizeof *s) : NULL;
    if (text && !s)
        rc = SD_ENOMEM;
    if (s) {
        int line = 0;
        const char *wrong = sc_parse(s, text, columns, ncolumns, rows, &line, &rc);
        if (rc == SD_OK && wrong) {
            sd_diags_note(d, path, line, 0, "does not describe %s (%s): ignored", results_path,
                          wrong);
            sd_sidecar_free(s);
            s = NULL;
        }
    }
    free(text);
    free(path);
    if (rc != SD_OK) {
        sd_sidecar_free(s);
        return rc;
    }
    *out = s;
    return SD_OK;
}

/* ---- what a reader asks ---- */

const char *sd_sidecar_model(const sd_sidecar *s) { return s->model; }
const char *sd_sidecar_name(const sd_sidecar *s) { return s->name; }

const sd_sidecar_note *sd_sidecar_notes(const sd_sidecar *s, int *n)
{
    *n = s->nnotes;
    return s->notes;
}

const char *sd_sidecar_units(const sd_sidecar *s, int column)
{
    if (column == 0)
        return s->first_units;
    return column > 0 && column <= s->ncols ? s->units[s->cols[column - 1]] : NULL;
}

int sd_sidecar_value(const sd_sidecar *s, const char *name, double *value)
{
    char want[512], have[512];
    sd_canonical_name(name, want, sizeof want);
    for (int i = 0; s->rows > 0 && i < s->nvars; i++)
        if (!s->in_file[i] && !s->varies[i] && !isnan(s->first_row[i]) &&
            strcmp(sd_canonical_name(s->names[i], have, sizeof have), want) == 0) {
            *value = s->first_row[i];
            return 0;
        }
    return -1;
}

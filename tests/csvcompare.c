/* csvcompare.c: reference output tables and their comparison with a run (see csvcompare.h).
 * The reader is deliberately lenient about layout (line endings, separators, quotes, ragged
 * rows) and strict about content: a cell that is neither blank nor a number is an error, so a
 * damaged reference file is reported instead of compared as zeros. */
#include "csvcompare.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* An expected time matches the nearest run time within this, relative to max(1, |t|): the
 * engine accumulates t += dt, and Vensim prints times to 6 significant digits (10.03125 is
 * written 10.0312, off by 5e-6 relative). */
#define CC_TIME_TOL 1e-5

/* A cursor over the lines of a buffer, whatever their endings. */
typedef struct {
    const char *p;   /* next unread byte */
    const char *end; /* one past the buffer */
    int lineno;      /* number of the line last returned, from 1 */
} cc_lines;

/* Returns the next line as [*start, *stop) without its ending, or 0 at the end. CRLF counts
 * as one ending, so a CRLF file and a CR-only file number their lines alike. */
static int cc_next_line(cc_lines *l, const char **start, const char **stop)
{
    if (l->p >= l->end)
        return 0;
    const char *s = l->p;
    while (l->p < l->end && *l->p != '\r' && *l->p != '\n')
        l->p++;
    *start = s;
    *stop = l->p;
    if (l->p < l->end && *l->p == '\r') {
        l->p++;
        if (l->p < l->end && *l->p == '\n')
            l->p++;
    } else if (l->p < l->end) {
        l->p++;
    }
    l->lineno++;
    return 1;
}

/* One cell of a line: [start, stop) with surrounding spaces trimmed, quotes not yet removed. */
typedef struct {
    const char *start; /* first byte of the cell */
    const char *stop;  /* one past its last byte */
} cc_cell;

/* Splits [s, e) at sep, not inside double quotes. Returns the number of cells, which may be
 * more than max (only the first max are stored). */
static int cc_split(const char *s, const char *e, char sep, cc_cell *cells, int max)
{
    int n = 0, quoted = 0;
    const char *cs = s;
    for (const char *p = s;; p++) {
        if (p < e && *p == '"')
            quoted = !quoted;
        if (p == e || (*p == sep && !quoted)) {
            const char *a = cs, *b = p;
            while (a < b && (*a == ' ' || *a == '\t'))
                a++;
            while (b > a && (b[-1] == ' ' || b[-1] == '\t'))
                b--;
            if (n < max) {
                cells[n].start = a;
                cells[n].stop = b;
            }
            n++;
            if (p == e)
                break;
            cs = p + 1;
        }
    }
    return n;
}

/* A malloc'd copy of a header cell with its quotes removed ("" inside quotes is one "). */
static char *cc_unquote(cc_cell c)
{
    char *out = malloc((size_t)(c.stop - c.start) + 1);
    if (!out)
        return NULL;
    size_t n = 0;
    for (const char *p = c.start; p < c.stop; p++) {
        if (*p == '"') {
            if (p + 1 < c.stop && p[1] == '"')
                out[n++] = *++p;
            continue;
        }
        out[n++] = *p;
    }
    out[n] = '\0';
    return out;
}

/* Reads a number filling the whole cell. Returns 0, or -1 when the cell is not one. */
static int cc_number(cc_cell c, double *out)
{
    if (c.stop - c.start >= 2 && *c.start == '"' && c.stop[-1] == '"') {
        c.start++;
        c.stop--;
    }
    char tmp[64];
    size_t len = (size_t)(c.stop - c.start);
    if (len >= sizeof tmp)
        return -1;
    memcpy(tmp, c.start, len);
    tmp[len] = '\0';
    char *end;
    double v = strtod(tmp, &end);
    if (end == tmp || *end != '\0')
        return -1;
    *out = v;
    return 0;
}

void cc_table_free(cc_table *t)
{
    if (!t)
        return;
    for (int i = 0; i < t->ncols; i++)
        free(t->names[i]);
    free(t->names);
    free(t->values);
    free(t->blank);
    memset(t, 0, sizeof *t);
}

/* Counts the cells of a line, to size the cell array before splitting it. */
static int cc_count_cells(const char *s, const char *e, char sep)
{
    return cc_split(s, e, sep, NULL, 0);
}

int cc_table_parse(const char *buf, size_t len, cc_table *t, char *err, size_t errlen)
{
    memset(t, 0, sizeof *t);
    cc_lines l = {buf, buf + len, 0};
    const char *s, *e;
    do {
        if (!cc_next_line(&l, &s, &e)) {
            snprintf(err, errlen, "no header line");
            return -1;
        }
    } while (s == e);

    char sep = memchr(s, '\t', (size_t)(e - s)) ? '\t' : ',';
    int ncols = cc_count_cells(s, e, sep);
    cc_cell *cells = malloc((size_t)ncols * sizeof *cells);
    t->names = calloc((size_t)ncols, sizeof *t->names);
    if (!cells || !t->names)
        goto nomem;
    t->ncols = ncols;
    cc_split(s, e, sep, cells, ncols);
    for (int i = 0; i < ncols; i++)
        if (!(t->names[i] = cc_unquote(cells[i])))
            goto nomem;

    size_t cap = 0;
    int maxcells = ncols;
    while (cc_next_line(&l, &s, &e)) {
        int n = cc_count_cells(s, e, sep);
        if (n > maxcells) {
            cc_cell *more = realloc(cells, (size_t)n * sizeof *more);
            if (!more)
                goto nomem;
            cells = more;
            maxcells = n;
        }
        cc_split(s, e, sep, cells, n);
        int blank = 1, extra = 0;
        for (int i = 0; i < n; i++)
            if (cells[i].start != cells[i].stop) {
                blank = 0;
                extra += i >= ncols;
            }
        if (blank)
            continue; /* an empty line, or one of separators only */
        if (extra) {
            /* Trailing empty cells are harmless; a value without a column is not. */
            snprintf(err, errlen, "line %d: %d cells, the header has %d", l.lineno, n, ncols);
            goto fail;
        }
        if ((size_t)(t->nrows + 1) * (size_t)ncols > cap) {
            size_t ncap = cap ? cap * 2 : (size_t)ncols * 64;
            double *v = realloc(t->values, ncap * sizeof *v);
            if (!v)
                goto nomem;
            t->values = v;
            unsigned char *b = realloc(t->blank, ncap);
            if (!b)
                goto nomem;
            t->blank = b;
            cap = ncap;
        }
        double *row = t->values + (size_t)t->nrows * (size_t)ncols;
        const double *above = t->nrows ? row - ncols : NULL;
        for (int i = 0; i < ncols; i++) {
            if (i >= n || cells[i].start == cells[i].stop) {
                if (i == 0) {
                    snprintf(err, errlen, "line %d: no time", l.lineno);
                    goto fail;
                }
                /* Vensim writes a constant once: blank means the value above (or :NA:) */
                row[i] = above ? above[i] : NAN;
                t->blank[(size_t)t->nrows * (size_t)ncols + (size_t)i] = 1;
                continue;
            }
            t->blank[(size_t)t->nrows * (size_t)ncols + (size_t)i] = 0;
            if (cc_number(cells[i], &row[i]) != 0) {
                snprintf(err, errlen, "line %d, column '%s': '%.*s' is not a number", l.lineno,
                         t->names[i], (int)(cells[i].stop - cells[i].start), cells[i].start);
                goto fail;
            }
        }
        t->nrows++;
    }
    free(cells);
    return 0;

nomem:
    snprintf(err, errlen, "out of memory");
fail:
    free(cells);
    cc_table_free(t);
    return -1;
}

int cc_table_read(const char *path, cc_table *t, char *err, size_t errlen)
{
    memset(t, 0, sizeof *t);
    FILE *f = fopen(path, "rb");
    if (!f) {
        snprintf(err, errlen, "%s: %s", path, strerror(errno));
        return -1;
    }
    size_t len = 0, cap = 1 << 16;
    char *buf = malloc(cap);
    size_t got;
    while (buf && (got = fread(buf + len, 1, cap - len, f)) > 0) {
        len += got;
        if (len == cap) {
            char *nb = realloc(buf, cap * 2);
            if (!nb) {
                free(buf);
                buf = NULL;
                break;
            }
            buf = nb;
            cap *= 2;
        }
    }
    int bad = ferror(f);
    fclose(f);
    if (!buf || bad) {
        snprintf(err, errlen, "%s: %s", path, buf ? "read error" : "out of memory");
        free(buf);
        return -1;
    }
    char inner[400];
    int rc = cc_table_parse(buf, len, t, inner, sizeof inner);
    free(buf);
    if (rc != 0)
        snprintf(err, errlen, "%s: %s", path, inner);
    return rc;
}

void cc_normalise(const char *name, char *out)
{
    size_t n = 0;
    int depth = 0, space = 0;
    for (const char *p = name; *p; p++) {
        char c = *p;
        if (c == '"')
            continue;
        if (c == '\\' && p[1] == 'n') {
            p++;
            space = 1;
            continue;
        }
        if (c == ' ' || c == '_' || c == '\t' || c == '\n' || c == '\r') {
            space = 1;
            continue;
        }
        if (space && n > 0) {
            char last = out[n - 1];
            int tight = c == '[' || last == '[' ||
                        (depth > 0 && (c == ',' || c == ']' || last == ','));
            if (!tight)
                out[n++] = ' ';
        }
        space = 0;
        if (c == '[')
            depth++;
        else if (c == ']' && depth > 0)
            depth--;
        /* ASCII only: the locale must not decide whether two names are equal. */
        out[n++] = (c >= 'A' && c <= 'Z') ? (char)(c - 'A' + 'a') : c;
    }
    out[n] = '\0';
}

int cc_skip_column(const char *normalised)
{
    static const char *const specs[] = {"saveper", "initial time", "final time", "time step"};
    if (normalised[0] == '\0' || normalised[0] == '#' || normalised[0] == '$')
        return 1;
    for (size_t i = 0; i < sizeof specs / sizeof specs[0]; i++)
        if (strcmp(normalised, specs[i]) == 0)
            return 1;
    return 0;
}

int cc_close_suite(double e, double a)
{
    if (e == a || (fabs(e) < CC_TINY && fabs(a) < CC_TINY))
        return 1;
    return fabs(e - a) <= CC_SUITE_TOL;
}

int cc_close_strict(double e, double a)
{
    if (e == a || (fabs(e) < CC_TINY && fabs(a) < CC_TINY))
        return 1;
    return fabs(e - a) <= 1e-5 + 1e-5 * fabs(a);
}

/* Normalised copies of the run's names, all in one block: names[i] points into it. */
static char **cc_normalise_all(const char *const *names, int n)
{
    size_t total = 0;
    for (int i = 0; i < n; i++)
        total += strlen(names[i] ? names[i] : "") + 1;
    char **out = malloc((size_t)n * sizeof *out + total + 1);
    if (!out)
        return NULL;
    char *text = (char *)(out + n);
    for (int i = 0; i < n; i++) {
        out[i] = text;
        cc_normalise(names[i] ? names[i] : "", text);
        text += strlen(text) + 1;
    }
    return out;
}

/* Index of the run row nearest to time te within the tolerance, or -1. Rows are ascending,
 * so *j, the first row not before the window, only moves forward while te does. */
static int cc_find_row(const cc_run *run, double te, int *j)
{
    double tol = CC_TIME_TOL * (fabs(te) > 1 ? fabs(te) : 1);
    if (*j < run->nrows && run->times[*j] > te + tol)
        *j = 0; /* te lies before the cursor: search again from the start */
    while (*j < run->nrows && run->times[*j] < te - tol)
        (*j)++;
    int best = -1;
    for (int k = *j; k < run->nrows && run->times[k] <= te + tol; k++)
        if (best < 0 || fabs(run->times[k] - te) < fabs(run->times[best] - te))
            best = k;
    return best;
}

int cc_compare(const cc_table *x, const cc_run *run, cc_result *res)
{
    memset(res, 0, sizeof *res);
    int *map = malloc((size_t)(x->ncols ? x->ncols : 1) * sizeof *map);
    char *failed = calloc((size_t)(x->ncols ? x->ncols : 1), 1);
    char **rnames = cc_normalise_all(run->names, run->nvars);
    size_t longest = 0;
    for (int c = 0; c < x->ncols; c++)
        if (strlen(x->names[c]) > longest)
            longest = strlen(x->names[c]);
    char *norm = malloc(longest + 1);
    int rc = 0;
    if (!map || !failed || !rnames || !norm) {
        snprintf(res->reason, sizeof res->reason, "out of memory");
        rc = -1;
        goto done;
    }

    /* Columns: each compared expected column must exist in the run under some spelling. */
    int missing = 0, first_missing = -1, compared = 0;
    for (int c = 1; c < x->ncols; c++) {
        cc_normalise(x->names[c], norm);
        map[c] = -1;
        if (cc_skip_column(norm)) {
            map[c] = -2;
            continue;
        }
        compared++;
        for (int i = 0; i < run->nvars; i++)
            if (strcmp(rnames[i], norm) == 0) {
                map[c] = i;
                break;
            }
        if (map[c] == -1 && missing++ == 0)
            first_missing = c;
    }
    if (missing) {
        if (missing == 1)
            snprintf(res->reason, sizeof res->reason, "no column '%s' in the run",
                     x->names[first_missing]);
        else
            snprintf(res->reason, sizeof res->reason,
                     "no column '%s' in the run (%d of %d columns missing)",
                     x->names[first_missing], missing, compared);
        goto done;
    }
    if (x->nrows == 0) {
        snprintf(res->reason, sizeof res->reason, "the expected output has no rows");
        goto done;
    }
    if (run->nrows == 0) {
        snprintf(res->reason, sizeof res->reason, "the run saved no rows");
        goto done;
    }

    int suite_ok = 1, strict_ok = 1, nfailed = 0, j = 0;
    char strict_reason[sizeof res->reason] = "";
    for (int r = 0; r < x->nrows; r++) {
        const double *erow = x->values + (size_t)r * (size_t)x->ncols;
        int k = cc_find_row(run, erow[0], &j);
        if (k < 0) {
            snprintf(res->reason, sizeof res->reason,
                     "no run row at time %g (the run saved %d rows, time %g to %g)", erow[0],
                     run->nrows, run->times[0], run->times[run->nrows - 1]);
            goto done;
        }
        const double *arow = run->values + (size_t)k * (size_t)run->nvars;
        for (int c = 1; c < x->ncols; c++) {
            if (map[c] < 0)
                continue;
            double e = erow[c], a = arow[map[c]];
            if (x->blank[(size_t)r * (size_t)x->ncols + (size_t)c] && a == CC_VENSIM_NA)
                continue; /* Vensim writes :NA: as an empty cell */
            if (isnan(e))
                continue;
            if (fabs(e) < CC_TINY && fabs(a) < CC_TINY)
                continue;
            res->cells++;
            if (!cc_close_suite(e, a)) {
                if (suite_ok)
                    snprintf(res->reason, sizeof res->reason,
                             "'%s' at time %g: expected %.10g, got %.10g", x->names[c], erow[0],
                             e, a);
                suite_ok = 0;
                if (!failed[c]++)
                    nfailed++;
            }
            if (!cc_close_strict(e, a) && strict_ok) {
                strict_ok = 0;
                snprintf(strict_reason, sizeof strict_reason,
                         "strict: '%s' at time %g: expected %.10g, got %.10g", x->names[c],
                         erow[0], e, a);
            }
        }
    }
    if (!suite_ok) {
        size_t used = strlen(res->reason);
        snprintf(res->reason + used, sizeof res->reason - used, " (%d of %d columns differ)",
                 nfailed, compared);
    } else if (!strict_ok) {
        memcpy(res->reason, strict_reason, sizeof strict_reason);
    }
    res->pass_suite = suite_ok;
    res->pass_strict = suite_ok && strict_ok;

done:
    free(map);
    free(failed);
    free(rnames);
    free(norm);
    return rc;
}

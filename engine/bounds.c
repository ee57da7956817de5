/* bounds.c: search bounds as Vensim writes them in its optimization control files (.voc):
 * one searched constant per line, "MIN <= NAME <= MAX" or "MIN <= NAME = INITIAL <= MAX", a
 * bound a number or a model constant's name, optionally "| ..." after it (Vensim's tolerance,
 * kept as text). Lines starting with ':' are Vensim's options, kept as written; comments in
 * braces are skipped, also across lines. The design tool reads its --bounds files here and
 * calibration will read the parameter lines of a .voc file here too: what a bound means is the
 * caller's. Every bad line is reported at FILE:LINE:COLUMN.
 */
#include "simple.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

static int bd_blank(int c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; }

/* s[from, to) without its blanks at either end, malloc'd; NULL when out of memory. */
static char *bd_trim(const char *s, size_t from, size_t to)
{
    while (from < to && bd_blank((unsigned char)s[from]))
        from++;
    while (to > from && bd_blank((unsigned char)s[to - 1]))
        to--;
    char *t = malloc(to - from + 1);
    if (t) {
        memcpy(t, s + from, to - from);
        t[to - from] = '\0';
    }
    return t;
}

/* The first offset at or after from where s has `what` outside quotes and brackets, before
 * `end`; -1 when there is none. */
static long bd_find(const char *s, size_t from, size_t end, const char *what)
{
    size_t n = strlen(what);
    int depth = 0, quoted = 0;
    for (size_t i = from; i + n <= end; i++) {
        char c = s[i];
        if (c == '"')
            quoted = !quoted;
        if (quoted)
            continue;
        depth += (c == '[') - (c == ']');
        if (depth == 0 && strncmp(s + i, what, n) == 0)
            return (long)i;
    }
    return -1;
}

/* s as a whole number (blanks around it allowed): 0, or -1. */
static int bd_number(const char *s, double *x)
{
    char *end;
    errno = 0;
    double v = strtod(s, &end);
    if (end == s || errno == ERANGE || !isfinite(v))
        return -1;
    while (bd_blank((unsigned char)*end))
        end++;
    if (*end)
        return -1;
    *x = v;
    return 0;
}

/* A bound's text: a number into *x, or a constant's name into *name (NaN in *x). 0, or -1
 * when it is empty. */
static int bd_value(char *text, double *x, char **name)
{
    *name = NULL;
    if (!*text)
        return -1;
    if (bd_number(text, x) == 0)
        return 0;
    *x = NAN;
    *name = text;
    return 0;
}

/* The 1-based column of offset i of a line. */
static int bd_col(size_t i) { return (int)i + 1; }

void sd_bound_clear(sd_bound *b)
{
    if (!b)
        return;
    free(b->name);
    free(b->min_name);
    free(b->max_name);
    free(b->tolerance);
    memset(b, 0, sizeof *b);
}

int sd_bound_parse(const char *text, const char *file, int line, sd_bound *out, sd_diags *d)
{
    memset(out, 0, sizeof *out);
    out->line = line;
    out->initial = NAN;
    size_t len = strlen(text), end = len;
    long bar = bd_find(text, 0, len, "|");
    if (bar >= 0)
        end = (size_t)bar;
    long p1 = bd_find(text, 0, end, "<=");
    long p2 = p1 >= 0 ? bd_find(text, (size_t)p1 + 2, end, "<=") : -1;
    if (p1 < 0 || p2 < 0) {
        size_t at = p1 < 0 ? 0 : end;
        while (at < end && bd_blank((unsigned char)text[at]))
            at++;
        sd_diags_add(d, file, line, bd_col(at), "expected 'MIN <= NAME <= MAX'%s",
                     p1 < 0 ? "" : ": no second '<='");
        return SD_EMODEL;
    }
    long p3 = bd_find(text, (size_t)p2 + 2, end, "<=");
    if (p3 >= 0) {
        sd_diags_add(d, file, line, bd_col((size_t)p3), "a third '<=': one constant a line");
        return SD_EMODEL;
    }
    long eq = bd_find(text, (size_t)p1 + 2, (size_t)p2, "=");
    char *lo = bd_trim(text, 0, (size_t)p1);
    char *hi = bd_trim(text, (size_t)p2 + 2, end);
    out->name = bd_trim(text, (size_t)p1 + 2, eq >= 0 ? (size_t)eq : (size_t)p2);
    char *init = eq >= 0 ? bd_trim(text, (size_t)eq + 1, (size_t)p2) : NULL;
    if (bar >= 0)
        out->tolerance = bd_trim(text, (size_t)bar + 1, len);
    int rc = SD_OK;
    if (!lo || !hi || !out->name || (eq >= 0 && !init) || (bar >= 0 && !out->tolerance)) {
        sd_diags_add(d, file, line, 0, "out of memory");
        rc = SD_ENOMEM;
        goto done;
    }
    char *lo_name, *hi_name;
    if (bd_value(lo, &out->min, &lo_name) != 0) {
        sd_diags_add(d, file, line, 1, "no lower bound before '<='");
        rc = SD_EMODEL;
    }
    if (!*out->name) {
        sd_diags_add(d, file, line, bd_col((size_t)p1 + 2), "no constant's name between the "
                                                            "'<='s");
        rc = SD_EMODEL;
    }
    if (bd_value(hi, &out->max, &hi_name) != 0) {
        sd_diags_add(d, file, line, bd_col(end), "no upper bound after '<='");
        rc = SD_EMODEL;
    }
    if (init && bd_number(init, &out->initial) != 0) {
        sd_diags_add(d, file, line, bd_col((size_t)eq + 1),
                     "in '%s': the starting value '%s' is not a number", out->name, init);
        rc = SD_EMODEL;
    }
    if (rc != SD_OK)
        goto done;
    if (lo_name && !(out->min_name = strdup(lo_name)))
        rc = SD_ENOMEM;
    if (hi_name && !(out->max_name = strdup(hi_name)))
        rc = SD_ENOMEM;
    if (rc != SD_OK) {
        sd_diags_add(d, file, line, 0, "out of memory");
        goto done;
    }
    if (!lo_name && !hi_name && out->min > out->max) {
        sd_diags_add(d, file, line, 1, "in '%s': the lower bound %g is above the upper bound %g",
                     out->name, out->min, out->max);
        rc = SD_EMODEL;
    } else if (!isnan(out->initial) && ((!lo_name && out->initial < out->min) ||
                                        (!hi_name && out->initial > out->max))) {
        sd_diags_add(d, file, line, bd_col((size_t)eq + 1),
                     "in '%s': the starting value %g lies outside [%g, %g]", out->name,
                     out->initial, out->min, out->max);
        rc = SD_EMODEL;
    }
done:
    free(lo);
    free(hi);
    free(init);
    if (rc != SD_OK)
        sd_bound_clear(out);
    return rc;
}

void sd_bounds_free(sd_bounds *b)
{
    if (!b)
        return;
    for (int i = 0; i < b->n; i++)
        sd_bound_clear(&b->b[i]);
    for (int i = 0; i < b->noptions; i++)
        free(b->options[i]);
    free(b->b);
    free(b->options);
    free(b);
}

/* Blanks out every comment in braces of text (newlines kept, so lines keep their numbers).
 * -1 with *line at the unclosed brace's line when one is not closed. */
static int bd_uncomment(char *text, int *line)
{
    int ln = 1, open_line = 0;
    int depth = 0;
    for (char *p = text; *p; p++) {
        if (*p == '{') {
            if (depth++ == 0)
                open_line = ln;
        }
        int in = depth > 0;
        if (*p == '}' && depth > 0)
            depth--;
        if (*p == '\n')
            ln++;
        else if (in)
            *p = ' ';
    }
    *line = open_line;
    return depth > 0 ? -1 : 0;
}

sd_bounds *sd_bounds_read(const char *path, sd_diags *d)
{
    char *text;
    size_t len;
    if (sd_read_file(path, &text, &len, d) != SD_OK)
        return NULL;
    sd_bounds *b = calloc(1, sizeof *b);
    int ok = b != NULL, bad = 0, cap = 0, ocap = 0, open_line;
    if (ok && bd_uncomment(text, &open_line) != 0) {
        sd_diags_add(d, path, open_line, 0, "a comment '{' is not closed");
        ok = 0;
    }
    char *at = text;
    for (int line = 1; ok && *at; line++) {
        char *e = at + strcspn(at, "\n");
        int last = *e == '\0';
        *e = '\0';
        char *p = at;
        while (bd_blank((unsigned char)*p))
            p++;
        if (*p == ':') {
            char *opt = bd_trim(p, 1, strlen(p));
            if (!opt || SD_GROW(b->options, ocap, b->noptions + 1) != 0) {
                free(opt);
                ok = 0;
                break;
            }
            b->options[b->noptions++] = opt;
        } else if (*p) {
            sd_bound one;
            int rc = sd_bound_parse(at, path, line, &one, d);
            if (rc == SD_ENOMEM || (rc == SD_OK && SD_GROW(b->b, cap, b->n + 1) != 0)) {
                sd_bound_clear(&one);
                ok = 0;
                break;
            }
            if (rc == SD_OK)
                b->b[b->n++] = one;
            else
                bad = 1; /* go on: every bad line is reported */
        }
        at = last ? e : e + 1;
    }
    free(text);
    if (!ok || bad) {
        if (!ok && b && sd_diags_errors(d) == 0)
            sd_diags_add(d, path, 0, 0, "out of memory");
        sd_bounds_free(b);
        return NULL;
    }
    return b;
}

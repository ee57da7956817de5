/* diag.c: formatting and storage of diagnostics (see diag.h). The list is plain malloc'd
 * memory, not an arena, because it outlives the model that failed to load. */
#include "diag.h"

#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

sd_diags *sd_diags_new(void) { return calloc(1, sizeof(sd_diags)); }

void sd_diags_free(sd_diags *d)
{
    if (!d)
        return;
    for (int i = 0; i < d->n; i++)
        free(d->items[i].text);
    free(d->items);
    free(d);
}

int sd_diags_errors(const sd_diags *d) { return d ? d->nerrors : 0; }
int sd_diags_count(const sd_diags *d) { return d ? d->n : 0; }

const char *sd_diags_message(const sd_diags *d, int i)
{
    return (d && i >= 0 && i < d->n) ? d->items[i].text : NULL;
}

void sd_diags_print(const sd_diags *d, FILE *out)
{
    if (!d)
        return;
    for (int i = 0; i < d->n; i++)
        fprintf(out, "%s\n", d->items[i].text);
}

/* kind: 0 error, 1 warning, 2 note */
/* A control character of the message (ESC and the other C0 codes but newline and tab, DEL,
 * and the C1 codes U+0080 to U+009F) as \xHH: a message quotes names and cells of the
 * files it is about, and a garbage file must not drive the user's terminal. *text replaced
 * (freed) when it had any; 0, or -1 when out of memory (then *text is freed and NULL). */
static int dg_escape(char **text)
{
    size_t extra = 0;
    const unsigned char *p;
    for (p = (const unsigned char *)*text; *p; p++)
        if ((*p < 0x20 && *p != '\n' && *p != '\t') || *p == 0x7f ||
            (*p == 0xc2 && p[1] >= 0x80 && p[1] <= 0x9f))
            extra += 4;
    if (!extra)
        return 0;
    size_t len = strlen(*text);
    char *out = malloc(len + extra + 1), *o = out;
    if (!out) {
        free(*text);
        *text = NULL;
        return -1;
    }
    for (p = (const unsigned char *)*text; *p; p++) {
        if ((*p < 0x20 && *p != '\n' && *p != '\t') || *p == 0x7f) {
            o += sprintf(o, "\\x%02x", *p);
        } else if (*p == 0xc2 && p[1] >= 0x80 && p[1] <= 0x9f) {
            o += sprintf(o, "\\x%02x", p[1]); /* the C1 code itself, as a byte */
            p++;
        } else {
            *o++ = (char)*p;
        }
    }
    *o = '\0';
    free(*text);
    *text = out;
    return 0;
}

static void dg_record(sd_diags *d, int kind, const char *file, int line, int col,
                      const char *var, const char *fmt, va_list ap)
{
    if (!d)
        return;
    char msg[1024];
    vsnprintf(msg, sizeof msg, fmt, ap);
    char where[600];
    const char *f = file ? file : "simple";
    if (line > 0 && col > 0)
        snprintf(where, sizeof where, "%s:%d:%d", f, line, col);
    else if (line > 0)
        snprintf(where, sizeof where, "%s:%d", f, line);
    else
        snprintf(where, sizeof where, "%s", f);
    const char *what = kind == 0 ? "error" : kind == 1 ? "warning" : "note";
    size_t len = strlen(where) + strlen(msg) + (var ? strlen(var) : 0) + 64;
    char *text = malloc(len);
    if (!text)
        return;
    if (var)
        snprintf(text, len, "%s: %s: in '%s': %s", where, what, var, msg);
    else
        snprintf(text, len, "%s: %s: %s", where, what, msg);
    if (dg_escape(&text) != 0)
        return;
    if (SD_GROW(d->items, d->cap, d->n + 1) != 0) {
        free(text);
        return;
    }
    dg_item *it = &d->items[d->n++];
    it->text = text;
    it->is_warning = kind != 0;
    it->line = line;
    it->col = col;
    if (kind == 0)
        d->nerrors++;
}

void dg_sort_from(sd_diags *d, int start)
{
    /* insertion sort: stable, and the lists are short and nearly sorted */
    for (int i = start + 1; i < d->n; i++) {
        dg_item it = d->items[i];
        int j = i;
        while (j > start && (d->items[j - 1].line > it.line ||
                             (d->items[j - 1].line == it.line && d->items[j - 1].col > it.col)))
            j--;
        memmove(&d->items[j + 1], &d->items[j], (size_t)(i - j) * sizeof it);
        d->items[j] = it;
    }
}

void dg_error(sd_diags *d, const char *file, int line, int col, const char *var,
              const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    dg_record(d, 0, file, line, col, var, fmt, ap);
    va_end(ap);
}

void dg_warning(sd_diags *d, const char *file, int line, int col, const char *var,
                const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    dg_record(d, 1, file, line, col, var, fmt, ap);
    va_end(ap);
}

void sd_diags_add(sd_diags *d, const char *file, int line, int col, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    dg_record(d, 0, file, line, col, NULL, fmt, ap);
    va_end(ap);
}

void sd_diags_note(sd_diags *d, const char *file, int line, int col, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    dg_record(d, 2, file, line, col, NULL, fmt, ap);
    va_end(ap);
}

void sd_diags_warning(sd_diags *d, const char *file, int line, int col, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    dg_record(d, 1, file, line, col, NULL, fmt, ap);
    va_end(ap);
}

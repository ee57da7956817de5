/* vget.c: Vensim's GET XLS and GET DIRECT functions over the books of sheet.c (see vget.h).
 *
 * The addressing is Vensim's: cells as "B5" (or "$B$5"), rows numbered from 1 and columns
 * lettered from A in every kind of file; a name that is no cell is a named range, looked for
 * among the names local to the sheet first. Which way a DATA or LOOKUPS call reads is decided
 * as the suite's other readers decide it: a 'time row or col' of digits is a row (the times run
 * across); else, when 'cell' is a cell, the times run down the column the letters name; else
 * both are named ranges and the shape of the times' range says the way.
 */
#include "vget.h"

#include <ctype.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "diag.h"
#include "sheet.h"

typedef struct {
    char *path;  /* the file as opened (model folder + 'file', malloc'd) */
    char sep;    /* the separator asked for (text files) */
    sh_book *b;  /* the book */
} vg_open;

struct vg_files {
    char *dir;     /* the model's folder with its '/', or "" (malloc'd) */
    vg_open *open; /* books opened so far (malloc'd) */
    int n, cap;
};

vg_files *vg_new(const char *model_path)
{
    vg_files *f = calloc(1, sizeof *f);
    const char *slash = model_path ? strrchr(model_path, '/') : NULL;
    size_t n = slash ? (size_t)(slash - model_path) + 1 : 0;
    if (f)
        f->dir = malloc(n + 1);
    if (!f || !f->dir) {
        free(f);
        return NULL;
    }
    memcpy(f->dir, model_path, n);
    f->dir[n] = '\0';
    return f;
}

void vg_free(vg_files *f)
{
    if (!f)
        return;
    for (int i = 0; i < f->n; i++) {
        free(f->open[i].path);
        sh_close(f->open[i].b);
    }
    free(f->open);
    free(f->dir);
    free(f);
}

/* ---- messages ---- */

#if defined(__GNUC__)
__attribute__((format(printf, 4, 5)))
#endif
static int vg_err(const vg_call *c, const char *path, sd_diags *d, const char *fmt, ...)
{
    char msg[900];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    dg_error(d, c->model, c->line, c->col, c->var, "%s: %s: %s", c->fn, path ? path : c->file,
             msg);
    return SD_EMODEL;
}

/* "C7", for messages. */
static const char *vg_cell_name(int row, int col, char *buf)
{
    char letters[8];
    sh_col_name(col, letters);
    snprintf(buf, 24, "%s%d", letters, row + 1);
    return buf;
}

/* ---- the book and sheet of a call ---- */

static int vg_is_sheet_file(const char *path)
{
    size_t n = strlen(path);
    return (n > 4 && strcasecmp(path + n - 4, ".xls") == 0) ||
           (n > 5 && (strcasecmp(path + n - 5, ".xlsx") == 0 ||
                      strcasecmp(path + n - 5, ".xlsm") == 0));
}

/* The book at path (separator sep for text), opened now or before; errors at call c. */
static int vg_book(vg_files *f, const vg_call *c, char *full, char sep, sd_diags *d,
                   const vg_open **out)
{
    for (int i = 0; i < f->n; i++)
        if (strcmp(f->open[i].path, full) == 0 && f->open[i].sep == sep) {
            free(full);
            *out = &f->open[i];
            return SD_OK;
        }
    sd_diags *mine = sd_diags_new();
    sh_book *b = NULL;
    int rc = mine ? sh_open(full, sep, mine, &b) : SD_ENOMEM;
    if (rc != SD_OK) {
        /* the reader's reasons, at the call: "PATH: error: MESSAGE" less its start */
        size_t k = strlen(full);
        for (int i = 0; mine && i < sd_diags_count(mine); i++) {
            const char *m = sd_diags_message(mine, i);
            if (strncmp(m, full, k) == 0 && strncmp(m + k, ": error: ", 9) == 0)
                m += k + 9;
            vg_err(c, full, d, "%s", m);
        }
        if (!mine || sd_diags_count(mine) == 0)
            vg_err(c, full, d, "%s", rc == SD_ENOMEM ? "out of memory" : "cannot be read");
        sd_diags_free(mine);
        free(full);
        return rc;
    }
    sd_diags_free(mine);
    if (SD_GROW(f->open, f->cap, f->n + 1) != 0) {
        sh_close(b);
        free(full);
        return SD_ENOMEM;
    }
    f->open[f->n] = (vg_open){full, sep, b};
    *out = &f->open[f->n++];
    return SD_OK;
}

/* The book and sheet call c reads, opened now or before; *path is the file's path. */
static int vg_sheet(vg_files *f, const vg_call *c, sd_diags *d, const sh_book **book, int *sheet,
                    const char **path)
{
    if (c->file[0] == '?')
        return vg_err(c, NULL, d, "a file named indirectly ('?%s', Vensim's XLS Files "
                      "settings) is not supported: name the file", c->file + 1);
    if (!c->file[0])
        return vg_err(c, NULL, d, "no file named");
    size_t nf = strlen(c->file), size = strlen(f->dir) + nf + 1;
    char *full = malloc(size);
    if (!full)
        return SD_ENOMEM;
    /* an absolute path stands; Windows' separators are read as '/' */
    snprintf(full, size, "%s%s", c->file[0] == '/' ? "" : f->dir, c->file);
    for (char *p = full; *p; p++)
        if (*p == '\\')
            *p = '/';
    int sheets = vg_is_sheet_file(full);
    char sep = 0;
    if (!sheets && strlen(c->tab) == 1 && !isalnum((unsigned char)c->tab[0]))
        sep = c->tab[0];
    const vg_open *o;
    int rc = vg_book(f, c, full, sep, d, &o);
    if (rc != SD_OK)
        return rc;
    *book = o->b;
    *path = o->path;
    if (!sheets) {
        *sheet = 0;
        return SD_OK;
    }
    *sheet = sh_sheet_find(o->b, c->tab);
    if (*sheet >= 0)
        return SD_OK;
    char list[400] = "";
    for (int i = 0; i < sh_sheet_count(o->b); i++) {
        size_t used = strlen(list);
        snprintf(list + used, sizeof list - used, "%s'%s'", i ? ", " : "",
                 sh_sheet_name(o->b, i));
    }
    return vg_err(c, o->path, d, "no sheet '%s' (the workbook's sheets: %s)", c->tab, list);
}

/* A rectangle of a sheet, inclusive. */
typedef struct {
    int sheet, row0, col0, row1, col1;
} vg_rect;

/* 'cell' as a cell (*is_cell 1, the rectangle from it to the sheet's end) or a named range. */
static int vg_place(const vg_call *c, const sh_book *b, int sheet, const char *path,
                    const char *ref, int *is_cell, vg_rect *r, sd_diags *d)
{
    int row, col;
    int len = sh_parse_cell(ref, &row, &col);
    int rows, cols;
    sh_sheet_size(b, sheet, &rows, &cols);
    if (len > 0 && ref[len] == '\0') {
        *is_cell = 1;
        *r = (vg_rect){sheet, row, col, rows - 1, cols - 1};
        return SD_OK;
    }
    *is_cell = 0;
    if (sh_name_find(b, sheet, ref, &r->sheet, &r->row0, &r->col0, &r->row1, &r->col1) == 0)
        return SD_OK;
    return vg_err(c, path, d, "'%s' is neither a cell (as 'B5') nor a named range of the "
                  "workbook", ref);
}

/* The number in a cell: 1 with *x, else 0 with what is there said in why (for messages). */
static int vg_number(const sh_book *b, int sheet, int row, int col, double *x, char *why,
                     size_t size)
{
    const char *text = NULL;
    sh_kind k = sh_cell(b, sheet, row, col, x, &text);
    if (k == SH_NUMBER)
        return 1;
    if (why)
        snprintf(why, size, k == SH_EMPTY ? "is empty" : "holds '%.40s', not a number", text);
    return 0;
}

/* ---- CONSTANTS ---- */

int vg_constants(vg_files *f, const vg_call *c, int rows, int cols, double *out, sd_diags *d)
{
    const sh_book *b;
    const char *path;
    int sheet, rc = vg_sheet(f, c, d, &b, &sheet, &path);
    if (rc != SD_OK)
        return rc;
    size_t n = strlen(c->cell);
    int transpose = n > 0 && c->cell[n - 1] == '*';
    char ref[256];
    snprintf(ref, sizeof ref, "%.*s", (int)(transpose ? n - 1 : n), c->cell);
    int is_cell;
    vg_rect r;
    if ((rc = vg_place(c, b, sheet, path, ref, &is_cell, &r, d)) != SD_OK)
        return rc;
    /* the file's rows and columns: transposed, the values run down for the last range */
    int frows = transpose ? cols : rows, fcols = transpose ? rows : cols;
    int nr = r.row1 - r.row0 + 1, nc = r.col1 - r.col0 + 1;
    if (!is_cell && (nr != frows || nc != fcols))
        return vg_err(c, path, d, "the named range '%s' is %d x %d cells, but the subscripts "
                      "ask for %d x %d%s",
                      ref, nr, nc, frows, fcols,
                      nr == fcols && nc == frows
                          ? (transpose ? " (without the '*' it would fit)"
                                       : " (a '*' after the name reads it the other way)")
                          : "");
    int bad = 0;
    for (int i = 0; i < rows; i++)
        for (int j = 0; j < cols; j++) {
            int fr = r.row0 + (transpose ? j : i), fc = r.col0 + (transpose ? i : j);
            char why[80], cell[24];
            if (!vg_number(b, r.sheet, fr, fc, &out[i * cols + j], why, sizeof why) &&
                bad++ < 3)
                vg_err(c, path, d, "cell %s %s", vg_cell_name(fr, fc, cell), why);
        }
    return bad ? SD_EMODEL : SD_OK;
}

/* ---- DATA and LOOKUPS ---- */

/* A column given by its letters ("B", "AB"): its index, or -1. */
static int vg_column(const char *s)
{
    int col = 0, k = 0;
    if (*s == '$')
        s++;
    for (; isalpha((unsigned char)s[k]); k++) {
        col = col * 26 + (toupper((unsigned char)s[k]) - 'A' + 1);
        if (col > (1 << 14))
            return -1;
    }
    return k > 0 && s[k] == '\0' ? col - 1 : -1;
}

static int vg_all_digits(const char *s)
{
    if (!*s)
        return 0;
    for (; *s; s++)
        if (!isdigit((unsigned char)*s))
            return 0;
    return 1;
}

int vg_series(vg_files *f, const vg_call *c, int n, ar_arena *a, xm_gf **out, sd_diags *d)
{
    const sh_book *b;
    const char *path;
    int sheet, rc = vg_sheet(f, c, d, &b, &sheet, &path);
    if (rc != SD_OK)
        return rc;
    /* across: time k at (trow, tcol + k), element e's value at (vrow + e, vcol + k); down:
     * the same with rows and columns exchanged */
    int across, trow, tcol, vrow, vcol, len;
    int tsheet = sheet, vsheet = sheet;
    int is_cell;
    vg_rect r;
    if (vg_all_digits(c->series) || (sh_parse_cell(c->cell, &vrow, &vcol) > 0 &&
                                     vg_column(c->series) >= 0)) {
        if ((rc = vg_place(c, b, sheet, path, c->cell, &is_cell, &r, d)) != SD_OK)
            return rc;
        if (!is_cell)
            return vg_err(c, path, d, "'%s' must be a cell when the times are a row or a "
                          "column ('%s')", c->cell, c->series);
        across = vg_all_digits(c->series);
        vrow = r.row0;
        vcol = r.col0;
        if (across) {
            long t = strtol(c->series, NULL, 10);
            if (t < 1 || t > (1 << 20))
                return vg_err(c, path, d, "no row %s", c->series);
            trow = (int)t - 1;
            tcol = vcol;
            len = r.col1 - vcol + 1;
        } else {
            trow = vrow;
            tcol = vg_column(c->series);
            len = r.row1 - vrow + 1;
        }
    } else {
        vg_rect t;
        if ((rc = vg_place(c, b, sheet, path, c->series, &is_cell, &t, d)) != SD_OK)
            return rc;
        if (is_cell)
            return vg_err(c, path, d, "the times are a named range ('%s'), so '%s' must be one "
                          "too", c->series, c->cell);
        if (t.row0 != t.row1 && t.col0 != t.col1)
            return vg_err(c, path, d, "the named range '%s' of the times is not one row or one "
                          "column", c->series);
        if ((rc = vg_place(c, b, sheet, path, c->cell, &is_cell, &r, d)) != SD_OK)
            return rc;
        if (is_cell)
            return vg_err(c, path, d, "the times are a named range ('%s'), so '%s' must be one "
                          "too", c->series, c->cell);
        across = t.row0 == t.row1 && t.col0 != t.col1;
        len = across ? t.col1 - t.col0 + 1 : t.row1 - t.row0 + 1;
        int vlen = across ? r.col1 - r.col0 + 1 : r.row1 - r.row0 + 1;
        int elems = across ? r.row1 - r.row0 + 1 : r.col1 - r.col0 + 1;
        if (vlen != len || elems != n)
            return vg_err(c, path, d,
                          "the named range '%s' is %d x %d cells, but the times ('%s': %d) and "
                          "the subscripts (%d) ask for %d x %d",
                          c->cell, r.row1 - r.row0 + 1, r.col1 - r.col0 + 1, c->series, len, n,
                          across ? n : len, across ? len : n);
        trow = t.row0;
        tcol = t.col0;
        vrow = r.row0;
        vcol = r.col0;
        tsheet = t.sheet;
        vsheet = r.sheet;
    }
    if (len <= 0)
        return vg_err(c, path, d, "no times from the cell '%s' on", c->cell);
    double *xs = malloc((size_t)len * sizeof *xs), *ys = malloc((size_t)len * sizeof *ys);
    if (!xs || !ys) {
        free(xs);
        free(ys);
        return SD_ENOMEM;
    }
    int bad = 0;
    for (int e = 0; e < n && rc == SD_OK; e++) {
        int m = 0;
        for (int k = 0; k < len; k++) {
            int tr = across ? trow : trow + k, tc = across ? tcol + k : tcol;
            int vr = across ? vrow + e : vrow + k, vc = across ? vcol + k : vcol + e;
            double x, y;
            if (!vg_number(b, tsheet, tr, tc, &x, NULL, 0) ||
                !vg_number(b, vsheet, vr, vc, &y, NULL, 0))
                continue; /* a missing time, or a missing value: no point there */
            if (m > 0 && !(x > xs[m - 1])) {
                char cell[24];
                bad = vg_err(c, path, d, "the times do not increase at cell %s (%g after %g)",
                             vg_cell_name(tr, tc, cell), x, xs[m - 1]);
                break;
            }
            xs[m] = x;
            ys[m++] = y;
        }
        if (bad)
            break;
        if (m == 0) {
            char cell[24];
            bad = vg_err(c, path, d, "no values for element %d of %d (from cell %s): every "
                         "time or value is missing", e + 1, n,
                         vg_cell_name(across ? vrow + e : vrow, across ? vcol : vcol + e, cell));
            break;
        }
        xm_gf *g = ar_alloc(a, sizeof *g);
        double *gx = g ? ar_alloc(a, (size_t)m * sizeof *gx) : NULL;
        double *gy = gx ? ar_alloc(a, (size_t)m * sizeof *gy) : NULL;
        if (!gy) {
            rc = SD_ENOMEM;
            break;
        }
        memcpy(gx, xs, (size_t)m * sizeof *gx);
        memcpy(gy, ys, (size_t)m * sizeof *gy);
        g->type = XM_GF_CONTINUOUS;
        g->n = m;
        g->x = gx;
        g->y = gy;
        g->pos = (xm_pos){c->line, c->col, NULL, 0};
        out[e] = g;
    }
    free(xs);
    free(ys);
    return bad ? SD_EMODEL : rc;
}

/* ---- SUBSCRIPT ---- */

int vg_subscript(vg_files *f, const vg_call *c, ar_arena *a, const char ***names, int *n,
                 sd_diags *d)
{
    *names = NULL;
    *n = 0;
    const sh_book *b;
    const char *path;
    int sheet, rc = vg_sheet(f, c, d, &b, &sheet, &path);
    if (rc != SD_OK)
        return rc;
    int is_cell;
    vg_rect r;
    if ((rc = vg_place(c, b, sheet, path, c->cell, &is_cell, &r, d)) != SD_OK)
        return rc;
    if (!is_cell) { /* a named range: its own rectangle, and 'lastcell' is not needed */
    } else if (c->last && c->last[0]) {
        int row, col, len = sh_parse_cell(c->last, &row, &col);
        if (len > 0 && c->last[len] == '\0') {
            r.row1 = row;
            r.col1 = col;
        } else if (vg_all_digits(c->last)) {
            r.row1 = (int)strtol(c->last, NULL, 10) - 1;
        } else if (vg_column(c->last) >= 0) {
            r.col1 = vg_column(c->last);
        } else {
            return vg_err(c, path, d, "'%s' is not a cell, a row or a column", c->last);
        }
        if (r.row1 < r.row0 || r.col1 < r.col0)
            return vg_err(c, path, d, "the last cell '%s' is before the first '%s'", c->last,
                          c->cell);
    }
    int cap = 0;
    const char **list = NULL;
    for (int row = r.row0; row <= r.row1; row++)
        for (int col = r.col0; col <= r.col1; col++) {
            double x;
            const char *text;
            sh_kind k = sh_cell(b, r.sheet, row, col, &x, &text);
            if (k == SH_EMPTY)
                continue;
            const char *e = k == SH_NUMBER ? ar_printf(a, "%s%.15g", c->prefix, x)
                                           : ar_printf(a, "%s%s", c->prefix, text);
            if (!e || SD_GROW(list, cap, *n + 1) != 0) {
                free((void *)list);
                *n = 0;
                return SD_ENOMEM;
            }
            list[(*n)++] = e;
        }
    if (*n == 0) {
        free((void *)list);
        return vg_err(c, path, d, "no elements: the cells from '%s' to '%s' are empty", c->cell,
                      c->last && c->last[0] ? c->last : "the end");
    }
    const char **kept = ar_alloc(a, (size_t)*n * sizeof *kept);
    if (kept)
        memcpy(kept, list, (size_t)*n * sizeof *kept);
    free((void *)list);
    *names = kept;
    return kept ? SD_OK : SD_ENOMEM;
}

/* ---- data files for data variables ---- */

int vg_dataset(vg_files *f, const vg_call *c, const char *const *keys, int n, ar_arena *a,
               xm_gf **out, int *found, sd_diags *d)
{
    *found = 0;
    char *full = strdup(c->file);
    if (!full)
        return SD_ENOMEM;
    const vg_open *o;
    int rc = vg_book(f, c, full, 0, d, &o);
    if (rc != SD_OK)
        return rc;
    const sh_book *b = o->b;
    int rows, cols;
    sh_sheet_size(b, 0, &rows, &cols);
    /* the names along the first row (variables in columns) or down the first column */
    int *at = malloc((size_t)(n ? n : 1) * sizeof *at);
    if (!at)
        return SD_ENOMEM;
    int across = -1;
    for (int pass = 0; pass < 2 && across < 0; pass++) {
        int all = 1;
        for (int k = 0; k < n && all; k++) {
            at[k] = -1;
            for (int j = 1; j < (pass ? rows : cols) && at[k] < 0; j++) {
                const char *text;
                char have[1024];
                if (sh_cell(b, 0, pass ? j : 0, pass ? 0 : j, NULL, &text) == SH_TEXT &&
                    strcmp(sd_canonical_name(text, have, sizeof have), keys[k]) == 0)
                    at[k] = j;
            }
            all = at[k] >= 0;
        }
        if (all)
            across = pass; /* 0: a column per variable, times down the first column */
    }
    if (across < 0) {
        free(at);
        return SD_OK;
    }
    int len = across ? cols - 1 : rows - 1;
    double *xs = malloc((size_t)(len > 0 ? len : 1) * sizeof *xs);
    double *ys = malloc((size_t)(len > 0 ? len : 1) * sizeof *ys);
    int bad = 0;
    for (int k = 0; k < n && xs && ys && !bad; k++) {
        int m = 0, have_above = 0;
        double above = 0;
        for (int j = 1; j <= len; j++) {
            double x, y;
            if (!vg_number(b, 0, across ? 0 : j, across ? j : 0, &x, NULL, 0))
                continue;
            sh_kind kind = sh_cell(b, 0, across ? at[k] : j, across ? j : at[k], &y, NULL);
            if (kind == SH_EMPTY && have_above)
                y = above; /* a run written by Vensim gives a value once, blank after */
            else if (kind != SH_NUMBER)
                continue;
            above = y;
            have_above = 1;
            if (m > 0 && !(x > xs[m - 1])) {
                bad = vg_err(c, o->path, d, "the times of the first %s do not increase (%g "
                             "after %g)", across ? "row" : "column", x, xs[m - 1]);
                break;
            }
            xs[m] = x;
            ys[m++] = y;
        }
        if (bad)
            break;
        if (m == 0) {
            bad = vg_err(c, o->path, d, "no values for '%s'", keys[k]);
            break;
        }
        xm_gf *g = ar_alloc(a, sizeof *g);
        double *gx = g ? ar_alloc(a, (size_t)m * sizeof *gx) : NULL;
        double *gy = gx ? ar_alloc(a, (size_t)m * sizeof *gy) : NULL;
        if (!gy) {
            rc = SD_ENOMEM;
            break;
        }
        memcpy(gx, xs, (size_t)m * sizeof *gx);
        memcpy(gy, ys, (size_t)m * sizeof *gy);
        *g = (xm_gf){XM_GF_CONTINUOUS, m, gx, gy, {c->line, c->col, NULL, 0}};
        out[k] = g;
    }
    if (!xs || !ys)
        rc = SD_ENOMEM;
    free(xs);
    free(ys);
    free(at);
    if (bad)
        return SD_EMODEL;
    *found = rc == SD_OK;
    return rc;
}

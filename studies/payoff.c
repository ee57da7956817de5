/* payoff.c: Vensim's calibration payoff (.vpd), its value for a run, and records made for it
 * (see studies.h).
 *
 * The file: a type line, "*C" (or "*Calibration": only its first letter counts, as in
 * Vensim), then one element a line, "variable/weight" or "variable|data column/weight". The
 * weight is cut at the last '/' outside brackets and quotes, so a name may hold one in
 * brackets. Vensim's other types (policy payoffs, the Kalman and robust criteria) are refused
 * by name: a search for a policy is not a calibration, and a payoff computed another way would
 * give intervals that mean something else.
 *
 * The fit (sd_fit) binds the elements to a model's columns and a data table's, and computes the
 * payoff of a run from its rows as they come: each data point between two saved rows is met
 * by the line between them, so nothing of the run is kept and the row callback never
 * allocates. The sum runs in data order, element after element, the same for every thread.
 *
 * A synthetic record (sd_synthetic) is the other way round: the elements' variables at a run's
 * saved rows, each with the noise its weight stands for (sigma = 1 / weight), drawn by GSL's
 * gsl_ran_gaussian from the studies' stream of the seed (stream 0): data with a known answer,
 * whose payoff at the values that made them is -chi^2 of as many points. */
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include <gsl/gsl_randist.h>

#include "rng.h"
#include "studies.h"
#include "text.h"

/* ---- the file ---- */

static char *py_trim(const char *from, const char *to)
{
    while (from < to && isspace((unsigned char)*from))
        from++;
    while (to > from && isspace((unsigned char)to[-1]))
        to--;
    char *s = malloc((size_t)(to - from) + 1);
    if (s) {
        memcpy(s, from, (size_t)(to - from));
        s[to - from] = '\0';
    }
    return s;
}

/* The last c of [p, end) outside brackets and double quotes, or NULL. */
static const char *py_last(const char *p, const char *end, char c)
{
    const char *found = NULL;
    int depth = 0, quoted = 0;
    for (; p < end; p++) {
        if (*p == '"')
            quoted = !quoted;
        else if (!quoted && *p == '[')
            depth++;
        else if (!quoted && *p == ']')
            depth--;
        else if (!quoted && depth == 0 && *p == c)
            found = p;
    }
    return found;
}

/* The first c of [p, end) outside brackets and double quotes, or NULL. */
static const char *py_first(const char *p, const char *end, char c)
{
    int depth = 0, quoted = 0;
    for (; p < end; p++) {
        if (*p == '"')
            quoted = !quoted;
        else if (!quoted && *p == '[')
            depth++;
        else if (!quoted && *p == ']')
            depth--;
        else if (!quoted && depth == 0 && *p == c)
            return p;
    }
    return NULL;
}

void sd_payoff_free(sd_payoff *p)
{
    if (!p)
        return;
    for (int i = 0; i < p->n; i++) {
        free(p->e[i].var);
        free(p->e[i].column);
        free(p->e[i].weight_name);
    }
    free(p->e);
    free(p->path);
    free(p);
}

/* The type line's text after '*': 0 for a calibration, else the error's words in *why. */
static int py_type(const char *t, const char **why)
{
    char word[32];
    size_t n = 0;
    while (*t && !isspace((unsigned char)*t) && n < sizeof word - 1)
        word[n++] = (char)toupper((unsigned char)*t++);
    word[n] = '\0';
    if (strcmp(word, "C") == 0 || strcmp(word, "CALIBRATION") == 0)
        return 0;
    if (word[0] == 'P')
        *why = "a policy payoff (*P) searches for the best policy: SIMPLE calibrates only "
               "(*C)";
    else if (word[0] == 'C')
        *why = "only the plain calibration payoff, *C (the sum of squared weighted errors), is "
               "supported: Vensim's timing, Kalman and robust forms are not";
    else
        *why = "expected the payoff's type, *C";
    return -1;
}

/* "variable|column/weight" into *e; 0, or -1 with an error in d. */
static int py_element(const char *file, int line, const char *text, sd_payoff_elem *e,
                      sd_diags *d)
{
    const char *end = text + strlen(text);
    const char *slash = py_last(text, end, '/');
    const char *bar = py_first(text, slash ? slash : end, '|');
    const char *var_end = bar ? bar : slash ? slash : end;
    memset(e, 0, sizeof *e);
    e->line = line;
    e->weight = 1;
    e->var = py_trim(text, var_end);
    if (bar)
        e->column = py_trim(bar + 1, slash ? slash : end);
    char *w = slash ? py_trim(slash + 1, end) : NULL;
    int rc = 0;
    if (!e->var || (bar && !e->column) || (slash && !w)) {
        sd_diags_add(d, file, line, 1, "out of memory");
        rc = -1;
    } else if (!*e->var) {
        sd_diags_add(d, file, line, 1, "expected a model variable before '%c'",
                     bar ? '|' : '/');
        rc = -1;
    } else if (bar && !*e->column) {
        sd_diags_add(d, file, line, (int)(bar - text) + 2, "expected a data column after '|'");
        rc = -1;
    } else if (slash) {
        char *stop;
        errno = 0;
        double x = strtod(w, &stop);
        if (!*w) {
            sd_diags_add(d, file, line, (int)(slash - text) + 2, "expected a weight after '/'");
            rc = -1;
        } else if (stop != w && !*stop) {
            if (errno == ERANGE || !isfinite(x)) {
                sd_diags_add(d, file, line, (int)(slash - text) + 2,
                             "the weight '%s' is not a finite number", w);
                rc = -1;
            }
            e->weight = x;
        } else if (isdigit((unsigned char)w[0]) || w[0] == '-' || w[0] == '+' || w[0] == '.') {
            sd_diags_add(d, file, line, (int)(slash - text) + 2,
                         "the weight '%s' is neither a number nor a constant's name", w);
            rc = -1;
        } else {
            e->weight = NAN;
            e->weight_name = w;
            w = NULL;
        }
    }
    if (e->column && rc == 0 && !*e->column) {
        free(e->column);
        e->column = NULL;
    }
    free(w);
    if (rc != 0) {
        free(e->var);
        free(e->column);
        free(e->weight_name);
        memset(e, 0, sizeof *e);
    }
    return rc;
}

int sd_payoff_parse(const char *text, size_t len, const char *name, sd_payoff **out,
                    sd_diags *d)
{
    *out = NULL;
    sd_payoff *p = calloc(1, sizeof *p);
    char *buf = malloc(len + 1);
    if (!p || !buf || !(p->path = strdup(name))) {
        free(buf);
        sd_payoff_free(p);
        return SD_ENOMEM;
    }
    memcpy(buf, text, len);
    buf[len] = '\0';
    int line = 0, errors = 0, typed = 0;
    for (char *at = buf, *s; (s = st_line(&at));) {
        line++;
        if (line == 1 && (unsigned char)s[0] == 0xef && (unsigned char)s[1] == 0xbb &&
            (unsigned char)s[2] == 0xbf)
            s += 3; /* a UTF-8 byte-order mark */
        char *q = s;
        while (isspace((unsigned char)*q))
            q++;
        if (!*q || *q == '#')
            continue;
        if (*q == '*') {
            const char *why = NULL;
            if (py_type(q + 1, &why) != 0) {
                sd_diags_add(d, name, line, (int)(q - s) + 1, "%s, not '%s'", why, q);
                errors++;
            }
            typed = 1;
            continue;
        }
        if (!typed) {
            sd_diags_add(d, name, line, (int)(q - s) + 1,
                         "expected the payoff's type, *C, before its elements");
            errors++;
            typed = 1; /* said once */
            continue;
        }
        sd_payoff_elem e;
        if (py_element(name, line, q, &e, d) != 0) {
            errors++;
            continue;
        }
        if (SD_GROW(p->e, p->cap, p->n + 1) != 0) {
            free(e.var);
            free(e.column);
            free(e.weight_name);
            free(buf);
            sd_payoff_free(p);
            return SD_ENOMEM;
        }
        p->e[p->n++] = e;
    }
    free(buf);
    if (errors == 0 && p->n == 0) {
        sd_diags_add(d, name, 0, 0, "no payoff element: give *C, then variable|data "
                                    "column/weight lines");
        errors++;
    }
    if (errors) {
        sd_payoff_free(p);
        return SD_EMODEL;
    }
    *out = p;
    return SD_OK;
}

int sd_payoff_read(const char *path, sd_payoff **out, sd_diags *d)
{
    *out = NULL;
    char *text;
    size_t len;
    int rc = sd_read_file(path, &text, &len, d);
    if (rc != SD_OK)
        return rc;
    rc = sd_payoff_parse(text, len, path, out, d);
    free(text);
    return rc;
}

/* ---- the fit ---- */

typedef struct {
    int col;     /* the model's output column */
    double w;    /* the weight */
    long n;      /* data points */
    long first;  /* the first's place among the fit's points (sd_fit_errors) */
    double *t;   /* their times, increasing */
    double *y;   /* their values */
} ft_elem;

struct sd_fit {
    const sd_model *m;  /* the model (the caller's) */
    sd_sim_options o;   /* the runs' options, saving every step */
    ft_elem *e;         /* the elements */
    int n;
    long points;        /* over every element */
};

void sd_fit_free(sd_fit *f)
{
    if (!f)
        return;
    for (int i = 0; i < f->n; i++) {
        free(f->e[i].t);
        free(f->e[i].y);
    }
    free(f->e);
    free(f);
}

const sd_model *sd_fit_model(const sd_fit *f) { return f->m; }
long sd_fit_points(const sd_fit *f) { return f->points; }
void sd_fit_sim_options(const sd_fit *f, sd_sim_options *out) { *out = f->o; }

/* Element i of p against model m: its variable's output column into *col and its weight
 * (a number, or the value of the model constant it names) into *w. 0, or -1 with the error at
 * the element's line. */
static int py_bind(const sd_model *m, const sd_payoff *p, int i, int *col, double *w,
                   sd_diags *d)
{
    const sd_payoff_elem *pe = &p->e[i];
    int cnt;
    *col = sd_model_find_columns(m, pe->var, &cnt);
    if (*col < 0 || cnt != 1) {
        sd_diags_add(d, p->path, pe->line, 1, *col < 0 ? "the model has no variable '%s'"
                                                       : "'%s' is a whole array: name one "
                                                         "element ('%s[...]')",
                     pe->var, pe->var);
        return -1;
    }
    *w = pe->weight;
    if (pe->weight_name) {
        int wc = sd_model_find_var(m, pe->weight_name);
        if (wc < 0 || !sd_model_constant(m, wc, w)) {
            sd_diags_add(d, p->path, pe->line, 1, "the weight '%s' is neither a number nor a "
                                                  "constant of the model", pe->weight_name);
            return -1;
        }
    }
    if (!isfinite(*w)) {
        sd_diags_add(d, p->path, pe->line, 1, "the weight of '%s' is not finite", pe->var);
        return -1;
    }
    return 0;
}

/* The time column of the data: "time" in any spelling, else the first. */
static int ft_time_column(const sd_csv *t)
{
    char key[64];
    for (int c = 0; c < t->ncols; c++)
        if (strcmp(sd_canonical_name(t->names[c], key, sizeof key), "time") == 0)
            return c;
    return 0;
}

/* The data's column called name in any spelling, or -1. */
static int ft_column(const sd_csv *t, const char *name)
{
    char want[512], have[512];
    sd_canonical_name(name, want, sizeof want);
    for (int c = 0; c < t->ncols; c++)
        if (strcmp(sd_canonical_name(t->names[c], have, sizeof have), want) == 0)
            return c;
    return -1;
}

int sd_fit_new(const sd_model *m, const sd_sim_options *o, const sd_payoff *p,
               const sd_csv *data, const char *data_path, sd_fit **out, sd_diags *d)
{
    *out = NULL;
    sd_fit *f = calloc(1, sizeof *f);
    if (!f || !(f->e = calloc((size_t)p->n, sizeof *f->e))) {
        free(f);
        return SD_ENOMEM;
    }
    f->m = m;
    f->n = p->n;
    if (o)
        f->o = *o;
    else
        sd_sim_options_default(&f->o);
    sd_specs sp;
    sd_model_specs(m, &sp);
    double start = isnan(f->o.start) ? sp.start : f->o.start;
    double stop = isnan(f->o.stop) ? sp.stop : f->o.stop;
    double dt = isnan(f->o.dt) ? sp.dt : f->o.dt;
    f->o.saveper = dt; /* the model at every step: interpolated between steps, not saves */
    double slack = 1e-9 * (fabs(stop - start) + fabs(stop));
    int errors = 0;
    int tc = data->ncols > 0 ? ft_time_column(data) : -1;
    if (data->ncols < 2) {
        sd_diags_add(d, data_path, 1, 0, "the data need a time column and at least one "
                                         "measured column");
        errors++;
    }
    for (int r = 1; tc >= 0 && r < data->nrows && !errors; r++) {
        double a = data->cols[tc][r - 1], b = data->cols[tc][r];
        if (!(b > a)) {
            sd_diags_add(d, data_path, data->lines[r], 1, "the times must increase: %g "
                                                          "after %g", b, a);
            errors++;
        } else if (isnan(a) || isnan(b)) {
            sd_diags_add(d, data_path, data->lines[isnan(a) ? r - 1 : r], 1,
                         "a row without its time");
            errors++;
        }
    }
    if (tc >= 0 && data->nrows > 0 && isnan(data->cols[tc][0]) && !errors) {
        sd_diags_add(d, data_path, data->lines[0], 1, "a row without its time");
        errors++;
    }
    long outside = 0;
    int bad_times = errors; /* the elements are not looked at against broken times */
    for (int i = 0; i < p->n && !bad_times; i++) {
        const sd_payoff_elem *pe = &p->e[i];
        ft_elem *e = &f->e[i];
        if (py_bind(m, p, i, &e->col, &e->w, d) != 0) {
            errors++;
            continue;
        }
        const char *cname = pe->column ? pe->column : pe->var;
        int dc = ft_column(data, cname);
        if (dc < 0) {
            char list[400];
            size_t n = 0;
            list[0] = '\0';
            for (int c = 0; c < data->ncols && n < sizeof list - 60; c++)
                n += (size_t)snprintf(list + n, sizeof list - n, "%s'%s'", c ? ", " : "",
                                      data->names[c]);
            sd_diags_add(d, p->path, pe->line, 1, "the data, %s, have no column '%s' (they "
                                                  "have %s)", data_path, cname, list);
            errors++;
            continue;
        }
        if (dc == tc) {
            sd_diags_add(d, p->path, pe->line, 1, "'%s' is the data's time column", cname);
            errors++;
            continue;
        }
        e->t = malloc(((size_t)data->nrows + 1) * sizeof *e->t);
        e->y = malloc(((size_t)data->nrows + 1) * sizeof *e->y);
        if (!e->t || !e->y) {
            sd_fit_free(f);
            return SD_ENOMEM;
        }
        for (int r = 0; r < data->nrows; r++) {
            double t = data->cols[tc][r], y = data->cols[dc][r];
            if (isnan(y))
                continue; /* a missing cell */
            if (t < start - slack || t > stop + slack) {
                outside++;
                continue;
            }
            e->t[e->n] = t < start ? start : t > stop ? stop : t;
            e->y[e->n] = y;
            e->n++;
        }
        e->first = f->points;
        f->points += e->n;
    }
    if (!errors && outside > 0)
        sd_diags_note(d, data_path, 0, 0, "%ld data point%s outside the run's time, %g to %g, "
                                          "left out", outside, outside == 1 ? "" : "s",
                      start, stop);
    if (!errors && f->points == 0) {
        sd_diags_add(d, data_path, 0, 0, "no data point to compare with the model");
        errors++;
    }
    if (errors) {
        sd_fit_free(f);
        return SD_EMODEL;
    }
    *out = f;
    return SD_OK;
}

/* A run being compared with the data. */
typedef struct {
    const sd_fit *f;   /* the fit */
    long *next;        /* per element: its next data point */
    double *prev;      /* per element: the model's value at the previous row */
    double prev_time;  /* the previous row's time */
    int rows;          /* rows seen */
    double sum;        /* of (weight (data - model))^2 so far */
    double *resid;     /* every weighted error, element after element, or NULL */
} ft_run;

/* Data point j of element i met by the model's value there. */
static void ft_point(ft_run *r, int i, long j, double model)
{
    const ft_elem *e = &r->f->e[i];
    double err = e->w * (e->y[j] - model);
    r->sum += err * err;
    if (r->resid)
        r->resid[e->first + j] = err;
}

static int ft_row(void *user, double time, const double *values, int nvalues)
{
    (void)nvalues;
    ft_run *r = user;
    const sd_fit *f = r->f;
    for (int i = 0; i < f->n; i++) {
        const ft_elem *e = &f->e[i];
        double now = values[e->col];
        long j = r->next[i];
        for (; j < e->n && e->t[j] <= time; j++) {
            double model = now;
            if (r->rows > 0 && e->t[j] < time) /* between the previous row and this one */
                model = r->prev[i] + (now - r->prev[i]) * (e->t[j] - r->prev_time) /
                                         (time - r->prev_time);
            ft_point(r, i, j, model);
        }
        r->next[i] = j;
        r->prev[i] = now;
    }
    r->prev_time = time;
    r->rows++;
    return 0;
}

/* Runs s and compares: the payoff into *payoff, each weighted error into resid (NULL: not
 * kept). */
static int ft_compare(const sd_fit *f, sd_sim *s, double *payoff, double *resid, sd_diags *d)
{
    ft_run r = {f, calloc((size_t)f->n, sizeof *r.next), calloc((size_t)f->n, sizeof *r.prev),
                0, 0, 0, resid};
    if (!r.next || !r.prev) {
        free(r.next);
        free(r.prev);
        return SD_ENOMEM;
    }
    int rc = sd_sim_run(s, ft_row, &r, d);
    /* points within rounding of the stop time that the last row did not reach */
    for (int i = 0; rc == SD_OK && i < f->n; i++)
        for (long j = r.next[i]; j < f->e[i].n; j++)
            ft_point(&r, i, j, r.prev[i]);
    free(r.next);
    free(r.prev);
    if (rc == SD_OK)
        *payoff = -r.sum;
    return rc;
}

int sd_fit_run(const sd_fit *f, sd_sim *s, double *payoff, sd_diags *d)
{
    return ft_compare(f, s, payoff, NULL, d);
}

int sd_fit_errors(const sd_fit *f, sd_sim *s, double *errors, double *payoff, sd_diags *d)
{
    double p;
    return ft_compare(f, s, payoff ? payoff : &p, errors, d);
}

/* ---- synthetic records ---- */

/* A run being recorded: the elements' columns at every saved row. */
typedef struct {
    const int *col;  /* per element: its output column */
    int n;           /* elements */
    double *v;       /* rows * n values, grown (SD_GROW) */
    double *t;       /* the rows' times */
    int rows, capv, capt;
    int nomem;
} sy_run;

static int sy_row(void *user, double time, const double *values, int nvalues)
{
    (void)nvalues;
    sy_run *r = user;
    if (SD_GROW(r->t, r->capt, r->rows + 1) != 0 ||
        SD_GROW(r->v, r->capv, (r->rows + 1) * r->n) != 0) {
        r->nomem = 1;
        return 1;
    }
    r->t[r->rows] = time;
    for (int i = 0; i < r->n; i++)
        r->v[r->rows * r->n + i] = values[r->col[i]];
    r->rows++;
    return 0;
}

int sd_synthetic(const sd_model *m, const sd_payoff *p, sd_sim *s, unsigned long seed,
                 sd_csv **out, sd_diags *d)
{
    *out = NULL;
    int n = p->n, errors = 0;
    int *col = malloc((size_t)n * sizeof *col);
    double *sigma = malloc((size_t)n * sizeof *sigma);
    if (!col || !sigma) {
        free(col);
        free(sigma);
        return SD_ENOMEM;
    }
    char a[512], b[512];
    for (int i = 0; i < n; i++) {
        const sd_payoff_elem *pe = &p->e[i];
        double w;
        if (py_bind(m, p, i, &col[i], &w, d) != 0) {
            errors++;
            continue;
        }
        if (!(w > 0)) {
            sd_diags_add(d, p->path, pe->line, 1, "the weight of '%s', %g, must be above 0: "
                                                  "the noise's standard deviation is 1 / "
                                                  "weight", pe->var, w);
            errors++;
            continue;
        }
        sigma[i] = 1 / w;
        const char *name = pe->column ? pe->column : pe->var;
        sd_canonical_name(name, a, sizeof a);
        if (strcmp(a, "time") == 0) {
            sd_diags_add(d, p->path, pe->line, 1, "'%s' is the record's time column: map the "
                                                  "variable to another (variable|column/weight)",
                         name);
            errors++;
            continue;
        }
        for (int j = 0; j < i; j++) {
            const sd_payoff_elem *q = &p->e[j];
            if (strcmp(sd_canonical_name(q->column ? q->column : q->var, b, sizeof b), a) == 0) {
                sd_diags_add(d, p->path, pe->line, 1, "the data column '%s' is line %d's too: a "
                                                      "record has one column of each name",
                             name, q->line);
                errors++;
                break;
            }
        }
    }
    sy_run r = {col, n, NULL, NULL, 0, 0, 0, 0};
    int rc = errors ? SD_EMODEL : sd_sim_run(s, sy_row, &r, d);
    if (rc == SD_OK && r.nomem)
        rc = SD_ENOMEM;
    sd_csv *t = rc == SD_OK ? calloc(1, sizeof *t) : NULL;
    if (rc == SD_OK && t) {
        t->ncols = n + 1;
        t->nrows = r.rows;
        t->names = calloc((size_t)n + 1, sizeof *t->names);
        t->cols = calloc((size_t)n + 1, sizeof *t->cols);
        t->lines = malloc(((size_t)r.rows + 1) * sizeof *t->lines);
    }
    int ok = t && t->names && t->cols && t->lines;
    for (int c = 0; ok && c <= n; c++) {
        const sd_payoff_elem *pe = c ? &p->e[c - 1] : NULL;
        t->names[c] = strdup(!pe ? "time" : pe->column ? pe->column : pe->var);
        t->cols[c] = malloc(((size_t)r.rows + 1) * sizeof *t->cols[c]);
        ok = t->names[c] && t->cols[c];
    }
    if (ok) {
        sd_rng stream; /* the studies' stream, read by GSL's Gaussian */
        sd_rng_seed(&stream, (uint64_t)seed, 0);
        gsl_rng g = st_rng_gsl(&stream);
        t->header_line = 1;
        for (int k = 0; k < r.rows; k++) {
            t->lines[k] = k + 2;
            char clock[32]; /* the time as a clock writes it: 0.018, not 0.018000000000000002 */
            snprintf(clock, sizeof clock, "%.12g", r.t[k]);
            t->cols[0][k] = strtod(clock, NULL);
            for (int i = 0; i < n; i++) /* row after row, element after element */
                t->cols[i + 1][k] = r.v[k * n + i] + gsl_ran_gaussian(&g, sigma[i]);
        }
    } else if (rc == SD_OK) {
        rc = SD_ENOMEM;
    }
    free(r.v);
    free(r.t);
    free(col);
    free(sigma);
    if (rc != SD_OK) {
        if (t && (!t->names || !t->cols))
            t->ncols = 0; /* nothing in them to free */
        sd_csv_free(t);
        return rc;
    }
    *out = t;
    return SD_OK;
}

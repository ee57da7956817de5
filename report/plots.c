/* plots.c: simple plot and simple run --plot. Turns a results file and the user's choices
 * (or the default set of groups.c) into figures for figure.c: time histories overlaid or a
 * panel each, one variable against another, spectra on log-log axes, sensitivity bands with
 * measured data over them, and mode shapes as bars. The colour of a curve comes from its
 * legend key (pr_colours), so a variable keeps its colour from plot to plot. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "internal.h"

void sd_plot_options_default(sd_plot_options *o)
{
    memset(o, 0, sizeof *o);
    o->log = SD_PLOT_LOG_DEFAULT;
}

/* The file's name without its folders, for titles. */
static const char *pl_base(const char *path)
{
    const char *b = strrchr(path, '/');
    return b ? b + 1 : path;
}

static fg_figure *pl_new(const sd_plot_options *o)
{
    fg_figure *f = calloc(1, sizeof *f);
    if (f) {
        f->width = o && o->width > 0 ? o->width : 1200;
        f->height = o && o->height > 0 ? o->height : 800;
    }
    return f;
}

/* Fills panel p with the curves cols[0..n) against column xcol, their legend texts and
 * colours from pr_curve_keys. */
static void pl_lines(const sd_results *r, fg_panel *p, int xcol, const int *cols, int n,
                     const int *all, int nall)
{
    char keys[FG_MAX_LINES][PR_KEY];
    unsigned rgb[FG_MAX_LINES];
    if (n > FG_MAX_LINES)
        n = FG_MAX_LINES;
    pr_curve_keys(r, cols, n, all, nall, keys, rgb);
    for (int i = 0; i < n; i++) {
        fg_line *l = &p->lines[p->nlines++];
        l->x = sd_results_values(r, xcol);
        l->y = sd_results_values(r, cols[i]);
        l->n = sd_results_rows(r);
        snprintf(l->label, sizeof l->label, "%s", keys[i]);
        l->rgb = rgb[i];
        l->width = 2;
    }
    pr_axis_label(r, xcol, p->xlabel, sizeof p->xlabel);
    pr_values_label(r, cols, n, p->ylabel, sizeof p->ylabel);
    p->pad_x = xcol != 0;
}

/* ---- the default set ---- */

static void pl_group(const sd_results *r, const pr_group *g, fg_figure *f)
{
    snprintf(f->title, sizeof f->title, "%s", g->title);
    int all[PR_MAX_PANELS * PR_MAX_LINES], nall = 0;
    for (int i = 0; i < g->npanels; i++)
        for (int k = 0; k < g->panels[i].ny; k++)
            all[nall++] = g->panels[i].ycols[k];
    f->npanels = g->npanels;
    f->columns = g->npanels > 3 ? (g->npanels > 8 ? 4 : g->npanels > 4 ? 3 : 2) : 1;
    for (int i = 0; i < g->npanels; i++) {
        const pr_panel *gp = &g->panels[i];
        fg_panel *p = &f->panels[i];
        pl_lines(r, p, gp->xcol, gp->ycols, gp->ny, all, nall);
        snprintf(p->title, sizeof p->title, "%s", gp->title);
        if (gp->xlabel[0])
            snprintf(p->xlabel, sizeof p->xlabel, "%s", gp->xlabel);
        if (gp->ylabel[0])
            snprintf(p->ylabel, sizeof p->ylabel, "%s", gp->ylabel);
        memcpy(p->marks, gp->marks, (size_t)gp->nmarks * sizeof gp->marks[0]);
        p->nmarks = gp->nmarks;
        if (gp->xcol != 0 || p->nlines == 1)
            p->lines[0].label[0] = '\0'; /* one curve: the axes name it */
    }
}

int sd_plot_defaults(const sd_results *r, const char *dir, sd_plot_written_fn written, void *user,
                     sd_diags *d)
{
    struct stat st;
    if (mkdir(dir, 0777) != 0 && (stat(dir, &st) != 0 || !S_ISDIR(st.st_mode))) {
        sd_diags_add(d, dir, 0, 0, "cannot make the plot folder (is it a file?)");
        return SD_EIO;
    }
    pr_group *g;
    int n;
    int rc = pr_default_groups(r, &g, &n, d);
    if (rc != SD_OK)
        return rc;
    fg_figure *f = pl_new(NULL);
    char *path = malloc(strlen(dir) + 80);
    int done = 0;
    if (!f || !path)
        rc = SD_ENOMEM;
    for (int i = 0; i < n && rc == SD_OK; i++) {
        memset(f, 0, sizeof *f);
        f->width = 1200;
        f->height = 800;
        pl_group(r, &g[i], f);
        sprintf(path, "%s/%s.png", dir, g[i].stem);
        rc = fg_render(f, path, d);
        if (rc == SD_OK) {
            done++;
            if (written)
                written(user, path, g[i].what);
        }
    }
    free(path);
    free(f);
    free(g);
    return rc == SD_OK ? done : rc;
}

/* ---- simple plot: choosing the columns ---- */

/* The columns --vars names (or the kind's default), written to cols; -1 with messages. */
static int pl_select(const sd_results *r, const char *vars, int *cols, int cap, sd_diags *d)
{
    int n = 0, nc = sd_results_columns(r);
    if (!vars) {
        for (int c = 1; c < nc; c++) {
            char cn[PR_NAME];
            sd_canonical_name(sd_results_name(r, c), cn, sizeof cn);
            int take = 1;
            if (sd_results_kind_of(r) == SD_RESULTS_SRS)
                take = strstr(cn, "maximax") && !strstr(cn, "primary") && !strstr(cn, "residual");
            else if (sd_results_kind_of(r) == SD_RESULTS_TRANSMISSIBILITY)
                take = strcmp(cn, "transmissibility") == 0;
            if (take) {
                if (n == cap) {
                    sd_diags_add(d, sd_results_path(r), 0, 0,
                                 "more than %d columns to plot: choose some with --vars", cap);
                    return -1;
                }
                cols[n++] = c;
            }
        }
        return n;
    }
    char *copy = strdup(vars);
    int rc = 0;
    if (!copy)
        return -1;
    for (char *at = copy, *tok; (tok = sd_next_name(&at));) {
        if (!*tok)
            continue;
        int m = pr_match_columns(r, tok, cols + n, cap - n);
        if (m == 0) {
            sd_diags_add(d, sd_results_path(r), pr_header_line(r), 0,
                         "--vars: no column '%s' in the file", tok);
            rc = -1;
        } else if (n + m > cap) {
            sd_diags_add(d, sd_results_path(r), 0, 0, "more than %d curves to plot", cap);
            rc = -1;
            break;
        } else {
            n += m;
        }
    }
    free(copy);
    if (rc == 0 && n == 0)
        sd_diags_add(d, sd_results_path(r), 0, 0, "--vars names no column");
    return rc == 0 && n > 0 ? n : -1;
}

/* Time histories, spectra, transmissibility: curves against the first column or --x. */
static int pl_curves(const sd_results *r, const sd_plot_options *o, fg_figure *f, sd_diags *d)
{
    int cols[FG_MAX_LINES];
    int n = pl_select(r, o->vars, cols, o->panels ? PR_MAX_PANELS : FG_MAX_LINES, d);
    if (n < 0)
        return SD_EMODEL;
    int xcol = 0;
    if (o->x && (xcol = sd_results_find(r, o->x)) < 0) {
        sd_diags_add(d, sd_results_path(r), pr_header_line(r), 0,
                     "--x: no column '%s' in the file", o->x);
        return SD_EMODEL;
    }
    int logs = o->log;
    sd_results_kind kind = sd_results_kind_of(r);
    if (logs == SD_PLOT_LOG_DEFAULT)
        logs = kind == SD_RESULTS_SRS || kind == SD_RESULTS_TRANSMISSIBILITY
                   ? SD_PLOT_LOG_X | SD_PLOT_LOG_Y
                   : 0;
    f->npanels = o->panels ? n : 1;
    for (int i = 0; i < f->npanels; i++) {
        fg_panel *p = &f->panels[i];
        if (o->panels)
            pl_lines(r, p, xcol, cols + i, 1, cols, n);
        else
            pl_lines(r, p, xcol, cols, n, NULL, 0);
        p->logx = (logs & SD_PLOT_LOG_X) != 0;
        p->logy = (logs & SD_PLOT_LOG_Y) != 0;
        if (o->panels && n > 1) {
            /* the panel's title names the variable; the axis says its units */
            snprintf(p->title, sizeof p->title, "%s", sd_results_name(r, cols[i]));
            const char *u = sd_results_units(r, cols[i]);
            if (u)
                snprintf(p->ylabel, sizeof p->ylabel, "%s", u);
        }
        if (p->nlines == 1)
            p->lines[0].label[0] = '\0'; /* the axis or the title names the one curve */
    }
    return SD_OK;
}

/* ---- sensitivity bands ---- */

/* The column "stat(V)" of a stats file, or -1. */
static int pl_stat(const sd_results *r, const char *stat, const char *v)
{
    char name[PR_NAME];
    snprintf(name, sizeof name, "%.8s(%.490s)", stat, v);
    return sd_results_find(r, name);
}

static int pl_stats(const sd_results *r, const sd_plot_options *o, fg_figure *f, sd_diags *d)
{
    char vars[PR_MAX_PANELS][PR_NAME];
    int nv = 0;
    if (o->vars) {
        char *copy = strdup(o->vars);
        if (!copy)
            return SD_ENOMEM;
        for (char *at = copy, *tok; (tok = sd_next_name(&at)) && nv < PR_MAX_PANELS;)
            if (*tok)
                snprintf(vars[nv++], PR_NAME, "%.500s", tok);
        free(copy);
    } else {
        for (int c = 1; c < sd_results_columns(r) && nv < PR_MAX_PANELS; c++) {
            const char *name = sd_results_name(r, c);
            size_t len = strlen(name);
            if (strncmp(name, "p50(", 4) == 0 && len > 5 && name[len - 1] == ')')
                snprintf(vars[nv++], PR_NAME, "%.*s", (int)(len - 5), name + 4);
        }
    }
    static const char *const need[] = {"p2.5", "p25", "p50", "p75", "p97.5"};
    int cols[PR_MAX_PANELS][5];
    for (int i = 0; i < nv; i++)
        for (int k = 0; k < 5; k++)
            if ((cols[i][k] = pl_stat(r, need[k], vars[i])) < 0) {
                sd_diags_add(d, sd_results_path(r), pr_header_line(r), 0,
                             "no column '%s(%s)': a sensitivity band needs p2.5, p25, p50, p75 "
                             "and p97.5 of each variable",
                             need[k], vars[i]);
                return SD_EMODEL;
            }
    if (nv == 0) {
        sd_diags_add(d, sd_results_path(r), 0, 0, "no variable to plot");
        return SD_EMODEL;
    }
    int dcol = -1, dpanel = -1;
    if (o->data) {
        if (!o->data_column || (dcol = sd_results_find(o->data, o->data_column)) < 1) {
            sd_diags_add(d, sd_results_path(o->data), pr_header_line(o->data), 0,
                         "--data needs --column naming one of its columns%s%s%s",
                         o->data_column ? " (no column '" : "",
                         o->data_column ? o->data_column : "", o->data_column ? "')" : "");
            return SD_EMODEL;
        }
        for (int i = 0; i < nv; i++)
            if (pr_same_name(vars[i], o->data_column))
                dpanel = i;
        if (dpanel < 0 && nv == 1)
            dpanel = 0;
        if (dpanel < 0) {
            sd_diags_add(d, sd_results_path(o->data), pr_header_line(o->data), 0,
                         "--column '%s' is none of the plotted variables: name one with --vars",
                         o->data_column);
            return SD_EMODEL;
        }
    }
    const char *keys[PR_MAX_PANELS];
    unsigned rgb[PR_MAX_PANELS];
    for (int i = 0; i < nv; i++)
        keys[i] = vars[i];
    pr_colours(keys, nv, rgb);
    f->npanels = nv;
    for (int i = 0; i < nv; i++) {
        fg_panel *p = &f->panels[i];
        const double *t = sd_results_values(r, 0);
        long n = sd_results_rows(r);
        fg_band outer = {t, sd_results_values(r, cols[i][0]), sd_results_values(r, cols[i][4]),
                         n, "2.5 to 97.5 %", pr_tint(rgb[i], 0.78)};
        fg_band inner = {t, sd_results_values(r, cols[i][1]), sd_results_values(r, cols[i][3]),
                         n, "25 to 75 %", pr_tint(rgb[i], 0.5)};
        p->bands[p->nbands++] = outer;
        p->bands[p->nbands++] = inner;
        fg_line *med = &p->lines[p->nlines++];
        med->x = t;
        med->y = sd_results_values(r, cols[i][2]);
        med->n = n;
        med->rgb = rgb[i];
        med->width = 2.5;
        snprintf(med->label, sizeof med->label, "median");
        if (i == dpanel) {
            fg_line *m = &p->lines[p->nlines++];
            m->x = sd_results_values(o->data, 0);
            m->y = sd_results_values(o->data, dcol);
            m->n = sd_results_rows(o->data);
            m->rgb = PR_INK;
            m->width = 1.5;
            if (o->data_label)
                snprintf(m->label, sizeof m->label, "%s", o->data_label);
            else
                snprintf(m->label, sizeof m->label, "measured: %s",
                         sd_results_name(o->data, dcol));
        }
        pr_axis_label(r, 0, p->xlabel, sizeof p->xlabel);
        snprintf(p->ylabel, sizeof p->ylabel, "%s", vars[i]);
        int logs = o->log == SD_PLOT_LOG_DEFAULT ? 0 : o->log;
        p->logx = (logs & SD_PLOT_LOG_X) != 0;
        p->logy = (logs & SD_PLOT_LOG_Y) != 0;
    }
    return SD_OK;
}

/* ---- mode shapes ---- */

/* A column of a modes table that is a stock's magnitude: after the six figures, not a phase. */
static int pl_is_stock(const sd_results *r, int c)
{
    const char *name = sd_results_name(r, c);
    size_t n = strlen(name);
    return c >= 7 && !(n > 12 && strcmp(name + n - 12, " phase (deg)") == 0);
}

static int pl_modes(const sd_results *r, const sd_plot_options *o, fg_figure *f, sd_diags *d)
{
    int nc = sd_results_columns(r);
    long rows = sd_results_rows(r);
    int fcol = sd_results_find(r, "frequency (Hz)"), zcol = sd_results_find(r, "damping ratio");
    /* the modes drawn: the oscillatory ones, else the real ones */
    long pick[PR_MAX_PANELS];
    int np = 0;
    for (int pass = 0; pass < 2 && np == 0; pass++)
        for (long i = 0; i < rows && np < 12; i++) {
            const char *k = sd_results_label(r, i);
            if (k && strcmp(k, pass == 0 ? "oscillatory" : "real") == 0)
                pick[np++] = i;
        }
    if (np == 0) {
        sd_diags_add(d, sd_results_path(r), 0, 0, "no oscillatory or real mode to draw");
        return SD_EMODEL;
    }
    int cols[FG_MAX_BARS], n = 0;
    if (o->vars) {
        int m = pl_select(r, o->vars, cols, FG_MAX_BARS, d);
        if (m < 0)
            return SD_EMODEL;
        for (int i = 0; i < m; i++)
            if (pl_is_stock(r, cols[i]))
                cols[n++] = cols[i];
        if (n == 0) {
            sd_diags_add(d, sd_results_path(r), 0, 0, "--vars names no stock of the shapes");
            return SD_EMODEL;
        }
    } else {
        /* the stocks that take part: at least 5 % of the largest in some mode drawn */
        for (int c = 7; c < nc && n < 16; c++) {
            if (!pl_is_stock(r, c))
                continue;
            double big = 0;
            for (int k = 0; k < np; k++)
                big = fmax(big, fabs(sd_results_values(r, c)[pick[k]]));
            if (big >= 0.05)
                cols[n++] = c;
        }
    }
    const char *keys[FG_MAX_BARS];
    unsigned rgb[FG_MAX_BARS];
    for (int i = 0; i < n; i++)
        keys[i] = sd_results_name(r, cols[i]);
    pr_colours(keys, n, rgb);
    f->npanels = np;
    f->columns = np > 3 ? 2 : 1;
    for (int k = 0; k < np; k++) {
        fg_panel *p = &f->panels[k];
        long row = pick[k];
        double fr = fcol >= 0 ? sd_results_values(r, fcol)[row] : NAN;
        double z = zcol >= 0 ? sd_results_values(r, zcol)[row] : NAN;
        if (isnan(fr))
            snprintf(p->title, sizeof p->title, "mode %d (%s)", k + 1, sd_results_label(r, row));
        else
            snprintf(p->title, sizeof p->title, "mode %d: %.4g Hz, damping %.3g %%", k + 1, fr,
                     100 * z);
        snprintf(p->ylabel, sizeof p->ylabel, "shape (largest 1)");
        for (int i = 0; i < n; i++) {
            fg_bar *b = &p->bars[p->nbars++];
            double mag = sd_results_values(r, cols[i])[row];
            char phase_name[PR_NAME];
            snprintf(phase_name, sizeof phase_name, "%s phase (deg)", sd_results_name(r, cols[i]));
            /* by the exact name: the canonical form of "q[p2] phase (deg)" is "q[p2]" */
            int pc = -1;
            for (int c = 7; c < nc && pc < 0; c++)
                if (strcmp(sd_results_name(r, c), phase_name) == 0)
                    pc = c;
            double ph = pc >= 0 ? sd_results_values(r, pc)[row] : 0;
            /* a component more than 90 degrees from the largest moves against it */
            b->value = isnan(mag) ? 0 : fabs(ph) > 90 ? -mag : mag;
            b->rgb = rgb[i];
            snprintf(b->label, sizeof b->label, "%s", sd_results_name(r, cols[i]));
        }
    }
    return SD_OK;
}

int sd_plot(const sd_results *r, const sd_plot_options *o, const char *path, sd_diags *d)
{
    sd_plot_options def;
    if (!o) {
        sd_plot_options_default(&def);
        o = &def;
    }
    fg_figure *f = pl_new(o);
    if (!f)
        return SD_ENOMEM;
    int rc;
    switch (sd_results_kind_of(r)) {
    case SD_RESULTS_STATS:
        rc = pl_stats(r, o, f, d);
        break;
    case SD_RESULTS_MODES:
        rc = pl_modes(r, o, f, d);
        break;
    default:
        rc = pl_curves(r, o, f, d);
        break;
    }
    if (rc == SD_OK) {
        if (o->title)
            snprintf(f->title, sizeof f->title, "%s", o->title);
        else
            snprintf(f->title, sizeof f->title, "%s", pl_base(sd_results_path(r)));
        rc = fg_render(f, path, d);
    }
    free(f);
    return rc;
}

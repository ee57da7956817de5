/* groups.c: which columns of a run's results go together in a plot, for the default set
 * (simple run --plot) and the report's charts alike, and the words on their axes and in their
 * legends. For the SIMPLE template (known by its output names, ../shared/spec/
 * simple-template.md) the set is what an analyst reads first; for any other model, one plot
 * per variable that moves, an array's elements together. Nothing here draws. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "internal.h"

/* ---- legends and axis labels ---- */

/* Cuts subscripts "p1,x" into at most 8 parts, in place. */
static int gr_parts(char *subs, char **parts)
{
    int n = 0;
    for (char *p = subs; n < 8;) {
        parts[n++] = p;
        char *c = strchr(p, ',');
        if (!c)
            break;
        *c = '\0';
        p = c + 1;
        while (*p == ' ')
            p++;
    }
    return n;
}

void pr_series_key(const sd_results *r, const int *cols, int n, int i, char *buf, size_t size)
{
    const char *name = sd_results_name(r, cols[i]);
    char base[PR_NAME], subs[PR_NAME], b2[PR_NAME], s2[PR_NAME];
    if (sd_results_kind_of(r) != SD_RESULTS_HISTORY ||
        pr_split_element(name, base, sizeof base, subs, sizeof subs) != 0 || !subs[0]) {
        snprintf(buf, size, "%s", name);
        return;
    }
    if (n == 1) { /* a lone element: its subscripts, as it is called among its array's */
        snprintf(buf, size, "%s", subs);
        return;
    }
    /* every curve an element of the same array: the subscripts that differ tell them apart */
    int same = 1, drop[8] = {0};
    char *parts[8], *other[8];
    int np = gr_parts(subs, parts);
    for (int k = 0; k < n && same; k++) {
        if (pr_split_element(sd_results_name(r, cols[k]), b2, sizeof b2, s2, sizeof s2) != 0 ||
            !pr_same_name(b2, base)) {
            same = 0;
            break;
        }
        if (gr_parts(s2, other) != np) {
            same = 0;
            break;
        }
        for (int j = 0; j < np; j++)
            drop[j] |= (strcmp(other[j], parts[j]) != 0) << 1; /* bit 1: differs somewhere */
    }
    if (!same) {
        snprintf(buf, size, "%s", name);
        return;
    }
    size_t len = 0;
    buf[0] = '\0';
    for (int j = 0; j < np; j++)
        if (drop[j] & 2)
            len += (size_t)snprintf(buf + len, len < size ? size - len : 0, "%s%s",
                                    len ? "," : "", parts[j]);
    if (!buf[0])
        snprintf(buf, size, "%s", name);
}

void pr_curve_keys(const sd_results *r, const int *cols, int n, const int *all, int nall,
                   char (*keys)[PR_KEY], unsigned *rgb)
{
    const int *kc = n > 1 || !all ? cols : all;
    int kn = n > 1 || !all ? n : nall;
    if (kn > PR_MAX_PANELS * PR_MAX_LINES)
        kn = PR_MAX_PANELS * PR_MAX_LINES;
    char (*k)[PR_KEY] = malloc((size_t)kn * sizeof *k);
    const char **kp = malloc((size_t)kn * sizeof *kp);
    unsigned *c = malloc((size_t)kn * sizeof *c);
    for (int i = 0; i < n; i++) { /* without memory: the names, in ink */
        snprintf(keys[i], PR_KEY, "%s", sd_results_name(r, cols[i]));
        rgb[i] = PR_INK;
    }
    if (k && kp && c) {
        for (int j = 0; j < kn; j++) {
            pr_series_key(r, kc, kn, j, k[j], PR_KEY);
            kp[j] = k[j];
        }
        pr_colours(kp, kn, c);
        for (int i = 0; i < n; i++)
            for (int j = 0; j < kn; j++)
                if (kc[j] == cols[i]) {
                    snprintf(keys[i], PR_KEY, "%s", k[j]);
                    rgb[i] = c[j];
                    break;
                }
    }
    free(k);
    free(kp);
    free(c);
}

void pr_values_label(const sd_results *r, const int *cols, int n, char *buf, size_t size)
{
    char base[PR_NAME], subs[PR_NAME], b2[PR_NAME], s2[PR_NAME];
    const char *units = sd_results_units(r, cols[0]);
    int same_units = 1, same_base = sd_results_kind_of(r) == SD_RESULTS_HISTORY;
    pr_split_element(sd_results_name(r, cols[0]), base, sizeof base, subs, sizeof subs);
    for (int k = 1; k < n; k++) {
        const char *u = sd_results_units(r, cols[k]);
        same_units &= (!u && !units) || (u && units && strcmp(u, units) == 0);
        pr_split_element(sd_results_name(r, cols[k]), b2, sizeof b2, s2, sizeof s2);
        same_base &= pr_same_name(b2, base);
    }
    const char *what = n == 1 ? sd_results_name(r, cols[0]) : same_base ? base : "value";
    if (n == 1 && sd_results_kind_of(r) == SD_RESULTS_HISTORY && subs[0] && same_base)
        what = sd_results_name(r, cols[0]);
    if (units && same_units && sd_results_kind_of(r) == SD_RESULTS_HISTORY)
        snprintf(buf, size, "%s (%s)", what, units);
    else if (units && same_units && n > 1)
        snprintf(buf, size, "%s (%s)", what, units);
    else
        snprintf(buf, size, "%s", what);
}

/* ---- the SIMPLE template's set ---- */

/* The template's Dir, Point and MountType elements, as its spec names them. */
static const char *const gr_dirs[] = {"x", "y", "z"};
static const char *const gr_types[] = {"base", "sway", "type3", "type4"};

static int gr_col(const sd_results *r, const char *fmt, const char *a, const char *b)
{
    char name[PR_NAME];
    snprintf(name, sizeof name, fmt, a, b);
    return sd_results_find(r, name);
}

/* The last value of a column: the envelope and the counts are read in the last row. */
static double gr_last(const sd_results *r, int c)
{
    return sd_results_values(r, c)[sd_results_rows(r) - 1];
}

static int gr_varies(const sd_results *r, int c)
{
    const double *v = sd_results_values(r, c);
    for (long i = 1; i < sd_results_rows(r); i++)
        if (!(v[i] == v[0]))
            return 1;
    return 0;
}

static pr_group *gr_add(pr_group **g, int *n, int *cap)
{
    if (SD_GROW(*g, *cap, *n + 1) != 0)
        return NULL;
    pr_group *x = &(*g)[(*n)++];
    memset(x, 0, sizeof *x);
    return x;
}

/* CG acceleration, corner accelerations, relative displacements with the envelope. */
static int gr_template_motion(const sd_results *r, pr_group **g, int *n, int *cap)
{
    int c[3], k = 0;
    for (int d = 0; d < 3; d++)
        if ((c[k] = gr_col(r, "cg acceleration[%s]%s", gr_dirs[d], "")) > 0)
            k++;
    if (k > 0) {
        pr_group *x = gr_add(g, n, cap);
        if (!x)
            return -1;
        snprintf(x->stem, sizeof x->stem, "cg-acceleration");
        snprintf(x->title, sizeof x->title, "Acceleration at the centre of gravity");
        snprintf(x->what, sizeof x->what, "cg acceleration, x, y and z");
        x->npanels = 1;
        memcpy(x->panels[0].ycols, c, (size_t)k * sizeof c[0]);
        x->panels[0].ny = k;
    }
    static const struct {
        const char *fmt, *stem, *title, *what;
    } kinds[] = {
        {"point acceleration[p%s,%s]", "corner-acceleration", "Accelerations at the points",
         "point acceleration, a panel per direction"},
        {"point relative displacement[p%s,%s]", "relative-displacement",
         "Relative displacements at the points, with the excursion envelope",
         "point relative displacement and the excursion envelope, a panel per direction"},
    };
    for (int kind = 0; kind < 2; kind++) {
        pr_group *x = NULL;
        for (int d = 0; d < 3; d++) {
            int cols[PR_MAX_LINES], m = 0;
            for (int p = 1; p <= 22 && m < PR_MAX_LINES; p++) {
                char num[8];
                snprintf(num, sizeof num, "%d", p);
                int col = gr_col(r, kinds[kind].fmt, num, gr_dirs[d]);
                if (col > 0)
                    cols[m++] = col;
            }
            if (m == 0)
                continue;
            if (!x && !(x = gr_add(g, n, cap)))
                return -1;
            snprintf(x->stem, sizeof x->stem, "%s", kinds[kind].stem);
            snprintf(x->title, sizeof x->title, "%s", kinds[kind].title);
            snprintf(x->what, sizeof x->what, "%s", kinds[kind].what);
            pr_panel *pn = &x->panels[x->npanels++];
            snprintf(pn->title, sizeof pn->title, "%s", gr_dirs[d]);
            memcpy(pn->ycols, cols, (size_t)m * sizeof cols[0]);
            pn->ny = m;
            if (kind == 1) {
                /* the envelope: the excursion columns' last row, else the plotted extremes */
                int hi = gr_col(r, "excursion max[%s]%s", gr_dirs[d], "");
                int lo = gr_col(r, "excursion min[%s]%s", gr_dirs[d], "");
                double vhi = -INFINITY, vlo = INFINITY;
                const char *label = "excursion envelope";
                if (hi > 0 && lo > 0) {
                    vhi = gr_last(r, hi);
                    vlo = gr_last(r, lo);
                } else {
                    label = "envelope of the saved rows";
                    for (int j = 0; j < m; j++) {
                        const double *v = sd_results_values(r, cols[j]);
                        for (long i = 0; i < sd_results_rows(r); i++) {
                            vhi = fmax(vhi, v[i]);
                            vlo = fmin(vlo, v[i]);
                        }
                    }
                }
                pr_mark mk = {vhi, 0, ""};
                snprintf(mk.label, sizeof mk.label, "%s", label);
                pn->marks[pn->nmarks++] = mk;
                mk.at = vlo;
                pn->marks[pn->nmarks++] = mk;
            }
        }
    }
    return 0;
}

/* Each active mount's CT force against its CT deflection, with its strokes. */
static int gr_template_mounts(const sd_results *r, pr_group **g, int *n, int *cap)
{
    pr_group *x = NULL;
    for (int m = 1; m <= 22; m++) {
        char mn[8];
        snprintf(mn, sizeof mn, "m%d", m);
        int def = gr_col(r, "mount deflection[%s,%s]", mn, "ct");
        int force = gr_col(r, "mount force[%s,%s]", mn, "ct");
        if (def <= 0 || force <= 0)
            continue;
        double active, type;
        char name[PR_NAME];
        snprintf(name, sizeof name, "mount active[%s]", mn);
        /* an empty location has nothing to show; without the flag, one that never moved */
        if (sd_results_constant(r, name, &active) == 0 ? active == 0 : !gr_varies(r, def))
            continue;
        if (x && x->npanels == PR_MAX_PANELS)
            break;
        if (!x && !(x = gr_add(g, n, cap)))
            return -1;
        snprintf(x->stem, sizeof x->stem, "mount-force-deflection");
        snprintf(x->title, sizeof x->title, "Mount CT force against deflection, with the strokes");
        snprintf(x->what, sizeof x->what,
                 "each active mount's CT force against its deflection and its strokes");
        pr_panel *pn = &x->panels[x->npanels++];
        snprintf(pn->title, sizeof pn->title, "%s", mn);
        pn->xcol = def;
        pn->ycols[0] = force;
        pn->ny = 1;
        const char *du = sd_results_units(r, def), *fu = sd_results_units(r, force);
        snprintf(pn->xlabel, sizeof pn->xlabel, "CT deflection%s%s%s", du ? " (" : "",
                 du ? du : "", du ? ")" : "");
        snprintf(pn->ylabel, sizeof pn->ylabel, "CT force%s%s%s", fu ? " (" : "", fu ? fu : "",
                 fu ? ")" : "");
        snprintf(name, sizeof name, "mount type[%s]", mn);
        if (sd_results_constant(r, name, &type) != 0 || !(type >= 1 && type <= 4))
            continue;
        const char *t = gr_types[(int)type - 1];
        double sc, st;
        snprintf(name, sizeof name, "stroke compression[%s]", t);
        if (sd_results_constant(r, name, &sc) == 0) {
            pr_mark mk = {sc, 1, ""};
            snprintf(mk.label, sizeof mk.label, "compression stroke: bottoming");
            pn->marks[pn->nmarks++] = mk;
        }
        snprintf(name, sizeof name, "stroke tension[%s]", t);
        if (sd_results_constant(r, name, &st) == 0) {
            pr_mark mk = {-st, 1, ""};
            snprintf(mk.label, sizeof mk.label, "tension stroke: topping");
            pn->marks[pn->nmarks++] = mk;
        }
        snprintf(pn->title, sizeof pn->title, "%s (%s)", mn, t);
    }
    return 0;
}

/* ---- any model ---- */

/* One group per variable that moves, an array's elements together (ten a panel), in file
 * order, the first SD_PLOT_DEFAULT_MAX of them. */
static int gr_generic(const sd_results *r, pr_group **g, int *n, int *cap)
{
    int nc = sd_results_columns(r);
    unsigned char *done = calloc((size_t)nc, 1);
    if (!done)
        return -1;
    char base[PR_NAME], subs[PR_NAME], b2[PR_NAME], s2[PR_NAME];
    int groups = 0;
    for (int c = 1; c < nc && groups < SD_PLOT_DEFAULT_MAX; c++) {
        if (done[c])
            continue;
        pr_split_element(sd_results_name(r, c), base, sizeof base, subs, sizeof subs);
        int cols[PR_MAX_PANELS * 10], m = 0, moves = 0;
        for (int k = c; k < nc; k++) {
            if (done[k])
                continue;
            pr_split_element(sd_results_name(r, k), b2, sizeof b2, s2, sizeof s2);
            if (k != c && (!subs[0] || !s2[0] || !pr_same_name(b2, base)))
                continue;
            done[k] = 1;
            if (m < (int)(sizeof cols / sizeof cols[0]))
                cols[m++] = k;
            moves |= gr_varies(r, k);
        }
        if (!moves)
            continue;
        pr_group *x = gr_add(g, n, cap);
        if (!x) {
            free(done);
            return -1;
        }
        groups++;
        const char *title = subs[0] ? base : sd_results_name(r, c);
        /* a file name from the variable's name: letters and digits, the rest '-' */
        size_t j = 0;
        for (const char *p = title; *p && j + 1 < sizeof x->stem; p++) {
            unsigned char ch = (unsigned char)*p;
            int ok = (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') ||
                     (ch >= '0' && ch <= '9');
            if (ok)
                x->stem[j++] = (char)(ch >= 'A' && ch <= 'Z' ? ch - 'A' + 'a' : ch);
            else if (j > 0 && x->stem[j - 1] != '-')
                x->stem[j++] = '-';
        }
        while (j > 0 && x->stem[j - 1] == '-')
            j--;
        x->stem[j] = '\0';
        if (!x->stem[0])
            snprintf(x->stem, sizeof x->stem, "column-%d", c % 100000);
        snprintf(x->title, sizeof x->title, "%.190s", title);
        snprintf(x->what, sizeof x->what, "%.180s%s", title, subs[0] ? ", every element" : "");
        for (int k = 0; k < m; k += 10) {
            pr_panel *pn = &x->panels[x->npanels++];
            pn->ny = m - k < 10 ? m - k : 10;
            memcpy(pn->ycols, cols + k, (size_t)pn->ny * sizeof cols[0]);
        }
    }
    free(done);
    return 0;
}

/* Two groups may not share a file name: a second "a-b" becomes "a-b-2". */
static void gr_unique_stems(pr_group *g, int n)
{
    for (int i = 1; i < n; i++) {
        char stem[64];
        snprintf(stem, sizeof stem, "%s", g[i].stem);
        for (int k = 2, clash = 1; clash && k < 1000; k++) {
            clash = 0;
            for (int j = 0; j < i; j++)
                clash |= strcmp(g[j].stem, g[i].stem) == 0;
            if (clash)
                snprintf(g[i].stem, sizeof g[i].stem, "%.56s-%d", stem, k % 1000);
        }
    }
}

int pr_default_groups(const sd_results *r, pr_group **out, int *n, sd_diags *d)
{
    pr_group *g = NULL;
    int cap = 0;
    int count = 0, rc = 0;
    *out = NULL;
    *n = 0;
    if (sd_results_kind_of(r) != SD_RESULTS_HISTORY) {
        sd_diags_add(d, sd_results_path(r), 0, 0,
                     "not a run's results (a %s table): its plots come from simple plot",
                     sd_results_kind_name(sd_results_kind_of(r)));
        return SD_EMODEL;
    }
    rc = gr_template_motion(r, &g, &count, &cap);
    if (rc == 0)
        rc = gr_template_mounts(r, &g, &count, &cap);
    if (rc == 0 && count == 0)
        rc = gr_generic(r, &g, &count, &cap);
    if (rc != 0) {
        free(g);
        sd_diags_add(d, sd_results_path(r), 0, 0, "out of memory");
        return SD_ENOMEM;
    }
    gr_unique_stems(g, count);
    *out = g;
    *n = count;
    return SD_OK;
}

/* template.c: the mount library's binding to the SIMPLE template (models/simple/): a part
 * goes into a model's mount type TYPE as its three curves in the graphical functions
 * `LD curve[TYPE, roll|shear|ct]`, its damping in `percent Cr[TYPE, axis]`, its Eq. 11
 * stiffness deflections in `stiffness deflection[TYPE, axis]`, its strokes in
 * `stroke compression[TYPE]` and `stroke tension[TYPE]`: in memory for one run
 * (sd_mount_apply_model, then sd_mount_apply_sim), one setting at a time for a caller that
 * puts a part into many simulations (sd_mount_each), or into a new XMILE file through the
 * engine's one XML policy (sd_mount_apply_file, by sd_xmile_rewrite); and the checks of the
 * values a template model should not run with (sd_template_check...). These names of the
 * template are written here and nowhere else in C.
 */
#include "shock.h"

#include "binding.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- the model's mount types ---- */

/* The MountType elements of m (from the columns of `stroke compression`) as "a, b, c" into
 * buf; how many. */
static int tp_types(const sd_model *m, char *buf, size_t size)
{
    int count = 0, first = sd_model_find_columns(m, "stroke compression", &count);
    buf[0] = '\0';
    size_t len = 0;
    for (int i = 0; first >= 0 && i < count; i++) {
        const char *name = sd_model_var_name(m, first + i);
        const char *lb = strchr(name, '['), *rb = lb ? strchr(lb, ']') : NULL;
        if (!lb || !rb)
            continue;
        len += (size_t)snprintf(buf + len, len < size ? size - len : 0, "%s%.*s", i ? ", " : "",
                                (int)(rb - lb - 1), lb + 1);
        if (len >= size)
            break;
    }
    return first >= 0 ? count : 0;
}

int sd_mount_check_type(const sd_model *m, const char *type, sd_diags *d)
{
    char name[256], types[1024];
    snprintf(name, sizeof name, "stroke compression[%s]", type);
    if (sd_model_find_var(m, name) >= 0)
        return 0;
    if (tp_types(m, types, sizeof types) > 0)
        sd_diags_add(d, NULL, 0, 0, "--mount: '%s' is not a MountType of the model (its mount "
                                    "types are %s)", type, types);
    else
        sd_diags_add(d, NULL, 0, 0, "--mount: the model has no 'stroke compression[MountType]' "
                                    "(it is not a SIMPLE template model)");
    return -1;
}

/* The constants a part sets: name into buf, value returned; k from 0 while it returns 1. */
static int tp_constant(const char *type, const sd_mount *p, int k, char *buf, size_t size,
                       double *value)
{
    if (k < 2 * SD_MOUNT_AXES) {
        const char *axis = sd_mount_axis_name((sd_mount_axis)(k % SD_MOUNT_AXES));
        int damping = k < SD_MOUNT_AXES;
        snprintf(buf, size, "%s[%s, %s]", damping ? "percent Cr" : "stiffness deflection", type,
                 axis);
        *value = damping ? p->axis[k % SD_MOUNT_AXES].damping : p->axis[k % SD_MOUNT_AXES].dn;
        return 1;
    }
    if (k == 2 * SD_MOUNT_AXES) {
        snprintf(buf, size, "stroke compression[%s]", type);
        *value = p->stroke_compression;
        return 1;
    }
    if (k == 2 * SD_MOUNT_AXES + 1) {
        snprintf(buf, size, "stroke tension[%s]", type);
        *value = p->stroke_tension;
        return 1;
    }
    return 0;
}

int sd_mount_each(const char *type, const sd_mount *p,
                  int (*constant)(void *user, const char *name, double value),
                  int (*table)(void *user, const char *name, const double *x, const double *y,
                               int n),
                  void *user)
{
    char name[256];
    for (int ax = 0; table && ax < SD_MOUNT_AXES; ax++) {
        snprintf(name, sizeof name, "LD curve[%s, %s]", type,
                 sd_mount_axis_name((sd_mount_axis)ax));
        const sd_mount_curve *c = &p->axis[ax];
        int rc = table(user, name, c->d, c->f, c->n);
        if (rc != SD_OK)
            return rc;
    }
    double v;
    for (int k = 0; constant && tp_constant(type, p, k, name, sizeof name, &v); k++) {
        int rc = constant(user, name, v);
        if (rc != SD_OK)
            return rc;
    }
    return SD_OK;
}

/* Where sd_mount_apply_model and sd_mount_apply_sim put what sd_mount_each gives. */
typedef struct {
    sd_model *m;   /* the model whose tables change */
    sd_sim *s;     /* the simulation whose constants change */
    sd_diags *d;
} tp_into;

static int tp_model_table(void *user, const char *name, const double *x, const double *y, int n)
{
    tp_into *to = user;
    return sd_model_replace_gf(to->m, name, x, y, n, to->d);
}

static int tp_sim_constant(void *user, const char *name, double value)
{
    tp_into *to = user;
    return sd_sim_set(to->s, name, value, to->d);
}

int sd_mount_apply_model(sd_model *m, const char *type, const sd_mount *p, sd_diags *d)
{
    if (sd_mount_check_type(m, type, d) != 0)
        return SD_EMODEL;
    tp_into to = {m, NULL, d};
    return sd_mount_each(type, p, NULL, tp_model_table, &to);
}

int sd_mount_apply_sim(sd_sim *s, const char *type, const sd_mount *p, sd_diags *d)
{
    tp_into to = {NULL, s, d};
    return sd_mount_each(type, p, tp_sim_constant, NULL, &to);
}

/* ---- writing a new model file ---- */

void ml_part_edit_make(ml_part_edit *e, const char *type, const sd_mount *p)
{
    int k = 0;
    for (int ax = 0; ax < SD_MOUNT_AXES; ax++, k++) {
        const sd_mount_curve *c = &p->axis[ax];
        snprintf(e->subs[k], sizeof e->subs[k], "%s, %s", type,
                 sd_mount_axis_name((sd_mount_axis)ax));
        e->ch[k] = (sd_xmile_change){"LD curve", e->subs[k], NULL, c->d, c->f, c->n};
    }
    char name[256];
    double v;
    for (int j = 0; tp_constant(type, p, j, name, sizeof name, &v); j++, k++) {
        /* "percent Cr[base, roll]": the variable and the element's subscript */
        char *lb = strchr(name, '['), *rb = strrchr(name, ']');
        *lb = *rb = '\0';
        snprintf(e->vars[k], sizeof e->vars[k], "%.60s", name);
        snprintf(e->subs[k], sizeof e->subs[k], "%s", lb + 1);
        sd_format_double(e->nums[k], sizeof e->nums[k], v);
        e->ch[k] = (sd_xmile_change){e->vars[k], e->subs[k], e->nums[k], NULL, NULL, 0};
    }
}

int sd_mount_apply_file(const char *in, const char *out, int n, const char *const *types,
                        const sd_mount *const *parts, sd_diags *d)
{
    ml_part_edit *e = malloc((size_t)(n ? n : 1) * sizeof *e);
    sd_xmile_change *ch = calloc((size_t)(n ? n : 1) * ML_PART_EDITS, sizeof *ch);
    int rc = SD_ENOMEM;
    if (e && ch) {
        for (int i = 0; i < n; i++) {
            ml_part_edit_make(&e[i], types[i], parts[i]);
            memcpy(ch + (size_t)i * ML_PART_EDITS, e[i].ch, sizeof e[i].ch);
        }
        rc = sd_xmile_rewrite(in, out, ch, n * ML_PART_EDITS, "mounts apply", d);
    }
    free(e);
    free(ch);
    return rc;
}

/* ---- values outside physical sense ---- */

/* The value of the constant called name in s, or NaN when there is none. */
static double tp_value_of(const sd_model *m, const sd_sim *s, const char *name)
{
    int count, col = sd_model_find_columns(m, name, &count);
    double v;
    return col >= 0 && count == 1 && sd_sim_constant(s, col, &v) ? v : NAN;
}

int sd_template_check(const sd_model *m, const sd_sim *s, const char *file, sd_diags *d)
{
    int count, first = sd_model_find_columns(m, "percent Cr", &count);
    double w = tp_value_of(m, s, "cabinet weight");
    if (first < 0 || isnan(w))
        return SD_OK; /* not the template: nothing here applies */
    int rc = SD_OK;
    if (!(w > 0)) {
        /* the static-equilibrium solve would fail without saying why ("KINSOL: ...") */
        sd_diags_add(d, file, 0, 0, "cabinet weight = %g lbf: a weight must be positive", w);
        rc = SD_EMODEL;
    }
    for (int i = 0; i < count; i++) {
        double z;
        if (sd_sim_constant(s, first + i, &z) && z >= 1)
            sd_diags_warning(d, file, 0, 0,
                             "%s = %g is %g %% of critical damping: percent Cr is a fraction of "
                             "critical (%g for %g %%); isolators are damped about 0.05 to 0.3",
                             sd_model_var_name(m, first + i), z, 100 * z, z / 100, z);
    }
    return rc;
}

int sd_template_check_start(const sd_model *m, const double *values, int n, const char *file,
                            sd_diags *d)
{
    int ntypes, types = sd_model_find_columns(m, "stroke compression", &ntypes);
    int nt, tension = sd_model_find_columns(m, "stroke tension", &nt);
    int nmounts, active = sd_model_find_columns(m, "mount active", &nmounts);
    int nk, kind = sd_model_find_columns(m, "mount type", &nk);
    int nd, defl = sd_model_find_columns(m, "mount deflection", &nd);
    if (types < 0 || tension < 0 || active < 0 || kind < 0 || defl < 0 || nt != ntypes ||
        nk != nmounts || nd != 3 * nmounts)
        return 0; /* not the template */
    int said = 0;
    for (int i = 0; i < nmounts; i++) {
        int t = (int)values[kind + i] - 1, ct = defl + 3 * i + SD_MOUNT_CT;
        if (!(values[active + i] > 0.5) || t < 0 || t >= ntypes || ct >= n)
            continue;
        double x = values[ct], sc = values[types + t], st = values[tension + t];
        const char *name = sd_model_var_name(m, ct);
        if (x > sc) /* compression is positive along CT */
            sd_diags_warning(d, file, 0, 0,
                             "%s = %.4g in at rest, beyond the %.4g in compression stroke of its "
                             "type (%s): the cabinet starts on the stops; a lighter cabinet or a "
                             "stiffer mount is needed",
                             name, x, sc, sd_model_var_name(m, types + t));
        else if (-x > st)
            sd_diags_warning(d, file, 0, 0,
                             "%s = %.4g in at rest, beyond the %.4g in tension stroke of its type "
                             "(%s): the mount starts on its stops",
                             name, x, st, sd_model_var_name(m, tension + t));
        else
            continue;
        said++;
    }
    return said;
}

/* 1 when a table's heading (its unit in brackets or parentheses, or its words) says it holds
 * an acceleration. */
static int tp_is_acceleration(const char *head)
{
    static const char *const units[] = {"g", "gs", "g's", "in/s2", "in/s^2", "in/sec2",
                                        "in/sec^2", "m/s2", "m/s^2", "ft/s2", "ft/s^2"};
    char low[256];
    size_t n = 0;
    for (const char *p = head; *p && n + 1 < sizeof low; p++)
        low[n++] = (char)tolower((unsigned char)*p);
    low[n] = '\0';
    if (strstr(low, "acc"))
        return 1;
    const char *open = strpbrk(low, "[(");
    if (!open)
        return 0;
    char unit[64];
    size_t k = 0;
    for (const char *p = open + 1; *p && *p != ']' && *p != ')' && k + 1 < sizeof unit; p++)
        if (*p != ' ')
            unit[k++] = *p;
    unit[k] = '\0';
    for (size_t u = 0; u < sizeof units / sizeof units[0]; u++)
        if (strcmp(unit, units[u]) == 0)
            return 1;
    return 0;
}

int sd_template_check_input(const char *input, const char *heading, const char *file,
                            sd_diags *d)
{
    char canon[128];
    sd_canonical_name(input, canon, sizeof canon);
    static const char *const velocities[] = {"input_vx", "input_vy", "input_vz"};
    int velocity = 0;
    for (size_t k = 0; k < 3; k++)
        velocity |= strcmp(canon, velocities[k]) == 0;
    if (!velocity || !heading || !tp_is_acceleration(heading))
        return 0;
    sd_diags_warning(d, file, 1, 0,
                     "%s takes a foundation velocity (in/s), and the column '%s' looks like an "
                     "acceleration: make a velocity record from it with simple input import %s "
                     "--column '%s' --units g|in/s2 -o velocity.csv",
                     input, heading, file, heading);
    return 1;
}

/* ---- the summary of a run ---- */

/* v, with -0 as 0: a results file writes -0 as 0, and the table of a run must read as the
 * table of its file. */
static double tp_unsigned_zero(double v) { return v == 0 ? 0.0 : v; }

/* The column of names (n, canonical in canon) called name, or -1. */
static int tp_column(char (*canon)[256], int n, const char *name)
{
    char want[256];
    sd_canonical_name(name, want, sizeof want);
    for (int i = 0; i < n; i++)
        if (strcmp(canon[i], want) == 0)
            return i;
    return -1;
}

/* A part of the table starts: a blank line before it, and one more counted. */
static const char *tp_part(int *parts)
{
    ++*parts;
    return "\n";
}

int sd_template_summary(const sd_peaks *p, const char *const *names, int n, FILE *out)
{
    char(*canon)[256] = malloc((size_t)(n > 0 ? n : 1) * sizeof *canon);
    if (!canon || sd_peaks_rows(p) == 0) {
        free(canon);
        return 0;
    }
    for (int i = 0; i < n; i++)
        sd_canonical_name(names[i], canon[i], sizeof canon[i]);
    char key[128], end[32];
    sd_format_double(end, sizeof end, sd_peaks_end(p));
    int parts = 0;
    for (int k = 1;; k++) { /* the points, as many as the model has */
        int col[3];
        for (int a = 0; a < 3; a++) {
            snprintf(key, sizeof key, "point acceleration[p%d,%c]", k, "xyz"[a]);
            col[a] = tp_column(canon, n, key);
        }
        if (col[0] < 0 || col[1] < 0 || col[2] < 0)
            break;
        if (k == 1)
            fprintf(out, "%sPeak accelerations at the corners (g, largest / smallest), over %s s:\n"
                         "  %-6s %15s %15s %15s\n",
                    tp_part(&parts), end, "point", "x", "y", "z");
        fprintf(out, "  p%-5d", k);
        for (int a = 0; a < 3; a++)
            fprintf(out, " %6.2f / %6.2f", tp_unsigned_zero(sd_peaks_get(p, col[a])->max),
                    tp_unsigned_zero(sd_peaks_get(p, col[a])->min));
        fprintf(out, "\n");
    }
    for (int a = 0, env = 0; a < 3; a++) {
        snprintf(key, sizeof key, "excursion max[%c]", "xyz"[a]);
        int hi = tp_column(canon, n, key);
        snprintf(key, sizeof key, "excursion min[%c]", "xyz"[a]);
        int lo = tp_column(canon, n, key);
        if (hi < 0 || lo < 0)
            continue;
        if (!env++)
            fprintf(out, "%sExcursion envelope (relative displacement over the points, static + "
                         "dynamic, in):\n",
                    tp_part(&parts));
        /* the envelope's stocks only grow: their last values are the run's extremes */
        fprintf(out, "  %c: %+.3f to %+.3f\n", "xyz"[a], tp_unsigned_zero(sd_peaks_get(p, lo)->last),
                tp_unsigned_zero(sd_peaks_get(p, hi)->last));
    }
    int said = 0;
    for (int k = 1;; k++) {
        snprintf(key, sizeof key, "mount active[m%d]", k);
        int act = tp_column(canon, n, key);
        snprintf(key, sizeof key, "mount deflection[m%d,ct]", k);
        int dc = tp_column(canon, n, key);
        if (act < 0 || dc < 0)
            break;
        snprintf(key, sizeof key, "bottoming count[m%d]", k);
        int b = tp_column(canon, n, key);
        snprintf(key, sizeof key, "topping count[m%d]", k);
        int t = tp_column(canon, n, key);
        if (!(sd_peaks_get(p, act)->last > 0.5))
            continue;
        if (!said++)
            fprintf(out, "%sMounts (active ones): peak CT deflection (in)%s:\n",
                    tp_part(&parts), b >= 0 && t >= 0 ? ", bottoming and topping counts" : "");
        fprintf(out, "  m%-3d CT %+.3f to %+.3f", k, tp_unsigned_zero(sd_peaks_get(p, dc)->min),
                tp_unsigned_zero(sd_peaks_get(p, dc)->max));
        if (b >= 0 && t >= 0)
            fprintf(out, "   bottomed %.0f, topped %.0f", sd_peaks_get(p, b)->last,
                    sd_peaks_get(p, t)->last);
        fprintf(out, "\n");
    }
    free(canon);
    return parts;
}

/* ---- --input: a multi-column record of the foundation's motion ---- */

/* The template's inputs, in the record's column names and as graphical functions. */
static const char *const tp_components[6] = {"vx", "vy", "vz", "wx", "wy", "wz"};

/* The cells of line (comma, semicolon or tab between them; quotes and blanks around a cell
 * dropped), cut in place into cells (cap); how many. */
static int tp_cells(char *line, char **cells, int cap)
{
    int n = 0;
    line[strcspn(line, "\r\n")] = '\0';
    for (char *p = line; n < cap;) {
        char *end = p + strcspn(p, ",;\t");
        int last = *end == '\0';
        *end = '\0';
        while (*p == ' ' || *p == '"')
            p++;
        for (char *q = end; q > p && (q[-1] == ' ' || q[-1] == '"');)
            *--q = '\0';
        cells[n++] = p;
        if (last)
            break;
        p = end + 1;
    }
    return n;
}

/* The component (0..5) a column heading names ("vz", "input vz", "VZ [in/s]"), or -1. */
static int tp_component(const char *heading)
{
    char low[64];
    size_t n = 0;
    for (const char *p = heading; *p && n + 1 < sizeof low; p++)
        low[n++] = (char)tolower((unsigned char)*p);
    low[n] = '\0';
    const char *p = strncmp(low, "input", 5) == 0 ? low + 5 : low;
    p += strspn(p, " _");
    size_t len = strcspn(p, " [(");
    for (int k = 0; k < 6; k++)
        if (len == 2 && strncmp(p, tp_components[k], 2) == 0)
            return k;
    return -1;
}

/* 1 when s is a number and nothing else. */
static int tp_number(const char *s, double *x)
{
    char *end;
    *x = strtod(s, &end);
    return end != s && *end == '\0' && isfinite(*x);
}

int sd_template_input(sd_model *m, const char *file, sd_diags *d)
{
    char gf[32];
    for (int k = 0; k < 6; k++) {
        snprintf(gf, sizeof gf, "input %s", tp_components[k]);
        const double *x, *y;
        if (sd_model_gf_points(m, gf, &x, &y) < 0) {
            sd_diags_add(d, file, 0, 0, "--input: the model has no graphical function '%s': "
                                        "--input is for the SIMPLE template's inputs", gf);
            return SD_EMODEL;
        }
    }
    FILE *f = fopen(file, "r");
    if (!f) {
        sd_diags_add(d, file, 0, 0, "--input: cannot read the record: %s", strerror(errno));
        return SD_EMODEL;
    }
    enum { CAP = 8 };
    char head[1024] = "", line[1024];
    char *names[CAP], *unit[CAP] = {0}, *cells[CAP];
    double *col[CAP] = {0};
    int ncols = 0, nrows = 0, cap = 0, lineno = 0, rc = SD_OK, which[CAP], units = 0;
    while (fgets(head, sizeof head, f)) { /* the header: the first line not a comment */
        lineno++;
        if (head[0] != '#' && head[strspn(head, " \t\r\n")] != '\0') {
            ncols = tp_cells(head, names, CAP);
            break;
        }
    }
    if (ncols < 2) {
        sd_diags_add(d, file, lineno, 0, "--input: a record has a header row, time then vx, vy, "
                                         "vz, wx, wy or wz");
        fclose(f);
        return SD_EMODEL;
    }
    for (int c = 1; c < ncols; c++) {
        which[c] = tp_component(names[c]);
        for (int e = 1; e < c && which[c] >= 0; e++)
            if (which[e] == which[c]) {
                sd_diags_add(d, file, lineno, 0, "--input: columns '%s' and '%s' are both %s",
                             names[e], names[c], tp_components[which[c]]);
                rc = SD_EMODEL;
            }
        if (which[c] < 0) {
            const char *near = sd_suggest(names[c], tp_components, 6);
            sd_diags_add(d, file, lineno, 0, "--input: column '%s' is none of vx, vy, vz, wx, wy, "
                                             "wz%s%s%s", names[c], near ? "; did you mean '" : "",
                         near ? near : "", near ? "'?" : "");
            rc = SD_EMODEL;
        }
    }
    while (rc == SD_OK && fgets(line, sizeof line, f)) {
        lineno++;
        if (line[0] == '#' || line[strspn(line, " \t\r\n")] == '\0')
            continue;
        double v;
        int n = tp_cells(line, cells, CAP);
        if (nrows == 0 && !units && n > 0 && !tp_number(cells[0], &v)) {
            /* a units row ("s,in/s,rad/s") */
            units = 1;
            for (int c = 0; c < n && c < ncols; c++)
                unit[c] = strdup(cells[c]);
            continue;
        }
        if (n != ncols) {
            sd_diags_add(d, file, lineno, 0, "--input: %d cells where the header has %d", n,
                         ncols);
            rc = SD_EMODEL;
            break;
        }
        if (nrows == cap) {
            cap = cap ? 2 * cap : 256;
            for (int c = 0; c < ncols; c++) {
                double *g = realloc(col[c], (size_t)cap * sizeof *g);
                if (!g) {
                    rc = SD_ENOMEM;
                    break;
                }
                col[c] = g;
            }
        }
        for (int c = 0; c < ncols && rc == SD_OK; c++)
            if (!tp_number(cells[c], &col[c][nrows])) {
                sd_diags_add(d, file, lineno, 0, "--input: column '%s': '%s' is not a number",
                             names[c], cells[c]);
                rc = SD_EMODEL;
            }
        nrows += rc == SD_OK;
    }
    fclose(f);
    if (rc == SD_OK && nrows < 2) {
        sd_diags_add(d, file, 0, 0, "--input: a record needs two rows of numbers at least");
        rc = SD_EMODEL;
    }
    int given[6] = {0};
    for (int c = 1; c < ncols && rc == SD_OK; c++) {
        char heading[256];
        snprintf(heading, sizeof heading, "%s%s%s%s", names[c], unit[c] ? " [" : "",
                 unit[c] ? unit[c] : "", unit[c] ? "]" : "");
        snprintf(gf, sizeof gf, "input %s", tp_components[which[c]]);
        if (which[c] < 3)
            sd_template_check_input(gf, heading, file, d);
        rc = sd_model_replace_gf(m, gf, col[0], col[c], nrows, d);
        given[which[c]] = 1;
    }
    /* what the record does not give is still: the shipped input's other components would
     * otherwise stay and shake the cabinet in directions the record never moved */
    char zeroed[128] = "";
    size_t zn = 0;
    for (int k = 0; k < 6 && rc == SD_OK; k++) {
        if (given[k])
            continue;
        double x[2] = {col[0][0], col[0][nrows - 1]}, y[2] = {0, 0};
        snprintf(gf, sizeof gf, "input %s", tp_components[k]);
        rc = sd_model_replace_gf(m, gf, x, y, 2, d);
        zn += (size_t)snprintf(zeroed + zn, sizeof zeroed - zn, "%s%s", zn ? ", " : "", gf);
    }
    if (rc == SD_OK && zn)
        sd_diags_note(d, file, 0, 0, "--input: %s not in the record: held at 0", zeroed);
    for (int c = 0; c < CAP; c++) {
        free(col[c]);
        free(unit[c]);
    }
    return rc;
}

int sd_template_inertia(const sd_model *m, const double *values, int n, FILE *out)
{
    int c, used = sd_model_find_columns(m, "inertia", &c);
    int nb, box = sd_model_find_columns(m, "inertia from box", &nb);
    int nw, w = sd_model_find_columns(m, "cabinet width", &nw);
    int nd, dp = sd_model_find_columns(m, "cabinet depth", &nd);
    int nh, h = sd_model_find_columns(m, "cabinet height", &nh);
    if (used < 0 || c != 9 || box < 0 || nb != 3 || w < 0 || dp < 0 || h < 0 || used + 8 >= n ||
        box + 2 >= n || w >= n || dp >= n || h >= n)
        return 0; /* not the template */
    int from_box = 0;
    fprintf(out, "\nInertia about G (lbf in s^2):");
    for (int a = 0; a < 3; a++) {
        int b = values[box + a] > 0.5;
        from_box += b;
        fprintf(out, "%s I%c %.6g (%s)", a ? "," : "", "xyz"[a], values[used + 4 * a],
                b ? "the box's" : "provided");
    }
    fprintf(out, "\n");
    if (from_box)
        fprintf(out, "  the box: a uniform %g x %g x %g in cabinet (cabinet width, depth, height) "
                     "of its weight; set Ix, Iy, Iz above 0 to give your own\n",
                values[w], values[dp], values[h]);
    return 1;
}

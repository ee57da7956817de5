/* template.c: the mount library's binding to the SIMPLE template (models/simple/): a part
 * goes into a model's mount type TYPE as its three curves in the graphical functions
 * `LD curve[TYPE, roll|shear|ct]`, its damping in `percent Cr[TYPE, axis]`, its Eq. 11
 * stiffness deflections in `stiffness deflection[TYPE, axis]`, its strokes in
 * `stroke compression[TYPE]` and `stroke tension[TYPE]`: in memory for one run
 * (sd_mount_apply_model, then sd_mount_apply_sim), one setting at a time for a caller that
 * puts a part into many simulations (sd_mount_each), or into a new XMILE file through the
 * engine's one XML policy (sd_mount_apply_file, by sd_xmile_rewrite). These names of the
 * template are written here and nowhere else in C.
 */
#include "shock.h"

#include "binding.h"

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

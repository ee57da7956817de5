/* dims.c: dimensions, their elements, and how a subscript names an element (prefix cc_).
 *
 * A dimension has named elements, or elements 1..n when given by size. Two dimensions
 * correspond when they are the same, when one's elements are among the other's (a subrange),
 * or when the model maps one to the other (maps_to) or they have the same size and no names
 * in common (positional, as Vensim's mappings). Nothing here emits code.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "compile.h"
#include "diag.h"

void cc_read_dims(cc *c, const xm_file *f)
{
    c->ndims = 0;
    c->dims = ar_alloc(c->a, (size_t)(f->n_dims ? f->n_dims : 1) * sizeof(cc_dim));
    if (!c->dims)
        return;
    for (int i = 0; i < f->n_dims; i++) {
        const xm_dim *x = &f->dims[i];
        cc_dim *d = &c->dims[c->ndims];
        d->name = x->name;
        d->canon = ps_canonical(c->a, x->name);
        d->size = x->size;
        d->maps_to = x->maps_to ? ps_canonical(c->a, x->maps_to) : NULL;
        if (!d->canon || d->size < 1) {
            dg_error(c->d, c->file, x->pos.line, x->pos.col, NULL,
                     "dimension '%s' has no elements", x->name ? x->name : "");
            continue;
        }
        if (cc_dim_lookup(c, d->canon) >= 0) {
            dg_error(c->d, c->file, x->pos.line, x->pos.col, NULL,
                     "dimension '%s' is defined twice", x->name);
            continue;
        }
        d->elems = ar_alloc(c->a, (size_t)d->size * sizeof(char *));
        d->elem_canon = ar_alloc(c->a, (size_t)d->size * sizeof(char *));
        if (!d->elems || !d->elem_canon)
            return;
        for (int e = 0; e < d->size; e++) {
            d->elems[e] = x->elems ? x->elems[e] : ar_printf(c->a, "%d", e + 1);
            d->elem_canon[e] = ps_canonical(c->a, d->elems[e]);
        }
        c->ndims++;
    }
}

int cc_dim_lookup(const cc *c, const char *canon)
{
    for (int i = 0; i < c->ndims; i++)
        if (strcmp(c->dims[i].canon, canon) == 0)
            return i;
    return -1;
}

int cc_elem_lookup(const cc *c, int dim, const char *canon)
{
    const cc_dim *d = &c->dims[dim];
    size_t n = strlen(d->canon);
    /* "dim.elem" names the element of that dimension */
    if (strncmp(canon, d->canon, n) == 0 && canon[n] == '.')
        canon += n + 1;
    for (int e = 0; e < d->size; e++)
        if (strcmp(d->elem_canon[e], canon) == 0)
            return e;
    return -1;
}

int cc_family_pos(const cc *c, int dim, int i)
{
    const char *e = c->dims[dim].elem_canon[i];
    int best = -1, pos = -1;
    for (int d = 0; d < c->ndims; d++) {
        if (best >= 0 && c->dims[d].size <= c->dims[best].size)
            continue;
        int k = cc_elem_lookup(c, d, e);
        if (k >= 0) {
            best = d;
            pos = k;
        }
    }
    return pos + 1;
}

int cc_dims_mapped(const cc *c, int a, int b)
{
    const cc_dim *x = &c->dims[a], *y = &c->dims[b];
    return (x->maps_to && strcmp(x->maps_to, y->canon) == 0) ||
           (y->maps_to && strcmp(y->maps_to, x->canon) == 0);
}

int cc_dim_map(const cc *c, int from, int to, int i, int *ok)
{
    *ok = 1;
    if (from == to)
        return i;
    const cc_dim *a = &c->dims[from], *b = &c->dims[to];
    if ((a->maps_to && strcmp(a->maps_to, b->canon) == 0) ||
        (b->maps_to && strcmp(b->maps_to, a->canon) == 0))
        return i < b->size ? i : -1;
    /* by element names: a subrange of the other, or the other a subrange of it */
    int common = 0, found = -1;
    for (int e = 0; e < a->size; e++) {
        int k = cc_elem_lookup(c, to, a->elem_canon[e]);
        if (k >= 0)
            common++;
        if (e == i)
            found = k;
    }
    if (common > 0)
        return found;
    if (a->size == b->size)
        return i; /* positional, as a Vensim mapping between equal-sized dimensions */
    *ok = 0;
    return -1;
}

int cc_flat_index(const cc *c, const cc_var *v, const int *idx)
{
    int flat = 0;
    for (int d = 0; d < v->ndims; d++)
        flat = flat * c->dims[v->dims[d]].size + idx[d];
    return flat;
}

void cc_unflatten(const cc *c, const cc_var *v, int flat, int *idx)
{
    for (int d = v->ndims - 1; d >= 0; d--) {
        int n = c->dims[v->dims[d]].size;
        idx[d] = flat % n;
        flat /= n;
    }
}

int cc_parse_subscript(cc *c, int var, const char *text, int *out)
{
    const cc_var *v = &c->vars[var];
    int d = 0;
    const char *p = text;
    for (;;) {
        const char *comma = strchr(p, ',');
        size_t n = comma ? (size_t)(comma - p) : strlen(p);
        char part[512];
        if (n >= sizeof part)
            n = sizeof part - 1;
        memcpy(part, p, n);
        part[n] = '\0';
        if (d >= v->ndims) {
            cc_error_at(c, var, NULL, NULL, "element '%s' has more subscripts than the %d "
                                            "dimension%s of the variable",
                        text, v->ndims, v->ndims == 1 ? "" : "s");
            return -1;
        }
        char canon[512];
        ps_canonical_buf(part, canon, sizeof canon);
        int e = cc_elem_lookup(c, v->dims[d], canon);
        if (e < 0) {
            char *end;
            long k = strtol(canon, &end, 10);
            if (*canon && !*end && k >= 1 && k <= c->dims[v->dims[d]].size)
                e = (int)k - 1;
        }
        if (e < 0) {
            cc_error_at(c, var, NULL, NULL, "'%s' is not an element of dimension '%s'", part,
                        c->dims[v->dims[d]].name);
            return -1;
        }
        out[d++] = e;
        if (!comma)
            break;
        p = comma + 1;
    }
    if (d != v->ndims) {
        cc_error_at(c, var, NULL, NULL, "element '%s' needs %d subscripts", text, v->ndims);
        return -1;
    }
    return 0;
}

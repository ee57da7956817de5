/* vector.c: Vensim's functions of a whole vector, the last subscript of an array:
 *   VECTOR SELECT(selection[d!], values[d!], missing, action, error_action)
 *       combines the values whose selection is not 0, weighted by it (action 0 sum,
 *       1 product, 2 min, 3 max, 4 mean of selection * value, 5 product of
 *       value ^ selection) or not (6 sum, 7 product, 8 min, 9 max, 10 mean of the values);
 *       missing when nothing is selected (tests/vector_select). error_action (Vensim's
 *       errors for none or several selected) is not acted on.
 *   VECTOR ELM MAP(vector[d], offset)   the element offset places after the one named
 *   VECTOR SORT ORDER(vector[d], dir)   the 0-based index of the element at each place of
 *                                       the vector sorted up (dir > 0) or down
 *   VECTOR RANK(vector[d], dir)         each element's 1-based place in that order
 *   VECTOR REORDER(vector[d], order[d]) vector[order + 1], the elements in a sort order
 * VECTOR SELECT lowers to array functions over the '!' dimensions (SUM, PROD, MIN, MAX).
 * SORT ORDER and RANK, whose element depends on every other, lower to a helper evaluator
 * given the element's position and every element of the vector as arguments (so a vector
 * has at most BK_VEC_MAX elements); ELM MAP and REORDER to a computed subscript.
 */
#include "vectors.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* A copy of tree n in which every subscript naming dimension dim (canonical; written as a
 * name or as dim!) is replaced by with (shared); the rest of the tree is shared. */
ps_node *bk_vec_subst(bk_lower *L, const ps_node *n, const char *dim, ps_node *with)
{
    if (!n)
        return NULL;
    if (n->nargs == 0)
        return (ps_node *)n;
    ps_node *c = bk_node(L, n->kind, n->nargs);
    if (!c)
        return NULL;
    ps_node **args = c->args;
    *c = *n;
    c->args = args;
    for (int i = 0; i < n->nargs; i++) {
        const ps_node *a = n->args[i];
        int is_dim = n->kind == PS_NAME && (a->kind == PS_NAME || a->kind == PS_STAR) &&
                     a->nargs == 0 && a->name && strcmp(a->name, dim) == 0;
        c->args[i] = is_dim ? with : bk_vec_subst(L, a, dim, with);
        if (!c->args[i])
            return NULL;
    }
    return c;
}

/* A call node name(a [, b]); the compiler resolves the name. */
static ps_node *vec_call(bk_lower *L, const char *name, ps_node *a, ps_node *b)
{
    ps_node *n = bk_node(L, PS_CALL, b ? 2 : a ? 1 : 0);
    if (!n)
        return NULL;
    n->name = name;
    n->raw = name;
    if (a) {
        n->args[0] = a;
        n->offset = a->offset;
    }
    if (b)
        n->args[1] = b;
    return n;
}

/* The last subscript of argument arg of call, which must name a dimension (its size in
 * *size); NULL after an error. */
const ps_node *bk_vec_last_subscript(bk_lower *L, const ps_node *call, int arg, int *size)
{
    const ps_node *v = call->args[arg];
    const ps_node *s = v->kind == PS_NAME && v->nargs ? v->args[v->nargs - 1] : NULL;
    int n = s && (s->kind == PS_NAME || s->kind == PS_STAR) && !s->nargs ? bk_dim_size(L, s) : -1;
    if (n < 0) {
        bk_error(L, v, "%s needs an array whose last subscript names a dimension", call->raw);
        return NULL;
    }
    if (n > BK_VEC_MAX) {
        bk_error(L, v, "%s over more than %d elements is not supported", call->raw, BK_VEC_MAX);
        return NULL;
    }
    *size = n;
    return s;
}

/* ---- VECTOR SELECT ---- */

static ps_node *vec_if(bk_lower *L, ps_node *c, ps_node *a, ps_node *b)
{
    ps_node *n = bk_node(L, PS_IF, 3);
    if (n) {
        n->args[0] = c;
        n->args[1] = a;
        n->args[2] = b;
        n->offset = c ? c->offset : 0;
    }
    return n;
}

/* The combination of the selected values for action k (0 to 10). */
static ps_node *vec_action(bk_lower *L, int k, ps_node *sel, ps_node *x, ps_node *count)
{
    ps_node *chosen = bk_binary(L, PS_NE, sel, bk_num(L, 0));
    ps_node *v = k < 5 ? bk_binary(L, PS_MUL, sel, x) : k == 5 ? bk_binary(L, PS_POW, x, sel) : x;
    int op = k < 5 ? k : k == 5 ? 1 : k - 6;
    static const char *const fn[] = {"sum", "prod", "min", "max", "sum"};
    ps_node *other = op == 1 ? bk_num(L, 1)
                   : op == 2 ? vec_call(L, "inf", NULL, NULL)
                   : op == 3 ? bk_binary(L, PS_SUB, bk_num(L, 0), vec_call(L, "inf", NULL, NULL))
                             : bk_num(L, 0);
    ps_node *r = vec_call(L, fn[op], vec_if(L, chosen, v, other), NULL);
    return op == 4 ? bk_binary(L, PS_DIV, r, count) : r;
}

static ps_node *vector_select_lower(bk_lower *L, ps_node *call)
{
    ps_node *sel = call->args[0], *x = call->args[1], *missing = call->args[2];
    /* the selected, counted over the values' '!' dimensions too (a selection over d1! with
     * values over d1! and d2! selects each of d2's elements): the condition names x so that
     * the sum runs over its dimensions, and both branches give the same */
    ps_node *chosen = bk_binary(L, PS_NE, sel, bk_num(L, 0));
    ps_node *count = vec_call(L, "sum", vec_if(L, bk_binary(L, PS_EQ, x, x), chosen, chosen), NULL);
    double k;
    ps_node *r = NULL;
    if (bk_initial_number(L, call->args[3], &k) && call->args[3]->kind == PS_NUM) {
        if (k != floor(k) || k < 0 || k > 10) {
            bk_error(L, call->args[3], "VECTOR SELECT's action must be 0 to 10, not %g", k);
            return NULL;
        }
        r = vec_action(L, (int)k, sel, x, count);
    } else { /* chosen as the model runs: every action, the one asked taken */
        r = bk_num(L, NAN);
        for (int a = 10; a >= 0 && r; a--)
            r = vec_if(L, bk_binary(L, PS_EQ, call->args[3], bk_num(L, a)),
                       vec_action(L, a, sel, x, count), r);
    }
    r = vec_if(L, bk_binary(L, PS_EQ, count, bk_num(L, 0)), missing, r);
    if (!r)
        bk_error(L, call, "out of memory lowering VECTOR SELECT");
    return r;
}

const bk_block bk_vector_select = {
    .name = "vector_select",
    .min_args = 5,
    .max_args = 5,
    .lower = vector_select_lower,
    .synopsis = "VECTOR SELECT(selection[d!], values[d!], missing, action, error_action): the "
                "selected values summed, multiplied, ...",
};

/* ---- VECTOR ELM MAP, VECTOR REORDER ---- */

/* vector with its last subscript replaced by index (1-based). */
static ps_node *vec_at(bk_lower *L, const ps_node *vector, ps_node *index)
{
    ps_node *c = bk_node(L, PS_NAME, vector->nargs);
    if (!c)
        return NULL;
    ps_node **args = c->args;
    *c = *vector;
    c->args = args;
    for (int i = 0; i + 1 < vector->nargs; i++)
        c->args[i] = vector->args[i];
    c->args[vector->nargs - 1] = index;
    return c;
}

static ps_node *vector_elm_map_lower(bk_lower *L, ps_node *call)
{
    const ps_node *v = call->args[0];
    if (v->kind != PS_NAME || v->nargs == 0) {
        bk_error(L, v, "VECTOR ELM MAP needs a subscripted variable, vector[element]");
        return NULL;
    }
    /* the element written, as a value: its position (a dimension: the equation's element) */
    ps_node *base = v->args[v->nargs - 1];
    ps_node *pos = bk_position(L, base);
    ps_node *r = vec_at(L, v, bk_binary(L, PS_ADD, pos ? pos : base, call->args[1]));
    if (!r)
        bk_error(L, call, "out of memory lowering VECTOR ELM MAP");
    return r;
}

const bk_block bk_vector_elm_map = {
    .name = "vector_elm_map",
    .min_args = 2,
    .max_args = 2,
    .lower = vector_elm_map_lower,
    .synopsis = "VECTOR ELM MAP(vector[e], offset): the element offset places after e",
};

static ps_node *vector_reorder_lower(bk_lower *L, ps_node *call)
{
    int n;
    if (!bk_vec_last_subscript(L, call, 0, &n))
        return NULL;
    ps_node *r = vec_at(L, call->args[0], bk_binary(L, PS_ADD, call->args[1], bk_num(L, 1)));
    if (!r)
        bk_error(L, call, "out of memory lowering VECTOR REORDER");
    return r;
}

const bk_block bk_vector_reorder = {
    .name = "vector_reorder",
    .min_args = 2,
    .max_args = 2,
    .lower = vector_reorder_lower,
    .synopsis = "VECTOR REORDER(vector[d], order[d]): vector in the order of a SORT ORDER",
};

/* ---- VECTOR SORT ORDER, VECTOR RANK ---- */

typedef struct {
    double v; /* the value */
    int i;    /* its index */
} vec_item;

static int vec_up(const void *a, const void *b)
{
    const vec_item *x = a, *y = b;
    if (x->v < y->v)
        return -1;
    if (x->v > y->v)
        return 1;
    return (x->i > y->i) - (x->i < y->i); /* stable: equal values keep their order */
}

/* The sort order of the n values v: order[k] the index at place k, up or (dir <= 0) down (the
 * reverse of up, as Vensim's). Returns -1 when a value is NaN. */
static int vec_order(const double *v, int n, double dir, int *order)
{
    vec_item items[BK_VEC_MAX];
    for (int k = 0; k < n; k++) {
        if (isnan(v[k]))
            return -1;
        items[k].v = v[k];
        items[k].i = k;
    }
    qsort(items, (size_t)n, sizeof items[0], vec_up);
    for (int k = 0; k < n; k++)
        order[k] = items[dir > 0 ? k : n - 1 - k].i;
    return 0;
}

/* args: the element's position (1-based), dir, then the n values */
static double vec_sort_order_eval(const bk_ctx *ctx, const double *args, int nargs)
{
    (void)ctx;
    int n = nargs - 2, order[BK_VEC_MAX], at = (int)args[0] - 1;
    if (n < 1 || at < 0 || at >= n || vec_order(args + 2, n, args[1], order) < 0)
        return NAN;
    return order[at];
}

static double vec_rank_eval(const bk_ctx *ctx, const double *args, int nargs)
{
    (void)ctx;
    int n = nargs - 2, order[BK_VEC_MAX], at = (int)args[0] - 1;
    if (n < 1 || at < 0 || at >= n || vec_order(args + 2, n, args[1], order) < 0)
        return NAN;
    for (int k = 0; k < n; k++)
        if (order[k] == at)
            return k + 1;
    return NAN;
}

static const bk_block vec_sort_order_at = {
    .name = "vector sort order (element)",
    .min_args = 3,
    .max_args = BK_VEC_MAX + 2,
    .eval = vec_sort_order_eval,
    .synopsis = "the sort order's element at a position",
};

static const bk_block vec_rank_at = {
    .name = "vector rank (element)",
    .min_args = 3,
    .max_args = BK_VEC_MAX + 2,
    .eval = vec_rank_eval,
    .synopsis = "an element's rank",
};

/* helper(position, dir, vector[1], ..., vector[n]) */
static ps_node *vec_unrolled(bk_lower *L, ps_node *call, const bk_block *helper)
{
    int n;
    const ps_node *d = bk_vec_last_subscript(L, call, 0, &n);
    if (!d)
        return NULL;
    ps_node *args[BK_VEC_MAX + 2];
    args[0] = bk_position(L, d);
    args[1] = call->args[1];
    for (int k = 0; k < n; k++)
        args[2 + k] = bk_vec_subst(L, call->args[0], d->name, bk_num(L, k + 1));
    for (int k = 0; k < n + 2; k++)
        if (!args[k]) {
            bk_error(L, call, "out of memory lowering %s", call->raw);
            return NULL;
        }
    return bk_call(L, helper, args, n + 2);
}

static ps_node *vector_sort_order_lower(bk_lower *L, ps_node *call)
{
    return vec_unrolled(L, call, &vec_sort_order_at);
}

static ps_node *vector_rank_lower(bk_lower *L, ps_node *call)
{
    return vec_unrolled(L, call, &vec_rank_at);
}

const bk_block bk_vector_sort_order = {
    .name = "vector_sort_order",
    .min_args = 2,
    .max_args = 2,
    .lower = vector_sort_order_lower,
    .synopsis = "VECTOR SORT ORDER(vector[d], direction): 0-based indices of the elements in "
                "sorted order",
};

const bk_block bk_vector_rank = {
    .name = "vector_rank",
    .min_args = 2,
    .max_args = 2,
    .lower = vector_rank_lower,
    .synopsis = "VECTOR RANK(vector[d], direction): each element's 1-based place in sorted "
                "order",
};

/* rank.c: RANK(array, rank [, tiebreak]), XMILE 1.0's array function (section 3.5.8): the
 * 1-based index of the element of array that holds place rank when the array is sorted from
 * its smallest value up; RANK(A, 1) for A = {6, 2, 8, 5} is 2 and RANK(A, 2) is 4 (isee's
 * Stella help, Builtins > Array). Elements of equal value are ordered by the tiebreak array's
 * elements (the same size), then by index. The array is a variable written bare (all of its
 * elements, counted row-major) or with '*' for the dimensions ranked over
 * (RANK(Salaries[Boston, *], 2)); a rank outside 1 to the number of elements, or a NaN among
 * them, gives NaN, which stops the run naming the variable.
 *
 * Lowered as the vector functions are (vectors.h): a helper evaluator gets every element as
 * an argument, so the elements ranked are at most BK_VEC_MAX (half that with a tiebreak). */
#include "vectors.h"

#include <math.h>
#include <stdlib.h>

typedef struct {
    double v, t; /* the value and its tiebreak */
    int i;       /* the element's index */
} rank_item;

static int rank_up(const void *a, const void *b)
{
    const rank_item *x = a, *y = b;
    if (x->v != y->v)
        return x->v < y->v ? -1 : 1;
    if (x->t != y->t)
        return x->t < y->t ? -1 : 1;
    return (x->i > y->i) - (x->i < y->i);
}

/* args: rank, 0 or 1 (a tiebreak follows), the n values, then the n tiebreaks when given */
static double rank_eval(const bk_ctx *ctx, const double *args, int nargs)
{
    (void)ctx;
    int tie = args[1] != 0;
    int n = tie ? (nargs - 2) / 2 : nargs - 2;
    double r = floor(args[0]);
    if (n < 1 || !(r >= 1 && r <= n))
        return NAN;
    rank_item items[BK_VEC_MAX];
    for (int k = 0; k < n; k++) {
        items[k].v = args[2 + k];
        items[k].t = tie ? args[2 + n + k] : 0;
        items[k].i = k;
        if (isnan(items[k].v) || isnan(items[k].t))
            return NAN;
    }
    qsort(items, (size_t)n, sizeof items[0], rank_up);
    return items[(int)r - 1].i + 1;
}

static const bk_block rank_at = {
    .name = "rank (elements)",
    .min_args = 3,
    .max_args = BK_VEC_MAX + 2,
    .eval = rank_eval,
    .synopsis = "the index of the element at a place of the sorted elements",
};

/* The elements of a, row-major over its free subscripts ('*', or all when it has none), as
 * copies of a with positions for those subscripts; their number, or -1 after an error. */
static int rank_elements(bk_lower *L, const ps_node *call, const ps_node *a, ps_node **out,
                         int max)
{
    int sizes[8];
    int nd = bk_var_dims(L, a, sizes, 8);
    if (nd < 1 || (a->nargs && a->nargs != nd) || nd > 8) {
        bk_error(L, a, "%s's first argument must be an array variable", call->raw);
        return -1;
    }
    int free_pos[8], nfree = 0, count = 1;
    for (int i = 0; i < nd; i++)
        if (!a->nargs || a->args[i]->kind == PS_STAR) {
            free_pos[nfree++] = i;
            count *= sizes[i];
        }
    if (nfree == 0) {
        bk_error(L, a, "%s needs the array bare or with '*' for the dimensions it ranks",
                 call->raw);
        return -1;
    }
    if (count > max) {
        bk_error(L, a, "%s over more than %d elements is not supported", call->raw, max);
        return -1;
    }
    for (int k = 0; k < count; k++) {
        ps_node *e = bk_node(L, PS_NAME, nd);
        if (!e)
            return -1;
        ps_node **args = e->args;
        *e = *a;
        e->args = args;
        e->nargs = nd;
        for (int i = 0; i < nd; i++)
            e->args[i] = a->nargs ? a->args[i] : NULL;
        for (int f = nfree - 1, rest = k; f >= 0; f--) {
            int i = free_pos[f];
            e->args[i] = bk_num(L, rest % sizes[i] + 1);
            rest /= sizes[i];
            if (!e->args[i])
                return -1;
        }
        out[k] = e;
    }
    return count;
}

static ps_node *rank_lower(bk_lower *L, ps_node *call)
{
    ps_node *args[BK_VEC_MAX + 2];
    int tie = call->nargs > 2;
    int max = tie ? BK_VEC_MAX / 2 : BK_VEC_MAX;
    args[0] = call->args[1];
    args[1] = bk_num(L, tie);
    int n = rank_elements(L, call, call->args[0], args + 2, max);
    if (n < 0)
        return NULL;
    if (tie) {
        int m = rank_elements(L, call, call->args[2], args + 2 + n, max);
        if (m < 0)
            return NULL;
        if (m != n) {
            bk_error(L, call->args[2], "%s's tiebreak has %d elements, the array %d", call->raw,
                     m, n);
            return NULL;
        }
    }
    return bk_call(L, &rank_at, args, 2 + (tie ? 2 * n : n));
}

const bk_block bk_rank = {
    .name = "rank",
    .min_args = 2,
    .max_args = 3,
    .lower = rank_lower,
    .synopsis = "RANK(array, rank [, tiebreak]): the index of the element at place rank of "
                "the array sorted up",
};

/* modulo.c: MODULO(a, b) and MOD(a, b), the floored remainder of a / b (XMILE 1.0 section
 * 3.5): the result has the sign of b, so MODULO(-1, 3) = 2 and MODULO(1, -3) = -2.
 *
 * MODULO(a, 0) is NaN: XMILE leaves it undefined, and NaN stops the run with the variable's
 * name, as a division by zero does, instead of inventing a value.
 */
#include "block.h"

#include <math.h>

/* fmod is exact but takes the sign of a; shifting by b when the signs differ turns the
 * truncated remainder into the floored one. */
static double modulo_eval(const bk_ctx *ctx, const double *args, int nargs)
{
    double a = args[0], b = args[1], r;

    (void)ctx;
    (void)nargs;
    if (b == 0)
        return NAN;
    r = fmod(a, b);
    if (r != 0 && (r < 0) != (b < 0))
        r += b;
    return r;
}

const bk_block bk_modulo = {
    .name = "modulo",
    .min_args = 2,
    .max_args = 2,
    .flags = 0,
    .eval = modulo_eval,
    .synopsis = "MODULO(a, b): floored remainder of a / b, with the sign of b; NaN when b = 0",
};

/* MOD(a, b): XMILE 1.0's function form of the MOD operator, the same remainder as a MOD b in
 * every dialect (floored; truncated in a model converted from Vensim), so it becomes that
 * operator. */
static ps_node *mod_lower(bk_lower *L, ps_node *call)
{
    ps_node *n = bk_binary(L, PS_MOD, call->args[0], call->args[1]);
    if (n)
        n->offset = call->offset;
    return n;
}

const bk_block bk_mod = {
    .name = "mod",
    .min_args = 2,
    .max_args = 2,
    .lower = mod_lower,
    .synopsis = "MOD(a, b): a MOD b, the remainder of a / b with the sign of b",
};

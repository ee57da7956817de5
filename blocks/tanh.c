/* tanh.c: TANH(x), the hyperbolic tangent (XMILE 1.0 section 3.5).
 *
 * Never overflows: it saturates at +-1, which makes it the usual smooth switch in models.
 */
#include "block.h"

#include <math.h>

static double tanh_eval(const bk_ctx *ctx, const double *args, int nargs)
{
    (void)ctx;
    (void)nargs;
    return tanh(args[0]);
}

const bk_block bk_tanh = {
    .name = "tanh",
    .min_args = 1,
    .max_args = 1,
    .flags = 0,
    .eval = tanh_eval,
    .synopsis = "TANH(x): hyperbolic tangent of x, in (-1, 1)",
    .native = "tanh",
};

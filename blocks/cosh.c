/* cosh.c: COSH(x), the hyperbolic cosine (XMILE 1.0 section 3.5).
 *
 * Overflows to +infinity beyond |x| of about 710, which the engine reports as a run error
 * naming the variable.
 */
#include "block.h"

#include <math.h>

static double cosh_eval(const bk_ctx *ctx, const double *args, int nargs)
{
    (void)ctx;
    (void)nargs;
    return cosh(args[0]);
}

const bk_block bk_cosh = {
    .name = "cosh",
    .min_args = 1,
    .max_args = 1,
    .flags = 0,
    .eval = cosh_eval,
    .synopsis = "COSH(x): hyperbolic cosine of x",
    .native = "cosh",
};

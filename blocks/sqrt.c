/* sqrt.c: SQRT(x), the non-negative square root (XMILE 1.0 section 3.5).
 *
 * SQRT of a negative number is NaN, deliberately not clamped to 0: the engine stops the run at
 * the first NaN and names the variable, which is what a modeller needs to find the mistake.
 */
#include "block.h"

#include <math.h>

static double sqrt_eval(const bk_ctx *ctx, const double *args, int nargs)
{
    (void)ctx;
    (void)nargs;
    return sqrt(args[0]);
}

const bk_block bk_sqrt = {
    .name = "sqrt",
    .min_args = 1,
    .max_args = 1,
    .flags = 0,
    .eval = sqrt_eval,
    .synopsis = "SQRT(x): square root of x (NaN when x < 0)",
    .native = "sqrt",
};

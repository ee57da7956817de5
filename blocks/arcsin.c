/* arcsin.c: ARCSIN(x), the inverse sine, in radians (XMILE 1.0 section 3.5).
 *
 * The result lies in [-PI/2, PI/2]. Outside [-1, 1] the result is NaN, as C gives it, so the
 * engine stops the run and names the variable instead of carrying on with a clamped value.
 */
#include "block.h"

#include <math.h>

static double arcsin_eval(const bk_ctx *ctx, const double *args, int nargs)
{
    (void)ctx;
    (void)nargs;
    return asin(args[0]);
}

const bk_block bk_arcsin = {
    .name = "arcsin",
    .min_args = 1,
    .max_args = 1,
    .flags = 0,
    .eval = arcsin_eval,
    .synopsis = "ARCSIN(x): inverse sine of x, in radians in [-PI/2, PI/2] (NaN outside [-1, 1])",
    .native = "asin",
};

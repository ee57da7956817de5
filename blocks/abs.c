/* abs.c: ABS(x), the absolute value of x (XMILE 1.0 section 3.5).
 *
 * A plain evaluator. ABS(-0) is +0 and ABS(NaN) is NaN, as fabs gives them, so a NaN argument
 * still reaches the engine's NaN check.
 */
#include "block.h"

#include <math.h>

static double abs_eval(const bk_ctx *ctx, const double *args, int nargs)
{
    (void)ctx;
    (void)nargs;
    return fabs(args[0]);
}

const bk_block bk_abs = {
    .name = "abs",
    .min_args = 1,
    .max_args = 1,
    .flags = 0,
    .eval = abs_eval,
    .synopsis = "ABS(x): absolute value of x",
    .native = "fabs",
};

/* log10.c: LOG10(x), the base-10 logarithm (XMILE 1.0 section 3.5).
 *
 * Domain errors are left to C and to the engine's check, as for LN: LOG10(0) is -infinity,
 * LOG10 of a negative number is NaN. log10 is exact at powers of ten, LN(x)/LN(10) is not.
 */
#include "block.h"

#include <math.h>

static double log10_eval(const bk_ctx *ctx, const double *args, int nargs)
{
    (void)ctx;
    (void)nargs;
    return log10(args[0]);
}

const bk_block bk_log10 = {
    .name = "log10",
    .min_args = 1,
    .max_args = 1,
    .flags = 0,
    .eval = log10_eval,
    .synopsis = "LOG10(x): base-10 logarithm of x (-inf at 0, NaN when x < 0)",
    .native = "log10",
};

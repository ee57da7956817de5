/* ln.c: LN(x), the natural logarithm (XMILE 1.0 section 3.5).
 *
 * LN(0) is -infinity and LN of a negative number is NaN, as C gives them: the engine stops
 * the run on either and names the variable, rather than this block hiding a domain error.
 */
#include "block.h"

#include <math.h>

static double ln_eval(const bk_ctx *ctx, const double *args, int nargs)
{
    (void)ctx;
    (void)nargs;
    return log(args[0]);
}

const bk_block bk_ln = {
    .name = "ln",
    .min_args = 1,
    .max_args = 1,
    .flags = 0,
    .eval = ln_eval,
    .synopsis = "LN(x): natural logarithm of x (-inf at 0, NaN when x < 0)",
    .native = "log",
};

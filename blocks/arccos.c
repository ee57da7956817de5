/* arccos.c: ARCCOS(x), the inverse cosine, in radians (XMILE 1.0 section 3.5).
 *
 * The result lies in [0, PI]. Outside [-1, 1] the result is NaN, as C gives it, so the engine
 * stops the run and names the variable instead of carrying on with a clamped value.
 */
#include "block.h"

#include <math.h>

static double arccos_eval(const bk_ctx *ctx, const double *args, int nargs)
{
    (void)ctx;
    (void)nargs;
    return acos(args[0]);
}

const bk_block bk_arccos = {
    .name = "arccos",
    .min_args = 1,
    .max_args = 1,
    .flags = 0,
    .eval = arccos_eval,
    .synopsis = "ARCCOS(x): inverse cosine of x, in radians in [0, PI] (NaN outside [-1, 1])",
    .native = "acos",
};

/* tan.c: TAN(x), the tangent of an angle in radians (XMILE 1.0 section 3.5).
 *
 * Radians. Near odd multiples of PI/2 the result is large but finite (PI/2 itself is not
 * representable), so no infinity is produced for the engine to stop on.
 */
#include "block.h"

#include <math.h>

static double tan_eval(const bk_ctx *ctx, const double *args, int nargs)
{
    (void)ctx;
    (void)nargs;
    return tan(args[0]);
}

const bk_block bk_tan = {
    .name = "tan",
    .min_args = 1,
    .max_args = 1,
    .flags = 0,
    .eval = tan_eval,
    .synopsis = "TAN(x): tangent of x, x in radians",
    .native = "tan",
};

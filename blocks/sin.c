/* sin.c: SIN(x), the sine of an angle in radians (XMILE 1.0 section 3.5).
 *
 * Radians, as XMILE and Vensim both define it; a model written in degrees must convert with
 * x * PI / 180 itself. SIN(PI) is about 1.2e-16, not 0: that is PI's rounding, not an error.
 */
#include "block.h"

#include <math.h>

static double sin_eval(const bk_ctx *ctx, const double *args, int nargs)
{
    (void)ctx;
    (void)nargs;
    return sin(args[0]);
}

const bk_block bk_sin = {
    .name = "sin",
    .min_args = 1,
    .max_args = 1,
    .flags = 0,
    .eval = sin_eval,
    .synopsis = "SIN(x): sine of x, x in radians",
    .native = "sin",
};

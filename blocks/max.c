/* max.c: MAX(a, b), the larger of two values (XMILE 1.0 section 3.5).
 *
 * Not fmax: fmax drops a NaN and returns the other argument, which would hide an upstream
 * domain error from the engine's NaN check. Here a NaN on either side gives NaN.
 * Native code writes this same expression out (engine/native_gen.c, ng_call): change both
 * together. The one-argument array form MAX(a[*]) is an array reduction, not this block.
 */
#include "block.h"

#include <math.h>

static double max_eval(const bk_ctx *ctx, const double *args, int nargs)
{
    (void)ctx;
    (void)nargs;
    if (isnan(args[0]) || isnan(args[1]))
        return NAN;
    return args[1] > args[0] ? args[1] : args[0];
}

const bk_block bk_max = {
    .name = "max",
    .min_args = 2,
    .max_args = 2,
    .flags = 0,
    .eval = max_eval,
    .synopsis = "MAX(a, b): the larger of a and b (NaN if either is NaN)",
};

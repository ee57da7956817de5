/* arctan.c: ARCTAN(x), the inverse tangent, in radians (XMILE 1.0 section 3.5).
 *
 * The one-argument form only, result in (-PI/2, PI/2): XMILE has no two-argument ARCTAN, so
 * a quadrant-aware angle must be built from IF THEN ELSE by the model.
 */
#include "block.h"

#include <math.h>

static double arctan_eval(const bk_ctx *ctx, const double *args, int nargs)
{
    (void)ctx;
    (void)nargs;
    return atan(args[0]);
}

const bk_block bk_arctan = {
    .name = "arctan",
    .min_args = 1,
    .max_args = 1,
    .flags = 0,
    .eval = arctan_eval,
    .synopsis = "ARCTAN(x): inverse tangent of x, in radians in (-PI/2, PI/2)",
    .native = "atan",
};

/* sinh.c: SINH(x), the hyperbolic sine (XMILE 1.0 section 3.5).
 *
 * Overflows to +-infinity beyond |x| of about 710, which the engine reports as a run error
 * naming the variable.
 */
#include "block.h"

#include <math.h>

static double sinh_eval(const bk_ctx *ctx, const double *args, int nargs)
{
    (void)ctx;
    (void)nargs;
    return sinh(args[0]);
}

const bk_block bk_sinh = {
    .name = "sinh",
    .min_args = 1,
    .max_args = 1,
    .flags = 0,
    .eval = sinh_eval,
    .synopsis = "SINH(x): hyperbolic sine of x",
    .native = "sinh",
};

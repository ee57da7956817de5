/* power.c: Vensim's POWER(a, b), a raised to b, the same as a ^ b (pow: a negative a with a
 * fractional b gives NaN). */
#include "block.h"

#include <math.h>

static double power_eval(const bk_ctx *ctx, const double *args, int nargs)
{
    (void)ctx;
    (void)nargs;
    return pow(args[0], args[1]);
}

const bk_block bk_power = {
    .name = "power",
    .min_args = 2,
    .max_args = 2,
    .eval = power_eval,
    .synopsis = "POWER(a, b): a to the power b",
};

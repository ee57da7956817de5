/* percent.c: PERCENT(x), Stella's x as a percentage, x * 100: PERCENT(0.25) = 25 (isee's
 * Stella help, Builtins > Mathematical). */
#include "block.h"

static double percent_eval(const bk_ctx *ctx, const double *args, int nargs)
{
    (void)ctx;
    (void)nargs;
    return args[0] * 100;
}

const bk_block bk_percent = {
    .name = "percent",
    .min_args = 1,
    .max_args = 1,
    .flags = 0,
    .eval = percent_eval,
    .synopsis = "PERCENT(x): x * 100, a fraction as a percentage",
};

/* round.c: ROUND(x), Stella's rounding to the nearest whole number, halves away from zero:
 * ROUND(2.5) = 3, ROUND(-2.5) = -3, ROUND(2.4) = 2 (isee's Stella help, Builtins >
 * Mathematical). C's round() is exactly that, and exact, so native code calls it too. */
#include "block.h"

#include <math.h>

static double round_eval(const bk_ctx *ctx, const double *args, int nargs)
{
    (void)ctx;
    (void)nargs;
    return round(args[0]);
}

const bk_block bk_round = {
    .name = "round",
    .min_args = 1,
    .max_args = 1,
    .flags = 0,
    .eval = round_eval,
    .synopsis = "ROUND(x): x rounded to the nearest whole number, halves away from zero",
    .native = "round",
};

/* exp.c: EXP(x), e raised to the power x (XMILE 1.0 section 3.5).
 *
 * Overflow gives +infinity (x above about 709.78), which the engine reports as a run error
 * naming the variable; underflow quietly gives 0.
 */
#include "block.h"

#include <math.h>

static double exp_eval(const bk_ctx *ctx, const double *args, int nargs)
{
    (void)ctx;
    (void)nargs;
    return exp(args[0]);
}

const bk_block bk_exp = {
    .name = "exp",
    .min_args = 1,
    .max_args = 1,
    .flags = 0,
    .eval = exp_eval,
    .synopsis = "EXP(x): e to the power x",
    .native = "exp",
};

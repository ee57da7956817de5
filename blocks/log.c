/* log.c: Vensim's LOG(x, base), the logarithm of x in base base: ln(x) / ln(base). NaN for x or
 * base below 0, -infinity at x = 0, infinity or NaN for base 1. */
#include "block.h"

#include <math.h>

static double log_eval(const bk_ctx *ctx, const double *args, int nargs)
{
    (void)ctx;
    (void)nargs;
    return log(args[0]) / log(args[1]);
}

const bk_block bk_log = {
    .name = "log",
    .min_args = 2,
    .max_args = 2,
    .eval = log_eval,
    .synopsis = "LOG(x, base): the logarithm of x in base base",
};

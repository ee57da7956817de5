/* cos.c: COS(x), the cosine of an angle in radians (XMILE 1.0 section 3.5).
 *
 * Radians, as XMILE and Vensim both define it; a model written in degrees must convert with
 * x * PI / 180 itself.
 */
#include "block.h"

#include <math.h>

static double cos_eval(const bk_ctx *ctx, const double *args, int nargs)
{
    (void)ctx;
    (void)nargs;
    return cos(args[0]);
}

const bk_block bk_cos = {
    .name = "cos",
    .min_args = 1,
    .max_args = 1,
    .flags = 0,
    .eval = cos_eval,
    .synopsis = "COS(x): cosine of x, x in radians",
    .native = "cos",
};

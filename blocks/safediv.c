/* safediv.c: SAFEDIV(a, b[, x]), a / b, or x (default 0) when b is 0 (XMILE 1.0 section 3.5),
 * and Vensim's ZIDZ(a, b) and XIDZ(a, b, x), the same function under the names xmutil's
 * conversions and .mdl files use.
 *
 * tests/xidz_zidz: XIDZ(11, 0, 4) = 4, ZIDZ(11, 0) = 0. Only an exact zero is caught: a tiny b
 * still divides, as it does in Vensim and Stella.
 */
#include "block.h"

static double safediv_eval(const bk_ctx *ctx, const double *args, int nargs)
{
    (void)ctx;
    if (args[1] == 0)
        return nargs > 2 ? args[2] : 0.0;
    return args[0] / args[1];
}

const bk_block bk_safediv = {
    .name = "safediv",
    .min_args = 2,
    .max_args = 3,
    .flags = 0,
    .eval = safediv_eval,
    .synopsis = "SAFEDIV(a, b[, x]): a / b, or x (default 0) when b = 0",
};

const bk_block bk_zidz = {
    .name = "zidz",
    .min_args = 2,
    .max_args = 2,
    .eval = safediv_eval,
    .synopsis = "ZIDZ(a, b): a / b, or 0 when b = 0",
};

const bk_block bk_xidz = {
    .name = "xidz",
    .min_args = 3,
    .max_args = 3,
    .eval = safediv_eval,
    .synopsis = "XIDZ(a, b, x): a / b, or x when b = 0",
};

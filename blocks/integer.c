/* integer.c: INTEGER(x), Vensim's integer part: truncation towards zero (INTEGER(-2.5) = -2).
 * Models converted from Vensim also get it for INT, since that is what their INT meant
 * (see the Vensim dialect in engine/compiler.c); XMILE's own INT is floor (int.c). */
#include "block.h"

#include <math.h>

static double integer_eval(const bk_ctx *ctx, const double *args, int nargs)
{
    (void)ctx;
    (void)nargs;
    return trunc(args[0]);
}

const bk_block bk_integer = {
    .name = "integer",
    .min_args = 1,
    .max_args = 1,
    .eval = integer_eval,
    .synopsis = "INTEGER(x): x truncated towards zero (Vensim; INTEGER(-2.5) = -2)",
    .native = "trunc",
};

/* quantum.c: Vensim's QUANTUM(x, q): x rounded towards zero to a multiple of q,
 * q * INTEGER(x / q); x itself when q is 0 or negative (tests/subscripted_round). */
#include "block.h"

#include <math.h>

static double quantum_eval(const bk_ctx *ctx, const double *args, int nargs)
{
    (void)ctx;
    (void)nargs;
    double x = args[0], q = args[1];
    if (!(q > 0))
        return isnan(q) ? NAN : x;
    return q * trunc(x / q);
}

const bk_block bk_quantum = {
    .name = "quantum",
    .min_args = 2,
    .max_args = 2,
    .eval = quantum_eval,
    .synopsis = "QUANTUM(x, q): x truncated to a multiple of q (x when q <= 0)",
};

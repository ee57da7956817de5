/* int.c: INT(x), the largest integer not above x (XMILE 1.0 section 3.5), i.e. floor.
 *
 * Floor, not truncation: INT(-2.5) is -3. Stella does the same (tests/builtin_int expects
 * INT(-19.875) = -20). Vensim's INTEGER truncates towards zero (integer.c); in a model converted
 * from Vensim the compiler's dialect makes INT mean INTEGER, as it did there (tests/rounding).
 */
#include "block.h"

#include <math.h>

static double int_eval(const bk_ctx *ctx, const double *args, int nargs)
{
    (void)ctx;
    (void)nargs;
    return floor(args[0]);
}

const bk_block bk_int = {
    .name = "int",
    .min_args = 1,
    .max_args = 1,
    .flags = 0,
    .eval = int_eval,
    .synopsis = "INT(x): largest integer <= x (floor: INT(-2.5) = -3)",
    .native = "floor",
};

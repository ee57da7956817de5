/* get_time_value.c: Vensim's GET TIME VALUE(relative_to, offset, measure) for the model's
 * own time: relative_to 0 is the time of the evaluation, 1 the initial time, and with measure
 * 0 (units of the model's time) the value is that time plus offset (tests/get_time_value).
 * The other measures are calendar dates (year, month, day of week ...) and relative_to 2 the
 * computer's clock, which a model's time does not tell: they give NaN, which stops the run
 * with the variable's name. */
#include "block.h"

#include <math.h>

static double get_time_value_eval(const bk_ctx *ctx, const double *args, int nargs)
{
    (void)nargs;
    double relative = args[0], offset = args[1], measure = args[2];
    if (measure != 0 || (relative != 0 && relative != 1))
        return NAN;
    return (relative == 0 ? ctx->time : ctx->start) + offset;
}

const bk_block bk_get_time_value = {
    .name = "get_time_value",
    .min_args = 3,
    .max_args = 3,
    .flags = BK_TIME_VARYING,
    .eval = get_time_value_eval,
    .synopsis = "GET TIME VALUE(relative_to, offset, measure): the time (0) or initial time "
                "(1) plus offset, measure 0",
};

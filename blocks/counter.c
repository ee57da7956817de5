/* counter.c: COUNTER(start, end), Stella's counter (isee's Stella help, Builtins >
 * Miscellaneous): start at the initial time, rising with time by one per time unit (DT each
 * step), and back to start on reaching end, so that it runs start, ..., end - DT, start, ...:
 *     start + (TIME - STARTTIME) MOD (end - start)
 * with the floored MOD; COUNTER(0, 12) counts the months of a year. The time is the step's
 * (ctx->step_time), so it holds through a Runge-Kutta step as a counter of steps should, and
 * rounded to a millionth of DT so that a count that should reach end exactly does not stop
 * a hair short of it. end = start is NaN, which stops the run naming the variable. */
#include "block.h"

#include <math.h>

static double counter_eval(const bk_ctx *ctx, const double *args, int nargs)
{
    (void)nargs;
    double start = args[0], span = args[1] - args[0];
    if (!(span != 0))
        return NAN;
    double t = ctx->step_time - ctx->start;
    double r = t - span * floor(t / span);
    double eps = 1e-6 * ctx->dt;
    if (fabs(r - span) < eps)
        r = 0; /* end reached: back to start */
    else if (fabs(r) < eps)
        r = 0;
    return start + r;
}

const bk_block bk_counter = {
    .name = "counter",
    .min_args = 2,
    .max_args = 2,
    .flags = BK_TIME_VARYING | BK_HELD,
    .eval = counter_eval,
    .synopsis = "COUNTER(start, end): start + (TIME - STARTTIME) MOD (end - start), a count "
                "that starts again at start on reaching end",
};

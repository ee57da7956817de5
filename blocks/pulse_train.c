/* pulse_train.c: Vensim's PULSE TRAIN(start, width, interval, end): 1 for width time units
 * (at least one step) from start, again every interval after it (0: once), while the time is
 * not past end; 0 otherwise. Read at the start of the step and compared at half a step, as
 * vensim_pulse.c: at a step time t it is 1 when start + k interval <= t < start + k interval
 * + width for some k >= 0 and t <= end.
 */
#include "block.h"

#include <math.h>

static double pulse_train_eval(const bk_ctx *ctx, const double *args, int nargs)
{
    (void)nargs;
    double start = args[0], width = args[1], interval = args[2], end = args[3];
    if (isnan(start) || isnan(width) || isnan(interval) || isnan(end))
        return NAN;
    if (width < ctx->dt)
        width = ctx->dt;
    double since = ctx->step_time + ctx->dt / 2 - start;
    if (since <= 0 || ctx->step_time - ctx->dt / 2 > end)
        return 0.0;
    if (interval > 0)
        since = fmod(since, interval);
    return since < width ? 1.0 : 0.0;
}

const bk_block bk_pulse_train = {
    .name = "pulse_train",
    .min_args = 4,
    .max_args = 4,
    .flags = BK_TIME_VARYING | BK_HELD,
    .eval = pulse_train_eval,
    .synopsis = "PULSE TRAIN(start, width, interval, end): 1 for width every interval from "
                "start to end",
};

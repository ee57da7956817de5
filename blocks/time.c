/* time.c: TIME, the current simulation time (XMILE 1.0 section 3.5).
 *
 * The time of this very evaluation: inside a Runge-Kutta step that is the stage's own time,
 * unlike STEP, PULSE and RAMP, which read the time at the start of the step.
 */
#include "block.h"

static double time_eval(const bk_ctx *ctx, const double *args, int nargs)
{
    (void)args;
    (void)nargs;
    return ctx->time;
}

const bk_block bk_time = {
    .name = "time",
    .min_args = 0,
    .max_args = 0,
    .flags = BK_TIME_VARYING,
    .eval = time_eval,
    .synopsis = "TIME: the current simulation time",
    .native = "time",
};

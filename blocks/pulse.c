/* pulse.c: PULSE(volume, first[, interval]) as XMILE defines it (section 3.5, test inputs):
 * volume/DT for one DT at time first, again every interval after it (0 or absent: once; a
 * negative interval is an error: at its position when written as a number, else NaN).
 *
 * Not Vensim's PULSE(start, width); a converted model carries its own translation. Reproduces
 * tests/input_functions: pulse(DT, 3, 2) is 1 at 3, 5, ..., 25 and 0 at every other step.
 */
#include "block.h"

#include <math.h>

/* The step that pulses is the one whose step_time + DT/2 is past a pulse time by less than
 * DT, i.e. the step time nearest to it. That makes exactly one step per pulse carry volume/DT,
 * so the volume delivered is exact, and at the step meant whatever rounding 0.1 * k has
 * gathered in the time (a bare time >= first pulses one step late when 1 has become
 * 0.9999999999999999). An interval shorter than DT pulses at every step. */
static double pulse_eval(const bk_ctx *ctx, const double *args, int nargs)
{
    double volume = args[0], first = args[1], interval = nargs > 2 ? args[2] : 0.0;
    double since = ctx->step_time + ctx->dt / 2 - first;

    /* a negative interval has no meaning: NaN stops the run, naming the variable */
    if (isnan(volume) || isnan(first) || isnan(interval) || interval < 0)
        return NAN;
    if (since <= 0)
        return 0.0;
    if (interval > 0)
        since = fmod(since, interval);
    return since < ctx->dt ? volume / ctx->dt : 0.0;
}

/* An interval written as a negative number is refused where it is written. */
static void pulse_check(bk_lower *L, const ps_node *call)
{
    double x;
    if (call->nargs > 2 && bk_fold(call->args[2], &x) && x < 0)
        bk_error(L, call->args[2], "PULSE's interval must not be negative, not %g", x);
}

const bk_block bk_pulse = {
    .name = "pulse",
    .min_args = 2,
    .max_args = 3,
    .flags = BK_TIME_VARYING | BK_HELD,
    .eval = pulse_eval,
    .check = pulse_check,
    .synopsis = "PULSE(volume, first[, interval]): volume/DT for one DT at first, "
                "repeated every interval",
};

/* vensim_pulse.c: Vensim's PULSE(start, width): 1 from time start for width time units (one
 * time step when width is 0), 0 at all other times. Not XMILE's PULSE(volume, first
 * [, interval]) (pulse.c), which has the same name: in a .mdl file PULSE means this block,
 * and `simple convert` writes it as VENSIM_PULSE.
 *
 * It reads the time at the start of the step, as STEP does, and compares at half a step, so
 * that rounding in the time does not move an edge: at a step time t it is 1 when
 * start <= t < start + width, for times that are multiples of the step.
 */
#include "block.h"

#include <math.h>

static double vensim_pulse_eval(const bk_ctx *ctx, const double *args, int nargs)
{
    (void)nargs;
    double start = args[0], width = args[1];
    if (isnan(start) || isnan(width))
        return NAN;
    if (width < ctx->dt)
        width = ctx->dt; /* Vensim: a width of 0 (or less than a step) is one step */
    double t = ctx->step_time + ctx->dt / 2;
    return t > start && t < start + width ? 1.0 : 0.0;
}

const bk_block bk_vensim_pulse = {
    .name = "vensim_pulse",
    .vensim = "pulse",
    .min_args = 2,
    .max_args = 2,
    .flags = BK_TIME_VARYING | BK_HELD,
    .eval = vensim_pulse_eval,
    .synopsis = "VENSIM_PULSE(start, width): Vensim's PULSE (so called in .mdl files), 1 from "
                "start for width",
};

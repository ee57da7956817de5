/* delay_fixed.c: Vensim's DELAY FIXED(input, delay_time, initial): input as it was delay_time
 * ago, and initial until that is before the start. Unlike XMILE's DELAY (delay.c) the delay
 * is a whole number of steps, fixed at the initial time: delay_time / DT rounded to the
 * nearest (half up), at least one step (tests/delay_fixed: 0.5 and 1.2 delay one step of 1,
 * 1.5 two, 3.7 four; a delay of 0 still delays one step). initial too is taken at the initial
 * time. The history is a ring of DF_CAP steps in the call's state: a longer delay is an error
 * at the first step (NaN, reported with the variable's name).
 */
#include "block.h"

#include <math.h>

enum { DF_CAP = 4096 }; /* steps the ring keeps */

/* The state of one call, zero at the start of each run: */
enum {
    DF_SEEN,  /* 1 once the initial values are taken */
    DF_INIT,  /* initial */
    DF_STEPS, /* the delay in steps */
    DF_RING,  /* then DF_CAP values, the input at step k in ring[k % DF_CAP] */
};

static double delay_fixed_eval(const bk_ctx *ctx, const double *args, int nargs, double *state)
{
    (void)nargs;
    if (!state[DF_SEEN]) {
        double n = floor(args[1] / ctx->dt + 0.5);
        state[DF_SEEN] = 1;
        state[DF_INIT] = args[2];
        state[DF_STEPS] = isnan(n) ? NAN : n < 1 ? 1 : n;
    }
    double steps = state[DF_STEPS];
    if (isnan(steps) || steps > DF_CAP)
        return NAN;
    if (ctx->initial)
        return state[DF_INIT];
    /* the step this evaluation belongs to (a Runge-Kutta stage belongs to its step) */
    double k = floor((ctx->time - ctx->start) / ctx->dt + 1e-6);
    if (k < 0)
        k = 0;
    double from = k - steps;
    double r = from < 0 ? state[DF_INIT] : state[DF_RING + (long)fmod(from, DF_CAP)];
    if (ctx->official) /* after the read: a delay of DF_CAP steps reads this very slot */
        state[DF_RING + (long)fmod(k, DF_CAP)] = args[0];
    return r;
}

const bk_block bk_delay_fixed = {
    .name = "delay_fixed",
    .min_args = 3,
    .max_args = 3,
    .flags = BK_TIME_VARYING,
    .eval_state = delay_fixed_eval,
    .n_state = DF_RING + DF_CAP,
    .synopsis = "DELAY FIXED(input, delay_time, initial): input delay_time ago, in whole steps "
                "fixed at the start",
};

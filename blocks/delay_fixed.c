/* delay_fixed.c: Vensim's DELAY FIXED(input, delay_time, initial): input as it was delay_time
 * ago, and initial until that is before the start. Unlike XMILE's DELAY (delay.c) the delay
 * is a whole number of steps, fixed at the initial time: delay_time / DT rounded to the
 * nearest (half up), at least one step (tests/delay_fixed: 0.5 and 1.2 delay one step of 1,
 * 1.5 two, 3.7 four; a delay of 0 still delays one step). initial too is taken at the initial
 * time. The history is a ring of exactly that many steps in a buffer of the simulation's
 * (bk_buffer), made at the initial time, so that the steps allocate nothing and any delay the
 * memory holds works; when it does not, NaN, reported with the variable's name.
 */
#include "block.h"

#include <limits.h>
#include <math.h>

/* The state of one call, zero at the start of each run: */
enum {
    DF_SEEN,  /* 1 once the initial values are taken */
    DF_INIT,  /* initial */
    DF_STEPS, /* the delay in steps, the ring's size: the input at step k in ring[k % steps] */
    DF_BUF,   /* the ring's handle (bk_buffer) */
    DF_NSTATE
};

static double delay_fixed_eval(const bk_ctx *ctx, const double *args, int nargs, double *state)
{
    (void)nargs;
    if (!state[DF_SEEN]) {
        double n = floor(args[1] / ctx->dt + 0.5);
        state[DF_SEEN] = 1;
        state[DF_INIT] = args[2];
        state[DF_STEPS] = isnan(n) ? NAN : n < 1 ? 1 : n;
        if (!(state[DF_STEPS] <= (double)INT_MAX) ||
            !bk_buffer(ctx, &state[DF_BUF], (size_t)state[DF_STEPS]))
            state[DF_STEPS] = NAN;
    }
    double steps = state[DF_STEPS];
    if (isnan(steps))
        return NAN;
    double *ring = bk_buffer(ctx, &state[DF_BUF], (size_t)steps);
    if (!ring)
        return NAN;
    if (ctx->initial)
        return state[DF_INIT];
    /* the step this evaluation belongs to (a Runge-Kutta stage belongs to its step) */
    double k = floor((ctx->time - ctx->start) / ctx->dt + 1e-6);
    if (k < 0)
        k = 0;
    double from = k - steps;
    double r = from < 0 ? state[DF_INIT] : ring[(long)fmod(from, steps)];
    if (ctx->official) /* after the read: from and k are the same slot */
        ring[(long)fmod(k, steps)] = args[0];
    return r;
}

const bk_block bk_delay_fixed = {
    .name = "delay_fixed",
    .min_args = 3,
    .max_args = 3,
    .flags = BK_TIME_VARYING,
    .eval_state = delay_fixed_eval,
    .n_state = DF_NSTATE,
    .synopsis = "DELAY FIXED(input, delay_time, initial): input delay_time ago, in whole steps "
                "fixed at the start",
};

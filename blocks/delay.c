/* delay.c: DELAY(input, delay_time [, initial]), the pipeline delay of XMILE 1.0 section
 * 3.5.3: input as it was delay_time ago, initial (default: input's initial value) while that
 * is before the start. Not stocks: a block with per-call state keeping input's history in a
 * buffer of the simulation's (bk_buffer), as long as the delay time needs: sized at the first
 * call for the delay time then (with room to spare), grown when a longer delay time reaches
 * back past it. Also Stella's HISTORY(x, t), the same history all kept. The input being an
 * argument, a loop through DELAY is a circular definition. */
#include "block.h"

#include <math.h>

/* The state of one call, zero at the start of each run: */
enum {
    DL_INIT,   /* the value before the start */
    DL_SEEN,   /* 1 once DL_INIT is set (the run's first call) */
    DL_BUF,    /* the buffer's handle (bk_buffer): a ring of (time, value) pairs */
    DL_CAP,    /* pairs the ring holds */
    DL_HEAD,   /* the oldest pair's place in the ring */
    DL_COUNT,  /* pairs kept */
    DL_LOST,   /* 1 once a pair was dropped: the oldest kept is not the run's first */
    DL_NSTATE
};

/* pairs a ring holds at least, however short the delay, unless the run has fewer steps: so
 * that a delay time that jumps up (3 + STEP(20, 50)) in a run of ordinary length still finds
 * the history it reaches back to (64 KiB a call) */
enum { DL_MIN_CAP = 4096 };
/* pairs a ring holds at most at first (64 MiB), however long the delay: a longer history is
 * grown to as the run comes to need it */
enum { DL_MAX_FIRST = 1 << 22 };

/* The history is input as sampled by each step's first evaluation (ctx->official), a ring of
 * (time, value) pairs. A delayed time between two samples interpolates linearly; past the
 * newest (a delay shorter than the step, in a Runge-Kutta stage or between an adaptive
 * method's save times) it interpolates from the newest to the current input. At exactly
 * start + delay_time the value is input's at the start, as in the conformance suite's
 * delay_xmile (saved by Stella Architect). The delay time may vary; below 0 it counts as 0.
 *
 * What is kept: a sample is dropped only when the ring is full and the next one is at or
 * before now - delay_time, so that the value now can always be computed; when a delay time
 * grows no faster than time passes, now - delay_time never moves back and nothing dropped is
 * ever needed again. The ring is sized at the first call to twice the steps the delay time
 * then spans, at least DL_MIN_CAP, at most the run's steps (then nothing is ever dropped), so
 * that a delay time varying within that needs no allocation during the run; a ring full of
 * samples still needed doubles. A delay time that jumps up further than the ring reaches back
 * asks for a sample already dropped: NaN, which stops the run naming the variable, rather
 * than a value from another time. */

/* The k-th oldest pair kept, 0 <= k < state[DL_COUNT]. */
static double *dl_sample(double *ring, const double *state, long k)
{
    long cap = (long)state[DL_CAP], head = (long)state[DL_HEAD];
    return ring + 2 * ((head + k) % cap);
}

/* The ring with room for one more pair, grown when it is full and its oldest pair is still
 * needed at time tau; NULL when memory ran out. */
static double *dl_make_room(const bk_ctx *ctx, double *state, double *ring, double tau,
                            double eps, int keep)
{
    long cap = (long)state[DL_CAP], count = (long)state[DL_COUNT];
    if (count < cap)
        return ring;
    if (!keep && count >= 2 && dl_sample(ring, state, 1)[0] <= tau + eps) {
        state[DL_HEAD] = (double)(((long)state[DL_HEAD] + 1) % cap); /* the oldest is done */
        state[DL_COUNT] = (double)(count - 1);
        state[DL_LOST] = 1;
        return ring;
    }
    /* double the ring: the pairs before the head move behind the old end, so that the
     * pairs kept run on from the head without wrapping */
    ring = bk_buffer(ctx, &state[DL_BUF], (size_t)(4 * cap));
    if (!ring)
        return NULL;
    long head = (long)state[DL_HEAD];
    for (long i = 0; i < 2 * head; i++)
        ring[2 * cap + i] = ring[i];
    state[DL_CAP] = (double)(2 * cap);
    return ring;
}

static double dl_lerp(const double *a, const double *b, double tau)
{
    return a[1] + (b[1] - a[1]) * ((tau - a[0]) / (b[0] - a[0]));
}

/* x as it was delay_time ago, init before the start; keep: every sample is kept (HISTORY,
 * whose time may reach back anywhere), the ring sized for the whole run. */
static double dl_core(const bk_ctx *ctx, double x, double delay_time, double init, int keep,
                      double *state)
{
    double now = ctx->time, d = delay_time > 0 ? delay_time : 0;
    double eps = 1e-6 * ctx->dt; /* sample times are multiples of dt up to rounding */

    if (!state[DL_SEEN]) {
        state[DL_INIT] = init;
        state[DL_SEEN] = 1;
        /* twice the steps the delay spans, at least DL_MIN_CAP, no more than the run has */
        double run = ceil((ctx->stop - ctx->start) / ctx->dt) + 4;
        double steps = isfinite(d) && !keep ? 2 * (ceil(d / ctx->dt) + 2) : run;
        double cap = steps > DL_MIN_CAP ? steps : DL_MIN_CAP;
        cap = cap < run ? cap : run;
        state[DL_CAP] = cap < DL_MAX_FIRST ? cap : DL_MAX_FIRST;
        if (!bk_buffer(ctx, &state[DL_BUF], (size_t)(2 * state[DL_CAP])))
            state[DL_CAP] = 0;
    }
    if (ctx->initial)
        return state[DL_INIT];
    if (state[DL_CAP] == 0)
        return NAN; /* no memory for the history */
    double *ring = bk_buffer(ctx, &state[DL_BUF], (size_t)(2 * state[DL_CAP]));
    if (!ring)
        return NAN;
    double tau = now - d;
    if (ctx->official) {
        long count = (long)state[DL_COUNT];
        double *last = count > 0 ? dl_sample(ring, state, count - 1) : NULL;
        if (last && last[0] >= now - eps) {
            last[1] = x; /* the same time again: keep the latest value */
        } else {
            ring = dl_make_room(ctx, state, ring, isnan(tau) ? now : tau, eps, keep);
            if (!ring) {
                state[DL_CAP] = 0;
                return NAN;
            }
            double *slot = dl_sample(ring, state, (long)state[DL_COUNT]);
            slot[0] = now;
            slot[1] = x;
            state[DL_COUNT] += 1;
        }
    }
    if (isnan(delay_time))
        return NAN;

    if (tau < ctx->start - eps)
        return state[DL_INIT];
    long kept = (long)state[DL_COUNT];
    if (kept == 0)
        return x;
    const double *newest = dl_sample(ring, state, kept - 1);
    if (tau >= newest[0] - eps) {
        if (tau <= newest[0] + eps || now <= newest[0])
            return newest[1];
        const double cur[2] = {now, x};
        return tau >= now ? x : dl_lerp(newest, cur, tau);
    }
    const double *oldest = dl_sample(ring, state, 0);
    if (tau < oldest[0] - eps && state[DL_LOST])
        return NAN; /* the history reached for was dropped (see above) */
    if (tau <= oldest[0] + eps)
        return oldest[1];
    /* binary search for the last sample at or before tau */
    long lo = 0, hi = kept - 1; /* sample lo <= tau + eps < sample hi */
    while (hi - lo > 1) {
        long mid = lo + (hi - lo) / 2;
        if (dl_sample(ring, state, mid)[0] <= tau + eps)
            lo = mid;
        else
            hi = mid;
    }
    const double *a = dl_sample(ring, state, lo);
    if (tau <= a[0] + eps)
        return a[1];
    return dl_lerp(a, dl_sample(ring, state, hi), tau);
}

static double delay_eval(const bk_ctx *ctx, const double *args, int nargs, double *state)
{
    return dl_core(ctx, args[0], args[1], nargs > 2 ? args[2] : args[0], 0, state);
}

/* HISTORY(x, t), Stella's (isee's Stella help, Builtins > Special): the value x had at time
 * t, from the same history as DELAY(x, TIME - t) but all of it kept: x's initial value for a t
 * before the start, x now for a t at or after the current time, interpolated between steps
 * as DELAY is. */
static double history_eval(const bk_ctx *ctx, const double *args, int nargs, double *state)
{
    (void)nargs;
    return dl_core(ctx, args[0], ctx->time - args[1], args[0], 1, state);
}

const bk_block bk_history = {
    .name = "history",
    .min_args = 2,
    .max_args = 2,
    .flags = BK_TIME_VARYING,
    .eval_state = history_eval,
    .n_state = DL_NSTATE,
    .synopsis = "HISTORY(x, t): the value x had at time t",
};

const bk_block bk_delay = {
    .name = "delay",
    .min_args = 2,
    .max_args = 3,
    .flags = BK_TIME_VARYING,
    .eval_state = delay_eval,
    .n_state = DL_NSTATE,
    .synopsis = "DELAY(input, delay_time [, initial]): input delay_time ago (pipeline delay)",
};

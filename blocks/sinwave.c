/* sinwave.c: Stella's periodic test inputs (isee's Stella help, Builtins > Test input):
 *   SINWAVE(amplitude, period)   amplitude * SIN(2 * PI * TIME / period)
 *   COSWAVE(amplitude, period)   amplitude * COS(2 * PI * TIME / period)
 * measured from time 0, as Stella's are, so that a run starting elsewhere sees the same wave
 * at the same times. They read TIME, the evaluation's own time (a Runge-Kutta stage's), as
 * SIN(TIME) would: a smooth input, not one held over the step. A period of 0 is NaN, which
 * stops the run naming the variable. */
#include "block.h"

#include <math.h>

/* 2 * PI * TIME / period, in the order the equation would compute it (PI as pi.c has it). */
static double wave_phase(const bk_ctx *ctx, double period)
{
    return 2 * 3.14159265358979323846 * ctx->time / period;
}

static double sinwave_eval(const bk_ctx *ctx, const double *args, int nargs)
{
    (void)nargs;
    if (args[1] == 0)
        return NAN;
    return args[0] * sin(wave_phase(ctx, args[1]));
}

static double coswave_eval(const bk_ctx *ctx, const double *args, int nargs)
{
    (void)nargs;
    if (args[1] == 0)
        return NAN;
    return args[0] * cos(wave_phase(ctx, args[1]));
}

const bk_block bk_sinwave = {
    .name = "sinwave",
    .min_args = 2,
    .max_args = 2,
    .flags = BK_TIME_VARYING,
    .eval = sinwave_eval,
    .synopsis = "SINWAVE(amplitude, period): amplitude * SIN(2 * PI * TIME / period)",
};

const bk_block bk_coswave = {
    .name = "coswave",
    .min_args = 2,
    .max_args = 2,
    .flags = BK_TIME_VARYING,
    .eval = coswave_eval,
    .synopsis = "COSWAVE(amplitude, period): amplitude * COS(2 * PI * TIME / period)",
};

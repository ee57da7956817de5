/* montecarlo.c: MONTECARLO(probability [, seed]), Stella's random event (isee's Stella help,
 * Builtins > Statistical): 1 with the chance probability / 100 * DT at each step, else 0;
 * probability is a percentage per unit of time, so MONTECARLO(50) fires about every other
 * time unit whatever the DT. Drawn as every random block draws (random.c's bk_rand_eval: one
 * number per step, a seed giving the call a stream of its own). */
#include "random.h"

/* p[0]: the chance of an event in this step */
static double montecarlo_draw(gsl_rng *r, const double *p)
{
    return gsl_rng_uniform(r) < p[0] ? 1.0 : 0.0;
}

static double montecarlo_eval(const bk_ctx *ctx, const double *args, int nargs, double *state)
{
    double a[2] = {args[0] / 100 * ctx->dt, nargs > 1 ? args[1] : 0};
    return bk_rand_eval(ctx, a, nargs, 1, state, montecarlo_draw);
}

const bk_block bk_montecarlo = {
    .name = "montecarlo",
    .min_args = 1,
    .max_args = 2,
    .flags = BK_TIME_VARYING | BK_HELD,
    .eval_state = montecarlo_eval,
    .n_state = BK_RAND_NSTATE,
    .synopsis = "MONTECARLO(probability [, seed]): 1 with the chance probability% * DT each "
                "step, else 0",
};

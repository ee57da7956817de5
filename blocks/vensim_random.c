/* vensim_random.c: Vensim's random functions, each with its bounds and its seed:
 *   RANDOM 0 1()                                        uniform in [0, 1)
 *   RANDOM UNIFORM(min, max, seed)                      uniform in [min, max)
 *   RANDOM NORMAL(min, max, mean, sd, seed)             normal
 *   RANDOM EXPONENTIAL(min, max, shift, stretch, seed)  shift + stretch * exponential(mean 1)
 *   RANDOM GAMMA(min, max, order, shift, stretch, seed) shift + stretch * gamma(order, 1)
 *   RANDOM BETA(min, max, alpha, beta, shift, stretch, seed)  shift + stretch * beta(a, b)
 *   RANDOM LOGNORMAL(min, max, mean, sd, shift, stretch, seed) shift + stretch * a lognormal
 *                                                       whose own mean and sd these are
 *   RANDOM POISSON(min, max, mean, shift, stretch, seed) shift + stretch * Poisson(mean)
 *   RANDOM BINOMIAL(min, max, p, n, shift, stretch, seed) shift + stretch * binomial(p, n)
 *   RANDOM TRIANGULAR(min, max, start, peak, end, seed) triangular from start to end
 * Vensim truncates each to [min, max]: a number outside is drawn again (up to RV_TRIES times,
 * then the bound is taken). A seed of 0 draws from the simulation's stream, any other from a
 * stream of the call's own (random.c's bk_rand_eval says when numbers are drawn and held).
 * Vensim's own generator is not reproduced: a run gives other numbers than Vensim's.
 */
#include "random.h"

#include <math.h>

#include <gsl/gsl_randist.h>

enum { RV_TRIES = 100 };

/* The draw from p (p[0], p[1]: the bounds, then the distribution's parameters) by dist,
 * redrawn while outside the bounds. */
static double rv_bounded(gsl_rng *r, const double *p, double (*dist)(gsl_rng *r, const double *q))
{
    double lo = p[0], hi = p[1];
    if (!(lo <= hi))
        return NAN;
    double x = NAN;
    for (int k = 0; k < RV_TRIES; k++) {
        x = dist(r, p + 2);
        if (isnan(x) || (x >= lo && x <= hi))
            return x;
    }
    return x < lo ? lo : hi;
}

/* Evaluates with nparams parameters before the seed, which is the last argument. */
static double rv_eval(const bk_ctx *ctx, const double *args, int nargs, double *state,
                      int nparams, double (*draw)(gsl_rng *r, const double *params))
{
    int seeded = nargs > nparams && args[nparams] != 0;
    return bk_rand_eval(ctx, args, seeded ? nargs : nparams, nparams, state, draw);
}

static double rv_unit(gsl_rng *r, const double *p)
{
    (void)p;
    return gsl_rng_uniform(r);
}
static double random_0_1_eval(const bk_ctx *ctx, const double *args, int nargs, double *state)
{
    return rv_eval(ctx, args, nargs, state, 0, rv_unit);
}

static double rv_flat(gsl_rng *r, const double *p)
{
    return p[0] <= p[1] ? gsl_ran_flat(r, p[0], p[1]) : NAN;
}
static double random_uniform_eval(const bk_ctx *ctx, const double *args, int nargs, double *state)
{
    return rv_eval(ctx, args, nargs, state, 2, rv_flat);
}

static double rv_normal(gsl_rng *r, const double *q)
{
    return q[1] < 0 ? NAN : q[0] + gsl_ran_gaussian(r, q[1]);
}
static double rv_normal_b(gsl_rng *r, const double *p) { return rv_bounded(r, p, rv_normal); }
static double random_normal_eval(const bk_ctx *ctx, const double *args, int nargs, double *state)
{
    return rv_eval(ctx, args, nargs, state, 4, rv_normal_b);
}

static double rv_exponential(gsl_rng *r, const double *q)
{
    return q[0] + q[1] * gsl_ran_exponential(r, 1.0);
}
static double rv_exponential_b(gsl_rng *r, const double *p)
{
    return rv_bounded(r, p, rv_exponential);
}
static double random_exponential_eval(const bk_ctx *ctx, const double *args, int nargs,
                                      double *state)
{
    return rv_eval(ctx, args, nargs, state, 4, rv_exponential_b);
}

static double rv_gamma(gsl_rng *r, const double *q)
{
    return q[0] > 0 ? q[1] + q[2] * gsl_ran_gamma(r, q[0], 1.0) : NAN;
}
static double rv_gamma_b(gsl_rng *r, const double *p) { return rv_bounded(r, p, rv_gamma); }
static double random_gamma_eval(const bk_ctx *ctx, const double *args, int nargs, double *state)
{
    return rv_eval(ctx, args, nargs, state, 5, rv_gamma_b);
}

static double rv_beta(gsl_rng *r, const double *q)
{
    return q[0] > 0 && q[1] > 0 ? q[2] + q[3] * gsl_ran_beta(r, q[0], q[1]) : NAN;
}
static double rv_beta_b(gsl_rng *r, const double *p) { return rv_bounded(r, p, rv_beta); }
static double random_beta_eval(const bk_ctx *ctx, const double *args, int nargs, double *state)
{
    return rv_eval(ctx, args, nargs, state, 6, rv_beta_b);
}

/* mean and sd of the lognormal itself: the underlying normal's are mu and sigma */
static double rv_lognormal(gsl_rng *r, const double *q)
{
    double mean = q[0], sd = q[1];
    if (!(mean > 0) || sd < 0)
        return NAN;
    double s2 = log(1 + sd * sd / (mean * mean));
    return q[2] + q[3] * gsl_ran_lognormal(r, log(mean) - s2 / 2, sqrt(s2));
}
static double rv_lognormal_b(gsl_rng *r, const double *p) { return rv_bounded(r, p, rv_lognormal); }
static double random_lognormal_eval(const bk_ctx *ctx, const double *args, int nargs,
                                    double *state)
{
    return rv_eval(ctx, args, nargs, state, 6, rv_lognormal_b);
}

static double rv_poisson(gsl_rng *r, const double *q)
{
    return q[0] >= 0 ? q[1] + q[2] * gsl_ran_poisson(r, q[0]) : NAN;
}
static double rv_poisson_b(gsl_rng *r, const double *p) { return rv_bounded(r, p, rv_poisson); }
static double random_poisson_eval(const bk_ctx *ctx, const double *args, int nargs, double *state)
{
    return rv_eval(ctx, args, nargs, state, 5, rv_poisson_b);
}

static double rv_binomial(gsl_rng *r, const double *q)
{
    double p = q[0], n = floor(q[1]);
    if (!(p >= 0 && p <= 1) || !(n >= 0 && n < 4294967296.0))
        return NAN;
    return q[2] + q[3] * gsl_ran_binomial(r, p, (unsigned)n);
}
static double rv_binomial_b(gsl_rng *r, const double *p) { return rv_bounded(r, p, rv_binomial); }
static double random_binomial_eval(const bk_ctx *ctx, const double *args, int nargs,
                                   double *state)
{
    return rv_eval(ctx, args, nargs, state, 6, rv_binomial_b);
}

/* triangular from a to c with its peak at b, by the inverse of its distribution function */
static double rv_triangular(gsl_rng *r, const double *q)
{
    double a = q[0], b = q[1], c = q[2];
    if (!(a <= b && b <= c) || a == c)
        return a == c ? a : NAN;
    double u = gsl_rng_uniform(r);
    double f = (b - a) / (c - a);
    return u < f ? a + sqrt(u * (c - a) * (b - a)) : c - sqrt((1 - u) * (c - a) * (c - b));
}
static double rv_triangular_b(gsl_rng *r, const double *p)
{
    return rv_bounded(r, p, rv_triangular);
}
static double random_triangular_eval(const bk_ctx *ctx, const double *args, int nargs,
                                     double *state)
{
    return rv_eval(ctx, args, nargs, state, 5, rv_triangular_b);
}

#define RV_BLOCK(id, canon, nparams, fn, text)                                                 \
    const bk_block bk_##id = {                                                                 \
        .name = canon,                                                                         \
        .min_args = nparams,                                                                   \
        .max_args = nparams + 1,                                                               \
        .flags = BK_TIME_VARYING | BK_HELD,                                                    \
        .eval_state = fn,                                                                      \
        .n_state = BK_RAND_NSTATE,                                                             \
        .synopsis = text,                                                                      \
    };

RV_BLOCK(random_0_1, "random_0_1", 0, random_0_1_eval, "RANDOM 0 1(): uniform in [0, 1)")
RV_BLOCK(random_uniform, "random_uniform", 2, random_uniform_eval,
         "RANDOM UNIFORM(min, max, seed): uniform in [min, max)")
RV_BLOCK(random_normal, "random_normal", 4, random_normal_eval,
         "RANDOM NORMAL(min, max, mean, sd, seed): normal, bounded")
RV_BLOCK(random_exponential, "random_exponential", 4, random_exponential_eval,
         "RANDOM EXPONENTIAL(min, max, shift, stretch, seed): exponential, bounded")
RV_BLOCK(random_gamma, "random_gamma", 5, random_gamma_eval,
         "RANDOM GAMMA(min, max, order, shift, stretch, seed): gamma, bounded")
RV_BLOCK(random_beta, "random_beta", 6, random_beta_eval,
         "RANDOM BETA(min, max, alpha, beta, shift, stretch, seed): beta, bounded")
RV_BLOCK(random_lognormal, "random_lognormal", 6, random_lognormal_eval,
         "RANDOM LOGNORMAL(min, max, mean, sd, shift, stretch, seed): lognormal, bounded")
RV_BLOCK(random_poisson, "random_poisson", 5, random_poisson_eval,
         "RANDOM POISSON(min, max, mean, shift, stretch, seed): Poisson, bounded")
RV_BLOCK(random_binomial, "random_binomial", 6, random_binomial_eval,
         "RANDOM BINOMIAL(min, max, p, n, shift, stretch, seed): binomial, bounded")
RV_BLOCK(random_triangular, "random_triangular", 5, random_triangular_eval,
         "RANDOM TRIANGULAR(min, max, start, peak, end, seed): triangular, bounded")

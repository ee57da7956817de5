/* smthn.c: SMTHN(input, averaging_time, n [, initial]) (XMILE 1.0 section 3.5.3) and Vensim's
 * SMOOTH N(input, delay_time, initial, n): n cascaded first-order smooths of averaging_time/n,
 * each starting at initial (default: input's initial value); the value is the last. n is
 * taken at the initial time, and must be known there when the model is compiled (a number,
 * or variables and time functions of the start, as Vensim's "2 + STEP(1, 10)"). Also the
 * helpers of the delay family (blocks/delays.h), among them the chain of smooths that SMTH1,
 * SMTH3 and TREND lower to. */
#include "delays.h"
#include "limit.h"

#include <math.h>

/* arg itself when it is cheap and stateless to read in several places (a number, a plain
 * name), else a reference to a hidden auxiliary computing it once per evaluation. */
ps_node *bk_dly_once(bk_lower *L, ps_node *arg, const char *what)
{
    if (!arg || arg->kind == PS_NUM || (arg->kind == PS_NAME && arg->nargs == 0))
        return arg;
    return bk_ref(L, bk_hidden_aux(L, arg, what));
}

ps_node *bk_dly_time(bk_lower *L, ps_node *arg, const char *fn, const char *what)
{
    double x;
    if (bk_fold(arg, &x)) {
        if (x < 0) {
            bk_error(L, arg, "%s's %s must not be negative, not %g", fn,
                     fn[0] == 'D' ? "delay time" : "averaging time", x);
            return NULL;
        }
        return bk_dly_once(L, arg, what);
    }
    /* IF t < 0 THEN NaN ELSE t, over t computed once */
    ps_node *t = bk_dly_once(L, arg, what);
    ps_node *test = t ? bk_binary(L, PS_LT, t, bk_num(L, 0)) : NULL;
    ps_node *guard = test ? bk_node(L, PS_IF, 3) : NULL;
    if (guard) {
        guard->args[0] = test;
        guard->args[1] = bk_num(L, NAN);
        guard->args[2] = t;
        guard->offset = arg->offset;
    }
    ps_node *r = guard && guard->args[1] ? bk_ref(L, bk_hidden_aux(L, guard, what)) : NULL;
    if (!r)
        bk_error(L, arg, "out of memory lowering %s", fn);
    return r;
}

/* The order given as argument i of call (its value at the initial time, rounded, at least 1),
 * or -1 after recording an error. fn is the function's name for messages ("SMTHN"). */
int bk_dly_order(bk_lower *L, const ps_node *call, int i, const char *fn)
{
    const ps_node *arg = call->args[i];
    double x;
    if ((!bk_fold(arg, &x) && !bk_initial_number(L, arg, &x)) || !isfinite(x)) {
        bk_error(L, arg,
                 "%s's order must be a number known at the initial time (constants and time "
                 "functions)",
                 fn);
        return -1;
    }
    double n = floor(x + 0.5);
    if (n < 1) {
        bk_error(L, arg, "%s's order must be at least 1, not %g", fn, x);
        return -1;
    }
    if (n > lm_get(bk_limits(L), SD_LIMIT_DELAY_ORDER)) {
        char msg[700];
        bk_error(L, arg, "%s",
                 lm_text(msg, sizeof msg, bk_limits(L), SD_LIMIT_DELAY_ORDER,
                         "%s's order is %g", fn, n));
        return -1;
    }
    return (int)n;
}

/* time/n, the time constant of one of n stages: time itself for one stage, folded for a
 * number, else a hidden auxiliary. */
ps_node *bk_dly_stage_time(bk_lower *L, ps_node *time, int n, const char *what)
{
    if (n == 1 || !time)
        return time;
    if (time->kind == PS_NUM)
        return bk_num(L, time->num / n);
    return bk_ref(L, bk_hidden_aux(L, bk_binary(L, PS_DIV, time, bk_num(L, n)), what));
}

/* Builds n cascaded first-order smooths of input with time/n each, stage k's net inflow
 * (stage k-1 - stage k) / (time/n), every stage starting at init; returns a reference to the
 * last stage, or NULL when out of memory. The nodes given are shared, so they must already be
 * single-evaluation ones (bk_dly_once). */
ps_node *bk_dly_smooth_chain(bk_lower *L, ps_node *input, ps_node *time, ps_node *init, int n,
                             const char *what)
{
    ps_node *stage_time = bk_dly_stage_time(L, time, n, what);
    ps_node *prev = input;
    for (int k = 0; k < n && prev && stage_time; k++) {
        int s = bk_hidden_stock(L, what);
        ps_node *gap = bk_binary(L, PS_SUB, prev, bk_ref(L, s));
        ps_node *flow = gap ? bk_binary(L, PS_DIV, gap, stage_time) : NULL;
        if (s < 0 || !flow)
            return NULL;
        bk_stock_define(L, s, init, flow);
        prev = bk_ref(L, s);
    }
    return stage_time ? prev : NULL;
}

static ps_node *smthn_lower(bk_lower *L, ps_node *call)
{
    int n = bk_dly_order(L, call, 2, "SMTHN");
    if (n < 0)
        return NULL;
    ps_node *input = bk_dly_once(L, call->args[0], "SMTHN_INPUT");
    ps_node *time = bk_dly_time(L, call->args[1], "SMTHN", "SMTHN_TIME");
    if (!time)
        return NULL;
    ps_node *init = call->nargs > 3 ? bk_dly_once(L, call->args[3], "SMTHN_INIT") : input;
    ps_node *r = input && time && init ? bk_dly_smooth_chain(L, input, time, init, n, "SMTHN")
                                       : NULL;
    if (!r)
        bk_error(L, call, "out of memory lowering SMTHN");
    return r;
}

const bk_block bk_smthn = {
    .name = "smthn",
    .min_args = 3,
    .max_args = 4,
    .lower = smthn_lower,
    .synopsis = "SMTHN(input, averaging_time, n [, initial]): n-th order exponential smooth",
};

/* SMOOTH N(input, delay_time, initial, n): SMTHN's arguments in Vensim's order. */
static ps_node *smooth_n_lower(bk_lower *L, ps_node *call)
{
    ps_node *x = bk_node(L, PS_CALL, 4);
    if (!x) {
        bk_error(L, call, "out of memory lowering SMOOTH N");
        return NULL;
    }
    x->name = call->name;
    x->raw = call->raw;
    x->offset = call->offset;
    x->args[0] = call->args[0];
    x->args[1] = call->args[1];
    x->args[2] = call->args[3];
    x->args[3] = call->args[2];
    return smthn_lower(L, x);
}

const bk_block bk_smooth_n = {
    .name = "smooth_n",
    .min_args = 4,
    .max_args = 4,
    .lower = smooth_n_lower,
    .synopsis = "SMOOTH N(input, delay_time, initial, n): Vensim's n-th order smooth (SMTHN)",
};

/* smthn.c: SMTHN(input, averaging_time, n [, initial]) (XMILE 1.0 section 3.5.3) and Vensim's
 * SMOOTH N(input, delay_time, initial, n): n cascaded first-order smooths of averaging_time/n,
 * each starting at initial (default: input's initial value); the value is the last. n is
 * taken at the initial time, and must be known there when the model is compiled (a number,
 * or variables and time functions of the start, as Vensim's "2 + STEP(1, 10)"). Also the
 * helpers of the delay family (blocks/delays.h), among them the chain of smooths that SMTH1,
 * SMTH3 and TREND lower to. */
#include "delays.h"

#include <math.h>

/* arg itself when it is cheap and stateless to read in several places (a number, a plain
 * name), else a reference to a hidden auxiliary computing it once per evaluation. */
ps_node *bk_dly_once(bk_lower *L, ps_node *arg, const char *what)
{
    if (!arg || arg->kind == PS_NUM || (arg->kind == PS_NAME && arg->nargs == 0))
        return arg;
    return bk_ref(L, bk_hidden_aux(L, arg, what));
}

/* Folds a tree of number literals and arithmetic into *out; 0 when it holds anything else. */
static int bk_dly_fold(const ps_node *n, double *out)
{
    double a, b;
    switch (n->kind) {
    case PS_NUM: *out = n->num; return 1;
    case PS_UNARY:
        if (n->op == PS_NOT || !bk_dly_fold(n->args[0], &a))
            return 0;
        *out = n->op == PS_NEG ? -a : a;
        return 1;
    case PS_BINARY:
        if (!bk_dly_fold(n->args[0], &a) || !bk_dly_fold(n->args[1], &b))
            return 0;
        switch (n->op) {
        case PS_ADD: *out = a + b; return 1;
        case PS_SUB: *out = a - b; return 1;
        case PS_MUL: *out = a * b; return 1;
        case PS_DIV: *out = a / b; return 1;
        case PS_POW: *out = pow(a, b); return 1;
        case PS_MOD: *out = a - b * floor(a / b); return 1;
        default: return 0;
        }
    default: return 0;
    }
}

/* The order given as argument i of call (its value at the initial time, rounded, at least 1),
 * or -1 after recording an error. fn is the function's name for messages ("SMTHN"). */
int bk_dly_order(bk_lower *L, const ps_node *call, int i, const char *fn)
{
    const ps_node *arg = call->args[i];
    double x;
    if ((!bk_dly_fold(arg, &x) && !bk_initial_number(L, arg, &x)) || !isfinite(x)) {
        bk_error(L, arg,
                 "%s's order must be a number known at the initial time (constants and time "
                 "functions)",
                 fn);
        return -1;
    }
    double n = floor(x + 0.5);
    if (n < 1 || n > BK_DLY_MAX_ORDER) {
        bk_error(L, arg, "%s's order must be from 1 to %d, not %g", fn, BK_DLY_MAX_ORDER, x);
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
    ps_node *time = bk_dly_once(L, call->args[1], "SMTHN_TIME");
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

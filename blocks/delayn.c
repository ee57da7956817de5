/* delayn.c: DELAYN(input, delay_time, n [, initial]), the n-th order material delay of XMILE
 * 1.0 section 3.5.3, and Vensim's DELAY N(input, delay_time, initial, n), the same function
 * with its arguments in another order: n cascaded stocks, each draining at S_k /
 * (delay_time/n) into the next and starting at initial * delay_time/n (default: input's
 * initial value); the value is the last outflow. n is taken at the initial time (see smthn.c).
 * Also bk_dly_delay_chain, which DELAY1 and DELAY3 lower to as well. */
#include "delays.h"

/* Builds n cascaded stocks: stage k's inflow is stage k-1's outflow (the first's is input),
 * its outflow S_k / (time/n), a hidden auxiliary; every stock starts at init * time/n (input
 * when init is NULL). Returns a reference to the last outflow, or NULL when out of memory. The
 * nodes given are shared, so they must already be single-evaluation ones (bk_dly_once). */
ps_node *bk_dly_delay_chain(bk_lower *L, ps_node *input, ps_node *time, ps_node *init, int n,
                            const char *what)
{
    ps_node *stage_time = bk_dly_stage_time(L, time, n, what);
    ps_node *contents = stage_time ? bk_binary(L, PS_MUL, init ? init : input, stage_time) : NULL;
    ps_node *in = input;
    int out = -1;
    for (int k = 0; k < n && in && contents; k++) {
        int s = bk_hidden_stock(L, what);
        ps_node *rate = bk_binary(L, PS_DIV, bk_ref(L, s), stage_time);
        out = rate ? bk_hidden_aux(L, rate, what) : -1;
        ps_node *net = bk_binary(L, PS_SUB, in, bk_ref(L, out));
        if (s < 0 || out < 0 || !net)
            return NULL;
        bk_stock_define(L, s, contents, net);
        in = bk_ref(L, out);
    }
    return contents && in ? bk_ref(L, out) : NULL;
}

static ps_node *delay_n_lower(bk_lower *L, ps_node *call);

static ps_node *delayn_lower(bk_lower *L, ps_node *call)
{
    if (bk_vensim_dialect(L) && call->nargs == 4) {
        /* xmutil writes Vensim's DELAY N(input, time, initial, n) as DELAYN(input, time, n,
         * initial): in a model converted from Vensim it is Vensim's, whose later stages drain
         * at the delay time their material entered with (tests/delays of the suite) */
        ps_node *args[4] = {call->args[0], call->args[1], call->args[3], call->args[2]};
        for (int i = 0; i < 4; i++)
            call->args[i] = args[i];
        return delay_n_lower(L, call);
    }
    int n = bk_dly_order(L, call, 2, "DELAYN");
    if (n < 0)
        return NULL;
    ps_node *input = bk_dly_once(L, call->args[0], "DELAYN_INPUT");
    ps_node *time = bk_dly_time(L, call->args[1], "DELAYN", "DELAYN_TIME");
    if (!time)
        return NULL;
    ps_node *init = call->nargs > 3 ? bk_dly_once(L, call->args[3], "DELAYN_INIT") : NULL;
    ps_node *r = input && time ? bk_dly_delay_chain(L, input, time, init, n, "DELAYN") : NULL;
    if (!r)
        bk_error(L, call, "out of memory lowering DELAYN");
    return r;
}

const bk_block bk_delayn = {
    .name = "delayn",
    .min_args = 3,
    .max_args = 4,
    .lower = delayn_lower,
    .synopsis = "DELAYN(input, delay_time, n [, initial]): n-th order material delay",
};

/* Vensim's DELAY N(input, delay_time, initial, n). DELAYN's structure, with one difference
 * that shows when the delay time changes: stage k drains with the delay time of k - 1 steps
 * before (a chain of PREVIOUS), as Vensim's results show (tests/delays: after a step in the
 * delay time the second of two stages still drains at the old time for one step). With a
 * constant delay time it is DELAYN exactly. */
static ps_node *delay_n_lower(bk_lower *L, ps_node *call)
{
    ps_node *order[4] = {call->args[0], call->args[1], call->args[3], call->args[2]};
    ps_node *x = bk_node(L, PS_CALL, 4);
    if (!x) {
        bk_error(L, call, "out of memory lowering DELAY N");
        return NULL;
    }
    x->name = call->name;
    x->raw = call->raw;
    x->offset = call->offset;
    for (int i = 0; i < 4; i++)
        x->args[i] = order[i];
    int n = bk_dly_order(L, x, 2, "DELAY N");
    if (n < 0)
        return NULL;
    ps_node *input = bk_dly_once(L, call->args[0], "DELAY_N_INPUT");
    ps_node *time = bk_dly_once(L, call->args[1], "DELAY_N_TIME");
    ps_node *init = bk_dly_once(L, call->args[2], "DELAY_N_INIT");
    ps_node *stage_time =
        input && time && init ? bk_dly_stage_time(L, time, n, "DELAY N") : NULL;
    ps_node *contents = stage_time ? bk_binary(L, PS_MUL, init, stage_time) : NULL;
    ps_node *in = input;
    int out = -1;
    for (int k = 0; k < n && in && contents && stage_time; k++) {
        if (k > 0 && time->kind != PS_NUM) /* the time the material in stage k entered with */
            stage_time = bk_hidden_previous(L, stage_time, NULL);
        int s = bk_hidden_stock(L, "DELAY N");
        ps_node *rate = stage_time ? bk_binary(L, PS_DIV, bk_ref(L, s), stage_time) : NULL;
        out = rate ? bk_hidden_aux(L, rate, "DELAY N") : -1;
        ps_node *net = out >= 0 ? bk_binary(L, PS_SUB, in, bk_ref(L, out)) : NULL;
        if (s < 0 || !net) {
            in = NULL;
            break;
        }
        bk_stock_define(L, s, contents, net);
        in = bk_ref(L, out);
    }
    if (!in || out < 0) {
        bk_error(L, call, "out of memory lowering DELAY N");
        return NULL;
    }
    return bk_ref(L, out);
}

const bk_block bk_delay_n = {
    .name = "delay_n",
    .min_args = 4,
    .max_args = 4,
    .lower = delay_n_lower,
    .synopsis = "DELAY N(input, delay_time, initial, n): Vensim's n-th order material delay",
};

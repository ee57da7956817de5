/* npv.c: Vensim's NPV(stream, discount_rate, initial, factor), the net present value of
 * stream: a discount factor DF that starts at 1 and falls by 1 / (1 + discount_rate * DT)
 * every step, an accumulation C of stream * DF starting at initial, and the value
 * (C + stream * DT * DF) * factor, the current step's stream counted at its discount. Both
 * are hidden stocks (under Euler exactly the steps above: DF's net inflow is
 * -DF * discount_rate / (1 + discount_rate * DT)). Stella's NPV(stream, discount_rate
 * [, initial]) is read as the same computation with initial 0 when absent and factor 1. */
#include "delays.h"

static ps_node *npv_name(bk_lower *L, const char *name)
{
    ps_node *n = bk_node(L, PS_NAME, 0);
    if (n) {
        n->name = name;
        n->raw = name;
    }
    return n;
}

static ps_node *npv_lower(bk_lower *L, ps_node *call)
{
    ps_node *stream = bk_dly_once(L, call->args[0], "NPV_STREAM");
    ps_node *rate = bk_dly_once(L, call->args[1], "NPV_RATE");
    ps_node *dt = npv_name(L, "dt");
    int df = bk_hidden_stock(L, "NPV_DF");
    int cum = bk_hidden_stock(L, "NPV");
    ps_node *shrink = bk_binary(L, PS_DIV, bk_binary(L, PS_MUL, bk_ref(L, df), rate),
                                bk_binary(L, PS_ADD, bk_num(L, 1), bk_binary(L, PS_MUL, rate, dt)));
    ps_node *fall = bk_binary(L, PS_SUB, bk_num(L, 0), shrink);
    ps_node *gain = bk_binary(L, PS_MUL, stream, bk_ref(L, df));
    if (df < 0 || cum < 0 || !fall || !gain) {
        bk_error(L, call, "out of memory lowering NPV");
        return NULL;
    }
    bk_stock_define(L, df, bk_num(L, 1), fall);
    bk_stock_define(L, cum, call->nargs > 2 ? call->args[2] : bk_num(L, 0), gain);
    ps_node *now = bk_binary(L, PS_MUL, bk_binary(L, PS_MUL, stream, dt), bk_ref(L, df));
    ps_node *r = bk_binary(L, PS_ADD, bk_ref(L, cum), now);
    if (call->nargs > 3)
        r = bk_binary(L, PS_MUL, r, call->args[3]);
    if (!r)
        bk_error(L, call, "out of memory lowering NPV");
    return r;
}

const bk_block bk_npv = {
    .name = "npv",
    .min_args = 2,
    .max_args = 4,
    .lower = npv_lower,
    .synopsis = "NPV(stream, discount_rate [, initial [, factor]]): net present value of "
                "stream",
};

/* trend.c: TREND(input, averaging_time [, initial]), XMILE 1.0 section 3.5.3: input's
 * fractional rate of change per unit time, (input - S) / (S * averaging_time) with S =
 * SMTH1(input, averaging_time, input / (1 + initial * averaging_time)), initial (the initial
 * trend) 0 when absent. Also Vensim's TREND (vensim_trend; `simple convert` writes it as
 * VENSIM_TREND), the same but ZIDZ(input - S, ABS(S) * averaging_time), and bk_dly_trend,
 * which FORCST and FORECAST lower to as well. */
#include "delays.h"

/* A call node name(a, b) (the compiler resolves the name later). */
static ps_node *trend_call(bk_lower *L, const char *name, const char *raw, ps_node *a,
                           ps_node *b)
{
    ps_node *n = bk_node(L, PS_CALL, b ? 2 : 1);
    if (!n || !a)
        return NULL;
    n->name = name;
    n->raw = raw;
    n->offset = a->offset;
    n->args[0] = a;
    if (b)
        n->args[1] = b;
    return n;
}

/* Sources: the formulas of the XMILE 1.0 builtin list; Stella's trend module (flow
 * (input - S) / averaging_time, output (input - S) / (S * averaging_time), as in simlin's
 * stdlib/trend.stmx saved by Stella Architect, whose later version starts S at
 * input / (1 + averaging_time * initial)); Vensim's TREND (vensim.com/documentation/
 * fn_trend.html) has the same smooth and start, but divides by ABS(S) and gives 0 for S = 0
 * (ZIDZ), where this gives a division by zero.
 *
 * The trend of input (the smooth it needs is built here), Vensim's when vensim is 1; initial
 * may be NULL. input and time must be single-evaluation nodes (bk_dly_once). NULL when out of
 * memory. */
ps_node *bk_dly_trend(bk_lower *L, ps_node *input, ps_node *time, ps_node *initial,
                      const char *what, int vensim)
{
    ps_node *init = input;
    if (initial)
        init = bk_binary(L, PS_DIV, input,
                         bk_binary(L, PS_ADD, bk_num(L, 1), bk_binary(L, PS_MUL, initial, time)));
    ps_node *s = init ? bk_dly_smooth_chain(L, input, time, init, 1, what) : NULL;
    if (!s)
        return NULL;
    if (vensim) /* ZIDZ(input - S, ABS(S) * time) */
        return trend_call(L, "zidz", "ZIDZ", bk_binary(L, PS_SUB, input, s),
                          bk_binary(L, PS_MUL, trend_call(L, "abs", "ABS", s, NULL), time));
    return bk_binary(L, PS_DIV, bk_binary(L, PS_SUB, input, s), bk_binary(L, PS_MUL, s, time));
}

static ps_node *trend_lower_as(bk_lower *L, ps_node *call, int vensim)
{
    ps_node *input = bk_dly_once(L, call->args[0], "TREND_INPUT");
    ps_node *time = bk_dly_once(L, call->args[1], "TREND_TIME");
    ps_node *initial = call->nargs > 2 ? call->args[2] : NULL;
    ps_node *r = input && time ? bk_dly_trend(L, input, time, initial, "TREND", vensim) : NULL;
    if (!r)
        bk_error(L, call, "out of memory lowering TREND");
    return r;
}

static ps_node *trend_lower(bk_lower *L, ps_node *call) { return trend_lower_as(L, call, 0); }

static ps_node *vensim_trend_lower(bk_lower *L, ps_node *call)
{
    return trend_lower_as(L, call, 1);
}

const bk_block bk_trend = {
    .name = "trend",
    .min_args = 2,
    .max_args = 3,
    .lower = trend_lower,
    .synopsis = "TREND(input, averaging_time [, initial]): fractional rate of change of input",
};

const bk_block bk_vensim_trend = {
    .name = "vensim_trend",
    .vensim = "trend",
    .min_args = 3,
    .max_args = 3,
    .lower = vensim_trend_lower,
    .synopsis = "VENSIM_TREND(input, average_time, initial): Vensim's TREND (so called in .mdl "
                "files), ZIDZ(input - S, ABS(S) * average_time)",
};

/* forcst.c: FORCST(input, averaging_time, horizon [, initial]), XMILE 1.0 section 3.5.3: the
 * value input is heading for `horizon` time units ahead if it keeps its trend,
 * input * (1 + horizon * TREND(input, averaging_time, initial)), with TREND as in trend.c
 * (initial is the initial trend, 0 when absent). Vensim's FORECAST(input, average_time,
 * horizon) is the same with the initial trend 0 (and its TREND's ABS and ZIDZ). */
#include "delays.h"

/* from smthn.c and trend.c */

static ps_node *forcst_lower(bk_lower *L, ps_node *call)
{
    ps_node *input = bk_dly_once(L, call->args[0], "FORCST_INPUT");
    ps_node *time = bk_dly_time(L, call->args[1], "FORCST", "FORCST_TIME");
    if (!time)
        return NULL;
    ps_node *initial = call->nargs > 3 ? call->args[3] : NULL;
    ps_node *trend = input && time ? bk_dly_trend(L, input, time, initial, "FORCST") : NULL;
    ps_node *r = NULL;
    if (trend)
        r = bk_binary(L, PS_MUL, input,
                      bk_binary(L, PS_ADD, bk_num(L, 1),
                                bk_binary(L, PS_MUL, call->args[2], trend)));
    if (!r)
        bk_error(L, call, "out of memory lowering FORCST");
    return r;
}

const bk_block bk_forcst = {
    .name = "forcst",
    .min_args = 3,
    .max_args = 4,
    .lower = forcst_lower,
    .synopsis = "FORCST(input, averaging_time, horizon [, initial]): trend extrapolation of input",
};

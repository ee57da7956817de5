/* forcst.c: FORCST(input, averaging_time, horizon [, initial]), XMILE 1.0 section 3.5.3: the
 * value input is heading for `horizon` time units ahead if it keeps its trend,
 * input * (1 + horizon * TREND(input, averaging_time, initial)), with TREND as in trend.c
 * (initial is the initial trend, 0 when absent). Vensim's FORECAST(input, average_time,
 * horizon) is the same with the initial trend 0 (and its TREND's ABS and ZIDZ). */
#include "delays.h"

/* vensim: FORECAST, whose trend is Vensim's and starts at 0 */
static ps_node *forcst_lower_as(bk_lower *L, ps_node *call, int vensim)
{
    ps_node *input = bk_dly_once(L, call->args[0], "FORCST_INPUT");
    ps_node *time = bk_dly_once(L, call->args[1], "FORCST_TIME");
    ps_node *initial = call->nargs > 3 ? call->args[3] : vensim ? bk_num(L, 0) : NULL;
    ps_node *trend =
        input && time ? bk_dly_trend(L, input, time, initial, "FORCST", vensim) : NULL;
    ps_node *r = NULL;
    if (trend)
        r = bk_binary(L, PS_MUL, input,
                      bk_binary(L, PS_ADD, bk_num(L, 1),
                                bk_binary(L, PS_MUL, call->args[2], trend)));
    if (!r)
        bk_error(L, call, "out of memory lowering FORCST");
    return r;
}

static ps_node *forcst_lower(bk_lower *L, ps_node *call) { return forcst_lower_as(L, call, 0); }

static ps_node *forecast_lower(bk_lower *L, ps_node *call)
{
    return forcst_lower_as(L, call, 1);
}

const bk_block bk_forcst = {
    .name = "forcst",
    .min_args = 3,
    .max_args = 4,
    .lower = forcst_lower,
    .synopsis = "FORCST(input, averaging_time, horizon [, initial]): trend extrapolation of input",
};

const bk_block bk_forecast = {
    .name = "forecast",
    .min_args = 3,
    .max_args = 3,
    .lower = forecast_lower,
    .synopsis = "FORECAST(input, average_time, horizon): Vensim's trend extrapolation, "
                "input * (1 + horizon * TREND(input, average_time, 0))",
};

/* smth1.c: SMTH1(input, averaging_time [, initial]), the first-order exponential smooth of
 * XMILE 1.0 section 3.5.3, and Vensim's SMOOTH(input, delay_time) and SMOOTHI(input,
 * delay_time, initial), the same function: a hidden stock S starting at initial (default:
 * input's initial value) with net inflow (input - S) / averaging_time; the value is S.
 * Lowered to that stock and flow (see bk_dly_smooth_chain in smthn.c). */
#include "delays.h"

static ps_node *smth1_lower(bk_lower *L, ps_node *call)
{
    ps_node *input = bk_dly_once(L, call->args[0], "SMTH1_INPUT");
    ps_node *time = bk_dly_once(L, call->args[1], "SMTH1_TIME");
    ps_node *init = call->nargs > 2 ? call->args[2] : input;
    ps_node *r = input && time && init ? bk_dly_smooth_chain(L, input, time, init, 1, "SMTH1")
                                       : NULL;
    if (!r)
        bk_error(L, call, "out of memory lowering SMTH1");
    return r;
}

const bk_block bk_smth1 = {
    .name = "smth1",
    .min_args = 2,
    .max_args = 3,
    .lower = smth1_lower,
    .synopsis = "SMTH1(input, averaging_time [, initial]): first-order exponential smooth",
};

const bk_block bk_smooth = {
    .name = "smooth",
    .min_args = 2,
    .max_args = 2,
    .lower = smth1_lower,
    .synopsis = "SMOOTH(input, delay_time): Vensim's first-order exponential smooth (SMTH1)",
};

const bk_block bk_smoothi = {
    .name = "smoothi",
    .min_args = 3,
    .max_args = 3,
    .lower = smth1_lower,
    .synopsis = "SMOOTHI(input, delay_time, initial): SMOOTH starting at initial",
};

/* smth3.c: SMTH3(input, averaging_time [, initial]), the third-order exponential smooth of
 * XMILE 1.0 section 3.5.3, and Vensim's SMOOTH3(input, delay_time) and SMOOTH3I(input,
 * delay_time, initial), the same function: three cascaded first-order smooths
 * with averaging_time/3 each, every stage starting at initial (default: input's initial
 * value); the value is the last stage. The same structure as SMTHN(input, time, 3). */
#include "delays.h"

static ps_node *smth3_lower(bk_lower *L, ps_node *call)
{
    ps_node *input = bk_dly_once(L, call->args[0], "SMTH3_INPUT");
    ps_node *time = bk_dly_once(L, call->args[1], "SMTH3_TIME");
    ps_node *init = call->nargs > 2 ? bk_dly_once(L, call->args[2], "SMTH3_INIT") : input;
    ps_node *r = input && time && init ? bk_dly_smooth_chain(L, input, time, init, 3, "SMTH3")
                                       : NULL;
    if (!r)
        bk_error(L, call, "out of memory lowering SMTH3");
    return r;
}

const bk_block bk_smth3 = {
    .name = "smth3",
    .min_args = 2,
    .max_args = 3,
    .lower = smth3_lower,
    .synopsis = "SMTH3(input, averaging_time [, initial]): third-order exponential smooth",
};

const bk_block bk_smooth3 = {
    .name = "smooth3",
    .min_args = 2,
    .max_args = 2,
    .lower = smth3_lower,
    .synopsis = "SMOOTH3(input, delay_time): Vensim's third-order exponential smooth (SMTH3)",
};

const bk_block bk_smooth3i = {
    .name = "smooth3i",
    .min_args = 3,
    .max_args = 3,
    .lower = smth3_lower,
    .synopsis = "SMOOTH3I(input, delay_time, initial): SMOOTH3 starting at initial",
};

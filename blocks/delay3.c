/* delay3.c: DELAY3(input, delay_time [, initial]), the third-order material delay of XMILE
 * 1.0 section 3.5.3, and Vensim's DELAY3 and DELAY3I(input, delay_time, initial), the same
 * function: three cascaded stocks, each draining at
 * S_k / (delay_time/3) into the next and starting at initial * delay_time/3 (default: input's
 * initial value); the value is the third stage's outflow. Exactly DELAYN(input, delay_time,
 * 3, ...). */
#include "delays.h"

static ps_node *delay3_lower(bk_lower *L, ps_node *call)
{
    ps_node *input = bk_dly_once(L, call->args[0], "DELAY3_INPUT");
    ps_node *time = bk_dly_once(L, call->args[1], "DELAY3_TIME");
    ps_node *init = call->nargs > 2 ? bk_dly_once(L, call->args[2], "DELAY3_INIT") : NULL;
    ps_node *r = input && time ? bk_dly_delay_chain(L, input, time, init, 3, "DELAY3") : NULL;
    if (!r)
        bk_error(L, call, "out of memory lowering DELAY3");
    return r;
}

const bk_block bk_delay3 = {
    .name = "delay3",
    .min_args = 2,
    .max_args = 3,
    .lower = delay3_lower,
    .synopsis = "DELAY3(input, delay_time [, initial]): third-order material delay",
};

const bk_block bk_delay3i = {
    .name = "delay3i",
    .min_args = 3,
    .max_args = 3,
    .lower = delay3_lower,
    .synopsis = "DELAY3I(input, delay_time, initial): DELAY3 whose outflow starts at initial",
};

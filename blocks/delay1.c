/* delay1.c: DELAY1(input, delay_time [, initial]), the first-order material delay of XMILE
 * 1.0 section 3.5.3, and Vensim's DELAY1 and DELAY1I(input, delay_time, initial), the same
 * function: a hidden stock S with inflow input and
 * outflow S / delay_time, starting at initial * delay_time (default: input's initial value
 * times delay_time); the value is the outflow. Exactly DELAYN(input, delay_time, 1, ...). */
#include "delays.h"

static ps_node *delay1_lower(bk_lower *L, ps_node *call)
{
    ps_node *input = bk_dly_once(L, call->args[0], "DELAY1_INPUT");
    ps_node *time = bk_dly_once(L, call->args[1], "DELAY1_TIME");
    ps_node *init = call->nargs > 2 ? call->args[2] : NULL;
    ps_node *r = input && time ? bk_dly_delay_chain(L, input, time, init, 1, "DELAY1") : NULL;
    if (!r)
        bk_error(L, call, "out of memory lowering DELAY1");
    return r;
}

const bk_block bk_delay1 = {
    .name = "delay1",
    .min_args = 2,
    .max_args = 3,
    .lower = delay1_lower,
    .synopsis = "DELAY1(input, delay_time [, initial]): first-order material delay",
};

const bk_block bk_delay1i = {
    .name = "delay1i",
    .min_args = 3,
    .max_args = 3,
    .lower = delay1_lower,
    .synopsis = "DELAY1I(input, delay_time, initial): DELAY1 whose outflow starts at initial",
};

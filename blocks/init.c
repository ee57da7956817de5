/* init.c: INIT(x), the value x had at the initial time, and Vensim's INITIAL(x), the same.
 * Lowered to a hidden variable that the initial-value program computes once and no step
 * recomputes. */
#include "block.h"

static ps_node *init_lower(bk_lower *L, ps_node *call) { return bk_hidden_initial(L, call->args[0]); }

const bk_block bk_init = {
    .name = "init",
    .min_args = 1,
    .max_args = 1,
    .lower = init_lower,
    .synopsis = "INIT(x): the value of x at the initial time",
};

const bk_block bk_initial = {
    .name = "initial",
    .min_args = 1,
    .max_args = 1,
    .lower = init_lower,
    .synopsis = "INITIAL(x): Vensim's INIT, the value of x at the initial time",
};

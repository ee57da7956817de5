/* sample_if_true.c: Vensim's SAMPLE IF TRUE(condition, input, initial): input while
 * condition is true (not 0), else the value it had one step earlier; initial before it was
 * ever true. Lowered to S = IF condition THEN input ELSE PREVIOUS(S, initial), S a hidden
 * auxiliary: at the initial time PREVIOUS gives initial, so S starts at input when condition
 * holds there and at initial otherwise (tests/sample_if_true). */
#include "block.h"

static ps_node *sample_if_true_lower(bk_lower *L, ps_node *call)
{
    ps_node *choice = bk_node(L, PS_IF, 3);
    if (!choice) {
        bk_error(L, call, "out of memory lowering SAMPLE IF TRUE");
        return NULL;
    }
    choice->offset = call->offset;
    choice->args[0] = call->args[0];
    choice->args[1] = call->args[1];
    int s = bk_hidden_aux(L, choice, "SAMPLE");
    ps_node *held = s >= 0 ? bk_hidden_previous(L, bk_ref(L, s), call->args[2]) : NULL;
    if (!held) {
        bk_error(L, call, "out of memory lowering SAMPLE IF TRUE");
        return NULL;
    }
    choice->args[2] = held; /* the hidden variable reads its own earlier value */
    return bk_ref(L, s);
}

const bk_block bk_sample_if_true = {
    .name = "sample_if_true",
    .min_args = 3,
    .max_args = 3,
    .lower = sample_if_true_lower,
    .synopsis = "SAMPLE IF TRUE(condition, input, initial): input while condition holds, "
                "else its last value",
};

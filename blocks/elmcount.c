/* elmcount.c: Vensim's ELMCOUNT(dimension), the number of elements of a subscript range
 * (tests/elm_count). Lowered to that number. */
#include "block.h"

static ps_node *elmcount_lower(bk_lower *L, ps_node *call)
{
    int n = bk_dim_size(L, call->args[0]);
    if (n < 0) {
        bk_error(L, call->args[0], "ELMCOUNT's argument must name a subscript range");
        return NULL;
    }
    return bk_num(L, n);
}

const bk_block bk_elmcount = {
    .name = "elmcount",
    .min_args = 1,
    .max_args = 1,
    .lower = elmcount_lower,
    .synopsis = "ELMCOUNT(dimension): the number of elements of a dimension",
};

/* game.c: Vensim's GAME(x), which lets a player override x in Vensim's gaming mode; a
 * simulation here has no player, so it is x. */
#include "block.h"

static double game_eval(const bk_ctx *ctx, const double *args, int nargs)
{
    (void)ctx;
    (void)nargs;
    return args[0];
}

const bk_block bk_game = {
    .name = "game",
    .min_args = 1,
    .max_args = 1,
    .eval = game_eval,
    .synopsis = "GAME(x): x (Vensim's gaming input, without a player)",
};

/* ramp_from_to.c: RAMP FROM TO(from, to, start, end, linear), the ramp of the C-LEARN and
 * C-ROADS models (a macro there, which xmutil writes as RAMP_FROM_TO), as the macro defines
 * it: from until start, to after end, and between them a straight line from `from` to `to`
 * when linear is not 0 (or when from or to is not positive), else the exponential curve
 * from * EXP(rate * (TIME - start)) with rate = LN(to / from) / interval, where interval is
 * end - start, at least DT:
 *     linear:      from + RAMP((to - from) / interval, start, end)
 *     exponential: IF TIME <= start THEN from ELSE IF TIME > end THEN to ELSE from * EXP(...)
 * A model that defines the macro itself (the tests/macro_clearn_ramp_from_to model of the
 * suite does) uses its own: macros come before builtins. */
#include "delays.h"

#include "../engine/lexer.h"

static ps_node *rft_call(bk_lower *L, const char *name, ps_node *a, ps_node *b, ps_node *c)
{
    ps_node *args[3] = {a, b, c};
    int n = c ? 3 : b ? 2 : a ? 1 : 0;
    for (int i = 0; i < n; i++)
        if (!args[i])
            return NULL;
    return bk_call(L, bk_find(name), args, n);
}

static ps_node *rft_if(bk_lower *L, ps_node *c, ps_node *a, ps_node *b)
{
    ps_node *n = bk_node(L, PS_IF, 3);
    if (!n || !c || !a || !b)
        return NULL;
    n->args[0] = c;
    n->args[1] = a;
    n->args[2] = b;
    n->offset = c->offset;
    return n;
}

static ps_node *ramp_from_to_lower(bk_lower *L, ps_node *call)
{
    ps_node *from = bk_dly_once(L, call->args[0], "RAMP_FROM");
    ps_node *to = bk_dly_once(L, call->args[1], "RAMP_TO");
    ps_node *start = bk_dly_once(L, call->args[2], "RAMP_START");
    ps_node *end = bk_dly_once(L, call->args[3], "RAMP_END");
    ps_node *interval = bk_dly_once(
        L, rft_call(L, "max", bk_binary(L, PS_SUB, end, start), rft_call(L, "dt", 0, 0, 0), 0),
        "RAMP_INTERVAL");
    ps_node *both_positive = bk_binary(L, PS_AND, bk_binary(L, PS_GT, from, bk_num(L, 0)),
                                       bk_binary(L, PS_GT, to, bk_num(L, 0)));
    ps_node *linear = rft_if(L, both_positive, call->args[4], bk_num(L, 1));
    ps_node *slope = bk_binary(L, PS_DIV, bk_binary(L, PS_SUB, to, from), interval);
    ps_node *line = bk_binary(L, PS_ADD, from, rft_call(L, "ramp", slope, start, end));
    ps_node *rate = rft_if(L, both_positive,
                           bk_binary(L, PS_DIV, rft_call(L, "ln", bk_binary(L, PS_DIV, to, from),
                                                         0, 0),
                                     interval),
                           bk_num(L, LX_VENSIM_NA));
    ps_node *since = bk_binary(L, PS_SUB, rft_call(L, "time", 0, 0, 0), start);
    ps_node *curve = bk_binary(L, PS_MUL, from,
                               rft_call(L, "exp", bk_binary(L, PS_MUL, rate, since), 0, 0));
    ps_node *now = rft_call(L, "time", 0, 0, 0);
    ps_node *exp_ramp =
        rft_if(L, bk_binary(L, PS_LE, now, start), from,
               rft_if(L, bk_binary(L, PS_GT, rft_call(L, "time", 0, 0, 0), end), to, curve));
    ps_node *r = rft_if(L, linear, line, exp_ramp);
    if (!r)
        bk_error(L, call, "out of memory lowering RAMP FROM TO");
    return r;
}

const bk_block bk_ramp_from_to = {
    .name = "ramp_from_to",
    .min_args = 5,
    .max_args = 5,
    .lower = ramp_from_to_lower,
    .synopsis = "RAMP FROM TO(from, to, start, end, linear): from, then a line or an "
                "exponential curve to `to` between start and end",
};

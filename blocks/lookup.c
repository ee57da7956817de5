/* lookup.c: LOOKUP(table, x), the same as table(x): graphical function `table` at x.
 * Lowered to the call form, which the compiler resolves to the table; LOOKUP(table[k], x),
 * which picks one element's table of an array, is left for the compiler. Also Vensim's
 * LOOKUP EXTRAPOLATE, LOOKUP BACKWARD and LOOKUP FORWARD(table, x), which read a table in
 * another way than its own (extrapolating its end segments; holding each point's y until the
 * next point; taking the next point's y): the compiler reads them with a copy of the table of
 * that type (xm_gf_type). */
#include "block.h"

static ps_node *lookup_lower(bk_lower *L, ps_node *call)
{
    const ps_node *table = call->args[0];
    if (table->kind != PS_NAME) {
        bk_error(L, table, "LOOKUP's first argument must name a graphical function");
        return NULL;
    }
    if (table->nargs > 0)
        return call; /* LOOKUP(table[k], x): an element's table; the compiler resolves it */
    ps_node *n = bk_node(L, PS_CALL, 1);
    if (!n)
        return NULL;
    n->name = table->name;
    n->raw = table->raw;
    n->offset = table->offset;
    n->args[0] = call->args[1];
    return n;
}

const bk_block bk_lookup = {
    .name = "lookup",
    .min_args = 2,
    .max_args = 2,
    .lower = lookup_lower,
    .synopsis = "LOOKUP(table, x): graphical function table at x",
};

/* The variants: left as calls for the compiler, which knows them by name. */
static ps_node *lookup_variant_lower(bk_lower *L, ps_node *call)
{
    if (call->args[0]->kind != PS_NAME) {
        bk_error(L, call->args[0], "%s's first argument must name a lookup", call->raw);
        return NULL;
    }
    return call;
}

const bk_block bk_lookup_extrapolate = {
    .name = "lookup_extrapolate",
    .min_args = 2,
    .max_args = 2,
    .lower = lookup_variant_lower,
    .synopsis = "LOOKUP EXTRAPOLATE(table, x): table at x, its end segments continued",
};

const bk_block bk_lookup_backward = {
    .name = "lookup_backward",
    .min_args = 2,
    .max_args = 2,
    .lower = lookup_variant_lower,
    .synopsis = "LOOKUP BACKWARD(table, x): the y of the last point of table at or before x",
};

const bk_block bk_lookup_forward = {
    .name = "lookup_forward",
    .min_args = 2,
    .max_args = 2,
    .lower = lookup_variant_lower,
    .synopsis = "LOOKUP FORWARD(table, x): the y of the first point of table at or after x",
};

/* Stella's LOOKUPINV(table, y): the x at which the table gives y. The compiler reads it as
 * the table turned round (each point's x for its y), interpolated and held at its ends as
 * the table is; a table whose y values both rise and fall has no such x and is an error. */
const bk_block bk_lookupinv = {
    .name = "lookupinv",
    .min_args = 2,
    .max_args = 2,
    .lower = lookup_variant_lower,
    .synopsis = "LOOKUPINV(table, y): the x at which graphical function table gives y",
};

/* lower.c: the compiler's services to the lowering hooks of blocks (block.h: bk_node,
 * bk_hidden_stock, bk_ref, ...): new nodes in the compilation's arena, hidden variables made in
 * the context of the equation being lowered, errors at its nodes. The stage that calls the
 * hooks (and expands macros) is compiler.c's; this file only answers them.
 */
#include "compile.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

ps_node *bk_node(bk_lower *L, ps_kind kind, int nargs)
{
    ar_arena *a = L->cc->a;
    ps_node *n = ar_alloc(a, sizeof *n);
    if (!n)
        return NULL;
    n->kind = kind;
    n->nargs = nargs;
    if (nargs > 0) {
        n->args = ar_alloc(a, (size_t)nargs * sizeof(ps_node *));
        if (!n->args)
            return NULL;
    }
    return n;
}

const sd_limits *bk_limits(const bk_lower *L) { return &L->cc->m->limits; }

int bk_fold(const ps_node *n, double *out)
{
    double a, b;
    switch (n->kind) {
    case PS_NUM: *out = n->num; return 1;
    case PS_UNARY:
        if (n->op == PS_NOT || !bk_fold(n->args[0], &a))
            return 0;
        *out = n->op == PS_NEG ? -a : a;
        return 1;
    case PS_BINARY:
        if (!bk_fold(n->args[0], &a) || !bk_fold(n->args[1], &b))
            return 0;
        switch (n->op) {
        case PS_ADD: *out = a + b; return 1;
        case PS_SUB: *out = a - b; return 1;
        case PS_MUL: *out = a * b; return 1;
        case PS_DIV: *out = a / b; return 1;
        case PS_POW: *out = pow(a, b); return 1;
        case PS_MOD: *out = a - b * floor(a / b); return 1;
        default: return 0;
        }
    default: return 0;
    }
}

void bk_error(bk_lower *L, const ps_node *n, const char *fmt, ...)
{
    char msg[800];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    cc_error_at(L->cc, L->var, &L->eq, n, "%s", msg);
}

/* A reference to variable var, bound already: its name need not resolve in the scope of the
 * equation it lands in (a module's or a macro instance's). */
ps_node *cc_name_node(bk_lower *L, int var, int offset)
{
    ps_node *n = bk_node(L, PS_NAME, 0);
    if (!n)
        return NULL;
    n->name = L->cc->vars[var].v.canon;
    n->raw = L->cc->vars[var].v.name;
    n->offset = offset;
    n->ref = var;
    n->ref_kind = REF_VAR;
    return n;
}

/* Variable h, made while lowering L's equation, takes that equation's context: the
 * dimensions of an apply-to-all equation (one value per element), or the fixed element of an
 * element equation. */
void cc_inherit_context(cc *c, const bk_lower *L, int h)
{
    cc_var *hv = &c->vars[h];
    const cc_var *ov = &c->vars[L->var];
    if (L->element >= 0) {
        int idx[CC_MAXDIMS];
        cc_unflatten(c, ov, L->element, idx);
        for (int i = 0; i < ov->ndims; i++) {
            hv->fixdim[i] = ov->dims[i];
            hv->fixidx[i] = idx[i];
        }
        hv->nfix = ov->ndims;
        for (int i = 0; i < L->eq.nover; i++) {
            hv->fixdim[hv->nfix] = L->eq.over_dim[i];
            hv->fixidx[hv->nfix++] = L->eq.over_idx[i];
        }
    } else {
        for (int i = 0; i < ov->nfix; i++) {
            hv->fixdim[i] = ov->fixdim[i];
            hv->fixidx[i] = ov->fixidx[i];
        }
        hv->nfix = ov->nfix;
        hv->ndims = ov->ndims;
        memcpy(hv->dims, ov->dims, sizeof hv->dims);
        hv->v.size = ov->v.size;
    }
}

/* A hidden variable computed from expr, in the context of the equation being lowered. */
static int cc_hidden(bk_lower *L, md_kind kind, ps_node *expr, const char *what)
{
    cc *c = L->cc;
    char *canon = ar_printf(c->keep, "\x01%s%d", what, ++c->nhidden);
    const char *owner = c->vars[L->var].v.name;
    char *name = ar_printf(c->keep, "%s(%s)#%d", what, owner, c->nhidden);
    if (!canon || !name)
        return -1;
    int h = cc_new_var(c, name, canon, kind);
    if (h < 0)
        return -1;
    cc_var *hv = &c->vars[h];
    hv->eq = L->eq;
    hv->eq.ast = expr;
    hv->scope = c->vars[L->var].scope;
    hv->v.pos = c->vars[L->var].v.pos;
    cc_inherit_context(c, L, h);
    return h;
}

int bk_hidden_stock(bk_lower *L, const char *what) { return cc_hidden(L, MD_STOCK, NULL, what); }

void bk_stock_define(bk_lower *L, int stock, ps_node *init, ps_node *net_inflow)
{
    cc *c = L->cc;
    if (stock < 0)
        return;
    int f = cc_hidden(L, MD_FLOW, net_inflow, "FLOW");
    int *list = ar_alloc(c->a, sizeof(int));
    if (f < 0 || !list)
        return;
    cc_var *s = &c->vars[stock];
    s->eq.ast = init;
    list[0] = f;
    s->inflows = list;
    s->ninflows = 1;
}

int bk_hidden_aux(bk_lower *L, ps_node *expr, const char *what)
{
    return cc_hidden(L, MD_HELPER, expr, what);
}

ps_node *bk_ref(bk_lower *L, int handle)
{
    return handle < 0 ? NULL : cc_name_node(L, handle, 0);
}

ps_node *bk_num(bk_lower *L, double x)
{
    ps_node *n = bk_node(L, PS_NUM, 0);
    if (n)
        n->num = x;
    return n;
}

ps_node *bk_binary(bk_lower *L, ps_op op, ps_node *a, ps_node *b)
{
    ps_node *n = bk_node(L, PS_BINARY, 2);
    if (!n)
        return NULL;
    n->op = op;
    n->args[0] = a;
    n->args[1] = b;
    n->offset = a ? a->offset : 0;
    return n;
}

int bk_dim_size(bk_lower *L, const ps_node *n)
{
    if (!n || n->kind != PS_NAME || n->nargs)
        return -1;
    int d = cc_dim_lookup(L->cc, n->name);
    return d < 0 ? -1 : L->cc->dims[d].size;
}

int bk_vensim_dialect(bk_lower *L) { return L->cc->vensim || L->cc->vensim_syntax; }

int bk_var_dims(bk_lower *L, const ps_node *n, int *sizes, int max)
{
    cc *c = L->cc;
    if (!n || n->kind != PS_NAME || !n->name)
        return -1;
    char buf[1100];
    snprintf(buf, sizeof buf, "%s%s", c->vars[L->var].scope, n->name);
    int v = n->ref_kind == REF_VAR ? n->ref : cc_lookup(c, buf);
    if (v < 0)
        return -1;
    for (int i = 0; i < c->vars[v].ndims && i < max; i++)
        sizes[i] = c->dims[c->vars[v].dims[i]].size;
    return c->vars[v].ndims;
}

ps_node *bk_position(bk_lower *L, const ps_node *n)
{
    if (!n || (n->kind != PS_NAME && n->kind != PS_STAR) || n->nargs || !n->name)
        return NULL;
    int d = cc_dim_lookup(L->cc, n->name);
    ps_node *p = d >= 0 ? bk_node(L, PS_NAME, 0) : NULL;
    if (!p)
        return NULL;
    p->name = n->name;
    p->raw = n->raw;
    p->offset = n->offset;
    p->ref = d;
    p->ref_kind = REF_DIM;
    return p;
}

ps_node *bk_call(bk_lower *L, const bk_block *b, ps_node *const *args, int nargs)
{
    ps_node *n = bk_node(L, PS_CALL, nargs);
    if (!n)
        return NULL;
    for (int i = 0; i < nargs; i++)
        n->args[i] = args[i];
    n->name = b->name;
    n->raw = b->name;
    n->offset = nargs ? args[0]->offset : 0;
    n->ref = cc_fn(L->cc, b);
    n->ref_kind = REF_BLOCK;
    return n;
}

/* The value of n at the initial time, for bk_initial_number; depth bounds the chain of
 * variables followed. */
static int cc_fold_initial(cc *c, const char *scope, const ps_node *n, int depth, double *out)
{
    if (!n || depth > 64)
        return 0;
    double a, b;
    switch (n->kind) {
    case PS_NUM: *out = n->num; return 1;
    case PS_UNARY:
        if (!cc_fold_initial(c, scope, n->args[0], depth, &a))
            return 0;
        *out = n->op == PS_NEG ? -a : n->op == PS_NOT ? (a == 0.0) : a;
        return 1;
    case PS_BINARY: {
        static const int ops[] = {[PS_ADD] = VM_ADD, [PS_SUB] = VM_SUB, [PS_MUL] = VM_MUL,
                                  [PS_DIV] = VM_DIV, [PS_MOD] = VM_MOD, [PS_POW] = VM_POW,
                                  [PS_LT] = VM_LT,   [PS_LE] = VM_LE,   [PS_GT] = VM_GT,
                                  [PS_GE] = VM_GE,   [PS_EQ] = VM_EQ,   [PS_NE] = VM_NE,
                                  [PS_AND] = VM_AND, [PS_OR] = VM_OR};
        if (!cc_fold_initial(c, scope, n->args[0], depth, &a) ||
            !cc_fold_initial(c, scope, n->args[1], depth, &b))
            return 0;
        int op = ops[n->op];
        if (op == VM_MOD && c->vensim)
            op = VM_REM;
        *out = vm_binary(op, a, b);
        return 1;
    }
    case PS_IF:
        if (!cc_fold_initial(c, scope, n->args[0], depth, &a))
            return 0;
        return cc_fold_initial(c, scope, n->args[a != 0.0 ? 1 : 2], depth, out);
    case PS_NAME:
    case PS_CALL: {
        if (n->kind == PS_CALL && n->name && strcmp(n->name, "size") == 0 && n->nargs == 1 &&
            n->args[0]->kind == PS_NAME && n->args[0]->nargs == 0 && n->args[0]->name) {
            /* SIZE of a whole array or dimension (an order of SIZE(stages)), resolved here by
             * name as lowering comes before resolving */
            const ps_node *a = n->args[0];
            char buf[1100];
            snprintf(buf, sizeof buf, "%s%s", scope, a->name);
            int v = a->ref_kind == REF_VAR ? a->ref : cc_lookup(c, buf);
            int d = v < 0 ? cc_dim_lookup(c, a->name) : -1;
            if (v >= 0 && c->vars[v].ndims) {
                double count = 1;
                for (int i = 0; i < c->vars[v].ndims; i++)
                    count *= c->dims[c->vars[v].dims[i]].size;
                *out = count;
                return 1;
            }
            if (d >= 0) {
                *out = c->dims[d].size;
                return 1;
            }
            return 0;
        }
        if (n->kind == PS_NAME && n->nargs == 0) {
            char buf[1100];
            snprintf(buf, sizeof buf, "%s%s", scope, n->name);
            int v = n->ref_kind == REF_VAR ? n->ref : cc_lookup(c, buf);
            if (v >= 0) {
                const cc_var *cv = &c->vars[v];
                if (cv->ndims || cv->elems || cv->v.kind == MD_GF)
                    return 0;
                const ps_node *e = cv->init.ast ? cv->init.ast : cv->eq.ast;
                return cc_fold_initial(c, cv->scope, e, depth + 1, out);
            }
        }
        if (n->kind == PS_NAME && n->nargs)
            return 0;
        const bk_block *blk = cc_block(c, n->name);
        if (!blk || !blk->eval || n->nargs < blk->min_args || n->nargs > blk->max_args)
            return 0;
        double args[16];
        if (n->nargs > 16)
            return 0;
        for (int i = 0; i < n->nargs; i++)
            if (!cc_fold_initial(c, scope, n->args[i], depth, &args[i]))
                return 0;
        const sd_specs *sp = &c->m->specs;
        bk_ctx ctx = {.time = sp->start, .step_time = sp->start, .dt = sp->dt,
                      .start = sp->start, .stop = sp->stop, .initial = 1, .official = 1};
        *out = blk->eval(&ctx, args, n->nargs);
        return 1;
    }
    default: return 0;
    }
}

int bk_initial_number(bk_lower *L, const ps_node *expr, double *out)
{
    return cc_fold_initial(L->cc, L->cc->vars[L->var].scope, expr, 0, out);
}

ps_node *bk_hidden_initial(bk_lower *L, ps_node *expr)
{
    int h = cc_hidden(L, MD_INITIAL, expr, "INIT");
    return h < 0 ? NULL : cc_name_node(L, h, expr->offset);
}

ps_node *bk_hidden_previous(bk_lower *L, ps_node *expr, ps_node *init)
{
    int src = cc_hidden(L, MD_HELPER, expr, "PREVIOUS_ARG");
    if (src < 0)
        return NULL;
    if (!init)
        init = cc_name_node(L, src, expr->offset);
    int p = cc_hidden(L, MD_PREVIOUS, init, "PREVIOUS");
    if (p < 0)
        return NULL;
    L->cc->vars[p].prev_src = src;
    return cc_name_node(L, p, expr->offset);
}

/* allocate.c: Vensim's allocation of a supply among requesters along the last subscript:
 *   ALLOCATE AVAILABLE(request[d], profile[d, p], available)
 *       each requester i has a priority curve of profile[i, 1..4] = type (1 rectangular,
 *       2 triangular, 3 normal, 4 exponential), priority, width, extra: the amount it takes
 *       at a level x falls from request_i (x well below its priority) to 0 (x well above);
 *       the level is the one where the amounts add up to available (found by bisection), and
 *       each gets its amount there. Everyone gets the request when there is enough.
 *   ALLOCATE BY PRIORITY(request[d], priority[d], size, width, supply)
 *       the higher priorities are served first; a lower one starts receiving once the one
 *       above it has received (difference in priority / width, at most 1) times its request,
 *       every active requester receiving in proportion to its request, until supply is gone.
 * Both as Vensim's documentation defines them (vensim.com, "Allocation overview"); results
 * agree with Vensim's to the suite's tolerance (tests/allocate_available, allocate_by_priority).
 * Each element is a helper evaluator given every element's arguments (vector.c's way), so a
 * vector has at most 50 (AVAILABLE) or 125 (BY PRIORITY) elements.
 */
#include "vectors.h"

#include <math.h>
#include <stdlib.h>

enum { AL_MAX_AVAIL = 50, AL_MAX_PRIORITY = 125 };

/* ---- ALLOCATE AVAILABLE ---- */

/* What a requester with curve (type, priority, width) takes of request q at level x. */
static double al_take(int type, double q, double p, double w, double x)
{
    switch (type) {
    case 1: /* rectangular: linear from p - w/2 to p + w/2 */
        if (x <= p - w / 2)
            return q;
        if (x >= p + w / 2)
            return 0;
        return q * (1 - (x - p + w / 2) / w);
    case 2: /* triangular: quadratic halves meeting at p */
        if (x <= p - w / 2)
            return q;
        if (x >= p + w / 2)
            return 0;
        if (x < p)
            return q * (1 - 2 * (x - p + w / 2) * (x - p + w / 2) / (w * w));
        return 2 * q * (p + w / 2 - x) * (p + w / 2 - x) / (w * w);
    case 3: /* normal: the complement of its distribution function */
        return q * 0.5 * erfc((x - p) / (sqrt(2.0) * w));
    case 4: /* exponential, symmetric about p */
        if (x < p)
            return q * (1 - 0.5 * exp((x - p) / w));
        return q * 0.5 * exp((p - x) / w);
    default: return NAN;
    }
}

/* args: position, n, available, then n requests, n types, n priorities, n widths, n extras */
static double allocate_available_eval(const bk_ctx *ctx, const double *args, int nargs)
{
    (void)ctx;
    int at = (int)args[0] - 1, n = (int)args[1];
    double avail = args[2];
    if (n < 1 || nargs != 3 + 5 * n || at < 0 || at >= n || isnan(avail))
        return NAN;
    const double *q = args + 3, *type = q + n, *p = type + n, *w = p + n;
    double total = 0, lo = INFINITY, hi = -INFINITY;
    for (int i = 0; i < n; i++) {
        if (!(q[i] >= 0) || !(w[i] > 0) || type[i] < 1 || type[i] > 4 || isnan(p[i]))
            return NAN;
        total += q[i];
        double reach = type[i] <= 2 ? 0.5 : type[i] == 3 ? 10 : 40; /* widths to 0 and q */
        if (p[i] - reach * w[i] < lo)
            lo = p[i] - reach * w[i];
        if (p[i] + reach * w[i] > hi)
            hi = p[i] + reach * w[i];
    }
    if (avail >= total)
        return q[at];
    if (avail <= 0)
        return 0;
    /* the level where the takes add up to avail: they fall as the level rises */
    for (int k = 0; k < 200 && hi - lo > 1e-15 * (fabs(lo) + fabs(hi)); k++) {
        double mid = 0.5 * (lo + hi), sum = 0;
        for (int i = 0; i < n; i++)
            sum += al_take((int)type[i], q[i], p[i], w[i], mid);
        if (sum > avail)
            lo = mid;
        else
            hi = mid;
    }
    return al_take((int)type[at], q[at], p[at], w[at], 0.5 * (lo + hi));
}

static const bk_block al_available_at = {
    .name = "allocate available (element)",
    .min_args = 8,
    .max_args = 3 + 5 * AL_MAX_AVAIL,
    .eval = allocate_available_eval,
    .synopsis = "a requester's allocation",
};

static ps_node *allocate_available_lower(bk_lower *L, ps_node *call)
{
    int n;
    const ps_node *d = bk_vec_last_subscript(L, call, 0, &n);
    if (!d)
        return NULL;
    if (n > AL_MAX_AVAIL) {
        bk_error(L, call, "ALLOCATE AVAILABLE among more than %d requesters is not supported",
                 AL_MAX_AVAIL);
        return NULL;
    }
    const ps_node *prof = call->args[1];
    if (prof->kind != PS_NAME || prof->nargs < 2) {
        bk_error(L, prof, "ALLOCATE AVAILABLE's priority profile must be written "
                          "profile[requester, ptype]");
        return NULL;
    }
    ps_node *args[3 + 5 * AL_MAX_AVAIL];
    int k = 0;
    args[k++] = bk_position(L, d);
    args[k++] = bk_num(L, n);
    args[k++] = call->args[2];
    for (int i = 0; i < n; i++)
        args[k++] = bk_vec_subst(L, call->args[0], d->name, bk_num(L, i + 1));
    /* the profile's type, priority, width and extra: its last subscript's elements 1 to 4,
       whatever element the equation names there (ptype, the first) */
    for (int f = 0; f < 4; f++)
        for (int i = 0; i < n; i++) {
            ps_node *row = bk_vec_subst(L, prof, d->name, bk_num(L, i + 1));
            if (row && row != prof)
                row->args[row->nargs - 1] = bk_num(L, f + 1);
            args[k++] = row != prof ? row : NULL;
        }
    for (int i = 0; i < k; i++)
        if (!args[i]) {
            bk_error(L, call, "out of memory lowering ALLOCATE AVAILABLE");
            return NULL;
        }
    return bk_call(L, &al_available_at, args, k);
}

const bk_block bk_allocate_available = {
    .name = "allocate_available",
    .min_args = 3,
    .max_args = 3,
    .lower = allocate_available_lower,
    .synopsis = "ALLOCATE AVAILABLE(request[d], profile[d, ptype], available): the supply "
                "shared by priority curves",
};

/* ---- ALLOCATE BY PRIORITY ---- */

typedef struct {
    double q, p; /* request, priority */
    int i;       /* index */
} al_item;

static int al_higher_first(const void *a, const void *b)
{
    const al_item *x = a, *y = b;
    if (x->p > y->p)
        return -1;
    if (x->p < y->p)
        return 1;
    return (x->i > y->i) - (x->i < y->i);
}

/* args: position, n, width, supply, then n requests and n priorities */
static double allocate_by_priority_eval(const bk_ctx *ctx, const double *args, int nargs)
{
    (void)ctx;
    int at = (int)args[0] - 1, n = (int)args[1];
    double width = args[2], supply = args[3];
    if (n < 1 || nargs != 4 + 2 * n || at < 0 || at >= n || !(width > 0) || isnan(supply))
        return NAN;
    const double *q = args + 4, *p = q + n;
    al_item it[AL_MAX_PRIORITY];
    double out[AL_MAX_PRIORITY], start[AL_MAX_PRIORITY], total = 0;
    int active[AL_MAX_PRIORITY], m = 0;
    for (int i = 0; i < n; i++) {
        if (!(q[i] >= 0) || isnan(p[i]))
            return NAN;
        total += q[i];
    }
    if (supply >= total)
        return q[at];
    for (int i = 0; i < n; i++)
        if (q[i] > 0)
            it[m++] = (al_item){q[i], p[i], i};
    if (q[at] == 0 || supply <= 0)
        return 0;
    qsort(it, (size_t)m, sizeof it[0], al_higher_first);
    /* start[k]: how much requester k gets before requester k+1 starts receiving */
    for (int k = 0; k < m; k++) {
        out[k] = 0;
        active[k] = k == 0;
        double gap = k + 1 < m ? (it[k].p - it[k + 1].p) / width : INFINITY;
        start[k] = (gap < 1 ? gap : 1) * it[k].q;
    }
    int next = 0; /* the last requester activated */
    for (int guard = 0; supply > 0 && guard < 4 * m + 4; guard++) {
        double sum = 0;
        for (int k = 0; k < m; k++)
            if (active[k])
                sum += it[k].q;
        if (sum <= 0)
            break;
        /* supply until someone is full, the next starts, or it is gone */
        double dx = supply;
        for (int k = 0; k < m; k++)
            if (active[k]) {
                double full = (it[k].q - out[k]) / (it[k].q / sum);
                if (full < dx)
                    dx = full;
            }
        double to_start = next + 1 < m ? (start[next] - out[next]) / (it[next].q / sum) : INFINITY;
        int starts = to_start <= dx;
        if (starts)
            dx = to_start;
        for (int k = 0; k < m; k++)
            if (active[k])
                out[k] += dx * it[k].q / sum;
        supply -= dx;
        for (int k = 0; k < m; k++)
            if (active[k] && out[k] >= it[k].q * (1 - 1e-15)) {
                out[k] = it[k].q;
                active[k] = 0;
            }
        if (starts)
            active[++next] = 1;
    }
    for (int k = 0; k < m; k++)
        if (it[k].i == at)
            return out[k];
    return 0;
}

static const bk_block al_priority_at = {
    .name = "allocate by priority (element)",
    .min_args = 6,
    .max_args = 4 + 2 * AL_MAX_PRIORITY,
    .eval = allocate_by_priority_eval,
    .synopsis = "a requester's allocation by priority",
};

static ps_node *allocate_by_priority_lower(bk_lower *L, ps_node *call)
{
    int n;
    const ps_node *d = bk_vec_last_subscript(L, call, 0, &n);
    if (!d)
        return NULL;
    if (n > AL_MAX_PRIORITY) {
        bk_error(L, call, "ALLOCATE BY PRIORITY among more than %d requesters is not supported",
                 AL_MAX_PRIORITY);
        return NULL;
    }
    ps_node *args[4 + 2 * AL_MAX_PRIORITY];
    int k = 0;
    args[k++] = bk_position(L, d);
    args[k++] = bk_num(L, n);
    args[k++] = call->args[3];
    args[k++] = call->args[4];
    for (int f = 0; f < 2; f++)
        for (int i = 0; i < n; i++)
            args[k++] = bk_vec_subst(L, call->args[f], d->name, bk_num(L, i + 1));
    for (int i = 0; i < k; i++)
        if (!args[i]) {
            bk_error(L, call, "out of memory lowering ALLOCATE BY PRIORITY");
            return NULL;
        }
    return bk_call(L, &al_priority_at, args, k);
}

const bk_block bk_allocate_by_priority = {
    .name = "allocate_by_priority",
    .min_args = 5,
    .max_args = 5,
    .lower = allocate_by_priority_lower,
    .synopsis = "ALLOCATE BY PRIORITY(request[d], priority[d], size, width, supply): the supply "
                "to the higher priorities first",
};

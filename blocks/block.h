/* block.h: the interface of a builtin function ("block"), one per file in blocks/ (prefix bk_).
 *
 * A block is a small table: its name, how many arguments it takes, and either an evaluator
 * (a plain function of its evaluated arguments, called by the VM's CALL instruction) or a
 * lowering hook that rewrites the call into other nodes before compilation (INIT, PREVIOUS,
 * IF_THEN_ELSE, LOOKUP; later the delays and smooths, which become hidden stocks).
 * blocks/registry.c holds the only list of blocks.
 */
#ifndef SIMPLE_BLOCK_H
#define SIMPLE_BLOCK_H

#include "../engine/parser.h"

/* The buffers of a simulation's blocks that outgrow a fixed state (bk_buffer); sim.c's. */
typedef struct bk_heap bk_heap;

/* What an evaluator may know of the simulation. Owned by the simulation, never global. */
typedef struct {
    double time;      /* time of this evaluation (an RK stage's own time) */
    double step_time; /* time at the start of the current step; STEP, PULSE and RAMP read this,
                         so that they hold within a Runge-Kutta step as in Vensim */
    double dt;        /* time step */
    double start;     /* initial time */
    double stop;      /* final time */
    int initial;      /* 1 while initial values are computed, 0 afterwards */
    int official;     /* 1 in the evaluation that starts a step (the one saved), 0 in the other
                         Runge-Kutta stages and solver trials: random blocks draw only then */
    int at_rest;      /* 1 while the model is evaluated at rest (the static-equilibrium solve,
                         the linearisation): variables marked simple:input take their rest value */
    void *rng;        /* the simulation's random stream (a gsl_rng *), for random blocks */
    bk_heap *heap;    /* the simulation's block buffers (bk_buffer); NULL while compiling */
} bk_ctx;

/* Evaluates the block on nargs already evaluated arguments. */
typedef double (*bk_eval_fn)(const bk_ctx *ctx, const double *args, int nargs);
/* The same for a block that keeps n_state doubles per call site between evaluations (zero at
 * the start of each run), owned by the simulation. */
typedef double (*bk_eval_state_fn)(const bk_ctx *ctx, const double *args, int nargs,
                                   double *state);

/* A buffer of at least n doubles for the block call whose state holds the slot *handle (zero
 * at the start of each run), for a state no fixed size bounds: DELAY's history, a conveyor's
 * belt. The simulation owns it and keeps it across runs for the same call, so a run like the
 * last allocates nothing; a larger n grows it, contents kept (new doubles zero). Ask at the
 * call's first evaluation, before the steps, for what the run needs then, so that the step loop
 * allocates only when a varying argument needs more. NULL when memory runs out, and while
 * compiling (no simulation): the block then returns NaN. Implemented in engine/sim.c. */
double *bk_buffer(const bk_ctx *ctx, double *handle, size_t n);

/* Compiler services for lowering hooks (implemented in engine/compiler.c). */
typedef struct bk_lower bk_lower;
/* 1 when the model is in the Vensim dialect (a .mdl file, or XMILE that xmutil converted from
 * one): a function XMILE shares with Vensim then means Vensim's. */
int bk_vensim_dialect(bk_lower *L);
/* A reference to a hidden variable holding the value expr had at the initial time. */
ps_node *bk_hidden_initial(bk_lower *L, ps_node *expr);
/* A reference to a hidden variable that holds, at each time, the value expr had one DT
 * earlier, and init (when init is NULL: expr's own initial value) at the initial time. */
ps_node *bk_hidden_previous(bk_lower *L, ps_node *expr, ps_node *init);
/* Hidden state for blocks that are small stock-and-flow structures (delays, smooths): a new
 * stock named after `what`, returned as a handle. It has the dimensions of the equation being
 * lowered. bk_ref gives a node that reads it (or any handle's variable); bk_stock_define sets
 * its initial value and its net inflow (an expression, made a hidden flow). Every stock must
 * be defined before the hook returns. */
int bk_hidden_stock(bk_lower *L, const char *what);
void bk_stock_define(bk_lower *L, int stock, ps_node *init, ps_node *net_inflow);
/* A hidden auxiliary computing expr, so that an argument used in several places is evaluated
 * once; returns its handle. */
int bk_hidden_aux(bk_lower *L, ps_node *expr, const char *what);
ps_node *bk_ref(bk_lower *L, int handle);
/* Small expression builders, for hooks that write equations. */
ps_node *bk_num(bk_lower *L, double x);
ps_node *bk_binary(bk_lower *L, ps_op op, ps_node *a, ps_node *b);
/* The number of elements of the dimension that n (a name) stands for, or -1 when n names
 * none: Vensim's ELMCOUNT and the array functions that look at a whole vector. */
int bk_dim_size(bk_lower *L, const ps_node *n);
/* The variable n names (a name without subscripts or with them, in the scope of the equation
 * being lowered): how many dimensions it has, their sizes in sizes (at most max of them);
 * -1 when n names no variable. */
int bk_var_dims(bk_lower *L, const ps_node *n, int *sizes, int max);
/* A node whose value is the 1-based position, in the dimension n names, of the element the
 * equation is at (whatever the dialect numbers dimensions used as values by), or NULL when n
 * names no dimension. */
ps_node *bk_position(bk_lower *L, const ps_node *n);
/* The value expr has at the initial time, when it can be known while compiling: numbers,
 * arithmetic, IF, the variables and the time functions (STEP, RAMP, PULSE, MIN, ...) it is made
 * of. Returns 1 with *out set, else 0. Vensim's DELAY N and SMOOTH N take their order there. */
int bk_initial_number(bk_lower *L, const ps_node *expr, double *out);
/* Records an error at node n of the equation being compiled. */
void bk_error(bk_lower *L, const ps_node *n, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;
/* A new node, in the model's arena. */
ps_node *bk_node(bk_lower *L, ps_kind kind, int nargs);
/* 1 with *out when n is a tree of number literals and arithmetic (a constant written out, as
 * "-3" or "2 * 5"); 0 when it holds anything else. */
int bk_fold(const ps_node *n, double *out);
/* The limits the model is compiled under (limit.h: lm_get, lm_text for the message). */
const sd_limits *bk_limits(const bk_lower *L);

/* Rewrites `call` (whose arguments are already lowered); returns the replacement, or NULL
 * after recording an error with bk_error. */
typedef ps_node *(*bk_lower_fn)(bk_lower *L, ps_node *call);
/* Checks a call of an evaluating block at compile time, before names are resolved (the
 * argument count is right): what its arguments can be seen to be wrong (a constant out of its
 * domain, folded with bk_fold) is an error at its position, bk_error; what only the run can
 * know, eval turns into NaN. */
typedef void (*bk_check_fn)(bk_lower *L, const ps_node *call);

enum {
    BK_TIME_VARYING = 1u << 0, /* the result changes with time even when the arguments do not
                                  (TIME, STEP, random numbers): never folded to a constant */
    BK_HELD = 1u << 2,         /* reads ctx->step_time: changes only at the DT grid (STEP, PULSE,
                                  RAMP), so adaptive solvers restart there */
};

typedef struct {
    const char *name;     /* canonical name as called in equations: "abs", "if_then_else" */
    int min_args;         /* fewest arguments accepted */
    int max_args;         /* most arguments accepted */
    unsigned flags;       /* BK_ flags above */
    bk_eval_fn eval;      /* evaluator, or NULL when the block lowers or keeps state */
    bk_eval_state_fn eval_state; /* evaluator of a block with per-call state, or NULL */
    int n_state;          /* doubles of state per call site (with eval_state) */
    bk_lower_fn lower;    /* lowering hook, or NULL when the block evaluates */
    bk_check_fn check;    /* with eval or eval_state: a compile-time check of the call, or NULL */
    const char *synopsis; /* one line for help and messages: "ABS(x): absolute value of x" */
    const char *native;   /* how generated native code computes it without calling eval: the
                             <math.h> function of one argument that eval is ("fabs"), or "time"
                             for the evaluation's time; NULL: generated code calls eval */
    const char *vensim;   /* the canonical name Vensim's .mdl files call it by, when another
                             block has that name in XMILE: "pulse" for vensim_pulse, Vensim's
                             PULSE(start, width), which is not XMILE's PULSE; NULL otherwise */
} bk_block;

/* A call of block b (which need not be in the registry: a block's own helper) on nargs
 * arguments, bound to b already. */
ps_node *bk_call(bk_lower *L, const bk_block *b, ps_node *const *args, int nargs);

/* The block called `canonical_name` (see ps_canonical), or NULL. */
const bk_block *bk_find(const char *canonical_name);
/* The same in an equation of a Vensim model: a block whose vensim name it is comes first. */
const bk_block *bk_find_vensim(const char *canonical_name);
/* Every block, for help listings: *count gets the number. */
const bk_block *const *bk_all(int *count);

#endif

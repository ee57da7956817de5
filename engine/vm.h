/* vm.h: the flat program and its interpreter (prefix vm_).
 *
 * A program is an array of fixed-size instructions over one array of doubles (every variable's
 * value has a slot) and a stack whose depth the compiler computes. Executing a program never
 * allocates. The VM knows nothing of stocks or time steps; the integrators call it.
 */
#ifndef SIMPLE_VM_H
#define SIMPLE_VM_H

#include <math.h>
#include <stdint.h>
#include <stdio.h>

#include "../blocks/block.h"
#include "xmile.h"

typedef enum {
#define OP(name, effect, synopsis) VM_##name,
#include "opcodes.def"
#undef OP
    VM_NOPS
} vm_opcode;

typedef struct {
    uint8_t op;  /* vm_opcode */
    uint8_t n;   /* CALL: number of arguments */
    uint16_t fn; /* CALL: index into the function table */
    int32_t a;   /* slot, constant index, jump target or table index */
} vm_ins;

enum { VM_MAXDIMS = 8 }; /* dimensions of a variable; loops nested in one equation */

/* A loop over the elements of some dimensions: registers first .. first+n-1 count the
 * elements (the last fastest) and register first+n counts the iterations (row-major). */
typedef struct {
    int first;            /* first register */
    int n;                /* dimensions */
    int size[VM_MAXDIMS]; /* their sizes */
} vm_loop;

enum { VM_TERM_REG, VM_TERM_FIXED, VM_TERM_DYN };

/* One subscript of an array access: where the element index comes from. */
typedef struct {
    int kind;       /* VM_TERM_REG (a loop register), VM_TERM_FIXED, VM_TERM_DYN (popped) */
    int reg;        /* REG: the register */
    const int *map; /* REG: register value -> index (-1: no such element), NULL = identity */
    int fixed;      /* FIXED: the index */
    int size;       /* the dimension's size: indices outside [0, size) are invalid */
    int stride;     /* slots between consecutive elements of this dimension */
} vm_term;

typedef struct {
    int base;  /* first slot of the variable */
    int first; /* its first term in the term table */
    int n;     /* number of terms */
    int ndyn;  /* terms taken from the stack, in subscript order */
    int direct; /* 1: no computed index, no map, every fixed index in range: the address is
                   fixed_base + the sum over the first nreg terms (loop registers) of
                   register * stride, with no check (a loop never leaves its dimension) */
    int fixed_base; /* base plus the fixed terms' offsets, for direct accesses */
    int nreg;       /* direct: the register terms, which come first */
} vm_access;

typedef struct {
    const vm_loop *loops;    /* LOOP, NEXT */
    const vm_access *access; /* LOADA */
    const vm_term *terms;    /* the accesses' subscripts */
    double invalid;          /* what an out-of-range subscript reads (0 or NaN) */
    int ngfs;                /* tables in gfs, for LOOKUPD's bound */
} vm_tables;

typedef struct {
    vm_ins *code;   /* instructions */
    int n;          /* instruction count */
    int max_stack;  /* deepest stack the program reaches */
} vm_program;

/* What a program runs against; all pointers are borrowed. */
typedef struct {
    double *v;                     /* value slots */
    const double *k;               /* constant pool */
    const bk_block *const *fns;    /* builtins called by CALL */
    const xm_gf *const *gfs;       /* graphical functions used by LOOKUP */
    double *stack;                 /* at least max_stack doubles */
    bk_ctx *ctx;                   /* time, dt, phase for the builtins */
    int *ix;                       /* loop registers */
    const vm_tables *t;            /* loops and array accesses */
} vm_env;

void vm_exec(const vm_program *p, const vm_env *env);

/* The arithmetic of the opcodes that combine x and y (the value on top) into one, and of
 * those that change the top alone: the one definition, used by the VM and by the native
 * code generator when it folds known values. */
static inline double vm_binary(vm_opcode op, double x, double y)
{
    switch (op) {
    case VM_ADD: return x + y;
    case VM_SUB: return x - y;
    case VM_MUL: return x * y;
    case VM_DIV: return x / y;
    case VM_MOD: return x - y * floor(x / y);
    case VM_REM: return fmod(x, y);
    case VM_POW: return pow(x, y);
    case VM_LT: return x < y;
    case VM_LE: return x <= y;
    case VM_GT: return x > y;
    case VM_GE: return x >= y;
    case VM_EQ: return x == y;
    case VM_NE: return x != y;
    case VM_AND: return (x != 0.0) && (y != 0.0);
    case VM_OR: return (x != 0.0) || (y != 0.0);
    case VM_MIN2: return (x != x || y != y) ? NAN : (x < y ? x : y);
    case VM_MAX2: return (x != x || y != y) ? NAN : (x > y ? x : y);
    default: return NAN;
    }
}

static inline double vm_unary(vm_opcode op, double x)
{
    switch (op) {
    case VM_NEG: return -x;
    case VM_NOT: return x == 0.0;
    case VM_MAX0: return x > 0.0 ? x : (x == x ? 0.0 : x);
    default: return NAN;
    }
}

extern const char *const vm_op_names[VM_NOPS];
extern const char *const vm_op_synopsis[VM_NOPS];
extern const int vm_op_effect[VM_NOPS];

/* One instruction as text (for simple info --program). */
void vm_print_ins(FILE *out, int pc, const vm_ins *ins, const double *k,
                  const bk_block *const *fns, const char *slot_name);

#endif

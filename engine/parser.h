/* parser.h: XMILE equations (XMILE 1.0 section 3.3), and Vensim's (.mdl) when the source says
 * so, to abstract syntax trees (prefix ps_).
 *
 * The parser knows the grammar and nothing of the model: names are canonicalised but not
 * resolved, calls are not checked against the builtins. Errors are recorded with the file
 * position computed from where the equation starts, and parsing goes on to the next equation.
 * Trees live in the caller's arena.
 */
#ifndef SIMPLE_PARSER_H
#define SIMPLE_PARSER_H

#include "arena.h"
#include "simple.h"

typedef enum {
    PS_NUM,    /* number literal: num */
    PS_NAME,   /* variable reference: name (canonical), raw; args = subscripts when nargs > 0 */
    PS_CALL,   /* function or graphical-function call: name (canonical) with args */
    PS_UNARY,  /* op is PS_NEG, PS_PLUS or PS_NOT; args[0] */
    PS_BINARY, /* op from ps_op; args[0], args[1] */
    PS_IF,     /* IF args[0] THEN args[1] ELSE args[2] */
    PS_STAR,   /* subscript wildcard `*` (or `*:dim`, name = dim) inside a subscript list */
    PS_RANGE,  /* subscript range args[0]:args[1] inside a subscript list */
    PS_TRANSPOSE, /* args[0]' */
    PS_POSITION,  /* @n positional subscript: num */
} ps_kind;

typedef enum {
    PS_ADD, PS_SUB, PS_MUL, PS_DIV, PS_MOD, PS_POW,
    PS_LT, PS_LE, PS_GT, PS_GE, PS_EQ, PS_NE,
    PS_AND, PS_OR,
    PS_NEG, PS_PLUS, PS_NOT,
} ps_op;

typedef struct ps_node ps_node;
struct ps_node {
    ps_kind kind;
    ps_op op;          /* PS_UNARY, PS_BINARY */
    double num;        /* PS_NUM, PS_POSITION */
    const char *name;  /* PS_NAME, PS_CALL: canonical form (see ps_canonical) */
    const char *raw;   /* PS_NAME, PS_CALL: the name as written, quotes removed, for messages */
    ps_node **args;    /* operands, call arguments or subscripts */
    int nargs;
    int offset;        /* byte offset of the node's first character in the equation text */
    int ref;           /* set by the compiler: the variable, block or table the name means */
    int ref_kind;      /* set by the compiler: what ref indexes (0 until resolved) */
    int state;         /* set by the compiler: the state variable of a call to a block that
                          keeps state between evaluations */
};

/* Where an equation comes from, for diagnostics. */
typedef struct {
    const char *file; /* file name for messages */
    int line, col;    /* position of the equation's first character in the file */
    const char *var;  /* display name of the variable whose equation this is */
    const int *wide;  /* xm_pos.wide: where the file has more bytes than the text */
    int nwide;
    int vensim;       /* Vensim's syntax (see lexer.h); the tree is the same kind of tree */
} ps_source;

/* Parses one equation. Returns the tree, or NULL after recording every error found in d
 * (an empty equation is an error too). */
ps_node *ps_parse(const char *text, const ps_source *src, ar_arena *a, sd_diags *d);

/* Canonical form of a name as written in the model or an equation: quotes removed and escapes
 * (\" \\ \n) resolved, lower case (ASCII), every run of spaces, underscores, tabs, line breaks
 * and the escape "\n" turned into one '_', leading and trailing ones dropped. Two spellings
 * name the same variable exactly when their canonical forms are equal. */
char *ps_canonical(ar_arena *a, const char *name);
/* The same into a caller buffer (truncating); returns out. */
char *ps_canonical_buf(const char *name, char *out, size_t size);

/* File position of byte `offset` of the equation described by src: lines counted from the
 * equation's first line, columns from its first column on that line. */
void ps_position(const char *text, const ps_source *src, int offset, int *line, int *col);

#endif

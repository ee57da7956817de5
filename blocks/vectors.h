/* vectors.h: what the blocks over a whole vector share (vector.c): VECTOR SELECT, ELM MAP,
 * SORT ORDER, RANK and REORDER there, ALLOCATE AVAILABLE and ALLOCATE BY PRIORITY
 * (allocate.c) and INVERT MATRIX (invert_matrix.c) look at an array's last subscript the same
 * way and take its elements one by one. */
#ifndef SIMPLE_BLOCKS_VECTORS_H
#define SIMPLE_BLOCKS_VECTORS_H

#include "block.h"

/* Elements of a vector passed to a helper evaluator (CALL takes 255 arguments). */
enum { BK_VEC_MAX = 250 };

/* A copy of tree n in which every subscript naming dimension dim (canonical; written as a name
 * or as dim!) is replaced by with (shared); the rest of the tree is shared. NULL when out of
 * memory. */
ps_node *bk_vec_subst(bk_lower *L, const ps_node *n, const char *dim, ps_node *with);
/* The last subscript of argument arg of call, which must name a dimension of at most
 * BK_VEC_MAX elements (its size in *size); NULL after an error. */
const ps_node *bk_vec_last_subscript(bk_lower *L, const ps_node *call, int arg, int *size);

#endif

/* delays.h: what the delay and smooth blocks share (prefix bk_dly_). They lower to small
 * chains of hidden stocks: smthn.c builds the chain of first-order smooths (SMTH1, SMTH3,
 * SMTHN, TREND, FORCST), delayn.c the chain of material delays (DELAY1, DELAY3, DELAYN),
 * trend.c the trend (TREND, FORCST). delay.c (the pipeline DELAY) keeps a history instead and
 * needs none of this. */
#ifndef SIMPLE_BLOCKS_DELAYS_H
#define SIMPLE_BLOCKS_DELAYS_H

#include "block.h"

#define BK_DLY_MAX_ORDER 1000 /* more stages than this is a mistake, not a model */

/* arg itself when it is cheap and stateless to read in several places (a number, a plain
 * name), else a reference to a hidden auxiliary computing it once per evaluation (smthn.c). */
ps_node *bk_dly_once(bk_lower *L, ps_node *arg, const char *what);
/* The order given as argument i of call (its value at the initial time, rounded, at least 1),
 * or -1 after recording an error; fn is the function's name for messages ("SMTHN"). */
int bk_dly_order(bk_lower *L, const ps_node *call, int i, const char *fn);
/* time/n, the time constant of one of n stages. */
ps_node *bk_dly_stage_time(bk_lower *L, ps_node *time, int n, const char *what);
/* n cascaded first-order smooths of input (smthn.c), n cascaded material delays (delayn.c):
 * a reference to the last stage's value, or NULL when out of memory. The nodes given are
 * shared, so they must be single-evaluation ones (bk_dly_once). init NULL in a delay chain:
 * the stocks start from input. */
ps_node *bk_dly_smooth_chain(bk_lower *L, ps_node *input, ps_node *time, ps_node *init, int n,
                             const char *what);
ps_node *bk_dly_delay_chain(bk_lower *L, ps_node *input, ps_node *time, ps_node *init, int n,
                            const char *what);
/* The trend of input with its own smooth (trend.c), Vensim's (ZIDZ(input - S, ABS(S) * time))
 * when vensim is 1; initial may be NULL. */
ps_node *bk_dly_trend(bk_lower *L, ps_node *input, ps_node *time, ps_node *initial,
                      const char *what, int vensim);

#endif

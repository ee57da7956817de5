/* rows.h: keeping every row a run hands back, for tests that check values row by row
 * (prefix tr_). Pass tr_keep_row as the row callback and the tr_rows as its user pointer, and
 * read the values by column name; or tr_keep_flat and a tr_flat, to compare runs bit for bit. */
#ifndef SIMPLE_ROWS_H
#define SIMPLE_ROWS_H

#include <stddef.h>

#include "simple.h"

typedef struct {
    sd_model *m;  /* the loaded model (owned by the test) */
    int ncols;    /* output columns: set before the run */
    int nrows;    /* saved rows */
    int cap;      /* rows allocated */
    double *time; /* nrows times (malloc'd) */
    double *vals; /* nrows * ncols values, row by row (malloc'd) */
} tr_rows;

/* Appends a row; asserts (cmocka) that it has ncols values and that memory was found. */
int tr_keep_row(void *user, double time, const double *values, int n);
/* Runs s (a simulation of r->m) into r, emptied first; fails the test, printing the
 * diagnostics, when the run fails. */
void tr_run(sd_sim *s, tr_rows *r);
/* Frees the rows and the model, and zeroes r. */
void tr_free(tr_rows *r);
/* The column of variable `name`; fails the test, naming it, when there is none. */
int tr_col(const tr_rows *r, const char *name);
/* The value of `name` in row i. */
double tr_at(const tr_rows *r, int i, const char *name);

/* Every row of a run in one array, for comparing runs with memcmp. tr_keep_flat never calls
 * cmocka, so that threads may use it (cmocka is not thread-safe): it stops the run instead. */
typedef struct {
    double *v;    /* rows * (1 + ncols): time, then the values (malloc'd) */
    size_t n;     /* doubles used */
    size_t cap;   /* doubles allocated */
    int ncols;    /* values per row, from the last row */
    int overflow; /* could not grow: the run was stopped */
} tr_flat;

/* Appends a row; returns 1 (stop the run) when memory runs out. */
int tr_keep_flat(void *user, double time, const double *values, int n);
/* 1 when a and b hold the same rows bit for bit, neither having overflowed. */
int tr_same_flat(const tr_flat *a, const tr_flat *b);

#endif

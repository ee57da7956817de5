/* vget.h: Vensim's GET XLS and GET DIRECT functions (prefix vg_): the numbers, series and
 * element names a call names in a spreadsheet or a delimited text file, read while a .mdl model
 * is read (mdl.c), as Vensim reads them when it checks a model.
 *
 * What Vensim documents (vensim.com, "GET DIRECT DATA", "... CONSTANTS", "... LOOKUPS",
 * "... SUBSCRIPT"), and so what is done here: 'file' is relative to the model's folder; 'tab'
 * names the sheet of a workbook (any case), or for a text file the character between cells
 * (tab by default, comma for .csv); 'cell' is a cell ("B5") or a named range of the workbook.
 * CONSTANTS read across a row for the last subscript range and down for the one before it, the
 * other way round when the cell ends with '*'. DATA and LOOKUPS read the times (x values) along
 * the 'time row or col' (a row number, a column letter, or a named range) and one series per
 * element of the subscript range across the other way. A missing or non-numeric time drops its
 * whole column (or row); a missing value drops that point of its series, so the series is
 * interpolated (or held) over it as its type says, and held before its first and after its
 * last point. Whatever cannot be read is an error at the call, naming the function, the data
 * file and the cell. Nothing here knows the model's variables: mdl.c says how many values.
 */
#ifndef SIMPLE_VGET_H
#define SIMPLE_VGET_H

#include "arena.h"
#include "xmile.h"

/* The data files opened while one model is read, each opened once (the caller's, vg_free). */
typedef struct vg_files vg_files;
/* Data files are looked for beside the model at model_path. NULL when out of memory. */
vg_files *vg_new(const char *model_path);
void vg_free(vg_files *f);

/* One call, with its arguments as written (quotes removed) and where it is, for messages. */
typedef struct {
    const char *fn;     /* the function as written: "GET XLS DATA" */
    const char *file;   /* 'file' */
    const char *tab;    /* 'tab' */
    const char *series; /* 'time row or col' of DATA, 'x row or col' of LOOKUPS; NULL otherwise */
    const char *cell;   /* 'cell' (CONSTANTS: may end with '*'); SUBSCRIPT: 'firstcell' */
    const char *last;   /* SUBSCRIPT: 'lastcell' (may be empty) */
    const char *prefix; /* SUBSCRIPT: 'prefix' */
    const char *model;  /* the model file, as diagnostics name it */
    int line, col;      /* where the call is */
    const char *var;    /* the variable or range defined by it */
} vg_call;

/* GET ... CONSTANTS: rows x cols numbers into out, row by row (a scalar is 1 x 1, a vector
 * 1 x n). SD_OK, or SD_EMODEL / SD_EIO / SD_ENOMEM with the reason in d. */
int vg_constants(vg_files *f, const vg_call *c, int rows, int cols, double *out, sd_diags *d);
/* GET ... DATA and LOOKUPS: n series (one per element the call defines), each a table of at
 * least one point with strictly increasing x, in the arena a (type continuous: the caller
 * sets it). */
int vg_series(vg_files *f, const vg_call *c, int n, ar_arena *a, xm_gf **out, sd_diags *d);
/* GET ... SUBSCRIPT: the elements, prefix + the text of each cell from 'firstcell' to
 * 'lastcell' (to the end of the sheet's cells when it is empty, a row number or a column letter
 * ending only that way), across then down, empty cells skipped; in the arena a. */
int vg_subscript(vg_files *f, const vg_call *c, ar_arena *a, const char ***names, int *n,
                 sd_diags *d);

/* A data variable with no equation, from a data file given with the model (c->file, as given:
 * not beside the model; c->fn names it in messages): a run or a table, tab or comma
 * separated, with the variables' names along its first row and the times down its first
 * column (or the other way round). keys are the n canonical names to find ("x", "x[a,b]",
 * sd_canonical_name); each gets a table of its points, a blank cell being the value above as
 * in the runs Vensim writes. *found is 0 when the file lacks one of them (nothing reported). */
int vg_dataset(vg_files *f, const vg_call *c, const char *const *keys, int n, ar_arena *a,
               xm_gf **out, int *found, sd_diags *d);

#endif

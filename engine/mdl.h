/* mdl.h: the Vensim reader (prefix mdl_). A Vensim text model (.mdl) in, the same plain
 * description of a model that the XMILE reader gives (xmile.h) out, so that the compiler and
 * everything after it are shared by both formats.
 *
 * Equations stay Vensim text with their positions in the file (xm_file.vensim_syntax tells the
 * parser); what XMILE says with elements the reader moves there: INTEG(rate, initial) makes a
 * stock (its rate a sum of flows, or a flow of its own), ACTIVE INITIAL an <init_eqn>, lookups
 * and WITH LOOKUP graphical functions, number lists and per-element definitions element
 * equations, subscript ranges dimensions, :MACRO: blocks macros, the .Control group the
 * simulation specs. It does not resolve the names of equations; the compiler does that.
 * Everything it returns lives in the caller's arena.
 */
#ifndef SIMPLE_MDL_H
#define SIMPLE_MDL_H

#include "xmile.h"

/* What a read may take besides the model: data files whose columns give the data variables
 * that have no equation their values (vg_dataset), the first file that has a variable's. */
typedef struct {
    const char *const *data; /* paths as given */
    int ndata;
} mdl_options;

/* Reads the Vensim model at path (o may be NULL). Returns SD_OK with *out filled, SD_EIO when
 * the file cannot be read, SD_EMODEL when the model has errors (all recorded in d; *out still
 * holds what could be read, so that the compiler can report its own errors too). */
int mdl_read_file(const char *path, const mdl_options *o, ar_arena *a, sd_diags *d,
                  xm_file **out);
/* The same from memory; name stands for the file in diagnostics. */
int mdl_read_buffer(const char *buf, size_t len, const char *name, const mdl_options *o,
                    ar_arena *a, sd_diags *d, xm_file **out);
/* 1 when the len bytes at buf are a Vensim model rather than XMILE: the first character that
 * is not blank (nor a byte-order mark) is not '<'. */
int mdl_looks_like_vensim(const char *buf, size_t len);
/* 1 when path names a Vensim model by its extension (.mdl, any case). */
int mdl_is_mdl_path(const char *path);

#endif

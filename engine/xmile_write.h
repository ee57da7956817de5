/* xmile_write.h: writing a read model as XMILE (prefix xw_), what `simple convert` does.
 *
 * The file written reads back (xmile.h) to the same description of the model, so that it
 * compiles to the same programs: Vensim equations are printed in XMILE's syntax with every
 * operation in parentheses and every number exact. See xmile_write.c.
 */
#ifndef SIMPLE_XMILE_WRITE_H
#define SIMPLE_XMILE_WRITE_H

#include <stdio.h>

#include "simple.h"
#include "xmile.h"

/* Writes f to out. Returns SD_OK, SD_EMODEL when an equation does not parse (the reasons in
 * d; nothing is written then), SD_EIO or SD_ENOMEM. */
int xw_write(const xm_file *f, FILE *out, sd_diags *d);

#endif

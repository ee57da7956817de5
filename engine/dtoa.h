/* dtoa.h: a double as the shortest decimal text that reads back as exactly that double
 * (prefix dt_), for the tables a run writes (sd_format_double).
 *
 * Ryu (Ulf Adams, "Ryu: fast float-to-string conversion", PLDI 2018): the shortest digits of
 * the interval of reals that round to the double, found with 128-bit multiplications by
 * tabled powers of five and no big numbers; among the shortest, the one nearest the double.
 * About 30 times faster than printf's %.17g tried at several precisions.
 */
#ifndef SIMPLE_DTOA_H
#define SIMPLE_DTOA_H

enum { DT_MAX = 32 }; /* bytes the text of any double needs, with its NUL */

/* Writes x into buf (DT_MAX bytes) as printf's %.Pg would with P = max(15, the digits
 * needed): plain up to 1e15 (more for 16 or 17 digits), an exponent below 1e-4 ("1e-05"); -0
 * as "0", NaN as "nan", infinities as "inf" and "-inf". Returns the length. */
int dt_shortest(double x, char *buf);

#endif

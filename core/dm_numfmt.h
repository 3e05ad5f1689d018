/* Number formatting for the output files: printf's "%.10g", character for
 * character, without printf's arbitrary-precision conversion for the
 * usual magnitudes (it was a fifth of a CLI run writing 14 columns every
 * 0.5 ms). */
#ifndef DM_NUMFMT_H
#define DM_NUMFMT_H

#include <stddef.h>

/* Writes v into buf (len >= 32) exactly as snprintf(buf, len, "%.10g", v)
 * does, and returns the length. Magnitudes from 1e-18 to 1e37 take a fast
 * path (one correctly rounded long double operation, a guard against
 * rounding ties); everything else, and values within 1e-7 of a tie in
 * the tenth digit, goes through snprintf. */
int dm_numfmt_g10(char *buf, size_t len, double v);

#endif

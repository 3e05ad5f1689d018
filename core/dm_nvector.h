/* The serial N_Vector operations IDA spends its steps in, compiled with
 * the project (optimized), in place of the shared library's: the SUNDIALS
 * found on a system may be built without optimization (Debian's 6.4.1 is:
 * about 22 instructions per element of N_VLinearSum and of the WRMS norm,
 * most of IDA's own time per step). Each operation does the arithmetic of
 * SUNDIALS' serial vector in the same order, special cases included, so
 * the results are bit for bit the same. */
#ifndef DM_NVECTOR_H
#define DM_NVECTOR_H

#include <nvector/nvector_serial.h>

/* Replaces the operations of the serial vector v; vectors IDA clones from
 * v inherit them. */
void dm_nvector_fast_ops(N_Vector v);

#endif

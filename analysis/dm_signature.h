/* What a misfit looks like: numbers that describe a loop and a residual,
 * for the diagnosis report (they may order the candidates; the decision
 * is made by refitting them). */
#ifndef DM_SIGNATURE_H
#define DM_SIGNATURE_H

#include <stddef.h>

/* Hysteresis width of the shim-valve paper, Eq. 5:
 *   H = max over x of (y_up(x) - y_down(x)) / max |y| * 100 %,
 * y_up on the samples where x rises, y_down where it falls, compared at
 * the same x (both branches averaged in n_bins bins over the range x
 * covers on both). A loop traversed the other way gives a negative H.
 * Returns NAN when one branch is missing. */
double dm_sig_hysteresis(const double *x, const double *y, size_t n,
                         size_t n_bins);

/* The area enclosed by the curve (x, y) traversed in sample order,
 * ∮ y dx by the trapezoidal rule (energy per loop for force over
 * displacement, or pressure over volume). */
double dm_sig_loop_area(const double *x, const double *y, size_t n);

/* Least-squares slope of v over t (a drift per second). */
double dm_sig_slope(const double *t, const double *v, size_t n);

#endif

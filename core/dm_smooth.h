/* Reconstruction of a measured, noisy signal: the cubic smoothing spline
 * (Reinsch 1967) whose residual is the signal's noise, so that a model
 * driven by it sees the measured motion and not the sensor's noise
 * differentiated (docs/yaml.md, `interp: smooth`). */
#ifndef DM_SMOOTH_H
#define DM_SMOOTH_H

#include <stddef.h>

#include "dm_error.h"

typedef struct dm_smooth_info {
  double sigma; /* the noise the residual was matched to */
  double alpha; /* the smoothing parameter found (0: interpolation) */
  double rms;   /* RMS of y - g at the samples */
  int evals;    /* banded solves spent on the search */
} dm_smooth_info;

/* The natural cubic spline g that minimizes
 *   sum_i (y_i - g(t_i))^2 + alpha * integral g''(t)^2 dt
 * with alpha chosen so that the RMS of y - g over the n samples is sigma
 * (the discrepancy principle: the residual is as large as the noise, no
 * larger). Writes g's values at the samples into g and its second
 * derivatives into m2 (zero at both ends): the representation of
 * interp: spline, evaluated the same way. sigma <= 0 gives the
 * interpolating spline; a sigma at or above the residual of the least
 * squares line gives (nearly) that line. O(n) per trial alpha (a banded
 * LDL^T of the pentadiagonal system), a few dozen trials. t must increase
 * strictly; g and m2 hold n values; info may be NULL. */
int dm_smooth_spline(const double *t, const double *y, size_t n, double sigma,
                     double *g, double *m2, dm_smooth_info *info,
                     dm_error *err);

/* A robust estimate of the white noise of uniformly sampled y from its
 * k-th differences, k = 2..6: the median absolute k-th difference scaled
 * to a standard deviation (white noise of variance s^2 gives the k-th
 * difference the variance C(2k, k) s^2), of the lowest order that is not
 * more than 10 % above a higher one. On white noise all orders agree and
 * this is the second difference (dm_data_noise); a smooth, finely sampled
 * signal leaks into the k-th difference as (omega dt)^k, so where the
 * second difference sees a stroke's curvature a higher order sees the
 * noise alone. Coloured (low-pass) noise is underestimated (the higher
 * orders see less of it): analysis/dm_noise.h has the spectral estimate
 * that is not. 0 for n < 8. */
double dm_smooth_noise(const double *y, size_t n);

#endif

/* Frequency response by stepped sines (`damper frf`, docs/frf.md): the
 * model's drive a sine of amplitude A at each frequency, run for a number
 * of cycles; over the last ones the first harmonic of the force against
 * the stroke's gives the complex dynamic stiffness
 *   K*(f) = F^ / X^ = K' + i K'',
 * its magnitude |K*| and loss angle delta = arg K* (the angle by which
 * the force leads the stroke), as NVH engineers characterise dampers and
 * mounts. For a spring k beside a damper c: K* = k + i c w. */
#ifndef DM_FRF_H
#define DM_FRF_H

#include <stddef.h>

#include "dm_error.h"
#include "dm_sim.h"

/* The first harmonic of y over [t0, t1] (a whole number of periods of
 * w): y ~ a0 + c cos(w t) + s sin(w t), by the trapezoidal Fourier
 * integrals of the samples in the interval (exact for a harmonic sampled
 * uniformly over whole periods). Returns 0, or -1 with fewer than 8
 * samples in the interval. */
int dm_frf_harmonic(const double *t, const double *y, size_t n, size_t stride,
                    double w, double t0, double t1, double *c, double *s);

typedef struct dm_frf_opts {
  double amplitude; /* of the sine [m] (or the drive's unit), > 0 */
  int cycles;       /* run per frequency, >= 2 */
  int eval_cycles;  /* the last ones evaluated, 1..cycles - 1 */
  int samples;      /* output samples per cycle, >= 16 */
} dm_frf_opts;

typedef struct dm_frf_point {
  double f;          /* [Hz] */
  double k_re, k_im; /* K' (storage) and K'' (loss) [N/m] */
  double k_mag;      /* |K*| [N/m] */
  double loss_angle; /* arg K* [rad], (-pi, pi] */
  double f_amp;      /* |F^|, the force's first-harmonic amplitude [N] */
  double f_mean;     /* the force's mean over the cycles evaluated [N] */
  long steps;        /* solver steps of the run */
} dm_frf_point;

/* One stepped sine at frequency f on s: the input h_drive set to
 * amplitude sin(2 pi f t), the time span to opts->cycles periods, the
 * output h_force sampled opts->samples times a period; K* from the first
 * harmonics of the force and of the drive over the last
 * opts->eval_cycles periods. Returns 0, or the run's error. */
int dm_frf_run(dm_sim *s, int h_drive, int h_force, double f,
               const dm_frf_opts *opts, dm_frf_point *out, dm_error *err);

/* n frequencies spaced logarithmically from f0 to f1 (both included;
 * n = 1: f0). 0, or DM_EINPUT naming the range if 0 < f0 <= f1 fails. */
int dm_frf_frequencies(double f0, double f1, size_t n, double *out,
                       dm_error *err);

#endif

/* The measurement noise of a data column, estimated so that it holds on
 * real data: coloured (low-pass filtered) noise, quantization and a
 * signal rich in harmonics (a damper's force at every reversal), where
 * the second difference sees only the noise at the top of the band.
 *
 * The estimate is the noise floor of the Welch spectrum (Nuttall's
 * window, segments holding at least 24 cycles of the excitation) between
 * the harmonics of the excitation's fundamental and above its 10th
 * harmonic, in blocks (so a coloured floor is followed), integrated over
 * the whole band with the floor held flat below the 10th harmonic. The
 * curvature-free difference estimate (dm_smooth_noise) is its lower bound
 * and the fallback where there is no spectrum to read (docs/diagnose.md,
 * "Drive reconstruction and the noise estimate"). */
#ifndef DM_NOISE_H
#define DM_NOISE_H

#include <stddef.h>

typedef enum dm_noise_method {
  DM_NOISE_SPECTRUM = 0, /* the spectral floor decided */
  DM_NOISE_BOUND = 1,    /* the spectral floor was below the difference
                            bound, which decided */
  DM_NOISE_DIFF = 2      /* no spectrum: the difference estimate alone */
} dm_noise_method;

typedef struct dm_noise_est {
  double sigma;           /* the estimate: a standard deviation */
  dm_noise_method method; /* which estimator decided */
  double spectral;        /* the spectral floor's estimate; NAN if none */
  double bound;           /* dm_smooth_noise: k-th differences, k = 2..6 */
  double diff2;           /* dm_data_noise: the second difference alone */
  double f0;              /* the excitation's fundamental [Hz]; 0 if none */
  double f_cut;           /* the floor is read above this frequency [Hz] */
  double cycles;          /* cycles of f0 in one spectral segment */
  size_t segments;        /* segments averaged */
  const char *why;        /* why there is no spectrum ("" if there is one) */
} dm_noise_est;

/* Estimates the noise of v sampled at times t (n samples). Returns
 * out->sigma (also written into *out with the details); NAN if out of
 * memory. */
double dm_noise_estimate(const double *t, const double *v, size_t n,
                         dm_noise_est *out);

/* "spectral floor", "difference bound", "difference". */
const char *dm_noise_method_name(dm_noise_method m);

#endif

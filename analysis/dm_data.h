/* Measured data for an experiment: one CSV file with a time column, the
 * columns that drive the model and the columns it is compared with, all
 * converted to SI from the units in the header. */
#ifndef DM_DATA_H
#define DM_DATA_H

#include "dm_experiment.h"
#include "dm_noise.h"

/* Fewer samples than this cannot carry a fit. */
#define DM_DATA_MIN_SAMPLES 10
/* The smallest time step of a data file [s]. */
#define DM_DATA_MIN_STEP 1e-9

typedef struct dm_data {
  char *path; /* absolute, for the csv inputs that drive the model */
  size_t n, n_drive, n_meas;
  size_t group; /* the data group it belongs to (dm_group_apply); 0 */
  double *t;
  double **drive; /* per experiment drive: n values */
  double **meas;  /* per compared output: n values */
  /* The drive's reconstruction, which the model sees (dm_simexp): per
   * drive, the noise its smoothing leaves in the residual (the drive's
   * `noise:`, or dm_noise_estimate of the column; 0 for spline and
   * linear), how that was estimated, the reconstruction's values and
   * second derivatives at the samples (a natural cubic spline), and the
   * RMS of data - reconstruction. */
  double *drive_noise;
  dm_noise_est *drive_est;
  double **drive_fit, **drive_m2;
  double *drive_resid;
} dm_data;

/* Errors name the file, and the row and column where there is one:
 * missing or unknown columns, non-numeric cells, NaN/inf, time not
 * increasing, too few samples, units not understood or of the wrong
 * dimension, a value (in SI) beyond dm_data_max_abs(rows): one whose
 * squares would overflow the fit's sums, a time step below
 * DM_DATA_MIN_STEP. */
int dm_data_load(const dm_experiment *e, const char *path, dm_data *d,
                 dm_error *err);
/* sqrt(DBL_MAX / (16 n)): the largest magnitude a value of a file of n
 * rows may have. */
double dm_data_max_abs(size_t n);
void dm_data_free(dm_data *d);

/* The range (max - min) of compared signal c over n files (0 when it is
 * constant). */
double dm_data_range(const dm_data *d, size_t n, size_t c);

/* The standard deviation of compared signal c over n files (1 when the
 * signal is constant): the scale a misfit is measured in. */
double dm_data_std(const dm_data *d, size_t n, size_t c);

/* The median time step of the file: the solver's output step, so that
 * its outputs (t0 + k dt, and the last time exactly) fall on the samples
 * of uniformly sampled data, including a shorter last step; other times
 * are interpolated. */
double dm_data_spacing(const dm_data *d);

/* The time derivative of column v (central differences; one-sided at the
 * ends), into out (n values): the velocity of a measured stroke. */
void dm_data_derivative(const dm_data *d, const double *v, double *out);

/* A robust estimate of the white measurement noise in v: the median
 * absolute second difference, scaled to a standard deviation (for white
 * noise of variance s^2 the second difference has variance 6 s^2). A
 * smooth signal contributes only its curvature at the sample spacing. */
double dm_data_noise(const double *v, size_t n);

/* The RMS of drive i's data minus its reconstruction: how far the input
 * the model sees is from the measured column (about its noise for
 * interp: smooth, 0 for spline and linear). */
double dm_data_drive_residual(const dm_data *d, size_t i);

/* The rate of drive i's reconstruction at the samples, into out (n
 * values): the measured stroke's velocity, with its noise smoothed away,
 * as the model sees it. */
void dm_data_drive_rate(const dm_data *d, size_t i, double *out);

#endif

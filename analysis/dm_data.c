#include "dm_data.h"

#include <float.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dm_csv.h"
#include "dm_smooth.h"

/* The largest magnitude (SI) a value of a file of n rows may have: the fit
 * sums n squares of differences of such values (and the noise and spread
 * estimates n squares of them), so that even 16 n times the square of the
 * bound stays finite. About 1e153 for 10 rows, 1e150 for a million. */
double dm_data_max_abs(size_t n) {
  return sqrt(DBL_MAX / (16.0 * (double)(n ? n : 1)));
}

static int data_column(const dm_csv *csv, const char *name, const char *unit,
                       const char *role, double **out, dm_error *err) {
  size_t col;
  int rc = dm_csv_find(csv, name, &col, err);
  if (rc)
    return dm_error_prefix(err, "%s: ", role);
  if (!(*out = malloc(csv->n_rows * sizeof **out)))
    return dm_error_set(err, DM_ENOMEM, "out of memory");
  rc = dm_csv_column_si(csv, col, unit, *out, err);
  if (rc)
    return dm_error_prefix(err, "%s: ", role);
  double bound = dm_data_max_abs(csv->n_rows);
  for (size_t i = 0; i < csv->n_rows; i++)
    if (!(fabs((*out)[i]) <= bound))
      return dm_error_set(err, DM_EINPUT,
                          "%s:%zu: column %zu ('%s'): %s: %.6g %s is beyond "
                          "what the fit's sums of squares can hold (at most "
                          "%.3g %s in magnitude for %zu rows)",
                          csv->path, csv->line[i], col + 1, name, role,
                          (*out)[i], unit, bound, unit, csv->n_rows);
  return DM_OK;
}

/* Each drive's reconstruction, as dm_simexp will have the model read it
 * (interp: smooth with the noise found here). */
static int data_reconstruct(const dm_experiment *e, dm_data *d, dm_error *err) {
  size_t nd = e->n_drive ? e->n_drive : 1, n = d->n;
  d->drive_noise = calloc(nd, sizeof *d->drive_noise);
  d->drive_est = calloc(nd, sizeof *d->drive_est);
  d->drive_fit = calloc(nd, sizeof *d->drive_fit);
  d->drive_m2 = calloc(nd, sizeof *d->drive_m2);
  d->drive_resid = calloc(nd, sizeof *d->drive_resid);
  if (!d->drive_noise || !d->drive_est || !d->drive_fit || !d->drive_m2 ||
      !d->drive_resid)
    return dm_error_set(err, DM_ENOMEM, "out of memory");
  for (size_t i = 0; i < e->n_drive; i++) {
    const dm_exp_drive *dr = &e->drive[i];
    double *x = d->drive[i];
    d->drive_fit[i] = malloc(n * sizeof **d->drive_fit);
    d->drive_m2[i] = calloc(n, sizeof **d->drive_m2);
    if (!d->drive_fit[i] || !d->drive_m2[i])
      return dm_error_set(err, DM_ENOMEM, "out of memory");
    if (dr->interp != DM_EXP_SMOOTH) {
      /* through every sample: the spline's curvatures as dm_signal's */
      memcpy(d->drive_fit[i], x, n * sizeof *x);
      d->drive_est[i] = (dm_noise_est){.spectral = NAN, .why = "not smoothed"};
      if (dr->interp == DM_EXP_SPLINE) {
        int rc = dm_smooth_spline(d->t, x, n, 0.0, d->drive_fit[i],
                                  d->drive_m2[i], NULL, err);
        if (rc)
          return dm_error_prefix(err, "drive %s: ", dr->param);
      }
      continue;
    }
    double sigma = dr->noise;
    if (sigma < 0) {
      sigma = dm_noise_estimate(d->t, x, n, &d->drive_est[i]);
      if (isnan(sigma))
        return dm_error_set(err, DM_ENOMEM, "out of memory");
    } else {
      d->drive_est[i] = (dm_noise_est){.sigma = sigma,
                                       .spectral = NAN,
                                       .method = DM_NOISE_DIFF,
                                       .why = "given (noise:)"};
    }
    d->drive_noise[i] = sigma;
    dm_smooth_info info;
    int rc = dm_smooth_spline(d->t, x, n, sigma, d->drive_fit[i],
                              d->drive_m2[i], &info, err);
    if (rc)
      return dm_error_prefix(err, "drive %s: ", dr->param);
    d->drive_resid[i] = info.rms;
  }
  return DM_OK;
}

int dm_data_load(const dm_experiment *e, const char *path, dm_data *d,
                 dm_error *err) {
  memset(d, 0, sizeof *d);
  dm_csv csv;
  int rc = dm_csv_read(path, &csv, err);
  if (rc)
    return rc;
  char abs[PATH_MAX];
  if (!realpath(path, abs))
    snprintf(abs, sizeof abs, "%s", path);
  d->path = strdup(abs);
  d->n = csv.n_rows;
  d->n_drive = e->n_drive;
  d->n_meas = e->n_compare;
  d->drive = calloc(e->n_drive ? e->n_drive : 1, sizeof *d->drive);
  d->meas = calloc(e->n_compare ? e->n_compare : 1, sizeof *d->meas);
  if (!d->path || !d->drive || !d->meas) {
    rc = dm_error_set(err, DM_ENOMEM, "out of memory");
    goto fail;
  }
  if (csv.n_rows < DM_DATA_MIN_SAMPLES) {
    rc = dm_error_set(err, DM_EINPUT,
                      "%s: %zu data rows, a fit needs at least %d", path,
                      csv.n_rows, DM_DATA_MIN_SAMPLES);
    goto fail;
  }
  size_t tc;
  /* a measured temperature the experiment names must be there, though
   * only the thermal candidate reads it */
  if (e->temp_col && (rc = dm_csv_find(&csv, e->temp_col, &tc, err))) {
    dm_error_prefix(err, "temperature: ");
    goto fail;
  }
  if ((rc = dm_csv_find(&csv, e->time_col, &tc, err)) ||
      (rc = dm_csv_check_increasing(&csv, tc, err)) ||
      (rc = data_column(&csv, e->time_col, "s", "time", &d->t, err)))
    goto fail;
  /* Steps below 1 ns are no measurement, and would let the velocity of a
   * stroke (dm_data_derivative) overflow. */
  for (size_t i = 1; i < csv.n_rows; i++)
    if (!(d->t[i] - d->t[i - 1] >= DM_DATA_MIN_STEP)) {
      rc = dm_error_set(err, DM_EINPUT,
                        "%s:%zu: column %zu ('%s'): time step %.3g s (from "
                        "%.17g s), below the %g s a data file may have",
                        path, csv.line[i], tc + 1, e->time_col,
                        d->t[i] - d->t[i - 1], d->t[i - 1], DM_DATA_MIN_STEP);
      goto fail;
    }
  for (size_t i = 0; i < e->n_drive; i++) {
    char role[300];
    snprintf(role, sizeof role, "drive %s", e->drive[i].param);
    if ((rc = data_column(&csv, e->drive[i].column, e->drive[i].unit, role,
                          &d->drive[i], err)))
      goto fail;
  }
  if ((rc = data_reconstruct(e, d, err)))
    goto fail;
  for (size_t i = 0; i < e->n_compare; i++) {
    char role[300];
    snprintf(role, sizeof role, "compare %s", e->compare[i].output);
    if ((rc = data_column(&csv, e->compare[i].column, e->compare[i].unit, role,
                          &d->meas[i], err)))
      goto fail;
  }
  dm_csv_free(&csv);
  return DM_OK;
fail:
  dm_csv_free(&csv);
  dm_data_free(d);
  return rc;
}

void dm_data_free(dm_data *d) {
  for (size_t i = 0; d->drive && i < d->n_drive; i++)
    free(d->drive[i]);
  for (size_t i = 0; d->meas && i < d->n_meas; i++)
    free(d->meas[i]);
  for (size_t i = 0; d->drive_fit && i < d->n_drive; i++)
    free(d->drive_fit[i]);
  for (size_t i = 0; d->drive_m2 && i < d->n_drive; i++)
    free(d->drive_m2[i]);
  free(d->drive_fit);
  free(d->drive_m2);
  free(d->drive_noise);
  free(d->drive_est);
  free(d->drive_resid);
  free(d->t);
  free(d->path);
  free(d->drive);
  free(d->meas);
  memset(d, 0, sizeof *d);
}

void dm_data_derivative(const dm_data *d, const double *v, double *out) {
  size_t n = d->n;
  const double *t = d->t;
  for (size_t i = 0; i < n; i++) {
    size_t a = i ? i - 1 : 0, b = i + 1 < n ? i + 1 : n - 1;
    out[i] = (v[b] - v[a]) / (t[b] - t[a]);
  }
}

static int data_cmp(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

double dm_data_noise(const double *v, size_t n) {
  if (n < 3)
    return 0.0;
  double *d2 = malloc((n - 2) * sizeof *d2);
  if (!d2)
    return NAN;
  for (size_t i = 1; i + 1 < n; i++)
    d2[i - 1] = fabs(v[i + 1] - 2.0 * v[i] + v[i - 1]);
  qsort(d2, n - 2, sizeof *d2, data_cmp);
  size_t m = n - 2;
  double med = m % 2 ? d2[m / 2] : 0.5 * (d2[m / 2 - 1] + d2[m / 2]);
  free(d2);
  /* MAD of a zero-mean normal is 0.6745 sigma */
  return med / 0.6744897501960817 / sqrt(6.0);
}

double dm_data_range(const dm_data *d, size_t n, size_t c) {
  double lo = HUGE_VAL, hi = -HUGE_VAL;
  for (size_t f = 0; f < n; f++)
    for (size_t i = 0; i < d[f].n; i++) {
      lo = fmin(lo, d[f].meas[c][i]);
      hi = fmax(hi, d[f].meas[c][i]);
    }
  return hi > lo ? hi - lo : 0.0;
}

double dm_data_std(const dm_data *d, size_t n, size_t c) {
  double s1 = 0, s2 = 0, cnt = 0;
  for (size_t f = 0; f < n; f++)
    for (size_t i = 0; i < d[f].n; i++) {
      s1 += d[f].meas[c][i];
      s2 += d[f].meas[c][i] * d[f].meas[c][i];
      cnt++;
    }
  double var = cnt > 0 ? s2 / cnt - (s1 / cnt) * (s1 / cnt) : 0.0;
  return var > 0 ? sqrt(var) : 1.0;
}

double dm_data_spacing(const dm_data *d) {
  double *dt = malloc((d->n - 1) * sizeof *dt);
  if (!dt)
    return (d->t[d->n - 1] - d->t[0]) / (double)(d->n - 1);
  for (size_t i = 0; i + 1 < d->n; i++)
    dt[i] = d->t[i + 1] - d->t[i];
  qsort(dt, d->n - 1, sizeof *dt, data_cmp);
  double m = dt[(d->n - 1) / 2];
  free(dt);
  return m;
}

double dm_data_drive_residual(const dm_data *d, size_t i) {
  return d->drive_resid && i < d->n_drive ? d->drive_resid[i] : 0.0;
}

void dm_data_drive_rate(const dm_data *d, size_t i, double *out) {
  size_t n = d->n;
  const double *g = d->drive_fit[i], *m2 = d->drive_m2[i], *t = d->t;
  if (n < 2) {
    if (n)
      out[0] = 0.0;
    return;
  }
  /* the slope of the cubic on [t_k, t_k+1] at its left end (at its right
   * end for the last sample) */
  for (size_t k = 0; k + 1 < n; k++) {
    double h = t[k + 1] - t[k];
    out[k] = (g[k + 1] - g[k]) / h - (2.0 * m2[k] + m2[k + 1]) * h / 6.0;
  }
  double h = t[n - 1] - t[n - 2];
  out[n - 1] =
      (g[n - 1] - g[n - 2]) / h + (m2[n - 2] + 2.0 * m2[n - 1]) * h / 6.0;
}

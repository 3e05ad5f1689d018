#include "dm_study.h"

#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dm_simexp.h"

int dm_study_load(const char *model, const char *const *data, size_t n_data,
                  const char *const *sets, size_t n_sets, dm_study *s,
                  dm_error *err) {
  memset(s, 0, sizeof *s);
  char abs[PATH_MAX];
  if (!realpath(model, abs))
    snprintf(abs, sizeof abs, "%s", model);
  dm_registry *reg;
  dm_model *m;
  dm_netlist *net;
  int rc = dm_simexp_load(model, sets, n_sets, &reg, &m, &net, err);
  if (!rc)
    rc = dm_experiment_parse(m, net, &s->e, err);
  dm_simexp_unload(reg, m, net);
  if (rc)
    return rc;
  if (!n_data) {
    dm_study_free(s);
    return dm_error_set(err, DM_EUSAGE, "no data: give --data FILE.csv");
  }
  s->model = strdup(abs);
  s->data = calloc(n_data, sizeof *s->data);
  s->train = calloc(n_data, sizeof *s->train);
  s->noise = calloc(s->e.n_compare, sizeof *s->noise);
  s->scale = calloc(s->e.n_compare, sizeof *s->scale);
  s->noise_est = calloc(n_data * (s->e.n_compare ? s->e.n_compare : 1),
                        sizeof *s->noise_est);
  if (!s->model || !s->data || !s->train || !s->noise || !s->scale ||
      !s->noise_est) {
    dm_study_free(s);
    return dm_error_set(err, DM_ENOMEM, "out of memory");
  }
  for (size_t i = 0; i < n_data; i++) {
    if ((rc = dm_data_load(&s->e, data[i], &s->data[i], err))) {
      dm_study_free(s);
      return rc;
    }
    s->n_data = i + 1;
    if (!(s->train[i] = malloc(s->data[i].n))) {
      dm_study_free(s);
      return dm_error_set(err, DM_ENOMEM, "out of memory");
    }
  }
  /* pooled over the files, weighed by their samples */
  for (size_t c = 0; c < s->e.n_compare; c++) {
    double v = 0, n = 0;
    for (size_t i = 0; i < n_data; i++) {
      const dm_data *d = &s->data[i];
      dm_noise_est *ne = &s->noise_est[i * s->e.n_compare + c];
      double sd = dm_noise_estimate(d->t, d->meas[c], d->n, ne);
      if (isnan(sd)) {
        dm_study_free(s);
        return dm_error_set(err, DM_ENOMEM, "out of memory");
      }
      v += sd * sd * (double)s->data[i].n;
      n += (double)s->data[i].n;
    }
    s->noise[c] = sqrt(v / n);
    s->scale[c] = dm_data_std(s->data, n_data, c);
  }
  dm_study_holdout_none(s);
  return DM_OK;
}

void dm_study_free(dm_study *s) {
  for (size_t i = 0; i < s->n_data; i++) {
    dm_data_free(&s->data[i]);
    free(s->train[i]);
  }
  free(s->data);
  free(s->train);
  free(s->noise);
  free(s->scale);
  free(s->noise_est);
  free(s->model);
  dm_experiment_free(&s->e);
  memset(s, 0, sizeof *s);
}

void dm_study_holdout_none(dm_study *s) {
  for (size_t i = 0; i < s->n_data; i++)
    memset(s->train[i], 1, s->data[i].n);
}

/* The samples at the start (dir > 0) or the end (dir < 0) of drive i
 * that stay within the rest threshold of the reconstruction's value
 * there. */
static size_t study_rest(const dm_data *d, size_t i, int dir) {
  const double *x = d->drive[i], *g = d->drive_fit ? d->drive_fit[i] : x;
  size_t n = d->n;
  double lo = x[0], hi = x[0];
  for (size_t k = 1; k < n; k++) {
    lo = fmin(lo, x[k]);
    hi = fmax(hi, x[k]);
  }
  double sigma = d->drive_est ? d->drive_est[i].sigma : 0.0;
  if (!(sigma >= 0) || !isfinite(sigma))
    sigma = 0.0;
  double thr =
      fmax(DM_STUDY_REST_NOISE * sigma, DM_STUDY_REST_RANGE * (hi - lo));
  double ref = dir > 0 ? g[0] : g[n - 1];
  size_t m = 0;
  while (m < n && fabs(x[dir > 0 ? m : n - 1 - m] - ref) <= thr)
    m++;
  /* a turning point of the motion dwells there too, briefly */
  return (double)m >= DM_STUDY_MIN_REST * (double)n ? m : 0;
}

void dm_study_motion(const dm_study *s, size_t f, size_t *first, size_t *end) {
  const dm_data *d = &s->data[f];
  size_t lead = d->n, trail = d->n;
  for (size_t i = 0; i < d->n_drive; i++) {
    size_t a = study_rest(d, i, 1), b = study_rest(d, i, -1);
    lead = a < lead ? a : lead;
    trail = b < trail ? b : trail;
  }
  *first = 0;
  *end = d->n;
  if (!d->n_drive || lead + trail >= d->n)
    return;
  /* the sample next to the motion stays in it */
  lead = lead ? lead - 1 : 0;
  trail = trail ? trail - 1 : 0;
  if ((double)(d->n - lead - trail) < DM_STUDY_MIN_MOTION * (double)d->n)
    return;
  *first = lead;
  *end = d->n - trail;
}

void dm_study_holdout_auto(dm_study *s) {
  /* the last third in time of the motion of every file: each test
   * condition (rate, amplitude, velocity) is in both parts, and what is
   * held out is predicted forward in time (later cycles: drift), not the
   * actuator standing after its stop */
  for (size_t f = 0; f < s->n_data; f++) {
    const dm_data *d = &s->data[f];
    size_t a, b;
    dm_study_motion(s, f, &a, &b);
    double t_split = d->t[a] + (2.0 / 3.0) * (d->t[b - 1] - d->t[a]);
    for (size_t k = 0; k < d->n; k++)
      s->train[f][k] = !(k < b && d->t[k] >= t_split);
  }
}

int dm_study_misfits(double rms, double noise, size_t n) {
  double scatter = 3.0 * sqrt(2.0 / fmax((double)n, 1.0));
  return rms * rms > noise * noise * (1.0 + fmax(scatter, 0.1));
}

double dm_study_range(const dm_study *s, size_t c) {
  return dm_data_range(s->data, s->n_data, c);
}

double dm_study_rtol(const dm_study *s) {
  double q = HUGE_VAL;
  for (size_t c = 0; c < s->e.n_compare; c++) {
    double r = dm_study_range(s, c);
    if (r > 0 && s->noise[c] > 0)
      q = fmin(q, s->noise[c] / r);
  }
  double r = DM_STUDY_RTOL_FRACTION * q;
  return isfinite(r) ? fmin(fmax(r, 1e-7), 1e-3) : 1e-6;
}

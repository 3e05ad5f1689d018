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
  if (!s->model || !s->data || !s->train || !s->noise || !s->scale) {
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
      double sd = dm_data_noise(s->data[i].meas[c], s->data[i].n);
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
  free(s->model);
  dm_experiment_free(&s->e);
  memset(s, 0, sizeof *s);
}

void dm_study_holdout_none(dm_study *s) {
  for (size_t i = 0; i < s->n_data; i++)
    memset(s->train[i], 1, s->data[i].n);
}

void dm_study_holdout_auto(dm_study *s) {
  /* the last third in time of every file: each test condition (rate,
   * amplitude, velocity) is in both parts, and what is held out is
   * predicted forward in time (later cycles: drift) */
  for (size_t f = 0; f < s->n_data; f++) {
    const dm_data *d = &s->data[f];
    double t_split = d->t[0] + (2.0 / 3.0) * (d->t[d->n - 1] - d->t[0]);
    for (size_t k = 0; k < d->n; k++)
      s->train[f][k] = d->t[k] < t_split;
  }
}

double dm_study_rtol(const dm_study *s) {
  double q = HUGE_VAL;
  for (size_t c = 0; c < s->e.n_compare; c++) {
    double lo = HUGE_VAL, hi = -HUGE_VAL;
    for (size_t f = 0; f < s->n_data; f++)
      for (size_t i = 0; i < s->data[f].n; i++) {
        lo = fmin(lo, s->data[f].meas[c][i]);
        hi = fmax(hi, s->data[f].meas[c][i]);
      }
    if (hi > lo && s->noise[c] > 0)
      q = fmin(q, s->noise[c] / (hi - lo));
  }
  double r = DM_STUDY_RTOL_FRACTION * q;
  return isfinite(r) ? fmin(fmax(r, 1e-7), 1e-3) : 1e-6;
}

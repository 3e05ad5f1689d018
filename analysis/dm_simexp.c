#include "dm_simexp.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dm_builtin.h"
#include "dm_record.h"
#include "dm_sim.h"

int dm_simexp_load(const char *model, const char *const *sets, size_t n_sets,
                   dm_registry **reg, dm_model **m, dm_netlist **net,
                   dm_error *err) {
  *reg = NULL;
  *m = NULL;
  if (net)
    *net = NULL;
  int rc = dm_registry_new(reg, err);
  if (!rc)
    rc = dm_builtin_register(*reg, err);
  if (!rc)
    rc = dm_model_load(model, *reg, sets, n_sets, m, err);
  if (!rc && net)
    rc = dm_netlist_build(*m, net, err);
  return rc;
}

void dm_simexp_unload(dm_registry *reg, dm_model *m, dm_netlist *net) {
  dm_netlist_free(net);
  dm_model_free(m);
  dm_registry_free(reg);
}

/* Linear interpolation of the recorded rows (time, then one value per
 * compared output) at the data's times; only the data times the run
 * reached are filled. */
static size_t simexp_resample(const double *rows, size_t n_rows, size_t w,
                              const dm_data *d, double **pred) {
  size_t k = 0, filled = 0;
  if (!n_rows)
    return 0;
  double t_first = rows[0];
  double t_last = rows[(n_rows - 1) * w];
  for (size_t i = 0; i < d->n; i++) {
    double t = d->t[i];
    /* the last output time may differ from the data's by rounding */
    if (t > t_last + 1e-9 * (fabs(t_last) + (t_last - t_first)))
      break;
    while (k + 2 < n_rows && rows[(k + 1) * w] <= t)
      k++;
    const double *a = rows + k * w;
    const double *b = n_rows > 1 ? a + w : a;
    double u = n_rows > 1 ? (t - a[0]) / (b[0] - a[0]) : 0.0;
    u = u < 0 ? 0 : (u > 1 ? 1 : u);
    for (size_t c = 0; c + 1 < w; c++)
      pred[c][i] = a[1 + c] + u * (b[1 + c] - a[1 + c]);
    filled = i + 1;
  }
  return filled;
}

struct dm_simexp {
  const dm_experiment *e;
  const dm_data *data;
  size_t n_data, n_targets;
  dm_sim_pool **pools; /* per file */
  int *target_h;       /* per target: its parameter handle */
  int *out_h;          /* per compared output: its output handle */
};

/* The first copy of file f: the model read with sets, driven by the
 * file's drive columns, its span and step, handles looked up. */
static int simexp_first(dm_simexp *x, const char *model, size_t f,
                        const char *const *sets, size_t n_sets,
                        const char *const *targets, dm_sim **out,
                        dm_error *err) {
  const dm_experiment *e = x->e;
  const dm_data *d = &x->data[f];
  dm_sim *s;
  int rc = dm_sim_open(dm_builtin_register, model, sets, n_sets, &s, err);
  if (rc)
    return rc;
  for (size_t i = 0; !rc && i < e->n_drive; i++) {
    const dm_exp_drive *dr = &e->drive[i];
    int h;
    rc = dm_sim_input(s, dr->param, &h, err);
    dm_sim_interp ip = dr->interp == DM_EXP_SMOOTH   ? DM_SIM_SMOOTH
                       : dr->interp == DM_EXP_SPLINE ? DM_SIM_SPLINE
                                                     : DM_SIM_LINEAR;
    /* smoothed with the noise dm_data_load found (or was given), so that
     * the model sees the reconstruction dm_data holds */
    if (!rc)
      rc = dm_sim_set_input(s, h, d->t, d->drive[i], d->n, ip,
                            d->drive_noise ? d->drive_noise[i] : 0, err);
    if (rc && dr->where)
      dm_error_prefix(err, "%s:%d:%d: drive '%s': ", dr->where->file,
                      dr->where->line, dr->where->col, dr->param);
  }
  if (!rc)
    rc = dm_sim_set_time(s, d->t[0], d->t[d->n - 1], dm_data_spacing(d), err);
  for (size_t c = 0; !rc && c < e->n_compare; c++) {
    int h;
    rc = dm_sim_output(s, e->compare[c].output, &h, err);
    if (rc && e->compare[c].where)
      dm_error_prefix(err, "%s:%d:%d: ", e->compare[c].where->file,
                      e->compare[c].where->line, e->compare[c].where->col);
    if (!rc && f == 0)
      x->out_h[c] = h;
  }
  for (size_t k = 0; !rc && k < x->n_targets; k++) {
    int h;
    rc = dm_sim_param(s, targets[k], &h, err);
    if (!rc && f == 0)
      x->target_h[k] = h;
  }
  if (rc) {
    dm_sim_close(s);
    return rc;
  }
  *out = s;
  return DM_OK;
}

int dm_simexp_open(const char *model, const dm_experiment *e,
                   const dm_data *data, size_t n_data, const char *const *sets,
                   size_t n_sets, const char *const *targets, size_t n_targets,
                   int copies, dm_simexp **out, dm_error *err) {
  *out = NULL;
  dm_simexp *x = calloc(1, sizeof *x);
  if (!x)
    return dm_error_set(err, DM_ENOMEM, "out of memory");
  x->e = e;
  x->data = data;
  x->n_data = n_data;
  x->n_targets = n_targets;
  x->pools = calloc(n_data + 1, sizeof *x->pools);
  x->target_h = calloc(n_targets + 1, sizeof *x->target_h);
  x->out_h = calloc(e->n_compare + 1, sizeof *x->out_h);
  int rc = x->pools && x->target_h && x->out_h
               ? DM_OK
               : dm_error_set(err, DM_ENOMEM, "out of memory");
  /* handles are the same in every copy: the same lookups in the same
   * order */
  for (size_t f = 0; !rc && f < n_data; f++) {
    dm_sim *s;
    rc = simexp_first(x, model, f, sets, n_sets, targets, &s, err);
    if (!rc)
      rc = dm_sim_pool_new(s, copies > 1 ? (size_t)copies : 1, &x->pools[f],
                           err);
  }
  if (rc) {
    dm_simexp_close(x);
    return rc;
  }
  *out = x;
  return DM_OK;
}

void dm_simexp_close(dm_simexp *x) {
  if (!x)
    return;
  for (size_t f = 0; x->pools && f < x->n_data; f++)
    dm_sim_pool_free(x->pools[f]);
  free(x->pools);
  free(x->target_h);
  free(x->out_h);
  free(x);
}

int dm_simexp_eval(dm_simexp *x, size_t f, const double *values,
                   dm_simexp_out *out, dm_error *err) {
  out->n_valid = 0;
  out->steps = 0;
  const dm_data *d = &x->data[f];
  dm_sim *s = dm_sim_pool_take(x->pools[f]);
  int rc = DM_OK;
  for (size_t k = 0; !rc && k < x->n_targets; k++)
    if (values && !isnan(values[k]))
      rc = dm_sim_set(s, x->target_h[k], values[k], err);
  dm_record r = {.n_probes = x->e->n_compare};
  size_t w = 1 + r.n_probes;
  if (!rc) {
    dm_sim_stats st = {0};
    rc = dm_sim_run(s, x->out_h, x->e->n_compare, dm_record_values, &r, &st,
                    err);
    out->steps = st.steps;
    out->n_valid = simexp_resample(r.rows, r.n, w, d, out->pred);
    if (!rc && out->n_valid < d->n)
      rc = dm_error_set(err, DM_EINTERNAL,
                        "the run ended at t = %g s before the data's last "
                        "time %g s",
                        r.n ? dm_record_row(&r, r.n - 1)[0] : d->t[0],
                        d->t[d->n - 1]);
  }
  dm_sim_pool_give(x->pools[f], s);
  dm_record_free(&r);
  return rc;
}

int dm_simexp_run(const char *model, const dm_experiment *e, const dm_data *d,
                  const char *const *sets, size_t n_sets, dm_simexp_out *out,
                  dm_error *err) {
  out->n_valid = 0;
  out->steps = 0;
  dm_simexp *x;
  int rc = dm_simexp_open(model, e, d, 1, sets, n_sets, NULL, 0, 1, &x, err);
  if (!rc)
    rc = dm_simexp_eval(x, 0, NULL, out, err);
  dm_simexp_close(x);
  return rc;
}

int dm_simexp_initial(const char *model, const dm_experiment *e,
                      const dm_data *d, const char *const *sets, size_t n_sets,
                      const char *node, double *value, dm_error *err) {
  dm_simexp *x;
  int rc = dm_simexp_open(model, e, d, 1, sets, n_sets, NULL, 0, 1, &x, err);
  if (rc)
    return rc;
  dm_sim *s = dm_sim_pool_at(x->pools[0], 0);
  int h;
  rc = dm_sim_output(s, node, &h, err);
  if (!rc)
    rc = dm_sim_start(s, d->t[0], err);
  if (!rc)
    rc = dm_sim_read(s, &h, 1, value, err);
  dm_simexp_close(x);
  return rc;
}

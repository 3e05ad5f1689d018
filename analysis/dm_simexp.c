#include "dm_simexp.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dm_builtin.h"
#include "dm_probe.h"
#include "dm_record.h"
#include "dm_solver.h"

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

/* A YAML double-quoted scalar of s. */
static void simexp_quote(char *buf, size_t len, const char *s) {
  size_t k = 0;
  if (k + 1 < len)
    buf[k++] = '"';
  for (; *s && k + 3 < len; s++) {
    if (*s == '"' || *s == '\\')
      buf[k++] = '\\';
    buf[k++] = *s;
  }
  if (k + 1 < len)
    buf[k++] = '"';
  buf[k] = '\0';
}

/* Linear interpolation of the recorded samples at the data's times; only
 * the data times the run reached are filled. */
static size_t simexp_resample(const dm_record *r, const dm_data *d,
                              double **pred) {
  size_t k = 0, filled = 0;
  if (!r->n)
    return 0;
  double t_first = dm_record_row(r, 0)[0];
  double t_last = dm_record_row(r, r->n - 1)[0];
  for (size_t i = 0; i < d->n; i++) {
    double t = d->t[i];
    /* the last output time may differ from the data's by rounding */
    if (t > t_last + 1e-9 * (fabs(t_last) + (t_last - t_first)))
      break;
    while (k + 2 < r->n && dm_record_row(r, k + 1)[0] <= t)
      k++;
    const double *a = dm_record_row(r, k);
    const double *b = r->n > 1 ? dm_record_row(r, k + 1) : a;
    double w = r->n > 1 ? (t - a[0]) / (b[0] - a[0]) : 0.0;
    w = w < 0 ? 0 : (w > 1 ? 1 : w);
    for (size_t c = 0; c < r->n_probes; c++)
      pred[c][i] = a[1 + c] + w * (b[1 + c] - a[1 + c]);
    filled = i + 1;
  }
  return filled;
}

/* The overrides of a run on data d: sets, then each drive as a csv input
 * of d's file, then the time span and output step of d. *all and *bufs
 * are allocated (free both); returns the count, 0 when out of memory. */
static size_t simexp_sets(const dm_experiment *e, const dm_data *d,
                          const char *const *sets, size_t n_sets,
                          const char ***all_out, char **bufs_out) {
  size_t n_all = n_sets + e->n_drive + 3;
  const char **all = calloc(n_all, sizeof *all);
  char *bufs = calloc(e->n_drive + 3, 8192);
  *all_out = all;
  *bufs_out = bufs;
  if (!all || !bufs)
    return 0;
  size_t k = 0;
  for (size_t i = 0; i < n_sets; i++)
    all[k++] = sets[i];
  char qf[4200], qc[600], qt[600];
  simexp_quote(qf, sizeof qf, d->path);
  simexp_quote(qt, sizeof qt, e->time_col);
  for (size_t i = 0; i < e->n_drive; i++) {
    char *b = bufs + 8192 * i;
    simexp_quote(qc, sizeof qc, e->drive[i].column);
    /* smoothed with the noise dm_data_load found (or was given), so that
     * the model sees the reconstruction dm_data holds */
    const dm_exp_drive *dr = &e->drive[i];
    if (dr->interp == DM_EXP_SMOOTH)
      snprintf(b, 8192,
               "%s={type: csv, file: %s, column: %s, time: %s, interp: "
               "smooth, noise: %.17g}",
               dr->param, qf, qc, qt, d->drive_noise ? d->drive_noise[i] : 0);
    else
      snprintf(b, 8192,
               "%s={type: csv, file: %s, column: %s, time: %s, "
               "interp: %s}",
               dr->param, qf, qc, qt,
               dr->interp == DM_EXP_SPLINE ? "spline" : "linear");
    all[k++] = b;
  }
  char *b = bufs + 8192 * e->n_drive;
  double t0 = d->t[0], t1 = d->t[d->n - 1];
  snprintf(b, 8192, "solver.t_start=%.17g", t0);
  snprintf(b + 8192, 8192, "solver.t_end=%.17g", t1);
  snprintf(b + 2 * 8192, 8192, "solver.dt_out=%.17g", dm_data_spacing(d));
  all[k++] = b;
  all[k++] = b + 8192;
  all[k++] = b + 2 * 8192;
  return k;
}

int dm_simexp_run(const char *model, const dm_experiment *e, const dm_data *d,
                  const char *const *sets, size_t n_sets, dm_simexp_out *out,
                  dm_error *err) {
  out->n_valid = 0;
  out->steps = 0;
  const char **all;
  char *bufs;
  size_t k = simexp_sets(e, d, sets, n_sets, &all, &bufs);
  dm_probe *pr = calloc(e->n_compare, sizeof *pr);
  if (!k || !pr) {
    free(all);
    free(bufs);
    free(pr);
    return dm_error_set(err, DM_ENOMEM, "out of memory");
  }
  double t0 = d->t[0], t1 = d->t[d->n - 1];
  dm_registry *reg;
  dm_model *m;
  dm_netlist *net;
  dm_record r = {.probes = pr, .n_probes = e->n_compare};
  int rc = dm_simexp_load(model, all, k, &reg, &m, &net, err);
  for (size_t c = 0; !rc && c < e->n_compare; c++)
    rc = dm_probe_resolve(net, e->compare[c].output, e->compare[c].where,
                          &pr[c], err);
  if (!rc) {
    r.net = net;
    dm_solver_stats st = {0};
    rc = dm_solver_run(net, &m->opts, dm_record_sample, &r, &st, err);
    out->steps = st.steps;
    out->n_valid = simexp_resample(&r, d, out->pred);
    if (!rc && out->n_valid < d->n)
      rc = dm_error_set(err, DM_EINTERNAL,
                        "the run ended at t = %g s before the data's last "
                        "time %g s",
                        r.n ? dm_record_row(&r, r.n - 1)[0] : t0, t1);
  }
  dm_simexp_unload(reg, m, net);
  dm_record_free(&r);
  free(all);
  free(bufs);
  free(pr);
  return rc;
}

int dm_simexp_initial(const char *model, const dm_experiment *e,
                      const dm_data *d, const char *const *sets, size_t n_sets,
                      const char *node, double *value, dm_error *err) {
  const char **all;
  char *bufs;
  size_t k = simexp_sets(e, d, sets, n_sets, &all, &bufs);
  if (!k) {
    free(all);
    free(bufs);
    return dm_error_set(err, DM_ENOMEM, "out of memory");
  }
  dm_registry *reg;
  dm_model *m;
  dm_netlist *net;
  int rc = dm_simexp_load(model, all, k, &reg, &m, &net, err);
  double *y = NULL, *yp = NULL;
  if (!rc) {
    y = calloc(net->n, sizeof *y);
    yp = calloc(net->n, sizeof *yp);
    if (!y || !yp)
      rc = dm_error_set(err, DM_ENOMEM, "out of memory");
  }
  if (!rc)
    rc = dm_solver_initial(net, &m->opts, y, yp, err);
  if (!rc) {
    rc = dm_error_set(err, DM_EINTERNAL, "no node '%s'", node);
    for (size_t i = 0; i < net->n_nodes; i++)
      if (strcmp(net->nodes[i].name, node) == 0) {
        *value = y[i];
        dm_error_clear(err);
        rc = DM_OK;
      }
  }
  free(y);
  free(yp);
  dm_simexp_unload(reg, m, net);
  free(all);
  free(bufs);
  return rc;
}

#include "dm_measured.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "dm_signal.h"
#include "dm_smooth.h"

/* The names a dyno or flow-stand export gives its columns (after the unit
 * is cut off: "Position (in)" is "Position"). */
static const char *const meas_time_names[] = {"time", "t", NULL};
static const char *const meas_names[2][2][6] = {
    {{"x", "position", "displacement", "stroke", "dyno.x", NULL},
     {"F", "force", "load", "dyno.F", NULL, NULL}},
    {{"Q", "flow", "pump.Q", NULL, NULL, NULL},
     {"dp", "pressure", "valve.dp", NULL, NULL, NULL}}};
static const char *const meas_rate_names[] = {"v", "velocity", NULL};
static const char *const meas_units[2][2] = {{"m", "N"}, {"m^3/s", "Pa"}};
static const char *const meas_roles[2][2] = {{"displacement", "force"},
                                             {"flow", "pressure drop"}};

/* The first column named one of names (any case); -1 if none. */
static long meas_find(const dm_csv *c, const char *const *names) {
  for (size_t k = 0; names[k]; k++)
    for (size_t j = 0; j < c->n_cols; j++)
      if (strcasecmp(c->names[j], names[k]) == 0)
        return (long)j;
  return -1;
}

/* The column `want`, or the first of names: else an error naming the role,
 * the names tried and the file's columns. */
static int meas_column(const dm_csv *c, const char *want,
                       const char *const *names, const char *role, size_t *col,
                       dm_error *err) {
  if (want)
    return dm_csv_find(c, want, col, err);
  long j = meas_find(c, names);
  if (j >= 0) {
    *col = (size_t)j;
    return DM_OK;
  }
  char tried[256];
  size_t used = 0;
  tried[0] = '\0';
  for (size_t k = 0; names[k] && used < sizeof tried; k++)
    used += (size_t)snprintf(tried + used, sizeof tried - used, "%s'%s'",
                             k ? ", " : "", names[k]);
  char list[512];
  used = 0;
  list[0] = '\0';
  for (size_t j = 0; j < c->n_cols && used < sizeof list; j++) {
    int shown = 1; /* a name a message can quote: printable ASCII */
    for (const char *p = c->names[j]; *p; p++)
      shown &= *p >= 0x20 && *p < 0x7f;
    used +=
        (size_t)snprintf(list + used, sizeof list - used, "%s%s", j ? ", " : "",
                         shown ? c->names[j] : "(not shown)");
  }
  return dm_error_set(err, DM_EINPUT,
                      "%s: no %s column (named %s, any case); columns are: %s",
                      c->path, role, tried, list);
}

int dm_measured_time_col(const dm_csv *c, const char *want, size_t *col,
                         dm_error *err) {
  return meas_column(c, want, meas_time_names, "time", col, err);
}

/* The rate of the natural cubic spline of values g and second derivatives
 * m2 at the samples t (n >= 2). */
static void meas_spline_rate(const double *t, const double *g, const double *m2,
                             size_t n, double *out) {
  for (size_t i = 0; i + 1 < n; i++) {
    double h = t[i + 1] - t[i];
    out[i] = (g[i + 1] - g[i]) / h - h * (2.0 * m2[i] + m2[i + 1]) / 6.0;
  }
  double h = t[n - 1] - t[n - 2];
  out[n - 1] =
      (g[n - 1] - g[n - 2]) / h + h * (m2[n - 2] + 2.0 * m2[n - 1]) / 6.0;
}

int dm_measured_load(const char *path, dm_meas_kind kind, const char *a_col,
                     const char *b_col, dm_measured *out, dm_error *err) {
  memset(out, 0, sizeof *out);
  dm_csv c;
  int rc = dm_csv_read(path, &c, err);
  if (rc)
    return rc;
  size_t ct = 0, ca = 0, cb = 0;
  const char *want[2] = {a_col, b_col};
  size_t *cols[2] = {&ca, &cb};
  rc = dm_measured_time_col(&c, NULL, &ct, err);
  for (int k = 0; k < 2 && !rc; k++)
    rc = meas_column(&c, want[k], meas_names[kind][k], meas_roles[kind][k],
                     cols[k], err);
  if (!rc && c.n_rows < 4)
    rc = dm_error_set(err, DM_EINPUT, "%s: %zu data rows, at least 4 needed",
                      path, c.n_rows);
  if (!rc)
    rc = dm_csv_check_increasing(&c, ct, err);
  size_t n = c.n_rows;
  if (!rc) {
    out->path = strdup(path);
    out->t = malloc(n * sizeof *out->t);
    out->a = malloc(n * sizeof *out->a);
    out->b = malloc(n * sizeof *out->b);
    if (kind == DM_MEAS_DYNO)
      out->rate = malloc(n * sizeof *out->rate);
    if (!out->path || !out->t || !out->a || !out->b ||
        (kind == DM_MEAS_DYNO && !out->rate))
      rc = dm_error_set(err, DM_ENOMEM, "out of memory");
  }
  out->n = n;
  if (!rc)
    rc = dm_csv_column_si(&c, ct, "s", out->t, err);
  if (!rc)
    rc = dm_csv_column_si(&c, ca, meas_units[kind][0], out->a, err);
  if (!rc)
    rc = dm_csv_column_si(&c, cb, meas_units[kind][1], out->b, err);
  if (!rc) {
    snprintf(out->col_t, sizeof out->col_t, "%s", c.names[ct]);
    snprintf(out->col_a, sizeof out->col_a, "%s", c.names[ca]);
    snprintf(out->col_b, sizeof out->col_b, "%s", c.names[cb]);
  }
  if (!rc && kind == DM_MEAS_DYNO) {
    long cv = meas_find(&c, meas_rate_names);
    if (cv >= 0) {
      rc = dm_csv_column_si(&c, (size_t)cv, "m/s", out->rate, err);
      snprintf(out->col_rate, sizeof out->col_rate, "%s", c.names[cv]);
    } else {
      /* the velocity of the smoothed stroke: the noise is not
       * differentiated */
      double *g = malloc(n * sizeof *g), *m2 = malloc(n * sizeof *m2);
      if (!g || !m2)
        rc = dm_error_set(err, DM_ENOMEM, "out of memory");
      else
        rc = dm_smooth_spline(out->t, out->a, n, dm_smooth_noise(out->a, n), g,
                              m2, NULL, err);
      if (!rc)
        meas_spline_rate(out->t, g, m2, n, out->rate);
      else
        dm_error_prefix(err, "%s: column '%s': ", path, c.names[ca]);
      free(g);
      free(m2);
    }
  }
  dm_csv_free(&c);
  if (rc)
    dm_measured_free(out);
  return rc;
}

void dm_measured_free(dm_measured *m) {
  if (!m)
    return;
  free(m->path);
  free(m->t);
  free(m->a);
  free(m->b);
  free(m->rate);
  memset(m, 0, sizeof *m);
}

int dm_measured_drive(dm_sim *s, const char *input, const char *path,
                      const char *column, dm_sim_interp interp, dm_error *err) {
  int h;
  int rc = dm_sim_input(s, input, &h, err);
  if (rc)
    return rc;
  dm_csv c;
  if ((rc = dm_csv_read(path, &c, err)))
    return rc;
  size_t ct = 0, cv = 0;
  double *t = NULL, *v = NULL;
  if ((rc = dm_measured_time_col(&c, NULL, &ct, err)) ||
      (rc = dm_csv_find(&c, column, &cv, err)) ||
      (rc = dm_csv_check_increasing(&c, ct, err)))
    goto done;
  t = malloc(c.n_rows * sizeof *t);
  v = malloc(c.n_rows * sizeof *v);
  if (!t || !v) {
    rc = dm_error_set(err, DM_ENOMEM, "out of memory");
    goto done;
  }
  if ((rc = dm_csv_column_si(&c, ct, "s", t, err)) ||
      (rc = dm_csv_column_si(&c, cv, dm_sim_input_unit(s, h), v, err)))
    goto done;
  double t0, t1;
  dm_sim_get_time(s, &t0, &t1, NULL);
  if ((rc = dm_signal_check_span(path, column, t[0], t[c.n_rows - 1], t0, t1,
                                 err)))
    goto done;
  rc = dm_sim_set_input(s, h, t, v, c.n_rows, interp, 0.0, err);
done:
  free(t);
  free(v);
  dm_csv_free(&c);
  return rc;
}

double dm_measured_curve_at(const double *v, const double *f, size_t n,
                            double at) {
  /* within 1e-6 of the span beyond an end is at the end: a velocity
   * asked for and the one a run reached differ by rounding */
  double vlo = HUGE_VAL, vhi = -HUGE_VAL;
  for (size_t i = 0; i < n; i++)
    if (isfinite(v[i]) && isfinite(f[i])) {
      vlo = fmin(vlo, v[i]);
      vhi = fmax(vhi, v[i]);
    }
  if (!(vlo <= vhi))
    return NAN;
  double tol = 1e-6 * fmax(vhi - vlo, fmax(fabs(vlo), fabs(vhi)));
  if (at < vlo - tol || at > vhi + tol)
    return NAN;
  at = fmin(fmax(at, vlo), vhi);
  /* the nearest abscissa at or below and at or above */
  long lo = -1, hi = -1;
  for (size_t i = 0; i < n; i++) {
    if (!isfinite(v[i]) || !isfinite(f[i]))
      continue;
    if (v[i] <= at && (lo < 0 || v[i] > v[lo]))
      lo = (long)i;
    if (v[i] >= at && (hi < 0 || v[i] < v[hi]))
      hi = (long)i;
  }
  if (v[hi] == v[lo])
    return f[lo];
  return f[lo] + (at - v[lo]) / (v[hi] - v[lo]) * (f[hi] - f[lo]);
}

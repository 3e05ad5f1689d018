#include "dm_hyst.h"

#include <math.h>

/* p on the branch k0 -> k1 (either direction) at flow q: the first segment
 * from k0 that brackets q, linearly; NAN if none. */
static double hyst_at(const double *q, const double *p, size_t k0, size_t k1,
                      double x) {
  int step = k1 > k0 ? 1 : -1;
  for (size_t k = k0; k != k1; k += (size_t)(ptrdiff_t)step) {
    size_t j = k + (size_t)(ptrdiff_t)step;
    double qa = q[k], qb = q[j];
    if ((x - qa) * (x - qb) <= 0 && qa != qb)
      return p[k] + (p[j] - p[k]) * (x - qa) / (qb - qa);
  }
  return NAN;
}

int dm_hyst_width(const double *q, const double *p, size_t n,
                  const dm_hyst_opts *opts, dm_hyst *out, dm_error *err) {
  dm_hyst_opts o = opts ? *opts : DM_HYST_DEFAULTS;
  if (n < 3)
    return dm_error_set(err, DM_EINPUT,
                        "hysteresis: %zu samples, at least 3 needed", n);
  if (!(o.lo > 0 && o.lo < o.hi && o.hi <= 1) || o.n_grid < 2)
    return dm_error_set(err, DM_EINPUT,
                        "hysteresis: flow window %g..%g (%d flows) is not "
                        "within 0 < lo < hi <= 1 with 2 or more flows",
                        o.lo, o.hi, o.n_grid);
  dm_hyst h = {.p_max = -HUGE_VAL, .gap = -HUGE_VAL, .gap_min = HUGE_VAL};
  for (size_t k = 0; k < n; k++) {
    if (!isfinite(q[k]) || !isfinite(p[k]))
      return dm_error_set(err, DM_EINPUT,
                          "hysteresis: sample %zu is not finite (q %g, p %g)",
                          k + 1, q[k], p[k]);
    if (q[k] > q[h.i_top])
      h.i_top = k;
    h.p_max = fmax(h.p_max, p[k]);
  }
  h.q_max = q[h.i_top];
  if (!(h.q_max > 0) || !(h.p_max > 0))
    return dm_error_set(err, DM_EINPUT,
                        "hysteresis: peak flow %g and peak pressure %g must "
                        "be positive",
                        h.q_max, h.p_max);
  for (int i = 0; i < o.n_grid; i++) {
    double x = h.q_max * (o.lo + (o.hi - o.lo) * i / (o.n_grid - 1));
    double up = hyst_at(q, p, 0, h.i_top, x);
    double down = hyst_at(q, p, n - 1, h.i_top, x);
    if (isnan(up) || isnan(down))
      continue;
    h.n_used++;
    if (up - down > h.gap) {
      h.gap = up - down;
      h.q_at = x;
    }
    h.gap_min = fmin(h.gap_min, up - down);
  }
  if (!h.n_used)
    return dm_error_set(err, DM_EINPUT,
                        "hysteresis: no flow in %g..%g of the peak is on "
                        "both the rising and the falling branch",
                        o.lo, o.hi);
  h.H = 100.0 * h.gap / h.p_max;
  /* closed polygon (the last sample joins the first): trapezoids of p dq */
  for (size_t k = 0; k < n; k++) {
    size_t j = (k + 1) % n;
    h.area += 0.5 * (p[k] + p[j]) * (q[j] - q[k]);
  }
  *out = h;
  return DM_OK;
}

double dm_hyst_first_crossing(const double *x, const double *y, size_t n,
                              double level) {
  for (size_t k = 0; k < n; k++) {
    if (y[k] < level)
      continue;
    if (k == 0)
      return x[0];
    double t = (level - y[k - 1]) / (y[k] - y[k - 1]);
    return x[k - 1] + t * (x[k] - x[k - 1]);
  }
  return NAN;
}

double dm_hyst_knee(const double *q, const double *p, size_t n) {
  if (n < 3)
    return NAN;
  double q0 = q[0], q1 = q[0], p0 = p[0], p1 = p[0];
  for (size_t k = 1; k < n; k++) {
    q0 = fmin(q0, q[k]);
    q1 = fmax(q1, q[k]);
    p0 = fmin(p0, p[k]);
    p1 = fmax(p1, p[k]);
  }
  if (!(q1 > q0) || !(p1 > p0))
    return NAN;
  size_t best = 0;
  double d = -HUGE_VAL;
  for (size_t k = 0; k < n; k++) {
    double e = (p[k] - p0) / (p1 - p0) - (q[k] - q0) / (q1 - q0);
    if (e > d) {
      d = e;
      best = k;
    }
  }
  return p[best];
}

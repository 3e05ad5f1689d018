#include "dm_signature.h"

#include <math.h>
#include <stdlib.h>

double dm_sig_hysteresis(const double *x, const double *y, size_t n,
                         size_t n_bins) {
  if (n < 3 || n_bins < 2)
    return NAN;
  double lo[2] = {HUGE_VAL, HUGE_VAL}, hi[2] = {-HUGE_VAL, -HUGE_VAL};
  double ymax = 0;
  for (size_t i = 0; i + 1 < n; i++) {
    int up = x[i + 1] > x[i];
    if (x[i + 1] == x[i])
      continue;
    double xm = 0.5 * (x[i] + x[i + 1]);
    lo[up] = fmin(lo[up], xm);
    hi[up] = fmax(hi[up], xm);
  }
  for (size_t i = 0; i < n; i++)
    ymax = fmax(ymax, fabs(y[i]));
  double a = fmax(lo[0], lo[1]), b = fmin(hi[0], hi[1]);
  if (!(b > a) || !(ymax > 0))
    return NAN;
  double *sum = calloc(2 * n_bins, sizeof *sum);
  double *cnt = calloc(2 * n_bins, sizeof *cnt);
  double H = NAN;
  if (sum && cnt) {
    for (size_t i = 0; i + 1 < n; i++) {
      if (x[i + 1] == x[i])
        continue;
      int up = x[i + 1] > x[i];
      double xm = 0.5 * (x[i] + x[i + 1]);
      if (xm < a || xm > b)
        continue;
      size_t k = (size_t)((xm - a) / (b - a) * (double)n_bins);
      if (k >= n_bins)
        k = n_bins - 1;
      sum[2 * k + up] += 0.5 * (y[i] + y[i + 1]);
      cnt[2 * k + up] += 1;
    }
    double best = -HUGE_VAL;
    for (size_t k = 0; k < n_bins; k++)
      if (cnt[2 * k] > 0 && cnt[2 * k + 1] > 0) {
        double d = sum[2 * k + 1] / cnt[2 * k + 1] - sum[2 * k] / cnt[2 * k];
        if (fabs(d) > fabs(best) || best == -HUGE_VAL)
          best = d;
      }
    if (best != -HUGE_VAL)
      H = best / ymax * 100.0;
  }
  free(sum);
  free(cnt);
  return H;
}

double dm_sig_loop_area(const double *x, const double *y, size_t n) {
  double a = 0;
  for (size_t i = 0; i + 1 < n; i++)
    a += 0.5 * (y[i] + y[i + 1]) * (x[i + 1] - x[i]);
  return a;
}

double dm_sig_slope(const double *t, const double *v, size_t n) {
  double st = 0, sv = 0, stt = 0, stv = 0;
  for (size_t i = 0; i < n; i++) {
    st += t[i];
    sv += v[i];
    stt += t[i] * t[i];
    stv += t[i] * v[i];
  }
  double dn = (double)n, den = dn * stt - st * st;
  return den > 0 ? (dn * stv - st * sv) / den : 0.0;
}

#include "dm_signature.h"

#include <math.h>
#include <stdlib.h>

/* Per bin and branch: the least-squares line through its segment
 * midpoints, evaluated at the bin's centre (a plain mean would move with
 * where the samples fall in the bin). */
typedef struct sig_bin {
  double n, sx, sy, sxx, sxy;
} sig_bin;

static double sig_bin_at(const sig_bin *b, double xc) {
  double den = b->n * b->sxx - b->sx * b->sx;
  double my = b->sy / b->n;
  if (b->n < 2 || !(den > 1e-12 * b->n * b->sxx))
    return my;
  double slope = (b->n * b->sxy - b->sx * b->sy) / den;
  return my + slope * (xc - b->sx / b->n);
}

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
  sig_bin *bins = calloc(2 * n_bins, sizeof *bins);
  if (!bins)
    return NAN;
  for (size_t i = 0; i + 1 < n; i++) {
    if (x[i + 1] == x[i])
      continue;
    int up = x[i + 1] > x[i];
    double xm = 0.5 * (x[i] + x[i + 1]), ym = 0.5 * (y[i] + y[i + 1]);
    if (xm < a || xm > b)
      continue;
    size_t k = (size_t)((xm - a) / (b - a) * (double)n_bins);
    sig_bin *g = &bins[2 * (k < n_bins ? k : n_bins - 1) + (size_t)up];
    g->n += 1;
    g->sx += xm;
    g->sy += ym;
    g->sxx += xm * xm;
    g->sxy += xm * ym;
  }
  double best = NAN;
  for (size_t k = 0; k < n_bins; k++)
    if (bins[2 * k].n > 0 && bins[2 * k + 1].n > 0) {
      double xc = a + (b - a) * ((double)k + 0.5) / (double)n_bins;
      double d =
          sig_bin_at(&bins[2 * k + 1], xc) - sig_bin_at(&bins[2 * k], xc);
      if (isnan(best) || fabs(d) > fabs(best))
        best = d;
    }
  free(bins);
  return best / ymax * 100.0;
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

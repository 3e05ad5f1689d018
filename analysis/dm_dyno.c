#include "dm_dyno.h"

#include <math.h>
#include <string.h>

int dm_dyno_cycle_eval(const double *rows, size_t n, size_t stride, size_t ix,
                       size_t iv, size_t iF, double half_window,
                       dm_dyno_cycle *out) {
  *out = (dm_dyno_cycle){.f_max = NAN,
                         .f_min = NAN,
                         .v_max = NAN,
                         .v_min = NAN,
                         .f_at_vmax = NAN,
                         .f_at_vmin = NAN,
                         .f_static = NAN};
  if (!n)
    return -1;
  double xlo = HUGE_VAL, xhi = -HUGE_VAL;
  size_t imax = 0, imin = 0;
  for (size_t i = 0; i < n; i++) {
    const double *r = rows + i * stride;
    xlo = fmin(xlo, r[ix]);
    xhi = fmax(xhi, r[ix]);
    if (r[iv] > rows[imax * stride + iv])
      imax = i;
    if (r[iv] < rows[imin * stride + iv])
      imin = i;
  }
  out->v_max = rows[imax * stride + iv];
  out->v_min = rows[imin * stride + iv];
  out->f_at_vmax = rows[imax * stride + iF];
  out->f_at_vmin = rows[imin * stride + iF];
  double xmid = 0.5 * (xlo + xhi), fmx = -HUGE_VAL, fmn = HUGE_VAL;
  size_t inear = 0; /* the sample nearest mid-stroke */
  /* zero crossings of v: at the top (falling) and the bottom (rising) */
  double sum[2] = {0, 0};
  size_t cnt[2] = {0, 0};
  for (size_t i = 0; i < n; i++) {
    const double *r = rows + i * stride;
    if (fabs(r[ix] - xmid) < fabs(rows[inear * stride + ix] - xmid))
      inear = i;
    if (fabs(r[ix] - xmid) <= half_window) {
      fmx = fmax(fmx, r[iF]);
      fmn = fmin(fmn, r[iF]);
      out->n_window++;
    }
    if (i + 1 == n)
      break;
    const double *q = r + stride;
    /* the window's edges, x_mid +- half_window, crossed between the two
     * samples: the force there, interpolated */
    for (int e = -1; e <= 1 && isfinite(half_window); e += 2) {
      double xe = xmid + e * half_window, dx = q[ix] - r[ix];
      if (dx != 0 && (r[ix] - xe) * (q[ix] - xe) < 0) {
        double fe = r[iF] + (xe - r[ix]) / dx * (q[iF] - r[iF]);
        fmx = fmax(fmx, fe);
        fmn = fmin(fmn, fe);
      }
    }
    int down = r[iv] > 0 && q[iv] <= 0, up = r[iv] < 0 && q[iv] >= 0;
    if (down || up) {
      double s = r[iv] / (r[iv] - q[iv]);
      sum[up] += r[iF] + s * (q[iF] - r[iF]);
      cnt[up]++;
    }
  }
  if (!out->n_window && !(fmx >= fmn)) /* a window inside one sample step */
    fmx = fmn = rows[inear * stride + iF];
  out->f_max = fmx;
  out->f_min = fmn;
  if (cnt[0] && cnt[1])
    out->f_static = 0.5 * (sum[0] / (double)cnt[0] + sum[1] / (double)cnt[1]);
  else if (cnt[0] || cnt[1])
    out->f_static = (sum[0] + sum[1]) / (double)(cnt[0] + cnt[1]);
  return 0;
}

double dm_dyno_min_pressure(const double *rows, size_t n, size_t stride,
                            const size_t *cols, size_t n_cols,
                            const double *threshold, size_t *which,
                            int *below) {
  double pmin = NAN;
  *which = 0;
  *below = 0;
  for (size_t k = 0; k < n_cols; k++) {
    double m = HUGE_VAL;
    for (size_t i = 0; i < n; i++)
      m = fmin(m, rows[i * stride + cols[k]]);
    if (!n)
      continue;
    if (threshold && m < threshold[k])
      *below = 1;
    if (isnan(pmin) || m < pmin) {
      pmin = m;
      *which = k;
    }
  }
  return pmin;
}

static const struct {
  const char *name, *list;
} presets[] = {
    /* the thesis' dyno stencil (the default of damper sweep) */
    {"thesis", "20,50,75,100,150,200,250,300 mm/s"},
    /* four velocities, each twice the one before (pi/24 m/s up) */
    {"octave", "0.131,0.262,0.524,1.047 m/s"},
    /* low, mid and high speed */
    {"3step", "0.1,0.3,0.6 m/s"},
};

const char *dm_dyno_preset(const char *name) {
  for (size_t i = 0; i < sizeof presets / sizeof presets[0]; i++)
    if (strcmp(name, presets[i].name) == 0)
      return presets[i].list;
  return NULL;
}

const char *dm_dyno_preset_names(void) { return "thesis, octave, 3step"; }

/* Stepped-sine frequency response: one run per frequency on a prepared
 * simulation, the first harmonics by Fourier integrals over whole
 * periods. Never prints. */
#include "dm_frf.h"

#include <math.h>
#include <stdlib.h>

int dm_frf_harmonic(const double *t, const double *y, size_t n, size_t stride,
                    double w, double t0, double t1, double *c, double *s) {
  /* a sample counts if it lies in [t0, t1] within a millionth of a
   * period (the output times are sums of steps) */
  const double tol = 1e-6 * (2 * M_PI / w);
  double ic = 0, is = 0, span = 0, tp = 0, yc = 0, ys = 0;
  size_t m = 0;
  for (size_t i = 0; i < n; i++) {
    double ti = t[i], yi = y[i * stride];
    if (ti < t0 - tol || ti > t1 + tol)
      continue;
    double ci = yi * cos(w * ti), si = yi * sin(w * ti);
    if (m) {
      double h = ti - tp;
      ic += 0.5 * h * (ci + yc);
      is += 0.5 * h * (si + ys);
      span += h;
    }
    tp = ti;
    yc = ci;
    ys = si;
    m++;
  }
  if (m < 8 || !(span > 0))
    return -1;
  *c = 2.0 * ic / span;
  *s = 2.0 * is / span;
  return 0;
}

typedef struct frf_rec {
  double *t, *y; /* y: the force */
  size_t n, cap;
} frf_rec;

static int frf_keep(void *user, double t, const double *v, dm_error *err) {
  frf_rec *r = user;
  if (r->n == r->cap) {
    size_t cap = r->cap ? 2 * r->cap : 1024;
    double *nt = realloc(r->t, cap * sizeof *nt);
    if (nt)
      r->t = nt;
    double *ny = nt ? realloc(r->y, cap * sizeof *ny) : NULL;
    if (!ny)
      return dm_error_set(err, DM_ENOMEM, "frf: out of memory");
    r->y = ny;
    r->cap = cap;
  }
  r->t[r->n] = t;
  r->y[r->n++] = v[0];
  return 0;
}

int dm_frf_run(dm_sim *s, int h_drive, int h_force, double f,
               const dm_frf_opts *o, dm_frf_point *out, dm_error *err) {
  if (!(f > 0 && isfinite(f)) || !(o->amplitude > 0) || o->cycles < 2 ||
      o->eval_cycles < 1 || o->eval_cycles >= o->cycles || o->samples < 16)
    return dm_error_set(err, DM_EINPUT,
                        "frf: frequency %g Hz, amplitude %g, %d cycles of "
                        "which %d evaluated, %d samples a cycle: out of range",
                        f, o->amplitude, o->cycles, o->eval_cycles, o->samples);
  const double T = 1.0 / f, w = 2 * M_PI * f;
  int rc = dm_sim_set_input_sine(s, h_drive, o->amplitude, f, 0.0, 0.0, err);
  if (!rc)
    rc = dm_sim_set_time(s, 0.0, o->cycles * T, T / o->samples, err);
  frf_rec r = {0};
  dm_sim_stats st = {0};
  if (!rc)
    rc = dm_sim_run(s, &h_force, 1, frf_keep, &r, &st, err);
  double t1 = o->cycles * T, t0 = t1 - o->eval_cycles * T, c, sn;
  if (!rc && dm_frf_harmonic(r.t, r.y, r.n, 1, w, t0, t1, &c, &sn))
    rc = dm_error_set(err, DM_EINTERNAL,
                      "frf: %g Hz: fewer than 8 samples in the cycles "
                      "evaluated",
                      f);
  if (!rc) {
    /* x = A sin(w t): X^ = -i A; F = c cos + s sin: F^ = c - i s;
     * K* = F^ / X^ = (s + i c) / A */
    double mean = 0, span = 0;
    for (size_t i = 1; i < r.n; i++)
      if (r.t[i - 1] >= t0 - 1e-6 * T) {
        double h = r.t[i] - r.t[i - 1];
        mean += 0.5 * h * (r.y[i] + r.y[i - 1]);
        span += h;
      }
    out->f = f;
    out->k_re = sn / o->amplitude;
    out->k_im = c / o->amplitude;
    out->k_mag = hypot(out->k_re, out->k_im);
    out->loss_angle = atan2(out->k_im, out->k_re);
    out->f_amp = hypot(c, sn);
    out->f_mean = span > 0 ? mean / span : NAN;
    out->steps = st.steps;
  }
  free(r.t);
  free(r.y);
  return rc;
}

int dm_frf_frequencies(double f0, double f1, size_t n, double *out,
                       dm_error *err) {
  if (!(f0 > 0 && f0 <= f1 && isfinite(f1)) || n == 0)
    return dm_error_set(err, DM_EINPUT,
                        "frequencies %g..%g Hz: need 0 < f0 <= f1 and at "
                        "least one point",
                        f0, f1);
  for (size_t k = 0; k < n; k++)
    out[k] = n == 1 ? f0 : f0 * pow(f1 / f0, (double)k / (double)(n - 1));
  if (n > 1)
    out[n - 1] = f1;
  return 0;
}

#include "dm_smooth.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* The search is over p = alpha / hbar^3 (hbar the mean spacing), in which
 * the spline's cut-off is f_c = 1 / (2 pi hbar p^(1/4)): p = 1e-9 is far
 * above the Nyquist frequency (interpolation), p = 1e12 a cut-off at 1e-3
 * of the sampling rate, where the banded system is still well conditioned
 * (its condition number grows as 48 p). */
#define SMOOTH_P_MIN 1e-9
#define SMOOTH_P_MAX 1e12
#define SMOOTH_MAX_EVALS 80
/* Orders of differences whose noise estimates agree within this factor
 * see the same noise. */
#define SMOOTH_NOISE_MARGIN 1.1

/* The pentadiagonal system R + alpha Q^T Q for the n - 2 interior second
 * derivatives (Green & Silverman 1994, ch. 2): R holds the penalty's
 * Gram matrix, Q the second divided differences. */
typedef struct smooth_sys {
  size_t n, m; /* samples, interior unknowns m = n - 2 */
  const double *y;
  double *h;               /* n - 1 spacings */
  double *rd, *re;         /* R: diagonal, first off-diagonal */
  double *qd, *qe, *qf;    /* Q^T Q: diagonal, first, second off-diagonal */
  double *qty;             /* Q^T y */
  double *D, *l1, *l2, *x; /* LDL^T factors and the solution gamma */
} smooth_sys;

static void smooth_free(smooth_sys *s) {
  free(s->h);
  free(s->rd);
  free(s->re);
  free(s->qd);
  free(s->qe);
  free(s->qf);
  free(s->qty);
  free(s->D);
  free(s->l1);
  free(s->l2);
  free(s->x);
}

static int smooth_setup(smooth_sys *s, const double *y, size_t n) {
  memset(s, 0, sizeof *s);
  s->n = n;
  s->m = n - 2;
  s->y = y;
  size_t m = s->m;
  s->h = malloc((n - 1) * sizeof *s->h);
  s->rd = calloc(m, sizeof *s->rd);
  s->re = calloc(m, sizeof *s->re);
  s->qd = calloc(m, sizeof *s->qd);
  s->qe = calloc(m, sizeof *s->qe);
  s->qf = calloc(m, sizeof *s->qf);
  s->qty = calloc(m, sizeof *s->qty);
  s->D = calloc(m, sizeof *s->D);
  s->l1 = calloc(m, sizeof *s->l1);
  s->l2 = calloc(m, sizeof *s->l2);
  s->x = calloc(m, sizeof *s->x);
  if (!s->h || !s->rd || !s->re || !s->qd || !s->qe || !s->qf || !s->qty ||
      !s->D || !s->l1 || !s->l2 || !s->x)
    return DM_ENOMEM;
  return DM_OK;
}

/* The spacings and the bands, from the (normalized) times and values. */
static void smooth_setup_h(smooth_sys *s, const double *t) {
  size_t n = s->n, m = s->m;
  const double *y = s->y;
  for (size_t i = 0; i + 1 < n; i++)
    s->h[i] = t[i + 1] - t[i];
  /* interior unknown j is the knot i = j + 1 */
  for (size_t j = 0; j < m; j++) {
    double h0 = s->h[j], h1 = s->h[j + 1];
    double a = 1.0 / h0, b = 1.0 / h1;
    s->rd[j] = (h0 + h1) / 3.0;
    s->qd[j] = a * a + (a + b) * (a + b) + b * b;
    s->qty[j] = (y[j + 2] - y[j + 1]) * b - (y[j + 1] - y[j]) * a;
    if (j + 1 < m) {
      double c = 1.0 / s->h[j + 2];
      s->re[j] = h1 / 6.0;
      s->qe[j] = -(a + b) * b - (b + c) * b;
    }
    if (j + 2 < m)
      s->qf[j] = b / s->h[j + 2];
  }
}

/* (Q gamma)_i, with gamma (s->x, the interior curvatures) zero at both
 * ends. */
static double smooth_qg(const smooth_sys *s, size_t i) {
  const double *x = s->x;
  size_t n = s->n;
  double qg = 0.0;
  if (i >= 2)
    qg += x[i - 2] / s->h[i - 1];
  if (i >= 1 && i + 1 < n)
    qg -= x[i - 1] * (1.0 / s->h[i - 1] + 1.0 / s->h[i]);
  if (i + 2 < n)
    qg += x[i] / s->h[i];
  return qg;
}

/* Solves (R + alpha Q^T Q) gamma = Q^T y; returns the RMS of
 * y - g = alpha Q gamma, or -1 if the factorization broke down. */
static double smooth_solve(smooth_sys *s, double alpha) {
  size_t m = s->m, n = s->n;
  double *D = s->D, *l1 = s->l1, *l2 = s->l2, *x = s->x;
  for (size_t j = 0; j < m; j++) {
    double d = s->rd[j] + alpha * s->qd[j];
    if (j >= 1)
      d -= l1[j - 1] * l1[j - 1] * D[j - 1];
    if (j >= 2)
      d -= l2[j - 2] * l2[j - 2] * D[j - 2];
    if (!(d > 0))
      return -1.0;
    D[j] = d;
    double e = j + 1 < m ? s->re[j] + alpha * s->qe[j] : 0.0;
    if (j >= 1)
      e -= l2[j - 1] * l1[j - 1] * D[j - 1];
    l1[j] = e / d;
    l2[j] = j + 2 < m ? alpha * s->qf[j] / d : 0.0;
  }
  for (size_t j = 0; j < m; j++) {
    double z = s->qty[j];
    if (j >= 1)
      z -= l1[j - 1] * x[j - 1];
    if (j >= 2)
      z -= l2[j - 2] * x[j - 2];
    x[j] = z;
  }
  for (size_t j = m; j-- > 0;) {
    double z = x[j] / D[j];
    if (j + 1 < m)
      z -= l1[j] * x[j + 1];
    if (j + 2 < m)
      z -= l2[j] * x[j + 2];
    x[j] = z;
  }
  double ss = 0.0;
  for (size_t i = 0; i < n; i++) {
    double qg = smooth_qg(s, i);
    double r = alpha * qg;
    ss += r * r;
  }
  return sqrt(ss / (double)n);
}

/* g = y - alpha Q gamma and the second derivatives, after smooth_solve. */
static void smooth_result(const smooth_sys *s, double alpha, double *g,
                          double *m2) {
  size_t n = s->n;
  const double *x = s->x;
  for (size_t i = 0; i < n; i++) {
    double qg = smooth_qg(s, i);
    g[i] = s->y[i] - alpha * qg;
    m2[i] = i >= 1 && i + 1 < n ? x[i - 1] : 0.0;
  }
}

int dm_smooth_spline(const double *t, const double *y, size_t n, double sigma,
                     double *g, double *m2, dm_smooth_info *info,
                     dm_error *err) {
  dm_smooth_info tmp = {.sigma = sigma};
  if (!info)
    info = &tmp;
  *info = (dm_smooth_info){.sigma = sigma};
  if (!t || !y || !g || !m2)
    return dm_error_set(err, DM_EINTERNAL, "dm_smooth_spline: NULL argument");
  for (size_t i = 0; i + 1 < n; i++)
    if (!(t[i + 1] > t[i]))
      return dm_error_set(err, DM_EINPUT,
                          "smoothing: times must increase (point %zu: %g "
                          "after %g)",
                          i + 2, t[i + 1], t[i]);
  if (!isfinite(sigma))
    return dm_error_set(err, DM_EINPUT, "smoothing: the noise is not finite");
  if (n < 3) {
    for (size_t i = 0; i < n; i++) {
      g[i] = y[i];
      m2[i] = 0.0;
    }
    return DM_OK;
  }
  /* in units of the mean spacing and of the values' spread about their
   * mean, so that no intermediate overflows whatever the data's units */
  double hbar = (t[n - 1] - t[0]) / (double)(n - 1), ym = 0, ys = 0;
  for (size_t i = 0; i < n; i++)
    ym += (y[i] - ym) / (double)(i + 1);
  for (size_t i = 0; i < n; i++)
    ys = fmax(ys, fabs(y[i] - ym));
  if (!(ys > 0) || !isfinite(ys) || !(hbar > 0) || !isfinite(hbar)) {
    if (!(ys > 0)) { /* constant */
      for (size_t i = 0; i < n; i++) {
        g[i] = y[i];
        m2[i] = 0.0;
      }
      return DM_OK;
    }
    return dm_error_set(err, DM_EINPUT,
                        "smoothing: the values or times are out of range");
  }
  double *tn = malloc(n * sizeof *tn), *yn = malloc(n * sizeof *yn);
  smooth_sys s;
  if (!tn || !yn || smooth_setup(&s, yn, n) != DM_OK) {
    if (tn && yn)
      smooth_free(&s);
    free(tn);
    free(yn);
    return dm_error_set(err, DM_ENOMEM, "out of memory");
  }
  for (size_t i = 0; i < n; i++) {
    tn[i] = (t[i] - t[0]) / hbar;
    yn[i] = (y[i] - ym) / ys;
  }
  for (size_t i = 0; i + 1 < n; i++)
    if (!(tn[i + 1] > tn[i])) {
      smooth_free(&s);
      free(tn);
      free(yn);
      return dm_error_set(err, DM_EINPUT,
                          "smoothing: times too close to tell apart (point "
                          "%zu)",
                          i + 2);
    }
  smooth_setup_h(&s, tn);
  const double scale = 1.0;
  sigma /= ys;
  double alpha = 0.0, r;
  int rc = DM_OK;
  if (!(sigma > 0)) {
    r = smooth_solve(&s, 0.0);
    info->evals = 1;
  } else {
    /* ln r is increasing in u = ln p: bracket sigma, then regula falsi
     * (Illinois) in (u, ln r) */
    double ls = log(sigma);
    double ua = log(SMOOTH_P_MIN), ub = log(SMOOTH_P_MAX);
    double ra = smooth_solve(&s, exp(ua) * scale);
    double rb = smooth_solve(&s, exp(ub) * scale);
    info->evals = 2;
    if (ra < 0 || rb < 0) {
      rc = dm_error_set(err, DM_EINPUT,
                        "smoothing: the values or times are out of range");
      goto done;
    }
    if (ra >= sigma) { /* noise below the interpolation's round-off */
      alpha = 0.0;
      r = smooth_solve(&s, 0.0);
      info->evals++;
    } else if (rb <= sigma) { /* all of it is noise: the smoothest */
      alpha = exp(ub) * scale;
      r = smooth_solve(&s, alpha);
      info->evals++;
    } else {
      /* ra may be 0 (a straight line): work with a floor */
      double fa = log(fmax(ra, 1e-300)) - ls, fb = log(rb) - ls;
      int side = 0;
      double u = ua, f = fa, rr = ra;
      while (info->evals < SMOOTH_MAX_EVALS) {
        u = (fa > -50) ? (ua * fb - ub * fa) / (fb - fa) : 0.5 * (ua + ub);
        if (!(u > ua && u < ub))
          u = 0.5 * (ua + ub);
        rr = smooth_solve(&s, exp(u) * scale);
        info->evals++;
        if (rr < 0) {
          rc = dm_error_set(err, DM_EINPUT,
                            "smoothing: the values or times are out of "
                            "range");
          goto done;
        }
        f = log(fmax(rr, 1e-300)) - ls;
        if (fabs(f) < 1e-4 || ub - ua < 1e-9)
          break;
        if (f < 0) {
          ua = u;
          fa = f;
          if (side == -1)
            fb *= 0.5;
          side = -1;
        } else {
          ub = u;
          fb = f;
          if (side == 1)
            fa *= 0.5;
          side = 1;
        }
      }
      alpha = exp(u) * scale; /* x holds the last trial's solution */
      r = rr;
    }
  }
  smooth_result(&s, alpha, g, m2);
  for (size_t i = 0; i < n; i++) {
    g[i] = ym + ys * g[i];
    m2[i] *= ys / (hbar * hbar);
  }
  info->alpha = alpha * hbar * hbar * hbar;
  info->rms = r * ys;
done:
  smooth_free(&s);
  free(tn);
  free(yn);
  return rc;
}

static int smooth_cmp(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

double dm_smooth_noise(const double *y, size_t n) {
  static const double binom[7] = {1, 2, 6, 20, 70, 252, 924}; /* C(2k,k) */
  if (n < 8)
    return 0.0;
  double *d = malloc(n * sizeof *d), *a = malloc(n * sizeof *a);
  if (!d || !a) {
    free(d);
    free(a);
    return NAN;
  }
  memcpy(d, y, n * sizeof *d);
  double est[7] = {0};
  int kmax = 1;
  for (int k = 1; k <= 6 && (size_t)k + 2 <= n; k++) {
    size_t m = n - (size_t)k; /* d holds the k-th differences */
    for (size_t i = 0; i < m; i++)
      d[i] = d[i + 1] - d[i];
    if (k < 2)
      continue;
    double ss = 0.0;
    for (size_t i = 0; i < m; i++) {
      a[i] = fabs(d[i]);
      ss += d[i] * d[i];
    }
    qsort(a, m, sizeof *a, smooth_cmp);
    double med = m % 2 ? a[m / 2] : 0.5 * (a[m / 2 - 1] + a[m / 2]);
    /* MAD of a zero-mean normal is 0.6745 sigma; a quantized signal that
     * mostly stands still has a median difference of 0: its RMS then */
    double s = med > 0 ? med / 0.6744897501960817 : sqrt(ss / (double)m);
    est[k] = s / sqrt(binom[k]);
    kmax = k;
  }
  /* the lowest order that is not clearly above a higher one: on white
   * noise all orders agree and the second difference (the least
   * scattered) stands; a curvature that leaks into the low orders, or a
   * low-pass noise that the high orders see less of, moves it up */
  double best = INFINITY;
  for (int k = 2; k <= kmax && !isfinite(best); k++) {
    double lowest = est[k];
    for (int j = k + 1; j <= kmax; j++)
      lowest = fmin(lowest, est[j]);
    if (est[k] <= SMOOTH_NOISE_MARGIN * lowest)
      best = est[k];
  }
  free(d);
  free(a);
  return isfinite(best) ? best : 0.0;
}

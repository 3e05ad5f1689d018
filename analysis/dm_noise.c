#include "dm_noise.h"

#include <gsl/gsl_cdf.h>
#include <gsl/gsl_fft_real.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "dm_data.h"
#include "dm_smooth.h"

enum {
  NOISE_MIN_SAMPLES = 512,
  NOISE_MAX_FFT = 1 << 22,
  NOISE_BLOCK = 32,     /* floor bins per block of the coloured floor */
  NOISE_MIN_BINS = 64,  /* floor bins the estimate needs */
  NOISE_MIN_CYCLES = 24 /* cycles of the fundamental per segment */
};
/* Bins on each side of a harmonic that its line may hold: the window's
 * main lobe is +-4 bins. */
#define NOISE_LINE_HALF 6.0
/* The floor is read above this harmonic. */
#define NOISE_HARMONIC 10.0
/* The spectral floor stands unless below this fraction of the bound. */
#define NOISE_BOUND_MARGIN 0.9
/* Spacing is uniform within this fraction of the median step. */
#define NOISE_UNIFORM 0.05

const char *dm_noise_method_name(dm_noise_method m) {
  switch (m) {
  case DM_NOISE_SPECTRUM:
    return "spectral floor";
  case DM_NOISE_BOUND:
    return "difference bound";
  case DM_NOISE_DIFF:
    return "difference";
  }
  return "?";
}

static int noise_cmp(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

static size_t noise_pow2_below(size_t n) {
  size_t p = 1;
  while (p <= n / 2)
    p *= 2;
  return p;
}

/* Nuttall's 4-term window with a continuous first derivative: side
 * lobes 93 dB down and falling by 18 dB per octave, so that the lines of a
 * force 110 dB above its noise floor (per bin) do not leak into it, as
 * the Hann (31 dB, 18 dB/octave) and the Blackman-Harris (92 dB, but
 * 6 dB/octave) windows do. */
static double noise_window(size_t i, size_t L) {
  double x = 2.0 * M_PI * (double)i / (double)L;
  return 0.355768 - 0.487396 * cos(x) + 0.144232 * cos(2 * x) -
         0.012604 * cos(3 * x);
}

/* The windowed, detrended v[0..m) in buf[0..L) (zero-padded), transformed
 * in place (GSL's half-complex order); adds |X_j|^2 into p[0..L/2]. */
static void noise_periodogram(const double *v, size_t m, size_t L, double *buf,
                              double *p) {
  /* least squares line over the segment */
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (size_t i = 0; i < m; i++) {
    double x = (double)i;
    sx += x;
    sy += v[i];
    sxx += x * x;
    sxy += x * v[i];
  }
  double dm = (double)m, den = dm * sxx - sx * sx;
  double b = den > 0 ? (dm * sxy - sx * sy) / den : 0.0;
  double a = (sy - b * sx) / dm;
  for (size_t i = 0; i < L; i++)
    buf[i] = i < m ? (v[i] - a - b * (double)i) * noise_window(i, m) : 0.0;
  gsl_fft_real_radix2_transform(buf, 1, L);
  p[0] += buf[0] * buf[0];
  for (size_t j = 1; j < L / 2; j++)
    p[j] += buf[j] * buf[j] + buf[L - j] * buf[L - j];
  p[L / 2] += buf[L / 2] * buf[L / 2];
}

/* The peak of p near bin c (within +-r), parabolically interpolated. */
static double noise_peak(const double *p, size_t nb, double c, double r,
                         double *height) {
  long lo = (long)floor(c - r), hi = (long)ceil(c + r);
  if (lo < 1)
    lo = 1;
  if (hi > (long)nb - 2)
    hi = (long)nb - 2;
  long best = lo;
  for (long j = lo; j <= hi; j++)
    if (p[j] > p[best])
      best = j;
  double y0 = p[best - 1], y1 = p[best], y2 = p[best + 1];
  double d = y0 - 2 * y1 + y2;
  double off = d < 0 ? 0.5 * (y0 - y2) / d : 0.0;
  *height = y1;
  return (double)best + (fabs(off) <= 1 ? off : 0.0);
}

/* The fundamental from the whole record's periodogram (zero-padded to a
 * power of two), refined on the highest clear harmonic up to the 32nd. */
static double noise_fundamental(const double *v, size_t n, double dt,
                                double *work, double *p, size_t L) {
  memset(p, 0, (L / 2 + 1) * sizeof *p);
  noise_periodogram(v, n, L, work, p);
  size_t nb = L / 2 + 1;
  /* below 2 record bins is the trend's leakage, not a period */
  size_t j0 = (size_t)ceil(2.0 * (double)L / (double)n);
  if (j0 + 2 >= nb)
    return 0.0;
  size_t best = j0;
  for (size_t j = j0; j + 1 < nb; j++)
    if (p[j] > p[best])
      best = j;
  double h1, c = noise_peak(p, nb, (double)best, 1, &h1);
  /* the median of the spectrum: the scale of "clear" */
  double *s = malloc(nb * sizeof *s);
  if (!s)
    return c / ((double)L * dt);
  memcpy(s, p, nb * sizeof *s);
  qsort(s, nb, sizeof *s, noise_cmp);
  double med = s[nb / 2];
  free(s);
  /* a line at a half or a third of the strongest is the fundamental (a
   * force that is strongest at twice the stroke's frequency) */
  for (int d = 3; d >= 2; d--) {
    double hd, cd = c / d;
    if (cd < (double)j0)
      continue;
    cd = noise_peak(p, nb, cd, 2.0 + 0.1 * (double)L / (double)n, &hd);
    if (hd > 1e3 * med &&
        fabs(cd * d - c) < 1.0 + 0.2 * (double)L / (double)n) {
      c = cd;
      break;
    }
  }
  double f0 = c; /* in bins of L */
  for (int k = 2; k <= 32; k++) {
    double want = k * f0;
    if (want + 3 >= (double)nb)
      break;
    double r = 2.0 + 0.05 * k * (double)L / (double)n, hk;
    double ck = noise_peak(p, nb, want, r, &hk);
    if (hk > 1e3 * med)
      f0 = ck / k;
  }
  return f0 / ((double)L * dt);
}

double dm_noise_estimate(const double *t, const double *v, size_t n,
                         dm_noise_est *out) {
  dm_noise_est e = {.spectral = NAN, .why = ""};
  e.bound = dm_smooth_noise(v, n);
  e.diff2 = dm_data_noise(v, n);
  e.sigma = e.bound;
  e.method = DM_NOISE_DIFF;
  double *work = NULL, *p = NULL, *floor_bins = NULL;
  if (n < NOISE_MIN_SAMPLES) {
    e.why = "fewer than 512 samples";
    goto done;
  }
  /* uniform sampling, but for a shorter last step (a run's end time that
   * is not on the grid) */
  double dt = (t[n - 2] - t[0]) / (double)(n - 2);
  for (size_t i = 0; i + 2 < n; i++)
    if (fabs(t[i + 1] - t[i] - dt) > NOISE_UNIFORM * dt) {
      e.why = "the sampling is not uniform";
      goto done;
    }
  size_t Lf = noise_pow2_below(n);
  if (Lf < n)
    Lf *= 2;
  if (Lf > NOISE_MAX_FFT) {
    e.why = "more samples than the spectrum takes";
    goto done;
  }
  work = malloc(Lf * sizeof *work);
  p = malloc((Lf / 2 + 1) * sizeof *p);
  floor_bins = malloc((Lf / 2 + 1) * sizeof *floor_bins);
  if (!work || !p || !floor_bins) {
    e.sigma = NAN;
    goto done;
  }
  double fs = 1.0 / dt;
  e.f0 = noise_fundamental(v, n, dt, work, p, Lf);
  if (!(e.f0 > 0)) {
    e.why = "no excitation frequency";
    goto done;
  }
  /* segments: half the record (three of them, overlapping by half) if
   * they hold enough cycles, else the whole record */
  size_t L = noise_pow2_below(n / 2);
  if ((double)L * dt * e.f0 < NOISE_MIN_CYCLES)
    L = noise_pow2_below(n);
  e.cycles = (double)L * dt * e.f0;
  if (e.cycles < NOISE_MIN_CYCLES) {
    e.why = "fewer than 24 cycles of the excitation";
    goto done;
  }
  size_t K = n >= L + L / 2 ? (n - L) / (L / 2) + 1 : 1;
  size_t nb = L / 2 + 1;
  memset(p, 0, nb * sizeof *p);
  for (size_t k = 0; k < K; k++) {
    size_t start =
        K > 1 ? (size_t)llround((double)k * (double)(n - L) / (double)(K - 1))
              : (n - L) / 2;
    noise_periodogram(v + start, L, L, work, p);
  }
  e.segments = K;
  /* one-sided density: sum p df = variance */
  double w2 = 0;
  for (size_t i = 0; i < L; i++)
    w2 += noise_window(i, L) * noise_window(i, L);
  double df = fs / (double)L;
  for (size_t j = 0; j < nb; j++)
    p[j] *= (j == 0 || j == nb - 1 ? 1.0 : 2.0) / ((double)K * fs * w2);
  /* floor bins: above the cut, away from every harmonic */
  double f0b = e.f0 / df; /* the fundamental in bins */
  double cut = NOISE_HARMONIC * f0b;
  if (cut > (double)(nb - 1) / 4.0)
    cut = (double)(nb - 1) / 4.0;
  if (cut < NOISE_LINE_HALF + 1)
    cut = NOISE_LINE_HALF + 1;
  e.f_cut = cut * df;
  size_t *idx = malloc(nb * sizeof *idx);
  if (!idx) {
    e.sigma = NAN;
    goto done;
  }
  size_t nf = 0;
  for (size_t j = (size_t)ceil(cut); j + 1 < nb; j++) {
    double k = floor((double)j / f0b + 0.5);
    if (fabs((double)j - k * f0b) > NOISE_LINE_HALF)
      idx[nf++] = j;
  }
  if (nf < NOISE_MIN_BINS) {
    free(idx);
    e.why = "too few bins between the harmonics";
    goto done;
  }
  /* a block's median is the floor there; chi-square with 2K degrees of
   * freedom per bin, so the median is below the mean */
  double nu = 2.0 * (double)K;
  double med_over_mean = gsl_cdf_chisq_Pinv(0.5, nu) / nu;
  double var = 0, first = NAN;
  size_t nblocks = nf / NOISE_BLOCK;
  for (size_t b = 0; b < nblocks; b++) {
    size_t a = b * NOISE_BLOCK;
    size_t z = b + 1 < nblocks ? a + NOISE_BLOCK : nf;
    for (size_t i = a; i < z; i++)
      floor_bins[i - a] = p[idx[i]];
    qsort(floor_bins, z - a, sizeof *floor_bins, noise_cmp);
    size_t m = z - a;
    double med = m % 2 ? floor_bins[m / 2]
                       : 0.5 * (floor_bins[m / 2 - 1] + floor_bins[m / 2]);
    double level = med / med_over_mean;
    /* the block covers from its first floor bin to the next block's (the
     * first from the cut, the last to the Nyquist frequency) */
    double lo = b == 0 ? cut : (double)idx[a];
    double hi = b + 1 < nblocks ? (double)idx[z] : (double)(nb - 1);
    var += level * (hi - lo) * df;
    if (b == 0)
      first = level;
  }
  free(idx);
  var += first * cut * df; /* flat below the cut */
  e.spectral = sqrt(var);
  /* the bound decides only where the floor is clearly below it (the
   * two agree on white noise, within their scatter) */
  if (e.spectral >= NOISE_BOUND_MARGIN * e.bound) {
    e.sigma = e.spectral;
    e.method = DM_NOISE_SPECTRUM;
  } else {
    e.sigma = e.bound;
    e.method = DM_NOISE_BOUND;
  }
done:
  free(work);
  free(p);
  free(floor_bins);
  if (out)
    *out = e;
  return e.sigma;
}

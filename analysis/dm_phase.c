#include "dm_phase.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char *const phase_dyno[DM_PHASE_COUNT] = {
    "velocity reversal (|v| < 15 % of the peak)",
    "mid speed in rebound (v > 0)", "mid speed in compression (v < 0)",
    "high speed in rebound (|v| > 70 % of the peak)",
    "high speed in compression (|v| > 70 % of the peak)"};
static const char *const phase_bench[DM_PHASE_COUNT] = {
    "low flow while it rises (opening, below 15 % of the peak)",
    "low flow while it falls (closing)", "mid flow while it rises",
    "mid flow while it falls", "high flow (fully open, above 70 %)"};
static const char *const phase_other[DM_PHASE_COUNT] = {
    "the drive near zero rate", "mid drive rate, rising",
    "mid drive rate, falling", "high drive rate, rising",
    "high drive rate, falling"};

/* The excitation's level and direction per sample: on a dyno the stroke's
 * velocity (of its reconstruction, so that the stroke sensor's noise does
 * not decide the phase), elsewhere the drive itself and its rate. */
static void phase_of_file(const dm_study *s, size_t f, unsigned char *ph) {
  const dm_data *d = &s->data[f];
  size_t n = d->n;
  double *lev = malloc(n * sizeof *lev), *dir = malloc(n * sizeof *dir);
  if (!lev || !dir) {
    memset(ph, 0, n);
    free(lev);
    free(dir);
    return;
  }
  /* the drive as the model sees it (its reconstruction) and its rate */
  const double *x = d->drive_fit ? d->drive_fit[0] : d->drive[0];
  if (d->drive_fit)
    dm_data_drive_rate(d, 0, dir);
  else
    dm_data_derivative(d, x, dir);
  for (size_t i = 0; i < n; i++)
    lev[i] = s->e.kind == DM_EXP_BENCH ? fabs(x[i]) : fabs(dir[i]);
  double peak = 0;
  for (size_t i = 0; i < n; i++)
    peak = fmax(peak, lev[i]);
  for (size_t i = 0; i < n; i++) {
    double u = peak > 0 ? lev[i] / peak : 0.0;
    int up = dir[i] >= 0;
    if (s->e.kind == DM_EXP_BENCH)
      ph[i] = u < 0.15 ? (up ? 0 : 1) : u > 0.7 ? 4 : (up ? 2 : 3);
    else
      ph[i] = u < 0.15 ? 0 : u > 0.7 ? (up ? 3 : 4) : (up ? 1 : 2);
  }
  free(lev);
  free(dir);
}

void dm_phase_analyze(const dm_study *s, const dm_fit_result *r, double noise,
                      dm_phase_report *out) {
  memset(out, 0, sizeof *out);
  const char *const *names = s->e.kind == DM_EXP_DYNO    ? phase_dyno
                             : s->e.kind == DM_EXP_BENCH ? phase_bench
                                                         : phase_other;
  double sum_r[DM_PHASE_COUNT] = {0}, sum_r2[DM_PHASE_COUNT] = {0};
  size_t total = 0;
  double s2 = noise * noise, drift_ss = 0;
  for (size_t f = 0; f < s->n_data; f++) {
    const dm_data *d = &s->data[f];
    const double *pr = r->pred[f * s->e.n_compare];
    unsigned char *ph = malloc(d->n);
    if (!ph || !pr) {
      free(ph);
      continue;
    }
    phase_of_file(s, f, ph);
    /* the straight line in time through this file's residual */
    double st = 0, sr = 0, stt = 0, str = 0, m = 0;
    for (size_t i = 0; i < d->n; i++) {
      double e = pr[i] - d->meas[0][i];
      if (!isfinite(e))
        continue;
      sum_r[ph[i]] += e;
      sum_r2[ph[i]] += e * e;
      out->ph[ph[i]].n++;
      total++;
      st += d->t[i];
      sr += e;
      stt += d->t[i] * d->t[i];
      str += d->t[i] * e;
      m++;
    }
    double var_t = m > 1 ? stt - st * st / m : 0.0;
    if (var_t > 0) {
      double b = (str - st * sr / m) / var_t;
      drift_ss += b * b * var_t; /* what the slope explains */
    }
    free(ph);
  }
  double pos = 0;
  for (size_t p = 0; p < DM_PHASE_COUNT; p++) {
    dm_phase *q = &out->ph[p];
    q->name = names[p];
    q->share_t = total ? (double)q->n / (double)total : 0.0;
    q->excess = sum_r2[p] - (double)q->n * s2;
    q->rms = q->n ? sqrt(sum_r2[p] / (double)q->n) : 0.0;
    q->bias = q->n ? sum_r[p] / (double)q->n : 0.0;
    pos += fmax(q->excess, 0.0);
  }
  for (size_t p = 0; p < DM_PHASE_COUNT; p++) {
    out->ph[p].share = pos > 0 ? fmax(out->ph[p].excess, 0.0) / pos : 0.0;
    if (out->ph[p].share > out->ph[out->top].share)
      out->top = p;
  }
  out->drift_share = pos > 0 ? fmin(drift_ss / pos, 1.0) : 0.0;
  const dm_phase *t = &out->ph[out->top];
  const char *u = s->e.n_compare ? s->e.compare[0].unit : "";
  out->concentration = t->share_t > 0 ? t->share / t->share_t : 0.0;
  if (!(pos > 0)) {
    snprintf(out->words, sizeof out->words,
             "the residual is at the noise in every phase");
    return;
  }
  int n = snprintf(out->words, sizeof out->words,
                   "%.0f %% of the error above the noise lies in %s (%.0f %% "
                   "of the samples; the model is %s there by %.3g %s on "
                   "average, RMS %.3g %s)",
                   100.0 * t->share, t->name, 100.0 * t->share_t,
                   t->bias > 0 ? "high" : "low", fabs(t->bias), u, t->rms, u);
  /* the runner-up, when it matters */
  size_t two = out->top == 0 ? 1 : 0;
  for (size_t p = 0; p < DM_PHASE_COUNT; p++)
    if (p != out->top && out->ph[p].share > out->ph[two].share)
      two = p;
  if (n > 0 && (size_t)n < sizeof out->words && out->ph[two].share > 0.2)
    n += snprintf(out->words + n, sizeof out->words - (size_t)n,
                  ", %.0f %% in %s (%.0f %% of the samples)",
                  100.0 * out->ph[two].share, out->ph[two].name,
                  100.0 * out->ph[two].share_t);
  if (n > 0 && (size_t)n < sizeof out->words && out->drift_share > 0.2)
    snprintf(out->words + n, sizeof out->words - (size_t)n,
             "; a drift over time explains %.0f %% of it",
             100.0 * out->drift_share);
}

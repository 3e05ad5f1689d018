/* Symmetric banded LDL^T (see band.h). */
#include "band.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define BAND_AT(m, i, j)                                                       \
  ((m)->a[(size_t)(i) * (size_t)((m)->bw + 1) + (size_t)((i) - (j))])

int dm_band_init(dm_band *m, int n, int bw) {
  m->n = n;
  m->bw = bw < n - 1 ? bw : (n > 0 ? n - 1 : 0);
  m->a = calloc((size_t)(n > 0 ? n : 1) * (size_t)(m->bw + 1), sizeof *m->a);
  return m->a ? 0 : -1;
}

void dm_band_free(dm_band *m) {
  free(m->a);
  m->a = NULL;
}

void dm_band_zero(dm_band *m) {
  memset(m->a, 0, (size_t)m->n * (size_t)(m->bw + 1) * sizeof *m->a);
}

int dm_band_add(dm_band *m, int i, int j, double v) {
  if (j > i) {
    int t = i;
    i = j;
    j = t;
  }
  if (i - j > m->bw || j < 0 || i >= m->n)
    return v == 0.0 ? 0 : -1;
  BAND_AT(m, i, j) += v;
  return 0;
}

double dm_band_get(const dm_band *m, int i, int j) {
  if (j > i) {
    int t = i;
    i = j;
    j = t;
  }
  return i - j > m->bw ? 0.0 : BAND_AT(m, i, j);
}

void dm_band_mul(const dm_band *m, const double *x, double *y) {
  for (int i = 0; i < m->n; i++)
    y[i] = 0.0;
  for (int i = 0; i < m->n; i++) {
    int j0 = i - m->bw > 0 ? i - m->bw : 0;
    for (int j = j0; j < i; j++) {
      double a = BAND_AT(m, i, j);
      y[i] += a * x[j];
      y[j] += a * x[i];
    }
    y[i] += BAND_AT(m, i, i) * x[i];
  }
}

/* Column by column: L(i, j) D_j = A(i, j) - sum_k L(i, k) D_k L(j, k). */
int dm_band_factor(dm_band *m) {
  const int n = m->n, bw = m->bw;
  for (int j = 0; j < n; j++) {
    int k0 = j - bw > 0 ? j - bw : 0;
    double d = BAND_AT(m, j, j);
    for (int k = k0; k < j; k++) {
      double l = BAND_AT(m, j, k);
      d -= l * l * BAND_AT(m, k, k);
    }
    if (!(d > 0.0) || !isfinite(d))
      return j + 1;
    BAND_AT(m, j, j) = d;
    int i1 = j + bw < n - 1 ? j + bw : n - 1;
    for (int i = j + 1; i <= i1; i++) {
      int kk = i - bw > k0 ? i - bw : k0;
      double s = BAND_AT(m, i, j);
      for (int k = kk; k < j; k++)
        s -= BAND_AT(m, i, k) * BAND_AT(m, j, k) * BAND_AT(m, k, k);
      BAND_AT(m, i, j) = s / d;
    }
  }
  return 0;
}

void dm_band_solve(const dm_band *m, double *x) {
  const int n = m->n, bw = m->bw;
  for (int i = 0; i < n; i++) {
    int j0 = i - bw > 0 ? i - bw : 0;
    for (int j = j0; j < i; j++)
      x[i] -= BAND_AT(m, i, j) * x[j];
  }
  for (int i = 0; i < n; i++)
    x[i] /= BAND_AT(m, i, i);
  for (int i = n - 1; i >= 0; i--) {
    int j1 = i + bw < n - 1 ? i + bw : n - 1;
    for (int j = i + 1; j <= j1; j++)
      x[i] -= BAND_AT(m, j, i) * x[j];
  }
}

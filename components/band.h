/* Symmetric banded matrices and their LDL^T factorization without pivoting
 * (a helper of the plate elements, not a component type): enough for the
 * positive definite stiffness matrices of plates and disc stacks.
 *
 * Storage: the lower band, row-major, a[i * (bw + 1) + (i - j)] holds
 * A(i, j) for i - bw <= j <= i. */
#ifndef DM_BAND_H
#define DM_BAND_H

#include <stddef.h>

typedef struct dm_band {
  int n, bw;
  double *a; /* n * (bw + 1) */
} dm_band;

/* Allocates a zero n x n band of half-width bw; 0 or -1 (out of memory). */
int dm_band_init(dm_band *m, int n, int bw);
void dm_band_free(dm_band *m);
void dm_band_zero(dm_band *m);
/* Adds v to A(i, j) (and so to A(j, i)); entries outside the band must be
 * zero (returns -1 otherwise, unchanged). */
int dm_band_add(dm_band *m, int i, int j, double v);
double dm_band_get(const dm_band *m, int i, int j);
/* y = A x. */
void dm_band_mul(const dm_band *m, const double *x, double *y);
/* In place: A = L D L^T. Returns 0, or k + 1 if pivot k is not positive
 * (not positive definite: the factors are then unusable). */
int dm_band_factor(dm_band *m);
/* Solves with the factors, x holding the right-hand side on entry. */
void dm_band_solve(const dm_band *m, double *x);

#endif

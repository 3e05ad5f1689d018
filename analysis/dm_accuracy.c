/* Solver tolerances from a stated resolution; never allocates, never
 * prints. */
#include "dm_accuracy.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

double dm_accuracy_rtol(double share) {
  double r = share / DM_ACCURACY_SAFETY;
  return isfinite(r) && r > 0 ? fmin(fmax(r, 1e-9), 1e-3) : 1e-6;
}

int dm_accuracy_user_tol(const char *const *sets, size_t n_sets) {
  int got = 0;
  for (size_t i = 0; i < n_sets; i++) {
    if (strncmp(sets[i], "solver.rtol=", 12) == 0)
      got |= 1;
    if (strncmp(sets[i], "solver.atol=", 12) == 0)
      got |= 2;
  }
  return got;
}

size_t dm_accuracy_sets(double tol, const char *const *sets, size_t n_sets,
                        char out[2][64]) {
  if (dm_accuracy_user_tol(sets, n_sets))
    return 0;
  snprintf(out[0], 64, "solver.rtol=%.3g", tol);
  snprintf(out[1], 64, "solver.atol=%.3g", tol);
  return 2;
}

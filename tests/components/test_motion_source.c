/* motion_source against the closed form of a dashpot it strokes: the
 * actuator force is d dx/dt(t) at every sample, the node velocity is the
 * signal's rate, and the integrated position stays on x(t) within a
 * tolerance-sized drift. Also: the node it drives is differential (a
 * state), so components see x' exactly. */
#include "../unit/dm_runsim.h"
#include "../unit/dm_test.h"

int main(void) {
  const char *paths[] = {"drive.a.x", "drive.F", "drive.v", "drive.x_err",
                         "damper.f"};
  /* damper.f = d (x_b' - x_a') from the solver's x', drive.F the force
   * unknown of the actuator */
  const double X = 20e-3, w = 2 * M_PI * 2, d = 2000;
  const char *const tols[] = {"solver.rtol=1e-8", "solver.rtol=1e-6"};
  double drift[2];
  for (int i = 0; i < 2; i++) {
    dm_runsim s;
    const char *sets[] = {tols[i]};
    int rc = dm_runsim_run(&s, "models/motion_damper.yaml", sets, 1, paths, 5);
    CHECK(rc == 0, "%s", s.err.msg);
    if (rc)
      return dm_test_end();
    double worst_F = 0, worst_x = 0, worst_v = 0;
    for (size_t k = 0; k < s.n; k++) {
      const double t = s.t[k], v = X * w * cos(w * t);
      worst_F = fmax(worst_F, fabs(dm_runsim_at(&s, k, 1) - d * v));
      worst_v = fmax(worst_v, fabs(dm_runsim_at(&s, k, 4) / d - v));
      worst_x = fmax(worst_x, fabs(dm_runsim_at(&s, k, 0) - X * sin(w * t)));
      CHECK(fabs(dm_runsim_at(&s, k, 3) -
                 (dm_runsim_at(&s, k, 0) - X * sin(w * t))) < 1e-15,
            "x_err output inconsistent at t = %g", t);
    }
    drift[i] = worst_x;
    printf("motion_source stroking a dashpot (%s): max |F - d v(t)| = %.3g "
           "N of %.4g N, velocity seen by the damper off by %.3g m/s, position "
           "drift %.3g m "
           "(%.2g of X)\n",
           tols[i], worst_F, d * X * w, worst_v, worst_x, worst_x / X);
    const double rtol = i ? 1e-6 : 1e-8;
    /* the force follows the exact rate up to the Newton tolerance on the
     * node (cj-amplified), far below rtol of the force scale at rtol 1e-8 */
    CHECK(worst_F < 1e3 * rtol * d * X * w, "force error %g N", worst_F);
    CHECK(worst_x < 100 * rtol * X, "position drift %g m", worst_x);
    CHECK(worst_v < 1e3 * rtol * X * w, "damper velocity error %g", worst_v);
    dm_runsim_free(&s);
  }
  CHECK(drift[0] < drift[1], "drift does not shrink with rtol: %g vs %g",
        drift[0], drift[1]);
  return dm_test_end();
}

/* The engine against closed-form solutions, with tolerances tied to rtol:
 * BDF with error control keeps the global error within a modest multiple
 * of rtol times the solution's scale, and the error must shrink when rtol
 * does. */
#include "dm_runsim.h"
#include "dm_test.h"

#define MODELS "models/"

static double msd_decay(const char *rtol, int verbose) {
  const char *paths[] = {"body.v", "body.a.x", "damper.f", "ground.F"};
  const char *sets[] = {rtol};
  dm_runsim s;
  int rc = dm_runsim_run(&s, MODELS "msd_decay.yaml", sets, 1, paths, 4);
  CHECK(rc == 0, "%s", s.err.msg);
  double worst = 0, worst_x = 0, worst_f = 0;
  for (size_t k = 0; k < s.n; k++) {
    double t = s.t[k], v = 10 * exp(-25 * t);
    worst = fmax(worst, fabs(dm_runsim_at(&s, k, 0) - v));
    /* x = (10/25)(1 - exp(-25 t)); damper force = d (0 - v) on its b side */
    worst_x = fmax(worst_x, fabs(dm_runsim_at(&s, k, 1) - 0.4 * (1 - v / 10)));
    /* Reaction at the ground balances the damper force. */
    worst_f =
        fmax(worst_f, fabs(dm_runsim_at(&s, k, 2) + dm_runsim_at(&s, k, 3)));
  }
  if (verbose) {
    CHECK(s.n == 201, "samples %zu", s.n);
    CHECK(fabs(s.t[s.n - 1] - 0.2) < 1e-15, "last sample at %g", s.t[s.n - 1]);
    CHECK(worst_x < 100 * 1e-8 * 0.4, "position error %g", worst_x);
    /* algebraic balance, solved to atol times the force nominal (100 N) */
    CHECK(worst_f < 100 * 1e-8 * 100, "ground reaction mismatch %g N", worst_f);
  }
  dm_runsim_free(&s);
  return worst;
}

static void test_msd(void) {
  double e8 = msd_decay("solver.rtol=1e-8", 1);
  double e5 = msd_decay("solver.rtol=1e-5", 0);
  printf("mass-damper decay: max |v - 10 exp(-25t)| = %.3g (rtol 1e-8), %.3g "
         "(rtol 1e-5)\n",
         e8, e5);
  CHECK(e8 < 100 * 1e-8 * 10, "error %g exceeds 100 rtol v0", e8);
  CHECK(e5 < 100 * 1e-5 * 10, "error %g exceeds 100 rtol v0", e5);
  CHECK(e8 < e5 / 10, "tightening rtol did not reduce the error: %g vs %g", e8,
        e5);
}

static void test_oscillator(void) {
  const char *paths[] = {"body.a.x", "body.v"};
  dm_runsim s;
  int rc = dm_runsim_run(&s, MODELS "mass_spring.yaml", NULL, 0, paths, 2);
  CHECK(rc == 0, "%s", s.err.msg);
  double w = 2 * M_PI, x0 = 0.01, worst = 0, worst_e = 0;
  for (size_t k = 0; k < s.n; k++) {
    double t = s.t[k], x = dm_runsim_at(&s, k, 0), v = dm_runsim_at(&s, k, 1);
    worst = fmax(worst, fabs(x - x0 * cos(w * t)));
    /* energy, relative to its initial value */
    double e = 0.5 * v * v + 0.5 * w * w * x * x, e0 = 0.5 * w * w * x0 * x0;
    worst_e = fmax(worst_e, fabs(e - e0) / e0);
  }
  printf("undamped oscillator over 10 periods: max |x - x0 cos wt| = %.3g m "
         "(%.3g of x0), energy drift %.3g, %ld steps\n",
         worst, worst / x0, worst_e, s.st.steps);
  /* BDF's phase error grows with every period: over 10 periods allow
   * 3000 rtol of the amplitude. */
  CHECK(worst < 3000 * 1e-8 * x0, "error %g", worst);
  CHECK(worst_e < 1e-4, "energy drift %g", worst_e);
  CHECK(s.n == 2001, "samples %zu", s.n);
  dm_runsim_free(&s);
}

/* A preloaded spring: tension f0 + k x on the body pulls it to x_e =
 * -f0/k, about which it swings: x = x_e + (x0 - x_e) cos wt. With f0 =
 * -k x0 the body starts in equilibrium and stays there. */
static void test_preload(void) {
  const char *paths[] = {"body.a.x"};
  const double w = 2 * M_PI, k = w * w, x0 = 0.01;
  const double f0s[] = {0.2, -k * x0};
  for (int c = 0; c < 2; c++) {
    char set[64];
    snprintf(set, sizeof set, "spring.f0=%.17gN", f0s[c]);
    const char *sets[] = {set, "solver.t_end=2s"};
    dm_runsim s;
    int rc = dm_runsim_run(&s, MODELS "mass_spring.yaml", sets, 2, paths, 1);
    CHECK(rc == 0, "%s", s.err.msg);
    const double xe = -f0s[c] / k;
    double worst = 0;
    for (size_t j = 0; j < s.n; j++)
      worst = fmax(worst, fabs(dm_runsim_at(&s, j, 0) -
                               (xe + (x0 - xe) * cos(w * s.t[j]))));
    printf("preloaded spring f0 = %g N: max |x - (x_e + (x0 - x_e) cos wt)| "
           "= %.3g m\n",
           f0s[c], worst);
    /* two periods of BDF phase error: 200 rtol of the swing's amplitude */
    CHECK(worst <= 200 * 1e-8 * fabs(x0 - xe), "f0 = %g N: error %g m", f0s[c],
          worst);
    dm_runsim_free(&s);
  }
}

static void test_drain(void) {
  const char *paths[] = {"chamber.p", "tube.Q", "tank.Q", "upper.p"};
  dm_runsim s;
  int rc = dm_runsim_run(&s, MODELS "drain_laminar.yaml", NULL, 0, paths, 4);
  CHECK(rc == 0, "%s", s.err.msg);
  double V = 1e-4, K = 1.5e9, G = M_PI * 1e-12 / (128 * 0.017 * 0.02);
  double tau = V / (K * G), p0 = 50e5, pt = 1e5, worst = 0, worst_q = 0;
  for (size_t k = 0; k < s.n; k++) {
    double p = pt + (p0 - pt) * exp(-s.t[k] / tau);
    worst = fmax(worst, fabs(dm_runsim_at(&s, k, 0) - p));
    /* the tank receives what the tube carries */
    worst_q =
        fmax(worst_q, fabs(dm_runsim_at(&s, k, 1) + dm_runsim_at(&s, k, 2)));
    CHECK(dm_runsim_at(&s, k, 0) == dm_runsim_at(&s, k, 3),
          "node and port differ");
  }
  printf("laminar drain (tau = %.4g ms): max |p - exact| = %.3g Pa\n",
         tau * 1e3, worst);
  CHECK(worst < 100 * 1e-8 * p0, "error %g Pa", worst);
  CHECK(worst_q < 1e-12, "flow not conserved: %g", worst_q);
  dm_runsim_free(&s);
}

static void test_fill(void) {
  const char *paths[] = {"chamber.p"};
  dm_runsim s;
  int rc = dm_runsim_run(&s, MODELS "fill_flow.yaml", NULL, 0, paths, 1);
  CHECK(rc == 0, "%s", s.err.msg);
  double V = 1e-4, K = 1.5e9, Q = 1e-6, worst = 0;
  for (size_t k = 0; k < s.n; k++) {
    double p = 1e5 + K * Q * s.t[k] / V;
    worst = fmax(worst, fabs(dm_runsim_at(&s, k, 0) - p) / p);
  }
  printf("flow-source fill: max relative error %.3g\n", worst);
  CHECK(s.n == 101, "samples %zu", s.n);
  CHECK(worst < 10 * 1e-8, "error %g", worst);
  CHECK(fabs(dm_runsim_at(&s, s.n - 1, 0) - 16e5) < 1e-3 * 16e5,
        "end pressure %g", dm_runsim_at(&s, s.n - 1, 0));
  dm_runsim_free(&s);
}

/* A prescribed motion driving a damper: the components on the driven node
 * see the source's exact velocity, so the force is d v(t) to round-off and
 * the run is cheap (it was index 2 with IDA's differenced velocity). */
static void test_dyno_damper(void) {
  const char *paths[] = {"dyno.F", "damper.f", "dyno.v"};
  dm_runsim s;
  int rc = dm_runsim_run(&s, MODELS "dyno_damper.yaml", NULL, 0, paths, 3);
  CHECK(rc == 0, "%s", s.err.msg);
  double w = 4 * M_PI, worst = 0;
  for (size_t k = 0; k < s.n; k++) {
    double v = 0.025 * w * cos(w * s.t[k]);
    /* the actuator pushes the rod with the force the damper resists */
    worst = fmax(worst, fabs(dm_runsim_at(&s, k, 0) - 2000 * v));
    CHECK(fabs(dm_runsim_at(&s, k, 1) - 2000 * v) < 1e-9, "damper f %g vs %g",
          dm_runsim_at(&s, k, 1), 2000 * v);
  }
  printf("dyno on a damper: max |F - d v| = %.3g N (of %.0f N), %ld steps\n",
         worst, 2000 * 0.025 * w, s.st.steps);
  CHECK(worst < 1e-6 * 2000 * 0.025 * w * 100, "force error %g N", worst);
  CHECK(s.st.steps < 2000, "%ld steps for a smooth drive", s.st.steps);
  dm_runsim_free(&s);
}

int main(void) {
  test_dyno_damper();
  test_msd();
  test_oscillator();
  test_preload();
  test_drain();
  test_fill();
  return dm_test_end();
}

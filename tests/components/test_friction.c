/* seal_friction and friction_mass (components/friction.c) against closed
 * forms: sticking below the break-away force and sliding at (F - Fc)/m
 * above it, the viscous terminal velocity, the LuGre pre-sliding spring
 * sigma0 x, the steady friction curve g(v) + sigma2 v at constant velocity,
 * the force step 2 g(v) ~ 2 Fc at a stroke reversal whatever the stroke,
 * the weight of a vertical piston (thesis Eq. 3.4), the composition mass +
 * seal_friction + fixed against friction_mass, and the Jacobians at and
 * around v = 0; the exponential Stribeck curve (stribeck: 1) against the
 * Modelica Standard Library's characteristic and its break-away against
 * the closed-form maximum of g tanh(v/v_eps). */
#include "../unit/dm_runsim.h"
#include "../unit/dm_test.h"
#include "dm_dae.h"
#include "friction.h"

#define MODELS "models/"

/* The parameters of the test models (tests/models/friction_*.yaml). */
static const double FC = 80.0, FS = 100.0, VS = 0.01, V_EPS = 1e-3;
static const double SIGMA0 = 1e6, SIGMA1 = 0.0, V_ABS = 1e-6, MASS = 0.5;

static double stribeck(double v) {
  return FC + (FS - FC) * exp(-(v / VS) * (v / VS));
}

/* Runs a model; on failure reports and returns -1. */
static int run(dm_runsim *s, const char *model, const char *const *sets,
               size_t n_sets, const char *const *paths, size_t n_paths) {
  int rc = dm_runsim_run(s, model, sets, n_sets, paths, n_paths);
  CHECK(rc == 0, "%s: %s", model, s->err.msg);
  return rc ? -1 : 0;
}

static double last(const dm_runsim *s, size_t path) {
  return dm_runsim_at(s, s->n - 1, path);
}

/* Value of path at time t, linear between samples. */
static double at_time(const dm_runsim *s, size_t path, double t) {
  size_t k = 1;
  while (k + 1 < s->n && s->t[k] < t)
    k++;
  const double t0 = s->t[k - 1], t1 = s->t[k];
  const double w = (t - t0) / (t1 - t0);
  return (1 - w) * dm_runsim_at(s, k - 1, path) + w * dm_runsim_at(s, k, path);
}

/* ---- pushed piston: stick and slide ------------------------------------ */

static const char *const push_paths[] = {"piston.v", "piston.a.x",
                                         "piston.acc"};

/* Model 0 creeps at the velocity where g(v) tanh(v/v_eps) = F: between
 * v_eps atanh(F/Fs) (g <= Fs) and, below Fc, v_eps atanh(F/Fc) (g >= Fc).
 * Between Fc and Fs the creep must still stay within a few v_eps. The
 * force is ramped up slowly and held. */
static void test_stick_regularized(void) {
  const double forces[] = {0.5 * FC, 0.9 * FS};
  for (int k = 0; k < 2; k++) {
    const double F = forces[k];
    char force[96];
    snprintf(force, sizeof force,
             "push.F={type: ramp, to: %.17g N, duration: 0.1 s}", F);
    const char *sets[] = {force, "solver.t_end=0.3 s"};
    double v_end[2];
    const char *models[] = {MODELS "friction_push.yaml",
                            MODELS "friction_push_seal.yaml"};
    for (int m = 0; m < 2; m++) {
      dm_runsim s;
      if (run(&s, models[m], sets, 2, push_paths, 3))
        return;
      v_end[m] = last(&s, 0);
      dm_runsim_free(&s);
    }
    const double lo = V_EPS * atanh(F / FS);
    const double hi = F < FC ? V_EPS * atanh(F / FC) : 3 * V_EPS;
    printf("model 0, F = %g N held: creep %.4g mm/s, bounds [%.4g, %.4g] "
           "mm/s; mass + seal_friction %.4g mm/s\n",
           F, v_end[0] * 1e3, lo * 1e3, hi * 1e3, v_end[1] * 1e3);
    CHECK(v_end[0] >= lo && v_end[0] <= hi, "creep %g m/s outside [%g, %g]",
          v_end[0], lo, hi);
    CHECK(fabs(v_end[1] - v_end[0]) < 1e-6 * fabs(v_end[0]),
          "composition creeps at %g, friction_mass at %g", v_end[1], v_end[0]);
  }
}

/* LuGre sticks on its bristles: under a slowly rising force (dF/dt /
 * sigma0 << vs) the bristles follow dz/dx = 1 - sigma0 z / Fs, so
 *   x(F) = -(Fs/sigma0) ln(1 - F/Fs),
 * and once the force is held the body stops but for the creep of the
 * smoothed |v|: v = v_abs (F/Fs) / sqrt(1 - (F/Fs)^2). */
static void test_stick_lugre(void) {
  const double F = 0.9 * FS;
  char force[96];
  snprintf(force, sizeof force,
           "push.F={type: ramp, to: %.17g N, duration: 2 s}", F);
  /* damped bristles, so that no stick oscillation ratchets the body on
   * (the LuGre drift, Astrom and Canudas de Wit 2008) */
  const char *sets[] = {"piston.model=1", force, "solver.t_end=2.5 s",
                        "solver.dt_out=5 ms", "piston.sigma1=300 N*s/m"};
  dm_runsim s;
  if (run(&s, MODELS "friction_push.yaml", sets, 5, push_paths, 3))
    return;
  const double x_end = last(&s, 1), v_end = last(&s, 0);
  const double x_cf = -(FS / SIGMA0) * log(1 - F / FS);
  const double v_creep = V_ABS * (F / FS) / sqrt(1 - (F / FS) * (F / FS));
  printf("LuGre, F = %g N = 0.9 Fs: stuck at x = %.4g um (closed form %.4g "
         "um), v = %.3g um/s (creep of the |v| smoothing %.3g um/s)\n",
         F, x_end * 1e6, x_cf * 1e6, v_end * 1e6, v_creep * 1e6);
  CHECK(fabs(x_end - x_cf) < 0.02 * x_cf, "x %g, closed form %g", x_end, x_cf);
  CHECK(fabs(v_end - v_creep) < 0.1 * v_creep, "v %g, creep %g", v_end,
        v_creep);
  dm_runsim_free(&s);
}

/* Above Fs the body slides; once v >> vs the friction is Fc and the
 * acceleration (F - Fc)/m. Both models, both the friction_mass and the
 * composition mass + seal_friction + fixed (same trajectory). */
static void test_slide(void) {
  const double F = 1.2 * FS, a_cf = (F - FC) / MASS;
  for (int model = 0; model < 2; model++) {
    char mset[2][32];
    snprintf(mset[0], sizeof mset[0], "piston.model=%d", model);
    snprintf(mset[1], sizeof mset[1], "seal.model=%d", model);
    dm_runsim s[2];
    const char *models[] = {MODELS "friction_push.yaml",
                            MODELS "friction_push_seal.yaml"};
    for (int m = 0; m < 2; m++) {
      const char *sets[] = {mset[m], "push.F=120 N"};
      if (run(&s[m], models[m], sets, 2, push_paths, 3))
        return;
    }
    /* slope of v over the second half of the run */
    const size_t k1 = s[0].n / 2, k2 = s[0].n - 1;
    const double slope =
        (dm_runsim_at(&s[0], k2, 0) - dm_runsim_at(&s[0], k1, 0)) /
        (s[0].t[k2] - s[0].t[k1]);
    double dv = 0;
    for (size_t k = 0; k < s[0].n && k < s[1].n; k++)
      dv =
          fmax(dv, fabs(dm_runsim_at(&s[0], k, 0) - dm_runsim_at(&s[1], k, 0)));
    printf("model %d, F = %g N: a = %.9g m/s^2 (closed form (F - Fc)/m = %g), "
           "output a %.9g; |v(friction_mass) - v(mass + seal)| <= %.2g m/s\n",
           model, F, slope, a_cf, last(&s[0], 2), dv);
    CHECK(fabs(slope - a_cf) < 1e-6 * a_cf, "slope %g", slope);
    CHECK(fabs(last(&s[0], 2) - a_cf) < 1e-6 * a_cf, "a %g", last(&s[0], 2));
    CHECK(dv < 1e-6 * last(&s[0], 0), "trajectories differ by %g m/s", dv);
    CHECK(s[0].n == s[1].n, "sample counts %zu, %zu", s[0].n, s[1].n);
    dm_runsim_free(&s[0]);
    dm_runsim_free(&s[1]);
  }
}

/* With seal viscosity the body reaches v_T = (F - Fc)/sigma2 and
 * approaches it as exp(-t sigma2/m) once v >> vs. */
static void test_viscous(void) {
  const double F = 1.2 * FS, sigma2 = 50.0;
  const double v_T = (F - FC) / sigma2, tau = MASS / sigma2;
  for (int model = 0; model < 2; model++) {
    char mset[32];
    snprintf(mset, sizeof mset, "piston.model=%d", model);
    const char *sets[] = {mset, "push.F=120 N", "piston.sigma2=50 N*s/m"};
    dm_runsim s;
    if (run(&s, MODELS "friction_push.yaml", sets, 3, push_paths, 3))
      return;
    const double t1 = 0.02;
    const double ratio =
        (v_T - at_time(&s, 0, t1 + tau)) / (v_T - at_time(&s, 0, t1));
    printf("model %d, sigma2 = %g N*s/m: terminal v %.9g m/s (closed form "
           "%g), decay over tau = m/sigma2: %.6f (exp(-1) = %.6f)\n",
           model, sigma2, last(&s, 0), v_T, ratio, exp(-1.0));
    CHECK(fabs(last(&s, 0) - v_T) < 1e-6 * v_T, "v_T %g", last(&s, 0));
    CHECK(fabs(ratio - exp(-1.0)) < 1e-4, "decay ratio %g", ratio);
    dm_runsim_free(&s);
  }
}

/* A vertical piston (incl = 90 deg) under its own weight, LuGre: a light
 * one stays within the pre-sliding range, a heavy one (weight > Fs)
 * slides down at -(m g - Fc)/m. */
static void test_gravity(void) {
  const double g = 9.80665;
  const double masses[] = {3.0, 15.0};
  for (int k = 0; k < 2; k++) {
    const double m = masses[k], W = m * g;
    char mass[48];
    snprintf(mass, sizeof mass, "piston.m=%.17g kg", m);
    /* bristle damping (robust here: friction_mass uses its own velocity
     * state) so that the stick oscillation has died out at the end */
    const char *sets[] = {
        mass,         "piston.model=1",          "piston.incl=90 deg",
        "push.F=0 N", "piston.sigma1=300 N*s/m", "solver.t_end=1 s"};
    dm_runsim s;
    if (run(&s, MODELS "friction_push.yaml", sets, 6, push_paths, 3))
      return;
    if (W < FS) {
      printf("vertical piston, weight %.4g N < Fs: x = %.4g um, v = %.3g "
             "um/s at the end\n",
             W, last(&s, 1) * 1e6, last(&s, 0) * 1e6);
      CHECK(last(&s, 1) < 0 && last(&s, 1) > -2 * FS / SIGMA0,
            "x %g outside the pre-sliding range", last(&s, 1));
      CHECK(fabs(last(&s, 0)) < 10 * V_ABS, "v %g", last(&s, 0));
    } else {
      const double a_cf = -(W - FC) / m;
      printf("vertical piston, weight %.4g N > Fs: a = %.9g m/s^2 (closed "
             "form -(m g - Fc)/m = %.9g)\n",
             W, last(&s, 2), a_cf);
      CHECK(fabs(last(&s, 2) - a_cf) < 1e-6 * fabs(a_cf), "a %g", last(&s, 2));
    }
    dm_runsim_free(&s);
  }
}

/* A small force step on a LuGre friction_mass (F << Fs) rings on the
 * bristle spring: for |x| << Fs/sigma0 the law is linear,
 * m x'' + (sigma1 + sigma2) x' + sigma0 x = F, so x oscillates about
 * F/sigma0 at w_d = w_n sqrt(1 - zeta^2), w_n = sqrt(sigma0/m),
 * zeta = sigma1 / (2 sqrt(sigma0 m)), its swing (maximum - next minimum)
 * shrinking by exp(-zeta w_n T) per period T = 2 pi / w_d. */
static void test_ringdown(void) {
  const double F = 0.01, sigma1 = 100.0;
  const double wn = sqrt(SIGMA0 / MASS);
  const double zeta = sigma1 / (2 * sqrt(SIGMA0 * MASS));
  const double wd = wn * sqrt(1 - zeta * zeta), T = 2 * M_PI / wd;
  const char *sets[] = {"piston.model=1",          "push.F=0.01 N",
                        "piston.sigma1=100 N*s/m", "solver.t_end=25 ms",
                        "solver.dt_out=1 us",      "solver.rtol=1e-10",
                        "solver.atol=1e-10"};
  dm_runsim s;
  if (run(&s, MODELS "friction_push.yaml", sets, 7, push_paths, 3))
    return;
  /* extrema of x, refined by a parabola through three samples */
  double ext_t[16], ext_x[16];
  int ne = 0;
  for (size_t k = 1; k + 1 < s.n && ne < 16; k++) {
    const double a = dm_runsim_at(&s, k - 1, 1), b = dm_runsim_at(&s, k, 1),
                 c = dm_runsim_at(&s, k + 1, 1);
    if ((b > a && b >= c) || (b < a && b <= c)) {
      const double den = a - 2 * b + c;
      const double off = den != 0 ? 0.5 * (a - c) / den : 0;
      ext_t[ne] = s.t[k] + off * (s.t[k + 1] - s.t[k]);
      ext_x[ne] = b - 0.25 * (a - c) * off;
      ne++;
    }
  }
  CHECK(ne >= 8, "only %d extrema", ne);
  if (ne >= 8) {
    /* ext 0 is a maximum; swings of periods 0 and 3 */
    const double period = (ext_t[6] - ext_t[0]) / 3;
    const double decay =
        pow((ext_x[6] - ext_x[7]) / (ext_x[0] - ext_x[1]), 1.0 / 3);
    const double decay_cf = exp(-zeta * wn * T);
    printf("LuGre pre-sliding ring-down, F = %g N: period %.6g ms (closed "
           "form %.6g ms), swing decay per period %.5f (closed form %.5f), "
           "about %.5g um (F/sigma0 = %.5g um)\n",
           F, period * 1e3, T * 1e3, decay, decay_cf,
           0.5 * (ext_x[ne - 2] + ext_x[ne - 1]) * 1e6, F / SIGMA0 * 1e6);
    CHECK(fabs(period - T) < 1e-3 * T, "period %g, closed form %g", period, T);
    CHECK(fabs(decay - decay_cf) < 0.01 * decay_cf, "decay %g, closed form %g",
          decay, decay_cf);
    const double centre = 0.5 * (ext_x[ne - 2] + ext_x[ne - 1]);
    CHECK(fabs(centre - F / SIGMA0) < 0.01 * F / SIGMA0, "oscillation about %g",
          centre);
  }
  dm_runsim_free(&s);
}

/* ---- driven seal: pre-sliding, steady curve, reversal ------------------ */

static const char *const drive_paths[] = {"drive.a.x", "seal.v", "seal.F"};

/* For strokes much smaller than Fs/sigma0 the LuGre bristles do not slip:
 * F = -(sigma0 x + (sigma1 + sigma2) v), a linear spring-damper without
 * hysteresis; the deviation grows as sigma0 X / Fs. A stroke of 0.5 Fs /
 * sigma0 is no longer linear (the test can tell). */
static double presliding_dev(double X, double f) {
  char drive[96], dt[48];
  snprintf(drive, sizeof drive,
           "drive.x={type: sine, amplitude: %.17g m, frequency: %g Hz}", X, f);
  snprintf(dt, sizeof dt, "solver.dt_out=%.17g s", 1 / (200 * f));
  char tend[48];
  snprintf(tend, sizeof tend, "solver.t_end=%.17g s", 3 / f);
  const char *sets[] = {drive, dt, tend};
  dm_runsim s;
  if (run(&s, MODELS "friction_drive.yaml", sets, 3, drive_paths, 3))
    return 1;
  double dev = 0;
  for (size_t k = 0; k < s.n; k++) {
    const double lin =
        -(SIGMA0 * dm_runsim_at(&s, k, 0) + SIGMA1 * dm_runsim_at(&s, k, 1));
    dev = fmax(dev, fabs(dm_runsim_at(&s, k, 2) - lin));
  }
  dm_runsim_free(&s);
  return dev / (SIGMA0 * X);
}

static void test_presliding(void) {
  const double X = 0.2e-6, f = 20;
  const double dev = presliding_dev(X, f);
  const double dev_big = presliding_dev(0.5 * FS / SIGMA0, f);
  printf("LuGre pre-sliding, stroke %.2g um at %g Hz: max |F + sigma0 x + "
         "sigma1 v| = %.3g of sigma0 X (bound 2 sigma0 X / Fc = %.3g); "
         "stroke 0.5 Fs/sigma0: %.3g\n",
         X * 1e6, f, dev, 2 * SIGMA0 * X / FC, dev_big);
  CHECK(dev < 2 * SIGMA0 * X / FC, "pre-sliding deviation %g", dev);
  CHECK(dev_big > 0.1, "large stroke still linear (%g)", dev_big);
}

/* Driven at constant velocity v the seal settles on the steady friction
 * curve: F = -(g(v) + sigma2 v) for v >> v_eps (model 0) and for any v
 * (LuGre, up to the |v| smoothing: factor |v| / sqrt(v^2 + v_abs^2)). */
static void test_steady_curve(void) {
  const double vel[] = {1e-3, 4e-3, 1e-2, 2e-2, 0.1, 1.0, -7e-3, -0.3};
  const double sigma2 = 20.0;
  for (int model = 0; model < 2; model++) {
    double worst = 0;
    int n = 0;
    for (size_t i = 0; i < sizeof vel / sizeof vel[0]; i++) {
      const double v = vel[i];
      if (model == 0 && fabs(v) < 10 * V_EPS)
        continue; /* the regularized law is g tanh(v/v_eps) there */
      /* 20 mm of sliding: z settled. The ramp runs on past t_end: at its
       * end the prescribed velocity (the right derivative) is 0. */
      const double T = 0.02 / fabs(v);
      char drive[160], tend[48], mset[32];
      snprintf(drive, sizeof drive,
               "drive.x={type: ramp, from: %.17g m, to: %.17g m, start: "
               "%.17g s, duration: %.17g s}",
               -1e-3 * v, v * (T + 1e-3), -1e-3, T + 2e-3);
      snprintf(tend, sizeof tend, "solver.t_end=%.17g s", T);
      char dt[48];
      snprintf(dt, sizeof dt, "solver.dt_out=%.17g s", T / 100);
      snprintf(mset, sizeof mset, "seal.model=%d", model);
      const char *sets[] = {drive, tend, dt, mset, "seal.sigma2=20 N*s/m"};
      dm_runsim s;
      if (run(&s, MODELS "friction_drive.yaml", sets, 5, drive_paths, 3))
        return;
      double cf = copysign(stribeck(v), v) + sigma2 * v;
      if (model == 1)
        cf = stribeck(v) * v / hypot(v, V_ABS) + sigma2 * v;
      const double F = -last(&s, 2);
      const double e = fabs(F - cf) / fabs(cf);
      worst = fmax(worst, e);
      n++;
      CHECK(fabs(last(&s, 1) - v) < 1e-9, "velocity %g, driven %g", last(&s, 1),
            v);
      CHECK(e < 1e-5, "model %d, v = %g: F %g, g(v) + sigma2 v = %g", model, v,
            F, cf);
      dm_runsim_free(&s);
    }
    printf("model %d steady friction curve at %d velocities: worst |F - "
           "(g(v) + sigma2 v)| / F = %.2e\n",
           model, n, worst);
  }
}

/* Under a stroke X cos(w t) the friction force flips at each reversal.
 * Compared a distance d = 2 mm before the top (the same x on the way in
 * and out, |v| = w sqrt(X^2 - (X - d)^2)), the step is
 * 2 (g(v) + sigma2 v) -> 2 Fc: the same for any stroke and rate. */
static double reversal_step(const char *model_file, int model, double X,
                            double f, double *cf) {
  char drive[128], mset[32], dt[48], tend[48];
  snprintf(drive, sizeof drive,
           "drive.x={type: sine, amplitude: %.17g m, frequency: %g Hz, "
           "phase: %.17g}",
           X, f, M_PI / 2);
  snprintf(mset, sizeof mset, "seal.model=%d", model);
  snprintf(dt, sizeof dt, "solver.dt_out=%.17g s", 1 / (2000 * f));
  snprintf(tend, sizeof tend, "solver.t_end=%.17g s", 1.25 / f);
  const char *sets[] = {drive, mset, dt, tend};
  dm_runsim s;
  if (run(&s, model_file, sets, 4, drive_paths, 3))
    return NAN;
  const double w = 2 * M_PI * f, d = 2e-3;
  /* the top at t = 1/f: x = X - d at w t = 2 pi -+ acos((X - d)/X) */
  const double ph = acos((X - d) / X);
  const double t_in = (2 * M_PI - ph) / w, t_out = (2 * M_PI + ph) / w;
  const double v = w * sqrt(X * X - (X - d) * (X - d));
  *cf = 2 * stribeck(v);
  const double step = at_time(&s, 2, t_out) - at_time(&s, 2, t_in);
  dm_runsim_free(&s);
  return step;
}

static void test_reversal(void) {
  const double cases[][2] = {{10e-3, 1}, {5e-3, 1}, {10e-3, 3}};
  /* LuGre behind either kinematic source (model 0 there: see
   * test_reversal_pushed and docs/components/seal_friction.md) */
  const struct {
    const char *file, *source;
    int model;
  } runs[] = {{MODELS "friction_stroke.yaml", "motion_source", 1},
              {MODELS "friction_drive.yaml", "position_source", 1}};
  for (int r = 0; r < 2; r++) {
    double step[3], cf[3];
    for (int c = 0; c < 3; c++) {
      step[c] = reversal_step(runs[r].file, runs[r].model, cases[c][0],
                              cases[c][1], &cf[c]);
      CHECK(fabs(step[c] - cf[c]) < 2e-3 * cf[c],
            "model %d, X = %g, f = %g: step %g N, 2 g(v) = %g N", runs[r].model,
            cases[c][0], cases[c][1], step[c], cf[c]);
      CHECK(fabs(step[c] - 2 * FC) < 0.01 * 2 * FC, "step %g, 2 Fc %g", step[c],
            2 * FC);
    }
    printf("model %d (%s) force step at reversal: %.6g N (10 mm, 1 Hz), "
           "%.6g N (5 mm, 1 Hz), %.6g N (10 mm, 3 Hz); 2 g(v) = %.6g, "
           "%.6g, %.6g N; 2 Fc = %g N\n",
           runs[r].model, runs[r].source, step[0], step[1], step[2], cf[0],
           cf[1], cf[2], 2 * FC);
    CHECK(fabs(step[0] - step[1]) < 5e-3 * step[0],
          "step depends on the stroke: %g vs %g", step[0], step[1]);
    CHECK(fabs(step[0] - step[2]) < 5e-3 * step[0],
          "step depends on the rate: %g vs %g", step[0], step[2]);
  }
}

/* The same step on a body pushed to and fro by a sine force F0 sin(w t)
 * (friction_mass, so the velocity is the body's own state): between
 * passing v = +v1 before a reversal and v = -v1 after it, the friction
 * force on the body goes from -f(v1) to +f(v1), a step of
 * 2 g(v1) tanh(v1/v_eps) (model 0) or 2 g(v1) (LuGre, once the bristles
 * have settled), ~ 2 Fc for any F0. */
static double pushed_step(int model, double F0, double v1, double *cf) {
  char force[96], mset[32];
  snprintf(force, sizeof force,
           "push.F={type: sine, amplitude: %.17g N, frequency: 5 Hz}", F0);
  snprintf(mset, sizeof mset, "piston.model=%d", model);
  const char *sets[] = {force, mset, "piston.m=50 kg", "solver.t_end=0.5 s",
                        "solver.dt_out=0.05 ms"};
  const char *paths[] = {"piston.v", "piston.F"};
  dm_runsim s;
  if (run(&s, MODELS "friction_push.yaml", sets, 5, paths, 2))
    return NAN;
  /* after t = 0.1 s: the first downward crossing of +v1, then of -v1 */
  double t1 = NAN, t2 = NAN;
  for (size_t k = 1; k < s.n; k++) {
    const double a = dm_runsim_at(&s, k - 1, 0), b = dm_runsim_at(&s, k, 0);
    if (s.t[k] < 0.1)
      continue;
    if (isnan(t1) && a >= v1 && b < v1)
      t1 = s.t[k - 1] + (a - v1) / (a - b) * (s.t[k] - s.t[k - 1]);
    else if (!isnan(t1) && a >= -v1 && b < -v1) {
      t2 = s.t[k - 1] + (a + v1) / (a - b) * (s.t[k] - s.t[k - 1]);
      break;
    }
  }
  CHECK(!isnan(t2), "no reversal found (F0 = %g N)", F0);
  const double step = at_time(&s, 1, t2) - at_time(&s, 1, t1);
  *cf = 2 * stribeck(v1) * (model == 0 ? tanh(v1 / V_EPS) : 1.0);
  dm_runsim_free(&s);
  return step;
}

static void test_reversal_pushed(void) {
  /* the LuGre bristles settle within a few Fs/sigma0 of sliding after the
   * reversal: v1^2 / (2 a) must exceed that (here 0.8 mm or more) */
  const double v1 = 0.15;
  for (int model = 0; model < 2; model++) {
    double cf[2];
    const double s1 = pushed_step(model, 400, v1, &cf[0]);
    const double s2 = pushed_step(model, 800, v1, &cf[1]);
    printf("model %d, body pushed by F0 sin(2 pi 5 t): friction step from "
           "v = +%g to -%g m/s: %.6g N (F0 = 400 N), %.6g N (F0 = 800 N); "
           "closed form %.6g N\n",
           model, v1, v1, s1, s2, cf[0]);
    CHECK(fabs(s1 - cf[0]) < 1e-4 * cf[0], "step %g, closed form %g", s1,
          cf[0]);
    CHECK(fabs(s2 - cf[1]) < 1e-4 * cf[1], "step %g, closed form %g", s2,
          cf[1]);
  }
}

/* ---- Jacobians at and around v = 0 ------------------------------------- */

static int jac_net(dm_registry *reg, const char *yaml, dm_model **m,
                   dm_netlist **net) {
  const char *path = "/tmp/dm_test_friction_jac.yaml";
  FILE *f = fopen(path, "w");
  if (!f)
    return -1;
  fputs(yaml, f);
  fclose(f);
  dm_error err = {0};
  int rc = dm_model_load(path, reg, NULL, 0, m, &err);
  if (!rc)
    rc = dm_netlist_build_ex(*m, DM_NETLIST_NO_MATCHING, net, &err);
  CHECK(rc == 0, "%s", err.msg);
  remove(path);
  return rc;
}

static void test_jacobian_v0(void) {
  dm_registry *reg;
  dm_error err = {0};
  CHECK(dm_registry_new(&reg, &err) == 0 && dm_builtin_register(reg, &err) == 0,
        "%s", err.msg);
  const double vs[] = {0,     V_ABS,  -V_ABS, 10 * V_ABS, -10 * V_ABS,
                       V_EPS, -V_EPS, VS,     -0.3 * VS};
  const double zs[] = {0, 0.5, -0.5, 0.99, -0.99};
  double worst[2][2] = {{0}};
  int outside = 0, fails = 0;
  for (int shape = 0; shape < 2; shape++) /* Gaussian, exponential */
    for (int type = 0; type < 2; type++)
      for (int model = 0; model < 2; model++) {
        char yaml[256];
        if (type == 0)
          snprintf(yaml, sizeof yaml,
                   "components:\n  dut: {type: seal_friction, model: %d, "
                   "stribeck: %d}\nconnections:\n  n0: [dut.a]\n  n1: "
                   "[dut.b]\n",
                   model, shape);
        else
          snprintf(yaml, sizeof yaml,
                   "components:\n  dut: {type: friction_mass, m: 0.5 kg, "
                   "model: %d, stribeck: %d, incl: 30 deg}\nconnections:\n  "
                   "n0: [dut.a]\n",
                   model, shape);
        dm_model *m = NULL;
        dm_netlist *net = NULL;
        if (jac_net(reg, yaml, &m, &net)) {
          dm_model_free(m);
          continue;
        }
        for (size_t i = 0; i < sizeof vs / sizeof vs[0]; i++)
          for (size_t j = 0; j < sizeof zs / sizeof zs[0]; j++) {
            const double cjs[] = {0.0, 1.0, 1e3};
            for (int c = 0; c < 3; c++) {
              /* the FD step of a velocity is cj 1e-9 m/s: resolve v_abs.
               * At v = 0 the exponential curve has its kink (f is C1, not
               * C2): there a difference of step 1e-6 m/s is biased by
               * (Fs - Fc) h / (Fs vs) = 2e-5, so only cj = 0 and 1 */
              if (c == 2 && (vs[i] != 0 || shape == 1))
                continue;
              double y[3] = {1e-3, 0, 0}, yp[3] = {0};
              if (type == 0) {
                yp[0] = vs[i] + 0.2; /* both ends moving */
                yp[1] = 0.2;
                y[2] = zs[j] * FS / SIGMA0;
              } else {
                y[1] = vs[i];
                yp[0] = vs[i];
                y[2] = zs[j] * FS / SIGMA0;
              }
              if (model == 0)
                y[2] = 0;
              dm_jac_report r;
              int rc = dm_dae_check_instance(net, 0, 0.0, y, yp, cjs[c], &r);
              CHECK(rc == 0, "callback returned %d", rc);
              worst[type][model] = fmax(worst[type][model], r.max_err);
              outside += r.outside;
              if (r.max_err >= 1e-6 && fails++ < 5)
                printf("  %s model %d stribeck %d, v = %g, z = %g Fs/sigma0, "
                       "cj = %g: error %.3g at (%d, %d): analytic %g, FD %g\n",
                       type ? "friction_mass" : "seal_friction", model, shape,
                       vs[i], zs[j], cjs[c], r.max_err, r.row, r.col,
                       r.analytic, r.fd);
            }
          }
        dm_netlist_free(net);
        dm_model_free(m);
      }
  printf("Jacobians around v = 0 (|v| <= vs, |z| <= 0.99 Fs/sigma0, both "
         "Stribeck shapes): "
         "seal_friction %.2e / %.2e, friction_mass %.2e / %.2e (model 0 / "
         "1), %d entries outside the pattern\n",
         worst[0][0], worst[0][1], worst[1][0], worst[1][1], outside);
  for (int type = 0; type < 2; type++)
    for (int model = 0; model < 2; model++)
      CHECK(worst[type][model] < 1e-6, "type %d model %d: Jacobian error %g",
            type, model, worst[type][model]);
  CHECK(outside == 0, "%d nonzeros outside the pattern", outside);
  dm_registry_free(reg);
}

/* ---- the exponential Stribeck curve (stribeck: 1) ---------------------- */

/* The Modelica Standard Library's friction characteristic (its Friction
 * example: F_Coulomb 5 N, F_Stribeck 10 N, fexp 2 s/m, F_prop 1 N*s/m),
 * written as that library writes it:
 *   F(v) = sign(v) (F_Coulomb + F_prop |v| + F_Stribeck exp(-fexp |v|)),
 * against the seal driven at constant velocity with Fc = 5 N, Fs = 15 N,
 * vs = 1/fexp = 0.5 m/s, sigma2 = 1 N*s/m and stribeck: 1, both models
 * (LuGre up to its |v| smoothing, a factor 1 - 1e-12 here). */
static double msl_friction(double v) {
  const double F_Coulomb = 5, F_Stribeck = 10, fexp = 2, F_prop = 1;
  return copysign(
      F_Coulomb + F_prop * fabs(v) + F_Stribeck * exp(-fexp * fabs(v)), v);
}

static void test_stribeck_exp_curve(void) {
  const double vel[] = {0.02, 0.1, 0.5, 1.0, 2.0, 5.0, -0.3};
  for (int model = 0; model < 2; model++) {
    double worst = 0, gap = 0;
    for (size_t i = 0; i < sizeof vel / sizeof vel[0]; i++) {
      const double v = vel[i];
      const double T = 0.05 / fabs(v);
      char drive[160], tend[48], dt[48], mset[32];
      snprintf(drive, sizeof drive,
               "drive.x={type: ramp, from: %.17g m, to: %.17g m, start: "
               "%.17g s, duration: %.17g s}",
               -1e-3 * v, v * (T + 1e-3), -1e-3, T + 2e-3);
      snprintf(tend, sizeof tend, "solver.t_end=%.17g s", T);
      snprintf(dt, sizeof dt, "solver.dt_out=%.17g s", T / 100);
      snprintf(mset, sizeof mset, "seal.model=%d", model);
      const char *sets[] = {drive,
                            tend,
                            dt,
                            mset,
                            "seal.Fc=5 N",
                            "seal.Fs=15 N",
                            "seal.vs=0.5 m/s",
                            "seal.sigma2=1 N*s/m",
                            "seal.stribeck=1"};
      dm_runsim s;
      if (run(&s, MODELS "friction_drive.yaml", sets, 9, drive_paths, 3))
        return;
      const double F = -last(&s, 2), cf = msl_friction(v);
      /* the Gaussian curve with the same Fc, Fs, vs, for contrast */
      const double gauss =
          copysign(5 + 10 * exp(-(v / 0.5) * (v / 0.5)), v) + 1 * v;
      const double e = fabs(F - cf) / fabs(cf);
      worst = fmax(worst, e);
      gap = fmax(gap, fabs(gauss - cf) / fabs(cf));
      CHECK(e < 1e-6, "model %d, v = %g m/s: F %.9g N, MSL curve %.9g N", model,
            v, F, cf);
      dm_runsim_free(&s);
    }
    printf("stribeck 1 (exponential), model %d, the MSL Friction example's "
           "curve at %zu velocities: worst |F - F_MSL| / F_MSL = %.2e (the "
           "Gaussian differs by up to %.0f %%)\n",
           model, sizeof vel / sizeof vel[0], worst, 100 * gap);
  }
}

/* Break-away of the regularized model under a slowly rising force: the
 * body creeps on the rising branch of f(v) = g(v) tanh(v/v_eps) and
 * breaks away where the force reaches its maximum, at the velocity v*
 * that maximizes f. For the exponential curve g falls at once, with
 * slope -(Fs - Fc)/vs, so the break-away force is lower than the
 * Gaussian's (whose g is flat at v = 0). The maximum of the closed form
 * (golden section) against the push at the moment the creep passes v*. */
static double f0_shape(double v, int shape) {
  const double u = shape ? v / VS : (v / VS) * (v / VS);
  return (FC + (FS - FC) * exp(-u)) * tanh(v / V_EPS);
}

static void test_stribeck_breakaway(void) {
  for (int shape = 0; shape < 2; shape++) {
    double a = 0, b = 10 * V_EPS;
    for (int i = 0; i < 200; i++) { /* golden section for the maximum */
      const double c = b - 0.618033988749895 * (b - a),
                   d = a + 0.618033988749895 * (b - a);
      if (f0_shape(c, shape) > f0_shape(d, shape))
        b = d;
      else
        a = c;
    }
    const double vstar = 0.5 * (a + b), fmax_cf = f0_shape(vstar, shape);
    char sh[32];
    snprintf(sh, sizeof sh, "piston.stribeck=%d", shape);
    const char *sets[] = {
        sh, "push.F={type: ramp, from: 80 N, to: 110 N, duration: 3 s}",
        "solver.t_end=3 s", "solver.dt_out=0.2 ms"};
    const char *paths[] = {"piston.v", "push.F"};
    dm_runsim s;
    if (run(&s, MODELS "friction_push.yaml", sets, 4, paths, 2))
      return;
    double Fb = NAN;
    for (size_t k = 1; k < s.n && isnan(Fb); k++) {
      const double v0 = dm_runsim_at(&s, k - 1, 0), v1 = dm_runsim_at(&s, k, 0);
      if (v0 < vstar && v1 >= vstar) {
        const double w = (vstar - v0) / (v1 - v0);
        Fb = (1 - w) * dm_runsim_at(&s, k - 1, 1) + w * dm_runsim_at(&s, k, 1);
      }
    }
    printf("stribeck %d: break-away of model 0 under a 10 N/s ramp at %.5f N "
           "(closed-form maximum of g tanh(v/v_eps): %.5f N at v* = %.4g "
           "mm/s)\n",
           shape, Fb, fmax_cf, vstar * 1e3);
    CHECK(fabs(Fb - fmax_cf) < 1e-3 * fmax_cf,
          "break-away %g N, closed form %g", Fb, fmax_cf);
    dm_runsim_free(&s);
  }
}

/* The law itself at and around the kink of exp(-|v|/vs): continuous,
 * dg/dv its one-sided slopes -+(Fs - Fc)/vs next to 0 and 0 at 0, and
 * exactly Fc beyond |v|/vs = 36. */
static void test_stribeck_exp_law(void) {
  const double p[DM_FRICTION_NPARAMS] = {
      [DM_FRICTION_P_MODEL] = 0,     [DM_FRICTION_P_FC] = FC,
      [DM_FRICTION_P_FS] = FS,       [DM_FRICTION_P_VS] = VS,
      [DM_FRICTION_P_V_EPS] = V_EPS, [DM_FRICTION_P_SIGMA0] = SIGMA0,
      [DM_FRICTION_P_V_ABS] = V_ABS, [DM_FRICTION_P_STRIBECK] = 1};
  const dm_friction_law law = dm_friction_from_params(p);
  dm_error err = {0};
  CHECK(dm_friction_check(&law, &err) == 0, "%s", err.msg);
  double dg;
  CHECK(dm_friction_stribeck(&law, 0, &dg) == FS && dg == 0, "g(0) %g, %g",
        dm_friction_stribeck(&law, 0, NULL), dg);
  const double h = 1e-9;
  const double gp = dm_friction_stribeck(&law, h, &dg);
  CHECK(fabs(gp - (FC + (FS - FC) * exp(-h / VS))) < 1e-12 &&
            fabs(dg + (FS - FC) / VS * exp(-h / VS)) < 1e-9,
        "g(0+) %g, slope %g", gp, dg);
  dm_friction_stribeck(&law, -h, &dg);
  CHECK(fabs(dg - (FS - FC) / VS * exp(-h / VS)) < 1e-9, "slope at 0- %g", dg);
  CHECK(dm_friction_stribeck(&law, 37 * VS, &dg) == FC && dg == 0,
        "beyond the cut");
  double pb[DM_FRICTION_NPARAMS];
  memcpy(pb, p, sizeof pb);
  pb[DM_FRICTION_P_STRIBECK] = 2;
  const dm_friction_law bad = dm_friction_from_params(pb);
  CHECK(dm_friction_check(&bad, &err) != 0 && strstr(err.msg, "stribeck"),
        "stribeck 2 accepted: %s", err.msg);
}

int main(void) {
  test_stick_regularized();
  test_stick_lugre();
  test_slide();
  test_viscous();
  test_gravity();
  test_ringdown();
  test_presliding();
  test_steady_curve();
  test_reversal();
  test_reversal_pushed();
  test_jacobian_v0();
  test_stribeck_exp_law();
  test_stribeck_exp_curve();
  test_stribeck_breakaway();
  return dm_test_end();
}

/* The fixed-step BDF2 (solver.method fixed, core/dm_fixed.c): second order
 * against closed forms (halving h divides the error by 4), the same steps
 * through co-simulation (dm_sim_step) as through a run, and the monotube
 * at 10 Hz at a stated step with a stated peak-force error against the
 * variable-step reference. */
#include "dm_runsim.h"
#include "dm_sim.h"
#include "dm_test.h"

#define MODELS "models/"

/* max |x - x0 cos wt| over 2 periods of the undamped oscillator (period
 * 1 s), and max |v - 10 exp(-25 t)| of the mass-damper decay over 0.2 s,
 * at fixed steps of h. */
static void fixed_errors(const char *h, double *e_osc, double *e_msd) {
  char hs[64];
  snprintf(hs, sizeof hs, "solver.h=%s", h);
  const char *sets[] = {"solver.method=fixed", hs, "solver.t_end=2 s",
                        "solver.dt_out=20 ms"};
  const char *po[] = {"body.a.x"};
  dm_runsim s;
  int rc = dm_runsim_run(&s, MODELS "mass_spring.yaml", sets, 4, po, 1);
  CHECK(rc == 0, "%s", s.err.msg);
  *e_osc = 0;
  for (size_t k = 0; !rc && k < s.n; k++)
    *e_osc = fmax(*e_osc,
                  fabs(dm_runsim_at(&s, k, 0) - 0.01 * cos(2 * M_PI * s.t[k])));
  CHECK(rc || s.n == 101, "samples %zu", s.n);
  dm_runsim_free(&s);
  const char *sd[] = {"solver.method=fixed", hs, "solver.dt_out=10 ms"};
  const char *pd[] = {"body.v", "damper.f", "ground.F"};
  rc = dm_runsim_run(&s, MODELS "msd_decay.yaml", sd, 3, pd, 3);
  CHECK(rc == 0, "%s", s.err.msg);
  *e_msd = 0;
  double bal = 0;
  for (size_t k = 0; !rc && k < s.n; k++) {
    *e_msd =
        fmax(*e_msd, fabs(dm_runsim_at(&s, k, 0) - 10 * exp(-25 * s.t[k])));
    bal = fmax(bal, fabs(dm_runsim_at(&s, k, 1) + dm_runsim_at(&s, k, 2)));
  }
  /* the algebraic balance holds at every step (Newton to 1e-8 of 100 N) */
  CHECK(bal < 1e-5, "ground reaction mismatch %g N", bal);
  dm_runsim_free(&s);
}

static void test_order(void) {
  static const char *const hs[] = {"2 ms", "1 ms", "0.5 ms", "0.25 ms"};
  double eo[4], ed[4];
  for (int i = 0; i < 4; i++)
    fixed_errors(hs[i], &eo[i], &ed[i]);
  for (int i = 0; i < 4; i++)
    printf("h = %-6s oscillator error %.4g m, decay error %.4g m/s%s\n", hs[i],
           eo[i], ed[i], i ? "" : " (ratios below)");
  for (int i = 1; i < 4; i++) {
    double ro = eo[i - 1] / eo[i], rd = ed[i - 1] / ed[i];
    printf("  %s -> %s: ratio %.3f (oscillator), %.3f (decay)\n", hs[i - 1],
           hs[i], ro, rd);
    /* second order: 4 for a halved step */
    CHECK(ro > 3.6 && ro < 4.4, "oscillator ratio %g", ro);
    CHECK(rd > 3.6 && rd < 4.4, "decay ratio %g", rd);
  }
}

/* Co-simulation steps of 2 ms land on the same 1 ms steps as a run with
 * dt_out = 2 ms: the same numbers. */
static void test_cosim(void) {
  const char *sets[] = {"solver.method=fixed", "solver.h=1 ms",
                        "solver.t_end=1 s", "solver.dt_out=2 ms"};
  const char *po[] = {"body.a.x"};
  dm_runsim r;
  int rc = dm_runsim_run(&r, MODELS "mass_spring.yaml", sets, 4, po, 1);
  CHECK(rc == 0, "%s", r.err.msg);
  dm_sim *s = NULL;
  dm_error err = {0};
  CHECK(dm_sim_open(dm_builtin_register, MODELS "mass_spring.yaml", sets, 4, &s,
                    &err) == DM_OK,
        "%s", err.msg);
  int hx;
  CHECK(s && dm_sim_output(s, "body.a.x", &hx, &err) == DM_OK, "%s", err.msg);
  CHECK(s && dm_sim_start(s, 0.0, &err) == DM_OK, "%s", err.msg);
  double worst = 0;
  for (size_t k = 1; s && !rc && k < r.n; k++) {
    double x;
    if (dm_sim_step(s, r.t[k], &err) || dm_sim_read(s, &hx, 1, &x, &err)) {
      CHECK(0, "step to %g: %s", r.t[k], err.msg);
      break;
    }
    worst = fmax(worst, fabs(x - dm_runsim_at(&r, k, 0)));
  }
  dm_sim_stats st;
  if (s)
    dm_sim_stats_get(s, &st);
  CHECK(s && st.steps == 1000, "steps %ld", s ? st.steps : 0);
  CHECK(worst == 0.0, "co-simulation differs from the run by %g m", worst);
  dm_sim_close(s);
  dm_runsim_free(&r);
}

/* Peak forces of the last cycle (0.4 .. 0.5 s) of a 10 Hz, 10 mm stroke. */
static int monotube_peaks(const char *const *sets, size_t n, double *fmax_,
                          double *fmin_, long *steps) {
  const char *p[] = {"dyno.F"};
  dm_runsim s;
  int rc = dm_runsim_run(&s, "../models/monotube.yaml", sets, n, p, 1);
  CHECK(rc == 0, "%s", s.err.msg);
  *fmax_ = -HUGE_VAL;
  *fmin_ = HUGE_VAL;
  for (size_t k = 0; !rc && k < s.n; k++)
    if (s.t[k] >= 0.4 - 1e-9) {
      *fmax_ = fmax(*fmax_, dm_runsim_at(&s, k, 0));
      *fmin_ = fmin(*fmin_, dm_runsim_at(&s, k, 0));
    }
  *steps = s.st.steps;
  dm_runsim_free(&s);
  return rc;
}

static void test_monotube(void) {
  const char *ref[] = {
      "dyno.x={type: sine, amplitude: 10 mm, frequency: 10 Hz}",
      "solver.t_end=0.5 s", "solver.dt_out=0.05 ms", "solver.rtol=1e-9",
      "solver.atol=1e-9"};
  const char *fx[] = {"dyno.x={type: sine, amplitude: 10 mm, frequency: 10 Hz}",
                      "solver.t_end=0.5 s", "solver.dt_out=1 ms",
                      "solver.method=fixed", "solver.h=1 ms"};
  double rmax, rmin, fmax_, fmin_;
  long rs, fs;
  if (monotube_peaks(ref, 5, &rmax, &rmin, &rs) ||
      monotube_peaks(fx, 5, &fmax_, &fmin_, &fs))
    return;
  printf("monotube 10 Hz, 10 mm: peak forces %.3f / %.3f N (variable steps, "
         "rtol 1e-9, %ld steps), %.3f / %.3f N (fixed h = 1 ms, %ld steps)\n",
         rmax, rmin, rs, fmax_, fmin_, fs);
  /* stated in docs/realtime.md: within 0.5 N (4e-4 of the peak) at 1 ms */
  CHECK(fabs(fmax_ - rmax) < 0.5, "rebound peak off by %g N", fmax_ - rmax);
  CHECK(fabs(fmin_ - rmin) < 0.5, "compression peak off by %g N", fmin_ - rmin);
  /* 500 steps of 1 ms, and those the start from rest split */
  CHECK(fs >= 500 && fs < 1000, "steps %ld", fs);
}

static void test_bad(void) {
  const char *sets[] = {"solver.method=fixed", "solver.h=0"};
  dm_runsim s;
  int rc = dm_runsim_run(&s, MODELS "mass_spring.yaml", sets, 2, NULL, 0);
  CHECK(rc == DM_EINPUT && strstr(s.err.msg, "solver: h (the fixed step) "
                                             "must be positive"),
        "%d %s", rc, s.err.msg);
  dm_runsim_free(&s);
  const char *sets2[] = {"solver.method=fixed", "solver.max_newton=0"};
  rc = dm_runsim_run(&s, MODELS "mass_spring.yaml", sets2, 2, NULL, 0);
  CHECK(rc == DM_EINPUT && strstr(s.err.msg, "max_newton must be a whole"),
        "%d %s", rc, s.err.msg);
  dm_runsim_free(&s);
}

int main(void) {
  test_order();
  test_cosim();
  test_monotube();
  test_bad();
  return dm_test_end();
}

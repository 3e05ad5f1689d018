/* end_stop against closed forms: the penetration peak of a body dropped on
 * a linear stop, v0 sqrt(m/k), and on a power-law stop, and the contact
 * duration pi sqrt(m/k); energy conservation without damping (rebound at
 * the impact speed, also between two stops); the Hunt-Crossley coefficient
 * of restitution (exact relation in alpha v0, ~ 1 - 2/3 alpha v0),
 * falling with the damping; a stop that never pulls, even when withdrawn
 * faster than 1/alpha; and the Jacobian at and around contact onset. */
#include "../unit/dm_runsim.h"
#include "../unit/dm_test.h"
#include "dm_dae.h"

#define MODELS "models/"

static const char *const drop_paths[] = {"body.a.x", "body.v", "stop.F",
                                         "stop.penetration", "stop.in_contact"};

typedef struct drop {
  double pen_max; /* largest penetration, refined by a parabola */
  double v_end;   /* velocity at the end (after the bounce) */
  double t_contact;
  double F_min; /* smallest contact force seen */
  int ok;
} drop;

static drop run_drop(const char *const *sets, size_t n_sets) {
  drop d = {0};
  dm_runsim s;
  int rc = dm_runsim_run(&s, MODELS "end_stop_drop.yaml", sets, n_sets,
                         drop_paths, 5);
  CHECK(rc == 0, "%s", s.err.msg);
  if (rc)
    return d;
  size_t kmax = 0;
  d.F_min = HUGE_VAL;
  for (size_t k = 0; k < s.n; k++) {
    if (dm_runsim_at(&s, k, 3) > dm_runsim_at(&s, kmax, 3))
      kmax = k;
    d.F_min = fmin(d.F_min, dm_runsim_at(&s, k, 2));
    if (k > 0 && dm_runsim_at(&s, k, 4) > 0.5)
      d.t_contact += s.t[k] - s.t[k - 1];
  }
  d.pen_max = dm_runsim_at(&s, kmax, 3);
  if (kmax > 0 && kmax + 1 < s.n) {
    const double a = dm_runsim_at(&s, kmax - 1, 3), b = d.pen_max,
                 c = dm_runsim_at(&s, kmax + 1, 3);
    const double den = a - 2 * b + c;
    if (den != 0)
      d.pen_max = b - 0.125 * (a - c) * (a - c) / den;
  }
  d.v_end = dm_runsim_at(&s, s.n - 1, 1);
  d.ok = 1;
  dm_runsim_free(&s);
  return d;
}

/* Linear contact, no damping: x = -(v0/w) sin(w t) in contact,
 * w = sqrt(k/m): peak v0 sqrt(m/k), duration pi sqrt(m/k), and the body
 * leaves at the impact speed. */
static void test_linear_drop(void) {
  const double cases[][3] = {{1e6, 1.0, 1.0}, {4e6, 2.0, 1.0}, {1e5, 0.5, 3}};
  for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
    const double k = cases[i][0], v0 = cases[i][1], m = cases[i][2];
    char ks[48], vs[48], ms[48];
    snprintf(ks, sizeof ks, "stop.k_c=%.17g N/m", k);
    snprintf(vs, sizeof vs, "body.v0=%.17g m/s", -v0);
    snprintf(ms, sizeof ms, "body.m=%.17g kg", m);
    const char *sets[] = {ks, vs, ms, "solver.t_end=40 ms"};
    drop d = run_drop(sets, 4);
    if (!d.ok)
      return;
    const double pen_cf = v0 * sqrt(m / k), t_cf = M_PI * sqrt(m / k);
    printf("linear stop k = %g N/m, m = %g kg, v0 = %g m/s: penetration "
           "%.7g mm (v0 sqrt(m/k) = %.7g mm), contact %.4g ms (pi sqrt(m/k) "
           "= %.4g ms), rebound %.9g m/s\n",
           k, m, v0, d.pen_max * 1e3, pen_cf * 1e3, d.t_contact * 1e3,
           t_cf * 1e3, d.v_end);
    CHECK(fabs(d.pen_max - pen_cf) < 1e-4 * pen_cf, "penetration %g vs %g",
          d.pen_max, pen_cf);
    /* sampled every 10 us */
    CHECK(fabs(d.t_contact - t_cf) < 2e-5, "contact %g vs %g s", d.t_contact,
          t_cf);
    CHECK(fabs(d.v_end - v0) < 1e-6 * v0, "rebound %g, impact %g", d.v_end, v0);
  }
}

/* Power law F = k_c d_ref (d/d_ref)^e: m v0^2 / 2 = k_c d_ref^(1-e)
 * d^(e+1) / (e+1) at the peak. Energy conserved without damping. */
static void test_power_drop(void) {
  const double es[] = {1.5, 2.5};
  for (size_t i = 0; i < 2; i++) {
    const double e = es[i], k = 1e6, dref = 1e-3, m = 1, v0 = 1;
    char est[48];
    snprintf(est, sizeof est, "stop.e=%.17g", e);
    const char *sets[] = {est, "stop.d_ref=1 mm", "solver.t_end=40 ms"};
    drop d = run_drop(sets, 3);
    if (!d.ok)
      return;
    const double pen_cf =
        pow((e + 1) * m * v0 * v0 / (2 * k * pow(dref, 1 - e)), 1 / (e + 1));
    printf("power-law stop e = %g: penetration %.7g mm (closed form %.7g "
           "mm), rebound %.9g m/s\n",
           e, d.pen_max * 1e3, pen_cf * 1e3, d.v_end);
    CHECK(fabs(d.pen_max - pen_cf) < 1e-4 * pen_cf, "penetration %g vs %g",
          d.pen_max, pen_cf);
    CHECK(fabs(d.v_end - v0) < 1e-6 * v0, "rebound %g", d.v_end);
  }
}

/* Hunt-Crossley, m d'' = -k d^e (1 + alpha d'): with d as the independent
 * variable, m v dv / (1 + alpha v) = -k d^e dd, so in and out of contact
 *   p - ln(1 + p) = -q - ln(1 - q),   p = alpha v0, q = alpha v_out,
 * whatever k, m and e: the restitution q/p depends on alpha v0 alone,
 * ~ 1 - 2/3 alpha v0 for small alpha v0 (Hunt and Crossley 1975), and
 * falls as alpha grows. */
static double hc_restitution(double p) {
  const double lhs = p - log1p(p);
  double lo = 0, hi = 1;
  for (int i = 0; i < 200; i++) {
    const double q = 0.5 * (lo + hi);
    if (-q - log1p(-q) < lhs)
      lo = q;
    else
      hi = q;
  }
  return 0.5 * (lo + hi) / p;
}

static void test_restitution(void) {
  const double alphas[] = {0.003, 0.01, 0.03, 0.1, 0.3, 1.0, 3.0};
  const size_t n = sizeof alphas / sizeof alphas[0];
  const char *exps[] = {"stop.e=1", "stop.e=1.5"};
  for (int ie = 0; ie < 2; ie++) {
    double prev = 1.0, worst = 0;
    for (size_t i = 0; i < n; i++) {
      char as[48];
      snprintf(as, sizeof as, "stop.alpha_c=%.17g s/m", alphas[i]);
      const char *sets[] = {as, exps[ie], "solver.t_end=40 ms"};
      drop d = run_drop(sets, 3);
      if (!d.ok)
        return;
      const double er = d.v_end / 1.0, cf = hc_restitution(alphas[i]);
      printf("%s, alpha_c = %g s/m, v0 = 1 m/s: restitution %.6f (closed "
             "form %.6f, first order %.6f), smallest force %.3g N\n",
             exps[ie], alphas[i], er, cf, 1 - 2.0 / 3.0 * alphas[i], d.F_min);
      CHECK(er < prev, "restitution does not fall: %g", er);
      CHECK(fabs(er - cf) < 1e-4, "restitution %g, closed form %g", er, cf);
      CHECK(d.F_min >= 0, "the stop pulled: %g N", d.F_min);
      worst = fmax(worst, fabs(er - cf));
      prev = er;
    }
    printf("%s: worst |restitution - closed form| %.2e over alpha v0 in "
           "[%g, %g]\n",
           exps[ie], worst, alphas[0], alphas[n - 1]);
  }
}

/* Pulled out of the stop faster than 1/alpha_c, the Hunt-Crossley factor
 * 1 + alpha_c d' would turn negative: the clipped stop lets go without
 * pulling. A motion_source withdraws the body at 5 m/s from 1 mm
 * penetration, alpha_c = 1 s/m. */
static void test_no_pull(void) {
  const char *sets[] = {"stop.alpha_c=1 s/m", "solver.t_end=1 ms",
                        "solver.dt_out=1 us"};
  const char *paths[] = {"stop.F", "stop.penetration", "drive.F"};
  dm_runsim s;
  int rc = dm_runsim_run(&s, MODELS "end_stop_pull.yaml", sets, 3, paths, 3);
  CHECK(rc == 0, "%s", s.err.msg);
  if (rc)
    return;
  double F_min = HUGE_VAL, bal = 0;
  for (size_t k = 0; k < s.n; k++) {
    F_min = fmin(F_min, dm_runsim_at(&s, k, 0));
    bal = fmax(bal, fabs(dm_runsim_at(&s, k, 0) + dm_runsim_at(&s, k, 2)));
  }
  printf("withdrawn at 5 m/s = 5/alpha_c from 1 mm: smallest stop force "
         "%.3g N (unclipped k d (1 - 5) = %.4g N at the start), actuator "
         "balance %.2g N\n",
         F_min, 1e6 * 1e-3 * (1 - 5.0), bal);
  CHECK(F_min >= 0, "the stop pulled: %g N", F_min);
  CHECK(dm_runsim_at(&s, s.n - 1, 1) == 0, "still in contact at the end");
  CHECK(bal < 1e-6, "actuator and stop forces differ by %g N", bal);
  dm_runsim_free(&s);
}

/* Two-sided: between s_min = 0 and s_max = 10 mm without damping the body
 * bounces from stop to stop at 1 m/s; each stop penetrated by
 * v0 sqrt(m/k) = 1 mm, pushing at the bump stop and pulling at the
 * rebound stop. */
static void test_travel(void) {
  const char *paths[] = {"body.a.x", "body.v", "stops.F", "stops.penetration",
                         "stops.s"};
  dm_runsim s;
  int rc = dm_runsim_run(&s, MODELS "end_stop_travel.yaml", NULL, 0, paths, 5);
  CHECK(rc == 0, "%s", s.err.msg);
  if (rc)
    return;
  double s_min = HUGE_VAL, s_max = -HUGE_VAL, F_min = 0, F_max = 0;
  for (size_t k = 0; k < s.n; k++) {
    s_min = fmin(s_min, dm_runsim_at(&s, k, 4));
    s_max = fmax(s_max, dm_runsim_at(&s, k, 4));
    F_min = fmin(F_min, dm_runsim_at(&s, k, 2));
    F_max = fmax(F_max, dm_runsim_at(&s, k, 2));
  }
  const double v_end = dm_runsim_at(&s, s.n - 1, 1);
  printf("two-sided stop, 10 mm free travel: s in [%.5g, %.5g] mm, force "
         "in [%.5g, %.5g] N, |v| at the end %.9g m/s\n",
         s_min * 1e3, s_max * 1e3, F_min, F_max, fabs(v_end));
  /* sampled every 10 us at up to 1 m/s near the peaks: 1e-4 mm */
  CHECK(fabs(s_min + 1e-3) < 2e-6, "bump penetration %g", -s_min);
  CHECK(fabs(s_max - 11e-3) < 2e-6, "rebound penetration %g", s_max - 10e-3);
  CHECK(fabs(F_max - 1000) < 2 && fabs(F_min + 1000) < 2,
        "peak forces %g, %g N", F_max, F_min);
  CHECK(fabs(fabs(v_end) - 1) < 1e-6, "speed %g after the bounces", v_end);
  dm_runsim_free(&s);
}

/* Jacobian of a lone stop at and around contact onset, both sides, with
 * approach and separation velocities (also where the Hunt-Crossley factor
 * is clipped), against central differences. */
static void test_jacobian_onset(void) {
  dm_registry *reg;
  dm_error err = {0};
  CHECK(dm_registry_new(&reg, &err) == 0 && dm_builtin_register(reg, &err) == 0,
        "%s", err.msg);
  const double es[] = {1, 1.5, 3};
  const double w = 1e-5, alpha = 0.5;
  const double ds[] = {0, w, -w, 3 * w, -5 * w, 10 * w, -20 * w, 1e-3};
  const double rates[] = {0, 0.5, -0.5, -1.7, -1.9, -1.99};
  const double cjs[] = {0, 1, 1e3};
  double worst = 0;
  int outside = 0;
  for (size_t ie = 0; ie < 3; ie++) {
    char yaml[256];
    snprintf(yaml, sizeof yaml,
             "components:\n  dut: {type: end_stop, e: %g, alpha_c: %g, "
             "s_min: 1 mm, s_max: 6 mm}\nconnections:\n  n0: [dut.a]\n"
             "  n1: [dut.b]\n",
             es[ie], alpha);
    const char *path = "/tmp/dm_test_end_stop_jac.yaml";
    FILE *f = fopen(path, "w");
    if (!f)
      break;
    fputs(yaml, f);
    fclose(f);
    dm_model *m = NULL;
    dm_netlist *net = NULL;
    int rc = dm_model_load(path, reg, NULL, 0, &m, &err);
    if (!rc)
      rc = dm_netlist_build_ex(m, DM_NETLIST_NO_MATCHING, &net, &err);
    remove(path);
    CHECK(rc == 0, "%s", err.msg);
    if (rc) {
      dm_model_free(m);
      continue;
    }
    for (int side = 0; side < 2; side++)
      for (size_t i = 0; i < sizeof ds / sizeof ds[0]; i++)
        for (size_t j = 0; j < sizeof rates / sizeof rates[0]; j++)
          for (size_t c = 0; c < 3; c++) {
            /* penetration d and its rate dd on the bump (s = s_min - d)
             * or rebound side (s = s_max + d) */
            const double d = ds[i], dd = rates[j];
            double y[2], yp[2];
            y[0] = 2e-3;
            yp[0] = 0.3;
            y[1] = y[0] + (side ? 6e-3 + d : 1e-3 - d);
            yp[1] = yp[0] + (side ? dd : -dd);
            dm_jac_report r;
            rc = dm_dae_check_instance(net, 0, 0.0, y, yp, cjs[c], &r);
            CHECK(rc == 0, "callback returned %d", rc);
            worst = fmax(worst, r.max_err);
            outside += r.outside;
            if (r.max_err > 1e-6)
              printf("  e = %g, side %d, d = %g, d' = %g, cj = %g: error "
                     "%.3g (analytic %g, FD %g)\n",
                     es[ie], side, d, dd, cjs[c], r.max_err, r.analytic, r.fd);
          }
    dm_netlist_free(net);
    dm_model_free(m);
  }
  printf("end_stop Jacobian around contact onset (|d| <= 20 w, both stops, "
         "e = 1, 1.5, 3): worst error %.2e, %d entries outside the "
         "pattern\n",
         worst, outside);
  CHECK(worst < 1e-6, "Jacobian error %g", worst);
  CHECK(outside == 0, "%d outside the pattern", outside);
  dm_registry_free(reg);
}

int main(void) {
  test_linear_drop();
  test_power_drop();
  test_restitution();
  test_no_pull();
  test_travel();
  test_jacobian_onset();
  return dm_test_end();
}

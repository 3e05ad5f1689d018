/* end_stop against closed forms: the penetration peak of a body dropped on
 * a linear stop, v0 sqrt(m/k), and on a power-law stop, and the contact
 * duration pi sqrt(m/k); energy conservation without damping (rebound at
 * the impact speed, also between two stops); the Hunt-Crossley coefficient
 * of restitution (exact relation in alpha v0, ~ 1 - 2/3 alpha v0),
 * falling with the damping; a stop that never pulls, even when withdrawn
 * faster than 1/alpha; and the Jacobian at and around contact onset.
 * The restitution mode (events): free impacts at r = 0.9 .. 0 and rtol
 * 1e-4 .. 1e-8 against the exact relation, the plastic yield at the
 * elastic peak, the stop's work against the kinetic energy lost, a body
 * pushed onto the stop and pulled off and issue 14's pull-off spring
 * against the law integrated independently, v_min, two-sided, the
 * Modelica Standard Library's friction stop against a rigid reference,
 * and the Jacobian in every state. */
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

/* ---- restitution mode (events) ----------------------------------------- */

/* The Hunt-Crossley damping that gives restitution r: the p = alpha v0
 * with hc_restitution(p) = r (falling in p, and p < 1/r since q < 1). */
static double hc_p(double r) {
  double lo = 0, hi = 1 / r;
  for (int i = 0; i < 200; i++) {
    const double mid = 0.5 * (lo + hi);
    if (hc_restitution(mid) > r)
      lo = mid;
    else
      hi = mid;
  }
  return 0.5 * (lo + hi);
}

static const double es_rs[] = {0.9, 0.8, 0.6, 0.5, 0.3, 0.1, 0.0};
#define ES_NR (sizeof es_rs / sizeof es_rs[0])
static const double es_tols[] = {1e-4, 1e-6, 1e-8};

/* The bump stop of issue 14 (tests/models/end_stop_bump.yaml): 40 kg,
 * 2e5 N/m, 1.5 m/s. Paths in this order: */
static const char *const bump_paths[] = {
    "body.a.x",         "body.v",          "stop.F",
    "stop.penetration", "stop.in_contact", "stop.P",
    "stop.contacts",    "stop.dent",       "stop.v_impact"};
enum { BX, BV, BF, BPEN, BIN, BP, BNC, BDENT, BVI, BN };
#define BUMP_M 40.0
#define BUMP_K 2e5

static int bump_run(dm_runsim *s, const char *const *sets, size_t n_sets) {
  int rc = dm_runsim_run(s, MODELS "end_stop_bump.yaml", sets, n_sets,
                         bump_paths, BN);
  CHECK(rc == 0, "%s", s->err.msg);
  return rc;
}

/* The impact speeds of the contacts of a run, in order (v_impact where the
 * contact count steps up); returns how many. */
static size_t bump_impacts(const dm_runsim *s, double *vi, size_t cap) {
  size_t n = 0;
  double last = 0;
  for (size_t k = 0; k < s->n; k++) {
    const double c = dm_runsim_at(s, k, BNC);
    if (c > last && n < cap)
      vi[n++] = dm_runsim_at(s, k, BVI);
    last = c;
  }
  return n;
}

/* Reference for a contact with a force acting (written from the law, not
 * from the component): m d'' = Fx(d) - k d (1 + alpha d') from d = 0,
 * d' = vi, by RK4 with steps of h, until d returns to 0 or the factor to
 * 0 (separation; then, if go_out, free motion under Fx until d = 0), the
 * speed there (linear interpolation over the last step); -1 if the body
 * stays in contact for t_max. Fx(d) = F0 + F1 d (into the stop > 0). */
static double ref_rebound(double m, double k, double alpha, double F0,
                          double F1, double vi, double h, double t_max) {
  double d = 0, v = vi, t = 0;
  int contact = 1;
  while (t < t_max) {
    double kd[4], kv[4], dd = d, vv = v;
    for (int j = 0; j < 4; j++) {
      const double fc = contact ? k * dd * (1 + alpha * vv) : 0;
      kd[j] = vv;
      kv[j] = (F0 + F1 * dd - fc) / m;
      const double c = j < 2 ? 0.5 * h : h;
      if (j < 3) {
        dd = d + c * kd[j];
        vv = v + c * kv[j];
      }
    }
    const double dn = d + h / 6 * (kd[0] + 2 * kd[1] + 2 * kd[2] + kd[3]);
    const double vn = v + h / 6 * (kv[0] + 2 * kv[1] + 2 * kv[2] + kv[3]);
    t += h;
    if (dn < 0) /* out at d = 0 */
      return -(v + (vn - v) * d / (d - dn));
    if (contact && 1 + alpha * vn < 0) /* let go inside */
      contact = 0;
    d = dn;
    v = vn;
  }
  return -1;
}

/* A free body (nothing else acts) onto the stop at 1.5 m/s, for each
 * restitution and tolerance, linear and progressive: it rebounds at
 * exactly r times its impact speed (the restitution relation is exact for
 * the Hunt-Crossley law whatever the force law and the mass); the plastic
 * stop (r = 0) yields at the elastic peak penetration v0 sqrt(m/k)
 * (linear) or ((e+1) m v0^2 / (2 k d_ref^(1-e)))^(1/(e+1)) and the body
 * stays there at rest; one contact each, the stop never pulls. */
static void test_es_free(void) {
  const char *laws[][2] = {{"stop.e=1", "stop.d_ref=1 mm"},
                           {"stop.e=2", "stop.d_ref=10 mm"}};
  const double tol_r[] = {1e-3, 1e-5, 1e-5};
  for (int il = 0; il < 2; il++) {
    double worst[3] = {0};
    for (size_t ir = 0; ir < ES_NR; ir++)
      for (size_t it = 0; it < 3; it++) {
        const double r = es_rs[ir], n = il ? 2.0 : 1.0, dref = il ? 1e-2 : 1e-3;
        char rs[48], ts[48];
        snprintf(rs, sizeof rs, "stop.restitution=%g", r);
        snprintf(ts, sizeof ts, "solver.rtol=%g", es_tols[it]);
        const char *sets[] = {laws[il][0], laws[il][1], rs, ts};
        dm_runsim s;
        if (bump_run(&s, sets, 4))
          continue;
        const size_t e = s.n - 1;
        double Fmin = HUGE_VAL, Fmax = 0;
        for (size_t k = 0; k < s.n; k++) {
          Fmin = fmin(Fmin, dm_runsim_at(&s, k, BF));
          Fmax = fmax(Fmax, dm_runsim_at(&s, k, BF));
        }
        const double vi = dm_runsim_at(&s, e, BVI), v = dm_runsim_at(&s, e, BV);
        CHECK(fabs(vi - 1.5) < 1e-9, "impact speed %g", vi);
        CHECK(dm_runsim_at(&s, e, BNC) == 1, "r = %g: %g contacts", r,
              dm_runsim_at(&s, e, BNC));
        CHECK(Fmin >= -1e-6 * Fmax, "r = %g: the stop pulled, %g N", r, Fmin);
        if (r > 0) {
          const double er = v / vi;
          worst[it] = fmax(worst[it], fabs(er - r));
          CHECK(fabs(er - r) < tol_r[it], "e = %g, r = %g, rtol %g: rebound %g",
                n, r, es_tols[it], er);
          CHECK(dm_runsim_at(&s, e, BIN) == 0, "still in contact");
        } else {
          /* elastic loading to the peak: m v0^2 / 2 = k d_ref^(1-n)
           * d^(n+1) / (n+1) */
          const double dpk =
              pow((n + 1) * BUMP_M * vi * vi / (2 * BUMP_K * pow(dref, 1 - n)),
                  1 / (n + 1));
          double pen = 0;
          for (size_t k = 0; k < s.n; k++)
            pen = fmax(pen, dm_runsim_at(&s, k, BPEN));
          printf("plastic, e = %g, rtol %g: at the end %.2e m/s, %s, yielded "
                 "at %.7g mm (closed form %.7g mm), %ld events\n",
                 n, es_tols[it], v,
                 dm_runsim_at(&s, e, BIN) ? "held" : "let go", pen * 1e3,
                 dpk * 1e3, s.st.events);
          /* at rest in the dent: held, or let go at the velocity error of
           * the solver at the yield (the interpolated rate at the located
           * peak: 2e-6 .. 2e-5 of the impact speed); nothing after that */
          CHECK(fabs(v) < (it ? 1e-5 : 1e-4) * vi,
                "plastic stop: rebound %g m/s", v);
          CHECK(fabs(pen - dpk) < (it ? 2e-5 : 1e-3) * dpk,
                "yield at %g, closed form %g", pen, dpk);
          CHECK(s.st.events == 2 + (dm_runsim_at(&s, e, BIN) == 0),
                "%ld events (contact and yield expected)", s.st.events);
        }
        dm_runsim_free(&s);
      }
    printf("restitution mode, free body, e = %d: worst |v_out/v_in - r| over "
           "r = 0.9 .. 0.1: %.2e (rtol 1e-4), %.2e (1e-6), %.2e (1e-8)\n",
           il ? 2 : 1, worst[0], worst[1], worst[2]);
  }
}

/* restitution 1: elastic with events, no damping: the body leaves at its
 * impact speed after penetrating v0 sqrt(m/k) (the cubic start over
 * w = 10 um stores k w^2/12 less, 2e-11 of the energy here); also when it
 * starts at the surface already moving in (x0 = 0). */
static void test_es_elastic(void) {
  const char *x0s[] = {"body.x0=1 mm", "body.x0=0"};
  for (int i = 0; i < 2; i++) {
    const char *sets[] = {"stop.restitution=1", "solver.rtol=1e-8", x0s[i]};
    dm_runsim s;
    if (bump_run(&s, sets, 3))
      return;
    double pen = 0;
    for (size_t k = 0; k < s.n; k++)
      pen = fmax(pen, dm_runsim_at(&s, k, BPEN));
    const double v = dm_runsim_at(&s, s.n - 1, BV);
    const double pen_cf = 1.5 * sqrt(BUMP_M / BUMP_K);
    printf("restitution 1 (%s): rebound %.9f m/s (impact 1.5), penetration "
           "%.7f mm (v0 sqrt(m/k) = %.7f mm)\n",
           x0s[i], v, pen * 1e3, pen_cf * 1e3);
    CHECK(fabs(v - 1.5) < 1e-5 * 1.5, "rebound %.9g", v);
    CHECK(fabs(pen - pen_cf) < 1e-5 * pen_cf, "penetration %g, closed form %g",
          pen, pen_cf);
    CHECK(dm_runsim_at(&s, s.n - 1, BNC) == 1, "%g contacts",
          dm_runsim_at(&s, s.n - 1, BNC));
    dm_runsim_free(&s);
  }
}

/* Energy: over the contact the work the stop absorbs (its power output
 * integrated over the samples) is the kinetic energy the body lost,
 * m v0^2 (1 - r^2) / 2 for the free impact (all of it when plastic). */
static void test_es_energy(void) {
  double worst = 0;
  for (size_t ir = 0; ir < ES_NR; ir++) {
    const double r = es_rs[ir];
    char rs[48];
    snprintf(rs, sizeof rs, "stop.restitution=%g", r);
    const char *sets[] = {rs, "solver.rtol=1e-8", "solver.dt_out=0.01 ms"};
    dm_runsim s;
    if (bump_run(&s, sets, 3))
      continue;
    double W = 0;
    for (size_t k = 1; k < s.n; k++)
      W += 0.5 * (s.t[k] - s.t[k - 1]) *
           (dm_runsim_at(&s, k, BP) + dm_runsim_at(&s, k - 1, BP));
    const double dE = 0.5 * BUMP_M * 1.5 * 1.5 * (1 - r * r);
    worst = fmax(worst, fabs(W - dE) / (0.5 * BUMP_M * 1.5 * 1.5));
    CHECK(fabs(W - dE) < 1e-5 * 0.5 * BUMP_M * 1.5 * 1.5,
          "r = %g: stop work %.9g J, kinetic energy lost %.9g J", r, W, dE);
    dm_runsim_free(&s);
  }
  printf("restitution mode: work of the stop over the impact against m v0^2 "
         "(1 - r^2)/2, r = 0.9 .. 0: worst error %.2e of the impact "
         "energy\n",
         worst);
}

/* Pushed onto the stop by a constant 400 N from 0.1125 m (impact at
 * sqrt(2 F h / m) = 1.5 m/s), bouncing until the stop keeps it, then
 * pulled off by 600 N from t = 4 s. The flight between contacts is
 * ballistic, so each impact speed is the rebound of the contact before:
 * their ratios against the law integrated independently (RK4, the force
 * acting during the contact lowers the rebound below r), the body at
 * rest at the end of the push (3.9 s) on the stop at F/k (plastic: in the dent
 * at the elastic peak under the push, (F + sqrt(F^2 + k m v0^2))/k, plus
 * F/k), no chatter (a plastic stop: one contact, four events: contact,
 * yield, release, out of the stop's range), and off the stop at the end. */
static void test_es_pushed(void) {
  const double F = 400, vmin = 0.01;
  double worst[3] = {0};
  size_t runs = 0, ok = 0;
  for (size_t ir = 0; ir < ES_NR; ir++)
    for (size_t it = 0; it < 3; it++) {
      const double r = es_rs[ir];
      char rs[48], ts[48];
      snprintf(rs, sizeof rs, "stop.restitution=%g", r);
      snprintf(ts, sizeof ts, "solver.rtol=%g", es_tols[it]);
      const char *sets[] = {
          rs,
          ts,
          "push.F={type: ramp, from: -400 N, to: 600 N, start: 4 s, "
          "duration: 10 ms}",
          "body.x0=0.1125 m",
          "body.v0=0",
          "solver.t_end=4.5 s",
          "solver.dt_out=0.5 ms"};
      dm_runsim s;
      runs++;
      if (bump_run(&s, sets, 7))
        continue;
      ok++;
      double vi[64], Fmin = HUGE_VAL, Fmax = 0;
      const size_t nc = bump_impacts(&s, vi, 64);
      size_t kp = 0; /* last sample of the push */
      for (size_t k = 0; k < s.n; k++) {
        Fmin = fmin(Fmin, dm_runsim_at(&s, k, BF));
        Fmax = fmax(Fmax, dm_runsim_at(&s, k, BF));
        if (s.t[k] <= 3.9) /* clear of the ramp's kink at 4 s */
          kp = k;
      }
      CHECK(nc >= 1 && fabs(vi[0] - 1.5) < 1e-4, "first impact %g m/s",
            nc ? vi[0] : 0);
      const double p = r > 0 ? hc_p(r) : 0;
      for (size_t c = 0; r > 0 && c < nc; c++) {
        const double alpha = p / fmax(vi[c], vmin);
        const double ref =
            ref_rebound(BUMP_M, BUMP_K, alpha, F, 0, vi[c], 2e-6, 0.5);
        if (c + 1 < nc) {
          const double er = vi[c + 1] / vi[c], er_ref = ref / vi[c];
          worst[it] = fmax(worst[it], fabs(er - er_ref));
          CHECK(fabs(er - er_ref) < (it ? 1e-4 : 2e-3),
                "r = %g, rtol %g, contact %zu at %g m/s: rebound %g, "
                "reference %g",
                r, es_tols[it], c, vi[c], er, er_ref);
          if (it == 1 && c == 0)
            printf("r = %g pushed by %g N: first rebound %.6f of the impact "
                   "(reference %.6f), %zu contacts\n",
                   r, F, er, er_ref, nc);
        } else
          CHECK(ref < 0,
                "r = %g: kept after contact %zu, the reference "
                "rebounds at %g",
                r, c, ref);
      }
      const double pen = dm_runsim_at(&s, kp, BPEN),
                   v = dm_runsim_at(&s, kp, BV);
      const double dpk =
          (F + sqrt(F * F + BUMP_K * BUMP_M * 1.5 * 1.5)) / BUMP_K;
      const double pen_cf = F / BUMP_K + (r > 0 ? 0 : dpk);
      CHECK(fabs(pen - pen_cf) < 1e-3 * pen_cf && fabs(v) < 1e-4,
            "r = %g, rtol %g: at t = 3.9 s penetration %g (closed form %g), "
            "v %g",
            r, es_tols[it], pen, pen_cf, v);
      if (r == 0) {
        printf("plastic, pushed, rtol %g: %zu contact, %ld events, at rest in "
               "the dent at %.6f mm (closed form %.6f mm)\n",
               es_tols[it], nc, s.st.events, pen * 1e3, pen_cf * 1e3);
        CHECK(nc == 1 && s.st.events == 4, "plastic: %zu contacts, %ld events",
              nc, s.st.events);
      }
      CHECK(nc < 20, "r = %g: %zu contacts (chatter?)", r, nc);
      CHECK(Fmin >= -1e-6 * Fmax, "r = %g: the stop pulled, %g N", r, Fmin);
      CHECK(dm_runsim_at(&s, s.n - 1, BIN) == 0 &&
                dm_runsim_at(&s, s.n - 1, BV) > 1,
            "r = %g: not pulled off the stop", r);
      dm_runsim_free(&s);
    }
  printf("pushed onto the stop and pulled off: %zu of %zu runs (r = 0.9 .. 0, "
         "rtol 1e-4 .. 1e-8); rebound ratios within %.2e (rtol 1e-4), %.2e "
         "(1e-6), %.2e (1e-8) of the reference\n",
         ok, runs, worst[0], worst[1], worst[2]);
}

/* Issue 14's case: the body pulled off the stop by a spring (600 N at
 * contact, k = 2000 N/m, s0 = 0.3 m) and brought back by it, 2 s of
 * repeated impacts. Each run completes; the speed at which the body
 * leaves the stop's range (x = 0, interpolated between samples) after the
 * first impact against the law integrated with the spring (RK4); over
 * that first contact the stop's work equals the mechanical energy (body
 * and spring) lost. */
static void test_es_spring(void) {
  const double ks = 2000, s0 = 0.3;
  size_t runs = 0, ok = 0;
  double worst[3] = {0}, worst_E = 0;
  for (size_t ir = 0; ir < ES_NR; ir++)
    for (size_t it = 0; it < 3; it++) {
      const double r = es_rs[ir];
      char rs[48], ts[48];
      snprintf(rs, sizeof rs, "stop.restitution=%g", r);
      snprintf(ts, sizeof ts, "solver.rtol=%g", es_tols[it]);
      const char *sets[] = {rs, ts, "pull.k=2000 N/m", "solver.t_end=2 s"};
      dm_runsim s;
      runs++;
      if (bump_run(&s, sets, 4))
        continue;
      ok++;
      double vi[64];
      const size_t nc = bump_impacts(&s, vi, 64);
      CHECK(nc >= 2,
            "r = %g: %zu contacts in 2 s (the spring brings the "
            "body back)",
            r, nc);
      /* out of the stop's range after the first contact */
      size_t kx = 0;
      for (size_t k = 1; k < s.n && !kx; k++)
        if (dm_runsim_at(&s, k - 1, BNC) >= 1 &&
            dm_runsim_at(&s, k - 1, BX) < 0 && dm_runsim_at(&s, k, BX) >= 0)
          kx = k;
      CHECK(kx > 0, "r = %g: the body never left the stop", r);
      if (!kx) {
        dm_runsim_free(&s);
        continue;
      }
      const double x0 = dm_runsim_at(&s, kx - 1, BX),
                   x1 = dm_runsim_at(&s, kx, BX);
      const double v0 = dm_runsim_at(&s, kx - 1, BV),
                   v1 = dm_runsim_at(&s, kx, BV);
      const double v_out = v0 + (v1 - v0) * (0 - x0) / (x1 - x0);
      /* into the stop the spring pulls out: Fx = -ks (s0 + d) */
      const double alpha = r > 0 ? hc_p(r) / fmax(vi[0], 0.01) : 0;
      double ref;
      if (r > 0)
        ref = ref_rebound(BUMP_M, BUMP_K, alpha, -ks * s0, -ks, vi[0], 2e-6, 1);
      else {
        /* plastic: elastic loading to the peak dpk (m vi^2/2 = k dpk^2/2 +
         * ks (s0 dpk + dpk^2/2)), then the spring alone pulls the body out
         * of the dent: m v^2/2 = ks (s0 dpk + dpk^2/2) */
        const double a = 0.5 * (BUMP_K + ks), b = ks * s0,
                     c = -0.5 * BUMP_M * vi[0] * vi[0];
        const double dpk = (-b + sqrt(b * b - 4 * a * c)) / (2 * a);
        ref = sqrt(2 * ks * (s0 * dpk + 0.5 * dpk * dpk) / BUMP_M);
      }
      const double er = v_out / vi[0], er_ref = ref / vi[0];
      worst[it] = fmax(worst[it], fabs(er - er_ref));
      CHECK(fabs(er - er_ref) < (it ? 2e-5 : 1e-3),
            "r = %g, rtol %g: leaves at %g of the impact speed, reference %g",
            r, es_tols[it], er, er_ref);
      if (it == 2)
        printf("r = %g with the 600 N pull-off spring: leaves at %.6f of the "
               "impact speed (reference %.6f; free body %g), %zu contacts in "
               "2 s\n",
               r, er, er_ref, r, nc);
      /* energy of body and spring, and the stop's work, up to sample kx */
      double W = 0, E0 = 0, E = 0;
      for (size_t k = 0; k <= kx; k++) {
        const double x = dm_runsim_at(&s, k, BX), v = dm_runsim_at(&s, k, BV);
        E = 0.5 * BUMP_M * v * v + 0.5 * ks * (x - s0) * (x - s0);
        if (k == 0)
          E0 = E;
        else
          W += 0.5 * (s.t[k] - s.t[k - 1]) *
               (dm_runsim_at(&s, k, BP) + dm_runsim_at(&s, k - 1, BP));
      }
      if (it == 2)
        worst_E = fmax(worst_E, fabs(E0 - E - W) / E0);
      dm_runsim_free(&s);
    }
  printf("pulled off by the 600 N spring: %zu of %zu runs (2 s each); speed "
         "out of the stop within %.2e (rtol 1e-4), %.2e (1e-6), %.2e (1e-8) "
         "of the reference; over the first contact the stop's work against "
         "the energy lost: %.2e of the initial energy (rtol 1e-8)\n",
         ok, runs, worst[0], worst[1], worst[2], worst_E);
  CHECK(worst_E < 1e-5, "energy balance off by %g", worst_E);
}

/* Below v_min the damping stops growing: an impact at 5 mm/s with
 * v_min = 1 cm/s and r = 0.5 rebounds as Hunt-Crossley does at
 * alpha v0 = p(0.5) / 2. */
static void test_es_vmin(void) {
  const char *sets[] = {"body.v0=-5 mm/s", "body.x0=1e-6 m",
                        "stop.restitution=0.5", "solver.rtol=1e-8"};
  dm_runsim s;
  if (bump_run(&s, sets, 4))
    return;
  const double er = dm_runsim_at(&s, s.n - 1, BV) / 0.005;
  const double cf = hc_restitution(hc_p(0.5) * 0.5);
  printf("impact at 5 mm/s < v_min: restitution %.6f (closed form %.6f)\n", er,
         cf);
  CHECK(fabs(er - cf) < 1e-4, "restitution %g, closed form %g", er, cf);
  dm_runsim_free(&s);
}

/* Two-sided with restitution: between the stops the body flies freely, so
 * its speed after k impacts is r^k (1 m/s at the start). */
static void test_es_travel(void) {
  const char *paths[] = {"body.v", "stops.contacts", "stops.v_impact"};
  const char *sets[] = {"stops.restitution=0.5", "solver.rtol=1e-8",
                        "solver.t_end=0.2 s"};
  dm_runsim s;
  int rc = dm_runsim_run(&s, MODELS "end_stop_travel.yaml", sets, 3, paths, 3);
  CHECK(rc == 0, "%s", s.err.msg);
  if (rc)
    return;
  double last = 0, worst = 0;
  int n = 0;
  for (size_t k = 0; k < s.n; k++) {
    const double c = dm_runsim_at(&s, k, 1);
    if (c > last) {
      const double vi = dm_runsim_at(&s, k, 2);
      worst = fmax(worst, fabs(vi - pow(0.5, n)));
      n++;
    }
    last = c;
  }
  printf("two-sided, r = 0.5: %d impacts, speeds 0.5^k within %.2e\n", n,
         worst);
  CHECK(n >= 4, "only %d impacts", n);
  CHECK(worst < 1e-5, "impact speeds off by %g", worst);
  dm_runsim_free(&s);
}

/* The stop of the Modelica Standard Library's Friction example
 * (tests/models/end_stop_msl.yaml: MassWithStopAndFriction's stop1, its
 * Stribeck friction and sine force) with the stops moved in to +-10 m so
 * that the body hits one (the library's +-25 m are never reached in its
 * 5 s): plastic (the library's stop) and near-plastic, at three
 * tolerances. The reference integrates the same body with a rigid stop
 * (RK4, steps of 10 us): at the stop v -> -r v, and a body that stops
 * there (r = 0) stays while the force pushes it on. Checked: the impact
 * speed (the friction curve before any contact), the rebound r v_i
 * up to what the force and the friction can do during the contact, the
 * position within the compliance (the plastic dent v_i sqrt(m/k)) over
 * the whole run, and for the plastic stop: held at rest until the force
 * reverses (t = 2 s), let go before it reaches -Fc. */
static double msl_fric(double v) {
  const double Fc = 5, Fs = 15, vs = 0.5, sigma2 = 1, v_eps = 1e-3;
  return (Fc + (Fs - Fc) * exp(-fabs(v) / vs)) * tanh(v / v_eps) + sigma2 * v;
}

static double msl_force(double t) { return 25 * sin(2 * M_PI * 0.25 * t); }

typedef struct msl_ref {
  double *t, *x; /* n samples, every h */
  size_t n;
  double t_imp, v_imp; /* first impact */
} msl_ref;

static void msl_reference(double r, msl_ref *ref) {
  const double h = 1e-5, xs = 10;
  ref->n = (size_t)(5.0 / h) + 2;
  ref->t = malloc(ref->n * sizeof *ref->t);
  ref->x = malloc(ref->n * sizeof *ref->x);
  ref->t_imp = ref->v_imp = NAN;
  double t = 0, x = 0, v = 0;
  int held = 0;
  size_t k = 0;
  ref->t[k] = t;
  ref->x[k++] = x;
  while (k < ref->n) {
    if (held && held * msl_force(t) < 0)
      held = 0;
    if (held) {
      t += h;
      ref->t[k] = t;
      ref->x[k++] = x;
      continue;
    }
    double kx[4], kv[4], vv = v;
    for (int j = 0; j < 4; j++) {
      const double tt = t + (j == 0 ? 0 : j == 3 ? h : 0.5 * h);
      kx[j] = vv;
      kv[j] = msl_force(tt) - msl_fric(vv); /* m = 1 kg */
      if (j < 3)
        vv = v + (j < 2 ? 0.5 * h : h) * kv[j];
    }
    double xn = x + h / 6 * (kx[0] + 2 * kx[1] + 2 * kx[2] + kx[3]);
    double vn = v + h / 6 * (kv[0] + 2 * kv[1] + 2 * kv[2] + kv[3]);
    if (fabs(xn) > xs) { /* the stop, within the step: linear */
      const double w = (xs - fabs(x)) / (fabs(xn) - fabs(x));
      const double vi = v + w * (vn - v);
      if (isnan(ref->t_imp)) {
        ref->t_imp = t + w * h;
        ref->v_imp = fabs(vi);
      }
      xn = copysign(xs, xn);
      vn = -r * vi;
      if (fabs(vn) < 1e-3) {
        vn = 0;
        held = xn > 0 ? 1 : -1;
      }
    }
    x = xn;
    v = vn;
    t += h;
    ref->t[k] = t;
    ref->x[k++] = x;
  }
}

static void test_es_msl(void) {
  const double rs[] = {0.0, 0.05, 0.1, 0.3};
  const char *paths[] = {"body.a.x",      "body.v",        "stop.in_contact",
                         "stop.contacts", "stop.v_impact", "force.F"};
  size_t runs = 0, ok = 0;
  double worst_x = 0, worst_reb = 0, worst_vi = 0;
  for (size_t ir = 0; ir < 4; ir++) {
    msl_ref ref;
    msl_reference(rs[ir], &ref);
    const double dent = ref.v_imp * sqrt(1.0 / 1e6);
    for (size_t it = 0; it < 3; it++) {
      char rset[48], tset[48];
      snprintf(rset, sizeof rset, "stop.restitution=%g", rs[ir]);
      snprintf(tset, sizeof tset, "solver.rtol=%g", es_tols[it]);
      const char *sets[] = {rset, tset, "stop.s_min=-10 m", "stop.s_max=10 m",
                            "solver.dt_out=0.1 ms"};
      dm_runsim s;
      runs++;
      int rc = dm_runsim_run(&s, MODELS "end_stop_msl.yaml", sets, 5, paths, 6);
      CHECK(rc == 0, "r = %g, rtol %g: %s", rs[ir], es_tols[it], s.err.msg);
      if (rc)
        continue;
      ok++;
      double dx = 0, vi = NAN, v_out = NAN, t_rel = NAN, v_held = 0;
      int phase = 0; /* 0 before, 1 in the first contact, 2 after */
      for (size_t k = 0; k < s.n; k++) {
        const size_t j = (size_t)(s.t[k] / 1e-5 + 0.5);
        if (j < ref.n)
          dx = fmax(dx, fabs(dm_runsim_at(&s, k, 0) - ref.x[j]));
        const double in = dm_runsim_at(&s, k, 2);
        if (phase == 0 && in > 0) {
          phase = 1;
          vi = dm_runsim_at(&s, k, 4);
        } else if (phase == 1 && rs[ir] == 0 && s.t[k] < 2.0 &&
                   s.t[k] > ref.t_imp + 0.01)
          v_held = fmax(v_held, fabs(dm_runsim_at(&s, k, 1)));
        if (phase == 1 && in == 0) {
          phase = 2;
          v_out = dm_runsim_at(&s, k, 1);
          t_rel = s.t[k];
        }
      }
      CHECK(fabs(vi - ref.v_imp) < (it ? 1e-4 : 1e-3) * ref.v_imp,
            "impact at %g m/s, reference %g", vi, ref.v_imp);
      worst_vi = fmax(worst_vi, fabs(vi - ref.v_imp) / ref.v_imp);
      CHECK(dx < 2 * dent,
            "r = %g, rtol %g: x off the reference by %g m "
            "(dent %g m)",
            rs[ir], es_tols[it], dx, dent);
      worst_x = fmax(worst_x, dx / dent);
      if (rs[ir] > 0) {
        /* the force (<= 25 N) and the friction (<= Fs + sigma2 v) change
         * the body's momentum during the contact T_c, and over the sample
         * after it, by at most their sum times that time (m = 1 kg) */
        const double Tc = t_rel - ref.t_imp;
        const double bound = (25 + 15 + 1 * vi) * (Tc + 1e-4);
        const double e = fabs(-v_out - rs[ir] * vi);
        worst_reb = fmax(worst_reb, e / bound);
        CHECK(e < bound,
              "r = %g, rtol %g: rebound %g m/s, r v_i %g m/s, bound %g m/s",
              rs[ir], es_tols[it], v_out, rs[ir] * vi, bound);
        if (it == 1)
          printf("MSL-like stop, r = %g: impact %.5f m/s, rebound %.5f m/s "
                 "(r v_i %.5f m/s; force and friction over the %.2f ms "
                 "contact can change it by %.3f m/s)\n",
                 rs[ir], vi, -v_out, rs[ir] * vi, 1e3 * Tc, bound);
      } else {
        /* let go once the force pulls (t > 2 s), before it reaches -Fc */
        const double t_fc = 2 + asin(5.0 / 25.0) / (M_PI / 2);
        CHECK(t_rel > 2.0 && t_rel < t_fc && v_held < 1e-3 &&
                  dm_runsim_at(&s, s.n - 1, 3) == 1,
              "plastic: let go at %g s (force reverses at 2 s, -Fc at %g s), "
              "|v| held %g, %g contacts",
              t_rel, t_fc, v_held, dm_runsim_at(&s, s.n - 1, 3));
        if (it == 1)
          printf("MSL-like plastic stop (+-10 m): impact at %.6f m/s "
                 "(reference %.6f), held (|v| <= %.1e m/s) until %.4f s (the "
                 "force reverses at 2 s), x within %.2g m of the rigid "
                 "reference (dent %.3g m)\n",
                 vi, ref.v_imp, v_held, t_rel, dx, dent);
      }
      dm_runsim_free(&s);
    }
    free(ref.t);
    free(ref.x);
  }
  printf(
      "MSL-like stop, r = 0, 0.05, 0.1, 0.3 at rtol 1e-4 .. 1e-8: %zu of %zu "
      "runs; impact speed within %.1e of the reference, rebound off r v_i "
      "by at most %.2f of the bound, position within %.2f dents\n",
      ok, runs, worst_vi, worst_reb, worst_x);
}

/* The Jacobian of the restitution mode in each state (driven there by the
 * type's own event callback), against central differences, both sides. */
static void test_es_jacobian(void) {
  dm_registry *reg;
  dm_error err = {0};
  CHECK(dm_registry_new(&reg, &err) == 0 && dm_builtin_register(reg, &err) == 0,
        "%s", err.msg);
  const double rs[] = {0.5, 0.0};
  const double es[] = {1, 1.5, 3};
  double worst = 0;
  int outside = 0, checked = 0;
  for (size_t ir = 0; ir < 2; ir++)
    for (size_t ie = 0; ie < 3; ie++)
      for (int side = 0; side < 2; side++) {
        char yaml[256];
        snprintf(yaml, sizeof yaml,
                 "components:\n  dut: {type: end_stop, e: %g, restitution: "
                 "%g, s_min: 1 mm, s_max: 6 mm}\nconnections:\n  n0: "
                 "[dut.a]\n  n1: [dut.b]\n",
                 es[ie], rs[ir]);
        const char *path = "/tmp/dm_test_end_stop_es_jac.yaml";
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
        dm_instance *in = &net->inst[0].pub;
        const dm_component_type *t = in->type;
        /* penetration d, rate dd of this side -> local y, y' */
        double y[2], yp[2];
#define ES_AT(d, dd)                                                           \
  do {                                                                         \
    y[0] = 2e-3;                                                               \
    yp[0] = 0.3;                                                               \
    y[1] = y[0] + (side ? 6e-3 + (d) : 1e-3 - (d));                            \
    yp[1] = yp[0] + (side ? (dd) : -(dd));                                     \
  } while (0)
        int which[6] = {0};
        ES_AT(0.0, 0.0);
        CHECK(t->init(in, 0.0, y, yp, &err) == 0, "init");
        /* states: free, contact (entered at 0.7 m/s), and for r = 0 the
         * hold after a yield at 0.2 mm */
        const int nstates = rs[ir] > 0 ? 2 : 3;
        for (int st = 0; st < nstates; st++) {
          if (st == 1) {
            ES_AT(0.0, 0.7);
            which[3 * side] = 1;
            CHECK(t->event(in, &(dm_eval){.t = 0.0, .y = y, .yp = yp}, which,
                           &err) == 1,
                  "no contact");
            which[3 * side] = 0;
          } else if (st == 2) {
            ES_AT(2e-4, 0.0);
            which[3 * side + 2] = -1;
            CHECK(t->event(in, &(dm_eval){.t = 1e-3, .y = y, .yp = yp}, which,
                           &err) == 1,
                  "no yield");
            which[3 * side + 2] = 0;
          }
          /* penetrations from the surface (the dent in the hold), inside
           * and beyond the cubic start (w = 10 um), off d = 0 and d = w,
           * where P is C1 only and a difference cannot be trusted */
          const double base = st == 2 ? 2e-4 : 0.0;
          const double ds[] = {3e-6, -3e-6, 2e-4, 1e-3, -3e-4};
          const double rates[] = {0, 0.5, -0.5, -2.5, 1.7};
          const double cjs[] = {0, 1, 1e3};
          for (size_t i = 0; i < 5; i++)
            for (size_t j = 0; j < 5; j++)
              for (size_t c = 0; c < 3; c++) {
                ES_AT(base + ds[i], rates[j]);
                dm_jac_report rep;
                rc = dm_dae_check_instance(net, 0, 0.0, y, yp, cjs[c], &rep);
                CHECK(rc == 0, "callback returned %d", rc);
                worst = fmax(worst, rep.max_err);
                outside += rep.outside;
                checked++;
                if (rep.max_err > 1e-6)
                  printf("  r = %g, e = %g, side %d, state %d, d = %g, d' = "
                         "%g, cj = %g: error %.3g\n",
                         rs[ir], es[ie], side, st, ds[i], rates[j], cjs[c],
                         rep.max_err);
              }
        }
#undef ES_AT
        dm_netlist_free(net);
        dm_model_free(m);
      }
  printf("restitution mode Jacobian in every state (r = 0.5 and 0, e = 1, "
         "1.5, 3, both stops, %d points): worst error %.2e, %d outside the "
         "pattern\n",
         checked, worst, outside);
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
  test_es_free();
  test_es_elastic();
  test_es_energy();
  test_es_pushed();
  test_es_spring();
  test_es_vmin();
  test_es_travel();
  test_es_msl();
  test_es_jacobian();
  return dm_test_end();
}

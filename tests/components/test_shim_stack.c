/* The shim_stack component on the valve flow bench of the hysteresis paper
 * (tests/models/valve_bench_v1*.yaml: 0 -> 30 l/min -> 0, 2 s each way,
 * Valve 1 of its Table 1) and its Jacobian at the special points.
 *  - without friction the rising and falling dp-Q curves coincide, and
 *    the flow obeys the gap law with the lift of the stack helper;
 *  - with disc friction the loop opens with p_up > p_down, and its width H
 *    (paper Eq. 5) grows with the preload (paper Fig. 13);
 *  - with disc mass the slow bench gives the quasi-static curve;
 *  - with a lag, a step of the drop gives the first-order closed forms,
 *    with the opening and the closing time constants;
 *  - analytic Jacobian against differences at the opening point, at the
 *    stop and at zero sliding rate. */
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "../unit/dm_runsim.h"
#include "../unit/dm_test.h"
#include "dm_dae.h"
#include "flow_law.h"
#include "stack.h"

#define MODELS "models/"

static const double test_pi = 3.14159265358979323846;

/* The flow law's dQ/dA (used for the lift gap) against differences. */
static void test_flow_law_dA(void) {
  dm_orifice_law law = {0.7, 860, 0.017, 12};
  double worst = 0;
  for (int i = -6; i <= 6; i++) {
    double dp = (i < 0 ? -1 : 1) * pow(10.0, abs(i)), A = 1e-8, dA;
    if (i == 0)
      dp = 0.3;
    dm_orifice_flow(&law, A, dp, NULL, &dA);
    double h = 1e-5 * A;
    double fd = (dm_orifice_flow(&law, A + h, dp, NULL, NULL) -
                 dm_orifice_flow(&law, A - h, dp, NULL, NULL)) /
                (2 * h);
    worst = fmax(worst, fabs(dA - fd) / fabs(fd));
  }
  printf("orifice law dQ/dA against differences, dp = 0.3 Pa .. 1e6 Pa: "
         "worst %.1e\n",
         worst);
  CHECK(worst < 1e-6, "dQ/dA off by %g", worst);
}

typedef struct bench {
  size_t n;
  double *Q, *dp, *lift, *ps, *ff;
} bench;

static int bench_run(const char *model, const char *const *sets, size_t n_sets,
                     bench *b) {
  const char *paths[] = {"pump.Q",         "valve.Q",      "valve.dp",
                         "valve.lift",     "valve.p_surf", "valve.F_friction",
                         "valve.p_elastic"};
  dm_runsim s;
  int rc = dm_runsim_run(&s, model, sets, n_sets, paths, 7);
  CHECK(rc == 0, "%s: %s", model, s.err.msg);
  memset(b, 0, sizeof *b);
  if (rc) {
    dm_runsim_free(&s);
    return rc;
  }
  b->n = s.n;
  b->Q = malloc(5 * s.n * sizeof *b->Q);
  b->dp = b->Q + s.n;
  b->lift = b->dp + s.n;
  b->ps = b->lift + s.n;
  b->ff = b->ps + s.n;
  double worst_q = 0;
  for (size_t k = 0; k < s.n; k++) {
    b->Q[k] = dm_runsim_at(&s, k, 0);
    b->dp[k] = dm_runsim_at(&s, k, 2);
    b->lift[k] = dm_runsim_at(&s, k, 3);
    b->ps[k] = dm_runsim_at(&s, k, 4);
    b->ff[k] = dm_runsim_at(&s, k, 5);
    /* what the pump pushes in passes the valve */
    worst_q = fmax(worst_q, fabs(dm_runsim_at(&s, k, 1) - b->Q[k]));
  }
  CHECK(worst_q < 1e-4 * 5e-4,
        "%s: the valve passes %g m^3/s less than "
        "the pump delivers",
        model, worst_q);
  dm_runsim_free(&s);
  return 0;
}

static void bench_free(bench *b) { free(b->Q); }

/* p(Q) on one branch (k0..k1, Q monotone along it) at flow q, by linear
 * interpolation; NAN outside. */
static double bench_at(const bench *b, size_t k0, size_t k1, double q) {
  int step = k1 > k0 ? 1 : -1;
  for (size_t k = k0; k != k1; k += (size_t)step) {
    size_t j = k + (size_t)step;
    double qa = b->Q[k], qb = b->Q[j];
    if ((q - qa) * (q - qb) <= 0 && qa != qb)
      return b->dp[k] + (b->dp[j] - b->dp[k]) * (q - qa) / (qb - qa);
  }
  return NAN;
}

/* Paper Eq. 5: H = max(p_up - p_down) / p_max * 100 %, on a common flow
 * grid (5 % .. 95 % of the largest flow, rising and falling branches at the
 * same flow). Also the smallest p_up - p_down on the grid. */
static double bench_H(const bench *b, double *min_gap, double *q_at) {
  size_t top = 0;
  double pmax = 0;
  for (size_t k = 0; k < b->n; k++) {
    if (b->Q[k] > b->Q[top])
      top = k;
    pmax = fmax(pmax, b->dp[k]);
  }
  double best = -HUGE_VAL, least = HUGE_VAL, qmax = b->Q[top];
  for (int i = 0; i <= 180; i++) {
    double q = qmax * (0.05 + 0.9 * i / 180.0);
    double up = bench_at(b, 0, top, q), down = bench_at(b, b->n - 1, top, q);
    if (isnan(up) || isnan(down))
      continue;
    if (up - down > best) {
      best = up - down;
      if (q_at)
        *q_at = q;
    }
    least = fmin(least, up - down);
  }
  if (min_gap)
    *min_gap = least;
  return 100.0 * best / pmax;
}

static void test_bench_frictionless(void) {
  bench b;
  if (bench_run(MODELS "valve_bench_v1.yaml", NULL, 0, &b))
    return;
  double gmin, q;
  double H = bench_H(&b, &gmin, &q);
  double pmax = 0, ymax = 0;
  for (size_t k = 0; k < b.n; k++) {
    pmax = fmax(pmax, b.dp[k]);
    ymax = fmax(ymax, b.lift[k]);
  }
  printf("bench, no friction: p_max %.2f bar, lift at 30 l/min %.4f mm, H = "
         "%.4f %%\n",
         pmax * 1e-5, ymax * 1e3, H);
  CHECK(fabs(H) < 0.5, "frictionless loop H = %g %%", H);
  /* the stack helper gives the same lift at the pressure on the stack, and
   * the gap passes the flow by Eq. 3.12 (turbulent, Cd 0.7, D = 17.6 mm) */
  dm_stack_geom g;
  memset(&g, 0, sizeof g);
  dm_error err = {0};
  dm_stack_parse_discs("17.6x0.15*5,17.6x0.20,17.6x0.25", &g, &err);
  g.r_clamp = 4.5e-3;
  g.r_port = 6e-3;
  g.r_seat = 8.8e-3;
  g.preload = 0.2e-3;
  g.E = 210e9;
  g.nu = 0.3;
  dm_stack *s;
  CHECK(dm_stack_new(&g, &s, &err) == 0, "%s", err.msg);
  /* the kink at the opening is rounded with the half-width w (1 % of the
   * opening pressure) by a hyperbola: away from it the lift is the stack's
   * within (w/u)^2/4, u the distance from the opening */
  const double w = 0.01 * s->p_open, k0 = s->seg[1].dy;
  double worst_y = 0, worst_q = 0, worst_closed = 0;
  int used = 0;
  for (size_t k = 0; k < b.n; k++) {
    double dpv = b.ps[k] - 1e5, y = dm_stack_lift(s, dpv, NULL);
    if (dpv < s->p_open - 10 * w) /* well below the opening */
      worst_closed = fmax(worst_closed, b.lift[k] / (k0 * w));
    if (dpv < s->p_open + 20 * w)
      continue;
    worst_y = fmax(worst_y, fabs(b.lift[k] - y) / y);
    double Qg = 0.7 * test_pi * 17.6e-3 * y * sqrt(2 * dpv / 860.0);
    worst_q = fmax(worst_q, fabs(Qg - b.Q[k]) / b.Q[k]);
    used++;
  }
  printf("  %d samples above the opening: lift vs stack helper %.1e, flow "
         "vs Eq. 3.12 %.1e; below it the lift stays under %.3f w k\n",
         used, worst_y, worst_q, worst_closed);
  CHECK(used > 500, "only %d samples", used);
  CHECK(worst_y < 1e-3, "lift differs from the stack helper by %g", worst_y);
  CHECK(worst_q < 5e-3, "flow differs from the gap law by %g", worst_q);
  /* below the opening the rounding leaves (at 10 w) 0.025 w k of lift */
  CHECK(worst_closed < 0.03, "lift %g w k below the opening", worst_closed);
  dm_stack_free(s);
  bench_free(&b);
}

static void test_bench_friction(void) {
  static const char *const pre[] = {"valve.h_pre=0", "valve.h_pre=0.1mm",
                                    "valve.h_pre=0.2mm"};
  double H[3];
  for (int i = 0; i < 3; i++) {
    bench b;
    H[i] = NAN;
    if (bench_run(MODELS "valve_bench_v1_friction.yaml", &pre[i], 1, &b))
      continue;
    double gmin, q;
    H[i] = bench_H(&b, &gmin, &q);
    double pmax = 0;
    for (size_t k = 0; k < b.n; k++)
      pmax = fmax(pmax, b.dp[k]);
    printf("bench, mu = 0.25, %-18s p_max %.2f bar, H = %.2f %% (widest at "
           "%.1f l/min), p_up - p_down >= %.3f bar\n",
           pre[i], pmax * 1e-5, H[i], q * 6e4, gmin * 1e-5);
    /* the loop is on the right side everywhere: p_up > p_down */
    CHECK(gmin > 0, "%s: p_up - p_down = %g Pa somewhere", pre[i], gmin);
    CHECK(H[i] > 0.5, "%s: no loop (H = %g %%)", pre[i], H[i]);
    /* friction resists the motion: against opening while the flow rises,
     * against closing while it falls (after the presliding) */
    size_t n4 = b.n / 4;
    CHECK(b.ff[n4] > 0 && b.ff[3 * n4] < 0,
          "friction force %g N rising, %g N falling", b.ff[n4], b.ff[3 * n4]);
    bench_free(&b);
  }
  CHECK(H[0] < H[1] && H[1] < H[2],
        "H does not grow with the preload: %g, %g, %g %%", H[0], H[1], H[2]);
  printf("  (paper, Fig. 13 FSI: H from 5.7 %% at 0 mm to 8.3 %% at 0.20 "
         "mm; here x%.2f from 0 to 0.2 mm, the paper x%.2f)\n",
         H[2] / H[0], 8.3 / 5.7);
}

/* Disc mass and damping: on the slow bench the dynamic lift follows the
 * quasi-static one. */
static void test_bench_dynamic(void) {
  const char *sets[] = {"valve.m_eff=0.5g", "valve.c_eff=30N*s/m"};
  bench qs, dy;
  if (bench_run(MODELS "valve_bench_v1.yaml", NULL, 0, &qs))
    return;
  if (bench_run(MODELS "valve_bench_v1.yaml", sets, 2, &dy)) {
    bench_free(&qs);
    return;
  }
  double worst = 0;
  for (size_t k = 0; k < qs.n && k < dy.n; k++)
    if (qs.Q[k] > 3e-5)
      worst = fmax(worst, fabs(dy.dp[k] - qs.dp[k]) / qs.dp[k]);
  printf("bench with 0.5 g disc mass, 30 N s/m: dp within %.2e of the "
         "quasi-static curve\n",
         worst);
  CHECK(qs.n == dy.n, "sample counts differ");
  CHECK(worst < 5e-3, "dynamic and quasi-static differ by %g", worst);
  bench_free(&qs);
  bench_free(&dy);
}

/* A step of the drop on a lagging stack (tests/models/valve_lag_step.yaml):
 * the lift rises to L1 with tau_open and falls back with tau_close, as
 * the first-order closed forms have it. */
static void test_lag_step(void) {
  const char *paths[] = {"valve.lift"};
  dm_runsim s;
  if (dm_runsim_run(&s, MODELS "valve_lag_step.yaml", NULL, 0, paths, 1)) {
    CHECK(0, "valve_lag_step.yaml: %s", s.err.msg);
    dm_runsim_free(&s);
    return;
  }
  const double to = 0.3e-3, tc = 1.2e-3, t1 = 1.005e-3, t2 = 11.005e-3;
  double L1 = 0, worst_o = 0, worst_c = 0;
  for (size_t k = 0; k < s.n; k++)
    if (fabs(s.t[k] - 10.9e-3) < 1e-9)
      L1 = s.v[k];
  CHECK(L1 > 1e-5, "the stack did not open: lift %g at 10.9 ms", L1);
  for (size_t k = 0; k < s.n; k++) {
    double t = s.t[k], x = s.v[k];
    if (t > t1 && t < t1 + 5 * to)
      worst_o = fmax(worst_o, fabs(x - L1 * (1 - exp(-(t - t1) / to))) / L1);
    if (t > t2 && t < t2 + 3 * tc)
      worst_c = fmax(worst_c, fabs(x - L1 * exp(-(t - t2) / tc)) / L1);
  }
  printf("lagging lift, step to %.4f mm: opening within %.2e of "
         "L1 (1 - exp(-t/%.1f ms)), closing within %.2e of L1 exp(-t/%.1f "
         "ms)\n",
         L1 * 1e3, worst_o, to * 1e3, worst_c, tc * 1e3);
  /* the tanh blend of the time constants acts only within a few um of
   * the target: a few percent of L1 near the end of each transient */
  CHECK(worst_o < 0.015, "opening off the closed form by %g", worst_o);
  CHECK(worst_c < 0.015, "closing off the closed form by %g", worst_c);
  /* swapping the constants gives another curve: the test can tell */
  double at_o = 0, at_c = 0;
  for (size_t k = 0; k < s.n; k++) {
    if (fabs(s.t[k] - (t1 + to)) < 2.6e-5)
      at_o = s.v[k] / L1;
    if (fabs(s.t[k] - (t2 + tc)) < 2.6e-5)
      at_c = s.v[k] / L1;
  }
  printf("  at t = tau: opened to %.3f (1 - 1/e = 0.632), closed to %.3f "
         "(1/e = 0.368)\n",
         at_o, at_c);
  CHECK(fabs(at_o - 0.632) < 0.015, "opened to %g of L1 at tau_open", at_o);
  CHECK(fabs(at_c - 0.368) < 0.015, "closed to %g of L1 at tau_close", at_c);
  dm_runsim_free(&s);
}

/* ---- Jacobians at the special points ---------------------------------- */

static const char *jac_valve =
    "components:\n"
    "  valve:\n"
    "    type: shim_stack\n"
    "    discs: \"17.6x0.15*5,17.6x0.20,17.6x0.25\"\n"
    "    r_clamp: 4.5 mm\n"
    "    r_port: 6 mm\n"
    "    h_pre: 0.2 mm\n"
    "    y_max: 0.06 mm\n"
    "    A_port: 50 mm^2\n"
    "    mu_f: 0.25\n"
    "    %s\n"
    "connections:\n"
    "  up: [valve.a]\n"
    "  down: [valve.b]\n";

static void jac_at(const char *what, const char *extra, double pe, double x,
                   double rate) {
  char path[64], text[1024];
  snprintf(path, sizeof path, "/tmp/dm_shim_jac_%d.yaml", (int)getpid());
  snprintf(text, sizeof text, jac_valve, extra);
  FILE *f = fopen(path, "w");
  CHECK(f != NULL, "cannot write %s", path);
  if (!f)
    return;
  fputs(text, f);
  fclose(f);
  dm_registry *reg;
  dm_error err = {0};
  dm_model *m = NULL;
  dm_netlist *net = NULL;
  dm_registry_new(&reg, &err);
  dm_builtin_register(reg, &err);
  int rc = dm_model_load(path, reg, NULL, 0, &m, &err);
  if (!rc)
    rc = dm_netlist_build_ex(m, DM_NETLIST_NO_MATCHING, &net, &err);
  unlink(path);
  CHECK(rc == 0, "%s", err.msg);
  if (!rc) {
    size_t n = net->n;
    double *y = calloc(2 * n, sizeof *y), *yp = y + n, worst = 0;
    dm_dae_init(net, 0.0, y, yp, &err);
    const dm_inst *in = &net->inst[0];
    /* local: a, b, p_surf, p_el, p_fric, p_rate, x, v */
    double sgn[] = {-1, 1};
    for (int i = 0; i < 2; i++)
      for (int c = 0; c < 3; c++) {
        double pf = sgn[i] * 0.8e5;
        y[in->gidx[0]] = 1e5 + pe + pf + 300;
        y[in->gidx[1]] = 1e5;
        y[in->gidx[2]] = 1e5 + pe + pf;
        y[in->gidx[3]] = pe;
        y[in->gidx[4]] = pf;
        y[in->gidx[5]] = pe - 1.0;
        y[in->gidx[6]] = x;
        y[in->gidx[7]] = 0.0;
        yp[in->gidx[3]] = rate;
        yp[in->gidx[6]] = 1e-3 * sgn[i]; /* the lift's rate (lag, dynamics) */
        yp[in->gidx[5]] = rate * sgn[i];
        yp[in->gidx[4]] = 2e5 * sgn[i];
        double cj = c == 0 ? 0.0 : c == 1 ? 1e3 : 1e6;
        dm_jac_report r;
        CHECK(dm_dae_check_instance(net, 0, 0.5, y, yp, cj, &r) == 0,
              "%s: callback failed", what);
        worst = fmax(worst, r.max_err);
        CHECK(r.outside == 0, "%s: %d entries outside the pattern", what,
              r.outside);
        if (r.max_err > 1e-6)
          printf("  %s: error %.2e at (%d,%d): analytic %g, FD %g\n", what,
                 r.max_err, r.row, r.col, r.analytic, r.fd);
      }
    printf("Jacobian %-44s worst |J - FD| %.1e\n", what, worst);
    CHECK(worst < 1e-6, "%s: Jacobian error %g", what, worst);
    free(y);
  }
  dm_netlist_free(net);
  dm_model_free(m);
  dm_registry_free(reg);
}

static void test_jacobians(void) {
  /* the opening pressure and the stop pressure of this stack */
  dm_stack_geom g;
  memset(&g, 0, sizeof g);
  dm_error err = {0};
  dm_stack_parse_discs("17.6x0.15*5,17.6x0.20,17.6x0.25", &g, &err);
  g.r_clamp = 4.5e-3;
  g.r_port = 6e-3;
  g.r_seat = 8.8e-3;
  g.preload = 0.2e-3;
  g.y_max = 0.06e-3;
  g.E = 210e9;
  g.nu = 0.3;
  dm_stack *s;
  if (dm_stack_new(&g, &s, &err)) {
    CHECK(0, "%s", err.msg);
    return;
  }
  double p_open = s->p_open, p_stop = s->seg[s->n_seg - 1].p0;
  double w = 0.01 * p_open; /* the automatic kink half-width */
  printf("Jacobian points: opening %.3f bar, stop %.3f bar\n", p_open * 1e-5,
         p_stop * 1e-5);
  CHECK(s->seg[s->n_seg - 1].on[s->i_stop], "last segment not on the stop");
  const char *modes[] = {"m_eff: 0", "m_eff: 0.5 g",
                         "tau_open: 0.2 ms\n    tau_close: 1 ms"};
  const char *mode_names[] = {"q-s", "dynamic", "lag"};
  for (int md = 0; md < 3; md++) {
    char what[96];
    const double pts[] = {p_open, p_open - 0.5 * w, p_open + 0.5 * w, p_stop,
                          p_stop + 0.7 * w};
    /* lifts there, for the lift state of the dynamic mode (the kinks of
     * its seat and stop) */
    const double k1 = s->seg[1].dy;
    const double xs[] = {0.0, -0.5 * w * k1, 0.5 * w * k1, g.y_max,
                         g.y_max + 0.7 * w * k1};
    const char *names[] = {"at the opening", "opening - w/2", "opening + w/2",
                           "at the stop", "stop + 0.7 w"};
    for (int i = 0; i < 5; i++) {
      snprintf(what, sizeof what, "%s, %s", names[i], mode_names[md]);
      /* the lag's state a little off its target, within the blend */
      jac_at(what, modes[md], pts[i], md ? xs[i] + (md == 2) * 0.3e-6 : 0.0,
             3e5);
    }
    snprintf(what, sizeof what, "zero sliding rate, %s", mode_names[md]);
    jac_at(what, modes[md], 0.5 * (p_open + p_stop), md ? 0.5 * g.y_max : 0.0,
           0.0);
  }
  dm_stack_free(s);
}

int main(void) {
  test_flow_law_dA();
  test_bench_frictionless();
  test_bench_friction();
  test_bench_dynamic();
  test_lag_step();
  test_jacobians();
  return dm_test_end();
}

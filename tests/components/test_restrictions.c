/* The restrictions group against closed forms: the bleed needle's area
 * (thesis Eq. 3.15) and its turbulent flow (Eq. 3.14), the annular piston
 * leakage (Eq. 3.16) against the Poiseuille-Couette velocity profile of
 * the gap, the check valve's opening law on a pressure sweep and on a flow
 * bench (after the shim-valve paper's stand), the poppet valve's
 * mass-spring-damper response, and the Jacobians at the special points
 * (cracking, full open, seat and stop contacts). */
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "../unit/dm_runsim.h"
#include "../unit/dm_test.h"
#include "dm_dae.h"
#include "flow_law.h"

#define MODELS "models/"

static const double rt_pi = 3.14159265358979323846;
static const double rt_rho = 860.0, rt_mu = 0.017, rt_re_cr = 12.0;

/* ---- independent statements of the laws ------------------------------- */

/* Turbulent orifice flow Cd A sqrt(2|dp|/rho) sign(dp). */
static double rt_turbulent(double Cd, double A, double dp) {
  const double q = Cd * A * sqrt(2.0 * fabs(dp) / rt_rho);
  return dp < 0 ? -q : q;
}

/* Pressure drop at which the turbulent law reaches Re = Re_cr. */
static double rt_dp_cr(double Cd, double A) {
  const double D_h = sqrt(4.0 * A / rt_pi);
  const double v = rt_re_cr * rt_mu / (rt_rho * D_h) / Cd;
  return 0.5 * rt_rho * v * v;
}

/* Relative deviation of the regularized law from the turbulent one:
 * 1 - (1 + (dp_cr/dp)^2)^(-1/4) <= (dp_cr/dp)^2 / 4. */
static double rt_lam_tol(double Cd, double A, double dp) {
  if (dp == 0.0)
    return 0.0; /* Q = 0 exactly */
  const double r = rt_dp_cr(Cd, A) / dp;
  return 0.25 * r * r;
}

/* Thesis Eq. 3.15. */
static double rt_eq315(double D_b, double n, double n_max) {
  const double u = 1.0 - n / (2.0 * n_max);
  return 0.5 * rt_pi * D_b * D_b * (1.0 - u * u);
}

/* ---- the shared orifice law: dQ/dA, which variable areas rely on ---- */

static void test_flow_law_dA(void) {
  const dm_orifice_law law = {
      .Cd = 0.7, .rho = rt_rho, .mu = rt_mu, .Re_cr = rt_re_cr};
  const double As[] = {1e-9, 1e-7, 1e-5};
  double worst = 0;
  for (int i = 0; i < 3; i++) {
    const double dpc = rt_dp_cr(0.7, As[i]);
    const double dps[] = {0.1 * dpc, dpc, 3 * dpc, -2 * dpc, 100 * dpc};
    for (int j = 0; j < 5; j++) {
      double g, gA;
      dm_orifice_flow(&law, As[i], dps[j], &g, &gA);
      const double h = 1e-5 * As[i];
      const double fd = (dm_orifice_flow(&law, As[i] + h, dps[j], NULL, NULL) -
                         dm_orifice_flow(&law, As[i] - h, dps[j], NULL, NULL)) /
                        (2 * h);
      const double e = fabs(gA - fd) / fabs(fd);
      worst = fmax(worst, e);
      CHECK(e < 1e-7, "dQ/dA at A %g, dp %g Pa: %.9g, FD %.9g", As[i], dps[j],
            gA, fd);
    }
  }
  printf("flow_law: dQ/dA against central differences across the laminar "
         "and turbulent regions: worst %.2e\n",
         worst);
}

/* ---- a single instance on its own nodes (like the conformance harness) */

typedef struct rt_one {
  dm_registry *reg;
  dm_model *m;
  dm_netlist *net;
  double *y, *yp;
} rt_one;

static int rt_one_load(rt_one *o, const char *type, const char *params,
                       int n_ports) {
  memset(o, 0, sizeof *o);
  char path[96];
  snprintf(path, sizeof path, "/tmp/dm_restr_%d_%s.yaml", (int)getpid(), type);
  FILE *f = fopen(path, "w");
  if (!f)
    return -1;
  fprintf(f, "components:\n  dut: {type: %s, %s}\nconnections:\n", type,
          params);
  static const char *const names[] = {"a", "b", "x_piston", "x_wall"};
  for (int k = 0; k < n_ports; k++)
    fprintf(f, "  n%d: [dut.%s]\n", k, names[k]);
  fclose(f);
  dm_error err = {0};
  int rc = dm_registry_new(&o->reg, &err);
  if (!rc)
    rc = dm_builtin_register(o->reg, &err);
  if (!rc)
    rc = dm_model_load(path, o->reg, NULL, 0, &o->m, &err);
  if (!rc)
    rc = dm_netlist_build_ex(o->m, DM_NETLIST_NO_MATCHING, &o->net, &err);
  unlink(path);
  CHECK(rc == 0, "%s: %s", type, err.msg);
  if (rc)
    return rc;
  o->y = calloc(2 * o->net->n, sizeof *o->y);
  o->yp = o->y + o->net->n;
  return 0;
}

static void rt_one_free(rt_one *o) {
  free(o->y);
  dm_netlist_free(o->net);
  dm_model_free(o->m);
  dm_registry_free(o->reg);
}

/* Sets local unknown k (and its derivative) of the instance. */
static void rt_one_set(rt_one *o, int k, double y, double yp) {
  const size_t g = o->net->inst[0].gidx[k];
  o->y[g] = y;
  o->yp[g] = yp;
}

/* Outputs of the instance at the current point. */
static void rt_one_output(rt_one *o, double *out) {
  dm_inst *in = &o->net->inst[0];
  for (size_t k = 0; k < in->n_local; k++) {
    in->ly[k] = o->y[in->gidx[k]];
    in->lyp[k] = o->yp[in->gidx[k]];
  }
  dm_eval ev = {.t = 0.0, .y = in->ly, .yp = in->lyp};
  in->pub.type->output(&in->pub, &ev, out);
}

/* Worst scaled Jacobian error at the current point, over cj. */
static double rt_one_jac(rt_one *o, const char *where) {
  const double cjs[] = {0.0, 1e4};
  double worst = 0;
  for (int i = 0; i < 2; i++) {
    dm_jac_report r;
    int rc = dm_dae_check_instance(o->net, 0, 0.0, o->y, o->yp, cjs[i], &r);
    CHECK(rc == 0, "%s: callback returned %d", where, rc);
    CHECK(r.outside == 0, "%s: %d nonzeros outside the pattern (%d,%d)", where,
          r.outside, r.out_row, r.out_col);
    CHECK(r.max_err < 1e-6,
          "%s: Jacobian error %.3g at (%d,%d): analytic %.6g, FD %.6g", where,
          r.max_err, r.row, r.col, r.analytic, r.fd);
    worst = fmax(worst, r.max_err);
  }
  return worst;
}

/* ---- bleed ------------------------------------------------------------- */

static void test_bleed_area(void) {
  const double D_b = 1.2e-3, n_max = 40, A_min = 1e-9;
  const double clicks[] = {0, 1, 3, 5, 10, 15, 20, 30, 40};
  const char *paths[] = {"bleed.A", "bleed.Q", "bleed.dp"};
  double worst = 0;
  for (size_t i = 0; i < sizeof clicks / sizeof clicks[0]; i++) {
    char set[64];
    snprintf(set, sizeof set, "bleed.clicks=%g", clicks[i]);
    const char *sets[] = {set, "solver.t_end=0.05"};
    dm_runsim s;
    int rc = dm_runsim_run(&s, MODELS "bleed_sweep.yaml", sets, 2, paths, 3);
    CHECK(rc == 0, "%s", s.err.msg);
    if (rc == 0) {
      const double A = dm_runsim_at(&s, s.n - 1, 0);
      const double A_eq = A_min + rt_eq315(D_b, clicks[i], n_max);
      worst = fmax(worst, fabs(A - A_eq) / A_eq);
      CHECK(fabs(A - A_eq) <= 1e-12 * A_eq, "clicks %g: A %.9g, Eq. 3.15 %.9g",
            clicks[i], A, A_eq);
    }
    dm_runsim_free(&s);
  }
  printf("bleed: area against Eq. 3.15 + A_min at 9 settings: worst relative "
         "error %.2e; closed: A = A_min = %g m^2, open (40 clicks): %.4g "
         "m^2 = %.3f x the bore pi/4 D_b^2\n",
         worst, A_min, A_min + rt_eq315(D_b, 40, 40),
         (A_min + rt_eq315(D_b, 40, 40)) / (0.25 * rt_pi * D_b * D_b));

  /* Monotone in clicks over the whole travel (a fit may move it), and the
   * needle area equals the bore area at clicks = 2 n_max (1 - 1/sqrt 2). */
  double prev = -1;
  int monotone = 1;
  const double cross = 2 * n_max * (1 - 1 / sqrt(2.0));
  for (int k = 0; k <= 17; k++) {
    const double n = k < 17 ? 2.5 * k : cross;
    char set[64];
    snprintf(set, sizeof set, "bleed.clicks=%.17g", n);
    const char *sets[] = {set, "solver.t_end=0.01"};
    dm_runsim s;
    int rc = dm_runsim_run(&s, MODELS "bleed_sweep.yaml", sets, 2, paths, 1);
    CHECK(rc == 0, "%s", s.err.msg);
    if (rc == 0 && k < 17) {
      monotone &= dm_runsim_at(&s, 0, 0) > prev;
      prev = dm_runsim_at(&s, 0, 0);
    } else if (rc == 0) {
      const double A_bore = 0.25 * rt_pi * D_b * D_b;
      CHECK(fabs(dm_runsim_at(&s, 0, 0) - A_min - A_bore) < 1e-12 * A_bore,
            "at %.4g clicks the needle area %.9g is not the bore area %.9g", n,
            dm_runsim_at(&s, 0, 0) - A_min, A_bore);
    }
    dm_runsim_free(&s);
  }
  CHECK(monotone, "area not strictly increasing in clicks");

  /* Beyond the travel, and negative settings, are refused. */
  const char *bad[] = {"bleed.clicks=40.5", "bleed.clicks=-1"};
  for (int i = 0; i < 2; i++) {
    dm_runsim s;
    int rc = dm_runsim_run(&s, MODELS "bleed_sweep.yaml", &bad[i], 1, paths, 1);
    CHECK(rc != 0, "%s accepted", bad[i]);
    dm_runsim_free(&s);
  }
}

static void test_bleed_flow(void) {
  const double D_b = 1.2e-3, Cd = 0.7, A_min = 1e-9;
  const char *paths[] = {"bleed.Q", "bleed.dp", "bleed.A"};
  const double clicks[] = {0, 10, 40};
  for (int i = 0; i < 3; i++) {
    char set[64];
    snprintf(set, sizeof set, "bleed.clicks=%g", clicks[i]);
    const char *sets[] = {set};
    dm_runsim s;
    int rc = dm_runsim_run(&s, MODELS "bleed_sweep.yaml", sets, 1, paths, 3);
    CHECK(rc == 0, "%s", s.err.msg);
    if (rc) {
      dm_runsim_free(&s);
      continue;
    }
    const double A = A_min + rt_eq315(D_b, clicks[i], 40);
    double worst = 0, worst_sym = 0;
    for (size_t k = 0; k < s.n; k++) {
      const double Q = dm_runsim_at(&s, k, 0), dp = dm_runsim_at(&s, k, 1);
      /* the sweep is symmetric: sample n-1-k has the opposite drop */
      worst_sym = fmax(worst_sym, fabs(Q + dm_runsim_at(&s, s.n - 1 - k, 0)));
      if (fabs(dp) < 2e5)
        continue;
      const double Qt = rt_turbulent(Cd, A, dp);
      const double e = fabs(Q - Qt) / fabs(Qt);
      worst = fmax(worst, e);
      CHECK(e <= 1.01 * rt_lam_tol(Cd, A, dp) + 1e-9,
            "clicks %g, dp %g Pa: Q %.9g, turbulent %.9g", clicks[i], dp, Q,
            Qt);
      CHECK((Q > 0) == (dp > 0), "flow against the pressure drop at %g Pa", dp);
    }
    printf("bleed at %2g clicks: Q at |dp| >= 2 bar within %.2e of Cd A "
           "sqrt(2 dp / rho) (dp_cr %.3g Pa), Q(-dp) + Q(dp) <= %.1e m^3/s\n",
           clicks[i], worst, rt_dp_cr(Cd, A), worst_sym);
    CHECK(worst_sym < 1e-12 * fabs(dm_runsim_at(&s, s.n - 1, 0)),
          "not antisymmetric: %g", worst_sym);
    dm_runsim_free(&s);
  }

  /* A bore in series: two orifices, the same flow through both, pressure
   * drops adding: Q = Cd sqrt(2 dp / rho) / sqrt(1/A_1^2 + 1/A_bore^2). */
  const char *sets[] = {"bleed.clicks=40", "bleed.D_bore=1.2 mm"};
  dm_runsim s;
  int rc = dm_runsim_run(&s, MODELS "bleed_sweep.yaml", sets, 2, paths, 3);
  CHECK(rc == 0, "%s", s.err.msg);
  if (rc == 0) {
    const double A1 = A_min + rt_eq315(D_b, 40, 40);
    const double Ab = 0.25 * rt_pi * D_b * D_b;
    const double dp = dm_runsim_at(&s, s.n - 1, 1);
    const double Q = dm_runsim_at(&s, s.n - 1, 0);
    const double Qs =
        Cd * sqrt(2 * dp / rt_rho) / sqrt(1 / (A1 * A1) + 1 / (Ab * Ab));
    printf("bleed with a bore in series, fully open: A %.4g m^2 (needle %.4g, "
           "bore %.4g), Q %.6g vs two orifices in series %.6g m^3/s\n",
           dm_runsim_at(&s, s.n - 1, 2), A1, Ab, Q, Qs);
    CHECK(fabs(Q - Qs) <= (1.01 * rt_lam_tol(Cd, Ab, dp) + 1e-9) * Qs,
          "series flow %g vs %g", Q, Qs);
    CHECK(dm_runsim_at(&s, s.n - 1, 2) < Ab, "area above the bore's");
  }
  dm_runsim_free(&s);
}

/* ---- annular leakage ---------------------------------------------------- */

static const double an_D = 0.036, an_c = 20e-6, an_L = 0.01;

static void test_annular_poiseuille(void) {
  const char *paths[] = {"gap.Q",        "gap.Q_couette", "gap.dp",
                         "gap.F_piston", "piston.F",      "wall.F"};
  const double eccs[] = {0.0, 0.5};
  for (int i = 0; i < 2; i++) {
    char set[64];
    snprintf(set, sizeof set, "gap.ecc=%g", eccs[i]);
    const char *sets[] = {set};
    dm_runsim s;
    int rc =
        dm_runsim_run(&s, MODELS "annular_poiseuille.yaml", sets, 1, paths, 6);
    CHECK(rc == 0, "%s", s.err.msg);
    if (rc == 0) {
      const size_t k = s.n - 1;
      const double dp = 49e5, e = eccs[i];
      const double Qx = (1 + 1.5 * e * e) * dp * pow(an_c, 3) /
                        (12 * rt_mu * an_L) * rt_pi * an_D;
      const double Q = dm_runsim_at(&s, k, 0);
      printf("annular leakage, v = 0, dp = 49 bar, ecc %.1f: Q %.6g m^3/s, "
             "Poiseuille (1 + 1.5 e^2) dp c^3 pi D / (12 mu L) = %.6g\n",
             e, Q, Qx);
      CHECK(fabs(dm_runsim_at(&s, k, 2) - dp) < 1e-6 * dp, "dp %g",
            dm_runsim_at(&s, k, 2));
      CHECK(fabs(Q - Qx) < 1e-9 * Qx, "Q %g vs %g", Q, Qx);
      CHECK(dm_runsim_at(&s, k, 1) == 0.0, "Couette flow %g at rest",
            dm_runsim_at(&s, k, 1));
      /* The supports hold what the gap pushes: opposite, equal. */
      CHECK(fabs(dm_runsim_at(&s, k, 4) + dm_runsim_at(&s, k, 3)) < 1e-9,
            "piston support %g vs gap force %g", dm_runsim_at(&s, k, 4),
            dm_runsim_at(&s, k, 3));
      CHECK(fabs(dm_runsim_at(&s, k, 4) + dm_runsim_at(&s, k, 5)) < 1e-9,
            "net force on piston + wall %g",
            dm_runsim_at(&s, k, 4) + dm_runsim_at(&s, k, 5));
    }
    dm_runsim_free(&s);
  }
}

static void test_annular_couette(void) {
  const char *paths[] = {"gap.Q", "gap.Q_pressure", "gap.v", "gap.dp",
                         "piston.F"};
  for (int bore = 1; bore >= 0; bore--) {
    char set[64];
    snprintf(set, sizeof set, "gap.bore_displacement=%d", bore);
    const char *sets[] = {set};
    dm_runsim s;
    int rc =
        dm_runsim_run(&s, MODELS "annular_couette.yaml", sets, 1, paths, 5);
    CHECK(rc == 0, "%s", s.err.msg);
    if (rc == 0) {
      const double v = 0.5, Qc = v * an_c * rt_pi * an_D / 2;
      const double drag = rt_mu * v / an_c * rt_pi * an_D * an_L;
      double worst = 0, worst_f = 0;
      for (size_t k = 1; k < s.n; k++) {
        const double Q = dm_runsim_at(&s, k, 0);
        worst = fmax(worst, fabs(Q - (bore ? Qc : -Qc)) / Qc);
        worst_f = fmax(worst_f, fabs(dm_runsim_at(&s, k, 4) - drag) / drag);
        CHECK(fabs(dm_runsim_at(&s, k, 2) - v) < 1e-6 * v, "v %g",
              dm_runsim_at(&s, k, 2));
        CHECK(dm_runsim_at(&s, k, 1) == 0.0 && dm_runsim_at(&s, k, 3) == 0.0,
              "pressure flow %g at dp %g", dm_runsim_at(&s, k, 1),
              dm_runsim_at(&s, k, 3));
      }
      printf("annular leakage, dp = 0, piston at %.1f m/s towards a, "
             "bore_displacement %d: Q = %+.6g m^3/s (%s v c pi D / 2 = "
             "%+.6g, worst error %.1e); the actuator pushes %.4g N against "
             "the drag mu v pi D L / c = %.4g N\n",
             v, bore, dm_runsim_at(&s, s.n - 1, 0), bore ? "+" : "-",
             bore ? Qc : -Qc, worst, dm_runsim_at(&s, s.n - 1, 4), drag);
      CHECK(worst < 1e-6, "Couette flow off by %g", worst);
      CHECK(worst_f < 1e-6, "drag off by %g", worst_f);
    }
    dm_runsim_free(&s);
  }
}

/* The gap's velocity profile, from the Navier-Stokes equations in a thin
 * plane channel (y from the wall, 0, to the piston, c; s along +x, towards
 * a; pressure rising towards a by dp over L):
 *   u(y) = (dp / L) (y^2 - c y) / (2 mu) + v y / c.
 * The test integrates it numerically and compares with the component. */
typedef struct an_profile {
  double Q_wall; /* flow from a to b through a plane fixed to the wall */
  double Q_rel;  /* ... through a plane moving with the piston */
  double diss;   /* viscous dissipation mu int (du/dy)^2 */
  double F_sh;   /* shear force of the oil on the piston along +x */
} an_profile;

static an_profile an_profile_of(double dp, double v) {
  const int N = 2000;
  const double h = an_c / N, g = dp / an_L;
  double qu = 0, qd = 0;
  for (int i = 0; i <= N; i++) { /* Simpson */
    const double y = i * h, w = (i == 0 || i == N) ? 1 : (i % 2 ? 4 : 2);
    const double u = g * (y * y - an_c * y) / (2 * rt_mu) + v * y / an_c;
    const double du = g * (2 * y - an_c) / (2 * rt_mu) + v / an_c;
    qu += w * u;
    qd += w * rt_mu * du * du;
  }
  qu *= h / 3;
  qd *= h / 3;
  const double piD = rt_pi * an_D;
  const double du_c = g * an_c / (2 * rt_mu) + v / an_c;
  return (an_profile){.Q_wall = -piD * qu,
                      .Q_rel = -piD * (qu - v * an_c),
                      .diss = piD * an_L * qd,
                      .F_sh = -piD * an_L * rt_mu * du_c};
}

static void test_annular_profile(void) {
  double worst_q = 0, worst_p = 0, worst_f = 0;
  for (int bore = 0; bore <= 1; bore++) {
    rt_one o;
    char params[160];
    snprintf(params, sizeof params,
             "D: %.17g, c: %.17g, L: %.17g, bore_displacement: %d", an_D, an_c,
             an_L, bore);
    if (rt_one_load(&o, "annular_leakage", params, 4))
      return;
    const double dps[] = {0, 30e5, -12e5, 5e5};
    const double vs[] = {0.8, 0, 0.3, -1.5};
    for (int i = 0; i < 4; i++) {
      rt_one_set(&o, 0, 40e5 + dps[i], 0);
      rt_one_set(&o, 1, 40e5, 0);
      rt_one_set(&o, 2, 0.01, vs[i] + 0.2); /* the wall moves too */
      rt_one_set(&o, 3, -0.02, 0.2);
      double out[8];
      rt_one_output(&o, out);
      const an_profile pr = an_profile_of(dps[i], vs[i]);
      const double Qx = bore ? pr.Q_rel : pr.Q_wall;
      const double qs = fmax(fabs(pr.Q_rel), fabs(pr.Q_wall));
      worst_q = fmax(worst_q, fabs(out[0] - Qx) / qs);
      CHECK(fabs(out[0] - Qx) < 1e-9 * qs,
            "bore %d, dp %g, v %g: Q %.9g, profile %.9g", bore, dps[i], vs[i],
            out[0], Qx);
      /* Power into the component, hydraulic + mechanical, is the viscous
       * dissipation: Q dp + F_x_piston v_p + F_x_wall v_w. */
      const double P = dps[i] * out[0] - out[5] * vs[i];
      const double ps = fmax(pr.diss, 1e-30);
      worst_p = fmax(worst_p, fabs(P - pr.diss) / ps);
      CHECK(fabs(P - pr.diss) < 1e-9 * ps && fabs(out[6] - pr.diss) < 1e-9 * ps,
            "bore %d, dp %g, v %g: power in %.9g, P_diss %.9g, profile "
            "dissipation %.9g",
            bore, dps[i], vs[i], P, out[6], pr.diss);
      /* The force on the piston: the shear, plus, with the bore-area
       * displacement, the pressure on the gap annulus pi D c that a piston
       * counted with the full bore area had taken as its own. */
      const double Fx = pr.F_sh + (bore ? dps[i] * rt_pi * an_D * an_c : 0.0);
      const double fs = fmax(fabs(Fx), 1e-3);
      worst_f = fmax(worst_f, fabs(out[5] - Fx) / fs);
      CHECK(fabs(out[5] - Fx) < 1e-9 * fs, "bore %d: force %.9g vs %.9g", bore,
            out[5], Fx);
    }
    rt_one_free(&o);
  }
  printf("annular leakage against the integrated velocity profile: flow "
         "%.1e, power in = dissipation %.1e, piston force %.1e (worst "
         "relative)\n",
         worst_q, worst_p, worst_f);
}

/* Two sealed chambers, displacement emulated by flow sources: the steady
 * leakage pressure is the same whichever way the displacement is counted,
 * dp = A_eff v / G with A_eff = pi D^2/4 + pi D c/2 (+ pi c^2). */
static double an_sealed(int bore, double *Q) {
  const double v = 1e-3;
  const double A = bore ? 0.25 * rt_pi * (an_D + 2 * an_c) * (an_D + 2 * an_c)
                        : 0.25 * rt_pi * an_D * an_D;
  char s0[64], s1[64], s2[64];
  snprintf(s0, sizeof s0, "gap.bore_displacement=%d", bore);
  snprintf(s1, sizeof s1, "ahead.Q=%.17g", A * v);
  snprintf(s2, sizeof s2, "behind.Q=%.17g", -A * v);
  const char *sets[] = {s0, s1, s2};
  const char *paths[] = {"gap.dp", "gap.Q"};
  dm_runsim s;
  int rc = dm_runsim_run(&s, MODELS "annular_sealed.yaml", sets, 3, paths, 2);
  CHECK(rc == 0, "%s", s.err.msg);
  double dp = rc ? NAN : dm_runsim_at(&s, s.n - 1, 0);
  *Q = rc ? NAN : dm_runsim_at(&s, s.n - 1, 1);
  dm_runsim_free(&s);
  return dp;
}

static void test_annular_sealed(void) {
  const double v = 1e-3;
  const double G = pow(an_c, 3) * rt_pi * an_D / (12 * rt_mu * an_L);
  const double A_eff = 0.25 * rt_pi * an_D * an_D + 0.5 * rt_pi * an_D * an_c;
  double Q1, Q0;
  const double dp1 = an_sealed(1, &Q1), dp0 = an_sealed(0, &Q0);
  const double dpx = A_eff * v / G;
  printf("sealed piston at 1 mm/s: steady dp %.7g Pa (bore area counted), "
         "%.7g Pa (piston area counted), closed form A_eff v / G = %.7g "
         "Pa; without the Couette term they would differ by %.2g %%\n",
         dp1, dp0, dpx, 100 * rt_pi * an_D * an_c / A_eff);
  CHECK(fabs(dp1 - dp0) < 1e-5 * dpx, "the two conventions disagree: %g vs %g",
        dp1, dp0);
  CHECK(fabs(dp1 - dpx) < 1e-5 * dpx, "dp %g vs %g", dp1, dpx);
  CHECK(fabs(dp0 - dpx) < 1e-5 * dpx, "dp %g vs %g", dp0, dpx);
  CHECK(Q1 > 0 && Q0 > 0, "leakage must run from a (ahead) to b");
}

/* ---- check valve --------------------------------------------------------- */

static const double cv_crack = 5e5, cv_open = 15e5, cv_Amax = 1e-5,
                    cv_Aleak = 1e-9, cv_h = 0.02, cv_Cd = 0.7;

/* The ideal law: linear opening between cracking and full open. */
static double cv_ideal_area(double dp) {
  double z = (dp - cv_crack) / cv_open;
  z = z < 0 ? 0 : (z > 1 ? 1 : z);
  return cv_Aleak + (cv_Amax - cv_Aleak) * z;
}

/* Bound on |Q - Q_ideal|: the documented rounding of the opening,
 * |s - clamp(z)| <= h / (1 - 2h), plus the laminar region. */
static double cv_bound(double dp, double extra) {
  const double A = cv_ideal_area(dp);
  return cv_Cd * (cv_Amax - cv_Aleak) * cv_h / (1 - 2 * cv_h) *
             sqrt(2 * fabs(dp) / rt_rho) +
         (1.01 * rt_lam_tol(cv_Cd, A, dp) + extra) *
             fabs(rt_turbulent(cv_Cd, A, dp)) +
         1e-12;
}

static void test_check_valve_sweep(void) {
  const char *paths[] = {"valve.Q", "valve.dp", "valve.opening", "valve.A"};
  dm_runsim s;
  int rc =
      dm_runsim_run(&s, MODELS "check_valve_sweep.yaml", NULL, 0, paths, 4);
  CHECK(rc == 0, "%s", s.err.msg);
  if (rc) {
    dm_runsim_free(&s);
    return;
  }
  int n_closed = 0, n_reverse = 0, n_opening = 0, n_open = 0, rising = 1;
  double worst_rev = 0, worst_open = 0, prevQ = -1, s_mid = NAN;
  for (size_t k = 0; k < s.n; k++) {
    const double Q = dm_runsim_at(&s, k, 0), dp = dm_runsim_at(&s, k, 1);
    const double op = dm_runsim_at(&s, k, 2), A = dm_runsim_at(&s, k, 3);
    if (fabs(dp - (cv_crack + 0.5 * cv_open)) < 1.0)
      s_mid = op;
    if (dp <= cv_crack) {
      n_closed++;
      CHECK(op == 0.0 && A == cv_Aleak, "dp %g below cracking: opening %g", dp,
            op);
      /* leakage only, in either direction */
      CHECK(fabs(Q) <= fabs(rt_turbulent(cv_Cd, cv_Aleak, dp)) * (1 + 1e-12),
            "dp %g: |Q| %g above the leak law", dp, Q);
      if (dp < 0) {
        n_reverse++;
        CHECK(Q < 0, "reverse flow %g at dp %g has the wrong sign", Q, dp);
        const double Ql = rt_turbulent(cv_Cd, cv_Aleak, dp);
        if (dp < -2e5)
          worst_rev = fmax(worst_rev, fabs(Q - Ql) / fabs(Ql));
        CHECK(fabs(Q - Ql) <=
                  (1.01 * rt_lam_tol(cv_Cd, cv_Aleak, dp) + 1e-9) * fabs(Ql),
              "reverse leak %g vs %g", Q, Ql);
      }
    } else if (dp < cv_crack + cv_open) {
      n_opening++;
      rising &= Q > prevQ;
      CHECK(fabs(Q - rt_turbulent(cv_Cd, cv_ideal_area(dp), dp)) <=
                cv_bound(dp, 1e-9),
            "opening, dp %g: Q %g vs ideal %g", dp, Q,
            rt_turbulent(cv_Cd, cv_ideal_area(dp), dp));
    } else {
      n_open++;
      CHECK(op == 1.0 && A == cv_Amax, "dp %g above full open: opening %g", dp,
            op);
      const double Qt = rt_turbulent(cv_Cd, cv_Amax, dp);
      worst_open = fmax(worst_open, fabs(Q - Qt) / Qt);
      CHECK(fabs(Q - Qt) <= (1.01 * rt_lam_tol(cv_Cd, cv_Amax, dp) + 1e-9) * Qt,
            "open, dp %g: Q %g vs %g", dp, Q, Qt);
    }
    if (dp > cv_crack)
      prevQ = Q;
  }
  printf("check valve sweep -10..40 bar: %d samples closed (%d reverse, "
         "leak law within %.1e below -2 bar), %d opening (flow rising: %s), %d "
         "fully open "
         "(Cd A_max sqrt(2 dp/rho) within %.1e); opening at mid-pressure "
         "%.6f\n",
         n_closed, n_reverse, worst_rev, n_opening, rising ? "yes" : "no",
         n_open, worst_open, s_mid);
  CHECK(n_reverse > 100 && n_opening > 100 && n_open > 100,
        "sweep does not cover the regimes");
  CHECK(rising, "flow not rising with the pressure while opening");
  CHECK(fabs(s_mid - 0.5) < 1e-9, "opening %g halfway", s_mid);
  dm_runsim_free(&s);
}

/* dp on the falling branch at pump flow q (linear interpolation). */
static double cv_falling_dp(const dm_runsim *s, double q) {
  for (size_t k = s->n - 1; k > 0; k--) {
    const double q0 = dm_runsim_at(s, k, 0), q1 = dm_runsim_at(s, k - 1, 0);
    if (s->t[k - 1] >= 2.0 && q0 <= q && q <= q1 && q1 > q0)
      return dm_runsim_at(s, k, 2) +
             (dm_runsim_at(s, k - 1, 2) - dm_runsim_at(s, k, 2)) * (q - q0) /
                 (q1 - q0);
  }
  return NAN;
}

typedef struct cv_bench_result {
  double H;     /* hysteresis width (paper Eq. 5) [%] */
  int n_off;    /* samples off the quasi-static law (beyond its bound) */
  double Q_off; /* largest pump flow at such a sample [m^3/s] */
} cv_bench_result;

/* One bench run: the valve's law, the outlet and the column balance, and
 * the hysteresis between the rising and the falling branch. With
 * strict, every sample must follow the quasi-static law. */
static cv_bench_result cv_bench(const char *model, const char *set,
                                double extra, int strict, const char *label) {
  cv_bench_result res = {NAN, 0, 0};
  const char *paths[] = {"pump.Q", "valve.Q", "valve.dp", "tank.Q",
                         "valve.opening"};
  const char *sets[] = {set};
  dm_runsim s;
  int rc = dm_runsim_run(&s, model, sets, set ? 1 : 0, paths, 5);
  CHECK(rc == 0, "%s: %s", label, s.err.msg);
  if (rc) {
    dm_runsim_free(&s);
    return res;
  }
  const double VK = (set ? 0.02e-3 : 0.2e-3) / 1.5e9;
  double worst_law = 0, worst_out = 0, worst_vol = 0, H = 0, dp_max = 0;
  double Qmax = 0, vol = 0;
  int n_open = 0;
  for (size_t k = 0; k < s.n; k++) {
    const double Qp = dm_runsim_at(&s, k, 0), Q = dm_runsim_at(&s, k, 1);
    const double dp = dm_runsim_at(&s, k, 2);
    dp_max = fmax(dp_max, dp);
    Qmax = fmax(Qmax, Qp);
    n_open += dm_runsim_at(&s, k, 4) == 1.0;
    /* the valve's characteristic: the quasi-static law */
    const double Qi = rt_turbulent(cv_Cd, cv_ideal_area(dp), dp);
    const double e = fabs(Q - Qi);
    worst_law = fmax(worst_law, e / cv_bound(dp, extra));
    if (e > cv_bound(dp, extra)) {
      res.n_off++;
      res.Q_off = fmax(res.Q_off, Qp);
      CHECK(!strict, "%s t = %g: dp %g, Q %g, law %g", label, s.t[k], dp, Q,
            Qi);
    }
    /* the tank receives what the valve passes */
    worst_out = fmax(worst_out, fabs(Q + dm_runsim_at(&s, k, 3)));
    /* the column stores the difference: int (Q_pump - Q_valve) dt =
     * V/K (p - p0) (trapezoids; the pump flow is piecewise linear) */
    if (k > 0)
      vol += 0.5 * (s.t[k] - s.t[k - 1]) *
             (Qp - Q + dm_runsim_at(&s, k - 1, 0) - dm_runsim_at(&s, k - 1, 1));
    worst_vol = fmax(worst_vol, fabs(vol - VK * dp));
    /* hysteresis width between the rising and the falling branch at the
     * same pump flow */
    if (s.t[k] < 2.0 && Qp > 1.0 / 60000) {
      const double dd = cv_falling_dp(&s, Qp);
      if (isfinite(dd))
        H = fmax(H, fabs(dp - dd));
    }
  }
  res.H = H * 100 / dp_max;
  printf("%s: dp-Q off the quasi-static law by at most %.2f of the "
         "rounding bound (%d samples beyond it), outlet balance %.1e m^3/s, "
         "column "
         "balance %.2e of V/K dp_max, hysteresis H = %.3f %% of %.2f bar, "
         "%d samples fully open\n",
         label, worst_law, res.n_off, worst_out, worst_vol / (VK * dp_max),
         res.H, dp_max / 1e5, n_open);
  CHECK(Qmax > 39.9 / 60000, "%s: pump did not reach 40 l/min", label);
  CHECK(n_open > 100, "%s: never fully open", label);
  /* the tank's flow is an algebraic unknown, solved to atol 1e-8 times its
   * nominal 1e-4 m^3/s */
  CHECK(worst_out < 1e-10, "%s: outlet balance off by %g m^3/s", label,
        worst_out);
  /* pumped = passed + stored, to 5e-6 of the 1.33 l pumped (trapezoids
   * over 2 ms samples; stored at most V/K dp_max = 5.2e-7 m^3 on the
   * 0.2 l column). A chattering valve is not resolved by the samples. */
  CHECK(!strict || worst_vol < 5e-6 * 4 * 20.0 / 60000,
        "%s: column balance off by %g m^3", label, worst_vol);
  dm_runsim_free(&s);
  return res;
}

/* Routh-Hurwitz for the poppet on the column, linearized at the drop dp
 * of the quasi-static law: m x'' + d x' + k x = A_p p,
 * C p' = -K_q x - K_c p (C = V/K, K_q = dQ/dx, K_c = dQ/dp), i.e.
 * m C s^3 + (m K_c + d C) s^2 + (k C + d K_c) s + k K_c + A_p K_q = 0,
 * stable iff (m K_c + d C)(k C + d K_c) > m C (k K_c + A_p K_q).
 * Returns the largest pump flow [m^3/s] at which it is unstable. */
static double cv_unstable_below(double V) {
  const double m = 2e-3, k = 75e3, A_p = 50e-6, x_max = 1e-3, zeta = 0.7;
  const double d = 2 * zeta * sqrt(k * m), C = V / 1.5e9;
  double q_max = 0;
  for (int i = 1; i < 400; i++) {
    const double dp = cv_crack + cv_open * i / 400.0;
    const double A = cv_ideal_area(dp), q = rt_turbulent(cv_Cd, A, dp);
    const double Kq =
        cv_Cd * (cv_Amax - cv_Aleak) / x_max * sqrt(2 * dp / rt_rho);
    const double Kc = q / (2 * dp);
    if ((m * Kc + d * C) * (k * C + d * Kc) <= m * C * (k * Kc + A_p * Kq))
      q_max = q;
  }
  return q_max;
}

/* The quasi-static valve itself has no hysteresis: what the bench shows
 * is the column's compliance (the rising branch lags by V/K dp/dt), so it
 * shrinks with the column's volume. The poppet valve follows the same
 * law on the 0.2 l column; on a ten times stiffer column it chatters at
 * low flow, where the linearized valve-column system is unstable. */
static void test_check_valve_bench(void) {
  const char *qs = MODELS "check_valve_bench.yaml";
  const char *dyn = MODELS "check_valve_dynamic_bench.yaml";
  const char *small = "column.V=0.02 l";
  cv_bench_result r = cv_bench(qs, NULL, 1e-6, 1, "bench, check_valve");
  cv_bench_result r10 =
      cv_bench(qs, small, 1e-6, 1, "bench, check_valve, column V/10");
  CHECK(r.H < 1.0, "hysteresis %g %%", r.H);
  CHECK(r10.H < 0.15 * r.H,
        "hysteresis %g %% does not shrink with the compliance (%g %% at "
        "V/10)",
        r.H, r10.H);

  cv_bench_result d =
      cv_bench(dyn, NULL, 1e-3, 1, "bench, check_valve_dynamic");
  CHECK(d.H < 1.0, "dynamic valve: hysteresis %g %%", d.H);
  const double q1 = cv_unstable_below(0.2e-3), q10 = cv_unstable_below(2e-5);
  cv_bench_result d10 =
      cv_bench(dyn, small, 1e-3, 0, "bench, check_valve_dynamic, column V/10");
  printf("poppet valve on the column, Routh-Hurwitz: unstable below %.2f "
         "l/min at V = 0.2 l, below %.2f l/min at V/10; the V/10 run leaves "
         "the quasi-static law at %d samples, all at pump flows <= %.2f "
         "l/min\n",
         q1 * 60000, q10 * 60000, d10.n_off, d10.Q_off * 60000);
  CHECK(q1 == 0.0, "0.2 l column predicted unstable below %g", q1);
  CHECK(q10 > 0.0, "V/10 column predicted stable");
  CHECK(d10.n_off > 10, "no chatter on the stiff column (%d samples)",
        d10.n_off);
  CHECK(d10.Q_off < 2.5 * q10,
        "off the law at %g l/min, far above the predicted %g l/min",
        d10.Q_off * 60000, q10 * 60000);
}

/* Unit-step response of m x'' + d x' + k x = k X H(t), integrated once:
 * Y(t) = int_0^t x_step. Then the response to a ramp of duration T is
 * (Y(t) - Y(t - T)) / T. */
static double cv_Y(double t, double w, double z, double X) {
  if (t <= 0)
    return 0;
  const double a = z * w, b = w * sqrt(1 - z * z), beta = z / sqrt(1 - z * z);
  const double ea = exp(-a * t), c = cos(b * t), s = sin(b * t);
  const double Ic = (ea * (-a * c + b * s) + a) / (w * w);
  const double Is = (ea * (-a * s - b * c) + b) / (w * w);
  return X * (t - Ic - beta * Is);
}

static void test_check_valve_step(void) {
  const char *paths[] = {"valve.x", "valve.opening", "valve.A",
                         "valve.F_contact", "valve.dp"};
  dm_runsim s;
  int rc = dm_runsim_run(&s, MODELS "check_valve_step.yaml", NULL, 0, paths, 5);
  CHECK(rc == 0, "%s", s.err.msg);
  if (rc) {
    dm_runsim_free(&s);
    return;
  }
  const double k = 75e3, m = 2e-3, zeta = 0.2, A_p = 50e-6, x_max = 1e-3;
  const double w = sqrt(k / m), X = A_p * 7.5e5 / k, t0 = 6e-3, T = 2e-5;
  double worst = 0, peak = 0, x_first = NAN;
  int touched = 0;
  double min_after = HUGE_VAL;
  for (size_t i = 0; i < s.n; i++) {
    const double t = s.t[i], x = dm_runsim_at(&s, i, 0);
    if (t >= t0 && t <= 26.9e-3) {
      const double xc =
          (cv_Y(t - t0, w, zeta, X) - cv_Y(t - t0 - T, w, zeta, X)) / T;
      worst = fmax(worst, fabs(x - xc));
      peak = fmax(peak, x);
      CHECK(dm_runsim_at(&s, i, 3) == 0.0,
            "contact force %g between seat and stop", dm_runsim_at(&s, i, 3));
    }
    if (!touched && x >= x_max) {
      touched = 1;
      x_first = t;
    }
    if (touched)
      min_after = fmin(min_after, x);
  }
  /* overshoot of the linear oscillator: exp(-pi zeta / sqrt(1 - zeta^2)) */
  const double over = exp(-rt_pi * zeta / sqrt(1 - zeta * zeta));
  printf("poppet step to half open: max |x - closed form| = %.3g m (%.2g of "
         "the final lift), peak %.4f mm vs %.4f mm (overshoot %.1f %%)\n",
         worst, worst / X, peak * 1e3, X * (1 + over) * 1e3, 100 * over);
  CHECK(worst < 1e-4 * X, "step response off by %g m", worst);
  /* At 50 bar the poppet lands on its stop and stays: the stop presses
   * back with A_p (dp - p_crack) - k x, penetration (that force)/k_c + w. */
  const size_t e = s.n - 1;
  const double x = dm_runsim_at(&s, e, 0), dp = dm_runsim_at(&s, e, 4);
  const double Fc = A_p * (dp - 5e5) - k * x;
  const double x_eq = x_max + 1e-6 + Fc / 1e7;
  printf("poppet at 50 bar: lands at %.3f ms, x = %.6f mm (stop at %.3f mm, "
         "penetration %.2f um, expected %.2f um), lowest after landing "
         "%.6f mm, contact force %.2f N vs %.2f N\n",
         x_first * 1e3, x * 1e3, x_max * 1e3, (x - x_max) * 1e6,
         (x_eq - x_max) * 1e6, min_after * 1e3, -dm_runsim_at(&s, e, 3), Fc);
  CHECK(fabs(x - x_eq) < 1e-3 * (x_eq - x_max), "stop position %g vs %g", x,
        x_eq);
  CHECK(fabs(-dm_runsim_at(&s, e, 3) - Fc) < 1e-6 * Fc, "stop force %g vs %g",
        -dm_runsim_at(&s, e, 3), Fc);
  CHECK(dm_runsim_at(&s, e, 1) == 1.0 && dm_runsim_at(&s, e, 2) == 1e-5,
        "not fully open on the stop");
  CHECK(min_after > x_max - 1e-6, "bounced off the stop to %g", min_after);
  dm_runsim_free(&s);
}

static void test_check_valve_jacobians(void) {
  rt_one o;
  if (rt_one_load(&o, "check_valve",
                  "p_crack: 5e5, dp_open: 15e5, A_max: 1e-5, A_leak: 1e-9", 2))
    return;
  const double f[] = {-0.5, 0,    1e-9, 0.01, 0.02, 0.03, 0.04, 0.05,
                      0.5,  0.95, 0.96, 0.97, 0.98, 0.99, 1,    1.5};
  double worst = 0;
  for (size_t i = 0; i < sizeof f / sizeof f[0]; i++) {
    char where[64];
    snprintf(where, sizeof where, "check_valve at z = %g", f[i]);
    rt_one_set(&o, 0, 2e5 + cv_crack + f[i] * cv_open, 0);
    rt_one_set(&o, 1, 2e5, 0);
    worst = fmax(worst, rt_one_jac(&o, where));
  }
  rt_one_free(&o);

  if (rt_one_load(&o, "check_valve_dynamic",
                  "p_crack: 5e5, k: 75e3, A_p: 50e-6, x_max: 1e-3, m: 2e-3, "
                  "A_max: 1e-5",
                  2))
    return;
  const double wc = 1e-6, xm = 1e-3;
  const double xs[] = {-3 * wc,       -2 * wc,  -1.5 * wc,   -wc,
                       -0.5 * wc,     0,        0.5 * wc,    0.02 * xm,
                       0.04 * xm,     0.5 * xm, 0.98 * xm,   xm,
                       xm + 0.5 * wc, xm + wc,  xm + 2 * wc, xm + 3 * wc};
  const double vs[] = {0, 0.05, -0.2};
  const double dps[] = {cv_crack, cv_crack + 0.5 * cv_open, -1e5};
  double worst_d = 0;
  for (size_t i = 0; i < sizeof xs / sizeof xs[0]; i++)
    for (int j = 0; j < 3; j++)
      for (int l = 0; l < 3; l++) {
        char where[96];
        snprintf(where, sizeof where,
                 "check_valve_dynamic at x = %g m, v = %g, dp = %g", xs[i],
                 vs[j], dps[l]);
        rt_one_set(&o, 0, 2e5 + dps[l], 0);
        rt_one_set(&o, 1, 2e5, 0);
        rt_one_set(&o, 2, xs[i], vs[j]);
        rt_one_set(&o, 3, vs[j], 10.0);
        worst_d = fmax(worst_d, rt_one_jac(&o, where));
        /* Qv (last) = Q v(p_up), pure oil: exp(-(p_up - p_ref)/K) */
        double out[8];
        rt_one_output(&o, out);
        const double p_up = out[0] >= 0.0 ? 2e5 + dps[l] : 2e5;
        const double qv = out[0] * exp(-(p_up - 101325.0) / 1.5e9);
        CHECK(fabs(out[6] - qv) <= 1e-14 * fabs(qv),
              "%s: Qv %.17g, Q v(p_up) %.17g", where, out[6], qv);
      }
  rt_one_free(&o);
  printf("Jacobians against central differences: check_valve at cracking, "
         "corners and full open %.2e; check_valve_dynamic at seat, stop, "
         "area corners %.2e\n",
         worst, worst_d);
}

static void test_bleed_annular_jacobians(void) {
  rt_one o;
  double worst = 0;
  if (rt_one_load(&o, "bleed", "D_b: 1.2e-3, clicks: 0", 2) == 0) {
    const double dps[] = {0, 1, -1, 4e4, 1e5, -3e6};
    for (int i = 0; i < 6; i++) {
      rt_one_set(&o, 0, 2e5 + dps[i], 0);
      rt_one_set(&o, 1, 2e5, 0);
      worst = fmax(worst, rt_one_jac(&o, "bleed, closed"));
    }
    rt_one_free(&o);
  }
  if (rt_one_load(&o, "annular_leakage", "D: 0.036, c: 2e-5, L: 0.01", 4) ==
      0) {
    rt_one_set(&o, 0, 3e6, 0);
    rt_one_set(&o, 1, 1e5, 0);
    rt_one_set(&o, 2, 0.0, 0.0); /* at rest: Couette term and drag at 0 */
    rt_one_set(&o, 3, 0.0, 0.0);
    worst = fmax(worst, rt_one_jac(&o, "annular_leakage at rest"));
    rt_one_free(&o);
  }
  printf("Jacobians: bleed closed (laminar leak) and annular leakage at rest "
         "%.2e\n",
         worst);
}

/* ---- Qv closes the power balance, Q does not --------------------------- */

/* A piston pushes pure oil through an orifice (models/power_balance.yaml).
 * Per unit time, with the chamber's volume balance -V' = V c p' + Qv
 * (c = 1/K_eff, Qv the volume flow at the chamber's pressure), the work
 * on the oil is the stored energy plus the dissipation:
 *   -(p - p_ext) V' = (p - p_ext) V c p' + dp Qv,   p_ext = p_b.
 * Q is mass flow / rho_ref, larger by rho(p)/rho_ref = 1 + p/K. The work
 * and storage terms are integrated from the chamber's outputs alone. */
static void test_power_balance(void) {
  const char *paths[] = {"cyl.p",  "cyl.V",   "cyl.K_eff",
                         "hole.Q", "hole.Qv", "hole.dp"};
  dm_runsim s;
  const int rc =
      dm_runsim_run(&s, MODELS "power_balance.yaml", NULL, 0, paths, 6);
  CHECK(rc == 0, "%s", s.err.msg);
  const double p_ext = 1e5, K = 1.5e9;
  double W = 0, S = 0, Dv = 0, Dq = 0, p_max = 0;
  for (size_t k = 0; k + 1 < s.n; k++) {
    const double *a = s.v + k * 6, *b = a + 6, dt = s.t[k + 1] - s.t[k];
    const double pm = 0.5 * (a[0] + b[0]) - p_ext;
    W -= pm * (b[1] - a[1]);
    S += pm * 0.5 * (a[1] / a[2] + b[1] / b[2]) * (b[0] - a[0]);
    Dv += 0.5 * dt * (a[5] * a[4] + b[5] * b[4]);
    Dq += 0.5 * dt * (a[5] * a[3] + b[5] * b[3]);
    p_max = fmax(p_max, b[0]);
  }
  const double ev = (W - S - Dv) / W, eq = (W - S - Dq) / W;
  printf("power balance, piston through an orifice up to %.1f bar: work "
         "%.4g J, stored %.3g J, dissipation dp Qv %.6g J (balance %.2e), "
         "dp Q %.6g J (balance %.2e)\n",
         p_max / 1e5, W, S, Dv, ev, Dq, eq);
  CHECK(p_max > 150e5, "the test is too gentle: p_max %g Pa", p_max);
  /* trapezoids at 0.05 ms on a 10 ms time constant, rtol 1e-9 */
  CHECK(fabs(ev) < 1e-5, "work - storage - dp Qv: %.3e of the work", ev);
  /* dp Q overstates the dissipation by about (p - p_ref)/K, weighted by
   * the dissipation: between a third and all of p_max/K */
  CHECK(eq < -p_max / K / 3 && eq > -p_max / K,
        "work - storage - dp Q: %.3e of the work (p_max/K %.3e)", eq,
        p_max / K);
  CHECK(fabs(ev) < 1e-3 * fabs(eq),
        "Qv balance %.3e not far better than Q's "
        "%.3e",
        ev, eq);
  dm_runsim_free(&s);
}

int main(void) {
  test_flow_law_dA();
  test_bleed_area();
  test_bleed_flow();
  test_annular_poiseuille();
  test_annular_couette();
  test_annular_profile();
  test_annular_sealed();
  test_check_valve_sweep();
  test_check_valve_bench();
  test_check_valve_step();
  test_check_valve_jacobians();
  test_bleed_annular_jacobians();
  test_power_balance();
  return dm_test_end();
}

/* The thermal domain and the thermal restrictions against conservation
 * laws and closed forms:
 *  - at T = T_ref every thermal variant gives its base type's residual,
 *    Jacobian and outputs (to 1e-12), at random points;
 *  - the viscosity follows the Vogel law at the heat port: a laminar tube
 *    passes Q ~ 1/mu(T), so does a bleed far below its transition
 *    pressure, while a turbulent bleed hardly feels it;
 *  - energy: C (T_end - T0) of a lone heat capacity equals the integral of
 *    the dissipated power dp Q; with a conductance G to the ambient the
 *    temperature settles at T_amb + P/G;
 *  - a long test (tests/models/thermal_drift.yaml): the pressure drop at
 *    peak flow falls cycle by cycle as the oil warms, by less than the
 *    laminar path alone would, and the heat balance closes. */
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "../unit/dm_runsim.h"
#include "../unit/dm_test.h"
#include "dm_dae.h"

#define MODELS "models/"

/* The Vogel law written out independently of oil.c (thesis Eq. 3.1):
 * mu_ref at T_ref, B [K], T_eta [K]. */
static double th_vogel(double mu_ref, double T_ref, double B, double T_eta,
                       double T) {
  return mu_ref * exp(B / (T - T_eta) - B / (T_ref - T_eta));
}
static double th_mu(double T) {
  return th_vogel(0.017, 298.15, 1050.0, 120.0, T);
}

/* Index of a path in a list. */
static size_t th_col(const char *const *paths, size_t n, const char *p) {
  for (size_t i = 0; i < n; i++)
    if (strcmp(paths[i], p) == 0)
      return i;
  return n;
}

/* Simpson's rule over equally spaced samples (trapezoid for an odd last
 * interval). */
static double th_integral(const dm_runsim *s, size_t col) {
  const size_t n = s->n;
  if (n < 2)
    return 0.0;
  const double h = s->t[1] - s->t[0];
  double sum = 0.0;
  size_t k = 0;
  for (; k + 2 < n; k += 2)
    sum += h / 3.0 *
           (dm_runsim_at(s, k, col) + 4.0 * dm_runsim_at(s, k + 1, col) +
            dm_runsim_at(s, k + 2, col));
  if (k + 1 < n)
    sum += 0.5 * h * (dm_runsim_at(s, k, col) + dm_runsim_at(s, k + 1, col));
  return sum;
}

/* ---- one instance alone: base and thermal variant side by side -------- */

typedef struct th_one {
  dm_registry *reg;
  dm_model *m;
  dm_netlist *net;
} th_one;

static int th_one_load(th_one *o, const char *type, const char *params) {
  memset(o, 0, sizeof *o);
  char path[128];
  snprintf(path, sizeof path, "/tmp/dm_thermal_%d_%s.yaml", (int)getpid(),
           type);
  dm_error err = {0};
  int rc = dm_registry_new(&o->reg, &err);
  if (!rc)
    rc = dm_builtin_register(o->reg, &err);
  const dm_component_type *t = rc ? NULL : dm_registry_find(o->reg, type);
  FILE *f = t ? fopen(path, "w") : NULL;
  if (!f) {
    CHECK(0, "%s: no such type or cannot write %s", type, path);
    return -1;
  }
  fprintf(f, "components:\n  dut: {type: %s, %s}\nconnections:\n", type,
          params);
  for (size_t k = 0; k < t->n_ports; k++)
    fprintf(f, "  n%zu: [dut.%s]\n", k, t->ports[k].name);
  fclose(f);
  rc = dm_model_load(path, o->reg, NULL, 0, &o->m, &err);
  if (!rc)
    rc = dm_netlist_build_ex(o->m, DM_NETLIST_NO_MATCHING, &o->net, &err);
  unlink(path);
  CHECK(rc == 0, "%s: %s", type, err.msg);
  return rc;
}

static void th_one_free(th_one *o) {
  dm_netlist_free(o->net);
  dm_model_free(o->m);
  dm_registry_free(o->reg);
}

static double th_rand(unsigned *s) {
  *s = *s * 1103515245u + 12345u;
  return (double)((*s >> 8) & 0xffffff) / (double)0xffffff;
}

static int th_same(double a, double b) {
  return fabs(a - b) <= 1e-12 * fmax(fabs(a), fabs(b)) || a == b;
}

#define TH_MAXN 12

/* The thermal variant at T_ref against its base at random points. heat is
 * the local index of the variant's heat port (after the base's ports). */
static void th_compare(const char *base, const char *params, int close) {
  char thermal[64];
  snprintf(thermal, sizeof thermal, "%s_thermal", base);
  th_one b, t;
  if (th_one_load(&b, base, params) || th_one_load(&t, thermal, params)) {
    th_one_free(&b);
    th_one_free(&t);
    return;
  }
  dm_instance *ib = &b.net->inst[0].pub, *it = &t.net->inst[0].pub;
  const dm_component_type *tb = ib->type, *tt = it->type;
  const int nb = (int)dm_type_n_local(tb), nt = (int)dm_type_n_local(tt);
  const int heat = (int)tb->n_ports;
  CHECK(nt == nb + 1 && tt->n_ports == tb->n_ports + 1 &&
            tt->ports[heat].domain == DM_THERMAL &&
            strcmp(tt->ports[heat].name, "heat") == 0 &&
            tt->n_params == tb->n_params + 3 &&
            tt->n_outputs == tb->n_outputs + 3 && tt->n_vars == tb->n_vars,
        "%s: base's tables plus port heat, 3 parameters, 3 outputs", thermal);
  for (size_t k = 0; k < tb->n_params && k < tt->n_params; k++)
    CHECK(strcmp(tb->params[k].name, tt->params[k].name) == 0 &&
              ib->p[k] == it->p[k],
          "%s: parameter %zu is the base's %s", thermal, k, tb->params[k].name);
  const char *extra[] = {"T_ref", "B_mu", "T_eta"};
  for (int k = 0; k < 3; k++)
    CHECK(strcmp(tt->params[tb->n_params + k].name, extra[k]) == 0,
          "%s: parameter %s", thermal, extra[k]);
  const double T_ref = it->p[tb->n_params];
  size_t i_mu = 0;
  while (i_mu < tb->n_params && strcmp(tb->params[i_mu].name, "mu") != 0)
    i_mu++;
  CHECK(i_mu < tb->n_params, "%s has a parameter mu", base);
  CHECK(T_ref == 298.15, "%s: T_ref defaults to 25 C (%g K)", thermal, T_ref);
  if (nt != nb + 1 || nb > TH_MAXN - 1) {
    th_one_free(&b);
    th_one_free(&t);
    return;
  }
  double yb[TH_MAXN], ypb[TH_MAXN], yt[TH_MAXN], ypt[TH_MAXN];
  double Fb[TH_MAXN], Ft[TH_MAXN], Jb[TH_MAXN * TH_MAXN], Jt[TH_MAXN * TH_MAXN];
  double ob[32], ot[32];
  unsigned seed = 777u;
  int n_bad = 0, n_cmp = 0;
  for (int trial = 0; trial < 40; trial++) {
    memset(yb, 0, sizeof yb);
    memset(ypb, 0, sizeof ypb);
    dm_error err = {0};
    if (tb->init) {
      /* discrete states (the shim stack's sliding direction) alike */
      tb->init(ib, 0.0, yb, ypb, &err);
      memcpy(yt, yb, sizeof yt);
      memcpy(ypt, ypb, sizeof ypt);
      for (int k = nb; k > heat; k--) {
        yt[k] = yt[k - 1];
        ypt[k] = ypt[k - 1];
      }
      tt->init(it, 0.0, yt, ypt, &err);
    }
    const double p0 = 1e5 + 1e6 * th_rand(&seed);
    for (int k = 0; k < nb; k++) {
      double y, yp;
      if (k < heat && tb->ports[k].domain == DM_HYDRAULIC) {
        y = close ? p0 + 50.0 * (2 * th_rand(&seed) - 1)
                  : 1e5 + 1e7 * th_rand(&seed);
        yp = 1e8 * (2 * th_rand(&seed) - 1);
      } else if (k < heat) {
        y = 1e-3 * (2 * th_rand(&seed) - 1);
        yp = 0.1 * (2 * th_rand(&seed) - 1);
      } else {
        const double s = tb->vars[k - heat].nominal;
        y = s * (2 * th_rand(&seed) - 1);
        yp = 10 * s * (2 * th_rand(&seed) - 1);
      }
      yb[k] = y;
      ypb[k] = yp;
      const int kt = k < heat ? k : k + 1;
      yt[kt] = y;
      ypt[kt] = yp;
    }
    yt[heat] = T_ref;
    ypt[heat] = 3.0;
    const dm_eval eb = {.t = 0.0, .y = yb, .yp = ypb};
    const dm_eval et = {.t = 0.0, .y = yt, .yp = ypt};
    const double cj = trial % 2 ? 1e4 : 0.0;
    memset(Jb, 0, sizeof Jb);
    memset(Jt, 0, sizeof Jt);
    CHECK(tb->residual(ib, &eb, Fb) == 0 && tt->residual(it, &et, Ft) == 0 &&
              tb->jacobian(ib, &eb, cj, Jb) == 0 &&
              tt->jacobian(it, &et, cj, Jt) == 0 &&
              tb->output(ib, &eb, ob) == 0 && tt->output(it, &et, ot) == 0,
          "%s: callbacks at trial %d", thermal, trial);
    for (int r = 0; r < nb; r++) {
      const int rt = r < heat ? r : r + 1;
      n_cmp++;
      n_bad += !th_same(Fb[r], Ft[rt]);
      for (int c = 0; c < nb; c++) {
        const int ct = c < heat ? c : c + 1;
        n_cmp++;
        n_bad += !th_same(Jb[r * nb + c], Jt[rt * nt + ct]);
      }
    }
    /* Qv, the last row of both tables, after the thermal rows */
    const size_t nq = strcmp(tb->outputs[tb->n_outputs - 1].name, "Qv") == 0;
    CHECK(nq == (strcmp(tt->outputs[tt->n_outputs - 1].name, "Qv") == 0),
          "%s: Qv the last output of both tables or of neither", thermal);
    for (size_t k = 0; k < tb->n_outputs - nq; k++) {
      n_cmp++;
      n_bad += !th_same(ob[k], ot[k]);
    }
    if (nq) {
      n_cmp++;
      n_bad += !th_same(ob[tb->n_outputs - 1], ot[tt->n_outputs - 1]);
      /* Qv = Q v(p_up), v = exp(-(p - p_ref)/K) for pure oil well above
       * the vapour pressure (oil.h defaults) */
      const double p_up = ob[0] >= 0.0 ? yb[0] : yb[1];
      const double qv = ob[0] * exp(-(p_up - 101325.0) / 1.5e9);
      CHECK(th_same(ob[tb->n_outputs - 1], qv),
            "%s: Qv %.17g = Q exp(-(p_up - p_ref)/K) %.17g", base,
            ob[tb->n_outputs - 1], qv);
    }
    /* the extra outputs: T, mu at T_ref, and the heat the port receives */
    const size_t no = tb->n_outputs - nq;
    CHECK(ot[no] == T_ref && ot[no + 1] == ib->p[i_mu],
          "%s: outputs T %.17g and mu %.17g", thermal, ot[no], ot[no + 1]);
    CHECK(th_same(-Ft[heat], ot[no + 2]), "%s: P_heat %.17g = -F[heat] %.17g",
          thermal, ot[no + 2], -Ft[heat]);
    /* a restriction without internal states dissipates at any point (a
     * shim stack's random p_surf need not lie between p_a and p_b) */
    if (tb->n_vars == 0)
      CHECK(ot[no + 2] >= 0.0, "%s: dissipation %g >= 0", thermal, ot[no + 2]);
  }
  /* at or below the Vogel temperature the viscosity is infinite: a
   * recoverable failure (IDA retries with a smaller step), never a
   * silently blocked flow */
  yt[heat] = 100.0;
  const dm_eval ecold = {.t = 0.0, .y = yt, .yp = ypt};
  CHECK(tt->residual(it, &ecold, Ft) > 0 && tt->jacobian(it, &ecold, 0, Jt) > 0,
        "%s: T = 100 K < T_eta is refused as recoverable", thermal);
  CHECK(n_bad == 0,
        "%s: %d of %d residual/Jacobian/output values differ "
        "from %s's at T_ref",
        thermal, n_bad, n_cmp, base);
  printf("%-28s at T_ref: %d residual, Jacobian and output values equal to "
         "%s's (1e-12), %d differ\n",
         thermal, n_cmp, base, n_bad);
  th_one_free(&b);
  th_one_free(&t);
}

static void test_same_at_tref(void) {
  th_compare("bleed", "D_b: 1.2 mm, clicks: 10", 0);
  th_compare("bleed", "D_b: 1.2 mm, clicks: 10", 1);
  th_compare("orifice", "A: 1 mm^2", 0);
  th_compare("orifice", "A: 1 mm^2", 1);
  th_compare("laminar_restriction", "d: 1 mm, L: 20 mm", 0);
  th_compare("annular_leakage", "D: 36 mm, c: 20 um, L: 10 mm", 0);
  th_compare("check_valve", "p_crack: 5 bar, dp_open: 10 bar, A_max: 3 mm^2",
             0);
  th_compare("check_valve", "p_crack: 5 bar, dp_open: 10 bar, A_max: 3 mm^2",
             1);
  th_compare("shim_stack",
             "discs: \"17.6x0.15*3,17.6x0.2\", r_clamp: 6 mm, A_port: 20 mm^2",
             0);
  th_compare("shim_stack",
             "discs: \"17.6x0.15*3,17.6x0.2\", r_clamp: 6 mm, A_port: 20 "
             "mm^2, mu_f: 0.25, m_eff: 1 g, c_eff: 2 N*s/m",
             1);
}

/* The annular gap at 60 C against thesis Eq. 3.16 written out at mu(T):
 * Poiseuille conductance pi D c^3 / (12 mu L) ~ 1/mu, shear coefficient
 * mu pi D L / c ~ mu, and the heat port receives G dp^2 + C v^2. */
static void test_annular(void) {
  th_one o;
  if (th_one_load(&o, "annular_leakage_thermal",
                  "D: 36 mm, c: 20 um, L: 10 mm")) {
    th_one_free(&o);
    return;
  }
  dm_instance *in = &o.net->inst[0].pub;
  const double pi = 3.14159265358979323846, D = 36e-3, c = 20e-6, L = 10e-3;
  const double T = 333.15, mu = th_mu(T), dp = 30e5, v = 0.8;
  const double y[5] = {31e5, 1e5, 0.0, 0.0, T};
  const double yp[5] = {0.0, 0.0, v, 0.0, 0.0};
  const dm_eval ev = {.t = 0.0, .y = y, .yp = yp};
  double F[5], out[16];
  CHECK(in->type->residual(in, &ev, F) == 0 &&
            in->type->output(in, &ev, out) == 0,
        "annular_leakage_thermal callbacks");
  const double G = pi * D * c * c * c / (12.0 * mu * L);
  const double Cs = mu * pi * D * L / c;
  const double P = G * dp * dp + Cs * v * v;
  CHECK(fabs(out[1] - G * dp) < 1e-12 * G * dp,
        "Q_pressure %.12g, Eq. 3.16 at mu(60 C) %.12g", out[1], G * dp);
  CHECK(fabs(out[5] - (0.5 * pi * D * c * dp - Cs * v)) < 1e-12 * fabs(Cs * v),
        "F_piston %.12g", out[5]);
  CHECK(fabs(-F[4] - P) < 1e-12 * P && fabs(out[9] - P) < 1e-12 * P,
        "heat into the node %.12g and P_heat %.12g, G dp^2 + C v^2 = %.12g",
        -F[4], out[9], P);
  CHECK(fabs(out[8] - mu) < 1e-14 * mu, "mu output %.12g", out[8]);
  printf("annular_leakage_thermal at 60 C (mu %.4g Pa*s): Poiseuille flow, "
         "shear force and dissipation %.3f W against Eq. 3.16 at mu(T) to "
         "1e-12\n",
         mu, P);
  th_one_free(&o);
}

/* ---- viscosity at the heat port --------------------------------------- */

static void test_viscosity(void) {
  static const char *const paths[] = {
      "oilT.T",      "tube.Q",     "tube.mu",     "lam.Q",
      "lam.dp",      "lam.mu",     "turb.Q",      "turb.dp",
      "tube.P_heat", "lam.P_heat", "turb.P_heat", "oil.Q_flow"};
  const size_t np = sizeof paths / sizeof paths[0];
  dm_runsim s;
  int rc =
      dm_runsim_run(&s, MODELS "thermal_viscosity.yaml", NULL, 0, paths, np);
  CHECK(rc == 0, "%s", s.err.msg);
  if (rc) {
    dm_runsim_free(&s);
    return;
  }
  const double pi = 3.14159265358979323846, d = 1e-3, L = 20e-3, dp = 20e5;
  double w_tube = 0, w_mu = 0, w_lam = 0, w_turb = 0, w_heat = 0;
  const double Q_lam0 = dm_runsim_at(&s, 0, 3),
               mu0 = th_mu(dm_runsim_at(&s, 0, 0));
  /* the bleed's transition pressure at 0 C from its own two limits:
   * Q = c dp / sqrt(dp_cr) at 0.01 Pa and Q = c sqrt(dp) at 20 bar, so
   * dp_cr = (Q_turb / Q_lam)^2 (0.01 Pa)^2 / 20 bar (to 1e-8) */
  const double dp_cr0 = pow(dm_runsim_at(&s, 0, 6) / Q_lam0, 2) * 1e-4 / dp;
  for (size_t k = 0; k < s.n; k++) {
    const double T = dm_runsim_at(&s, k, 0), mu = th_mu(T);
    /* Hagen-Poiseuille at mu(T) */
    const double Q_hp = pi * d * d * d * d * dp / (128.0 * mu * L);
    w_tube = fmax(w_tube, fabs(dm_runsim_at(&s, k, 1) - Q_hp) / Q_hp);
    w_mu = fmax(w_mu, fabs(dm_runsim_at(&s, k, 2) - mu) / mu);
    w_mu = fmax(w_mu, fabs(dm_runsim_at(&s, k, 5) - mu) / mu);
    /* the bleed at 0.01 Pa: Q mu constant, up to the law's own departure
     * from the laminar limit, (1 + (dp/dp_cr)^2)^(-1/4), dp_cr ~ mu^2 */
    const double dpc = dp_cr0 * (mu / mu0) * (mu / mu0);
    const double dev = fabs(dm_runsim_at(&s, k, 3) * mu / (Q_lam0 * mu0) - 1);
    w_lam = fmax(w_lam, dev / (0.25 * pow(1e-2 / dpc, 2) + 1e-8));
    w_turb = fmax(w_turb,
                  fabs(dm_runsim_at(&s, k, 6) / dm_runsim_at(&s, 0, 6) - 1.0));
    /* the source absorbs what the three dissipate */
    const double P = dm_runsim_at(&s, k, 8) + dm_runsim_at(&s, k, 9) +
                     dm_runsim_at(&s, k, 10);
    w_heat = fmax(w_heat, fabs(dm_runsim_at(&s, k, 11) + P) / P);
  }
  const double mu_end = th_mu(dm_runsim_at(&s, s.n - 1, 0));
  CHECK(w_tube < 1e-9, "laminar tube against Hagen-Poiseuille at mu(T): %g",
        w_tube);
  CHECK(w_mu < 1e-12, "viscosity output against the Vogel law: %g", w_mu);
  CHECK(w_lam <= 1.01,
        "laminar bleed: Q mu(T) departs by %g of the bound "
        "(dp/dp_cr)^2/4",
        w_lam);
  CHECK(w_heat < 1e-9, "temperature source absorbs the dissipation: %g",
        w_heat);
  /* turbulent: Q ~ (1 + (dp_cr/dp)^2)^(-1/4), dp_cr ~ mu^2; the change is
   * below (dp_cr(0 C)/dp)^2 / 4 */
  CHECK(w_turb < 0.25 * pow(dp_cr0 / dp, 2) * 1.01,
        "turbulent bleed: Q varies by %g, bound %g", w_turb,
        0.25 * pow(dp_cr0 / dp, 2));
  printf("viscosity: 0 C -> 100 C, mu %.4g -> %.4g Pa*s (Vogel law to "
         "%.1e); laminar tube Q against Hagen-Poiseuille at mu(T): %.1e; "
         "bleed at 0.01 Pa (dp_cr %.0f Pa at 0 C): Q mu(T) constant within "
         "%.3f of (dp/dp_cr(T))^2/4; "
         "the same bleed at 20 bar: Q changes by %.1e; heat balance at the "
         "source %.1e\n",
         mu0, mu_end, w_mu, w_tube, dp_cr0, w_lam, w_turb, w_heat);
  dm_runsim_free(&s);
}

/* ---- energy ------------------------------------------------------------ */

static void test_energy(void) {
  static const char *const paths[] = {"bleed.P_heat", "oil.E", "oil.T",
                                      "bleed.mu"};
  dm_runsim s;
  int rc = dm_runsim_run(&s, MODELS "thermal_energy.yaml", NULL, 0, paths, 4);
  CHECK(rc == 0, "%s", s.err.msg);
  if (rc) {
    dm_runsim_free(&s);
    return;
  }
  const double W = th_integral(&s, 0), E = dm_runsim_at(&s, s.n - 1, 1);
  const double T0 = dm_runsim_at(&s, 0, 2), T1 = dm_runsim_at(&s, s.n - 1, 2);
  const double C = 500.0;
  CHECK(fabs(C * (T1 - T0) - W) < 1e-6 * W,
        "C (T_end - T0) = %.9g J, integral of dp Q = %.9g J", C * (T1 - T0), W);
  CHECK(fabs(E - C * (T1 - T0)) <= 1e-9 * E, "output E %.9g", E);
  CHECK(T1 - T0 > 5.0, "the oil warms noticeably (%.2f K)", T1 - T0);
  printf("energy: sine flow through bleed_thermal, heat capacity 500 J/K "
         "alone: C (T_end - T0) = %.6f J, integral of dp Q dt = %.6f J "
         "(relative %.1e); T %.2f -> %.2f K, mu %.4g -> %.4g Pa*s\n",
         C * (T1 - T0), W, fabs(C * (T1 - T0) - W) / W, T0, T1,
         dm_runsim_at(&s, 0, 3), dm_runsim_at(&s, s.n - 1, 3));
  dm_runsim_free(&s);
}

static void test_steady(void) {
  static const char *const paths[] = {"oilT.T", "bleed.P_heat", "conv.Q_flow",
                                      "air.Q_flow"};
  dm_runsim s;
  int rc = dm_runsim_run(&s, MODELS "thermal_steady.yaml", NULL, 0, paths, 4);
  CHECK(rc == 0, "%s", s.err.msg);
  if (rc) {
    dm_runsim_free(&s);
    return;
  }
  const size_t e = s.n - 1;
  const double T = dm_runsim_at(&s, e, 0), P = dm_runsim_at(&s, e, 1);
  const double T_amb = 293.15, G = 10.0;
  const double rise = P / G;
  CHECK(fabs(T - (T_amb + rise)) < 1e-6 * rise,
        "steady T %.9g K, T_amb + P/G = %.9g K", T, T_amb + rise);
  CHECK(fabs(dm_runsim_at(&s, e, 2) - P) < 1e-6 * P &&
            fabs(dm_runsim_at(&s, e, 3) + P) < 1e-6 * P,
        "conductance carries P (%g W), the air absorbs it (%g W)",
        dm_runsim_at(&s, e, 2), dm_runsim_at(&s, e, 3));
  /* first-order approach: after one time constant C/G = 10 s, 1 - 1/e of
   * the rise (P changes little with T: a turbulent bleed) */
  size_t k10 = 1; /* t = 10 s */
  const double frac = (dm_runsim_at(&s, k10, 0) - T_amb) / rise;
  CHECK(fabs(frac - (1.0 - exp(-1.0))) < 0.01,
        "after C/G the rise is %.4f of its final value (1 - 1/e = %.4f)", frac,
        1.0 - exp(-1.0));
  printf("steady: P = %.3f W into G = 10 W/K: T = %.6f K, T_amb + P/G = "
         "%.6f K; after C/G %.4f of the rise (1 - 1/e = %.4f)\n",
         P, T, T_amb + rise, frac, 1.0 - exp(-1.0));
  dm_runsim_free(&s);
}

/* ---- the long test ----------------------------------------------------- */

static void test_drift(void) {
  static const char *const paths[] = {
      "pump.Q",       "bleed.dp",    "oil.T", "bleed.P_heat",
      "valve.P_heat", "conv.Q_flow", "oil.E", "bleed.Q"};
  const size_t np = sizeof paths / sizeof paths[0];
  dm_runsim s;
  int rc = dm_runsim_run(&s, MODELS "thermal_drift.yaml", NULL, 0, paths, np);
  CHECK(rc == 0, "%s", s.err.msg);
  if (rc) {
    dm_runsim_free(&s);
    return;
  }
  const size_t cQ = th_col(paths, np, "pump.Q"), cdp = 1, cT = 2;
  /* per cycle (0.5 s): the drop at the peak of the flow (sampled exactly
   * at t = 0.125 s + k 0.5 s) */
  const double period = 0.5;
  const size_t per = (size_t)llround(period / (s.t[1] - s.t[0]));
  const size_t n_cyc = (s.n - 1) / per;
  int monotone = 1;
  double first = 0, last = 0, prev = HUGE_VAL;
  double T_first = 0, T_last = 0;
  for (size_t c = 0; c < n_cyc; c++) {
    const size_t k = c * per + per / 4;
    CHECK(fabs(dm_runsim_at(&s, k, cQ) - 1.5e-4) < 1e-9,
          "cycle %zu sampled at peak flow (%g)", c, dm_runsim_at(&s, k, cQ));
    const double dp = dm_runsim_at(&s, k, cdp);
    if (!(dp < prev))
      monotone = 0;
    prev = dp;
    if (c == 0) {
      first = dp;
      T_first = dm_runsim_at(&s, k, cT);
    }
    last = dp;
    T_last = dm_runsim_at(&s, k, cT);
  }
  const double drop = 1.0 - last / first;
  const double lam_drop = 1.0 - th_mu(T_last) / th_mu(T_first);
  CHECK(n_cyc == 240, "%zu cycles", n_cyc);
  CHECK(monotone, "the peak drop falls from every cycle to the next");
  CHECK(T_last > T_first, "the oil warms: %g -> %g K", T_first, T_last);
  /* a laminar path alone would follow mu(T); the turbulent orifice in
   * parallel does not feel it, so the drop is smaller, but not zero */
  CHECK(drop > 0.0 && drop < lam_drop, "drop %.4f, laminar path alone %.4f",
        drop, lam_drop);
  /* heat balance: stored + lost to the air = dissipated */
  const double W = th_integral(&s, 3) + th_integral(&s, 4);
  const double lost = th_integral(&s, 5), E = dm_runsim_at(&s, s.n - 1, 6);
  CHECK(fabs(E + lost - W) < 1e-4 * W,
        "stored %.6g J + lost %.6g J = dissipated %.6g J", E, lost, W);
  printf("drift: %zu cycles of 0.15 l/s at 2 Hz: the drop at peak flow falls "
         "monotonically from %.3f bar to %.3f bar (%.1f %%; the laminar path "
         "alone: %.1f %%) as the oil warms %.2f -> %.2f C; heat: stored "
         "%.1f J + lost %.1f J = dissipated %.1f J (%.1e)\n",
         n_cyc, first * 1e-5, last * 1e-5, 100 * drop, 100 * lam_drop,
         T_first - 273.15, T_last - 273.15, E, lost, W, fabs(E + lost - W) / W);
  dm_runsim_free(&s);
}

int main(void) {
  test_same_at_tref();
  test_annular();
  test_viscosity();
  test_energy();
  test_steady();
  test_drift();
  return dm_test_end();
}

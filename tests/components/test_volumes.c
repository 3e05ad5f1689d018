/* The volume components (piston_chamber, gas_spring, gas_spring_thermal,
 * gas_reservoir) simulated against closed forms and conservation laws,
 * and their Jacobians at the physically special points (cavitation onset,
 * the volume floor). Closed forms use the prescribed inputs (stroke, flow)
 * and the thesis' equations, never the components' own outputs. */
#include <unistd.h>

#include "../unit/dm_runsim.h"
#include "../unit/dm_test.h"
#include "dm_dae.h"

#define MODELS "models/"

static const double pi = 3.14159265358979323846;

/* ---- gas_spring: thesis Eq. 3.6 (n = 1) and the adiabatic law ---------- */

static void test_gas_stroke(const char *n_set, double n) {
  const char *paths[] = {"gas.p", "gas.V", "gas.F", "dyno.F"};
  const char *sets[] = {n_set};
  dm_runsim s;
  int rc = dm_runsim_run(&s, MODELS "gas_stroke.yaml", sets, 1, paths, 4);
  CHECK(rc == 0, "%s", s.err.msg);
  /* geometry of the model: A = 12 cm^2, V0 = 100 ml, p0 = 14 bar,
   * x = 20 mm sin(2 pi 2 t) */
  const double A = 12e-4, V0 = 1e-4, p0 = 14e5, X = 0.02, w = 2 * pi * 2;
  double worst_p = 0, worst_f = 0, pmax = 0, work = 0;
  for (size_t k = 0; k < s.n; k++) {
    const double t = s.t[k], x = X * sin(w * t), V = V0 - A * x;
    const double p = p0 * pow(V0 / V, n); /* p V^n = p0 V0^n */
    worst_p = fmax(worst_p, fabs(dm_runsim_at(&s, k, 0) - p) / p);
    /* the actuator holds the gas: it pushes the wall with A p along +x,
     * the gas pushes back with -A p */
    worst_f = fmax(worst_f, fabs(dm_runsim_at(&s, k, 3) - A * p) / (A * p));
    worst_f = fmax(worst_f, fabs(dm_runsim_at(&s, k, 2) + A * p) / (A * p));
    pmax = fmax(pmax, dm_runsim_at(&s, k, 0));
    if (k > 0) /* work of the actuator, trapezoid in x */
      work += 0.5 * (dm_runsim_at(&s, k, 3) + dm_runsim_at(&s, k - 1, 3)) *
              (x - X * sin(w * s.t[k - 1]));
  }
  const double p_end = dm_runsim_at(&s, s.n - 1, 0);
  printf("gas_spring n = %g over one stroke cycle: max |p - p0 (V0/V)^n| / p "
         "= %.2e, force %.2e, p_max %.4g bar (closed form %.4g), p(T) - p0 = "
         "%.2e Pa, net work %.2e J\n",
         n, worst_p, worst_f, pmax / 1e5, p0 * pow(V0 / (V0 - A * X), n) / 1e5,
         p_end - p0, work);
  CHECK(worst_p < 1e-8, "p V^n = const violated by %g", worst_p);
  CHECK(worst_f < 1e-8, "force differs from A p by %g", worst_f);
  CHECK(fabs(p_end - p0) < 1e-8 * p0, "p does not return to p0: %g", p_end);
  /* a polytropic spring stores and returns: no net work over a cycle
   * (trapezoid error of 500 samples, O(1e-5) of the stroke work A p X) */
  CHECK(fabs(work) < 1e-4 * A * p0 * X, "net work %g J", work);
  dm_runsim_free(&s);
}

/* ---- gas_spring_heated: the charge follows the port's temperature ----- */

static void test_gas_heated(void) {
  const char *paths[] = {"gas.p", "gas.V", "gas.T", "dyno.F"};
  dm_runsim s;
  int rc = dm_runsim_run(&s, MODELS "gas_heated.yaml", NULL, 0, paths, 4);
  CHECK(rc == 0, "%s", s.err.msg);
  const double A = 1e-3, V0 = 1e-4, p0 = 10e5, X = 1e-2, w = 2 * pi * 2;
  double worst = 0, worst_T = 0, worst_F = 0;
  for (size_t k = 0; k < s.n; k++) {
    const double t = s.t[k], V = V0 - A * X * sin(w * t);
    /* the law at the port's temperature as solved, and that temperature
     * against the ramp (to the solver's tolerance: IDA interpolates the
     * algebraic T between its steps, across the ramp's corner) */
    const double T = dm_runsim_at(&s, k, 2);
    const double p = p0 * pow(V0 / V, 1.2) * T / 298.15;
    worst = fmax(worst, fabs(dm_runsim_at(&s, k, 0) - p) / p);
    worst_T = fmax(worst_T, fabs(T - (298.15 + 40.0 * fmin(t, 1.0))));
    /* the actuator holds the gas against its force p A */
    worst_F = fmax(worst_F, fabs(dm_runsim_at(&s, k, 3) - p * A) / (p * A));
  }
  printf("gas_spring_heated over a 40 K ramp: max |p - p0 (V0/V)^n T/T_ref| / "
         "p = %.2e, |T - ramp| = %.2e K, force %.2e\n",
         worst, worst_T, worst_F);
  CHECK(worst < 1e-7, "pressure off the heated polytrope: %g", worst);
  CHECK(worst_T < 1e-3, "gas temperature is not the port's: %g K", worst_T);
  CHECK(worst_F < 1e-6, "force is not p A: %g", worst_F);
  dm_runsim_free(&s);
}

/* ---- gas_spring_thermal: limits and the loss at w tau = 1 -------------- */

/* Work done on the gas over the last stroke cycle [J]. */
static double gas_thermal_cycle(const char *tau_set, double *worst_ad,
                                double *worst_iso) {
  const char *paths[] = {"gas.p", "gas.V", "dyno.F", "dyno.v"};
  const char *sets[] = {tau_set};
  dm_runsim s;
  int rc = dm_runsim_run(&s, MODELS "gas_thermal.yaml", sets, 1, paths, 4);
  CHECK(rc == 0, "%s", s.err.msg);
  const double A = 1e-3, V0 = 1e-4, p0 = 14e5, X = 1e-3, w = 2 * pi * 2;
  double W = 0;
  *worst_ad = *worst_iso = 0;
  for (size_t k = 0; k < s.n; k++) {
    const double t = s.t[k], V = V0 - A * X * sin(w * t);
    const double p = dm_runsim_at(&s, k, 0);
    *worst_ad = fmax(*worst_ad, fabs(p - p0 * pow(V0 / V, 1.4)) / p);
    *worst_iso = fmax(*worst_iso, fabs(p - p0 * V0 / V) / p);
    if (k > 0 && t > 2.0 + 1e-9) /* last cycle: [2, 2.5] s */
      W += 0.5 *
           (dm_runsim_at(&s, k, 2) * dm_runsim_at(&s, k, 3) +
            dm_runsim_at(&s, k - 1, 2) * dm_runsim_at(&s, k - 1, 3)) *
           (t - s.t[k - 1]);
  }
  dm_runsim_free(&s);
  return W;
}

static void test_gas_thermal(void) {
  double ad, iso;
  /* tau >> period: adiabatic, p V^1.4 = const */
  double W_ad = gas_thermal_cycle("gas.tau=1e6s", &ad, &iso);
  CHECK(ad < 1e-6, "slow heat exchange not adiabatic: %g", ad);
  /* tau << period: isothermal, p V = const */
  double W_iso = gas_thermal_cycle("gas.tau=1e-5s", &ad, &iso);
  CHECK(iso < 1e-5, "fast heat exchange not isothermal: %g", iso);
  /* w tau = 1: the largest loss, linear theory
   * W = pi p0 V0 e^2 (gamma - 1) w tau / (1 + (w tau)^2), e = A X / V0 */
  const double e = 1e-3 * 1e-3 / 1e-4;
  const double W_lin = pi * 14e5 * 1e-4 * e * e * 0.4 * 0.5;
  double W = gas_thermal_cycle("gas.tau=0.0795774715459477s", &ad, &iso);
  printf("gas_spring_thermal: loss per cycle %.4e J at w tau = 1 (linear "
         "theory %.4e J), %.1e J adiabatic, %.1e J isothermal\n",
         W, W_lin, W_ad, W_iso);
  /* second-order terms are O(e) = 1 % */
  CHECK(fabs(W - W_lin) < 0.03 * W_lin, "loss %g J, theory %g J", W, W_lin);
  CHECK(fabs(W_ad) < 1e-3 * W_lin && fabs(W_iso) < 1e-3 * W_lin,
        "the limits should not dissipate: %g %g", W_ad, W_iso);
}

/* ---- piston_chamber: oil mass is conserved ----------------------------- */

static void test_two_chambers(void) {
  const char *paths[] = {"left.p", "right.p", "left.m", "right.m",
                         "hole.Q", "dyno.F",  "left.V", "right.V"};
  dm_runsim s;
  int rc = dm_runsim_run(&s, MODELS "two_chambers.yaml", NULL, 0, paths, 8);
  CHECK(rc == 0, "%s", s.err.msg);
  const double A = 5e-4, V0 = 5e-5, X = 5e-3, w = 2 * pi * 5;
  const double m0 = dm_runsim_at(&s, 0, 2) + dm_runsim_at(&s, 0, 3);
  double drift = 0, worst_f = 0, worst_v = 0, dp_max = 0;
  int wrong_way = 0;
  for (size_t k = 0; k < s.n; k++) {
    const double pl = dm_runsim_at(&s, k, 0), pr = dm_runsim_at(&s, k, 1);
    drift =
        fmax(drift, fabs(dm_runsim_at(&s, k, 2) + dm_runsim_at(&s, k, 3) - m0));
    /* the actuator carries the pressure difference on the wall */
    worst_f = fmax(worst_f, fabs(dm_runsim_at(&s, k, 5) - A * (pl - pr)));
    /* the wall moves the volumes: left shrinks, right grows */
    const double x = X * sin(w * s.t[k]);
    worst_v = fmax(worst_v, fabs(dm_runsim_at(&s, k, 6) - (V0 - A * x)) +
                                fabs(dm_runsim_at(&s, k, 7) - (V0 + A * x)));
    /* the orifice carries oil from high to low pressure */
    if (fabs(pl - pr) > 1e3 && (pl - pr) * dm_runsim_at(&s, k, 4) < 0)
      wrong_way++;
    dp_max = fmax(dp_max, fabs(pl - pr));
  }
  printf("two chambers through an orifice, 2 cycles: total oil mass drifts "
         "by %.2e of %.4g g, |dp| up to %.3g bar\n",
         drift / m0, m0 * 1e3, dp_max / 1e5);
  /* solver tolerance: rtol 1e-8 on pressures and positions */
  CHECK(drift < 1e-7 * m0, "oil mass not conserved: %g kg", drift);
  CHECK(worst_f < 1e-6 * A * dp_max, "wall force error %g N", worst_f);
  CHECK(worst_v < 1e-12, "volumes do not follow the wall: %g", worst_v);
  CHECK(wrong_way == 0, "%d samples with flow against the pressure", wrong_way);
  CHECK(dp_max > 1e5, "the test is too gentle: dp %g", dp_max);
  dm_runsim_free(&s);
}

/* ---- piston_chamber: cavitation ---------------------------------------- */

static void test_cavitation(const char *air_set) {
  const char *paths[] = {"ch.p", "ch.V",   "ch.F",   "ch.gas",
                         "ch.m", "feed.Q", "dyno.F", "dyno.v"};
  const char *sets[] = {air_set};
  dm_runsim s;
  int rc = dm_runsim_run(&s, MODELS "cavitation.yaml", sets, air_set ? 1 : 0,
                         paths, 8);
  CHECK(rc == 0, "%s", s.err.msg);
  if (rc) {
    dm_runsim_free(&s);
    return;
  }
  const double A = 5e-4, p_vap = 2000, w = 100, p_tank = 3e5, rho = 860;
  const double T = 0.2; /* stroke period */
  /* plateau: while the chamber holds more than 1 % vapour */
  double p_lo = HUGE_VAL, p_hi = -HUGE_VAL, f_lo = HUGE_VAL, f_hi = -HUGE_VAL;
  double gas_max = 0, worst_f = 0;
  size_t n_cav = 0;
  /* mass balance: m(t) - m(0) = rho * integral of the feed flow */
  double inflow = 0, inflow_abs = 0, worst_m = 0;
  double t_rec = -1, p_max_after = 0;
  for (size_t k = 0; k < s.n; k++) {
    const double t = s.t[k], p = dm_runsim_at(&s, k, 0);
    const double gas = dm_runsim_at(&s, k, 3), F = dm_runsim_at(&s, k, 2);
    worst_f = fmax(worst_f, fabs(F - A * p) + fabs(dm_runsim_at(&s, k, 6) + F));
    if (k > 0) {
      const double dq = 0.5 *
                        (dm_runsim_at(&s, k, 5) + dm_runsim_at(&s, k - 1, 5)) *
                        (t - s.t[k - 1]);
      inflow += dq;
      inflow_abs += fabs(dq);
    }
    worst_m = fmax(worst_m, fabs(dm_runsim_at(&s, k, 4) -
                                 dm_runsim_at(&s, 0, 4) - rho * inflow));
    if (t < T / 2) { /* first expansion and its recovery */
      if (gas > 0.01) {
        n_cav++;
        p_lo = fmin(p_lo, p);
        p_hi = fmax(p_hi, p);
        f_lo = fmin(f_lo, F);
        f_hi = fmax(f_hi, F);
        gas_max = fmax(gas_max, gas);
      }
      /* recovered: compressed back above the reservoir pressure (the
       * vapour has condensed, the free air is back to its size at p_tank) */
      if (t > T / 4 && t_rec < 0 && p > p_tank)
        t_rec = t;
      if (t_rec > 0)
        p_max_after = fmax(p_max_after, p);
    }
  }
  /* The vapour volume ratio v_vap = softplus((p_vap - p) / w) (pure oil):
   * more than 1 % vapour means p < p_vap + 4.6 w; v_vap <= the vapour
   * fraction / (1 - fraction) bounds p from below by p_vap - w v_vap.
   * Without the vapour phase the liquid alone (K = 1.5 GPa) would have
   * gone to p0 - K dV/V, about -2e8 Pa. */
  const double v_vap_max = gas_max / (1 - gas_max);
  printf("cavitation%s%s: %zu samples with > 1%% gas (max %.1f %%), p in "
         "[%.0f, %.0f] Pa (p_vap %.0f), wall force in [%.3f, %.3f] N, "
         "back above p_tank %.1f ms after reversal, then up to %.1f bar; mass "
         "balance %.1e of the flow; %ld steps\n",
         air_set ? ", " : "", air_set ? air_set : "", n_cav, 100 * gas_max,
         p_lo, p_hi, p_vap, f_lo, f_hi, (t_rec - T / 4) * 1e3,
         p_max_after / 1e5, worst_m / (rho * inflow_abs), s.st.steps);
  CHECK(n_cav > 100, "no cavitation plateau (%zu samples)", n_cav);
  if (!air_set) {
    CHECK(p_hi < p_vap + 4.61 * w, "plateau above the bound: %g Pa", p_hi);
    CHECK(p_lo > p_vap - w * v_vap_max - 1e-6, "plateau below the bound: %g",
          p_lo);
    CHECK(f_hi < A * (p_vap + 4.61 * w) && f_lo > A * (p_vap - w * v_vap_max),
          "wall force plateau [%g, %g] N", f_lo, f_hi);
  } else {
    /* free air holds the pressure above p_vap as it expands (gaseous
     * cavitation); it never falls below the vapour plateau */
    CHECK(p_lo > p_vap - w, "air-oil plateau below p_vap: %g", p_lo);
    CHECK(p_hi < 0.2 * p_tank, "no plateau: p up to %g Pa", p_hi);
  }
  CHECK(worst_f < 1e-6 * A * p_tank, "force is not A p: %g N", worst_f);
  /* the chamber fills exactly by what the orifice delivers, also while
   * vapour fills the rest (trapezoid of 4000 samples) */
  CHECK(worst_m < 1e-3 * rho * inflow_abs, "mass balance off by %g kg",
        worst_m);
  /* the gas outlives the reversal (the lag after reversal of the design notes
   * ([Design] of docs/references.md) section 6: the wall must first take back
   * the vapour volume), then the oil is compressed and pushed back out through
   * the orifice */
  CHECK(t_rec > T / 4 + 0.005 && t_rec < T / 2,
        "no recovery after reversal: %g s", t_rec);
  CHECK(p_max_after > 2 * p_tank, "pressure did not recover: %g", p_max_after);
  dm_runsim_free(&s);
}

/* ---- gas_reservoir ------------------------------------------------------ */

static void test_reservoir(void) {
  const char *paths[] = {"res.p", "res.V_gas", "res.V_oil", "foot.p"};
  dm_runsim s;
  int rc = dm_runsim_run(&s, MODELS "reservoir_fill.yaml", NULL, 0, paths, 4);
  CHECK(rc == 0, "%s", s.err.msg);
  const double Vg0 = 2e-4, p0 = 3e5, Vo0 = 1.5e-4, head = 1500;
  const double Qa = 1e-4, w = 2 * pi;
  double worst_v = 0, worst_p = 0;
  for (size_t k = 0; k < s.n; k++) {
    /* V_oil = V_oil0 + integral of Q a sin(w t) */
    const double dV = Qa / w * (1 - cos(w * s.t[k]));
    worst_v = fmax(worst_v, fabs(dm_runsim_at(&s, k, 2) - (Vo0 + dV)) +
                                fabs(dm_runsim_at(&s, k, 1) - (Vg0 - dV)));
    const double pg = p0 * pow(Vg0 / (Vg0 - dV), 1.4);
    worst_p = fmax(worst_p, fabs(dm_runsim_at(&s, k, 0) - pg) / pg +
                                fabs(dm_runsim_at(&s, k, 3) - pg - head) / pg);
  }
  printf("gas_reservoir: max |V_oil - V_oil0 - int Q| = %.2e m^3, max "
         "relative |p - p0 (V_g0/V_gas)^1.4| = %.2e\n",
         worst_v, worst_p);
  CHECK(worst_v < 1e-7 * Vg0, "oil volume error %g", worst_v);
  CHECK(worst_p < 1e-6, "gas pressure error %g", worst_p);
  dm_runsim_free(&s);
}

/* ---- floating piston: mass + piston_chamber + gas_spring --------------- */

static void test_floating_piston(void) {
  const char *paths[] = {"oil.p", "gas.p", "fp.a.x", "oil.m", "fp.v"};
  dm_runsim s;
  int rc = dm_runsim_run(&s, MODELS "floating_piston.yaml", NULL, 0, paths, 5);
  CHECK(rc == 0, "%s", s.err.msg);
  const double A = 15e-4, Vg0 = 1.5e-4, p0 = 14e5, rho = 860;
  const double pumped = 40e-6 * 0.45; /* the table: 40 ml/s for 0.45 s */
  double worst_eq = 0, worst_gas = 0, v_max = 0;
  for (size_t k = 0; k < s.n; k++) {
    const double x = dm_runsim_at(&s, k, 2), pg = dm_runsim_at(&s, k, 1);
    /* the gas follows the piston: V_gas = V_g0 - A x */
    worst_gas =
        fmax(worst_gas, fabs(pg - p0 * pow(Vg0 / (Vg0 - A * x), 1.4)) / pg);
    if (s.t[k] >= 1.0) /* settled: static equilibrium of the piston */
      worst_eq = fmax(worst_eq, fabs(dm_runsim_at(&s, k, 0) - pg) / pg);
    v_max = fmax(v_max, fabs(dm_runsim_at(&s, k, 4)));
  }
  const size_t e = s.n - 1;
  const double x_end = dm_runsim_at(&s, e, 2),
               dm = dm_runsim_at(&s, e, 3) - dm_runsim_at(&s, 0, 3);
  printf("floating piston: settled |p_oil - p_gas| / p = %.2e at p = %.4g "
         "bar; p_gas vs p0 (V0/V)^1.4: %.2e; pumped %.4g ml, piston swept "
         "%.4g ml (the rest compressed the oil), oil mass gained %.6g g\n",
         worst_eq, dm_runsim_at(&s, e, 1) / 1e5, worst_gas, pumped * 1e6,
         A * x_end * 1e6, dm * 1e3);
  CHECK(worst_eq < 1e-6, "p_oil != p_gas at rest: %g", worst_eq);
  CHECK(worst_gas < 1e-9, "gas pressure off the polytrope: %g", worst_gas);
  CHECK(fabs(dm - rho * pumped) < 1e-7 * rho * pumped,
        "oil mass gained %g kg, pumped %g kg", dm, rho * pumped);
  /* the piston sweeps what was pumped, less the oil's compression (a
   * fraction 1e-3: V dp / K_eff) */
  CHECK(A * x_end < pumped && A * x_end > 0.99 * pumped,
        "piston swept %g of %g m^3", A * x_end, pumped);
  CHECK(fabs(dm_runsim_at(&s, e, 4)) < 1e-6 * v_max, "piston still moving");
  dm_runsim_free(&s);
}

/* ---- Jacobians at the special points ----------------------------------- */

typedef struct jac_ctx {
  dm_netlist *net;
  dm_model *m;
  dm_registry *reg;
  double *y, *yp;
} jac_ctx;

static int jac_open(jac_ctx *c, const char *type, const char *params) {
  memset(c, 0, sizeof *c);
  char path[96];
  snprintf(path, sizeof path, "/tmp/dm_volumes_%d_%s.yaml", (int)getpid(),
           type);
  FILE *f = fopen(path, "w");
  if (!f)
    return -1;
  const dm_component_type *t = NULL;
  dm_error err = {0};
  dm_registry_new(&c->reg, &err);
  dm_builtin_register(c->reg, &err);
  t = dm_registry_find(c->reg, type);
  fprintf(f, "components:\n  dut: {type: %s%s%s}\nconnections:\n", type,
          params[0] ? ", " : "", params);
  for (size_t k = 0; t && k < t->n_ports; k++)
    fprintf(f, "  n%zu: [dut.%s]\n", k, t->ports[k].name);
  fclose(f);
  int rc = dm_model_load(path, c->reg, NULL, 0, &c->m, &err);
  if (!rc)
    rc = dm_netlist_build_ex(c->m, DM_NETLIST_NO_MATCHING, &c->net, &err);
  unlink(path);
  CHECK(rc == 0, "%s: %s", type, err.msg);
  if (rc)
    return rc;
  c->y = calloc(2 * c->net->n, sizeof *c->y);
  c->yp = c->y + c->net->n;
  return dm_dae_init(c->net, 0.0, c->y, c->yp, &err);
}

static void jac_close(jac_ctx *c) {
  free(c->y);
  dm_netlist_free(c->net);
  dm_model_free(c->m);
  dm_registry_free(c->reg);
}

/* Local unknown k of the instance := v (and its derivative vp). */
static void jac_set(jac_ctx *c, int k, double v, double vp) {
  c->y[c->net->inst[0].gidx[k]] = v;
  c->yp[c->net->inst[0].gidx[k]] = vp;
}

static double jac_check(jac_ctx *c, const char *what) {
  double worst = 0;
  const double cjs[] = {0.0, 1e2, 1e5};
  for (int i = 0; i < 3; i++) {
    dm_jac_report r;
    int rc = dm_dae_check_instance(c->net, 0, 0.0, c->y, c->yp, cjs[i], &r);
    CHECK(rc == 0, "%s: callback returned %d", what, rc);
    CHECK(r.outside == 0, "%s: %d nonzeros outside the pattern", what,
          r.outside);
    CHECK(r.max_err < 1e-6, "%s, cj %g: error %g at (%d,%d): %g vs FD %g", what,
          cjs[i], r.max_err, r.row, r.col, r.analytic, r.fd);
    worst = fmax(worst, r.max_err);
  }
  return worst;
}

static void test_jacobians(void) {
  jac_ctx c;
  double worst = 0;
  /* piston_chamber: pure oil and with air, at the cavitation onset
   * (p_vap, a few widths either side) and at the volume floor (the wall
   * where V_raw = V_dead, and either side of it) */
  const char *oils[] = {"A: 5e-4, V0: 2e-5",
                        "A: 5e-4, V0: 2e-5, x_air: 0.01, p_dis: 30e5, "
                        "n_air: 1.4"};
  for (int o = 0; o < 2; o++) {
    if (jac_open(&c, "piston_chamber", oils[o]) == 0) {
      const double pv = 2000, w = 100, Vd = 1e-7, A = 5e-4, V0 = 2e-5;
      const double ps[] = {pv - 20 * w, pv - 3 * w, pv,  pv + 3 * w,
                           pv + 20 * w, 1e5,        20e5};
      /* x where V_raw = V_dead + d w_V, w_V = V_dead / 10 */
      const double ds[] = {-10, -1, 0, 1, 10, 60};
      for (size_t i = 0; i < sizeof ps / sizeof ps[0]; i++)
        for (size_t j = 0; j < sizeof ds / sizeof ds[0]; j++) {
          const double x = (Vd * (1 + 0.1 * ds[j]) - V0) / A;
          jac_set(&c, 0, ps[i], 3e6);
          jac_set(&c, 1, x, -0.7);
          char what[96];
          snprintf(what, sizeof what, "piston_chamber oil %d p %g V_raw %g", o,
                   ps[i], Vd * (1 + 0.1 * ds[j]));
          worst = fmax(worst, jac_check(&c, what));
        }
      /* normal volume, at the onset: the wall moving both ways */
      for (size_t i = 0; i < sizeof ps / sizeof ps[0]; i++)
        for (int sg = -1; sg <= 1; sg += 2) {
          jac_set(&c, 0, ps[i], -sg * 1e5);
          jac_set(&c, 1, 0.003, sg * 0.5);
          worst = fmax(worst, jac_check(&c, "piston_chamber moving wall"));
        }
    }
    jac_close(&c);
  }
  /* gas springs and the reservoir at their volume floors: V_raw =
   * V_dead (1 + d/10), across the floor's rounding width V_dead / 10 */
  const double ds[] = {-1e3, -10, -1, 0, 1, 3, 10, 60, 500};
  const size_t nd = sizeof ds / sizeof ds[0];
  const double Vd = 1e-7;
  if (jac_open(&c, "gas_spring", "A: 1e-3, V0: 1e-4") == 0)
    for (size_t i = 0; i < nd; i++) {
      jac_set(&c, 0, (1e-4 - Vd * (1 + 0.1 * ds[i])) / 1e-3, 0.3);
      worst = fmax(worst, jac_check(&c, "gas_spring at the floor"));
    }
  jac_close(&c);
  if (jac_open(&c, "gas_spring_thermal", "A: 1e-3, V0: 1e-4, tau: 0.01") == 0)
    for (size_t i = 0; i < nd; i++) {
      jac_set(&c, 0, (1e-4 - Vd * (1 + 0.1 * ds[i])) / 1e-3, -0.3);
      jac_set(&c, 1, 350.0, 40.0);
      worst = fmax(worst, jac_check(&c, "gas_spring_thermal at the floor"));
    }
  jac_close(&c);
  if (jac_open(&c, "gas_reservoir", "V_g0: 2e-4, V_oil0: 1e-4") == 0)
    for (size_t i = 0; i < nd; i++) {
      /* V_gas = V_g0 - (V_oil - V_oil0) */
      jac_set(&c, 0, 5e5, 1e6);
      jac_set(&c, 1, 3e-4 - Vd * (1 + 0.1 * ds[i]), 1e-4);
      worst = fmax(worst, jac_check(&c, "gas_reservoir at the floor"));
    }
  jac_close(&c);
  printf("Jacobians at cavitation onset and volume floors: worst error "
         "%.2e\n",
         worst);
}

int main(void) {
  test_gas_stroke("gas.n=1", 1.0);
  test_gas_stroke("gas.n=1.4", 1.4);
  test_gas_thermal();
  test_gas_heated();
  test_two_chambers();
  test_cavitation(NULL);
  test_cavitation("ch.x_air=0.005");
  test_reservoir();
  test_floating_piston();
  test_jacobians();
  return dm_test_end();
}

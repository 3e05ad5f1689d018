/* gas_release against closed forms: held below its release pressure the
 * free gas grows linearly, above it decays exponentially, and the oil it
 * displaces leaves the node; on a closed chamber the oil's mass is
 * conserved, the pulled chamber sits on the closed-form plateau and the
 * pushed one follows an independent integration of the same law; on a fed
 * chamber the gas cushion delays the pressure after the reversal, which
 * pure oil does not. Closed forms use the prescribed inputs and the
 * documented law (docs/components/gas_release.md). */
#include <unistd.h>

#include "../unit/dm_runsim.h"
#include "../unit/dm_test.h"
#include "dm_dae.h"

#define MODELS "models/"

static const double p_ref = 101325.0, K = 1.5e9, rho = 860.0;

/* 1/v of pure oil well above its vapour pressure (oil.h) */
static double oil_r(double p) { return exp((p - p_ref) / K); }

/* ---- held pressure: release and absorption ----------------------------- */

static void test_held_release(void) {
  const char *paths[] = {"gas.G", "gas.Vg", "tank.Q", "gas.rate"};
  dm_runsim s;
  int rc = dm_runsim_run(&s, MODELS "gas_release_held.yaml", NULL, 0, paths, 4);
  CHECK(rc == 0, "%s", s.err.msg);
  /* p = 0.5 bar, p_rel = 0.8 bar, V_l = 20 ml, tau_rel = 0.5 s */
  const double p = 0.5e5, rate = 2e-5 * (0.8e5 - p) / (p_ref * 0.5);
  double worst_g = 0, worst_q = 0, worst_v = 0;
  for (size_t k = 0; k < s.n; k++) {
    const double G = rate * s.t[k];
    worst_g = fmax(worst_g, fabs(dm_runsim_at(&s, k, 0) - G));
    worst_v = fmax(worst_v, fabs(dm_runsim_at(&s, k, 1) - G * p_ref / p));
    /* the tank takes the oil the growing gas pushes out: Q < 0 */
    const double Q = -oil_r(p) * rate * p_ref / p;
    worst_q = fmax(worst_q, fabs(dm_runsim_at(&s, k, 2) - Q) / fabs(Q));
  }
  const double G_end = rate * s.t[s.n - 1];
  printf("release at 0.5 bar: G(0.5 s) = %.6g ml (closed form %.6g), max "
         "|G - rate t| / G_end %.1e, |Vg - G p_ref/p| %.1e, tank flow %.1e\n",
         dm_runsim_at(&s, s.n - 1, 0) * 1e6, G_end * 1e6, worst_g / G_end,
         worst_v / G_end, worst_q);
  CHECK(worst_g < 1e-9 * G_end, "G off the line by %g", worst_g);
  CHECK(worst_v < 1e-9 * G_end, "Vg off Boyle's law by %g", worst_v);
  CHECK(worst_q < 1e-9, "displaced flow off by %g", worst_q);
  dm_runsim_free(&s);
}

static void test_held_absorption(void) {
  const char *paths[] = {"gas.G", "tank.Q"};
  const char *sets[] = {"tank.p=2 bar", "gas.G0=1 cm^3"};
  dm_runsim s;
  int rc = dm_runsim_run(&s, MODELS "gas_release_held.yaml", sets, 2, paths, 2);
  CHECK(rc == 0, "%s", s.err.msg);
  /* p = 2 bar, p_rel = 0.8 bar, tau_abs = 0.2 s */
  const double p = 2e5, G0 = 1e-6, lam = (p - 0.8e5) / (p_ref * 0.2);
  double worst = 0, worst_q = 0;
  for (size_t k = 0; k < s.n; k++) {
    const double G = G0 * exp(-lam * s.t[k]);
    worst = fmax(worst, fabs(dm_runsim_at(&s, k, 0) - G) / G);
    /* dissolving gas makes room: the tank delivers oil, Q > 0 */
    const double Q = oil_r(p) * lam * G * p_ref / p;
    worst_q = fmax(worst_q, fabs(dm_runsim_at(&s, k, 1) - Q) / Q);
  }
  printf("absorption at 2 bar: G(0.5 s) / G0 = %.6g (closed form %.6g), max "
         "relative error %.1e, tank flow %.1e\n",
         dm_runsim_at(&s, s.n - 1, 0) / G0, exp(-lam * s.t[s.n - 1]), worst,
         worst_q);
  CHECK(worst < 1e-6, "G off the exponential by %g", worst);
  CHECK(worst_q < 1e-6, "delivered flow off by %g", worst_q);
  dm_runsim_free(&s);
}

/* A pressure swinging across p_rel: what the tank takes is exactly what
 * the gas's volume (weighted by the oil density ratio) gives up, also while
 * p' moves the bubbles. */
static void test_held_swing(void) {
  const char *paths[] = {"tank.Q", "gas.Vg", "gas.G"};
  const char *sets[] = {"tank.p={type: sine, amplitude: 0.6 bar, frequency: 5 "
                        "Hz, offset: 0.8 bar}",
                        "gas.G0=0.5 cm^3", "solver.dt_out=0.02 ms"};
  dm_runsim s;
  int rc = dm_runsim_run(&s, MODELS "gas_release_held.yaml", sets, 3, paths, 3);
  CHECK(rc == 0, "%s", s.err.msg);
  const double w = 2 * 3.14159265358979323846 * 5;
  double in = 0, worst = 0, vmax = 0, gmin = HUGE_VAL, gmax = 0;
  for (size_t k = 0; k < s.n; k++) {
    const double p = 0.8e5 + 0.6e5 * sin(w * s.t[k]);
    const double rv = oil_r(p) * dm_runsim_at(&s, k, 1);
    if (k > 0)
      in += 0.5 * (dm_runsim_at(&s, k, 0) + dm_runsim_at(&s, k - 1, 0)) *
            (s.t[k] - s.t[k - 1]);
    const double rv0 = oil_r(0.8e5) * dm_runsim_at(&s, 0, 1);
    worst = fmax(worst, fabs(in + rv - rv0));
    vmax = fmax(vmax, rv);
    gmin = fmin(gmin, dm_runsim_at(&s, k, 2));
    gmax = fmax(gmax, dm_runsim_at(&s, k, 2));
  }
  printf("pressure swinging 0.2-1.4 bar: G in [%.4g, %.4g] ml, tank flow "
         "integral vs the gas volume given up: %.1e of max Vg %.4g ml\n",
         gmin * 1e6, gmax * 1e6, worst / vmax, vmax * 1e6);
  /* trapezoid of 25000 samples of a flow with a 5 Hz swing */
  CHECK(worst < 1e-5 * vmax, "displaced volume off by %g m^3", worst);
  CHECK(gmax > 1.05 * gmin, "the gas hardly changed: %g .. %g", gmin, gmax);
  dm_runsim_free(&s);
}

/* ---- closed chamber: plateau, mass, the push back ----------------------- */

/* The law of docs/components/gas_release.md outside its switch width. */
static double law_rate(double p, double G) {
  const double p_rel = 0.8e5, k_rel = 2e-5 / (p_ref * 0.2);
  const double k_abs = 1.0 / (p_ref * 1.0);
  return k_rel * fmax(p_rel - p, 0) - G * k_abs * fmax(p - p_rel, 0);
}

/* Pressure of a closed chamber of volume V holding the oil of V0 at p0
 * and free gas G (isothermal): G p_ref / p + V0 v(p)/v(p0) = V. */
static double closed_pressure(double G, double V, double V0, double p0) {
  double lo = 1e3, hi = 1e9;
  for (int i = 0; i < 200; i++) {
    const double p = sqrt(lo * hi);
    const double f = G * p_ref / p + V0 * exp(-(p - p0) / K) - V;
    if (f > 0)
      lo = p;
    else
      hi = p;
  }
  return sqrt(lo * hi);
}

static void test_closed_chamber(void) {
  const char *paths[] = {"ch.p",   "ch.V",   "ch.m",    "gas.G",
                         "gas.Vg", "bare.p", "dyno.a.x"};
  dm_runsim s;
  int rc = dm_runsim_run(&s, MODELS "gas_release_pull.yaml", NULL, 0, paths, 7);
  CHECK(rc == 0, "%s", s.err.msg);
  if (rc) {
    dm_runsim_free(&s);
    return;
  }
  /* 5 cm^2 wall, 20 ml, 1.2 bar; 2 mm out in 0.1 s and back in 0.1 s */
  const double A = 5e-4, V0 = 2e-5, p0 = 1.2e5, X = 2e-3, T = 0.1;
  const double u = X / T, p_rel = 0.8e5, tau_rel = 0.2, V_l = 2e-5;
  /* plateau: the gas takes the wall's A u at constant p, so
   * G' = A u p / p_ref = V_l (p_rel - p) / (p_ref tau_rel) */
  const double p_star = p_rel / (1 + A * u * tau_rel / V_l);
  /* the oil's mass: rho (V - Vg) / v(p) */
  const double m0 = rho * V0 * oil_r(p0);
  double worst_plat = 0, drift = 0, bare_max = 0;
  for (size_t k = 0; k < s.n; k++) {
    const double p = dm_runsim_at(&s, k, 0);
    const double m_oil =
        dm_runsim_at(&s, k, 2) - rho * dm_runsim_at(&s, k, 4) * oil_r(p);
    drift = fmax(drift, fabs(m_oil - m0));
    if (s.t[k] > 0.02 && s.t[k] <= T)
      worst_plat = fmax(worst_plat, fabs(p - p_star));
    if (s.t[k] > 1e-3 && s.t[k] < 2 * T - 1e-3)
      bare_max = fmax(bare_max, dm_runsim_at(&s, k, 5));
  }
  /* the push back: integrate G' = law(p(G, V(t)), G) from the plateau's
   * gas at the reversal (RK4, 10 us steps), p from the volume balance */
  const double Vg_rev = V0 + A * X - V0 * exp(-(p_star - p0) / K);
  double G = Vg_rev * p_star / p_ref, t = T, worst_push = 0, p_mid = 0;
  const double dt = 1e-5;
  size_t k = 0;
  while (k < s.n && s.t[k] < T - 1e-12)
    k++;
  for (; k < s.n && s.t[k] <= 2 * T - 2e-3; k++) {
    while (t < s.t[k] - 1e-12) {
      const double h = fmin(dt, s.t[k] - t);
#define PUSH_RATE(tt, g)                                                       \
  law_rate(closed_pressure((g), V0 + A * (X - u * ((tt)-T)), V0, p0), (g))
      const double k1 = PUSH_RATE(t, G);
      const double k2 = PUSH_RATE(t + h / 2, G + h / 2 * k1);
      const double k3 = PUSH_RATE(t + h / 2, G + h / 2 * k2);
      const double k4 = PUSH_RATE(t + h, G + h * k3);
#undef PUSH_RATE
      G += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
      t += h;
    }
    const double p_ode = closed_pressure(G, V0 + A * (X - u * (t - T)), V0, p0);
    worst_push = fmax(worst_push, fabs(dm_runsim_at(&s, k, 0) - p_ode) / p_ode);
    if (fabs(s.t[k] - 1.5 * T) < 1e-9)
      p_mid = dm_runsim_at(&s, k, 0);
  }
  const double p_end = dm_runsim_at(&s, s.n - 1, 0);
  printf("closed chamber pulled at %.0f ml/s: plateau %.6g bar (closed form "
         "%.6g, max |p - p*| %.2g Pa), oil mass drift %.1e of %.4g g; pushed "
         "back: p at half way %.4g bar, at the end %.4g bar, max |p - "
         "independent integration| / p %.1e; bare chamber at most %.0f Pa "
         "until the wall is back, then %.4g bar\n",
         A * u * 1e6, p_star / 1e5, p_star / 1e5, worst_plat, drift / m0,
         m0 * 1e3, p_mid / 1e5, p_end / 1e5, worst_push, bare_max,
         dm_runsim_at(&s, s.n - 1, 5) / 1e5);
  CHECK(worst_plat < 1e-5 * p_star, "plateau off by %g Pa", worst_plat);
  /* solver tolerance: rtol 1e-9 */
  CHECK(drift < 1e-8 * m0, "oil mass not conserved: %g kg", drift);
  /* the law ignores the switch width, 1 % of p_rel, crossed in a few ms */
  CHECK(worst_push < 5e-4, "push back off the law by %g", worst_push);
  /* the gas is compressed progressively: above p_rel half way back, while
   * pure oil holds its vapour until the wall is back and only then jumps
   * to its initial pressure */
  CHECK(p_mid > 1.5 * p_rel, "p %g half way back", p_mid);
  CHECK(bare_max < 3e3, "bare chamber not at the vapour plateau: %g", bare_max);
  CHECK(fabs(dm_runsim_at(&s, s.n - 1, 5) - p0) < 1e-3 * p0,
        "bare chamber at %g when the wall is back",
        dm_runsim_at(&s, s.n - 1, 5));
  CHECK(p_end > 10 * p0, "the gas chamber's oil is not squeezed: %g", p_end);
  dm_runsim_free(&s);
}

/* ---- fed chamber: the lag after reversal -------------------------------- */

static void test_fed_lag(void) {
  const char *paths[] = {"ch.p", "gas.G", "gas.Vg", "feed.Q", "bare.p"};
  dm_runsim s;
  int rc = dm_runsim_run(&s, MODELS "gas_release_fed.yaml", NULL, 0, paths, 5);
  CHECK(rc == 0, "%s", s.err.msg);
  if (rc) {
    dm_runsim_free(&s);
    return;
  }
  const double A = 5e-4, T = 0.1, u = 2e-3 / T, p_t = 1e5, p_rel = 0.8e5;
  const double k_rel = 2e-5 / (p_ref * 0.2);
  size_t kr = 0;
  while (kr + 1 < s.n && s.t[kr] < T - 1e-12)
    kr++;
  /* plateau before the reversal: the orifice and the gas together take the
   * wall's A u, the gas V_l (p_rel - p)/(tau_rel p) at p_ref/p */
  const double p_rev = dm_runsim_at(&s, kr, 0),
               bare_rev = dm_runsim_at(&s, kr, 4);
  const double share =
      dm_runsim_at(&s, kr, 3) + k_rel * (p_rel - p_rev) * p_ref / p_rev;
  /* lag: from the reversal until the chamber is back above the tank */
  double t_gas = -1, t_bare = -1, q_in_max = 0, G_lo = HUGE_VAL;
  for (size_t k = kr; k < s.n; k++) {
    if (t_bare < 0 && dm_runsim_at(&s, k, 4) > p_t)
      t_bare = s.t[k] - T;
    if (t_gas < 0 && dm_runsim_at(&s, k, 0) > p_t)
      t_gas = s.t[k] - T;
    if (t_gas < 0) {
      q_in_max = fmax(q_in_max, dm_runsim_at(&s, k, 3));
      G_lo = fmin(G_lo, dm_runsim_at(&s, k, 1));
    }
  }
  /* To reach p_t the gas must shrink from Vg_rev to at most G p_ref / p_t
   * (G at least its least value until then, at least its value at the
   * reversal less the absorption): the wall and the inflow sweep it at
   * A u + Q_in, at least A u (the oil's own compression, V Delta p / K,
   * is 1e-3 of it). */
  const double Vg_rev = dm_runsim_at(&s, kr, 2),
               G_rev = dm_runsim_at(&s, kr, 1);
  double G_hi = G_rev;
  for (size_t k = kr; k < s.n && s.t[k] - T <= t_gas; k++)
    G_hi = fmax(G_hi, dm_runsim_at(&s, k, 1));
  const double lo = (Vg_rev - G_hi * p_ref / p_t) / (A * u + q_in_max);
  const double hi = 1.01 * (Vg_rev - G_lo * p_ref / p_t) / (A * u);
  printf("fed chamber: plateau %.4g bar (bare %.4g bar), orifice + release "
         "= %.6g of A u; back above the tank %.2f ms after the reversal "
         "(bound [%.2f, %.2f] ms), bare chamber %.3f ms\n",
         p_rev / 1e5, bare_rev / 1e5, share / (A * u), t_gas * 1e3, lo * 1e3,
         hi * 1e3, t_bare * 1e3);
  CHECK(fabs(share - A * u) < 1e-4 * A * u, "plateau balance off: %g", share);
  /* pure oil stays liquid, below p_rel: without the release no cushion */
  CHECK(bare_rev > 0.3e5 && bare_rev < p_rel, "bare plateau %g", bare_rev);
  CHECK(p_rev > bare_rev && p_rev < p_rel, "gas plateau %g", p_rev);
  CHECK(t_bare > 0 && t_bare < 2e-4, "bare lag %g s", t_bare);
  CHECK(t_gas > 20 * t_bare, "gas lag %g s vs bare %g s", t_gas, t_bare);
  CHECK(t_gas >= lo && t_gas <= hi, "lag %g s outside [%g, %g]", t_gas, lo, hi);
  dm_runsim_free(&s);
}

/* ---- Jacobians at the special points ------------------------------------ */

static void test_jacobians(void) {
  const char *path = "/tmp/dm_gas_release_jac.yaml";
  const double p_rel = 0.8e5, h = 0.01 * p_rel, p_min = 1000;
  const double ps[] = {p_rel - 20 * h, p_rel - h, p_rel - h / 2,  p_rel,
                       p_rel + h / 3,  p_rel + h, p_rel + 20 * h, 20e5,
                       4.5 * p_min,    p_min,     0.3 * p_min,    -5e4,
                       2000 + 300,     2000 - 300};
  const char *ns[] = {"1", "1.4"};
  double worst = 0;
  for (int in = 0; in < 2; in++) {
    FILE *f = fopen(path, "w");
    if (!f)
      return;
    fprintf(f,
            "components:\n  dut: {type: gas_release, p_rel: 0.8 bar, V_l: 20 "
            "ml, tau_rel: 0.2 s, tau_abs: 1 s, n: %s}\nconnections:\n  n: "
            "[dut.a]\n",
            ns[in]);
    fclose(f);
    dm_registry *reg = NULL;
    dm_model *m = NULL;
    dm_netlist *net = NULL;
    dm_error err = {0};
    int rc = dm_registry_new(&reg, &err);
    if (!rc)
      rc = dm_builtin_register(reg, &err);
    if (!rc)
      rc = dm_model_load(path, reg, NULL, 0, &m, &err);
    if (!rc)
      rc = dm_netlist_build_ex(m, DM_NETLIST_NO_MATCHING, &net, &err);
    unlink(path);
    CHECK(rc == 0, "%s", err.msg);
    if (!rc) {
      double *y = calloc(2 * net->n, sizeof *y), *yp = y + net->n;
      const size_t ip = net->inst[0].gidx[0], ig = net->inst[0].gidx[1];
      const double Gs[] = {0.0, 1e-6, 3e-9};
      const double cjs[] = {0.0, 1e2, 1e5};
      for (size_t i = 0; i < sizeof ps / sizeof ps[0]; i++)
        for (int g = 0; g < 3; g++)
          for (int c = 0; c < 3; c++) {
            y[ip] = ps[i];
            yp[ip] = (c % 2 ? -1 : 1) * 3e6;
            y[ig] = Gs[g];
            yp[ig] = 2e-6;
            dm_jac_report r;
            rc = dm_dae_check_instance(net, 0, 0.0, y, yp, cjs[c], &r);
            CHECK(rc == 0 && r.outside == 0, "p %g: rc %d, %d outside", ps[i],
                  rc, r.outside);
            CHECK(r.max_err < 1e-6,
                  "n %s p %g G %g cj %g: error %g at (%d,%d): %g vs FD %g",
                  ns[in], ps[i], Gs[g], cjs[c], r.max_err, r.row, r.col,
                  r.analytic, r.fd);
            worst = fmax(worst, r.max_err);
          }
      free(y);
    }
    dm_netlist_free(net);
    dm_model_free(m);
    dm_registry_free(reg);
  }
  printf("Jacobians below, at and above p_rel, at the pressure floor and the "
         "vapour pressure: worst error %.2e\n",
         worst);
}

int main(void) {
  test_held_release();
  test_held_absorption();
  test_held_swing();
  test_closed_chamber();
  test_fed_lag();
  test_jacobians();
  return dm_test_end();
}

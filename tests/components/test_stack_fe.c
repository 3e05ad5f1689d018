/* The discretized shim stack (components/plate_fe.c, stack_fe.c and the
 * shim_stack_fe component) against
 *  - the exact annular plate solutions of components/plate.c (validated
 *    against Roark's Table 11.2 in test_plate.c), cases 2e, 2b and 2d and
 *    the clamped shim under a ring load: the observed order of
 *    convergence over three refinements;
 *  - its own energy: gradient and Hessian of an element with membrane
 *    stretching against differences;
 *  - two discs in contact, solved here independently: a large thin disc
 *    pressed onto the rim of a smaller thick one (shooting on the plate
 *    equations for the ring force), and two discs of one diameter under
 *    one pressure (full contact, contact pressure q D2 / (D1 + D2));
 *  - the friction bound by differences of two equilibria;
 *  - the bench: the friction work equals the loop area, and the loop is
 *    twice the friction bound wide where the discs slide. */
#include <stdlib.h>
#include <string.h>

#include "../unit/dm_runsim.h"
#include "../unit/dm_test.h"
#include "dm_hyst.h"
#include "plate.h"
#include "plate_fe.h"
#include "stack_fe.h"

static const double test_pi = 3.14159265358979323846;

/* ---- convergence to the exact plate -------------------------------------- */

/* Largest deflection error over 41 radii, relative to the largest
 * deflection, with n elements. */
static double conv_error(const dm_plate *p, const dm_plate_load *L, int nl,
                         int n) {
  dm_plate_sol ex;
  dm_platefe_sol fe;
  dm_error err = {0};
  CHECK(dm_plate_solve(p, L, nl, &ex, &err) == 0, "%s", err.msg);
  CHECK(dm_platefe_solve(p, L, nl, n, &fe, &err) == 0, "%s", err.msg);
  double e = 0.0, wmax = 0.0;
  for (int i = 0; i <= 40; i++) {
    const double r = p->b + (p->a - p->b) * i / 40.0;
    const double w = dm_plate_eval(&ex, r, NULL, NULL, NULL);
    e = fmax(e, fabs(dm_platefe_eval(&fe, r, NULL) - w));
    wmax = fmax(wmax, fabs(w));
  }
  return e / wmax;
}

static void test_convergence(void) {
  struct {
    const char *what;
    dm_plate_edge inner, outer;
    double ba;
    int ring;
  } cases[] = {
      {"2e outer fixed, inner free", DM_PLATE_FREE, DM_PLATE_FIXED, 0.3, 0},
      {"2e outer fixed, inner free", DM_PLATE_FREE, DM_PLATE_FIXED, 0.5, 0},
      {"2b outer s.s., inner guided", DM_PLATE_GUIDED, DM_PLATE_SIMPLE, 0.3, 0},
      {"2b outer s.s., inner guided", DM_PLATE_GUIDED, DM_PLATE_SIMPLE, 0.5, 0},
      {"2d outer s.s., inner fixed", DM_PLATE_FIXED, DM_PLATE_SIMPLE, 0.3, 0},
      {"2d outer s.s., inner fixed", DM_PLATE_FIXED, DM_PLATE_SIMPLE, 0.5, 0},
      {"shim, ring at the rim", DM_PLATE_FIXED, DM_PLATE_FREE, 0.5, 1},
      {"shim, pressure on a band", DM_PLATE_FIXED, DM_PLATE_FREE, 0.5, 2},
  };
  printf("plate elements against the exact annular plate (error relative "
         "to the largest deflection):\n");
  for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
    dm_plate p = {.a = 1.0, .b = cases[k].ba, .t = 0.01, .E = 1e9, .nu = 0.3};
    p.inner = cases[k].inner;
    p.outer = cases[k].outer;
    dm_plate_load L = {DM_PLATE_PRESSURE, p.b, p.a, 1.0};
    if (cases[k].ring == 1)
      L = (dm_plate_load){DM_PLATE_RING, p.a, 0.0, 1.0};
    else if (cases[k].ring == 2)
      L = (dm_plate_load){DM_PLATE_PRESSURE, 0.7, 0.9, 1.0};
    double e[3];
    for (int i = 0; i < 3; i++)
      e[i] = conv_error(&p, &L, 1, 4 << i);
    const double o1 = log2(e[0] / e[1]), o2 = log2(e[1] / e[2]);
    printf("  %-28s b/a %.1f  n = 4, 8, 16: %.2e %.2e %.2e  order %.2f "
           "%.2f\n",
           cases[k].what, cases[k].ba, e[0], e[1], e[2], o1, o2);
    CHECK(o1 >= 2.0 && o2 >= 2.0, "%s b/a %g: order %.2f, %.2f", cases[k].what,
          cases[k].ba, o1, o2);
    CHECK(e[2] < 1e-4, "%s: error %g with 16 elements", cases[k].what, e[2]);
  }
}

/* ---- the element's energy ------------------------------------------------ */

static void test_element_derivatives(void) {
  const dm_platefe_mat m = dm_platefe_material(210e9, 0.3, 0.15e-3);
  const double r0 = 5e-3, r1 = 5.4e-3;
  double x[8] = {1e-5, 0.02, 2.1e-5, 0.03, -2e-7, 1e-5, -3e-7, 2e-5};
  double g[8] = {0}, H[64] = {0};
  dm_platefe_element(r0, r1, &m, 1, x, g, H);
  const double sc[8] = {1e-5, 1e-2, 1e-5, 1e-2, 1e-7, 1e-5, 1e-7, 1e-5};
  double eg = 0.0, eh = 0.0, gs = 0.0, hs = 0.0;
  for (int i = 0; i < 8; i++) {
    double xp[8], xm[8], gp[8] = {0}, gm[8] = {0};
    memcpy(xp, x, sizeof x);
    memcpy(xm, x, sizeof x);
    const double h = 1e-4 * sc[i];
    xp[i] += h;
    xm[i] -= h;
    const double Up = dm_platefe_element(r0, r1, &m, 1, xp, gp, NULL);
    const double Um = dm_platefe_element(r0, r1, &m, 1, xm, gm, NULL);
    eg = fmax(eg, fabs((Up - Um) / (2 * h) - g[i]) * sc[i]);
    gs = fmax(gs, fabs(g[i]) * sc[i]);
    for (int j = 0; j < 8; j++) {
      eh = fmax(eh,
                fabs((gp[j] - gm[j]) / (2 * h) - H[j * 8 + i]) * sc[i] * sc[j]);
      hs = fmax(hs, fabs(H[j * 8 + i]) * sc[i] * sc[j]);
    }
  }
  printf("element with membrane: gradient against energy differences %.1e, "
         "Hessian against gradient differences %.1e (relative)\n",
         eg / gs, eh / hs);
  CHECK(eg / gs < 1e-6, "gradient off by %g", eg / gs);
  CHECK(eh / hs < 1e-6, "Hessian off by %g", eh / hs);
}

/* ---- two discs in contact, solved independently ----------------------- */

typedef struct {
  double b, a, D, nu;
  double q, q0, q1; /* pressure q on [q0, q1] */
  double F, rF;     /* ring load F (in +w) at rF */
} bvp;

/* y = (w, w', M_r, r Q_r): the plate equations of a ring element. */
static void bvp_rhs(const bvp *c, double r, double q, const double *y,
                    double *f) {
  f[0] = y[1];
  f[1] = -y[2] / c->D - c->nu * y[1] / r;
  f[2] = y[3] / r +
         ((c->nu - 1) * y[2] - c->D * (1 - c->nu * c->nu) * y[1] / r) / r;
  f[3] = -q * r;
}

/* From the clamped edge (w = w' = 0, M_r = M0, rQ_r = V0) to r_end, with
 * the loads scaled by s. */
static void bvp_shoot(const bvp *c, double s, double M0, double V0,
                      double r_end, double *y) {
  double cut[5] = {c->b, c->q0, c->q1, c->rF, r_end};
  for (int i = 1; i < 5; i++)
    for (int j = i; j > 0 && cut[j - 1] > cut[j]; j--) {
      double t = cut[j];
      cut[j] = cut[j - 1];
      cut[j - 1] = t;
    }
  y[0] = y[1] = 0.0;
  y[2] = M0;
  y[3] = V0;
  for (int i = 0; i + 1 < 5; i++) {
    const double lo = fmax(cut[i], c->b), hi = fmin(cut[i + 1], r_end);
    if (!(hi > lo))
      continue;
    if (lo == c->rF && lo > c->b) /* a ring inside: a jump of r Q_r */
      y[3] -= s * c->F / (2 * test_pi);
    const double mid = 0.5 * (lo + hi);
    const double q = mid > c->q0 && mid < c->q1 ? s * c->q : 0.0;
    const int n = 4000;
    const double h = (hi - lo) / n;
    for (int k = 0; k < n; k++) {
      const double r = lo + k * h;
      double k1[4], k2[4], k3[4], k4[4], t[4];
      bvp_rhs(c, r, q, y, k1);
      for (int j = 0; j < 4; j++)
        t[j] = y[j] + 0.5 * h * k1[j];
      bvp_rhs(c, r + 0.5 * h, q, t, k2);
      for (int j = 0; j < 4; j++)
        t[j] = y[j] + 0.5 * h * k2[j];
      bvp_rhs(c, r + 0.5 * h, q, t, k3);
      for (int j = 0; j < 4; j++)
        t[j] = y[j] + h * k3[j];
      bvp_rhs(c, r + h, q, t, k4);
      for (int j = 0; j < 4; j++)
        y[j] += h / 6 * (k1[j] + 2 * k2[j] + 2 * k3[j] + k4[j]);
    }
  }
  if (r_end >= c->a && c->rF >= c->a)
    y[3] -= s * c->F / (2 * test_pi); /* a ring on the rim: the edge shear */
}

/* Deflection at r of the clamped (b) / free (a) plate: M_r(a) = 0 and
 * r Q_r(a) = 0 fix the two unknown edge values. */
static double bvp_w(const bvp *c, double r) {
  double y0[4], ym[4], yv[4], y[4];
  bvp_shoot(c, 1.0, 0.0, 0.0, c->a, y0);
  bvp_shoot(c, 0.0, 1.0, 0.0, c->a, ym);
  bvp_shoot(c, 0.0, 0.0, 1.0, c->a, yv);
  const double det = ym[2] * yv[3] - yv[2] * ym[3];
  const double M0 = (-y0[2] * yv[3] + yv[2] * y0[3]) / det;
  const double V0 = (-ym[2] * y0[3] + y0[2] * ym[3]) / det;
  bvp_shoot(c, 1.0, M0, V0, r, y);
  return y[0];
}

static dm_stack_geom two_discs(const char *discs, double r_port) {
  dm_stack_geom g;
  memset(&g, 0, sizeof g);
  dm_error err = {0};
  CHECK(dm_stack_parse_discs(discs, &g, &err) == 0, "%s", err.msg);
  g.r_clamp = 4.5e-3;
  g.r_seat = 0.5 * g.d[0];
  g.r_port = r_port;
  g.E = 210e9;
  g.nu = 0.3;
  return g;
}

/* A 17.6 x 0.15 disc pressed by 20 bar on 7.5..8.8 mm onto the rim of a
 * 14 x 0.25 disc behind it, both clamped at 4.5 mm: the independent
 * solution assumes contact only at the smaller disc's rim, finds the ring
 * force F from w1(a2) = w2(a2) (both deflections are linear in F) and
 * checks that the discs do not overlap anywhere inside (then it is the
 * solution of the contact problem). The discretized stack knows nothing
 * of where they touch. */
static void test_contact_rim(void) {
  const double q = 20e5, b = 4.5e-3, a1 = 8.8e-3, a2 = 7e-3;
  dm_stack_geom g = two_discs("17.6x0.15,14x0.25", 7.5e-3);
  const double D1 = 210e9 * pow(0.15e-3, 3) / (12 * 0.91);
  const double D2 = 210e9 * pow(0.25e-3, 3) / (12 * 0.91);
  bvp p1 = {b, a1, D1, 0.3, q, 7.5e-3, a1, 0.0, 1.0};
  bvp f1 = {b, a1, D1, 0.3, 0.0, 1.0, 1.0, -1.0, a2};
  bvp f2 = {b, a2, D2, 0.3, 0.0, 1.0, 1.0, 1.0, a2};
  const double F = bvp_w(&p1, a2) / (bvp_w(&f2, a2) - bvp_w(&f1, a2));
  double worst_overlap = 0.0;
  for (int i = 1; i <= 40; i++) {
    const double r = b + (a2 - b) * i / 40.0;
    const double w1 = bvp_w(&p1, r) + F * bvp_w(&f1, r);
    const double w2 = F * bvp_w(&f2, r);
    worst_overlap = fmax(worst_overlap, w1 - w2);
  }
  const double w1rim = bvp_w(&p1, a1) + F * bvp_w(&f1, a1);
  const double w2rim = F * bvp_w(&f2, a2);
  printf("rim contact by shooting: F = %.4f N, rim deflections %.6f / "
         "%.6f mm, largest overlap inside %.1e mm\n",
         F, w1rim * 1e3, w2rim * 1e3, worst_overlap * 1e3);
  CHECK(F > 0.0 && worst_overlap <= 1e-6 * w2rim,
        "the rim-only solution is not feasible (F %g, overlap %g)", F,
        worst_overlap);
  for (int n = 16; n <= 64; n *= 2) {
    dm_stackfe_opt o = {n, 0, 0.0};
    dm_stackfe *s;
    dm_error err = {0};
    int rc = dm_stackfe_new(&g, &o, &s, &err);
    CHECK(rc == 0, "%s", err.msg);
    if (rc)
      return;
    dm_stackfe_point pt;
    CHECK(dm_stackfe_solve(s, q, &pt, &err) == 0, "%s", err.msg);
    double Fsum = 0.0, Finner = 0.0;
    for (int m = 0; m < dm_stackfe_n_contacts(s); m++) {
      double r;
      const double f = dm_stackfe_contact(s, m, &r, NULL, NULL, NULL);
      Fsum += f;
      if (r < a2 * (1 - 1e-9))
        Finner += f;
    }
    const double e1 = fabs(dm_stackfe_w(s, 0, a1, NULL) / w1rim - 1);
    const double e2 = fabs(dm_stackfe_w(s, 1, a2, NULL) / w2rim - 1);
    printf("  discretized, n_elem %2d: contact force %.4f N (%.1e inside the "
           "rim), rim deflections off by %.1e / %.1e\n",
           n, Fsum, Finner, e1, e2);
    CHECK(fabs(Fsum / F - 1) < 2e-3, "n %d: contact force %g vs %g", n, Fsum,
          F);
    CHECK(Finner < 1e-3 * F, "n %d: %g N of contact inside the rim", n, Finner);
    CHECK(e1 < 2e-3 && e2 < 2e-3, "n %d: rim deflections off by %g, %g", n, e1,
          e2);
    dm_stackfe_free(s);
  }
}

/* Two discs of one diameter, 0.15 and 0.25 mm, under 20 bar on the front
 * one's face 6..8.8 mm: a common deflection solves both plates when the
 * contact pressure is q D2 / (D1 + D2) where q acts and 0 elsewhere (the
 * pair is one plate of rigidity D1 + D2 and each carries its share); it is
 * non-negative, so it is the contact solution. */
static void test_contact_full(void) {
  const double q = 20e5;
  dm_stack_geom g = two_discs("17.6x0.15,17.6x0.25", 6e-3);
  const double D1 = 210e9 * pow(0.15e-3, 3) / (12 * 0.91);
  const double D2 = 210e9 * pow(0.25e-3, 3) / (12 * 0.91);
  const double pc = q * D2 / (D1 + D2);
  bvp one = {4.5e-3, 8.8e-3, D1 + D2, 0.3, q, 6e-3, 8.8e-3, 0.0, 1.0};
  const double wrim = bvp_w(&one, 8.8e-3);
  dm_stackfe_opt o = {32, 0, 0.0};
  dm_stackfe *s;
  dm_error err = {0};
  int rc = dm_stackfe_new(&g, &o, &s, &err);
  CHECK(rc == 0, "%s", err.msg);
  if (rc)
    return;
  dm_stackfe_point pt;
  CHECK(dm_stackfe_solve(s, q, &pt, &err) == 0, "%s", err.msg);
  /* away from the load's edges and the clamp the nodes carry the exact
   * pressure; the resultant is the share of the load */
  double worst_in = 0.0, Ftot = 0.0;
  for (int m = 0; m < dm_stackfe_n_contacts(s); m++) {
    double r, A;
    const double f = dm_stackfe_contact(s, m, &r, NULL, NULL, &A);
    Ftot += f;
    if (r > 6.4e-3 && r < 8.3e-3)
      worst_in = fmax(worst_in, fabs(f / A / pc - 1));
  }
  const double Fx = pc * test_pi * (8.8e-3 * 8.8e-3 - 6e-3 * 6e-3);
  const double e0 = fabs(dm_stackfe_w(s, 0, 8.8e-3, NULL) / wrim - 1);
  const double e1 = fabs(dm_stackfe_w(s, 1, 8.8e-3, NULL) / wrim - 1);
  printf("full contact: pressure q D2/(D1+D2) = %.3f bar, nodes on "
         "6.4..8.3 mm off by %.1e at most, resultant %.3f N (exact %.3f N); "
         "rim deflection %.5f mm, off by %.1e / %.1e\n",
         pc * 1e-5, worst_in, Ftot, Fx, wrim * 1e3, e0, e1);
  CHECK(worst_in < 1e-3, "contact pressure off by %g", worst_in);
  CHECK(fabs(Ftot / Fx - 1) < 0.02, "resultant %g vs %g", Ftot, Fx);
  CHECK(e0 < 1e-4 && e1 < 1e-4, "rim deflection off by %g, %g", e0, e1);
  dm_stackfe_free(s);
}

/* ---- the friction bound by differences ---------------------------------- */

/* The slip between the faces at every contact and on the land, from the
 * deflections alone: (u_j - u_i) + (t_i w_i' + t_j w_j') / 2, and
 * u_0 + t_0 w_0' / 2 at the seat. */
static void slips(const dm_stackfe *s, const dm_stack_geom *g, double *sl) {
  const int nc = dm_stackfe_n_contacts(s);
  for (int m = 0; m < nc; m++) {
    double r, wi, wj;
    int i, j;
    dm_stackfe_contact(s, m, &r, &i, &j, NULL);
    dm_stackfe_w(s, i, r, &wi);
    dm_stackfe_w(s, j, r, &wj);
    sl[m] = dm_stackfe_u(s, j, r) - dm_stackfe_u(s, i, r) +
            0.5 * (g->t[i] * wi + g->t[j] * wj);
  }
  double w0;
  dm_stackfe_w(s, 0, g->r_seat, &w0);
  sl[nc] = dm_stackfe_u(s, 0, g->r_seat) + 0.5 * g->t[0] * w0;
}

static void test_friction_bound(void) {
  dm_stack_geom g = two_discs("17.6x0.15*5,17.6x0.20,17.6x0.25", 6e-3);
  g.preload = 0.2e-3;
  for (int mem = 0; mem <= 1; mem++)
    for (int at = 0; at < 2; at++) {
      const double p = at ? 50e5 : 20e5, h = 0.02e5;
      dm_stackfe_opt o = {16, mem, 0.0};
      dm_stackfe *s;
      dm_error err = {0};
      int rc = dm_stackfe_new(&g, &o, &s, &err);
      CHECK(rc == 0, "%s", err.msg);
      if (rc)
        return;
      const int nc = dm_stackfe_n_contacts(s);
      double *sl = malloc(3 * (size_t)(nc + 1) * sizeof *sl), N[2];
      double *sp = sl + nc + 1, *sm = sp + nc + 1, Vp, Vm;
      dm_stackfe_point pt, tp;
      CHECK(dm_stackfe_solve(s, p + h, &tp, &err) == 0, "%s", err.msg);
      slips(s, &g, sp);
      Vp = tp.V;
      CHECK(dm_stackfe_solve(s, p - h, &tp, &err) == 0, "%s", err.msg);
      slips(s, &g, sm);
      Vm = tp.V;
      CHECK(dm_stackfe_solve(s, p, &pt, &err) == 0, "%s", err.msg);
      double fric = 0.0;
      for (int m = 0; m < nc; m++)
        fric += dm_stackfe_contact(s, m, NULL, NULL, NULL, NULL) *
                fabs(sp[m] - sm[m]);
      N[0] = pt.F_seat;
      N[1] = pt.F_stop;
      fric += (N[0] + N[1]) * fabs(sp[nc] - sm[nc]);
      const double phi = fric / (Vp - Vm);
      printf("friction bound per unit mu at %2.0f bar (membrane %d): %.4f "
             "bar, by differences %.4f bar\n",
             p * 1e-5, mem, pt.phi_mu * 1e-5, phi * 1e-5);
      CHECK(fabs(pt.phi_mu / phi - 1) < 1e-3, "phi %g vs %g", pt.phi_mu, phi);
      free(sl);
      dm_stackfe_free(s);
    }
}

/* ---- the bench ------------------------------------------------------------
 */

/* Linear interpolation of column c at the sample where column 3 (the
 * swept volume) passes V on samples k0..k1; NAN if it does not. */
static double bench_at_V(const dm_runsim *r, size_t k0, size_t k1, double V,
                         size_t c, size_t *at) {
  for (size_t k = k0 + 1; k <= k1; k++) {
    const double v0 = dm_runsim_at(r, k - 1, 3), v1 = dm_runsim_at(r, k, 3);
    if ((V - v0) * (V - v1) <= 0 && v1 != v0) {
      const double t = (V - v0) / (v1 - v0);
      if (at)
        *at = k;
      return dm_runsim_at(r, k - 1, c) +
             t * (dm_runsim_at(r, k, c) - dm_runsim_at(r, k - 1, c));
    }
  }
  return NAN;
}

/* The bench with short presliding (0.05 um: the friction pressure follows
 * the bound closely). From the rising branch's crossing of a swept volume
 * to the falling branch's, the stack returns to its elastic state: the
 * loop area in the dp-V plane is the friction work, and at that volume
 * the branches lie 2 Phi(p_el) apart, Phi from an equilibrium of the
 * stack itself. */
static void test_bench_work(void) {
  const char *paths[] = {"pump.Q", "valve.p_surf", "valve.p_friction",
                         "valve.V_swept", "valve.p_elastic"};
  const char *sets[] = {"valve.x_presl=0.05e-6"};
  dm_runsim r;
  int rc = dm_runsim_run(&r, "models/valve_bench_fe.yaml", sets, 1, paths, 5);
  CHECK(rc == 0, "%s", r.err.msg);
  if (rc) {
    dm_runsim_free(&r);
    return;
  }
  const double pb = 1e5;
  size_t top = 0;
  for (size_t k = 0; k < r.n; k++)
    if (dm_runsim_at(&r, k, 0) > dm_runsim_at(&r, top, 0))
      top = k;
  const size_t kd = top + (r.n - top) / 2; /* on the falling branch */
  const double Vd = dm_runsim_at(&r, kd, 3), pe = dm_runsim_at(&r, kd, 4);
  size_t k1 = 0;
  const double pu = bench_at_V(&r, 0, top, Vd, 1, &k1);
  const double fu = bench_at_V(&r, 0, top, Vd, 2, NULL);
  double W = 0.0, Wf = 0.0, Vp = Vd, pp = pu - pb, fp = fu;
  for (size_t k = k1; k <= kd; k++) {
    const double V = dm_runsim_at(&r, k, 3), p = dm_runsim_at(&r, k, 1) - pb;
    const double f = dm_runsim_at(&r, k, 2);
    W += 0.5 * (p + pp) * (V - Vp);
    Wf += 0.5 * (f + fp) * (V - Vp);
    Vp = V, pp = p, fp = f;
  }
  const double width = pu - dm_runsim_at(&r, kd, 1);
  dm_runsim_free(&r);
  printf("bench (Valve 1, discretized, mu 0.25): loop area in dp-V %.5e J, "
         "friction work %.5e J\n",
         W, Wf);
  CHECK(Wf > 0.0 && fabs(W / Wf - 1) < 1e-3, "loop %g J vs friction %g J", W,
        Wf);
  dm_stack_geom g = two_discs("17.6x0.15*5,17.6x0.20,17.6x0.25", 6e-3);
  g.preload = 0.2e-3;
  g.r_clamp = 4.25e-3; /* as in the model */
  dm_stackfe_opt o = {16, 1, 0.0};
  dm_stackfe *s;
  dm_error err = {0};
  dm_stackfe_point pt;
  CHECK(dm_stackfe_new(&g, &o, &s, &err) == 0, "%s", err.msg);
  CHECK(dm_stackfe_solve(s, pe, &pt, &err) == 0, "%s", err.msg);
  dm_stackfe_free(s);
  const double phi = 0.25 * pt.phi_mu;
  printf("  at p_el = %.2f bar: loop %.4f bar wide at one swept volume, 2 "
         "Phi = %.4f bar\n",
         pe * 1e-5, width * 1e-5, 2 * phi * 1e-5);
  CHECK(fabs(width / (2 * phi) - 1) < 0.02, "loop %g vs 2 Phi %g", width,
        2 * phi);
}

/* ---- the paper's four valves on one geometry ---------------------------- */

typedef struct {
  double H, p_open, lift, slope;
} valve_run;

/* One bench run: H (paper Eq. 5), the opening pressure on the rising
 * branch (lift above 1 % of its largest), the lift at the peak flow and
 * the rising branch's slope between 9 and 27 l/min. */
static void valve_bench(const char *discs, double h_pre, valve_run *v) {
  char s1[128], s2[64];
  snprintf(s1, sizeof s1, "valve.discs=%s", discs);
  snprintf(s2, sizeof s2, "valve.h_pre=%.17g", h_pre);
  const char *sets[] = {s1, s2};
  const char *paths[] = {"pump.Q", "valve.dp", "valve.lift"};
  dm_runsim r;
  memset(v, 0, sizeof *v);
  int rc = dm_runsim_run(&r, "models/valve_bench_fe.yaml", sets, 2, paths, 3);
  CHECK(rc == 0, "%s: %s", discs, r.err.msg);
  if (rc) {
    dm_runsim_free(&r);
    return;
  }
  double *q = malloc(3 * r.n * sizeof *q), *p = q + r.n, *l = p + r.n;
  for (size_t k = 0; k < r.n; k++) {
    q[k] = dm_runsim_at(&r, k, 0);
    p[k] = dm_runsim_at(&r, k, 1);
    l[k] = dm_runsim_at(&r, k, 2);
  }
  dm_hyst h;
  dm_error err = {0};
  CHECK(dm_hyst_width(q, p, r.n, NULL, &h, &err) == 0, "%s", err.msg);
  double lmax = 0.0;
  for (size_t k = 0; k <= h.i_top; k++)
    lmax = fmax(lmax, l[k]);
  v->H = h.H;
  v->p_open = dm_hyst_first_crossing(p, l, h.i_top + 1, 0.01 * lmax);
  v->lift = l[h.i_top];
  double pq[2];
  const double at[2] = {9.0 / 60000, 27.0 / 60000};
  for (int i = 0; i < 2; i++)
    for (size_t k = 1; k <= h.i_top; k++)
      if (q[k] >= at[i]) {
        pq[i] = p[k - 1] +
                (p[k] - p[k - 1]) * (at[i] - q[k - 1]) / (q[k] - q[k - 1]);
        break;
      }
  v->slope = (pq[1] - pq[0]) / 18.0; /* Pa per l/min */
  free(q);
  dm_runsim_free(&r);
}

/* Table 1 of the paper on the bench of models/valve_bench_fe.yaml: one
 * clamp, port and land geometry, mu 0.25 for every valve. Asserted are
 * the paper's numbers this model reaches (docs/hysteresis-study.md lists
 * the others with their measured values). */
static void test_four_valves(void) {
  static const char *const discs[4] = {
      "17.6x0.15*5,17.6x0.20,17.6x0.25", "17.6x0.15,17.6x0.20,17.6x0.25*2",
      "17.6x0.15*2,15.3x0.20*2,14.4x0.20,13.0x0.15,12.0x0.20", "17.6x0.15*8"};
  valve_run v[4], v0;
  printf("the paper's four valves (clamp 4.25 mm, opening radius 6 mm, "
         "preload 0.20 mm, mu 0.25):\n");
  for (int i = 0; i < 4; i++) {
    valve_bench(discs[i], 0.2e-3, &v[i]);
    printf("  Valve %d: opening %.2f bar, H %.3f %%, lift at 30 l/min %.4f "
           "mm, slope %.3f bar per l/min\n",
           i + 1, v[i].p_open * 1e-5, v[i].H, v[i].lift * 1e3,
           v[i].slope * 1e-5);
  }
  valve_bench(discs[0], 0.0, &v0);
  printf("  Valve 1 without preload: H %.3f %%, slope %.3f bar per l/min\n",
         v0.H, v0.slope * 1e-5);
  for (int i = 0; i < 2; i++)
    CHECK(v[i].p_open > 32e5 && v[i].p_open < 37e5,
          "Valve %d opens at %g bar (paper 32-37)", i + 1, v[i].p_open * 1e-5);
  for (int i = 0; i < 4; i++)
    CHECK(i == 1 || v[1].H < v[i].H, "Valve 2 (H %g) not narrower than %d (%g)",
          v[1].H, i + 1, v[i].H);
  CHECK(fabs(v[0].H / 8.3 - 1) < 0.15, "Valve 1 H %g %% (paper 8.3)", v[0].H);
  CHECK(fabs(v0.H / 5.7 - 1) < 0.15, "Valve 1 H %g %% without preload (5.7)",
        v0.H);
  CHECK(fabs(v[0].lift / 0.100e-3 - 1) < 0.10, "Valve 1 lift %g mm (0.100)",
        v[0].lift * 1e3);
  CHECK(fabs(v[1].lift / 0.115e-3 - 1) < 0.10, "Valve 2 lift %g mm (0.115)",
        v[1].lift * 1e3);
}

int main(void) {
  test_convergence();
  test_element_derivatives();
  test_contact_rim();
  test_contact_full();
  test_friction_bound();
  test_bench_work();
  test_four_valves();
  return dm_test_end();
}

/* check_valve_dynamic: spring-loaded check valve / blow-off whose poppet
 * (or plate) moves: mass, spring, damping, a seat and a stop.
 *
 * Local unknowns: y[0] = p_a, y[1] = p_b [Pa], y[2] = x (lift) [m],
 * y[3] = v [m/s]. With dp = p_a - p_b, F_0 = p_crack A_p,
 * d = 2 zeta sqrt(k m), d_c = 2 zeta_contact sqrt(k_contact m), and the
 * C2 ramp R of half-width w (smooth_step.h):
 *   A = A_leak + (A_max - A_leak) S_h(x / x_max)
 *   Q = dm_orifice_flow(A, dp)
 *   F_seat = k_c R(-x - w) - d_c g(-x / 2w) v        (pushes up, x < 0)
 *   F_stop = k_c R(x - x_max - w) + d_c g((x - x_max) / 2w) v
 *                                                    (pushes down, x > x_max)
 * with g = S_1/4 the C2 unit step (0 at the contact, 1 at 2 w into it).
 *   F[0] = Q, F[1] = -Q,
 *   F[2] = x' - v,
 *   F[3] = m v' + d v + k x + F_0 - A_p dp - F_seat + F_stop.
 * In equilibrium between the contacts x / x_max = (dp - p_crack) / dp_open
 * with dp_open = k x_max / A_p: the law of check_valve.
 * See docs/components/check_valve_dynamic.md. */
#include <math.h>

#include "dm_component.h"
#include "flow_law.h"
#include "smooth_step.h"

enum {
  CVD_P_CRACK,
  CVD_K,
  CVD_A_P,
  CVD_X_MAX,
  CVD_M,
  CVD_ZETA,
  CVD_A_MAX,
  CVD_A_LEAK,
  CVD_CD,
  CVD_RHO,
  CVD_MU,
  CVD_RE_CR,
  CVD_H,
  CVD_K_C,
  CVD_ZETA_C,
  CVD_W_C,
  CVD_NPARAMS
};

static const dm_port_def check_valve_dynamic_ports[] = {
    {"a", DM_HYDRAULIC, 0u,
     "inlet: p_a - p_b pushes the poppet open; Q > 0 flows from a to b"},
    {"b", DM_HYDRAULIC, 0u, "outlet"},
};

static const dm_param_def check_valve_dynamic_params[] = {
    DM_REAL_REQ("p_crack", "Pa", 0.0, HUGE_VAL,
                "cracking pressure [Pa], >= 0: spring preload / A_p"),
    DM_REAL_REQ_POS("k", "N/m", "spring rate [N/m], > 0"),
    DM_REAL_REQ_POS("A_p", "m^2",
                    "poppet area on which p_a - p_b acts [m^2], > 0"),
    DM_REAL_REQ_POS("x_max", "m", "lift at the stop (full open) [m], > 0"),
    DM_REAL_POS("m", "kg", 1e-3,
                "moving mass [kg]: poppet or plate plus a third of the "
                "spring"),
    DM_REAL("zeta", "1", 0.7, 0.0, HUGE_VAL,
            "damping ratio of the poppet on its spring [1], >= 0: "
            "d = 2 zeta sqrt(k m) (oil squeeze and drag)"),
    DM_REAL_REQ_POS("A_max", "m^2", "flow area at full lift [m^2], > 0"),
    DM_REAL_POS("A_leak", "m^2", 1e-9,
                "flow area when closed [m^2], > 0 and < A_max; 1e-9 m^2 "
                "is a 36 um hole"),
    {"Cd", "1", 0.7, 0.0, 1.0, "discharge coefficient [1], in (0, 1]",
     DM_PARAM_REAL, DM_PARAM_MIN_OPEN},
    DM_REAL_POS("rho", "kg/m^3", 860.0, "oil density [kg/m^3]"),
    DM_REAL_POS("mu", "Pa*s", 0.017, "dynamic viscosity of the oil [Pa*s]"),
    DM_REAL_POS("Re_cr", "1", 12.0,
                "critical Reynolds number [1] of the laminar-turbulent "
                "transition (hydraulic diameter sqrt(4A/pi))"),
    {"h", "1", 0.02, 0.0, 0.25,
     "rounding of the area-lift law's corners [1], in (0, 0.25], as a "
     "fraction of x_max: the area is exactly A_leak at x <= 0 and A_max at "
     "x >= x_max",
     DM_PARAM_REAL, DM_PARAM_MIN_OPEN},
    DM_REAL_POS("k_contact", "N/m", 1e7,
                "stiffness of the seat and of the stop [N/m], > 0"),
    DM_REAL("zeta_contact", "1", 1.0, 0.0, HUGE_VAL,
            "damping ratio of the contacts [1], >= 0: d_c = 2 zeta_contact "
            "sqrt(k_contact m); 1 lands without bouncing"),
    DM_REAL_POS("w_contact", "m", 1e-6,
                "smoothing half-width of the contact onset [m], > 0 and "
                "<= x_max / 20; the contact force is 0 for 0 <= x <= x_max "
                "exactly and fully linear 2 w_contact into the contact"),
};
_Static_assert(sizeof check_valve_dynamic_params /
                       sizeof check_valve_dynamic_params[0] ==
                   CVD_NPARAMS,
               "check_valve_dynamic parameter table out of step with its "
               "enum");

static const dm_var_def check_valve_dynamic_vars[] = {
    {"x", "m", 1, 1e-3, "lift of the poppet from the seat [m]"},
    {"v", "m/s", 1, 0.1, "velocity of the poppet, dx/dt [m/s]"},
};

static const dm_output_def check_valve_dynamic_outputs[] = {
    {"Q", "m^3/s", "flow from a to b, mass flow / rho_ref"},
    {"dp", "Pa", "pressure drop p_a - p_b"},
    {"lift", "m", "lift x of the poppet"},
    {"opening", "1", "opening fraction of the area, 0 closed to 1 open"},
    {"A", "m^2", "flow area"},
    {"F_contact", "N", "net contact force on the poppet, seat minus stop"},
    DM_FLOW_QV_OUTPUT,
};

typedef struct cvd_contact {
  double F, dF_dx, dF_dv; /* force on the poppet along +x (lift) */
} cvd_contact;

/* Net force of seat and stop on the poppet, along +x: a spring k_c R
 * (C2 ramp, onset exactly at the contact) and a damper d_c gated by the
 * C2 step g, which rises from 0 at the contact to 1 at 2 w into it. */
static cvd_contact cvd_contacts(const double *p, double x, double v) {
  const double kc = p[CVD_K_C], w = p[CVD_W_C], x_max = p[CVD_X_MAX];
  const double dc = 2.0 * p[CVD_ZETA_C] * sqrt(kc * p[CVD_M]);
  double rs1, rt1, gs1, gt1;
  const double rs = dm_smooth_ramp(-x - w, w, &rs1, NULL);
  const double rt = dm_smooth_ramp(x - x_max - w, w, &rt1, NULL);
  const double gs = dm_smooth_unit(-x / (2.0 * w), 0.25, &gs1, NULL);
  const double gt = dm_smooth_unit((x - x_max) / (2.0 * w), 0.25, &gt1, NULL);
  cvd_contact c;
  /* seat: k_c R(-x - w) - d_c g(-x / 2w) v;
   * stop: -(k_c R(x - x_max - w) + d_c g((x - x_max) / 2w) v) */
  c.F = kc * (rs - rt) - dc * (gs + gt) * v;
  c.dF_dx = -kc * (rs1 + rt1) + dc * (gs1 - gt1) * v / (2.0 * w);
  c.dF_dv = -dc * (gs + gt);
  return c;
}

static double cvd_flow(const double *p, double dp, double x, double *s_out,
                       double *A_out, double *dQ_ddp, double *dQ_dx) {
  const double dA_max = p[CVD_A_MAX] - p[CVD_A_LEAK];
  double ds;
  const double s = dm_smooth_unit(x / p[CVD_X_MAX], p[CVD_H], &ds, NULL);
  const double A = p[CVD_A_LEAK] + dA_max * s;
  const dm_orifice_law law = {.Cd = p[CVD_CD],
                              .rho = p[CVD_RHO],
                              .mu = p[CVD_MU],
                              .Re_cr = p[CVD_RE_CR]};
  double gq, gA;
  const double Q = dm_orifice_flow(&law, A, dp, &gq, &gA);
  if (dQ_ddp)
    *dQ_ddp = gq;
  if (dQ_dx)
    *dQ_dx = gA * dA_max * ds / p[CVD_X_MAX];
  if (s_out)
    *s_out = s;
  if (A_out)
    *A_out = A;
  return Q;
}

static double cvd_damping(const double *p) {
  return 2.0 * p[CVD_ZETA] * sqrt(p[CVD_K] * p[CVD_M]);
}

static int check_valve_dynamic_setup(dm_instance *inst, dm_builder *b,
                                     dm_error *err) {
  const double *p = inst->p;
  for (int k = 0; k < CVD_NPARAMS; k++) {
    const int may_be_zero =
        k == CVD_P_CRACK || k == CVD_ZETA || k == CVD_ZETA_C;
    if (!(isfinite(p[k]) && (p[k] > 0.0 || (may_be_zero && p[k] == 0.0))))
      return dm_error_set(
          err, DM_EINPUT, "parameter %s must be finite and %s 0 (got %g)",
          check_valve_dynamic_params[k].name, may_be_zero ? ">=" : ">", p[k]);
  }
  if (p[CVD_CD] > 1.0)
    return dm_error_set(err, DM_EINPUT, "parameter Cd must be <= 1 (got %g)",
                        p[CVD_CD]);
  if (p[CVD_H] > 0.25)
    return dm_error_set(err, DM_EINPUT, "parameter h must be <= 0.25 (got %g)",
                        p[CVD_H]);
  if (!(p[CVD_A_LEAK] < p[CVD_A_MAX]))
    return dm_error_set(err, DM_EINPUT,
                        "leak area A_leak = %g m^2 must be smaller than the "
                        "open area A_max = %g m^2",
                        p[CVD_A_LEAK], p[CVD_A_MAX]);
  if (!(20.0 * p[CVD_W_C] <= p[CVD_X_MAX]))
    return dm_error_set(err, DM_EINPUT,
                        "contact smoothing w_contact = %g m must be <= "
                        "x_max / 20 = %g m",
                        p[CVD_W_C], p[CVD_X_MAX] / 20.0);
  static const int pattern[][2] = {{0, 0}, {0, 1}, {0, 2}, {1, 0},
                                   {1, 1}, {1, 2}, {2, 2}, {2, 3},
                                   {3, 0}, {3, 1}, {3, 2}, {3, 3}};
  return dm_builder_depends_list(b, pattern, sizeof pattern / sizeof pattern[0],
                                 err);
}

/* Net static force on the poppet at lift x, v = 0: decreasing in x. */
static double cvd_static_force(const double *p, double dp, double x) {
  return p[CVD_A_P] * (dp - p[CVD_P_CRACK]) - p[CVD_K] * x +
         cvd_contacts(p, x, 0.0).F;
}

/* The poppet starts at rest in its static equilibrium under the pressure
 * drop the nodes hold at this point (bisection: the force is monotone). */
static int check_valve_dynamic_init(dm_instance *inst, double t0, double *y,
                                    double *yp, dm_error *err) {
  (void)t0;
  const double *p = inst->p;
  double dp = y[0] - y[1];
  if (!isfinite(dp))
    dp = 0.0;
  double lo = -p[CVD_X_MAX], hi = 2.0 * p[CVD_X_MAX];
  for (int i = 0; i < 200 && cvd_static_force(p, dp, lo) < 0.0; i++)
    lo *= 2.0;
  for (int i = 0; i < 200 && cvd_static_force(p, dp, hi) > 0.0; i++)
    hi *= 2.0;
  if (!(cvd_static_force(p, dp, lo) >= 0.0 &&
        cvd_static_force(p, dp, hi) <= 0.0))
    return dm_error_set(err, DM_EINPUT,
                        "no static equilibrium of the poppet at dp = %g Pa",
                        dp);
  for (int i = 0; i < 200 && hi - lo > 1e-15 * p[CVD_X_MAX]; i++) {
    const double mid = 0.5 * (lo + hi);
    if (cvd_static_force(p, dp, mid) > 0.0)
      lo = mid;
    else
      hi = mid;
  }
  y[2] = 0.5 * (lo + hi);
  y[3] = 0.0;
  yp[2] = 0.0;
  yp[3] = 0.0;
  return DM_OK;
}

static int check_valve_dynamic_residual(dm_instance *inst, const dm_eval *ev,
                                        double *F) {
  const double *p = inst->p;
  const double dp = ev->y[0] - ev->y[1], x = ev->y[2], v = ev->y[3];
  const double Q = cvd_flow(p, dp, x, NULL, NULL, NULL, NULL);
  const cvd_contact c = cvd_contacts(p, x, v);
  F[0] = Q;
  F[1] = -Q;
  F[2] = ev->yp[2] - v;
  F[3] = p[CVD_M] * ev->yp[3] + cvd_damping(p) * v + p[CVD_K] * x -
         p[CVD_A_P] * (dp - p[CVD_P_CRACK]) - c.F;
  return isfinite(Q) && isfinite(F[3]) ? 0 : 1;
}

static int check_valve_dynamic_jacobian(dm_instance *inst, const dm_eval *ev,
                                        double cj, double *J) {
  const double *p = inst->p;
  const double dp = ev->y[0] - ev->y[1], x = ev->y[2], v = ev->y[3];
  double gq, gx;
  cvd_flow(p, dp, x, NULL, NULL, &gq, &gx);
  const cvd_contact c = cvd_contacts(p, x, v);
  J[0 * 4 + 0] = gq;
  J[0 * 4 + 1] = -gq;
  J[0 * 4 + 2] = gx;
  J[1 * 4 + 0] = -gq;
  J[1 * 4 + 1] = gq;
  J[1 * 4 + 2] = -gx;
  J[2 * 4 + 2] = cj;
  J[2 * 4 + 3] = -1.0;
  J[3 * 4 + 0] = -p[CVD_A_P];
  J[3 * 4 + 1] = p[CVD_A_P];
  J[3 * 4 + 2] = p[CVD_K] - c.dF_dx;
  J[3 * 4 + 3] = cvd_damping(p) - c.dF_dv + cj * p[CVD_M];
  return isfinite(gq) && isfinite(gx) && isfinite(J[14]) && isfinite(J[15]) ? 0
                                                                            : 1;
}

static int check_valve_dynamic_output(dm_instance *inst, const dm_eval *ev,
                                      double *out) {
  const double *p = inst->p;
  const double dp = ev->y[0] - ev->y[1], x = ev->y[2];
  out[0] = cvd_flow(p, dp, x, &out[3], &out[4], NULL, NULL);
  out[1] = dp;
  out[2] = x;
  out[5] = cvd_contacts(p, x, ev->y[3]).F;
  out[6] = dm_flow_volume(out[0], ev->y[0], ev->y[1]);
  return 0;
}

const dm_component_type dm_type_check_valve_dynamic = {
    .abi_version = DM_ABI_VERSION,
    .name = "check_valve_dynamic",
    .doc = "Spring-loaded check valve or blow-off with a moving poppet: "
           "mass m on a spring of rate k preloaded to open at p_crack, "
           "pushed by (p_a - p_b) A_p, damped (ratio zeta), resting on a "
           "seat at x = 0 and a stop at x = x_max (smooth stiff contacts). "
           "The flow area grows with the lift from A_leak to A_max; "
           "turbulent orifice flow with a laminar region. In equilibrium "
           "it is the check_valve law with dp_open = k x_max / A_p.",
    .ports = check_valve_dynamic_ports,
    .n_ports =
        sizeof check_valve_dynamic_ports / sizeof check_valve_dynamic_ports[0],
    .params = check_valve_dynamic_params,
    .n_params = CVD_NPARAMS,
    .vars = check_valve_dynamic_vars,
    .n_vars =
        sizeof check_valve_dynamic_vars / sizeof check_valve_dynamic_vars[0],
    .outputs = check_valve_dynamic_outputs,
    .n_outputs = sizeof check_valve_dynamic_outputs /
                 sizeof check_valve_dynamic_outputs[0],
    .instance_size = 0,
    .setup = check_valve_dynamic_setup,
    .init = check_valve_dynamic_init,
    .residual = check_valve_dynamic_residual,
    .jacobian = check_valve_dynamic_jacobian,
    .output = check_valve_dynamic_output,
};

/* check_valve: spring-loaded check valve / blow-off, quasi-static opening.
 *
 * Local unknowns: y[0] = p_a, y[1] = p_b [Pa]. With dp = p_a - p_b,
 *   z = (dp - p_crack) / dp_open          0 at cracking, 1 at full open
 *   s = S_h(z)                            opening fraction, C2 clamp of z
 *                                         to [0, 1] (smooth_step.h)
 *   A = A_leak + (A_max - A_leak) s
 *   Q = dm_orifice_flow(A, dp)            (flow_law.h)
 *   F[0] = Q, F[1] = -Q;
 *   dQ/ddp = dQ/ddp|_A + dQ/dA (A_max - A_leak) S_h'(z) / dp_open.
 * The lift of a poppet of area A_p on a spring of rate k and preload F_0
 * in equilibrium gives exactly this with p_crack = F_0 / A_p and
 * dp_open = k x_max / A_p (see check_valve_dynamic for the poppet's
 * dynamics). check_valve_thermal (also here): the same with a port heat,
 * y[2] = T [K]; mu is the viscosity at T_ref and follows T
 * (thermal_visc.h), and F[2] = -dp Q hands the dissipated power to the
 * thermal node. See docs/components/check_valve.md and
 * docs/components/check_valve_thermal.md. */
#include <math.h>

#include "dm_component.h"
#include "flow_law.h"
#include "smooth_step.h"
#include "thermal_visc.h"

enum {
  CHECK_VALVE_P_CRACK,
  CHECK_VALVE_DP_OPEN,
  CHECK_VALVE_A_MAX,
  CHECK_VALVE_A_LEAK,
  CHECK_VALVE_CD,
  CHECK_VALVE_RHO,
  CHECK_VALVE_MU,
  CHECK_VALVE_RE_CR,
  CHECK_VALVE_H,
  CHECK_VALVE_NPARAMS
};

static const dm_port_def check_valve_ports[] = {
    {"a", DM_HYDRAULIC, 0u,
     "inlet: the valve opens when p_a - p_b exceeds p_crack; Q > 0 flows "
     "from a to b"},
    {"b", DM_HYDRAULIC, 0u, "outlet"},
};

/* The table of both types (check_valve_thermal appends its own). */
#define CHECK_VALVE_PARAMS                                                     \
  DM_REAL_REQ("p_crack", "Pa", 0.0, HUGE_VAL,                                  \
              "cracking pressure [Pa], >= 0: the pressure drop p_a - p_b "     \
              "at which the valve starts to open (spring preload / "           \
              "poppet area)"),                                                 \
      DM_REAL_REQ_POS("dp_open", "Pa",                                         \
                      "pressure rise from cracking to full open [Pa], > 0 "    \
                      "(spring rate x full lift / poppet area)"),              \
      DM_REAL_REQ_POS("A_max", "m^2", "flow area when fully open [m^2], > 0"), \
      DM_REAL_POS("A_leak", "m^2", 1e-9,                                       \
                  "flow area when closed [m^2], > 0 and < A_max: seat "        \
                  "leakage in both directions; 1e-9 m^2 is a 36 um hole"),     \
      {"Cd",          "1",                                                     \
       0.7,           0.0,                                                     \
       1.0,           "discharge coefficient [1], in (0, 1]",                  \
       DM_PARAM_REAL, DM_PARAM_MIN_OPEN},                                      \
      DM_REAL_POS("rho", "kg/m^3", 860.0, "oil density [kg/m^3]"),             \
      DM_REAL_POS(                                                             \
          "mu", "Pa*s", 0.017,                                                 \
          "dynamic viscosity of the oil [Pa*s] (check_valve_thermal: at "      \
          "T_ref)"),                                                           \
      DM_REAL_POS("Re_cr", "1", 12.0,                                          \
                  "critical Reynolds number [1] of the laminar-turbulent "     \
                  "transition (hydraulic diameter sqrt(4A/pi))"),              \
  {                                                                            \
    "h", "1", 0.02, 0.0, 0.25,                                                 \
        "rounding of the opening law's two corners [1], in (0, 0.25], as a "   \
        "fraction of dp_open: the opening is exactly 0 below p_crack and "     \
        "exactly 1 above p_crack + dp_open, rounded over the first and last "  \
        "2 h dp_open",                                                         \
        DM_PARAM_REAL, DM_PARAM_MIN_OPEN                                       \
  }

static const dm_param_def check_valve_params[] = {CHECK_VALVE_PARAMS};
_Static_assert(sizeof check_valve_params / sizeof check_valve_params[0] ==
                   CHECK_VALVE_NPARAMS,
               "check_valve parameter table out of step with its enum");

#define CHECK_VALVE_OUTPUTS                                                    \
  {"Q", "m^3/s", "flow from a to b, mass flow / rho_ref"},                     \
      {"dp", "Pa", "pressure drop p_a - p_b"},                                 \
      {"opening", "1", "opening fraction, 0 closed to 1 fully open"}, {        \
    "A", "m^2", "flow area A_leak + (A_max - A_leak) opening"                  \
  }

static const dm_output_def check_valve_outputs[] = {CHECK_VALVE_OUTPUTS,
                                                    DM_FLOW_QV_OUTPUT};

/* Opening s(dp), area, flow and the total dQ/ddp at viscosity mu;
 * optional dQ/dmu. */
static double check_valve_law(const double *p, double mu, double dp,
                              double *s_out, double *A_out, double *dQ,
                              double *dQ_dmu) {
  const double dA_max = p[CHECK_VALVE_A_MAX] - p[CHECK_VALVE_A_LEAK];
  double ds;
  const double z = (dp - p[CHECK_VALVE_P_CRACK]) / p[CHECK_VALVE_DP_OPEN];
  const double s = dm_smooth_unit(z, p[CHECK_VALVE_H], &ds, NULL);
  const double A = p[CHECK_VALVE_A_LEAK] + dA_max * s;
  const dm_orifice_law law = {.Cd = p[CHECK_VALVE_CD],
                              .rho = p[CHECK_VALVE_RHO],
                              .mu = mu,
                              .Re_cr = p[CHECK_VALVE_RE_CR]};
  double gq, gA;
  const double Q = dm_orifice_flow_mu(&law, A, dp, &gq, &gA, dQ_dmu);
  if (dQ)
    *dQ = gq + gA * dA_max * ds / p[CHECK_VALVE_DP_OPEN];
  if (s_out)
    *s_out = s;
  if (A_out)
    *A_out = A;
  return Q;
}

static int check_valve_setup(dm_instance *inst, dm_builder *b, dm_error *err) {
  const double *p = inst->p;
  for (int k = 0; k < CHECK_VALVE_NPARAMS; k++) {
    const int may_be_zero = k == CHECK_VALVE_P_CRACK;
    if (!(isfinite(p[k]) && (p[k] > 0.0 || (may_be_zero && p[k] == 0.0))))
      return dm_error_set(
          err, DM_EINPUT, "parameter %s must be finite and %s 0 (got %g)",
          check_valve_params[k].name, may_be_zero ? ">=" : ">", p[k]);
  }
  if (p[CHECK_VALVE_CD] > 1.0)
    return dm_error_set(err, DM_EINPUT, "parameter Cd must be <= 1 (got %g)",
                        p[CHECK_VALVE_CD]);
  if (p[CHECK_VALVE_H] > 0.25)
    return dm_error_set(err, DM_EINPUT, "parameter h must be <= 0.25 (got %g)",
                        p[CHECK_VALVE_H]);
  if (!(p[CHECK_VALVE_A_LEAK] < p[CHECK_VALVE_A_MAX]))
    return dm_error_set(err, DM_EINPUT,
                        "leak area A_leak = %g m^2 must be smaller than the "
                        "open area A_max = %g m^2",
                        p[CHECK_VALVE_A_LEAK], p[CHECK_VALVE_A_MAX]);
  /* dense: 2x2, or 3x3 with the heat port */
  return dm_builder_depends_dense(b, err);
}

static int check_valve_residual(dm_instance *inst, const dm_eval *ev,
                                double *F) {
  const double Q = check_valve_law(inst->p, inst->p[CHECK_VALVE_MU],
                                   ev->y[0] - ev->y[1], NULL, NULL, NULL, NULL);
  F[0] = Q;
  F[1] = -Q;
  return isfinite(Q) ? 0 : 1;
}

static int check_valve_jacobian(dm_instance *inst, const dm_eval *ev, double cj,
                                double *J) {
  double g;
  (void)cj;
  check_valve_law(inst->p, inst->p[CHECK_VALVE_MU], ev->y[0] - ev->y[1], NULL,
                  NULL, &g, NULL);
  J[0] = g;  /* dF0/dp_a */
  J[1] = -g; /* dF0/dp_b */
  J[2] = -g; /* dF1/dp_a */
  J[3] = g;  /* dF1/dp_b */
  return isfinite(g) ? 0 : 1;
}

static int check_valve_output(dm_instance *inst, const dm_eval *ev,
                              double *out) {
  const double dp = ev->y[0] - ev->y[1];
  out[0] = check_valve_law(inst->p, inst->p[CHECK_VALVE_MU], dp, &out[2],
                           &out[3], NULL, NULL);
  out[1] = dp;
  out[4] = dm_flow_volume(out[0], ev->y[0], ev->y[1]);
  return 0;
}

#define CHECK_VALVE_DOC                                                        \
  "Spring-loaded check valve or blow-off with a quasi-static "                 \
  "opening: closed (leak area A_leak only, in both directions) "               \
  "below the cracking pressure p_crack, opening linearly with the "            \
  "pressure drop p_a - p_b to the full area A_max at p_crack + "               \
  "dp_open, corners rounded smoothly; turbulent orifice flow with "            \
  "a laminar region. Use as intake/replenishing valve (a = "                   \
  "reservoir side) or as blow-off (a = high-pressure side)."

const dm_component_type dm_type_check_valve = {
    .abi_version = DM_ABI_VERSION,
    .name = "check_valve",
    .doc = CHECK_VALVE_DOC,
    .ports = check_valve_ports,
    .n_ports = sizeof check_valve_ports / sizeof check_valve_ports[0],
    .params = check_valve_params,
    .n_params = CHECK_VALVE_NPARAMS,
    .vars = NULL,
    .n_vars = 0,
    .outputs = check_valve_outputs,
    .n_outputs = sizeof check_valve_outputs / sizeof check_valve_outputs[0],
    .instance_size = 0,
    .setup = check_valve_setup,
    .init = NULL,
    .residual = check_valve_residual,
    .jacobian = check_valve_jacobian,
    .output = check_valve_output,
};

/* ---- check_valve_thermal: the same with a heat port -------------------- */

static const dm_port_def check_valve_thermal_ports[] = {
    {"a", DM_HYDRAULIC, 0u,
     "inlet: the valve opens when p_a - p_b exceeds p_crack; Q > 0 flows "
     "from a to b"},
    {"b", DM_HYDRAULIC, 0u, "outlet"},
    DM_THERMAL_HEAT_PORT,
};

static const dm_param_def check_valve_thermal_params[] = {
    CHECK_VALVE_PARAMS, DM_THERMAL_VISC_PARAMS};
_Static_assert(sizeof check_valve_thermal_params /
                       sizeof check_valve_thermal_params[0] ==
                   CHECK_VALVE_NPARAMS + DM_TV_NPARAMS,
               "check_valve_thermal parameter table out of step with its "
               "enum");

static const dm_output_def check_valve_thermal_outputs[] = {
    CHECK_VALVE_OUTPUTS, DM_THERMAL_VISC_OUTPUTS, DM_FLOW_QV_OUTPUT};

static int check_valve_thermal_setup(dm_instance *inst, dm_builder *b,
                                     dm_error *err) {
  const int rc = dm_thermal_visc_check(inst->p + CHECK_VALVE_NPARAMS, err);
  return rc ? rc : check_valve_setup(inst, b, err);
}

/* Q, dQ/ddp and dQ/dT at the port temperature; the viscosity in *mu. */
static double check_valve_thermal_law(const double *p, const dm_eval *ev,
                                      double *g, double *h, double *mu,
                                      double *s_out, double *A_out) {
  double dmu, dQ_dmu;
  *mu = dm_thermal_visc_mu(p + CHECK_VALVE_NPARAMS, p[CHECK_VALVE_MU], ev->y[2],
                           &dmu);
  const double Q =
      check_valve_law(p, *mu, ev->y[0] - ev->y[1], s_out, A_out, g, &dQ_dmu);
  *h = dQ_dmu * dmu;
  return Q;
}

static int check_valve_thermal_residual(dm_instance *inst, const dm_eval *ev,
                                        double *F) {
  double g, h, mu;
  const double Q =
      check_valve_thermal_law(inst->p, ev, &g, &h, &mu, NULL, NULL);
  dm_thermal_2port_residual(ev->y[0] - ev->y[1], Q, F);
  return isfinite(mu) && isfinite(F[2]) ? 0 : 1;
}

static int check_valve_thermal_jacobian(dm_instance *inst, const dm_eval *ev,
                                        double cj, double *J) {
  double g, h, mu;
  (void)cj;
  const double Q =
      check_valve_thermal_law(inst->p, ev, &g, &h, &mu, NULL, NULL);
  dm_thermal_2port_jacobian(ev->y[0] - ev->y[1], Q, g, h, J);
  return isfinite(mu) && isfinite(J[6]) && isfinite(J[8]) ? 0 : 1;
}

static int check_valve_thermal_output(dm_instance *inst, const dm_eval *ev,
                                      double *out) {
  double g, h, mu;
  const double dp = ev->y[0] - ev->y[1];
  out[0] = check_valve_thermal_law(inst->p, ev, &g, &h, &mu, &out[2], &out[3]);
  out[1] = dp;
  out[4] = ev->y[2];
  out[5] = mu;
  out[6] = dp * out[0];
  out[7] = dm_flow_volume(out[0], ev->y[0], ev->y[1]);
  return 0;
}

const dm_component_type dm_type_check_valve_thermal = {
    .abi_version = DM_ABI_VERSION,
    .name = "check_valve_thermal",
    .doc = "check_valve with a heat port: the viscosity follows the oil "
           "temperature at heat (Vogel law, mu at T_ref), and the "
           "dissipated power dp Q flows into the heat port's "
           "node. " CHECK_VALVE_DOC,
    .ports = check_valve_thermal_ports,
    .n_ports =
        sizeof check_valve_thermal_ports / sizeof check_valve_thermal_ports[0],
    .params = check_valve_thermal_params,
    .n_params = sizeof check_valve_thermal_params /
                sizeof check_valve_thermal_params[0],
    .vars = NULL,
    .n_vars = 0,
    .outputs = check_valve_thermal_outputs,
    .n_outputs = sizeof check_valve_thermal_outputs /
                 sizeof check_valve_thermal_outputs[0],
    .instance_size = 0,
    .setup = check_valve_thermal_setup,
    .init = NULL,
    .residual = check_valve_thermal_residual,
    .jacobian = check_valve_thermal_jacobian,
    .output = check_valve_thermal_output,
};

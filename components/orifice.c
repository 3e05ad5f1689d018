/* orifice: sharp-edged orifice with a laminar region around dp = 0.
 *
 * Local unknowns: y[0] = p_a, y[1] = p_b [Pa]. With dp = p_a - p_b,
 *   Q = c dp / (dp^2 + dp_cr^2)^(1/4),   c = Cd A sqrt(2/rho),
 *   dp_cr = rho/2 (v_cr/Cd)^2,  v_cr = Re_cr mu / (rho D_h),
 *   D_h = sqrt(4 A / pi);
 *   F[0] = Q (into the orifice at a), F[1] = -Q.
 * orifice_thermal (also here): the same with a port heat, y[2] = T [K];
 * mu is the viscosity at T_ref and follows T (thermal_visc.h), and
 * F[2] = -dp Q hands the dissipated power to the thermal node.
 * See docs/components/orifice.md and docs/components/orifice_thermal.md. */
#include <math.h>

#include "dm_component.h"
#include "flow_law.h"
#include "thermal_visc.h"

enum {
  ORIFICE_CD,
  ORIFICE_A,
  ORIFICE_RHO,
  ORIFICE_MU,
  ORIFICE_RE_CR,
  ORIFICE_NPARAMS
};

static const dm_port_def orifice_ports[] = {
    {"a", DM_HYDRAULIC, 0u, "upstream side: Q > 0 flows from a to b"},
    {"b", DM_HYDRAULIC, 0u, "downstream side"},
};

/* The table of both types (orifice_thermal appends its own). (0, 1]: no
 * macro has an open minimum with a finite maximum. */
#define ORIFICE_PARAMS                                                         \
  {"Cd",                                                                       \
   "1",                                                                        \
   0.7,                                                                        \
   0.0,                                                                        \
   1.0,                                                                        \
   "discharge coefficient [1], in (0, 1]; 0.6-0.7 for a sharp edge",           \
   DM_PARAM_REAL,                                                              \
   DM_PARAM_MIN_OPEN},                                                         \
      {"A",           "m^2",                                                   \
       0.0,           0.0,                                                     \
       HUGE_VAL,      "flow area of the orifice [m^2], > 0",                   \
       DM_PARAM_REAL, DM_PARAM_REQUIRED | DM_PARAM_MIN_OPEN},                  \
      DM_REAL_POS("rho", "kg/m^3", 860.0, "oil density [kg/m^3]"),             \
      DM_REAL_POS("mu", "Pa*s", 0.017,                                         \
                  "dynamic viscosity of the oil [Pa*s] (orifice_thermal: at "  \
                  "T_ref)"),                                                   \
      DM_REAL_POS("Re_cr", "1", 12.0,                                          \
                  "critical Reynolds number [1] of the laminar-turbulent "     \
                  "transition, based on the hydraulic diameter sqrt(4A/pi)")

static const dm_param_def orifice_params[] = {ORIFICE_PARAMS};
_Static_assert(sizeof orifice_params / sizeof orifice_params[0] ==
                   ORIFICE_NPARAMS,
               "orifice parameter table out of step with its enum");

static const dm_output_def orifice_outputs[] = {
    {"Q", "m^3/s", "flow from a to b, mass flow / rho_ref"},
    {"dp", "Pa", "pressure drop p_a - p_b"},
    DM_FLOW_QV_OUTPUT,
};

static dm_orifice_law orifice_params_law(const double *p, double mu) {
  return (dm_orifice_law){.Cd = p[ORIFICE_CD],
                          .rho = p[ORIFICE_RHO],
                          .mu = mu,
                          .Re_cr = p[ORIFICE_RE_CR]};
}

/* Q(dp) at viscosity mu, optional dQ/ddp and dQ/dmu (see flow_law.h).
 * Computed from the parameters on every call (a few flops), so a changed
 * parameter never goes stale. */
static double orifice_law(const double *p, double mu, double dp, double *dQ,
                          double *dQ_dmu) {
  const dm_orifice_law law = orifice_params_law(p, mu);
  return dm_orifice_flow_mu(&law, p[ORIFICE_A], dp, dQ, NULL, dQ_dmu);
}

static int orifice_setup(dm_instance *inst, dm_builder *b, dm_error *err) {
  const double *p = inst->p;
  for (int k = 0; k < ORIFICE_NPARAMS; k++)
    if (!(isfinite(p[k]) && p[k] > 0.0))
      return dm_error_set(err, DM_EINPUT,
                          "parameter %s must be finite and > 0 (got %g)",
                          orifice_params[k].name, p[k]);
  if (p[ORIFICE_CD] > 1.0)
    return dm_error_set(err, DM_EINPUT, "parameter Cd must be <= 1 (got %g)",
                        p[ORIFICE_CD]);
  double c, dp_cr;
  const dm_orifice_law law = orifice_params_law(p, p[ORIFICE_MU]);
  dm_orifice_coef(&law, p[ORIFICE_A], &c, &dp_cr);
  if (!(isfinite(c) && c > 0.0 && isfinite(dp_cr) && dp_cr > 0.0))
    return dm_error_set(err, DM_EINPUT,
                        "parameters give no usable law: flow coefficient "
                        "%g, transition pressure dp_cr %g Pa",
                        c, dp_cr);
  /* dense: 2x2, or 3x3 with the heat port */
  return dm_builder_depends_dense(b, err);
}

static int orifice_residual(dm_instance *inst, const dm_eval *ev, double *F) {
  const double Q = orifice_law(inst->p, inst->p[ORIFICE_MU],
                               ev->y[0] - ev->y[1], NULL, NULL);
  F[0] = Q;
  F[1] = -Q;
  return isfinite(Q) ? 0 : 1;
}

static int orifice_jacobian(dm_instance *inst, const dm_eval *ev, double cj,
                            double *J) {
  double g;
  (void)cj;
  orifice_law(inst->p, inst->p[ORIFICE_MU], ev->y[0] - ev->y[1], &g, NULL);
  J[0] = g;  /* dF0/dp_a */
  J[1] = -g; /* dF0/dp_b */
  J[2] = -g; /* dF1/dp_a */
  J[3] = g;  /* dF1/dp_b */
  return isfinite(g) ? 0 : 1;
}

static int orifice_output(dm_instance *inst, const dm_eval *ev, double *out) {
  const double dp = ev->y[0] - ev->y[1];
  out[0] = orifice_law(inst->p, inst->p[ORIFICE_MU], dp, NULL, NULL);
  out[1] = dp;
  out[2] = dm_flow_volume(out[0], ev->y[0], ev->y[1]);
  return 0;
}

#define ORIFICE_DOC                                                            \
  "Sharp-edged orifice of area A and discharge coefficient Cd: "               \
  "turbulent flow Q = Cd A sqrt(2|dp|/rho) sign(dp) for |dp| well "            \
  "above the transition pressure dp_cr (set by the critical "                  \
  "Reynolds number Re_cr), smoothly laminar (Q proportional to dp, "           \
  "finite slope) below it. Q > 0 flows from a to b."

const dm_component_type dm_type_orifice = {
    .abi_version = DM_ABI_VERSION,
    .name = "orifice",
    .doc = ORIFICE_DOC,
    .ports = orifice_ports,
    .n_ports = sizeof orifice_ports / sizeof orifice_ports[0],
    .params = orifice_params,
    .n_params = ORIFICE_NPARAMS,
    .vars = NULL,
    .n_vars = 0,
    .outputs = orifice_outputs,
    .n_outputs = sizeof orifice_outputs / sizeof orifice_outputs[0],
    .instance_size = 0,
    .setup = orifice_setup,
    .init = NULL,
    .residual = orifice_residual,
    .jacobian = orifice_jacobian,
    .output = orifice_output,
};

/* ---- orifice_thermal: the same with a heat port ------------------------ */

static const dm_port_def orifice_thermal_ports[] = {
    {"a", DM_HYDRAULIC, 0u, "upstream side: Q > 0 flows from a to b"},
    {"b", DM_HYDRAULIC, 0u, "downstream side"},
    DM_THERMAL_HEAT_PORT,
};

static const dm_param_def orifice_thermal_params[] = {ORIFICE_PARAMS,
                                                      DM_THERMAL_VISC_PARAMS};
_Static_assert(sizeof orifice_thermal_params /
                       sizeof orifice_thermal_params[0] ==
                   ORIFICE_NPARAMS + DM_TV_NPARAMS,
               "orifice_thermal parameter table out of step with its enum");

static const dm_output_def orifice_thermal_outputs[] = {
    {"Q", "m^3/s", "flow from a to b, mass flow / rho_ref"},
    {"dp", "Pa", "pressure drop p_a - p_b"},
    DM_THERMAL_VISC_OUTPUTS,
    DM_FLOW_QV_OUTPUT,
};

static int orifice_thermal_setup(dm_instance *inst, dm_builder *b,
                                 dm_error *err) {
  const int rc = dm_thermal_visc_check(inst->p + ORIFICE_NPARAMS, err);
  return rc ? rc : orifice_setup(inst, b, err);
}

/* Q, dQ/ddp and dQ/dT at the port temperature; the viscosity in *mu. */
static double orifice_thermal_law(const double *p, const dm_eval *ev, double *g,
                                  double *h, double *mu) {
  double dmu, dQ_dmu;
  *mu = dm_thermal_visc_mu(p + ORIFICE_NPARAMS, p[ORIFICE_MU], ev->y[2], &dmu);
  const double Q = orifice_law(p, *mu, ev->y[0] - ev->y[1], g, &dQ_dmu);
  *h = dQ_dmu * dmu;
  return Q;
}

static int orifice_thermal_residual(dm_instance *inst, const dm_eval *ev,
                                    double *F) {
  double g, h, mu;
  const double Q = orifice_thermal_law(inst->p, ev, &g, &h, &mu);
  dm_thermal_2port_residual(ev->y[0] - ev->y[1], Q, F);
  return isfinite(mu) && isfinite(F[2]) ? 0 : 1;
}

static int orifice_thermal_jacobian(dm_instance *inst, const dm_eval *ev,
                                    double cj, double *J) {
  double g, h, mu;
  (void)cj;
  const double Q = orifice_thermal_law(inst->p, ev, &g, &h, &mu);
  dm_thermal_2port_jacobian(ev->y[0] - ev->y[1], Q, g, h, J);
  return isfinite(mu) && isfinite(J[6]) && isfinite(J[8]) ? 0 : 1;
}

static int orifice_thermal_output(dm_instance *inst, const dm_eval *ev,
                                  double *out) {
  double g, h, mu;
  const double dp = ev->y[0] - ev->y[1];
  const double Q = orifice_thermal_law(inst->p, ev, &g, &h, &mu);
  out[0] = Q;
  out[1] = dp;
  out[2] = ev->y[2];
  out[3] = mu;
  out[4] = dp * Q;
  out[5] = dm_flow_volume(Q, ev->y[0], ev->y[1]);
  return 0;
}

const dm_component_type dm_type_orifice_thermal = {
    .abi_version = DM_ABI_VERSION,
    .name = "orifice_thermal",
    .doc =
        "orifice with a heat port: the viscosity follows the oil "
        "temperature at heat (Vogel law, mu at T_ref), and the "
        "dissipated power dp Q flows into the heat port's node. " ORIFICE_DOC,
    .ports = orifice_thermal_ports,
    .n_ports = sizeof orifice_thermal_ports / sizeof orifice_thermal_ports[0],
    .params = orifice_thermal_params,
    .n_params =
        sizeof orifice_thermal_params / sizeof orifice_thermal_params[0],
    .vars = NULL,
    .n_vars = 0,
    .outputs = orifice_thermal_outputs,
    .n_outputs =
        sizeof orifice_thermal_outputs / sizeof orifice_thermal_outputs[0],
    .instance_size = 0,
    .setup = orifice_thermal_setup,
    .init = NULL,
    .residual = orifice_thermal_residual,
    .jacobian = orifice_thermal_jacobian,
    .output = orifice_thermal_output,
};

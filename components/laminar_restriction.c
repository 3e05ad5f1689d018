/* laminar_restriction: Hagen-Poiseuille flow in a round tube.
 *
 * Local unknowns: y[0] = p_a, y[1] = p_b [Pa].
 *   Q = G (p_a - p_b),  G = pi d^4 / (128 mu L);
 *   F[0] = Q (into the tube at a), F[1] = -Q.
 * laminar_restriction_thermal (also here): the same with a port heat,
 * y[2] = T [K]; mu is the viscosity at T_ref and follows T
 * (thermal_visc.h), and F[2] = -dp Q = -G dp^2 hands the dissipated power
 * to the thermal node. See docs/components/laminar_restriction.md and
 * docs/components/laminar_restriction_thermal.md. */
#include <math.h>

#include "dm_component.h"
#include "flow_law.h"
#include "thermal_visc.h"

enum { LAMINAR_D, LAMINAR_L, LAMINAR_MU, LAMINAR_NPARAMS };

static const double laminar_restriction_pi = 3.14159265358979323846;

static const dm_port_def laminar_restriction_ports[] = {
    {"a", DM_HYDRAULIC, 0u, "one end: Q > 0 flows from a to b"},
    {"b", DM_HYDRAULIC, 0u, "the other end"},
};

/* The table of both types (laminar_restriction_thermal appends its own). */
#define LAMINAR_PARAMS                                                         \
  {"d",           "m",                                                         \
   0.0,           0.0,                                                         \
   HUGE_VAL,      "inner diameter of the tube [m], > 0",                       \
   DM_PARAM_REAL, DM_PARAM_REQUIRED | DM_PARAM_MIN_OPEN},                      \
      {"L",           "m",                                                     \
       0.0,           0.0,                                                     \
       HUGE_VAL,      "length of the tube [m], > 0",                           \
       DM_PARAM_REAL, DM_PARAM_REQUIRED | DM_PARAM_MIN_OPEN},                  \
      DM_REAL_POS("mu", "Pa*s", 0.017,                                         \
                  "dynamic viscosity of the oil [Pa*s] "                       \
                  "(laminar_restriction_thermal: at T_ref)")

static const dm_param_def laminar_restriction_params[] = {LAMINAR_PARAMS};
_Static_assert(sizeof laminar_restriction_params /
                       sizeof laminar_restriction_params[0] ==
                   LAMINAR_NPARAMS,
               "laminar_restriction parameter table out of step with its "
               "enum");

static const dm_output_def laminar_restriction_outputs[] = {
    {"Q", "m^3/s", "flow from a to b, mass flow / rho_ref"},
    {"dp", "Pa", "pressure drop p_a - p_b"},
    {"G", "m^3/s/Pa", "hydraulic conductance pi d^4 / (128 mu L)"},
    DM_FLOW_QV_OUTPUT,
};

/* At viscosity mu; computed on every call so that a changed parameter
 * never goes stale. */
static double laminar_restriction_G(const double *p, double mu) {
  const double d = p[LAMINAR_D];
  return laminar_restriction_pi * d * d * d * d / (128.0 * mu * p[LAMINAR_L]);
}

static int laminar_restriction_setup(dm_instance *inst, dm_builder *b,
                                     dm_error *err) {
  const double *p = inst->p;
  for (int k = 0; k < LAMINAR_NPARAMS; k++)
    if (!(isfinite(p[k]) && p[k] > 0.0))
      return dm_error_set(err, DM_EINPUT,
                          "parameter %s must be finite and > 0 (got %g)",
                          laminar_restriction_params[k].name, p[k]);
  const double G = laminar_restriction_G(p, p[LAMINAR_MU]);
  if (!(isfinite(G) && G > 0.0))
    return dm_error_set(err, DM_EINPUT,
                        "parameters give a conductance G = %g m^3/s/Pa "
                        "that is not finite and positive",
                        G);
  /* dense: 2x2, or 3x3 with the heat port */
  return dm_builder_depends_dense(b, err);
}

static int laminar_restriction_residual(dm_instance *inst, const dm_eval *ev,
                                        double *F) {
  const double Q = laminar_restriction_G(inst->p, inst->p[LAMINAR_MU]) *
                   (ev->y[0] - ev->y[1]);
  F[0] = Q;
  F[1] = -Q;
  return isfinite(Q) ? 0 : 1;
}

static int laminar_restriction_jacobian(dm_instance *inst, const dm_eval *ev,
                                        double cj, double *J) {
  const double G = laminar_restriction_G(inst->p, inst->p[LAMINAR_MU]);
  (void)ev;
  (void)cj;
  J[0] = G;
  J[1] = -G;
  J[2] = -G;
  J[3] = G;
  return isfinite(G) ? 0 : 1;
}

static int laminar_restriction_output(dm_instance *inst, const dm_eval *ev,
                                      double *out) {
  const double G = laminar_restriction_G(inst->p, inst->p[LAMINAR_MU]);
  const double dp = ev->y[0] - ev->y[1];
  out[0] = G * dp;
  out[1] = dp;
  out[2] = G;
  out[3] = dm_flow_volume(out[0], ev->y[0], ev->y[1]);
  return 0;
}

#define LAMINAR_DOC                                                            \
  "Round tube of diameter d and length L in fully developed laminar "          \
  "(Hagen-Poiseuille) flow: Q = G (p_a - p_b) with conductance "               \
  "G = pi d^4 / (128 mu L). For bleed passages and leakage paths "             \
  "with L >> d and a Reynolds number well below 2000. Q > 0 flows "            \
  "from a to b."

const dm_component_type dm_type_laminar_restriction = {
    .abi_version = DM_ABI_VERSION,
    .name = "laminar_restriction",
    .doc = LAMINAR_DOC,
    .ports = laminar_restriction_ports,
    .n_ports =
        sizeof laminar_restriction_ports / sizeof laminar_restriction_ports[0],
    .params = laminar_restriction_params,
    .n_params = LAMINAR_NPARAMS,
    .vars = NULL,
    .n_vars = 0,
    .outputs = laminar_restriction_outputs,
    .n_outputs = sizeof laminar_restriction_outputs /
                 sizeof laminar_restriction_outputs[0],
    .instance_size = 0,
    .setup = laminar_restriction_setup,
    .init = NULL,
    .residual = laminar_restriction_residual,
    .jacobian = laminar_restriction_jacobian,
    .output = laminar_restriction_output,
};

/* ---- laminar_restriction_thermal: the same with a heat port ------------ */

static const dm_port_def laminar_restriction_thermal_ports[] = {
    {"a", DM_HYDRAULIC, 0u, "one end: Q > 0 flows from a to b"},
    {"b", DM_HYDRAULIC, 0u, "the other end"},
    DM_THERMAL_HEAT_PORT,
};

static const dm_param_def laminar_restriction_thermal_params[] = {
    LAMINAR_PARAMS, DM_THERMAL_VISC_PARAMS};
_Static_assert(sizeof laminar_restriction_thermal_params /
                       sizeof laminar_restriction_thermal_params[0] ==
                   LAMINAR_NPARAMS + DM_TV_NPARAMS,
               "laminar_restriction_thermal parameter table out of step "
               "with its enum");

static const dm_output_def laminar_restriction_thermal_outputs[] = {
    {"Q", "m^3/s", "flow from a to b, mass flow / rho_ref"},
    {"dp", "Pa", "pressure drop p_a - p_b"},
    {"G", "m^3/s/Pa", "hydraulic conductance pi d^4 / (128 mu(T) L)"},
    DM_THERMAL_VISC_OUTPUTS,
    DM_FLOW_QV_OUTPUT,
};

static int laminar_restriction_thermal_setup(dm_instance *inst, dm_builder *b,
                                             dm_error *err) {
  const int rc = dm_thermal_visc_check(inst->p + LAMINAR_NPARAMS, err);
  return rc ? rc : laminar_restriction_setup(inst, b, err);
}

/* G at the port temperature and dG/dT = -G/mu dmu/dT; mu in *mu. */
static double laminar_restriction_thermal_G(const double *p, double T,
                                            double *dG_dT, double *mu) {
  double dmu;
  *mu = dm_thermal_visc_mu(p + LAMINAR_NPARAMS, p[LAMINAR_MU], T, &dmu);
  const double G = laminar_restriction_G(p, *mu);
  *dG_dT = -G / *mu * dmu;
  return G;
}

static int laminar_restriction_thermal_residual(dm_instance *inst,
                                                const dm_eval *ev, double *F) {
  double dG, mu;
  const double G = laminar_restriction_thermal_G(inst->p, ev->y[2], &dG, &mu);
  const double dp = ev->y[0] - ev->y[1];
  dm_thermal_2port_residual(dp, G * dp, F);
  return isfinite(mu) && isfinite(F[2]) ? 0 : 1;
}

static int laminar_restriction_thermal_jacobian(dm_instance *inst,
                                                const dm_eval *ev, double cj,
                                                double *J) {
  double dG, mu;
  (void)cj;
  const double G = laminar_restriction_thermal_G(inst->p, ev->y[2], &dG, &mu);
  const double dp = ev->y[0] - ev->y[1];
  dm_thermal_2port_jacobian(dp, G * dp, G, dG * dp, J);
  return isfinite(mu) && isfinite(J[6]) && isfinite(J[8]) ? 0 : 1;
}

static int laminar_restriction_thermal_output(dm_instance *inst,
                                              const dm_eval *ev, double *out) {
  double dG, mu;
  const double G = laminar_restriction_thermal_G(inst->p, ev->y[2], &dG, &mu);
  const double dp = ev->y[0] - ev->y[1];
  out[0] = G * dp;
  out[1] = dp;
  out[2] = G;
  out[3] = ev->y[2];
  out[4] = mu;
  out[5] = G * dp * dp;
  out[6] = dm_flow_volume(out[0], ev->y[0], ev->y[1]);
  return 0;
}

const dm_component_type dm_type_laminar_restriction_thermal = {
    .abi_version = DM_ABI_VERSION,
    .name = "laminar_restriction_thermal",
    .doc = "laminar_restriction with a heat port: the viscosity follows the "
           "oil temperature at heat (Vogel law, mu at T_ref), so Q falls as "
           "1/mu(T), and the dissipated power G dp^2 flows into the heat "
           "port's node. " LAMINAR_DOC,
    .ports = laminar_restriction_thermal_ports,
    .n_ports = sizeof laminar_restriction_thermal_ports /
               sizeof laminar_restriction_thermal_ports[0],
    .params = laminar_restriction_thermal_params,
    .n_params = sizeof laminar_restriction_thermal_params /
                sizeof laminar_restriction_thermal_params[0],
    .vars = NULL,
    .n_vars = 0,
    .outputs = laminar_restriction_thermal_outputs,
    .n_outputs = sizeof laminar_restriction_thermal_outputs /
                 sizeof laminar_restriction_thermal_outputs[0],
    .instance_size = 0,
    .setup = laminar_restriction_thermal_setup,
    .init = NULL,
    .residual = laminar_restriction_thermal_residual,
    .jacobian = laminar_restriction_thermal_jacobian,
    .output = laminar_restriction_thermal_output,
};

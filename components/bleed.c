/* bleed: bleed orifice with an adjustable needle, set in clicks.
 *
 * Local unknowns: y[0] = p_a, y[1] = p_b [Pa]. With dp = p_a - p_b and
 * u = clicks / (2 n_max) (clicks counted from fully closed),
 *   A_n = pi/2 D_b^2 (1 - (1 - u)^2)       needle area, thesis Eq. 3.15
 *   A_1 = A_min + A_n                      plus the leak of the seated needle
 *   A   = A_1                              (D_bore = 0), or
 *   A   = A_1 A_bore / sqrt(A_1^2 + A_bore^2),  A_bore = pi/4 D_bore^2
 *                                          (a bore in series, D_bore > 0)
 *   Q   = dm_orifice_flow(A, dp)           turbulent law, Eq. 3.14, with a
 *                                          laminar region (flow_law.h)
 *   F[0] = Q, F[1] = -Q.
 * bleed_thermal (also here): the same with a port heat, y[2] = T [K]; mu
 * is the viscosity at T_ref and follows T (thermal_visc.h), and
 * F[2] = -dp Q hands the dissipated power to the thermal node.
 * See docs/components/bleed.md and docs/components/bleed_thermal.md. */
#include <math.h>

#include "dm_component.h"
#include "flow_law.h"
#include "thermal_visc.h"

enum {
  BLEED_D_B,
  BLEED_N_MAX,
  BLEED_CLICKS,
  BLEED_CD,
  BLEED_RHO,
  BLEED_MU,
  BLEED_RE_CR,
  BLEED_A_MIN,
  BLEED_D_BORE,
  BLEED_NPARAMS
};

static const double bleed_pi = 3.14159265358979323846;

static const dm_port_def bleed_ports[] = {
    {"a", DM_HYDRAULIC, 0u, "one side: Q > 0 flows from a to b"},
    {"b", DM_HYDRAULIC, 0u, "the other side"},
};

/* The table of both types (bleed_thermal appends its own). */
#define BLEED_PARAMS                                                           \
  {"D_b",         "m",                                                         \
   0.0,           0.0,                                                         \
   HUGE_VAL,      "diameter of the bleed path D_b [m] in Eq. 3.15, > 0",       \
   DM_PARAM_REAL, DM_PARAM_REQUIRED | DM_PARAM_MIN_OPEN},                      \
      DM_REAL_POS("n_max", "1", 40.0,                                          \
                  "clicks of full needle travel n_maxclicks [clicks], > 0 "    \
                  "(the thesis damper: about 40)"),                            \
      {"clicks",                                                               \
       "1",                                                                    \
       0.0,                                                                    \
       0.0,                                                                    \
       HUGE_VAL,                                                               \
       "needle setting [clicks], counted from fully closed (0 = needle "       \
       "seated, n_max = fully open); a real number so that a fit can move "    \
       "it; 0 <= clicks <= n_max",                                             \
       DM_PARAM_REAL,                                                          \
       DM_PARAM_REQUIRED},                                                     \
      {"Cd",                                                                   \
       "1",                                                                    \
       0.7,                                                                    \
       0.0,                                                                    \
       1.0,                                                                    \
       "discharge coefficient [1], in (0, 1]; 0.7 in the thesis (after "       \
       "Rhoades)",                                                             \
       DM_PARAM_REAL,                                                          \
       DM_PARAM_MIN_OPEN},                                                     \
      DM_REAL_POS("rho", "kg/m^3", 860.0, "oil density [kg/m^3]"),             \
      DM_REAL_POS("mu", "Pa*s", 0.017,                                         \
                  "dynamic viscosity of the oil [Pa*s] (bleed_thermal: at "    \
                  "T_ref)"),                                                   \
      DM_REAL_POS("Re_cr", "1", 12.0,                                          \
                  "critical Reynolds number [1] of the laminar-turbulent "     \
                  "transition (hydraulic diameter sqrt(4A/pi))"),              \
      DM_REAL_POS("A_min", "m^2", 1e-9,                                        \
                  "leak area of the seated needle [m^2], > 0, in parallel "    \
                  "with the needle area; 1e-9 m^2 is a 36 um hole"),           \
      DM_REAL("D_bore", "m", 0.0, 0.0, HUGE_VAL,                               \
              "diameter of a fixed bore in series with the needle [m]; it "    \
              "bounds the area by pi/4 D_bore^2 at large openings; 0 = no "    \
              "bore (Eq. 3.15 alone)")

static const dm_param_def bleed_params[] = {BLEED_PARAMS};
_Static_assert(sizeof bleed_params / sizeof bleed_params[0] == BLEED_NPARAMS,
               "bleed parameter table out of step with its enum");

static const dm_output_def bleed_outputs[] = {
    {"Q", "m^3/s", "flow from a to b, mass flow / rho_ref"},
    {"dp", "Pa", "pressure drop p_a - p_b"},
    {"A", "m^2", "effective flow area (needle + leak, bore in series)"},
    DM_FLOW_QV_OUTPUT,
};

/* The effective area; computed on every call from the parameters (a few
 * flops) so that a changed parameter never goes stale. */
static double bleed_area(const double *p) {
  const double D = p[BLEED_D_B];
  const double u = p[BLEED_CLICKS] / (2.0 * p[BLEED_N_MAX]);
  const double A1 = p[BLEED_A_MIN] + 0.5 * bleed_pi * D * D * u * (2.0 - u);
  const double Db = p[BLEED_D_BORE];
  if (!(Db > 0.0))
    return A1;
  const double Ab = 0.25 * bleed_pi * Db * Db;
  return A1 * Ab / hypot(A1, Ab);
}

/* Q(dp) at viscosity mu; optional dQ/ddp and dQ/dmu. */
static double bleed_law(const double *p, double mu, double dp, double *dQ,
                        double *dQ_dmu) {
  const dm_orifice_law law = {.Cd = p[BLEED_CD],
                              .rho = p[BLEED_RHO],
                              .mu = mu,
                              .Re_cr = p[BLEED_RE_CR]};
  return dm_orifice_flow_mu(&law, bleed_area(p), dp, dQ, NULL, dQ_dmu);
}

static int bleed_setup(dm_instance *inst, dm_builder *b, dm_error *err) {
  const double *p = inst->p;
  for (int k = 0; k < BLEED_NPARAMS; k++) {
    const int may_be_zero = k == BLEED_CLICKS || k == BLEED_D_BORE;
    if (!(isfinite(p[k]) && (p[k] > 0.0 || (may_be_zero && p[k] == 0.0))))
      return dm_error_set(err, DM_EINPUT,
                          "parameter %s must be finite and %s 0 (got %g)",
                          bleed_params[k].name, may_be_zero ? ">=" : ">", p[k]);
  }
  if (p[BLEED_CD] > 1.0)
    return dm_error_set(err, DM_EINPUT, "parameter Cd must be <= 1 (got %g)",
                        p[BLEED_CD]);
  if (p[BLEED_CLICKS] > p[BLEED_N_MAX])
    return dm_error_set(err, DM_EINPUT,
                        "parameter clicks = %g is beyond the needle travel "
                        "n_max = %g (clicks count from fully closed)",
                        p[BLEED_CLICKS], p[BLEED_N_MAX]);
  double g;
  const double Q = bleed_law(p, p[BLEED_MU], 1e5, &g, NULL);
  if (!(isfinite(Q) && Q > 0.0 && isfinite(g) && g > 0.0))
    return dm_error_set(err, DM_EINPUT,
                        "parameters give no usable flow law (area %g m^2)",
                        bleed_area(p));
  /* dense: 2x2, or 3x3 with the heat port */
  return dm_builder_depends_dense(b, err);
}

static int bleed_residual(dm_instance *inst, const dm_eval *ev, double *F) {
  const double Q =
      bleed_law(inst->p, inst->p[BLEED_MU], ev->y[0] - ev->y[1], NULL, NULL);
  F[0] = Q;
  F[1] = -Q;
  return isfinite(Q) ? 0 : 1;
}

static int bleed_jacobian(dm_instance *inst, const dm_eval *ev, double cj,
                          double *J) {
  double g;
  (void)cj;
  bleed_law(inst->p, inst->p[BLEED_MU], ev->y[0] - ev->y[1], &g, NULL);
  J[0] = g;  /* dF0/dp_a */
  J[1] = -g; /* dF0/dp_b */
  J[2] = -g; /* dF1/dp_a */
  J[3] = g;  /* dF1/dp_b */
  return isfinite(g) ? 0 : 1;
}

static void bleed_output_mu(const double *p, double mu, double dp,
                            double *out) {
  out[0] = bleed_law(p, mu, dp, NULL, NULL);
  out[1] = dp;
  out[2] = bleed_area(p);
}

static int bleed_output(dm_instance *inst, const dm_eval *ev, double *out) {
  bleed_output_mu(inst->p, inst->p[BLEED_MU], ev->y[0] - ev->y[1], out);
  out[3] = dm_flow_volume(out[0], ev->y[0], ev->y[1]);
  return 0;
}

#define BLEED_DOC                                                              \
  "Bleed orifice with an adjustable needle set in clicks, counted "            \
  "from fully closed. Area A = pi/2 D_b^2 (1 - (1 - clicks/(2 "                \
  "n_max))^2) + A_min (thesis Eq. 3.15), optionally limited by a "             \
  "bore of diameter D_bore in series; turbulent orifice flow Q = "             \
  "Cd A sqrt(2|dp|/rho) sign(dp) (Eq. 3.14) with a laminar region "            \
  "near dp = 0. Q > 0 flows from a to b."

const dm_component_type dm_type_bleed = {
    .abi_version = DM_ABI_VERSION,
    .name = "bleed",
    .doc = BLEED_DOC,
    .ports = bleed_ports,
    .n_ports = sizeof bleed_ports / sizeof bleed_ports[0],
    .params = bleed_params,
    .n_params = BLEED_NPARAMS,
    .vars = NULL,
    .n_vars = 0,
    .outputs = bleed_outputs,
    .n_outputs = sizeof bleed_outputs / sizeof bleed_outputs[0],
    .instance_size = 0,
    .setup = bleed_setup,
    .init = NULL,
    .residual = bleed_residual,
    .jacobian = bleed_jacobian,
    .output = bleed_output,
};

/* ---- bleed_thermal: the same with a heat port -------------------------- */

static const dm_port_def bleed_thermal_ports[] = {
    {"a", DM_HYDRAULIC, 0u, "one side: Q > 0 flows from a to b"},
    {"b", DM_HYDRAULIC, 0u, "the other side"},
    DM_THERMAL_HEAT_PORT,
};

static const dm_param_def bleed_thermal_params[] = {BLEED_PARAMS,
                                                    DM_THERMAL_VISC_PARAMS};
_Static_assert(sizeof bleed_thermal_params / sizeof bleed_thermal_params[0] ==
                   BLEED_NPARAMS + DM_TV_NPARAMS,
               "bleed_thermal parameter table out of step with its enum");

static const dm_output_def bleed_thermal_outputs[] = {
    {"Q", "m^3/s", "flow from a to b, mass flow / rho_ref"},
    {"dp", "Pa", "pressure drop p_a - p_b"},
    {"A", "m^2", "effective flow area (needle + leak, bore in series)"},
    DM_THERMAL_VISC_OUTPUTS,
    DM_FLOW_QV_OUTPUT,
};

static int bleed_thermal_setup(dm_instance *inst, dm_builder *b,
                               dm_error *err) {
  const int rc = dm_thermal_visc_check(inst->p + BLEED_NPARAMS, err);
  return rc ? rc : bleed_setup(inst, b, err);
}

/* Q, dQ/ddp and dQ/dT at the port temperature; the viscosity in *mu. */
static double bleed_thermal_law(const double *p, const dm_eval *ev, double *g,
                                double *h, double *mu) {
  double dmu;
  *mu = dm_thermal_visc_mu(p + BLEED_NPARAMS, p[BLEED_MU], ev->y[2], &dmu);
  double dQ_dmu;
  const double Q = bleed_law(p, *mu, ev->y[0] - ev->y[1], g, &dQ_dmu);
  *h = dQ_dmu * dmu;
  return Q;
}

static int bleed_thermal_residual(dm_instance *inst, const dm_eval *ev,
                                  double *F) {
  double g, h, mu;
  const double Q = bleed_thermal_law(inst->p, ev, &g, &h, &mu);
  dm_thermal_2port_residual(ev->y[0] - ev->y[1], Q, F);
  return isfinite(mu) && isfinite(F[2]) ? 0 : 1;
}

static int bleed_thermal_jacobian(dm_instance *inst, const dm_eval *ev,
                                  double cj, double *J) {
  double g, h, mu;
  (void)cj;
  const double Q = bleed_thermal_law(inst->p, ev, &g, &h, &mu);
  dm_thermal_2port_jacobian(ev->y[0] - ev->y[1], Q, g, h, J);
  return isfinite(mu) && isfinite(J[6]) && isfinite(J[8]) ? 0 : 1;
}

static int bleed_thermal_output(dm_instance *inst, const dm_eval *ev,
                                double *out) {
  double g, h, mu;
  const double dp = ev->y[0] - ev->y[1];
  const double Q = bleed_thermal_law(inst->p, ev, &g, &h, &mu);
  bleed_output_mu(inst->p, mu, dp, out);
  out[3] = ev->y[2];
  out[4] = mu;
  out[5] = dp * Q;
  out[6] = dm_flow_volume(Q, ev->y[0], ev->y[1]);
  return 0;
}

const dm_component_type dm_type_bleed_thermal = {
    .abi_version = DM_ABI_VERSION,
    .name = "bleed_thermal",
    .doc = "bleed with a heat port: the viscosity follows the oil "
           "temperature at heat (Vogel law, mu at T_ref), and the "
           "dissipated power dp Q flows into the heat port's node. " BLEED_DOC,
    .ports = bleed_thermal_ports,
    .n_ports = sizeof bleed_thermal_ports / sizeof bleed_thermal_ports[0],
    .params = bleed_thermal_params,
    .n_params = sizeof bleed_thermal_params / sizeof bleed_thermal_params[0],
    .vars = NULL,
    .n_vars = 0,
    .outputs = bleed_thermal_outputs,
    .n_outputs = sizeof bleed_thermal_outputs / sizeof bleed_thermal_outputs[0],
    .instance_size = 0,
    .setup = bleed_thermal_setup,
    .init = NULL,
    .residual = bleed_thermal_residual,
    .jacobian = bleed_thermal_jacobian,
    .output = bleed_thermal_output,
};

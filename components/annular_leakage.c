/* annular_leakage: laminar flow in the clearance between a piston and its
 * cylinder wall, driven by the pressure difference (Poiseuille) and by the
 * sliding of the piston (Couette); thesis Eq. 3.16.
 *
 * Local unknowns: y[0] = p_a, y[1] = p_b [Pa], y[2] = x_piston,
 * y[3] = x_wall [m]; their derivatives are used. Port a is the chamber on
 * the +x side of the piston (v > 0 moves the piston into a). With
 * dp = p_a - p_b, v = x_piston' - x_wall', s = +1 (bore_displacement = 1)
 * or -1 (0):
 *   G = (1 + 1.5 e^2) pi D c^3 / (12 mu L)     Poiseuille conductance
 *   B = pi D c / 2                             Couette "area"
 *   C = mu pi D L / (c sqrt(1 - e^2))          Couette shear coefficient
 *   Q = G dp + s B v                           flow from a to b
 *   f = s B dp - C v                           force on the piston, along +x
 *   F[0] = Q, F[1] = -Q, F[2] = -f, F[3] = +f.
 * The coupling terms s B v and s B dp are lossless (they cancel in the
 * power balance), which leaves the dissipation G dp^2 + C v^2 >= 0.
 * annular_leakage_thermal (also here): the same with a port heat,
 * y[4] = T [K]; mu is the viscosity at T_ref and follows T
 * (thermal_visc.h): G ~ 1/mu, C ~ mu; F[4] = -(G dp^2 + C v^2) hands the
 * dissipation to the thermal node. See docs/components/annular_leakage.md
 * and docs/components/annular_leakage_thermal.md. */
#include <math.h>

#include "dm_component.h"
#include "flow_law.h"
#include "thermal_visc.h"

enum {
  ANNULAR_D,
  ANNULAR_C,
  ANNULAR_L,
  ANNULAR_MU,
  ANNULAR_ECC,
  ANNULAR_BORE,
  ANNULAR_NPARAMS
};

static const double annular_leakage_pi = 3.14159265358979323846;

/* The ports of both types (annular_leakage_thermal appends heat). */
#define ANNULAR_PORTS                                                          \
  {"a", DM_HYDRAULIC, 0u,                                                      \
   "chamber on the +x side of the piston; Q > 0 flows from a to b"},           \
      {"b", DM_HYDRAULIC, 0u, "chamber on the -x side of the piston"},         \
      {"x_piston", DM_TRANSLATIONAL, DM_PORT_DERIV,                            \
       "the piston; v = x_piston' - x_wall' > 0 moves it into a"},             \
  {                                                                            \
    "x_wall", DM_TRANSLATIONAL, DM_PORT_DERIV,                                 \
        "the cylinder wall (connect to a fixed node if it is the reference)"   \
  }

static const dm_port_def annular_leakage_ports[] = {ANNULAR_PORTS};

/* The table of both types (annular_leakage_thermal appends its own). */
#define ANNULAR_PARAMS                                                         \
  {"D",           "m",                                                         \
   0.0,           0.0,                                                         \
   HUGE_VAL,      "piston diameter D_p [m], > 0",                              \
   DM_PARAM_REAL, DM_PARAM_REQUIRED | DM_PARAM_MIN_OPEN},                      \
      {"c",                                                                    \
       "m",                                                                    \
       0.0,                                                                    \
       0.0,                                                                    \
       HUGE_VAL,                                                               \
       "radial clearance between seal (piston) and wall [m], > 0, <= D; "      \
       "the thin-gap law needs c << D",                                        \
       DM_PARAM_REAL,                                                          \
       DM_PARAM_REQUIRED | DM_PARAM_MIN_OPEN},                                 \
      {"L",                                                                    \
       "m",                                                                    \
       0.0,                                                                    \
       0.0,                                                                    \
       HUGE_VAL,                                                               \
       "length of the clearance along the axis (piston or seal band height "   \
       "H_p) [m], > 0",                                                        \
       DM_PARAM_REAL,                                                          \
       DM_PARAM_REQUIRED | DM_PARAM_MIN_OPEN},                                 \
      DM_REAL_POS(                                                             \
          "mu", "Pa*s", 0.017,                                                 \
          "dynamic viscosity of the oil [Pa*s] (annular_leakage_thermal: "     \
          "at T_ref)"),                                                        \
      DM_REAL("ecc", "1", 0.0, 0.0, 0.99,                                      \
              "eccentricity ratio e/c of the piston in the bore [1], in "      \
              "[0, 0.99]; multiplies the pressure flow by 1 + 1.5 ecc^2 "      \
              "(Merritt)"),                                                    \
  {                                                                            \
    "bore_displacement", "1", 1.0, 0.0, 1.0,                                   \
        "1: the chambers' volume change is counted with the full bore area "   \
        "pi D^2/4 (as the thesis's A_c, A_r), so the flow is measured "        \
        "relative to the piston and the Couette term is +v c pi D/2 from a "   \
        "to "                                                                  \
        "b; 0: counted with the piston's own area (bore minus the gap), flow " \
        "measured in the wall frame, Couette term -v c pi D/2",                \
        DM_PARAM_REAL, DM_PARAM_INTEGER                                        \
  }

static const dm_param_def annular_leakage_params[] = {ANNULAR_PARAMS};
_Static_assert(sizeof annular_leakage_params /
                       sizeof annular_leakage_params[0] ==
                   ANNULAR_NPARAMS,
               "annular_leakage parameter table out of step with its enum");

#define ANNULAR_OUTPUTS                                                        \
  {"Q", "m^3/s",                                                               \
   "leakage from a to b, Q_pressure + Q_couette (mass flow / rho_ref)"},       \
      {"Q_pressure", "m^3/s", "pressure-driven (Poiseuille) part"},            \
      {"Q_couette", "m^3/s", "part dragged by the sliding piston (Couette)"},  \
      {"dp", "Pa", "pressure difference p_a - p_b"},                           \
      {"v", "m/s", "piston velocity relative to the wall, towards a"},         \
      {"F_piston", "N",                                                        \
       "force applied to the piston along +x (viscous shear and the "          \
       "pressure-area correction); minus this on the wall"},                   \
  {                                                                            \
    "P_diss", "W", "power dissipated in the gap, G dp^2 + C v^2"               \
  }

static const dm_output_def annular_leakage_outputs[] = {ANNULAR_OUTPUTS,
                                                        DM_FLOW_QV_OUTPUT};
/* The rows of ANNULAR_OUTPUTS, before the thermal and Qv rows. */
enum { ANNULAR_NOUT = 7 };
_Static_assert(sizeof annular_leakage_outputs /
                       sizeof annular_leakage_outputs[0] ==
                   ANNULAR_NOUT + 1,
               "annular_leakage output table out of step with ANNULAR_NOUT");

typedef struct annular_leakage_coef {
  double G, B, C, s;
} annular_leakage_coef;

/* At viscosity mu; computed on every call so that a changed parameter
 * never goes stale. */
static annular_leakage_coef annular_leakage_coefs(const double *p, double mu) {
  const double D = p[ANNULAR_D], c = p[ANNULAR_C], L = p[ANNULAR_L];
  const double e = p[ANNULAR_ECC];
  const double piD = annular_leakage_pi * D;
  return (annular_leakage_coef){.G = (1.0 + 1.5 * e * e) * piD * c * c * c /
                                     (12.0 * mu * L),
                                .B = 0.5 * piD * c,
                                .C = mu * piD * L / (c * sqrt(1.0 - e * e)),
                                .s = p[ANNULAR_BORE] != 0.0 ? 1.0 : -1.0};
}

static int annular_leakage_setup(dm_instance *inst, dm_builder *b,
                                 dm_error *err) {
  const double *p = inst->p;
  for (int k = 0; k <= ANNULAR_MU; k++)
    if (!(isfinite(p[k]) && p[k] > 0.0))
      return dm_error_set(err, DM_EINPUT,
                          "parameter %s must be finite and > 0 (got %g)",
                          annular_leakage_params[k].name, p[k]);
  /* The plane-gap law needs c << D; c > D is surely a unit mistake. */
  if (!(p[ANNULAR_C] <= p[ANNULAR_D]))
    return dm_error_set(err, DM_EINPUT,
                        "clearance c = %g m larger than the diameter D = %g "
                        "m: the thin-gap law needs c << D",
                        p[ANNULAR_C], p[ANNULAR_D]);
  if (!(p[ANNULAR_ECC] >= 0.0 && p[ANNULAR_ECC] <= 0.99))
    return dm_error_set(err, DM_EINPUT,
                        "parameter ecc must be in [0, 0.99] (got %g)",
                        p[ANNULAR_ECC]);
  if (p[ANNULAR_BORE] != 0.0 && p[ANNULAR_BORE] != 1.0)
    return dm_error_set(err, DM_EINPUT,
                        "parameter bore_displacement must be 0 or 1 (got %g)",
                        p[ANNULAR_BORE]);
  const annular_leakage_coef k = annular_leakage_coefs(p, p[ANNULAR_MU]);
  if (!(isfinite(k.G) && k.G > 0.0 && isfinite(k.C) && k.C > 0.0))
    return dm_error_set(err, DM_EINPUT,
                        "parameters give no usable gap: conductance %g "
                        "m^3/s/Pa, shear coefficient %g N*s/m",
                        k.G, k.C);
  /* dense: 4x4, or 5x5 with the heat port */
  return dm_builder_depends_dense(b, err);
}

static int annular_leakage_residual(dm_instance *inst, const dm_eval *ev,
                                    double *F) {
  const annular_leakage_coef k =
      annular_leakage_coefs(inst->p, inst->p[ANNULAR_MU]);
  const double dp = ev->y[0] - ev->y[1], v = ev->yp[2] - ev->yp[3];
  const double Q = k.G * dp + k.s * k.B * v;
  const double f = k.s * k.B * dp - k.C * v;
  F[0] = Q;
  F[1] = -Q;
  F[2] = -f;
  F[3] = f;
  return isfinite(Q) && isfinite(f) ? 0 : 1;
}

static int annular_leakage_jacobian(dm_instance *inst, const dm_eval *ev,
                                    double cj, double *J) {
  (void)ev;
  const annular_leakage_coef k =
      annular_leakage_coefs(inst->p, inst->p[ANNULAR_MU]);
  const double sB = k.s * k.B;
  /* dQ/d(p_a, p_b, x_piston, x_wall) and df/d(...), x through x' */
  const double dQ[4] = {k.G, -k.G, cj * sB, -cj * sB};
  const double df[4] = {sB, -sB, -cj * k.C, cj * k.C};
  for (int j = 0; j < 4; j++) {
    J[0 * 4 + j] = dQ[j];
    J[1 * 4 + j] = -dQ[j];
    J[2 * 4 + j] = -df[j];
    J[3 * 4 + j] = df[j];
  }
  return isfinite(k.G) && isfinite(cj * k.C) ? 0 : 1;
}

static void annular_leakage_output_k(const annular_leakage_coef k,
                                     const dm_eval *ev, double *out) {
  const double dp = ev->y[0] - ev->y[1], v = ev->yp[2] - ev->yp[3];
  out[1] = k.G * dp;
  out[2] = k.s * k.B * v;
  out[0] = out[1] + out[2];
  out[3] = dp;
  out[4] = v;
  out[5] = k.s * k.B * dp - k.C * v;
  out[6] = k.G * dp * dp + k.C * v * v;
}

static int annular_leakage_output(dm_instance *inst, const dm_eval *ev,
                                  double *out) {
  annular_leakage_output_k(annular_leakage_coefs(inst->p, inst->p[ANNULAR_MU]),
                           ev, out);
  out[ANNULAR_NOUT] = dm_flow_volume(out[0], ev->y[0], ev->y[1]);
  return 0;
}

#define ANNULAR_DOC                                                            \
  "Leakage through the annular clearance between a piston and its "            \
  "cylinder wall, driven by the pressure and dragged by the "                  \
  "piston's motion. Laminar Poiseuille flow (1 + 1.5 ecc^2) dp "               \
  "c^3 pi D / (12 mu L) plus the Couette flow v c pi D / 2, v the "            \
  "piston's velocity relative to the wall towards a (thesis Eq. "              \
  "3.16). Applies the viscous shear to the piston and the wall, so "           \
  "the gap dissipates and never generates energy. Q > 0 flows from "           \
  "a to b."

const dm_component_type dm_type_annular_leakage = {
    .abi_version = DM_ABI_VERSION,
    .name = "annular_leakage",
    .doc = ANNULAR_DOC,
    .ports = annular_leakage_ports,
    .n_ports = sizeof annular_leakage_ports / sizeof annular_leakage_ports[0],
    .params = annular_leakage_params,
    .n_params = ANNULAR_NPARAMS,
    .vars = NULL,
    .n_vars = 0,
    .outputs = annular_leakage_outputs,
    .n_outputs =
        sizeof annular_leakage_outputs / sizeof annular_leakage_outputs[0],
    .instance_size = 0,
    .setup = annular_leakage_setup,
    .init = NULL,
    .residual = annular_leakage_residual,
    .jacobian = annular_leakage_jacobian,
    .output = annular_leakage_output,
};

/* ---- annular_leakage_thermal: the same with a heat port ---------------- */

enum { ANNULAR_HEAT = 4, ANNULAR_NT = 5 };

static const dm_port_def annular_leakage_thermal_ports[] = {
    ANNULAR_PORTS, DM_THERMAL_HEAT_PORT};

static const dm_param_def annular_leakage_thermal_params[] = {
    ANNULAR_PARAMS, DM_THERMAL_VISC_PARAMS};
_Static_assert(sizeof annular_leakage_thermal_params /
                       sizeof annular_leakage_thermal_params[0] ==
                   ANNULAR_NPARAMS + DM_TV_NPARAMS,
               "annular_leakage_thermal parameter table out of step with its "
               "enum");

static const dm_output_def annular_leakage_thermal_outputs[] = {
    ANNULAR_OUTPUTS, DM_THERMAL_VISC_OUTPUTS, DM_FLOW_QV_OUTPUT};

static int annular_leakage_thermal_setup(dm_instance *inst, dm_builder *b,
                                         dm_error *err) {
  const int rc = dm_thermal_visc_check(inst->p + ANNULAR_NPARAMS, err);
  return rc ? rc : annular_leakage_setup(inst, b, err);
}

/* The coefficients at the port temperature; dmu/dT and mu beside. */
static annular_leakage_coef annular_leakage_thermal_coefs(const double *p,
                                                          double T, double *mu,
                                                          double *dmu) {
  *mu = dm_thermal_visc_mu(p + ANNULAR_NPARAMS, p[ANNULAR_MU], T, dmu);
  return annular_leakage_coefs(p, *mu);
}

static int annular_leakage_thermal_residual(dm_instance *inst,
                                            const dm_eval *ev, double *F) {
  double mu, dmu;
  const annular_leakage_coef k =
      annular_leakage_thermal_coefs(inst->p, ev->y[ANNULAR_HEAT], &mu, &dmu);
  const double dp = ev->y[0] - ev->y[1], v = ev->yp[2] - ev->yp[3];
  const double Q = k.G * dp + k.s * k.B * v;
  const double f = k.s * k.B * dp - k.C * v;
  F[0] = Q;
  F[1] = -Q;
  F[2] = -f;
  F[3] = f;
  F[ANNULAR_HEAT] = -(k.G * dp * dp + k.C * v * v);
  return isfinite(mu) && isfinite(Q) && isfinite(f) && isfinite(F[ANNULAR_HEAT])
             ? 0
             : 1;
}

static int annular_leakage_thermal_jacobian(dm_instance *inst,
                                            const dm_eval *ev, double cj,
                                            double *J) {
  double mu, dmu;
  const annular_leakage_coef k =
      annular_leakage_thermal_coefs(inst->p, ev->y[ANNULAR_HEAT], &mu, &dmu);
  const double dp = ev->y[0] - ev->y[1], v = ev->yp[2] - ev->yp[3];
  const double sB = k.s * k.B;
  /* G ~ 1/mu and C ~ mu: dG/dT = -G mu_T / mu, dC/dT = C mu_T / mu */
  const double r = dmu / mu, dG = -k.G * r, dC = k.C * r;
  /* d/d(p_a, p_b, x_piston, x_wall, T), x through x' */
  const double dQ[5] = {k.G, -k.G, cj * sB, -cj * sB, dG * dp};
  const double df[5] = {sB, -sB, -cj * k.C, cj * k.C, -dC * v};
  const double dP[5] = {2.0 * k.G * dp, -2.0 * k.G * dp, 2.0 * cj * k.C * v,
                        -2.0 * cj * k.C * v, dG * dp * dp + dC * v * v};
  for (int j = 0; j < ANNULAR_NT; j++) {
    J[0 * ANNULAR_NT + j] = dQ[j];
    J[1 * ANNULAR_NT + j] = -dQ[j];
    J[2 * ANNULAR_NT + j] = -df[j];
    J[3 * ANNULAR_NT + j] = df[j];
    J[ANNULAR_HEAT * ANNULAR_NT + j] = -dP[j];
  }
  return isfinite(mu) && isfinite(k.G) && isfinite(cj * k.C) && isfinite(dP[4])
             ? 0
             : 1;
}

static int annular_leakage_thermal_output(dm_instance *inst, const dm_eval *ev,
                                          double *out) {
  double mu, dmu;
  const annular_leakage_coef k =
      annular_leakage_thermal_coefs(inst->p, ev->y[ANNULAR_HEAT], &mu, &dmu);
  annular_leakage_output_k(k, ev, out);
  const size_t nb = ANNULAR_NOUT;
  out[nb] = ev->y[ANNULAR_HEAT];
  out[nb + 1] = mu;
  out[nb + 2] = out[6]; /* P_diss */
  out[nb + 3] = dm_flow_volume(out[0], ev->y[0], ev->y[1]);
  return 0;
}

const dm_component_type dm_type_annular_leakage_thermal = {
    .abi_version = DM_ABI_VERSION,
    .name = "annular_leakage_thermal",
    .doc = "annular_leakage with a heat port: the viscosity follows the oil "
           "temperature at heat (Vogel law, mu at T_ref), so the leakage "
           "grows and the shear falls as the oil warms, and the dissipation "
           "G dp^2 + C v^2 flows into the heat port's node. " ANNULAR_DOC,
    .ports = annular_leakage_thermal_ports,
    .n_ports = sizeof annular_leakage_thermal_ports /
               sizeof annular_leakage_thermal_ports[0],
    .params = annular_leakage_thermal_params,
    .n_params = sizeof annular_leakage_thermal_params /
                sizeof annular_leakage_thermal_params[0],
    .vars = NULL,
    .n_vars = 0,
    .outputs = annular_leakage_thermal_outputs,
    .n_outputs = sizeof annular_leakage_thermal_outputs /
                 sizeof annular_leakage_thermal_outputs[0],
    .instance_size = 0,
    .setup = annular_leakage_thermal_setup,
    .init = NULL,
    .residual = annular_leakage_thermal_residual,
    .jacobian = annular_leakage_thermal_jacobian,
    .output = annular_leakage_thermal_output,
};

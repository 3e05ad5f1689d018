/* Friction laws shared by the mechanical components (seal_friction,
 * friction_mass): one implementation of the Stribeck curve, the
 * regularized Coulomb law and the LuGre bristle model.
 *
 * With v the sliding velocity and
 *   g(v) = Fc + (Fs - Fc) exp(-(v/vs)^2)        Stribeck curve [N]
 *          (stribeck 0, Gaussian, the default), or
 *   g(v) = Fc + (Fs - Fc) exp(-|v|/vs)          (stribeck 1, exponential:
 *          the Modelica Standard Library's, fexp = 1/vs),
 * the friction force f (resisting: same sign as v when sliding) is
 *   model 0 (regularized):  f = g(v) tanh(v/v_eps) + sigma2 v
 *   model 1 (LuGre):        f = sigma0 z + sigma1 z' + sigma2 v,
 *                           z' = v - sigma0 |v|~ z / g(v),
 *                           |v|~ = sqrt(v^2 + v_abs^2).
 * z [m] is the mean bristle deflection, an internal state of the LuGre
 * model. See docs/components/friction.md. */
#ifndef DM_FRICTION_H
#define DM_FRICTION_H

#include "dm_component.h"

enum dm_friction_model {
  DM_FRICTION_REGULARIZED = 0, /* tanh(v/v_eps) for sign(v), no state */
  DM_FRICTION_LUGRE = 1        /* bristle state z */
};

enum dm_friction_stribeck_shape {
  DM_STRIBECK_GAUSS = 0, /* exp(-(v/vs)^2) */
  DM_STRIBECK_EXP = 1    /* exp(-|v|/vs) */
};

typedef struct dm_friction_law {
  int model;     /* enum dm_friction_model */
  double Fc;     /* Coulomb (sliding) force [N], >= 0 (> 0 for LuGre) */
  double Fs;     /* static (break-away) force [N], >= Fc */
  double vs;     /* Stribeck velocity [m/s], > 0 */
  double sigma2; /* viscous coefficient [N*s/m], >= 0 */
  double v_eps;  /* model 0: width of tanh(v/v_eps) [m/s], > 0 */
  double sigma0; /* model 1: bristle stiffness [N/m], > 0 */
  double sigma1; /* model 1: bristle damping [N*s/m], >= 0 */
  double v_abs;  /* model 1: smoothing of |v| [m/s], > 0 */
  int shape;     /* enum dm_friction_stribeck_shape */
} dm_friction_law;

/* The friction parameters in this order, in each type's parameter table
 * (DM_FRICTION_PARAM_DEFS), so that both types document and range-check
 * them identically. */
enum {
  DM_FRICTION_P_MODEL,
  DM_FRICTION_P_FC,
  DM_FRICTION_P_FS,
  DM_FRICTION_P_VS,
  DM_FRICTION_P_SIGMA2,
  DM_FRICTION_P_V_EPS,
  DM_FRICTION_P_SIGMA0,
  DM_FRICTION_P_SIGMA1,
  DM_FRICTION_P_V_ABS,
  DM_FRICTION_P_STRIBECK,
  DM_FRICTION_NPARAMS
};

/* Defaults for a passenger-car damper rod seal plus piston band (see
 * docs/components/friction.md for their basis). */
#define DM_FRICTION_PARAM_DEFS                                                 \
  {"model",                                                                    \
   "1",                                                                        \
   1.0,                                                                        \
   0.0,                                                                        \
   1.0,                                                                        \
   "friction model [1]: 0 regularized Coulomb/Stribeck (tanh(v/v_eps) for "    \
   "sign v, no state), 1 LuGre (bristle state z, true sticking)",              \
   DM_PARAM_REAL,                                                              \
   DM_PARAM_INTEGER},                                                          \
      DM_REAL("Fc", "N", 80.0, 0.0, HUGE_VAL,                                  \
              "Coulomb (sliding) friction force [N], >= 0; > 0 for LuGre"),    \
      DM_REAL("Fs", "N", 100.0, 0.0, HUGE_VAL,                                 \
              "static (break-away) friction force [N], >= Fc"),                \
      DM_REAL_POS("vs", "m/s", 0.01,                                           \
                  "Stribeck velocity [m/s]: g(v) = Fc + (Fs - Fc) "            \
                  "exp(-(v/vs)^2)"),                                           \
      DM_REAL("sigma2", "N*s/m", 0.0, 0.0, HUGE_VAL,                           \
              "viscous friction coefficient of the seal [N*s/m], >= 0"),       \
      DM_REAL_POS("v_eps", "m/s", 1e-3,                                        \
                  "model 0: regularization width [m/s], sign(v) -> "           \
                  "tanh(v/v_eps); creep under a load below Fc stays below "    \
                  "v_eps atanh(F/Fc)"),                                        \
      DM_REAL_POS("sigma0", "N/m", 1e6,                                        \
                  "model 1: bristle (pre-sliding) stiffness [N/m]; "           \
                  "pre-sliding range about Fs/sigma0"),                        \
      DM_REAL("sigma1", "N*s/m", 0.0, 0.0, HUGE_VAL,                           \
              "model 1: bristle (micro-)damping [N*s/m], >= 0; about 2 zeta "  \
              "sqrt(sigma0 m) for a moving mass m. Default 0 (Dahl-like "      \
              "bristles): > 0 makes the force depend on v across the |v| "     \
              "kink, which a position/motion source may not get through at "   \
              "fast reversals (docs/components/friction.md)"),                 \
      DM_REAL_POS("v_abs", "m/s", 1e-6,                                        \
                  "model 1: |v| is smoothed as sqrt(v^2 + v_abs^2) [m/s]; "    \
                  "bounds the creep velocity while stuck"),                    \
  {                                                                            \
    "stribeck", "1", 0.0, 0.0, 1.0,                                            \
        "shape of the Stribeck curve [1]: 0 Gaussian, g = Fc + (Fs - Fc) "     \
        "exp(-(v/vs)^2); 1 exponential, g = Fc + (Fs - Fc) exp(-|v|/vs), the " \
        "Modelica Standard Library's (its fexp is 1/vs, F_Stribeck Fs - Fc, "  \
        "F_prop sigma2)",                                                      \
        DM_PARAM_REAL, DM_PARAM_INTEGER                                        \
  }

/* The law from the DM_FRICTION_NPARAMS values starting at p. */
dm_friction_law dm_friction_from_params(const double *p);

/* Checks the parameters together; the message names the parameter. */
int dm_friction_check(const dm_friction_law *law, dm_error *err);

/* Stribeck curve g(v) [N] and, if dg_dv is not NULL, dg/dv. Exactly Fc
 * where the exponent (v/vs)^2 or |v|/vs exceeds DM_FRICTION_STRIBECK_CUT
 * (exp(-36) = 2.3e-16). The exponential shape has a kink at v = 0, where
 * dg/dv is taken as 0 (the mean of its one-sided slopes). */
#define DM_FRICTION_STRIBECK_CUT 36.0
double dm_friction_stribeck(const dm_friction_law *law, double v,
                            double *dg_dv);

/* The law at sliding velocity v and (LuGre) bristle deflection z. */
typedef struct dm_friction_eval {
  double f, df_dv, df_dz;          /* friction force f(v, z) [N] */
  double zdot, dzdot_dv, dzdot_dz; /* LuGre z'(v, z) [m/s]; 0 for model 0 */
} dm_friction_eval;

void dm_friction_eval_at(const dm_friction_law *law, double v, double z,
                         dm_friction_eval *out);

/* LuGre bristle deflection in steady sliding at velocity v (z' = 0):
 * g(v) v / (sigma0 |v|~). 0 for model 0. */
double dm_friction_z_steady(const dm_friction_law *law, double v);

#endif

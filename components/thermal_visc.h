/* What the thermal variants of the viscous restrictions share
 * (bleed_thermal, orifice_thermal, laminar_restriction_thermal,
 * annular_leakage_thermal, check_valve_thermal, shim_stack_thermal): each is
 * its base type with a port `heat` (thermal domain) after the base's ports and
 * three parameters after the base's parameters, so that a model switches by
 * changing the type name and connecting `heat`.
 *
 * Viscosity: the base's `mu` is the viscosity at T_ref; at the heat
 * port's temperature T it follows the Vogel law of oil.h (thesis Eq. 3.1)
 *   mu(T) = mu exp(B_mu (1/(T - T_eta) - 1/(T_ref - T_eta))),
 * exactly mu at T = T_ref.
 * Heat: the power P the part dissipates (for a two-port restriction
 * P = (p_a - p_b) Q) leaves into the thermal node: the through variable
 * INTO the part at `heat` is -P, so a heat_capacity on that node gets
 * C T' = P. See docs/components/bleed_thermal.md. */
#ifndef DM_THERMAL_VISC_H
#define DM_THERMAL_VISC_H

#include "dm_component.h"
#include "oil.h"

enum { DM_TV_T_REF, DM_TV_B_MU, DM_TV_T_ETA, DM_TV_NPARAMS };

/* Appended to the base's parameter table (in this order). */
#define DM_THERMAL_VISC_PARAMS                                                 \
  DM_REAL_POS("T_ref", "K", DM_OIL_T_MU,                                       \
              "temperature at which the oil has the viscosity mu [K] "         \
              "(default 25 C)"),                                               \
      DM_REAL("B_mu", "K", DM_OIL_B_MU, 0.0, HUGE_VAL,                         \
              "Vogel constant E_0/R of the viscosity law [K] (thesis Eq. "     \
              "3.1); 0: viscosity independent of temperature"),                \
      DM_REAL("T_eta", "K", DM_OIL_T_ETA, 0.0, HUGE_VAL,                       \
              "Vogel temperature of the viscosity law [K], below every "       \
              "temperature the oil reaches (and below T_ref)")

#define DM_THERMAL_HEAT_PORT                                                   \
  {                                                                            \
    "heat", DM_THERMAL, 0u,                                                    \
        "oil temperature (sets the viscosity); the dissipated power leaves "   \
        "here"                                                                 \
  }

/* The outputs appended to the base's. */
#define DM_THERMAL_VISC_OUTPUTS                                                \
  {"T", "K", "oil temperature at the heat port"},                              \
      {"mu", "Pa*s", "viscosity at that temperature"}, {                       \
    "P_heat", "W", "dissipated power, delivered to the heat port's node"       \
  }

/* mu(T) for the base viscosity mu_ref and the appended parameters tv
 * (tv[DM_TV_T_REF], ...); optional dmu/dT. +inf at T <= T_eta. */
double dm_thermal_visc_mu(const double *tv, double mu_ref, double T,
                          double *dmu_dT);
/* Checks the appended parameters (T_eta < T_ref); the message names the
 * parameter. */
int dm_thermal_visc_check(const double *tv, dm_error *err);

/* A two-port restriction a -> b passing Q(dp, T) with g = dQ/ddp and
 * h = dQ/dT, whose local unknowns are (p_a, p_b, T_heat): the residual
 * and the 3x3 Jacobian block. F[2] = -dp Q. */
static inline void dm_thermal_2port_residual(double dp, double Q, double *F) {
  F[0] = Q;
  F[1] = -Q;
  F[2] = -dp * Q;
}
static inline void dm_thermal_2port_jacobian(double dp, double Q, double g,
                                             double h, double *J) {
  J[0] = g;
  J[1] = -g;
  J[2] = h;
  J[3] = -g;
  J[4] = g;
  J[5] = -h;
  J[6] = -(Q + dp * g);
  J[7] = Q + dp * g;
  J[8] = -dp * h;
}

#endif

/* Damper oil properties, for hydraulic components (not a component type).
 *
 * Temperature (monotube thesis, section 3.1.1, after Skackauskas et al.):
 *   density    rho(T) = rho_ref / (1 + alpha_T (T - T_rho))       Eq. 3.2
 *   viscosity  mu(T)  = mu_0 exp(B / (T - T_eta)),  B = E_0 / R   Eq. 3.1
 * Eq. 3.1 is the Vogel(-Fulcher-Tammann) law: T_eta is the Vogel
 * temperature (below every operating temperature, where the law would
 * diverge), mu_0 the high-temperature limit. The struct holds the
 * viscosity mu_ref at T_mu instead of mu_0, so that a data-sheet value is
 * reproduced exactly: mu_0 = mu_ref exp(-B / (T_mu - T_eta)).
 *
 * Pressure: the oil is a mixture of liquid, free (entrained) air and,
 * below the vapour / gas-release pressure, vapour. Its volume per unit
 * volume of pure liquid at (p_ref, T),
 *   v(p) = v_liq(p) + v_air(p) + v_vap(p),
 *   v_liq = exp(-(p - p_ref) / K_liq)               constant liquid modulus
 *   v_air = a0 theta(p) (P(p_ref) / P(p))^(1/n)     polytropic free air,
 *           a0 = x_air / (1 - x_air),               x_air at p_ref
 *           P(p) = (d + sqrt(d^2 + w^2)) / 2,  d = p - p_vap, w = dp_cav
 *           (the air's partial pressure p - p_vap, kept positive)
 *           theta = 1 - smoothstep((p - p_ref)/(p_dis - p_ref)): the air
 *           dissolves between p_ref and p_dis (p_dis = 0: never)
 *   v_vap = softplus((p_vap - p) / w)               vapour below p_vap
 * gives the mixture density rho_mix = rho / v (air mass neglected) and the
 * effective bulk modulus K_eff = -v / (dv/dp). Every term is smooth and
 * finite for every real p, and dv/dp < 0 everywhere, so K_eff > 0: it is
 * K_liq for pure oil well above p_vap, about n (p - p_vap) / x for free air
 * fraction x at low pressure, and collapses to about w when vapour fills
 * the volume, so a chamber pulled below p_vap grows vapour while its
 * pressure stays within a few w of p_vap.
 * Model after MathWorks Simscape, "Isothermal Liquid Modeling Options"
 * (entrained air, air dissolution between p_0 and p_c); H. E. Merritt,
 * Hydraulic Control Systems (1967), ch. 2 (effective bulk modulus of oil
 * with entrained air). See docs/components/oil.md. */
#ifndef DM_OIL_H
#define DM_OIL_H

#include "dm_error.h"

typedef struct dm_oil {
  /* temperature (Eqs. 3.1, 3.2) */
  double rho_ref; /* density at T_rho and p_ref [kg/m^3] */
  double T_rho;   /* reference temperature of rho_ref [K] */
  double alpha_T; /* volumetric thermal expansion coefficient [1/K] */
  double mu_ref;  /* dynamic viscosity at T_mu [Pa*s] */
  double T_mu;    /* reference temperature of mu_ref [K] */
  double B_mu;    /* Vogel constant E_0 / R [K] */
  double T_eta;   /* Vogel temperature [K], below every use */
  /* pressure (mixture model) */
  double K_liq;  /* bulk modulus of the pure liquid [Pa] */
  double p_ref;  /* reference pressure of x_air and of v_liq = 1 [Pa] */
  double x_air;  /* free-air volume fraction of the mixture at p_ref, [0,1) */
  double n_air;  /* polytropic index of the free air (1 isothermal) */
  double p_dis;  /* all free air dissolved above this [Pa]; 0: never */
  double p_vap;  /* vapour / gas-release pressure [Pa] */
  double dp_cav; /* width of the cavitation regularisation [Pa] */
} dm_oil;

/* Defaults: the shim-valve paper's oil (860 kg/m^3, 0.017 Pa*s at 25 C),
 * alpha_T 7e-4 1/K, Vogel B 1050 K and T_eta 120 K (a light damper oil:
 * mu(40 C)/mu(25 C) = 0.63, mu(100 C)/mu(25 C) = 0.17), pure oil
 * K_liq 1.5e9 Pa, p_ref 101325 Pa, no free air (x_air 0, n_air 1, no
 * dissolution), p_vap 2000 Pa, dp_cav 100 Pa. */
void dm_oil_defaults(dm_oil *o);
/* The viscosity defaults as constants, for parameter tables (the thermal
 * restrictions, thermal_visc.h). */
#define DM_OIL_MU_REF 0.017 /* Pa*s at DM_OIL_T_MU */
#define DM_OIL_T_MU 298.15  /* K, 25 C */
#define DM_OIL_B_MU 1050.0  /* K */
#define DM_OIL_T_ETA 120.0  /* K */
/* Checks every field; the message names the field (struct name). */
int dm_oil_check(const dm_oil *o, dm_error *err);

/* Eq. 3.2; optional drho/dT. */
double dm_oil_density(const dm_oil *o, double T, double *drho_dT);
/* Eq. 3.1; optional dmu/dT. For T <= T_eta it returns +inf. */
double dm_oil_viscosity(const dm_oil *o, double T, double *dmu_dT);
/* The prefactor mu_0 of Eq. 3.1 implied by mu_ref at T_mu. */
double dm_oil_mu0(const dm_oil *o);

/* The mixture at pressure p: volume per unit volume of pure liquid at
 * p_ref, its terms, its liquid volume fraction phi = v_liq / v and its
 * compressibility c = -(dv/dp) / v = 1 / K_eff, with derivatives in p.
 * phi and c are computed without cancellation: for pure oil well above
 * p_vap they are exactly 1 and 1/K_liq, independent of p to the last bit
 * (what a finite-difference Jacobian check needs). */
typedef struct dm_oil_state {
  double v, dv, d2v; /* v [1], dv/dp [1/Pa], d2v/dp2 [1/Pa^2] */
  double v_liq, v_air, v_vap;
  double phi, dphi; /* liquid volume fraction [1] and d/dp [1/Pa] */
  double c, dc;     /* compressibility 1/K_eff [1/Pa] and d/dp [1/Pa^2] */
} dm_oil_state;
void dm_oil_volume(const dm_oil *o, double p, dm_oil_state *s);

/* Effective bulk modulus K_eff = -v/(dv/dp) [Pa]; optional dK/dp [1]. */
double dm_oil_bulk_modulus(const dm_oil *o, double p, double *dK_dp);
/* rho_mix(p) / rho_liquid(p_ref) = 1/v; optional first and second
 * derivatives in p. */
double dm_oil_density_ratio(const dm_oil *o, double p, double *dr, double *d2r);
/* Volume fraction of free gas (air and vapour) in the mixture, [0, 1). */
double dm_oil_gas_fraction(const dm_oil *o, double p);

#endif

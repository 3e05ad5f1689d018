/* Flow laws shared by hydraulic components (orifices, valve gaps, bleeds).
 *
 * Sharp-edged orifice with a smooth laminar region:
 *   Q = c dp / (dp^2 + dp_cr^2)^(1/4),   c = Cd A sqrt(2/rho),
 *   dp_cr = rho/2 (v_cr/Cd)^2,  v_cr = Re_cr mu / (rho D_h),
 *   D_h = sqrt(4 A / pi).
 * For |dp| >> dp_cr it is the turbulent law Cd A sqrt(2|dp|/rho) sign(dp);
 * near dp = 0 it is laminar with the finite slope c / sqrt(dp_cr).
 * See docs/components/orifice.md. */
#ifndef DM_FLOW_LAW_H
#define DM_FLOW_LAW_H

typedef struct dm_orifice_law {
  double Cd;    /* discharge coefficient, (0, 1] */
  double rho;   /* density [kg/m^3] */
  double mu;    /* dynamic viscosity [Pa*s] */
  double Re_cr; /* critical Reynolds number of the transition */
} dm_orifice_law;

/* c [m^3/s/Pa^0.5] and dp_cr [Pa] for flow area A > 0. */
void dm_orifice_coef(const dm_orifice_law *law, double A, double *c,
                     double *dp_cr);
/* Q(dp) through area A; optional derivatives dQ/ddp and dQ/dA (for
 * variable areas: valve lifts, needles). For A <= 0 the flow and its
 * derivatives are 0. */
double dm_orifice_flow(const dm_orifice_law *law, double A, double dp,
                       double *dQ_ddp, double *dQ_dA);
/* The same with dQ/dmu as well (optional; for viscosities that follow a
 * temperature). mu enters only through dp_cr, which is proportional to
 * mu^2: the turbulent law does not feel it, the laminar one is 1/mu. */
double dm_orifice_flow_mu(const dm_orifice_law *law, double A, double dp,
                          double *dQ_ddp, double *dQ_dA, double *dQ_dmu);

/* Volume flow at the upstream pressure for a restriction's Q. The
 * hydraulic through variable is mass flow / rho_ref (piston_chamber: the
 * oil mass changes by rho_ref Q), so the volume the flow occupies at the
 * upstream pressure p_up (p_a for Q >= 0, else p_b) is
 *   Qv = Q rho_ref / rho(p_up) = Q v(p_up),
 * v the mixture volume of oil.h with its defaults (pure oil, K_liq
 * 1.5 GPa, p_ref 101325 Pa, vapour below 2 kPa): the law of a default
 * piston_chamber. Continuous at Q = 0. Restrictions hold no oil of their
 * own; for another oil take v from the chamber (V rho / m). */
double dm_flow_volume(double Q, double p_a, double p_b);

/* The output row of it, appended at the end of each restriction's table. */
#define DM_FLOW_QV_OUTPUT                                                      \
  {                                                                            \
    "Qv", "m^3/s",                                                             \
        "volume flow at the upstream pressure, Q rho_ref / rho(p_up) (pure "   \
        "oil, K 1.5 GPa): Qv dp is the dissipated power"                       \
  }

#endif

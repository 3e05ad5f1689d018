/* Temperature-dependent viscosity of the thermal restrictions: see
 * thermal_visc.h. */
#include "thermal_visc.h"

double dm_thermal_visc_mu(const double *tv, double mu_ref, double T,
                          double *dmu_dT) {
  dm_oil o;
  dm_oil_defaults(&o);
  o.mu_ref = mu_ref;
  o.T_mu = tv[DM_TV_T_REF];
  o.B_mu = tv[DM_TV_B_MU];
  o.T_eta = tv[DM_TV_T_ETA];
  return dm_oil_viscosity(&o, T, dmu_dT);
}

int dm_thermal_visc_check(const double *tv, dm_error *err) {
  const double T_ref = tv[DM_TV_T_REF], B = tv[DM_TV_B_MU];
  const double T_eta = tv[DM_TV_T_ETA];
  if (!(isfinite(T_ref) && T_ref > 0.0))
    return dm_error_set(err, DM_EINPUT,
                        "parameter T_ref must be finite and > 0 (got %g K)",
                        T_ref);
  if (!(isfinite(B) && B >= 0.0))
    return dm_error_set(err, DM_EINPUT,
                        "parameter B_mu must be finite and >= 0 (got %g K)", B);
  if (!(isfinite(T_eta) && T_eta >= 0.0 && T_eta < T_ref))
    return dm_error_set(err, DM_EINPUT,
                        "parameter T_eta = %g K must be >= 0 and below T_ref "
                        "= %g K (the viscosity law diverges at T_eta)",
                        T_eta, T_ref);
  return DM_OK;
}

#include "flow_law.h"

#include "oil.h"

#include <math.h>
#include <stddef.h>

static const double flow_law_pi = 3.14159265358979323846;

void dm_orifice_coef(const dm_orifice_law *law, double A, double *c,
                     double *dp_cr) {
  const double D_h = sqrt(4.0 * A / flow_law_pi);
  const double v_cr = law->Re_cr * law->mu / (law->rho * D_h);
  const double u = v_cr / law->Cd;
  *c = law->Cd * A * sqrt(2.0 / law->rho);
  *dp_cr = 0.5 * law->rho * u * u;
}

/* With r = hypot(dp, dp_cr):
 *   dQ/ddp = c (dp^2/2 + dp_cr^2) / r^(5/2),
 *   dQ/dA  = Q/A + c dp dp_cr^2 / (2 A r^(5/2))   (dp_cr is proportional
 *   to 1/A through D_h), i.e. Q/A + (c/2A) (dp/r) (dp_cr/r)^2 sqrt(r).
 *   Written with dp/r and dp_cr/r so that nothing overflows. */
double dm_orifice_flow(const dm_orifice_law *law, double A, double dp,
                       double *dQ_ddp, double *dQ_dA) {
  return dm_orifice_flow_mu(law, A, dp, dQ_ddp, dQ_dA, NULL);
}

/* dQ/dmu = dQ/ddp_cr * 2 dp_cr / mu = -c dp dp_cr^2 / (mu r^(5/2))
 *        = -(c/mu) (dp/r) (dp_cr/r)^2 sqrt(r). */
double dm_orifice_flow_mu(const dm_orifice_law *law, double A, double dp,
                          double *dQ_ddp, double *dQ_dA, double *dQ_dmu) {
  if (!(A > 0.0)) {
    if (dQ_ddp)
      *dQ_ddp = 0.0;
    if (dQ_dA)
      *dQ_dA = 0.0;
    if (dQ_dmu)
      *dQ_dmu = 0.0;
    return 0.0;
  }
  double c, dp_cr;
  dm_orifice_coef(law, A, &c, &dp_cr);
  const double r = hypot(dp, dp_cr);
  const double sr = sqrt(r);
  const double a = dp / r, b = dp_cr / r;
  const double Q = c * dp / sr;
  if (dQ_ddp)
    *dQ_ddp = c * (0.5 * a * a + b * b) / sr;
  if (dQ_dA)
    /* a b^2 sqrt(r) = dp dp_cr^2 / r^(5/2) */
    *dQ_dA = Q / A + 0.5 * c * a * b * b * sr / A;
  if (dQ_dmu)
    *dQ_dmu = -c * a * b * b * sr / law->mu;
  return Q;
}

double dm_flow_volume(double Q, double p_a, double p_b) {
  dm_oil o;
  dm_oil_defaults(&o);
  return Q / dm_oil_density_ratio(&o, Q >= 0.0 ? p_a : p_b, NULL, NULL);
}

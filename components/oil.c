/* Damper oil properties: see oil.h and docs/components/oil.md. */
#include "oil.h"

#include <math.h>

#include "smooth_floor.h"

void dm_oil_defaults(dm_oil *o) {
  o->rho_ref = 860.0;
  o->T_rho = 298.15;
  o->alpha_T = 7e-4;
  o->mu_ref = DM_OIL_MU_REF;
  o->T_mu = DM_OIL_T_MU;
  o->B_mu = DM_OIL_B_MU;
  o->T_eta = DM_OIL_T_ETA;
  o->K_liq = 1.5e9;
  o->p_ref = 101325.0;
  o->x_air = 0.0;
  o->n_air = 1.0;
  o->p_dis = 0.0;
  o->p_vap = 2000.0;
  o->dp_cav = 100.0;
}

static int oil_positive(double v, const char *name, const char *unit,
                        dm_error *err) {
  if (isfinite(v) && v > 0.0)
    return DM_OK;
  return dm_error_set(err, DM_EINPUT,
                      "oil %s must be finite and > 0 (got %g %s)", name, v,
                      unit);
}

int dm_oil_check(const dm_oil *o, dm_error *err) {
  int rc;
  if ((rc = oil_positive(o->rho_ref, "rho_ref", "kg/m^3", err)) ||
      (rc = oil_positive(o->T_rho, "T_rho", "K", err)) ||
      (rc = oil_positive(o->mu_ref, "mu_ref", "Pa*s", err)) ||
      (rc = oil_positive(o->T_mu, "T_mu", "K", err)) ||
      (rc = oil_positive(o->K_liq, "K_liq", "Pa", err)) ||
      (rc = oil_positive(o->p_ref, "p_ref", "Pa", err)) ||
      (rc = oil_positive(o->n_air, "n_air", "1", err)) ||
      (rc = oil_positive(o->dp_cav, "dp_cav", "Pa", err)))
    return rc;
  if (!(isfinite(o->alpha_T) && o->alpha_T >= 0.0))
    return dm_error_set(err, DM_EINPUT,
                        "oil alpha_T must be finite and >= 0 (got %g 1/K)",
                        o->alpha_T);
  if (!(isfinite(o->B_mu) && o->B_mu >= 0.0))
    return dm_error_set(err, DM_EINPUT,
                        "oil B_mu must be finite and >= 0 (got %g K)", o->B_mu);
  if (!(isfinite(o->T_eta) && o->T_eta >= 0.0 && o->T_eta < o->T_mu))
    return dm_error_set(err, DM_EINPUT,
                        "oil T_eta must be >= 0 and below T_mu = %g K (got %g "
                        "K)",
                        o->T_mu, o->T_eta);
  if (!(isfinite(o->x_air) && o->x_air >= 0.0 && o->x_air < 1.0))
    return dm_error_set(err, DM_EINPUT, "oil x_air must be in [0, 1) (got %g)",
                        o->x_air);
  if (!(isfinite(o->p_dis) && (o->p_dis == 0.0 || o->p_dis > o->p_ref)))
    return dm_error_set(err, DM_EINPUT,
                        "oil p_dis must be 0 (no dissolution) or above p_ref "
                        "= %g Pa (got %g Pa)",
                        o->p_ref, o->p_dis);
  if (!isfinite(o->p_vap) || o->p_vap >= o->p_ref)
    return dm_error_set(err, DM_EINPUT,
                        "oil p_vap must be finite and below p_ref = %g Pa "
                        "(got %g Pa)",
                        o->p_ref, o->p_vap);
  return DM_OK;
}

double dm_oil_density(const dm_oil *o, double T, double *drho_dT) {
  const double den = 1.0 + o->alpha_T * (T - o->T_rho);
  const double rho = o->rho_ref / den;
  if (drho_dT)
    *drho_dT = -rho * o->alpha_T / den;
  return rho;
}

double dm_oil_mu0(const dm_oil *o) {
  return o->mu_ref * exp(-o->B_mu / (o->T_mu - o->T_eta));
}

double dm_oil_viscosity(const dm_oil *o, double T, double *dmu_dT) {
  const double a = T - o->T_eta;
  if (!(a > 0.0)) {
    if (dmu_dT)
      *dmu_dT = -HUGE_VAL;
    return HUGE_VAL;
  }
  /* mu_0 exp(B/a), written relative to mu_ref so that mu(T_mu) = mu_ref
   * to the last bit. */
  const double mu =
      o->mu_ref * exp(o->B_mu * (1.0 / a - 1.0 / (o->T_mu - o->T_eta)));
  if (dmu_dT)
    *dmu_dT = -mu * o->B_mu / (a * a);
  return mu;
}

/* Partial pressure of the free air, P = (d + sqrt(d^2 + w^2)) / 2 with
 * d = p - p_vap: P ~ d for d >> w, P ~ w^2 / (4|d|) for d << -w, always
 * > 0. dP/dp = P/R, R = sqrt(d^2 + w^2). Computed without cancellation
 * for d < 0 as w^2 / (2 (R - d)). */
static double oil_air_pressure(double d, double w, double *R) {
  const double r = hypot(d, w);
  *R = r;
  return d >= 0.0 ? 0.5 * (d + r) : 0.5 * w * w / (r - d);
}

/* Fraction theta(p) of the free air not dissolved: 1 up to p_ref, 0 from
 * p_dis on, a quintic smoothstep (C2) in between. */
static double oil_theta(const dm_oil *o, double p, double *dth, double *d2th) {
  *dth = 0.0;
  *d2th = 0.0;
  if (o->p_dis <= o->p_ref)
    return 1.0;
  const double D = o->p_dis - o->p_ref;
  const double t = (p - o->p_ref) / D;
  if (t <= 0.0)
    return 1.0;
  if (t >= 1.0)
    return 0.0;
  const double u = 1.0 - t;
  *dth = -30.0 * t * t * u * u / D;
  *d2th = -60.0 * t * u * (1.0 - 2.0 * t) / (D * D);
  return 1.0 - t * t * t * (10.0 + t * (-15.0 + 6.0 * t));
}

void dm_oil_volume(const dm_oil *o, double p, dm_oil_state *s) {
  const double K = o->K_liq, w = o->dp_cav;
  /* liquid */
  const double vl = exp(-(p - o->p_ref) / K);
  /* free air: va, dva, d2va */
  double va = 0.0, dva = 0.0, d2va = 0.0;
  if (o->x_air > 0.0) {
    const double a0 = o->x_air / (1.0 - o->x_air), n = o->n_air;
    double R, R0;
    const double P = oil_air_pressure(p - o->p_vap, w, &R);
    const double P0 = oil_air_pressure(o->p_ref - o->p_vap, w, &R0);
    const double g = pow(P0 / P, 1.0 / n);
    const double dg = -g / (n * R);
    const double d2g = g / (n * R * R) * (1.0 / n + (p - o->p_vap) / R);
    double dth, d2th;
    const double th = oil_theta(o, p, &dth, &d2th);
    va = a0 * th * g;
    dva = a0 * (dth * g + th * dg);
    d2va = a0 * (d2th * g + 2.0 * dth * dg + th * d2g);
  }
  /* vapour */
  const double z = (o->p_vap - p) / w;
  const double vv = dm_softplus(z), sg = dm_logistic(z);
  const double dvv = -sg / w, d2vv = sg * (1.0 - sg) / (w * w);
  /* gas volume vg and gas compliance gc = -dvg/dp >= 0 */
  const double vg = va + vv, gc = -(dva + dvv), dgc = -(d2va + d2vv);
  const double v = vl + vg;
  /* phi = vl / v; c = phi / K + gc / v; c - 1/K = (gc - vg/K) / v */
  const double phi = 1.0 / (1.0 + vg / vl);
  const double c = phi / K + gc / v;
  const double dphi = phi * (gc - vg / K) / v;
  const double dc = dphi / K + dgc / v + gc * c / v;
  s->v = v;
  s->dv = -c * v;
  s->d2v = -v * (dc - c * c);
  s->v_liq = vl;
  s->v_air = va;
  s->v_vap = vv;
  s->phi = phi;
  s->dphi = dphi;
  s->c = c;
  s->dc = dc;
}

double dm_oil_bulk_modulus(const dm_oil *o, double p, double *dK_dp) {
  dm_oil_state s;
  dm_oil_volume(o, p, &s);
  if (dK_dp)
    *dK_dp = -s.dc / (s.c * s.c);
  return 1.0 / s.c;
}

double dm_oil_density_ratio(const dm_oil *o, double p, double *dr,
                            double *d2r) {
  dm_oil_state s;
  dm_oil_volume(o, p, &s);
  const double r = 1.0 / s.v;
  if (dr)
    *dr = -s.dv * r * r;
  if (d2r)
    *d2r = (2.0 * s.dv * s.dv * r - s.d2v) * r * r;
  return r;
}

double dm_oil_gas_fraction(const dm_oil *o, double p) {
  dm_oil_state s;
  dm_oil_volume(o, p, &s);
  return (s.v_air + s.v_vap) / s.v;
}

/* Friction laws: Stribeck curve, regularized Coulomb, LuGre. See
 * friction.h and docs/components/friction.md. */
#include "friction.h"

#include <math.h>

dm_friction_law dm_friction_from_params(const double *p) {
  return (dm_friction_law){.model = (int)p[DM_FRICTION_P_MODEL],
                           .Fc = p[DM_FRICTION_P_FC],
                           .Fs = p[DM_FRICTION_P_FS],
                           .vs = p[DM_FRICTION_P_VS],
                           .sigma2 = p[DM_FRICTION_P_SIGMA2],
                           .v_eps = p[DM_FRICTION_P_V_EPS],
                           .sigma0 = p[DM_FRICTION_P_SIGMA0],
                           .sigma1 = p[DM_FRICTION_P_SIGMA1],
                           .v_abs = p[DM_FRICTION_P_V_ABS],
                           .shape = (int)p[DM_FRICTION_P_STRIBECK]};
}

int dm_friction_check(const dm_friction_law *law, dm_error *err) {
  if (law->shape != DM_STRIBECK_GAUSS && law->shape != DM_STRIBECK_EXP)
    return dm_error_set(err, DM_EINPUT,
                        "parameter stribeck must be 0 (Gaussian) or 1 "
                        "(exponential) (got %d)",
                        law->shape);
  if (law->model != DM_FRICTION_REGULARIZED && law->model != DM_FRICTION_LUGRE)
    return dm_error_set(err, DM_EINPUT,
                        "parameter model must be 0 (regularized) or 1 "
                        "(LuGre) (got %d)",
                        law->model);
  const struct {
    const char *name;
    double v;
    int positive; /* 1: > 0, 0: >= 0 */
  } chk[] = {
      {"Fc", law->Fc, law->model == DM_FRICTION_LUGRE},
      {"Fs", law->Fs, 0},
      {"vs", law->vs, 1},
      {"sigma2", law->sigma2, 0},
      {"v_eps", law->v_eps, 1},
      {"sigma0", law->sigma0, 1},
      {"sigma1", law->sigma1, 0},
      {"v_abs", law->v_abs, 1},
  };
  for (size_t k = 0; k < sizeof chk / sizeof chk[0]; k++) {
    const double v = chk[k].v;
    if (!isfinite(v) || v < 0.0 || (chk[k].positive && !(v > 0.0)))
      return dm_error_set(
          err, DM_EINPUT, "parameter %s must be finite and %s 0 (got %g)%s",
          chk[k].name, chk[k].positive ? ">" : ">=", v,
          k == 0 && chk[k].positive ? "; the LuGre model divides by g(v) >= Fc"
                                    : "");
  }
  if (law->Fs < law->Fc)
    return dm_error_set(err, DM_EINPUT,
                        "parameter Fs (static friction, %g N) must be >= Fc "
                        "(Coulomb friction, %g N)",
                        law->Fs, law->Fc);
  return DM_OK;
}

double dm_friction_stribeck(const dm_friction_law *law, double v,
                            double *dg_dv) {
  if (law->shape == DM_STRIBECK_EXP) {
    const double a = fabs(v) / law->vs;
    if (a > DM_FRICTION_STRIBECK_CUT) {
      if (dg_dv)
        *dg_dv = 0.0;
      return law->Fc;
    }
    const double e = exp(-a);
    if (dg_dv) /* sign(v), 0 at the kink v = 0 */
      *dg_dv = (law->Fs - law->Fc) * e / law->vs *
               (v > 0.0   ? -1.0
                : v < 0.0 ? 1.0
                          : 0.0);
    return law->Fc + (law->Fs - law->Fc) * e;
  }
  const double u = v / law->vs;
  /* Beyond u^2 = 36 the Stribeck term is below 2.3e-16 (Fs - Fc): g is
   * Fc to double precision, and exactly so (no derivative of pure
   * rounding noise). */
  if (u * u > DM_FRICTION_STRIBECK_CUT) {
    if (dg_dv)
      *dg_dv = 0.0;
    return law->Fc;
  }
  const double e = exp(-u * u);
  if (dg_dv)
    *dg_dv = (law->Fs - law->Fc) * e * (-2.0 * u / law->vs);
  return law->Fc + (law->Fs - law->Fc) * e;
}

void dm_friction_eval_at(const dm_friction_law *law, double v, double z,
                         dm_friction_eval *out) {
  double dg;
  const double g = dm_friction_stribeck(law, v, &dg);
  if (law->model == DM_FRICTION_REGULARIZED) {
    const double th = tanh(v / law->v_eps);
    out->f = g * th + law->sigma2 * v;
    out->df_dv = dg * th + g * (1.0 - th * th) / law->v_eps + law->sigma2;
    out->df_dz = 0.0;
    out->zdot = out->dzdot_dv = out->dzdot_dz = 0.0;
    return;
  }
  /* LuGre: z' = v - a(v) z with a = sigma0 |v|~ / g. */
  const double av = hypot(v, law->v_abs);
  const double dav = v / av;
  const double a = law->sigma0 * av / g;
  const double da = law->sigma0 * (dav * g - av * dg) / (g * g);
  out->zdot = v - a * z;
  out->dzdot_dv = 1.0 - da * z;
  out->dzdot_dz = -a;
  out->f = law->sigma0 * z + law->sigma1 * out->zdot + law->sigma2 * v;
  out->df_dv = law->sigma1 * out->dzdot_dv + law->sigma2;
  out->df_dz = law->sigma0 + law->sigma1 * out->dzdot_dz;
}

double dm_friction_z_steady(const dm_friction_law *law, double v) {
  if (law->model != DM_FRICTION_LUGRE)
    return 0.0;
  const double g = dm_friction_stribeck(law, v, NULL);
  return g * v / (law->sigma0 * hypot(v, law->v_abs));
}

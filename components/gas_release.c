/* gas_release: air coming out of solution in the oil of a chamber below its
 * saturation pressure, and dissolving back slowly above it (Henry's law
 * with first-order release and absorption rates).
 *
 * Local unknowns: y[0] = p [Pa] (port a, the chamber's node), y[1] = G
 * [m^3], the free gas volume measured at p_ref.
 *   R(p, G) = k_rel ramp(p_rel - p) - G ramp(p - p_rel) / (p_ref tau_abs),
 *             k_rel = V_l / (p_ref tau_rel),  ramp = dm_smooth_ramp (C2)
 *   F[1]    = G' - R(p, G)
 *   Vg      = G e(p),  e = (p_ref / pf)^(1/n),  pf = floor(p) >= p_min
 *   F[0]    = -d(r Vg)/dt,  r = 1/v(p) (the chamber's oil, oil.h)
 * The gas takes Vg of the chamber's volume V, so the oil holds V - Vg: the
 * chamber writes d(r V)/dt, this type -d(r Vg)/dt, and their sum on the
 * node is the rate of the oil mass rho r (V - Vg) / rho. F[0] < 0 while
 * the gas grows: it pushes oil out of the node. See
 * docs/components/gas_release.md. Never allocates, never prints. */
#include <math.h>

#include "dm_component.h"
#include "oil.h"
#include "smooth_floor.h"
#include "smooth_step.h"

enum {
  GR_P_REL,
  GR_V_L,
  GR_TAU_REL,
  GR_TAU_ABS,
  GR_P_REF,
  GR_N,
  GR_G0,
  GR_W,
  GR_P_MIN,
  GR_K,
  GR_P_VAP,
  GR_DP_CAV,
  GR_NPARAMS
};

static const dm_port_def gas_release_ports[] = {
    {"a", DM_HYDRAULIC, DM_PORT_DERIV,
     "the chamber's node; the gas takes part of its volume (p' appears)"},
};

static const dm_param_def gas_release_params[] = {
    DM_REAL_REQ_POS("p_rel", "Pa",
                    "release (saturation) pressure [Pa], absolute: gas comes "
                    "out below it and dissolves above it; 0.5-0.95 bar for "
                    "oil saturated with air at the atmosphere"),
    DM_REAL_REQ_POS("V_l", "m^3",
                    "volume of the oil the gas comes out of [m^3]: the "
                    "chamber's"),
    DM_REAL_REQ_POS("tau_rel", "s",
                    "release time constant [s]: at p_ref of undersaturation "
                    "(p_rel - p = p_ref) gas comes out at V_l/tau_rel"),
    DM_REAL_REQ_POS("tau_abs", "s",
                    "absorption time constant [s]: at p_ref of "
                    "oversaturation the free gas dissolves at G/tau_abs"),
    DM_REAL_POS("p_ref", "Pa", 101325.0,
                "reference pressure of G and of the oil's volume [Pa] (the "
                "chamber's p_ref)"),
    {"n", "1", 1.0, 1.0, 1.67,
     "polytropic index of the bubbles [1]: 1 isothermal (small bubbles), 1.4 "
     "adiabatic",
     DM_PARAM_REAL, 0u},
    DM_REAL("G0", "m^3", 0.0, 0.0, HUGE_VAL,
            "initial free gas volume at p_ref [m^3]"),
    {"w", "1", 0.01, 0.0, 0.25,
     "width of the release/absorption switch as a fraction of p_rel [1], "
     "in (0, 0.25]: both rates are exact outside p_rel (1 +- w)",
     DM_PARAM_REAL, DM_PARAM_MIN_OPEN},
    DM_REAL_POS("p_min", "Pa", 1000.0,
                "floor of the pressure the bubbles see [Pa], below p_rel: "
                "keeps Vg finite as p falls to 0 (acts below about 4.5 "
                "p_min)"),
    DM_REAL_POS("K", "Pa", 1.5e9,
                "bulk modulus of the chamber's liquid oil [Pa] (the "
                "chamber's K)"),
    DM_REAL("p_vap", "Pa", 2000.0, 0.0, HUGE_VAL,
            "the chamber's vapour pressure [Pa] (its p_vap)"),
    DM_REAL_POS("dp_cav", "Pa", 100.0,
                "the chamber's cavitation width [Pa] (its dp_cav)"),
};
_Static_assert(sizeof gas_release_params / sizeof gas_release_params[0] ==
                   GR_NPARAMS,
               "gas_release parameter table out of step with its enum");

static const dm_var_def gas_release_vars[] = {
    {"G", "m^3", 1, 1e-6, "free gas volume measured at p_ref [m^3]"},
};

static const dm_output_def gas_release_outputs[] = {
    {"G", "m^3", "free gas volume measured at p_ref"},
    {"Vg", "m^3", "free gas volume at the chamber's pressure"},
    {"rate", "m^3/s", "net release rate dG/dt (absorption < 0), at p_ref"},
    {"Q", "m^3/s",
     "flow into the component at a, -d(Vg/v)/dt: < 0 while the gas grows"},
};

/* The chamber's oil, without free air (this type is the free gas). */
static void gas_release_oil(const double *p, dm_oil *o) {
  dm_oil_defaults(o);
  o->K_liq = p[GR_K];
  o->p_ref = p[GR_P_REF];
  o->x_air = 0.0;
  o->p_vap = p[GR_P_VAP];
  o->dp_cav = p[GR_DP_CAV];
}

static int gas_release_setup(dm_instance *inst, dm_builder *b, dm_error *err) {
  const double *p = inst->p;
  for (int k = 0; k < GR_NPARAMS; k++)
    if (!isfinite(p[k]))
      return dm_error_set(err, DM_EINPUT, "parameter %s must be finite",
                          gas_release_params[k].name);
  if (!(p[GR_P_MIN] < p[GR_P_REL]))
    return dm_error_set(err, DM_EINPUT,
                        "parameter p_min = %g Pa must be below p_rel = %g Pa",
                        p[GR_P_MIN], p[GR_P_REL]);
  dm_oil o;
  gas_release_oil(p, &o);
  const int rc = dm_oil_check(&o, err);
  if (rc)
    return rc;
  return dm_builder_depends_dense(b, err);
}

/* The rate R(p, G) with dR/dp and dR/dG. */
static double gas_release_rate(const double *p, double P, double G, double *Rp,
                               double *RG) {
  const double h = p[GR_W] * p[GR_P_REL], pr = p[GR_P_REF];
  const double k_rel = p[GR_V_L] / (pr * p[GR_TAU_REL]);
  const double k_abs = 1.0 / (pr * p[GR_TAU_ABS]);
  double d_rel, d_abs;
  const double under = dm_smooth_ramp(p[GR_P_REL] - P, h, &d_rel, NULL);
  const double over = dm_smooth_ramp(P - p[GR_P_REL], h, &d_abs, NULL);
  if (Rp)
    *Rp = -k_rel * d_rel - G * k_abs * d_abs;
  if (RG)
    *RG = -k_abs * over;
  return k_rel * under - G * k_abs * over;
}

static int gas_release_init(dm_instance *inst, double t0, double *y, double *yp,
                            dm_error *err) {
  (void)t0;
  (void)err;
  y[1] = inst->p[GR_G0];
  /* y[0] holds the chamber's initial pressure by the second pass */
  yp[1] = gas_release_rate(inst->p, y[0], y[1], NULL, NULL);
  return DM_OK;
}

/* The gas's volume per unit G at p, e(p) = (p_ref/pf)^(1/n), with the
 * first two p-derivatives, and the oil's density ratio r = 1/v with its
 * two p-derivatives (dr = c r, d2r = (c' + c^2) r). */
typedef struct gas_release_state {
  double e, de, d2e;
  double r, dr, d2r;
} gas_release_state;

static void gas_release_state_at(const double *p, double P,
                                 gas_release_state *s) {
  double f1, f2;
  const double pf = dm_volume_floor(P, p[GR_P_MIN], &f1, &f2);
  const double m = 1.0 / p[GR_N];
  const double e = pow(p[GR_P_REF] / pf, m);
  const double e1 = -m * e / pf;                   /* de/dpf */
  const double e2 = m * (m + 1.0) * e / (pf * pf); /* d2e/dpf2 */
  s->e = e;
  s->de = e1 * f1;
  s->d2e = e2 * f1 * f1 + e1 * f2;
  dm_oil o;
  gas_release_oil(p, &o);
  dm_oil_state os;
  dm_oil_volume(&o, P, &os);
  s->r = 1.0 / os.v;
  s->dr = os.c * s->r;
  s->d2r = (os.dc + os.c * os.c) * s->r;
}

/* The port flow -(A p' + B G') with A = d(r Vg)/dp, B = d(r Vg)/dG. */
static double gas_release_flow(const gas_release_state *s, double G, double pp,
                               double Gp) {
  const double A = G * (s->dr * s->e + s->r * s->de);
  const double B = s->r * s->e;
  return -(A * pp + B * Gp);
}

static int gas_release_residual(dm_instance *inst, const dm_eval *ev,
                                double *F) {
  const double *p = inst->p;
  gas_release_state s;
  gas_release_state_at(p, ev->y[0], &s);
  F[0] = gas_release_flow(&s, ev->y[1], ev->yp[0], ev->yp[1]);
  F[1] = ev->yp[1] - gas_release_rate(p, ev->y[0], ev->y[1], NULL, NULL);
  return isfinite(F[0]) && isfinite(F[1]) ? 0 : 1;
}

static int gas_release_jacobian(dm_instance *inst, const dm_eval *ev, double cj,
                                double *J) {
  const double *p = inst->p;
  const double G = ev->y[1], pp = ev->yp[0], Gp = ev->yp[1];
  gas_release_state s;
  gas_release_state_at(p, ev->y[0], &s);
  const double AG = s.dr * s.e + s.r * s.de; /* dA/dG = dB/dp */
  const double A = G * AG, B = s.r * s.e;
  const double Ap = G * (s.d2r * s.e + 2.0 * s.dr * s.de + s.r * s.d2e);
  double Rp, RG;
  gas_release_rate(p, ev->y[0], G, &Rp, &RG);
  J[0] = -(Ap * pp + AG * Gp) - cj * A; /* dF0/dp */
  J[1] = -AG * pp - cj * B;             /* dF0/dG */
  J[2] = -Rp;                           /* dF1/dp */
  J[3] = cj - RG;                       /* dF1/dG */
  for (int k = 0; k < 4; k++)
    if (!isfinite(J[k]))
      return 1;
  return 0;
}

static int gas_release_output(dm_instance *inst, const dm_eval *ev,
                              double *out) {
  const double *p = inst->p;
  gas_release_state s;
  gas_release_state_at(p, ev->y[0], &s);
  out[0] = ev->y[1];
  out[1] = ev->y[1] * s.e;
  out[2] = gas_release_rate(p, ev->y[0], ev->y[1], NULL, NULL);
  out[3] = gas_release_flow(&s, ev->y[1], ev->yp[0], ev->yp[1]);
  return 0;
}

const dm_component_type dm_type_gas_release = {
    .abi_version = DM_ABI_VERSION,
    .name = "gas_release",
    .doc = "Air coming out of solution in a chamber's oil and dissolving "
           "back (Henry's law with first-order rates): below the release "
           "pressure p_rel free gas G (volume at p_ref) grows at V_l/tau_rel "
           "per p_ref of undersaturation, above it dissolves at G/tau_abs "
           "per p_ref of oversaturation. The gas takes Vg = G (p_ref/p)^(1/n) "
           "of the chamber's volume: put it on a piston_chamber's node (with "
           "x_air 0 and the same K, p_ref, p_vap, dp_cav) for a gas cushion "
           "that outlives the pressure drop.",
    .ports = gas_release_ports,
    .n_ports = sizeof gas_release_ports / sizeof gas_release_ports[0],
    .params = gas_release_params,
    .n_params = GR_NPARAMS,
    .vars = gas_release_vars,
    .n_vars = sizeof gas_release_vars / sizeof gas_release_vars[0],
    .outputs = gas_release_outputs,
    .n_outputs = sizeof gas_release_outputs / sizeof gas_release_outputs[0],
    .instance_size = 0,
    .setup = gas_release_setup,
    .init = gas_release_init,
    .residual = gas_release_residual,
    .jacobian = gas_release_jacobian,
    .output = gas_release_output,
};

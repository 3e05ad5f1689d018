/* piston_chamber: an oil volume with a moving wall (piston face), with
 * entrained air and cavitation (the oil model of oil.h).
 *
 * Local unknowns: y[0] = p [Pa] (port a), y[1] = x [m] (port x, the wall).
 *   V_raw = V0 + s A (x - x0),   V = floor(V_raw) >= V_dead (smooth)
 *   r(p)  = 1/v(p) = rho_mix(p) / rho,  c(p) = 1/K_eff(p)    (oil.h)
 *   F[0]  = d(r V)/dt = r (V_x x' + V c p')
 *           flow into the chamber [m^3/s] as mass / rho: the oil mass
 *           rho r V changes only by what flows in
 *   F[1]  = -(p - p_ext) V_x     force the node applies to the wall
 *                                = -(force of the oil on it)
 * with V_x = dV/dx = s A floor'(V_raw). See docs/components/piston_chamber.md.
 */
#include <math.h>

#include "dm_component.h"
#include "oil.h"
#include "smooth_floor.h"

enum {
  PC_A,
  PC_V0,
  PC_X0,
  PC_S,
  PC_V_DEAD,
  PC_P0,
  PC_P_EXT,
  PC_K,
  PC_X_AIR,
  PC_N_AIR,
  PC_P_REF,
  PC_P_DIS,
  PC_P_VAP,
  PC_DP_CAV,
  PC_RHO,
  PC_NPARAMS
};

static const dm_port_def piston_chamber_ports[] = {
    {"a", DM_HYDRAULIC, DM_PORT_DERIV,
     "the oil volume; its pressure p is a state (p' appears)"},
    {"x", DM_TRANSLATIONAL, DM_PORT_DERIV,
     "the moving wall (piston face); its velocity x' changes the volume"},
};

static const dm_param_def piston_chamber_params[] = {
    DM_REAL_POS("A", "m^2", 1e-3,
                "area of the moving wall [m^2] (1e-3: a 36 mm bore)"),
    DM_REAL_POS("V0", "m^3", 1e-4,
                "chamber volume at x = x0 [m^3] (keep it above 5 V_dead)"),
    DM_REAL("x0", "m", 0.0, -HUGE_VAL, HUGE_VAL,
            "wall position at which the volume is V0 [m]"),
    {"s", "1", 1.0, -1.0, 1.0,
     "direction [1]: +1 the volume grows as x grows, -1 it shrinks "
     "(V = V0 + s A (x - x0))",
     DM_PARAM_REAL, DM_PARAM_INTEGER},
    DM_REAL_POS("V_dead", "m^3", 1e-7,
                "dead volume [m^3]: the volume never falls below it (smooth "
                "floor; not an end stop)"),
    /* absolute: zero or below is no pressure an oil can hold */
    DM_REAL_POS("p0", "Pa", 1e5, "initial pressure [Pa] (absolute), > 0"),
    DM_REAL("p_ext", "Pa", 0.0, -HUGE_VAL, HUGE_VAL,
            "pressure on the other side of the wall, the force reference "
            "[Pa]; 0 = absolute (model every face of a piston)"),
    DM_REAL_POS("K", "Pa", 1.5e9,
                "bulk modulus of the pure liquid oil [Pa] (about 1.5e9 "
                "for mineral oil)"),
    {"x_air", "1", 0.0, 0.0, 0.99,
     "volume fraction of free (entrained) air at p_ref [1], in [0, 0.99]; "
     "0.001-0.01 is typical for a bled damper",
     DM_PARAM_REAL, 0u},
    {"n_air", "1", 1.0, 1.0, 1.67,
     "polytropic index of the free air [1]: 1 isothermal (small bubbles), "
     "1.4 adiabatic",
     DM_PARAM_REAL, 0u},
    DM_REAL_POS("p_ref", "Pa", 101325.0,
                "reference pressure of x_air and of the liquid volume [Pa]"),
    DM_REAL("p_dis", "Pa", 0.0, 0.0, HUGE_VAL,
            "pressure at which all free air is dissolved [Pa]; it dissolves "
            "smoothly between p_ref and p_dis; 0 = never dissolves"),
    DM_REAL("p_vap", "Pa", 2000.0, 0.0, HUGE_VAL,
            "vapour / gas-release pressure [Pa]: below it vapour fills the "
            "volume the liquid cannot (cavitation)"),
    DM_REAL_POS("dp_cav", "Pa", 100.0,
                "cavitation width [Pa]: in cavitation the pressure falls "
                "about dp_cav below p_vap per liquid volume of vapour"),
    DM_REAL_POS("rho", "kg/m^3", 860.0,
                "density of the liquid oil at p_ref [kg/m^3] (for the mass "
                "output; dm_oil_density gives it at temperature)"),
};
_Static_assert(sizeof piston_chamber_params / sizeof piston_chamber_params[0] ==
                   PC_NPARAMS,
               "piston_chamber parameter table out of step with its enum");

static const dm_output_def piston_chamber_outputs[] = {
    {"p", "Pa", "chamber pressure (absolute)"},
    {"V", "m^3", "chamber volume"},
    {"F", "N", "force of the oil on the wall along +x, (p - p_ext) dV/dx"},
    {"m", "kg", "oil mass in the chamber, rho V / v(p)"},
    {"K_eff", "Pa", "effective bulk modulus of the mixture at p"},
    {"gas", "1", "volume fraction of free air and vapour (cavitation)"},
    {"Q", "m^3/s", "net flow into the chamber (mass flow / rho)"},
};

static void piston_chamber_oil(const double *p, dm_oil *o) {
  dm_oil_defaults(o);
  o->rho_ref = p[PC_RHO];
  o->K_liq = p[PC_K];
  o->p_ref = p[PC_P_REF];
  o->x_air = p[PC_X_AIR];
  o->n_air = p[PC_N_AIR];
  o->p_dis = p[PC_P_DIS];
  o->p_vap = p[PC_P_VAP];
  o->dp_cav = p[PC_DP_CAV];
}

/* V(x) with dV/dx and d2V/dx2. */
static double piston_chamber_volume(const double *p, double x, double *Vx,
                                    double *Vxx) {
  const double sA = p[PC_S] * p[PC_A];
  double d1, d2;
  const double V =
      dm_volume_floor(p[PC_V0] + sA * (x - p[PC_X0]), p[PC_V_DEAD], &d1, &d2);
  *Vx = sA * d1;
  *Vxx = sA * sA * d2;
  return V;
}

static int piston_chamber_setup(dm_instance *inst, dm_builder *b,
                                dm_error *err) {
  const double *p = inst->p;
  for (int k = 0; k < PC_NPARAMS; k++)
    if (!isfinite(p[k]))
      return dm_error_set(err, DM_EINPUT, "parameter %s must be finite",
                          piston_chamber_params[k].name);
  if (!(p[PC_A] > 0.0))
    return dm_error_set(err, DM_EINPUT, "parameter A must be > 0 (got %g m^2)",
                        p[PC_A]);
  if (p[PC_S] != 1.0 && p[PC_S] != -1.0)
    return dm_error_set(err, DM_EINPUT, "parameter s must be +1 or -1 (got %g)",
                        p[PC_S]);
  if (!(p[PC_V_DEAD] > 0.0 && p[PC_V0] > 5.0 * p[PC_V_DEAD]))
    return dm_error_set(err, DM_EINPUT,
                        "parameter V0 (%g m^3) must exceed 5 V_dead (V_dead = "
                        "%g m^3 > 0) so that the volume floor does not act "
                        "at x0",
                        p[PC_V0], p[PC_V_DEAD]);
  dm_oil o;
  piston_chamber_oil(p, &o);
  int rc = dm_oil_check(&o, err);
  if (rc)
    return rc;
  return dm_builder_depends_dense(b, err);
}

static int piston_chamber_init(dm_instance *inst, double t0, double *y,
                               double *yp, dm_error *err) {
  (void)t0;
  (void)yp;
  (void)err;
  y[0] = inst->p[PC_P0];
  return DM_OK;
}

/* The oil's state at the chamber pressure and the volume with its first
 * two derivatives in x: what residual, Jacobian and outputs all start
 * from. */
static double piston_chamber_state(const double *p, const dm_eval *ev,
                                   dm_oil_state *s, double *Vx, double *Vxx) {
  dm_oil o;
  piston_chamber_oil(p, &o);
  dm_oil_volume(&o, ev->y[0], s);
  return piston_chamber_volume(p, ev->y[1], Vx, Vxx);
}

static int piston_chamber_residual(dm_instance *inst, const dm_eval *ev,
                                   double *F) {
  const double *p = inst->p;
  dm_oil_state s;
  double Vx, Vxx;
  const double V = piston_chamber_state(p, ev, &s, &Vx, &Vxx);
  F[0] = (Vx * ev->yp[1] + V * s.c * ev->yp[0]) / s.v;
  F[1] = -(ev->y[0] - p[PC_P_EXT]) * Vx;
  return isfinite(F[0]) && isfinite(F[1]) ? 0 : 1;
}

static int piston_chamber_jacobian(dm_instance *inst, const dm_eval *ev,
                                   double cj, double *J) {
  const double *p = inst->p;
  dm_oil_state s;
  double Vx, Vxx;
  const double V = piston_chamber_state(p, ev, &s, &Vx, &Vxx);
  const double pp = ev->yp[0], xp = ev->yp[1];
  const double q = Vx * xp + V * s.c * pp;           /* mixture volume rate */
  const double r = 1.0 / s.v;                        /* dr/dp = c r */
  J[0] = r * (s.c * q + V * (s.dc * pp + cj * s.c)); /* dF0/dp */
  J[1] = r * (Vxx * xp + Vx * s.c * pp + cj * Vx);   /* dF0/dx */
  J[2] = -Vx;                                        /* dF1/dp */
  J[3] = -(ev->y[0] - p[PC_P_EXT]) * Vxx;            /* dF1/dx */
  for (int k = 0; k < 4; k++)
    if (!isfinite(J[k]))
      return 1;
  return 0;
}

static int piston_chamber_output(dm_instance *inst, const dm_eval *ev,
                                 double *out) {
  const double *p = inst->p;
  dm_oil_state s;
  double Vx, Vxx;
  const double V = piston_chamber_state(p, ev, &s, &Vx, &Vxx);
  out[0] = ev->y[0];
  out[1] = V;
  out[2] = (ev->y[0] - p[PC_P_EXT]) * Vx;
  out[3] = p[PC_RHO] * V / s.v;
  out[4] = 1.0 / s.c;
  out[5] = 1.0 - s.phi;
  out[6] = (Vx * ev->yp[1] + V * s.c * ev->yp[0]) / s.v;
  return 0;
}

const dm_component_type dm_type_piston_chamber = {
    .abi_version = DM_ABI_VERSION,
    .name = "piston_chamber",
    .doc = "Oil chamber with a moving wall of area A at node x: volume "
           "V = V0 + s A (x - x0), smoothly floored at V_dead. The oil is "
           "liquid with optional entrained air (polytropic, dissolving "
           "between p_ref and p_dis) and vapour below p_vap: its effective "
           "bulk modulus is K for pure oil and collapses near p_vap, so a "
           "chamber pulled apart faster than it can fill cavitates at about "
           "p_vap and recovers when compressed. Mass-conserving storage "
           "flow (V' + V/K_eff p') rho_mix/rho; the oil pushes the wall "
           "with "
           "(p - p_ext) dV/dx along +x.",
    .ports = piston_chamber_ports,
    .n_ports = sizeof piston_chamber_ports / sizeof piston_chamber_ports[0],
    .params = piston_chamber_params,
    .n_params = PC_NPARAMS,
    .vars = NULL,
    .n_vars = 0,
    .outputs = piston_chamber_outputs,
    .n_outputs =
        sizeof piston_chamber_outputs / sizeof piston_chamber_outputs[0],
    .instance_size = 0,
    .setup = piston_chamber_setup,
    .init = piston_chamber_init,
    .residual = piston_chamber_residual,
    .jacobian = piston_chamber_jacobian,
    .output = piston_chamber_output,
};

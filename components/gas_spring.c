/* gas_spring: a closed gas volume behind a moving wall, polytropic
 * (the gas side of a monotube's floating piston).
 *
 * Local unknowns: y[0] = x [m] (port x, the wall).
 *   V_raw = V0 - s A (x - x0),   V = floor(V_raw) >= V_dead (smooth)
 *   p     = p0 (V(x0) / V)^n                     p V^n = const
 *   F[0]  = -(p - p_ext) V_x = (p - p_ext) s A floor'(V_raw)
 *           force the node applies to the wall = -(force of the gas on it)
 *
 * gas_spring_heated (also here): the same gas at the temperature of a heat
 * port, y[1] = T [K] (the oil around a monotube's gas chamber):
 *   p     = p0 (V(x0) / V)^n (T / T_ref)       the charge p0 at T_ref
 *   F[1]  = 0                                  it draws no heat (its heat
 *           capacity, m c_v ~ 0.1 J/K, is far below the oil's)
 * See docs/components/gas_spring.md and docs/components/gas_spring_heated.md.
 */
#include <math.h>

#include "dm_component.h"
#include "smooth_floor.h"
#include "thermal_visc.h"

enum { GS_A, GS_V0, GS_X0, GS_S, GS_P0, GS_N, GS_P_EXT, GS_V_DEAD, GS_NPARAMS };

static const dm_port_def gas_spring_ports[] = {
    {"x", DM_TRANSLATIONAL, 0u,
     "the moving wall (floating piston); the gas pressure is a function of "
     "its position"},
};

/* The table of both types (gas_spring_heated appends T_ref). */
#define GAS_SPRING_PARAMS                                                      \
  DM_REAL_POS("A", "m^2", 1e-3,                                                \
              "area of the moving wall [m^2] (1e-3: a 36 mm bore)"),           \
      DM_REAL_POS("V0", "m^3", 1e-4,                                           \
                  "gas volume at x = x0 [m^3] (keep it above 5 V_dead)"),      \
      DM_REAL("x0", "m", 0.0, -HUGE_VAL, HUGE_VAL,                             \
              "wall position at which the gas volume is V0 [m]"),              \
      {"s",                                                                    \
       "1",                                                                    \
       1.0,                                                                    \
       -1.0,                                                                   \
       1.0,                                                                    \
       "direction [1]: +1 the gas is compressed as x grows, -1 as x falls "    \
       "(V = V0 - s A (x - x0))",                                              \
       DM_PARAM_REAL,                                                          \
       DM_PARAM_INTEGER},                                                      \
      DM_REAL_POS(                                                             \
          "p0", "Pa", 14e5,                                                    \
          "gas pressure at V0 (absolute) [Pa]; the thesis' monotube is "       \
          "filled to 14 bar"),                                                 \
      {"n",                                                                    \
       "1",                                                                    \
       1.4,                                                                    \
       1.0,                                                                    \
       1.67,                                                                   \
       "polytropic exponent [1]: 1 isothermal (slow strokes, thesis Eq. "      \
       "3.6), "                                                                \
       "1.4 adiabatic for nitrogen or air (fast strokes, Eq. 3.5)",            \
       DM_PARAM_REAL,                                                          \
       0u},                                                                    \
      DM_REAL("p_ext", "Pa", 0.0, -HUGE_VAL, HUGE_VAL,                         \
              "pressure on the other side of the wall, the force reference "   \
              "[Pa]; 0 = absolute"),                                           \
      DM_REAL_POS(                                                             \
          "V_dead", "m^3", 1e-7,                                               \
          "smallest gas volume [m^3]: a smooth floor keeps V above it "        \
          "(not an end stop)")

static const dm_param_def gas_spring_params[] = {GAS_SPRING_PARAMS};
_Static_assert(sizeof gas_spring_params / sizeof gas_spring_params[0] ==
                   GS_NPARAMS,
               "gas_spring parameter table out of step with its enum");

static const dm_output_def gas_spring_outputs[] = {
    {"p", "Pa", "gas pressure (absolute)"},
    {"V", "m^3", "gas volume"},
    {"F", "N", "force of the gas on the wall along +x, (p - p_ext) dV/dx"},
};

/* V(x), dV/dx, d2V/dx2 and p(x), dp/dx. */
typedef struct gas_spring_state {
  double V, Vx, Vxx, p, px;
} gas_spring_state;

static void gas_spring_eval(const double *p, double x, gas_spring_state *s) {
  const double sA = p[GS_S] * p[GS_A], Vmin = p[GS_V_DEAD];
  double d1, d2;
  s->V = dm_volume_floor(p[GS_V0] - sA * (x - p[GS_X0]), Vmin, &d1, &d2);
  s->Vx = -sA * d1;
  s->Vxx = sA * sA * d2;
  const double Vref = dm_volume_floor(p[GS_V0], Vmin, NULL, NULL);
  s->p = p[GS_P0] * pow(Vref / s->V, p[GS_N]);
  s->px = -p[GS_N] * s->p / s->V * s->Vx;
}

static int gas_spring_setup(dm_instance *inst, dm_builder *b, dm_error *err) {
  const double *p = inst->p;
  for (int k = 0; k < GS_NPARAMS; k++)
    if (!isfinite(p[k]))
      return dm_error_set(err, DM_EINPUT, "parameter %s must be finite",
                          gas_spring_params[k].name);
  if (p[GS_S] != 1.0 && p[GS_S] != -1.0)
    return dm_error_set(err, DM_EINPUT, "parameter s must be +1 or -1 (got %g)",
                        p[GS_S]);
  if (!(p[GS_A] > 0.0 && p[GS_P0] > 0.0 && p[GS_N] >= 1.0))
    return dm_error_set(err, DM_EINPUT,
                        "parameters A and p0 must be > 0 and n >= 1 (got %g "
                        "m^2, %g Pa, %g)",
                        p[GS_A], p[GS_P0], p[GS_N]);
  if (!(p[GS_V_DEAD] > 0.0 && p[GS_V0] > 5.0 * p[GS_V_DEAD]))
    return dm_error_set(err, DM_EINPUT,
                        "parameter V0 (%g m^3) must exceed 5 V_dead (V_dead = "
                        "%g m^3 > 0)",
                        p[GS_V0], p[GS_V_DEAD]);
  const int rc = dm_builder_depends(b, 0, 0);
  if (rc != 0)
    return dm_error_set(err, rc, "cannot declare Jacobian entry (0,0)");
  return DM_OK;
}

static int gas_spring_residual(dm_instance *inst, const dm_eval *ev,
                               double *F) {
  gas_spring_state s;
  gas_spring_eval(inst->p, ev->y[0], &s);
  F[0] = -(s.p - inst->p[GS_P_EXT]) * s.Vx;
  return isfinite(F[0]) ? 0 : 1;
}

static int gas_spring_jacobian(dm_instance *inst, const dm_eval *ev, double cj,
                               double *J) {
  (void)cj;
  gas_spring_state s;
  gas_spring_eval(inst->p, ev->y[0], &s);
  J[0] = -s.px * s.Vx - (s.p - inst->p[GS_P_EXT]) * s.Vxx;
  return isfinite(J[0]) ? 0 : 1;
}

static int gas_spring_output(dm_instance *inst, const dm_eval *ev,
                             double *out) {
  gas_spring_state s;
  gas_spring_eval(inst->p, ev->y[0], &s);
  out[0] = s.p;
  out[1] = s.V;
  out[2] = (s.p - inst->p[GS_P_EXT]) * s.Vx;
  return 0;
}

const dm_component_type dm_type_gas_spring = {
    .abi_version = DM_ABI_VERSION,
    .name = "gas_spring",
    .doc = "Closed gas volume behind a wall of area A at node x (the gas "
           "chamber of a monotube): V = V0 - s A (x - x0), smoothly floored "
           "at V_dead, polytropic p V^n = p0 V0^n (n = 1 isothermal, 1.4 "
           "adiabatic). The gas pushes the wall with (p - p_ext) dV/dx "
           "along +x. No internal unknowns.",
    .ports = gas_spring_ports,
    .n_ports = sizeof gas_spring_ports / sizeof gas_spring_ports[0],
    .params = gas_spring_params,
    .n_params = GS_NPARAMS,
    .vars = NULL,
    .n_vars = 0,
    .outputs = gas_spring_outputs,
    .n_outputs = sizeof gas_spring_outputs / sizeof gas_spring_outputs[0],
    .instance_size = 0,
    .setup = gas_spring_setup,
    .init = NULL,
    .residual = gas_spring_residual,
    .jacobian = gas_spring_jacobian,
    .output = gas_spring_output,
};

/* ---- gas_spring_heated: the gas at a heat port's temperature ----------- */

enum { GSH_T_REF = GS_NPARAMS, GSH_NPARAMS };

static const dm_port_def gas_spring_heated_ports[] = {
    {"x", DM_TRANSLATIONAL, 0u,
     "the moving wall (floating piston); the gas pressure is a function of "
     "its position and temperature"},
    DM_THERMAL_HEAT_PORT,
};

static const dm_param_def gas_spring_heated_params[] = {
    GAS_SPRING_PARAMS,
    DM_REAL_POS("T_ref", "K", 298.15,
                "temperature at which the gas holds p0 at V0 [K] (the "
                "filling temperature: p0 is the charge as filled)"),
};
_Static_assert(sizeof gas_spring_heated_params /
                       sizeof gas_spring_heated_params[0] ==
                   GSH_NPARAMS,
               "gas_spring_heated parameter table out of step with its enum");

static const dm_output_def gas_spring_heated_outputs[] = {
    {"p", "Pa", "gas pressure (absolute)"},
    {"V", "m^3", "gas volume"},
    {"F", "N", "force of the gas on the wall along +x, (p - p_ext) dV/dx"},
    {"T", "K", "gas temperature (the heat port's)"},
};

static int gas_spring_heated_setup(dm_instance *inst, dm_builder *b,
                                   dm_error *err) {
  const double T_ref = inst->p[GSH_T_REF];
  if (!(T_ref > 0.0) || !isfinite(T_ref))
    return dm_error_set(err, DM_EINPUT,
                        "parameter T_ref must be finite and > 0 (got %g K)",
                        T_ref);
  int rc = gas_spring_setup(inst, b, err);
  if (rc == DM_OK && (rc = dm_builder_depends(b, 0, 1)) != 0)
    return dm_error_set(err, rc, "cannot declare Jacobian entry (0,1)");
  return rc;
}

/* The state at x, its pressure scaled to the port temperature T; *th is
 * T / T_ref, the factor. */
static void gas_spring_heated_eval(const double *p, const dm_eval *ev,
                                   gas_spring_state *s, double *th) {
  gas_spring_eval(p, ev->y[0], s);
  *th = ev->y[1] / p[GSH_T_REF];
  s->p *= *th;
  s->px *= *th;
}

static int gas_spring_heated_residual(dm_instance *inst, const dm_eval *ev,
                                      double *F) {
  gas_spring_state s;
  double th;
  gas_spring_heated_eval(inst->p, ev, &s, &th);
  F[0] = -(s.p - inst->p[GS_P_EXT]) * s.Vx;
  F[1] = 0.0;
  return isfinite(F[0]) && ev->y[1] > 0.0 ? 0 : 1;
}

static int gas_spring_heated_jacobian(dm_instance *inst, const dm_eval *ev,
                                      double cj, double *J) {
  (void)cj;
  gas_spring_state s;
  double th;
  gas_spring_heated_eval(inst->p, ev, &s, &th);
  /* 2 x 2 row-major: dF0/dx, dF0/dT; the heat row is zero */
  J[0] = -s.px * s.Vx - (s.p - inst->p[GS_P_EXT]) * s.Vxx;
  J[1] = -s.p / ev->y[1] * s.Vx;
  J[2] = 0.0;
  J[3] = 0.0;
  return isfinite(J[0]) && isfinite(J[1]) ? 0 : 1;
}

static int gas_spring_heated_output(dm_instance *inst, const dm_eval *ev,
                                    double *out) {
  gas_spring_state s;
  double th;
  gas_spring_heated_eval(inst->p, ev, &s, &th);
  out[0] = s.p;
  out[1] = s.V;
  out[2] = (s.p - inst->p[GS_P_EXT]) * s.Vx;
  out[3] = ev->y[1];
  return 0;
}

const dm_component_type dm_type_gas_spring_heated = {
    .abi_version = DM_ABI_VERSION,
    .name = "gas_spring_heated",
    .doc = "gas_spring at the temperature of its heat port (the oil around "
           "the gas chamber): p = p0 (V0/V)^n T/T_ref, so a damper that warms "
           "by 40 K carries a 13 % higher gas force. It draws no heat from "
           "the port.",
    .ports = gas_spring_heated_ports,
    .n_ports =
        sizeof gas_spring_heated_ports / sizeof gas_spring_heated_ports[0],
    .params = gas_spring_heated_params,
    .n_params = GSH_NPARAMS,
    .vars = NULL,
    .n_vars = 0,
    .outputs = gas_spring_heated_outputs,
    .n_outputs =
        sizeof gas_spring_heated_outputs / sizeof gas_spring_heated_outputs[0],
    .instance_size = 0,
    .setup = gas_spring_heated_setup,
    .init = NULL,
    .residual = gas_spring_heated_residual,
    .jacobian = gas_spring_heated_jacobian,
    .output = gas_spring_heated_output,
};

/* heat_capacity: a lumped thermal mass (oil and damper body at one
 * temperature).
 *
 * Local unknowns: y[0] = T_a [K]. Residual:
 *   F[0] = C T_a'      heat flow into the capacity [W]
 * so the node's balance gives C T' = the heat flowing in. Starts at T0.
 * See docs/components/heat_capacity.md. */
#include <math.h>

#include "dm_component.h"

enum { HEAT_CAPACITY_C, HEAT_CAPACITY_T0, HEAT_CAPACITY_NPARAMS };

static const dm_port_def heat_capacity_ports[] = {
    {"a", DM_THERMAL, DM_PORT_DERIV,
     "the thermal mass; its temperature is a state (T' appears)"},
};

static const dm_param_def heat_capacity_params[] = {
    DM_REAL_POS("C", "J/K", 1000.0,
                "heat capacity [J/K]: sum of m c_p over what shares the "
                "temperature (0.3 kg of oil at 1900 J/(kg K) is 570 J/K, "
                "1 kg of steel 460 J/K)"),
    DM_REAL_POS("T0", "K", 293.15, "initial temperature [K] (absolute)"),
};
_Static_assert(sizeof heat_capacity_params / sizeof heat_capacity_params[0] ==
                   HEAT_CAPACITY_NPARAMS,
               "heat_capacity parameter table out of step with its enum");

static const dm_output_def heat_capacity_outputs[] = {
    {"T", "K", "temperature"},
    {"E", "J", "heat received since the start, C (T - T0)"},
    {"Q_flow", "W", "net heat flow into the capacity, C T'"},
};

static int heat_capacity_setup(dm_instance *inst, dm_builder *b,
                               dm_error *err) {
  const double *p = inst->p;
  if (!(isfinite(p[HEAT_CAPACITY_C]) && p[HEAT_CAPACITY_C] > 0.0))
    return dm_error_set(err, DM_EINPUT,
                        "parameter C must be finite and > 0 (got %g J/K)",
                        p[HEAT_CAPACITY_C]);
  if (!(isfinite(p[HEAT_CAPACITY_T0]) && p[HEAT_CAPACITY_T0] > 0.0))
    return dm_error_set(err, DM_EINPUT,
                        "parameter T0 must be finite and > 0 K (got %g K): "
                        "temperatures are absolute",
                        p[HEAT_CAPACITY_T0]);
  const int rc = dm_builder_depends(b, 0, 0);
  if (rc != 0)
    return dm_error_set(err, rc, "cannot declare Jacobian entry (0,0)");
  return DM_OK;
}

static int heat_capacity_init(dm_instance *inst, double t0, double *y,
                              double *yp, dm_error *err) {
  (void)t0;
  (void)yp;
  (void)err;
  y[0] = inst->p[HEAT_CAPACITY_T0];
  return DM_OK;
}

static int heat_capacity_residual(dm_instance *inst, const dm_eval *ev,
                                  double *F) {
  F[0] = inst->p[HEAT_CAPACITY_C] * ev->yp[0];
  return isfinite(F[0]) ? 0 : 1;
}

static int heat_capacity_jacobian(dm_instance *inst, const dm_eval *ev,
                                  double cj, double *J) {
  (void)ev;
  J[0] = cj * inst->p[HEAT_CAPACITY_C];
  return isfinite(J[0]) ? 0 : 1;
}

static int heat_capacity_output(dm_instance *inst, const dm_eval *ev,
                                double *out) {
  const double *p = inst->p;
  out[0] = ev->y[0];
  out[1] = p[HEAT_CAPACITY_C] * (ev->y[0] - p[HEAT_CAPACITY_T0]);
  out[2] = p[HEAT_CAPACITY_C] * ev->yp[0];
  return 0;
}

const dm_component_type dm_type_heat_capacity = {
    .abi_version = DM_ABI_VERSION,
    .name = "heat_capacity",
    .doc = "Lumped heat capacity C (oil and damper body at one temperature). "
           "Its temperature is a state: C dT/dt = the net heat flow into "
           "the node. Starts at T0.",
    .ports = heat_capacity_ports,
    .n_ports = sizeof heat_capacity_ports / sizeof heat_capacity_ports[0],
    .params = heat_capacity_params,
    .n_params = HEAT_CAPACITY_NPARAMS,
    .vars = NULL,
    .n_vars = 0,
    .outputs = heat_capacity_outputs,
    .n_outputs = sizeof heat_capacity_outputs / sizeof heat_capacity_outputs[0],
    .instance_size = 0,
    .setup = heat_capacity_setup,
    .init = heat_capacity_init,
    .residual = heat_capacity_residual,
    .jacobian = heat_capacity_jacobian,
    .output = heat_capacity_output,
};

/* thermal_conductance: heat conduction / convection between two thermal
 * nodes (the damper body to the ambient air).
 *
 * Local unknowns: y[0] = T_a, y[1] = T_b [K].
 *   Q = G (T_a - T_b)         heat flow from a to b [W]
 *   F[0] = Q, F[1] = -Q.
 * See docs/components/thermal_conductance.md. */
#include <math.h>

#include "dm_component.h"

enum { THERMAL_CONDUCTANCE_G, THERMAL_CONDUCTANCE_NPARAMS };

static const dm_port_def thermal_conductance_ports[] = {
    {"a", DM_THERMAL, 0u, "one side: Q_flow > 0 flows from a to b"},
    {"b", DM_THERMAL, 0u, "the other side"},
};

static const dm_param_def thermal_conductance_params[] = {
    DM_REAL_POS("G", "W/K", 5.0,
                "thermal conductance [W/K], h A for convection (20 W/(m^2 "
                "K) on 0.25 m^2 of damper body is 5 W/K)"),
};
_Static_assert(sizeof thermal_conductance_params /
                       sizeof thermal_conductance_params[0] ==
                   THERMAL_CONDUCTANCE_NPARAMS,
               "thermal_conductance parameter table out of step with its "
               "enum");

static const dm_output_def thermal_conductance_outputs[] = {
    {"Q_flow", "W", "heat flow from a to b"},
    {"dT", "K", "temperature difference T_a - T_b"},
};

static int thermal_conductance_setup(dm_instance *inst, dm_builder *b,
                                     dm_error *err) {
  const double G = inst->p[THERMAL_CONDUCTANCE_G];
  if (!(isfinite(G) && G > 0.0))
    return dm_error_set(err, DM_EINPUT,
                        "parameter G must be finite and > 0 (got %g W/K)", G);
  return dm_builder_depends_dense(b, err);
}

static int thermal_conductance_residual(dm_instance *inst, const dm_eval *ev,
                                        double *F) {
  const double Q = inst->p[THERMAL_CONDUCTANCE_G] * (ev->y[0] - ev->y[1]);
  F[0] = Q;
  F[1] = -Q;
  return isfinite(Q) ? 0 : 1;
}

static int thermal_conductance_jacobian(dm_instance *inst, const dm_eval *ev,
                                        double cj, double *J) {
  const double G = inst->p[THERMAL_CONDUCTANCE_G];
  (void)ev;
  (void)cj;
  J[0] = G;
  J[1] = -G;
  J[2] = -G;
  J[3] = G;
  return 0;
}

static int thermal_conductance_output(dm_instance *inst, const dm_eval *ev,
                                      double *out) {
  const double dT = ev->y[0] - ev->y[1];
  out[0] = inst->p[THERMAL_CONDUCTANCE_G] * dT;
  out[1] = dT;
  return 0;
}

const dm_component_type dm_type_thermal_conductance = {
    .abi_version = DM_ABI_VERSION,
    .name = "thermal_conductance",
    .doc = "Thermal conductance G between two thermal nodes: heat flow "
           "Q_flow = G (T_a - T_b) from a to b (conduction, or convection h A "
           "of the damper body to the ambient).",
    .ports = thermal_conductance_ports,
    .n_ports =
        sizeof thermal_conductance_ports / sizeof thermal_conductance_ports[0],
    .params = thermal_conductance_params,
    .n_params = THERMAL_CONDUCTANCE_NPARAMS,
    .vars = NULL,
    .n_vars = 0,
    .outputs = thermal_conductance_outputs,
    .n_outputs = sizeof thermal_conductance_outputs /
                 sizeof thermal_conductance_outputs[0],
    .instance_size = 0,
    .setup = thermal_conductance_setup,
    .init = NULL,
    .residual = thermal_conductance_residual,
    .jacobian = thermal_conductance_jacobian,
    .output = thermal_conductance_output,
};

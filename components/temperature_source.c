/* temperature_source: ideal temperature source (the ambient air, a
 * thermostat bath).
 *
 * Local unknowns: y[0] = T_a [K], y[1] = Q_flow [W], the heat flow the
 * source delivers into node a.
 *   F[0] = -Q_flow          (heat flow into the source at a)
 *   F[1] = T_a - T(t)       (the prescribed temperature)
 * See docs/components/temperature_source.md. */
#include <math.h>

#include "dm_component.h"

enum { TEMPERATURE_SOURCE_T, TEMPERATURE_SOURCE_NPARAMS };

static const dm_port_def temperature_source_ports[] = {
    {"a", DM_THERMAL, DM_PORT_PRESCRIBES,
     "the node whose temperature is prescribed"},
};

static const dm_param_def temperature_source_params[] = {
    DM_SIGNAL("T", "K", 293.15,
              "prescribed temperature of node a [K] (absolute; \"20 degC\" "
              "works)"),
};
_Static_assert(sizeof temperature_source_params /
                       sizeof temperature_source_params[0] ==
                   TEMPERATURE_SOURCE_NPARAMS,
               "temperature_source parameter table out of step with its enum");

static const dm_var_def temperature_source_vars[] = {
    {"Q_flow", "W", 0, 10.0,
     "heat flow delivered by the source into node a [W] (negative: the "
     "source absorbs heat)"},
};

static const dm_output_def temperature_source_outputs[] = {
    {"Q_flow", "W", "heat flow delivered into node a"},
};

static int temperature_source_setup(dm_instance *inst, dm_builder *b,
                                    dm_error *err) {
  if (!inst->sig || !inst->sig[TEMPERATURE_SOURCE_T])
    return dm_error_set(err, DM_EINTERNAL,
                        "signal parameter T has no signal attached");
  static const int pattern[][2] = {{0, 1}, {1, 0}};
  return dm_builder_depends_list(b, pattern, sizeof pattern / sizeof pattern[0],
                                 err);
}

static int temperature_source_init(dm_instance *inst, double t0, double *y,
                                   double *yp, dm_error *err) {
  double dTdt;
  const double T = dm_signal_eval(inst->sig[TEMPERATURE_SOURCE_T], t0, &dTdt);
  if (!isfinite(T) || !isfinite(dTdt))
    return dm_error_set(err, DM_EINPUT,
                        "prescribed temperature T is not finite at t0 = %g s",
                        t0);
  if (!(T > 0.0))
    return dm_error_set(err, DM_EINPUT,
                        "prescribed temperature T = %g K at t0 = %g s is not "
                        "above absolute zero (write \"20 degC\" for Celsius)",
                        T, t0);
  y[0] = T;
  yp[0] = dTdt;
  return DM_OK;
}

static int temperature_source_residual(dm_instance *inst, const dm_eval *ev,
                                       double *F) {
  const double T = dm_signal_eval(inst->sig[TEMPERATURE_SOURCE_T], ev->t, NULL);
  F[0] = -ev->y[1];
  F[1] = ev->y[0] - T;
  return isfinite(F[0]) && isfinite(F[1]) ? 0 : 1;
}

static int temperature_source_jacobian(dm_instance *inst, const dm_eval *ev,
                                       double cj, double *J) {
  (void)inst;
  (void)ev;
  (void)cj;
  J[0 * 2 + 1] = -1.0; /* dF0/dQ_flow */
  J[1 * 2 + 0] = 1.0;  /* dF1/dT_a */
  return 0;
}

static int temperature_source_output(dm_instance *inst, const dm_eval *ev,
                                     double *out) {
  (void)inst;
  out[0] = ev->y[1];
  return 0;
}

/* The exact dT/dt of the prescribed temperature. */
static int temperature_source_rate(dm_instance *inst, double t, double *rate) {
  (void)dm_signal_eval(inst->sig[TEMPERATURE_SOURCE_T], t, &rate[0]);
  return 0;
}

const dm_component_type dm_type_temperature_source = {
    .abi_version = DM_ABI_VERSION,
    .name = "temperature_source",
    .doc = "Ideal temperature source (the ambient air): holds node a at the "
           "prescribed temperature T(t) and delivers whatever heat flow "
           "Q_flow the rest of the circuit demands (Q_flow > 0 into the "
           "node). T may be a number or an input.",
    .ports = temperature_source_ports,
    .n_ports =
        sizeof temperature_source_ports / sizeof temperature_source_ports[0],
    .params = temperature_source_params,
    .n_params = TEMPERATURE_SOURCE_NPARAMS,
    .vars = temperature_source_vars,
    .n_vars =
        sizeof temperature_source_vars / sizeof temperature_source_vars[0],
    .outputs = temperature_source_outputs,
    .n_outputs = sizeof temperature_source_outputs /
                 sizeof temperature_source_outputs[0],
    .instance_size = 0,
    .setup = temperature_source_setup,
    .init = temperature_source_init,
    .residual = temperature_source_residual,
    .jacobian = temperature_source_jacobian,
    .output = temperature_source_output,
    .rate = temperature_source_rate,
};

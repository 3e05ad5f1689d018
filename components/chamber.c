/* chamber: a fixed volume of compressible oil (one hydraulic node).
 *
 * Local unknowns: y[0] = p_a [Pa]. Residual:
 *   F[0] = V/K * p_a'   flow into the chamber [m^3/s]
 * See docs/components/chamber.md. */
#include <math.h>

#include "dm_component.h"

enum { CHAMBER_V, CHAMBER_K, CHAMBER_P0, CHAMBER_NPARAMS };

static const dm_port_def chamber_ports[] = {
    {"a", DM_HYDRAULIC, DM_PORT_DERIV,
     "the oil volume; its pressure is a state (p' appears)"},
};

static const dm_param_def chamber_params[] = {
    DM_REAL_POS("V", "m^3", 1e-4, "oil volume of the chamber [m^3]"),
    DM_REAL_POS("K", "Pa", 1.5e9,
                "effective bulk modulus of oil, entrained air and wall "
                "compliance [Pa]; about 1.5e9 for pure oil, far lower "
                "with air"),
    /* absolute: zero or below is no pressure an oil can hold */
    DM_REAL_POS("p0", "Pa", 1e5, "initial pressure [Pa] (absolute), > 0"),
};
_Static_assert(sizeof chamber_params / sizeof chamber_params[0] ==
                   CHAMBER_NPARAMS,
               "chamber parameter table out of step with its enum");

static const dm_output_def chamber_outputs[] = {
    {"p", "Pa", "chamber pressure"},
};

static int chamber_setup(dm_instance *inst, dm_builder *b, dm_error *err) {
  const double *p = inst->p;
  if (!(isfinite(p[CHAMBER_V]) && p[CHAMBER_V] > 0.0))
    return dm_error_set(err, DM_EINPUT,
                        "parameter V must be finite and > 0 (got %g m^3)",
                        p[CHAMBER_V]);
  if (!(isfinite(p[CHAMBER_K]) && p[CHAMBER_K] > 0.0))
    return dm_error_set(err, DM_EINPUT,
                        "parameter K must be finite and > 0 (got %g Pa)",
                        p[CHAMBER_K]);
  if (!isfinite(p[CHAMBER_P0]))
    return dm_error_set(err, DM_EINPUT,
                        "parameter p0 must be finite (got %g Pa)",
                        p[CHAMBER_P0]);
  const int rc = dm_builder_depends(b, 0, 0);
  if (rc != 0)
    return dm_error_set(err, rc, "cannot declare Jacobian entry (0,0)");
  return DM_OK;
}

static int chamber_init(dm_instance *inst, double t0, double *y, double *yp,
                        dm_error *err) {
  (void)t0;
  (void)yp;
  (void)err;
  y[0] = inst->p[CHAMBER_P0];
  return DM_OK;
}

static int chamber_residual(dm_instance *inst, const dm_eval *ev, double *F) {
  const double *p = inst->p;
  F[0] = p[CHAMBER_V] / p[CHAMBER_K] * ev->yp[0];
  return isfinite(F[0]) ? 0 : 1;
}

static int chamber_jacobian(dm_instance *inst, const dm_eval *ev, double cj,
                            double *J) {
  const double *p = inst->p;
  (void)ev;
  J[0] = cj * p[CHAMBER_V] / p[CHAMBER_K];
  return isfinite(J[0]) ? 0 : 1;
}

static int chamber_output(dm_instance *inst, const dm_eval *ev, double *out) {
  (void)inst;
  out[0] = ev->y[0];
  return 0;
}

const dm_component_type dm_type_chamber = {
    .abi_version = DM_ABI_VERSION,
    .name = "chamber",
    .doc = "Fixed volume V of compressible oil with effective bulk modulus K. "
           "Its pressure is a state: the net flow into the node compresses "
           "the oil, V/K dp/dt = Q_in. Starts at pressure p0.",
    .ports = chamber_ports,
    .n_ports = sizeof chamber_ports / sizeof chamber_ports[0],
    .params = chamber_params,
    .n_params = CHAMBER_NPARAMS,
    .vars = NULL,
    .n_vars = 0,
    .outputs = chamber_outputs,
    .n_outputs = sizeof chamber_outputs / sizeof chamber_outputs[0],
    .instance_size = 0,
    .setup = chamber_setup,
    .init = chamber_init,
    .residual = chamber_residual,
    .jacobian = chamber_jacobian,
    .output = chamber_output,
};

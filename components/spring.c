/* spring: linear translational spring between two nodes.
 *
 * Local unknowns: y[0] = x_a, y[1] = x_b [m]. Tension
 *   f = f0 + k (x_b - x_a - s0);
 * f0, the preload, keeps a spring loaded where it starts whatever its
 * stiffness (a rig between an actuator and a damper carrying its gas
 * force, whose stiffness is fitted).
 *   F[0] = -f, F[1] = +f   (forces the nodes apply to the spring).
 * See docs/components/spring.md. */
#include <math.h>

#include "dm_component.h"

enum { SPRING_K, SPRING_S0, SPRING_F0, SPRING_NPARAMS };

static const dm_port_def spring_ports[] = {
    {"a", DM_TRANSLATIONAL, 0u, "first end"},
    {"b", DM_TRANSLATIONAL, 0u, "second end; stretch s = x_b - x_a"},
};

static const dm_param_def spring_params[] = {
    DM_REAL_REQ("k", "N/m", 0.0, HUGE_VAL, "stiffness [N/m], >= 0"),
    DM_REAL("s0", "m", 0.0, -HUGE_VAL, HUGE_VAL,
            "value of x_b - x_a at which the tension is f0 [m]"),
    DM_REAL("f0", "N", 0.0, -HUGE_VAL, HUGE_VAL,
            "preload [N]: the tension at x_b - x_a = s0 (0: relaxed there; "
            "negative in compression)"),
};
_Static_assert(sizeof spring_params / sizeof spring_params[0] == SPRING_NPARAMS,
               "spring parameter table out of step with its enum");

static const dm_output_def spring_outputs[] = {
    {"f", "N", "tension f0 + k (s - s0); negative in compression"},
    {"s", "m", "stretch x_b - x_a"},
};

static int spring_setup(dm_instance *inst, dm_builder *b, dm_error *err) {
  const double *p = inst->p;
  if (!(isfinite(p[SPRING_K]) && p[SPRING_K] >= 0.0))
    return dm_error_set(err, DM_EINPUT,
                        "parameter k must be finite and >= 0 (got %g N/m)",
                        p[SPRING_K]);
  if (!isfinite(p[SPRING_S0]))
    return dm_error_set(err, DM_EINPUT,
                        "parameter s0 must be finite (got %g m)", p[SPRING_S0]);
  if (!isfinite(p[SPRING_F0]))
    return dm_error_set(err, DM_EINPUT,
                        "parameter f0 must be finite (got %g N)", p[SPRING_F0]);
  return dm_builder_depends_dense(b, err);
}

static int spring_residual(dm_instance *inst, const dm_eval *ev, double *F) {
  const double *p = inst->p;
  const double f =
      p[SPRING_F0] + p[SPRING_K] * (ev->y[1] - ev->y[0] - p[SPRING_S0]);
  F[0] = -f;
  F[1] = f;
  return isfinite(f) ? 0 : 1;
}

static int spring_jacobian(dm_instance *inst, const dm_eval *ev, double cj,
                           double *J) {
  const double k = inst->p[SPRING_K];
  (void)ev;
  (void)cj;
  J[0] = k;  /* dF0/dx_a */
  J[1] = -k; /* dF0/dx_b */
  J[2] = -k; /* dF1/dx_a */
  J[3] = k;  /* dF1/dx_b */
  return 0;
}

static int spring_output(dm_instance *inst, const dm_eval *ev, double *out) {
  const double s = ev->y[1] - ev->y[0];
  out[0] = inst->p[SPRING_F0] + inst->p[SPRING_K] * (s - inst->p[SPRING_S0]);
  out[1] = s;
  return 0;
}

const dm_component_type dm_type_spring = {
    .abi_version = DM_ABI_VERSION,
    .name = "spring",
    .doc = "Linear spring of stiffness k between nodes a and b, relaxed when "
           "x_b - x_a = s0 (unless preloaded by f0). In tension it pulls a "
           "towards b and b towards a with force f = f0 + k (x_b - x_a - "
           "s0).",
    .ports = spring_ports,
    .n_ports = sizeof spring_ports / sizeof spring_ports[0],
    .params = spring_params,
    .n_params = SPRING_NPARAMS,
    .vars = NULL,
    .n_vars = 0,
    .outputs = spring_outputs,
    .n_outputs = sizeof spring_outputs / sizeof spring_outputs[0],
    .instance_size = 0,
    .setup = spring_setup,
    .init = NULL,
    .residual = spring_residual,
    .jacobian = spring_jacobian,
    .output = spring_output,
};

/* A test plugin: one component type in a shared library, loaded from YAML
 * under `plugins:`. A linear hydraulic conductance Q = G (p_a - p_b). Built
 * also for other ABI versions (tests/CMakeLists.txt): another major and a
 * newer minor (both refused), and 1.0 (accepted). */
#include "dm_component.h"

#if defined(PLUGIN_BAD_ABI)
#define PLUGIN_ABI DM_ABI_MAKE(DM_ABI_MAJOR + 1, 0)
#elif defined(PLUGIN_NEWER_MINOR)
#define PLUGIN_ABI DM_ABI_MAKE(DM_ABI_MAJOR, DM_ABI_MINOR + 1)
#elif defined(PLUGIN_OLDER_MINOR)
#define PLUGIN_ABI 1 /* what the first plugins were built with: ABI 1.0 */
#else
#define PLUGIN_ABI DM_ABI_VERSION
#endif

static const dm_port_def cond_ports[] = {
    {"a", DM_HYDRAULIC, 0u, "inlet"},
    {"b", DM_HYDRAULIC, 0u, "outlet"},
};
static const dm_param_def cond_params[] = {
    DM_REAL_POS("G", "m^3/s/Pa", 1e-11, "conductance"),
};
static const dm_output_def cond_outputs[] = {{"Q", "m^3/s", "flow a->b"}};

static int cond_setup(dm_instance *in, dm_builder *b, dm_error *err) {
  (void)in;
  (void)err;
  for (int r = 0; r < 2; r++)
    for (int c = 0; c < 2; c++)
      if (dm_builder_depends(b, r, c))
        return DM_ENOMEM;
  return 0;
}
static int cond_residual(dm_instance *in, const dm_eval *ev, double *F) {
  double Q = in->p[0] * (ev->y[0] - ev->y[1]);
  F[0] = Q;
  F[1] = -Q;
  return 0;
}
static int cond_jacobian(dm_instance *in, const dm_eval *ev, double cj,
                         double *J) {
  (void)ev;
  (void)cj;
  double G = in->p[0];
  J[0] = G;
  J[1] = -G;
  J[2] = -G;
  J[3] = G;
  return 0;
}
static int cond_output(dm_instance *in, const dm_eval *ev, double *out) {
  out[0] = in->p[0] * (ev->y[0] - ev->y[1]);
  return 0;
}

static const dm_component_type cond_type = {
    .abi_version = PLUGIN_ABI,
    .name = "plugin_conductance",
    .doc = "Test plugin: linear conductance Q = G (p_a - p_b).",
    .ports = cond_ports,
    .n_ports = 2,
    .params = cond_params,
    .n_params = 1,
    .outputs = cond_outputs,
    .n_outputs = 1,
    .setup = cond_setup,
    .residual = cond_residual,
    .jacobian = cond_jacobian,
    .output = cond_output,
};

const int dm_plugin_abi = PLUGIN_ABI;
const dm_component_type *const dm_plugin_types[] = {&cond_type, NULL};

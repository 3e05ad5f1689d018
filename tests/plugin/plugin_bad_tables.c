/* A test plugin whose one type is broken in the way the environment
 * variable DM_TEST_BAD_TABLE names (set before the library is loaded; its
 * constructor edits the table): the registry must refuse each with a
 * message naming the type and the field, never read through a NULL. */
#include <stdlib.h>
#include <string.h>

#include "dm_component.h"

static dm_port_def bad_ports[] = {
    {"a", DM_HYDRAULIC, 0u, "inlet"},
    {"b", DM_HYDRAULIC, 0u, "outlet"},
};
static dm_param_def bad_params[] = {
    DM_REAL_POS("G", "m^3/s/Pa", 1e-11, "conductance"),
    DM_REAL_POS("H", "m^3/s/Pa", 1e-11, "another"),
};
static dm_output_def bad_outputs[] = {{"Q", "m^3/s", "flow a->b"}};

static int bad_residual(dm_instance *in, const dm_eval *ev, double *F) {
  double Q = in->p[0] * (ev->y[0] - ev->y[1]);
  F[0] = Q;
  F[1] = -Q;
  return 0;
}
static int bad_output(dm_instance *in, const dm_eval *ev, double *out) {
  out[0] = in->p[0] * (ev->y[0] - ev->y[1]);
  return 0;
}

static dm_component_type bad_type = {
    .abi_version = DM_ABI_VERSION,
    .name = "bad_table",
    .doc = "Test plugin: a conductance with a broken table.",
    .ports = bad_ports,
    .n_ports = 2,
    .params = bad_params,
    .n_params = 2,
    .outputs = bad_outputs,
    .n_outputs = 1,
    .residual = bad_residual,
    .output = bad_output,
};

__attribute__((constructor)) static void bad_break(void) {
  const char *c = getenv("DM_TEST_BAD_TABLE");
  if (!c)
    return;
  if (strcmp(c, "ports_null") == 0)
    bad_type.ports = NULL;
  else if (strcmp(c, "params_null") == 0)
    bad_type.params = NULL;
  else if (strcmp(c, "outputs_null") == 0)
    bad_type.outputs = NULL;
  else if (strcmp(c, "output_no_name") == 0)
    bad_outputs[0].name = NULL;
  else if (strcmp(c, "output_no_unit") == 0)
    bad_outputs[0].unit = NULL;
  else if (strcmp(c, "port_no_name") == 0)
    bad_ports[1].name = NULL;
  else if (strcmp(c, "port_domain") == 0)
    bad_ports[1].domain = (dm_domain)7;
  else if (strcmp(c, "port_duplicate") == 0)
    bad_ports[1].name = "a";
  else if (strcmp(c, "param_duplicate") == 0)
    bad_params[1].name = "G";
  else if (strcmp(c, "param_kind") == 0)
    bad_params[1].kind = (dm_param_kind)9;
  else if (strcmp(c, "type_no_name") == 0)
    bad_type.name = NULL;
  else if (strcmp(c, "type_name") == 0)
    bad_type.name = "bad-table";
  else if (strcmp(c, "type_name_long") == 0)
    bad_type.name =
        "a1234567890123456789012345678901234567890123456789012345678"
        "901234567890123456789012345678901234567890123456789012345"
        "67890123456789";
  else if (strcmp(c, "n_params_huge") == 0)
    bad_type.n_params = (size_t)1 << 40;
  else if (strcmp(c, "output_names_port") == 0)
    bad_outputs[0].name = "b";
}

const int dm_plugin_abi = DM_ABI_VERSION;
const dm_component_type *const dm_plugin_types[] = {&bad_type, NULL};

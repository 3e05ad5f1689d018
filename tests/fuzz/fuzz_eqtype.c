/* Fuzz target: component types declared by equations in YAML (dm_eqtype),
 * past the structural check: the input is a model file; when it loads and
 * its netlist builds, the initial values, the residual, the Jacobian and
 * the outputs are evaluated at t_start, and each instance's analytic
 * Jacobian is compared with differences (dm_dae_check_instance), as
 * `damper check` does; an equation type whose residual responds outside its
 * declared pattern aborts. Seeds are models with `types:`. Plugins are skipped
 * (see fuzz_model.c). */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "dm_builtin.h"
#include "dm_dae.h"
#include "dm_model.h"
#include "dm_netlist.h"
#include "dm_probe.h"
#include "fuzz_tmp.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static dm_registry *reg;
static const char *model_path;

static int fuzz_is_eqtype(const dm_model *m, const dm_component_type *t) {
  for (size_t k = 0; k < m->n_types; k++)
    if (m->types[k] == t)
      return 1;
  return 0;
}

static void fuzz_eval(dm_netlist *net, const dm_model *m) {
  size_t n = net->n;
  double *y = calloc(n ? n : 1, sizeof *y);
  double *yp = calloc(n ? n : 1, sizeof *yp);
  double *F = calloc(n ? n : 1, sizeof *F);
  double *J = calloc(net->nnz ? net->nnz : 1, sizeof *J);
  dm_error err = {0};
  if (y && yp && F && J && dm_dae_init(net, m->opts.t0, y, yp, &err) == DM_OK) {
    long bad;
    dm_dae_residual(net, m->opts.t0, y, yp, F, &bad);
    dm_dae_jacobian(net, m->opts.t0, y, yp, 10.0, J, &bad);
    for (size_t i = 0; i < net->n_inst; i++) {
      dm_jac_report rep = {0};
      int rc = dm_dae_check_instance(net, i, m->opts.t0, y, yp, 10.0, &rep);
      /* An equation type declares its pattern from what its expressions
       * read, so no residual may respond outside it. */
      if (rc == 0 && rep.outside && fuzz_is_eqtype(m, net->inst[i].pub.type))
        abort();
    }
    for (size_t i = 0; i < m->n_outputs; i++) {
      dm_probe pr;
      double v;
      if (dm_probe_resolve(net, m->outputs[i].path, m->outputs[i].where, &pr,
                           &err) == DM_OK)
        dm_probe_eval(net, &pr, 1, m->opts.t0, y, yp, &v);
    }
  }
  free(y);
  free(yp);
  free(F);
  free(J);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  if (!reg) {
    dm_error err = {0};
    model_path = fuzz_tmp_path("model.yaml");
    if (!model_path || dm_registry_new(&reg, &err) ||
        dm_builtin_register(reg, &err))
      abort();
  }
  dm_error err = {0};
  dm_ydoc *doc;
  if (dm_yaml_load_string("fuzz.yaml", (const char *)data, size, &doc, &err))
    return 0;
  const dm_ynode *root = dm_yaml_root(doc);
  int has_plugins =
      root && root->kind == DM_Y_MAP && dm_yaml_get(root, "plugins");
  dm_yaml_free(doc);
  if (has_plugins || fuzz_tmp_write(model_path, data, size) != 0)
    return 0;
  dm_model *m;
  if (dm_model_load(model_path, reg, NULL, 0, &m, &err) == DM_OK) {
    dm_netlist *net;
    if (dm_netlist_build(m, &net, &err) == DM_OK) {
      fuzz_eval(net, m);
      dm_netlist_free(net);
    }
    dm_model_free(m);
  }
  return 0;
}

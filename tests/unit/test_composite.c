/* Composite components through the model API: the flat model has the
 * inner components under their full paths, located in the composite's
 * definition, the parent's nodes hold the inner ports behind each outer
 * port, parameters arrive in SI as handed down, and --set reaches both
 * levels. tests/composite/test_composite.sh checks the numbers. */
#include <string.h>

#include "dm_runsim.h"
#include "dm_test.h"

static dm_registry *tc_registry(void) {
  dm_registry *reg;
  dm_error err = {0};
  dm_registry_new(&reg, &err);
  dm_builtin_register(reg, &err);
  return reg;
}

static double tc_param(const dm_model *m, const char *comp, const char *p) {
  long c = dm_model_find_comp(m, comp);
  if (c < 0)
    return NAN;
  long k = dm_type_find_param(m->comps[c].type, p);
  return k < 0 ? NAN : m->comps[c].p[k];
}

/* The port names of a node, "comp.port" joined by spaces. */
static const char *tc_ports(const dm_model *m, const char *node, char *buf,
                            size_t len) {
  long n = dm_model_find_node(m, node);
  buf[0] = '\0';
  for (size_t i = 0; n >= 0 && i < m->nodes[n].n_ports; i++) {
    const dm_model_port_ref *r = &m->nodes[n].ports[i];
    size_t l = strlen(buf);
    snprintf(buf + l, len - l, "%s%s.%s", l ? " " : "", m->comps[r->comp].name,
             m->comps[r->comp].type->ports[r->port].name);
  }
  return buf;
}

static void test_flat(dm_registry *reg) {
  dm_model *m;
  dm_error err = {0};
  int rc = dm_model_load("models/composite_bench.yaml", reg, NULL, 0, &m, &err);
  CHECK(rc == DM_OK, "load: %s", err.msg);
  if (rc)
    return;
  static const char *const names[] = {"pump",
                                      "column",
                                      "valve.rebound.port",
                                      "valve.rebound.stack",
                                      "valve.rebound.bleed",
                                      "valve.compression.port",
                                      "valve.compression.stack",
                                      "valve.compression.bleed",
                                      "tank"};
  CHECK(m->n_comps == 9, "%zu components", m->n_comps);
  for (size_t i = 0; i < 9 && i < m->n_comps; i++)
    CHECK(strcmp(m->comps[i].name, names[i]) == 0, "component %zu is %s", i,
          m->comps[i].name);
  /* Inner components point into stack_bleed's definition (lines 19-21). */
  long st = dm_model_find_comp(m, "valve.compression.stack");
  CHECK(st >= 0 && m->comps[st].where->line == 20 &&
            strstr(m->comps[st].where->file, "composite_bench.yaml"),
        "stack defined at line %d", st >= 0 ? m->comps[st].where->line : -1);
  /* valve.up is valving's node R: rebound.in (port.a), compression.out
   * (stack_bleed's node out). */
  char buf[512];
  CHECK(strcmp(tc_ports(m, "inlet", buf, sizeof buf),
               "pump.a column.a valve.rebound.port.a "
               "valve.compression.stack.b valve.compression.bleed.b") == 0,
        "inlet: %s", buf);
  CHECK(strcmp(tc_ports(m, "outlet", buf, sizeof buf),
               "valve.rebound.stack.b valve.rebound.bleed.b "
               "valve.compression.port.a tank.a") == 0,
        "outlet: %s", buf);
  CHECK(strcmp(tc_ports(m, "valve.rebound.mid", buf, sizeof buf),
               "valve.rebound.port.b valve.rebound.stack.a "
               "valve.rebound.bleed.a") == 0,
        "mid: %s", buf);
  CHECK(m->n_nodes == 4, "%zu nodes", m->n_nodes);
  /* Handed down: 40 mm^2 from valving, 6 mm default, 7 mm given. */
  CHECK(tc_param(m, "valve.rebound.stack", "A_port") == 40e-6, "A_port %g",
        tc_param(m, "valve.rebound.stack", "A_port"));
  CHECK(fabs(tc_param(m, "valve.rebound.port", "d") - 6e-3) < 1e-18, "d %g",
        tc_param(m, "valve.rebound.port", "d"));
  CHECK(fabs(tc_param(m, "valve.compression.port", "d") - 7e-3) < 1e-18, "d %g",
        tc_param(m, "valve.compression.port", "d"));
  CHECK(tc_param(m, "valve.compression.bleed", "clicks") == 5, "clicks %g",
        tc_param(m, "valve.compression.bleed", "clicks"));
  CHECK(tc_param(m, "valve.rebound.bleed", "clicks") == 10, "clicks %g",
        tc_param(m, "valve.rebound.bleed", "clicks"));
  dm_model_free(m);
}

static void test_sets(dm_registry *reg) {
  const char *sets[] = {"valve.mu=0.2", "valve.compression.stack.mu_f=0.3",
                        "valve.rebound.d_port=0.005"};
  dm_model *m;
  dm_error err = {0};
  int rc = dm_model_load("models/composite_bench.yaml", reg, sets, 3, &m, &err);
  CHECK(rc == DM_OK, "load: %s", err.msg);
  if (rc)
    return;
  /* valve.mu reaches the rebound stack through two levels; the inner
   * --set wins over what the composite hands down. */
  CHECK(tc_param(m, "valve.rebound.stack", "mu_f") == 0.2, "mu_f %g",
        tc_param(m, "valve.rebound.stack", "mu_f"));
  CHECK(tc_param(m, "valve.compression.stack", "mu_f") == 0.3, "mu_f %g",
        tc_param(m, "valve.compression.stack", "mu_f"));
  CHECK(tc_param(m, "valve.rebound.port", "d") == 0.005, "d %g",
        tc_param(m, "valve.rebound.port", "d"));
  dm_model_free(m);
  const char *bad[] = {"valve.rebound.nope=1"};
  rc = dm_model_load("models/composite_bench.yaml", reg, bad, 1, &m, &err);
  CHECK(rc == DM_EUSAGE &&
            strcmp(err.msg, "--set valve.rebound.nope: component "
                            "'valve.rebound' (composite stack_bleed) has no "
                            "parameter 'nope'") == 0,
        "%d %s", rc, err.msg);
}

int main(void) {
  dm_registry *reg = tc_registry();
  test_flat(reg);
  test_sets(reg);
  dm_registry_free(reg);
  return dm_test_end();
}

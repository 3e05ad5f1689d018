/* Fuzz target: the `--set COMP.KEY=VALUE` overrides. Each line of the input
 * is one override, applied to a fixed model (an equation type, a CSV
 * signal, a ramp, a solver block) as `damper run --set` would, then the
 * netlist is built and checked. */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "dm_builtin.h"
#include "dm_model.h"
#include "dm_netlist.h"
#include "fuzz_tmp.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

enum { MAX_SETS = 16 };

static const char model_yaml[] =
    "name: fuzz_set\n"
    "types:\n"
    "  eq_orifice:\n"
    "    ports: {a: hydraulic, b: hydraulic}\n"
    "    parameters:\n"
    "      Cd: 0.7\n"
    "      A: {value: 1 mm^2, unit: m^2}\n"
    "      dp_cr: {value: 10 Pa, unit: Pa}\n"
    "    variables:\n"
    "      Q: {unit: m^3/s, nominal: 1e-4}\n"
    "    equations:\n"
    "      - Q = Cd*A*sqrt(2/860)*(a.p - b.p)/((a.p - b.p)^2 + "
    "dp_cr^2)^0.25\n"
    "    flows: {a: Q, b: -Q}\n"
    "    outputs:\n"
    "      dp: {expr: a.p - b.p, unit: Pa}\n"
    "components:\n"
    "  c1:   {type: chamber, V: 0.1 l, p0: 50 bar}\n"
    "  v1:   {type: eq_orifice, A: 0.2 mm^2}\n"
    "  o1:   {type: orifice, Cd: 0.6, A: 0.1 mm^2}\n"
    "  t1:   {type: pressure_source, p: 1 bar}\n"
    "  pump: {type: flow_source, Q: {type: csv, file: flow_ramp.csv, "
    "time: time, column: flow}}\n"
    "  c2:   {type: chamber, V: 1 l, K: 1 GPa, p0: 1 bar}\n"
    "  t2:   {type: pressure_source, p: {type: ramp, to: 2 bar, duration: "
    "1 s}}\n"
    "connections:\n"
    "  up: [c1.a, v1.a, o1.a]\n"
    "  dn: [v1.b, o1.b, t1.a]\n"
    "  n2: [c2.a, pump.a]\n"
    "outputs: [c1.p, v1.Q, v1.dp, pump.Q]\n"
    "solver: {t_end: 20 ms, dt_out: 1 ms, rtol: 1e-6}\n";

static const char flow_ramp_csv[] = "time [ms],flow [l/min]\n"
                                    "0,0\n500,30\n1000,0\n";

static dm_registry *reg;
static const char *model_path;

static int fuzz_init(void) {
  dm_error err = {0};
  const char *csv = fuzz_tmp_path("flow_ramp.csv");
  model_path = fuzz_tmp_path("model.yaml");
  if (!csv || !model_path ||
      fuzz_tmp_write(csv, flow_ramp_csv, strlen(flow_ramp_csv)) ||
      fuzz_tmp_write(model_path, model_yaml, strlen(model_yaml)))
    return -1;
  if (dm_registry_new(&reg, &err) || dm_builtin_register(reg, &err))
    return -1;
  return 0;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  if (!reg && fuzz_init() != 0)
    abort();
  if (size > 4096)
    return 0;
  /* One override per line, as separate argv strings would be. */
  char *buf = malloc(size + 1);
  if (!buf)
    return 0;
  memcpy(buf, data, size);
  buf[size] = '\0';
  const char *sets[MAX_SETS];
  size_t n = 0;
  for (char *s = buf; s && n < MAX_SETS;) {
    char *nl = strchr(s, '\n');
    if (nl)
      *nl = '\0';
    sets[n++] = s;
    s = nl ? nl + 1 : NULL;
  }
  dm_error err = {0};
  dm_model *m;
  int rc = dm_model_load(model_path, reg, sets, n, &m, &err);
  if (rc == DM_OK) {
    dm_netlist *net;
    if (dm_netlist_build(m, &net, &err) == DM_OK)
      dm_netlist_free(net);
    dm_model_free(m);
  } else if (!err.msg[0]) {
    abort(); /* every refusal says why */
  }
  free(buf);
  return 0;
}

/* Engine pieces: registry, netlist structure, id vector, sparsity, signals,
 * probes and overrides, through the public API. */
#include <stddef.h>
#include <string.h>

#include "dm_runsim.h"
#include "dm_sim.h"
#include "dm_strmap.h"
#include "dm_test.h"
#include "dm_version.h"

static dm_registry *eng_registry(void) {
  dm_registry *reg;
  dm_error err = {0};
  dm_registry_new(&reg, &err);
  dm_builtin_register(reg, &err);
  return reg;
}

static void test_registry(void) {
  dm_registry *reg = eng_registry();
  dm_error err = {0};
  const dm_component_type *ch = dm_registry_find(reg, "chamber");
  CHECK(ch != NULL, "chamber not registered");
  CHECK(dm_registry_add(reg, ch, &err) == DM_EINPUT &&
            strcmp(err.msg, "component type 'chamber' is defined twice") == 0,
        "%s", err.msg);
  CHECK(strcmp(dm_registry_suggest(reg, "chambre"), "chamber") == 0,
        "suggestion");
  CHECK(dm_registry_suggest(reg, "xyzzyq") == NULL, "far suggestion");
  dm_registry_free(reg);
}

/* The ABI rule (dm_component.h): another major and a newer minor are
 * refused with the version in the message; an older minor is accepted, the
 * fields its shorter table lacks read as absent (rate: NULL), and it runs.
 * The tables are copies of position_source whose rate counts its calls. */
static int abi_rate_calls;
static int abi_counting_rate(dm_instance *inst, double t, double *rate) {
  abi_rate_calls++;
  return dm_type_position_source.rate(inst, t, rate);
}
static dm_component_type abi_current, abi_older;
static void *abi_short; /* exactly the bytes of ABI 1.0's table */
static int abi_types(dm_registry *reg, dm_error *err) {
  int rc = dm_builtin_register(reg, err);
  if (!rc)
    rc = dm_registry_add(reg, &abi_current, err);
  if (!rc)
    rc = dm_registry_add(reg, &abi_older, err);
  if (!rc)
    rc = dm_registry_add(reg, abi_short, err);
  return rc;
}

typedef struct abi_run {
  double d, worst, vmax;
  size_t n;
} abi_run;
static int abi_sample(void *user, double t, const double *v, dm_error *err) {
  (void)t;
  (void)err;
  abi_run *r = user;
  /* the damper's force d v, against the actuator's force */
  r->worst = fmax(r->worst, fabs(fabs(v[0]) - r->d * fabs(v[1])));
  r->vmax = fmax(r->vmax, fabs(v[1]));
  r->n++;
  return 0;
}

/* Runs a position source of the given type against a linear damper (d =
 * 1000 N*s/m, 10 mm at 2 Hz); returns the calls of its rate. */
static int abi_run_type(const char *type, abi_run *r) {
  char yaml[1024];
  snprintf(yaml, sizeof yaml,
           "components:\n"
           "  dyno: {type: %s, x: {type: sine, amplitude: 10 mm, frequency: "
           "2 Hz}}\n"
           "  damper: {type: linear_damper, d: 1000 N*s/m}\n"
           "  body: {type: fixed}\n"
           "connections:\n"
           "  rod: [dyno.a, damper.b]\n"
           "  ground: [body.a, damper.a]\n"
           "outputs: [dyno.F, dyno.v]\n"
           "solver: {t_end: 0.5 s, dt_out: 5 ms, rtol: 1e-8}\n",
           type);
  dm_sim *s = NULL;
  dm_error err = {0};
  memset(r, 0, sizeof *r);
  r->d = 1000;
  abi_rate_calls = 0;
  int rc =
      dm_sim_open_string(abi_types, yaml, strlen(yaml), type, NULL, &s, &err);
  if (!rc)
    rc = dm_sim_run(s, NULL, 0, abi_sample, r, NULL, &err);
  CHECK(rc == 0, "%s: %s", type, err.msg);
  dm_sim_close(s);
  return abi_rate_calls;
}

static void test_abi(void) {
  CHECK(DM_ABI_MAKE(1, 0) == 1, "the first plugins' ABI 1 is not 1.0");
  CHECK(DM_ABI_MAJOR_OF(DM_ABI_VERSION) == DM_ABI_MAJOR &&
            DM_ABI_MINOR_OF(DM_ABI_VERSION) == DM_ABI_MINOR,
        "ABI %d", DM_ABI_VERSION);
  CHECK(dm_abi_version() == DM_ABI_VERSION, "library ABI %d", dm_abi_version());
  dm_registry *reg = eng_registry();
  dm_error err = {0};
  char want[300];
  dm_component_type t = dm_type_chamber;

  /* another major: refused, rebuild */
  t.name = "new_major";
  t.abi_version = DM_ABI_MAKE(DM_ABI_MAJOR + 1, 0);
  CHECK(dm_registry_add(reg, &t, &err) == DM_EINPUT, "other major accepted");
  snprintf(want, sizeof want,
           "type 'new_major' was built for component ABI %d.0, this "
           "damperlab has ABI %d.%d; rebuild it",
           DM_ABI_MAJOR + 1, DM_ABI_MAJOR, DM_ABI_MINOR);
  CHECK(strcmp(err.msg, want) == 0, "%s", err.msg);
  t.name = "old_major";
  t.abi_version = DM_ABI_MAKE(DM_ABI_MAJOR - 1, DM_ABI_MINOR);
  CHECK(dm_registry_add(reg, &t, &err) == DM_EINPUT, "older major accepted");
  snprintf(want, sizeof want,
           "type 'old_major' was built for component ABI %d.%d, this "
           "damperlab has ABI %d.%d; rebuild it",
           DM_ABI_MAJOR - 1, DM_ABI_MINOR, DM_ABI_MAJOR, DM_ABI_MINOR);
  CHECK(strcmp(err.msg, want) == 0, "%s", err.msg);
  t.name = "negative";
  t.abi_version = -1;
  CHECK(dm_registry_add(reg, &t, &err) == DM_EINPUT, "ABI -1 accepted");

  /* a newer minor: refused, update or rebuild */
  t.name = "new_minor";
  t.abi_version = DM_ABI_MAKE(DM_ABI_MAJOR, DM_ABI_MINOR + 1);
  CHECK(dm_registry_add(reg, &t, &err) == DM_EINPUT, "newer minor accepted");
  snprintf(want, sizeof want,
           "type 'new_minor' was built for component ABI %d.%d, this "
           "damperlab has ABI %d.%d; update damperlab or rebuild it",
           DM_ABI_MAJOR, DM_ABI_MINOR + 1, DM_ABI_MAJOR, DM_ABI_MINOR);
  CHECK(strcmp(err.msg, want) == 0, "%s", err.msg);
  CHECK(dm_registry_find(reg, "new_minor") == NULL &&
            dm_registry_find(reg, "new_major") == NULL,
        "a refused type registered");

  /* the current minor: registered as given */
  t.name = "same_minor";
  t.abi_version = DM_ABI_VERSION;
  CHECK(dm_registry_add(reg, &t, &err) == DM_OK, "%s", err.msg);
  CHECK(dm_registry_find(reg, "same_minor") == &t, "current table copied");
  dm_registry_remove(reg, &t);
  dm_registry_free(reg);

  /* an older minor (1.0: no rate), three ways: a full table whose rate is
   * set, and a table of exactly 1.0's bytes (ASan sees a read past it) */
  abi_current = dm_type_position_source;
  abi_current.name = "current_position_source";
  abi_current.rate = abi_counting_rate;
  abi_older = abi_current;
  abi_older.name = "older_position_source";
  abi_older.abi_version = DM_ABI_MAKE(DM_ABI_MAJOR, 0);
  size_t bytes = offsetof(dm_component_type, rate);
  dm_component_type head = abi_older;
  head.name = "short_position_source";
  abi_short = malloc(bytes);
  memcpy(abi_short, &head, bytes);
  dm_registry_new(&reg, &err);
  CHECK(abi_types(reg, &err) == DM_OK, "%s", err.msg);
  const dm_component_type *older = dm_registry_find(reg, abi_older.name);
  const dm_component_type *shrt = dm_registry_find(reg, head.name);
  CHECK(older && older != &abi_older && older->rate == NULL &&
            memcmp(older, &abi_older, bytes) == 0,
        "1.0 table not read as 1.0");
  CHECK(shrt && shrt->rate == NULL && shrt->residual == abi_older.residual &&
            shrt->n_ports == 1,
        "short 1.0 table");
  CHECK(dm_registry_find(reg, abi_current.name) == &abi_current,
        "current table");
  /* removed by the table given, its copy freed (ASan: no leak) */
  size_t n = dm_registry_count(reg);
  dm_registry_remove(reg, &abi_older);
  CHECK(dm_registry_count(reg) == n - 1 &&
            !dm_registry_find(reg, abi_older.name),
        "older table not removed");
  dm_registry_free(reg);

  abi_run cur, old, sh;
  int calls = abi_run_type("current_position_source", &cur);
  CHECK(calls > 0, "the current table's rate not called");
  CHECK(cur.n == 101 && cur.worst < 1e-5 * cur.d * cur.vmax,
        "current: %zu samples, F - d v %g N", cur.n, cur.worst);
  calls = abi_run_type("older_position_source", &old);
  CHECK(calls == 0, "a 1.0 table's rate called %d times", calls);
  /* without the exact rate the damper sees IDA's differenced x': close
   * (measured: 3e-6 of d v_max with the rate, 3e-5 without) */
  CHECK(old.n == 101 && old.worst < 1e-3 * old.d * old.vmax,
        "older: %zu samples, F - d v %g N", old.n, old.worst);
  calls = abi_run_type("short_position_source", &sh);
  CHECK(calls == 0 && sh.n == 101 && sh.worst == old.worst,
        "short: %d calls, %zu samples, %g N", calls, sh.n, sh.worst);
  free(abi_short);
}

static void test_structure(void) {
  dm_registry *reg = eng_registry();
  dm_error err = {0};
  dm_model *m = NULL;
  dm_netlist *net = NULL;
  int rc = dm_model_load("models/drain_laminar.yaml", reg, NULL, 0, &m, &err);
  if (!rc)
    rc = dm_netlist_build(m, &net, &err);
  CHECK(rc == 0, "%s", err.msg);
  if (!rc) {
    /* Two node pressures and the tank's flow. */
    CHECK(net->n == 3, "unknowns %zu", net->n);
    CHECK(net->id[0] == 1.0 && net->id[1] == 0.0 && net->id[2] == 0.0,
          "id %g %g %g", net->id[0], net->id[1], net->id[2]);
    /* upper: chamber+tube on p_u and p_l; lower: tube on both, tank on Q;
     * tank equation on p_l: 2 + 3 + ... = 6 distinct entries. */
    CHECK(net->nnz == 6, "nnz %zu", net->nnz);
    CHECK(net->colptr[net->n] == (int64_t)net->nnz, "colptr");
    char name[256];
    dm_netlist_unknown_name(net, 2, name, sizeof name);
    CHECK(strcmp(name, "variable 'Q' of 'tank' (pressure_source)") == 0, "%s",
          name);
    dm_netlist_equation_name(net, 0, name, sizeof name);
    CHECK(strcmp(name, "flow balance of node 'upper'") == 0, "%s", name);
  }
  dm_netlist_free(net);
  dm_model_free(m);
  m = NULL;
  rc = dm_model_load("models/high_index.yaml", reg, NULL, 0, &m, &err);
  CHECK(rc == 0, "%s", err.msg);
  if (!rc) {
    rc = dm_netlist_build(m, &net, &err);
    CHECK(rc == DM_ESTRUCT, "high index accepted (rc %d)", rc);
    CHECK(strstr(err.msg, "node 'rod': 'dyno' prescribes its x but 'body' "
                          "(mass) holds it as a state") != NULL,
          "%s", err.msg);
  }
  dm_model_free(m);
  dm_registry_free(reg);
}

static void test_signals(void) {
  const char *paths[] = {"f.F", "body.v", "pump.Q", "tank.a.p"};
  dm_runsim s;
  int rc = dm_runsim_run(&s, "models/tri_table.yaml", NULL, 0, paths, 4);
  CHECK(rc == 0, "%s", s.err.msg);
  double worst_v = 0;
  for (size_t k = 0; k < s.n && !rc; k++) {
    double t = s.t[k];
    double F = t <= 0.5 ? 20 * t : 20 * (1 - t);
    CHECK(fabs(dm_runsim_at(&s, k, 0) - F) < 1e-9, "table at %g: %g", t,
          dm_runsim_at(&s, k, 0));
    /* v = integral of F/m: t^2 * 5 on the way up */
    double v = t <= 0.5 ? 5 * t * t : 2.5 - 5 * (1 - t) * (1 - t);
    worst_v = fmax(worst_v, fabs(dm_runsim_at(&s, k, 1) - v));
    /* triangle: 0 at t = 0, peak at T/4 = 0.1 s */
    double u = fmod(t / 0.4 + 0.25, 1.0);
    double q = u < 0.5 ? -1 + 4 * u : 1 - 4 * (u - 0.5);
    CHECK(fabs(dm_runsim_at(&s, k, 2) - q * 2.0 / 60000) < 1e-12,
          "triangle at %g: %g", t, dm_runsim_at(&s, k, 2));
    double p = t <= 0.1 ? 1e5 : t >= 0.3 ? 3e5 : 1e5 + 1e6 * (t - 0.1);
    /* The node pressure is an unknown, and outputs are interpolated
     * between steps: at the ramp's kinks that costs a little accuracy. */
    CHECK(fabs(dm_runsim_at(&s, k, 3) - p) < 1e-5 * p, "ramp at %g: %.9g", t,
          dm_runsim_at(&s, k, 3));
  }
  CHECK(worst_v < 1e-5, "velocity from the table force: error %g", worst_v);
  dm_runsim_free(&s);
}

static void test_csv_input(void) {
  const char *paths[] = {"pump.Q", "ch.p"};
  dm_runsim s;
  int rc = dm_runsim_run(&s, "models/csv_input.yaml", NULL, 0, paths, 2);
  CHECK(rc == 0, "%s", s.err.msg);
  double qmax = 30e-3 / 60, worst = 0;
  for (size_t k = 0; k < s.n; k++) {
    double t = s.t[k];
    double q = t <= 0.5 ? qmax * t / 0.5 : qmax * (1 - t) / 0.5;
    CHECK(fabs(dm_runsim_at(&s, k, 0) - q) < 1e-15, "Q(%g) = %g, want %g", t,
          dm_runsim_at(&s, k, 0), q);
    /* p = p0 + K/V * integral of Q */
    double vol = t <= 0.5 ? qmax * t * t : qmax * (0.5 - (1 - t) * (1 - t));
    worst = fmax(worst, fabs(dm_runsim_at(&s, k, 1) - (1e5 + 1e12 * vol)));
  }
  CHECK(worst < 1e-6 * 2.5e8, "pressure from the CSV flow: error %g", worst);
  dm_runsim_free(&s);
}

static void test_overrides(void) {
  const char *paths[] = {"chamber.p"};
  const char *sets[] = {"chamber.p0=20 bar", "solver.t_end=2 ms"};
  dm_runsim s;
  int rc = dm_runsim_run(&s, "models/drain_laminar.yaml", sets, 2, paths, 1);
  CHECK(rc == 0, "%s", s.err.msg);
  CHECK(s.n == 201 && fabs(dm_runsim_at(&s, 0, 0) - 20e5) < 1e-6,
        "override not applied: %zu samples, p0 %g", s.n,
        s.n ? dm_runsim_at(&s, 0, 0) : 0);
  dm_runsim_free(&s);
  const char *bad[] = {"chamber.p00=20 bar"};
  rc = dm_runsim_run(&s, "models/drain_laminar.yaml", bad, 1, paths, 1);
  CHECK(rc == DM_EUSAGE &&
            strcmp(s.err.msg, "--set chamber.p00: component 'chamber' "
                              "(chamber) has no parameter 'p00'") == 0,
        "%d %s", rc, s.err.msg);
  dm_runsim_free(&s);
  const char *unit[] = {"chamber.p0=20 kg"};
  rc = dm_runsim_run(&s, "models/drain_laminar.yaml", unit, 1, paths, 1);
  CHECK(rc == DM_EINPUT &&
            strstr(s.err.msg, "--set chamber.p0:1:1: "
                              "parameter 'p0' of 'chamber'") == s.err.msg,
        "%d %s", rc, s.err.msg);
  dm_runsim_free(&s);
}

static void test_probe_errors(void) {
  const char *paths[] = {"chamber.pressure"};
  dm_runsim s;
  int rc = dm_runsim_run(&s, "models/drain_laminar.yaml", NULL, 0, paths, 1);
  CHECK(rc == DM_EINPUT &&
            strstr(s.err.msg, "output 'chamber.pressure': "
                              "component 'chamber' (chamber) "
                              "has no 'pressure'; it has: p") == s.err.msg,
        "%s", s.err.msg);
  dm_runsim_free(&s);
  const char *p2[] = {"nowhere.p"};
  rc = dm_runsim_run(&s, "models/drain_laminar.yaml", NULL, 0, p2, 1);
  CHECK(rc == DM_EINPUT &&
            strcmp(s.err.msg, "output 'nowhere.p': no component or node named "
                              "'nowhere'") == 0,
        "%s", s.err.msg);
  dm_runsim_free(&s);
}

static void test_merge_keys(void) {
  dm_registry *reg = eng_registry();
  dm_error err = {0};
  dm_model *m = NULL;
  int rc = dm_model_load("models/merge_keys.yaml", reg, NULL, 0, &m, &err);
  CHECK(rc == 0, "%s", err.msg);
  if (!rc) {
    const dm_model_comp *c1 = &m->comps[0], *c2 = &m->comps[1];
    long V = dm_type_find_param(c1->type, "V");
    long K = dm_type_find_param(c1->type, "K");
    long p0 = dm_type_find_param(c1->type, "p0");
    CHECK(c1->p[V] == 1e-3 && c1->p[K] == 1.2e9 && c1->p[p0] == 2e5,
          "c1: V %g K %g p0 %g", c1->p[V], c1->p[K], c1->p[p0]);
    CHECK(c2->p[V] == 5e-3 && c2->p[K] == 1.2e9 && c2->p[p0] == 3e5,
          "c2: V %g K %g p0 %g", c2->p[V], c2->p[K], c2->p[p0]);
    /* a merged value keeps the location where it was written */
    CHECK(c2->pnode[K]->line == 5, "merged K at line %d", c2->pnode[K]->line);
  }
  dm_model_free(m);
  dm_registry_free(reg);
}

/* A model that extends another: mappings merge key by key, the rest of the
 * base stays, and the merged values keep the location they came from. */
static void test_extends(void) {
  dm_registry *reg = eng_registry();
  dm_error err = {0};
  dm_model *m = NULL;
  int rc = dm_model_load("../models/variants/monotube_soft_rebound.yaml", reg,
                         NULL, 0, &m, &err);
  CHECK(rc == 0, "%s", err.msg);
  if (!rc) {
    CHECK(strcmp(m->name, "monotube_soft_rebound") == 0, "name %s", m->name);
    long rs = dm_model_find_comp(m, "rebound_stack");
    long bl = dm_model_find_comp(m, "bleed");
    CHECK(rs >= 0 && bl >= 0 && m->n_comps == 12, "components %zu", m->n_comps);
    if (rs >= 0 && bl >= 0) {
      const dm_model_comp *c = &m->comps[rs];
      long d = dm_type_find_param(c->type, "discs");
      long rp = dm_type_find_param(c->type, "r_port");
      CHECK(strncmp(c->text[d], "34x0.20*4,", 10) == 0, "discs %s", c->text[d]);
      CHECK(c->p[rp] == 15e-3, "r_port from the base: %g", c->p[rp]);
      CHECK(strstr(c->pnode[rp]->file, "/monotube.yaml") != NULL,
            "r_port located in %s", c->pnode[rp]->file);
      CHECK(strstr(c->pnode[d]->file, "monotube_soft_rebound.yaml") != NULL,
            "discs located in %s", c->pnode[d]->file);
      const dm_model_comp *b = &m->comps[bl];
      CHECK(b->p[dm_type_find_param(b->type, "clicks")] == 20, "clicks");
      CHECK(b->p[dm_type_find_param(b->type, "D_b")] == 1.5e-3, "D_b");
    }
  }
  dm_model_free(m);
  dm_registry_free(reg);
}

static void test_strmap(void) {
  dm_strmap m = {0};
  char keys[2000][8];
  for (int i = 0; i < 2000; i++) {
    snprintf(keys[i], sizeof keys[i], "k%d", i);
    CHECK(dm_strmap_put(&m, keys[i], i) == 0, "put");
  }
  int ok = 1;
  for (int i = 0; i < 2000; i++)
    ok &= dm_strmap_get(&m, keys[i]) == i;
  CHECK(ok, "lookups");
  CHECK(dm_strmap_get(&m, "k2000") == -1 && m.n == 2000, "missing key");
  dm_strmap_free(&m);
}

int main(void) {
  test_registry();
  test_abi();
  test_structure();
  test_signals();
  test_csv_input();
  test_overrides();
  test_probe_errors();
  test_merge_keys();
  test_extends();
  test_strmap();
  return dm_test_end();
}

/* Component types declared by equations in YAML: an equation-defined
 * orifice against the C `orifice` type in a simulation and in the Jacobian
 * check, a mass-spring in equations against x0 cos(wt), and the messages
 * of bad declarations. */
#include <stdio.h>
#include <unistd.h>

#include "dm_dae.h"
#include "dm_eqtest.h"
#include "dm_runsim.h"
#include "dm_test.h"

/* The law of components/flow_law.c, written the way dm_orifice_flow
 * computes it: Q = c dp / sqrt(hypot(dp, dp_cr)), c = Cd A sqrt(2/rho),
 * dp_cr = rho/2 u^2, u = Re_cr mu / (rho D_h) / Cd, D_h = sqrt(4A/pi). */
#define EQ_U "(Re_cr*mu/(rho*sqrt(4*A/pi))/Cd)"
#define EQ_Q                                                                   \
  "Cd*A*sqrt(2/rho)*(a.p - b.p)/sqrt(hypot(a.p - b.p, 0.5*rho*" EQ_U "*" EQ_U  \
  "))"
#define EQ_PARAMS                                                              \
  "    parameters:\n"                                                          \
  "      Cd: {value: 0.7, min: 0, max: 1}\n"                                   \
  "      A: {unit: m^2, doc: flow area}\n"                                     \
  "      rho: {value: 860, unit: kg/m^3}\n"                                    \
  "      mu: {value: 0.017, unit: Pa*s}\n"                                     \
  "      Re_cr: 12\n"

static const char *const orifice_eq_yaml =
    "types:\n"
    "  orifice_eq:\n"
    "    doc: the orifice law in equations\n"
    "    ports: {a: hydraulic, b: hydraulic}\n" EQ_PARAMS "    flows:\n"
    "      a: " EQ_Q "\n"
    "      b: -" EQ_Q "\n"
    "    outputs:\n"
    "      Q: {expr: '" EQ_Q "', unit: m^3/s}\n"
    "      dp: {expr: a.p - b.p, unit: Pa}\n";

/* The same with the flow as an internal unknown. */
static const char *const orifice_var_yaml =
    "types:\n"
    "  orifice_var:\n"
    "    ports: {a: hydraulic, b: hydraulic}\n" EQ_PARAMS "    variables:\n"
    "      Q: {unit: m^3/s, nominal: 1e-4}\n"
    "    equations:\n"
    "      - Q = " EQ_Q "\n"
    "    flows: {a: Q, b: -Q}\n";

static const char *const osc_yaml =
    "types:\n"
    "  osc_eq:\n"
    "    doc: a mass on a spring whose other end is port a\n"
    "    ports: {a: translational}\n"
    "    parameters:\n"
    "      m: {value: 1, unit: kg}\n"
    "      k: {value: 39.47841760435743, unit: N/m}\n"
    "      x0: {value: 10 mm, unit: m}\n"
    "    variables:\n"
    "      x: {unit: m, nominal: 1e-2, start: x0}\n"
    "      v: {unit: m/s, nominal: 1e-1, start: 0 m/s}\n"
    "    equations:\n"
    "      - der(x) = v\n"
    "      - m*der(v) = -k*(x - a.x)\n"
    "    flows: {a: -k*(x - a.x)}\n"
    "    outputs: {f: {expr: k*(x - a.x), unit: N}}\n";

static char eq_path[128];

static const char *write_model(const char *text) {
  snprintf(eq_path, sizeof eq_path, "/tmp/dm_eqtype_%d.yaml", (int)getpid());
  FILE *f = fopen(eq_path, "w");
  if (!f)
    return NULL;
  fputs(text, f);
  fclose(f);
  return eq_path;
}

static int drain(const char *type, const dm_component_type *extra,
                 dm_runsim *s) {
  char text[1024];
  snprintf(text, sizeof text,
           "name: drain_orifice\n"
           "components:\n"
           "  chamber: {type: chamber, V: 0.1 l, K: 1.5 GPa, p0: 50 bar}\n"
           "  valve:   {type: %s, A: 0.2 mm^2}\n"
           "  tank:    {type: pressure_source, p: 1 bar}\n"
           "connections:\n"
           "  upper: [chamber.a, valve.a]\n"
           "  lower: [valve.b, tank.a]\n"
           "solver: {t_end: 20 ms, dt_out: 0.05 ms, rtol: 1e-8, atol: 1e-8}\n",
           type);
  const char *path = write_model(text);
  const char *paths[] = {"chamber.p", "tank.Q"};
  const dm_component_type *list[] = {extra, NULL};
  int rc = dm_runsim_run_with(s, extra ? list : NULL, path, NULL, 0, paths, 2);
  unlink(path);
  CHECK(rc == 0, "%s: %s", type, s->err.msg);
  return rc;
}

static void test_orifice_sim(void) {
  dm_component_type *eq = NULL, *var = NULL;
  dm_error err = {0};
  CHECK(dm_eqtest_build(orifice_eq_yaml, "orifice_eq", &eq, &err) == 0, "%s",
        err.msg);
  CHECK(dm_eqtest_build(orifice_var_yaml, "orifice_var", &var, &err) == 0, "%s",
        err.msg);
  if (!eq || !var)
    return;
  dm_runsim c, e, v;
  int rc = drain("orifice", NULL, &c);
  rc |= drain("orifice_eq", eq, &e);
  rc |= drain("orifice_var", var, &v);
  if (!rc) {
    CHECK(c.n == e.n && c.n == v.n && c.n == 401, "samples %zu %zu %zu", c.n,
          e.n, v.n);
    double worst = 0, worst_q = 0, worst_v = 0;
    for (size_t k = 0; k < c.n && k < e.n && k < v.n; k++) {
      const double pc = dm_runsim_at(&c, k, 0);
      worst = fmax(worst, fabs(dm_runsim_at(&e, k, 0) - pc) / fabs(pc));
      worst_v = fmax(worst_v, fabs(dm_runsim_at(&v, k, 0) - pc) / fabs(pc));
      worst_q =
          fmax(worst_q, fabs(dm_runsim_at(&e, k, 1) - dm_runsim_at(&c, k, 1)));
    }
    const double p_end = dm_runsim_at(&c, c.n - 1, 0);
    printf("drain through an orifice, 50 -> %.4g bar in 20 ms: max relative "
           "|p_eq - p_C| = %.3g (flows direct, %ld vs %ld steps), %.3g (flow "
           "as internal unknown), max |Q_eq - Q_C| = %.3g m^3/s\n",
           p_end / 1e5, worst, e.st.steps, c.st.steps, worst_v, worst_q);
    CHECK(p_end < 25e5, "chamber did not drain: %g Pa", p_end);
    CHECK(worst < 1e-9, "equation orifice differs by %g", worst);
    CHECK(worst_v < 1e-6, "orifice with internal Q differs by %g", worst_v);
  }
  dm_runsim_free(&c);
  dm_runsim_free(&e);
  dm_runsim_free(&v);
  dm_eqtype_free(eq);
  dm_eqtype_free(var);
}

static double eq_rand(unsigned *s) {
  *s = *s * 1103515245u + 12345u;
  return (double)((*s >> 8) & 0xffffff) / (double)0xffffff;
}

/* As tests/components/test_conformance.c: the type alone, every port on
 * its own node, analytic Jacobian against central differences. */
static void check_jacobian(const dm_component_type *t, const char *params) {
  char text[1024];
  int len = snprintf(text, sizeof text,
                     "components:\n  dut: {type: %s%s}\nconnections:\n",
                     t->name, params);
  for (size_t k = 0; k < t->n_ports; k++)
    len += snprintf(text + len, sizeof text - (size_t)len, "  n%zu: [dut.%s]\n",
                    k, t->ports[k].name);
  const char *path = write_model(text);
  dm_registry *reg = NULL;
  dm_model *m = NULL;
  dm_netlist *net = NULL;
  dm_error err = {0};
  int rc = dm_eqtest_registry(t, &reg, &err);
  if (!rc)
    rc = dm_model_load(path, reg, NULL, 0, &m, &err);
  if (!rc)
    rc = dm_netlist_build_ex(m, DM_NETLIST_NO_MATCHING, &net, &err);
  unlink(path);
  CHECK(rc == 0, "%s: %s", t->name, err.msg);
  if (!rc) {
    const size_t n = net->n;
    double *y = calloc(2 * n, sizeof *y), *yp = y + n;
    CHECK(dm_dae_init(net, 0.0, y, yp, &err) == 0, "init: %s", err.msg);
    unsigned seed = 4321u;
    double worst = 0;
    int outside = 0, analytic = 1;
    for (int trial = 0; trial < 30; trial++) {
      if (trial > 0)
        for (size_t i = 0; i < n; i++) {
          const double s = net->nominal[i];
          y[i] = s * (4 * eq_rand(&seed) - 2);
          yp[i] = s * 100 * (2 * eq_rand(&seed) - 1);
        }
      const double cj = trial % 3 == 0 ? 0.0 : 1e3 * trial;
      dm_jac_report r;
      rc = dm_dae_check_instance(net, 0, 0.1 * trial, y, yp, cj, &r);
      CHECK(rc == 0, "%s: callback returned %d at trial %d", t->name, rc,
            trial);
      worst = fmax(worst, r.max_err);
      outside += r.outside;
      analytic &= r.has_analytic;
    }
    printf("%-12s worst |J - FD| %.2e, %d outside pattern\n", t->name, worst,
           outside);
    CHECK(analytic, "%s: no analytic Jacobian", t->name);
    CHECK(worst < 1e-6, "%s: Jacobian error %g", t->name, worst);
    CHECK(outside == 0, "%s: %d entries outside the pattern", t->name, outside);
    free(y);
  }
  dm_netlist_free(net);
  dm_model_free(m);
  dm_registry_free(reg);
}

static void test_jacobians(void) {
  const struct {
    const char *yaml, *name, *params;
  } cases[] = {
      {orifice_eq_yaml, "orifice_eq", ", A: 1e-5"},
      {orifice_var_yaml, "orifice_var", ", A: 1e-5"},
      {osc_yaml, "osc_eq", ""},
  };
  for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
    dm_component_type *t = NULL;
    dm_error err = {0};
    CHECK(dm_eqtest_build(cases[i].yaml, cases[i].name, &t, &err) == 0, "%s",
          err.msg);
    if (t)
      check_jacobian(t, cases[i].params);
    dm_eqtype_free(t);
  }
}

static void test_oscillator(void) {
  dm_component_type *t = NULL;
  dm_error err = {0};
  CHECK(dm_eqtest_build(osc_yaml, "osc_eq", &t, &err) == 0, "%s", err.msg);
  if (!t)
    return;
  /* what the declaration made of it */
  CHECK(t->n_ports == 1 && t->n_vars == 2 && t->n_params == 3 &&
            t->n_outputs == 1,
        "tables %zu %zu %zu %zu", t->n_ports, t->n_vars, t->n_params,
        t->n_outputs);
  CHECK(t->vars[0].differential && t->vars[1].differential,
        "x and v should be differential");
  CHECK(t->ports[0].flags == 0, "port a flags %u", t->ports[0].flags);
  const char *path =
      write_model("name: osc\n"
                  "components:\n"
                  "  osc: {type: osc_eq}\n"
                  "  ground: {type: fixed}\n"
                  "connections:\n"
                  "  base: [osc.a, ground.a]\n"
                  "solver: {t_end: 10 s, dt_out: 5 ms, rtol: 1e-8, atol: "
                  "1e-8}\n");
  const char *paths[] = {"osc.x", "osc.v", "osc.f", "ground.F"};
  const dm_component_type *list[] = {t, NULL};
  dm_runsim s;
  int rc = dm_runsim_run_with(&s, list, path, NULL, 0, paths, 4);
  unlink(path);
  CHECK(rc == 0, "%s", s.err.msg);
  if (!rc) {
    const double w = 2 * M_PI, x0 = 0.01;
    double worst = 0, worst_e = 0, worst_f = 0;
    for (size_t k = 0; k < s.n; k++) {
      const double x = dm_runsim_at(&s, k, 0), v = dm_runsim_at(&s, k, 1);
      worst = fmax(worst, fabs(x - x0 * cos(w * s.t[k])));
      const double e = 0.5 * v * v + 0.5 * w * w * x * x,
                   e0 = 0.5 * w * w * x0 * x0;
      worst_e = fmax(worst_e, fabs(e - e0) / e0);
      /* the ground holds the spring: its reaction balances f */
      worst_f =
          fmax(worst_f, fabs(dm_runsim_at(&s, k, 2) + dm_runsim_at(&s, k, 3)));
    }
    printf("mass-spring in equations over 10 periods: max |x - x0 cos wt| = "
           "%.3g m (%.3g of x0), energy drift %.3g, ground balance %.3g N, "
           "%ld steps\n",
           worst, worst / x0, worst_e, worst_f, s.st.steps);
    CHECK(s.n == 2001, "samples %zu", s.n);
    CHECK(worst < 3000 * 1e-8 * x0, "error %g", worst);
    CHECK(worst_e < 1e-4, "energy drift %g", worst_e);
    /* an algebraic balance, read from the interpolant: within 100 rtol
     * of the force nominal (100 N), as for the C mass in test_closed_form */
    CHECK(worst_f < 100 * 1e-8 * 100, "ground reaction mismatch %g", worst_f);
  }
  dm_runsim_free(&s);
  dm_eqtype_free(t);
}

/* The example of the issue builds and registers. */
static void test_example(void) {
  static const char *const yaml =
      "types:\n"
      "  my_valve:\n"
      "    doc: spring-loaded valve in equations\n"
      "    ports: {a: hydraulic, b: hydraulic}\n"
      "    parameters: {Cd: 0.7, A: {value: 1 mm^2, unit: m^2}, p_crack: "
      "{value: 5 bar, unit: Pa}}\n"
      "    variables: {Q: {unit: m^3/s, nominal: 1e-4}}\n"
      "    equations:\n"
      "      - Q = Cd*A*sqrt(2/860)*(a.p - b.p)/((a.p-b.p)^2 + 1e4)^0.25\n"
      "    flows: {a: Q, b: -Q}\n"
      "    outputs: {dp: a.p - b.p}\n";
  dm_component_type *t = NULL;
  dm_registry *reg = NULL;
  dm_error err = {0};
  int rc = dm_eqtest_build(yaml, "my_valve", &t, &err);
  if (!rc)
    rc = dm_eqtest_registry(t, &reg, &err);
  CHECK(rc == 0, "%s", err.msg);
  if (!rc) {
    CHECK(dm_registry_find(reg, "my_valve") == t, "not registered");
    CHECK(fabs(t->params[1].def - 1e-6) < 1e-21 && t->params[2].def == 5e5,
          "A %g p_crack %g", t->params[1].def, t->params[2].def);
    CHECK(strcmp(t->outputs[0].unit, "1") == 0, "unit %s", t->outputs[0].unit);
    CHECK(t->vars[0].differential == 0 && t->vars[0].nominal == 1e-4,
          "Q should be algebraic");
  }
  dm_registry_free(reg);
  dm_eqtype_free(t);
}

#define HEAD                                                                   \
  "types:\n"                                                                   \
  "  my_valve:\n"                                                              \
  "    ports: {a: hydraulic, b: hydraulic}\n"

static void expect_error(const char *yaml, const char *msg) {
  dm_component_type *t = NULL;
  dm_error err = {0};
  int rc = dm_eqtest_build(yaml, "my_valve", &t, &err);
  CHECK(rc == DM_EINPUT && t == NULL, "built (rc %d)", rc);
  CHECK(strcmp(err.msg, msg) == 0, "\n  got      %s\n  expected %s", err.msg,
        msg);
  dm_eqtype_free(t);
}

static void test_errors(void) {
  expect_error(HEAD "    parameters: {Cd: 0.7}\n"
                    "    variables: {Q: {unit: m^3/s, nominal: 1e-4}}\n"
                    "    equations:\n"
                    "      - Q = Cdd*(a.p - b.p)\n"
                    "    flows: {a: Q, b: -Q}\n",
               "snippet:7:9: type 'my_valve': equation 1: unknown name 'Cdd' "
               "at column 5");
  expect_error(HEAD "    variables: {Q: {unit: m^3/s}}\n"
                    "    equations: [Q = min(a.p)]\n"
                    "    flows: {a: Q, b: -Q}\n",
               "snippet:5:17: type 'my_valve': equation 1: 'min' takes 2 "
               "arguments, got 1 at column 5");
  expect_error(HEAD "    flows: {a: (a.p - b.p, b: 0}\n",
               "snippet:4:16: type 'my_valve': flow at port 'a': expected ')' "
               "at column 11");
  expect_error(HEAD "    flows: {a: a.p - b.p}\n",
               "snippet:4:12: type 'my_valve': flows: port 'b' has no flow "
               "(write 0 if nothing flows there)");
  expect_error(HEAD "    flows: {a: 0, b: 0, c: 0}\n",
               "snippet:4:25: type 'my_valve': flows: 'c' is not a port");
  expect_error(HEAD "    variables: {Q: {unit: m^3/s}}\n"
                    "    equation: [Q = 0]\n"
                    "    flows: {a: Q, b: -Q}\n",
               "snippet:5:5: unknown key 'equation' in type 'my_valve' (did "
               "you mean 'equations'?)");
  expect_error(HEAD "    variables: {Q: {unit: m^3/s}}\n"
                    "    equations: [Q = 0, Q = 1]\n"
                    "    flows: {a: Q, b: -Q}\n",
               "snippet:5:16: type 'my_valve': 2 equations for 1 variable "
               "(one equation per variable)");
  expect_error(HEAD "    variables: {Q: {unit: m^3/s}}\n"
                    "    flows: {a: Q, b: -Q}\n",
               "snippet:3:5: type 'my_valve': key 'equations' is missing (one "
               "per variable)");
  expect_error("types:\n  my_valve:\n    ports: {a: electric}\n"
               "    flows: {a: 0}\n",
               "snippet:3:16: type 'my_valve': port 'a' must be hydraulic, "
               "translational or thermal");
  expect_error(HEAD "    parameters: {A: 1 mm^2}\n    flows: {a: 0, b: 0}\n",
               "snippet:4:21: type 'my_valve': parameter 'A': '1 mm^2' is not "
               "a plain number; a parameter with a unit reads {value: 1 mm^2, "
               "unit: <SI unit>}");
  expect_error(HEAD "    parameters: {A: {value: 1, unit: furlong}}\n"
                    "    flows: {a: 0, b: 0}\n",
               "snippet:4:38: type 'my_valve': parameter 'A': unknown unit "
               "'furlong'");
  expect_error(HEAD "    parameters: {t: 1}\n    flows: {a: 0, b: 0}\n",
               "snippet:4:18: type 'my_valve': parameter name 't' is reserved "
               "in expressions");
  expect_error(HEAD "    parameters: {a: 1}\n    flows: {a: 0, b: 0}\n",
               "snippet:4:18: type 'my_valve': parameter name 'a' is already "
               "used in this type");
  expect_error(HEAD "    parameters: {Cd: 1}\n"
                    "    variables: {Cd: {unit: 1}}\n"
                    "    equations: [Cd = 1]\n"
                    "    flows: {a: 0, b: 0}\n",
               "snippet:5:17: type 'my_valve': variable name 'Cd' is already "
               "used in this type");
  expect_error(HEAD "    flows: {a: 0, b: 0}\n"
                    "    outputs: {dp: a.p - c.p}\n",
               "snippet:5:19: type 'my_valve': output 'dp': unknown name 'c.p' "
               "at column 7");
  expect_error(HEAD "    variables: {x: {start: k*2}}\n"
                    "    equations: [x = 1]\n"
                    "    flows: {a: 0, b: 0}\n",
               "snippet:4:28: type 'my_valve': variable 'x': start: unknown "
               "name 'k' at column 1");
  expect_error(HEAD "    variables: {x: {start: a.p}}\n"
                    "    equations: [x = 1]\n"
                    "    flows: {a: 0, b: 0}\n",
               "snippet:4:28: type 'my_valve': variable 'x': start: unknown "
               "name 'a.p' at column 1");
  expect_error(HEAD "    parameters: {k: 1}\n"
                    "    flows: {a: der(k), b: 0}\n",
               "snippet:5:16: type 'my_valve': flow at port 'a': der(k): 'k' "
               "is not an unknown at column 5");
  expect_error("types:\n  my_valve:\n    flows: {}\n",
               "snippet:3:5: type 'my_valve': key 'ports' is missing");
}

int main(void) {
  test_example();
  test_errors();
  test_jacobians();
  test_orifice_sim();
  test_oscillator();
  return dm_test_end();
}

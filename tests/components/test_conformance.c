/* One conformance harness over every registered component type: each is
 * instantiated alone (every port on its own node) with its defaults and
 * example values for required parameters (a text parameter takes the
 * example quoted in its doc string), and at random points around its
 * nominal scales its analytic Jacobian must match central finite
 * differences, every nonzero must lie inside the declared pattern, and the
 * residual must be finite. The engine's own finite-difference fallback is
 * checked against the analytic Jacobians too. */
#include <float.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "../unit/dm_test.h"
#include "dm_builtin.h"
#include "dm_dae.h"

/* Required parameters whose unit alone gives no usable example: a release
 * pressure of 1 Pa would put the switch far from the nominal 1e5 Pa that
 * the random points sample around. */
static const struct {
  const char *type, *param;
  double v;
} conf_overrides[] = {
    {"gas_release", "p_rel", 8e4},
};

/* A value for a required parameter of type t, chosen by its unit. */
static double conf_example(const dm_component_type *t, const dm_param_def *p) {
  for (size_t k = 0; k < sizeof conf_overrides / sizeof conf_overrides[0]; k++)
    if (strcmp(t->name, conf_overrides[k].type) == 0 &&
        strcmp(p->name, conf_overrides[k].param) == 0)
      return conf_overrides[k].v;
  double v = 1.0;
  if (strcmp(p->unit, "m^2") == 0)
    v = 1e-5;
  else if (strcmp(p->unit, "m") == 0)
    v = 2e-3;
  else if (strcmp(p->unit, "m^3") == 0)
    v = 1e-4;
  else if (strcmp(p->unit, "N/m") == 0)
    v = 2e4;
  else if (strcmp(p->unit, "N*s/m") == 0)
    v = 800;
  else if (strcmp(p->unit, "kg") == 0)
    v = 0.7;
  if (v < p->min || ((p->flags & DM_PARAM_MIN_OPEN) && v <= p->min))
    v = p->min + 1.0;
  if (v > p->max)
    v = p->max;
  return v;
}

static int conf_model(const dm_component_type *t, const char *path) {
  FILE *f = fopen(path, "w");
  if (!f)
    return -1;
  fprintf(f, "components:\n  dut:\n    type: %s\n", t->name);
  for (size_t k = 0; k < t->n_params; k++) {
    const dm_param_def *p = &t->params[k];
    if (p->kind == DM_PARAM_SIGNAL)
      /* time-varying, so that derivative terms are exercised */
      fprintf(f,
              "    %s: {type: sine, amplitude: %.17g, frequency: 3, "
              "offset: %.17g}\n",
              p->name, p->def != 0 ? 0.5 * fabs(p->def) : 1.0, p->def);
    else if (p->kind == DM_PARAM_TEXT) {
      /* the example quoted in its doc string */
      const char *q0 = p->doc ? strchr(p->doc, '"') : NULL;
      const char *q1 = q0 ? strchr(q0 + 1, '"') : NULL;
      if (!q1) {
        fclose(f);
        return -1;
      }
      fprintf(f, "    %s: \"%.*s\"\n", p->name, (int)(q1 - q0 - 1), q0 + 1);
    } else if (p->flags & DM_PARAM_REQUIRED)
      fprintf(f, "    %s: %.17g\n", p->name, conf_example(t, p));
  }
  fprintf(f, "connections:\n");
  for (size_t k = 0; k < t->n_ports; k++)
    fprintf(f, "  n%zu: [dut.%s]\n", k, t->ports[k].name);
  fclose(f);
  return 0;
}

static double conf_rand(unsigned *s) {
  *s = *s * 1103515245u + 12345u;
  return (double)((*s >> 8) & 0xffffff) / (double)0xffffff;
}

static void conf_type(dm_registry *reg, const dm_component_type *t) {
  char path[64];
  snprintf(path, sizeof path, "/tmp/dm_conf_%d_%s.yaml", (int)getpid(),
           t->name);
  CHECK(conf_model(t, path) == 0,
        "cannot write %s (a text parameter without a quoted example in its "
        "doc?)",
        path);
  dm_error err = {0};
  dm_model *m = NULL;
  dm_netlist *net = NULL;
  int rc = dm_model_load(path, reg, NULL, 0, &m, &err);
  if (!rc)
    rc = dm_netlist_build_ex(m, DM_NETLIST_NO_MATCHING, &net, &err);
  CHECK(rc == 0, "%s: %s", t->name, err.msg);
  unlink(path);
  if (rc) {
    dm_model_free(m);
    return;
  }
  size_t n = net->n;
  double *y = calloc(2 * n, sizeof *y), *yp = y + n;
  CHECK(dm_dae_init(net, 0.0, y, yp, &err) == 0, "%s init: %s", t->name,
        err.msg);
  unsigned seed = 12345u;
  double worst = 0, worst_fd = 0;
  int outside = 0;
  for (int trial = 0; trial < 20; trial++) {
    if (trial > 0)
      for (size_t i = 0; i < n; i++) {
        double s = net->nominal[i];
        y[i] = s * (4 * conf_rand(&seed) - 2);
        yp[i] = s * 100 * (2 * conf_rand(&seed) - 1);
        /* temperatures are absolute: 240..390 K around the 300 K nominal */
        if (i < net->n_nodes && net->nodes[i].domain == DM_THERMAL) {
          y[i] = s * (0.8 + 0.5 * conf_rand(&seed));
          yp[i] = 0.1 * yp[i];
        }
      }
    double t0 = 0.1 * trial, cj = trial % 3 == 0 ? 0.0 : 1e3 * trial;
    dm_jac_report r;
    rc = dm_dae_check_instance(net, 0, t0, y, yp, cj, &r);
    CHECK(rc == 0, "%s: callback returned %d at trial %d", t->name, rc, trial);
    if (rc)
      break;
    worst = fmax(worst, r.max_err);
    outside += r.outside;
    /* Residual finite at this point. */
    double *F = calloc(n, sizeof *F);
    long bad;
    CHECK(dm_dae_residual(net, t0, y, yp, F, &bad) == 0, "%s residual",
          t->name);
    for (size_t i = 0; i < n; i++)
      CHECK(isfinite(F[i]), "%s: F[%zu] not finite", t->name, i);
    free(F);
    /* The engine's FD fallback on the same point. */
    if (t->jacobian) {
      dm_inst *in = &net->inst[0];
      size_t nl = in->n_local;
      double *ja = malloc(nl * nl * sizeof *ja);
      dm_dae_local_jacobian(net, 0, t0, y, yp, cj);
      memcpy(ja, in->lJ, nl * nl * sizeof *ja);
      dm_component_type fdt = *t;
      fdt.jacobian = NULL;
      in->pub.type = &fdt;
      dm_dae_local_jacobian(net, 0, t0, y, yp, cj);
      in->pub.type = t;
      for (size_t r2 = 0; r2 < nl; r2++) {
        double rowscale = 0;
        for (size_t c = 0; c < nl; c++)
          rowscale =
              fmax(rowscale, fabs(ja[r2 * nl + c]) * net->nominal[in->gidx[c]]);
        for (size_t c = 0; c < nl && rowscale > 0; c++) {
          /* The fallback's forward step h = sqrt(eps) max(|y|, nominal)
           * cannot resolve less than the roundoff of its two residuals,
           * about 2 eps |F| / h (a moving chamber wall at cj = 0). */
          const double nomc = net->nominal[in->gidx[c]];
          const double h = sqrt(DBL_EPSILON) * fmax(fabs(in->ly[c]), nomc);
          const double noise = 2.0 * DBL_EPSILON * fabs(in->lF[r2]) / h;
          worst_fd = fmax(
              worst_fd,
              fmax(fabs(ja[r2 * nl + c] - in->lJ[r2 * nl + c]) - noise, 0.0) *
                  nomc / rowscale);
        }
      }
      free(ja);
    }
  }
  printf("%-22s %-9s worst |J - FD| %.2e, engine FD fallback %.2e, %d "
         "outside pattern\n",
         t->name, t->jacobian ? "analytic" : "FD", worst, worst_fd, outside);
  CHECK(worst < 1e-6, "%s: Jacobian error %g", t->name, worst);
  CHECK(worst_fd < 1e-5, "%s: FD fallback differs by %g", t->name, worst_fd);
  CHECK(outside == 0, "%s: %d nonzeros outside the declared pattern", t->name,
        outside);
  free(y);
  dm_netlist_free(net);
  dm_model_free(m);
}

/* A type with a deliberately wrong Jacobian must be caught. */
static int conf_bad_jac(dm_instance *in, const dm_eval *ev, double cj,
                        double *J) {
  (void)in;
  (void)ev;
  J[0] = 1.01 * cj * 1e-4 / 1.5e9; /* 1 % off: V/K cj with V = 1e-4 */
  return 0;
}

static void conf_detects_errors(dm_registry *reg) {
  const dm_component_type *ch = dm_registry_find(reg, "chamber");
  CHECK(ch != NULL, "no chamber type");
  if (!ch)
    return;
  dm_component_type bad = *ch;
  bad.name = "bad_chamber";
  bad.jacobian = conf_bad_jac;
  dm_registry *r2;
  dm_error err = {0};
  dm_registry_new(&r2, &err);
  dm_registry_add(r2, &bad, &err);
  const char *path = "/tmp/dm_conf_bad.yaml";
  FILE *f = fopen(path, "w");
  fprintf(f, "components:\n  dut: {type: bad_chamber, V: 1e-4}\n"
             "connections:\n  n: [dut.a]\n");
  fclose(f);
  dm_model *m = NULL;
  dm_netlist *net = NULL;
  int rc = dm_model_load(path, r2, NULL, 0, &m, &err);
  if (!rc)
    rc = dm_netlist_build_ex(m, DM_NETLIST_NO_MATCHING, &net, &err);
  CHECK(rc == 0, "%s", err.msg);
  if (!rc) {
    double y[1] = {2e5}, yp[1] = {1e6};
    dm_jac_report r;
    dm_dae_check_instance(net, 0, 0.0, y, yp, 1e3, &r);
    CHECK(fabs(r.max_err - 0.01) < 1e-4,
          "a 1%% Jacobian error was measured as %g", r.max_err);
  }
  unlink(path);
  dm_netlist_free(net);
  dm_model_free(m);
  dm_registry_free(r2);
}

int main(void) {
  dm_registry *reg;
  dm_error err = {0};
  CHECK(dm_registry_new(&reg, &err) == 0, "registry");
  CHECK(dm_builtin_register(reg, &err) == 0, "%s", err.msg);
  CHECK(dm_registry_count(reg) >= 11, "only %zu types", dm_registry_count(reg));
  for (size_t i = 0; i < dm_registry_count(reg); i++)
    conf_type(reg, dm_registry_at(reg, i));
  conf_detects_errors(reg);
  dm_registry_free(reg);
  return dm_test_end();
}

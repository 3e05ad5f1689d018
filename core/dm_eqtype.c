#include "dm_eqtype.h"

#include <ctype.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dm_domain.h"
#include "dm_expr.h"
#include "dm_units.h"

/* The type and everything it owns; `t` first, so that dm_eqtype_free can
 * recover the whole from the public pointer. Callbacks do not cast the
 * type (the engine may hand them a copy): setup stores this in the
 * instance data. */
typedef struct eqtype {
  dm_component_type t;
  char **strs; /* every owned string */
  size_t n_strs, cap_strs;
  dm_port_def *ports;
  dm_param_def *params;
  dm_var_def *vars;
  dm_output_def *outputs;
  dm_expr **rows;   /* n_local: port flows, then the equations */
  dm_expr **outs;   /* n_outputs */
  dm_expr **starts; /* n_vars, NULL where no start is given */
  dm_expr_sym *syms;
  size_t n_syms;
  size_t work; /* doubles of workspace per instance */
} eqtype;

typedef struct eqtype_inst {
  const eqtype *eq;
  double work[];
} eqtype_inst;

static const char *const eqtype_reserved[] = {
    "t",    "pi",  "der",  "sqrt", "exp", "log",   "sin", "cos", "tan",
    "tanh", "abs", "sign", "min",  "max", "hypot", "pow", NULL};

/* ---- callbacks ---- */

static dm_expr_env eqtype_env(const dm_instance *inst, const dm_eval *ev) {
  return (dm_expr_env){.t = ev->t, .p = inst->p, .y = ev->y, .yp = ev->yp};
}

static int eqtype_setup(dm_instance *inst, dm_builder *b, dm_error *err) {
  eqtype_inst *d = inst->data;
  const eqtype *eq = (const eqtype *)inst->type;
  d->eq = eq;
  const size_t n = dm_type_n_local(&eq->t);
  for (size_t r = 0; r < n; r++)
    for (size_t k = 0; k < dm_expr_n_deps(eq->rows[r]); k++) {
      int deriv, slot;
      dm_expr_dep(eq->rows[r], k, &deriv, &slot);
      const int rc = dm_builder_depends(b, (int)r, slot);
      if (rc)
        return dm_error_set(err, rc, "cannot declare Jacobian entry (%zu,%d)",
                            r, slot);
    }
  return DM_OK;
}

static int eqtype_init(dm_instance *inst, double t0, double *y, double *yp,
                       dm_error *err) {
  eqtype_inst *d = inst->data;
  const eqtype *eq = d->eq;
  (void)yp;
  const dm_expr_env env = {.t = t0, .p = inst->p, .y = y, .yp = yp};
  for (size_t j = 0; j < eq->t.n_vars; j++) {
    if (!eq->starts[j])
      continue;
    double v;
    if (dm_expr_eval(eq->starts[j], &env, d->work, &v, NULL) != 0)
      return dm_error_set(err, DM_EINPUT,
                          "start value of variable '%s' cannot be evaluated "
                          "(division by zero or out of domain)",
                          eq->vars[j].name);
    y[eq->t.n_ports + j] = v;
  }
  return DM_OK;
}

static int eqtype_residual(dm_instance *inst, const dm_eval *ev, double *F) {
  eqtype_inst *d = inst->data;
  const eqtype *eq = d->eq;
  const dm_expr_env env = eqtype_env(inst, ev);
  const size_t n = dm_type_n_local(&eq->t);
  for (size_t r = 0; r < n; r++) {
    const int rc = dm_expr_eval(eq->rows[r], &env, d->work, &F[r], NULL);
    if (rc)
      return rc;
  }
  return 0;
}

static int eqtype_jacobian(dm_instance *inst, const dm_eval *ev, double cj,
                           double *J) {
  eqtype_inst *d = inst->data;
  const eqtype *eq = d->eq;
  const dm_expr_env env = eqtype_env(inst, ev);
  const size_t n = dm_type_n_local(&eq->t);
  for (size_t r = 0; r < n; r++) {
    const int rc =
        dm_expr_add_jacobian(eq->rows[r], &env, d->work, cj, 1.0, J + r * n);
    if (rc)
      return rc;
  }
  return 0;
}

static int eqtype_output(dm_instance *inst, const dm_eval *ev, double *out) {
  eqtype_inst *d = inst->data;
  const eqtype *eq = d->eq;
  const dm_expr_env env = eqtype_env(inst, ev);
  for (size_t k = 0; k < eq->t.n_outputs; k++)
    if (dm_expr_eval(eq->outs[k], &env, d->work, &out[k], NULL) != 0)
      out[k] = NAN;
  return 0;
}

/* ---- building ---- */

static char *eqtype_dup(eqtype *eq, const char *s) {
  if (eq->n_strs == eq->cap_strs) {
    size_t cap = eq->cap_strs ? 2 * eq->cap_strs : 32;
    char **p = realloc(eq->strs, cap * sizeof *p);
    if (!p)
      return NULL;
    eq->strs = p;
    eq->cap_strs = cap;
  }
  char *c = strdup(s);
  if (c)
    eq->strs[eq->n_strs++] = c;
  return c;
}

static int eqtype_is_name(const char *s) {
  if (!(isalpha((unsigned char)*s) || *s == '_'))
    return 0;
  for (; *s; s++)
    if (!(isalnum((unsigned char)*s) || *s == '_'))
      return 0;
  return 1;
}

/* A new name for a port, parameter, variable or output: an identifier,
 * not reserved, not used before in this type. */
static int eqtype_check_name(const eqtype *eq, const char *tname,
                             const dm_ynode *key, const char *what,
                             dm_error *err) {
  const char *s = key->str;
  if (!eqtype_is_name(s))
    return dm_yaml_error(err, key,
                         "type '%s': %s name '%s' must be letters, digits "
                         "and '_', starting with a letter",
                         tname, what, s);
  for (const char *const *r = eqtype_reserved; *r; r++)
    if (strcmp(*r, s) == 0)
      return dm_yaml_error(err, key,
                           "type '%s': %s name '%s' is reserved in "
                           "expressions",
                           tname, what, s);
  const dm_component_type *t = &eq->t;
  int dup = 0;
  for (size_t i = 0; i < t->n_ports; i++)
    dup |= strcmp(eq->ports[i].name, s) == 0;
  for (size_t i = 0; i < t->n_params; i++)
    dup |= strcmp(eq->params[i].name, s) == 0;
  for (size_t i = 0; i < t->n_vars; i++)
    dup |= strcmp(eq->vars[i].name, s) == 0;
  for (size_t i = 0; i < t->n_outputs; i++)
    dup |= strcmp(eq->outputs[i].name, s) == 0;
  if (dup)
    return dm_yaml_error(err, key,
                         "type '%s': %s name '%s' is already used in this "
                         "type",
                         tname, what, s);
  return DM_OK;
}

static int eqtype_nomem(dm_error *err) {
  return dm_error_set(err, DM_ENOMEM, "out of memory");
}

static int eqtype_add_sym(eqtype *eq, const char *name, dm_expr_space space,
                          int slot) {
  const char *c = eqtype_dup(eq, name);
  if (!c)
    return DM_ENOMEM;
  eq->syms[eq->n_syms++] = (dm_expr_sym){c, space, slot};
  return DM_OK;
}

/* Compiles the scalar n; errors say where and what (`what` e.g.
 * "equation 1"). */
static int eqtype_compile(eqtype *eq, const char *tname, const dm_ynode *n,
                          const char *what, unsigned flags, dm_expr **out,
                          dm_error *err) {
  if (n->kind != DM_Y_SCALAR)
    return dm_yaml_error(err, n, "type '%s': %s must be an expression, not %s",
                         tname, what, dm_yaml_kind_name(n->kind));
  dm_error e2 = {0};
  int rc = dm_expr_compile(n->str, eq->syms, eq->n_syms, flags, out, &e2);
  if (rc == DM_ENOMEM)
    return eqtype_nomem(err);
  if (rc)
    return dm_yaml_error(err, n, "type '%s': %s: %s", tname, what, e2.msg);
  size_t w = dm_expr_work_size(*out);
  if (w > eq->work)
    eq->work = w;
  return DM_OK;
}

static int eqtype_ports(eqtype *eq, const char *tname, const dm_ynode *m,
                        dm_error *err) {
  int rc = dm_yaml_expect(m, DM_Y_MAP, "key 'ports'", err);
  if (rc)
    return rc;
  if (m->n == 0)
    return dm_yaml_error(err, m, "type '%s': needs at least one port", tname);
  eq->ports = calloc(m->n, sizeof *eq->ports);
  if (!eq->ports)
    return eqtype_nomem(err);
  eq->t.ports = eq->ports;
  for (size_t i = 0; i < m->n; i++) {
    const dm_ynode *k = m->keys[i], *v = m->items[i];
    if ((rc = eqtype_check_name(eq, tname, k, "port", err)))
      return rc;
    dm_domain dom;
    if (v->kind != DM_Y_SCALAR || dm_domain_parse(v->str, &dom) != 0)
      return dm_yaml_error(err, v, "type '%s': port '%s' must be %s", tname,
                           k->str, dm_domain_names());
    const char *name = eqtype_dup(eq, k->str);
    if (!name)
      return eqtype_nomem(err);
    eq->ports[i] = (dm_port_def){name, dom, 0u, NULL};
    eq->t.n_ports = i + 1;
  }
  return DM_OK;
}

static int eqtype_params(eqtype *eq, const char *tname, const dm_ynode *m,
                         dm_error *err) {
  int rc = dm_yaml_expect(m, DM_Y_MAP, "key 'parameters'", err);
  if (rc)
    return rc;
  eq->params = calloc(m->n ? m->n : 1, sizeof *eq->params);
  if (!eq->params)
    return eqtype_nomem(err);
  eq->t.params = eq->params;
  static const char *const keys[] = {"value", "unit", "doc",
                                     "min",   "max",  NULL};
  for (size_t i = 0; i < m->n; i++) {
    const dm_ynode *k = m->keys[i], *v = m->items[i];
    if ((rc = eqtype_check_name(eq, tname, k, "parameter", err)))
      return rc;
    char what[256];
    snprintf(what, sizeof what, "type '%s': parameter '%s'", tname, k->str);
    dm_param_def p = {NULL,     "1",  0.0,           -HUGE_VAL,
                      HUGE_VAL, NULL, DM_PARAM_REAL, 0u};
    const dm_ynode *val = v, *doc = NULL, *lo = NULL, *hi = NULL;
    if (v->kind == DM_Y_MAP) {
      if ((rc = dm_yaml_check_keys(v, keys, what, err)))
        return rc;
      const dm_ynode *u = dm_yaml_get(v, "unit");
      if (u) {
        if ((rc = dm_yaml_expect(u, DM_Y_SCALAR, "unit", err)))
          return rc;
        dm_error e2 = {0};
        if (dm_units_valid(u->str, &e2))
          return dm_yaml_error(err, u, "%s: %s", what, e2.msg);
        if (!(p.unit = eqtype_dup(eq, u->str)))
          return eqtype_nomem(err);
      }
      val = dm_yaml_get(v, "value");
      doc = dm_yaml_get(v, "doc");
      lo = dm_yaml_get(v, "min");
      hi = dm_yaml_get(v, "max");
    }
    if (val && v->kind == DM_Y_SCALAR) {
      dm_error e2 = {0};
      if (dm_units_convert(v->str, "1", &p.def, &e2) != DM_OK)
        return dm_yaml_error(err, v,
                             "%s: '%s' is not a plain number; a parameter "
                             "with a unit reads {value: %s, unit: <SI "
                             "unit>}",
                             what, v->str, v->str);
    } else if (val) {
      if ((rc = dm_yaml_quantity(val, p.unit, what, &p.def, err)))
        return rc;
    } else
      p.flags |= DM_PARAM_REQUIRED;
    if (lo && (rc = dm_yaml_quantity(lo, p.unit, what, &p.min, err)))
      return rc;
    if (hi && (rc = dm_yaml_quantity(hi, p.unit, what, &p.max, err)))
      return rc;
    if (!(p.min <= p.max) || (val && (p.def < p.min || p.def > p.max)))
      return dm_yaml_error(err, v, "%s: value outside [min, max]", what);
    if (doc && (rc = dm_yaml_expect(doc, DM_Y_SCALAR, "doc", err)))
      return rc;
    if (!(p.name = eqtype_dup(eq, k->str)) ||
        (doc && !(p.doc = eqtype_dup(eq, doc->str))))
      return eqtype_nomem(err);
    eq->params[i] = p;
    eq->t.n_params = i + 1;
  }
  return DM_OK;
}

static int eqtype_vars(eqtype *eq, const char *tname, const dm_ynode *m,
                       const dm_ynode **starts, dm_error *err) {
  int rc = dm_yaml_expect(m, DM_Y_MAP, "key 'variables'", err);
  if (rc)
    return rc;
  eq->vars = calloc(m->n ? m->n : 1, sizeof *eq->vars);
  if (!eq->vars)
    return eqtype_nomem(err);
  eq->t.vars = eq->vars;
  static const char *const keys[] = {"unit",  "nominal", "differential",
                                     "start", "doc",     NULL};
  for (size_t i = 0; i < m->n; i++) {
    const dm_ynode *k = m->keys[i], *v = m->items[i];
    if ((rc = eqtype_check_name(eq, tname, k, "variable", err)))
      return rc;
    char what[256];
    snprintf(what, sizeof what, "type '%s': variable '%s'", tname, k->str);
    if ((rc = dm_yaml_expect(v, DM_Y_MAP, what, err)) ||
        (rc = dm_yaml_check_keys(v, keys, what, err)))
      return rc;
    dm_var_def d = {NULL, "1", 0, 1.0, NULL};
    const dm_ynode *u = dm_yaml_get(v, "unit"),
                   *nom = dm_yaml_get(v, "nominal");
    const dm_ynode *dif = dm_yaml_get(v, "differential"),
                   *doc = dm_yaml_get(v, "doc");
    if (u) {
      if ((rc = dm_yaml_expect(u, DM_Y_SCALAR, "unit", err)))
        return rc;
      dm_error e2 = {0};
      if (dm_units_valid(u->str, &e2))
        return dm_yaml_error(err, u, "%s: %s", what, e2.msg);
      if (!(d.unit = eqtype_dup(eq, u->str)))
        return eqtype_nomem(err);
    }
    if (nom) {
      if ((rc = dm_yaml_quantity(nom, d.unit, what, &d.nominal, err)))
        return rc;
      if (!(d.nominal > 0 && isfinite(d.nominal)))
        return dm_yaml_error(err, nom, "%s: nominal must be > 0", what);
    }
    if (dif) {
      if (dif->kind == DM_Y_SCALAR && strcmp(dif->str, "true") == 0)
        d.differential = 1;
      else if (!(dif->kind == DM_Y_SCALAR && strcmp(dif->str, "false") == 0))
        return dm_yaml_error(err, dif, "%s: differential must be true or false",
                             what);
    }
    if (doc && (rc = dm_yaml_expect(doc, DM_Y_SCALAR, "doc", err)))
      return rc;
    if (!(d.name = eqtype_dup(eq, k->str)) ||
        (doc && !(d.doc = eqtype_dup(eq, doc->str))))
      return eqtype_nomem(err);
    starts[i] = dm_yaml_get(v, "start");
    eq->vars[i] = d;
    eq->t.n_vars = i + 1;
  }
  return DM_OK;
}

/* Start value: a quantity in the variable's unit, or an expression over the
 * parameters and t. */
static int eqtype_start(eqtype *eq, const char *tname, size_t j,
                        const dm_ynode *n, dm_error *err) {
  char what[256];
  snprintf(what, sizeof what, "variable '%s': start", eq->vars[j].name);
  double v;
  dm_error e2 = {0};
  if (n->kind == DM_Y_SCALAR &&
      dm_units_convert(n->str, eq->vars[j].unit, &v, &e2) == DM_OK) {
    char num[64];
    snprintf(num, sizeof num, "%.17g", v);
    return dm_expr_compile(num, NULL, 0, 0, &eq->starts[j], err);
  }
  /* only parameters and t may appear in a start value */
  size_t n_all = eq->n_syms, n_ok = 0;
  dm_expr_sym *keep = eq->syms;
  dm_expr_sym *ps = calloc(n_all ? n_all : 1, sizeof *ps);
  if (!ps)
    return eqtype_nomem(err);
  for (size_t i = 0; i < n_all; i++)
    if (keep[i].space != DM_EXPR_Y)
      ps[n_ok++] = keep[i];
  eq->syms = ps;
  eq->n_syms = n_ok;
  int rc = eqtype_compile(eq, tname, n, what, 0, &eq->starts[j], err);
  eq->syms = keep;
  eq->n_syms = n_all;
  free(ps);
  return rc;
}

static int eqtype_outputs(eqtype *eq, const char *tname, const dm_ynode *m,
                          dm_error *err) {
  int rc = dm_yaml_expect(m, DM_Y_MAP, "key 'outputs'", err);
  if (rc)
    return rc;
  eq->outputs = calloc(m->n ? m->n : 1, sizeof *eq->outputs);
  eq->outs = calloc(m->n ? m->n : 1, sizeof *eq->outs);
  if (!eq->outputs || !eq->outs)
    return eqtype_nomem(err);
  eq->t.outputs = eq->outputs;
  static const char *const keys[] = {"expr", "unit", "doc", NULL};
  for (size_t i = 0; i < m->n; i++) {
    const dm_ynode *k = m->keys[i], *v = m->items[i];
    if ((rc = eqtype_check_name(eq, tname, k, "output", err)))
      return rc;
    char what[256];
    snprintf(what, sizeof what, "output '%s'", k->str);
    dm_output_def o = {NULL, "1", NULL};
    const dm_ynode *ex = v, *doc = NULL;
    if (v->kind == DM_Y_MAP) {
      char w2[300];
      snprintf(w2, sizeof w2, "type '%s': %s", tname, what);
      if ((rc = dm_yaml_check_keys(v, keys, w2, err)))
        return rc;
      const dm_ynode *u = dm_yaml_get(v, "unit");
      ex = dm_yaml_get(v, "expr");
      doc = dm_yaml_get(v, "doc");
      if (!ex)
        return dm_yaml_error(err, v, "%s: key 'expr' is missing", w2);
      if (u) {
        if ((rc = dm_yaml_expect(u, DM_Y_SCALAR, "unit", err)))
          return rc;
        dm_error e2 = {0};
        if (dm_units_valid(u->str, &e2))
          return dm_yaml_error(err, u, "%s: %s", w2, e2.msg);
        if (!(o.unit = eqtype_dup(eq, u->str)))
          return eqtype_nomem(err);
      }
      if (doc && (rc = dm_yaml_expect(doc, DM_Y_SCALAR, "doc", err)))
        return rc;
    }
    if (!(o.name = eqtype_dup(eq, k->str)) ||
        (doc && !(o.doc = eqtype_dup(eq, doc->str))))
      return eqtype_nomem(err);
    eq->outputs[i] = o;
    eq->t.n_outputs = i + 1;
    if ((rc = eqtype_compile(eq, tname, ex, what, 0, &eq->outs[i], err)))
      return rc;
  }
  return DM_OK;
}

static int eqtype_build(eqtype *eq, const char *name, const dm_ynode *decl,
                        dm_error *err) {
  static const char *const keys[] = {"doc",       "ports",     "parameters",
                                     "variables", "equations", "flows",
                                     "outputs",   NULL};
  char what[256];
  snprintf(what, sizeof what, "type '%s'", name);
  int rc = dm_yaml_expect(decl, DM_Y_MAP, what, err);
  if (!rc)
    rc = dm_yaml_check_keys(decl, keys, what, err);
  if (rc)
    return rc;
  if (!eqtype_is_name(name))
    return dm_yaml_error(err, decl,
                         "type name '%s' must be letters, digits and '_', "
                         "starting with a letter",
                         name);
  dm_component_type *t = &eq->t;
  t->abi_version = DM_ABI_VERSION;
  if (!(t->name = eqtype_dup(eq, name)))
    return eqtype_nomem(err);
  const dm_ynode *doc = dm_yaml_get(decl, "doc");
  if (doc) {
    if ((rc = dm_yaml_expect(doc, DM_Y_SCALAR, "key 'doc'", err)))
      return rc;
    if (!(t->doc = eqtype_dup(eq, doc->str)))
      return eqtype_nomem(err);
  }
  const dm_ynode *ports = dm_yaml_get(decl, "ports");
  const dm_ynode *params = dm_yaml_get(decl, "parameters");
  const dm_ynode *vars = dm_yaml_get(decl, "variables");
  const dm_ynode *eqs = dm_yaml_get(decl, "equations");
  const dm_ynode *flows = dm_yaml_get(decl, "flows");
  const dm_ynode *outs = dm_yaml_get(decl, "outputs");
  if (!ports)
    return dm_yaml_error(err, decl, "type '%s': key 'ports' is missing", name);
  if (!flows)
    return dm_yaml_error(err, decl, "type '%s': key 'flows' is missing", name);
  if ((rc = eqtype_ports(eq, name, ports, err)))
    return rc;
  if (params && (rc = eqtype_params(eq, name, params, err)))
    return rc;
  const size_t nv = vars && vars->kind == DM_Y_MAP ? vars->n : 0;
  const dm_ynode **starts = calloc(nv ? nv : 1, sizeof *starts);
  if (!starts)
    return eqtype_nomem(err);
  if (vars && (rc = eqtype_vars(eq, name, vars, starts, err))) {
    free(starts);
    return rc;
  }

  /* the symbols: port values, variables, parameters, t */
  const size_t np = t->n_ports, n = np + t->n_vars;
  eq->syms = calloc(n + t->n_params + 1, sizeof *eq->syms);
  eq->rows = calloc(n, sizeof *eq->rows);
  eq->starts = calloc(t->n_vars ? t->n_vars : 1, sizeof *eq->starts);
  if (!eq->syms || !eq->rows || !eq->starts) {
    free(starts);
    return eqtype_nomem(err);
  }
  for (size_t k = 0; k < np && !rc; k++) {
    char s[300];
    snprintf(s, sizeof s, "%s.%s", eq->ports[k].name,
             dm_domain_across_name(eq->ports[k].domain));
    rc = eqtype_add_sym(eq, s, DM_EXPR_Y, (int)k);
  }
  for (size_t j = 0; j < t->n_vars && !rc; j++)
    rc = eqtype_add_sym(eq, eq->vars[j].name, DM_EXPR_Y, (int)(np + j));
  for (size_t k = 0; k < t->n_params && !rc; k++)
    rc = eqtype_add_sym(eq, eq->params[k].name, DM_EXPR_PARAM, (int)k);
  if (!rc)
    rc = eqtype_add_sym(eq, "t", DM_EXPR_T, 0);
  if (rc) {
    free(starts);
    return eqtype_nomem(err);
  }
  for (size_t j = 0; j < t->n_vars && !rc; j++)
    if (starts[j])
      rc = eqtype_start(eq, name, j, starts[j], err);
  free(starts);
  if (rc)
    return rc;

  /* equations: one per variable */
  if (t->n_vars > 0 && !eqs)
    return dm_yaml_error(err, decl,
                         "type '%s': key 'equations' is missing (one per "
                         "variable)",
                         name);
  if (eqs) {
    if ((rc = dm_yaml_expect(eqs, DM_Y_SEQ, "key 'equations'", err)))
      return rc;
    if (eqs->n != t->n_vars)
      return dm_yaml_error(err, eqs,
                           "type '%s': %zu equation%s for %zu variable%s "
                           "(one equation per variable)",
                           name, eqs->n, eqs->n == 1 ? "" : "s", t->n_vars,
                           t->n_vars == 1 ? "" : "s");
    for (size_t j = 0; j < eqs->n; j++) {
      char w[64];
      snprintf(w, sizeof w, "equation %zu", j + 1);
      if ((rc = eqtype_compile(eq, name, eqs->items[j], w, DM_EXPR_EQUATION,
                               &eq->rows[np + j], err)))
        return rc;
    }
  }

  /* flows: one per port */
  if ((rc = dm_yaml_expect(flows, DM_Y_MAP, "key 'flows'", err)))
    return rc;
  for (size_t i = 0; i < flows->n; i++) {
    const dm_ynode *k = flows->keys[i];
    size_t p = 0;
    while (p < np && strcmp(eq->ports[p].name, k->str) != 0)
      p++;
    if (p == np)
      return dm_yaml_error(err, k, "type '%s': flows: '%s' is not a port", name,
                           k->str);
    if (eq->rows[p])
      return dm_yaml_error(err, k, "type '%s': flows: port '%s' given twice",
                           name, k->str);
    char w[300];
    snprintf(w, sizeof w, "flow at port '%s'", k->str);
    if ((rc = eqtype_compile(eq, name, flows->items[i], w, 0, &eq->rows[p],
                             err)))
      return rc;
  }
  for (size_t p = 0; p < np; p++)
    if (!eq->rows[p])
      return dm_yaml_error(err, flows,
                           "type '%s': flows: port '%s' has no flow (write "
                           "0 if nothing flows there)",
                           name, eq->ports[p].name);

  if (outs && (rc = eqtype_outputs(eq, name, outs, err)))
    return rc;

  /* Derivatives used in the equations make ports and variables dynamic. */
  for (size_t r = 0; r < n; r++)
    for (size_t k = 0; k < dm_expr_n_deps(eq->rows[r]); k++) {
      int deriv, slot;
      dm_expr_dep(eq->rows[r], k, &deriv, &slot);
      if (!deriv)
        continue;
      if ((size_t)slot < np)
        eq->ports[slot].flags |= DM_PORT_DERIV;
      else
        eq->vars[slot - np].differential = 1;
    }

  t->instance_size = sizeof(eqtype_inst) + eq->work * sizeof(double);
  t->setup = eqtype_setup;
  t->init = eqtype_init;
  t->residual = eqtype_residual;
  t->jacobian = eqtype_jacobian;
  t->output = t->n_outputs ? eqtype_output : NULL;
  return DM_OK;
}

int dm_eqtype_build(const char *name, const dm_ynode *decl,
                    dm_component_type **out, dm_error *err) {
  *out = NULL;
  eqtype *eq = calloc(1, sizeof *eq);
  if (!eq)
    return eqtype_nomem(err);
  int rc = eqtype_build(eq, name, decl, err);
  if (rc) {
    dm_eqtype_free(&eq->t);
    return rc;
  }
  *out = &eq->t;
  return DM_OK;
}

void dm_eqtype_free(dm_component_type *t) {
  if (!t)
    return;
  eqtype *eq = (eqtype *)t;
  const size_t n = t->n_ports + t->n_vars;
  if (eq->rows)
    for (size_t r = 0; r < n; r++)
      dm_expr_free(eq->rows[r]);
  if (eq->outs)
    for (size_t k = 0; k < t->n_outputs; k++)
      dm_expr_free(eq->outs[k]);
  if (eq->starts)
    for (size_t j = 0; j < t->n_vars; j++)
      dm_expr_free(eq->starts[j]);
  free(eq->rows);
  free(eq->outs);
  free(eq->starts);
  free(eq->syms);
  free(eq->ports);
  free(eq->params);
  free(eq->vars);
  free(eq->outputs);
  for (size_t i = 0; i < eq->n_strs; i++)
    free(eq->strs[i]);
  free(eq->strs);
  free(eq);
}

#include "dm_model.h"

#include "dm_composite.h"
#include "dm_domain.h"
#include "dm_eqtype.h"
#include "dm_file.h"
#include "dm_plugin.h"

#include <ctype.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* A command-line override, parsed into its own one-value document. */
typedef dm_composite_set model_set;

typedef struct model_ctx {
  dm_model *m;
  dm_registry *reg;
  const dm_ynode *inputs;    /* the `inputs:` mapping or NULL */
  unsigned char *input_used; /* per input */
  model_set *sets;
  size_t n_sets;
  int flat; /* flattened composites: names may hold dots */
} model_ctx;

static char *model_strdup(const char *s) {
  size_t n = strlen(s) + 1;
  char *d = malloc(n);
  if (d)
    memcpy(d, s, n);
  return d;
}

long dm_type_find_param(const dm_component_type *t, const char *name) {
  for (size_t i = 0; i < t->n_params; i++)
    if (strcmp(t->params[i].name, name) == 0)
      return (long)i;
  return -1;
}

long dm_type_find_port(const dm_component_type *t, const char *name) {
  for (size_t i = 0; i < t->n_ports; i++)
    if (strcmp(t->ports[i].name, name) == 0)
      return (long)i;
  return -1;
}

long dm_model_find_comp(const dm_model *m, const char *name) {
  return dm_strmap_get(&m->comp_index, name);
}

long dm_model_find_node(const dm_model *m, const char *name) {
  return dm_strmap_get(&m->node_index, name);
}

void dm_model_free(dm_model *m) {
  if (!m)
    return;
  for (size_t i = 0; i < m->n_comps; i++) {
    dm_model_comp *c = &m->comps[i];
    if (c->type)
      for (size_t k = 0; k < c->type->n_params; k++) {
        if (c->sig)
          dm_signal_free(c->sig[k]);
        if (c->text)
          free(c->text[k]);
      }
    free(c->name);
    free(c->p);
    free(c->sig);
    free(c->text);
    free(c->pnode);
    free(c->port_node);
  }
  for (size_t i = 0; i < m->n_nodes; i++) {
    free(m->nodes[i].name);
    free(m->nodes[i].ports);
  }
  for (size_t i = 0; i < m->n_outputs; i++)
    free(m->outputs[i].path);
  for (size_t i = 0; i < m->n_docs; i++)
    dm_yaml_free(m->docs[i]);
  free(m->docs);
  for (size_t i = 0; i < m->n_types; i++) {
    dm_registry_remove(m->reg, m->types[i]);
    dm_eqtype_free(m->types[i]);
  }
  free(m->types);
  dm_strmap_free(&m->comp_index);
  dm_strmap_free(&m->node_index);
  free(m->comps);
  free(m->nodes);
  free(m->outputs);
  free(m->file);
  free(m->dir);
  free(m->name);
  free(m);
}

static int model_add_doc(dm_model *m, dm_ydoc *d, dm_error *err) {
  dm_ydoc **docs = realloc(m->docs, (m->n_docs + 1) * sizeof *docs);
  if (!docs) {
    dm_yaml_free(d);
    return dm_error_set(err, DM_ENOMEM, "out of memory");
  }
  m->docs = docs;
  m->docs[m->n_docs++] = d;
  return DM_OK;
}

/* Splits "a.b=VALUE" into its parts and parses VALUE as a YAML value. */
static int model_parse_sets(model_ctx *cx, const char *const *sets, size_t n,
                            dm_error *err) {
  cx->sets = calloc(n ? n : 1, sizeof *cx->sets);
  if (!cx->sets)
    return dm_error_set(err, DM_ENOMEM, "out of memory");
  cx->n_sets = n;
  for (size_t i = 0; i < n; i++) {
    /* COMP may be a path (piston.stack): split at the last dot. */
    const char *s = sets[i], *eq = strchr(s, '='), *dot = NULL;
    for (const char *q = s; eq && q < eq; q++)
      if (*q == '.')
        dot = q;
    if (!dot || !eq || dot > eq || dot == s || eq == dot + 1)
      return dm_error_set(err, DM_EUSAGE,
                          "--set '%s': expected COMPONENT.PARAMETER=VALUE", s);
    model_set *ms = &cx->sets[i];
    ms->comp = malloc((size_t)(dot - s) + 1);
    ms->key = malloc((size_t)(eq - dot));
    if (!ms->comp || !ms->key)
      return dm_error_set(err, DM_ENOMEM, "out of memory");
    memcpy(ms->comp, s, (size_t)(dot - s));
    ms->comp[dot - s] = '\0';
    memcpy(ms->key, dot + 1, (size_t)(eq - dot - 1));
    ms->key[eq - dot - 1] = '\0';
    for (size_t j = 0; j < i; j++)
      if (strcmp(cx->sets[j].comp, ms->comp) == 0 &&
          strcmp(cx->sets[j].key, ms->key) == 0)
        return dm_error_set(err, DM_EUSAGE, "--set %s.%s is given twice",
                            ms->comp, ms->key);
    if (!eq[1])
      return dm_error_set(err, DM_EUSAGE, "--set %s.%s: no value after '='",
                          ms->comp, ms->key);
    char name[256];
    snprintf(name, sizeof name, "--set %s.%s", ms->comp, ms->key);
    dm_ydoc *d;
    int rc = dm_yaml_load_string(name, eq + 1, strlen(eq + 1), &d, err);
    if (rc)
      return rc;
    if ((rc = model_add_doc(cx->m, d, err)))
      return rc;
    ms->value = dm_yaml_root(d);
  }
  return DM_OK;
}

static void model_free_sets(model_ctx *cx) {
  free(cx->input_used);
  cx->input_used = NULL;
  for (size_t i = 0; i < cx->n_sets; i++) {
    free(cx->sets[i].comp);
    free(cx->sets[i].key);
  }
  free(cx->sets);
}

static const dm_ynode *model_override(model_ctx *cx, const char *comp,
                                      const char *key) {
  for (size_t i = 0; i < cx->n_sets; i++)
    if (strcmp(cx->sets[i].comp, comp) == 0 &&
        strcmp(cx->sets[i].key, key) == 0) {
      cx->sets[i].used = 1;
      return cx->sets[i].value;
    }
  return NULL;
}

static int model_is_number_start(const char *s) {
  return isdigit((unsigned char)s[0]) || s[0] == '-' || s[0] == '+' ||
         s[0] == '.';
}

/* "file:l:c: msg" -> "file:l:c: what: msg", so that the location of a
 * nested error stays first. */
static int model_insert_what(dm_error *err, const char *what) {
  if (!err)
    return DM_EINPUT;
  const char *m = err->msg, *p = m;
  int colons = 0;
  while (*p && colons < 3) {
    if (*p == ':')
      colons++;
    else if (colons > 0 && !isdigit((unsigned char)*p))
      colons = 0; /* a colon that is not part of file:line:col */
    p++;
  }
  if (colons < 3 || *p != ' ')
    return dm_error_prefix(err, "%s: ", what);
  size_t head = (size_t)(p + 1 - m);
  char rest[sizeof err->msg];
  snprintf(rest, sizeof rest, "%s", m + head);
  snprintf(err->msg + head, sizeof err->msg - head, "%s: %s", what, rest);
  return err->code;
}

/* Notes that a parameter value names a declared input. */
static void model_mark_input(model_ctx *cx, const dm_ynode *v) {
  if (!cx->inputs || v->kind != DM_Y_SCALAR)
    return;
  for (size_t i = 0; i < cx->inputs->n; i++)
    if (strcmp(cx->inputs->keys[i]->str, v->str) == 0)
      cx->input_used[i] = 1;
}

int dm_model_check_value(const dm_model_comp *c, size_t k, double v,
                         dm_error *err) {
  const dm_param_def *pd = &c->type->params[k];
  if (!isfinite(v))
    return dm_error_set(err, DM_EINPUT,
                        "parameter '%s' of '%s' (%s) must be finite", pd->name,
                        c->name, c->type->name);
  int bad = !(v <= pd->max) || !(v >= pd->min) ||
            ((pd->flags & DM_PARAM_MIN_OPEN) && !(v > pd->min));
  if (bad) {
    int unitless = strcmp(pd->unit, "1") == 0;
    return dm_error_set(
        err, DM_EINPUT,
        "parameter '%s' of '%s' (%s): %g%s%s is out of range %s%g, %g]",
        pd->name, c->name, c->type->name, v, unitless ? "" : " ",
        unitless ? "" : pd->unit, (pd->flags & DM_PARAM_MIN_OPEN) ? "(" : "[",
        pd->min, pd->max);
  }
  if ((pd->flags & DM_PARAM_INTEGER) && v != floor(v))
    return dm_error_set(err, DM_EINPUT,
                        "parameter '%s' of '%s' (%s): %g is not a whole "
                        "number",
                        pd->name, c->name, c->type->name, v);
  return DM_OK;
}

static int model_range(const dm_model_comp *c, size_t k, const dm_ynode *at,
                       double v, dm_error *err) {
  int rc = dm_model_check_value(c, k, v, err);
  if (rc && at)
    dm_error_prefix(err, "%s:%d:%d: ", at->file, at->line, at->col);
  return rc;
}

static int model_param(model_ctx *cx, dm_model_comp *c, size_t k,
                       const dm_ynode *v, dm_error *err) {
  const dm_param_def *pd = &c->type->params[k];
  char what[256];
  snprintf(what, sizeof what, "parameter '%s' of '%s' (%s)", pd->name, c->name,
           c->type->name);
  c->pnode[k] = v;
  int rc;
  switch (pd->kind) {
  case DM_PARAM_REAL:
    if ((rc = dm_yaml_quantity(v, pd->unit, what, &c->p[k], err)))
      return rc;
    return model_range(c, k, v, c->p[k], err);
  case DM_PARAM_TEXT:
    if ((rc = dm_yaml_expect(v, DM_Y_SCALAR, what, err)))
      return rc;
    c->text[k] = model_strdup(v->str);
    return c->text[k] ? DM_OK : dm_error_set(err, DM_ENOMEM, "out of memory");
  case DM_PARAM_SIGNAL: {
    const dm_ynode *src = v;
    if (v->kind == DM_Y_SCALAR && !model_is_number_start(v->str)) {
      src = dm_yaml_get(cx->inputs, v->str);
      model_mark_input(cx, v);
      if (!src)
        return dm_yaml_error(err, v,
                             "%s: '%s' is neither a number nor an input "
                             "declared under 'inputs'",
                             what, v->str);
    }
    rc = dm_signal_parse(src, pd->unit, cx->m->dir, &c->sig[k], err);
    if (rc)
      return model_insert_what(err, what);
    c->p[k] = NAN;
    return DM_OK;
  }
  }
  return dm_error_set(err, DM_EINTERNAL, "bad parameter kind");
}

static int model_component(model_ctx *cx, const dm_ynode *key,
                           const dm_ynode *def, dm_model_comp *c,
                           dm_error *err) {
  int rc;
  c->where = def;
  c->name = model_strdup(key->str);
  if (!c->name)
    return dm_error_set(err, DM_ENOMEM, "out of memory");
  if (strlen(key->str) > DM_MODEL_MAX_NAME)
    return dm_yaml_error(err, key, "component name longer than %d characters",
                         DM_MODEL_MAX_NAME);
  for (const char *s = key->str; *s; s++)
    if (!(isalnum((unsigned char)*s) || *s == '_' || (cx->flat && *s == '.')))
      return dm_yaml_error(err, key,
                           "component name '%s': use letters, digits and '_'",
                           key->str);
  char what[300];
  snprintf(what, sizeof what, "component '%s'", c->name);
  if ((rc = dm_yaml_expect(def, DM_Y_MAP, what, err)))
    return rc;
  const dm_ynode *type = dm_yaml_get(def, "type");
  if (!type)
    return dm_yaml_error(err, def, "component '%s' has no 'type'", c->name);
  if ((rc = dm_yaml_expect(type, DM_Y_SCALAR, "key 'type'", err)))
    return rc;
  c->type = dm_registry_find(cx->reg, type->str);
  if (!c->type) {
    const char *s = dm_registry_suggest(cx->reg, type->str);
    if (s)
      return dm_yaml_error(err, type,
                           "component '%s': unknown type '%s' (did you mean "
                           "'%s'?)",
                           c->name, type->str, s);
    return dm_yaml_error(err, type,
                         "component '%s': unknown type '%s' (see 'damper "
                         "list')",
                         c->name, type->str);
  }
  c->port_node =
      malloc((c->type->n_ports ? c->type->n_ports : 1) * sizeof *c->port_node);
  if (!c->port_node)
    return dm_error_set(err, DM_ENOMEM, "out of memory");
  for (size_t k = 0; k < c->type->n_ports; k++)
    c->port_node[k] = -1;
  size_t np = c->type->n_params;
  c->p = calloc(np ? np : 1, sizeof *c->p);
  c->sig = calloc(np ? np : 1, sizeof *c->sig);
  c->text = calloc(np ? np : 1, sizeof *c->text);
  c->pnode = calloc(np ? np : 1, sizeof *c->pnode);
  if (!c->p || !c->sig || !c->text || !c->pnode)
    return dm_error_set(err, DM_ENOMEM, "out of memory");
  /* Unknown keys first, with a suggestion among the parameter names. */
  for (size_t i = 0; i < def->n; i++) {
    const char *k = def->keys[i]->str;
    if (strcmp(k, "type") == 0 || dm_type_find_param(c->type, k) >= 0)
      continue;
    const char *best = NULL;
    size_t best_d = 3;
    for (size_t j = 0; j < np; j++) {
      size_t d = dm_edit_distance(k, c->type->params[j].name);
      if (d < best_d) {
        best_d = d;
        best = c->type->params[j].name;
      }
    }
    if (best)
      return dm_yaml_error(err, def->keys[i],
                           "component '%s' (%s) has no parameter '%s' (did "
                           "you mean '%s'?)",
                           c->name, c->type->name, k, best);
    return dm_yaml_error(err, def->keys[i],
                         "component '%s' (%s) has no parameter '%s' (see "
                         "'damper list %s')",
                         c->name, c->type->name, k, c->type->name);
  }
  for (size_t k = 0; k < np; k++) {
    const dm_param_def *pd = &c->type->params[k];
    const dm_ynode *in_file = dm_yaml_get(def, pd->name);
    const dm_ynode *v = model_override(cx, c->name, pd->name);
    if (v && in_file && pd->kind == DM_PARAM_SIGNAL)
      model_mark_input(cx, in_file); /* overridden, but still referenced */
    if (!v)
      v = in_file;
    if (v) {
      if ((rc = model_param(cx, c, k, v, err)))
        return rc;
      continue;
    }
    if (pd->flags & DM_PARAM_REQUIRED)
      return dm_yaml_error(err, def,
                           "component '%s' (%s): parameter '%s' [%s] is "
                           "required",
                           c->name, c->type->name, pd->name, pd->unit);
    if (pd->kind == DM_PARAM_SIGNAL) {
      if ((rc = dm_signal_new_const(pd->def, &c->sig[k], err)))
        return rc;
      c->p[k] = NAN;
    } else if (pd->kind == DM_PARAM_TEXT) {
      return dm_yaml_error(err, def,
                           "component '%s' (%s): parameter '%s' is required",
                           c->name, c->type->name, pd->name);
    } else {
      c->p[k] = pd->def;
    }
  }
  return DM_OK;
}

static int model_components(model_ctx *cx, const dm_ynode *comps,
                            dm_error *err) {
  int rc = dm_yaml_expect(comps, DM_Y_MAP, "key 'components'", err);
  if (rc)
    return rc;
  if (comps->n == 0)
    return dm_yaml_error(err, comps, "the model has no components");
  if (comps->n > DM_MODEL_MAX_COMPONENTS)
    return dm_yaml_error(err, comps, "%zu components: at most %d are allowed",
                         comps->n, DM_MODEL_MAX_COMPONENTS);
  dm_model *m = cx->m;
  m->comps = calloc(comps->n, sizeof *m->comps);
  if (!m->comps)
    return dm_error_set(err, DM_ENOMEM, "out of memory");
  for (size_t i = 0; i < comps->n; i++) {
    m->n_comps++;
    if ((rc = model_component(cx, comps->keys[i], comps->items[i], &m->comps[i],
                              err)))
      return rc;
    if (dm_strmap_put(&m->comp_index, m->comps[i].name, (long)i))
      return dm_error_set(err, DM_ENOMEM, "out of memory");
  }
  return DM_OK;
}

/* "comp.port" -> indices; errors name the component, port and location. */
static int model_port_ref(model_ctx *cx, const dm_ynode *n,
                          dm_model_port_ref *ref, dm_error *err) {
  int rc = dm_yaml_expect(n, DM_Y_SCALAR, "a connection entry", err);
  if (rc)
    return rc;
  const char *dot = strrchr(n->str, '.'); /* the component may be a path */
  if (!dot || dot == n->str || !dot[1])
    return dm_yaml_error(err, n, "'%s' is not COMPONENT.PORT", n->str);
  char comp[256];
  size_t len = (size_t)(dot - n->str);
  if (len >= sizeof comp)
    return dm_yaml_error(err, n, "component name too long");
  memcpy(comp, n->str, len);
  comp[len] = '\0';
  long ci = dm_model_find_comp(cx->m, comp);
  if (ci < 0)
    return dm_yaml_error(err, n, "connection '%s': no component named '%s'",
                         n->str, comp);
  const dm_component_type *t = cx->m->comps[ci].type;
  long pi = dm_type_find_port(t, dot + 1);
  if (pi < 0) {
    char list[256] = "";
    for (size_t i = 0; i < t->n_ports; i++) {
      size_t l = strlen(list);
      snprintf(list + l, sizeof list - l, "%s%s", l ? ", " : "",
               t->ports[i].name);
    }
    return dm_yaml_error(err, n,
                         "connection '%s': component '%s' (%s) has no port "
                         "'%s'; its ports: %s",
                         n->str, comp, t->name, dot + 1, list);
  }
  ref->comp = (size_t)ci;
  ref->port = (size_t)pi;
  ref->where = n;
  return DM_OK;
}

/* An anonymous node is named after its first port; a second list starting
 * with the same port is then reported as that port connected twice. */
static int model_node(model_ctx *cx, const char *name, const dm_ynode *where,
                      const dm_ynode *list, int anonymous, dm_error *err) {
  dm_model *m = cx->m;
  int rc = dm_yaml_expect(list, DM_Y_SEQ, "a node's port list", err);
  if (rc)
    return rc;
  if (list->n == 0)
    return dm_yaml_error(err, list, "node '%s' connects no ports", name);
  if (!anonymous && dm_model_find_node(m, name) >= 0)
    return dm_yaml_error(err, where, "node '%s' is defined twice", name);
  if (dm_model_find_comp(m, name) >= 0)
    return dm_yaml_error(err, where,
                         "node '%s' has the name of a component; output paths "
                         "would be ambiguous",
                         name);
  size_t node_i = m->n_nodes++;
  dm_model_node *nd = &m->nodes[node_i];
  nd->where = where;
  nd->name = model_strdup(name);
  nd->ports = calloc(list->n, sizeof *nd->ports);
  if (!nd->name || !nd->ports ||
      dm_strmap_put(&m->node_index, nd->name, (long)node_i))
    return dm_error_set(err, DM_ENOMEM, "out of memory");
  for (size_t i = 0; i < list->n; i++) {
    dm_model_port_ref ref;
    if ((rc = model_port_ref(cx, list->items[i], &ref, err)))
      return rc;
    /* A port sits on exactly one node. */
    long *pn = &m->comps[ref.comp].port_node[ref.port];
    if (*pn >= 0) {
      const dm_model_node *o = &m->nodes[*pn];
      int line = o->where->line;
      for (size_t b = 0; b < o->n_ports; b++)
        if (o->ports[b].comp == ref.comp && o->ports[b].port == ref.port)
          line = o->ports[b].where->line;
      return dm_yaml_error(err, list->items[i],
                           "port '%s' is already connected (line %d, node "
                           "'%s')",
                           list->items[i]->str, line, o->name);
    }
    *pn = (long)node_i;
    const dm_component_type *t0 =
        m->comps[nd->n_ports ? nd->ports[0].comp : ref.comp].type;
    dm_domain d0 = t0->ports[nd->n_ports ? nd->ports[0].port : ref.port].domain;
    if (m->comps[ref.comp].type->ports[ref.port].domain != d0)
      return dm_yaml_error(
          err, list->items[i], "node '%s': port '%s' is %s but '%s' is %s",
          name, list->items[i]->str,
          dm_domain_get(m->comps[ref.comp].type->ports[ref.port].domain)->name,
          nd->ports[0].where->str, dm_domain_get(d0)->name);
    nd->ports[nd->n_ports++] = ref;
  }
  return DM_OK;
}

static int model_connections(model_ctx *cx, const dm_ynode *con,
                             dm_error *err) {
  dm_model *m = cx->m;
  if (con->kind == DM_Y_SCALAR)
    return dm_yaml_error(err, con,
                         "key 'connections' must be a mapping of "
                         "node names to port lists, or a list of "
                         "port lists");
  if (con->n > DM_MODEL_MAX_COMPONENTS)
    return dm_yaml_error(err, con, "%zu nodes: at most %d are allowed", con->n,
                         DM_MODEL_MAX_COMPONENTS);
  m->nodes = calloc(con->n ? con->n : 1, sizeof *m->nodes);
  if (!m->nodes)
    return dm_error_set(err, DM_ENOMEM, "out of memory");
  int rc;
  for (size_t i = 0; i < con->n; i++) {
    if (con->kind == DM_Y_MAP) {
      const dm_ynode *k = con->keys[i];
      if (strlen(k->str) > DM_MODEL_MAX_NAME)
        return dm_yaml_error(err, k, "node name longer than %d characters",
                             DM_MODEL_MAX_NAME);
      for (const char *s = k->str; *s; s++)
        if (!(isalnum((unsigned char)*s) || *s == '_' ||
              (cx->flat && *s == '.')))
          return dm_yaml_error(
              err, k, "node name '%s': use letters, digits and '_'", k->str);
      rc = model_node(cx, k->str, k, con->items[i], 0, err);
    } else {
      const dm_ynode *l = con->items[i];
      /* Anonymous node: named after its first port. */
      const char *nm =
          (l->kind == DM_Y_SEQ && l->n > 0 && l->items[0]->kind == DM_Y_SCALAR)
              ? l->items[0]->str
              : "?";
      rc = model_node(cx, nm, l, l, 1, err);
    }
    if (rc)
      return rc;
  }
  return DM_OK;
}

static int model_outputs(model_ctx *cx, const dm_ynode *outs, dm_error *err) {
  int rc = dm_yaml_expect(outs, DM_Y_SEQ, "key 'outputs'", err);
  if (rc)
    return rc;
  dm_model *m = cx->m;
  m->outputs = calloc(outs->n ? outs->n : 1, sizeof *m->outputs);
  if (!m->outputs)
    return dm_error_set(err, DM_ENOMEM, "out of memory");
  for (size_t i = 0; i < outs->n; i++) {
    if ((rc = dm_yaml_expect(outs->items[i], DM_Y_SCALAR, "an output path",
                             err)))
      return rc;
    for (size_t j = 0; j < i; j++)
      if (strcmp(m->outputs[j].path, outs->items[i]->str) == 0)
        return dm_yaml_error(err, outs->items[i],
                             "output '%s' is listed twice (first at %d:%d)",
                             outs->items[i]->str, m->outputs[j].where->line,
                             m->outputs[j].where->col);
    m->outputs[i].where = outs->items[i];
    m->outputs[i].path = model_strdup(outs->items[i]->str);
    if (!m->outputs[i].path)
      return dm_error_set(err, DM_ENOMEM, "out of memory");
    m->n_outputs++;
  }
  return DM_OK;
}

static int model_solver_value(model_ctx *cx, const dm_ynode *solver,
                              const char *key, const char *unit, double *out,
                              dm_error *err) {
  const dm_ynode *v = model_override(cx, "solver", key);
  if (!v)
    v = dm_yaml_get(solver, key);
  if (!v)
    return DM_OK;
  char what[64];
  snprintf(what, sizeof what, "solver option '%s'", key);
  return dm_yaml_quantity(v, unit, what, out, err);
}

/* Where a solver option was given: --set, the file, or the solver block. */
static const dm_ynode *model_solver_where(model_ctx *cx, const dm_ynode *solver,
                                          const char *key) {
  for (size_t i = 0; i < cx->n_sets; i++)
    if (strcmp(cx->sets[i].comp, "solver") == 0 &&
        strcmp(cx->sets[i].key, key) == 0)
      return cx->sets[i].value;
  const dm_ynode *v = dm_yaml_get(solver, key);
  return v ? v : solver;
}

/* fmt takes up to two doubles. */
static int model_solver_error(model_ctx *cx, const dm_ynode *at,
                              const char *fmt, double a, double b,
                              dm_error *err) {
  char msg[256];
  snprintf(msg, sizeof msg, fmt, a, b);
  if (at)
    return dm_yaml_error(err, at, "%s", msg);
  return dm_error_set(err, DM_EINPUT, "%s: %s", cx->m->file, msg);
}

static int model_solver(model_ctx *cx, const dm_ynode *solver, dm_error *err) {
  static const char *const keys[] = {"t_start",
                                     "t_end",
                                     "dt_out",
                                     "rtol",
                                     "atol",
                                     "max_step",
                                     "max_steps",
                                     "linear_solver",
                                     "max_wall_time",
                                     "method",
                                     "h",
                                     "max_newton",
                                     NULL};
  dm_solver_opts *o = &cx->m->opts;
  *o = (dm_solver_opts){.t0 = 0.0,
                        .t_end = 1.0,
                        .dt_out = 1e-3,
                        .rtol = 1e-6,
                        .atol = 1e-6,
                        .max_step = 0.0,
                        .max_steps = 100000,
                        .linsol = DM_LINSOL_KLU,
                        .h = 1e-4,
                        .max_newton = 4};
  int rc;
  if (solver && ((rc = dm_yaml_expect(solver, DM_Y_MAP, "key 'solver'", err)) ||
                 (rc = dm_yaml_check_keys(solver, keys, "'solver'", err))))
    return rc;
  for (size_t i = 0; i < cx->n_sets; i++)
    if (strcmp(cx->sets[i].comp, "solver") == 0) {
      int known = 0;
      for (const char *const *k = keys; *k; k++)
        known |= strcmp(*k, cx->sets[i].key) == 0;
      if (!known)
        return dm_error_set(err, DM_EUSAGE,
                            "--set solver.%s: no such solver "
                            "option",
                            cx->sets[i].key);
    }
  double max_steps = (double)o->max_steps, max_newton = 4;
  if ((rc = model_solver_value(cx, solver, "t_start", "s", &o->t0, err)) ||
      (rc = model_solver_value(cx, solver, "t_end", "s", &o->t_end, err)) ||
      (rc = model_solver_value(cx, solver, "dt_out", "s", &o->dt_out, err)) ||
      (rc = model_solver_value(cx, solver, "rtol", "1", &o->rtol, err)) ||
      (rc = model_solver_value(cx, solver, "atol", "1", &o->atol, err)) ||
      (rc = model_solver_value(cx, solver, "max_step", "s", &o->max_step,
                               err)) ||
      (rc =
           model_solver_value(cx, solver, "max_steps", "1", &max_steps, err)) ||
      (rc = model_solver_value(cx, solver, "max_wall_time", "s",
                               &o->max_wall_time, err)) ||
      (rc = model_solver_value(cx, solver, "h", "s", &o->h, err)) ||
      (rc =
           model_solver_value(cx, solver, "max_newton", "1", &max_newton, err)))
    return rc;
    /* Range errors point at the value that is wrong (or the solver block /
     * the file when the value is a default). */
#define SOLVER_AT(key) model_solver_where(cx, solver, key)
  if (!(o->t_end > o->t0))
    return model_solver_error(cx, SOLVER_AT("t_end"),
                              "solver: t_end (%g s) must be after t_start "
                              "(%g s)",
                              o->t_end, o->t0, err);
  if (!(o->dt_out > 0))
    return model_solver_error(cx, SOLVER_AT("dt_out"),
                              "solver: dt_out must be positive", 0, 0, err);
  if (!(o->rtol > 0 && o->rtol < 1))
    return model_solver_error(cx, SOLVER_AT("rtol"),
                              "solver: rtol must be in (0, 1)", 0, 0, err);
  if (!(o->atol > 0))
    return model_solver_error(cx, SOLVER_AT("atol"),
                              "solver: atol must be positive", 0, 0, err);
  if (!(o->max_step >= 0))
    return model_solver_error(cx, SOLVER_AT("max_step"),
                              "solver: max_step must be >= 0", 0, 0, err);
  if (!(max_steps >= 1 && max_steps <= 1e9) || max_steps != floor(max_steps))
    return model_solver_error(cx, SOLVER_AT("max_steps"),
                              "solver: max_steps must be a whole number "
                              ">= 1",
                              0, 0, err);
  o->max_steps = (long)max_steps;
  if (!(o->h > 0 && o->h < 1e6))
    return model_solver_error(cx, SOLVER_AT("h"),
                              "solver: h (the fixed step) must be positive", 0,
                              0, err);
  if (!(max_newton >= 1 && max_newton <= 100) ||
      max_newton != floor(max_newton))
    return model_solver_error(cx, SOLVER_AT("max_newton"),
                              "solver: max_newton must be a whole number "
                              "in 1..100",
                              0, 0, err);
  o->max_newton = (long)max_newton;
  if (!(o->max_wall_time >= 0))
    return model_solver_error(cx, SOLVER_AT("max_wall_time"),
                              "solver: max_wall_time must be >= 0", 0, 0, err);
  if ((o->t_end - o->t0) / o->dt_out > 1e8)
    return model_solver_error(cx, SOLVER_AT("dt_out"),
                              "solver: more than 1e8 output samples "
                              "requested",
                              0, 0, err);
#undef SOLVER_AT
  const dm_ynode *ls = model_override(cx, "solver", "linear_solver");
  if (!ls)
    ls = dm_yaml_get(solver, "linear_solver");
  if (ls) {
    if (ls->kind == DM_Y_SCALAR && strcmp(ls->str, "klu") == 0)
      o->linsol = DM_LINSOL_KLU;
    else if (ls->kind == DM_Y_SCALAR && strcmp(ls->str, "dense") == 0)
      o->linsol = DM_LINSOL_DENSE;
    else
      return dm_yaml_error(err, ls,
                           "solver: linear_solver must be 'klu' or "
                           "'dense'");
  }
  const dm_ynode *me = model_override(cx, "solver", "method");
  if (!me)
    me = dm_yaml_get(solver, "method");
  if (me) {
    if (me->kind == DM_Y_SCALAR && strcmp(me->str, "variable") == 0)
      o->method = DM_METHOD_VARIABLE;
    else if (me->kind == DM_Y_SCALAR && strcmp(me->str, "fixed") == 0)
      o->method = DM_METHOD_FIXED;
    else
      return dm_yaml_error(err, me,
                           "solver: method must be 'variable' (IDA) or "
                           "'fixed' (BDF2 at steps of h)");
  }
  return DM_OK;
}

/* Loads the plugins a model lists (paths relative to the model file)
 * before its components are looked up. */
static int model_plugins(model_ctx *cx, const dm_ynode *list, dm_error *err) {
  if (!list)
    return DM_OK;
  int rc = dm_yaml_expect(list, DM_Y_SEQ, "key 'plugins'", err);
  for (size_t i = 0; !rc && i < list->n; i++) {
    const dm_ynode *p = list->items[i];
    if ((rc = dm_yaml_expect(p, DM_Y_SCALAR, "a plugin path", err)))
      break;
    /* Relative to the model file, always: a bare name ("libfoo.so") must
     * not reach dlopen's system search, which would load a library of the
     * system instead (libc.so.6). Regular files only, as every input. */
    char path[4096];
    if (p->str[0] == '/')
      snprintf(path, sizeof path, "%s", p->str);
    else
      snprintf(path, sizeof path, "%s/%s", cx->m->dir, p->str);
    dm_error ferr;
    if (dm_file_check_input(path, &ferr))
      rc = dm_error_set(err, DM_EINPUT, "cannot load plugin '%s': %s", path,
                        ferr.msg);
    else
      rc = dm_plugin_load(cx->reg, path, err);
    if (rc)
      dm_error_prefix(err, "%s:%d:%d: ", p->file, p->line, p->col);
  }
  return rc;
}

/* Builds the component types the model declares by equations and
 * registers them for its components (and only while the model lives). */
static int model_types(model_ctx *cx, const dm_ynode *types, dm_error *err) {
  if (!types)
    return DM_OK;
  int rc = dm_yaml_expect(types, DM_Y_MAP, "key 'types'", err);
  if (rc)
    return rc;
  dm_model *m = cx->m;
  m->types = calloc(types->n ? types->n : 1, sizeof *m->types);
  if (!m->types)
    return dm_error_set(err, DM_ENOMEM, "out of memory");
  m->reg = cx->reg;
  for (size_t i = 0; i < types->n; i++) {
    const dm_ynode *k = types->keys[i];
    dm_component_type *t;
    if (dm_registry_find(cx->reg, k->str))
      return dm_yaml_error(err, k,
                           "type '%s' is already defined (built in "
                           "or by a plugin)",
                           k->str);
    if ((rc = dm_eqtype_build(k->str, types->items[i], &t, err)))
      return rc;
    if ((rc = dm_registry_add(cx->reg, t, err))) {
      dm_eqtype_free(t);
      return dm_error_prefix(err, "%s:%d:%d: ", k->file, k->line, k->col);
    }
    m->types[m->n_types++] = t;
  }
  return DM_OK;
}

static int model_build(model_ctx *cx, const dm_ynode *root, dm_error *err) {
  /* `definitions` holds YAML anchors for merge keys; the model ignores it. */
  static const char *const keys[] = {
      "name", "description", "extends", "definitions", "plugins", "types",
      "composites", "components", "connections", "inputs", "outputs", "solver",
      /* read by the analysis commands (fit, diagnose), not by the model */
      "experiment", "fit", NULL};
  int rc;
  if ((rc = dm_yaml_expect(root, DM_Y_MAP, "the model file", err)) ||
      (rc = dm_yaml_check_keys(root, keys, "the model", err)))
    return rc;
  dm_model *m = cx->m;
  const dm_ynode *name = dm_yaml_get(root, "name");
  const dm_ynode *desc = dm_yaml_get(root, "description");
  if ((name && (rc = dm_yaml_expect(name, DM_Y_SCALAR, "key 'name'", err))) ||
      (desc &&
       (rc = dm_yaml_expect(desc, DM_Y_SCALAR, "key 'description'", err))))
    return rc;
  m->name = model_strdup(name ? name->str : "model");
  if (!m->name)
    return dm_error_set(err, DM_ENOMEM, "out of memory");
  cx->inputs = dm_yaml_get(root, "inputs");
  if (cx->inputs &&
      (rc = dm_yaml_expect(cx->inputs, DM_Y_MAP, "key 'inputs'", err)))
    return rc;
  if (cx->inputs) {
    cx->input_used = calloc(cx->inputs->n ? cx->inputs->n : 1, 1);
    if (!cx->input_used)
      return dm_error_set(err, DM_ENOMEM, "out of memory");
  }
  if ((rc = model_plugins(cx, dm_yaml_get(root, "plugins"), err)) ||
      (rc = model_types(cx, dm_yaml_get(root, "types"), err)))
    return rc;
  dm_ydoc *flat;
  if ((rc = dm_composite_flatten(root, cx->reg, cx->sets, cx->n_sets, &flat,
                                 err)))
    return rc;
  if (flat) {
    if ((rc = model_add_doc(m, flat, err)))
      return rc;
    root = dm_yaml_root(flat);
    cx->flat = 1;
  }
  const dm_ynode *comps = dm_yaml_get(root, "components");
  if (!comps)
    return dm_yaml_error(err, root, "the model has no 'components'");
  if ((rc = model_components(cx, comps, err)))
    return rc;
  /* An input no parameter uses is a typo or a leftover: say so rather
   * than ignore it (it would not even be checked). */
  for (size_t i = 0; cx->inputs && i < cx->inputs->n; i++)
    if (!cx->input_used[i])
      return dm_yaml_error(err, cx->inputs->keys[i],
                           "input '%s' is declared but no parameter uses it",
                           cx->inputs->keys[i]->str);
  const dm_ynode *con = dm_yaml_get(root, "connections");
  if (con && (rc = model_connections(cx, con, err)))
    return rc;
  const dm_ynode *outs = dm_yaml_get(root, "outputs");
  if (outs && (rc = model_outputs(cx, outs, err)))
    return rc;
  if ((rc = model_solver(cx, dm_yaml_get(root, "solver"), err)))
    return rc;
  for (size_t i = 0; i < cx->n_sets; i++) {
    const model_set *s = &cx->sets[i];
    if (s->used)
      continue;
    long ci = dm_model_find_comp(m, s->comp);
    if (ci < 0)
      return dm_error_set(err, DM_EUSAGE,
                          "--set %s.%s: no component named "
                          "'%s'",
                          s->comp, s->key, s->comp);
    return dm_error_set(err, DM_EUSAGE,
                        "--set %s.%s: component '%s' (%s) has no parameter "
                        "'%s'",
                        s->comp, s->key, s->comp, m->comps[ci].type->name,
                        s->key);
  }
  return DM_OK;
}

/* Loads path and, if it `extends` another model, that one first (paths
 * relative to the extending file), merging the extending file on top.
 * chain holds the real paths on the way, to refuse cycles. */
static int model_resolve(dm_model *m, const char *path, dm_ydoc *given,
                         int depth, const dm_ynode *from, char **chain,
                         const dm_ynode **root, dm_error *err) {
  if (depth > DM_MODEL_MAX_EXTENDS)
    return dm_yaml_error(err, from, "'extends' nested deeper than %d files",
                         DM_MODEL_MAX_EXTENDS);
  char *real = given ? NULL : realpath(path, NULL);
  for (int i = 0; real && i < depth; i++)
    if (strcmp(chain[i], real) == 0) {
      free(real);
      return dm_yaml_error(err, from, "'extends' cycle: %s extends itself",
                           path);
    }
  chain[depth] = real;
  dm_ydoc *doc = given;
  int rc = given ? DM_OK : dm_yaml_load_file(path, &doc, err);
  if (rc) {
    if (from)
      dm_error_prefix(err, "%s:%d:%d: extends: ", from->file, from->line,
                      from->col);
    return rc;
  }
  if ((rc = model_add_doc(m, doc, err)))
    return rc;
  const dm_ynode *r = dm_yaml_root(doc);
  const dm_ynode *ext = dm_yaml_get(r, "extends");
  if (!ext) {
    *root = r;
    return DM_OK;
  }
  if ((rc = dm_yaml_expect(ext, DM_Y_SCALAR, "key 'extends'", err)))
    return rc;
  char base[4096];
  const char *slash = strrchr(path, '/');
  if (ext->str[0] == '/' || (!slash && !given))
    snprintf(base, sizeof base, "%s", ext->str);
  else if (given) /* text: relative to the directory it names */
    snprintf(base, sizeof base, "%s/%s", m->dir, ext->str);
  else
    snprintf(base, sizeof base, "%.*s/%s", (int)(slash - path), path, ext->str);
  const dm_ynode *base_root;
  if ((rc = model_resolve(m, base, NULL, depth + 1, ext, chain, &base_root,
                          err)))
    return rc;
  dm_ydoc *merged;
  if ((rc = dm_yaml_merge(base_root, r, "extends", path, &merged, err)) ||
      (rc = model_add_doc(m, merged, err)))
    return rc;
  *root = dm_yaml_root(merged);
  return DM_OK;
}

/* Loads the model at path, or from the document given (then path is its
 * name and dir the directory its relative paths start from). */
static int model_load(const char *path, dm_ydoc *given, const char *dir,
                      dm_registry *reg, const char *const *sets, size_t n_sets,
                      dm_model **out, dm_error *err) {
  *out = NULL;
  dm_model *m = calloc(1, sizeof *m);
  if (!m) {
    dm_yaml_free(given);
    return dm_error_set(err, DM_ENOMEM, "out of memory");
  }
  model_ctx cx = {.m = m, .reg = reg};
  int rc = DM_ENOMEM;
  m->file = model_strdup(path);
  m->dir = model_strdup(given ? (dir ? dir : ".") : path);
  if (!m->file || !m->dir) {
    dm_yaml_free(given);
    dm_error_set(err, rc, "out of memory");
    goto fail;
  }
  char *slash = given ? NULL : strrchr(m->dir, '/');
  if (slash)
    *slash = '\0';
  else if (!given)
    strcpy(m->dir, ".");
  const dm_ynode *root;
  char *chain[DM_MODEL_MAX_EXTENDS + 1] = {0};
  rc = model_resolve(m, path, given, 0, NULL, chain, &root, err);
  for (int i = 0; i <= DM_MODEL_MAX_EXTENDS; i++)
    free(chain[i]);
  if (rc || (rc = model_parse_sets(&cx, sets, n_sets, err)) ||
      (rc = model_build(&cx, root, err)))
    goto fail;
  m->root = root;
  model_free_sets(&cx);
  *out = m;
  return DM_OK;
fail:
  model_free_sets(&cx);
  dm_model_free(m);
  return rc;
}

int dm_model_load(const char *path, dm_registry *reg, const char *const *sets,
                  size_t n_sets, dm_model **out, dm_error *err) {
  return model_load(path, NULL, NULL, reg, sets, n_sets, out, err);
}

int dm_model_load_string(const char *name, const char *dir, const char *text,
                         size_t len, dm_registry *reg, const char *const *sets,
                         size_t n_sets, dm_model **out, dm_error *err) {
  *out = NULL;
  if (!name)
    name = "<string>";
  dm_ydoc *doc;
  int rc = dm_yaml_load_string(name, text, len, &doc, err);
  if (rc)
    return rc;
  return model_load(name, doc, dir, reg, sets, n_sets, out, err);
}

int dm_model_check_output(const dm_model *m, size_t n_cols, dm_error *err) {
  return dm_model_check_span(m->file, m->opts.t0, m->opts.t_end, m->opts.dt_out,
                             n_cols, err);
}

int dm_model_check_covers(const dm_model *m, double t0, double t1,
                          dm_error *err) {
  for (size_t i = 0; i < m->n_comps; i++) {
    const dm_model_comp *c = &m->comps[i];
    for (size_t k = 0; c->sig && k < c->type->n_params; k++) {
      char name[2 * DM_MODEL_MAX_NAME + 2];
      snprintf(name, sizeof name, "%s.%s", c->name, c->type->params[k].name);
      int rc = dm_signal_check_covers(c->sig[k], name, t0, t1, err);
      if (rc)
        return rc;
    }
  }
  return DM_OK;
}

int dm_model_check_span(const char *file, double t0, double t_end,
                        double dt_out, size_t n_cols, dm_error *err) {
  /* t_start, every dt_out, and t_end itself */
  double samples = floor((t_end - t0) / dt_out) + 2.0;
  double values = samples * (double)(n_cols + 1);
  if (values <= DM_MODEL_MAX_OUTPUT_VALUES)
    return DM_OK;
  return dm_error_set(err, DM_EINPUT,
                      "%s: solver: %.0f output samples x %zu columns (time "
                      "and %zu outputs) = %.3g values, more than the %.0e a "
                      "run may write (about %d MB of CSV); raise "
                      "solver.dt_out, shorten t_end or list fewer outputs",
                      file, samples, n_cols + 1, n_cols, values,
                      (double)DM_MODEL_MAX_OUTPUT_VALUES,
                      (int)(DM_MODEL_MAX_OUTPUT_VALUES * 17.0 / 1e6));
}

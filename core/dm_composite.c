/* Flattening composite components into plain ones, YAML to YAML: the
 * model loader then reads the flat document as if the user had written
 * it, and every error it finds points at the text inside the composite's
 * definition, naming the inner component by its full path. */
#include "dm_composite.h"

#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dm_expr.h"
#include "dm_model.h"
#include "dm_strmap.h"
#include "dm_units.h"

/* A parameter of the composite being expanded, with the value this
 * instance gives it. */
typedef struct comp_param {
  const char *name;
  const dm_ynode *key;   /* its declaration */
  const dm_ynode *value; /* --set, the instance's value, or the default */
  const char *unit;      /* declared unit, or NULL */
  int used;              /* referenced by some `$name` or `$(...)` */
} comp_param;

typedef struct comp_scope {
  const char *type; /* the composite's name; NULL at the model's top level */
  size_t *budget;   /* nodes the flat components may still take */
  comp_param *params;
  size_t n_params;
} comp_scope;

/* An outer port of a composite instance: the flat port references it
 * stands for, until the parent connects it. */
typedef struct comp_port {
  const char *name;
  const dm_ynode *where; /* its value in the definition */
  dm_ynode **refs;
  size_t n_refs;
  char *node; /* full name of the inner node it stands for, or NULL */
  int used;
} comp_port;

typedef struct comp_inst {
  const char *local, *type;
  comp_port *ports;
  size_t n_ports;
} comp_inst;

typedef struct comp_ctx {
  const dm_ynode *defs, *types;
  const dm_registry *reg;
  dm_composite_set *sets;
  size_t n_sets;
  dm_ynode *comps, *cons; /* the flat components and connections */
  dm_ynode *scratch;      /* resolved parameter values, freed at the end */
  const char *stack[DM_COMPOSITE_MAX_DEPTH + 1];
  int depth;
  size_t budget; /* nodes the flat document may still take */
} comp_ctx;

static int comp_oom(dm_error *err) {
  return dm_error_set(err, DM_ENOMEM, "out of memory");
}

static dm_ynode *comp_node(dm_ykind kind, const dm_ynode *at, const char *str) {
  dm_ynode *n = calloc(1, sizeof *n);
  if (!n)
    return NULL;
  *n = (dm_ynode){.kind = kind,
                  .file = at->file,
                  .line = at->line,
                  .col = at->col,
                  .plain = 1};
  if (str && !(n->str = strdup(str))) {
    free(n);
    return NULL;
  }
  return n;
}

/* Appends to a mapping (key != NULL) or a sequence; takes ownership of key
 * and val, also on failure. */
static int comp_push(dm_ynode *n, dm_ynode *key, dm_ynode *val, dm_error *err) {
  /* The arrays hold the next power of two >= n entries: grow there. */
  int grow = (n->n & (n->n - 1)) == 0;
  size_t cap = n->n ? 2 * n->n : 1;
  dm_ynode **items = n->items, **keys = n->keys;
  if (val && grow && (items = realloc(n->items, cap * sizeof *items)))
    n->items = items;
  if (items && key && grow && (keys = realloc(n->keys, cap * sizeof *keys)))
    n->keys = keys;
  if (!val)
    items = NULL;
  if (!items || (key && !keys) || (n->kind == DM_Y_MAP && !key)) {
    dm_yaml_node_free(key);
    dm_yaml_node_free(val);
    return comp_oom(err);
  }
  if (key)
    n->keys[n->n] = key;
  n->items[n->n++] = val;
  return DM_OK;
}

static int comp_name_ok(const char *s) {
  if (!*s)
    return 0;
  for (; *s; s++)
    if (!(isalnum((unsigned char)*s) || *s == '_'))
      return 0;
  return 1;
}

static char *comp_join(const char *a, const char *b, const char *c) {
  size_t la = strlen(a), lb = strlen(b), lc = strlen(c);
  char *s = malloc(la + lb + lc + 1);
  if (s) {
    memcpy(s, a, la);
    memcpy(s + la, b, lb);
    memcpy(s + la + lb, c, lc + 1);
  }
  return s;
}

static void comp_list_names(const dm_ynode *map, char *buf, size_t len) {
  buf[0] = '\0';
  for (size_t i = 0; map && i < map->n; i++) {
    size_t l = strlen(buf);
    snprintf(buf + l, len - l, "%s%s", l ? ", " : "", map->keys[i]->str);
  }
}

/* A parameter's value in SI (its declared unit, else dimensionless), or
 * NAN if it is not a number. */
static double comp_si(const comp_param *p) {
  double x;
  if (p->value->kind != DM_Y_SCALAR ||
      dm_units_convert(p->value->str, p->unit ? p->unit : "1", &x, NULL))
    return NAN;
  return x;
}

/* `$(expr)`: arithmetic over the composite's parameters, each in SI, the
 * result handed down as a plain number (so in the inner parameter's SI
 * unit). */
static int comp_expr(const comp_scope *sc, const dm_ynode *v, dm_ynode **out,
                     dm_error *err) {
  size_t len = strlen(v->str);
  if (len < 4 || v->str[len - 1] != ')')
    return dm_yaml_error(err, v,
                         "composite '%s': '%s': an expression is written "
                         "$(...)",
                         sc->type, v->str);
  char *src = malloc(len);
  dm_expr_sym *syms = calloc(sc->n_params ? sc->n_params : 1, sizeof *syms);
  double *pv = calloc(sc->n_params ? sc->n_params : 1, sizeof *pv);
  if (!src || !syms || !pv) {
    free(src);
    free(syms);
    free(pv);
    return comp_oom(err);
  }
  memcpy(src, v->str + 2, len - 3);
  src[len - 3] = '\0';
  for (size_t i = 0; i < sc->n_params; i++)
    syms[i] = (dm_expr_sym){sc->params[i].name, DM_EXPR_PARAM, (int)i};
  dm_expr *e = NULL;
  int rc = dm_expr_compile(src, syms, sc->n_params, 0, &e, err);
  if (rc)
    rc = dm_error_prefix(err,
                         "%s:%d:%d: composite '%s': expression '%s': ", v->file,
                         v->line, v->col, sc->type, src);
  /* The parameters it names: used, and each must be a number. */
  for (const char *q = src; !rc && *q;) {
    if (!(isalpha((unsigned char)*q) || *q == '_')) {
      q++;
      continue;
    }
    const char *b = q;
    while (isalnum((unsigned char)*q) || *q == '_' || *q == '.')
      q++;
    for (size_t i = 0; i < sc->n_params; i++) {
      comp_param *p = &sc->params[i];
      if (strlen(p->name) != (size_t)(q - b) ||
          strncmp(p->name, b, (size_t)(q - b)) != 0)
        continue;
      p->used = 1;
      if (isnan(pv[i] = comp_si(p)))
        rc = dm_yaml_error(err, v,
                           "composite '%s': expression '%s': parameter '%s' "
                           "(%s) is not a number%s",
                           sc->type, src, p->name, p->value->str,
                           p->unit ? "" : " (give it a 'unit')");
    }
  }
  double x = 0;
  double *work = NULL;
  if (!rc && !(work = malloc((dm_expr_work_size(e) + 1) * sizeof *work)))
    rc = comp_oom(err);
  dm_expr_env env = {.p = pv};
  if (!rc && dm_expr_eval(e, &env, work, &x, NULL))
    rc = dm_yaml_error(err, v,
                       "composite '%s': expression '%s' has no finite value",
                       sc->type, src);
  char num[64];
  snprintf(num, sizeof num, "%.17g", x);
  if (!rc && !(*out = comp_node(DM_Y_SCALAR, v, num)))
    rc = comp_oom(err);
  dm_expr_free(e);
  free(work);
  free(src);
  free(syms);
  free(pv);
  return rc;
}

/* A copy of v with every scalar `$name` replaced by the value of the
 * scope's parameter `name`, and every `$(expr)` by its value. */
static size_t comp_count(const dm_ynode *n) {
  size_t c = 1;
  for (size_t i = 0; i < n->n; i++)
    c += comp_count(n->items[i]) + (n->keys ? 1 : 0);
  return c;
}

static int comp_subst(const comp_scope *sc, const dm_ynode *v, dm_ynode **out,
                      dm_error *err) {
  *out = NULL;
  /* Composites multiply: a few nested ones in a hostile file could
   * otherwise expand to billions of nodes. */
  size_t cost = v->kind == DM_Y_SCALAR && v->str[0] == '$' ? 8 : 1;
  for (size_t i = 0; cost == 8 && i < sc->n_params; i++)
    if (strcmp(sc->params[i].name, v->str + 1) == 0)
      cost = comp_count(sc->params[i].value);
  if (*sc->budget < cost)
    return dm_yaml_error(err, v,
                         "composites expand to more than %d nodes of YAML",
                         DM_COMPOSITE_MAX_NODES);
  *sc->budget -= cost;
  if (v->kind == DM_Y_SCALAR && v->str[0] == '$' && v->str[1] == '(' &&
      sc->type)
    return comp_expr(sc, v, out, err);
  if (v->kind == DM_Y_SCALAR && v->str[0] == '$') {
    const char *name = v->str + 1;
    if (!sc->type)
      return dm_yaml_error(err, v,
                           "'%s': a parameter reference ('$NAME') is only "
                           "allowed inside a composite's definition",
                           v->str);
    for (size_t i = 0; i < sc->n_params; i++)
      if (strcmp(sc->params[i].name, name) == 0) {
        sc->params[i].used = 1;
        *out = dm_yaml_clone(sc->params[i].value);
        return *out ? DM_OK : comp_oom(err);
      }
    char list[512] = "";
    for (size_t i = 0; i < sc->n_params; i++) {
      size_t l = strlen(list);
      snprintf(list + l, sizeof list - l, "%s%s", l ? ", " : "",
               sc->params[i].name);
    }
    return dm_yaml_error(err, v,
                         "composite '%s': '%s' names no parameter of the "
                         "composite (%s%s)",
                         sc->type, v->str,
                         sc->n_params ? "its parameters: " : "it has none",
                         list);
  }
  if (v->kind == DM_Y_SCALAR) {
    *out = dm_yaml_clone(v);
    return *out ? DM_OK : comp_oom(err);
  }
  dm_ynode *n = comp_node(v->kind, v, NULL);
  if (!n)
    return comp_oom(err);
  for (size_t i = 0; i < v->n; i++) {
    dm_ynode *c, *k = NULL;
    int rc = comp_subst(sc, v->items[i], &c, err);
    if (!rc && v->keys && !(k = dm_yaml_clone(v->keys[i]))) {
      dm_yaml_node_free(c);
      rc = comp_oom(err);
    }
    if (!rc)
      rc = comp_push(n, k, c, err);
    if (rc) {
      dm_yaml_node_free(n);
      return rc;
    }
  }
  *out = n;
  return DM_OK;
}

static int comp_is_number(const char *s) {
  return isdigit((unsigned char)s[0]) || s[0] == '-' || s[0] == '+' ||
         s[0] == '.';
}

/* Checks a value against a declared unit and range; a bare number is in
 * the declared unit, so it is handed down with that unit spelled out. */
static int comp_check_value(comp_ctx *cx, const dm_ynode *decl,
                            const char *what, const dm_ynode **val,
                            dm_error *err) {
  const dm_ynode *unit =
      decl->kind == DM_Y_MAP ? dm_yaml_get(decl, "unit") : NULL;
  const dm_ynode *v = *val;
  if (!unit || v->kind != DM_Y_SCALAR || !comp_is_number(v->str))
    return DM_OK;
  double x;
  int rc = dm_yaml_quantity(v, unit->str, what, &x, err);
  if (rc)
    return rc;
  for (int hi = 0; hi < 2; hi++) {
    const dm_ynode *b = dm_yaml_get(decl, hi ? "max" : "min");
    double bv;
    if (!b)
      continue;
    if ((rc = dm_yaml_quantity(b, unit->str, hi ? "'max'" : "'min'", &bv, err)))
      return rc;
    if (hi ? !(x <= bv) : !(x >= bv))
      return dm_yaml_error(err, v, "%s: %s is %s the %s %s (%s)", what, v->str,
                           hi ? "above" : "below", hi ? "maximum" : "minimum",
                           b->str, unit->str);
  }
  char *end;
  strtod(v->str, &end);
  if (*end || strcmp(unit->str, "1") == 0)
    return DM_OK;
  char *text = comp_join(v->str, " ", unit->str);
  dm_ynode *n = text ? comp_node(DM_Y_SCALAR, v, text) : NULL;
  free(text);
  if (!n)
    return comp_oom(err);
  if ((rc = comp_push(cx->scratch, NULL, n, err)))
    return rc;
  *val = n;
  return DM_OK;
}

static int comp_body(comp_ctx *cx, const char *prefix, const dm_ynode *body,
                     const comp_scope *sc, comp_port *ports, size_t n_ports,
                     dm_error *err);

/* The scope of one instance: each declared parameter's value. */
static int comp_scope_new(comp_ctx *cx, const char *full, const dm_ynode *inst,
                          const char *type, const dm_ynode *cdef,
                          const comp_scope *parent, comp_scope *sc,
                          dm_error *err) {
  const dm_ynode *decls = dm_yaml_get(cdef, "parameters");
  size_t np = decls ? decls->n : 0;
  sc->type = type;
  sc->params = calloc(np ? np : 1, sizeof *sc->params);
  if (!sc->params)
    return comp_oom(err);
  /* Keys the composite does not declare, with a suggestion. */
  for (size_t i = 0; i < inst->n; i++) {
    const char *k = inst->keys[i]->str;
    if (strcmp(k, "type") == 0 || dm_yaml_get(decls, k))
      continue;
    const char *best = NULL;
    size_t best_d = 3;
    for (size_t j = 0; j < np; j++) {
      size_t d = dm_edit_distance(k, decls->keys[j]->str);
      if (d < best_d) {
        best_d = d;
        best = decls->keys[j]->str;
      }
    }
    if (best)
      return dm_yaml_error(err, inst->keys[i],
                           "component '%s' (composite %s) has no parameter "
                           "'%s' (did you mean '%s'?)",
                           full, type, k, best);
    char list[512];
    comp_list_names(decls, list, sizeof list);
    return dm_yaml_error(err, inst->keys[i],
                         "component '%s' (composite %s) has no parameter "
                         "'%s'; its parameters: %s",
                         full, type, k, np ? list : "none");
  }
  for (size_t i = 0; i < cx->n_sets; i++)
    if (strcmp(cx->sets[i].comp, full) == 0 &&
        !dm_yaml_get(decls, cx->sets[i].key))
      return dm_error_set(err, DM_EUSAGE,
                          "--set %s.%s: component '%s' (composite %s) has no "
                          "parameter '%s'",
                          full, cx->sets[i].key, full, type, cx->sets[i].key);
  for (size_t k = 0; k < np; k++) {
    comp_param *p = &sc->params[sc->n_params++];
    const dm_ynode *decl = decls->items[k];
    p->name = decls->keys[k]->str;
    p->key = decls->keys[k];
    for (size_t i = 0; i < cx->n_sets && !p->value; i++)
      if (strcmp(cx->sets[i].comp, full) == 0 &&
          strcmp(cx->sets[i].key, p->name) == 0) {
        cx->sets[i].used = 1;
        p->value = cx->sets[i].value;
      }
    const dm_ynode *given = dm_yaml_get(inst, p->name);
    int rc;
    if (!p->value && given) {
      dm_ynode *v;
      if ((rc = comp_subst(parent, given, &v, err)) ||
          (rc = comp_push(cx->scratch, NULL, v, err)))
        return rc;
      p->value = v;
    }
    if (!p->value)
      p->value = decl->kind == DM_Y_MAP ? dm_yaml_get(decl, "value") : decl;
    const dm_ynode *unit =
        decl->kind == DM_Y_MAP ? dm_yaml_get(decl, "unit") : NULL;
    p->unit = unit ? unit->str : NULL;
    if (!p->value)
      return dm_yaml_error(
          err, inst,
          "component '%s' (composite %s): parameter '%s'%s%s%s "
          "is required",
          full, type, p->name, unit ? " [" : "", unit ? unit->str : "",
          unit ? "]" : "");
    char what[512];
    snprintf(what, sizeof what, "parameter '%s' of '%s' (composite %s)",
             p->name, full, type);
    if ((rc = comp_check_value(cx, decl, what, &p->value, err)))
      return rc;
  }
  return DM_OK;
}

/* Expands one instance of composite `type` (definition cdef) named full,
 * filling inst with its ports. */
static int comp_instance(comp_ctx *cx, const char *full, const dm_ynode *key,
                         const dm_ynode *v, const dm_ynode *type,
                         const dm_ynode *cdef, const comp_scope *parent,
                         comp_inst *inst, dm_error *err) {
  for (int d = 0; d < cx->depth; d++)
    if (strcmp(cx->stack[d], type->str) == 0) {
      char chain[512] = "";
      for (int e = d; e < cx->depth; e++) {
        size_t l = strlen(chain);
        snprintf(chain + l, sizeof chain - l, "%s -> ", cx->stack[e]);
      }
      size_t l = strlen(chain);
      snprintf(chain + l, sizeof chain - l, "%s", type->str);
      return dm_yaml_error(err, type,
                           "component '%s': composite '%s' contains itself "
                           "(%s)",
                           full, type->str, chain);
    }
  if (cx->depth >= DM_COMPOSITE_MAX_DEPTH)
    return dm_yaml_error(err, type,
                         "component '%s': composites nested deeper than %d",
                         full, DM_COMPOSITE_MAX_DEPTH);
  inst->local = key->str;
  inst->type = type->str;
  const dm_ynode *pdefs = dm_yaml_get(cdef, "ports");
  size_t n = pdefs ? pdefs->n : 0;
  inst->ports = calloc(n ? n : 1, sizeof *inst->ports);
  if (!inst->ports)
    return comp_oom(err);
  inst->n_ports = n;
  for (size_t i = 0; i < n; i++) {
    inst->ports[i].name = pdefs->keys[i]->str;
    inst->ports[i].where = pdefs->items[i];
  }
  comp_scope sc = {.budget = parent->budget};
  int rc = comp_scope_new(cx, full, v, type->str, cdef, parent, &sc, err);
  char *prefix = rc ? NULL : comp_join(full, ".", "");
  if (!rc && !prefix)
    rc = comp_oom(err);
  if (!rc) {
    cx->stack[cx->depth++] = type->str;
    rc = comp_body(cx, prefix, cdef, &sc, inst->ports, inst->n_ports, err);
    cx->depth--;
  }
  /* Static in the definition: report it at the first instance. */
  for (size_t k = 0; !rc && k < sc.n_params; k++)
    if (!sc.params[k].used)
      rc = dm_yaml_error(err, sc.params[k].key,
                         "composite '%s': parameter '%s' is declared but no "
                         "inner component uses it ('$%s')",
                         type->str, sc.params[k].name, sc.params[k].name);
  free(prefix);
  free(sc.params);
  return rc;
}

static void comp_port_free(comp_port *p) {
  for (size_t i = 0; i < p->n_refs; i++)
    dm_yaml_node_free(p->refs[i]);
  free(p->refs);
  free(p->node);
  p->refs = NULL;
  p->n_refs = 0;
  p->node = NULL;
}

/* Appends the flat port references a local reference stands for to list:
 * one "prefix.comp.port", or the references behind a composite's port. */
static int comp_ref(comp_ctx *cx, const char *prefix, const dm_ynode *r,
                    comp_inst *insts, const dm_strmap *index, dm_ynode *list,
                    dm_error *err) {
  int rc = dm_yaml_expect(r, DM_Y_SCALAR, "a connection entry", err);
  if (rc)
    return rc;
  const char *dot = strchr(r->str, '.');
  /* The composite instance the reference names, by its local name (a
   * hash lookup: a chain of 1e5 instances connects in linear time). */
  long hit = -1;
  char local[DM_MODEL_MAX_NAME + 1];
  if (dot && (size_t)(dot - r->str) <= DM_MODEL_MAX_NAME) {
    memcpy(local, r->str, (size_t)(dot - r->str));
    local[dot - r->str] = '\0';
    hit = dm_strmap_get(index, local);
  }
  for (long i = hit; i >= 0; i = -1) {
    comp_inst *in = &insts[i];
    for (size_t k = 0; k < in->n_ports; k++) {
      comp_port *p = &in->ports[k];
      if (strcmp(p->name, dot + 1) != 0)
        continue;
      if (p->used)
        return dm_yaml_error(err, r, "port '%s' is already connected", r->str);
      p->used = 1;
      for (size_t j = 0; j < p->n_refs; j++) {
        dm_ynode *f = p->refs[j];
        p->refs[j] = NULL;
        if ((rc = comp_push(list, NULL, f, err)))
          return rc;
      }
      return DM_OK;
    }
    char list_s[512] = "";
    for (size_t k = 0; k < in->n_ports; k++) {
      size_t l = strlen(list_s);
      snprintf(list_s + l, sizeof list_s - l, "%s%s", l ? ", " : "",
               in->ports[k].name);
    }
    return dm_yaml_error(err, r,
                         "connection '%s': component '%s' (composite %s) has "
                         "no port '%s'; its ports: %s",
                         r->str, in->local, in->type, dot + 1,
                         in->n_ports ? list_s : "none");
  }
  if (cx->budget == 0)
    return dm_yaml_error(err, r,
                         "composites expand to more than %d nodes of YAML",
                         DM_COMPOSITE_MAX_NODES);
  cx->budget--;
  char *s = comp_join(prefix, r->str, "");
  dm_ynode *f = s ? comp_node(DM_Y_SCALAR, r, s) : NULL;
  free(s);
  if (!f)
    return comp_oom(err);
  return comp_push(list, NULL, f, err);
}

/* Index of the node (in con) whose list holds ref, or -1. */
static long comp_node_with(const dm_ynode *con, const char *ref) {
  for (size_t i = 0; con && i < con->n; i++) {
    const dm_ynode *l = con->items[i];
    for (size_t j = 0; l->kind == DM_Y_SEQ && j < l->n; j++)
      if (l->items[j]->kind == DM_Y_SCALAR &&
          strcmp(l->items[j]->str, ref) == 0)
        return (long)i;
  }
  return -1;
}

/* Which inner node each outer port stands for (absorbed[node] = port), or
 * for a port on no inner node, its references. */
static int comp_map_ports(comp_ctx *cx, const char *prefix, const char *type,
                          const dm_ynode *con, comp_inst *insts,
                          const dm_strmap *index, comp_port *ports,
                          size_t n_ports, long *absorbed, dm_error *err) {
  for (size_t k = 0; k < n_ports; k++) {
    const dm_ynode *w = ports[k].where;
    long nd = -1;
    if (!strchr(w->str, '.')) {
      for (size_t i = 0; con && con->kind == DM_Y_MAP && i < con->n; i++)
        if (strcmp(con->keys[i]->str, w->str) == 0)
          nd = (long)i;
      if (nd < 0) {
        char list[512] = "";
        if (con && con->kind == DM_Y_MAP)
          comp_list_names(con, list, sizeof list);
        return dm_yaml_error(err, w,
                             "composite '%s': port '%s' maps to '%s', which is "
                             "neither COMPONENT.PORT nor a node of its "
                             "connections%s%s%s",
                             type, ports[k].name, w->str,
                             list[0] ? " (nodes: " : "", list[0] ? list : "",
                             list[0] ? ")" : "");
      }
    } else {
      nd = comp_node_with(con, w->str);
    }
    if (nd >= 0) {
      if (absorbed[nd] >= 0)
        return dm_yaml_error(err, w,
                             "composite '%s': ports '%s' and '%s' map to the "
                             "same inner node",
                             type, ports[absorbed[nd]].name, ports[k].name);
      absorbed[nd] = (long)k;
      continue;
    }
    dm_ynode *list = comp_node(DM_Y_SEQ, w, NULL);
    if (!list)
      return comp_oom(err);
    int rc = comp_ref(cx, prefix, w, insts, index, list, err);
    if (!rc) {
      ports[k].refs = list->items;
      ports[k].n_refs = list->n;
      list->items = NULL;
      list->n = 0;
    }
    dm_yaml_node_free(list);
    if (rc)
      return rc;
  }
  return DM_OK;
}

static int comp_connections(comp_ctx *cx, const char *prefix, const char *type,
                            const dm_ynode *con, comp_inst *insts,
                            size_t n_insts, comp_port *ports, size_t n_ports,
                            dm_error *err) {
  if (con && con->kind == DM_Y_SCALAR)
    return dm_yaml_error(err, con,
                         "key 'connections' must be a mapping of node names "
                         "to port lists, or a list of port lists");
  size_t nn = con ? con->n : 0;
  long *absorbed = malloc((nn ? nn : 1) * sizeof *absorbed);
  if (!absorbed)
    return comp_oom(err);
  for (size_t i = 0; i < nn; i++)
    absorbed[i] = -1;
  /* local name -> instance; the first of a name wins, as a scan would */
  dm_strmap index = {0};
  int rc = DM_OK;
  for (size_t i = 0; !rc && i < n_insts; i++)
    if (dm_strmap_get(&index, insts[i].local) < 0 &&
        dm_strmap_put(&index, insts[i].local, (long)i))
      rc = comp_oom(err);
  if (!rc)
    rc = comp_map_ports(cx, prefix, type ? type : "", con, insts, &index, ports,
                        n_ports, absorbed, err);
  for (size_t i = 0; !rc && i < nn; i++) {
    const dm_ynode *l = con->items[i], *k = con->keys ? con->keys[i] : NULL;
    if (k && !comp_name_ok(k->str)) {
      rc = dm_yaml_error(err, k, "node name '%s': use letters, digits and '_'",
                         k->str);
      break;
    }
    if ((rc = dm_yaml_expect(l, DM_Y_SEQ, "a node's port list", err)))
      break;
    dm_ynode *list = comp_node(DM_Y_SEQ, l, NULL);
    if (!list) {
      rc = comp_oom(err);
      break;
    }
    for (size_t j = 0; !rc && j < l->n; j++)
      rc = comp_ref(cx, prefix, l->items[j], insts, &index, list, err);
    char *name = NULL;
    if (!rc)
      name = k ? comp_join(prefix, k->str, "")
               : comp_join(list->n ? list->items[0]->str : "?", "", "");
    if (!rc && !name)
      rc = comp_oom(err);
    if (!rc && absorbed[i] >= 0) {
      comp_port *p = &ports[absorbed[i]];
      p->refs = list->items;
      p->n_refs = list->n;
      p->node = name; /* an anonymous node is named after its first port */
      list->items = NULL;
      list->n = 0;
      dm_yaml_node_free(list);
      continue;
    }
    dm_ynode *kn = name ? comp_node(DM_Y_SCALAR, k ? k : l, name) : NULL;
    free(name);
    if (rc) {
      dm_yaml_node_free(list);
      break;
    }
    rc = kn ? comp_push(cx->cons, kn, list, err)
            : (dm_yaml_node_free(list), comp_oom(err));
  }
  dm_strmap_free(&index);
  free(absorbed);
  return rc;
}

/* The components and connections of the model's top level or of one
 * composite (prefix "outer.", ports its outer ports). */
static int comp_body(comp_ctx *cx, const char *prefix, const dm_ynode *body,
                     const comp_scope *sc, comp_port *ports, size_t n_ports,
                     dm_error *err) {
  const dm_ynode *comps = dm_yaml_get(body, "components");
  const dm_ynode *con = dm_yaml_get(body, "connections");
  comp_inst *insts = calloc(comps->n ? comps->n : 1, sizeof *insts);
  if (!insts)
    return comp_oom(err);
  size_t n_insts = 0;
  int rc = DM_OK;
  for (size_t i = 0; !rc && i < comps->n; i++) {
    const dm_ynode *k = comps->keys[i], *v = comps->items[i];
    if (!comp_name_ok(k->str)) {
      rc = dm_yaml_error(
          err, k, "component name '%s': use letters, digits and '_'", k->str);
      break;
    }
    char *full = comp_join(prefix, k->str, "");
    if (!full) {
      rc = comp_oom(err);
      break;
    }
    const dm_ynode *type = v->kind == DM_Y_MAP ? dm_yaml_get(v, "type") : NULL;
    if (type && type->kind == DM_Y_SCALAR && type->str[0] == '$') {
      free(full);
      rc = dm_yaml_error(err, type,
                         "component '%s': the type cannot be a parameter "
                         "reference",
                         k->str);
      break;
    }
    const dm_ynode *cdef = type && type->kind == DM_Y_SCALAR
                               ? dm_yaml_get(cx->defs, type->str)
                               : NULL;
    if (cdef) {
      rc =
          comp_instance(cx, full, k, v, type, cdef, sc, &insts[n_insts++], err);
    } else if (cx->comps->n >= DM_MODEL_MAX_COMPONENTS) {
      /* counted while expanding, not after the whole flat document */
      rc = dm_yaml_error(err, k,
                         "composites expand to more than %d components: at "
                         "most %d are allowed",
                         DM_MODEL_MAX_COMPONENTS, DM_MODEL_MAX_COMPONENTS);
    } else {
      dm_ynode *kn = comp_node(DM_Y_SCALAR, k, full), *vn = NULL;
      if (!kn)
        rc = comp_oom(err);
      else if ((rc = comp_subst(sc, v, &vn, err)))
        dm_yaml_node_free(kn);
      else
        rc = comp_push(cx->comps, kn, vn, err);
    }
    free(full);
  }
  if (!rc)
    rc = comp_connections(cx, prefix, sc->type, con, insts, n_insts, ports,
                          n_ports, err);
  /* A port of an inner composite left unconnected: its inner node stays a
   * node of its own ("outer.inner.node"). */
  for (size_t i = 0; i < n_insts; i++) {
    for (size_t k = 0; k < insts[i].n_ports; k++) {
      comp_port *p = &insts[i].ports[k];
      if (!rc && !p->used && p->node && p->n_refs) {
        dm_ynode *list = comp_node(DM_Y_SEQ, p->refs[0], NULL);
        dm_ynode *kn = comp_node(DM_Y_SCALAR, p->refs[0], p->node);
        if (!list || !kn) {
          dm_yaml_node_free(list);
          dm_yaml_node_free(kn);
          rc = comp_oom(err);
        } else {
          list->items = p->refs;
          list->n = p->n_refs;
          p->refs = NULL;
          p->n_refs = 0;
          rc = comp_push(cx->cons, kn, list, err);
        }
      }
      comp_port_free(p);
    }
    free(insts[i].ports);
  }
  free(insts);
  return rc;
}

/* A composite's definition, checked whether or not it is used. */
static int comp_check_def(comp_ctx *cx, const dm_ynode *key,
                          const dm_ynode *def, dm_error *err) {
  static const char *const keys[] = {"doc",        "ports",       "parameters",
                                     "components", "connections", NULL};
  static const char *const pkeys[] = {"value", "unit", "min",
                                      "max",   "doc",  NULL};
  const char *name = key->str;
  char what[256];
  snprintf(what, sizeof what, "composite '%s'", name);
  int rc;
  if (!comp_name_ok(name))
    return dm_yaml_error(
        err, key, "composite name '%s': use letters, digits and '_'", name);
  if (dm_registry_find(cx->reg, name) || dm_yaml_get(cx->types, name))
    return dm_yaml_error(err, key,
                         "composite '%s': a component type of that name "
                         "already exists (built in, from a plugin or under "
                         "'types')",
                         name);
  if ((rc = dm_yaml_expect(def, DM_Y_MAP, what, err)) ||
      (rc = dm_yaml_check_keys(def, keys, what, err)))
    return rc;
  const dm_ynode *comps = dm_yaml_get(def, "components");
  if (!comps || comps->kind != DM_Y_MAP || comps->n == 0)
    return dm_yaml_error(err, comps ? comps : def,
                         "composite '%s' needs 'components', a mapping of at "
                         "least one component",
                         name);
  for (size_t i = 0; i < comps->n; i++) {
    snprintf(what, sizeof what, "component '%s' of composite '%s'",
             comps->keys[i]->str, name);
    if ((rc = dm_yaml_expect(comps->items[i], DM_Y_MAP, what, err)))
      return rc;
  }
  const dm_ynode *ports = dm_yaml_get(def, "ports");
  if (ports && (rc = dm_yaml_expect(ports, DM_Y_MAP, "key 'ports'", err)))
    return rc;
  for (size_t i = 0; ports && i < ports->n; i++) {
    if (!comp_name_ok(ports->keys[i]->str))
      return dm_yaml_error(err, ports->keys[i],
                           "port name '%s': use letters, digits and '_'",
                           ports->keys[i]->str);
    snprintf(what, sizeof what, "port '%s' of composite '%s'",
             ports->keys[i]->str, name);
    if ((rc = dm_yaml_expect(ports->items[i], DM_Y_SCALAR, what, err)))
      return rc;
  }
  const dm_ynode *params = dm_yaml_get(def, "parameters");
  if (params &&
      (rc = dm_yaml_expect(params, DM_Y_MAP, "key 'parameters'", err)))
    return rc;
  for (size_t i = 0; params && i < params->n; i++) {
    const dm_ynode *k = params->keys[i], *d = params->items[i];
    if (!comp_name_ok(k->str) || strcmp(k->str, "type") == 0)
      return dm_yaml_error(err, k,
                           "composite '%s': parameter name '%s': use letters, "
                           "digits and '_' (and not 'type')",
                           name, k->str);
    snprintf(what, sizeof what, "parameter '%s' of composite '%s'", k->str,
             name);
    if (d->kind == DM_Y_SEQ)
      return dm_yaml_error(err, d,
                           "%s: give a default value or a mapping with "
                           "'value', 'unit', 'min', 'max', 'doc'",
                           what);
    if (d->kind == DM_Y_SCALAR)
      continue;
    if ((rc = dm_yaml_check_keys(d, pkeys, what, err)))
      return rc;
    const dm_ynode *u = dm_yaml_get(d, "unit");
    if (u && ((rc = dm_yaml_expect(u, DM_Y_SCALAR, "key 'unit'", err)) ||
              (rc = dm_units_valid(u->str, err))))
      return rc == DM_EINPUT ? dm_error_prefix(err, "%s:%d:%d: %s: ", u->file,
                                               u->line, u->col, what)
                             : rc;
    const dm_ynode *v = dm_yaml_get(d, "value");
    if (v && (rc = comp_check_value(cx, d, what, &v, err)))
      return rc;
  }
  return DM_OK;
}

int dm_composite_flatten(const dm_ynode *root, const dm_registry *reg,
                         dm_composite_set *sets, size_t n_sets, dm_ydoc **out,
                         dm_error *err) {
  *out = NULL;
  const dm_ynode *defs =
      root->kind == DM_Y_MAP ? dm_yaml_get(root, "composites") : NULL;
  const dm_ynode *comps = defs ? dm_yaml_get(root, "components") : NULL;
  if (!defs)
    return DM_OK;
  int rc = dm_yaml_expect(defs, DM_Y_MAP, "key 'composites'", err);
  if (rc)
    return rc;
  comp_ctx cx = {.defs = defs,
                 .types = dm_yaml_get(root, "types"),
                 .reg = reg,
                 .sets = sets,
                 .n_sets = n_sets};
  if (cx.types && cx.types->kind != DM_Y_MAP)
    cx.types = NULL;
  for (size_t i = 0; i < defs->n; i++)
    if ((rc = comp_check_def(&cx, defs->keys[i], defs->items[i], err)))
      return rc;
  if (!comps || comps->kind != DM_Y_MAP)
    return DM_OK; /* the model loader says what is wrong */
  const dm_ynode *con = dm_yaml_get(root, "connections");
  dm_ynode *flat = comp_node(DM_Y_MAP, root, NULL);
  cx.comps = comp_node(DM_Y_MAP, comps, NULL);
  cx.cons = comp_node(DM_Y_MAP, con ? con : root, NULL);
  cx.scratch = comp_node(DM_Y_SEQ, root, NULL);
  if (!flat || !cx.comps || !cx.cons || !cx.scratch)
    rc = comp_oom(err);
  cx.budget = DM_COMPOSITE_MAX_NODES;
  comp_scope top = {.budget = &cx.budget};
  if (!rc)
    rc = comp_body(&cx, "", root, &top, NULL, 0, err);
  for (size_t i = 0; !rc && i < root->n; i++) {
    const char *k = root->keys[i]->str;
    if (strcmp(k, "composites") == 0)
      continue;
    dm_ynode *kn = dm_yaml_clone(root->keys[i]), *vn;
    if (strcmp(k, "components") == 0) {
      vn = cx.comps;
      cx.comps = NULL;
    } else if (strcmp(k, "connections") == 0) {
      vn = cx.cons;
      cx.cons = NULL;
    } else {
      vn = dm_yaml_clone(root->items[i]);
    }
    rc = comp_push(flat, kn, vn, err);
  }
  /* Inner nodes, though the model itself connects nothing. */
  if (!rc && cx.cons && cx.cons->n) {
    dm_ynode *kn = comp_node(DM_Y_SCALAR, root, "connections");
    rc = comp_push(flat, kn, cx.cons, err);
    cx.cons = NULL;
  }
  dm_yaml_node_free(cx.comps);
  dm_yaml_node_free(cx.cons);
  dm_yaml_node_free(cx.scratch);
  if (rc) {
    dm_yaml_node_free(flat);
    return rc;
  }
  return dm_yaml_adopt(root->file, flat, out, err);
}

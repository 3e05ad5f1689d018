#include "dm_registry.h"

#include <ctype.h>
#include <dlfcn.h>
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dm_domain.h"
#include "dm_units.h"

struct dm_registry {
  const dm_component_type **types; /* what the engine reads */
  const dm_component_type **given; /* what was added (types[i], or the
                                      older-minor table it copies) */
  size_t n, cap;
  void **handles; /* plugin libraries, closed last */
  size_t n_handles;
};

int dm_registry_new(dm_registry **out, dm_error *err) {
  *out = calloc(1, sizeof **out);
  if (!*out)
    return dm_error_set(err, DM_ENOMEM, "out of memory");
  return DM_OK;
}

/* Frees entry i's copy, if it has one. */
static void registry_drop(dm_registry *reg, size_t i) {
  if (reg->types[i] != reg->given[i])
    free((void *)reg->types[i]);
}

void dm_registry_free(dm_registry *reg) {
  if (!reg)
    return;
  for (size_t i = 0; i < reg->n; i++)
    registry_drop(reg, i);
  for (size_t i = 0; i < reg->n_handles; i++)
    dlclose(reg->handles[i]);
  free(reg->handles);
  free(reg->types);
  free(reg->given);
  free(reg);
}

/* The bytes of struct dm_component_type that each minor version of ABI
 * major DM_ABI_MAJOR has: a table built for minor k is
 * registry_table_size[k] bytes long, and nothing after them may be read.
 * One line per minor: appending a field to the struct means bumping
 * DM_ABI_MINOR and adding its line here (the assertion checks). */
static const size_t registry_table_size[] = {
    offsetof(dm_component_type, rate), /* 1.0: up to destroy */
    sizeof(dm_component_type),         /* 1.1: rate */
};
_Static_assert(sizeof registry_table_size / sizeof *registry_table_size ==
                   DM_ABI_MINOR + 1,
               "one table size per minor ABI version");

int dm_registry_abi_check(int abi, const char *what, const char *rebuild,
                          dm_error *err) {
  int major = DM_ABI_MAJOR_OF(abi), minor = DM_ABI_MINOR_OF(abi);
  if (major == DM_ABI_MAJOR && minor <= DM_ABI_MINOR)
    return DM_OK;
  return dm_error_set(err, DM_EINPUT,
                      "%s was built for component ABI %d.%d, this damperlab "
                      "has ABI %d.%d; %s%s",
                      what, major, minor, DM_ABI_MAJOR, DM_ABI_MINOR,
                      major == DM_ABI_MAJOR ? "update damperlab or " : "",
                      rebuild);
}

int dm_registry_keep_handle(dm_registry *reg, void *handle, dm_error *err) {
  void **h = realloc(reg->handles, (reg->n_handles + 1) * sizeof *h);
  if (!h)
    return dm_error_set(err, DM_ENOMEM, "out of memory");
  reg->handles = h;
  reg->handles[reg->n_handles++] = handle;
  return DM_OK;
}

/* What a table may hold: enough for any real type, small enough that a
 * corrupt count or size is caught before anything is read or allocated. */
#define REGISTRY_MAX_ENTRIES 4096
#define REGISTRY_MAX_NAME 128
#define REGISTRY_MAX_INSTANCE (64u << 20)

/* An identifier, as in a model file: a letter or '_', then letters,
 * digits and '_', at most REGISTRY_MAX_NAME characters; NULL if it is one,
 * else what is wrong. */
static const char *registry_name_problem(const char *s) {
  if (!s)
    return "has no name (NULL)";
  if (!*s)
    return "has an empty name";
  if (strnlen(s, REGISTRY_MAX_NAME + 1) > REGISTRY_MAX_NAME)
    return "has a name longer than 128 characters";
  if (!(isalpha((unsigned char)*s) || *s == '_'))
    return "has a name that does not start with a letter or '_'";
  for (; *s; s++)
    if (!(isalnum((unsigned char)*s) || *s == '_'))
      return "has a name with characters other than letters, digits and "
             "'_'";
  return NULL;
}

/* A name as a message may quote it: the first 40 characters of a
 * printable name, in quotes, or a mark. */
static void registry_quote(char *out, size_t size, const char *s) {
  if (!s) {
    snprintf(out, size, "(NULL)");
    return;
  }
  size_t n = strnlen(s, 41);
  for (size_t i = 0; i < n && i < 40; i++)
    if (!isprint((unsigned char)s[i])) {
      snprintf(out, size, "(not printable)");
      return;
    }
  snprintf(out, size, "'%.40s%s'", s, n > 40 ? "..." : "");
}

/* "type 'T': port 2 ('a-b') has a name with characters other than ..." */
static int registry_check_name(const char *type, const char *what, size_t i,
                               const char *name, dm_error *err) {
  const char *why = registry_name_problem(name);
  if (!why)
    return DM_OK;
  if (!name || !*name)
    return dm_error_set(err, DM_EINPUT, "type '%s': %s %zu %s", type, what,
                        i + 1, why);
  char q[64];
  registry_quote(q, sizeof q, name);
  return dm_error_set(err, DM_EINPUT, "type '%s': %s %zu (%s) %s", type, what,
                      i + 1, q, why);
}

static int registry_check_unit(const dm_component_type *t, const char *what,
                               size_t i, const char *name, const char *unit,
                               dm_error *err) {
  if (!unit)
    return dm_error_set(err, DM_EINPUT, "type '%s': %s %zu ('%s') has no unit",
                        t->name, what, i + 1, name);
  if (strnlen(unit, 257) > 256)
    return dm_error_set(err, DM_EINPUT,
                        "type '%s': %s %zu ('%s') has a unit longer than 256 "
                        "characters",
                        t->name, what, i + 1, name);
  if (dm_units_valid(unit, err) != DM_OK)
    return dm_error_prefix(err, "type '%s': %s %zu ('%s'): ", t->name, what,
                           i + 1, name);
  return DM_OK;
}

/* A count and its table: the table is there when the count says so, and
 * the count is not absurd. */
static int registry_check_table(const dm_component_type *t, const char *field,
                                size_t n, const void *table, dm_error *err) {
  if (n > REGISTRY_MAX_ENTRIES)
    return dm_error_set(err, DM_EINPUT,
                        "type '%s': n_%s is %zu, at most %d are allowed",
                        t->name, field, n, REGISTRY_MAX_ENTRIES);
  if (n > 0 && !table)
    return dm_error_set(err, DM_EINPUT, "type '%s': n_%s is %zu but %s is NULL",
                        t->name, field, n, field);
  return DM_OK;
}

/* Names of one table, and names two tables share: "type 'T': two
 * parameters are named 'x' (1 and 4)". Quadratic, as the tables are
 * bounded and small. */
static int registry_check_unique(const dm_component_type *t, const char *what,
                                 const char *other, const char *a, size_t ia,
                                 const char *b, size_t ib, dm_error *err) {
  if (strcmp(a, b) != 0)
    return DM_OK;
  if (!other)
    return dm_error_set(err, DM_EINPUT,
                        "type '%s': two %ss are named '%s' (%zu and %zu)",
                        t->name, what, a, ia + 1, ib + 1);
  return dm_error_set(err, DM_EINPUT,
                      "type '%s': %s %zu ('%s') has the name of %s %zu",
                      t->name, what, ib + 1, b, other, ia + 1);
}

static int registry_check_ports(const dm_component_type *t, dm_error *err) {
  const unsigned known = DM_PORT_STATE | DM_PORT_PRESCRIBES | DM_PORT_DERIV;
  for (size_t i = 0; i < t->n_ports; i++) {
    const dm_port_def *p = &t->ports[i];
    int rc = registry_check_name(t->name, "port", i, p->name, err);
    if (rc)
      return rc;
    if (!dm_domain_valid((int)p->domain))
      return dm_error_set(err, DM_EINPUT,
                          "type '%s': port %zu ('%s') has an unknown domain "
                          "%d",
                          t->name, i + 1, p->name, (int)p->domain);
    if (p->flags & ~known)
      return dm_error_set(err, DM_EINPUT,
                          "type '%s': port %zu ('%s') has unknown flags 0x%x",
                          t->name, i + 1, p->name, p->flags & ~known);
    for (size_t k = 0; k < i; k++)
      if ((rc = registry_check_unique(t, "port", NULL, t->ports[k].name, k,
                                      p->name, i, err)))
        return rc;
  }
  return DM_OK;
}

static int registry_check_params(const dm_component_type *t, dm_error *err) {
  const unsigned known =
      DM_PARAM_REQUIRED | DM_PARAM_MIN_OPEN | DM_PARAM_INTEGER;
  for (size_t i = 0; i < t->n_params; i++) {
    const dm_param_def *p = &t->params[i];
    int rc = registry_check_name(t->name, "parameter", i, p->name, err);
    if (rc)
      return rc;
    for (size_t k = 0; k < i; k++)
      if ((rc = registry_check_unique(t, "parameter", NULL, t->params[k].name,
                                      k, p->name, i, err)))
        return rc;
    if (p->kind != DM_PARAM_REAL && p->kind != DM_PARAM_SIGNAL &&
        p->kind != DM_PARAM_TEXT)
      return dm_error_set(err, DM_EINPUT,
                          "type '%s': parameter %zu ('%s') has an unknown "
                          "kind %d",
                          t->name, i + 1, p->name, (int)p->kind);
    if (p->flags & ~known)
      return dm_error_set(err, DM_EINPUT,
                          "type '%s': parameter %zu ('%s') has unknown flags "
                          "0x%x",
                          t->name, i + 1, p->name, p->flags & ~known);
    if (p->kind == DM_PARAM_TEXT)
      continue;
    if ((rc = registry_check_unit(t, "parameter", i, p->name, p->unit, err)))
      return rc;
    if (!(p->min <= p->max))
      return dm_error_set(err, DM_EINPUT,
                          "type '%s': parameter '%s' has min > max, or a NaN "
                          "bound",
                          t->name, p->name);
    int req = (p->flags & DM_PARAM_REQUIRED) != 0;
    int open = (p->flags & DM_PARAM_MIN_OPEN) != 0;
    if (!req && isnan(p->def))
      return dm_error_set(err, DM_EINPUT,
                          "type '%s': default of parameter '%s' is NaN",
                          t->name, p->name);
    if (!req &&
        (p->def > p->max || p->def < p->min || (open && p->def <= p->min)))
      return dm_error_set(err, DM_EINPUT,
                          "type '%s': default of parameter '%s' is outside "
                          "its range",
                          t->name, p->name);
  }
  return DM_OK;
}

/* Variables and outputs, unique among their kind and not named like a
 * port: output paths resolve COMP.NAME, a name may not mean two things
 * (an output may report a variable of its name, as pressure_source's Q
 * does). */
static int registry_check_vars_outputs(const dm_component_type *t,
                                       dm_error *err) {
  int rc;
  for (size_t i = 0; i < t->n_vars; i++) {
    const dm_var_def *v = &t->vars[i];
    if ((rc = registry_check_name(t->name, "variable", i, v->name, err)) ||
        (rc = registry_check_unit(t, "variable", i, v->name, v->unit, err)))
      return rc;
    if (!(v->nominal > 0) || !isfinite(v->nominal))
      return dm_error_set(err, DM_EINPUT,
                          "type '%s': variable '%s' needs a positive, finite "
                          "nominal",
                          t->name, v->name);
    if (v->differential != 0 && v->differential != 1)
      return dm_error_set(err, DM_EINPUT,
                          "type '%s': variable '%s': differential must be 0 "
                          "or 1, not %d",
                          t->name, v->name, v->differential);
    for (size_t k = 0; k < t->n_ports; k++)
      if ((rc = registry_check_unique(t, "variable", "port", t->ports[k].name,
                                      k, v->name, i, err)))
        return rc;
    for (size_t k = 0; k < i; k++)
      if ((rc = registry_check_unique(t, "variable", NULL, t->vars[k].name, k,
                                      v->name, i, err)))
        return rc;
  }
  for (size_t i = 0; i < t->n_outputs; i++) {
    const dm_output_def *o = &t->outputs[i];
    if ((rc = registry_check_name(t->name, "output", i, o->name, err)) ||
        (rc = registry_check_unit(t, "output", i, o->name, o->unit, err)))
      return rc;
    for (size_t k = 0; k < t->n_ports; k++)
      if ((rc = registry_check_unique(t, "output", "port", t->ports[k].name, k,
                                      o->name, i, err)))
        return rc;
    for (size_t k = 0; k < i; k++)
      if ((rc = registry_check_unique(t, "output", NULL, t->outputs[k].name, k,
                                      o->name, i, err)))
        return rc;
  }
  return DM_OK;
}

/* Every field before any is used: a plugin's table is whatever its author
 * wrote, and a NULL where a count promises entries would crash later. */
static int registry_validate(const dm_component_type *t, dm_error *err) {
  if (!t->residual)
    return dm_error_set(err, DM_EINPUT, "type '%s' has no residual function",
                        t->name);
  int rc;
  if ((rc = registry_check_table(t, "ports", t->n_ports, t->ports, err)) ||
      (rc = registry_check_table(t, "params", t->n_params, t->params, err)) ||
      (rc = registry_check_table(t, "vars", t->n_vars, t->vars, err)) ||
      (rc = registry_check_table(t, "outputs", t->n_outputs, t->outputs, err)))
    return rc;
  if (t->n_roots < 0 || t->n_roots > REGISTRY_MAX_ENTRIES)
    return dm_error_set(err, DM_EINPUT,
                        "type '%s': n_roots is %d, it must be in [0, %d]",
                        t->name, t->n_roots, REGISTRY_MAX_ENTRIES);
  if (t->n_roots > 0 && !t->roots)
    return dm_error_set(err, DM_EINPUT,
                        "type '%s' declares %d roots but no root function",
                        t->name, t->n_roots);
  if (t->instance_size > REGISTRY_MAX_INSTANCE)
    return dm_error_set(err, DM_EINPUT,
                        "type '%s': instance_size is %zu bytes, at most %u "
                        "are allowed",
                        t->name, t->instance_size, REGISTRY_MAX_INSTANCE);
  if ((rc = registry_check_ports(t, err)) ||
      (rc = registry_check_params(t, err)) ||
      (rc = registry_check_vars_outputs(t, err)))
    return rc;
  if (t->n_outputs > 0 && !t->output)
    return dm_error_set(err, DM_EINPUT,
                        "type '%s' declares outputs but no output function",
                        t->name);
  return DM_OK;
}

/* The name and the ABI version, the only fields read before the version
 * says how long the table is. */
static int registry_check_head(const dm_component_type *t, dm_error *err) {
  if (!t)
    return dm_error_set(err, DM_EINPUT, "a component type is NULL");
  const char *why = registry_name_problem(t->name);
  if (why && (!t->name || !*t->name))
    return dm_error_set(err, DM_EINPUT, "a component type %s", why);
  if (why) {
    char q[64];
    registry_quote(q, sizeof q, t->name);
    return dm_error_set(err, DM_EINPUT, "component type %s %s", q, why);
  }
  char what[160];
  snprintf(what, sizeof what, "type '%s'", t->name);
  return dm_registry_abi_check(t->abi_version, what, "rebuild it", err);
}

int dm_registry_add(dm_registry *reg, const dm_component_type *type,
                    dm_error *err) {
  int rc = registry_check_head(type, err);
  if (rc)
    return rc;
  /* An older minor's table is shorter: the engine reads a copy of it
   * whose appended fields are zero (absent). */
  const dm_component_type *use = type;
  size_t bytes = registry_table_size[DM_ABI_MINOR_OF(type->abi_version)];
  if (bytes < sizeof *type) {
    dm_component_type *copy = calloc(1, sizeof *copy);
    if (!copy)
      return dm_error_set(err, DM_ENOMEM, "out of memory");
    memcpy(copy, type, bytes);
    use = copy;
  }
  rc = registry_validate(use, err);
  if (!rc && dm_registry_find(reg, use->name))
    rc = dm_error_set(err, DM_EINPUT, "component type '%s' is defined twice",
                      use->name);
  if (!rc && reg->n == reg->cap) {
    size_t cap = reg->cap ? 2 * reg->cap : 32;
    const dm_component_type **t = realloc(reg->types, cap * sizeof *t);
    if (t)
      reg->types = t;
    const dm_component_type **g = t ? realloc(reg->given, cap * sizeof *g) : 0;
    if (g)
      reg->given = g;
    if (!t || !g)
      rc = dm_error_set(err, DM_ENOMEM, "out of memory");
    else
      reg->cap = cap;
  }
  if (rc) {
    if (use != type)
      free((void *)use);
    return rc;
  }
  reg->types[reg->n] = use;
  reg->given[reg->n++] = type;
  return DM_OK;
}

int dm_registry_add_all(dm_registry *reg, const dm_component_type *const *types,
                        dm_error *err) {
  for (; *types; types++) {
    int rc = dm_registry_add(reg, *types, err);
    if (rc)
      return rc;
  }
  return DM_OK;
}

const dm_component_type *dm_registry_find(const dm_registry *reg,
                                          const char *name) {
  for (size_t i = 0; i < reg->n; i++)
    if (strcmp(reg->types[i]->name, name) == 0)
      return reg->types[i];
  return NULL;
}

size_t dm_registry_count(const dm_registry *reg) { return reg->n; }

void dm_registry_remove(dm_registry *reg, const dm_component_type *type) {
  for (size_t i = 0; i < reg->n; i++)
    if (reg->types[i] == type || reg->given[i] == type) {
      registry_drop(reg, i);
      memmove(&reg->types[i], &reg->types[i + 1],
              (reg->n - i - 1) * sizeof *reg->types);
      memmove(&reg->given[i], &reg->given[i + 1],
              (reg->n - i - 1) * sizeof *reg->given);
      reg->n--;
      return;
    }
}

void dm_registry_truncate(dm_registry *reg, size_t n) {
  for (size_t i = n; i < reg->n; i++)
    registry_drop(reg, i);
  if (n < reg->n)
    reg->n = n;
}

const dm_component_type *dm_registry_at(const dm_registry *reg, size_t i) {
  return i < reg->n ? reg->types[i] : NULL;
}

size_t dm_edit_distance(const char *a, const char *b) {
  size_t la = strlen(a), lb = strlen(b);
  if (la > 64 || lb > 64)
    return (size_t)-1;
  size_t row[65];
  for (size_t j = 0; j <= lb; j++)
    row[j] = j;
  for (size_t i = 1; i <= la; i++) {
    size_t diag = row[0];
    row[0] = i;
    for (size_t j = 1; j <= lb; j++) {
      size_t up = row[j];
      size_t best = diag + (a[i - 1] != b[j - 1]);
      if (up + 1 < best)
        best = up + 1;
      if (row[j - 1] + 1 < best)
        best = row[j - 1] + 1;
      row[j] = best;
      diag = up;
    }
  }
  return row[lb];
}

const char *dm_registry_suggest(const dm_registry *reg, const char *name) {
  const char *best = NULL;
  size_t best_d = 3; /* suggest only close names */
  for (size_t i = 0; i < reg->n; i++) {
    size_t d = dm_edit_distance(name, reg->types[i]->name);
    if (d < best_d) {
      best_d = d;
      best = reg->types[i]->name;
    }
  }
  return best;
}

#include "dm_registry.h"

#include <dlfcn.h>
#include <stdlib.h>
#include <string.h>

#include "dm_domain.h"
#include "dm_units.h"

struct dm_registry {
  const dm_component_type **types;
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

void dm_registry_free(dm_registry *reg) {
  if (!reg)
    return;
  for (size_t i = 0; i < reg->n_handles; i++)
    dlclose(reg->handles[i]);
  free(reg->handles);
  free(reg->types);
  free(reg);
}

int dm_registry_keep_handle(dm_registry *reg, void *handle, dm_error *err) {
  void **h = realloc(reg->handles, (reg->n_handles + 1) * sizeof *h);
  if (!h)
    return dm_error_set(err, DM_ENOMEM, "out of memory");
  reg->handles = h;
  reg->handles[reg->n_handles++] = handle;
  return DM_OK;
}

static int registry_check_unit(const dm_component_type *t, const char *what,
                               const char *name, const char *unit,
                               dm_error *err) {
  if (!unit)
    return dm_error_set(err, DM_EINPUT, "type '%s': %s '%s' has no unit",
                        t->name, what, name ? name : "?");
  if (dm_units_valid(unit, err) != DM_OK)
    return dm_error_prefix(err, "type '%s': %s '%s': ", t->name, what, name);
  return DM_OK;
}

static int registry_validate(const dm_component_type *t, dm_error *err) {
  if (!t->name || !*t->name)
    return dm_error_set(err, DM_EINPUT, "component type without a name");
  if (t->abi_version != DM_ABI_VERSION)
    return dm_error_set(err, DM_EINPUT,
                        "type '%s' was built for component ABI %d, this "
                        "damperlab has ABI %d; rebuild it",
                        t->name, t->abi_version, DM_ABI_VERSION);
  if (!t->residual)
    return dm_error_set(err, DM_EINPUT, "type '%s' has no residual function",
                        t->name);
  if (t->n_roots > 0 && !t->roots)
    return dm_error_set(err, DM_EINPUT,
                        "type '%s' declares %d roots but no root function",
                        t->name, t->n_roots);
  for (size_t i = 0; i < t->n_ports; i++)
    if (!t->ports[i].name || !dm_domain_valid((int)t->ports[i].domain))
      return dm_error_set(err, DM_EINPUT, "type '%s': port %zu is invalid",
                          t->name, i);
  for (size_t i = 0; i < t->n_params; i++) {
    const dm_param_def *p = &t->params[i];
    if (!p->name)
      return dm_error_set(err, DM_EINPUT,
                          "type '%s': parameter %zu has no name", t->name, i);
    if (p->kind == DM_PARAM_TEXT)
      continue;
    int rc = registry_check_unit(t, "parameter", p->name, p->unit, err);
    if (rc)
      return rc;
    if (!(p->min <= p->max))
      return dm_error_set(err, DM_EINPUT,
                          "type '%s': parameter '%s' has min > max", t->name,
                          p->name);
    int req = (p->flags & DM_PARAM_REQUIRED) != 0;
    int open = (p->flags & DM_PARAM_MIN_OPEN) != 0;
    if (!req && p->kind == DM_PARAM_REAL &&
        (p->def > p->max || p->def < p->min || (open && p->def <= p->min)))
      return dm_error_set(err, DM_EINPUT,
                          "type '%s': default of parameter '%s' is outside "
                          "its range",
                          t->name, p->name);
  }
  for (size_t i = 0; i < t->n_vars; i++) {
    int rc = registry_check_unit(t, "variable", t->vars[i].name,
                                 t->vars[i].unit, err);
    if (rc)
      return rc;
    if (!(t->vars[i].nominal > 0))
      return dm_error_set(err, DM_EINPUT,
                          "type '%s': variable '%s' needs a positive nominal",
                          t->name, t->vars[i].name);
  }
  for (size_t i = 0; i < t->n_outputs; i++) {
    int rc = registry_check_unit(t, "output", t->outputs[i].name,
                                 t->outputs[i].unit, err);
    if (rc)
      return rc;
  }
  /* Output paths resolve COMP.NAME: a name may not mean two things. */
  for (size_t i = 0; i < t->n_ports; i++) {
    for (size_t k = 0; k < t->n_outputs; k++)
      if (strcmp(t->outputs[k].name, t->ports[i].name) == 0)
        return dm_error_set(err, DM_EINPUT,
                            "type '%s': output '%s' has the name of a port",
                            t->name, t->ports[i].name);
    for (size_t k = 0; k < t->n_vars; k++)
      if (strcmp(t->vars[k].name, t->ports[i].name) == 0)
        return dm_error_set(err, DM_EINPUT,
                            "type '%s': variable '%s' has the name of a port",
                            t->name, t->ports[i].name);
  }
  if (t->n_outputs > 0 && !t->output)
    return dm_error_set(err, DM_EINPUT,
                        "type '%s' declares outputs but no output function",
                        t->name);
  return DM_OK;
}

int dm_registry_add(dm_registry *reg, const dm_component_type *type,
                    dm_error *err) {
  int rc = registry_validate(type, err);
  if (rc)
    return rc;
  if (dm_registry_find(reg, type->name))
    return dm_error_set(err, DM_EINPUT, "component type '%s' is defined twice",
                        type->name);
  if (reg->n == reg->cap) {
    size_t cap = reg->cap ? 2 * reg->cap : 32;
    const dm_component_type **t = realloc(reg->types, cap * sizeof *t);
    if (!t)
      return dm_error_set(err, DM_ENOMEM, "out of memory");
    reg->types = t;
    reg->cap = cap;
  }
  reg->types[reg->n++] = type;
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
    if (reg->types[i] == type) {
      memmove(&reg->types[i], &reg->types[i + 1],
              (reg->n - i - 1) * sizeof *reg->types);
      reg->n--;
      return;
    }
}

void dm_registry_truncate(dm_registry *reg, size_t n) {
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

#include "fmu_desc.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dm_yaml.h"

static const char *const desc_causalities[] = {"input", "output", "parameter"};
static const char *const desc_types[] = {"Real", "Integer"};

const char *fmu_causality_name(fmu_causality c) {
  return (unsigned)c < 3 ? desc_causalities[c] : "?";
}

const char *fmu_type_name(fmu_type t) {
  return (unsigned)t < 2 ? desc_types[t] : "?";
}

static char *desc_strdup(const char *s) {
  size_t n = strlen(s) + 1;
  char *d = malloc(n);
  if (d)
    memcpy(d, s, n);
  return d;
}

static int desc_scalar(const dm_ynode *map, const char *key, const char **out,
                       dm_error *err) {
  const dm_ynode *v = dm_yaml_get(map, key);
  if (!v)
    return dm_yaml_error(err, map, "missing key '%s'", key);
  char what[64];
  snprintf(what, sizeof what, "key '%s'", key);
  int rc = dm_yaml_expect(v, DM_Y_SCALAR, what, err);
  if (!rc)
    *out = v->str;
  return rc;
}

static int desc_pick(const dm_ynode *map, const char *key,
                     const char *const *names, int n, int *out, dm_error *err) {
  const char *s;
  int rc = desc_scalar(map, key, &s, err);
  if (rc)
    return rc;
  for (int i = 0; i < n; i++)
    if (strcmp(s, names[i]) == 0) {
      *out = i;
      return DM_OK;
    }
  return dm_yaml_error(err, dm_yaml_get(map, key), "unknown %s '%s'", key, s);
}

static int desc_number(const dm_ynode *map, const char *key, double *out,
                       dm_error *err) {
  const char *s;
  int rc = desc_scalar(map, key, &s, err);
  if (rc)
    return rc;
  char *end;
  *out = strtod(s, &end);
  if (end == s || *end)
    return dm_yaml_error(err, dm_yaml_get(map, key), "'%s' is not a number", s);
  return DM_OK;
}

static int desc_var(const dm_ynode *n, fmu_var *v, dm_error *err) {
  int rc = dm_yaml_expect(n, DM_Y_MAP, "a variable", err);
  int c = 0, t = 0;
  double vr = 0;
  const char *path = NULL;
  if (!rc)
    rc = desc_pick(n, "causality", desc_causalities, 3, &c, err);
  if (!rc)
    rc = desc_pick(n, "type", desc_types, 2, &t, err);
  if (!rc)
    rc = desc_number(n, "vr", &vr, err);
  if (!rc && !(vr >= 0 && vr <= 4294967295.0 && vr == (unsigned)vr))
    rc = dm_yaml_error(err, n, "bad value reference %g", vr);
  if (!rc)
    rc = desc_scalar(n, "path", &path, err);
  v->start = 0;
  if (!rc && c != FMU_OUTPUT)
    rc = desc_number(n, "start", &v->start, err);
  if (rc)
    return rc;
  v->causality = (fmu_causality)c;
  v->type = (fmu_type)t;
  v->vr = (unsigned)vr;
  if (!(v->path = desc_strdup(path)))
    return dm_error_set(err, DM_ENOMEM, "out of memory");
  return DM_OK;
}

int fmu_desc_read(const char *path, fmu_desc *d, dm_error *err) {
  memset(d, 0, sizeof *d);
  dm_ydoc *doc;
  int rc = dm_yaml_load_file(path, &doc, err);
  if (rc)
    return rc;
  const dm_ynode *r = dm_yaml_root(doc);
  const char *s;
  double format = 0;
  rc = dm_yaml_expect(r, DM_Y_MAP, "the FMU descriptor", err);
  if (!rc)
    rc = desc_number(r, "format", &format, err);
  if (!rc && format != FMU_DESC_FORMAT)
    rc = dm_yaml_error(err, dm_yaml_get(r, "format"),
                       "descriptor format %g; this binary reads format %d "
                       "(export the FMU again with this damper)",
                       format, FMU_DESC_FORMAT);
  if (!rc && !(rc = desc_scalar(r, "guid", &s, err)) &&
      !(d->guid = desc_strdup(s)))
    rc = dm_error_set(err, DM_ENOMEM, "out of memory");
  if (!rc && !(rc = desc_scalar(r, "model", &s, err)) &&
      !(d->model = desc_strdup(s)))
    rc = dm_error_set(err, DM_ENOMEM, "out of memory");
  if (!rc)
    rc = desc_number(r, "rtol", &d->rtol, err);
  if (!rc)
    rc = desc_number(r, "atol", &d->atol, err);
  const dm_ynode *sets = rc ? NULL : dm_yaml_get(r, "sets");
  if (sets && !(rc = dm_yaml_expect(sets, DM_Y_SEQ, "key 'sets'", err)) &&
      sets->n && !(d->sets = calloc(sets->n, sizeof *d->sets)))
    rc = dm_error_set(err, DM_ENOMEM, "out of memory");
  for (size_t i = 0; !rc && sets && i < sets->n; i++) {
    if ((rc =
             dm_yaml_expect(sets->items[i], DM_Y_SCALAR, "a --set value", err)))
      break;
    if (!(d->sets[i] = desc_strdup(sets->items[i]->str)))
      rc = dm_error_set(err, DM_ENOMEM, "out of memory");
    else
      d->n_sets = i + 1;
  }
  const dm_ynode *vars = rc ? NULL : dm_yaml_get(r, "variables");
  if (!rc && !vars)
    rc = dm_yaml_error(err, r, "missing key 'variables'");
  if (!rc && !(rc = dm_yaml_expect(vars, DM_Y_SEQ, "key 'variables'", err)) &&
      vars->n && !(d->vars = calloc(vars->n, sizeof *d->vars)))
    rc = dm_error_set(err, DM_ENOMEM, "out of memory");
  for (size_t i = 0; !rc && vars && i < vars->n; i++) {
    if (!(rc = desc_var(vars->items[i], &d->vars[i], err)))
      d->n_vars = i + 1;
  }
  dm_yaml_free(doc);
  return rc;
}

void fmu_desc_free(fmu_desc *d) {
  if (!d)
    return;
  free(d->guid);
  free(d->model);
  for (size_t i = 0; i < d->n_sets; i++)
    free(d->sets[i]);
  free(d->sets);
  for (size_t i = 0; i < d->n_vars; i++)
    free(d->vars[i].path);
  free(d->vars);
  memset(d, 0, sizeof *d);
}

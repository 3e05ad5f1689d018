#include "dm_experiment.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dm_probe.h"
#include "dm_units.h"

/* "comp.param" -> the component and the parameter's definition. */
static int exp_param_at(const dm_model *m, const dm_ynode *at, const char *key,
                        const char *what, const dm_param_def **def,
                        double *value, dm_error *err) {
  const char *dot = strrchr(key, '.');
  char comp[DM_MODEL_MAX_NAME + 1];
  if (!dot || dot == key || !dot[1] || (size_t)(dot - key) > DM_MODEL_MAX_NAME)
    return dm_yaml_error(err, at, "%s '%s': expected COMPONENT.PARAMETER", what,
                         key);
  memcpy(comp, key, (size_t)(dot - key));
  comp[dot - key] = '\0';
  long ci = dm_model_find_comp(m, comp);
  if (ci < 0)
    return dm_yaml_error(err, at, "%s '%s': no component '%s'", what, key,
                         comp);
  const dm_component_type *t = m->comps[ci].type;
  long pi = dm_type_find_param(t, dot + 1);
  if (pi < 0)
    return dm_yaml_error(err, at,
                         "%s '%s': type '%s' has no parameter '%s' "
                         "(see 'damper list %s')",
                         what, key, t->name, dot + 1, t->name);
  *def = &t->params[pi];
  if (value)
    *value = m->comps[ci].p[pi];
  return DM_OK;
}

static int exp_param(const dm_model *m, const dm_ynode *at, const char *key,
                     const char *what, const dm_param_def **def,
                     dm_error *err) {
  return exp_param_at(m, at, key, what, def, NULL, err);
}

/* {column: x, interp: smooth | spline | linear, noise: 2 um} */
static int exp_parse_drive_opts(const dm_ynode *k, const dm_ynode *v,
                                dm_exp_drive *d, const dm_ynode **col,
                                dm_error *err) {
  static const char *const keys[] = {"column", "interp", "noise", NULL};
  int rc = dm_yaml_check_keys(v, keys, "a drive", err);
  if (rc)
    return rc;
  *col = dm_yaml_get(v, "column");
  if (!*col)
    return dm_yaml_error(err, v, "drive '%s' needs 'column'", k->str);
  const dm_ynode *in = dm_yaml_get(v, "interp");
  if (in) {
    static const char *const names[] = {"smooth", "spline", "linear"};
    int found = -1;
    for (int i = 0; i < 3; i++)
      if (in->kind == DM_Y_SCALAR && strcmp(in->str, names[i]) == 0)
        found = i;
    if (found < 0)
      return dm_yaml_error(err, in,
                           "'interp' must be smooth, spline or linear");
    d->interp = (dm_exp_interp)found;
  }
  const dm_ynode *nn = dm_yaml_get(v, "noise");
  if (nn) {
    if (d->interp != DM_EXP_SMOOTH)
      return dm_yaml_error(err, nn, "'noise' needs 'interp: smooth'");
    if (nn->kind != DM_Y_SCALAR)
      return dm_yaml_error(err, nn, "'noise' must be a number with a unit");
    if (dm_units_convert_diff(nn->str, d->unit, &d->noise, err) != DM_OK)
      return dm_error_prefix(err, "%s:%d:%d: drive '%s': noise: ", nn->file,
                             nn->line, nn->col, k->str);
    if (!(d->noise >= 0))
      return dm_yaml_error(err, nn, "'noise' must not be negative");
  }
  return DM_OK;
}

static int exp_parse_drive(const dm_model *m, const dm_ynode *map,
                           dm_experiment *e, dm_error *err) {
  int rc = dm_yaml_expect(map, DM_Y_MAP, "key 'drive'", err);
  if (rc)
    return rc;
  if (!map->n)
    return dm_yaml_error(err, map, "'drive' lists no input");
  e->drive = calloc(map->n, sizeof *e->drive);
  if (!e->drive)
    return dm_error_set(err, DM_ENOMEM, "out of memory");
  for (size_t i = 0; i < map->n; i++) {
    const dm_ynode *k = map->keys[i], *v = map->items[i];
    const dm_param_def *def;
    if ((rc = exp_param(m, k, k->str, "drive", &def, err)))
      return rc;
    if (def->kind != DM_PARAM_SIGNAL)
      return dm_yaml_error(err, k,
                           "drive '%s': not a signal parameter (an input "
                           "can drive only a parameter that is a function "
                           "of time)",
                           k->str);
    dm_exp_drive *d = &e->drive[e->n_drive++];
    d->unit = def->unit;
    d->where = k;
    d->noise = -1.0;
    d->interp = DM_EXP_SMOOTH;
    const dm_ynode *col = v;
    if (v->kind == DM_Y_MAP && (rc = exp_parse_drive_opts(k, v, d, &col, err)))
      return rc;
    if ((rc = dm_yaml_expect(col, DM_Y_SCALAR, "a drive's column", err)))
      return rc;
    d->param = strdup(k->str);
    d->column = strdup(col->str);
    if (!d->param || !d->column)
      return dm_error_set(err, DM_ENOMEM, "out of memory");
    if (strcmp(def->unit, "m^3/s") == 0 && e->kind != DM_EXP_DYNO)
      e->kind = DM_EXP_BENCH;
    else if (strcmp(def->unit, "m") == 0)
      e->kind = DM_EXP_DYNO;
  }
  return DM_OK;
}

static int exp_parse_compare(const dm_netlist *net, const dm_ynode *map,
                             dm_experiment *e, dm_error *err) {
  int rc = dm_yaml_expect(map, DM_Y_MAP, "key 'compare'", err);
  if (rc)
    return rc;
  if (!map->n)
    return dm_yaml_error(err, map, "'compare' lists no output");
  e->compare = calloc(map->n, sizeof *e->compare);
  if (!e->compare)
    return dm_error_set(err, DM_ENOMEM, "out of memory");
  for (size_t i = 0; i < map->n; i++) {
    const dm_ynode *k = map->keys[i], *v = map->items[i];
    dm_probe pr;
    if ((rc = dm_probe_resolve(net, k->str, k, &pr, err)))
      return rc;
    dm_exp_compare *c = &e->compare[e->n_compare++];
    c->offset = 1;
    c->unit = pr.unit;
    c->where = k;
    const dm_ynode *col = v;
    if (v->kind == DM_Y_MAP) {
      static const char *const keys[] = {"column", "offset", "offset_max",
                                         NULL};
      if ((rc = dm_yaml_check_keys(v, keys, "a compared output", err)))
        return rc;
      col = dm_yaml_get(v, "column");
      if (!col)
        return dm_yaml_error(err, v, "compare '%s' needs 'column'", k->str);
      const dm_ynode *off = dm_yaml_get(v, "offset");
      if (off) {
        if (off->kind != DM_Y_SCALAR ||
            (strcmp(off->str, "true") && strcmp(off->str, "false")))
          return dm_yaml_error(err, off, "'offset' must be true or false");
        c->offset = strcmp(off->str, "true") == 0;
      }
      const dm_ynode *om = dm_yaml_get(v, "offset_max");
      if (om) {
        char what[300];
        snprintf(what, sizeof what, "'offset_max' of compare '%s'", k->str);
        if ((rc = dm_yaml_quantity(om, pr.unit, what, &c->offset_max, err)))
          return rc;
        if (!(c->offset_max > 0) || !isfinite(c->offset_max))
          return dm_yaml_error(err, om, "'offset_max' must be positive");
        if (!c->offset)
          return dm_yaml_error(err, om,
                               "'offset_max' with 'offset: false': no offset "
                               "is fitted");
      }
    }
    if ((rc = dm_yaml_expect(col, DM_Y_SCALAR, "a compared column", err)))
      return rc;
    c->output = strdup(k->str);
    c->column = strdup(col->str);
    if (!c->output || !c->column)
      return dm_error_set(err, DM_ENOMEM, "out of memory");
  }
  return DM_OK;
}

static int exp_value(const dm_ynode *map, const char *key, const char *unit,
                     const char *name, double *out, dm_error *err) {
  const dm_ynode *v = dm_yaml_get(map, key);
  if (!v)
    return dm_yaml_error(err, map, "fit '%s' needs '%s'", name, key);
  char what[300];
  snprintf(what, sizeof what, "'%s' of fit '%s'", key, name);
  return dm_yaml_quantity(v, unit, what, out, err);
}

static int exp_parse_one_free(const dm_model *m, const dm_ynode *k,
                              const dm_ynode *v, dm_fit_param *f,
                              dm_error *err) {
  static const char *const keys[] = {"initial", "min",    "max", "targets",
                                     "file",    "within", NULL};
  int rc;
  if ((rc = dm_yaml_expect(v, DM_Y_MAP, "a fit parameter", err)) ||
      (rc = dm_yaml_check_keys(v, keys, "a fit parameter", err)))
    return rc;
  f->name = strdup(k->str);
  f->where = k;
  if (!f->name)
    return dm_error_set(err, DM_ENOMEM, "out of memory");
  const dm_ynode *tg = dm_yaml_get(v, "targets");
  const dm_ynode *one[1] = {k};
  const dm_ynode *const *items = one;
  size_t n = 1;
  if (tg) {
    if ((rc = dm_yaml_expect(tg, DM_Y_SEQ, "key 'targets'", err)))
      return rc;
    if (!tg->n || tg->n > DM_EXP_MAX_TARGETS)
      return dm_yaml_error(err, tg, "'targets' must list 1 to %d parameters",
                           DM_EXP_MAX_TARGETS);
    items = (const dm_ynode *const *)tg->items;
    n = tg->n;
  }
  const dm_param_def *first = NULL;
  double first_value = 0.0;
  for (size_t i = 0; i < n; i++) {
    const dm_param_def *def;
    if ((rc = dm_yaml_expect(items[i], DM_Y_SCALAR, "a fit target", err)) ||
        (rc = exp_param_at(m, items[i], items[i]->str, "fit", &def,
                           i ? NULL : &first_value, err)))
      return rc;
    if (def->kind != DM_PARAM_REAL)
      return dm_yaml_error(err, items[i],
                           "fit '%s': parameter is not a number and cannot "
                           "be fitted",
                           items[i]->str);
    if (first && strcmp(first->unit, def->unit))
      return dm_yaml_error(err, items[i],
                           "fit '%s': targets have different units ('%s' "
                           "and '%s')",
                           f->name, first->unit, def->unit);
    for (size_t j = 0; j < i; j++)
      if (strcmp(f->targets[j], items[i]->str) == 0)
        return dm_yaml_error(err, items[i], "fit '%s': target '%s' twice",
                             f->name, items[i]->str);
    if (!first)
      first = def;
    if (!(f->targets[i] = strdup(items[i]->str)))
      return dm_error_set(err, DM_ENOMEM, "out of memory");
    f->n_targets = i + 1;
  }
  f->unit = first->unit;
  /* `initial: model`: the start is the first target's value in the model
   * as loaded (its file and --set), e.g. a gas charge the user knows */
  const dm_ynode *iv = dm_yaml_get(v, "initial");
  if (iv && iv->kind == DM_Y_SCALAR && strcmp(iv->str, "model") == 0)
    f->initial = first_value;
  else if ((rc = exp_value(v, "initial", f->unit, f->name, &f->initial, err)))
    return rc;
  /* `within: W`: the value is known to +/- W around the model's (the first
   * target's as loaded, with --set: a gas charge as filled, known to its
   * gauge's error); min and max, where given too, only narrow that. Around
   * the model's value, not the start's, so that a candidate or a refit
   * starting elsewhere keeps the same range. */
  const dm_ynode *wv = dm_yaml_get(v, "within");
  double w = 0.0;
  if (wv) {
    char what[320];
    snprintf(what, sizeof what, "'within' of fit '%s'", f->name);
    if ((rc = dm_yaml_quantity(wv, f->unit, what, &w, err)))
      return rc;
    if (!(w > 0.0) || !isfinite(w))
      return dm_yaml_error(err, wv, "fit '%s': 'within' must be positive",
                           f->name);
  }
  if (wv && !dm_yaml_get(v, "min"))
    f->min = first_value - w;
  else if ((rc = exp_value(v, "min", f->unit, f->name, &f->min, err)))
    return rc;
  if (wv && !dm_yaml_get(v, "max"))
    f->max = first_value + w;
  else if ((rc = exp_value(v, "max", f->unit, f->name, &f->max, err)))
    return rc;
  if (wv) {
    f->min = fmax(f->min, first_value - w);
    f->max = fmin(f->max, first_value + w);
  }
  /* `file: F`: the value of the F-th data file only (1-based), e.g. the
   * temperature a file of a warm-up run starts at */
  const dm_ynode *fv = dm_yaml_get(v, "file");
  if (fv) {
    char *end = NULL;
    long n1 = fv->kind == DM_Y_SCALAR ? strtol(fv->str, &end, 10) : 0;
    if (!end || *end || n1 < 1 || n1 > 100000)
      return dm_yaml_error(err, fv,
                           "fit '%s': 'file' must be a data file's number "
                           "(1 for the first --data)",
                           f->name);
    f->file1 = (size_t)n1;
  }
  if (!(f->min < f->max))
    return dm_yaml_error(err, v, "fit '%s': min must be below max", f->name);
  if (!(f->initial >= f->min && f->initial <= f->max))
    return dm_yaml_error(err, v,
                         "fit '%s': initial %g is outside [min, max] = "
                         "[%g, %g] %s",
                         f->name, f->initial, f->min, f->max, f->unit);
  if (f->min < first->min || f->max > first->max ||
      ((first->flags & DM_PARAM_MIN_OPEN) && f->min <= first->min))
    return dm_yaml_error(err, v,
                         "fit '%s': bounds [%g, %g] %s leave the parameter's "
                         "valid range %s%g, %g]",
                         f->name, f->min, f->max, f->unit,
                         (first->flags & DM_PARAM_MIN_OPEN) ? "(" : "[",
                         first->min, first->max);
  return DM_OK;
}

static int exp_parse_free(const dm_model *m, const dm_ynode *map,
                          dm_experiment *e, dm_error *err) {
  int rc = dm_yaml_expect(map, DM_Y_MAP, "key 'fit'", err);
  if (rc)
    return rc;
  e->free = calloc(map->n ? map->n : 1, sizeof *e->free);
  if (!e->free)
    return dm_error_set(err, DM_ENOMEM, "out of memory");
  for (size_t i = 0; i < map->n; i++) {
    dm_fit_param *f = &e->free[e->n_free++];
    if ((rc = exp_parse_one_free(m, map->keys[i], map->items[i], f, err)))
      return rc;
    /* a target fitted twice only as the values of different files */
    for (size_t j = 0; j < i; j++)
      for (size_t a = 0; a < f->n_targets; a++)
        for (size_t b = 0; b < e->free[j].n_targets; b++)
          if (strcmp(f->targets[a], e->free[j].targets[b]) == 0 &&
              !(f->file1 && e->free[j].file1 && f->file1 != e->free[j].file1))
            return dm_yaml_error(err, f->where,
                                 "fit: '%s' is already fitted as '%s'",
                                 f->targets[a], e->free[j].name);
  }
  return DM_OK;
}

int dm_experiment_parse(const dm_model *m, const dm_netlist *net,
                        dm_experiment *e, dm_error *err) {
  memset(e, 0, sizeof *e);
  const dm_ynode *x = m->root ? dm_yaml_get(m->root, "experiment") : NULL;
  if (!x)
    return dm_error_set(err, DM_EINPUT,
                        "%s: the model has no 'experiment' section (which "
                        "data columns drive which inputs and are compared "
                        "with which outputs; see docs/yaml.md)",
                        m->file);
  static const char *const keys[] = {"time", "drive", "compare", "temperature",
                                     NULL};
  int rc;
  if ((rc = dm_yaml_expect(x, DM_Y_MAP, "key 'experiment'", err)) ||
      (rc = dm_yaml_check_keys(x, keys, "the experiment", err)))
    goto fail;
  const dm_ynode *t = dm_yaml_get(x, "time");
  if (t && (rc = dm_yaml_expect(t, DM_Y_SCALAR, "key 'time'", err)))
    goto fail;
  e->time_col = strdup(t ? t->str : "time");
  if (!e->time_col) {
    rc = dm_error_set(err, DM_ENOMEM, "out of memory");
    goto fail;
  }
  const dm_ynode *tc = dm_yaml_get(x, "temperature");
  if (tc) {
    if ((rc = dm_yaml_expect(tc, DM_Y_SCALAR, "key 'temperature'", err)))
      goto fail;
    if (!(e->temp_col = strdup(tc->str))) {
      rc = dm_error_set(err, DM_ENOMEM, "out of memory");
      goto fail;
    }
  }
  const dm_ynode *d = dm_yaml_get(x, "drive"), *c = dm_yaml_get(x, "compare");
  if (!d || !c) {
    rc = dm_yaml_error(err, x, "the experiment needs '%s'",
                       d ? "compare" : "drive");
    goto fail;
  }
  const dm_ynode *f = dm_yaml_get(m->root, "fit");
  if ((rc = exp_parse_drive(m, d, e, err)) ||
      (rc = exp_parse_compare(net, c, e, err)) ||
      (f && (rc = exp_parse_free(m, f, e, err))))
    goto fail;
  return DM_OK;
fail:
  dm_experiment_free(e);
  return rc;
}

void dm_experiment_free(dm_experiment *e) {
  for (size_t i = 0; i < e->n_drive; i++) {
    free(e->drive[i].param);
    free(e->drive[i].column);
  }
  for (size_t i = 0; i < e->n_compare; i++) {
    free(e->compare[i].output);
    free(e->compare[i].column);
  }
  for (size_t i = 0; i < e->n_free; i++) {
    free(e->free[i].name);
    for (size_t j = 0; j < e->free[i].n_targets; j++)
      free(e->free[i].targets[j]);
  }
  free(e->drive);
  free(e->compare);
  free(e->free);
  free(e->time_col);
  free(e->temp_col);
  memset(e, 0, sizeof *e);
}

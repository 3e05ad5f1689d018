#include "fmu_export.h"

#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>
#include <yaml.h>
#include <zip.h>

#include "cli.h"
#include "dm_builtin.h"
#include "dm_file.h"
#include "dm_model.h"
#include "dm_sim.h"
#include "dm_units.h"
#include "fmu_desc.h"

/* The Debian 12 packages the FMU binary links against (readelf -d: the
 * NEEDED entries of damperlab_fmu.so), for documentation/index.html. */
#define EX_TARGET_PACKAGES                                                     \
  "libsundials-ida6 libsundials-sunlinsol3 "                                   \
  "libsundials-sunmatrix4 libklu1 libbtf1 libyaml-0-2"

typedef struct ex_var {
  fmu_causality causality;
  fmu_type type;
  const char *path, *unit, *doc;
  const char *option; /* "--input" etc., NULL when from the model */
  double start, min, max;
  unsigned vr;
} ex_var;

typedef struct ex_file {
  char *src, *real, *name; /* name: in resources/, e.g. "csv/drive.csv" */
} ex_file;

typedef struct ex_ctx {
  const fmu_export_opts *o;
  dm_registry *reg;
  dm_model *m;
  dm_sim *s;
  ex_var *vars;
  size_t n_vars;
  ex_file *files;
  size_t n_files;
  char *model_text, *desc_text, *xml, *html;
  size_t model_len, desc_len, xml_len, html_len;
  char id[160], guid[40];
} ex_ctx;

static int ex_oom(dm_error *err) {
  return dm_error_set(err, DM_ENOMEM, "out of memory");
}

static char *ex_strdup(const char *s) {
  size_t n = strlen(s) + 1;
  char *d = malloc(n);
  if (d)
    memcpy(d, s, n);
  return d;
}

/* Decimal text that reads back as v, short where it can be (1e-05, not
 * 1.0000000000000001e-05; 10, not 1e+01). */
static const char *ex_num(double v, char *b, size_t len) {
  for (int prec = 15; prec <= 17; prec++) {
    snprintf(b, len, "%.*g", prec, v);
    if (strtod(b, NULL) == v)
      break;
  }
  return b;
}

static int ex_ends_with(const char *s, const char *suffix) {
  size_t a = strlen(s), b = strlen(suffix);
  return a >= b && strcmp(s + a - b, suffix) == 0;
}

/* ---- variables ---- */

static ex_var *ex_push(ex_ctx *x, dm_error *err) {
  ex_var *v = realloc(x->vars, (x->n_vars + 1) * sizeof *v);
  if (!v) {
    ex_oom(err);
    return NULL;
  }
  x->vars = v;
  v += x->n_vars;
  memset(v, 0, sizeof *v);
  v->vr = (unsigned)x->n_vars++;
  v->min = -HUGE_VAL;
  v->max = HUGE_VAL;
  return v;
}

/* Component and parameter of "comp.param" (split at the last dot, as
 * dm_sim does), or -1. */
static long ex_slot(const dm_model *m, const char *path, long *k) {
  const char *dot = strrchr(path, '.');
  if (!dot)
    return -1;
  char comp[DM_MODEL_MAX_NAME * 2 + 2];
  size_t l = (size_t)(dot - path);
  if (l >= sizeof comp)
    return -1;
  memcpy(comp, path, l);
  comp[l] = '\0';
  long c = dm_model_find_comp(m, comp);
  if (c < 0)
    return -1;
  *k = dm_type_find_param(m->comps[c].type, dot + 1);
  return *k < 0 ? -1 : c;
}

/* Does the input `path` drive parameter k of component c? A declared
 * input drives every SIGNAL parameter that names it; "comp.param" its
 * own. */
static int ex_drives(const dm_model *m, const char *path, size_t c, size_t k) {
  const dm_model_comp *mc = &m->comps[c];
  if (mc->type->params[k].kind != DM_PARAM_SIGNAL)
    return 0;
  const dm_ynode *v = mc->pnode[k];
  if (v && v->kind == DM_Y_SCALAR && strcmp(v->str, path) == 0)
    return 1;
  long kk, cc = strchr(path, '.') ? ex_slot(m, path, &kk) : -1;
  return cc == (long)c && kk == (long)k;
}

static int ex_inputs(ex_ctx *x, dm_error *err) {
  const dm_model *m = x->m;
  const char *const *names = x->o->inputs;
  size_t n = x->o->n_inputs;
  const dm_ynode *decl = dm_yaml_get(m->root, "inputs");
  const char **model_names = NULL;
  if (!names) {
    n = decl && decl->kind == DM_Y_MAP ? decl->n : 0;
    if (n && !(model_names = calloc(n, sizeof *model_names)))
      return ex_oom(err);
    for (size_t i = 0; i < n; i++)
      model_names[i] = decl->keys[i]->str;
    names = model_names;
  }
  int rc = DM_OK;
  size_t first = x->n_vars;
  for (size_t i = 0; !rc && i < n; i++) {
    int h;
    if ((rc = dm_sim_input(x->s, names[i], &h, err))) {
      if (x->o->inputs)
        dm_error_prefix(err, "--input %s: ", names[i]);
      break;
    }
    ex_var *v = ex_push(x, err);
    if (!v) {
      rc = DM_ENOMEM;
      break;
    }
    v->causality = FMU_INPUT;
    v->type = FMU_REAL;
    v->path = names[i];
    v->option = x->o->inputs ? "--input" : NULL;
    v->unit = dm_sim_input_unit(x->s, h);
    /* its start: the model's own signal at t_start; two inputs of the
     * FMU may not drive one parameter */
    int found = 0;
    for (size_t c = 0; !rc && c < m->n_comps; c++)
      for (size_t k = 0; !rc && k < m->comps[c].type->n_params; k++) {
        if (!ex_drives(m, names[i], c, k))
          continue;
        if (!found++) {
          v->start = dm_signal_eval(m->comps[c].sig[k], m->opts.t0, NULL);
          v->doc = m->comps[c].type->params[k].doc;
        }
        for (size_t j = first; !rc && j + 1 < x->n_vars; j++)
          if (ex_drives(m, x->vars[j].path, c, k))
            rc = dm_error_set(
                err, DM_EINPUT, "%s%s: inputs '%s' and '%s' both drive %s.%s",
                x->o->inputs ? "--input " : "",
                x->o->inputs ? names[i] : m->file, x->vars[j].path, names[i],
                m->comps[c].name, m->comps[c].type->params[k].name);
      }
    if (!rc && !isfinite(v->start))
      rc = dm_error_set(err, DM_EINPUT,
                        "%s: input '%s' has no finite value at t = %g s",
                        m->file, names[i], m->opts.t0);
  }
  free(model_names);
  return rc;
}

static int ex_outputs(ex_ctx *x, dm_error *err) {
  const dm_model *m = x->m;
  size_t n = x->o->outputs ? x->o->n_outputs : m->n_outputs;
  if (!n)
    return dm_error_set(err, DM_EINPUT,
                        "%s: the model lists no 'outputs'; name the FMU's "
                        "outputs with --output PATH",
                        m->file);
  for (size_t i = 0; i < n; i++) {
    const char *path = x->o->outputs ? x->o->outputs[i] : m->outputs[i].path;
    int h, rc = dm_sim_output(x->s, path, &h, err);
    if (rc) {
      if (x->o->outputs)
        dm_error_prefix(err, "--output %s: ", path);
      return rc;
    }
    ex_var *v = ex_push(x, err);
    if (!v)
      return DM_ENOMEM;
    v->causality = FMU_OUTPUT;
    v->type = FMU_REAL;
    v->path = path;
    v->option = x->o->outputs ? "--output" : NULL;
    v->unit = dm_sim_output_unit(x->s, h);
  }
  return DM_OK;
}

static int ex_params(ex_ctx *x, dm_error *err) {
  for (size_t i = 0; i < x->o->n_params; i++) {
    const char *path = x->o->params[i];
    long k, c = ex_slot(x->m, path, &k);
    dm_param_kind kind =
        c < 0 ? DM_PARAM_REAL : x->m->comps[c].type->params[k].kind;
    if (kind == DM_PARAM_SIGNAL)
      return dm_error_set(err, DM_EINPUT,
                          "--parameter %s: '%s' is a function of time; make "
                          "it an input of the FMU with --input %s",
                          path, path, path);
    if (kind == DM_PARAM_TEXT)
      return dm_error_set(err, DM_EINPUT,
                          "--parameter %s: '%s' is text that shapes the "
                          "component's equations; fix it in the FMU with "
                          "--set %s=VALUE",
                          path, path, path);
    int h, rc = dm_sim_param(x->s, path, &h, err);
    if (rc)
      return dm_error_prefix(err, "--parameter %s: ", path);
    if (c < 0)
      return dm_error_set(err, DM_EINTERNAL, "--parameter %s: not found", path);
    const dm_param_def *pd = &x->m->comps[c].type->params[k];
    ex_var *v = ex_push(x, err);
    if (!v)
      return DM_ENOMEM;
    v->causality = FMU_PARAMETER;
    v->type = pd->flags & DM_PARAM_INTEGER ? FMU_INTEGER : FMU_REAL;
    v->path = path;
    v->option = "--parameter";
    v->unit = dm_sim_param_unit(x->s, h);
    v->doc = pd->doc;
    v->start = dm_sim_get(x->s, h);
    v->min = pd->min;
    v->max = pd->max;
    if (v->type == FMU_INTEGER) {
      v->min = fmax(v->min, (double)INT_MIN);
      v->max = fmin(v->max, (double)INT_MAX);
    }
  }
  return DM_OK;
}

static int ex_unique(ex_ctx *x, dm_error *err) {
  for (size_t i = 0; i < x->n_vars; i++)
    for (size_t j = 0; j < i; j++)
      if (strcmp(x->vars[i].path, x->vars[j].path) == 0) {
        const ex_var *a = &x->vars[j], *b = &x->vars[i];
        char who[512];
        if (b->option)
          snprintf(who, sizeof who, "%s %s", b->option, b->path);
        else
          snprintf(who, sizeof who, "%s: %s %s (the model's)", x->m->file,
                   fmu_causality_name(b->causality), b->path);
        if (a->causality == b->causality)
          return dm_error_set(err, DM_EUSAGE, "%s: given twice", who);
        return dm_error_set(err, DM_EUSAGE,
                            "%s: '%s' is already an %s of the FMU (names "
                            "are unique); name the %ss with %s",
                            who, b->path, fmu_causality_name(a->causality),
                            fmu_causality_name(b->causality),
                            b->causality == FMU_OUTPUT  ? "--output"
                            : b->causality == FMU_INPUT ? "--input"
                                                        : "--parameter");
      }
  return DM_OK;
}

/* ---- resources/model.yaml ---- */

typedef struct ex_emit {
  ex_ctx *x;
  yaml_emitter_t e;
  dm_error *err;
  int failed;
} ex_emit;

static int em_event(ex_emit *em, yaml_event_t *ev, int made) {
  if (em->failed)
    return 0;
  if (!made || !yaml_emitter_emit(&em->e, ev)) {
    em->failed = 1;
    dm_error_set(em->err, DM_EIO, "writing YAML: %s",
                 em->e.problem ? em->e.problem : "out of memory");
    return 0;
  }
  return 1;
}

static int em_scalar(ex_emit *em, const char *s, int plain) {
  yaml_event_t ev;
  int made = yaml_scalar_event_initialize(
      &ev, NULL, NULL, (yaml_char_t *)s, (int)strlen(s), 1, 1,
      plain ? YAML_PLAIN_SCALAR_STYLE : YAML_DOUBLE_QUOTED_SCALAR_STYLE);
  return em_event(em, &ev, made);
}

static int em_map(ex_emit *em, int start, int flow) {
  yaml_event_t ev;
  int made =
      start ? yaml_mapping_start_event_initialize(
                  &ev, NULL, NULL, 1,
                  flow ? YAML_FLOW_MAPPING_STYLE : YAML_BLOCK_MAPPING_STYLE)
            : yaml_mapping_end_event_initialize(&ev);
  return em_event(em, &ev, made);
}

static int em_seq(ex_emit *em, int start, int flow) {
  yaml_event_t ev;
  int made =
      start ? yaml_sequence_start_event_initialize(
                  &ev, NULL, NULL, 1,
                  flow ? YAML_FLOW_SEQUENCE_STYLE : YAML_BLOCK_SEQUENCE_STYLE)
            : yaml_sequence_end_event_initialize(&ev);
  return em_event(em, &ev, made);
}

static int em_begin(ex_emit *em, FILE *f) {
  if (!yaml_emitter_initialize(&em->e)) {
    em->failed = 1;
    return ex_oom(em->err), 0;
  }
  yaml_emitter_set_output_file(&em->e, f);
  yaml_emitter_set_unicode(&em->e, 1);
  yaml_emitter_set_width(&em->e, -1);
  yaml_event_t ev;
  if (!em_event(em, &ev,
                yaml_stream_start_event_initialize(&ev, YAML_UTF8_ENCODING)))
    return 0;
  return em_event(
      em, &ev, yaml_document_start_event_initialize(&ev, NULL, NULL, NULL, 1));
}

static int em_end(ex_emit *em) {
  yaml_event_t ev;
  if (em_event(em, &ev, yaml_document_end_event_initialize(&ev, 1)))
    em_event(em, &ev, yaml_stream_end_event_initialize(&ev));
  yaml_emitter_delete(&em->e);
  return !em->failed;
}

static int em_all_scalars(const dm_ynode *n) {
  for (size_t i = 0; i < n->n; i++)
    if (n->items[i]->kind != DM_Y_SCALAR)
      return 0;
  return 1;
}

static int em_is_csv(const dm_ynode *n) {
  const dm_ynode *t = dm_yaml_get(n, "type"), *f = dm_yaml_get(n, "file");
  return t && t->kind == DM_Y_SCALAR && strcmp(t->str, "csv") == 0 && f &&
         f->kind == DM_Y_SCALAR;
}

/* The resources name of the csv file a `file:` value names (relative to
 * the model's directory, as the csv input reads it); packed once. */
static const char *ex_csv(ex_ctx *x, const char *file, dm_error *err) {
  char src[4096];
  const char *dir = x->m->dir;
  if (file[0] == '/' || !dir || !*dir || strcmp(dir, ".") == 0)
    snprintf(src, sizeof src, "%s", file);
  else
    snprintf(src, sizeof src, "%s/%s", dir, file);
  char *real = realpath(src, NULL);
  if (!real) {
    dm_error_set(err, DM_EIO, "%s: %s", src, strerror(errno));
    return NULL;
  }
  for (size_t i = 0; i < x->n_files; i++)
    if (strcmp(x->files[i].real, real) == 0) {
      free(real);
      return x->files[i].name;
    }
  const char *base = strrchr(real, '/');
  base = base ? base + 1 : real;
  char name[4200];
  for (int k = 1;; k++) {
    if (k == 1)
      snprintf(name, sizeof name, "csv/%s", base);
    else
      snprintf(name, sizeof name, "csv/%d_%s", k, base);
    size_t i = 0;
    while (i < x->n_files && strcmp(x->files[i].name, name) != 0)
      i++;
    if (i == x->n_files)
      break;
  }
  ex_file *f = realloc(x->files, (x->n_files + 1) * sizeof *f);
  if (!f) {
    free(real);
    ex_oom(err);
    return NULL;
  }
  x->files = f;
  f += x->n_files;
  f->real = real;
  f->src = ex_strdup(src);
  f->name = ex_strdup(name);
  if (!f->src || !f->name) {
    free(f->src);
    free(f->name);
    free(real);
    ex_oom(err);
    return NULL;
  }
  x->n_files++;
  return f->name;
}

static int em_node(ex_emit *em, const dm_ynode *n, int top) {
  switch (n->kind) {
  case DM_Y_SCALAR:
    return em_scalar(em, n->str, n->plain);
  case DM_Y_SEQ:
    if (!em_seq(em, 1, em_all_scalars(n) && n->n <= 16))
      return 0;
    for (size_t i = 0; i < n->n; i++)
      if (!em_node(em, n->items[i], 0))
        return 0;
    return em_seq(em, 0, 0);
  case DM_Y_MAP: {
    int csv = em_is_csv(n);
    if (!em_map(em, 1, !top && em_all_scalars(n) && n->n <= 12))
      return 0;
    for (size_t i = 0; i < n->n; i++) {
      const char *key = n->keys[i]->str;
      /* read by fit and diagnose only */
      if (top && (strcmp(key, "experiment") == 0 || strcmp(key, "fit") == 0))
        continue;
      if (!em_scalar(em, key, 1))
        return 0;
      if (csv && strcmp(key, "file") == 0) {
        const char *name = ex_csv(em->x, n->items[i]->str, em->err);
        if (!name) {
          em->failed = 1;
          return 0;
        }
        if (!em_scalar(em, name, 0))
          return 0;
      } else if (!em_node(em, n->items[i], 0)) {
        return 0;
      }
    }
    return em_map(em, 0, 0);
  }
  }
  return 0;
}

static int ex_model_text(ex_ctx *x, dm_error *err) {
  FILE *f = open_memstream(&x->model_text, &x->model_len);
  if (!f)
    return ex_oom(err);
  const char *base = strrchr(x->m->file, '/');
  fprintf(f,
          "# %s, packed by damper fmu: `extends:` merged, YAML\n"
          "# anchors expanded, csv inputs in resources/csv/. The --set\n"
          "# values of the export are in %s.\n",
          base ? base + 1 : x->m->file, FMU_DESC_FILE);
  ex_emit em = {.x = x, .err = err};
  if (em_begin(&em, f))
    em_node(&em, x->m->root, 1);
  int ok = em_end(&em);
  if (fclose(f) && ok)
    return ex_oom(err);
  return ok ? DM_OK : (err->code ? err->code : DM_EIO);
}

/* ---- resources/damperlab.yaml ---- */

static int ex_desc_text(ex_ctx *x, const char *guid, dm_error *err) {
  free(x->desc_text);
  x->desc_text = NULL;
  FILE *f = open_memstream(&x->desc_text, &x->desc_len);
  if (!f)
    return ex_oom(err);
  fputs("# What the FMU's binary opens (written by damper fmu).\n", f);
  ex_emit em = {.x = x, .err = err};
  char num[64];
  if (em_begin(&em, f) && em_map(&em, 1, 0)) {
    snprintf(num, sizeof num, "%d", FMU_DESC_FORMAT);
    em_scalar(&em, "format", 1);
    em_scalar(&em, num, 1);
    em_scalar(&em, "guid", 1);
    em_scalar(&em, guid, 0);
    em_scalar(&em, "model", 1);
    em_scalar(&em, "model.yaml", 0);
    em_scalar(&em, "rtol", 1);
    em_scalar(&em, ex_num(x->m->opts.rtol, num, sizeof num), 1);
    em_scalar(&em, "atol", 1);
    em_scalar(&em, ex_num(x->m->opts.atol, num, sizeof num), 1);
    em_scalar(&em, "sets", 1);
    em_seq(&em, 1, 0);
    for (size_t i = 0; i < x->o->n_sets; i++)
      em_scalar(&em, x->o->sets[i], 0);
    em_seq(&em, 0, 0);
    em_scalar(&em, "variables", 1);
    em_seq(&em, 1, 0);
    for (size_t i = 0; i < x->n_vars; i++) {
      const ex_var *v = &x->vars[i];
      em_map(&em, 1, 1);
      em_scalar(&em, "causality", 1);
      em_scalar(&em, fmu_causality_name(v->causality), 1);
      em_scalar(&em, "type", 1);
      em_scalar(&em, fmu_type_name(v->type), 1);
      em_scalar(&em, "vr", 1);
      snprintf(num, sizeof num, "%u", v->vr);
      em_scalar(&em, num, 1);
      em_scalar(&em, "path", 1);
      em_scalar(&em, v->path, 0);
      if (v->causality != FMU_OUTPUT) {
        em_scalar(&em, "start", 1);
        em_scalar(&em, ex_num(v->start, num, sizeof num), 1);
      }
      em_map(&em, 0, 0);
    }
    em_seq(&em, 0, 0);
    em_map(&em, 0, 0);
  }
  int ok = em_end(&em);
  if (fclose(f) && ok)
    return ex_oom(err);
  return ok ? DM_OK : (err->code ? err->code : DM_EIO);
}

/* ---- modelDescription.xml ---- */

static void xml_attr(FILE *f, const char *name, const char *value) {
  fprintf(f, " %s=\"", name);
  cli_xml_escape(f, value);
  fputc('"', f);
}

static void xml_num(FILE *f, const char *name, double v) {
  char b[64];
  xml_attr(f, name, ex_num(v, b, sizeof b));
}

/* The exponents of an SI unit expression over kg, m, s, A, K, mol, cd and
 * rad (FMI's BaseUnit), for the unit strings the component tables use;
 * 0 if the expression has an atom this table does not know. */
static const char *const ex_base_names[8] = {"kg", "m",   "s",  "A",
                                             "K",  "mol", "cd", "rad"};
static int ex_base_unit(const char *unit, int e[8]) {
  static const struct {
    const char *atom;
    int e[8];
  } atoms[] = {{"kg", {1}},
               {"m", {0, 1}},
               {"s", {0, 0, 1}},
               {"A", {0, 0, 0, 1}},
               {"K", {0, 0, 0, 0, 1}},
               {"mol", {0, 0, 0, 0, 0, 1}},
               {"cd", {0, 0, 0, 0, 0, 0, 1}},
               {"rad", {0, 0, 0, 0, 0, 0, 0, 1}},
               {"N", {1, 1, -2}},
               {"Pa", {1, -1, -2}},
               {"J", {1, 2, -2}},
               {"W", {1, 2, -3}},
               {"Hz", {0, 0, -1}},
               {"1", {0}}};
  memset(e, 0, 8 * sizeof *e);
  const char *p = unit;
  int sign = 1;
  for (;;) {
    while (*p == ' ')
      p++;
    size_t l = 0;
    while (p[l] && p[l] != '*' && p[l] != '/' && p[l] != '^' && p[l] != ' ')
      l++;
    if (!l)
      return 0;
    size_t a = 0;
    while (a < sizeof atoms / sizeof *atoms &&
           !(strlen(atoms[a].atom) == l && strncmp(atoms[a].atom, p, l) == 0))
      a++;
    if (a == sizeof atoms / sizeof *atoms)
      return 0;
    p += l;
    long pw = 1;
    if (*p == '^') {
      char *end;
      pw = strtol(p + 1, &end, 10);
      if (end == p + 1 || labs(pw) > 100)
        return 0;
      p = end;
    }
    for (int i = 0; i < 8; i++)
      e[i] += sign * (int)pw * atoms[a].e[i];
    while (*p == ' ')
      p++;
    if (!*p)
      break;
    if (*p != '*' && *p != '/')
      return 0;
    sign = *p == '/' ? -1 : 1;
    p++;
  }
  /* checked against the engine's own units: the same dimension, factor 1 */
  char expr[256] = "";
  for (int i = 0; i < 8; i++)
    if (e[i] && i != 7) {
      size_t n = strlen(expr);
      snprintf(expr + n, sizeof expr - n, "%s%s^%d", n ? "*" : "",
               ex_base_names[i], e[i]);
    }
  if (e[3] || e[5] || e[6])
    return 1; /* A, mol, cd: not among the engine's dimensions */
  double scale, offset;
  dm_error err;
  if (dm_units_factor(unit, expr[0] ? expr : "1", &scale, &offset, &err) ||
      scale != 1.0 || offset != 0.0)
    return 0;
  return 1;
}

static void ex_display_units(FILE *f, const char *unit) {
  static const struct {
    const char *unit, *display;
    double factor, offset;
  } du[] = {{"Pa", "bar", 1e-5, 0},    {"m", "mm", 1e3, 0},
            {"m/s", "mm/s", 1e3, 0},   {"m^3/s", "l/min", 6e4, 0},
            {"K", "degC", 1, -273.15}, {"m^3", "cm3", 1e6, 0},
            {"N", "kN", 1e-3, 0}};
  for (size_t i = 0; i < sizeof du / sizeof *du; i++)
    if (strcmp(du[i].unit, unit) == 0) {
      fputs("      <DisplayUnit", f);
      xml_attr(f, "name", du[i].display);
      xml_num(f, "factor", du[i].factor);
      if (du[i].offset != 0)
        xml_num(f, "offset", du[i].offset);
      fputs("/>\n", f);
    }
}

static int ex_has_unit(const char *u) { return u && *u && strcmp(u, "1"); }

static int ex_xml(ex_ctx *x, const char *guid, dm_error *err) {
  free(x->xml);
  x->xml = NULL;
  FILE *f = open_memstream(&x->xml, &x->xml_len);
  if (!f)
    return ex_oom(err);
  const dm_model *m = x->m;
  const dm_ynode *desc = dm_yaml_get(m->root, "description");
  fputs("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<fmiModelDescription", f);
  xml_attr(f, "fmiVersion", "2.0");
  xml_attr(f, "modelName", m->name);
  xml_attr(f, "guid", guid);
  if (desc && desc->kind == DM_Y_SCALAR)
    xml_attr(f, "description", desc->str);
  if (x->o->tool)
    xml_attr(f, "generationTool", x->o->tool);
  xml_attr(f, "variableNamingConvention", "flat");
  xml_attr(f, "numberOfEventIndicators", "0");
  fputs(">\n  <CoSimulation", f);
  xml_attr(f, "modelIdentifier", x->id);
  xml_attr(f, "needsExecutionTool", "false");
  xml_attr(f, "canHandleVariableCommunicationStepSize", "true");
  xml_attr(f, "canInterpolateInputs", "true");
  xml_attr(f, "maxOutputDerivativeOrder", "0");
  xml_attr(f, "canRunAsynchronuously", "false");
  xml_attr(f, "canBeInstantiatedOnlyOncePerProcess", "false");
  xml_attr(f, "canNotUseMemoryManagementFunctions", "true");
  xml_attr(f, "canGetAndSetFMUstate", "false");
  xml_attr(f, "canSerializeFMUstate", "false");
  xml_attr(f, "providesDirectionalDerivative", "false");
  fputs("/>\n", f);
  /* the units, each once, in the order the variables use them */
  int any = 0;
  for (size_t i = 0; i < x->n_vars; i++) {
    const char *u = x->vars[i].unit;
    if (!ex_has_unit(u))
      continue;
    size_t j = 0;
    while (j < i && !(x->vars[j].unit && strcmp(x->vars[j].unit, u) == 0))
      j++;
    if (j < i)
      continue;
    if (!any++)
      fputs("  <UnitDefinitions>\n", f);
    fputs("    <Unit", f);
    xml_attr(f, "name", u);
    fputs(">\n", f);
    int e[8];
    if (ex_base_unit(u, e)) {
      fputs("      <BaseUnit", f);
      for (int k = 0; k < 8; k++)
        if (e[k])
          fprintf(f, " %s=\"%d\"", ex_base_names[k], e[k]);
      fputs("/>\n", f);
    }
    ex_display_units(f, u);
    fputs("    </Unit>\n", f);
  }
  if (any)
    fputs("  </UnitDefinitions>\n", f);
  fputs("  <LogCategories>\n", f);
  static const char *const cats[][2] = {
      {"logStatusWarning", "fmi2Warning returned (always logged)"},
      {"logStatusDiscard", "fmi2Discard returned (always logged)"},
      {"logStatusError", "fmi2Error returned, with the engine's message "
                         "(always logged)"},
      {"logStatusFatal", "fmi2Fatal returned (always logged)"},
      {"logEvents", "solver events inside communication steps (debug)"},
      {"logAll", "all debug messages"}};
  for (size_t i = 0; i < sizeof cats / sizeof *cats; i++) {
    fputs("    <Category", f);
    xml_attr(f, "name", cats[i][0]);
    xml_attr(f, "description", cats[i][1]);
    fputs("/>\n", f);
  }
  fputs("  </LogCategories>\n  <DefaultExperiment", f);
  xml_num(f, "startTime", m->opts.t0);
  xml_num(f, "stopTime", m->opts.t_end);
  xml_num(f, "tolerance", m->opts.rtol);
  xml_num(f, "stepSize", m->opts.dt_out);
  fputs("/>\n  <ModelVariables>\n", f);
  for (size_t i = 0; i < x->n_vars; i++) {
    const ex_var *v = &x->vars[i];
    char vr[32];
    snprintf(vr, sizeof vr, "%u", v->vr);
    fprintf(f, "    <!-- index %zu -->\n    <ScalarVariable", i + 1);
    xml_attr(f, "name", v->path);
    xml_attr(f, "valueReference", vr);
    char what[256];
    const char *d = v->doc;
    if (!d || !*d)
      d = dm_units_describe(v->unit ? v->unit : "1", what, sizeof what);
    xml_attr(f, "description", d);
    xml_attr(f, "causality", fmu_causality_name(v->causality));
    xml_attr(f, "variability",
             v->causality == FMU_PARAMETER ? "tunable" : "continuous");
    fprintf(f, ">\n      <%s", fmu_type_name(v->type));
    if (v->type == FMU_REAL && ex_has_unit(v->unit))
      xml_attr(f, "unit", v->unit);
    if (v->causality == FMU_PARAMETER) {
      if (isfinite(v->min))
        xml_num(f, "min", v->type == FMU_INTEGER ? ceil(v->min) : v->min);
      if (isfinite(v->max))
        xml_num(f, "max", v->type == FMU_INTEGER ? floor(v->max) : v->max);
    }
    if (v->causality != FMU_OUTPUT)
      xml_num(f, "start", v->start);
    fprintf(f, "/>\n    </ScalarVariable>\n");
  }
  fputs("  </ModelVariables>\n  <ModelStructure>\n", f);
  /* outputs (initial = calculated): also the unknowns of initialization */
  for (int list = 0; list < 2; list++) {
    int n = 0;
    for (size_t i = 0; i < x->n_vars; i++)
      if (x->vars[i].causality == FMU_OUTPUT) {
        if (!n++)
          fprintf(f, "    <%s>\n", list ? "InitialUnknowns" : "Outputs");
        fprintf(f, "      <Unknown index=\"%zu\"/>\n", i + 1);
      }
    if (n)
      fprintf(f, "    </%s>\n", list ? "InitialUnknowns" : "Outputs");
  }
  fputs("  </ModelStructure>\n</fmiModelDescription>\n", f);
  return fclose(f) ? ex_oom(err) : DM_OK;
}

/* ---- documentation/index.html ---- */

static void html_text(FILE *f, const char *s) {
  for (; *s; s++) {
    if (*s == '<')
      fputs("&lt;", f);
    else if (*s == '>')
      fputs("&gt;", f);
    else if (*s == '&')
      fputs("&amp;", f);
    else
      fputc(*s, f);
  }
}

static int ex_html(ex_ctx *x, dm_error *err) {
  FILE *f = open_memstream(&x->html, &x->html_len);
  if (!f)
    return ex_oom(err);
  fputs("<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>", f);
  html_text(f, x->m->name);
  fputs(" (damperlab FMU)</title></head><body>\n<h1>", f);
  html_text(f, x->m->name);
  fputs("</h1>\n<p>An FMI 2.0 Co-Simulation FMU exported by ", f);
  html_text(f, x->o->tool ? x->o->tool : "damperlab");
  fputs(" from ", f);
  html_text(f, x->m->file);
  fputs(". The model is in <code>resources/model.yaml</code>.</p>\n"
        "<h2>Target</h2>\n<p>x86_64 Linux (binaries/linux64). The binary "
        "links dynamically to SUNDIALS IDA, KLU and libyaml: on Debian 12 "
        "the packages <code>" EX_TARGET_PACKAGES "</code>.</p>\n"
        "<h2>Variables</h2>\n<table>\n<tr><th>name</th><th>causality</th>"
        "<th>unit</th><th>start</th></tr>\n",
        f);
  for (size_t i = 0; i < x->n_vars; i++) {
    const ex_var *v = &x->vars[i];
    fputs("<tr><td>", f);
    html_text(f, v->path);
    fprintf(f, "</td><td>%s</td><td>", fmu_causality_name(v->causality));
    html_text(f, ex_has_unit(v->unit) ? v->unit : "");
    if (v->causality == FMU_OUTPUT)
      fputs("</td><td></td></tr>\n", f);
    else
      fprintf(f, "</td><td>%.10g</td></tr>\n", v->start);
  }
  fputs("</table>\n<p>Inputs take the rate given with "
        "fmi2SetRealInputDerivatives for the step that follows; without "
        "it, the slope through the last two values set. Parameters are "
        "tunable at communication points.</p>\n</body></html>\n",
        f);
  return fclose(f) ? ex_oom(err) : DM_OK;
}

/* ---- GUID: a fingerprint of everything packed but the binary ---- */

typedef struct ex_hash {
  uint64_t a, b;
} ex_hash;

static void ex_hash_bytes(ex_hash *h, const void *p, size_t n) {
  const unsigned char *s = p;
  for (size_t i = 0; i < n; i++) {
    h->a = (h->a ^ s[i]) * 0x100000001b3ull;
    h->b = (h->b ^ s[i]) * 0x100000001b3ull;
    h->b ^= h->b >> 29;
  }
  /* a separator, so that the fields cannot shift into each other */
  h->a = (h->a ^ 0xffu) * 0x100000001b3ull;
  h->b = (h->b ^ (uint64_t)n) * 0x100000001b3ull;
}

static int ex_hash_file(ex_hash *h, const char *path, dm_error *err) {
  FILE *f;
  int rc = dm_file_open_input(path, &f, NULL, err);
  if (rc)
    return rc;
  char buf[65536];
  size_t n;
  while ((n = fread(buf, 1, sizeof buf, f)) > 0)
    ex_hash_bytes(h, buf, n);
  int bad = ferror(f);
  fclose(f);
  return bad ? dm_error_set(err, DM_EIO, "%s: read error", path) : DM_OK;
}

static int ex_guid(ex_ctx *x, dm_error *err) {
  ex_hash h = {0xcbf29ce484222325ull, 0x84222325cbf29ce4ull};
  int rc = ex_desc_text(x, "", err);
  if (!rc)
    rc = ex_xml(x, "", err);
  if (rc)
    return rc;
  ex_hash_bytes(&h, x->model_text, x->model_len);
  ex_hash_bytes(&h, x->desc_text, x->desc_len);
  ex_hash_bytes(&h, x->xml, x->xml_len);
  for (size_t i = 0; !rc && i < x->n_files; i++) {
    ex_hash_bytes(&h, x->files[i].name, strlen(x->files[i].name));
    rc = ex_hash_file(&h, x->files[i].src, err);
  }
  if (rc)
    return rc;
  snprintf(x->guid, sizeof x->guid, "{%08x-%04x-%04x-%04x-%012llx}",
           (unsigned)(h.a >> 32), (unsigned)(h.a >> 16) & 0xffffu,
           (unsigned)h.a & 0xffffu, (unsigned)(h.b >> 48),
           (unsigned long long)(h.b & 0xffffffffffffull));
  if ((rc = ex_desc_text(x, x->guid, err)))
    return rc;
  return ex_xml(x, x->guid, err);
}

/* ---- a scratch copy of the resources, loaded back ---- */

static int ex_write_file(const char *path, const void *p, size_t n,
                         dm_error *err) {
  FILE *f = fopen(path, "wb");
  if (!f)
    return dm_error_set(err, DM_EIO, "%s: %s", path, strerror(errno));
  int bad = fwrite(p, 1, n, f) != n;
  bad |= fclose(f) != 0;
  return bad ? dm_error_set(err, DM_EIO, "%s: write error", path) : DM_OK;
}

static int ex_copy_file(const char *from, const char *to, dm_error *err) {
  FILE *in;
  int rc = dm_file_open_input(from, &in, NULL, err);
  if (rc)
    return rc;
  FILE *out = fopen(to, "wb");
  if (!out) {
    fclose(in);
    return dm_error_set(err, DM_EIO, "%s: %s", to, strerror(errno));
  }
  char buf[65536];
  size_t n;
  int bad = 0;
  while (!bad && (n = fread(buf, 1, sizeof buf, in)) > 0)
    bad = fwrite(buf, 1, n, out) != n;
  bad |= ferror(in);
  fclose(in);
  bad |= fclose(out) != 0;
  return bad ? dm_error_set(err, DM_EIO, "copying %s to %s failed", from, to)
             : DM_OK;
}

static int ex_check_packed(ex_ctx *x, dm_error *err) {
  const char *tmp = getenv("TMPDIR");
  char dir[4096];
  snprintf(dir, sizeof dir, "%s/damper-fmu-XXXXXX", tmp && *tmp ? tmp : "/tmp");
  if (!mkdtemp(dir))
    return dm_error_set(err, DM_EIO, "%s: %s", dir, strerror(errno));
  char path[4400], csvdir[4200];
  snprintf(csvdir, sizeof csvdir, "%s/csv", dir);
  int rc = DM_OK;
  if (x->n_files && mkdir(csvdir, 0700))
    rc = dm_error_set(err, DM_EIO, "%s: %s", csvdir, strerror(errno));
  for (size_t i = 0; !rc && i < x->n_files; i++) {
    snprintf(path, sizeof path, "%s/%s", dir, x->files[i].name);
    rc = ex_copy_file(x->files[i].src, path, err);
  }
  snprintf(path, sizeof path, "%s/model.yaml", dir);
  if (!rc)
    rc = ex_write_file(path, x->model_text, x->model_len, err);
  dm_sim *s = NULL;
  if (!rc && (rc = dm_sim_open(dm_builtin_register, path, x->o->sets,
                               x->o->n_sets, &s, err)))
    dm_error_prefix(err, "the model as packed for the FMU does not load "
                         "(please report): ");
  for (size_t i = 0; !rc && i < x->n_vars; i++) {
    const ex_var *v = &x->vars[i];
    int h;
    const char *unit = NULL;
    if (v->causality == FMU_INPUT && !(rc = dm_sim_input(s, v->path, &h, err)))
      unit = dm_sim_input_unit(s, h);
    else if (v->causality == FMU_OUTPUT &&
             !(rc = dm_sim_output(s, v->path, &h, err)))
      unit = dm_sim_output_unit(s, h);
    else if (v->causality == FMU_PARAMETER &&
             !(rc = dm_sim_param(s, v->path, &h, err)))
      unit = dm_sim_param_unit(s, h);
    if (!rc && (!unit || !v->unit || strcmp(unit, v->unit) != 0))
      rc = dm_error_set(err, DM_EINTERNAL,
                        "%s: '%s' is in %s in the packed model, %s in the "
                        "model",
                        x->m->file, v->path, unit ? unit : "?",
                        v->unit ? v->unit : "?");
  }
  dm_sim_close(s);
  for (size_t i = 0; i < x->n_files; i++) {
    snprintf(path, sizeof path, "%s/%s", dir, x->files[i].name);
    unlink(path);
  }
  rmdir(csvdir);
  snprintf(path, sizeof path, "%s/model.yaml", dir);
  unlink(path);
  rmdir(dir);
  return rc;
}

/* ---- the archive ---- */

static int ex_zip_fail(zip_t *z, const char *what, const char *path,
                       dm_error *err) {
  return dm_error_set(err, DM_EIO, "%s: %s: %s", path, what,
                      zip_error_strerror(zip_get_error(z)));
}

static int ex_zip_add(zip_t *z, const char *name, zip_source_t *src,
                      unsigned mode, time_t mtime, const char *path,
                      dm_error *err) {
  if (!src)
    return ex_zip_fail(z, name, path, err);
  zip_int64_t i = zip_file_add(z, name, src, ZIP_FL_ENC_UTF_8);
  if (i < 0) {
    zip_source_free(src);
    return ex_zip_fail(z, name, path, err);
  }
  if (zip_set_file_compression(z, (zip_uint64_t)i, ZIP_CM_DEFLATE, 9) ||
      zip_file_set_external_attributes(z, (zip_uint64_t)i, 0, ZIP_OPSYS_UNIX,
                                       (zip_uint32_t)(S_IFREG | mode) << 16) ||
      zip_file_set_mtime(z, (zip_uint64_t)i, mtime, 0))
    return ex_zip_fail(z, name, path, err);
  return DM_OK;
}

static int ex_zip(ex_ctx *x, const char *path, dm_error *err) {
  int ze;
  zip_t *z = zip_open(path, ZIP_CREATE | ZIP_TRUNCATE, &ze);
  if (!z) {
    zip_error_t e;
    zip_error_init_with_code(&e, ze);
    dm_error_set(err, DM_EIO, "%s: %s", path, zip_error_strerror(&e));
    zip_error_fini(&e);
    return DM_EIO;
  }
  time_t now = time(NULL);
  const char *sde = getenv("SOURCE_DATE_EPOCH"); /* reproducible builds */
  if (sde && *sde)
    now = (time_t)strtoll(sde, NULL, 10);
  static const char *const dirs[] = {"binaries/", "binaries/linux64/",
                                     "documentation/", "resources/"};
  int rc = DM_OK;
  for (size_t i = 0; !rc && i < sizeof dirs / sizeof *dirs; i++)
    if (zip_dir_add(z, dirs[i], ZIP_FL_ENC_UTF_8) < 0)
      rc = ex_zip_fail(z, dirs[i], path, err);
  if (!rc && x->n_files &&
      zip_dir_add(z, "resources/csv/", ZIP_FL_ENC_UTF_8) < 0)
    rc = ex_zip_fail(z, "resources/csv/", path, err);
  char name[4400];
  if (!rc)
    rc = ex_zip_add(z, "modelDescription.xml",
                    zip_source_buffer(z, x->xml, x->xml_len, 0), 0644, now,
                    path, err);
  snprintf(name, sizeof name, "binaries/linux64/%s.so", x->id);
  if (!rc)
    rc = ex_zip_add(z, name, zip_source_file(z, x->o->runtime, 0, -1), 0755,
                    now, path, err);
  if (!rc)
    rc = ex_zip_add(z, "resources/model.yaml",
                    zip_source_buffer(z, x->model_text, x->model_len, 0), 0644,
                    now, path, err);
  if (!rc)
    rc = ex_zip_add(z, "resources/" FMU_DESC_FILE,
                    zip_source_buffer(z, x->desc_text, x->desc_len, 0), 0644,
                    now, path, err);
  for (size_t i = 0; !rc && i < x->n_files; i++) {
    snprintf(name, sizeof name, "resources/%s", x->files[i].name);
    rc = ex_zip_add(z, name, zip_source_file(z, x->files[i].src, 0, -1), 0644,
                    now, path, err);
  }
  if (!rc)
    rc = ex_zip_add(z, "documentation/index.html",
                    zip_source_buffer(z, x->html, x->html_len, 0), 0644, now,
                    path, err);
  if (rc) {
    zip_discard(z);
    return rc;
  }
  if (zip_close(z) < 0) {
    rc = ex_zip_fail(z, "writing the archive", path, err);
    zip_discard(z);
  }
  return rc;
}

/* Writes the archive next to the target and moves it there: renamed over
 * a file the user named, linked (never replacing anything) otherwise. */
static int ex_place(ex_ctx *x, fmu_export_info *info, dm_error *err) {
  const char *out = x->o->out;
  char *real = NULL;
  struct stat st;
  if (lstat(out, &st) == 0 && S_ISLNK(st.st_mode)) {
    /* written through, as every output of damper */
    if (!(real = realpath(out, NULL)))
      return dm_error_set(err, DM_EIO, "%s: %s", out, strerror(errno));
    out = real;
  }
  char tmp[4200];
  snprintf(tmp, sizeof tmp, "%s.tmp.%ld.XXXXXX", out, (long)getpid());
  int fd = mkstemp(tmp);
  if (fd < 0) {
    dm_error_set(err, DM_EIO, "%s: %s", tmp, strerror(errno));
    free(real);
    return DM_EIO;
  }
  close(fd);
  int rc = ex_zip(x, tmp, err);
  if (!rc) {
    mode_t mask = umask(0);
    umask(mask);
    if (chmod(tmp, 0666 & ~mask) != 0)
      rc = dm_error_set(err, DM_EIO, "%s: %s", tmp, strerror(errno));
  }
  if (!rc) {
    int f = open(tmp, O_RDONLY);
    if (f < 0 || fsync(f) != 0)
      rc = dm_error_set(err, DM_EIO, "%s: %s", tmp, strerror(errno));
    if (f >= 0)
      close(f);
  }
  if (!rc && !x->o->out_named) {
    if (link(tmp, out) != 0)
      rc = errno == EEXIST
               ? dm_error_set(err, DM_EIO,
                              "%s exists; name it with -o to replace it", out)
               : dm_error_set(err, DM_EIO, "%s: %s", out, strerror(errno));
  } else if (!rc && rename(tmp, out) != 0) {
    rc = dm_error_set(err, DM_EIO, "%s: %s", out, strerror(errno));
  }
  unlink(tmp); /* after link (or a failure); gone already after rename */
  if (!rc) {
    char dir[4200];
    snprintf(dir, sizeof dir, "%s", out);
    char *slash = strrchr(dir, '/');
    if (!slash)
      strcpy(dir, ".");
    else
      slash[slash == dir] = '\0'; /* "/x.fmu": the root */
    dm_file_sync_dir(dir);
    if (stat(out, &st) == 0)
      info->bytes = (long long)st.st_size;
  }
  free(real);
  return rc;
}

/* ---- the export ---- */

static void ex_identifier(ex_ctx *x) {
  const char *n = x->m->name;
  size_t j = 0;
  if (!((*n >= 'A' && *n <= 'Z') || (*n >= 'a' && *n <= 'z') || *n == '_'))
    x->id[j++] = '_';
  for (; *n && j + 1 < sizeof x->id; n++) {
    int ok = (*n >= 'A' && *n <= 'Z') || (*n >= 'a' && *n <= 'z') ||
             (*n >= '0' && *n <= '9') || *n == '_';
    x->id[j++] = ok ? *n : '_';
  }
  x->id[j] = '\0';
}

static void ex_free(ex_ctx *x) {
  dm_sim_close(x->s);
  dm_model_free(x->m);
  dm_registry_free(x->reg);
  free(x->vars);
  for (size_t i = 0; i < x->n_files; i++) {
    free(x->files[i].src);
    free(x->files[i].real);
    free(x->files[i].name);
  }
  free(x->files);
  free(x->model_text);
  free(x->desc_text);
  free(x->xml);
  free(x->html);
}

int fmu_export(const fmu_export_opts *o, fmu_export_info *info, dm_error *err) {
  memset(info, 0, sizeof *info);
#if !(defined(__linux__) && defined(__x86_64__))
  (void)o;
  return dm_error_set(err, DM_EUSAGE,
                      "FMU export is for x86_64 Linux (binaries/linux64) "
                      "only; this damper was built for another platform");
#else
  if (!ex_ends_with(o->out, ".fmu") || strlen(o->out) < 5 ||
      ex_ends_with(o->out, "/.fmu"))
    return dm_error_set(err, DM_EUSAGE,
                        "-o %s: an FMU's file name ends in .fmu (FMI 2.0, "
                        "section 2.3)",
                        o->out);
  ex_ctx x = {.o = o};
  int rc = dm_registry_new(&x.reg, err);
  if (!rc)
    rc = dm_builtin_register(x.reg, err);
  if (!rc)
    rc = dm_model_load(o->model, x.reg, o->sets, o->n_sets, &x.m, err);
  const dm_ynode *plugins = rc ? NULL : dm_yaml_get(x.m->root, "plugins");
  if (plugins)
    rc = dm_yaml_error(err, plugins,
                       "plugins cannot be packed into an FMU: a plugin calls "
                       "into the engine, and the FMU's binary exports only "
                       "the fmi2 functions; build the component into "
                       "damperlab or write it with equations (types:)");
  if (!rc)
    rc = dm_sim_open(dm_builtin_register, o->model, o->sets, o->n_sets, &x.s,
                     err);
  /* the output, checked against what the model read */
  if (!rc && (rc = dm_file_check_output(o->out, err)) == DM_OK &&
      !o->out_named && access(o->out, F_OK) == 0)
    rc = dm_error_set(err, DM_EIO, "%s exists; name it with -o to replace it",
                      o->out);
  if (!rc)
    rc = dm_file_check_input(o->runtime, err);
  if (!rc)
    rc = ex_inputs(&x, err);
  if (!rc)
    rc = ex_outputs(&x, err);
  if (!rc)
    rc = ex_params(&x, err);
  if (!rc)
    rc = ex_unique(&x, err);
  if (!rc) {
    ex_identifier(&x);
    rc = ex_model_text(&x, err);
  }
  if (!rc)
    rc = ex_check_packed(&x, err);
  if (!rc)
    rc = ex_guid(&x, err);
  if (!rc)
    rc = ex_html(&x, err);
  if (!rc)
    rc = ex_place(&x, info, err);
  if (!rc) {
    snprintf(info->guid, sizeof info->guid, "%s", x.guid);
    snprintf(info->id, sizeof info->id, "%s", x.id);
    for (size_t i = 0; i < x.n_vars; i++) {
      info->n_inputs += x.vars[i].causality == FMU_INPUT;
      info->n_outputs += x.vars[i].causality == FMU_OUTPUT;
      info->n_params += x.vars[i].causality == FMU_PARAMETER;
    }
    info->n_csv = x.n_files;
  }
  ex_free(&x);
  return rc;
#endif
}

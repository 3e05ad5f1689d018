#include "dm_sim.h"

#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dm_domain.h"
#include "dm_model.h"
#include "dm_netlist.h"
#include "dm_probe.h"
#include "dm_signal.h"
#include "dm_solver.h"
#include "dm_units.h"

_Static_assert((int)DM_SIM_LINEAR == (int)DM_SIGNAL_LINEAR &&
                   (int)DM_SIM_SPLINE == (int)DM_SIGNAL_SPLINE &&
                   (int)DM_SIM_SMOOTH == (int)DM_SIGNAL_SMOOTH,
               "dm_sim_interp and dm_signal_interp must agree");

typedef struct sim_slot {
  size_t comp, k;
} sim_slot;

typedef struct sim_param {
  char *path;
  sim_slot at;
} sim_param;

/* What was last given to an input, so that a clone can give it again. */
typedef enum sim_spec_kind {
  SIM_SPEC_MODEL = 0, /* as the model file says */
  SIM_SPEC_SERIES,
  SIM_SPEC_LINEAR,
  SIM_SPEC_SINE /* offset in value, amplitude in rate, frequency in t_ref,
                   phase in noise */
} sim_spec_kind;

typedef struct sim_input {
  char *path;
  const char *unit;
  size_t n_at;
  sim_slot *at; /* the SIGNAL parameters it drives */
  sim_spec_kind spec;
  double *t, *v; /* SERIES: n samples (owned) */
  size_t n;
  dm_sim_interp interp;
  double noise;
  double t_ref, value, rate; /* LINEAR */
} sim_input;

typedef struct sim_output {
  char *path;
  dm_probe pr;
} sim_output;

struct dm_sim {
  dm_sim_types_fn types;
  /* the source, for clones */
  char *path, *text, *dir;
  size_t text_len;
  char **sets;
  size_t n_sets;

  dm_registry *reg;
  dm_model *m;
  dm_netlist *net;
  int stale; /* a parameter changed: the netlist is rebuilt before use */
  dm_solver_opts opts;

  size_t n_params, n_inputs, n_outputs, n_model_outputs;
  sim_param *params;
  sim_input *inputs;
  sim_output *outputs;

  dm_solver_session *ses; /* between dm_sim_start and dm_sim_reset */
  int restart;            /* an input changed: restart the integrator */
  double *vals;           /* one value per output handle */
  dm_sim_stats last;
};

static char *sim_strdup(const char *s) {
  if (!s)
    return NULL;
  size_t n = strlen(s) + 1;
  char *d = malloc(n);
  if (d)
    memcpy(d, s, n);
  return d;
}

static int sim_oom(dm_error *err) {
  return dm_error_set(err, DM_ENOMEM, "out of memory");
}

/* Grows *arr (of *n elements of size sz) by one zeroed element. */
static void *sim_push(void *arr_p, size_t *n, size_t sz) {
  void **arr = arr_p;
  char *a = realloc(*arr, (*n + 1) * sz);
  if (!a)
    return NULL;
  memset(a + *n * sz, 0, sz);
  *arr = a;
  return a + (*n)++ * sz;
}

/* Rebuilds the instances from the model's current values; the previous
 * netlist is freed, or handed to *old (for a session still on it). On a
 * failure (a component's setup refusing the values) nothing changes. */
static int sim_build_keep(dm_sim *s, dm_netlist **old, dm_error *err) {
  dm_netlist *net;
  int rc = dm_netlist_build(s->m, &net, err);
  if (rc)
    return rc;
  dm_probe *pr = malloc((s->n_outputs ? s->n_outputs : 1) * sizeof *pr);
  if (!pr) {
    dm_netlist_free(net);
    return sim_oom(err);
  }
  for (size_t i = 0; !rc && i < s->n_outputs; i++)
    /* the same model and structure: the same paths resolve again */
    rc = dm_probe_resolve(net, s->outputs[i].path, NULL, &pr[i], err);
  if (rc) {
    free(pr);
    dm_netlist_free(net);
    return rc;
  }
  for (size_t i = 0; i < s->n_outputs; i++)
    s->outputs[i].pr = pr[i];
  free(pr);
  if (old)
    *old = s->net;
  else
    dm_netlist_free(s->net);
  s->net = net;
  s->stale = 0;
  return DM_OK;
}

static int sim_build(dm_sim *s, dm_error *err) {
  return sim_build_keep(s, NULL, err);
}

static int sim_ready(dm_sim *s, dm_error *err) {
  return s->stale ? sim_build(s, err) : DM_OK;
}

/* A model without `outputs:`: every node, then every internal unknown, as
 * output handles 0..n-1 (the paths are distinct: added without the
 * look-up of dm_sim_output, in linear time for large netlists). */
static int sim_all_outputs(dm_sim *s, dm_error *err) {
  const dm_netlist *net = s->net;
  if (net->n == 0)
    return DM_OK;
  sim_output *outs = calloc(net->n, sizeof *outs);
  double *vals = calloc(net->n, sizeof *vals);
  if (!outs || !vals) {
    free(outs);
    free(vals);
    return sim_oom(err);
  }
  free(s->outputs);
  free(s->vals);
  s->outputs = outs;
  s->vals = vals;
  s->n_outputs = 0;
  for (size_t i = 0; i < net->n; i++) {
    char buf[512];
    if (i < net->n_nodes) {
      snprintf(buf, sizeof buf, "%s.%s", net->nodes[i].name,
               dm_domain_across_name(net->nodes[i].domain));
    } else {
      const dm_inst *in = &net->inst[net->owner[i]];
      snprintf(buf, sizeof buf, "%s.%s", in->pub.name,
               in->pub.type->vars[net->local[i]].name);
    }
    int rc = dm_probe_resolve(s->net, buf, NULL, &outs[i].pr, err);
    if (rc) {
      if (!strstr(err->msg, s->m->file))
        dm_error_prefix(err, "%s: ", s->m->file);
      return rc;
    }
    if (!(outs[i].path = sim_strdup(buf)))
      return sim_oom(err);
    s->n_outputs = i + 1;
  }
  return DM_OK;
}

/* Everything after the model is loaded: the registry, model and source are
 * in s. */
static int sim_prepare(dm_sim *s, dm_error *err) {
  s->opts = s->m->opts;
  int rc = dm_netlist_build(s->m, &s->net, err);
  for (size_t i = 0; !rc && i < s->m->n_outputs; i++) {
    int h;
    rc = dm_sim_output(s, s->m->outputs[i].path, &h, err);
    if (rc && s->m->outputs[i].where)
      dm_error_prefix(err, "%s:%d:%d: ", s->m->outputs[i].where->file,
                      s->m->outputs[i].where->line,
                      s->m->outputs[i].where->col);
  }
  if (!rc && !s->m->n_outputs)
    rc = sim_all_outputs(s, err);
  s->n_model_outputs = s->n_outputs;
  return rc;
}

static int sim_new(dm_sim_types_fn types, const char *const *sets,
                   size_t n_sets, dm_sim **out, dm_error *err) {
  *out = NULL;
  dm_sim *s = calloc(1, sizeof *s);
  if (!s)
    return sim_oom(err);
  *out = s;
  s->types = types;
  if (n_sets && !(s->sets = calloc(n_sets, sizeof *s->sets)))
    return sim_oom(err);
  for (size_t i = 0; i < n_sets; i++)
    if (!(s->sets[s->n_sets++] = sim_strdup(sets[i])))
      return sim_oom(err);
  int rc = dm_registry_new(&s->reg, err);
  if (!rc && types)
    rc = types(s->reg, err);
  return rc;
}

int dm_sim_open(dm_sim_types_fn types, const char *path,
                const char *const *sets, size_t n_sets, dm_sim **out,
                dm_error *err) {
  dm_sim *s;
  int rc = sim_new(types, sets, n_sets, &s, err);
  if (!rc && !(s->path = sim_strdup(path)))
    rc = sim_oom(err);
  if (!rc)
    rc = dm_model_load(path, s->reg, sets, n_sets, &s->m, err);
  if (!rc)
    rc = sim_prepare(s, err);
  if (rc) {
    dm_sim_close(s);
    return rc;
  }
  *out = s;
  return DM_OK;
}

int dm_sim_open_string(dm_sim_types_fn types, const char *yaml, size_t len,
                       const char *name, const char *dir, dm_sim **out,
                       dm_error *err) {
  dm_sim *s;
  int rc = sim_new(types, NULL, 0, &s, err);
  if (!rc) {
    s->path = sim_strdup(name ? name : "<string>");
    s->dir = dir ? sim_strdup(dir) : NULL;
    s->text = malloc(len + 1);
    if (!s->path || (dir && !s->dir) || !s->text)
      rc = sim_oom(err);
  }
  if (!rc) {
    memcpy(s->text, yaml, len);
    s->text[len] = '\0';
    s->text_len = len;
    rc = dm_model_load_string(s->path, s->dir, s->text, len, s->reg, NULL, 0,
                              &s->m, err);
  }
  if (!rc)
    rc = sim_prepare(s, err);
  if (rc) {
    dm_sim_close(s);
    return rc;
  }
  *out = s;
  return DM_OK;
}

void dm_sim_close(dm_sim *s) {
  if (!s)
    return;
  dm_solver_end(s->ses);
  dm_netlist_free(s->net);
  dm_model_free(s->m);
  dm_registry_free(s->reg);
  for (size_t i = 0; i < s->n_params; i++)
    free(s->params[i].path);
  for (size_t i = 0; i < s->n_inputs; i++) {
    free(s->inputs[i].path);
    free(s->inputs[i].at);
    free(s->inputs[i].t);
    free(s->inputs[i].v);
  }
  for (size_t i = 0; i < s->n_outputs; i++)
    free(s->outputs[i].path);
  for (size_t i = 0; i < s->n_sets; i++)
    free(s->sets[i]);
  free(s->sets);
  free(s->params);
  free(s->inputs);
  free(s->outputs);
  free(s->vals);
  free(s->path);
  free(s->text);
  free(s->dir);
  free(s);
}

/* ---- handles ---- */

/* Splits "comp.param" at its last dot (component names of composites hold
 * dots) and finds both. */
static int sim_find(const dm_sim *s, const char *path, const char *what,
                    sim_slot *at, dm_error *err) {
  const char *dot = strrchr(path, '.');
  if (!dot || dot == path || !dot[1])
    return dm_error_set(err, DM_EINPUT,
                        "%s: %s '%s' is not of the form component.parameter",
                        s->m->file, what, path);
  char comp[DM_MODEL_MAX_NAME * 2];
  size_t l = (size_t)(dot - path);
  if (l >= sizeof comp)
    return dm_error_set(err, DM_EINPUT, "%s: %s '%s': no such component",
                        s->m->file, what, path);
  memcpy(comp, path, l);
  comp[l] = '\0';
  long ci = dm_model_find_comp(s->m, comp);
  if (ci < 0) {
    /* a composite's own parameters shape its parts */
    for (size_t i = 0; i < s->m->n_comps; i++)
      if (strncmp(s->m->comps[i].name, comp, l) == 0 &&
          s->m->comps[i].name[l] == '.')
        return dm_error_set(err, DM_EINPUT,
                            "%s: %s '%s': '%s' is a composite, whose "
                            "parameters decide the structure of its parts; "
                            "set it when the model is opened (--set) or set "
                            "a part's parameter (%s.PART.PARAM)",
                            s->m->file, what, path, comp, comp);
    return dm_error_set(err, DM_EINPUT, "%s: %s '%s': no component '%s'",
                        s->m->file, what, path, comp);
  }
  const dm_model_comp *c = &s->m->comps[ci];
  long k = dm_type_find_param(c->type, dot + 1);
  if (k < 0) {
    char list[1024] = "";
    for (size_t j = 0; j < c->type->n_params; j++) {
      size_t n = strlen(list);
      snprintf(list + n, sizeof list - n, "%s%s", n ? ", " : "",
               c->type->params[j].name);
    }
    return dm_error_set(err, DM_EINPUT,
                        "%s: %s '%s': component '%s' (%s) has no parameter "
                        "'%s'; it has %s",
                        s->m->file, what, path, comp, c->type->name, dot + 1,
                        list);
  }
  at->comp = (size_t)ci;
  at->k = (size_t)k;
  return DM_OK;
}

static const dm_param_def *sim_def(const dm_sim *s, sim_slot at) {
  return &s->m->comps[at.comp].type->params[at.k];
}

/* The handle of a path already looked up in a table whose elements start
 * with their `char *path` (sim_param, sim_input, sim_output), or -1. */
static int sim_known(const void *table, size_t n, size_t size,
                     const char *path) {
  for (size_t i = 0; i < n; i++) {
    const char *const *p =
        (const char *const *)(const void *)((const char *)table + i * size);
    if (strcmp(*p, path) == 0)
      return (int)i;
  }
  return -1;
}

int dm_sim_param(dm_sim *s, const char *path, int *handle, dm_error *err) {
  if ((*handle = sim_known(s->params, s->n_params, sizeof *s->params, path)) >=
      0)
    return DM_OK;
  sim_slot at;
  int rc = sim_find(s, path, "parameter", &at, err);
  if (rc)
    return rc;
  const dm_param_def *pd = sim_def(s, at);
  if (pd->kind != DM_PARAM_REAL)
    return dm_error_set(err, DM_EINPUT, "%s: parameter '%s' is %s; %s",
                        s->m->file, path,
                        pd->kind == DM_PARAM_SIGNAL ? "an input (a function "
                                                      "of time)"
                                                    : "text",
                        pd->kind == DM_PARAM_SIGNAL
                            ? "give it as an input (dm_sim_input)"
                            : "it shapes the component's structure: set it "
                              "when the model is opened (--set)");
  sim_param *p = sim_push(&s->params, &s->n_params, sizeof *p);
  if (!p || !(p->path = sim_strdup(path))) {
    if (p)
      s->n_params--;
    return sim_oom(err);
  }
  p->at = at;
  *handle = (int)(s->n_params - 1);
  return DM_OK;
}

int dm_sim_input(dm_sim *s, const char *path, int *handle, dm_error *err) {
  if ((*handle = sim_known(s->inputs, s->n_inputs, sizeof *s->inputs, path)) >=
      0)
    return DM_OK;
  sim_slot one;
  sim_slot *at = NULL;
  size_t n_at = 0;
  const dm_ynode *inputs = dm_yaml_get(s->m->root, "inputs");
  if (inputs && dm_yaml_get(inputs, path)) {
    /* a declared input: every SIGNAL parameter that names it */
    for (size_t c = 0; c < s->m->n_comps; c++) {
      const dm_model_comp *mc = &s->m->comps[c];
      for (size_t k = 0; k < mc->type->n_params; k++) {
        const dm_ynode *v = mc->pnode[k];
        if (mc->type->params[k].kind != DM_PARAM_SIGNAL || !v ||
            v->kind != DM_Y_SCALAR || strcmp(v->str, path) != 0)
          continue;
        sim_slot *na = realloc(at, (n_at + 1) * sizeof *na);
        if (!na) {
          free(at);
          return sim_oom(err);
        }
        at = na;
        at[n_at++] = (sim_slot){c, k};
      }
    }
    if (!n_at)
      return dm_error_set(err, DM_EINPUT, "%s: input '%s' drives no parameter",
                          s->m->file, path);
  } else {
    int rc = sim_find(s, path, "input", &one, err);
    if (rc) {
      if (!strchr(path, '.'))
        return dm_error_set(err, DM_EINPUT,
                            "%s: no input '%s' is declared under 'inputs'",
                            s->m->file, path);
      return rc;
    }
    if (sim_def(s, one)->kind != DM_PARAM_SIGNAL)
      return dm_error_set(err, DM_EINPUT,
                          "%s: '%s' is a constant parameter, not an input; "
                          "set it with dm_sim_set",
                          s->m->file, path);
    if (!(at = malloc(sizeof *at)))
      return sim_oom(err);
    at[0] = one;
    n_at = 1;
  }
  const char *unit = sim_def(s, at[0])->unit;
  for (size_t i = 1; i < n_at; i++)
    if (strcmp(sim_def(s, at[i])->unit, unit) != 0) {
      int rc = dm_error_set(err, DM_EINPUT,
                            "%s: input '%s' drives parameters in %s and in %s",
                            s->m->file, path, unit, sim_def(s, at[i])->unit);
      free(at); /* after the message, which names at[i]'s unit */
      return rc;
    }
  sim_input *in = sim_push(&s->inputs, &s->n_inputs, sizeof *in);
  if (!in || !(in->path = sim_strdup(path))) {
    if (in)
      s->n_inputs--;
    free(at);
    return sim_oom(err);
  }
  in->at = at;
  in->n_at = n_at;
  in->unit = unit;
  *handle = (int)(s->n_inputs - 1);
  return DM_OK;
}

int dm_sim_output(dm_sim *s, const char *path, int *handle, dm_error *err) {
  if ((*handle =
           sim_known(s->outputs, s->n_outputs, sizeof *s->outputs, path)) >= 0)
    return DM_OK;
  int rc = sim_ready(s, err);
  dm_probe pr;
  if (!rc)
    rc = dm_probe_resolve(s->net, path, NULL, &pr, err);
  if (rc) {
    if (!strstr(err->msg, s->m->file))
      dm_error_prefix(err, "%s: ", s->m->file);
    return rc;
  }
  double *vals = realloc(s->vals, (s->n_outputs + 1) * sizeof *vals);
  if (!vals)
    return sim_oom(err);
  s->vals = vals;
  sim_output *o = sim_push(&s->outputs, &s->n_outputs, sizeof *o);
  if (!o || !(o->path = sim_strdup(path))) {
    if (o)
      s->n_outputs--;
    return sim_oom(err);
  }
  o->pr = pr;
  *handle = (int)(s->n_outputs - 1);
  return DM_OK;
}

size_t dm_sim_n_model_outputs(const dm_sim *s) { return s->n_model_outputs; }

void dm_sim_get_info(const dm_sim *s, dm_sim_info *out, size_t size) {
  dm_sim_info in = {
      .model = s->m->name,
      .file = s->m->file,
      .n_components = s->m->n_comps,
      .n_nodes = s->m->n_nodes,
      .n_unknowns = s->net->n,
      .nnz = s->net->nnz,
      .solver = s->opts.method == DM_METHOD_FIXED ? "fixed-step BDF2" : "IDA",
      /* the fixed steps factorize with KLU whatever linear_solver says */
      .linsol =
          s->opts.linsol == DM_LINSOL_KLU || s->opts.method == DM_METHOD_FIXED
              ? "KLU"
              : "dense",
      .t_start = s->opts.t0,
      .t_end = s->opts.t_end,
      .dt_out = s->opts.dt_out,
  };
  memcpy(out, &in, size < sizeof in ? size : sizeof in);
}

const char *dm_sim_param_name(const dm_sim *s, int h) {
  return h >= 0 && (size_t)h < s->n_params ? s->params[h].path : NULL;
}
const char *dm_sim_param_unit(const dm_sim *s, int h) {
  return h >= 0 && (size_t)h < s->n_params ? sim_def(s, s->params[h].at)->unit
                                           : NULL;
}
const char *dm_sim_input_name(const dm_sim *s, int h) {
  return h >= 0 && (size_t)h < s->n_inputs ? s->inputs[h].path : NULL;
}
const char *dm_sim_input_unit(const dm_sim *s, int h) {
  return h >= 0 && (size_t)h < s->n_inputs ? s->inputs[h].unit : NULL;
}
const char *dm_sim_output_name(const dm_sim *s, int h) {
  return h >= 0 && (size_t)h < s->n_outputs ? s->outputs[h].path : NULL;
}
const char *dm_sim_output_unit(const dm_sim *s, int h) {
  return h >= 0 && (size_t)h < s->n_outputs ? s->outputs[h].pr.unit : NULL;
}

/* ---- values ---- */

static int sim_bad_handle(const dm_sim *s, const char *what, int h,
                          dm_error *err) {
  return dm_error_set(err, DM_EUSAGE, "%s: no %s handle %d", s->m->file, what,
                      h);
}

int dm_sim_set(dm_sim *s, int h, double si, dm_error *err) {
  if (h < 0 || (size_t)h >= s->n_params)
    return sim_bad_handle(s, "parameter", h, err);
  sim_slot at = s->params[h].at;
  dm_model_comp *c = &s->m->comps[at.comp];
  int rc = dm_model_check_value(c, at.k, si, err);
  if (rc)
    return dm_error_prefix(err, "%s: ", s->m->file);
  if (c->p[at.k] != si) {
    c->p[at.k] = si;
    /* the components' setup precomputes from their parameters */
    s->stale = 1;
  }
  return DM_OK;
}

int dm_sim_set_text(dm_sim *s, int h, const char *quantity, dm_error *err) {
  if (h < 0 || (size_t)h >= s->n_params)
    return sim_bad_handle(s, "parameter", h, err);
  double v;
  int rc = dm_units_convert(quantity, dm_sim_param_unit(s, h), &v, err);
  if (rc)
    return dm_error_prefix(err, "%s: parameter '%s': ", s->m->file,
                           s->params[h].path);
  return dm_sim_set(s, h, v, err);
}

double dm_sim_get(const dm_sim *s, int h) {
  if (h < 0 || (size_t)h >= s->n_params)
    return NAN;
  sim_slot at = s->params[h].at;
  return s->m->comps[at.comp].p[at.k];
}

/* Gives each parameter the input drives its own copy of sig (the model
 * frees each parameter's signal); takes sig. */
static int sim_install(dm_sim *s, sim_input *in, dm_signal *sig,
                       dm_error *err) {
  for (size_t i = 0; i < in->n_at; i++) {
    dm_signal *mine = sig;
    if (i + 1 < in->n_at) {
      int rc = dm_signal_clone(sig, &mine, err);
      if (rc) {
        dm_signal_free(sig);
        return rc;
      }
    }
    dm_model_comp *c = &s->m->comps[in->at[i].comp];
    dm_signal_free(c->sig[in->at[i].k]);
    /* the instances read the model's signal table: no rebuild needed */
    c->sig[in->at[i].k] = mine;
  }
  s->restart = 1;
  return DM_OK;
}

int dm_sim_set_input(dm_sim *s, int h, const double *t, const double *v,
                     size_t n, dm_sim_interp interp, double noise,
                     dm_error *err) {
  if (h < 0 || (size_t)h >= s->n_inputs)
    return sim_bad_handle(s, "input", h, err);
  sim_input *in = &s->inputs[h];
  if ((int)interp < 0 || interp > DM_SIM_SMOOTH)
    return dm_error_set(err, DM_EUSAGE,
                        "%s: input '%s': unknown interpolation %d", s->m->file,
                        in->path, (int)interp);
  dm_signal *sig;
  int rc =
      dm_signal_new_series(t, v, n, (dm_signal_interp)interp, noise, &sig, err);
  if (rc)
    return dm_error_prefix(err, "%s: input '%s': ", s->m->file, in->path);
  double *tc = malloc(n * sizeof *tc), *vc = malloc(n * sizeof *vc);
  if (!tc || !vc) {
    free(tc);
    free(vc);
    dm_signal_free(sig);
    return sim_oom(err);
  }
  memcpy(tc, t, n * sizeof *tc);
  memcpy(vc, v, n * sizeof *vc);
  if ((rc = sim_install(s, in, sig, err))) {
    free(tc);
    free(vc);
    return rc;
  }
  free(in->t);
  free(in->v);
  in->t = tc;
  in->v = vc;
  in->n = n;
  in->interp = interp;
  in->noise = noise;
  in->spec = SIM_SPEC_SERIES;
  return DM_OK;
}

int dm_sim_set_input_sine(dm_sim *s, int h, double amplitude, double frequency,
                          double phase, double offset, dm_error *err) {
  if (h < 0 || (size_t)h >= s->n_inputs)
    return sim_bad_handle(s, "input", h, err);
  sim_input *in = &s->inputs[h];
  if (!isfinite(amplitude) || !isfinite(phase) || !isfinite(offset) ||
      !(frequency > 0) || !isfinite(frequency))
    return dm_error_set(err, DM_EINPUT,
                        "%s: input '%s': a sine needs a finite amplitude, "
                        "phase and offset and a positive frequency (%g Hz)",
                        s->m->file, in->path, frequency);
  dm_signal *sig;
  int rc = dm_signal_new_sine(amplitude, frequency, phase, offset, &sig, err);
  if (!rc)
    rc = sim_install(s, in, sig, err);
  if (!rc) {
    in->spec = SIM_SPEC_SINE;
    in->value = offset;
    in->rate = amplitude;
    in->t_ref = frequency;
    in->noise = phase;
  }
  return rc;
}

int dm_sim_set_input_value(dm_sim *s, int h, double t_ref, double value,
                           double rate, dm_error *err) {
  if (h < 0 || (size_t)h >= s->n_inputs)
    return sim_bad_handle(s, "input", h, err);
  sim_input *in = &s->inputs[h];
  if (!isfinite(t_ref) || !isfinite(value) || !isfinite(rate))
    return dm_error_set(err, DM_EINPUT,
                        "%s: input '%s': value %g and rate %g at t = %g s "
                        "must be finite",
                        s->m->file, in->path, value, rate, t_ref);
  /* the same line continued needs no restart of the integrator */
  int same = in->spec == SIM_SPEC_LINEAR && in->rate == rate &&
             value == in->value + in->rate * (t_ref - in->t_ref);
  in->t_ref = t_ref;
  in->value = value;
  in->rate = rate;
  if (in->spec == SIM_SPEC_LINEAR) {
    for (size_t i = 0; i < in->n_at; i++)
      dm_signal_set_linear(s->m->comps[in->at[i].comp].sig[in->at[i].k], t_ref,
                           value, rate);
    if (!same)
      s->restart = 1;
    return DM_OK;
  }
  dm_signal *sig;
  int rc = dm_signal_new_linear(t_ref, value, rate, &sig, err);
  if (!rc)
    rc = sim_install(s, in, sig, err);
  if (!rc)
    in->spec = SIM_SPEC_LINEAR;
  return rc;
}

int dm_sim_set_time(dm_sim *s, double t_start, double t_end, double dt_out,
                    dm_error *err) {
  if (!isfinite(t_start) || !isfinite(t_end) || !(t_end > t_start) ||
      !(dt_out > 0) || !isfinite(dt_out))
    return dm_error_set(err, DM_EINPUT,
                        "%s: time span %g s to %g s with output step %g s: "
                        "t_end must be after t_start and the step positive",
                        s->m->file, t_start, t_end, dt_out);
  s->opts.t0 = t_start;
  s->opts.t_end = t_end;
  s->opts.dt_out = dt_out;
  return DM_OK;
}

void dm_sim_get_time(const dm_sim *s, double *t_start, double *t_end,
                     double *dt_out) {
  if (t_start)
    *t_start = s->opts.t0;
  if (t_end)
    *t_end = s->opts.t_end;
  if (dt_out)
    *dt_out = s->opts.dt_out;
}

int dm_sim_set_tolerances(dm_sim *s, double rtol, double atol, dm_error *err) {
  if (!(rtol > 0 && rtol < 1) || !(atol > 0 && atol < 1))
    return dm_error_set(err, DM_EINPUT,
                        "%s: tolerances rtol %g and atol %g must be in (0, 1)",
                        s->m->file, rtol, atol);
  s->opts.rtol = rtol;
  s->opts.atol = atol;
  return DM_OK;
}

/* ---- running ---- */

typedef struct sim_run_ctx {
  dm_sim *s;
  const int *outs;
  size_t n_out;
  dm_probe *pr;
  double *vals;
  dm_sim_sample_fn fn;
  void *user;
} sim_run_ctx;

static int sim_run_sample(void *user, double t, const double *y,
                          const double *yp, dm_error *err) {
  sim_run_ctx *r = user;
  int rc = dm_probe_eval(r->s->net, r->pr, r->n_out, t, y, yp, r->vals);
  if (rc)
    return dm_error_set(err, DM_ESOLVER,
                        "%s: evaluating the outputs at t = %.9g s failed",
                        r->s->m->file, t);
  return r->fn ? r->fn(r->user, t, r->vals, err) : DM_OK;
}

static int sim_check_outputs(const dm_sim *s, const int *outs, size_t n,
                             dm_error *err) {
  for (size_t i = 0; i < n; i++)
    if (outs[i] < 0 || (size_t)outs[i] >= s->n_outputs)
      return sim_bad_handle(s, "output", outs[i], err);
  return DM_OK;
}

static void sim_copy_stats(dm_sim_stats *d, const dm_solver_stats *st) {
  d->steps = st->steps;
  d->res_evals = st->res_evals;
  d->jac_evals = st->jac_evals;
  d->events = st->events;
  d->t_reached = st->t_reached;
  d->n_samples = st->n_samples;
}

int dm_sim_run(dm_sim *s, const int *outputs, size_t n_out, dm_sim_sample_fn fn,
               void *user, dm_sim_stats *st, dm_error *err) {
  int *model_outs = NULL;
  if (!outputs) {
    n_out = s->n_model_outputs;
    model_outs = malloc((n_out ? n_out : 1) * sizeof *model_outs);
    if (!model_outs)
      return sim_oom(err);
    for (size_t i = 0; i < n_out; i++)
      model_outs[i] = (int)i;
    outputs = model_outs;
  }
  int rc = sim_check_outputs(s, outputs, n_out, err);
  if (!rc)
    rc = dm_model_check_covers(s->m, s->opts.t0, s->opts.t_end, err);
  if (!rc)
    rc = sim_ready(s, err);
  dm_probe *pr = calloc(n_out ? n_out : 1, sizeof *pr);
  double *vals = calloc(n_out ? n_out : 1, sizeof *vals);
  if (!rc && (!pr || !vals))
    rc = sim_oom(err);
  dm_solver_stats sst = {0};
  if (!rc) {
    for (size_t i = 0; i < n_out; i++)
      pr[i] = s->outputs[outputs[i]].pr;
    sim_run_ctx r = {s, outputs, n_out, pr, vals, fn, user};
    rc = dm_solver_run(s->net, &s->opts, sim_run_sample, &r, &sst, err);
    dm_solver_profile_free(&sst.prof);
  }
  sim_copy_stats(&s->last, &sst);
  if (st)
    *st = s->last;
  free(pr);
  free(vals);
  free(model_outs);
  return rc;
}

int dm_sim_start(dm_sim *s, double t0, dm_error *err) {
  if (!isfinite(t0))
    return dm_error_set(err, DM_EINPUT, "%s: start time %g s is not finite",
                        s->m->file, t0);
  dm_solver_end(s->ses);
  s->ses = NULL;
  int rc = sim_ready(s, err);
  if (rc)
    return rc;
  dm_solver_opts o = s->opts;
  o.t0 = t0;
  o.t_end = HUGE_VAL; /* each step stops where it is asked to */
  s->restart = 0;
  return dm_solver_begin(s->net, &o, NULL, NULL, &s->ses, err);
}

static int sim_not_started(const dm_sim *s, dm_error *err) {
  return dm_error_set(err, DM_EUSAGE,
                      "%s: the simulation is not started (dm_sim_start)",
                      s->m->file);
}

int dm_sim_step(dm_sim *s, double t, dm_error *err) {
  if (!s->ses)
    return sim_not_started(s, err);
  int rc = DM_OK;
  if (s->stale) {
    /* a parameter changed: the same structure from new values, the state
     * carried over; if the components refuse the values, the session goes
     * on as it was (set a value they accept, or reset) */
    dm_netlist *old = NULL;
    size_t n = s->net->n;
    if ((rc = sim_build_keep(s, &old, err)))
      return rc;
    if (s->net->n != n) {
      dm_netlist_free(old);
      dm_solver_end(s->ses);
      s->ses = NULL;
      return dm_error_set(err, DM_EINTERNAL,
                          "%s: the equations changed size with a parameter",
                          s->m->file);
    }
    dm_solver_opts o = s->opts;
    o.t0 = dm_solver_time(s->ses);
    o.t_end = HUGE_VAL;
    dm_solver_session *ses;
    rc = dm_solver_begin(s->net, &o, dm_solver_y(s->ses), dm_solver_yp(s->ses),
                         &ses, err);
    dm_solver_end(s->ses);
    dm_netlist_free(old);
    s->ses = rc ? NULL : ses;
    if (rc)
      return rc;
    s->restart = 0;
  } else if (s->restart) {
    if ((rc = dm_solver_restart(s->ses, err)))
      return rc;
    s->restart = 0;
  }
  rc = dm_solver_advance(s->ses, t, err);
  dm_solver_stats st;
  dm_solver_session_stats(s->ses, &st);
  sim_copy_stats(&s->last, &st);
  return rc;
}

int dm_sim_read(dm_sim *s, const int *outputs, size_t n, double *values,
                dm_error *err) {
  if (!s->ses)
    return sim_not_started(s, err);
  int rc = sim_check_outputs(s, outputs, n, err);
  for (size_t i = 0; !rc && i < n; i++) {
    const dm_probe *pr = &s->outputs[outputs[i]].pr;
    if (dm_probe_eval(s->net, pr, 1, dm_solver_time(s->ses),
                      dm_solver_y(s->ses), dm_solver_yp(s->ses), &values[i]))
      rc = dm_error_set(err, DM_ESOLVER,
                        "%s: output '%s' at t = %.9g s could not be "
                        "evaluated",
                        s->m->file, s->outputs[outputs[i]].path,
                        dm_solver_time(s->ses));
  }
  return rc;
}

double dm_sim_time(const dm_sim *s) {
  return s->ses ? dm_solver_time(s->ses) : s->opts.t0;
}

void dm_sim_stats_get(const dm_sim *s, dm_sim_stats *st) { *st = s->last; }

void dm_sim_reset(dm_sim *s) {
  dm_solver_end(s->ses);
  s->ses = NULL;
  s->restart = 0;
  memset(&s->last, 0, sizeof s->last);
}

/* ---- clones ---- */

int dm_sim_clone(const dm_sim *s, dm_sim **out, dm_error *err) {
  *out = NULL;
  dm_sim *c;
  int rc = s->text
               ? dm_sim_open_string(s->types, s->text, s->text_len, s->path,
                                    s->dir, &c, err)
               : dm_sim_open(s->types, s->path, (const char *const *)s->sets,
                             s->n_sets, &c, err);
  if (rc)
    return rc;
  c->opts = s->opts;
  for (size_t i = 0; !rc && i < s->n_params; i++) {
    int h;
    rc = dm_sim_param(c, s->params[i].path, &h, err);
    if (!rc)
      rc = dm_sim_set(c, h, dm_sim_get(s, (int)i), err);
  }
  for (size_t i = 0; !rc && i < s->n_inputs; i++) {
    const sim_input *in = &s->inputs[i];
    int h;
    rc = dm_sim_input(c, in->path, &h, err);
    if (!rc && in->spec == SIM_SPEC_SERIES)
      rc = dm_sim_set_input(c, h, in->t, in->v, in->n, in->interp, in->noise,
                            err);
    else if (!rc && in->spec == SIM_SPEC_LINEAR)
      rc = dm_sim_set_input_value(c, h, in->t_ref, in->value, in->rate, err);
    else if (!rc && in->spec == SIM_SPEC_SINE)
      rc = dm_sim_set_input_sine(c, h, in->rate, in->t_ref, in->noise,
                                 in->value, err);
  }
  for (size_t i = c->n_outputs; !rc && i < s->n_outputs; i++) {
    int h;
    rc = dm_sim_output(c, s->outputs[i].path, &h, err);
  }
  if (rc) {
    dm_sim_close(c);
    return rc;
  }
  c->restart = 0;
  *out = c;
  return DM_OK;
}

/* ---- pools ---- */

struct dm_sim_pool {
  size_t n;
  dm_sim **sims;
  unsigned char *busy;
  pthread_mutex_t lock;
  pthread_cond_t idle;
};

int dm_sim_pool_new(dm_sim *s, size_t copies, dm_sim_pool **out,
                    dm_error *err) {
  *out = NULL;
  dm_sim_pool *p = calloc(1, sizeof *p);
  size_t n = copies ? copies : 1;
  if (p) {
    p->sims = calloc(n, sizeof *p->sims);
    p->busy = calloc(n, 1);
  }
  if (!p || !p->sims || !p->busy) {
    if (p) {
      free(p->sims);
      free(p->busy);
    }
    free(p);
    dm_sim_close(s);
    return sim_oom(err);
  }
  pthread_mutex_init(&p->lock, NULL);
  pthread_cond_init(&p->idle, NULL);
  p->sims[0] = s;
  p->n = 1;
  int rc = DM_OK;
  while (!rc && p->n < n) {
    rc = dm_sim_clone(s, &p->sims[p->n], err);
    p->n += rc == DM_OK;
  }
  if (rc) {
    dm_sim_pool_free(p);
    return rc;
  }
  *out = p;
  return DM_OK;
}

dm_sim *dm_sim_pool_take(dm_sim_pool *p) {
  pthread_mutex_lock(&p->lock);
  for (;;) {
    for (size_t i = 0; i < p->n; i++)
      if (!p->busy[i]) {
        p->busy[i] = 1;
        pthread_mutex_unlock(&p->lock);
        return p->sims[i];
      }
    pthread_cond_wait(&p->idle, &p->lock);
  }
}

void dm_sim_pool_give(dm_sim_pool *p, dm_sim *s) {
  pthread_mutex_lock(&p->lock);
  for (size_t i = 0; i < p->n; i++)
    if (p->sims[i] == s)
      p->busy[i] = 0;
  pthread_cond_signal(&p->idle);
  pthread_mutex_unlock(&p->lock);
}

dm_sim *dm_sim_pool_at(dm_sim_pool *p, size_t i) {
  return i < p->n ? p->sims[i] : NULL;
}

size_t dm_sim_pool_size(const dm_sim_pool *p) { return p->n; }

void dm_sim_pool_free(dm_sim_pool *p) {
  if (!p)
    return;
  for (size_t i = 0; i < p->n; i++)
    dm_sim_close(p->sims[i]);
  pthread_mutex_destroy(&p->lock);
  pthread_cond_destroy(&p->idle);
  free(p->sims);
  free(p->busy);
  free(p);
}

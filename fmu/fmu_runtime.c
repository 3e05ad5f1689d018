/* The binary of a damperlab FMU (binaries/linux64/<modelIdentifier>.so):
 * FMI 2.0 for Co-Simulation on the prepared simulation (core/dm_sim.h).
 * One binary serves every exported model: fmi2Instantiate reads
 * resources/damperlab.yaml (fmu/fmu_desc.h) and opens the model it names.
 * Each instance owns its simulation (its own registry, model, solver):
 * nothing is shared between instances, so several run at once, also on
 * different threads (one thread per instance at a time).
 *
 * Inputs. A value set with fmi2SetReal holds from the communication point
 * it is set at. Its rate over the step that follows (the integrator sees
 * v(t) = value + rate (t - tc), and a position source differentiates it:
 * the rate is the stroke's velocity) is
 *   - the first derivative given with fmi2SetRealInputDerivatives for this
 *     communication point (canInterpolateInputs = true; higher orders are
 *     ignored: the interpolation is linear), else
 *   - the slope through the values at the last two communication points
 *     (extrapolated), else (the first step) 0: the value is held.
 * Holding every value would give a stroke that stands still within each
 * step and jumps at each communication point: a damper's force is its
 * velocity's, so a held stroke gives no damping force at all. The line
 * through the last two values is the stroke's velocity half a step late.
 *
 * Parameters (causality parameter, variability tunable) are set before
 * and during initialization and at communication points; a change between
 * steps keeps the state and takes effect from that point (dm_sim_set). */
#define DM_FMI2_EXPORT
#include "fmi2.h"

#include <ctype.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dm_builtin.h"
#include "dm_sim.h"
#include "fmu_desc.h"

typedef enum fmu_state {
  ST_INSTANTIATED,
  ST_INIT,       /* Initialization Mode */
  ST_STEP,       /* stepComplete */
  ST_FAILED,     /* stepFailed: fmi2DoStep returned fmi2Discard */
  ST_TERMINATED, /* fmi2Terminate */
  ST_ERROR       /* a computation failed: only reset and free */
} fmu_state;

static const char *const fmu_state_names[] = {
    "instantiated", "Initialization Mode", "stepComplete",
    "stepFailed",   "terminated",          "error"};

/* Log categories (modelDescription.xml's LogCategories, same order). */
enum {
  CAT_WARNING,
  CAT_DISCARD,
  CAT_ERROR,
  CAT_FATAL,
  CAT_EVENTS,
  CAT_ALL,
  N_CATS
};
static const char *const fmu_cats[N_CATS] = {
    "logStatusWarning", "logStatusDiscard", "logStatusError",
    "logStatusFatal",   "logEvents",        "logAll"};

typedef struct fmu_ivar {
  const fmu_var *d;
  int h;          /* dm_sim handle of its kind */
  long out;       /* outputs: index into the output cache */
  double value;   /* inputs: the value last set */
  double rate;    /* inputs: derivative given for the next step */
  int rate_given; /* ... and whether one was */
  double prev_v;  /* inputs: value at the last communication point */
  double prev_t;  /* ... and its time */
  int has_prev;
} fmu_ivar;

typedef struct fmu_inst {
  char *name;
  fmi2CallbackFunctions cb;
  int debug;     /* debug logging on */
  unsigned cats; /* categories of debug messages wanted */
  fmu_desc desc;
  double rtol, atol; /* the model's tolerances (restored by fmi2Reset) */
  dm_sim *sim;
  fmu_ivar *vars;
  size_t n_vars;
  /* value reference -> var index + 1, per base type */
  long *vr_map[2];
  size_t vr_len[2];
  int *out_h;
  double *out_v;
  size_t n_out;
  fmu_state st;
  int setup, stop_defined;
  double t0, t_stop, t; /* start time, stop time, where the slave is */
  int started, dirty;   /* dm_sim_start done; changed since */
  int terminated;       /* the slave wants to stop (after fmi2Discard) */
} fmu_inst;

/* ---- logging ---- */

static void fmu_emit(fmu_inst *c, fmi2Status status, const char *cat,
                     const char *msg) {
  if (!c->cb.logger)
    return;
  /* '#' introduces a value reference in FMI messages: escape it */
  size_t n = 0;
  for (const char *p = msg; *p; p++)
    n += *p == '#' ? 2 : 1;
  char *esc = malloc(n + 1);
  if (!esc) {
    c->cb.logger(c->cb.componentEnvironment, c->name, status, cat, "%s",
                 "out of memory");
    return;
  }
  char *q = esc;
  for (const char *p = msg; *p; p++) {
    if (*p == '#')
      *q++ = '#';
    *q++ = *p;
  }
  *q = '\0';
  c->cb.logger(c->cb.componentEnvironment, c->name, status, cat, "%s", esc);
  free(esc);
}

__attribute__((format(printf, 3, 4))) static fmi2Status
fmu_fail(fmu_inst *c, fmi2Status status, const char *fmt, ...) {
  char msg[4096];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(msg, sizeof msg, fmt, ap);
  va_end(ap);
  int cat = status == fmi2Warning   ? CAT_WARNING
            : status == fmi2Discard ? CAT_DISCARD
            : status == fmi2Fatal   ? CAT_FATAL
                                    : CAT_ERROR;
  /* errors, discards and warnings always reach the master's logger */
  fmu_emit(c, status, fmu_cats[cat], msg);
  return status;
}

__attribute__((format(printf, 3, 4))) static void
fmu_debug(fmu_inst *c, int cat, const char *fmt, ...) {
  if (!c->debug || !(c->cats & (1u << cat)))
    return;
  char msg[4096];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(msg, sizeof msg, fmt, ap);
  va_end(ap);
  fmu_emit(c, fmi2OK, fmu_cats[cat], msg);
}

/* The calling sequence: is fn allowed in the current state? */
static int fmu_allowed(fmu_inst *c, const char *fn, unsigned states) {
  if (states & (1u << c->st))
    return 1;
  fmu_fail(c, fmi2Error, "%s: not allowed in state %s", fn,
           fmu_state_names[c->st]);
  return 0;
}
#define S(x) (1u << (x))

/* ---- instantiation ---- */

static char *fmu_strdup(const char *s) {
  size_t n = strlen(s) + 1;
  char *d = malloc(n);
  if (d)
    memcpy(d, s, n);
  return d;
}

static int fmu_hex(int ch) {
  if (ch >= '0' && ch <= '9')
    return ch - '0';
  ch = tolower(ch);
  return ch >= 'a' && ch <= 'f' ? ch - 'a' + 10 : -1;
}

/* fmuResourceLocation, a file URI (RFC 3986: file:///abs, file:/abs or
 * file://localhost/abs, percent-encoded), as a directory path; a plain
 * absolute path is taken as it is. NULL with *why set otherwise. */
static char *fmu_uri_path(const char *uri, const char **why) {
  const char *p;
  if (strncmp(uri, "file:", 5) == 0) {
    p = uri + 5;
    if (strncmp(p, "//", 2) == 0) {
      p += 2;
      const char *slash = strchr(p, '/');
      if (!slash) {
        *why = "no path after the authority";
        return NULL;
      }
      size_t l = (size_t)(slash - p);
      if (l && !(l == 9 && strncmp(p, "localhost", 9) == 0)) {
        *why = "the host is not this machine (only local file URIs are "
               "supported)";
        return NULL;
      }
      p = slash;
    }
  } else if (uri[0] == '/') {
    p = uri;
  } else {
    *why = "not a file URI (file:///...)";
    return NULL;
  }
  if (p[0] != '/') {
    *why = "not an absolute path";
    return NULL;
  }
  char *out = malloc(strlen(p) + 1), *q = out;
  if (!out) {
    *why = "out of memory";
    return NULL;
  }
  for (; *p; p++) {
    if (*p == '%') {
      int hi = fmu_hex((unsigned char)p[1]),
          lo = hi < 0 ? -1 : fmu_hex((unsigned char)p[2]);
      if (hi < 0 || lo < 0 || (hi == 0 && lo == 0)) {
        free(out);
        *why = "a bad percent-encoding";
        return NULL;
      }
      *q++ = (char)(hi * 16 + lo);
      p += 2;
    } else if (*p == '?' || *p == '#') {
      break; /* query or fragment: not part of the path */
    } else {
      *q++ = *p;
    }
  }
  while (q > out + 1 && q[-1] == '/')
    q--;
  *q = '\0';
  return out;
}

static void fmu_free(fmu_inst *c) {
  if (!c)
    return;
  dm_sim_close(c->sim);
  fmu_desc_free(&c->desc);
  free(c->vars);
  free(c->vr_map[0]);
  free(c->vr_map[1]);
  free(c->out_h);
  free(c->out_v);
  free(c->name);
  free(c);
}

/* Inputs and parameters back to their start values, as instantiated. */
static int fmu_defaults(fmu_inst *c, dm_error *err) {
  double t0;
  dm_sim_get_time(c->sim, &t0, NULL, NULL);
  c->t0 = c->t = t0;
  int rc = dm_sim_set_tolerances(c->sim, c->rtol, c->atol, err);
  for (size_t i = 0; !rc && i < c->n_vars; i++) {
    fmu_ivar *v = &c->vars[i];
    v->rate_given = v->has_prev = 0;
    v->value = v->d->start;
    if (v->d->causality == FMU_INPUT)
      rc = dm_sim_set_input_value(c->sim, v->h, t0, v->value, 0.0, err);
    else if (v->d->causality == FMU_PARAMETER)
      rc = dm_sim_set(c->sim, v->h, v->d->start, err);
  }
  c->st = ST_INSTANTIATED;
  c->setup = c->stop_defined = c->started = c->dirty = c->terminated = 0;
  return rc;
}

static int fmu_vr_map(fmu_inst *c, dm_error *err) {
  for (int t = 0; t < 2; t++) {
    unsigned max = 0;
    int any = 0;
    for (size_t i = 0; i < c->n_vars; i++)
      if ((int)c->vars[i].d->type == t) {
        any = 1;
        max = c->vars[i].d->vr > max ? c->vars[i].d->vr : max;
      }
    if (!any)
      continue;
    if (max > 10u * (unsigned)c->n_vars + 1000u)
      return dm_error_set(err, DM_EINPUT,
                          "value reference %u is out of the descriptor's "
                          "range",
                          max);
    c->vr_len[t] = (size_t)max + 1;
    if (!(c->vr_map[t] = calloc(c->vr_len[t], sizeof *c->vr_map[t])))
      return dm_error_set(err, DM_ENOMEM, "out of memory");
    for (size_t i = 0; i < c->n_vars; i++)
      if ((int)c->vars[i].d->type == t) {
        long *slot = &c->vr_map[t][c->vars[i].d->vr];
        if (*slot)
          return dm_error_set(
              err, DM_EINPUT, "value reference %u of %s is also %s's",
              c->vars[i].d->vr, c->vars[i].d->path, c->vars[*slot - 1].d->path);
        *slot = (long)i + 1;
      }
  }
  return DM_OK;
}

static int fmu_open(fmu_inst *c, const char *dir, dm_error *err) {
  char path[4096];
  if (snprintf(path, sizeof path, "%s/%s", dir, FMU_DESC_FILE) >=
      (int)sizeof path)
    return dm_error_set(err, DM_EINPUT, "%s: path too long", dir);
  int rc = fmu_desc_read(path, &c->desc, err);
  c->rtol = c->desc.rtol;
  c->atol = c->desc.atol;
  return rc;
}

static int fmu_prepare(fmu_inst *c, const char *dir, dm_error *err) {
  char path[4096];
  if (snprintf(path, sizeof path, "%s/%s", dir, c->desc.model) >=
      (int)sizeof path)
    return dm_error_set(err, DM_EINPUT, "%s: path too long", dir);
  int rc =
      dm_sim_open(dm_builtin_register, path, (const char *const *)c->desc.sets,
                  c->desc.n_sets, &c->sim, err);
  if (rc)
    return rc;
  c->n_vars = c->desc.n_vars;
  c->vars = calloc(c->n_vars ? c->n_vars : 1, sizeof *c->vars);
  c->out_h = calloc(c->n_vars ? c->n_vars : 1, sizeof *c->out_h);
  c->out_v = calloc(c->n_vars ? c->n_vars : 1, sizeof *c->out_v);
  if (!c->vars || !c->out_h || !c->out_v)
    return dm_error_set(err, DM_ENOMEM, "out of memory");
  for (size_t i = 0; !rc && i < c->n_vars; i++) {
    fmu_ivar *v = &c->vars[i];
    v->d = &c->desc.vars[i];
    v->out = -1;
    switch (v->d->causality) {
    case FMU_INPUT:
      rc = dm_sim_input(c->sim, v->d->path, &v->h, err);
      break;
    case FMU_OUTPUT:
      rc = dm_sim_output(c->sim, v->d->path, &v->h, err);
      v->out = (long)c->n_out;
      c->out_h[c->n_out++] = v->h;
      break;
    case FMU_PARAMETER:
      rc = dm_sim_param(c->sim, v->d->path, &v->h, err);
      break;
    }
    if (!rc && v->d->type == FMU_INTEGER && v->d->causality != FMU_PARAMETER)
      rc = dm_error_set(err, DM_EINPUT, "%s: only parameters are Integer",
                        v->d->path);
  }
  if (!rc)
    rc = fmu_vr_map(c, err);
  if (!rc)
    rc = fmu_defaults(c, err);
  return rc;
}

fmi2Component fmi2Instantiate(fmi2String instanceName, fmi2Type fmuType,
                              fmi2String fmuGUID,
                              fmi2String fmuResourceLocation,
                              const fmi2CallbackFunctions *functions,
                              fmi2Boolean visible, fmi2Boolean loggingOn) {
  (void)visible; /* batch mode only: there is nothing to show */
  if (!functions)
    return NULL;
  fmu_inst *c = calloc(1, sizeof *c);
  if (!c)
    return NULL;
  c->cb = *functions;
  c->debug = loggingOn != fmi2False;
  c->cats = (1u << N_CATS) - 1;
  const char *name = instanceName ? instanceName : "";
  const char *p = name;
  while (*p && isspace((unsigned char)*p))
    p++;
  c->name = fmu_strdup(*p ? name : "damperlab");
  if (!c->name) {
    free(c);
    return NULL;
  }
  if (!*p) {
    fmu_fail(c, fmi2Error, "fmi2Instantiate: the instance name is empty");
    fmu_free(c);
    return NULL;
  }
  if (fmuType != fmi2CoSimulation) {
    fmu_fail(c, fmi2Error,
             "fmi2Instantiate: this FMU is for Co-Simulation only "
             "(fmi2CoSimulation); Model Exchange is not supported");
    fmu_free(c);
    return NULL;
  }
  if (!fmuGUID || !fmuResourceLocation) {
    fmu_fail(c, fmi2Error, "fmi2Instantiate: no %s given",
             fmuGUID ? "fmuResourceLocation" : "fmuGUID");
    fmu_free(c);
    return NULL;
  }
  const char *why = NULL;
  char *dir = fmu_uri_path(fmuResourceLocation, &why);
  if (!dir) {
    fmu_fail(c, fmi2Error, "fmi2Instantiate: fmuResourceLocation '%s': %s",
             fmuResourceLocation, why);
    fmu_free(c);
    return NULL;
  }
  dm_error err = {0};
  int rc = fmu_open(c, dir, &err);
  if (!rc && strcmp(c->desc.guid, fmuGUID) != 0) {
    fmu_fail(c, fmi2Error,
             "fmi2Instantiate: fmuGUID '%s' is not this FMU's '%s' (the "
             "modelDescription.xml and the resources are from different "
             "exports)",
             fmuGUID, c->desc.guid);
    free(dir);
    fmu_free(c);
    return NULL;
  }
  if (!rc)
    rc = fmu_prepare(c, dir, &err);
  free(dir);
  if (rc) {
    fmu_fail(c, fmi2Error, "fmi2Instantiate: %s", err.msg);
    fmu_free(c);
    return NULL;
  }
  fmu_debug(c, CAT_ALL, "instantiated %s: %zu variables", c->desc.model,
            c->n_vars);
  return c;
}

void fmi2FreeInstance(fmi2Component comp) { fmu_free(comp); }

const char *fmi2GetTypesPlatform(void) { return fmi2TypesPlatform; }

const char *fmi2GetVersion(void) { return fmi2Version; }

fmi2Status fmi2SetDebugLogging(fmi2Component comp, fmi2Boolean loggingOn,
                               size_t nCategories,
                               const fmi2String categories[]) {
  fmu_inst *c = comp;
  if (!c)
    return fmi2Error;
  unsigned cats = 0;
  for (size_t i = 0; i < nCategories; i++) {
    int k = 0;
    while (k < N_CATS && (!categories || !categories[i] ||
                          strcmp(categories[i], fmu_cats[k]) != 0))
      k++;
    if (k == N_CATS)
      return fmu_fail(c, fmi2Error,
                      "fmi2SetDebugLogging: unknown log category '%s'",
                      categories && categories[i] ? categories[i] : "(null)");
    cats |= k == CAT_ALL ? (1u << N_CATS) - 1 : 1u << k;
  }
  c->debug = loggingOn != fmi2False;
  c->cats = nCategories ? cats : (1u << N_CATS) - 1;
  return fmi2OK;
}

/* ---- initialization, termination, reset ---- */

fmi2Status fmi2SetupExperiment(fmi2Component comp, fmi2Boolean toleranceDefined,
                               fmi2Real tolerance, fmi2Real startTime,
                               fmi2Boolean stopTimeDefined, fmi2Real stopTime) {
  fmu_inst *c = comp;
  if (!c)
    return fmi2Error;
  if (!fmu_allowed(c, "fmi2SetupExperiment", S(ST_INSTANTIATED)))
    return fmi2Error;
  if (!isfinite(startTime))
    return fmu_fail(c, fmi2Error,
                    "fmi2SetupExperiment: startTime %g is not finite",
                    startTime);
  if (stopTimeDefined && !(stopTime >= startTime))
    return fmu_fail(c, fmi2Error,
                    "fmi2SetupExperiment: stopTime %g s is before startTime "
                    "%g s",
                    stopTime, startTime);
  dm_error err = {0};
  /* the integrator's relative tolerance, as the standard suggests */
  double rtol = toleranceDefined ? tolerance : c->rtol;
  if (dm_sim_set_tolerances(c->sim, rtol, c->atol, &err))
    return fmu_fail(c, fmi2Error, "fmi2SetupExperiment: tolerance: %s",
                    err.msg);
  c->t0 = c->t = startTime;
  c->stop_defined = stopTimeDefined != fmi2False;
  c->t_stop = stopTime;
  c->setup = 1;
  c->dirty = 1;
  return fmi2OK;
}

fmi2Status fmi2EnterInitializationMode(fmi2Component comp) {
  fmu_inst *c = comp;
  if (!c)
    return fmi2Error;
  if (!fmu_allowed(c, "fmi2EnterInitializationMode", S(ST_INSTANTIATED)))
    return fmi2Error;
  if (!c->setup)
    return fmu_fail(c, fmi2Error,
                    "fmi2EnterInitializationMode: call fmi2SetupExperiment "
                    "first (it gives the start time)");
  c->st = ST_INIT;
  return fmi2OK;
}

static fmi2Status fmu_read_outputs(fmu_inst *c, const char *fn) {
  dm_error err = {0};
  if (c->n_out && dm_sim_read(c->sim, c->out_h, c->n_out, c->out_v, &err))
    return fmu_fail(c, fmi2Error, "%s: %s", fn, err.msg);
  return fmi2OK;
}

/* The consistent initial point at t0 from the inputs and parameters as set
 * (again when something changed since). */
static fmi2Status fmu_start(fmu_inst *c, const char *fn) {
  if (c->started && !c->dirty)
    return fmi2OK;
  dm_error err = {0};
  int rc = DM_OK;
  for (size_t i = 0; !rc && i < c->n_vars; i++) {
    fmu_ivar *v = &c->vars[i];
    if (v->d->causality == FMU_INPUT)
      rc = dm_sim_set_input_value(c->sim, v->h, c->t0, v->value,
                                  v->rate_given ? v->rate : 0.0, &err);
  }
  if (!rc)
    rc = dm_sim_start(c->sim, c->t0, &err);
  if (rc) {
    c->st = ST_ERROR;
    return fmu_fail(c, fmi2Error, "%s: the initial point at t = %.9g s: %s", fn,
                    c->t0, err.msg);
  }
  c->started = 1;
  c->dirty = 0;
  c->t = c->t0;
  fmu_debug(c, CAT_ALL, "%s: consistent initial point at t = %.9g s", fn,
            c->t0);
  fmi2Status s = fmu_read_outputs(c, fn);
  if (s != fmi2OK)
    c->st = ST_ERROR;
  return s;
}

fmi2Status fmi2ExitInitializationMode(fmi2Component comp) {
  fmu_inst *c = comp;
  if (!c)
    return fmi2Error;
  if (!fmu_allowed(c, "fmi2ExitInitializationMode", S(ST_INIT)))
    return fmi2Error;
  fmi2Status s = fmu_start(c, "fmi2ExitInitializationMode");
  if (s == fmi2OK)
    c->st = ST_STEP;
  return s;
}

fmi2Status fmi2Terminate(fmi2Component comp) {
  fmu_inst *c = comp;
  if (!c)
    return fmi2Error;
  if (!fmu_allowed(c, "fmi2Terminate", S(ST_STEP) | S(ST_FAILED)))
    return fmi2Error;
  c->st = ST_TERMINATED;
  return fmi2OK;
}

fmi2Status fmi2Reset(fmi2Component comp) {
  fmu_inst *c = comp;
  if (!c)
    return fmi2Error;
  dm_sim_reset(c->sim);
  dm_error err = {0};
  if (fmu_defaults(c, &err)) {
    c->st = ST_ERROR;
    return fmu_fail(c, fmi2Error, "fmi2Reset: %s", err.msg);
  }
  return fmi2OK;
}

/* ---- values ---- */

static fmu_ivar *fmu_var_of(fmu_inst *c, fmu_type t, fmi2ValueReference vr,
                            const char *fn) {
  if (vr < c->vr_len[t] && c->vr_map[t][vr])
    return &c->vars[c->vr_map[t][vr] - 1];
  fmu_fail(c, fmi2Error, "%s: no %s variable has value reference %u", fn,
           fmu_type_name(t), vr);
  return NULL;
}

static fmi2Status fmu_get(fmu_inst *c, fmu_type t, const char *fn,
                          const fmi2ValueReference vr[], size_t nvr,
                          double *out) {
  if (!fmu_allowed(c, fn,
                   S(ST_INIT) | S(ST_STEP) | S(ST_FAILED) | S(ST_TERMINATED) |
                       S(ST_ERROR)))
    return fmi2Error;
  if (nvr && (!vr || !out))
    return fmu_fail(c, fmi2Error, "%s: a null array", fn);
  for (size_t i = 0; i < nvr; i++) {
    fmu_ivar *v = fmu_var_of(c, t, vr[i], fn);
    if (!v)
      return fmi2Error;
    switch (v->d->causality) {
    case FMU_INPUT:
      out[i] = v->value;
      break;
    case FMU_PARAMETER:
      out[i] = dm_sim_get(c->sim, v->h);
      break;
    case FMU_OUTPUT:
      if (c->st == ST_INIT) {
        fmi2Status s = fmu_start(c, fn);
        if (s != fmi2OK)
          return s;
      }
      out[i] = c->out_v[v->out];
      break;
    }
  }
  return fmi2OK;
}

static fmi2Status fmu_set(fmu_inst *c, fmu_type t, const char *fn,
                          const fmi2ValueReference vr[], size_t nvr,
                          const double *val) {
  if (!fmu_allowed(c, fn, S(ST_INSTANTIATED) | S(ST_INIT) | S(ST_STEP)))
    return fmi2Error;
  if (nvr && (!vr || !val))
    return fmu_fail(c, fmi2Error, "%s: a null array", fn);
  for (size_t i = 0; i < nvr; i++) {
    fmu_ivar *v = fmu_var_of(c, t, vr[i], fn);
    if (!v)
      return fmi2Error;
    if (!isfinite(val[i]))
      return fmu_fail(c, fmi2Error, "%s: %s = %g is not finite", fn, v->d->path,
                      val[i]);
    dm_error err = {0};
    switch (v->d->causality) {
    case FMU_OUTPUT:
      return fmu_fail(c, fmi2Error, "%s: %s is an output; it cannot be set", fn,
                      v->d->path);
    case FMU_INPUT:
      v->value = val[i];
      break;
    case FMU_PARAMETER:
      if (dm_sim_set(c->sim, v->h, val[i], &err))
        return fmu_fail(c, fmi2Error, "%s: %s", fn, err.msg);
      break;
    }
    c->dirty = 1;
  }
  return fmi2OK;
}

fmi2Status fmi2GetReal(fmi2Component comp, const fmi2ValueReference vr[],
                       size_t nvr, fmi2Real value[]) {
  return comp ? fmu_get(comp, FMU_REAL, "fmi2GetReal", vr, nvr, value)
              : fmi2Error;
}

fmi2Status fmi2SetReal(fmi2Component comp, const fmi2ValueReference vr[],
                       size_t nvr, const fmi2Real value[]) {
  return comp ? fmu_set(comp, FMU_REAL, "fmi2SetReal", vr, nvr, value)
              : fmi2Error;
}

fmi2Status fmi2GetInteger(fmi2Component comp, const fmi2ValueReference vr[],
                          size_t nvr, fmi2Integer value[]) {
  fmu_inst *c = comp;
  if (!c)
    return fmi2Error;
  if (nvr && !value)
    return fmu_fail(c, fmi2Error, "fmi2GetInteger: a null array");
  for (size_t i = 0; i < nvr; i++) {
    double d;
    fmi2Status s = fmu_get(c, FMU_INTEGER, "fmi2GetInteger", vr + i, 1, &d);
    if (s != fmi2OK)
      return s;
    value[i] = (fmi2Integer)d;
  }
  return fmi2OK;
}

fmi2Status fmi2SetInteger(fmi2Component comp, const fmi2ValueReference vr[],
                          size_t nvr, const fmi2Integer value[]) {
  fmu_inst *c = comp;
  if (!c)
    return fmi2Error;
  if (nvr && !value)
    return fmu_fail(c, fmi2Error, "fmi2SetInteger: a null array");
  for (size_t i = 0; i < nvr; i++) {
    double d = value[i];
    fmi2Status s = fmu_set(c, FMU_INTEGER, "fmi2SetInteger", vr + i, 1, &d);
    if (s != fmi2OK)
      return s;
  }
  return fmi2OK;
}

/* This FMU has no Boolean or String variables. */
static fmi2Status fmu_none(fmu_inst *c, const char *fn, const char *type,
                           const fmi2ValueReference vr[], size_t nvr) {
  if (!c)
    return fmi2Error;
  if (!nvr)
    return fmi2OK;
  return fmu_fail(c, fmi2Error, "%s: no %s variable has value reference %u", fn,
                  type, vr ? vr[0] : 0u);
}

fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[],
                          size_t nvr, fmi2Boolean value[]) {
  (void)value;
  return fmu_none(c, "fmi2GetBoolean", "Boolean", vr, nvr);
}

fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[],
                          size_t nvr, const fmi2Boolean value[]) {
  (void)value;
  return fmu_none(c, "fmi2SetBoolean", "Boolean", vr, nvr);
}

fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[],
                         size_t nvr, fmi2String value[]) {
  (void)value;
  return fmu_none(c, "fmi2GetString", "String", vr, nvr);
}

fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[],
                         size_t nvr, const fmi2String value[]) {
  (void)value;
  return fmu_none(c, "fmi2SetString", "String", vr, nvr);
}

/* ---- Co-Simulation ---- */

fmi2Status fmi2SetRealInputDerivatives(fmi2Component comp,
                                       const fmi2ValueReference vr[],
                                       size_t nvr, const fmi2Integer order[],
                                       const fmi2Real value[]) {
  fmu_inst *c = comp;
  const char *fn = "fmi2SetRealInputDerivatives";
  if (!c)
    return fmi2Error;
  if (!fmu_allowed(c, fn, S(ST_INSTANTIATED) | S(ST_INIT) | S(ST_STEP)))
    return fmi2Error;
  if (nvr && (!vr || !order || !value))
    return fmu_fail(c, fmi2Error, "%s: a null array", fn);
  for (size_t i = 0; i < nvr; i++) {
    fmu_ivar *v = fmu_var_of(c, FMU_REAL, vr[i], fn);
    if (!v)
      return fmi2Error;
    if (v->d->causality != FMU_INPUT)
      return fmu_fail(c, fmi2Error, "%s: %s is not an input", fn, v->d->path);
    if (order[i] < 1)
      return fmu_fail(c, fmi2Error,
                      "%s: %s: derivative order %d (the first is 1)", fn,
                      v->d->path, (int)order[i]);
    if (!isfinite(value[i]))
      return fmu_fail(c, fmi2Error, "%s: %s: derivative %g is not finite", fn,
                      v->d->path, value[i]);
    if (order[i] > 1) {
      fmu_debug(c, CAT_ALL,
                "%s: %s: derivative of order %d ignored (inputs are "
                "interpolated linearly)",
                fn, v->d->path, (int)order[i]);
      continue;
    }
    v->rate = value[i];
    v->rate_given = 1;
    if (c->st == ST_INIT)
      c->dirty = 1;
  }
  return fmi2OK;
}

fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c,
                                        const fmi2ValueReference vr[],
                                        size_t nvr, const fmi2Integer order[],
                                        fmi2Real value[]) {
  (void)vr;
  (void)order;
  (void)value;
  if (!c)
    return fmi2Error;
  if (!nvr)
    return fmi2OK;
  return fmu_fail(c, fmi2Error,
                  "fmi2GetRealOutputDerivatives: not supported "
                  "(maxOutputDerivativeOrder = 0)");
}

fmi2Status fmi2DoStep(fmi2Component comp, fmi2Real currentCommunicationPoint,
                      fmi2Real communicationStepSize,
                      fmi2Boolean noSetFMUStatePriorToCurrentPoint) {
  (void)noSetFMUStatePriorToCurrentPoint; /* no states are kept */
  fmu_inst *c = comp;
  const char *fn = "fmi2DoStep";
  if (!c)
    return fmi2Error;
  if (!fmu_allowed(c, fn, S(ST_STEP)))
    return fmi2Error;
  double tc = currentCommunicationPoint, h = communicationStepSize;
  if (!(h > 0) || !isfinite(h))
    return fmu_fail(c, fmi2Error,
                    "%s: communicationStepSize %g s must be positive", fn, h);
  if (!isfinite(tc) || fabs(tc - c->t) > 1e-9 * fmax(1.0, fabs(c->t)))
    return fmu_fail(c, fmi2Error,
                    "%s: currentCommunicationPoint %.17g s is not where the "
                    "slave is (t = %.17g s)",
                    fn, tc, c->t);
  double t1 = tc + h;
  if (c->stop_defined && t1 > c->t_stop + 1e-9 * fmax(1.0, fabs(c->t_stop)))
    return fmu_fail(c, fmi2Error,
                    "%s: a step to t = %.17g s goes past stopTime %.17g s", fn,
                    t1, c->t_stop);
  dm_error err = {0};
  int rc = DM_OK;
  for (size_t i = 0; !rc && i < c->n_vars; i++) {
    fmu_ivar *v = &c->vars[i];
    if (v->d->causality != FMU_INPUT)
      continue;
    double rate = 0.0;
    if (v->rate_given)
      rate = v->rate;
    else if (v->has_prev && tc > v->prev_t)
      rate = (v->value - v->prev_v) / (tc - v->prev_t);
    rc = dm_sim_set_input_value(c->sim, v->h, tc, v->value, rate, &err);
    v->prev_v = v->value;
    v->prev_t = tc;
    v->has_prev = 1;
    v->rate_given = 0;
  }
  if (rc) {
    c->st = ST_ERROR;
    return fmu_fail(c, fmi2Error, "%s: %s", fn, err.msg);
  }
  dm_sim_stats before, after;
  dm_sim_stats_get(c->sim, &before);
  rc = dm_sim_step(c->sim, t1, &err);
  dm_sim_stats_get(c->sim, &after);
  if (after.events > before.events)
    fmu_debug(c, CAT_EVENTS, "%s: %ld event(s) in (%.9g, %.9g] s", fn,
              after.events - before.events, tc, t1);
  if (rc) {
    double reached = dm_sim_time(c->sim);
    c->t = reached;
    if (rc == DM_ESOLVER && reached > tc) {
      /* a part of the step is computed: fmi2Discard, and the slave wants
       * to stop there (fmi2LastSuccessfulTime, fmi2Terminated) */
      c->st = ST_FAILED;
      c->terminated = 1;
      fmu_read_outputs(c, fn);
      return fmu_fail(c, fmi2Discard,
                      "%s from t = %.9g s to %.9g s stopped at t = %.9g s: %s",
                      fn, tc, t1, reached, err.msg);
    }
    c->st = ST_ERROR;
    return fmu_fail(c, fmi2Error, "%s from t = %.9g s to %.9g s: %s", fn, tc,
                    t1, err.msg);
  }
  c->t = t1;
  fmi2Status s = fmu_read_outputs(c, fn);
  if (s != fmi2OK)
    c->st = ST_ERROR;
  return s;
}

fmi2Status fmi2CancelStep(fmi2Component c) {
  if (!c)
    return fmi2Error;
  return fmu_fail(c, fmi2Error,
                  "fmi2CancelStep: no step is pending (fmi2DoStep runs "
                  "synchronously)");
}

fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind s,
                         fmi2Status *value) {
  (void)value;
  if (!c)
    return fmi2Error;
  return fmu_fail(c, fmi2Discard,
                  "fmi2GetStatus: status %d is not available (fmi2DoStep "
                  "never returns fmi2Pending)",
                  (int)s);
}

fmi2Status fmi2GetRealStatus(fmi2Component comp, const fmi2StatusKind s,
                             fmi2Real *value) {
  fmu_inst *c = comp;
  if (!c)
    return fmi2Error;
  if (s == fmi2LastSuccessfulTime && value) {
    *value = c->t;
    return fmi2OK;
  }
  return fmu_fail(c, fmi2Discard,
                  "fmi2GetRealStatus: status %d is not available", (int)s);
}

fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind s,
                                fmi2Integer *value) {
  (void)value;
  if (!c)
    return fmi2Error;
  return fmu_fail(c, fmi2Discard,
                  "fmi2GetIntegerStatus: status %d is not available", (int)s);
}

fmi2Status fmi2GetBooleanStatus(fmi2Component comp, const fmi2StatusKind s,
                                fmi2Boolean *value) {
  fmu_inst *c = comp;
  if (!c)
    return fmi2Error;
  if (s == fmi2Terminated && value) {
    *value = c->terminated ? fmi2True : fmi2False;
    return fmi2OK;
  }
  return fmu_fail(c, fmi2Discard,
                  "fmi2GetBooleanStatus: status %d is not available", (int)s);
}

fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind s,
                               fmi2String *value) {
  (void)value;
  if (!c)
    return fmi2Error;
  return fmu_fail(c, fmi2Discard,
                  "fmi2GetStringStatus: status %d is not available", (int)s);
}

/* ---- not supported (declared so in modelDescription.xml) ---- */

static fmi2Status fmu_no_state(fmi2Component c, const char *fn) {
  if (!c)
    return fmi2Error;
  return fmu_fail(c, fmi2Error,
                  "%s: not supported (canGetAndSetFMUstate = false)", fn);
}

fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate *state) {
  (void)state;
  return fmu_no_state(c, "fmi2GetFMUstate");
}

fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate state) {
  (void)state;
  return fmu_no_state(c, "fmi2SetFMUstate");
}

fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate *state) {
  if (!state || !*state)
    return fmi2OK; /* nothing to free */
  return fmu_no_state(c, "fmi2FreeFMUstate");
}

fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate state,
                                      size_t *size) {
  (void)state;
  (void)size;
  return fmu_no_state(c, "fmi2SerializedFMUstateSize");
}

fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate state,
                                 fmi2Byte serializedState[], size_t size) {
  (void)state;
  (void)serializedState;
  (void)size;
  return fmu_no_state(c, "fmi2SerializeFMUstate");
}

fmi2Status fmi2DeSerializeFMUstate(fmi2Component c,
                                   const fmi2Byte serializedState[],
                                   size_t size, fmi2FMUstate *state) {
  (void)serializedState;
  (void)size;
  (void)state;
  return fmu_no_state(c, "fmi2DeSerializeFMUstate");
}

fmi2Status fmi2GetDirectionalDerivative(fmi2Component c,
                                        const fmi2ValueReference vUnknown_ref[],
                                        size_t nUnknown,
                                        const fmi2ValueReference vKnown_ref[],
                                        size_t nKnown, const fmi2Real dvKnown[],
                                        fmi2Real dvUnknown[]) {
  (void)vUnknown_ref;
  (void)nUnknown;
  (void)vKnown_ref;
  (void)nKnown;
  (void)dvKnown;
  (void)dvUnknown;
  if (!c)
    return fmi2Error;
  return fmu_fail(c, fmi2Error,
                  "fmi2GetDirectionalDerivative: not supported "
                  "(providesDirectionalDerivative = false)");
}

/* The FMU of the monotube imported by a small master (tests/fmu/
 * fmu_master.c) in the standard's calling sequence: instantiate, set up
 * the experiment, initialize, then per communication step set the stroke
 * x(t) = 25 mm sin(2 pi 1.91 t) (with its rate, or without), fmi2DoStep,
 * read the force; terminate, free. Compared with `damper run` on the same
 * sine; two instances at once (with different bleed settings, each equal
 * to its own run, also on two threads); fmi2Reset; a tunable parameter
 * changed between steps; a solver failure inside a step (fmi2Discard);
 * the errors the master is told about.
 *   test_fmu DAMPER ROOT */
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dm_csv.h"
#include "dm_test.h"
#include "fmu_master.h"

static const char *damper, *root;
static char work[4096];

#define AMP 0.025
#define FREQ 1.91
#define T_END 0.8

/* damper fmu MODEL -o WORK/NAME ARGS; 0 on success */
static int export_fmu(const char *name, const char *args) {
  char cmd[8192];
  snprintf(cmd, sizeof cmd,
           "'%s' fmu '%s/models/monotube.yaml' -q -o '%s/%s' %s", damper, root,
           work, name, args);
  int rc = fm_system(cmd);
  CHECK(rc == 0, "%s: exit %d", cmd, rc);
  return rc;
}

typedef struct series {
  size_t n;
  double t[4096], F[4096], xf[4096];
} series;

static double rms_diff(const series *a, const series *b) {
  double e = 0;
  size_t n = a->n < b->n ? a->n : b->n;
  for (size_t i = 0; i < n; i++)
    e += (a->F[i] - b->F[i]) * (a->F[i] - b->F[i]);
  return a->n == b->n && n ? sqrt(e / (double)n) : INFINITY;
}

static double max_diff(const series *a, const series *b) {
  double d = a->n == b->n ? 0 : INFINITY;
  for (size_t i = 0; i < a->n && i < b->n; i++)
    d = fmax(d, fmax(fabs(a->F[i] - b->F[i]), fabs(a->xf[i] - b->xf[i])));
  return d;
}

static double range(const series *a) {
  double lo = INFINITY, hi = -INFINITY;
  for (size_t i = 0; i < a->n; i++) {
    lo = fmin(lo, a->F[i]);
    hi = fmax(hi, a->F[i]);
  }
  return hi - lo;
}

/* `damper run` of the monotube (its own sine stroke) to T_END, every ms */
static int reference(const char *sets, series *r) {
  char cmd[8192], csv_path[4200];
  snprintf(csv_path, sizeof csv_path, "%s/ref.csv", work);
  snprintf(cmd, sizeof cmd,
           "'%s' run '%s/models/monotube.yaml' -q --set solver.t_end=%g %s "
           "-o '%s'",
           damper, root, T_END, sets, csv_path);
  int rc = fm_system(cmd);
  CHECK(rc == 0, "%s: exit %d", cmd, rc);
  if (rc)
    return rc;
  dm_csv csv;
  dm_error err = {0};
  size_t ct, cf, cx;
  rc = dm_csv_read(csv_path, &csv, &err);
  if (!rc)
    rc = dm_csv_find(&csv, "time", &ct, &err);
  if (!rc)
    rc = dm_csv_find(&csv, "dyno.F", &cf, &err);
  if (!rc)
    rc = dm_csv_find(&csv, "floating.a.x", &cx, &err);
  CHECK(rc == 0, "%s", err.msg);
  r->n = 0;
  for (size_t i = 0; !rc && i < csv.n_rows && i < 4096; i++) {
    r->t[i] = csv.data[i * csv.n_cols + ct];
    r->F[i] = csv.data[i * csv.n_cols + cf];
    r->xf[i] = csv.data[i * csv.n_cols + cx];
    r->n++;
  }
  dm_csv_free(&csv);
  return rc;
}

typedef struct master {
  fm_fmu *f;
  fmi2Component c;
  double h;  /* communication step */
  int steps; /* per ms */
  int rates; /* give the stroke's rate with fmi2SetRealInputDerivatives */
  double clicks;
  /* a tunable parameter changed at a communication point */
  double change_t;
  const char *change_name;
  double change_value;
  /* a glitch of the dyno: this rate at one communication point */
  double spike_t, spike_rate;
  unsigned vr_x, vr_F, vr_xf, vr_clicks;
  series out;
  int failed;
  fmi2Status last;
} master;

static unsigned vr_of(const fm_fmu *f, const char *name) {
  const fm_var *v = fm_find(f, name);
  CHECK(v != NULL, "no variable %s in modelDescription.xml", name);
  return v ? v->vr : 0;
}

static void master_init(master *m, fm_fmu *f, fmi2Component c, double h) {
  memset(m, 0, sizeof *m);
  m->f = f;
  m->c = c;
  m->h = h;
  m->steps = (int)lround(1e-3 / h);
  m->rates = 1;
  m->clicks = 10;
  m->change_t = -1;
  m->spike_t = -1;
  m->vr_x = vr_of(f, "stroke");
  m->vr_F = vr_of(f, "dyno.F");
  m->vr_xf = vr_of(f, "floating.a.x");
  const fm_var *b = fm_find(f, "bleed.clicks");
  m->vr_clicks = b ? b->vr : ~0u;
}

static int master_keep(master *m, double t) {
  fmi2ValueReference vr[2] = {m->vr_F, m->vr_xf};
  double v[2];
  if (m->f->getReal(m->c, vr, 2, v) != fmi2OK)
    return -1;
  size_t i = m->out.n++;
  m->out.t[i] = t;
  m->out.F[i] = v[0];
  m->out.xf[i] = v[1];
  return 0;
}

static void master_input(master *m, double t) {
  double w = 2 * M_PI * FREQ, x = AMP * sin(w * t), v = AMP * w * cos(w * t);
  if (fabs(t - m->spike_t) < 1e-12)
    v = m->spike_rate;
  fmi2Integer order = 1;
  m->f->setReal(m->c, &m->vr_x, 1, &x);
  if (m->rates)
    m->f->setRealInputDerivatives(m->c, &m->vr_x, 1, &order, &v);
}

/* Up to initialization (the standard's order: start values, setup,
 * initialization mode, inputs at the start time, exit). */
static int master_start(master *m) {
  fm_fmu *f = m->f;
  if ((m->vr_clicks != ~0u &&
       f->setReal(m->c, &m->vr_clicks, 1, &m->clicks) != fmi2OK) ||
      f->setupExperiment(m->c, fmi2False, 0, 0.0, fmi2True, T_END) != fmi2OK ||
      f->enterInitializationMode(m->c) != fmi2OK)
    return -1;
  master_input(m, 0.0);
  if (f->exitInitializationMode(m->c) != fmi2OK)
    return -1;
  m->out.n = 0;
  return master_keep(m, 0.0);
}

/* Communication step k (from k h to (k + 1) h). */
static int master_step(master *m, int k) {
  double tc = m->h * k;
  if (m->change_name && fabs(tc - m->change_t) < 1e-12) {
    const fm_var *v = fm_find(m->f, m->change_name);
    if (!v || m->f->setReal(m->c, &v->vr, 1, &m->change_value) != fmi2OK)
      return -1;
  }
  master_input(m, tc);
  m->last = m->f->doStep(m->c, tc, m->h, fmi2True);
  if (m->last != fmi2OK)
    return -1;
  if ((k + 1) % m->steps == 0)
    return master_keep(m, m->h * (k + 1));
  return 0;
}

static int master_run(master *m) {
  if (master_start(m))
    return m->failed = 1, -1;
  int n = (int)lround(T_END / m->h);
  for (int k = 0; k < n; k++)
    if (master_step(m, k))
      return m->failed = 1, -1;
  return m->f->terminate(m->c) == fmi2OK ? 0 : -1;
}

static fmi2Component instantiate(fm_fmu *f, const char *name, fm_log *lg,
                                 fmi2CallbackFunctions *cb) {
  *cb = fm_callbacks(lg);
  fmi2Component c = f->instantiate(name, fmi2CoSimulation, f->guid, f->uri, cb,
                                   fmi2False, fmi2False);
  CHECK(c != NULL, "fmi2Instantiate %s: %s", name, lg->last);
  return c;
}

/* One run of its own instance, freed after. */
static int single(fm_fmu *f, double h, int rates, double clicks, series *out) {
  fm_log lg = {0};
  fmi2CallbackFunctions cb;
  fmi2Component c = instantiate(f, "single", &lg, &cb);
  if (!c)
    return -1;
  master m;
  master_init(&m, f, c, h);
  m.rates = rates;
  m.clicks = clicks;
  int rc = master_run(&m);
  CHECK(rc == 0, "run (h %g, rates %d, clicks %g): %s", h, rates, clicks,
        lg.last);
  *out = m.out;
  f->freeInstance(c);
  return rc;
}

static void test_description(fm_fmu *f) {
  CHECK(strcmp(f->fmi_version, "2.0") == 0, "fmiVersion %s", f->fmi_version);
  CHECK(strcmp(f->id, "monotube") == 0, "modelIdentifier %s", f->id);
  CHECK(strlen(f->guid) == 38 && f->guid[0] == '{', "guid %s", f->guid);
  CHECK(strcmp(f->getTypesPlatform(), "default") == 0, "%s",
        f->getTypesPlatform());
  CHECK(strcmp(f->getVersion(), "2.0") == 0, "%s", f->getVersion());
  const fm_var *x = fm_find(f, "stroke"), *F = fm_find(f, "dyno.F"),
               *b = fm_find(f, "bleed.clicks");
  CHECK(x && strcmp(x->causality, "input") == 0 && strcmp(x->type, "Real") == 0,
        "stroke");
  CHECK(F && strcmp(F->causality, "output") == 0, "dyno.F");
  CHECK(b && strcmp(b->causality, "parameter") == 0, "bleed.clicks");
  CHECK(f->n_vars == 1 + 13 + 2, "%zu variables", f->n_vars);
  for (size_t i = 0; i < f->n_vars; i++)
    for (size_t j = 0; j < i; j++)
      CHECK(!(f->vars[i].vr == f->vars[j].vr &&
              strcmp(f->vars[i].type, f->vars[j].type) == 0),
            "value reference %u of %s and %s", f->vars[i].vr, f->vars[i].name,
            f->vars[j].name);
}

/* The force against `damper run` on the same sine: RMS over 0..0.8 s. */
static void test_accuracy(fm_fmu *f, const series *ref, double *rms_out) {
  double rng = range(ref);
  series s;
  double rms[3];
  const struct {
    double h;
    int rates;
  } cases[3] = {{1e-3, 1}, {2.5e-4, 1}, {1e-3, 0}};
  for (int i = 0; i < 3; i++) {
    if (single(f, cases[i].h, cases[i].rates, 10, &s))
      return;
    CHECK(s.n == ref->n, "%zu samples, %zu in the reference", s.n, ref->n);
    rms[i] = rms_diff(&s, ref);
  }
  printf("FMU against damper run, force RMS (range %.4g N): rate given "
         "%.3g N at 1 ms, %.3g N at 0.25 ms; rate extrapolated %.3g N at "
         "1 ms\n",
         rng, rms[0], rms[1], rms[2]);
  /* first order in the step: a quarter of the step, about a quarter of
   * the error (measured 9.9 N, 2.9 N and 34.5 N of 1366 N: the slope
   * through the last two values is the velocity half a step late) */
  CHECK(rms[0] < 0.01 * rng, "rate given, 1 ms: RMS %g N of %g N", rms[0], rng);
  CHECK(rms[1] < 0.4 * rms[0], "rate given, 0.25 ms: RMS %g N, 1 ms %g N",
        rms[1], rms[0]);
  CHECK(rms[2] < 0.03 * rng && rms[2] > rms[0],
        "rate extrapolated, 1 ms: RMS %g N of %g N", rms[2], rng);
  memcpy(rms_out, rms, sizeof rms);
}

/* A vehicle's dampers: two instances of one FMU stepped in turn, with
 * different bleed settings, each equal to its own run. */
static void test_two_instances(fm_fmu *f, const series *ref20) {
  series one[2];
  double clicks[2] = {10, 20};
  for (int i = 0; i < 2; i++)
    if (single(f, 1e-3, 1, clicks[i], &one[i]))
      return;
  fm_log lg[2];
  memset(lg, 0, sizeof lg);
  fmi2CallbackFunctions cb[2];
  master m[2];
  fmi2Component c[2];
  for (int i = 0; i < 2; i++) {
    c[i] = instantiate(f, i ? "rear" : "front", &lg[i], &cb[i]);
    if (!c[i])
      return;
    master_init(&m[i], f, c[i], 1e-3);
    m[i].clicks = clicks[i];
    CHECK(master_start(&m[i]) == 0, "start %d: %s", i, lg[i].last);
  }
  int n = (int)lround(T_END / 1e-3);
  for (int k = 0; k < n; k++)
    for (int i = 0; i < 2; i++)
      if (!m[i].failed && master_step(&m[i], k)) {
        m[i].failed = 1;
        CHECK(0, "instance %d, step %d: %s", i, k, lg[i].last);
      }
  for (int i = 0; i < 2; i++) {
    CHECK(max_diff(&m[i].out, &one[i]) == 0,
          "instance %d (clicks %g) differs from its own run by %g", i,
          clicks[i], max_diff(&m[i].out, &one[i]));
    f->terminate(c[i]);
    f->freeInstance(c[i]);
  }
  double d = 0;
  for (size_t i = 0; i < one[0].n && i < one[1].n; i++)
    d = fmax(d, fabs(one[0].F[i] - one[1].F[i]));
  printf("bleed 10 and 20 clicks: forces differ by up to %.4g N (range "
         "%.4g N)\n",
         d, range(&one[0]));
  CHECK(d > 0.01 * range(&one[0]), "clicks 10 and 20 differ by %g N only", d);
  /* and the one at 20 clicks is `damper run --set bleed.clicks=20` */
  CHECK(rms_diff(&one[1], ref20) < 0.01 * range(ref20),
        "20 clicks: RMS %g N against damper run", rms_diff(&one[1], ref20));
}

typedef struct thread_job {
  fm_fmu *f;
  double clicks;
  series out;
  int rc;
} thread_job;

static void *thread_run(void *p) {
  thread_job *j = p;
  fm_log lg = {0};
  fmi2CallbackFunctions cb = fm_callbacks(&lg);
  fmi2Component c = j->f->instantiate("thread", fmi2CoSimulation, j->f->guid,
                                      j->f->uri, &cb, fmi2False, fmi2False);
  j->rc = -1;
  if (!c)
    return NULL;
  master m;
  master_init(&m, j->f, c, 1e-3);
  m.clicks = j->clicks;
  j->rc = master_run(&m);
  j->out = m.out;
  j->f->freeInstance(c);
  return NULL;
}

/* The same on two threads at once. */
static void test_threads(fm_fmu *f) {
  static thread_job jobs[2];
  static series one[2];
  pthread_t th[2];
  for (int i = 0; i < 2; i++) {
    jobs[i] = (thread_job){.f = f, .clicks = i ? 20 : 10};
    if (single(f, 1e-3, 1, jobs[i].clicks, &one[i]))
      return;
  }
  for (int i = 0; i < 2; i++)
    pthread_create(&th[i], NULL, thread_run, &jobs[i]);
  for (int i = 0; i < 2; i++) {
    pthread_join(th[i], NULL);
    CHECK(jobs[i].rc == 0, "thread %d failed", i);
    CHECK(max_diff(&jobs[i].out, &one[i]) == 0,
          "thread %d differs from its own run by %g", i,
          max_diff(&jobs[i].out, &one[i]));
  }
}

/* fmi2Reset, then the same run again: the same numbers. */
static void test_reset(fm_fmu *f) {
  fm_log lg = {0};
  fmi2CallbackFunctions cb;
  fmi2Component c = instantiate(f, "reset", &lg, &cb);
  if (!c)
    return;
  master m;
  master_init(&m, f, c, 1e-3);
  m.clicks = 25;
  CHECK(master_run(&m) == 0, "%s", lg.last);
  series first = m.out;
  CHECK(f->reset(c) == fmi2OK, "%s", lg.last);
  /* the parameter is back at its start value */
  double clicks = -1;
  f->enterInitializationMode(c); /* not allowed before setup: refused */
  CHECK(lg.status == fmi2Error && strstr(lg.last, "fmi2SetupExperiment"), "%s",
        lg.last);
  f->setupExperiment(c, fmi2False, 0, 0, fmi2False, 0);
  f->enterInitializationMode(c);
  f->getReal(c, &m.vr_clicks, 1, &clicks);
  CHECK(clicks == 10, "after fmi2Reset, bleed.clicks %g (start 10)", clicks);
  f->reset(c);
  CHECK(master_run(&m) == 0, "%s", lg.last);
  CHECK(max_diff(&first, &m.out) == 0, "after fmi2Reset: differs by %g",
        max_diff(&first, &m.out));
  f->freeInstance(c);
}

/* A tunable parameter set between steps: the same run until then, another
 * force after (the bleed opened from 10 to 40 clicks at 0.4 s). */
static void test_tunable(fm_fmu *f, const series *base) {
  fm_log lg = {0};
  fmi2CallbackFunctions cb;
  fmi2Component c = instantiate(f, "tunable", &lg, &cb);
  if (!c)
    return;
  master m;
  master_init(&m, f, c, 1e-3);
  m.change_t = 0.4;
  m.change_name = "bleed.clicks";
  m.change_value = 40;
  CHECK(master_run(&m) == 0, "%s", lg.last);
  double before = 0, after = 0;
  for (size_t i = 0; i < m.out.n && i < base->n; i++) {
    double d = fabs(m.out.F[i] - base->F[i]);
    if (m.out.t[i] <= 0.4 + 1e-9)
      before = fmax(before, d);
    else
      after = fmax(after, d);
  }
  CHECK(before == 0, "before the change: differs by %g N", before);
  CHECK(after > 20, "after the bleed opened: %g N only", after);
  printf("bleed opened from 10 to 40 clicks at 0.4 s: the force changes by "
         "up to %.4g N after, %g N before\n",
         after, before);
  f->freeInstance(c);
}

static void expect_error(fm_log *lg, fmi2Status got, fmi2Status want,
                         const char *what, const char *needle) {
  CHECK(got == want, "%s: status %d, expected %d", what, (int)got, (int)want);
  CHECK(strstr(lg->last, needle) != NULL, "%s: message '%s' lacks '%s'", what,
        lg->last, needle);
}

static void test_errors(fm_fmu *f) {
  fm_log lg = {0};
  fmi2CallbackFunctions cb = fm_callbacks(&lg);
  /* instantiation refused, with the reason */
  CHECK(!f->instantiate("x", fmi2CoSimulation,
                        "{00000000-0000-0000-0000-000000000000}", f->uri, &cb,
                        fmi2False, fmi2False),
        "a wrong GUID is accepted");
  CHECK(strstr(lg.last, "fmuGUID") && strstr(lg.last, f->guid), "%s", lg.last);
  CHECK(!f->instantiate("x", fmi2ModelExchange, f->guid, f->uri, &cb, fmi2False,
                        fmi2False),
        "Model Exchange is accepted");
  CHECK(strstr(lg.last, "Model Exchange"), "%s", lg.last);
  CHECK(!f->instantiate("x", fmi2CoSimulation, f->guid, "http://x/res", &cb,
                        fmi2False, fmi2False),
        "an http URI is accepted");
  CHECK(strstr(lg.last, "http://x/res"), "%s", lg.last);
  CHECK(!f->instantiate("x", fmi2CoSimulation, f->guid, "file:///nonexistent",
                        &cb, fmi2False, fmi2False),
        "a missing resources directory is accepted");
  CHECK(strstr(lg.last, "/nonexistent/damperlab.yaml"), "%s", lg.last);
  CHECK(!f->instantiate(" ", fmi2CoSimulation, f->guid, f->uri, &cb, fmi2False,
                        fmi2False),
        "an empty instance name is accepted");
  /* the resources as a percent-encoded URI without authority */
  char uri[4400];
  snprintf(uri, sizeof uri, "file:%s/resource%%73/", f->dir);
  fmi2Component c = f->instantiate("c", fmi2CoSimulation, f->guid, uri, &cb,
                                   fmi2False, fmi2True);
  CHECK(c != NULL, "%s: %s", uri, lg.last);
  if (!c)
    return;
  unsigned vr_x = vr_of(f, "stroke"), vr_F = vr_of(f, "dyno.F"),
           vr_b = vr_of(f, "bleed.clicks");
  double v = 0;
  expect_error(&lg, f->getReal(c, &vr_F, 1, &v), fmi2Error,
               "fmi2GetReal before initialization", "not allowed");
  expect_error(&lg, f->doStep(c, 0, 1e-3, fmi2True), fmi2Error,
               "fmi2DoStep before initialization", "not allowed in state");
  double bad = -1;
  expect_error(&lg, f->setReal(c, &vr_b, 1, &bad), fmi2Error,
               "bleed.clicks = -1", "clicks");
  expect_error(&lg, f->setReal(c, &vr_F, 1, &bad), fmi2Error,
               "setting an output", "dyno.F is an output");
  unsigned nope = 9999;
  expect_error(&lg, f->setReal(c, &nope, 1, &bad), fmi2Error,
               "an unknown value reference", "value reference 9999");
  fmi2Boolean b = 0;
  expect_error(&lg, f->getBoolean(c, &vr_x, 1, &b), fmi2Error, "fmi2GetBoolean",
               "no Boolean variable");
  fmi2String cats[] = {"logNothing"};
  expect_error(&lg, f->setDebugLogging(c, fmi2True, 1, cats), fmi2Error,
               "an unknown log category", "logNothing");
  fmi2String all[] = {"logAll"};
  CHECK(f->setDebugLogging(c, fmi2True, 1, all) == fmi2OK, "%s", lg.last);
  fmi2FMUstate st = NULL;
  expect_error(&lg, f->getFMUstate(c, &st), fmi2Error, "fmi2GetFMUstate",
               "canGetAndSetFMUstate = false");
  CHECK(f->freeFMUstate(c, &st) == fmi2OK, "fmi2FreeFMUstate(NULL)");
  f->setupExperiment(c, fmi2True, 1e-6, 0, fmi2True, 0.01);
  f->enterInitializationMode(c);
  /* outputs are computed in Initialization Mode */
  CHECK(f->getReal(c, &vr_F, 1, &v) == fmi2OK && isfinite(v), "%s", lg.last);
  CHECK(strstr(lg.last, "consistent initial point"), "debug log: %s", lg.last);
  f->exitInitializationMode(c);
  fmi2Integer order = 2;
  double acc = 1;
  CHECK(f->setRealInputDerivatives(c, &vr_x, 1, &order, &acc) == fmi2OK,
        "a second derivative: %s", lg.last);
  order = 0;
  expect_error(&lg, f->setRealInputDerivatives(c, &vr_x, 1, &order, &acc),
               fmi2Error, "derivative order 0", "order 0");
  order = 1;
  expect_error(&lg, f->getRealOutputDerivatives(c, &vr_F, 1, &order, &v),
               fmi2Error, "fmi2GetRealOutputDerivatives",
               "maxOutputDerivativeOrder = 0");
  expect_error(&lg, f->doStep(c, 0.5, 1e-3, fmi2True), fmi2Error,
               "a step from elsewhere", "currentCommunicationPoint 0.5");
  expect_error(&lg, f->doStep(c, 0, -1e-3, fmi2True), fmi2Error,
               "a negative step", "must be positive");
  expect_error(&lg, f->doStep(c, 0, 0.02, fmi2True), fmi2Error,
               "a step past stopTime", "past stopTime");
  CHECK(f->doStep(c, 0, 5e-3, fmi2True) == fmi2OK, "%s", lg.last);
  fmi2Status ds;
  expect_error(&lg, f->getStatus(c, fmi2DoStepStatus, &ds), fmi2Discard,
               "fmi2GetStatus", "not available");
  double t = 0;
  CHECK(f->getRealStatus(c, fmi2LastSuccessfulTime, &t) == fmi2OK &&
            fabs(t - 5e-3) < 1e-15,
        "fmi2LastSuccessfulTime %g", t);
  expect_error(&lg, f->cancelStep(c), fmi2Error, "fmi2CancelStep",
               "no step is pending");
  CHECK(f->terminate(c) == fmi2OK, "%s", lg.last);
  CHECK(f->getReal(c, &vr_F, 1, &v) == fmi2OK, "after fmi2Terminate: %s",
        lg.last);
  expect_error(&lg, f->doStep(c, 5e-3, 1e-3, fmi2True), fmi2Error,
               "fmi2DoStep after fmi2Terminate", "terminated");
  f->freeInstance(c);
  f->freeInstance(NULL);
}

/* A solver failure inside a step: fmi2Discard, the time reached, the
 * message naming time and component. The FMU allows 400 internal steps
 * per communication step (the sine needs at most about 300, in the first
 * step); the dyno's glitch at 0.1 s (60 m/s for a millisecond) needs more
 * than 1000 in one of the steps after it. */
static void test_discard(void) {
  if (export_fmu("fail.fmu", "--set solver.max_steps=400"))
    return;
  char path[4200], why[4096];
  snprintf(path, sizeof path, "%s/fail.fmu", work);
  fm_fmu f;
  if (fm_open(&f, path, why, sizeof why)) {
    CHECK(0, "%s", why);
    fm_close(&f);
    return;
  }
  fm_log lg = {0};
  fmi2CallbackFunctions cb;
  fmi2Component c = instantiate(&f, "fail", &lg, &cb);
  if (c) {
    master m;
    master_init(&m, &f, c, 1e-3);
    m.spike_t = 0.1;
    m.spike_rate = 60;
    int rc = master_run(&m);
    CHECK(rc != 0 && m.last == fmi2Discard, "status %d: %s", (int)m.last,
          lg.last);
    CHECK(m.out.n > 100 && m.out.n < 120, "failed after %zu ms", m.out.n);
    double t = -1;
    fmi2Boolean term = 0;
    f.getRealStatus(c, fmi2LastSuccessfulTime, &t);
    f.getBooleanStatus(c, fmi2Terminated, &term);
    double tc = m.h * (double)(m.out.n ? m.out.n - 1 : 0);
    CHECK(t > tc && t < tc + m.h, "stopped at %g s, step from %g s", t, tc);
    CHECK(term == fmi2True, "fmi2Terminated not set");
    CHECK(strstr(lg.last, "fmi2DoStep from t = ") &&
              strstr(lg.last, "failed at t = ") &&
              strstr(lg.last, "at component"),
          "%s", lg.last);
    printf("solver failure inside a step: fmi2Discard at t = %.6g s: %.160s"
           "...\n",
           t, lg.last);
    CHECK(f.terminate(c) == fmi2OK, "%s", lg.last);
    f.freeInstance(c);
  }
  fm_close(&f);
}

/* A parameter the component table marks whole is an Integer variable. */
static void test_integer(void) {
  if (export_fmu("int.fmu", "--parameter gas.s --output dyno.F"))
    return;
  char path[4200], why[4096];
  snprintf(path, sizeof path, "%s/int.fmu", work);
  fm_fmu f;
  if (fm_open(&f, path, why, sizeof why)) {
    CHECK(0, "%s", why);
    fm_close(&f);
    return;
  }
  const fm_var *s = fm_find(&f, "gas.s");
  CHECK(s && strcmp(s->type, "Integer") == 0, "gas.s is %s",
        s ? s->type : "missing");
  fm_log lg = {0};
  fmi2CallbackFunctions cb;
  fmi2Component c = instantiate(&f, "int", &lg, &cb);
  if (c && s) {
    f.setupExperiment(c, fmi2False, 0, 0, fmi2False, 0);
    f.enterInitializationMode(c);
    fmi2Integer v = 0;
    CHECK(f.getInteger(c, &s->vr, 1, &v) == fmi2OK && v == -1, "gas.s = %d", v);
    double r;
    expect_error(&lg, f.getReal(c, &s->vr, 1, &r), fmi2Error, "gas.s as a Real",
                 "no Real variable");
    v = 2;
    expect_error(&lg, f.setInteger(c, &s->vr, 1, &v), fmi2Error, "gas.s = 2",
                 "gas");
    v = -1;
    CHECK(f.setInteger(c, &s->vr, 1, &v) == fmi2OK, "%s", lg.last);
    CHECK(f.exitInitializationMode(c) == fmi2OK, "%s", lg.last);
    f.freeInstance(c);
  }
  fm_close(&f);
}

int main(int argc, char **argv) {
  if (argc != 3) {
    fprintf(stderr, "usage: test_fmu DAMPER ROOT\n");
    return 2;
  }
  damper = argv[1];
  root = argv[2];
  const char *tmp = getenv("TMPDIR");
  snprintf(work, sizeof work, "%s/test-fmu-XXXXXX", tmp && *tmp ? tmp : "/tmp");
  if (!mkdtemp(work)) {
    perror("mkdtemp");
    return 1;
  }
  static series ref, ref20, base;
  int ok = reference("", &ref) == 0 &&
           reference("--set bleed.clicks=20", &ref20) == 0 &&
           export_fmu("monotube.fmu",
                      "--parameter bleed.clicks --parameter rod_seal.Fc") == 0;
  char path[4200], why[4096];
  snprintf(path, sizeof path, "%s/monotube.fmu", work);
  fm_fmu f;
  if (ok && fm_open(&f, path, why, sizeof why)) {
    CHECK(0, "%s", why);
    ok = 0;
    fm_close(&f);
  }
  if (ok) {
    double rms[3];
    test_description(&f);
    test_accuracy(&f, &ref, rms);
    test_two_instances(&f, &ref20);
    test_threads(&f);
    test_reset(&f);
    if (single(&f, 1e-3, 1, 10, &base) == 0)
      test_tunable(&f, &base);
    test_errors(&f);
    fm_close(&f);
  }
  test_discard();
  test_integer();
  char cmd[4200];
  snprintf(cmd, sizeof cmd, "rm -rf '%s'", work);
  fm_system(cmd);
  return dm_test_end();
}

/* The prepared simulation (core/dm_sim.h): the same numbers as the model
 * file run the old way, parameters and inputs set by handle equal to the
 * same values written in the file, a run stepped at communication points
 * equal to one run, clones equal to their original, and the errors. */
#include <math.h>
#include <pthread.h>
#include <stddef.h>
#include <string.h>

#include "dm_builtin.h"
#include "dm_runsim.h"
#include "dm_sim.h"
#include "dm_test.h"

#define MONO "../models/monotube.yaml"

typedef struct series {
  size_t n, cap, w;
  double *t, *v;
} series;

static int sim_keep(void *user, double t, const double *values, dm_error *err) {
  (void)err;
  series *s = user;
  if (s->n == s->cap) {
    s->cap = s->cap ? 2 * s->cap : 2048;
    s->t = realloc(s->t, s->cap * sizeof *s->t);
    s->v = realloc(s->v, s->cap * s->w * sizeof *s->v);
  }
  s->t[s->n] = t;
  memcpy(s->v + s->n * s->w, values, s->w * sizeof *values);
  s->n++;
  return 0;
}

static void series_free(series *s) {
  free(s->t);
  free(s->v);
}

/* max |a - b| over the common samples of column c */
static double series_diff(const series *a, const series *b, size_t c) {
  double d = a->n == b->n ? 0.0 : INFINITY;
  for (size_t i = 0; i < a->n && i < b->n; i++)
    d = fmax(d, fabs(a->v[i * a->w + c] - b->v[i * b->w + c]));
  return d;
}

static double series_range(const series *a, size_t c) {
  double lo = INFINITY, hi = -INFINITY;
  for (size_t i = 0; i < a->n; i++) {
    lo = fmin(lo, a->v[i * a->w + c]);
    hi = fmax(hi, a->v[i * a->w + c]);
  }
  return hi - lo;
}

static dm_sim *sim_open(const char *path, const char *const *sets, size_t n) {
  dm_sim *s = NULL;
  dm_error err = {0};
  int rc = dm_sim_open(dm_builtin_register, path, sets, n, &s, &err);
  CHECK(rc == DM_OK, "%s", err.msg);
  return s;
}

/* The same force and pressures as the engine run directly, bit for bit;
 * a parameter set by handle equals the same value given with --set. */
static void test_same_as_engine(void) {
  const char *paths[] = {"dyno.F", "rebound.p", "floating.a.x"};
  const char *sets[] = {"bleed.clicks=20", "solver.t_end=0.6"};
  dm_runsim ref;
  int rc = dm_runsim_run_with(&ref, NULL, MONO, sets, 2, paths, 3);
  CHECK(rc == DM_OK, "%s", ref.err.msg);

  const char *t_end[] = {"solver.t_end=0.6"};
  dm_sim *s = sim_open(MONO, t_end, 1);
  dm_error err = {0};
  int hp, ho[3];
  CHECK(dm_sim_param(s, "bleed.clicks", &hp, &err) == DM_OK, "%s", err.msg);
  for (int i = 0; i < 3; i++)
    CHECK(dm_sim_output(s, paths[i], &ho[i], &err) == DM_OK, "%s", err.msg);
  CHECK(dm_sim_get(s, hp) == 10.0, "clicks %g", dm_sim_get(s, hp));
  /* first at 10 clicks, then at 20: the netlist rebuilt from new values */
  series a = {.w = 3}, b = {.w = 3};
  CHECK(dm_sim_run(s, ho, 3, sim_keep, &a, NULL, &err) == DM_OK, "%s", err.msg);
  CHECK(dm_sim_set(s, hp, 20, &err) == DM_OK, "%s", err.msg);
  dm_sim_stats st;
  CHECK(dm_sim_run(s, ho, 3, sim_keep, &b, &st, &err) == DM_OK, "%s", err.msg);
  CHECK(b.n == ref.n && st.n_samples == ref.n, "%zu samples, engine %zu", b.n,
        ref.n);
  double worst = 0;
  for (size_t i = 0; i < b.n && i < ref.n; i++)
    for (size_t c = 0; c < 3; c++)
      worst = fmax(worst, fabs(b.v[i * 3 + c] - ref.v[i * 3 + c]));
  CHECK(worst == 0.0, "differs from the engine's run by %g", worst);
  CHECK(st.steps == ref.st.steps, "steps %ld vs %ld", st.steps, ref.st.steps);
  /* and the clicks matter: the two runs differ */
  CHECK(series_diff(&a, &b, 0) > 1.0, "clicks changed the force by %g N",
        series_diff(&a, &b, 0));
  series_free(&a);
  series_free(&b);
  dm_runsim_free(&ref);
  dm_sim_close(s);
}

/* Values with units, ranges, and the errors a user sees. */
static void test_values_and_errors(void) {
  dm_sim *s = sim_open(MONO, NULL, 0);
  dm_error err = {0};
  int h;
  CHECK(dm_sim_param(s, "gas.p0", &h, &err) == DM_OK, "%s", err.msg);
  CHECK(strcmp(dm_sim_param_unit(s, h), "Pa") == 0, "%s",
        dm_sim_param_unit(s, h));
  CHECK(dm_sim_set_text(s, h, "16 bar", &err) == DM_OK, "%s", err.msg);
  CHECK(fabs(dm_sim_get(s, h) - 16e5) < 1e-6, "%g", dm_sim_get(s, h));
  CHECK(dm_sim_set_text(s, h, "5 kN", &err) == DM_EINPUT &&
            strstr(err.msg, "parameter 'gas.p0'") &&
            strstr(err.msg, "expected a pressure"),
        "%s", err.msg);
  CHECK(dm_sim_param(s, "leakage.c", &h, &err) == DM_OK, "%s", err.msg);
  CHECK(dm_sim_set(s, h, -1e-5, &err) == DM_EINPUT &&
            strcmp(err.msg, "../models/monotube.yaml: parameter 'c' of "
                            "'leakage' (annular_leakage): -1e-05 m is out of "
                            "range (0, inf]") == 0,
        "%s", err.msg);
  CHECK(dm_sim_set(s, h, NAN, &err) == DM_EINPUT &&
            strstr(err.msg, "must be finite"),
        "%s", err.msg);
  CHECK(dm_sim_param(s, "bleed.clik", &h, &err) == DM_EINPUT &&
            strstr(err.msg, "component 'bleed' (bleed) has no parameter "
                            "'clik'; it has ") &&
            strstr(err.msg, "clicks"),
        "%s", err.msg);
  CHECK(dm_sim_param(s, "bleeed.clicks", &h, &err) == DM_EINPUT &&
            strcmp(err.msg, "../models/monotube.yaml: parameter "
                            "'bleeed.clicks': no component 'bleeed'") == 0,
        "%s", err.msg);
  CHECK(dm_sim_param(s, "rebound_stack.discs", &h, &err) == DM_EINPUT &&
            strstr(err.msg, "is text") && strstr(err.msg, "--set"),
        "%s", err.msg);
  CHECK(dm_sim_param(s, "dyno.x", &h, &err) == DM_EINPUT &&
            strstr(err.msg, "an input"),
        "%s", err.msg);
  CHECK(dm_sim_input(s, "gas.p0", &h, &err) == DM_EINPUT &&
            strstr(err.msg, "a constant parameter, not an input"),
        "%s", err.msg);
  CHECK(dm_sim_input(s, "strok", &h, &err) == DM_EINPUT &&
            strstr(err.msg, "no input 'strok' is declared"),
        "%s", err.msg);
  CHECK(dm_sim_output(s, "dyno.G", &h, &err) == DM_EINPUT &&
            strstr(err.msg, "dyno.G"),
        "%s", err.msg);
  CHECK(dm_sim_set(s, 99, 1, &err) == DM_EUSAGE &&
            strstr(err.msg, "no parameter handle 99"),
        "%s", err.msg);
  CHECK(dm_sim_step(s, 1.0, &err) == DM_EUSAGE &&
            strstr(err.msg, "not started"),
        "%s", err.msg);
  CHECK(dm_sim_set_time(s, 1.0, 0.5, 1e-3, &err) == DM_EINPUT, "%s", err.msg);
  double t[] = {0, 1, 1};
  double v[] = {0, 1, 2};
  CHECK(dm_sim_input(s, "stroke", &h, &err) == DM_OK, "%s", err.msg);
  CHECK(dm_sim_set_input(s, h, t, v, 3, DM_SIM_LINEAR, 0, &err) == DM_EINPUT &&
            strstr(err.msg, "input 'stroke'") && strstr(err.msg, "increase"),
        "%s", err.msg);
  CHECK(dm_sim_n_model_outputs(s) == 13, "%zu model outputs",
        dm_sim_n_model_outputs(s));
  CHECK(strcmp(dm_sim_output_name(s, 2), "dyno.F") == 0 &&
            strcmp(dm_sim_output_unit(s, 2), "N") == 0,
        "%s [%s]", dm_sim_output_name(s, 2), dm_sim_output_unit(s, 2));
  dm_sim_close(s);
}

/* The stroke given as samples of the same sine equals the sine within
 * what the interpolation allows; linear samples differentiate into a
 * staircase velocity, the spline does not.
 *
 * On the floating piston's Stribeck seal as shipped (Fs 35 N over Fc
 * 30 N, vs 10 mm/s) the comparison measures something else: the
 * seal's negative slope (up to (Fs - Fc) sqrt(2/e) / vs = 429 N s/m,
 * against its 50 N s/m viscous part) undamps the floating piston on its
 * oil column each time it passes vs / sqrt(2) after a reversal, and
 * that mode grows a thousandfold in 20 ms from whatever seeds it: two
 * runs whose inputs differ by 1e-9 m/s then differ by 0.3-1.6 N for a
 * few ms, at any rtol from 1e-6 to 1e-8, depending on the steps taken
 * (the atmosphere on the rod, a constant 20 N, changes the force's
 * error weight and so the steps). With Fs = Fc the runs agree to
 * 2.4e-3 N, so the interpolation is compared there. */
static void test_input_arrays(void) {
  const char *sets[] = {"solver.t_end=1.0", "floating.Fs=30 N"};
  dm_sim *s = sim_open(MONO, sets, 2);
  dm_error err = {0};
  int hf, hi;
  CHECK(dm_sim_output(s, "dyno.F", &hf, &err) == DM_OK, "%s", err.msg);
  CHECK(dm_sim_input(s, "stroke", &hi, &err) == DM_OK, "%s", err.msg);
  CHECK(strcmp(dm_sim_input_unit(s, hi), "m") == 0, "%s",
        dm_sim_input_unit(s, hi));
  series ref = {.w = 1}, sp = {.w = 1}, sm = {.w = 1};
  CHECK(dm_sim_run(s, &hf, 1, sim_keep, &ref, NULL, &err) == DM_OK, "%s",
        err.msg);
  size_t n = 2001;
  double *t = malloc(n * sizeof *t), *x = malloc(n * sizeof *x);
  for (size_t i = 0; i < n; i++) {
    t[i] = 1.2 * (double)i / (double)(n - 1);
    x[i] = 0.025 * sin(2 * M_PI * 1.91 * t[i]);
  }
  CHECK(dm_sim_set_input(s, hi, t, x, n, DM_SIM_SPLINE, 0, &err) == DM_OK, "%s",
        err.msg);
  CHECK(dm_sim_run(s, &hf, 1, sim_keep, &sp, NULL, &err) == DM_OK, "%s",
        err.msg);
  /* noisy samples, smoothed with their known noise: 2 um on the stroke */
  unsigned long long r = 12345;
  for (size_t i = 0; i < n; i++) {
    double u = 0;
    for (int k = 0; k < 12; k++) {
      r = r * 6364136223846793005ULL + 1442695040888963407ULL;
      u += (double)(r >> 11) / 9007199254740992.0;
    }
    x[i] += 2e-6 * (u - 6.0);
  }
  CHECK(dm_sim_set_input(s, hi, t, x, n, DM_SIM_SMOOTH, 2e-6, &err) == DM_OK,
        "%s", err.msg);
  CHECK(dm_sim_run(s, &hf, 1, sim_keep, &sm, NULL, &err) == DM_OK, "%s",
        err.msg);
  double range = series_range(&ref, 0);
  double e_sp = series_diff(&ref, &sp, 0), e_sm = series_diff(&ref, &sm, 0);
  CHECK(e_sp < 1e-4 * range, "spline of samples: %g N of %g N", e_sp, range);
  CHECK(e_sm < 2e-2 * range, "smoothed noisy samples: %g N of %g N", e_sm,
        range);
  printf("samples as input: spline %.3g N, smoothed noisy %.3g N (range %.4g "
         "N)\n",
         e_sp, e_sm, range);
  free(t);
  free(x);
  series_free(&ref);
  series_free(&sp);
  series_free(&sm);
  dm_sim_close(s);
}

/* Steps to 0.8 s, m steps per ms, setting the stroke at each
 * communication point as a master would; keeps the samples at every ms. */
static void sim_cosim(dm_sim *s, int hi, const int *outs, int m, int ahead,
                      series *co) {
  dm_error err = {0};
  double w = 2 * M_PI * 1.91, h = 1e-3 / m, v[2];
  dm_sim_reset(s);
  dm_sim_set_input_value(s, hi, 0.0, 0.0,
                         ahead ? 0.025 * sin(w * h) / h : 0.025 * w, &err);
  CHECK(dm_sim_start(s, 0.0, &err) == DM_OK, "%s", err.msg);
  dm_sim_read(s, outs, 2, v, &err);
  sim_keep(co, 0.0, v, &err);
  for (int k = 1; k <= 800 * m; k++) {
    double tk = h * (k - 1), xk = 0.025 * sin(w * tk);
    /* a master that knows the next value draws the line through both;
     * one that does not holds the rate it has */
    double rate =
        ahead ? (0.025 * sin(w * (tk + h)) - xk) / h : 0.025 * w * cos(w * tk);
    dm_sim_set_input_value(s, hi, tk, xk, rate, &err);
    int rc = dm_sim_step(s, h * k, &err);
    if (rc) {
      CHECK(rc == DM_OK, "co-simulation step %d: %s", k, err.msg);
      break;
    }
    if (k % m == 0) {
      dm_sim_read(s, outs, 2, v, &err);
      sim_keep(co, h * k, v, &err);
    }
  }
}

/* Co-simulation: stepping at 1 ms communication points, with the stroke
 * set at each point as value and rate (as an FMU's master would), follows
 * the run with the sine itself. Fs = Fc on the floating piston for the
 * reason test_input_arrays gives (the shipped seal: 0.3-0.6 N apart). */
static void test_steps(void) {
  const char *sets[] = {"solver.t_end=0.8", "floating.Fs=30 N"};
  dm_sim *s = sim_open(MONO, sets, 2);
  dm_error err = {0};
  int hf, hi, hx;
  double w = 2 * M_PI * 1.91;
  CHECK(dm_sim_output(s, "dyno.F", &hf, &err) == DM_OK, "%s", err.msg);
  CHECK(dm_sim_output(s, "floating.a.x", &hx, &err) == DM_OK, "%s", err.msg);
  int outs[2] = {hf, hx};
  series ref = {.w = 2};
  CHECK(dm_sim_run(s, outs, 2, sim_keep, &ref, NULL, &err) == DM_OK, "%s",
        err.msg);
  /* the same sine, stepped */
  series st = {.w = 2}, co = {.w = 2};
  CHECK(dm_sim_start(s, 0.0, &err) == DM_OK, "%s", err.msg);
  double v[2];
  CHECK(dm_sim_read(s, outs, 2, v, &err) == DM_OK, "%s", err.msg);
  sim_keep(&st, 0.0, v, &err);
  for (int k = 1; k <= 800; k++) {
    int rc = dm_sim_step(s, 1e-3 * k, &err);
    if (rc) {
      CHECK(rc == DM_OK, "step %d: %s", k, err.msg);
      break;
    }
    dm_sim_read(s, outs, 2, v, &err);
    sim_keep(&st, 1e-3 * k, v, &err);
  }
  CHECK(fabs(dm_sim_time(s) - 0.8) < 1e-12, "at %g", dm_sim_time(s));
  CHECK(dm_sim_step(s, 0.7, &err) == DM_EINPUT && strstr(err.msg, "cannot "
                                                                  "step"),
        "%s", err.msg);
  double range = series_range(&ref, 0);
  double e_st = series_diff(&ref, &st, 0);
  CHECK(e_st < 1e-4 * range, "stepped: %g N of %g N", e_st, range);
  /* the master's stroke at each communication point: a master that
   * knows the next value draws the line through both (the stroke exact at
   * every point), one that does not holds the rate it has; the force's
   * RMS error against the sine is first order in the step for both (the
   * rate is a step's mean, or up to a step late, and the seal friction
   * flips with it) */
  CHECK(dm_sim_input(s, "stroke", &hi, &err) == DM_OK, "%s", err.msg);
  double rms[2][2];
  for (int ahead = 0; ahead < 2; ahead++)
    for (int m = 0; m < 2; m++) {
      co.n = 0;
      sim_cosim(s, hi, outs, m ? 4 : 1, ahead, &co);
      CHECK(co.n == ref.n, "%zu samples", co.n);
      double e = 0;
      for (size_t i = 0; i < co.n && i < ref.n; i++)
        e += pow(co.v[2 * i] - ref.v[2 * i], 2);
      rms[ahead][m] = sqrt(e / (double)co.n);
    }
  for (int ahead = 0; ahead < 2; ahead++)
    CHECK(rms[ahead][0] < 0.01 * range && rms[ahead][1] < 0.4 * rms[ahead][0],
          "co-simulated (ahead %d): RMS %g N at 1 ms, %g N at 0.25 ms", ahead,
          rms[ahead][0], rms[ahead][1]);
  printf("stepped at 1 ms: %.3g N; co-simulated, force RMS at 1 / 0.25 ms: "
         "rate held %.3g / %.3g N, line to the next value %.3g / %.3g N "
         "(range %.4g N)\n",
         e_st, rms[0][0], rms[0][1], rms[1][0], rms[1][1], range);
  /* a parameter changed between steps keeps the state: the floating
   * piston does not jump back to its initial position */
  int hg;
  CHECK(dm_sim_param(s, "rod_seal.Fc", &hg, &err) == DM_OK, "%s", err.msg);
  double before[2], after[2];
  dm_sim_read(s, outs, 2, before, &err);
  /* values the component refuses (Fc above Fs): the step is refused and
   * the session goes on as it was */
  CHECK(dm_sim_set(s, hg, 80, &err) == DM_OK, "%s", err.msg);
  CHECK(dm_sim_step(s, 0.8005, &err) == DM_EINPUT &&
            strstr(err.msg, "must be >= Fc"),
        "%s", err.msg);
  CHECK(fabs(dm_sim_time(s) - 0.8) < 1e-12, "at %g after a refused step",
        dm_sim_time(s));
  CHECK(dm_sim_set(s, hg, 65, &err) == DM_OK, "%s", err.msg);
  dm_sim_set_input_value(s, hi, 0.8, 0.025 * sin(w * 0.8),
                         0.025 * w * cos(w * 0.8), &err);
  CHECK(dm_sim_step(s, 0.801, &err) == DM_OK, "%s", err.msg);
  dm_sim_read(s, outs, 2, after, &err);
  CHECK(fabs(after[1] - before[1]) < 1e-4, "floating piston %g -> %g m",
        before[1], after[1]);
  series_free(&ref);
  series_free(&st);
  series_free(&co);
  dm_sim_close(s);
}

typedef struct clone_job {
  dm_sim *s;
  series out;
  int rc;
  dm_error err;
} clone_job;

static void *clone_run(void *p) {
  clone_job *j = p;
  j->rc = dm_sim_run(j->s, NULL, 0, sim_keep, &j->out, NULL, &j->err);
  return NULL;
}

/* A clone has the values, inputs and handles of its original and runs on
 * another thread at the same time with the same result. */
static void test_clone(void) {
  const char *sets[] = {"solver.t_end=0.5"};
  dm_sim *s = sim_open(MONO, sets, 1);
  dm_error err = {0};
  int h;
  CHECK(dm_sim_param(s, "leakage.c", &h, &err) == DM_OK, "%s", err.msg);
  CHECK(dm_sim_set_text(s, h, "0.05 mm", &err) == DM_OK, "%s", err.msg);
  dm_sim *c = NULL;
  CHECK(dm_sim_clone(s, &c, &err) == DM_OK, "%s", err.msg);
  if (!c) {
    dm_sim_close(s);
    return;
  }
  CHECK(fabs(dm_sim_get(c, h) - 5e-5) < 1e-18, "clone's leak %g",
        dm_sim_get(c, h));
  size_t w = dm_sim_n_model_outputs(s);
  clone_job a = {.s = s, .out = {.w = w}}, b = {.s = c, .out = {.w = w}};
  pthread_t ta, tb;
  pthread_create(&ta, NULL, clone_run, &a);
  pthread_create(&tb, NULL, clone_run, &b);
  pthread_join(ta, NULL);
  pthread_join(tb, NULL);
  CHECK(a.rc == DM_OK && b.rc == DM_OK, "%s / %s", a.err.msg, b.err.msg);
  double worst = 0;
  for (size_t k = 0; k < w; k++)
    worst = fmax(worst, series_diff(&a.out, &b.out, k));
  CHECK(worst == 0.0 && a.out.n > 100, "clone differs by %g", worst);
  series_free(&a.out);
  series_free(&b.out);
  dm_sim_close(c);
  dm_sim_close(s);
}

/* A model from text: relative paths from the directory given. */
static void test_string(void) {
  const char *yaml =
      "components:\n"
      "  chamber: {type: chamber, V: 0.1 l, K: 1.5 GPa, p0: 50 bar}\n"
      "  tube: {type: laminar_restriction, d: 1 mm, L: 20 mm, mu: 0.017 "
      "Pa*s}\n"
      "  tank: {type: pressure_source, p: 1 bar}\n"
      "connections:\n"
      "  upper: [chamber.a, tube.a]\n"
      "  lower: [tube.b, tank.a]\n"
      "outputs: [chamber.p]\n"
      "solver: {t_end: 5 ms, dt_out: 0.01 ms, rtol: 1e-8, atol: 1e-8}\n";
  dm_sim *s = NULL;
  dm_error err = {0};
  int rc = dm_sim_open_string(dm_builtin_register, yaml, strlen(yaml),
                              "drain.yaml", ".", &s, &err);
  CHECK(rc == DM_OK, "%s", err.msg);
  if (rc)
    return;
  series o = {.w = 1};
  CHECK(dm_sim_run(s, NULL, 0, sim_keep, &o, NULL, &err) == DM_OK, "%s",
        err.msg);
  /* p = pt + (p0 - pt) exp(-t / tau), tau = V / (K G) */
  double G = M_PI * pow(1e-3, 4) / (128 * 0.017 * 0.02);
  double tau = 1e-4 / (1.5e9 * G), worst = 0;
  for (size_t i = 0; i < o.n; i++)
    worst = fmax(worst, fabs(o.v[i] - (1e5 + 49e5 * exp(-o.t[i] / tau))));
  CHECK(o.n == 501 && worst < 1e-5 * 49e5, "%zu samples, off by %g Pa", o.n,
        worst);
  series_free(&o);
  dm_sim_close(s);
  /* one input driving parameters of two units is refused as an input */
  const char *two =
      "components:\n"
      "  ch: {type: chamber, V: 1 l, K: 1 GPa, p0: 1 bar}\n"
      "  pump: {type: flow_source, Q: u}\n"
      "  o: {type: orifice, Cd: 0.7, A: 1 mm^2}\n"
      "  tank: {type: pressure_source, p: u}\n"
      "inputs: {u: {type: sine, amplitude: 1e-5, frequency: 1 Hz, offset: "
      "1e5}}\n"
      "connections:\n"
      "  n: [ch.a, pump.a, o.a]\n"
      "  m: [o.b, tank.a]\n"
      "outputs: [ch.p]\n";
  rc = dm_sim_open_string(dm_builtin_register, two, strlen(two), "two.yaml",
                          ".", &s, &err);
  CHECK(rc == DM_OK, "%s", err.msg);
  if (!rc) {
    int h;
    CHECK(dm_sim_input(s, "u", &h, &err) == DM_EINPUT &&
              strcmp(err.msg, "two.yaml: input 'u' drives parameters in "
                              "m^3/s and in Pa") == 0,
          "%s", err.msg);
    dm_sim_close(s);
  }
  const char *bad = "components:\n  x: {type: chamberr}\n";
  rc = dm_sim_open_string(dm_builtin_register, bad, strlen(bad), NULL, NULL, &s,
                          &err);
  CHECK(rc == DM_EINPUT && strncmp(err.msg, "<string>:2:", 11) == 0 &&
            strstr(err.msg, "chamber"),
        "%s", err.msg);
}

/* dm_sim_get_info: what `damper run` prints of the model; a model that
 * lists no outputs has every node and internal unknown as its outputs, in
 * the order run writes them; a smaller size fills only that much. */
static void test_info(void) {
  dm_sim *s = sim_open(MONO, NULL, 0);
  if (!s)
    return;
  dm_sim_info in;
  memset(&in, 0xff, sizeof in);
  dm_sim_get_info(s, &in, sizeof in);
  CHECK(strcmp(in.model, "monotube") == 0 && strcmp(in.file, MONO) == 0,
        "%s %s", in.model, in.file);
  CHECK(in.n_components == 12 && in.n_nodes == 5 && in.n_unknowns == 22 &&
            in.nnz == 66,
        "%zu components, %zu nodes, %zu unknowns, %zu nonzeros",
        in.n_components, in.n_nodes, in.n_unknowns, in.nnz);
  CHECK(strcmp(in.solver, "IDA") == 0 && strcmp(in.linsol, "KLU") == 0, "%s+%s",
        in.solver, in.linsol);
  CHECK(in.t_start == 0 && in.t_end == 1.5, "%g .. %g", in.t_start, in.t_end);
  dm_sim_info part;
  memset(&part, 0, sizeof part);
  dm_sim_get_info(s, &part, offsetof(dm_sim_info, n_components));
  CHECK(part.model && part.n_components == 0, "only the first fields");
  dm_sim_close(s);
  const char *yaml = "components:\n"
                     "  ch: {type: chamber, V: 1 l, p0: 3 bar}\n"
                     "  tube: {type: laminar_restriction, d: 1 mm, L: 1 m}\n"
                     "  tank: {type: pressure_source}\n"
                     "connections:\n"
                     "  up: [ch.a, tube.a]\n"
                     "  down: [tube.b, tank.a]\n"
                     "solver: {t_end: 10 ms, linear_solver: dense}\n";
  dm_error err = {0};
  int rc = dm_sim_open_string(dm_builtin_register, yaml, strlen(yaml),
                              "all.yaml", ".", &s, &err);
  CHECK(rc == DM_OK, "%s", err.msg);
  if (rc)
    return;
  dm_sim_get_info(s, &in, sizeof in);
  CHECK(strcmp(in.linsol, "dense") == 0, "%s", in.linsol);
  CHECK(dm_sim_n_model_outputs(s) == 3 &&
            strcmp(dm_sim_output_name(s, 0), "up.p") == 0 &&
            strcmp(dm_sim_output_name(s, 1), "down.p") == 0 &&
            strcmp(dm_sim_output_name(s, 2), "tank.Q") == 0 &&
            strcmp(dm_sim_output_unit(s, 2), "m^3/s") == 0,
        "%zu outputs", dm_sim_n_model_outputs(s));
  dm_sim_close(s);
}

typedef struct pool_job {
  dm_sim_pool *p;
  double clicks;
  series out;
  int rc;
} pool_job;

static void *pool_run(void *arg) {
  pool_job *j = arg;
  dm_error err = {0};
  dm_sim *s = dm_sim_pool_take(j->p);
  j->rc = dm_sim_set(s, 0, j->clicks, &err);
  if (!j->rc)
    j->rc = dm_sim_run(s, NULL, 0, sim_keep, &j->out, NULL, &err);
  dm_sim_pool_give(j->p, s);
  return NULL;
}

/* A sine set through the API is the model's own sine; a pool of two runs
 * four jobs on four threads, each equal to the same run alone. */
static void test_sine_and_pool(void) {
  const char *sets[] = {"solver.t_end=0.3"};
  dm_sim *s = sim_open(MONO, sets, 1);
  dm_error err = {0};
  int hc, hi;
  CHECK(dm_sim_param(s, "bleed.clicks", &hc, &err) == DM_OK && hc == 0, "%s",
        err.msg);
  CHECK(dm_sim_input(s, "stroke", &hi, &err) == DM_OK, "%s", err.msg);
  size_t w = dm_sim_n_model_outputs(s);
  series a = {.w = w}, b = {.w = w};
  CHECK(dm_sim_run(s, NULL, 0, sim_keep, &a, NULL, &err) == DM_OK, "%s",
        err.msg);
  CHECK(dm_sim_set_input_sine(s, hi, 0.025, 1.91, 0, 0, &err) == DM_OK, "%s",
        err.msg);
  CHECK(dm_sim_run(s, NULL, 0, sim_keep, &b, NULL, &err) == DM_OK, "%s",
        err.msg);
  double worst = 0;
  for (size_t k = 0; k < w; k++)
    worst = fmax(worst, series_diff(&a, &b, k));
  CHECK(worst == 0.0, "the API's sine differs from the model's by %g", worst);
  CHECK(dm_sim_set_input_sine(s, hi, 0.025, 0, 0, 0, &err) == DM_EINPUT &&
            strstr(err.msg, "positive frequency"),
        "%s", err.msg);
  series_free(&a);
  series_free(&b);
  dm_sim_pool *p;
  CHECK(dm_sim_pool_new(s, 2, &p, &err) == DM_OK, "%s", err.msg);
  CHECK(dm_sim_pool_size(p) == 2, "%zu copies", dm_sim_pool_size(p));
  pool_job j[4];
  pthread_t th[4];
  for (int i = 0; i < 4; i++) {
    j[i] = (pool_job){.p = p, .clicks = i % 2 ? 20 : 10, .out = {.w = w}};
    pthread_create(&th[i], NULL, pool_run, &j[i]);
  }
  for (int i = 0; i < 4; i++)
    pthread_join(th[i], NULL);
  for (int i = 0; i < 4; i++)
    CHECK(j[i].rc == DM_OK && series_diff(&j[i].out, &j[i % 2].out, 2) == 0 &&
              j[i].out.n == j[0].out.n,
          "job %d", i);
  CHECK(series_diff(&j[0].out, &j[1].out, 2) > 1, "clicks had no effect");
  for (int i = 0; i < 4; i++)
    series_free(&j[i].out);
  dm_sim_pool_free(p);
}

int main(void) {
  test_sine_and_pool();
  test_same_as_engine();
  test_values_and_errors();
  test_input_arrays();
  test_steps();
  test_clone();
  test_string();
  test_info();
  return dm_test_end();
}

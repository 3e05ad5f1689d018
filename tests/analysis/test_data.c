/* The data layer of fit and diagnose on measured data: the smoothing
 * reconstruction of a noisy drive (core/dm_smooth.c, interp: smooth), the
 * noise estimate that holds for coloured noise (analysis/dm_noise.c), the
 * trimming of rest at the ends of a file (dm_study_holdout_auto) and a
 * temperature column that drives a model. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "../unit/dm_test.h"
#include "dm_data.h"
#include "dm_noise.h"
#include "dm_signal.h"
#include "dm_simexp.h"
#include "dm_smooth.h"
#include "dm_study.h"
#include "dm_yaml.h"

static double test_gauss(void) {
  double u = (rand() + 1.0) / (RAND_MAX + 2.0), w = rand() / (RAND_MAX + 1.0);
  return sqrt(-2 * log(u)) * cos(2 * M_PI * w);
}

static char test_dir[] = "/tmp/dm_test_data_XXXXXX";

/* Writes a two-column CSV "time [s], x [mm]" of n samples. */
static const char *test_csv(const char *name, const double *t, const double *x,
                            size_t n) {
  static char path[256];
  snprintf(path, sizeof path, "%s/%s", test_dir, name);
  FILE *fp = fopen(path, "w");
  if (!fp)
    return NULL;
  fprintf(fp, "time [s],x [mm]\n");
  for (size_t i = 0; i < n; i++)
    fprintf(fp, "%.9f,%.9f\n", t[i], x[i] * 1e3);
  fclose(fp);
  return path;
}

/* An input from YAML text, with the unit of a position. */
static dm_signal *test_signal(const char *text, dm_error *err) {
  dm_ydoc *d;
  dm_signal *s = NULL;
  if (dm_yaml_load_string("test", text, strlen(text), &d, err))
    return NULL;
  dm_signal_parse(dm_yaml_root(d), "m", NULL, &s, err);
  dm_yaml_free(d);
  return s;
}

/* The RMS error of a signal's value and rate against A sin(w t) over the
 * samples' midpoints (where an interpolant is least constrained). */
static void test_errors(const dm_signal *s, const double *t, size_t n, double A,
                        double w, double *ex, double *ev) {
  double sx = 0, sv = 0;
  size_t m = 0;
  for (size_t i = 0; i + 1 < n; i++) {
    double tm = 0.5 * (t[i] + t[i + 1]), d;
    double x = dm_signal_eval(s, tm, &d);
    sx += pow(x - A * sin(w * tm), 2);
    sv += pow(d - A * w * cos(w * tm), 2);
    m++;
  }
  *ex = sqrt(sx / m);
  *ev = sqrt(sv / m);
}

/* A dyno stroke as issue 10 measured it: 25 mm amplitude, 0.4 m/s peak,
 * sampled at 1 kHz with 2 um of white noise, 10 cycles. */
static void test_smooth_stroke(void) {
  enum { N = 3928 };
  static double t[N], x[N];
  const double A = 0.025, w = 0.4 / A, sigma = 2e-6;
  srand(11);
  for (int i = 0; i < N; i++) {
    t[i] = i * 1e-3;
    x[i] = A * sin(w * t[i]) + sigma * test_gauss();
  }
  const char *path = test_csv("stroke.csv", t, x, N);
  CHECK(path != NULL, "wrote %s", test_dir);
  if (!path)
    return;
  char text[600];
  double ex[3], ev[3];
  const char *how[3] = {"interp: spline", "interp: smooth",
                        "interp: smooth, noise: 2 um"};
  for (int k = 0; k < 3; k++) {
    dm_error err = {0};
    snprintf(text, sizeof text, "{type: csv, file: %s, column: x, %s}", path,
             how[k]);
    dm_signal *s = test_signal(text, &err);
    CHECK(s != NULL, "%s: %s", how[k], err.msg);
    if (!s)
      return;
    test_errors(s, t, N, A, w, &ex[k], &ev[k]);
    dm_signal_free(s);
    printf("stroke, %-28s: position error %.3g um RMS, velocity error "
           "%.3g mm/s RMS\n",
           how[k], ex[k] * 1e6, ev[k] * 1e3);
  }
  /* the spline differentiates the noise: about sqrt(2) 2 um / 1 ms */
  CHECK(ev[0] > 2e-3, "spline: velocity error %g m/s", ev[0]);
  CHECK(ev[1] < ev[0] / 10, "smooth: velocity error %g m/s (spline %g)", ev[1],
        ev[0]);
  CHECK(ev[2] < ev[0] / 10, "smooth, noise given: velocity error %g m/s",
        ev[2]);
  /* and the position is closer to the truth than the samples are */
  CHECK(ex[1] < sigma && ex[2] < sigma, "smooth: position error %g, %g m",
        ex[1], ex[2]);

  /* the discrepancy: the residual is the noise it was given */
  static double g[N], m2[N];
  dm_smooth_info info;
  dm_error err = {0};
  CHECK(dm_smooth_spline(t, x, N, sigma, g, m2, &info, &err) == DM_OK, "%s",
        err.msg);
  double ss = 0;
  for (int i = 0; i < N; i++)
    ss += (x[i] - g[i]) * (x[i] - g[i]);
  CHECK(fabs(sqrt(ss / N) / sigma - 1) < 1e-3 &&
            fabs(info.rms / sigma - 1) < 1e-3,
        "residual %g, info %g, noise %g (%d solves)", sqrt(ss / N), info.rms,
        sigma, info.evals);
  CHECK(m2[0] == 0 && m2[N - 1] == 0 && info.evals < 40,
        "natural ends, %d solves", info.evals);
  /* the estimate from the column itself */
  double est = dm_smooth_noise(x, N);
  CHECK(fabs(est / sigma - 1) < 0.1, "stroke noise estimated as %g (2e-6)",
        est);
  printf("stroke: noise estimated as %.3g um, smoothing in %d banded "
         "solves\n",
         est * 1e6, info.evals);
  /* the noise-free stroke: the second difference sees its curvature
   * (A w^2 dt^2 = 6.4 um), the higher differences do not */
  static double xc[N];
  for (int i = 0; i < N; i++)
    xc[i] = A * sin(w * t[i]);
  est = dm_smooth_noise(xc, N);
  CHECK(est < 2e-8, "a clean stroke has no noise: %g m", est);
}

static void test_smooth_exact(void) {
  /* a line with noise: the reconstruction is near the line */
  enum { N = 2001 };
  static double t[N], y[N], g[N], m2[N];
  srand(5);
  for (int i = 0; i < N; i++) {
    t[i] = 0.01 * i + 0.003 * sin(i); /* not uniformly spaced */
    y[i] = 2 - 3 * t[i] + 0.1 * test_gauss();
  }
  dm_smooth_info info;
  dm_error err = {0};
  CHECK(dm_smooth_spline(t, y, N, 0.1, g, m2, &info, &err) == DM_OK, "%s",
        err.msg);
  double e = 0;
  for (int i = 0; i < N; i++)
    e = fmax(e, fabs(g[i] - (2 - 3 * t[i])));
  CHECK(e < 0.03, "line through noise: max error %g (noise 0.1)", e);
  /* no noise: the interpolating spline, as interp: spline */
  for (int i = 0; i < N; i++)
    y[i] = sin(t[i]);
  CHECK(dm_smooth_spline(t, y, N, 0.0, g, m2, &info, &err) == DM_OK, "%s",
        err.msg);
  e = 0;
  for (int i = 0; i < N; i++)
    e = fmax(e, fabs(g[i] - y[i]));
  CHECK(e < 1e-12 && info.alpha == 0, "sigma 0 interpolates: %g", e);
  /* more noise than the line's residual: the least squares line */
  for (int i = 0; i < N; i++)
    y[i] = 2 - 3 * t[i] + (i % 2 ? 0.1 : -0.1);
  CHECK(dm_smooth_spline(t, y, N, 1.0, g, m2, &info, &err) == DM_OK, "%s",
        err.msg);
  e = 0;
  for (int i = 0; i < N; i++)
    e = fmax(e, fabs(g[i] - (2 - 3 * t[i])));
  CHECK(e < 0.01, "all noise: the line, max error %g", e);
  /* the same problem in other units: the same reconstruction, scaled */
  static double g2[N], m22[N], t2[N], y2[N];
  for (int i = 0; i < N; i++) {
    y[i] = 2 - 3 * t[i] + 0.1 * test_gauss();
    y2[i] = 1e250 * y[i];
    t2[i] = 1e-200 * t[i];
  }
  dm_smooth_info i2;
  CHECK(dm_smooth_spline(t, y, N, 0.1, g, m2, &info, &err) == DM_OK &&
            dm_smooth_spline(t2, y2, N, 1e249, g2, m22, &i2, &err) == DM_OK,
        "%s", err.msg);
  e = 0;
  for (int i = 0; i < N; i++)
    e = fmax(e, fabs(g2[i] / 1e250 - g[i]));
  CHECK(e < 1e-9 && fabs(i2.rms / 1e250 - info.rms) < 1e-9,
        "scaled by 1e250 in value and 1e-200 in time: %g", e);
  /* bad input */
  t[5] = t[4];
  CHECK(dm_smooth_spline(t, y, N, 0.1, g, m2, &info, &err) == DM_EINPUT &&
            strstr(err.msg, "times must increase"),
        "%s", err.msg);
}

static void test_smooth_yaml(void) {
  dm_error err = {0};
  dm_signal *s =
      test_signal("{type: table, interp: spline, noise: 1 mm, points: [[0, "
                  "0], [1, 1], [2, 0], [3, 1]]}",
                  &err);
  CHECK(!s && strstr(err.msg, "'noise' needs 'interp: smooth'"), "%s", err.msg);
  dm_signal_free(s);
  s = test_signal("{type: table, interp: smooth, noise: 1 bar, points: [[0, "
                  "0], [1, 1], [2, 0], [3, 1]]}",
                  &err);
  CHECK(!s && strstr(err.msg, "input key 'noise': '1 bar' is a pressure"), "%s",
        err.msg);
  dm_signal_free(s);
  s = test_signal("{type: table, interp: smooth, noise: -1 mm, points: [[0, "
                  "0], [1, 1], [2, 0], [3, 1]]}",
                  &err);
  CHECK(!s && strstr(err.msg, "must not be negative"), "%s", err.msg);
  dm_signal_free(s);
  s = test_signal("{type: table, interp: cubic, points: [[0, 0], [1, 1]]}",
                  &err);
  CHECK(!s && strstr(err.msg, "linear, spline or smooth"), "%s", err.msg);
  dm_signal_free(s);
  /* a table smoothed with a given noise: a zigzag of +-1 mm about a line
   * is all noise at 1 mm */
  s = test_signal("{type: table, interp: smooth, noise: 1 mm, points: [[0, "
                  "1 mm], [1, -1 mm], [2, 1 mm], [3, -1 mm], [4, 1 mm], [5, "
                  "-1 mm]]}",
                  &err);
  CHECK(s != NULL, "%s", err.msg);
  if (s) {
    double d, v = dm_signal_eval(s, 2.5, &d);
    CHECK(fabs(v) < 3e-4 && fabs(d) < 3e-4, "zigzag smoothed to %g, %g", v, d);
    dm_signal_free(s);
  }
}

/* The noise estimate against noise of known variance on a 2 Hz signal at
 * 1 kHz, 60 s (120 cycles). */
enum { NZ = 60000 };
static double nz_t[NZ], nz_v[NZ];

static void test_noise_case(const char *what, double truth, double tol,
                            dm_noise_method want) {
  dm_noise_est e;
  double s = dm_noise_estimate(nz_t, nz_v, NZ, &e);
  printf("noise, %-34s: true %.4g, estimate %.4g (%s; spectral %.4g, "
         "bound %.4g, second difference %.4g; f0 %.4g Hz, %zu segments)\n",
         what, truth, s, dm_noise_method_name(e.method), e.spectral, e.bound,
         e.diff2, e.f0, e.segments);
  CHECK(fabs(s / truth - 1) < tol, "%s: %g estimated as %g", what, truth, s);
  CHECK(e.method == want, "%s: decided by %s", what,
        dm_noise_method_name(e.method));
  CHECK(s == e.sigma, "the result is the struct's");
}

static void test_noise(void) {
  srand(17);
  for (int i = 0; i < NZ; i++)
    nz_t[i] = i * 1e-3;
  /* white noise on a sine */
  for (int i = 0; i < NZ; i++)
    nz_v[i] = 1000 * sin(2 * M_PI * 2 * nz_t[i]) + 5 * test_gauss();
  test_noise_case("white 5 on a sine", 5, 0.05, DM_NOISE_SPECTRUM);
  /* coloured: white noise through a first-order low pass at 30 Hz, scaled
   * to a standard deviation of 0.6; its second difference sees little */
  double a = exp(-2 * M_PI * 30 * 1e-3), y = 0;
  double b = sqrt(1 - a * a) * 0.6;
  for (int i = 0; i < 2000; i++)
    y = a * y + b * test_gauss();
  for (int i = 0; i < NZ; i++) {
    y = a * y + b * test_gauss();
    nz_v[i] = 300 * sin(2 * M_PI * 2 * nz_t[i]) + y;
  }
  test_noise_case("low-pass (30 Hz) 0.6 on a sine", 0.6, 0.15,
                  DM_NOISE_SPECTRUM);
  double d2 = dm_data_noise(nz_v, NZ);
  CHECK(d2 < 0.6 * 0.6, "the second difference fails there: %g", d2);
  /* quantized to 1 N after white noise of 0.5 N: the quantization error
   * is then uniform and independent, of variance 1/12 */
  for (int i = 0; i < NZ; i++)
    nz_v[i] = floor(1000 * sin(2 * M_PI * 2.0137 * nz_t[i] + 0.3) +
                    0.5 * test_gauss() + 0.5);
  test_noise_case("0.5 quantized to 1", sqrt(0.25 + 1.0 / 12), 0.1,
                  DM_NOISE_SPECTRUM);
  /* quantized with no noise: the error of a pure sine is a function of
   * its phase, so partly on the harmonics; the estimate is within 20 % */
  for (int i = 0; i < NZ; i++)
    nz_v[i] = floor(1000 * sin(2 * M_PI * 2.0137 * nz_t[i] + 0.3) + 0.5);
  test_noise_case("quantized to 1", sqrt(1.0 / 12), 0.2, DM_NOISE_BOUND);
  /* the same, repeating every cycle (exactly 500 samples): all of the
   * error is on the harmonics, the floor is empty, the bound decides */
  for (int i = 0; i < NZ; i++)
    nz_v[i] = floor(1000 * sin(2 * M_PI * 2 * nz_t[i] + 0.3) + 0.5);
  test_noise_case("quantized, repeating every cycle", sqrt(1.0 / 12), 0.2,
                  DM_NOISE_BOUND);
  /* a damper's force: a knee at 2 % of the peak velocity, friction that
   * reverses within 5 % of it (harmonics strong to the 50th and beyond)
   * and white noise */
  for (int i = 0; i < NZ; i++) {
    double vel = cos(2 * M_PI * 2.0137 * nz_t[i]);
    double f = (vel > 0 ? 800 : 500) * vel / sqrt(fabs(vel) + 0.02);
    nz_v[i] = f + 26 * tanh(vel / 0.05) + 0.6 * test_gauss();
  }
  test_noise_case("white 0.6 on a damper force", 0.6, 0.1, DM_NOISE_SPECTRUM);
  d2 = dm_data_noise(nz_v, NZ);
  CHECK(fabs(d2 / 0.6 - 1) < 0.1, "second difference there: %g", d2);
  /* too few cycles: the difference estimate alone */
  dm_noise_est e;
  for (int i = 0; i < 3000; i++)
    nz_v[i] = 1000 * sin(2 * M_PI * 2 * nz_t[i]) + 5 * test_gauss();
  double s = dm_noise_estimate(nz_t, nz_v, 3000, &e);
  CHECK(e.method == DM_NOISE_DIFF && fabs(s / 5 - 1) < 0.08 &&
            strstr(e.why, "cycles") && isnan(e.spectral),
        "6 cycles: %g by %s (%s)", s, dm_noise_method_name(e.method), e.why);
  s = dm_noise_estimate(nz_t, nz_v, 100, &e);
  CHECK(e.method == DM_NOISE_DIFF && strstr(e.why, "512"), "100 samples: %s",
        e.why);
}

/* Vogel's law of tests/analysis/thermal_drive.yaml's bleed (defaults). */
static double test_mu(double T) {
  return 0.017 * exp(1050 * (1 / (T - 120) - 1 / (298.15 - 120)));
}

/* Item E of issue 10: a `T [degC]` column drives temperature_source.T
 * through dm_data_load and the experiment's drive, end to end. */
static void test_temperature_drive(void) {
  enum { N = 2001 };
  char path[300];
  snprintf(path, sizeof path, "%s/thermal.csv", test_dir);
  FILE *fp = fopen(path, "w");
  if (!fp) {
    CHECK(fp != NULL, "cannot write %s", path);
    return;
  }
  static double Tk[N];
  const double Q = 1e-3 / 60, G = M_PI * pow(1e-3, 4) / (128 * 0.02);
  srand(23);
  fprintf(fp, "time (sec),Q [l/min],T [degC],dp (bar)\n");
  for (int i = 0; i < N; i++) {
    double t = 0.01 * i, Tc = 20 + 40 * t / 20;
    Tk[i] = Tc + 273.15;
    fprintf(fp, "%.2f,1,%.6f,%.9f\n", t, Tc + 0.05 * test_gauss(),
            Q / G * test_mu(Tk[i]) / 1e5);
  }
  fclose(fp);
  const char *files[1] = {path};
  dm_study st;
  dm_error err = {0};
  int rc = dm_study_load("analysis/thermal_drive.yaml", files, 1, NULL, 0, &st,
                         &err);
  CHECK(rc == DM_OK, "load: %s", err.msg);
  if (rc)
    return;
  const dm_data *d = &st.data[0];
  CHECK(st.e.n_drive == 2 && strcmp(st.e.drive[1].param, "oil.T") == 0 &&
            strcmp(st.e.drive[1].unit, "K") == 0,
        "the temperature drive");
  /* the column in kelvin: the noise averages out of the mean offset */
  double off = 0;
  for (int i = 0; i < N; i++)
    off += (d->drive[1][i] - Tk[i]) / N;
  CHECK(fabs(off) < 0.01, "T [degC] read as K: mean offset %g K", off);
  /* noise: 0.05 degC is a difference, 0.05 K */
  CHECK(fabs(d->drive_noise[1] - 0.05) < 1e-15, "noise %.17g K",
        d->drive_noise[1]);
  double res = dm_data_drive_residual(d, 1);
  CHECK(fabs(res / 0.05 - 1) < 1e-3, "reconstruction residual %g K", res);
  CHECK(dm_data_drive_residual(d, 0) < 1e-12, "Q is constant: residual %g",
        dm_data_drive_residual(d, 0));
  /* the compared T [degC] column in kelvin too */
  CHECK(fabs(d->meas[1][0] - Tk[0]) < 0.3, "compared T %g K", d->meas[1][0]);

  static double pdp[N], pT[N];
  double *pred[2] = {pdp, pT};
  dm_simexp_out out = {.pred = pred};
  rc = dm_simexp_run(st.model, &st.e, d, NULL, 0, &out, &err);
  CHECK(rc == DM_OK && out.n_valid == N, "run: %s", err.msg);
  if (!rc) {
    double e = 0, et = 0, es = 0;
    for (int i = 0; i < N; i++) {
      double want = Q / G * test_mu(Tk[i]);
      e = fmax(e, fabs(pdp[i] / want - 1));
      et = fmax(et, fabs(pT[i] - Tk[i]));
      es += pow(pT[i] - Tk[i], 2) / N;
    }
    /* dp falls by a factor mu(60 C)/mu(20 C) = 0.27 over the run */
    CHECK(e < 2e-3, "dp against the closed form: max relative error %g", e);
    CHECK(sqrt(es) < 0.02 && et < 0.1,
          "the model's T against the true one: RMS %g, max %g K", sqrt(es), et);
    printf("temperature drive: dp within %.2g of the closed form, T within "
           "%.2g K RMS of the truth (measured with 0.05 K of noise)\n",
           e, sqrt(es));
  }
  dm_study_free(&st);
}

/* A model file in the test directory with the given experiment: a flow
 * through a laminar tube, or (body set) that body. */
static const char *test_model_body(const char *name, const char *body,
                                   const char *experiment) {
  static char path[300];
  snprintf(path, sizeof path, "%s/%s", test_dir, name);
  FILE *fp = fopen(path, "w");
  if (!fp)
    return NULL;
  fprintf(fp, "name: m\n%sexperiment: %s\n", body, experiment);
  fclose(fp);
  return path;
}

static const char *test_model(const char *name, const char *experiment) {
  return test_model_body(
      name,
      "components:\n"
      "  pump: {type: flow_source, Q: 0}\n"
      "  tube: {type: laminar_restriction, d: 1 mm, L: 20 mm}\n"
      "  tank: {type: pressure_source, p: 0}\n"
      "connections:\n  in: [pump.a, tube.a]\n  out: [tube.b, tank.a]\n",
      experiment);
}

/* A drive's options, and what a bad one says. */
static void test_drive_options(void) {
  static const struct {
    const char *exp, *msg;
  } bad[] = {
      {"{drive: {pump.Q: {column: Q, interp: cubic}}, compare: {tube.dp: dp}}",
       "'interp' must be smooth, spline or linear"},
      {"{drive: {pump.Q: {column: Q, interp: spline, noise: 1 l/min}}, "
       "compare: {tube.dp: dp}}",
       "'noise' needs 'interp: smooth'"},
      {"{drive: {pump.Q: {column: Q, noise: 1 bar}}, compare: {tube.dp: dp}}",
       "drive 'pump.Q': noise: '1 bar' is a pressure [Pa], expected a volume "
       "flow [m^3/s]"},
      {"{drive: {pump.Q: {interp: smooth}}, compare: {tube.dp: dp}}",
       "drive 'pump.Q' needs 'column'"},
      {"{drive: {pump.Q: {column: Q, smooth: 1}}, compare: {tube.dp: dp}}",
       "unknown key 'smooth'"},
  };
  char data[300];
  snprintf(data, sizeof data, "%s/q.csv", test_dir);
  FILE *fp = fopen(data, "w");
  if (!fp)
    return;
  fprintf(fp, "time,Q [l/min],dp [bar]\n");
  for (int i = 0; i < 20; i++)
    fprintf(fp, "%g,%g,%g\n", 0.1 * i, 0.5 * i, 0.1 * i);
  fclose(fp);
  const char *files[1] = {data};
  for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++) {
    const char *m = test_model("bad.yaml", bad[k].exp);
    dm_study st;
    dm_error err = {0};
    int rc = dm_study_load(m, files, 1, NULL, 0, &st, &err);
    CHECK(rc == DM_EINPUT && strstr(err.msg, bad[k].msg), "'%s': %s",
          bad[k].exp, err.msg);
    if (!rc)
      dm_study_free(&st);
  }
  /* spline and linear leave the samples as they are; smooth with a given
   * noise leaves that noise */
  static const char *const good[] = {
      "{drive: {pump.Q: {column: Q, interp: spline}}, compare: {tube.dp: dp}}",
      "{drive: {pump.Q: {column: Q, interp: linear}}, compare: {tube.dp: dp}}",
      "{drive: {pump.Q: {column: Q, noise: 0.01 l/min}}, compare: {tube.dp: "
      "dp}}"};
  for (int k = 0; k < 3; k++) {
    const char *m = test_model("good.yaml", good[k]);
    dm_study st;
    dm_error err = {0};
    int rc = dm_study_load(m, files, 1, NULL, 0, &st, &err);
    CHECK(rc == DM_OK, "'%s': %s", good[k], err.msg);
    if (rc)
      continue;
    CHECK(st.e.drive[0].interp == (dm_exp_interp)(k < 2 ? k + 1 : 0),
          "interp %d", (int)st.e.drive[0].interp);
    if (k < 2)
      CHECK(st.data[0].drive_fit[0][7] == st.data[0].drive[0][7] &&
                dm_data_drive_residual(&st.data[0], 0) == 0,
            "not smoothed");
    else
      CHECK(fabs(st.data[0].drive_noise[0] - 0.01e-3 / 60) < 1e-20, "noise %g",
            st.data[0].drive_noise[0]);
    /* the reconstruction's rate of a ramp of 0.5 l/min per 0.1 s */
    double rate[20];
    dm_data_drive_rate(&st.data[0], 0, rate);
    CHECK(fabs(rate[10] - 5e-3 / 60) < 1e-9, "rate %g", rate[10]);
    dm_study_free(&st);
  }
}

/* Item D: a dyno file that starts and ends with the actuator standing. */
static void test_holdout_trim(void) {
  enum { N = 8001 };
  char data[300];
  snprintf(data, sizeof data, "%s/rest.csv", test_dir);
  FILE *fp = fopen(data, "w");
  if (!fp)
    return;
  srand(29);
  fprintf(fp, "time,x [mm],F [N]\n");
  /* 1 s at rest, 5 s of a 2 Hz sine from rest, 2 s at rest again, 2 um of
   * noise on the stroke throughout */
  for (int i = 0; i < N; i++) {
    double t = 1e-3 * i;
    double x = t > 1 && t < 6 ? 25 * sin(2 * M_PI * 2 * (t - 1)) : 0;
    fprintf(fp, "%.3f,%.6f,%.4f\n", t, x + 2e-3 * test_gauss(),
            10 * x + test_gauss());
  }
  fclose(fp);
  const char *files[1] = {data};
  const char *m = test_model_body(
      "dyno.yaml",
      "components:\n"
      "  pos: {type: position_source, x: 0}\n"
      "  spring: {type: spring, k: 1 N/mm}\n"
      "  wall: {type: fixed}\n"
      "connections:\n"
      "  top: [pos.a, spring.a]\n  ground: [spring.b, wall.a]\n",
      "{drive: {pos.x: x}, compare: {pos.F: F}}");
  dm_study st;
  dm_error err = {0};
  int rc = dm_study_load(m, files, 1, NULL, 0, &st, &err);
  CHECK(rc == DM_OK, "%s", err.msg);
  if (rc)
    return;
  size_t a, b;
  dm_study_motion(&st, 0, &a, &b);
  const double *t = st.data[0].t;
  CHECK(fabs(t[a] - 1) < 0.005 && fabs(t[b - 1] - 6) < 0.005,
        "the motion: %g .. %g s (1 .. 6)", t[a], t[b - 1]);
  dm_study_holdout_auto(&st);
  /* held out: the last third of the motion, 4.33 .. 6 s */
  size_t held = 0;
  int ok = 1;
  for (int k = 0; k < N; k++) {
    int want_held = t[k] >= 1 + 5 * 2.0 / 3 + 0.005 && t[k] < 6 - 0.005;
    int near_edge =
        fabs(t[k] - (1 + 5 * 2.0 / 3)) < 0.005 || fabs(t[k] - 6) < 0.005;
    held += !st.train[0][k];
    if (!near_edge && want_held != !st.train[0][k])
      ok = 0;
  }
  CHECK(ok && fabs(held * 1e-3 - 5.0 / 3) < 0.01,
        "held out %zu samples (1667: 4.33 .. 6 s)", held);
  printf("trimming: the motion is %.3f .. %.3f s of 0 .. 8 s; %zu samples "
         "held out\n",
         t[a], t[b - 1], held);
  dm_study_free(&st);

  /* the whole file moves: the last third in time, as before */
  fp = fopen(data, "w");
  fprintf(fp, "time,x [mm],F [N]\n");
  for (int i = 0; i < 3000; i++)
    fprintf(fp, "%.3f,%.6f,0\n", 1e-3 * i, 25 * cos(2 * M_PI * 2e-3 * i));
  fclose(fp);
  rc = dm_study_load(m, files, 1, NULL, 0, &st, &err);
  CHECK(rc == DM_OK, "%s", err.msg);
  if (rc)
    return;
  dm_study_motion(&st, 0, &a, &b);
  CHECK(a == 0 && b == 3000, "no rest: %zu .. %zu", a, b);
  dm_study_holdout_auto(&st);
  held = 0;
  for (int k = 0; k < 3000; k++)
    held += !st.train[0][k];
  CHECK(held == 1000 && !st.train[0][2999] && st.train[0][1998],
        "the last third: %zu held out", held);
  dm_study_free(&st);
}

int main(void) {
  if (!mkdtemp(test_dir)) {
    printf("cannot make %s\n", test_dir);
    return 1;
  }
  test_smooth_exact();
  test_smooth_yaml();
  test_smooth_stroke();
  test_noise();
  test_temperature_drive();
  test_drive_options();
  test_holdout_trim();
  char cmd[300];
  snprintf(cmd, sizeof cmd, "rm -rf %s", test_dir);
  if (system(cmd) != 0)
    printf("could not remove %s\n", test_dir);
  return dm_test_end();
}

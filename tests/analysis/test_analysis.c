/* The numerical pieces of fit and diagnose against closed forms: the
 * spline that drives a model from measured samples, the noise estimate,
 * the loop numbers of the report. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../unit/dm_test.h"
#include "dm_data.h"
#include "dm_signal.h"
#include "dm_signature.h"
#include "dm_yaml.h"

/* A table input from YAML text, as a model would write it. */
static dm_signal *spline_of(const double *t, const double *v, size_t n,
                            const char *interp) {
  size_t cap = 64 + n * 64;
  char *text = malloc(cap);
  size_t k = (size_t)snprintf(text, cap, "{type: table, interp: %s, points: [",
                              interp);
  for (size_t i = 0; i < n; i++)
    k += (size_t)snprintf(text + k, cap - k, "%s[%.17g, %.17g]", i ? ", " : "",
                          t[i], v[i]);
  snprintf(text + k, cap - k, "]}");
  dm_ydoc *d;
  dm_error err = {0};
  dm_signal *s = NULL;
  if (!dm_yaml_load_string("test", text, strlen(text), &d, &err)) {
    if (dm_signal_parse(dm_yaml_root(d), "m", NULL, &s, &err))
      printf("parse: %s\n", err.msg);
    dm_yaml_free(d);
  }
  free(text);
  return s;
}

static void test_spline(void) {
  /* sin on [0, pi]: its curvature is zero at both ends, as the natural
   * spline's, so the error is the interior O(h^4 f''''/384) */
  enum { N = 101 };
  double t[N], v[N];
  for (int i = 0; i < N; i++) {
    t[i] = M_PI * i / (N - 1);
    v[i] = sin(t[i]);
  }
  dm_signal *s = spline_of(t, v, N, "spline");
  CHECK(s != NULL, "spline table parsed");
  if (!s)
    return;
  double h = t[1] - t[0], ev = 0, ed = 0, jump = 0;
  for (int i = 0; i + 1 < N; i++) {
    double tm = 0.5 * (t[i] + t[i + 1]), d;
    double x = dm_signal_eval(s, tm, &d);
    ev = fmax(ev, fabs(x - sin(tm)));
    ed = fmax(ed, fabs(d - cos(tm)));
    if (i > 0) {
      double dl, dr;
      dm_signal_eval(s, t[i] - 1e-9, &dl);
      dm_signal_eval(s, t[i], &dr);
      jump = fmax(jump, fabs(dl - dr));
    }
  }
  CHECK(ev < pow(h, 4) / 100, "value error %g (h^4 = %g)", ev, pow(h, 4));
  CHECK(ed < pow(h, 3) / 10, "slope error %g (h^3 = %g)", ed, pow(h, 3));
  CHECK(jump < 1e-7, "the slope is continuous at the points (jump %g)", jump);
  double d0;
  double x0 = dm_signal_eval(s, 0.0, &d0);
  CHECK(x0 == 0.0 && fabs(d0 - 1.0) < 1e-4,
        "at the first point: value %g, slope %g (cos 0 = 1)", x0, d0);
  dm_signal_free(s);

  /* a straight line is reproduced exactly, slope included */
  double tl[5] = {0, 0.1, 0.3, 0.35, 1}, vl[5];
  for (int i = 0; i < 5; i++)
    vl[i] = 2 - 3 * tl[i];
  s = spline_of(tl, vl, 5, "spline");
  double dd, x = s ? dm_signal_eval(s, 0.2, &dd) : NAN;
  CHECK(fabs(x - 1.4) < 1e-14 && fabs(dd + 3) < 1e-13,
        "line: %g (1.4), slope %g (-3)", x, dd);
  dm_signal_free(s);

  /* linear tables keep their segments' slopes, the first one at t0 */
  s = spline_of(tl, vl, 5, "linear");
  x = s ? dm_signal_eval(s, 0.0, &dd) : NAN;
  CHECK(x == 2 && fabs(dd + 3) < 1e-14, "linear at t0: %g, slope %g", x, dd);
  dm_signal_free(s);
}

static double test_gauss(void) {
  double u = (rand() + 1.0) / (RAND_MAX + 2.0), w = rand() / (RAND_MAX + 1.0);
  return sqrt(-2 * log(u)) * cos(2 * M_PI * w);
}

static void test_noise(void) {
  enum { N = 20000 };
  static double v[N];
  srand(3);
  for (int sigma = 1; sigma <= 100; sigma *= 10) {
    for (int i = 0; i < N; i++)
      v[i] = 1000 * sin(2 * M_PI * 3 * i / (double)N) + sigma * test_gauss();
    double s = dm_data_noise(v, N);
    /* the median estimator's own scatter is about 1.1 / sqrt(N) */
    CHECK(fabs(s / sigma - 1) < 0.04, "noise %g estimated as %g", (double)sigma,
          s);
  }
  for (int i = 0; i < N; i++)
    v[i] = 1000 * sin(2 * M_PI * 3 * i / (double)N);
  double s = dm_data_noise(v, N);
  CHECK(s < 1e-3, "a smooth signal has no noise: %g", s);
}

static void test_loops(void) {
  /* rising on y = x + 0.1, falling on y = x, over x in [0, 1]: the widest
   * gap is 0.1 of p_max = 1.1 */
  enum { N = 401 };
  double x[2 * N], y[2 * N];
  for (int i = 0; i < N; i++) {
    x[i] = i / (N - 1.0);
    y[i] = x[i] + 0.1;
    x[N + i] = 1 - i / (N - 1.0);
    y[N + i] = x[N + i];
  }
  double H = dm_sig_hysteresis(x, y, 2 * N, 40);
  CHECK(fabs(H - 100 * 0.1 / 1.1) < 1e-9, "H = %g %% (9.0909)", H);
  double a = dm_sig_loop_area(x, y, 2 * N);
  CHECK(fabs(a - 0.1) < 1e-12, "loop area %g (0.1)", a);
  /* a retraced curve has no loop */
  for (int i = 0; i < N; i++)
    y[i] = x[i];
  H = dm_sig_hysteresis(x, y, 2 * N, 40);
  CHECK(fabs(H) < 1e-12, "retraced: H = %g", H);
  /* the unit circle, counterclockwise: the integral of y dx is -pi */
  enum { M = 20001 };
  static double cx[M], cy[M];
  for (int i = 0; i < M; i++) {
    cx[i] = cos(2 * M_PI * i / (M - 1));
    cy[i] = sin(2 * M_PI * i / (M - 1));
  }
  a = dm_sig_loop_area(cx, cy, M);
  CHECK(fabs(a + M_PI) < 1e-6, "circle: %g (-pi)", a);
  double t[5] = {0, 1, 2, 3, 4}, v[5] = {1, 3, 5, 7, 9};
  CHECK(fabs(dm_sig_slope(t, v, 5) - 2) < 1e-14, "slope of a line");
}

int main(void) {
  test_spline();
  test_noise();
  test_loops();
  return dm_test_end();
}

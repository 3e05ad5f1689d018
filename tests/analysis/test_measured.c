/* Measured files beside a model (analysis/dm_measured.c): the velocity of
 * a measured stroke (the smoothing spline's rate) against the sine's in
 * closed form, with and without noise; the interpolation of a model's
 * curve at a measured velocity; the rate of a table input at its last
 * sample (the last segment's: a run that ends with its data). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "../unit/dm_test.h"
#include "dm_measured.h"
#include "dm_signal.h"

static double test_gauss(void) {
  double u = (rand() + 1.0) / (RAND_MAX + 2.0), w = rand() / (RAND_MAX + 1.0);
  return sqrt(-2 * log(u)) * cos(2 * M_PI * w);
}

/* A 2 Hz, 25 mm stroke sampled at 1 kHz for 1 s, x in mm with noise of
 * sd mm, F = 1000 v. Returns the worst velocity error over the middle
 * 0.8 s [m/s] (the ends of a natural spline are free). */
static double test_stroke(double sd) {
  char path[] = "/tmp/dm_test_measured_XXXXXX";
  int fd = mkstemp(path);
  CHECK(fd >= 0, "mkstemp");
  FILE *f = fdopen(fd, "w");
  double w = 4 * M_PI, A = 0.025;
  fprintf(f, "Time (sec),Position [mm],Force (N)\n");
  for (int i = 0; i <= 1000; i++) {
    double t = i * 1e-3;
    fprintf(f, "%.6f,%.9f,%.6f\n", t, 1000 * A * sin(w * t) + sd * test_gauss(),
            1000 * A * w * cos(w * t));
  }
  fclose(f);
  dm_measured m;
  dm_error err = {0};
  int rc = dm_measured_load(path, DM_MEAS_DYNO, NULL, NULL, &m, &err);
  CHECK(rc == 0, "%s", err.msg);
  double worst = 0;
  if (!rc) {
    CHECK(strcmp(m.col_t, "Time") == 0 && strcmp(m.col_a, "Position") == 0 &&
              strcmp(m.col_b, "Force") == 0,
          "columns %s %s %s", m.col_t, m.col_a, m.col_b);
    for (size_t i = 100; i <= 900; i++)
      worst = fmax(worst, fabs(m.rate[i] - A * w * cos(w * m.t[i])));
    CHECK(fabs(m.a[250] - A * sin(w * 0.25)) < 5 * sd * 1e-3 + 1e-9,
          "x in m: %g", m.a[250]);
  }
  dm_measured_free(&m);
  unlink(path);
  return worst;
}

int main(void) {
  srand(13);
  /* without noise the spline's rate is the sine's to O(h^2) */
  double e0 = test_stroke(0.0);
  CHECK(e0 < 1e-5, "noise-free velocity error %g m/s", e0);
  /* 2 um of noise: differentiated it would be ~2e-6 * sqrt(2) / 1e-3 =
   * 2.8 mm/s per sample; smoothed it stays below 1 mm/s (0.3 % of the
   * 0.314 m/s peak) */
  double e1 = test_stroke(0.002);
  CHECK(e1 < 1e-3, "velocity error with 2 um noise %g m/s", e1);

  /* the curve (unsorted), linear between neighbours, NaN outside */
  double v[] = {0.3, 0.1, -0.2, 0.2}, f[] = {30, 10, -40, 20};
  CHECK(fabs(dm_measured_curve_at(v, f, 4, 0.15) - 15) < 1e-12, "0.15");
  CHECK(fabs(dm_measured_curve_at(v, f, 4, -0.05) - (-15)) < 1e-12, "-0.05");
  CHECK(dm_measured_curve_at(v, f, 4, 0.3) == 30, "an end");
  CHECK(dm_measured_curve_at(v, f, 4, 0.3 * (1 + 1e-7)) == 30,
        "rounding past an end is the end");
  CHECK(isnan(dm_measured_curve_at(v, f, 4, 0.31)), "past the end");
  CHECK(isnan(dm_measured_curve_at(v, f, 0, 0.1)), "no point");

  /* a table's rate at its last sample is its last segment's (linear and
   * spline), and zero after it */
  double tt[] = {0, 1, 2}, tv[] = {0, 1, 3};
  for (int k = 0; k < 2; k++) {
    dm_signal *s;
    dm_error err = {0};
    int rc = dm_signal_new_series(
        tt, tv, 3, k ? DM_SIGNAL_SPLINE : DM_SIGNAL_LINEAR, 0, &s, &err);
    CHECK(rc == 0, "%s", err.msg);
    double d, d2, dl;
    double val = dm_signal_eval(s, 2.0, &d);
    dm_signal_eval(s, 2.0 - 1e-7, &dl);
    dm_signal_eval(s, 2.0 + 1e-9, &d2);
    CHECK(val == 3, "value at the last sample %g", val);
    CHECK(fabs(d - dl) < 1e-5 && d > 1, "rate at the last sample %g (%g)", d,
          dl);
    CHECK(d2 == 0, "rate after it %g", d2);
    dm_signal_free(s);
  }
  return dm_test_end();
}

/* Stepped-sine frequency response (analysis/dm_frf): the first harmonic
 * of known signals, and the dynamic stiffness of a spring beside a damper
 * against K* = k + i c w from 0.5 to 30 Hz; the refusals. */
#include <math.h>
#include <string.h>

#include "../unit/dm_test.h"
#include "dm_builtin.h"
#include "dm_frf.h"

/* y = 3 + 2 cos(w t) - 5 sin(w t) + 0.7 sin(3 w t), 64 samples a period
 * over 2 periods: c = 2, s = -5, exactly up to rounding; a window that is
 * not whole periods is the caller's business, one without samples
 * refused. */
static void test_harmonic(void) {
  double t[129], y[129], w = 2 * M_PI * 7.0, c, s;
  for (int i = 0; i <= 128; i++) {
    t[i] = i / (64.0 * 7.0);
    y[i] = 3 + 2 * cos(w * t[i]) - 5 * sin(w * t[i]) + 0.7 * sin(3 * w * t[i]);
  }
  CHECK(dm_frf_harmonic(t, y, 129, 1, w, 0.0, 2.0 / 7.0, &c, &s) == 0, "rc");
  CHECK(fabs(c - 2) < 1e-12 && fabs(s + 5) < 1e-12, "c %.15g, s %.15g", c, s);
  CHECK(dm_frf_harmonic(t, y, 129, 1, w, 1.0, 2.0, &c, &s) == -1,
        "no samples in [1, 2] s");
}

static void test_kelvin(void) {
  const double k = 2e4, cd = 500, A = 1e-3;
  dm_sim *s = NULL;
  dm_error err = {0};
  CHECK(dm_sim_open(dm_builtin_register, "models/frf_kelvin.yaml", NULL, 0, &s,
                    &err) == DM_OK,
        "%s", err.msg);
  if (!s)
    return;
  int hd, hf;
  CHECK(dm_sim_input(s, "stroke", &hd, &err) == DM_OK, "%s", err.msg);
  CHECK(dm_sim_output(s, "dyno.F", &hf, &err) == DM_OK, "%s", err.msg);
  double fs[7];
  CHECK(dm_frf_frequencies(0.5, 30, 7, fs, &err) == 0, "%s", err.msg);
  CHECK(fabs(fs[0] - 0.5) < 1e-15 && fs[6] == 30.0 &&
            fabs(fs[3] - sqrt(0.5 * 30)) < 1e-12,
        "log spacing: %g %g %g", fs[0], fs[3], fs[6]);
  dm_frf_opts o = {
      .amplitude = A, .cycles = 4, .eval_cycles = 2, .samples = 200};
  double worst_mag = 0, worst_ang = 0;
  for (int i = 0; i < 7; i++) {
    dm_frf_point p;
    int rc = dm_frf_run(s, hd, hf, fs[i], &o, &p, &err);
    CHECK(rc == DM_OK, "%g Hz: %s", fs[i], err.msg);
    if (rc)
      continue;
    double w = 2 * M_PI * fs[i];
    double mag = sqrt(k * k + cd * w * cd * w), ang = atan(cd * w / k);
    worst_mag = fmax(worst_mag, fabs(p.k_mag / mag - 1));
    worst_ang = fmax(worst_ang, fabs(p.loss_angle - ang));
    CHECK(fabs(p.k_re / k - 1) < 1e-5 && fabs(p.k_im / (cd * w) - 1) < 1e-5,
          "%g Hz: K' %g (k %g), K'' %g (c w %g)", fs[i], p.k_re, k, p.k_im,
          cd * w);
    CHECK(fabs(p.f_amp - A * mag) < 1e-5 * A * mag && fabs(p.f_mean) < 1e-3,
          "%g Hz: force amplitude %g (A |K*| %g), mean %g", fs[i], p.f_amp,
          A * mag, p.f_mean);
  }
  CHECK(worst_mag < 1e-5 && worst_ang < 1e-5,
        "|K*| within %g, loss angle within %g rad", worst_mag, worst_ang);
  printf("Kelvin-Voigt 0.5..30 Hz: |K*| within %.2g, loss angle within %.2g "
         "rad of the closed form\n",
         worst_mag, worst_ang);
  /* refusals */
  dm_frf_opts bad = o;
  bad.eval_cycles = 4;
  CHECK(dm_frf_run(s, hd, hf, 1.0, &bad, &(dm_frf_point){0}, &err) ==
                DM_EINPUT &&
            strcmp(err.msg, "frf: frequency 1 Hz, amplitude 0.001, 4 cycles "
                            "of which 4 evaluated, 200 samples a cycle: out "
                            "of range") == 0,
        "%s", err.msg);
  CHECK(dm_frf_frequencies(30, 0.5, 5, fs, &err) == DM_EINPUT &&
            strcmp(err.msg, "frequencies 30..0.5 Hz: need 0 < f0 <= f1 and "
                            "at least one point") == 0,
        "%s", err.msg);
  dm_sim_close(s);
}

int main(void) {
  test_harmonic();
  test_kelvin();
  return dm_test_end();
}

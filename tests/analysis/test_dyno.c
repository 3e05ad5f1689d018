/* The dyno conventions of analysis/dm_dyno.h on sampled cycles in closed
 * form, without a solver: F = d v + F0 + k x on x = A sin(w t), v = A w
 * cos(w t), sampled 400 times per cycle as damper sweep samples. */
#include <math.h>
#include <string.h>

#include "../unit/dm_test.h"
#include "dm_dyno.h"

enum { N = 401, S = 5 }; /* rows of t, x, v, F, p */

static void cycle(double *rows, double A, double vpk, double d, double F0,
                  double k, double phase) {
  double w = vpk / A;
  for (int i = 0; i < N; i++) {
    double th = 2 * M_PI * i / (N - 1) + phase;
    double *r = rows + i * S;
    r[0] = th / w;
    r[1] = A * sin(th);
    r[2] = vpk * cos(th);
    r[3] = d * r[2] + F0 + k * r[1];
    r[4] = 1e5 + 5e4 * sin(th); /* a chamber pressure, 0.5 to 1.5 bar */
  }
}

int main(void) {
  static double rows[N * S];
  dm_dyno_cycle c;
  /* a linear damper with a -300 N preload: static force -300 exactly, the
   * force at peak velocity d v - 300 */
  cycle(rows, 0.025, 0.3, 2000, -300, 0, 0);
  CHECK(dm_dyno_cycle_eval(rows, N, S, 1, 2, 3, HUGE_VAL, &c) == 0, "eval");
  CHECK(fabs(c.f_static + 300) < 1e-9, "static %g (-300)", c.f_static);
  CHECK(fabs(c.f_at_vmax - 300) < 1e-9, "at v peak %g (300)", c.f_at_vmax);
  CHECK(fabs(c.f_at_vmin + 900) < 1e-9, "at v min %g (-900)", c.f_at_vmin);
  CHECK(fabs(c.v_max - 0.3) < 1e-12 && fabs(c.v_min + 0.3) < 1e-12,
        "peak velocities %g %g", c.v_max, c.v_min);
  CHECK(fabs(c.f_max - 300) < 1e-9 && fabs(c.f_min + 900) < 1e-9, "peaks %g %g",
        c.f_max, c.f_min);
  CHECK(c.n_window == N, "window: the whole cycle (%zu)", c.n_window);
  /* started at any phase: the crossings are found all the same */
  cycle(rows, 0.025, 0.3, 2000, -300, 0, 0.3);
  dm_dyno_cycle_eval(rows, N, S, 1, 2, 3, HUGE_VAL, &c);
  CHECK(fabs(c.f_static + 300) < 1e-9, "static, phase 0.3: %g", c.f_static);
  /* a spring beside it: the ends' +-k A cancel; the window's peak is
   * d v sqrt(1 - s^2) + k A s, the edges interpolated */
  cycle(rows, 0.025, 0.1, 2000, 0, 40000, 0);
  dm_dyno_cycle_eval(rows, N, S, 1, 2, 3, HUGE_VAL, &c);
  CHECK(fabs(c.f_static) < 1e-9, "spring: static %g (0)", c.f_static);
  CHECK(fabs(c.f_max - sqrt(200.0 * 200 + 1000.0 * 1000)) < 0.05,
        "spring: peak %g", c.f_max);
  CHECK(fabs(c.f_at_vmax - 200) < 1e-9, "spring: at v peak %g", c.f_at_vmax);
  dm_dyno_cycle_eval(rows, N, S, 1, 2, 3, 0.1 * 0.025, &c);
  double fw = 200 * sqrt(0.99) + 100;
  CHECK(fabs(c.f_max - fw) < 0.05, "window: %g (%g)", c.f_max, fw);
  CHECK(fabs(c.f_min + fw) < 0.05, "window: %g (%g)", c.f_min, -fw);
  CHECK(c.n_window > 0 && c.n_window < N / 10, "window: %zu samples",
        c.n_window);
  /* a window narrower than a sample step still gives a force */
  dm_dyno_cycle_eval(rows, N, S, 1, 2, 3, 1e-9, &c);
  CHECK(isfinite(c.f_max) && fabs(c.f_max - 200) < 1, "thin window %g",
        c.f_max);
  CHECK(dm_dyno_cycle_eval(rows, 0, S, 1, 2, 3, HUGE_VAL, &c) == -1, "no rows");
  /* the lowest pressure, and the flag */
  size_t col = 4, which = 9;
  int below = -1;
  double thr = 0.4e5;
  double pm = dm_dyno_min_pressure(rows, N, S, &col, 1, &thr, &which, &below);
  CHECK(fabs(pm - 0.5e5) < 1e-6 && which == 0 && below == 0,
        "p_min %g, below %d", pm, below);
  thr = 0.6e5;
  dm_dyno_min_pressure(rows, N, S, &col, 1, &thr, &which, &below);
  CHECK(below == 1, "below the threshold: %d", below);
  size_t cols[2] = {3, 4};
  double thr2[2] = {-HUGE_VAL, 0};
  pm = dm_dyno_min_pressure(rows, N, S, cols, 2, thr2, &which, &below);
  CHECK(which == 0 && pm < 0 && below == 0, "two columns: %zu %g", which, pm);
  pm = dm_dyno_min_pressure(rows, N, S, cols, 0, NULL, &which, &below);
  CHECK(isnan(pm), "no column: NaN");
  /* presets */
  CHECK(strcmp(dm_dyno_preset("octave"), "0.131,0.262,0.524,1.047 m/s") == 0,
        "octave");
  CHECK(strcmp(dm_dyno_preset("3step"), "0.1,0.3,0.6 m/s") == 0, "3step");
  CHECK(strcmp(dm_dyno_preset("thesis"), "20,50,75,100,150,200,250,300 mm/s") ==
            0,
        "thesis");
  CHECK(dm_dyno_preset("fast") == NULL, "unknown preset");
  return dm_test_end();
}

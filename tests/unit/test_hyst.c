/* dm_hyst_width against closed forms: two analytic branches with a known
 * largest gap, area and peak; a loop without hysteresis; the flow window;
 * bad input. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "dm_hyst.h"
#include "dm_test.h"

/* p_up = 10 + 5 q + 2 q (1 - q), p_down = 10 + 5 q - 2 s q (1 - q) on
 * q = 0..1 (s = 1: gap 4 q (1 - q), largest 1 at q = 0.5, area 2/3,
 * p_max 15). Rising with nu samples, falling with nd (unequal spacing). */
static size_t loop(double *q, double *p, size_t nu, size_t nd, double s) {
  size_t n = 0;
  for (size_t i = 0; i < nu; i++) {
    double x = (double)i / (double)(nu - 1);
    x = x * x * (3 - 2 * x); /* uneven spacing, ends included */
    q[n] = x;
    p[n++] = 10 + 5 * x + 2 * x * (1 - x);
  }
  for (size_t i = 1; i < nd; i++) {
    double x = 1.0 - (double)i / (double)(nd - 1);
    q[n] = x;
    p[n++] = 10 + 5 * x - 2 * s * x * (1 - x);
  }
  return n;
}

int main(void) {
  enum { NU = 2001, ND = 1501 };
  double *q = malloc(2 * NU * sizeof *q), *p = malloc(2 * NU * sizeof *p);
  dm_error err = {0};
  dm_hyst h;

  size_t n = loop(q, p, NU, ND, 1.0);
  CHECK(dm_hyst_width(q, p, n, NULL, &h, &err) == 0, "%s", err.msg);
  CHECK(fabs(h.gap - 1.0) < 1e-5, "largest gap %.9g, closed form 1", h.gap);
  CHECK(fabs(h.H - 100.0 / 15.0) < 1e-4, "H %.9g %%, closed form 6.6667", h.H);
  CHECK(fabs(h.q_at - 0.5) < 1e-9, "widest at q %g, closed form 0.5", h.q_at);
  CHECK(fabs(h.p_max - 15.0) < 1e-12, "p_max %g", h.p_max);
  CHECK(fabs(h.q_max - 1.0) < 1e-12 && h.i_top == NU - 1, "peak %g at %zu",
        h.q_max, h.i_top);
  CHECK(fabs(h.area - 2.0 / 3.0) < 1e-5, "area %.9g, closed form 2/3", h.area);
  /* the smallest gap on the grid is at the window's ends, 4 lo (1 - lo) */
  CHECK(fabs(h.gap_min - 4 * 0.05 * 0.95) < 1e-5, "smallest gap %g", h.gap_min);
  CHECK(h.n_used == 181, "%d grid flows used", h.n_used);

  /* no hysteresis: the same curve both ways gives exactly 0 */
  n = loop(q, p, NU, ND, -1.0);
  CHECK(dm_hyst_width(q, p, n, NULL, &h, &err) == 0, "%s", err.msg);
  CHECK(fabs(h.gap) < 1e-6 && fabs(h.H) < 1e-5, "no loop: gap %g, H %g %%",
        h.gap, h.H);
  CHECK(fabs(h.area) < 1e-6, "no loop: area %g", h.area);
  for (size_t i = 0; i < NU; i++) { /* identical samples back down */
    q[NU + i] = q[NU - 1 - i];
    p[NU + i] = p[NU - 1 - i];
  }
  CHECK(dm_hyst_width(q, p, 2 * NU, NULL, &h, &err) == 0, "%s", err.msg);
  CHECK(h.gap == 0 && h.H == 0 && fabs(h.area) < 1e-12,
        "retraced: gap %g, H %g, area %g", h.gap, h.H, h.area);

  /* a loop reversed in sense (p_down > p_up) has a negative gap and area */
  n = loop(q, p, NU, ND, -3.0);
  CHECK(dm_hyst_width(q, p, n, NULL, &h, &err) == 0, "%s", err.msg);
  CHECK(h.gap < 0 && h.area < 0, "reversed: gap %g, area %g", h.gap, h.area);

  /* the window: a gap of 0.5 only below 5 % of the peak flow is not seen */
  n = loop(q, p, NU, ND, 0.0); /* p_down = 10 + 5 q: gap 2 q (1 - q) */
  for (size_t i = NU; i < n; i++)
    if (q[i] < 0.04)
      p[i] -= 0.5;
  dm_hyst_opts o = DM_HYST_DEFAULTS;
  CHECK(dm_hyst_width(q, p, n, &o, &h, &err) == 0, "%s", err.msg);
  CHECK(fabs(h.gap - 0.5) < 1e-5, "window 5..95 %%: gap %g, closed form 0.5",
        h.gap);
  o.lo = 0.01;
  CHECK(dm_hyst_width(q, p, n, &o, &h, &err) == 0, "%s", err.msg);
  CHECK(h.gap > 0.5 + 2 * 0.01 * 0.99 - 1e-3,
        "window from 1 %%: gap %g includes the low-flow step", h.gap);

  /* bad input */
  CHECK(dm_hyst_width(q, p, 2, NULL, &h, &err) == DM_EINPUT, "2 samples");
  CHECK(strstr(err.msg, "at least 3") != NULL, "%s", err.msg);
  p[7] = NAN;
  CHECK(dm_hyst_width(q, p, n, NULL, &h, &err) == DM_EINPUT &&
            strstr(err.msg, "sample 8 is not finite"),
        "%s", err.msg);
  double z[3] = {0, 0, 0};
  CHECK(dm_hyst_width(z, z, 3, NULL, &h, &err) == DM_EINPUT &&
            strstr(err.msg, "must be positive"),
        "%s", err.msg);
  o = (dm_hyst_opts){0.5, 0.2, 10};
  CHECK(dm_hyst_width(q, p, n, &o, &h, &err) == DM_EINPUT &&
            strstr(err.msg, "flow window"),
        "%s", err.msg);

  /* first crossing: y = x - 3 reaches 1 at x = 4 between samples */
  double x[5] = {0, 2, 3.5, 4.5, 9}, y[5];
  for (int i = 0; i < 5; i++)
    y[i] = x[i] - 3;
  CHECK(fabs(dm_hyst_first_crossing(x, y, 5, 1.0) - 4.0) < 1e-12, "crossing");
  CHECK(isnan(dm_hyst_first_crossing(x, y, 5, 7.0)), "never reached");
  CHECK(dm_hyst_first_crossing(x, y, 5, -5.0) == 0, "reached at once");
  /* knee: pressure up to 30 at (almost) no flow, then 30 + 20 (q - 0.01): the
   * corner is the sample (0.01, 30) */
  double kq[6] = {0, 0.005, 0.01, 0.4, 0.7, 1.0}, kp[6];
  for (int i = 0; i < 6; i++)
    kp[i] = kq[i] <= 0.01 ? 3000 * kq[i] : 30 + 20 * (kq[i] - 0.01);
  CHECK(fabs(dm_hyst_knee(kq, kp, 6) - 30.0) < 1e-12, "knee %g, corner 30",
        dm_hyst_knee(kq, kp, 6));
  CHECK(isnan(dm_hyst_knee(kq, z, 3)), "flat branch has no knee");
  free(q);
  free(p);
  return dm_test_end();
}

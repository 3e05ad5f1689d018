/* Dyno conventions for one cycle of a sine stroke, as a damper dynamometer
 * reports it (`damper sweep`, docs/sweep.md): the peak forces over the
 * cycle or over a window around mid-stroke, the force at peak velocity,
 * the static (gas) force at zero velocity, the lowest chamber pressure,
 * and the named velocity sets of the dyno programs. */
#ifndef DM_DYNO_H
#define DM_DYNO_H

#include <stddef.h>

/* What one cycle gives. Forces in N, velocities in m/s, in the sign of
 * the samples (the caller flips them for a compression-positive report). */
typedef struct dm_dyno_cycle {
  /* peak forces in the window (none in it, no edge crossed: the force at
   * the sample nearest mid-stroke) */
  double f_max, f_min;
  double v_max, v_min;         /* peak velocities of the cycle */
  double f_at_vmax, f_at_vmin; /* force at the sample of peak velocity */
  /* The static force at v = 0: the force interpolated linearly at every
   * zero crossing of the velocity, the crossings at the top (v falling)
   * and at the bottom of the stroke (v rising) averaged apart and then
   * together, so that a spring force linear in x (a gas spring) cancels
   * and the value is the one at mid-stroke. NaN without a crossing. */
  double f_static;
  size_t n_window; /* samples in the window (0: see f_max) */
} dm_dyno_cycle;

/* Evaluates one cycle: n rows of stride doubles, x, v and F in columns ix,
 * iv, iF. The peak forces are taken over the samples with
 * |x - x_mid| <= half_window, x_mid the middle of the cycle's x range
 * (HUGE_VAL: the whole cycle), and the forces interpolated linearly where
 * x crosses the window's edges. The force at peak velocity is the force of
 * the sample of highest (lowest) velocity. Returns 0, or -1 if n is 0. */
int dm_dyno_cycle_eval(const double *rows, size_t n, size_t stride, size_t ix,
                       size_t iv, size_t iF, double half_window,
                       dm_dyno_cycle *out);

/* The lowest value of the columns cols[0..n_cols-1] over n rows of stride
 * doubles (pressures of the hydraulic chambers); *which the index into
 * cols of the column where it is, *below 1 if some column's minimum is
 * under its threshold[k] (the vapour pressure: cavitation). Returns the
 * minimum (NaN for no column or no row). */
double dm_dyno_min_pressure(const double *rows, size_t n, size_t stride,
                            const size_t *cols, size_t n_cols,
                            const double *threshold, size_t *which, int *below);

/* A named velocity set: its list as text with its unit ("20,50 mm/s"), or
 * NULL for an unknown name. */
const char *dm_dyno_preset(const char *name);
/* The preset names, comma-separated, for messages and help. */
const char *dm_dyno_preset_names(void);

#endif

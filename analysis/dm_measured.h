/* Measured files beside a model: a dyno run (time, displacement, force)
 * or a flow-stand run (time, flow, pressure drop) read by column name with
 * the units of the header, reduced as the model's runs are (dm_dyno,
 * dm_hyst), and a measured motion made a model's input (`damper run
 * --drive`, `sweep --data`, `bench --data`; docs/sweep.md, docs/bench.md). */
#ifndef DM_MEASURED_H
#define DM_MEASURED_H

#include <stddef.h>

#include "dm_csv.h"
#include "dm_error.h"
#include "dm_sim.h"

typedef enum dm_meas_kind {
  DM_MEAS_DYNO = 0, /* a: displacement [m], b: force [N], rate: velocity */
  DM_MEAS_BENCH = 1 /* a: flow [m^3/s], b: pressure drop [Pa] */
} dm_meas_kind;

typedef struct dm_measured {
  char *path;
  size_t n;
  double *t, *a, *b;
  /* dyno: the velocity, the rate of the smoothing spline through the
   * displacement (its residual the noise dm_smooth_noise estimates), or
   * the file's own velocity column; bench: NULL */
  double *rate;
  char col_t[64], col_a[64], col_b[64], col_rate[64]; /* the columns used */
} dm_measured;

/* Reads path. a_col and b_col name the columns (NULL: the first of the
 * kind's usual names the header has, case-insensitive: x, position,
 * displacement, stroke / F, force, load for a dyno; Q, flow / dp, pressure
 * for a flow stand); the time column is time, t or Time (any case). A
 * dyno file's velocity column (v, velocity) is used when it has one.
 * Errors name the file and, for a missing column, the names tried and the
 * columns there are. */
int dm_measured_load(const char *path, dm_meas_kind kind, const char *a_col,
                     const char *b_col, dm_measured *out, dm_error *err);
void dm_measured_free(dm_measured *m);

/* The time column of a file: `want` if given, else the first named time
 * or t (any case); the error lists the columns. */
int dm_measured_time_col(const dm_csv *c, const char *want, size_t *col,
                         dm_error *err);

/* The input `input` of s ("dyno.x", or a declared input's name) driven by
 * column `column` of the CSV file path (time column: time, t or Time, any
 * case), converted from the header's unit to the input's, with interp
 * (spline is what a measured motion wants: linear makes its rate jump at
 * every sample). A file that starts after the run's t_start or ends
 * before its t_end is refused, the message naming both times. */
int dm_measured_drive(dm_sim *s, const char *input, const char *path,
                      const char *column, dm_sim_interp interp, dm_error *err);

/* f at v on the curve (v[i], f[i]), i < n, by linear interpolation
 * between the two nearest abscissae around v (the points need not be
 * sorted; non-finite ones are skipped); NaN outside [min v, max v]
 * (widened by 1e-6 of the larger of its span and magnitude, for
 * rounding) or without a point. */
double dm_measured_curve_at(const double *v, const double *f, size_t n,
                            double at);

#endif

/* Hysteresis of a loop measured on a flow stand (or a dyno): the width H
 * of the shim-valve paper's Eq. 5 and the loop area, from one cycle of
 * samples (flow rising from low to its peak, then falling back). Pure
 * analysis on arrays: no model, no solver. */
#ifndef DM_HYST_H
#define DM_HYST_H

#include <stddef.h>

#include "dm_error.h"

typedef struct dm_hyst_opts {
  /* The flow window compared, as fractions of the peak flow: the branches
   * are compared at the same flow on n_grid evenly spaced flows from lo to
   * hi. Near zero flow a closed valve's pressure rises at (almost) no flow
   * and near the peak the two branches meet at the turn, so neither end
   * carries a meaningful gap. */
  double lo, hi;
  int n_grid;
} dm_hyst_opts;

/* Defaults: 5 % .. 95 % of the peak flow, 181 flows. */
#define DM_HYST_DEFAULTS ((dm_hyst_opts){0.05, 0.95, 181})

typedef struct dm_hyst {
  double H;       /* max(p_up - p_down) / p_max * 100 [%] (paper Eq. 5) */
  double gap;     /* max(p_up - p_down) on the grid [same unit as p] */
  double q_at;    /* flow of that widest gap */
  double gap_min; /* smallest p_up - p_down on the grid (< 0: crossing) */
  double p_max;   /* largest p of all samples */
  double q_max;   /* peak flow; the rising branch ends at its first sample */
  size_t i_top;   /* index of that sample */
  double area;    /* loop area, closed polygon integral of p dq: > 0 when
                     p_up > p_down [unit of p times unit of q] */
  int n_used;     /* grid flows where both branches had a value */
} dm_hyst;

/* H and area of one cycle q[0..n-1], p[0..n-1]: the rising branch runs up
 * to the first sample of the peak flow, the falling branch from there to
 * the end; each branch is linearly interpolated at every grid flow (the
 * first crossing from the low-flow end). opts NULL: DM_HYST_DEFAULTS.
 * Errors (DM_EINPUT): fewer than 3 samples, a non-finite value, no flow
 * above zero, p_max not positive, a window not within 0 < lo < hi <= 1,
 * no grid flow on both branches. */
int dm_hyst_width(const double *q, const double *p, size_t n,
                  const dm_hyst_opts *opts, dm_hyst *out, dm_error *err);

/* The first crossing of `level` by y on samples x[0..n-1] (y rising
 * through level), linearly interpolated: the x there; NAN if y never
 * reaches level. For the opening pressure: x = dp, y = lift. */
double dm_hyst_first_crossing(const double *x, const double *y, size_t n,
                              double level);

/* The knee of a rising branch q[0..n-1], p[0..n-1] (q from about zero to
 * its peak): with q scaled to 0..1 by its peak and p to 0..1 between its
 * least and largest value, the sample farthest above the diagonal
 * (largest p' - q'), as in the "Kneedle" method. A preloaded valve's
 * pressure rises at almost no flow until it opens and then climbs slowly
 * with the flow: the knee is the opening. Returns p there; NAN for fewer
 * than 3 samples or a flat branch. */
double dm_hyst_knee(const double *q, const double *p, size_t n);

#endif

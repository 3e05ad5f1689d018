/* A fixed-step implicit integrator for real time (co-simulation, FMUs,
 * hardware in the loop): BDF2 (second order, L-stable) at the step the
 * caller gives, the Newton iteration bounded, the KLU factorization of
 * dF/dy + cj dF/dy' reused across steps while the Newton converges with
 * it. No error control: the accuracy is the step's (docs/realtime.md).
 * A step whose Newton fails even with a fresh Jacobian is split in
 * halves (counted: a real-time target watches the count).
 * The consistent initial point and the events are the driver's
 * (core/dm_solver.c). */
#ifndef DM_FIXED_H
#define DM_FIXED_H

#include "dm_error.h"
#include "dm_model.h"
#include "dm_netlist.h"

typedef struct dm_fixed dm_fixed;

typedef struct dm_fixed_stats {
  long steps, res_evals, jac_evals, factorizations, newton_iters;
  long newton_retries; /* steps that needed a fresh Jacobian to converge */
  long halvings;       /* steps split in two (their Newton failed) */
} dm_fixed_stats;

/* For net, with o's rtol and atol (the Newton's convergence test, atol
 * relative to the nominals as for IDA) and max_newton. */
int dm_fixed_new(dm_netlist *net, const dm_solver_opts *o, dm_fixed **out,
                 dm_error *err);
void dm_fixed_free(dm_fixed *fx);
/* Starts the history at a consistent point (y, yp at t): the first step
 * takes y_-1 = y - h yp, which keeps it second order. */
void dm_fixed_reset(dm_fixed *fx, double t, const double *y, const double *yp);
/* One step of h from the current point: y and yp (n each, the caller's
 * copy of the current point on entry) hold the new point on return.
 * Returns 0, or DM_ESOLVER with err naming the time and, where a
 * component failed, the component; *bad is then that instance or -1. */
int dm_fixed_step(dm_fixed *fx, double h, double *y, double *yp, long *bad,
                  dm_error *err);
double dm_fixed_time(const dm_fixed *fx);
void dm_fixed_stats_get(const dm_fixed *fx, dm_fixed_stats *st);

#endif

/* The IDA + KLU driver: consistent initial conditions, integration to the
 * requested output times (interpolated, not internal steps), events, and
 * failure reports that name the time and the component. */
#ifndef DM_SOLVER_H
#define DM_SOLVER_H

#include <signal.h>

#include "dm_model.h"
#include "dm_netlist.h"

/* Where a run's time goes [s], filled only while profiling is on
 * (dm_solver_set_profiling): res, jac and the linear solver's setup
 * (factorization) and solve are timed around IDA's callbacks, sample
 * around the sample callback; wall is the whole dm_solver_run. The rest,
 * wall - res - jac - lsetup - lsolve - sample, is the driver's and IDA's
 * own work (vector operations, error tests, step control, setup). */
typedef struct dm_solver_profile {
  double wall, res, jac, lsetup, lsolve, sample;
  long n_res, n_jac, n_lsetup, n_lsolve, n_sample;
  /* Per unknown (n_blame = the netlist's n): how many accepted steps it
   * limited, i.e. had the largest weighted local error estimate after the
   * step (dm_netlist_unknown_name names it). Allocated by dm_solver_run;
   * release with dm_solver_profile_free. */
  long *blame;
  size_t n_blame;
} dm_solver_profile;

typedef struct dm_solver_stats {
  long steps, res_evals, jac_evals, nonlin_iters, nonlin_fails, err_fails;
  long events;
  double t_reached;
  size_t n_samples;
  dm_solver_profile prof; /* all zero unless profiling is on */
} dm_solver_stats;

/* Process-wide switch for the timers of dm_solver_profile, off by default.
 * Off, no timer is installed: the callbacks IDA calls are the plain ones,
 * so a run without profiling pays nothing. Set it before starting runs. */
void dm_solver_set_profiling(int on);
/* Process-wide stop request, for Ctrl-C: while *flag is non-zero (the
 * number of the signal that set it), every run stops at its next residual,
 * Jacobian or output time, as the wall-clock limit does, and returns
 * DM_EINTR; the samples so far have been handed to the callback. NULL (the
 * default) switches it off. The library installs no signal handler: the
 * program's handler sets the flag. */
void dm_solver_set_interrupt(const volatile sig_atomic_t *flag);
/* Frees what a profiled run allocated in p (the blame counts). */
void dm_solver_profile_free(dm_solver_profile *p);

/* Called at t0 (after the consistent initialization) and at each output
 * time; a non-zero return stops the run with that code (err is filled by
 * the callback). */
typedef int (*dm_sample_fn)(void *user, double t, const double *y,
                            const double *yp, dm_error *err);

int dm_solver_run(dm_netlist *net, const dm_solver_opts *o, dm_sample_fn fn,
                  void *user, dm_solver_stats *st, dm_error *err);
/* Only the consistent initial point (IDACalcIC), into y and yp (n each). */
int dm_solver_initial(dm_netlist *net, const dm_solver_opts *o, double *y,
                      double *yp, dm_error *err);
/* A run one step at a time (co-simulation): dm_solver_begin computes the
 * consistent initial point at o->t0, from the components' initial values
 * or, if y0 and yp0 are given, from those (n values each: a state carried
 * over from another session on the same netlist structure);
 * dm_solver_advance integrates to t, stopping exactly there;
 * dm_solver_restart re-initializes the integrator at the current time from
 * the current state (after an input or a parameter changed in a way the
 * integrator's history does not know). The session keeps a copy of o. */
typedef struct dm_solver_session dm_solver_session;
int dm_solver_begin(dm_netlist *net, const dm_solver_opts *o, const double *y0,
                    const double *yp0, dm_solver_session **out, dm_error *err);
int dm_solver_advance(dm_solver_session *s, double t, dm_error *err);
int dm_solver_restart(dm_solver_session *s, dm_error *err);
double dm_solver_time(const dm_solver_session *s);
const double *dm_solver_y(const dm_solver_session *s);
const double *dm_solver_yp(const dm_solver_session *s);
void dm_solver_session_stats(const dm_solver_session *s, dm_solver_stats *st);
void dm_solver_end(dm_solver_session *s);

/* IDA's return flag in words. */
const char *dm_solver_flag_words(int flag);

#endif

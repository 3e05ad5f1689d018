/* The dyno program's runs (`damper sweep`, docs/sweep.md): the model
 * prepared once per --over value (a copy per thread) with its static (gas)
 * force; then one run per velocity and value, the stroke input a sine of
 * the run's amplitude at the frequency of its peak velocity, the last of
 * `cycles` cycles kept and reduced by the dyno conventions (dm_dyno.h).
 * The runs go on threads and, across processes, on dm_dist (dm_dist.h):
 * rank 0 then holds every run's result as one process would. Rendering
 * (tables, plots, files) is the caller's. Never prints. */
#ifndef DM_SWEEP_H
#define DM_SWEEP_H

#include <signal.h>
#include <stddef.h>

#include "dm_dist.h"
#include "dm_dyno.h"
#include "dm_error.h"
#include "dm_sim.h"

/* hydraulic chambers whose pressure is watched (the first ones) */
#define DM_SWEEP_MAX_CH 64
/* the longest chamber name kept (a model's, DM_MODEL_MAX_NAME) */
#define DM_SWEEP_MAX_NAME 128
/* the vapour pressure of a chamber without p_vap (the oil's default) */
#define DM_SWEEP_P_VAP_DEFAULT 2000.0
/* cavitation: below p_vap + this many dp_cav (the vapour volume is then
 * softplus(-5) = 0.7 % of the liquid's) */
#define DM_SWEEP_CAV_WIDTHS 5.0
/* how long the static run holds the stroke at mid-stroke [s] */
#define DM_SWEEP_STATIC_T 1.0

typedef struct dm_sweep_run {
  /* what to run (dm_sweep_setup) */
  double v, stroke; /* peak velocity [m/s], the sine's amplitude [m] */
  char over_text[64];
  /* what it gave */
  int done, rc;      /* done: finished (rc 0 or a failure of the model) */
  dm_dyno_cycle cyc; /* the last cycle by the dyno conventions */
  double f_gas;      /* the static force the forces are corrected by */
  double p_min;      /* lowest chamber pressure [Pa] (NaN: no chamber) */
  size_t p_where;    /* the chamber where it is */
  int cavitation;    /* some chamber below its threshold */
  long steps;
  double *loop; /* the last cycle: rows of time, x, v, F, pressures */
  size_t loop_n, loop_cap;
  char msg[sizeof(((dm_error *)0)->msg)];
} dm_sweep_run;

/* The model prepared for one --over value (the value set when the model
 * is read, so that any parameter can be swept, a disc stack's text too),
 * one copy per thread; the drive, x, v and force handles are the same in
 * every copy. */
typedef struct dm_sweep_prep {
  dm_sim_pool *pool;
  int rc;
  /* the gas force: `force` with the stroke held at mid-stroke, at rest,
   * after DM_SWEEP_STATIC_T (NaN if that run failed) */
  double f_static;
  char msg[sizeof(((dm_error *)0)->msg)];
} dm_sweep_prep;

typedef struct dm_sweep {
  /* the program, set by the caller */
  const char *model;    /* the model file */
  const char *drive;    /* the stroke input ("dyno.x") */
  const char *force;    /* the force output ("dyno.F") */
  const char *over_key; /* the --over parameter, or NULL */
  /* overrides for every run, before the --over value; then timeout
   * ("solver.max_wall_time=T", or NULL) */
  const char *const *sets;
  size_t n_sets;
  const char *timeout;
  int cycles;          /* >= 2; the last one is evaluated */
  double half_window;  /* |x| around mid-stroke, HUGE_VAL: whole cycle */
  double window_share; /* the window as a share of each run's amplitude,
                          NaN if half_window holds */
  const volatile sig_atomic_t *stop; /* may be NULL */
  /* the chambers watched (dm_sweep_chambers) */
  size_t n_ch, stride; /* chambers; doubles per loop row (4 + n_ch) */
  char ch_name[DM_SWEEP_MAX_CH][DM_SWEEP_MAX_NAME + 1];
  double ch_thr[DM_SWEEP_MAX_CH]; /* cavitation threshold [Pa] */
  /* the runs, n_over x n_vel (--over value a, velocity b at a n_vel + b)
   * and the model per --over value (dm_sweep_setup) */
  dm_sweep_run *runs;
  size_t n_runs, n_vel, n_over;
  dm_sweep_prep *prep;
  int h_drive, h_out[3 + DM_SWEEP_MAX_CH];
} dm_sweep;

/* The model's hydraulic chambers (a hydraulic port and an output p) and
 * their cavitation thresholds: p_min if finite, else each one's p_vap
 * (DM_SWEEP_P_VAP_DEFAULT without) plus DM_SWEEP_CAV_WIDTHS dp_cav. The
 * model read with sets (n_sets); a model that does not read has none (its
 * error is dm_sweep_check's). Sets n_ch and stride. */
void dm_sweep_chambers(dm_sweep *sw, const char *const *sets, size_t n_sets,
                       double p_min);

/* The model, the sets, the drive and the force, tried once (no run): a
 * mistake there is refused before any run. */
int dm_sweep_check(dm_sweep *sw, dm_error *err);

/* The runs: n_vel velocities (strokes[b] the amplitude of velocity b, or
 * NULL: `stroke` for all) for each of n_over --over values (texts, NULL
 * entries or NULL for none), and the model prepared for each value with
 * `copies` copies (one per thread), unless stop is set. */
int dm_sweep_setup(dm_sweep *sw, const double *vels, const double *strokes,
                   double stroke, size_t n_vel, const char *const *overs,
                   size_t n_over, size_t copies, dm_error *err);

/* Runs every run on up to n_threads threads of this process and, with d
 * (NULL: this process alone), across d's ranks; on rank 0 every run's
 * result is then in sw->runs. done (may be NULL) as for dm_dist_run.
 * Returns 0, or an error of d (a run's own failure is in its rc). */
int dm_sweep_run_all(dm_sweep *sw, dm_dist *d, int n_threads,
                     void (*done)(void *ctx, size_t n_done), void *done_ctx,
                     dm_error *err);

void dm_sweep_free(dm_sweep *sw);

#endif

/* Least-squares estimation of a model's free parameters on measured data
 * (GSL's trust-region Levenberg-Marquardt, gsl_multifit_nlinear). Every
 * evaluation simulates the model on every data file, driven by the
 * measured excitation; the Jacobian comes from central differences, two
 * simulation per parameter and file, run in parallel. Each compared
 * signal also gets a sensor offset unless the experiment says otherwise.
 *
 * Bounds are kept by a smooth change of variable (logistic in the
 * parameter, or in its logarithm when the bounds are positive and span
 * two decades or more); standard errors come from the covariance
 * s^2 (J^T J)^-1 in the parameters themselves, with s^2 the residual
 * variance of the fit, widened for residuals correlated in time, and
 * combined with the numerical uncertainty of locating the minimum of a
 * cost that is smooth only to the solver's noise. */
#ifndef DM_FIT_H
#define DM_FIT_H

#include "dm_data.h"

typedef struct dm_fit_problem {
  const char *model;
  const dm_experiment *e;
  const dm_data *data;
  size_t n_data;
  /* per file, per sample: 1 = used by the fit, 0 = held out (NULL: all
   * samples are used) */
  unsigned char *const *train;
  const char *const *sets; /* extra overrides for every run */
  size_t n_sets;
  int threads;  /* simulations in parallel (>= 1) */
  int max_iter; /* 0: the default (50) */
  /* per free parameter: 1 = scan its range coarsely before the local
   * search (NULL: none) */
  const unsigned char *scan;
  /* a global look before the local search: this many points of a Latin
   * hypercube over the free parameters' ranges (in the coordinates the
   * fit uses: logarithmic for wide positive ranges), simulated in
   * parallel; the local search starts from the best of them and the
   * initial values (0: from the initial values only) */
  int starts;
  /* 1: no search at all; the model at its initial values (the offsets
   * alone are fitted), to predict a file with an already fitted model */
  int predict;
  /* > 0: the solver's relative tolerance for every simulation (as
   * dm_study_rtol gives it), unless sets hold a solver.rtol of the user's,
   * which wins */
  double rtol;
  /* called on the calling thread as the fit goes ("global look at 20
   * points", "iteration 3 of at most 50"), for a progress line; NULL:
   * none */
  void (*progress)(void *user, const char *what);
  void *progress_user;
  /* across processes (mpirun; NULL: this process alone): rank 0 calls
   * dm_fit_run and the others dm_fit_serve with the same problem; each
   * batch of simulations is shared among the ranks (docs/scaling.md) */
  struct dm_dist *dist;
} dm_fit_problem;

typedef struct dm_fit_result {
  size_t n_par; /* free parameters, then offsets */
  char **names;
  const char **units;
  double *initial, *value, *corr; /* corr: n_par x n_par */
  /* standard errors: the statistical part (residual variance and
   * correlation time) and the numerical part (how well a cost that is
   * smooth only to the solver's noise locates its minimum), combined in
   * quadrature in stderr_; stderr_num alone */
  double *stderr_, *stderr_num;
  /* -1 / +1: the value sits on its lower / upper bound (within 0.3 % of
   * the range in the fit's coordinate, logarithmic where the fit is; for
   * an offset, at 99 % of its bound), else 0 */
  int *at_bound;
  double *lo, *hi; /* the bounds (SI) */
  size_t n_train, n_holdout;
  /* RMS of (model - data) in the compared signal's unit (with several
   * compared signals: each divided by its measured standard deviation) */
  double rms_train0, rms_holdout0; /* at the initial values */
  double rms_train, rms_holdout;   /* at the fitted values */
  double bic; /* n ln(RSS/n) + k ln n over the training samples */
  double tau; /* integrated autocorrelation time of the residuals, in
                 samples (1 for white noise): the standard errors are
                 widened by sqrt(tau) */
  int iterations, converged;
  long simulations;
  int starts_tried;         /* points of the global look (0: none) */
  double start_cost_spread; /* best / initial cost of the look (<= 1) */
  double **pred; /* per file * n_compare + c: the fitted model's output */
} dm_fit_result;

/* Fits; on a failing simulation at the initial values the error names the
 * file and the failure. A simulation failing at a trial point only makes
 * the step be rejected. */
int dm_fit_run(const dm_fit_problem *pb, dm_fit_result *res, dm_error *err);
/* A rank but 0 of pb->dist while rank 0 runs dm_fit_run on the same
 * problem: prepares the same simulations and runs its share of every
 * batch rank 0 sends, until the fit is over. */
int dm_fit_serve(const dm_fit_problem *pb, dm_error *err);
void dm_fit_result_free(dm_fit_result *res, size_t n_pred);
/* Does sets hold the user's solver.rtol (which wins over pb->rtol)? */
int dm_fit_user_rtol(const char *const *sets, size_t n_sets);
/* Does the fit move parameter f in its logarithm (positive bounds two
 * decades or more apart)? */
int dm_fit_logscale(const dm_fit_param *f);
/* v kept at least `margin` (a fraction of the range, in the fit's
 * coordinate) inside f's bounds: a start on a bound cannot move (the
 * logistic's slope vanishes there), one just inside can. */
double dm_fit_inside(const dm_fit_param *f, double v, double margin);
/* The global look's size for n free parameters: 4 n + 4, at most 40. */
int dm_fit_default_starts(size_t n_free);

/* Writes the fitted model as YAML: a file that `extends` the model and
 * sets every fitted parameter's targets to its value (SI); the sensor
 * offsets are not part of the model and go in a comment. `note` is a
 * comment line at the top (may be NULL). Atomic. */
int dm_fit_write_yaml(const char *path, const char *model,
                      const dm_experiment *e, const dm_fit_result *res,
                      const char *note, dm_error *err);

#endif

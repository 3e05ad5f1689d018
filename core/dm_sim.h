/* A prepared simulation (in the spirit of SQLite's prepare/bind): a model is
 * read once; parameters, inputs and outputs are looked up by path once, as
 * handles; values are then set by handle and the model run many times, with
 * no YAML text built, no file re-read and no string passed per run.
 *
 *   dm_sim *s;
 *   dm_sim_open(dm_builtin_register, "models/monotube.yaml", NULL, 0, &s,
 *               &err);
 *   dm_sim_param(s, "bleed.clicks", &h_clicks, &err);
 *   dm_sim_output(s, "dyno.F", &h_force, &err);
 *   dm_sim_set(s, h_clicks, 10, &err);
 *   dm_sim_run(s, sample_fn, user, &stats, &err);
 *
 * Two ways to integrate: dm_sim_run from t_start to t_end with samples
 * every dt_out (as `damper run`), or dm_sim_start then dm_sim_step to any
 * later time (co-simulation: inputs may be set between steps).
 *
 * A handle is an index into the simulation's own tables; it stays valid
 * for the simulation's life and in its clones. After a parameter is set,
 * the next run rebuilds the instances from the model already read (every
 * component's setup runs again; no YAML, no file); a parameter that shapes
 * the structure of the equations (a composite's, a text one) is refused by
 * the lookup with a message naming it. One dm_sim is used by
 * one thread at a time; dm_sim_clone gives another thread its own. The
 * library never prints. */
#ifndef DM_SIM_H
#define DM_SIM_H

#include <stddef.h>

#include "dm_component.h"
#include "dm_error.h"

DM_API_BEGIN

typedef struct dm_sim dm_sim;

/* How samples of an input given as arrays become a function of time (the
 * `interp:` of a csv or table input). */
typedef enum dm_sim_interp {
  DM_SIM_LINEAR = 0, /* piecewise linear (the rate jumps at each sample) */
  DM_SIM_SPLINE = 1, /* natural cubic spline through every sample */
  DM_SIM_SMOOTH = 2  /* smoothing spline whose residual is the given noise
                        (or, noise <= 0, the noise estimated from the
                        samples): sensor noise is not differentiated */
} dm_sim_interp;

/* Counters of the last run or of the steps since dm_sim_start. */
typedef struct dm_sim_stats {
  long steps, res_evals, jac_evals, events;
  double t_reached; /* where the integration stands (or stopped) */
  size_t n_samples; /* samples handed to the callback */
} dm_sim_stats;

/* Fills a new registry with the component types a model may use (for
 * example dm_builtin_register, components/dm_builtin.h); NULL: none, only
 * those the model declares or loads from plugins. */
typedef int (*dm_sim_types_fn)(dm_registry *reg, dm_error *err);

/* Reads the model at path and builds its equations. The simulation owns a
 * registry of its own, filled by types, so that simulations on different
 * threads share nothing. sets: n_sets overrides "comp.param=VALUE" or
 * "solver.key=VALUE" applied as if written in the file. */
int dm_sim_open(dm_sim_types_fn types, const char *path,
                const char *const *sets, size_t n_sets, dm_sim **out,
                dm_error *err);
/* As dm_sim_open, from YAML text of len bytes. name is used in messages
 * ("<string>" if NULL); relative paths in the text (csv inputs, extends,
 * plugins) are relative to dir (the working directory if NULL). */
int dm_sim_open_string(dm_sim_types_fn types, const char *yaml, size_t len,
                       const char *name, const char *dir, dm_sim **out,
                       dm_error *err);
void dm_sim_close(dm_sim *s);
/* A simulation of the same model with the same parameter values, inputs,
 * time span, tolerances and handles, for another thread. It reads the
 * model's files again (once). */
int dm_sim_clone(const dm_sim *s, dm_sim **out, dm_error *err);

/* Handles. A parameter is "component.parameter" (a REAL parameter; SI). An
 * input is either the name of an input declared under `inputs:` (every
 * parameter it drives) or "component.parameter" of a SIGNAL parameter.
 * An output is any path `outputs:` accepts ("dyno.F", "ch1.p", "or.a.Q").
 * Errors name the path and list what exists. */
int dm_sim_param(dm_sim *s, const char *path, int *handle, dm_error *err);
int dm_sim_input(dm_sim *s, const char *path, int *handle, dm_error *err);
int dm_sim_output(dm_sim *s, const char *path, int *handle, dm_error *err);
/* The model's own `outputs:` list, as output handles 0..n-1 in its order
 * (looked up when the simulation was opened); a model that lists none
 * has every node's across variable ("ch1.p") and every internal unknown
 * ("valve.Q") instead, as `damper run` writes them. */
size_t dm_sim_n_model_outputs(const dm_sim *s);

/* What a simulation is: for a summary (`damper run`). The struct is
 * append-only: new fields are added at its end, and dm_sim_get_info fills
 * the first size bytes only (pass sizeof(dm_sim_info)), so a program
 * built against an older header still works with a newer library. */
typedef struct dm_sim_info {
  const char *model; /* the model's name */
  const char *file;  /* the model file (or the name given to open_string) */
  size_t n_components, n_nodes;
  size_t n_unknowns, nnz;        /* equations, nonzeros of the Jacobian */
  const char *solver;            /* "IDA" or "fixed-step BDF2" */
  const char *linsol;            /* the linear solver: "KLU" or "dense" */
  double t_start, t_end, dt_out; /* the span of dm_sim_run, s */
} dm_sim_info;
void dm_sim_get_info(const dm_sim *s, dm_sim_info *out, size_t size);

/* Names and SI units of what a handle designates (valid for the
 * simulation's life). */
const char *dm_sim_param_name(const dm_sim *s, int h);
const char *dm_sim_param_unit(const dm_sim *s, int h);
const char *dm_sim_input_name(const dm_sim *s, int h);
const char *dm_sim_input_unit(const dm_sim *s, int h);
const char *dm_sim_output_name(const dm_sim *s, int h);
const char *dm_sim_output_unit(const dm_sim *s, int h);

/* Parameter values. dm_sim_set takes SI; dm_sim_set_text takes a quantity
 * with a unit ("35 bar", "0.2 mm"; a bare number is SI). The value is
 * checked against the parameter's range (the message names component,
 * type and parameter). */
int dm_sim_set(dm_sim *s, int h, double si, dm_error *err);
int dm_sim_set_text(dm_sim *s, int h, const char *quantity, dm_error *err);
double dm_sim_get(const dm_sim *s, int h);

/* An input from n samples (t strictly increasing, s; v in the input's SI
 * unit), copied; held constant outside [t[0], t[n-1]]. noise: for
 * DM_SIM_SMOOTH, the samples' noise in SI (<= 0: estimated). */
int dm_sim_set_input(dm_sim *s, int h, const double *t, const double *v,
                     size_t n, dm_sim_interp interp, double noise,
                     dm_error *err);
/* An input held at a value with a given rate (co-simulation: what a master
 * sets at a communication point, extrapolated linearly until the next):
 * v(t) = value + rate (t - t_ref). */
int dm_sim_set_input_value(dm_sim *s, int h, double t_ref, double value,
                           double rate, dm_error *err);

/* An input as a sine: offset + amplitude sin(2 pi frequency t + phase),
 * as `{type: sine}` in a model (a dyno program). */
int dm_sim_set_input_sine(dm_sim *s, int h, double amplitude, double frequency,
                          double phase, double offset, dm_error *err);

/* The time span and output step of dm_sim_run (s); the model's `solver:`
 * section gives the initial ones. */
int dm_sim_set_time(dm_sim *s, double t_start, double t_end, double dt_out,
                    dm_error *err);
void dm_sim_get_time(const dm_sim *s, double *t_start, double *t_end,
                     double *dt_out);
/* Solver tolerances (rtol, and atol relative to each unknown's nominal
 * scale), as solver.rtol / solver.atol. */
int dm_sim_set_tolerances(dm_sim *s, double rtol, double atol, dm_error *err);

/* Called at t_start and every output time with the values of the n
 * requested outputs (in the order given to dm_sim_run); non-zero stops the
 * run with that code (the callback fills err). */
typedef int (*dm_sim_sample_fn)(void *user, double t, const double *values,
                                dm_error *err);
/* Integrates from t_start to t_end. outputs: n_out output handles (NULL
 * with n_out 0: the model's `outputs:`). On a solver failure the samples
 * before it have been handed to fn and the error names time and
 * component. */
int dm_sim_run(dm_sim *s, const int *outputs, size_t n_out, dm_sim_sample_fn fn,
               void *user, dm_sim_stats *st, dm_error *err);

/* A pool of copies of one simulation for a parallel study (a sweep's runs,
 * a fit's simulations): dm_sim_pool_take waits for an idle copy and hands
 * it out; dm_sim_pool_give returns it. The copies are clones of s made
 * when the pool is created (s itself is the first; the pool owns it). */
typedef struct dm_sim_pool dm_sim_pool;
int dm_sim_pool_new(dm_sim *s, size_t copies, dm_sim_pool **out, dm_error *err);
dm_sim *dm_sim_pool_take(dm_sim_pool *p);
void dm_sim_pool_give(dm_sim_pool *p, dm_sim *s);
/* Copy i (0 .. copies - 1), to set every copy alike between studies
 * (while none is taken). */
dm_sim *dm_sim_pool_at(dm_sim_pool *p, size_t i);
size_t dm_sim_pool_size(const dm_sim_pool *p);
void dm_sim_pool_free(dm_sim_pool *p);

/* Co-simulation. dm_sim_start computes the consistent initial point at t0;
 * dm_sim_step integrates to t (> the current time), handling events on the
 * way; dm_sim_read writes the current values of n outputs. Changing a
 * parameter or an input between steps takes effect from the current time
 * (the integrator restarts there). dm_sim_reset returns to the state
 * before dm_sim_start. */
int dm_sim_start(dm_sim *s, double t0, dm_error *err);
int dm_sim_step(dm_sim *s, double t, dm_error *err);
int dm_sim_read(dm_sim *s, const int *outputs, size_t n, double *values,
                dm_error *err);
double dm_sim_time(const dm_sim *s);
void dm_sim_stats_get(const dm_sim *s, dm_sim_stats *st);
void dm_sim_reset(dm_sim *s);

DM_API_END

#endif

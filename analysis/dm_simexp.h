/* One simulation of a model on one data file: the model driven by the
 * measured excitation (the data columns become csv inputs), from the
 * file's first to its last time, with the compared outputs returned at
 * the data's sample times. */
#ifndef DM_SIMEXP_H
#define DM_SIMEXP_H

#include "dm_data.h"

typedef struct dm_simexp_out {
  double **pred;  /* per compared output: d->n values (caller's arrays) */
  size_t n_valid; /* samples computed: all of them unless the run failed */
  long steps;
} dm_simexp_out;

/* A model prepared for runs on data files (core/dm_sim.h): per file,
 * `copies` simulations (one per thread that may run at once), each read
 * once, driven by the file's measured excitation (its reconstruction, as
 * the experiment's interp says), with the time span and output step of
 * the file and the compared outputs looked up once. sets: overrides for
 * every run, applied when the model is read; targets: the n_targets
 * parameters ("comp.param") each run may set. */
typedef struct dm_simexp dm_simexp;
int dm_simexp_open(const char *model, const dm_experiment *e,
                   const dm_data *data, size_t n_data, const char *const *sets,
                   size_t n_sets, const char *const *targets, size_t n_targets,
                   int copies, dm_simexp **out, dm_error *err);
/* One run on file f with the targets' values (SI; NAN: left as they are);
 * thread-safe (it takes one of the file's idle copies, waiting for one if
 * all are busy). Output as dm_simexp_run. */
int dm_simexp_eval(dm_simexp *x, size_t f, const double *values,
                   dm_simexp_out *out, dm_error *err);
void dm_simexp_close(dm_simexp *x);

/* sets: extra "comp.param=VALUE" overrides (the fit's parameter values).
 * On a solver failure the samples before it are in pred, n_valid says how
 * many, and the error is returned (the message names time and
 * component). */
int dm_simexp_run(const char *model, const dm_experiment *e, const dm_data *d,
                  const char *const *sets, size_t n_sets, dm_simexp_out *out,
                  dm_error *err);

/* The value of a node's across variable (e.g. its pressure) at the
 * consistent initial point of a run on d. */
int dm_simexp_initial(const char *model, const dm_experiment *e,
                      const dm_data *d, const char *const *sets, size_t n_sets,
                      const char *node, double *value, dm_error *err);

/* Loads a model with the built-in types (and the plugins it lists) and
 * builds its netlist (net NULL: the model only). Free all three with
 * dm_simexp_unload, even on error. */
int dm_simexp_load(const char *model, const char *const *sets, size_t n_sets,
                   dm_registry **reg, dm_model **m, dm_netlist **net,
                   dm_error *err);
void dm_simexp_unload(dm_registry *reg, dm_model *m, dm_netlist *net);

#endif

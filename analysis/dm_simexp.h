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

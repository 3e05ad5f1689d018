/* Test helper: load a model, simulate it through the public API and keep
 * the series of a few output paths. */
#ifndef DM_RUNSIM_H
#define DM_RUNSIM_H

#include <stdlib.h>
#include <string.h>

#include "dm_builtin.h"
#include "dm_probe.h"
#include "dm_solver.h"

typedef struct dm_runsim {
  size_t n_paths, n, cap;
  double *t; /* n samples */
  double *v; /* n x n_paths */
  dm_probe *pr;
  dm_netlist *net;
  dm_solver_stats st;
  dm_error err;
  int rc;
} dm_runsim;

static inline int dm_runsim_sample(void *user, double t, const double *y,
                                   const double *yp, dm_error *err) {
  dm_runsim *s = user;
  (void)err;
  if (s->n == s->cap) {
    s->cap = s->cap ? 2 * s->cap : 1024;
    s->t = realloc(s->t, s->cap * sizeof *s->t);
    s->v = realloc(s->v, s->cap * s->n_paths * sizeof *s->v);
  }
  s->t[s->n] = t;
  int rc = dm_probe_eval(s->net, s->pr, s->n_paths, t, y, yp,
                         s->v + s->n * s->n_paths);
  s->n++;
  return rc;
}

/* Returns the error code; s->err holds the message. `extra` is a
 * NULL-terminated list of types registered beside the built-ins, or NULL. */
static inline int dm_runsim_run_with(dm_runsim *s,
                                     const dm_component_type *const *extra,
                                     const char *path, const char *const *sets,
                                     size_t n_sets, const char *const *paths,
                                     size_t n_paths) {
  memset(s, 0, sizeof *s);
  dm_registry *reg = NULL;
  dm_model *m = NULL;
  s->n_paths = n_paths;
  s->pr = calloc(n_paths, sizeof *s->pr);
  int rc = dm_registry_new(&reg, &s->err);
  if (!rc)
    rc = dm_builtin_register(reg, &s->err);
  if (!rc && extra)
    rc = dm_registry_add_all(reg, extra, &s->err);
  if (!rc)
    rc = dm_model_load(path, reg, sets, n_sets, &m, &s->err);
  if (!rc)
    rc = dm_netlist_build(m, &s->net, &s->err);
  for (size_t i = 0; !rc && i < n_paths; i++)
    rc = dm_probe_resolve(s->net, paths[i], NULL, &s->pr[i], &s->err);
  if (!rc)
    rc = dm_solver_run(s->net, &m->opts, dm_runsim_sample, s, &s->st, &s->err);
  dm_netlist_free(s->net);
  s->net = NULL;
  dm_model_free(m);
  dm_registry_free(reg);
  s->rc = rc;
  return rc;
}

static inline int dm_runsim_run(dm_runsim *s, const char *path,
                                const char *const *sets, size_t n_sets,
                                const char *const *paths, size_t n_paths) {
  return dm_runsim_run_with(s, NULL, path, sets, n_sets, paths, n_paths);
}

static inline void dm_runsim_free(dm_runsim *s) {
  free(s->t);
  free(s->v);
  free(s->pr);
}

static inline double dm_runsim_at(const dm_runsim *s, size_t k, size_t path) {
  return s->v[k * s->n_paths + path];
}

#endif

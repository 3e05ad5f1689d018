/* The samples of a run kept in memory: one row per output time, the time
 * and then each probe's value (the layout of an output CSV row). */
#ifndef DM_RECORD_H
#define DM_RECORD_H

#include "dm_probe.h"

typedef struct dm_record {
  dm_netlist *net;
  const dm_probe *probes;
  size_t n_probes;
  size_t n, cap; /* rows */
  double *rows;  /* n rows of 1 + n_probes values */
} dm_record;

/* A dm_sample_fn (dm_solver.h) with user = the dm_record: appends a row. */
int dm_record_sample(void *user, double t, const double *y, const double *yp,
                     dm_error *err);
/* A dm_sim_sample_fn (dm_sim.h) with user = the dm_record (n_probes
 * values per row; net and probes unused): appends a row. */
int dm_record_values(void *user, double t, const double *values, dm_error *err);
/* Row i, or column j (0: time) of row i. */
static inline double *dm_record_row(const dm_record *r, size_t i) {
  return r->rows + i * (1 + r->n_probes);
}
void dm_record_free(dm_record *r);

#endif

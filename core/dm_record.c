#include "dm_record.h"

#include <stdlib.h>
#include <string.h>

/* A new row at the end (time and n_probes values), or NULL. */
static double *record_row(dm_record *r, dm_error *err) {
  size_t w = 1 + r->n_probes;
  if (r->n == r->cap) {
    size_t cap = r->cap ? 2 * r->cap : 256;
    double *d = realloc(r->rows, cap * w * sizeof *d);
    if (!d) {
      dm_error_set(err, DM_ENOMEM, "out of memory");
      return NULL;
    }
    r->rows = d;
    r->cap = cap;
  }
  return r->rows + r->n * w;
}

int dm_record_sample(void *user, double t, const double *y, const double *yp,
                     dm_error *err) {
  dm_record *r = user;
  double *row = record_row(r, err);
  if (!row)
    return DM_ENOMEM;
  row[0] = t;
  if (dm_probe_eval(r->net, r->probes, r->n_probes, t, y, yp, row + 1))
    return dm_error_set(err, DM_ESOLVER, "an output failed at t = %g s", t);
  r->n++;
  return DM_OK;
}

int dm_record_values(void *user, double t, const double *values,
                     dm_error *err) {
  dm_record *r = user;
  double *row = record_row(r, err);
  if (!row)
    return DM_ENOMEM;
  row[0] = t;
  memcpy(row + 1, values, r->n_probes * sizeof *values);
  r->n++;
  return DM_OK;
}

void dm_record_free(dm_record *r) {
  free(r->rows);
  memset(r, 0, sizeof *r);
}

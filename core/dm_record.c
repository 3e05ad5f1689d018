#include "dm_record.h"

#include <stdlib.h>
#include <string.h>

int dm_record_sample(void *user, double t, const double *y, const double *yp,
                     dm_error *err) {
  dm_record *r = user;
  size_t w = 1 + r->n_probes;
  if (r->n == r->cap) {
    size_t cap = r->cap ? 2 * r->cap : 256;
    double *d = realloc(r->rows, cap * w * sizeof *d);
    if (!d)
      return dm_error_set(err, DM_ENOMEM, "out of memory");
    r->rows = d;
    r->cap = cap;
  }
  double *row = r->rows + r->n * w;
  row[0] = t;
  if (dm_probe_eval(r->net, r->probes, r->n_probes, t, y, yp, row + 1))
    return dm_error_set(err, DM_ESOLVER, "an output failed at t = %g s", t);
  r->n++;
  return DM_OK;
}

void dm_record_free(dm_record *r) {
  free(r->rows);
  memset(r, 0, sizeof *r);
}

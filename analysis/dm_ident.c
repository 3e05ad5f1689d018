#include "dm_ident.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

void dm_ident_analyze(const dm_fit_result *r, dm_ident *id) {
  memset(id, 0, sizeof *id);
  id->n_par = r->n_par < 128 ? r->n_par : 128;
  for (size_t k = 0; k < id->n_par; k++) {
    double half = 1.96 * r->stderr_[k], range = r->hi[k] - r->lo[k];
    if (r->at_bound[k])
      id->state[k] = DM_IDENT_AT_BOUND;
    else if (isfinite(half) &&
             (half <= 0.25 * fabs(r->value[k]) ||
              (range > 0 && isfinite(range) && half <= 0.1 * range)))
      id->state[k] = DM_IDENT_DETERMINED;
    else
      id->state[k] = DM_IDENT_LOOSE;
  }
  for (size_t a = 0; a < id->n_par; a++)
    for (size_t b = a + 1; b < id->n_par; b++) {
      double c = r->corr[a * r->n_par + b];
      if (fabs(c) > DM_IDENT_CORR && id->n_pairs < DM_IDENT_MAX_PAIRS) {
        id->pair[id->n_pairs][0] = a;
        id->pair[id->n_pairs][1] = b;
        id->pair_r[id->n_pairs++] = c;
      }
    }
}

const char *dm_ident_state_name(dm_ident_state s) {
  static const char *const names[] = {"determined", "loose", "at_bound"};
  return names[s];
}

typedef struct ident_buf {
  char *p;
  size_t len, n;
} ident_buf;

static void ident_add(ident_buf *b, const char *fmt, ...)
    __attribute__((format(printf, 2, 3)));
static void ident_add(ident_buf *b, const char *fmt, ...) {
  if (b->n >= b->len)
    return;
  va_list ap;
  va_start(ap, fmt);
  int k = vsnprintf(b->p + b->n, b->len - b->n, fmt, ap);
  va_end(ap);
  if (k > 0)
    b->n += (size_t)k;
}

/* "a, b and c" over the parameters in state st; returns their count. */
static size_t ident_list(ident_buf *b, const dm_fit_result *r,
                         const dm_ident *id, dm_ident_state st) {
  size_t n = 0, total = 0;
  for (size_t k = 0; k < id->n_par; k++)
    total += id->state[k] == st;
  for (size_t k = 0; k < id->n_par; k++) {
    if (id->state[k] != st)
      continue;
    n++;
    ident_add(b, "%s%s",
              n == 1       ? ""
              : n == total ? " and "
                           : ", ",
              r->names[k]);
  }
  return total;
}

void dm_ident_words(const dm_fit_result *r, const dm_ident *id, char *buf,
                    size_t len) {
  ident_buf b = {buf, len, 0};
  buf[0] = '\0';
  size_t n;
  if (id->n_par == 0) {
    ident_add(&b, "nothing is fitted.");
    return;
  }
  n = ident_list(&b, r, id, DM_IDENT_DETERMINED);
  if (n)
    ident_add(&b, " %s determined by the data. ", n == 1 ? "is" : "are");
  size_t n_loose = 0;
  for (size_t k = 0; k < id->n_par; k++)
    n_loose += id->state[k] == DM_IDENT_LOOSE;
  if (n_loose) {
    ident_list(&b, r, id, DM_IDENT_LOOSE);
    ident_add(&b,
              " %s only loosely determined (95 %% interval wider than a "
              "quarter of the value). ",
              n_loose == 1 ? "is" : "are");
  }
  for (size_t k = 0; k < id->n_par; k++)
    if (id->state[k] == DM_IDENT_AT_BOUND)
      ident_add(&b,
                "%s sits on its %s bound %.4g %s: the data push it further, "
                "so its interval means nothing; the model lacks something "
                "this parameter is standing in for, or the bound is too "
                "tight. ",
                r->names[k], r->at_bound[k] < 0 ? "lower" : "upper",
                r->at_bound[k] < 0 ? r->lo[k] : r->hi[k], r->units[k]);
  for (size_t i = 0; i < id->n_pairs; i++)
    ident_add(&b,
              "%s and %s trade off (correlation %+.3f): the data fix a "
              "combination of the two, not each one. ",
              r->names[id->pair[i][0]], r->names[id->pair[i][1]],
              id->pair_r[i]);
  /* drop the trailing blank */
  while (b.n > 0 && b.n <= len && buf[b.n - 1] == ' ')
    buf[--b.n] = '\0';
}

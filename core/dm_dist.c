/* A pool's tasks across processes (dm_dist.h): a static cyclic share (task
 * k on rank k % size, so that tasks whose cost grows with k, as a sweep's
 * velocities, are spread evenly), run on each rank's own threads, and one
 * message per rank to rank 0 with its tasks' results: [k][len][bytes] per
 * task, k and len as uint64_t. */
#include "dm_dist.h"

#include <stdint.h>
#include <stdlib.h>
#include <string.h>

void dm_dist_single(dm_dist *d) { *d = (dm_dist){.rank = 0, .size = 1}; }

static int dist_env_int(const char *const *names, int fallback) {
  for (const char *const *n = names; *n; n++) {
    const char *v = getenv(*n);
    char *end;
    long x = v ? strtol(v, &end, 10) : 0;
    if (v && end != v && !*end && x >= 0 && x < 1 << 24)
      return (int)x;
  }
  return fallback;
}

int dm_dist_launched_size(void) {
  static const char *const names[] = {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", NULL};
  int n = dist_env_int(names, 1);
  return n < 1 ? 1 : n;
}

int dm_dist_launched_local_size(void) {
  static const char *const names[] = {"OMPI_COMM_WORLD_LOCAL_SIZE",
                                      "MPI_LOCALNRANKS", NULL};
  int n = dist_env_int(names, 1);
  return n < 1 ? 1 : n;
}

int dm_dist_launched_rank(void) {
  static const char *const names[] = {"OMPI_COMM_WORLD_RANK", "PMI_RANK", NULL};
  return dist_env_int(names, 0);
}

void dm_dist_put(dm_dist_buf *b, const void *data, size_t n) {
  if (b->failed || !n)
    return;
  if (b->cap - b->n < n) {
    size_t cap = b->cap ? b->cap : 4096;
    while (cap - b->n < n)
      cap *= 2;
    unsigned char *p = realloc(b->p, cap);
    if (!p) {
      b->failed = 1;
      return;
    }
    b->p = p;
    b->cap = cap;
  }
  memcpy(b->p + b->n, data, n);
  b->n += n;
}

int dm_dist_get(dm_dist_reader *r, void *out, size_t n) {
  if (r->n - r->at < n)
    return -1;
  memcpy(out, r->p + r->at, n);
  r->at += n;
  return 0;
}

size_t dm_dist_share(const dm_dist *d, size_t n_tasks) {
  size_t size = (size_t)d->size, rank = (size_t)d->rank;
  return n_tasks > rank ? (n_tasks - rank + size - 1) / size : 0;
}

/* The rank's i-th task is task rank + i size. */
typedef struct dist_local {
  const dm_dist *d;
  dm_pool_fn fn;
  void *ctx;
  void (*done)(void *ctx, size_t n_done);
} dist_local;

static void dist_task(void *arg, size_t i) {
  dist_local *l = arg;
  l->fn(l->ctx, (size_t)l->d->rank + i * (size_t)l->d->size);
}

static void dist_done(void *arg, size_t n_done) {
  dist_local *l = arg;
  l->done(l->ctx, n_done);
}

/* This rank's results as one message. */
static int dist_pack_all(const dm_dist *d, size_t n_tasks, void *ctx,
                         dm_dist_pack_fn pack, dm_dist_buf *b, dm_error *err) {
  for (size_t k = (size_t)d->rank; k < n_tasks; k += (size_t)d->size) {
    uint64_t head[2] = {k, 0};
    size_t at = b->n;
    dm_dist_put(b, head, sizeof head);
    int rc = pack(ctx, k, b);
    if (rc)
      return dm_error_set(err, rc, "task %zu: cannot pack its result", k);
    if (b->failed)
      return dm_error_set(err, DM_ENOMEM, "out of memory");
    head[1] = b->n - at - sizeof head;
    memcpy(b->p + at, head, sizeof head);
  }
  return 0;
}

/* Rank `from`'s message: exactly its tasks, in order. */
static int dist_unpack_all(const dm_dist *d, int from, size_t n_tasks,
                           void *ctx, dm_dist_unpack_fn unpack,
                           const unsigned char *p, size_t n, dm_error *err) {
  dm_dist_reader r = {.p = p, .n = n};
  for (size_t k = (size_t)from; k < n_tasks; k += (size_t)d->size) {
    uint64_t head[2];
    if (dm_dist_get(&r, head, sizeof head) || head[0] != k ||
        head[1] > r.n - r.at)
      return dm_error_set(err, DM_EINTERNAL,
                          "rank %d: its results end before task %zu (or are "
                          "not its tasks)",
                          from, k);
    dm_dist_reader one = {.p = r.p + r.at, .n = (size_t)head[1]};
    int rc = unpack(ctx, k, &one);
    if (rc || one.at != one.n)
      return dm_error_set(err, rc ? rc : DM_EINTERNAL,
                          "rank %d: task %zu: its result does not read back",
                          from, k);
    r.at += (size_t)head[1];
  }
  if (r.at != r.n)
    return dm_error_set(err, DM_EINTERNAL,
                        "rank %d: %zu bytes after its last task's result", from,
                        r.n - r.at);
  return 0;
}

int dm_dist_run(dm_dist *d, size_t n_tasks, int n_threads, dm_pool_fn fn,
                void *ctx, const volatile sig_atomic_t *stop,
                void (*done)(void *ctx, size_t n_done), dm_dist_pack_fn pack,
                dm_dist_unpack_fn unpack, dm_error *err) {
  if (d->size <= 1) {
    dm_pool_run(n_tasks, n_threads, fn, ctx, stop, done);
    return 0;
  }
  dist_local l = {.d = d, .fn = fn, .ctx = ctx, .done = done};
  dm_pool_run(dm_dist_share(d, n_tasks), n_threads, dist_task, &l, stop,
              done ? dist_done : NULL);
  if (d->rank != 0) {
    dm_dist_buf b = {0};
    int rc = dist_pack_all(d, n_tasks, ctx, pack, &b, err);
    if (!rc)
      rc = d->send(d->ctx, 0, b.p, b.n, err);
    free(b.p);
    return rc;
  }
  for (int from = 1; from < d->size; from++) {
    unsigned char *p = NULL;
    size_t n = 0;
    int rc = d->recv(d->ctx, from, &p, &n, err);
    if (!rc)
      rc = dist_unpack_all(d, from, n_tasks, ctx, unpack, p, n, err);
    free(p);
    if (rc)
      return rc;
  }
  return 0;
}

int dm_dist_agree(dm_dist *d, int rc, int *rcs, dm_error *err) {
  d->agreed = 1;
  d->agreed_mine = d->agreed_first = rc;
  if (d->size <= 1) {
    if (rcs)
      rcs[0] = rc;
    return rc;
  }
  int32_t *all = calloc((size_t)d->size, sizeof *all);
  if (!all)
    return dm_error_set(err, DM_ENOMEM, "out of memory");
  int trc = 0;
  if (d->rank != 0) {
    int32_t mine = rc;
    unsigned char *p = NULL;
    size_t n = 0;
    trc = d->send(d->ctx, 0, &mine, sizeof mine, err);
    if (!trc)
      trc = d->recv(d->ctx, 0, &p, &n, err);
    if (!trc && n != (size_t)d->size * sizeof *all)
      trc = dm_error_set(err, DM_EINTERNAL,
                         "rank 0's statuses are %zu bytes, not %zu", n,
                         (size_t)d->size * sizeof *all);
    if (!trc)
      memcpy(all, p, n);
    free(p);
  } else {
    all[0] = rc;
    for (int from = 1; !trc && from < d->size; from++) {
      unsigned char *p = NULL;
      size_t n = 0;
      trc = d->recv(d->ctx, from, &p, &n, err);
      if (!trc && n != sizeof *all)
        trc = dm_error_set(err, DM_EINTERNAL,
                           "rank %d's status is %zu bytes, not %zu", from, n,
                           sizeof *all);
      if (!trc)
        memcpy(&all[from], p, sizeof *all);
      free(p);
    }
    for (int to = 1; !trc && to < d->size; to++)
      trc = d->send(d->ctx, to, all, (size_t)d->size * sizeof *all, err);
  }
  int first = 0;
  for (int r = 0; r < d->size; r++) {
    if (rcs)
      rcs[r] = all[r];
    if (!first)
      first = all[r];
  }
  free(all);
  d->agreed_first = trc ? trc : first;
  return d->agreed_first;
}

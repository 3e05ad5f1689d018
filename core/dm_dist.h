/* The pool's tasks across processes (`mpirun -n N damper sweep`): every
 * process (a rank) runs the tasks k with k % size == rank on its own
 * threads (dm_pool), then the ranks but 0 send their tasks' results to
 * rank 0, which alone holds them all, as one process would after
 * dm_pool_run. A task's result is packed into bytes by the caller's pack
 * and read back by unpack on rank 0, so that rank 0 ends with the same
 * results whatever the number of ranks and threads: the outputs written
 * from them are the same bytes (on ranks of one CPU type and one build:
 * libm may take other code paths on another CPU).
 *
 * The transport is the caller's (dm_mpi.h: Open MPI), two blocking calls
 * of whole messages; the library itself needs no MPI. Internal to the
 * library (not installed); it never prints. */
#ifndef DM_DIST_H
#define DM_DIST_H

#include <signal.h>
#include <stddef.h>

#include "dm_error.h"
#include "dm_pool.h"

typedef struct dm_dist {
  int rank, size; /* this process, and how many there are (>= 1) */
  void *ctx;      /* the transport's */
  /* sends n bytes to rank `to`; blocks until the buffer may be reused */
  int (*send)(void *ctx, int to, const void *buf, size_t n, dm_error *err);
  /* receives the next message from rank `from` into *buf (malloc'd, the
   * caller frees it) of *n bytes */
  int (*recv)(void *ctx, int from, unsigned char **buf, size_t *n,
              dm_error *err);
  /* set by dm_dist_agree: it was called, with this rank's status, and
   * the first failure of any rank (0: all went on) */
  int agreed, agreed_mine, agreed_first;
} dm_dist;

/* One process alone (size 1, no transport): dm_dist_run is dm_pool_run. */
void dm_dist_single(dm_dist *d);

/* The size of the job this process was started in by a launcher (mpirun,
 * srun: the environment's OMPI_COMM_WORLD_SIZE or PMI_SIZE), 1 if none;
 * and this process' rank in it (0 if none). For a program that must know
 * before it starts MPI, or that was built without it. */
int dm_dist_launched_size(void);
int dm_dist_launched_rank(void);
/* How many of the job's processes are on this host (OMPI_COMM_WORLD_
 * LOCAL_SIZE or MPI_LOCALNRANKS), 1 if none. */
int dm_dist_launched_local_size(void);

/* A growing buffer of bytes, for pack; on allocation failure it keeps
 * failed set and takes nothing more. */
typedef struct dm_dist_buf {
  unsigned char *p;
  size_t n, cap;
  int failed;
} dm_dist_buf;
void dm_dist_put(dm_dist_buf *b, const void *data, size_t n);

/* Reading a packed result back: dm_dist_get copies n bytes to out and
 * returns 0, or -1 (out untouched) if fewer than n are left. */
typedef struct dm_dist_reader {
  const unsigned char *p;
  size_t n, at;
} dm_dist_reader;
int dm_dist_get(dm_dist_reader *r, void *out, size_t n);

/* Task k's result, packed (returns 0, or an error code) and read back on
 * rank 0 (an error code if the bytes are not one of pack's). */
typedef int (*dm_dist_pack_fn)(void *ctx, size_t k, dm_dist_buf *b);
typedef int (*dm_dist_unpack_fn)(void *ctx, size_t k, dm_dist_reader *r);

/* Every rank calls it with the same n_tasks: runs this rank's share of
 * fn(ctx, k) on up to n_threads threads (stop and done as for
 * dm_pool_run; done counts this rank's tasks), then gathers every result
 * on rank 0 (pack on the others, unpack on rank 0; tasks skipped by stop
 * are packed too, in whatever state fn left them). Returns 0, or an error
 * of the transport or of pack/unpack; on rank 0 the results of every task
 * are then in place. */
int dm_dist_run(dm_dist *d, size_t n_tasks, int n_threads, dm_pool_fn fn,
                void *ctx, const volatile sig_atomic_t *stop,
                void (*done)(void *ctx, size_t n_done), dm_dist_pack_fn pack,
                dm_dist_unpack_fn unpack, dm_error *err);

/* How many of n_tasks are this rank's. */
size_t dm_dist_share(const dm_dist *d, size_t n_tasks);

/* Every rank calls it once, with its status rc (0: ready to go on), at
 * the point where the ranks either all go on or all stop: rcs[r] (size
 * entries, may be NULL) receives rank r's. Returns the first non-zero
 * status in rank order, 0 if every rank is ready (or a transport error
 * as *err). */
int dm_dist_agree(dm_dist *d, int rc, int *rcs, dm_error *err);

#endif

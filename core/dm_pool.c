/* The worker pool: see dm_pool.h. */
#include "dm_pool.h"

#include <pthread.h>

#define DM_POOL_MAX_THREADS 256

typedef struct pool {
  dm_pool_fn fn;
  void *ctx;
  const volatile sig_atomic_t *stop;
  void (*done)(void *ctx, size_t n_done);
  size_t n, next, finished;
  pthread_mutex_t lock;
} pool;

static void *pool_worker(void *arg) {
  pool *p = arg;
  for (;;) {
    pthread_mutex_lock(&p->lock);
    size_t k = p->next < p->n && !(p->stop && *p->stop) ? p->next++ : p->n;
    pthread_mutex_unlock(&p->lock);
    if (k >= p->n)
      return NULL;
    p->fn(p->ctx, k);
    pthread_mutex_lock(&p->lock);
    p->finished++;
    if (p->done)
      p->done(p->ctx, p->finished);
    pthread_mutex_unlock(&p->lock);
  }
}

size_t dm_pool_run(size_t n_tasks, int n_threads, dm_pool_fn fn, void *ctx,
                   const volatile sig_atomic_t *stop,
                   void (*done)(void *ctx, size_t n_done)) {
  pool p = {.fn = fn, .ctx = ctx, .stop = stop, .done = done, .n = n_tasks};
  if (n_tasks == 0)
    return 0;
  if (pthread_mutex_init(&p.lock, NULL)) {
    /* no lock: every task on this thread, in order */
    size_t k = 0;
    for (; k < n_tasks && !(stop && *stop); k++) {
      fn(ctx, k);
      if (done)
        done(ctx, k + 1);
    }
    return k;
  }
  size_t nt = n_threads > 1 ? (size_t)n_threads : 1;
  if (nt > DM_POOL_MAX_THREADS)
    nt = DM_POOL_MAX_THREADS;
  if (nt > n_tasks)
    nt = n_tasks;
  pthread_t th[DM_POOL_MAX_THREADS];
  size_t started = 0;
  for (size_t i = 1; i < nt; i++)
    started += pthread_create(&th[started], NULL, pool_worker, &p) == 0;
  pool_worker(&p);
  for (size_t i = 0; i < started; i++)
    pthread_join(th[i], NULL);
  pthread_mutex_destroy(&p.lock);
  return p.finished;
}

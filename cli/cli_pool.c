/* The worker pool of the test programs (sweep, bench): tasks taken in
 * order by -j threads, a progress bar on a terminal, Ctrl-C stops handing
 * out new tasks, and the running ones stop at their next solver step
 * (cli_stop, set by the handler of cli_signal.c). */
#include <pthread.h>
#include <unistd.h>

#include "cli.h"

typedef struct pool {
  void (*task)(void *, size_t);
  void *ctx;
  size_t n, next, finished;
  int tty;
  pthread_mutex_t lock;
} pool;

static void *pool_worker(void *arg) {
  pool *p = arg;
  for (;;) {
    pthread_mutex_lock(&p->lock);
    size_t k = p->next < p->n && !cli_stop ? p->next++ : (size_t)-1;
    pthread_mutex_unlock(&p->lock);
    if (k == (size_t)-1)
      return NULL;
    p->task(p->ctx, k);
    pthread_mutex_lock(&p->lock);
    p->finished++;
    if (p->tty) {
      int w = 40, fill = (int)(w * p->finished / p->n);
      fprintf(stderr, "\r[%.*s%*s] %zu/%zu", fill,
              "========================================", w - fill, "",
              p->finished, p->n);
      fflush(stderr);
    }
    pthread_mutex_unlock(&p->lock);
  }
}

int cli_parallel(size_t n, long jobs, void (*task)(void *ctx, size_t k),
                 void *ctx) {
  pool p = {.task = task, .ctx = ctx, .n = n, .tty = isatty(STDERR_FILENO)};
  pthread_mutex_init(&p.lock, NULL);
  if (jobs < 1)
    jobs = 1;
  if ((size_t)jobs > n)
    jobs = (long)n;
  pthread_t th[256]; /* more threads than that would not help */
  long started = 0;
  for (long i = 0; i < jobs && i < 256; i++)
    started += pthread_create(&th[started], NULL, pool_worker, &p) == 0;
  if (started == 0)
    pool_worker(&p);
  for (long i = 0; i < started; i++)
    pthread_join(th[i], NULL);
  if (p.tty && n)
    fputc('\n', stderr);
  pthread_mutex_destroy(&p.lock);
  return cli_stop ? 1 : 0;
}

/* The worker pool of the test programs (sweep, bench) on the core's pool
 * (dm_pool.h): tasks taken in order by -j threads, a progress bar on a
 * terminal, Ctrl-C stops handing out new tasks, and the running ones stop
 * at their next solver step (cli_stop, set by the handler of
 * cli_signal.c). */
#include <unistd.h>

#include "cli.h"
#include "dm_pool.h"

typedef struct cli_pool {
  void (*task)(void *, size_t);
  void *ctx;
  size_t n;
} cli_pool;

static void cli_pool_task(void *arg, size_t k) {
  cli_pool *p = arg;
  p->task(p->ctx, k);
}

static void cli_pool_bar(void *arg, size_t finished) {
  const cli_pool *p = arg;
  int w = 40, fill = (int)((size_t)w * finished / p->n);
  fprintf(stderr, "\r[%.*s%*s] %zu/%zu", fill,
          "========================================", w - fill, "", finished,
          p->n);
  fflush(stderr);
}

int cli_parallel(size_t n, long jobs, void (*task)(void *ctx, size_t k),
                 void *ctx) {
  cli_pool p = {task, ctx, n};
  int tty = isatty(STDERR_FILENO);
  int nt = jobs < 1 ? 1 : jobs > 256 ? 256 : (int)jobs;
  dm_pool_run(n, nt, cli_pool_task, &p, &cli_stop, tty ? cli_pool_bar : NULL);
  if (tty && n)
    fputc('\n', stderr);
  return cli_stop ? 1 : 0;
}

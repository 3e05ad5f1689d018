/* The worker pool of the test programs (sweep, bench) on the core's pool
 * (dm_pool.h): tasks taken in order by -j threads, a progress line on
 * stderr once they take longer than a second (cli_progress.h), Ctrl-C stops
 * handing out new tasks, and the running ones stop at their next solver step
 * (cli_stop, set by the handler of cli_signal.c). */
#include "cli.h"
#include "dm_pool.h"

typedef struct cli_pool {
  void (*task)(void *, size_t);
  void *ctx;
  cli_runs bar;
} cli_pool;

void cli_runs_begin(cli_runs *b) { cli_progress_begin(&b->pr); }

void cli_runs_done(void *ctx, size_t n_done) {
  cli_runs *b = ctx;
  if (b->all > b->n)
    cli_progress_update(&b->pr, n_done == b->n,
                        "%zu of this process' %zu runs done (%zu in all)",
                        n_done, b->n, b->all);
  else
    cli_progress_update(&b->pr, n_done == b->n, "%zu of %zu runs done", n_done,
                        b->n);
}

void cli_runs_end(cli_runs *b) { cli_progress_end(&b->pr); }

static void cli_pool_task(void *arg, size_t k) {
  cli_pool *p = arg;
  p->task(p->ctx, k);
}

static void cli_pool_bar(void *arg, size_t finished) {
  cli_runs_done(&((cli_pool *)arg)->bar, finished);
}

int cli_parallel(size_t n, long jobs, void (*task)(void *ctx, size_t k),
                 void *ctx) {
  cli_pool p = {.task = task, .ctx = ctx, .bar = {.n = n}};
  int nt = jobs < 1 ? 1 : jobs > 256 ? 256 : (int)jobs;
  cli_runs_begin(&p.bar);
  dm_pool_run(n, nt, cli_pool_task, &p, &cli_stop, cli_pool_bar);
  cli_runs_end(&p.bar);
  return cli_stop ? 1 : 0;
}

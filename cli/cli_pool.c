/* The progress line of the test programs' runs (sweep, bench), which run
 * on the library's pools (dm_sweep, dm_bench, dm_dist): "N of M runs done"
 * on stderr once they take longer than a second (cli_progress.h). */
#include "cli.h"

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

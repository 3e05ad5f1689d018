/* dm_pool_run: every task runs exactly once with 1..4 threads (and more
 * threads than tasks, and none), the done callback sees 1..n once each,
 * and a stop flag (raised by a task, or by the done callback) skips the
 * tasks not yet started. */
#include <signal.h>
#include <stdatomic.h>
#include <string.h>

#include "dm_pool.h"
#include "dm_test.h"

#define POOL_N 200

typedef struct pool_ctx {
  atomic_int runs[POOL_N];
  int done_seen[POOL_N + 1]; /* written under the pool's lock */
  size_t stop_at;            /* the task that raises the stop flag */
  volatile sig_atomic_t stop;
} pool_ctx;

static void pool_task(void *arg, size_t k) {
  pool_ctx *cx = arg;
  atomic_fetch_add(&cx->runs[k], 1);
  if (k == cx->stop_at)
    cx->stop = 1;
}

static void pool_done(void *arg, size_t n_done) {
  pool_ctx *cx = arg;
  if (n_done <= POOL_N)
    cx->done_seen[n_done]++;
}

/* Raises the flag when 10 tasks are done: each other thread holds at most
 * one task then. */
static void pool_done_stop(void *arg, size_t n_done) {
  pool_ctx *cx = arg;
  if (n_done == 10)
    cx->stop = 1;
}

static pool_ctx cx; /* large: not on the stack */

static void pool_reset(size_t stop_at) {
  for (size_t k = 0; k < POOL_N; k++)
    atomic_init(&cx.runs[k], 0);
  memset(cx.done_seen, 0, sizeof cx.done_seen);
  cx.stop_at = stop_at;
  cx.stop = 0;
}

int main(void) {
  for (int nt = 0; nt <= 5; nt++) {
    for (size_t n = 0; n <= POOL_N; n += (n < 8 ? 1 : 64)) {
      pool_reset((size_t)-1);
      size_t ran = dm_pool_run(n, nt, pool_task, &cx, &cx.stop, pool_done);
      CHECK(ran == n, "%d threads, %zu tasks: %zu ran", nt, n, ran);
      int once = 1, seen = 1;
      for (size_t k = 0; k < n; k++)
        once &= atomic_load(&cx.runs[k]) == 1;
      for (size_t k = n; k < POOL_N; k++)
        once &= atomic_load(&cx.runs[k]) == 0;
      for (size_t d = 1; d <= n; d++)
        seen &= cx.done_seen[d] == 1;
      CHECK(once, "%d threads, %zu tasks: a task ran twice or not at all", nt,
            n);
      CHECK(seen, "%d threads, %zu tasks: done counts", nt, n);
    }
  }
  /* no stop flag and no done callback */
  pool_reset((size_t)-1);
  CHECK(dm_pool_run(POOL_N, 3, pool_task, &cx, NULL, NULL) == POOL_N, "NULL");
  /* one thread: the tasks after the one that stops are skipped */
  pool_reset(9);
  size_t ran = dm_pool_run(POOL_N, 1, pool_task, &cx, &cx.stop, NULL);
  CHECK(ran == 10, "one thread stopped at task 9: %zu ran", ran);
  CHECK(atomic_load(&cx.runs[9]) == 1 && atomic_load(&cx.runs[10]) == 0,
        "task 10 skipped");
  /* several threads, stopped when 10 are done: the tasks running then
   * finish (at most one per other thread), no other starts */
  for (int nt = 2; nt <= 4; nt++) {
    pool_reset((size_t)-1);
    ran = dm_pool_run(POOL_N, nt, pool_task, &cx, &cx.stop, pool_done_stop);
    size_t count = 0;
    for (size_t k = 0; k < POOL_N; k++)
      count += (size_t)atomic_load(&cx.runs[k]);
    CHECK(ran == count && ran >= 10 && ran <= 10 + (size_t)nt - 1,
          "%d threads stopped after 10 tasks: %zu ran", nt, ran);
  }
  /* stopped before the start: nothing runs */
  pool_reset((size_t)-1);
  cx.stop = 1;
  CHECK(dm_pool_run(POOL_N, 2, pool_task, &cx, &cx.stop, NULL) == 0,
        "stopped before the start");
  return dm_test_end();
}

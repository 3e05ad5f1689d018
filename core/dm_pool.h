/* The one worker pool of damperlab (the CLI's parallel runs, a fit's
 * batches of simulations, a diagnosis' candidate fits): n_tasks tasks
 * 0..n_tasks-1 handed out in order to n_threads threads (the calling
 * thread is one of them). A task writes its result where its index says,
 * so results do not depend on the number of threads or their timing.
 * Internal to the library (not installed); it never prints. */
#ifndef DM_POOL_H
#define DM_POOL_H

#include <signal.h>
#include <stddef.h>

/* Task k of the pool, with the caller's context. */
typedef void (*dm_pool_fn)(void *ctx, size_t k);

/* Runs fn(ctx, k) once for every k in 0..n_tasks-1 on up to n_threads
 * threads (< 1: one; at most 256; never more than n_tasks). stop (may be
 * NULL): once *stop is non-zero, the tasks not yet started are skipped
 * (those running finish). done (may be NULL): called after each task with
 * the number finished so far, one call at a time (a progress bar). When
 * no thread can be created the calling thread runs every task. Returns
 * the number of tasks run. */
size_t dm_pool_run(size_t n_tasks, int n_threads, dm_pool_fn fn, void *ctx,
                   const volatile sig_atomic_t *stop,
                   void (*done)(void *ctx, size_t n_done));

#endif

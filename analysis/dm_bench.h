/* The valve flow-stand program's runs (`damper bench`, the shim-valve
 * paper's test): the model prepared once per --over value (a copy per
 * thread); then one run per peak flow and value, the flow input a ramp
 * 0 -> Qmax -> 0 repeated `ramps` times, the last ramp kept and measured
 * by dm_hyst (H, paper Eq. 5; opening pressure, knee, p_max, loop area).
 * The runs go on threads (dm_pool). Rendering (tables, plots, files) is
 * the caller's. Never prints. */
#ifndef DM_BENCH_H
#define DM_BENCH_H

#include <signal.h>
#include <stddef.h>

#include "dm_error.h"
#include "dm_hyst.h"
#include "dm_sim.h"

typedef struct dm_bench_run {
  /* what to run (dm_bench_setup) */
  double qmax;        /* peak flow [m^3/s] */
  char over_text[64]; /* the --over value as written */
  /* what it gave */
  int done, rc; /* done: finished (rc 0 or a failure of the model) */
  dm_hyst h;
  double p_open; /* [Pa], lift threshold; -1: not measured */
  double p_knee; /* [Pa], knee of the rising dp-Q branch; -1: none */
  long steps;
  double *t, *q, *dp, *lift; /* the last ramp (lift 0 without one) */
  size_t n;
  char msg[sizeof(((dm_error *)0)->msg)];
} dm_bench_run;

/* The model prepared for one --over value, one copy per thread; the
 * input and output handles are the same in every copy. */
typedef struct dm_bench_prep {
  dm_sim_pool *pool;
  int rc;
  char msg[sizeof(((dm_error *)0)->msg)];
} dm_bench_prep;

typedef struct dm_bench {
  /* the program, set by the caller */
  const char *model;       /* the model file */
  const char *input;       /* the flow input ("pump.Q") */
  const char *flow;        /* the flow output ("pump.Q") */
  const char *dp;          /* the pressure drop output ("valve.dp") */
  const char *lift;        /* the lift output ("valve.lift"), or NULL */
  const char *over_key;    /* the --over parameter, or NULL */
  const char *const *sets; /* overrides for every run, before --over's */
  size_t n_sets;
  double t_ramp;    /* one ramp's duration [s] */
  double open_lift; /* the lift of the opening [m]; 0: 1 % of the largest */
  int ramps;        /* >= 1; the last up-and-down ramp is measured */
  const volatile sig_atomic_t *stop; /* may be NULL */
  /* the runs, n_over x n_q (--over value a, peak flow b at a n_q + b)
   * and the model per --over value (dm_bench_setup, dm_bench_check,
   * dm_bench_prepare) */
  dm_bench_run *runs;
  size_t n_runs, n_q, n_over;
  dm_bench_prep *prep;
  int h_input, h_out[3], n_out;
} dm_bench;

/* The runs: n_q peak flows for each of n_over --over values (texts, NULL
 * entries for none). No model is read yet. */
int dm_bench_setup(dm_bench *bn, const double *qs, size_t n_q,
                   const char *const *overs, size_t n_over, dm_error *err);

/* The model, the sets, the flow input and the outputs, tried once (no
 * run): a mistake there is refused before any run. Without --over the
 * model so read is the one run, kept with `copies` copies (one per
 * thread, at most one per peak flow). */
int dm_bench_check(dm_bench *bn, size_t copies, dm_error *err);

/* With --over: the model prepared for each value with `copies` copies
 * (at most one per peak flow), unless stop is set; a value's failure is
 * its runs' (their rc and msg). */
void dm_bench_prepare(dm_bench *bn, size_t copies);

/* Runs every run on up to n_threads threads; done (may be NULL) as for
 * dm_pool_run. Once stop is set, the runs not started are skipped (not
 * done). */
void dm_bench_run_all(dm_bench *bn, int n_threads,
                      void (*done)(void *ctx, size_t n_done), void *done_ctx);

void dm_bench_free(dm_bench *bn);

#endif

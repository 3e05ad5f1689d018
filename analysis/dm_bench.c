/* The flow-stand program's runs (dm_bench.h): prepared once per --over
 * value, run on the pool, the last ramp recorded and measured. */
#include "dm_bench.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "dm_builtin.h"
#include "dm_pool.h"

typedef struct bench_rec {
  int n_out; /* 3 with a lift, else 2 */
  double t_keep;
  double *t, *q, *dp, *lift;
  size_t n, cap;
} bench_rec;

static int bench_sample(void *user, double t, const double *v, dm_error *err) {
  bench_rec *s = user;
  if (t < s->t_keep)
    return 0;
  if (s->n == s->cap) {
    size_t cap = s->cap ? 2 * s->cap : 1024;
    double *b[4] = {s->t, s->q, s->dp, s->lift};
    for (int i = 0; i < 4; i++) {
      double *nb = realloc(b[i], cap * sizeof *nb);
      if (!nb)
        return dm_error_set(err, DM_ENOMEM, "out of memory");
      b[i] = nb;
      /* keep what was moved, so that a later failure frees it */
      if (i == 0)
        s->t = nb;
      else if (i == 1)
        s->q = nb;
      else if (i == 2)
        s->dp = nb;
      else
        s->lift = nb;
    }
    s->cap = cap;
  }
  s->t[s->n] = t;
  s->q[s->n] = v[0];
  s->dp[s->n] = v[1];
  s->lift[s->n] = s->n_out > 2 ? v[2] : 0.0;
  s->n++;
  return 0;
}

static int bench_measure(const dm_bench *bn, dm_bench_run *r, dm_error *err) {
  int rc = dm_hyst_width(r->q, r->dp, r->n, NULL, &r->h, err);
  if (rc)
    return dm_error_prefix(err, "the loop of --flow %s and --dp %s: ", bn->flow,
                           bn->dp);
  r->p_knee = dm_hyst_knee(r->q, r->dp, r->h.i_top + 1);
  if (isnan(r->p_knee))
    r->p_knee = -1;
  r->p_open = -1;
  if (bn->lift) {
    double ymax = 0;
    for (size_t k = 0; k <= r->h.i_top; k++)
      ymax = fmax(ymax, r->lift[k]);
    double level = bn->open_lift > 0 ? bn->open_lift : 0.01 * ymax;
    double p =
        ymax > 0 ? dm_hyst_first_crossing(r->dp, r->lift, r->h.i_top + 1, level)
                 : NAN;
    if (!isnan(p))
      r->p_open = p;
  }
  return 0;
}

/* The model with the sets and the --over value (over_text NULL: none),
 * its flow input and outputs looked up; copies of it in a pool. */
static int bench_open(dm_bench *bn, const char *over_text, size_t copies,
                      dm_sim_pool **out, dm_error *err) {
  const char **sets = malloc((bn->n_sets + 1) * sizeof *sets);
  char over[1200];
  size_t n_sets = 0;
  *out = NULL;
  if (!sets)
    return dm_error_set(err, DM_ENOMEM, "out of memory");
  for (size_t i = 0; i < bn->n_sets; i++)
    sets[n_sets++] = bn->sets[i];
  if (bn->over_key && over_text) {
    snprintf(over, sizeof over, "%s=%s", bn->over_key, over_text);
    sets[n_sets++] = over;
  }
  dm_sim *s;
  int rc = dm_sim_open(dm_builtin_register, bn->model, sets, n_sets, &s, err);
  free(sets);
  if (rc)
    return rc;
  const char *paths[3] = {bn->flow, bn->dp, bn->lift};
  bn->n_out = bn->lift ? 3 : 2;
  rc = dm_sim_input(s, bn->input, &bn->h_input, err);
  for (int i = 0; !rc && i < bn->n_out; i++)
    rc = dm_sim_output(s, paths[i], &bn->h_out[i], err);
  if (rc) {
    dm_sim_close(s);
    return rc;
  }
  return dm_sim_pool_new(s, copies, out, err);
}

/* One run: the flow program 0, Qmax, 0, Qmax, ... 0 as a table, its
 * duration and sampling; the last up-and-down ramp is recorded. */
static int bench_sim(const dm_bench *bn, dm_sim *sim, double qmax, bench_rec *s,
                     dm_sim_stats *st, dm_error *err) {
  size_t n = 2 * (size_t)bn->ramps + 1;
  double *t = malloc(n * sizeof *t), *q = malloc(n * sizeof *q);
  if (!t || !q) {
    free(t);
    free(q);
    return dm_error_set(err, DM_ENOMEM, "out of memory");
  }
  for (size_t k = 0; k < n; k++) {
    t[k] = (double)k * bn->t_ramp;
    q[k] = k % 2 ? qmax : 0.0;
  }
  double t0;
  dm_sim_get_time(sim, &t0, NULL, NULL);
  int rc = dm_sim_set_input(sim, bn->h_input, t, q, n, DM_SIM_LINEAR, 0, err);
  free(t);
  free(q);
  if (!rc)
    rc = dm_sim_set_time(sim, t0, 2.0 * bn->ramps * bn->t_ramp,
                         bn->t_ramp / 400, err);
  s->t_keep = 2.0 * (bn->ramps - 1) * bn->t_ramp * (1.0 - 1e-9);
  s->n_out = bn->n_out;
  if (!rc)
    rc =
        dm_sim_run(sim, bn->h_out, (size_t)bn->n_out, bench_sample, s, st, err);
  return rc;
}

static void bench_one(void *ctx, size_t k) {
  dm_bench *bn = ctx;
  dm_bench_run *r = &bn->runs[k];
  const dm_bench_prep *pp = &bn->prep[k / bn->n_q];
  dm_error err = {0};
  bench_rec s = {0};
  dm_sim_stats st = {0};
  int rc = pp->rc;
  if (rc)
    dm_error_set(&err, rc, "%s", pp->msg);
  else if (!pp->pool) /* stopped before this value was prepared */
    rc = dm_error_set(&err, DM_EINTR, "stopped");
  else {
    dm_sim *sim = dm_sim_pool_take(pp->pool);
    rc = bench_sim(bn, sim, r->qmax, &s, &st, &err);
    dm_sim_pool_give(pp->pool, sim);
  }
  r->t = s.t;
  r->q = s.q;
  r->dp = s.dp;
  r->lift = s.lift;
  r->n = s.n;
  if (!rc)
    rc = bench_measure(bn, r, &err);
  r->rc = rc;
  r->steps = st.steps;
  if (rc)
    snprintf(r->msg, sizeof r->msg, "%s", err.msg);
  /* stopped by a signal: not done, and not a failure of the model */
  r->done = !(rc == DM_EINTR || (rc && bn->stop && *bn->stop));
}

int dm_bench_setup(dm_bench *bn, const double *qs, size_t n_q,
                   const char *const *overs, size_t n_over, dm_error *err) {
  bn->n_runs = n_over * n_q;
  bn->n_q = n_q;
  bn->n_over = n_over;
  bn->runs = calloc(bn->n_runs ? bn->n_runs : 1, sizeof *bn->runs);
  bn->prep = calloc(n_over ? n_over : 1, sizeof *bn->prep);
  if (!bn->runs || !bn->prep)
    return dm_error_set(err, DM_ENOMEM, "out of memory");
  for (size_t a = 0; a < n_over; a++)
    for (size_t b = 0; b < n_q; b++) {
      dm_bench_run *r = &bn->runs[a * n_q + b];
      r->qmax = qs[b];
      snprintf(r->over_text, sizeof r->over_text, "%s",
               overs && overs[a] ? overs[a] : "");
    }
  return 0;
}

int dm_bench_check(dm_bench *bn, size_t copies, dm_error *err) {
  dm_sim_pool *p0;
  size_t c = copies < bn->n_q ? copies : bn->n_q;
  int rc = bench_open(bn, NULL, bn->over_key ? 1 : c, &p0, err);
  if (rc)
    return rc;
  /* without --over: the one preparation is the check, and kept */
  if (bn->over_key)
    dm_sim_pool_free(p0);
  else
    bn->prep[0].pool = p0;
  return 0;
}

void dm_bench_prepare(dm_bench *bn, size_t copies) {
  size_t c = copies < bn->n_q ? copies : bn->n_q;
  for (size_t a = 0; bn->over_key && a < bn->n_over && !(bn->stop && *bn->stop);
       a++) {
    dm_error err = {0};
    dm_bench_prep *pp = &bn->prep[a];
    pp->rc =
        bench_open(bn, bn->runs[a * bn->n_q].over_text, c, &pp->pool, &err);
    snprintf(pp->msg, sizeof pp->msg, "%s", err.msg);
  }
}

typedef struct bench_progress {
  dm_bench *bn;
  void (*done)(void *ctx, size_t n_done);
  void *ctx;
} bench_progress;

static void bench_task(void *ctx, size_t k) {
  bench_one(((bench_progress *)ctx)->bn, k);
}

static void bench_done(void *ctx, size_t n_done) {
  bench_progress *p = ctx;
  p->done(p->ctx, n_done);
}

void dm_bench_run_all(dm_bench *bn, int n_threads,
                      void (*done)(void *ctx, size_t n_done), void *done_ctx) {
  bench_progress p = {.bn = bn, .done = done, .ctx = done_ctx};
  dm_pool_run(bn->n_runs, n_threads, bench_task, &p, bn->stop,
              done ? bench_done : NULL);
}

void dm_bench_free(dm_bench *bn) {
  for (size_t k = 0; bn->runs && k < bn->n_runs; k++) {
    free(bn->runs[k].t);
    free(bn->runs[k].q);
    free(bn->runs[k].dp);
    free(bn->runs[k].lift);
  }
  free(bn->runs);
  for (size_t a = 0; bn->prep && a < bn->n_over; a++)
    dm_sim_pool_free(bn->prep[a].pool);
  free(bn->prep);
  bn->runs = NULL;
  bn->prep = NULL;
  bn->n_runs = bn->n_over = bn->n_q = 0;
}

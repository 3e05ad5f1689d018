/* The dyno program's runs (dm_sweep.h): prepared once per --over value,
 * run on the pool or across processes; a run's result travels between
 * processes as its fields' bytes and its last cycle's rows. */
#include "dm_sweep.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dm_builtin.h"
#include "dm_model.h"
#include "dm_simexp.h"

typedef struct sweep_loop {
  double t_last_cycle;
  size_t stride; /* time, then the outputs */
  dm_sweep_run *r;
} sweep_loop;

static int sweep_sample(void *user, double t, const double *v, dm_error *err) {
  sweep_loop *s = user;
  if (t >= s->t_last_cycle) {
    dm_sweep_run *r = s->r;
    if (r->loop_n == r->loop_cap) {
      size_t cap = r->loop_cap ? 2 * r->loop_cap : 512;
      double *p = realloc(r->loop, cap * s->stride * sizeof *p);
      if (!p)
        return dm_error_set(err, DM_ENOMEM, "out of memory");
      r->loop = p;
      r->loop_cap = cap;
    }
    double *row = r->loop + s->stride * r->loop_n++;
    row[0] = t;
    memcpy(row + 1, v, (s->stride - 1) * sizeof *v);
  }
  return 0;
}

/* The static run's sample: the last one stays. */
static int sweep_static_sample(void *user, double t, const double *v,
                               dm_error *err) {
  (void)t;
  (void)err;
  *(double *)user = v[0];
  return 0;
}

void dm_sweep_chambers(dm_sweep *sw, const char *const *sets, size_t n_sets,
                       double p_min) {
  dm_registry *reg;
  dm_model *m;
  dm_netlist *net;
  dm_error err = {0};
  sw->n_ch = 0;
  if (!dm_simexp_load(sw->model, sets, n_sets, &reg, &m, &net, &err)) {
    for (size_t c = 0; c < m->n_comps && sw->n_ch < DM_SWEEP_MAX_CH; c++) {
      const dm_component_type *t = m->comps[c].type;
      int hyd = 0, has_p = 0;
      for (size_t j = 0; j < t->n_ports; j++)
        hyd |= t->ports[j].domain == DM_HYDRAULIC;
      for (size_t j = 0; j < t->n_outputs; j++)
        has_p |= strcmp(t->outputs[j].name, "p") == 0;
      if (!hyd || !has_p || strlen(m->comps[c].name) > DM_SWEEP_MAX_NAME)
        continue;
      /* the oil's vapour pressure, and with a cavitation width, the
       * pressure at which the vapour fills 0.7 % of the liquid's volume
       * (the model's vapour volume is softplus((p_vap - p) / dp_cav) per
       * liquid volume: 0.69 already at p_vap) */
      long k = dm_type_find_param(t, "p_vap");
      long kw = dm_type_find_param(t, "dp_cav");
      double thr = k >= 0 ? m->comps[c].p[k] : DM_SWEEP_P_VAP_DEFAULT;
      if (k >= 0 && kw >= 0)
        thr += DM_SWEEP_CAV_WIDTHS * m->comps[c].p[kw];
      snprintf(sw->ch_name[sw->n_ch], sizeof sw->ch_name[0], "%s",
               m->comps[c].name);
      sw->ch_thr[sw->n_ch++] = isfinite(p_min) ? p_min : thr;
    }
    dm_simexp_unload(reg, m, net);
  }
  sw->stride = 4 + sw->n_ch;
}

/* Reads the model for an --over value (NULL: none) into pp; with
 * static_run, runs it once held at mid-stroke for the static (gas)
 * force. */
static void sweep_prepare(dm_sweep *sw, dm_sweep_prep *pp,
                          const char *over_text, size_t copies,
                          int static_run) {
  char over[4096];
  const char **sets = malloc((sw->n_sets + 2) * sizeof *sets);
  size_t n_sets = 0;
  dm_error err = {0};
  dm_sim *s = NULL;
  pp->f_static = NAN;
  pp->pool = NULL;
  if (!sets) {
    pp->rc = DM_ENOMEM;
    snprintf(pp->msg, sizeof pp->msg, "out of memory");
    return;
  }
  for (size_t i = 0; i < sw->n_sets; i++)
    sets[n_sets++] = sw->sets[i];
  if (sw->over_key && over_text) {
    snprintf(over, sizeof over, "%s=%s", sw->over_key, over_text);
    sets[n_sets++] = over;
  }
  if (sw->timeout)
    sets[n_sets++] = sw->timeout;
  int rc = dm_sim_open(dm_builtin_register, sw->model, sets, n_sets, &s, &err);
  free(sets);
  char px[4096], pv[4096];
  const char *dot = strrchr(sw->drive, '.');
  snprintf(px, sizeof px, "%.*s.a.x", (int)(dot - sw->drive), sw->drive);
  snprintf(pv, sizeof pv, "%.*s.a.v", (int)(dot - sw->drive), sw->drive);
  const char *outs[3] = {px, pv, sw->force};
  if (!rc)
    rc = dm_sim_input(s, sw->drive, &sw->h_drive, &err);
  for (int i = 0; !rc && i < 3; i++)
    rc = dm_sim_output(s, outs[i], &sw->h_out[i], &err);
  for (size_t i = 0; !rc && i < sw->n_ch; i++) {
    char pn[DM_SWEEP_MAX_NAME + 4];
    snprintf(pn, sizeof pn, "%s.p", sw->ch_name[i]);
    rc = dm_sim_output(s, pn, &sw->h_out[3 + i], &err);
  }
  if (!rc && static_run) {
    /* the static force: the drive held at its mid-stroke value (the
     * sine's centre, 0), from the model's initial state */
    double t0, t1, dt;
    dm_error e2 = {0};
    dm_sim_stats st = {0};
    dm_sim_get_time(s, &t0, &t1, &dt);
    int r2 = dm_sim_set_input_value(s, sw->h_drive, t0, 0.0, 0.0, &e2);
    if (!r2)
      r2 = dm_sim_set_time(s, t0, t0 + DM_SWEEP_STATIC_T,
                           DM_SWEEP_STATIC_T / 10, &e2);
    if (!r2)
      r2 = dm_sim_run(s, &sw->h_out[2], 1, sweep_static_sample, &pp->f_static,
                      &st, &e2);
    if (r2)
      pp->f_static = NAN;
  }
  if (!rc)
    rc = dm_sim_pool_new(s, copies, &pp->pool, &err);
  else
    dm_sim_close(s);
  pp->rc = rc;
  if (rc)
    snprintf(pp->msg, sizeof pp->msg, "%s", err.msg);
}

int dm_sweep_check(dm_sweep *sw, dm_error *err) {
  dm_sweep_prep chk = {0};
  sweep_prepare(sw, &chk, NULL, 1, 0);
  dm_sim_pool_free(chk.pool);
  return chk.rc ? dm_error_set(err, chk.rc, "%s", chk.msg) : 0;
}

int dm_sweep_setup(dm_sweep *sw, const double *vels, const double *strokes,
                   double stroke, size_t n_vel, const char *const *overs,
                   size_t n_over, size_t copies, dm_error *err) {
  sw->n_runs = n_over * n_vel;
  sw->n_vel = n_vel;
  sw->n_over = n_over;
  sw->runs = calloc(sw->n_runs ? sw->n_runs : 1, sizeof *sw->runs);
  sw->prep = calloc(n_over ? n_over : 1, sizeof *sw->prep);
  if (!sw->runs || !sw->prep)
    return dm_error_set(err, DM_ENOMEM, "out of memory");
  for (size_t a = 0; a < n_over; a++)
    for (size_t b = 0; b < n_vel; b++) {
      dm_sweep_run *r = &sw->runs[a * n_vel + b];
      const char *ov = overs && overs[a] ? overs[a] : "";
      r->v = vels[b];
      r->stroke = strokes ? strokes[b] : stroke;
      snprintf(r->over_text, sizeof r->over_text, "%s", ov);
    }
  for (size_t a = 0; a < n_over && !(sw->stop && *sw->stop); a++)
    sweep_prepare(sw, &sw->prep[a], overs && overs[a] ? overs[a] : "",
                  copies < n_vel ? copies : n_vel, 1);
  return 0;
}

static void sweep_one(void *ctx, size_t k) {
  dm_sweep *sw = ctx;
  dm_sweep_run *r = &sw->runs[k];
  const dm_sweep_prep *pp = &sw->prep[k / sw->n_vel];
  double f = r->v / (2.0 * M_PI * r->stroke), T = 1.0 / f;
  dm_error err = {0};
  sweep_loop s = {.stride = sw->stride, .r = r};
  dm_sim_stats st = {0};
  int rc = pp->rc;
  if (rc)
    dm_error_set(&err, rc, "%s", pp->msg);
  else if (!pp->pool) /* stopped before this value was prepared */
    rc = dm_error_set(&err, DM_EINTR, "stopped");
  else {
    dm_sim *sim = dm_sim_pool_take(pp->pool);
    double t0;
    dm_sim_get_time(sim, &t0, NULL, NULL);
    s.t_last_cycle = (sw->cycles - 1) * T * (1.0 - 1e-9);
    rc = dm_sim_set_input_sine(sim, sw->h_drive, r->stroke, f, 0, 0, &err);
    if (!rc)
      rc = dm_sim_set_time(sim, t0, sw->cycles * T, T / 400, &err);
    if (!rc)
      rc =
          dm_sim_run(sim, sw->h_out, 3 + sw->n_ch, sweep_sample, &s, &st, &err);
    dm_sim_pool_give(pp->pool, sim);
  }
  if (!rc) {
    size_t cols[DM_SWEEP_MAX_CH];
    for (size_t i = 0; i < sw->n_ch; i++)
      cols[i] = 4 + i;
    dm_dyno_cycle_eval(r->loop, r->loop_n, sw->stride, 1, 2, 3,
                       isfinite(sw->window_share) ? sw->window_share * r->stroke
                                                  : sw->half_window,
                       &r->cyc);
    /* the static run's, or without it the cycle's own force at v = 0 */
    r->f_gas = isfinite(pp->f_static) ? pp->f_static : r->cyc.f_static;
    r->p_min =
        dm_dyno_min_pressure(r->loop, r->loop_n, sw->stride, cols, sw->n_ch,
                             sw->ch_thr, &r->p_where, &r->cavitation);
  } else { /* only a run that finished keeps its loop */
    free(r->loop);
    r->loop = NULL;
    r->loop_n = r->loop_cap = 0;
  }
  r->rc = rc;
  r->steps = st.steps;
  if (rc)
    snprintf(r->msg, sizeof r->msg, "%s", err.msg);
  /* stopped by a signal: not done, and not a failure of the model */
  r->done = !(rc == DM_EINTR || (rc && sw->stop && *sw->stop));
}

/* What a run gave, as bytes: its fields (its inputs are every rank's
 * already), then its loop's rows. */
static int sweep_pack(void *ctx, size_t k, dm_dist_buf *b) {
  const dm_sweep *sw = ctx;
  const dm_sweep_run *r = &sw->runs[k];
  int32_t ints[4] = {r->done, r->rc, r->cavitation, 0};
  uint64_t sizes[2] = {r->p_where, r->loop_n};
  int64_t steps = r->steps;
  double reals[2] = {r->f_gas, r->p_min};
  dm_dist_put(b, ints, sizeof ints);
  dm_dist_put(b, sizes, sizeof sizes);
  dm_dist_put(b, &steps, sizeof steps);
  dm_dist_put(b, reals, sizeof reals);
  dm_dist_put(b, &r->cyc, sizeof r->cyc);
  dm_dist_put(b, r->msg, sizeof r->msg);
  if (r->loop_n)
    dm_dist_put(b, r->loop, r->loop_n * sw->stride * sizeof *r->loop);
  return b->failed ? DM_ENOMEM : 0;
}

static int sweep_unpack(void *ctx, size_t k, dm_dist_reader *rd) {
  dm_sweep *sw = ctx;
  dm_sweep_run *r = &sw->runs[k];
  int32_t ints[4];
  uint64_t sizes[2];
  int64_t steps;
  double reals[2];
  if (dm_dist_get(rd, ints, sizeof ints) ||
      dm_dist_get(rd, sizes, sizeof sizes) ||
      dm_dist_get(rd, &steps, sizeof steps) ||
      dm_dist_get(rd, reals, sizeof reals) ||
      dm_dist_get(rd, &r->cyc, sizeof r->cyc) ||
      dm_dist_get(rd, r->msg, sizeof r->msg) || sizes[0] >= DM_SWEEP_MAX_CH ||
      sizes[1] > (rd->n - rd->at) / (sw->stride * sizeof *r->loop))
    return DM_EINTERNAL;
  r->done = ints[0];
  r->rc = ints[1];
  r->cavitation = ints[2];
  r->p_where = (size_t)sizes[0];
  r->steps = (long)steps;
  r->f_gas = reals[0];
  r->p_min = reals[1];
  r->msg[sizeof r->msg - 1] = '\0';
  free(r->loop);
  r->loop = NULL;
  r->loop_n = r->loop_cap = 0;
  if (sizes[1]) {
    size_t n = (size_t)sizes[1] * sw->stride;
    r->loop = malloc(n * sizeof *r->loop);
    if (!r->loop)
      return DM_ENOMEM;
    dm_dist_get(rd, r->loop, n * sizeof *r->loop);
    r->loop_n = r->loop_cap = (size_t)sizes[1];
  }
  return 0;
}

typedef struct sweep_progress {
  dm_sweep *sw;
  void (*done)(void *ctx, size_t n_done);
  void *ctx;
} sweep_progress;

static void sweep_task(void *ctx, size_t k) {
  sweep_one(((sweep_progress *)ctx)->sw, k);
}

static void sweep_done(void *ctx, size_t n_done) {
  sweep_progress *p = ctx;
  p->done(p->ctx, n_done);
}

static int sweep_task_pack(void *ctx, size_t k, dm_dist_buf *b) {
  return sweep_pack(((sweep_progress *)ctx)->sw, k, b);
}

static int sweep_task_unpack(void *ctx, size_t k, dm_dist_reader *r) {
  return sweep_unpack(((sweep_progress *)ctx)->sw, k, r);
}

int dm_sweep_run_all(dm_sweep *sw, dm_dist *d, int n_threads,
                     void (*done)(void *ctx, size_t n_done), void *done_ctx,
                     dm_error *err) {
  dm_dist one;
  if (!d) {
    dm_dist_single(&one);
    d = &one;
  }
  sweep_progress p = {.sw = sw, .done = done, .ctx = done_ctx};
  return dm_dist_run(d, sw->n_runs, n_threads, sweep_task, &p, sw->stop,
                     done ? sweep_done : NULL, sweep_task_pack,
                     sweep_task_unpack, err);
}

void dm_sweep_free(dm_sweep *sw) {
  for (size_t k = 0; sw->runs && k < sw->n_runs; k++)
    free(sw->runs[k].loop);
  free(sw->runs);
  for (size_t a = 0; sw->prep && a < sw->n_over; a++)
    dm_sim_pool_free(sw->prep[a].pool);
  free(sw->prep);
  sw->runs = NULL;
  sw->prep = NULL;
  sw->n_runs = sw->n_over = sw->n_vel = 0;
}

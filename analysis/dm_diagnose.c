#include "dm_diagnose.h"

#include <math.h>
#include <pthread.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>

#include "dm_pool.h"
#include "dm_simexp.h"

int dm_diagnose_is_effect_param(const char *list, const char *name) {
  size_t n = strlen(name);
  for (const char *p = strstr(list, name); p; p = strstr(p + 1, name))
    if ((p == list || p[-1] == ',') && (p[n] == ',' || p[n] == '\0'))
      return 1;
  return 0;
}

const dm_candidate *dm_diagnose_extended(const dm_diagnosis *dg) {
  if (!dg->cause)
    return NULL;
  return dg->cause2 ? &dg->second[dg->cause2] : &dg->cand[dg->cause];
}

const dm_fit_result *dm_diagnose_extended_fit(const dm_diagnosis *dg) {
  const dm_candidate *c = dm_diagnose_extended(dg);
  return c ? &c->fit : &dg->base;
}

int dm_diagnose_is_cause_param(const dm_diagnosis *dg, const char *name) {
  return dg->cause &&
         (dm_diagnose_is_effect_param(dg->cand[dg->cause].effect_params,
                                      name) ||
          (dg->cause2 && dm_diagnose_is_effect_param(
                             dg->second[dg->cause2].effect_params, name)));
}

/* A study of the data groups of the options (dm_group_apply). */
static int diag_load(const char *model, const char *const *data, size_t n_data,
                     const dm_diagnose_opts *o, dm_study *s, dm_error *err) {
  int rc = dm_study_load(model, data, n_data, o->sets, o->n_sets, s, err);
  if (!rc && (rc = dm_group_apply(s, o->groups, err)))
    dm_study_free(s);
  return rc;
}

typedef struct diag_ctx {
  dm_candidate *cand; /* the round's candidates, [0] unused */
  const dm_diagnose_opts *o;
  const char *const *data;
  size_t n_data;
  double rtol;
  double h_ref;      /* the held-out RMS the screening must beat (0: none) */
  const char *round; /* its name, for the progress */
  /* "solver.max_wall_time=X s": a candidate's simulation may take this
   * many times the baseline's (NULL: no bound, the user set one) */
  const char *cap;
  size_t n_todo, n_done;
  pthread_mutex_t lock; /* the count and the progress calls */
} diag_ctx;

/* The user's --set values in a new array with room for `extra` more after
 * them; *ns is the count so far. NULL when out of memory. */
static const char **diag_sets(const dm_diagnose_opts *o, size_t extra,
                              size_t *ns) {
  const char **sets = calloc(o->n_sets + extra + 1, sizeof *sets);
  *ns = 0;
  for (size_t i = 0; sets && i < o->n_sets; i++)
    sets[(*ns)++] = o->sets[i];
  return sets;
}

/* One progress call, under the lock when threads share it. */
static void diag_say(const dm_diagnose_opts *o, const char *fmt, ...)
    __attribute__((format(printf, 2, 3)));
static void diag_say(const dm_diagnose_opts *o, const char *fmt, ...) {
  if (!o->progress)
    return;
  char buf[256];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(buf, sizeof buf, fmt, ap);
  va_end(ap);
  o->progress(o->progress_user, buf);
}

/* Screening: the effect's own parameters (and the offsets) fitted with
 * every baseline parameter held where the baseline fit left it. A cheap
 * fit of one or two parameters; only a candidate whose effect alone
 * lowers the held-out error is then fitted in full. Returns the held-out
 * RMS, or NAN when the screening could not run (then the full fit
 * decides). */
static double diag_screen(const diag_ctx *cx, const dm_candidate *c,
                          dm_study *s) {
  const dm_experiment *e = &s->e;
  dm_experiment e1 = *e;
  e1.free = calloc(e->n_free + 1, sizeof *e1.free);
  size_t n_t = 0;
  for (size_t k = 0; k < e->n_free; k++)
    n_t += e->free[k].n_targets;
  size_t ns, b = 0;
  const char **sets = diag_sets(cx->o, n_t, &ns);
  char *buf = calloc(n_t + 1, 320);
  unsigned char scan[64];
  double h = NAN;
  if (!e1.free || !sets || !buf)
    goto done;
  e1.n_free = 0;
  for (size_t k = 0; k < e->n_free; k++) {
    const dm_fit_param *f = &e->free[k];
    if (dm_diagnose_is_effect_param(c->effect_params, f->name)) {
      scan[e1.n_free] = 1;
      e1.free[e1.n_free++] = *f;
      continue;
    }
    /* held at its initial value: the baseline's fit, as the candidate
     * file says; a per-group copy only on its group's files would need
     * per-file sets, so a grouped parameter ends the screening */
    if (f->group1 || f->file1)
      goto done;
    for (size_t t = 0; t < f->n_targets; t++, b++) {
      snprintf(buf + 320 * b, 320, "%s=%.17g", f->targets[t], f->initial);
      sets[ns++] = buf + 320 * b;
    }
  }
  if (e1.n_free > 64)
    goto done;
  dm_fit_problem pb = {.model = s->model,
                       .scan = scan,
                       .e = &e1,
                       .data = s->data,
                       .n_data = s->n_data,
                       .train = s->train,
                       .sets = sets,
                       .n_sets = ns,
                       .threads = 1,
                       .max_iter = cx->o->max_iter,
                       .rtol = cx->rtol};
  dm_fit_result r;
  dm_error err = {0};
  if (!dm_fit_run(&pb, &r, &err)) {
    h = r.rms_holdout;
    /* the full fit starts the effect's parameters where the screening
     * left them */
    for (size_t k = 0, j = 0; k < s->e.n_free && j < e1.n_free; k++)
      if (dm_diagnose_is_effect_param(c->effect_params, s->e.free[k].name))
        s->e.free[k].initial = r.value[j++];
    dm_fit_result_free(&r, s->n_data * e->n_compare);
  }
done:
  free(e1.free);
  free(sets);
  free(buf);
  return h;
}

/* Fits candidate c (its model file is written) on one thread: screened
 * first (diag_screen), then in full. */
static void diag_fit_one(const diag_ctx *cx, dm_candidate *c) {
  dm_error err = {0};
  dm_study s;
  int rc = diag_load(c->path, cx->data, cx->n_data, cx->o, &s, &err);
  if (!rc) {
    dm_study_holdout_auto(&s);
    double h1 = cx->h_ref > 0 ? diag_screen(cx, c, &s) : NAN;
    c->screen_rms = h1;
    if (isfinite(h1) && !(h1 < cx->h_ref)) {
      snprintf(c->reason, sizeof c->reason,
               "screened out: with the baseline's parameters held, the "
               "effect alone does not lower the held-out error (%.4g -> "
               "%.4g)",
               cx->h_ref, h1);
      c->screened = 1;
      dm_study_free(&s);
      return;
    }
    /* the effect's own parameters are scanned, unless the screening
     * placed them: their best start is not known from the baseline */
    unsigned char scan[64] = {0};
    for (size_t i = 0; i < s.e.n_free && i < 64; i++)
      scan[i] = !isfinite(h1) &&
                dm_diagnose_is_effect_param(c->effect_params, s.e.free[i].name);
    /* the cost is bounded: a simulation far slower than the baseline's
     * fails (a trial point is then rejected, a start ends the candidate) */
    size_t ns;
    const char **sets = diag_sets(cx->o, 1, &ns);
    if (!sets) {
      dm_study_free(&s);
      snprintf(c->reason, sizeof c->reason, "out of memory");
      return;
    }
    if (cx->cap)
      sets[ns++] = cx->cap;
    dm_fit_problem pb = {.model = s.model,
                         .scan = isfinite(h1) ? NULL : scan,
                         .e = &s.e,
                         .data = s.data,
                         .n_data = s.n_data,
                         .train = s.train,
                         .sets = sets,
                         .n_sets = ns,
                         .threads = 1,
                         .max_iter = cx->o->max_iter,
                         .rtol = cx->rtol};
    /* from the baseline's optimum and the screened effect, the polish
     * needs few iterations */
    if (!cx->o->max_iter)
      pb.max_iter = DM_DIAG_CANDIDATE_ITER;
    rc = dm_fit_run(&pb, &c->fit, &err);
    free(sets);
    if (!rc) {
      c->e = s.e; /* keep the experiment: the fit's names point into it */
      memset(&s.e, 0, sizeof s.e);
      c->fitted = 1;
    }
    dm_study_free(&s);
  }
  if (rc)
    snprintf(c->reason, sizeof c->reason, "%s", err.msg);
}

static void diag_pool_task(void *arg, size_t k) {
  diag_ctx *cx = arg;
  if (k > 0 && cx->cand[k].applicable) {
    diag_fit_one(cx, &cx->cand[k]);
    pthread_mutex_lock(&cx->lock);
    cx->n_done++;
    const dm_candidate *c = &cx->cand[k];
    if (c->fitted)
      diag_say(cx->o,
               "%s: %zu of %zu candidates fitted (%s: held-out RMS %.4g)",
               cx->round, cx->n_done, cx->n_todo, dm_effects[k].id,
               c->fit.rms_holdout);
    else
      diag_say(cx->o, "%s: %zu of %zu candidates fitted (%s: %s)", cx->round,
               cx->n_done, cx->n_todo, dm_effects[k].id,
               c->screened ? "screened out" : "not fitted");
    pthread_mutex_unlock(&cx->lock);
  }
}

/* Fits the applicable candidates of a round, in parallel (dm_pool). */
static void diag_fit_round(dm_candidate *cand, const dm_diagnose_opts *o,
                           const char *const *data, size_t n_data, double rtol,
                           double h_ref, const char *round, const char *cap) {
  diag_ctx cx = {.cand = cand,
                 .o = o,
                 .data = data,
                 .n_data = n_data,
                 .rtol = rtol,
                 .h_ref = h_ref,
                 .round = round,
                 .cap = cap};
  for (size_t k = 1; k < DM_EFFECT_COUNT; k++)
    cx.n_todo += cand[k].applicable != 0;
  diag_say(o, "%s: fitting %zu candidates", round, cx.n_todo);
  pthread_mutex_init(&cx.lock, NULL);
  int nt = o->threads < 1 ? 1 : (o->threads > 8 ? 8 : o->threads);
  dm_pool_run(DM_EFFECT_COUNT, nt, diag_pool_task, &cx, NULL, NULL);
  pthread_mutex_destroy(&cx.lock);
}

/* Does the 95 % interval of the candidate's first own parameter hold the
 * value at which the candidate is the baseline? Then its gain came from
 * refitting the baseline's parameters, not from the effect. A value on a
 * bound has no interval: it holds the null only if that bound is the
 * null's side (a stiffness on its upper bound: as stiff as the fit
 * allows). */
static int diag_null_inside(const dm_candidate *c) {
  if (!isfinite(c->null_value) && !isinf(c->null_value))
    return 0;
  char first[128];
  size_t n = strcspn(c->effect_params, ",");
  snprintf(first, sizeof first, "%.*s", (int)n, c->effect_params);
  for (size_t k = 0; k < c->fit.n_par; k++) {
    if (strcmp(c->fit.names[k], first))
      continue;
    double v = c->fit.value[k], u = 1.96 * c->fit.stderr_[k];
    if (isinf(c->null_value))
      return c->fit.at_bound[k] > 0 ||
             (!c->fit.at_bound[k] && isfinite(u) && v + u >= c->fit.hi[k]);
    if (c->fit.at_bound[k])
      return (c->fit.at_bound[k] < 0 && c->null_value <= c->fit.lo[k]) ||
             (c->fit.at_bound[k] > 0 && c->null_value >= c->fit.hi[k]);
    return isfinite(u) && fabs(v - c->null_value) <= u;
  }
  return 0;
}

/* The rule of dm_diagnose.h for the candidates of a round against the
 * model they extend (ref): the index of the winner with the lowest
 * held-out error, 0 for none. */
static size_t diag_judge(dm_candidate *cand, const dm_fit_result *ref,
                         double noise, int misfits) {
  double s2 = noise * noise;
  double h0 = ref->rms_holdout, n_h = (double)ref->n_holdout;
  double scatter = 3.0 * sqrt(2.0 / fmax(n_h, 1.0));
  size_t pick = 0;
  double best = HUGE_VAL;
  for (size_t k = 1; k < DM_EFFECT_COUNT; k++) {
    dm_candidate *c = &cand[k];
    if (!c->fitted)
      continue;
    double h = c->fit.rms_holdout;
    c->gain = (h0 - h) / h0;
    double d = h0 * h0 - h * h;
    c->null_inside = diag_null_inside(c);
    c->effect_at_bound = 0;
    for (size_t j = 0; j < c->fit.n_par; j++)
      c->effect_at_bound |=
          c->fit.at_bound[j] &&
          dm_diagnose_is_effect_param(c->effect_params, c->fit.names[j]);
    c->wins = misfits && isfinite(h) && c->fit.bic < ref->bic - 10.0 &&
              d > 0.25 * (h0 * h0 - s2) && d > scatter * s2 &&
              !c->null_inside && !c->effect_at_bound;
    if (c->wins && h < best) {
      best = h;
      pick = k;
    }
  }
  return pick;
}

static int diag_misfits(const dm_fit_result *r, double noise) {
  return dm_study_misfits(r->rms_holdout, noise, r->n_holdout);
}

/* The final model on every sample, starting at its held-out fit. */
static void diag_refit_all(dm_diagnosis *dg, const dm_candidate *c,
                           const dm_diagnose_opts *o, const char *const *data,
                           size_t n_data) {
  dm_error err = {0};
  dm_study s;
  int rc = diag_load(c->path, data, n_data, o, &s, &err);
  if (!rc) {
    for (size_t k = 0; k < s.e.n_free && k < c->fit.n_par; k++) {
      dm_fit_param *f = &s.e.free[k];
      f->initial = fmin(fmax(c->fit.value[k], f->min), f->max);
    }
    dm_fit_problem pb = {.model = s.model,
                         .e = &s.e,
                         .data = s.data,
                         .n_data = s.n_data,
                         .train = s.train,
                         .sets = o->sets,
                         .n_sets = o->n_sets,
                         .threads = o->threads,
                         .max_iter = o->max_iter,
                         .rtol = dg->rtol};
    rc = dm_fit_run(&pb, &dg->final, &err);
    if (!rc) {
      dg->final_e = s.e;
      memset(&s.e, 0, sizeof s.e);
      dg->final_ok = 1;
    }
    dm_study_free(&s);
  }
  if (rc)
    snprintf(dg->final_msg, sizeof dg->final_msg, "%s", err.msg);
}

/* Writes the candidates of a round: each effect applied to the model of
 * study s (fitted as base), into DIR/candidates/PREFIX<id>.yaml; skip:
 * effects already in the model. */
static int diag_write_round(dm_candidate *cand, const dm_study *s,
                            const dm_fit_result *base, const char *cdir,
                            const char *prefix, const size_t *skip,
                            size_t n_skip, const dm_diagnose_opts *o,
                            dm_error *err) {
  dm_registry *reg;
  dm_model *m;
  dm_netlist *net;
  int rc = dm_simexp_load(s->model, o->sets, o->n_sets, &reg, &m, &net, err);
  cand[0].applicable = cand[0].fitted = 1;
  for (size_t k = 1; k < DM_EFFECT_COUNT && !rc; k++) {
    dm_candidate *c = &cand[k];
    int skipped = 0;
    for (size_t i = 0; i < n_skip; i++)
      skipped |= skip[i] == k;
    if (skipped) {
      snprintf(c->reason, sizeof c->reason, "already in the model");
      continue;
    }
    snprintf(c->path, sizeof c->path, "%s/%s%s.yaml", cdir, prefix,
             dm_effects[k].id);
    rc = dm_effect_write(k, reg, m, s, o->sets, o->n_sets, base, c->path,
                         &c->applicable, c->reason, sizeof c->reason,
                         c->effect_params, sizeof c->effect_params,
                         &c->null_value, err);
  }
  dm_simexp_unload(reg, m, net);
  return rc;
}

/* The second round: every remaining candidate added to the cause's
 * model. Failures only leave the round empty. */
static void diag_second_round(dm_diagnosis *dg, const char *cdir,
                              const dm_diagnose_opts *o,
                              const char *const *data, size_t n_data) {
  dm_candidate *c1 = &dg->cand[dg->cause];
  dm_error err = {0};
  dm_study s1;
  if (diag_load(c1->path, data, n_data, o, &s1, &err))
    return;
  char prefix[128];
  snprintf(prefix, sizeof prefix, "%s+", dm_effects[dg->cause].id);
  size_t skip[1] = {dg->cause};
  if (!diag_write_round(dg->second, &s1, &c1->fit, cdir, prefix, skip, 1, o,
                        &err)) {
    /* only the effects that helped on their own are worth a fit */
    for (size_t k = 1; k < DM_EFFECT_COUNT; k++)
      if (dg->second[k].applicable &&
          !(dg->cand[k].fitted && dg->cand[k].gain > 0.01)) {
        dg->second[k].applicable = 0;
        snprintf(dg->second[k].reason, sizeof dg->second[k].reason,
                 "did not lower the held-out error on its own");
      }
    diag_fit_round(dg->second, o, data, n_data, dg->rtol, c1->fit.rms_holdout,
                   "round 2 (a second effect)", dg->cap[0] ? dg->cap : NULL);
    int misfits = diag_misfits(&c1->fit, dg->noise_rms);
    dg->cause2 = diag_judge(dg->second, &c1->fit, dg->noise_rms, misfits);
  }
  dm_study_free(&s1);
}

/* How much of the misfit the drive's reconstruction can explain: the
 * fitted baseline driven through every sample (a spline) instead of by
 * the smoothing spline, against its own prediction; the RMS of the
 * difference (its mean per file removed: an offset) of compared signal 0
 * over the files. NAN when no drive is smoothed, the data are grouped, or
 * a run fails. */
static double diag_drive_effect(const dm_diagnosis *dg,
                                const dm_diagnose_opts *o) {
  const dm_study *s = &dg->s;
  dm_experiment e = s->e;
  dm_exp_drive dr[16];
  int smooth = 0;
  if (e.n_drive > 16 || (o->groups && o->groups->n_groups > 1))
    return NAN;
  for (size_t i = 0; i < e.n_drive; i++) {
    dr[i] = e.drive[i];
    smooth |= dr[i].interp == DM_EXP_SMOOTH;
    dr[i].interp = DM_EXP_SPLINE;
  }
  if (!smooth)
    return NAN;
  e.drive = dr;
  size_t n_t = 0;
  for (size_t k = 0; k < e.n_free; k++)
    n_t += e.free[k].n_targets;
  size_t ns, b = 0;
  const char **sets = diag_sets(o, 1, &ns);
  const char **tg = calloc(n_t + 1, sizeof *tg);
  double *val = calloc(n_t + 1, sizeof *val);
  double **pr = calloc(e.n_compare, sizeof *pr);
  double ss = 0, n = 0;
  int ok = sets && tg && val && pr;
  char rtol[64];
  snprintf(rtol, sizeof rtol, "solver.rtol=%.3g", dg->rtol);
  if (ok)
    sets[ns++] = rtol;
  for (size_t k = 0; ok && k < e.n_free; k++)
    for (size_t t = 0; t < e.free[k].n_targets; t++, b++) {
      tg[b] = e.free[k].targets[t];
      val[b] = dg->base.value[k];
    }
  dm_error err = {0};
  dm_simexp *x = NULL;
  ok = ok && dm_simexp_open(s->model, &e, s->data, s->n_data, sets, ns, tg, n_t,
                            1, &x, &err) == DM_OK;
  for (size_t f = 0; ok && f < s->n_data; f++) {
    const dm_data *d = &s->data[f];
    for (size_t c = 0; ok && c < e.n_compare; c++)
      ok = (pr[c] = malloc(d->n * sizeof **pr)) != NULL;
    dm_simexp_out out = {.pred = pr};
    if (ok && dm_simexp_eval(x, f, val, &out, &err) == DM_OK) {
      const double *p0 = dg->base.pred[f * e.n_compare];
      double m = 0;
      for (size_t i = 0; i < d->n; i++)
        m += p0[i] - pr[0][i];
      m /= (double)d->n;
      for (size_t i = 0; i < d->n; i++) {
        double dd = p0[i] - pr[0][i] - m;
        ss += dd * dd;
        n++;
      }
    } else
      ok = 0;
    for (size_t c = 0; pr && c < e.n_compare; c++) {
      free(pr[c]);
      pr[c] = NULL;
    }
  }
  dm_simexp_close(x);
  free(pr);
  free(sets);
  free(tg);
  free(val);
  return ok && n > 0 ? sqrt(ss / n) : NAN;
}

/* The range of the compared signal (one), or the mean range of the
 * scaled signals (several), in the unit of the RMS errors. */
static double diag_range(const dm_study *s) {
  double sum = 0;
  for (size_t c = 0; c < s->e.n_compare; c++) {
    double r = dm_study_range(s, c);
    sum += s->e.n_compare == 1 ? r : r / s->scale[c];
  }
  return s->e.n_compare ? sum / (double)s->e.n_compare : 0.0;
}

int dm_diagnose_run(const char *model, const char *const *data, size_t n_data,
                    const dm_diagnose_opts *o, dm_diagnosis *dg,
                    dm_error *err) {
  memset(dg, 0, sizeof *dg);
  struct timespec t0, t1;
  clock_gettime(CLOCK_MONOTONIC, &t0);
  int rc = diag_load(model, data, n_data, o, &dg->s, err);
  if (rc)
    return rc;
  dm_study_holdout_auto(&dg->s);
  dm_study *s = &dg->s;
  dg->rtol = dm_study_rtol(s);
  dm_fit_problem pb = {.model = s->model,
                       .rtol = dg->rtol,
                       .e = &s->e,
                       .data = s->data,
                       .n_data = s->n_data,
                       .train = s->train,
                       .sets = o->sets,
                       .n_sets = o->n_sets,
                       .threads = o->threads,
                       .max_iter = o->max_iter,
                       .starts = o->starts >= 0
                                     ? o->starts
                                     : dm_fit_default_starts(s->e.n_free)};
  diag_say(o, "fitting the baseline (%zu parameters, %zu files)", s->e.n_free,
           s->n_data);
  struct timespec tb;
  clock_gettime(CLOCK_MONOTONIC, &tb);
  if ((rc = dm_fit_run(&pb, &dg->base, err))) {
    dm_error_prefix(err, "the baseline: ");
    dm_study_free(s);
    return rc;
  }
  if (!isfinite(dg->base.rms_train) || !isfinite(dg->base.rms_holdout)) {
    dm_diagnose_free(dg);
    return dm_error_set(err, DM_EINPUT,
                        "%s: the baseline's error on the data is not finite "
                        "(values beyond what the computation holds?)",
                        model);
  }
  /* a candidate's simulation may take DM_DIAG_SIM_COST times the
   * baseline's mean (wall time per simulation on one thread), at least
   * DM_DIAG_SIM_MIN s, unless the user bounds it (solver.max_wall_time) */
  {
    struct timespec te;
    clock_gettime(CLOCK_MONOTONIC, &te);
    double wall = (double)(te.tv_sec - tb.tv_sec) +
                  1e-9 * (double)(te.tv_nsec - tb.tv_nsec);
    double per = wall * (o->threads > 1 ? o->threads : 1) /
                 (double)(dg->base.simulations > 0 ? dg->base.simulations : 1);
    int user = 0;
    for (size_t i = 0; i < o->n_sets; i++)
      user |= strncmp(o->sets[i], "solver.max_wall_time=", 21) == 0;
    dg->sim_cap = fmax(DM_DIAG_SIM_MIN, DM_DIAG_SIM_COST * per);
    if (!user)
      snprintf(dg->cap, sizeof dg->cap, "solver.max_wall_time=%.3g s",
               dg->sim_cap);
  }
  /* the noise, in the unit of the RMS errors */
  if (s->e.n_compare == 1)
    dg->noise_rms = s->noise[0];
  else {
    double v = 0;
    for (size_t c = 0; c < s->e.n_compare; c++)
      v += pow(s->noise[c] / s->scale[c], 2);
    dg->noise_rms = sqrt(v / (double)s->e.n_compare);
  }
  char cdir[2048];
  snprintf(cdir, sizeof cdir, "%s/candidates", o->dir);
  mkdir(cdir, 0755);
  if ((rc = diag_write_round(dg->cand, s, &dg->base, cdir, "", NULL, 0, o,
                             err))) {
    dm_diagnose_free(dg);
    return rc;
  }
  /* the first round fits every candidate in full: a baseline free enough
   * for a device it was not built for absorbs part of an effect (valve
   * preloads stand in for a seal's friction), so the effect alone on top
   * of it may not help while the full refit does */
  diag_fit_round(dg->cand, o, data, n_data, dg->rtol, 0.0, "round 1",
                 dg->cap[0] ? dg->cap : NULL);
  dg->baseline_misfits = diag_misfits(&dg->base, dg->noise_rms);
  dg->cause =
      diag_judge(dg->cand, &dg->base, dg->noise_rms, dg->baseline_misfits);
  dm_phase_analyze(s, &dg->base, dg->noise_rms, &dg->phases);
  dg->drive_effect = diag_drive_effect(dg, o);
  /* a model is never exactly right: within twice the noise, a misfit no
   * candidate explains is not worth a verdict of its own */
  dg->range = diag_range(s);
  double h0 = dg->base.rms_holdout;
  dg->verdict = dg->cause ? dm_effects[dg->cause].id
                : dg->baseline_misfits &&
                        h0 > DM_DIAG_MODEL_FORM * dg->noise_rms &&
                        h0 > DM_DIAG_MODEL_FORM_RANGE * dg->range
                    ? "model-form"
                    : "none";
  if (dg->cause)
    diag_second_round(dg, cdir, o, data, n_data);
  if (dg->cause)
    diag_say(o, "refitting %s on all the data",
             dg->cause2 ? "the two causes" : dm_effects[dg->cause].id);
  if (dg->cause)
    diag_refit_all(dg,
                   dg->cause2 ? &dg->second[dg->cause2] : &dg->cand[dg->cause],
                   o, data, n_data);
  if (o->groups && o->groups->n_groups > 1) {
    const dm_fit_result *ext =
        dg->final_ok ? &dg->final : dm_diagnose_extended_fit(dg);
    dg->groups_explained =
        dm_group_words(s, o->groups, ext->pred, dg->noise_rms, dg->groups_words,
                       sizeof dg->groups_words);
  }
  clock_gettime(CLOCK_MONOTONIC, &t1);
  dg->seconds = (double)(t1.tv_sec - t0.tv_sec) +
                1e-9 * (double)(t1.tv_nsec - t0.tv_nsec);
  return DM_OK;
}

void dm_diagnose_free(dm_diagnosis *dg) {
  size_t np = dg->s.n_data * dg->s.e.n_compare;
  for (size_t k = 1; k < DM_EFFECT_COUNT; k++) {
    if (dg->cand[k].fitted)
      dm_fit_result_free(&dg->cand[k].fit, np);
    dm_experiment_free(&dg->cand[k].e);
    if (dg->second[k].fitted)
      dm_fit_result_free(&dg->second[k].fit, np);
    dm_experiment_free(&dg->second[k].e);
  }
  dm_fit_result_free(&dg->base, np);
  if (dg->final_ok)
    dm_fit_result_free(&dg->final, np);
  dm_experiment_free(&dg->final_e);
  dm_study_free(&dg->s);
  memset(dg, 0, sizeof *dg);
}

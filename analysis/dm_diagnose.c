#include "dm_diagnose.h"

#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>

#include "dm_simexp.h"

int dm_diagnose_is_effect_param(const char *list, const char *name) {
  size_t n = strlen(name);
  for (const char *p = strstr(list, name); p; p = strstr(p + 1, name))
    if ((p == list || p[-1] == ',') && (p[n] == ',' || p[n] == '\0'))
      return 1;
  return 0;
}

typedef struct diag_ctx {
  dm_diagnosis *dg;
  const dm_diagnose_opts *o;
  const char *const *data;
  size_t n_data;
  pthread_mutex_t lock;
  size_t next;
} diag_ctx;

/* Fits candidate k (its model file is written) on one thread. */
static void diag_fit_one(diag_ctx *cx, size_t k) {
  dm_candidate *c = &cx->dg->cand[k];
  dm_error err = {0};
  dm_study s;
  int rc = dm_study_load(c->path, cx->data, cx->n_data, cx->o->sets,
                         cx->o->n_sets, &s, &err);
  if (!rc) {
    dm_study_holdout_auto(&s);
    /* the effect's own parameters are scanned: their best start is not
     * known from the baseline */
    unsigned char scan[64] = {0};
    for (size_t i = 0; i < s.e.n_free && i < 64; i++)
      scan[i] = dm_diagnose_is_effect_param(c->effect_params, s.e.free[i].name);
    dm_fit_problem pb = {.model = s.model,
                         .scan = scan,
                         .e = &s.e,
                         .data = s.data,
                         .n_data = s.n_data,
                         .train = s.train,
                         .sets = cx->o->sets,
                         .n_sets = cx->o->n_sets,
                         .threads = 1,
                         .max_iter = cx->o->max_iter};
    rc = dm_fit_run(&pb, &c->fit, &err);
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

static void *diag_worker(void *arg) {
  diag_ctx *cx = arg;
  for (;;) {
    pthread_mutex_lock(&cx->lock);
    size_t k = cx->next++;
    pthread_mutex_unlock(&cx->lock);
    if (k >= DM_EFFECT_COUNT)
      return NULL;
    if (k > 0 && cx->dg->cand[k].applicable)
      diag_fit_one(cx, k);
  }
}

static void diag_decide(dm_diagnosis *dg) {
  double s2 = dg->noise_rms * dg->noise_rms;
  double h0 = dg->base.rms_holdout, n_h = (double)dg->base.n_holdout;
  double scatter = 3.0 * sqrt(2.0 / fmax(n_h, 1.0));
  dg->baseline_misfits = h0 * h0 > s2 * (1.0 + fmax(scatter, 0.1));
  dg->cause = 0;
  double best = HUGE_VAL;
  for (size_t k = 1; k < DM_EFFECT_COUNT; k++) {
    dm_candidate *c = &dg->cand[k];
    if (!c->fitted)
      continue;
    double h = c->fit.rms_holdout;
    c->gain = (h0 - h) / h0;
    double d = h0 * h0 - h * h;
    c->wins = dg->baseline_misfits && c->fit.bic < dg->base.bic - 10.0 &&
              d > 0.25 * (h0 * h0 - s2) && d > scatter * s2;
    if (c->wins && h < best) {
      best = h;
      dg->cause = k;
    }
  }
}

/* The cause's model on every sample, starting at its held-out fit. */
static void diag_refit_all(dm_diagnosis *dg, const dm_diagnose_opts *o,
                           const char *const *data, size_t n_data) {
  dm_candidate *c = &dg->cand[dg->cause];
  dm_error err = {0};
  dm_study s;
  int rc = dm_study_load(c->path, data, n_data, o->sets, o->n_sets, &s, &err);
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
                         .max_iter = o->max_iter};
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

int dm_diagnose_run(const char *model, const char *const *data, size_t n_data,
                    const dm_diagnose_opts *o, dm_diagnosis *dg,
                    dm_error *err) {
  memset(dg, 0, sizeof *dg);
  struct timespec t0, t1;
  clock_gettime(CLOCK_MONOTONIC, &t0);
  int rc = dm_study_load(model, data, n_data, o->sets, o->n_sets, &dg->s, err);
  if (rc)
    return rc;
  dm_study_holdout_auto(&dg->s);
  dm_study *s = &dg->s;
  dm_fit_problem pb = {.model = s->model,
                       .e = &s->e,
                       .data = s->data,
                       .n_data = s->n_data,
                       .train = s->train,
                       .sets = o->sets,
                       .n_sets = o->n_sets,
                       .threads = o->threads,
                       .max_iter = o->max_iter};
  if ((rc = dm_fit_run(&pb, &dg->base, err))) {
    dm_error_prefix(err, "the baseline: ");
    dm_study_free(s);
    return rc;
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
  dm_registry *reg;
  dm_model *m;
  dm_netlist *net;
  if ((rc =
           dm_simexp_load(s->model, o->sets, o->n_sets, &reg, &m, &net, err))) {
    dm_diagnose_free(dg);
    return rc;
  }
  dg->cand[0].applicable = dg->cand[0].fitted = 1;
  for (size_t k = 1; k < DM_EFFECT_COUNT && !rc; k++) {
    dm_candidate *c = &dg->cand[k];
    snprintf(c->path, sizeof c->path, "%s/%s.yaml", cdir, dm_effects[k].id);
    rc = dm_effect_write(k, reg, m, s, o->sets, o->n_sets, &dg->base, c->path,
                         &c->applicable, c->reason, sizeof c->reason,
                         c->effect_params, sizeof c->effect_params, err);
  }
  dm_simexp_unload(reg, m, net);
  if (rc) {
    dm_diagnose_free(dg);
    return rc;
  }
  diag_ctx cx = {.dg = dg, .o = o, .data = data, .n_data = n_data};
  pthread_mutex_init(&cx.lock, NULL);
  int nt = o->threads < 1 ? 1 : (o->threads > 8 ? 8 : o->threads);
  pthread_t th[8];
  int started = 0;
  for (int i = 1; i < nt; i++)
    if (pthread_create(&th[started], NULL, diag_worker, &cx) == 0)
      started++;
  diag_worker(&cx);
  for (int i = 0; i < started; i++)
    pthread_join(th[i], NULL);
  pthread_mutex_destroy(&cx.lock);
  diag_decide(dg);
  if (dg->cause)
    diag_refit_all(dg, o, data, n_data);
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
  }
  dm_fit_result_free(&dg->base, np);
  if (dg->final_ok)
    dm_fit_result_free(&dg->final, np);
  dm_experiment_free(&dg->final_e);
  dm_study_free(&dg->s);
  memset(dg, 0, sizeof *dg);
}

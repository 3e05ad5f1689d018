#include "dm_fit.h"

#include <gsl/gsl_blas.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_multifit_nlinear.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dm_dist.h"
#include "dm_pool.h"
#include "dm_simexp.h"

/* Residual of a sample the simulation did not reach: large against any
 * scaled misfit, so that a step into a failing region is rejected. */
#define FIT_PENALTY 1e3
/* Finite-difference step in the normalized coordinate z in [0, 1] (see
 * fit_jac_z). */
#define FIT_DZ 1e-2
/* Initial values are kept this far inside the bounds (the change of
 * variable has no finite preimage of a bound). */
#define FIT_Z_EDGE 1e-3
/* Convergence (GSL's tests): a step below 1e-6 of the parameter in its
 * transformed coordinate (a looser test stops the fit on the first short
 * steps of a shrinking trust region); the gradient and cost tests only
 * stop an exactly flat problem early. */
#define FIT_XTOL 1e-6
#define FIT_GTOL 1e-8
#define FIT_FTOL 1e-10
/* A scanned parameter starts from the best of these (and its initial
 * value), in z: a coarse look across the whole range before the local
 * search, against starting in the wrong valley. */
#define FIT_SCAN_N 5
static const double fit_scan_z[FIT_SCAN_N] = {0.02, 0.25, 0.5, 0.75, 0.98};

typedef struct fit_ctx {
  const dm_fit_problem *pb;
  size_t nc, n_free, n_off, p, n_res;
  long *off_of; /* per compared signal: its offset's index among x, or -1 */
  double *scale;
  /* per offset: its bound in scaled units; the fit's coordinate u gives
   * the offset B tanh(u) */
  double *off_bound;
  int *logscale;
  /* predictions: per batch slot, per file * nc + c, d->n values */
  size_t n_slots;
  double ***pred;
  size_t **valid; /* per slot, per file */
  double **zs;    /* per slot: the free parameters' z */
  int *rcs;       /* per slot * file */
  dm_error *errs; /* per slot * file */
  long sims;
  /* the last f evaluation, reused by df at the same point */
  double *last_x, *last_r;
  int have_last;
  /* per free parameter: the cost's noise seen by the last Jacobian */
  double cost_noise[64];
  char rtol_set[64]; /* "solver.rtol=..." or "" */
  /* the model prepared once for every file; its targets are the free
   * parameters' targets in order (target b of parameter k at
   * tgt0[k] + b), with values per task in tvals[slot] */
  dm_simexp *x;
  size_t n_tgt, *tgt0;
  double **tvals; /* per slot * file: n_tgt values */
  /* the batch on the pool: slots first.. on every file */
  size_t first, n_tasks;
} fit_ctx;

static double fit_sigmoid(double u) { return 1.0 / (1.0 + exp(-u)); }

int dm_fit_logscale(const dm_fit_param *f) {
  return f->min > 0 && f->max >= 100 * f->min;
}

/* The fit's coordinate z in [0, 1] over f's range and back: linear, or in
 * the logarithm (lg). */
static double fit_theta_of(const dm_fit_param *f, int lg, double z) {
  if (lg)
    return exp(log(f->min) + z * (log(f->max) - log(f->min)));
  return f->min + z * (f->max - f->min);
}

static double fit_z_raw(const dm_fit_param *f, int lg, double theta) {
  return lg ? (log(theta) - log(f->min)) / (log(f->max) - log(f->min))
            : (theta - f->min) / (f->max - f->min);
}

double dm_fit_inside(const dm_fit_param *f, double v, double margin) {
  int lg = dm_fit_logscale(f);
  double z = fit_z_raw(f, lg, lg ? fmax(v, f->min) : v);
  return fit_theta_of(f, lg, fmin(fmax(z, margin), 1.0 - margin));
}

static double fit_theta(const fit_ctx *cx, size_t k, double z) {
  return fit_theta_of(&cx->pb->e->free[k], cx->logscale[k], z);
}

static double fit_dtheta_dz(const fit_ctx *cx, size_t k, double z) {
  const dm_fit_param *f = &cx->pb->e->free[k];
  if (cx->logscale[k])
    return fit_theta(cx, k, z) * (log(f->max) - log(f->min));
  return f->max - f->min;
}

static double fit_z_of(const fit_ctx *cx, size_t k, double theta) {
  double z = fit_z_raw(&cx->pb->e->free[k], cx->logscale[k], theta);
  return fmin(fmax(z, FIT_Z_EDGE), 1.0 - FIT_Z_EDGE);
}

/* The scaled offsets q of the fit's coordinates xo (after the free
 * parameters in x). */
static void fit_q_of_x(const fit_ctx *cx, const double *xo, double *q) {
  for (size_t o = 0; o < cx->n_off; o++)
    q[o] = cx->off_bound[o] * tanh(xo[o]);
}

static double fit_u_of_q(const fit_ctx *cx, size_t o, double q) {
  double t = q / cx->off_bound[o];
  return atanh(fmin(fmax(t, -0.99), 0.99));
}

/* One simulation: slot s, file f. */
static void fit_task(fit_ctx *cx, size_t s, size_t f) {
  const dm_fit_problem *pb = cx->pb;
  const dm_experiment *e = pb->e;
  dm_error *err = &cx->errs[s * pb->n_data + f];
  double *v = cx->tvals[s * pb->n_data + f];
  for (size_t k = 0; k < cx->n_free; k++) {
    double th = fit_theta(cx, k, cx->zs[s][k]);
    /* a per-group copy sets its targets only on its group's files */
    if (e->free[k].group1 && e->free[k].group1 - 1 != pb->data[f].group)
      th = NAN;
    /* a per-file value only on its file */
    if (e->free[k].file1 && e->free[k].file1 - 1 != f)
      th = NAN;
    for (size_t t = 0; t < e->free[k].n_targets; t++)
      v[cx->tgt0[k] + t] = th;
  }
  dm_simexp_out out = {.pred = cx->pred[s] + f * cx->nc};
  cx->rcs[s * pb->n_data + f] = dm_simexp_eval(cx->x, f, v, &out, err);
  cx->valid[s][f] = out.n_valid;
}

static void fit_pool_task(void *arg, size_t t) {
  fit_ctx *cx = arg;
  fit_task(cx, cx->first + t / cx->pb->n_data, t % cx->pb->n_data);
}

/* Across processes (pb->dist): rank 0 runs the fit and, for each batch,
 * sends the others an order (first slot, number of slots: 0 when the fit
 * is over, then the slots' z values); every rank simulates its share of
 * the batch's tasks (dm_dist_run) and rank 0 receives their results: per
 * task its status, message, valid samples and predictions. */
static int fit_order_send(fit_ctx *cx, size_t first, size_t n, dm_error *err) {
  dm_dist *d = cx->pb->dist;
  dm_dist_buf b = {0};
  uint64_t head[2] = {first, n};
  dm_dist_put(&b, head, sizeof head);
  for (size_t s = first; s < first + n; s++)
    dm_dist_put(&b, cx->zs[s], cx->n_free * sizeof **cx->zs);
  int rc = b.failed ? dm_error_set(err, DM_ENOMEM, "out of memory") : 0;
  for (int to = 1; !rc && to < d->size; to++)
    rc = d->send(d->ctx, to, b.p, b.n, err);
  free(b.p);
  return rc;
}

/* A rank but 0: the next order into cx (*n = 0: the fit is over). */
static int fit_order_recv(fit_ctx *cx, size_t *first, size_t *n,
                          dm_error *err) {
  dm_dist *d = cx->pb->dist;
  unsigned char *p = NULL;
  size_t len = 0;
  uint64_t head[2] = {0, 0};
  int rc = d->recv(d->ctx, 0, &p, &len, err);
  dm_dist_reader r = {.p = p, .n = len};
  if (!rc && (dm_dist_get(&r, head, sizeof head) || head[0] > cx->n_slots ||
              head[1] > cx->n_slots - head[0] ||
              len != sizeof head + head[1] * cx->n_free * sizeof **cx->zs))
    rc = dm_error_set(err, DM_EINTERNAL,
                      "rank %d: a batch order of %zu bytes does not read",
                      d->rank, len);
  for (size_t s = 0; !rc && s < head[1]; s++)
    dm_dist_get(&r, cx->zs[head[0] + s], cx->n_free * sizeof **cx->zs);
  free(p);
  *first = (size_t)head[0];
  *n = (size_t)head[1];
  return rc;
}

static int fit_pack(void *arg, size_t t, dm_dist_buf *b) {
  const fit_ctx *cx = arg;
  size_t f = t % cx->pb->n_data, s = cx->first + t / cx->pb->n_data;
  size_t i = s * cx->pb->n_data + f;
  int32_t rc[2] = {cx->rcs[i], cx->errs[i].code};
  uint64_t valid = cx->valid[s][f];
  dm_dist_put(b, rc, sizeof rc);
  dm_dist_put(b, cx->errs[i].msg, sizeof cx->errs[i].msg);
  dm_dist_put(b, &valid, sizeof valid);
  for (size_t c = 0; c < cx->nc; c++)
    dm_dist_put(b, cx->pred[s][f * cx->nc + c],
                cx->pb->data[f].n * sizeof(double));
  return b->failed ? DM_ENOMEM : 0;
}

static int fit_unpack(void *arg, size_t t, dm_dist_reader *r) {
  fit_ctx *cx = arg;
  size_t f = t % cx->pb->n_data, s = cx->first + t / cx->pb->n_data;
  size_t i = s * cx->pb->n_data + f;
  int32_t rc[2];
  uint64_t valid;
  if (dm_dist_get(r, rc, sizeof rc) ||
      dm_dist_get(r, cx->errs[i].msg, sizeof cx->errs[i].msg) ||
      dm_dist_get(r, &valid, sizeof valid) || valid > cx->pb->data[f].n)
    return DM_EINTERNAL;
  cx->rcs[i] = rc[0];
  cx->errs[i].code = rc[1];
  cx->errs[i].msg[sizeof cx->errs[i].msg - 1] = '\0';
  cx->valid[s][f] = (size_t)valid;
  for (size_t c = 0; c < cx->nc; c++)
    if (dm_dist_get(r, cx->pred[s][f * cx->nc + c],
                    cx->pb->data[f].n * sizeof(double)))
      return DM_EINTERNAL;
  return 0;
}

/* Simulates slots first..first+n-1 on every file, on pb->threads
 * threads (dm_pool), and with pb->dist across its ranks (a transport
 * failure fails every simulation of the batch with its message). */
static void fit_batch(fit_ctx *cx, size_t first, size_t n) {
  cx->first = first;
  cx->n_tasks = n * cx->pb->n_data;
  cx->sims += (long)cx->n_tasks;
  int nt = cx->pb->threads > 1 ? cx->pb->threads : 1;
  dm_dist *d = cx->pb->dist;
  if (!d || d->size <= 1) {
    dm_pool_run(cx->n_tasks, nt > 64 ? 64 : nt, fit_pool_task, cx, NULL, NULL);
    return;
  }
  dm_error e = {0};
  int rc = fit_order_send(cx, first, n, &e);
  if (!rc)
    rc = dm_dist_run(d, cx->n_tasks, nt > 64 ? 64 : nt, fit_pool_task, cx, NULL,
                     NULL, fit_pack, fit_unpack, &e);
  for (size_t t = 0; rc && t < cx->n_tasks; t++) {
    size_t f = t % cx->pb->n_data, s = first + t / cx->pb->n_data;
    cx->rcs[s * cx->pb->n_data + f] = rc;
    cx->errs[s * cx->pb->n_data + f] = e;
    cx->valid[s][f] = 0;
  }
}

/* Residuals (scaled by each signal's measured standard deviation) of slot
 * s with offsets q (x after the free parameters): all samples when `all`,
 * else only the training ones. Returns the count; sums their squares
 * over the training and the held-out samples if asked. */
static size_t fit_residuals(const fit_ctx *cx, size_t s, const double *q,
                            int all, double *r, double *ss_train,
                            double *ss_hold) {
  const dm_fit_problem *pb = cx->pb;
  size_t k = 0;
  double st = 0, sh = 0;
  for (size_t f = 0; f < pb->n_data; f++) {
    const dm_data *d = &pb->data[f];
    for (size_t c = 0; c < cx->nc; c++) {
      const double *pr = cx->pred[s][f * cx->nc + c];
      double sc = cx->scale[c];
      double off = cx->off_of[c] >= 0 ? q[cx->off_of[c]] : 0.0;
      for (size_t i = 0; i < d->n; i++) {
        int tr = !pb->train || pb->train[f][i];
        double v = i < cx->valid[s][f] ? (pr[i] - d->meas[c][i]) / sc + off
                                       : FIT_PENALTY;
        if (tr)
          st += v * v;
        else
          sh += v * v;
        if (all || tr) {
          if (r)
            r[k] = v;
          k++;
        }
      }
    }
  }
  if (ss_train)
    *ss_train = st;
  if (ss_hold)
    *ss_hold = sh;
  return k;
}

static void fit_set_slot(fit_ctx *cx, size_t s, const gsl_vector *x) {
  for (size_t k = 0; k < cx->n_free; k++)
    cx->zs[s][k] = fit_sigmoid(gsl_vector_get(x, k));
}

static int fit_f(const gsl_vector *x, void *user, gsl_vector *fv) {
  fit_ctx *cx = user;
  fit_set_slot(cx, 0, x);
  fit_batch(cx, 0, 1);
  double q[64];
  fit_q_of_x(cx, x->data + cx->n_free, q);
  fit_residuals(cx, 0, q, 0, fv->data, NULL, NULL);
  memcpy(cx->last_x, x->data, cx->p * sizeof *x->data);
  if (fv->data != cx->last_r)
    memcpy(cx->last_r, fv->data, cx->n_res * sizeof *fv->data);
  cx->have_last = 1;
  return GSL_SUCCESS;
}

/* Jacobian in z by central differences for the free parameters (slot
 * k + 1 holds parameter k moved up, slot n_free + k + 1 moved down; one
 * sided at a bound), exact for the offsets; J is n_res x p. The step is
 * wide (1 % of the range in z) because a model's response to a parameter
 * is smooth only down to the solver's noise, which events and discrete
 * states (sliding directions) keep near 1e-3 of the signal whatever the
 * tolerance; central differences keep the wide step's bias at second
 * order. */
static void fit_jac_z(fit_ctx *cx, const gsl_vector *x, gsl_matrix *J,
                      double *dz) {
  if (!cx->have_last || memcmp(cx->last_x, x->data, cx->p * sizeof(double))) {
    gsl_vector_view fv = gsl_vector_view_array(cx->last_r, cx->n_res);
    fit_f(x, cx, &fv.vector);
  }
  size_t nf = cx->n_free;
  double up[64], dn[64];
  for (size_t k = 0; k < nf; k++) {
    fit_set_slot(cx, k + 1, x);
    fit_set_slot(cx, nf + k + 1, x);
    double z = cx->zs[k + 1][k];
    up[k] = fmin(z + FIT_DZ, 1.0 - 1e-9) - z;
    dn[k] = z - fmax(z - FIT_DZ, 1e-9);
    cx->zs[k + 1][k] = z + up[k];
    cx->zs[nf + k + 1][k] = z - dn[k];
    dz[k] = up[k] + dn[k];
  }
  if (nf)
    fit_batch(cx, 1, 2 * nf);
  double *r1 = malloc(cx->n_res * sizeof *r1);
  double *r2 = malloc(cx->n_res * sizeof *r2);
  double q[64];
  fit_q_of_x(cx, x->data + nf, q);
  for (size_t k = 0; k < nf; k++) {
    if (r1 && r2) {
      fit_residuals(cx, k + 1, q, 0, r1, NULL, NULL);
      fit_residuals(cx, nf + k + 1, q, 0, r2, NULL, NULL);
    }
    double s0 = 0, sp = 0, sm = 0, jj = 0;
    for (size_t i = 0; i < cx->n_res; i++) {
      double jik = r1 && r2 ? (r1[i] - r2[i]) / dz[k] : 0.0;
      gsl_matrix_set(J, i, k, jik);
      if (r1 && r2) {
        s0 += cx->last_r[i] * cx->last_r[i];
        sp += r1[i] * r1[i];
        sm += r2[i] * r2[i];
        jj += jik * jik;
      }
    }
    /* The cost S = sum r^2 at z - h, z, z + h against its Gauss-Newton
     * curvature 2 h^2 sum J^2: what is left is the cost's own noise (three
     * noisy values in the second difference). */
    cx->cost_noise[k] =
        fabs(up[k] - dn[k]) < 1e-12
            ? fabs(sp + sm - 2 * s0 - 2 * up[k] * up[k] * jj) / sqrt(6.0)
            : 0.0;
  }
  free(r1);
  free(r2);
  /* offsets: residual rows of compared signal c have derivative
   * dq/du = B (1 - tanh^2 u) */
  double dq[64];
  for (size_t o = 0; o < cx->n_off; o++) {
    double t = tanh(x->data[nf + o]);
    dq[o] = cx->off_bound[o] * (1.0 - t * t);
  }
  size_t row = 0;
  for (size_t f = 0; f < cx->pb->n_data; f++) {
    const dm_data *d = &cx->pb->data[f];
    for (size_t c = 0; c < cx->nc; c++)
      for (size_t i = 0; i < d->n; i++) {
        if (cx->pb->train && !cx->pb->train[f][i])
          continue;
        for (size_t o = 0; o < cx->n_off; o++)
          gsl_matrix_set(J, row, cx->n_free + o,
                         cx->off_of[c] == (long)o ? dq[o] : 0.0);
        row++;
      }
  }
}

static int fit_df(const gsl_vector *x, void *user, gsl_matrix *J) {
  fit_ctx *cx = user;
  double dz[64];
  fit_jac_z(cx, x, J, dz);
  /* chain rule: dz/du = z (1 - z) */
  for (size_t k = 0; k < cx->n_free; k++) {
    double z = fit_sigmoid(gsl_vector_get(x, k));
    gsl_vector_view col = gsl_matrix_column(J, k);
    gsl_vector_scale(&col.vector, z * (1.0 - z));
  }
  return GSL_SUCCESS;
}

static int fit_alloc(fit_ctx *cx, const dm_fit_problem *pb, dm_error *err) {
  /* a value of one file needs that file (every rank checks it alike) */
  for (size_t k = 0; k < pb->e->n_free; k++)
    if (pb->e->free[k].file1 > pb->n_data)
      return dm_yaml_error(err, pb->e->free[k].where,
                           "fit '%s': 'file: %zu', but there %s %zu data "
                           "file%s",
                           pb->e->free[k].name, pb->e->free[k].file1,
                           pb->n_data == 1 ? "is" : "are", pb->n_data,
                           pb->n_data == 1 ? "" : "s");
  const dm_experiment *e = pb->e;
  cx->pb = pb;
  if (pb->rtol > 0 && !dm_fit_user_rtol(pb->sets, pb->n_sets))
    snprintf(cx->rtol_set, sizeof cx->rtol_set, "solver.rtol=%.3g", pb->rtol);
  cx->nc = e->n_compare;
  cx->n_free = e->n_free;
  for (size_t c = 0; c < cx->nc; c++)
    cx->n_off += e->compare[c].offset != 0;
  cx->p = cx->n_free + cx->n_off;
  if (cx->n_free > 60 || cx->n_off > 60)
    return dm_error_set(err, DM_EINPUT,
                        "%s: %zu free parameters and %zu offsets; at most 60 "
                        "of each can be fitted",
                        pb->model, cx->n_free, cx->n_off);
  /* the point, its central differences, or a scan */
  cx->n_slots =
      2 * cx->n_free + 1 > FIT_SCAN_N + 1 ? 2 * cx->n_free + 1 : FIT_SCAN_N + 1;
  cx->off_of = calloc(cx->nc, sizeof *cx->off_of);
  cx->scale = calloc(cx->nc, sizeof *cx->scale);
  cx->off_bound = calloc(cx->nc + 1, sizeof *cx->off_bound);
  cx->logscale = calloc(cx->n_free + 1, sizeof *cx->logscale);
  cx->pred = calloc(cx->n_slots, sizeof *cx->pred);
  cx->valid = calloc(cx->n_slots, sizeof *cx->valid);
  cx->zs = calloc(cx->n_slots, sizeof *cx->zs);
  cx->rcs = calloc(cx->n_slots * pb->n_data, sizeof *cx->rcs);
  cx->errs = calloc(cx->n_slots * pb->n_data, sizeof *cx->errs);
  cx->last_x = calloc(cx->p + 1, sizeof *cx->last_x);
  if (!cx->off_of || !cx->scale || !cx->off_bound || !cx->logscale ||
      !cx->pred || !cx->valid || !cx->zs || !cx->rcs || !cx->errs ||
      !cx->last_x)
    return dm_error_set(err, DM_ENOMEM, "out of memory");
  long o = 0;
  for (size_t c = 0; c < cx->nc; c++)
    cx->off_of[c] = e->compare[c].offset ? o++ : -1;
  for (size_t k = 0; k < cx->n_free; k++)
    cx->logscale[k] = dm_fit_logscale(&e->free[k]);
  size_t n_res = 0;
  for (size_t f = 0; f < pb->n_data; f++)
    for (size_t i = 0; i < pb->data[f].n; i++)
      n_res += !pb->train || pb->train[f][i];
  cx->n_res = n_res * cx->nc;
  if (!(cx->last_r = calloc(cx->n_res + 1, sizeof *cx->last_r)))
    return dm_error_set(err, DM_ENOMEM, "out of memory");
  for (size_t s = 0; s < cx->n_slots; s++) {
    cx->pred[s] = calloc(pb->n_data * cx->nc, sizeof **cx->pred);
    cx->valid[s] = calloc(pb->n_data, sizeof **cx->valid);
    cx->zs[s] = calloc(cx->n_free + 1, sizeof **cx->zs);
    if (!cx->pred[s] || !cx->valid[s] || !cx->zs[s])
      return dm_error_set(err, DM_ENOMEM, "out of memory");
    for (size_t j = 0; j < pb->n_data * cx->nc; j++)
      if (!(cx->pred[s][j] = calloc(pb->data[j / cx->nc].n, sizeof(double))))
        return dm_error_set(err, DM_ENOMEM, "out of memory");
  }
  if (!(cx->tgt0 = calloc(cx->n_free + 1, sizeof *cx->tgt0)))
    return dm_error_set(err, DM_ENOMEM, "out of memory");
  for (size_t k = 0; k < cx->n_free; k++) {
    cx->tgt0[k] = cx->n_tgt;
    cx->n_tgt += e->free[k].n_targets;
  }
  const char **tg = calloc(cx->n_tgt + 1, sizeof *tg);
  const char **sets = calloc(pb->n_sets + 1, sizeof *sets);
  cx->tvals = calloc(cx->n_slots * pb->n_data, sizeof *cx->tvals);
  if (!tg || !sets || !cx->tvals) {
    free(tg);
    free(sets);
    return dm_error_set(err, DM_ENOMEM, "out of memory");
  }
  for (size_t k = 0; k < cx->n_free; k++)
    for (size_t t = 0; t < e->free[k].n_targets; t++)
      tg[cx->tgt0[k] + t] = e->free[k].targets[t];
  size_t n_sets = 0;
  if (cx->rtol_set[0])
    sets[n_sets++] = cx->rtol_set;
  for (size_t i = 0; i < pb->n_sets; i++)
    sets[n_sets++] = pb->sets[i];
  int threads = pb->threads > 1 ? pb->threads : 1;
  int rc = dm_simexp_open(pb->model, e, pb->data, pb->n_data, sets, n_sets, tg,
                          cx->n_tgt, threads, &cx->x, err);
  free(tg);
  free(sets);
  if (rc)
    return rc;
  for (size_t i = 0; i < cx->n_slots * pb->n_data; i++)
    if (!(cx->tvals[i] = calloc(cx->n_tgt + 1, sizeof **cx->tvals)))
      return dm_error_set(err, DM_ENOMEM, "out of memory");
  /* each compared signal is weighed by its measured standard deviation */
  for (size_t c = 0; c < cx->nc; c++) {
    cx->scale[c] = dm_data_std(pb->data, pb->n_data, c);
    if (cx->off_of[c] < 0)
      continue;
    double b = e->compare[c].offset_max;
    if (!(b > 0)) {
      b = DM_EXP_OFFSET_FRACTION * dm_data_range(pb->data, pb->n_data, c);
      if (!(b > 0))
        b = cx->scale[c];
    }
    cx->off_bound[cx->off_of[c]] = b / cx->scale[c];
  }
  return DM_OK;
}

static void fit_free_ctx(fit_ctx *cx) {
  dm_simexp_close(cx->x);
  for (size_t i = 0; cx->tvals && i < cx->n_slots * cx->pb->n_data; i++)
    free(cx->tvals[i]);
  free(cx->tvals);
  free(cx->tgt0);
  for (size_t s = 0; cx->pred && s < cx->n_slots; s++) {
    for (size_t j = 0; cx->pred[s] && j < cx->pb->n_data * cx->nc; j++)
      free(cx->pred[s][j]);
    free(cx->pred[s]);
    if (cx->valid)
      free(cx->valid[s]);
    if (cx->zs)
      free(cx->zs[s]);
  }
  free(cx->pred);
  free(cx->valid);
  free(cx->zs);
  free(cx->rcs);
  free(cx->errs);
  free(cx->last_x);
  free(cx->last_r);
  free(cx->off_of);
  free(cx->scale);
  free(cx->off_bound);
  free(cx->logscale);
}

/* RMS of the train and holdout misfit of slot 0 at offsets q, in SI when
 * one signal is compared. */
static void fit_rms(const fit_ctx *cx, const double *q, double *train,
                    double *hold, double *ss) {
  double st, sh;
  fit_residuals(cx, 0, q, 1, NULL, &st, &sh);
  size_t nt = 0, nh = 0;
  for (size_t f = 0; f < cx->pb->n_data; f++)
    for (size_t i = 0; i < cx->pb->data[f].n; i++) {
      int tr = !cx->pb->train || cx->pb->train[f][i];
      nt += tr;
      nh += !tr;
    }
  double u = cx->nc == 1 ? cx->scale[0] : 1.0;
  *train = nt ? u * sqrt(st / (double)(nt * cx->nc)) : NAN;
  *hold = nh ? u * sqrt(sh / (double)(nh * cx->nc)) : NAN;
  if (ss)
    *ss = st;
}

/* The offsets that minimize the misfit at fixed parameters (slot 0). */
static void fit_best_offsets(const fit_ctx *cx, size_t slot, double *q) {
  const dm_fit_problem *pb = cx->pb;
  for (size_t c = 0; c < cx->nc; c++) {
    if (cx->off_of[c] < 0)
      continue;
    double s = 0;
    size_t n = 0;
    for (size_t f = 0; f < pb->n_data; f++)
      for (size_t i = 0; i < cx->valid[slot][f]; i++)
        if (!pb->train || pb->train[f][i]) {
          s += (pb->data[f].meas[c][i] - cx->pred[slot][f * cx->nc + c][i]) /
               cx->scale[c];
          n++;
        }
    double b = 0.99 * cx->off_bound[cx->off_of[c]];
    q[cx->off_of[c]] = n ? fmin(fmax(s / (double)n, -b), b) : 0.0;
  }
}

static int fit_result_alloc(dm_fit_result *res, size_t p, size_t n_pred) {
  memset(res, 0, sizeof *res);
  res->n_par = p;
  res->names = calloc(p + 1, sizeof *res->names);
  res->units = calloc(p + 1, sizeof *res->units);
  res->initial = calloc(p + 1, sizeof *res->initial);
  res->value = calloc(p + 1, sizeof *res->value);
  res->stderr_ = calloc(p + 1, sizeof *res->stderr_);
  res->stderr_num = calloc(p + 1, sizeof *res->stderr_num);
  res->corr = calloc(p * p + 1, sizeof *res->corr);
  res->at_bound = calloc(p + 1, sizeof *res->at_bound);
  res->lo = calloc(p + 1, sizeof *res->lo);
  res->hi = calloc(p + 1, sizeof *res->hi);
  res->pred = calloc(n_pred + 1, sizeof *res->pred);
  return res->names && res->units && res->initial && res->value &&
         res->stderr_ && res->stderr_num && res->corr && res->at_bound &&
         res->lo && res->hi && res->pred;
}

void dm_fit_result_free(dm_fit_result *res, size_t n_pred) {
  for (size_t i = 0; res->names && i < res->n_par; i++)
    free(res->names[i]);
  for (size_t i = 0; res->pred && i < n_pred; i++)
    free(res->pred[i]);
  free(res->names);
  free(res->units);
  free(res->initial);
  free(res->value);
  free(res->stderr_);
  free(res->stderr_num);
  free(res->corr);
  free(res->at_bound);
  free(res->lo);
  free(res->hi);
  free(res->pred);
  memset(res, 0, sizeof *res);
}

/* Standard errors and correlations from s^2 (J^T J)^-1, computed in the
 * well-scaled coordinates z (and offsets in units of the signal's
 * scale), then carried to the parameters by dtheta/dz: in the parameters
 * themselves the columns of J can differ by twenty orders of magnitude
 * (a bulk modulus next to a friction coefficient), which a rank-revealing
 * factorization would take for a rank loss. */
static void fit_covariance(fit_ctx *cx, const gsl_vector *x, double ss,
                           dm_fit_result *res) {
  size_t p = cx->p;
  gsl_matrix *J = gsl_matrix_alloc(cx->n_res, p);
  gsl_matrix *C = gsl_matrix_alloc(p, p);
  double d[128];
  if (!J || !C || p > 128)
    goto done;
  double dz[64];
  fit_jac_z(cx, x, J, dz);
  for (size_t k = 0; k < p; k++) {
    if (k < cx->n_free) {
      d[k] = fit_dtheta_dz(cx, k, fit_sigmoid(gsl_vector_get(x, k)));
      continue;
    }
    size_t c = 0, o = k - cx->n_free;
    while (c < cx->nc && cx->off_of[c] != (long)o)
      c++;
    double t = tanh(gsl_vector_get(x, k));
    d[k] = cx->scale[c] * cx->off_bound[o] * (1.0 - t * t);
  }
  gsl_multifit_nlinear_covar(J, 1e-12, C);
  double dof = (double)cx->n_res - (double)p;
  double s2 = dof > 0 ? ss / dof : NAN;
  /* A misfit that is not white noise (the model's own error, correlated
   * from sample to sample) carries less information than its sample
   * count says: the variance of an estimate grows by the integrated
   * autocorrelation time of the residuals, tau = 1 + 2 sum_k rho_k,
   * summed while rho_k stays above 0.05 (up to lag 500). */
  double r00 = 0, tau = 1;
  size_t n = cx->n_res;
  for (size_t i = 0; i < n; i++)
    r00 += cx->last_r[i] * cx->last_r[i];
  for (size_t k = 1; k <= 500 && k < n && r00 > 0; k++) {
    double rk = 0;
    for (size_t i = 0; i + k < n; i++)
      rk += cx->last_r[i] * cx->last_r[i + k];
    rk /= r00;
    if (rk < 0.05)
      break;
    tau += 2 * rk;
  }
  s2 *= tau;
  res->tau = tau;
  /* residuals are scaled: s2 is in scaled units, as J's rows are */
  for (size_t a = 0; a < p; a++) {
    double caa = gsl_matrix_get(C, a, a);
    res->stderr_[a] = fabs(d[a]) * sqrt(s2 * caa);
    if (a < cx->n_free) {
      /* A cost that is smooth only to within eps lets the fit place its
       * minimum only to within dz = sqrt(eps / sum J^2) (where the
       * quadratic rise equals the noise): the numerical part of the
       * uncertainty, added in quadrature. */
      double jj = 0;
      for (size_t i = 0; i < cx->n_res; i++)
        jj += gsl_matrix_get(J, i, a) * gsl_matrix_get(J, i, a);
      double num = jj > 0 ? fabs(d[a]) * sqrt(cx->cost_noise[a] / jj) : 0.0;
      res->stderr_num[a] = num;
      res->stderr_[a] = sqrt(res->stderr_[a] * res->stderr_[a] + num * num);
    }
    for (size_t b = 0; b < p; b++) {
      double cbb = gsl_matrix_get(C, b, b);
      res->corr[a * p + b] =
          caa > 0 && cbb > 0 ? gsl_matrix_get(C, a, b) / sqrt(caa * cbb) : 0;
    }
  }
done:
  gsl_matrix_free(J);
  gsl_matrix_free(C);
}

static int fit_first_error(const fit_ctx *cx, size_t slot, dm_error *err) {
  for (size_t f = 0; f < cx->pb->n_data; f++) {
    int rc = cx->rcs[slot * cx->pb->n_data + f];
    if (rc) {
      *err = cx->errs[slot * cx->pb->n_data + f];
      return dm_error_prefix(err, "%s on %s: ", cx->pb->model,
                             cx->pb->data[f].path);
    }
  }
  return DM_OK;
}

/* The training misfit of slot s with its best offsets. */
static double fit_slot_cost(const fit_ctx *cx, size_t s, double *q) {
  double ss;
  fit_best_offsets(cx, s, q);
  fit_residuals(cx, s, q, 0, NULL, &ss, NULL);
  return ss;
}

/* Coarse scan of the parameters pb->scan marks, one at a time; slot 0
 * ends at the best point found (simulated, with its offsets in q). A
 * trial that fails to simulate only scores badly. */
static int fit_scan(fit_ctx *cx, double *q) {
  double best = fit_slot_cost(cx, 0, q);
  int moved = 0;
  for (size_t k = 0; k < cx->n_free; k++) {
    if (!cx->pb->scan[k])
      continue;
    for (size_t g = 0; g < FIT_SCAN_N; g++) {
      memcpy(cx->zs[g + 1], cx->zs[0], cx->n_free * sizeof **cx->zs);
      cx->zs[g + 1][k] = fit_scan_z[g];
    }
    fit_batch(cx, 1, FIT_SCAN_N);
    double qq[64];
    for (size_t g = 0; g < FIT_SCAN_N; g++) {
      double c = fit_slot_cost(cx, g + 1, qq);
      if (c < best) {
        best = c;
        cx->zs[0][k] = fit_scan_z[g];
        moved = 1;
      }
    }
  }
  int failed = 0;
  for (size_t f = 0; f < cx->pb->n_data; f++)
    failed |= cx->rcs[f] != 0;
  if (moved || failed) {
    fit_batch(cx, 0, 1);
    fit_best_offsets(cx, 0, q);
  }
  for (size_t f = 0; f < cx->pb->n_data; f++)
    if (cx->rcs[f])
      return 1;
  return 0;
}

/* splitmix64: a fixed, portable stream for the Latin hypercube (the same
 * fit gives the same answer on every machine) */
static double fit_rand(unsigned long long *st) {
  unsigned long long z = (*st += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  z ^= z >> 31;
  return (double)(z >> 11) * 0x1.0p-53;
}

/* The global look of dm_fit_problem.starts: a Latin hypercube in z over
 * [0.02, 0.98] per free parameter, simulated in batches of the spare
 * slots; slot 0 ends at the best point (of the look and the initial one)
 * with its offsets in q. Returns 1 when no point simulates. */
static int fit_multistart(fit_ctx *cx, double *q, dm_fit_result *res) {
  size_t n = (size_t)cx->pb->starts, nf = cx->n_free, per = cx->n_slots - 1;
  int ok0 = 1;
  for (size_t f = 0; f < cx->pb->n_data; f++)
    ok0 &= cx->rcs[f] == 0;
  double c0 = ok0 ? fit_slot_cost(cx, 0, q) : HUGE_VAL, best = c0;
  double *z = malloc(n * nf * sizeof *z), zbest[64];
  size_t *perm = malloc(n * sizeof *perm);
  if (!z || !perm) {
    free(z);
    free(perm);
    return !ok0;
  }
  unsigned long long st = 0x5eedULL + 131ULL * n + nf;
  for (size_t k = 0; k < nf; k++) {
    for (size_t i = 0; i < n; i++)
      perm[i] = i;
    for (size_t i = n; i > 1; i--) {
      size_t j = (size_t)(fit_rand(&st) * (double)i);
      size_t t = perm[i - 1];
      perm[i - 1] = perm[j < i ? j : i - 1];
      perm[j < i ? j : i - 1] = t;
    }
    for (size_t i = 0; i < n; i++)
      z[i * nf + k] =
          0.02 + 0.96 * ((double)perm[i] + fit_rand(&st)) / (double)n;
  }
  memcpy(zbest, cx->zs[0], nf * sizeof *zbest);
  int moved = 0;
  double qq[64];
  for (size_t b = 0; b < n; b += per) {
    size_t m = n - b < per ? n - b : per;
    for (size_t i = 0; i < m; i++)
      memcpy(cx->zs[i + 1], z + (b + i) * nf, nf * sizeof **cx->zs);
    fit_batch(cx, 1, m);
    for (size_t i = 0; i < m; i++) {
      int ok = 1;
      for (size_t f = 0; f < cx->pb->n_data; f++)
        ok &= cx->rcs[(i + 1) * cx->pb->n_data + f] == 0;
      double c = ok ? fit_slot_cost(cx, i + 1, qq) : HUGE_VAL;
      if (c < best) {
        best = c;
        memcpy(zbest, cx->zs[i + 1], nf * sizeof *zbest);
        moved = 1;
      }
    }
  }
  free(z);
  free(perm);
  res->starts_tried = (int)n;
  res->start_cost_spread = isfinite(c0) && c0 > 0 ? best / c0 : 0.0;
  if (!moved)
    return !ok0;
  memcpy(cx->zs[0], zbest, nf * sizeof *zbest);
  fit_batch(cx, 0, 1);
  fit_best_offsets(cx, 0, q);
  for (size_t f = 0; f < cx->pb->n_data; f++)
    if (cx->rcs[f])
      return 1;
  return 0;
}

int dm_fit_user_rtol(const char *const *sets, size_t n_sets) {
  for (size_t i = 0; i < n_sets; i++)
    if (strncmp(sets[i], "solver.rtol=", 12) == 0)
      return 1;
  return 0;
}

int dm_fit_default_starts(size_t n_free) {
  size_t n = 4 * n_free + 4;
  return n_free ? (int)(n < 40 ? n : 40) : 0;
}

/* The stage the fit is at, to pb->progress. */
static void fit_note(const dm_fit_problem *pb, const char *what) {
  if (pb->progress)
    pb->progress(pb->progress_user, what);
}

/* After each Levenberg-Marquardt iteration (gsl_multifit_nlinear_driver's
 * callback, on the calling thread). */
static void fit_iteration(const size_t iter, void *params,
                          const gsl_multifit_nlinear_workspace *w) {
  (void)w;
  const dm_fit_problem *pb = params;
  char what[96];
  snprintf(what, sizeof what, "iteration %zu of at most %d", iter + 1,
           pb->max_iter > 0 ? pb->max_iter : 50);
  fit_note(pb, what);
}

/* Every rank has prepared the fit, or none goes on (dm_dist_agree; the
 * others' own failure is theirs to report). */
static int fit_agree(const dm_fit_problem *pb, int rc, dm_error *err) {
  if (!pb->dist || pb->dist->size <= 1)
    return rc;
  dm_error e = {0};
  int n = pb->dist->size, *rcs = calloc((size_t)n, sizeof *rcs);
  int all = dm_dist_agree(pb->dist, rc, rcs, &e), who = 1;
  while (rcs && who < n - 1 && !rcs[who])
    who++;
  if (!rc && all)
    rc = dm_error_set(err, all,
                      "process %d of %d (mpirun) stopped before the fit (its "
                      "message is marked [process %d of %d]); nothing fitted",
                      who, n, who, n);
  free(rcs);
  return rc;
}

int dm_fit_serve(const dm_fit_problem *pb, dm_error *err) {
  fit_ctx cx = {0};
  int rc = fit_agree(pb, fit_alloc(&cx, pb, err), err);
  size_t first = 0, n = 1;
  while (!rc && n) {
    rc = fit_order_recv(&cx, &first, &n, err);
    if (!rc && n) {
      cx.first = first;
      cx.n_tasks = n * pb->n_data;
      int nt = pb->threads > 1 ? pb->threads : 1;
      rc = dm_dist_run(pb->dist, cx.n_tasks, nt > 64 ? 64 : nt, fit_pool_task,
                       &cx, NULL, NULL, fit_pack, fit_unpack, err);
    }
  }
  if (cx.pb)
    fit_free_ctx(&cx);
  return rc;
}

int dm_fit_run(const dm_fit_problem *pb, dm_fit_result *res, dm_error *err) {
  fit_ctx cx = {0};
  int rc = fit_alloc(&cx, pb, err), have_res = !rc;
  size_t n_pred = pb->n_data * pb->e->n_compare;
  if (have_res && !fit_result_alloc(res, cx.p, n_pred))
    rc = dm_error_set(err, DM_ENOMEM, "out of memory");
  rc = fit_agree(pb, rc, err);
  if (rc) {
    if (have_res)
      dm_fit_result_free(res, n_pred);
    if (cx.pb)
      fit_free_ctx(&cx);
    return rc;
  }
  gsl_set_error_handler_off();
  gsl_vector *x = gsl_vector_alloc(cx.p ? cx.p : 1);
  double q[64] = {0};
  for (size_t k = 0; k < cx.n_free; k++) {
    double z = fit_z_of(&cx, k, pb->e->free[k].initial);
    cx.zs[0][k] = z;
    gsl_vector_set(x, k, log(z / (1.0 - z)));
  }
  /* the initial point must run, or a scan must find one that does */
  fit_batch(&cx, 0, 1);
  if ((rc = fit_first_error(&cx, 0, err)) && !pb->scan &&
      !(pb->starts > 0 && cx.n_free))
    goto done;
  rc = DM_OK;
  {
    double q0[64] = {0};
    fit_rms(&cx, q0, &res->rms_train0, &res->rms_holdout0, NULL);
  }
  fit_best_offsets(&cx, 0, q);
  if (!pb->predict && pb->starts > 0 && cx.n_free) {
    char what[96];
    snprintf(what, sizeof what, "global look at %d points", pb->starts);
    fit_note(pb, what);
  }
  if (!pb->predict && pb->starts > 0 && cx.n_free &&
      fit_multistart(&cx, q, res)) {
    rc = fit_first_error(&cx, 0, err);
    goto done;
  }
  if (!pb->predict && pb->scan && fit_scan(&cx, q)) {
    rc = fit_first_error(&cx, 0, err);
    goto done;
  }
  for (size_t k = 0; k < cx.n_free; k++)
    gsl_vector_set(x, k, log(cx.zs[0][k] / (1.0 - cx.zs[0][k])));
  for (size_t o = 0; o < cx.n_off; o++)
    gsl_vector_set(x, cx.n_free + o, fit_u_of_q(&cx, o, q[o]));
  res->converged = 1;
  /* predicting: the offsets alone, the best ones at the initial point */
  if (cx.p && !pb->predict) {
    gsl_multifit_nlinear_fdf fdf = {
        .f = fit_f, .df = fit_df, .n = cx.n_res, .p = cx.p, .params = &cx};
    gsl_multifit_nlinear_parameters par =
        gsl_multifit_nlinear_default_parameters();
    par.trs = gsl_multifit_nlinear_trs_lm;
    par.scale = gsl_multifit_nlinear_scale_more;
    gsl_multifit_nlinear_workspace *w = gsl_multifit_nlinear_alloc(
        gsl_multifit_nlinear_trust, &par, cx.n_res, cx.p);
    if (!w || cx.n_res <= cx.p) {
      rc = w ? dm_error_set(err, DM_EINPUT,
                            "%s: %zu training samples for %zu parameters",
                            pb->model, cx.n_res, cx.p)
             : dm_error_set(err, DM_ENOMEM, "out of memory");
      gsl_multifit_nlinear_free(w);
      goto done;
    }
    int info = 0;
    gsl_multifit_nlinear_init(x, &fdf, w);
    int st = gsl_multifit_nlinear_driver(
        (size_t)(pb->max_iter > 0 ? pb->max_iter : 50), FIT_XTOL, FIT_GTOL,
        FIT_FTOL, pb->progress ? fit_iteration : NULL, (void *)pb, &info, w);
    res->converged = st == GSL_SUCCESS;
    res->iterations = (int)gsl_multifit_nlinear_niter(w);
    gsl_vector_memcpy(x, gsl_multifit_nlinear_position(w));
    gsl_multifit_nlinear_free(w);
  }
  fit_note(pb, "the fitted values and their standard errors");
  /* the final point, all samples */
  fit_set_slot(&cx, 0, x);
  fit_batch(&cx, 0, 1);
  if ((rc = fit_first_error(&cx, 0, err)))
    goto done;
  double ss, qf[64];
  fit_q_of_x(&cx, x->data + cx.n_free, qf);
  fit_rms(&cx, qf, &res->rms_train, &res->rms_holdout, &ss);
  {
    size_t n = cx.n_res;
    res->n_train = n;
    res->bic = (double)n * log(ss / (double)n) + (double)cx.p * log((double)n);
  }
  for (size_t f = 0; f < pb->n_data; f++)
    for (size_t i = 0; i < pb->data[f].n; i++)
      res->n_holdout += pb->train && !pb->train[f][i];
  res->n_holdout *= cx.nc;
  for (size_t k = 0; k < cx.p; k++) {
    char nm[300];
    if (k < cx.n_free) {
      const dm_fit_param *fp = &pb->e->free[k];
      double z = fit_sigmoid(gsl_vector_get(x, k));
      snprintf(nm, sizeof nm, "%s", fp->name);
      res->units[k] = fp->unit;
      res->initial[k] = fp->initial;
      res->value[k] = fit_theta(&cx, k, z);
      res->lo[k] = fp->min;
      res->hi[k] = fp->max;
      /* in the fit's own coordinate: 3.9e3 in [1e3, 1e7] is far from
       * its lower bound on a logarithmic scale */
      res->at_bound[k] = z < 3e-3 ? -1 : z > 1.0 - 3e-3 ? 1 : 0;
    } else {
      size_t c = 0, o = k - cx.n_free;
      while (c < cx.nc && cx.off_of[c] != (long)o)
        c++;
      snprintf(nm, sizeof nm, "offset(%s)", pb->e->compare[c].output);
      res->units[k] = pb->e->compare[c].unit;
      res->value[k] = qf[o] * cx.scale[c];
      res->hi[k] = cx.off_bound[o] * cx.scale[c];
      res->lo[k] = -res->hi[k];
      double t = tanh(gsl_vector_get(x, k));
      res->at_bound[k] = t < -0.99 ? -1 : t > 0.99 ? 1 : 0;
    }
    if (!(res->names[k] = strdup(nm))) {
      rc = dm_error_set(err, DM_ENOMEM, "out of memory");
      goto done;
    }
  }
  fit_covariance(&cx, x, ss, res);
  /* pred: the fitted model as the data would see it (with offsets) */
  for (size_t j = 0; j < n_pred; j++) {
    size_t f = j / cx.nc, c = j % cx.nc, n = pb->data[f].n;
    if (!(res->pred[j] = malloc(n * sizeof(double)))) {
      rc = dm_error_set(err, DM_ENOMEM, "out of memory");
      goto done;
    }
    double off = cx.off_of[c] >= 0 ? qf[cx.off_of[c]] * cx.scale[c] : 0.0;
    for (size_t i = 0; i < n; i++)
      res->pred[j][i] = i < cx.valid[0][f] ? cx.pred[0][j][i] + off : NAN;
  }
  res->simulations = cx.sims;
done:
  if (pb->dist && pb->dist->size > 1) { /* the others' fit is over */
    dm_error e = {0};
    fit_order_send(&cx, 0, 0, &e);
  }
  gsl_vector_free(x);
  fit_free_ctx(&cx);
  if (rc)
    dm_fit_result_free(res, n_pred);
  return rc;
}

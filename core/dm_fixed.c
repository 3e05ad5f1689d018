/* Fixed-step BDF2 with a bounded modified Newton iteration and KLU; see
 * dm_fixed.h. Allocates only in dm_fixed_new; never prints. */
#include "dm_fixed.h"

#include <klu.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dm_dae.h"

/* IDA's convergence constant: the Newton stops when the estimated
 * remaining correction is a third of the error weights. */
#define FIXED_EPS_NEWTON 0.33
/* A rate above this is divergence: a fresh Jacobian is taken. */
#define FIXED_RATE_MAX 0.9
/* The factorization is kept while cj stays within this ratio of its own
 * (a shortened step to land on an output time changes cj). */
#define FIXED_CJ_RATIO 0.25
/* A step whose Newton fails is split in halves, at most this deep (the
 * start of a run from rest into a moving stroke needs a few). */
#define FIXED_MAX_HALVINGS 10

struct dm_fixed {
  dm_netlist *net;
  size_t n;
  double rtol, *atol; /* atol per unknown (o->atol times the nominal) */
  long max_newton;
  double t, h_prev;
  double *y_prev;         /* y at t - h_prev */
  double *w;              /* error weights of the step */
  double *y0, *yp0, *del; /* the step's start, the Newton's correction */
  double *c;              /* the history part of y' = cj y + c */
  double *jx;             /* CSC values of the Jacobian */
  SuiteSparse_long *ap, *ai;
  klu_l_common common;
  klu_l_symbolic *sym;
  klu_l_numeric *num;
  double cj_fact; /* cj of the factorization, 0: none */
  double ss;      /* the last convergence factor rate / (1 - rate) */
  dm_fixed_stats st;
};

int dm_fixed_new(dm_netlist *net, const dm_solver_opts *o, dm_fixed **out,
                 dm_error *err) {
  *out = NULL;
  dm_fixed *fx = calloc(1, sizeof *fx);
  size_t n = net->n, nn = n ? n : 1, nz = net->nnz ? net->nnz : 1;
  if (!fx)
    return dm_error_set(err, DM_ENOMEM, "out of memory");
  fx->net = net;
  fx->n = n;
  fx->rtol = o->rtol;
  fx->max_newton = o->max_newton;
  fx->atol = malloc(nn * sizeof *fx->atol);
  fx->y_prev = malloc(nn * sizeof *fx->y_prev);
  fx->w = malloc(nn * sizeof *fx->w);
  fx->y0 = malloc(nn * sizeof *fx->y0);
  fx->yp0 = malloc(nn * sizeof *fx->yp0);
  fx->del = malloc(nn * sizeof *fx->del);
  fx->c = malloc(nn * sizeof *fx->c);
  fx->jx = calloc(nz, sizeof *fx->jx);
  fx->ap = malloc((n + 1) * sizeof *fx->ap);
  fx->ai = malloc(nz * sizeof *fx->ai);
  if (!fx->atol || !fx->y_prev || !fx->w || !fx->y0 || !fx->yp0 || !fx->del ||
      !fx->c || !fx->jx || !fx->ap || !fx->ai) {
    dm_fixed_free(fx);
    return dm_error_set(err, DM_ENOMEM, "out of memory");
  }
  for (size_t i = 0; i < n; i++)
    fx->atol[i] = o->atol * net->nominal[i];
  for (size_t c = 0; c <= n; c++)
    fx->ap[c] = (SuiteSparse_long)net->colptr[c];
  for (size_t e = 0; e < net->nnz; e++)
    fx->ai[e] = (SuiteSparse_long)net->rowval[e];
  klu_l_defaults(&fx->common);
  fx->sym = klu_l_analyze((SuiteSparse_long)n, fx->ap, fx->ai, &fx->common);
  if (!fx->sym) {
    dm_fixed_free(fx);
    return dm_error_set(err, DM_ENOMEM,
                        "%s: KLU cannot analyze the Jacobian's pattern "
                        "(%zu unknowns)",
                        net->model->file, n);
  }
  fx->ss = 20.0;
  *out = fx;
  return DM_OK;
}

void dm_fixed_free(dm_fixed *fx) {
  if (!fx)
    return;
  if (fx->num)
    klu_l_free_numeric(&fx->num, &fx->common);
  if (fx->sym)
    klu_l_free_symbolic(&fx->sym, &fx->common);
  free(fx->atol);
  free(fx->y_prev);
  free(fx->w);
  free(fx->y0);
  free(fx->yp0);
  free(fx->del);
  free(fx->c);
  free(fx->jx);
  free(fx->ap);
  free(fx->ai);
  free(fx);
}

void dm_fixed_reset(dm_fixed *fx, double t, const double *y, const double *yp) {
  fx->t = t;
  fx->h_prev = 0.0; /* the next step makes y_prev = y - h yp */
  memcpy(fx->y0, y, fx->n * sizeof *y);
  memcpy(fx->yp0, yp, fx->n * sizeof *yp);
}

double dm_fixed_time(const dm_fixed *fx) { return fx->t; }

void dm_fixed_stats_get(const dm_fixed *fx, dm_fixed_stats *st) {
  *st = fx->st;
}

/* The Jacobian at (t, y, yp) for cj, factorized (refactorized with the
 * pivots kept when a factorization exists and stays well conditioned). */
static int fixed_factor(dm_fixed *fx, double t, const double *y,
                        const double *yp, double cj, long *bad) {
  int rc = dm_dae_jacobian(fx->net, t, y, yp, cj, fx->jx, bad);
  fx->st.jac_evals++;
  if (rc)
    return rc;
  fx->st.factorizations++;
  int ok = 0;
  if (fx->num) {
    ok = (int)klu_l_refactor(fx->ap, fx->ai, fx->jx, fx->sym, fx->num,
                             &fx->common);
    /* old pivots on new values: check the conditioning cheaply */
    if (ok && klu_l_rcond(fx->sym, fx->num, &fx->common) &&
        fx->common.rcond < 1e-13)
      ok = 0;
    if (!ok)
      klu_l_free_numeric(&fx->num, &fx->common);
  }
  if (!ok) {
    fx->num = klu_l_factor(fx->ap, fx->ai, fx->jx, fx->sym, &fx->common);
    ok = fx->num != NULL;
  }
  fx->cj_fact = ok ? cj : 0.0;
  return ok ? 0 : 1;
}

/* The weighted RMS norm of v. */
static double fixed_norm(const dm_fixed *fx, const double *v) {
  double s = 0.0;
  for (size_t i = 0; i < fx->n; i++) {
    double q = v[i] * fx->w[i];
    s += q * q;
  }
  return fx->n ? sqrt(s / (double)fx->n) : 0.0;
}

/* The Newton iteration from the predictor in y: 0 converged, 1 not (or a
 * residual failed recoverably), < 0 a fatal failure. */
static int fixed_newton(dm_fixed *fx, double t1, double cj, const double *c,
                        double *y, double *yp, long *bad) {
  double norm0 = 0.0, ss = fx->ss;
  for (long k = 0; k < fx->max_newton; k++) {
    for (size_t i = 0; i < fx->n; i++)
      yp[i] = cj * y[i] + c[i];
    int rc = dm_dae_residual(fx->net, t1, y, yp, fx->del, bad);
    fx->st.res_evals++;
    if (rc)
      return rc < 0 ? rc : 1;
    if (klu_l_solve(fx->sym, fx->num, (SuiteSparse_long)fx->n, 1, fx->del,
                    &fx->common) != 1)
      return 1;
    /* a factorization at another cj: IDA's scaling of the correction */
    double scale = 2.0 / (1.0 + cj / fx->cj_fact);
    for (size_t i = 0; i < fx->n; i++) {
      fx->del[i] *= scale;
      y[i] -= fx->del[i];
    }
    fx->st.newton_iters++;
    double norm = fixed_norm(fx, fx->del);
    if (k == 0)
      norm0 = norm;
    else {
      double rate = pow(norm / norm0, 1.0 / (double)k);
      if (rate > FIXED_RATE_MAX)
        return 1;
      ss = rate / (1.0 - rate);
    }
    if (ss * norm <= FIXED_EPS_NEWTON || norm == 0.0) {
      for (size_t i = 0; i < fx->n; i++)
        yp[i] = cj * y[i] + c[i];
      fx->ss = fmax(ss, 1e-3);
      return 0;
    }
  }
  return 1;
}

/* One BDF2 step of h, committed only if the Newton converged (with the
 * kept factorization, else with a fresh one): 0, 1 not converged, < 0 a
 * fatal failure. */
static int fixed_try(dm_fixed *fx, double h, double *y, double *yp, long *bad) {
  size_t n = fx->n;
  /* variable-step BDF2: y' = a0 y + a1 y_n + a2 y_n-1 with w = h / h_prev;
   * the first step after a reset takes y_-1 = y_n - h y'_n (w = 1) */
  double hp = fx->h_prev > 0 ? fx->h_prev : h, w = h / hp;
  double a0 = (1.0 + 2.0 * w) / ((1.0 + w) * h), a1 = -(1.0 + w) / h,
         a2 = w * w / ((1.0 + w) * h);
  /* the history part, and the error weights from the step's start */
  for (size_t i = 0; i < n; i++) {
    double ym = fx->h_prev > 0 ? fx->y_prev[i] : fx->y0[i] - h * fx->yp0[i];
    fx->c[i] = a1 * fx->y0[i] + a2 * ym;
    fx->w[i] = 1.0 / (fx->rtol * fabs(fx->y0[i]) + fx->atol[i]);
  }
  double t1 = fx->t + h;
  int rc = 1;
  for (int attempt = 0; attempt < 2 && rc > 0; attempt++) {
    int fresh = attempt > 0 || fx->cj_fact == 0.0 ||
                fabs(a0 / fx->cj_fact - 1.0) > FIXED_CJ_RATIO;
    if (!fresh && attempt == 0 && fx->h_prev == 0)
      fresh = 1;
    /* predictor: the line through the start along its derivative */
    for (size_t i = 0; i < n; i++) {
      y[i] = fx->y0[i] + h * fx->yp0[i];
      yp[i] = fx->yp0[i];
    }
    if (fresh && (rc = fixed_factor(fx, t1, y, yp, a0, bad)))
      return rc < 0 ? rc : 1;
    rc = fixed_newton(fx, t1, a0, fx->c, y, yp, bad);
    if (rc > 0 && fresh)
      break;
    if (rc > 0)
      fx->st.newton_retries++;
  }
  if (rc)
    return rc;
  memcpy(fx->y_prev, fx->y0, n * sizeof *y);
  memcpy(fx->y0, y, n * sizeof *y);
  memcpy(fx->yp0, yp, n * sizeof *yp);
  fx->h_prev = h;
  fx->t = t1;
  fx->st.steps++;
  return 0;
}

/* A step of h, or, where its Newton does not converge, two of h / 2 (and
 * so on, FIXED_MAX_HALVINGS deep): the output grid stays h's. */
static int fixed_advance(dm_fixed *fx, double h, double *y, double *yp,
                         long *bad, int depth) {
  int rc = fixed_try(fx, h, y, yp, bad);
  if (rc <= 0 || depth == FIXED_MAX_HALVINGS)
    return rc;
  fx->st.halvings++;
  if ((rc = fixed_advance(fx, 0.5 * h, y, yp, bad, depth + 1)))
    return rc;
  return fixed_advance(fx, 0.5 * h, y, yp, bad, depth + 1);
}

int dm_fixed_step(dm_fixed *fx, double h, double *y, double *yp, long *bad,
                  dm_error *err) {
  *bad = -1;
  double t = fx->t;
  int rc = fixed_advance(fx, h, y, yp, bad, 0);
  if (!rc)
    return DM_OK;
  char who[2 * DM_MODEL_MAX_NAME + 64] = "";
  if (*bad >= 0 && (size_t)*bad < fx->net->n_inst)
    snprintf(who, sizeof who, "; component '%s' (%s) failed",
             fx->net->inst[*bad].pub.name, fx->net->inst[*bad].pub.type->name);
  return dm_error_set(err, DM_ESOLVER,
                      "%s: fixed step h = %.3g s from t = %.9g s: the "
                      "Newton iteration did not converge at t = %.9g s in "
                      "%ld iterations with a fresh Jacobian, with the step "
                      "halved %d times%s (a smaller h, or a larger "
                      "solver.max_newton)",
                      fx->net->model->file, h, t, fx->t, fx->max_newton,
                      FIXED_MAX_HALVINGS, who);
}

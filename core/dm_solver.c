#include "dm_solver.h"

#include <float.h>
#include <ida/ida.h>
#include <nvector/nvector_serial.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunlinsol/sunlinsol_klu.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunmatrix/sunmatrix_sparse.h>
#include <time.h>

#include "dm_dae.h"
#include "dm_fixed.h"
#include "dm_nvector.h"

typedef struct solver_ctx {
  dm_netlist *net;
  const dm_solver_opts *o;
  dm_solver_opts own; /* sessions: o points here */
  SUNContext sun;
  void *ida;
  N_Vector y, yp, atol, id;
  SUNMatrix A;
  SUNLinearSolver LS;
  double *jac_data; /* CSC values; the dense solver copies from here */
  long bad;         /* instance whose callback failed last */
  int bad_rc;
  double bad_t;            /* when it failed */
  char ida_msg[512];       /* IDA's own last error message */
  dm_solver_profile *prof; /* NULL unless profiling is on */
  N_Vector ewt, ele;       /* profiling: per-step blame */
  long last_nst;
  struct timespec wall0; /* when the run started (max_wall_time) */
  int timed_out;         /* the residual or Jacobian saw the limit passed */
  int interrupted;       /* ... or the stop request: its signal */
  /* method fixed: the stepper (IDA then only finds consistent points),
   * and the root functions at the last step (events by sign change) */
  dm_fixed *fx;
  double *g_prev, *g_new;
  int *found;
} solver_ctx;

static const volatile sig_atomic_t *solver_stop;

void dm_solver_set_interrupt(const volatile sig_atomic_t *flag) {
  solver_stop = flag;
}

static double solver_wall_elapsed(const solver_ctx *cx) {
  struct timespec now;
  clock_gettime(CLOCK_MONOTONIC, &now);
  return (double)(now.tv_sec - cx->wall0.tv_sec) +
         1e-9 * (double)(now.tv_nsec - cx->wall0.tv_nsec);
}

/* The wall-clock bound is checked where IDA spends its time (every residual
 * and Jacobian call): a step that crawls or a Newton iteration that never
 * converges still calls them. Once passed, the callbacks fail fatally so
 * that IDA returns at once, and the run reports the limit, not the flag. */
static int solver_out_of_time(solver_ctx *cx) {
  if (cx->timed_out)
    return 1;
  if (solver_stop && *solver_stop) {
    cx->interrupted = (int)*solver_stop;
    return cx->timed_out = 1;
  }
  if (cx->o->max_wall_time > 0 &&
      solver_wall_elapsed(cx) > cx->o->max_wall_time)
    cx->timed_out = 1;
  return cx->timed_out;
}

const char *dm_solver_flag_words(int flag) {
  switch (flag) {
  case IDA_TOO_MUCH_WORK:
    return "too many internal steps before the next output time "
           "(IDA_TOO_MUCH_WORK)";
  case IDA_TOO_MUCH_ACC:
    return "the requested accuracy cannot be reached (IDA_TOO_MUCH_ACC)";
  case IDA_ERR_FAIL:
    return "the error test failed repeatedly (IDA_ERR_FAIL)";
  case IDA_CONV_FAIL:
    return "the Newton iteration failed to converge repeatedly "
           "(IDA_CONV_FAIL)";
  case IDA_LINIT_FAIL:
    return "the linear solver could not be initialized (IDA_LINIT_FAIL)";
  case IDA_LSETUP_FAIL:
    return "the Jacobian could not be formed or factored: singular or not "
           "finite (IDA_LSETUP_FAIL)";
  case IDA_LSOLVE_FAIL:
    return "the linear solve failed (IDA_LSOLVE_FAIL)";
  case IDA_RES_FAIL:
    return "a residual function failed unrecoverably (IDA_RES_FAIL)";
  case IDA_REP_RES_ERR:
    return "a residual function kept failing recoverably (IDA_REP_RES_ERR)";
  case IDA_RTFUNC_FAIL:
    return "a root function failed (IDA_RTFUNC_FAIL)";
  case IDA_CONSTR_FAIL:
    return "the inequality constraints could not be met (IDA_CONSTR_FAIL)";
  case IDA_FIRST_RES_FAIL:
    return "the residual failed at the first call (IDA_FIRST_RES_FAIL)";
  case IDA_LINESEARCH_FAIL:
    return "the line search of the initial-condition solver failed "
           "(IDA_LINESEARCH_FAIL)";
  case IDA_NO_RECOVERY:
    return "a recoverable residual error could not be recovered from "
           "(IDA_NO_RECOVERY)";
  case IDA_NLS_FAIL:
    return "the nonlinear solver failed (IDA_NLS_FAIL)";
  case IDA_ILL_INPUT:
    return "an input to IDA was illegal (IDA_ILL_INPUT)";
  case IDA_BAD_EWT:
    return "an error weight became non-positive (IDA_BAD_EWT)";
  case IDA_MEM_FAIL:
    return "out of memory (IDA_MEM_FAIL)";
  default:
    return "IDA reported an error";
  }
}

static int solver_res(realtype t, N_Vector y, N_Vector yp, N_Vector r,
                      void *user) {
  solver_ctx *cx = user;
  if (solver_out_of_time(cx))
    return -1;
  long bad;
  int rc = dm_dae_residual(cx->net, t, N_VGetArrayPointer(y),
                           N_VGetArrayPointer(yp), N_VGetArrayPointer(r), &bad);
  if (rc) {
    cx->bad = bad;
    cx->bad_rc = rc;
    cx->bad_t = t;
  }
  return rc;
}

static int solver_jac(realtype t, realtype cj, N_Vector y, N_Vector yp,
                      N_Vector r, SUNMatrix J, void *user, N_Vector t1,
                      N_Vector t2, N_Vector t3) {
  (void)r;
  (void)t1;
  (void)t2;
  (void)t3;
  solver_ctx *cx = user;
  if (solver_out_of_time(cx))
    return -1;
  dm_netlist *net = cx->net;
  int klu = cx->o->linsol == DM_LINSOL_KLU;
  /* KLU: values go straight into the matrix; dense: through jac_data. */
  double *data = klu ? SUNSparseMatrix_Data(J) : cx->jac_data;
  long bad;
  int rc = dm_dae_jacobian(net, t, N_VGetArrayPointer(y),
                           N_VGetArrayPointer(yp), cj, data, &bad);
  if (rc) {
    cx->bad = bad;
    cx->bad_rc = rc;
    cx->bad_t = t;
    return rc;
  }
  if (klu) {
    sunindextype *cp = SUNSparseMatrix_IndexPointers(J);
    sunindextype *ri = SUNSparseMatrix_IndexValues(J);
    for (size_t c = 0; c <= net->n; c++)
      cp[c] = (sunindextype)net->colptr[c];
    for (size_t e = 0; e < net->nnz; e++)
      ri[e] = (sunindextype)net->rowval[e];
    return 0;
  }
  SUNMatZero(J);
  for (size_t c = 0; c < net->n; c++) {
    realtype *col = SUNDenseMatrix_Column(J, (sunindextype)c);
    for (int64_t e = net->colptr[c]; e < net->colptr[c + 1]; e++)
      col[net->rowval[e]] = cx->jac_data[e];
  }
  return 0;
}

static int solver_roots(realtype t, N_Vector y, N_Vector yp, realtype *g,
                        void *user) {
  solver_ctx *cx = user;
  return dm_dae_roots(cx->net, t, N_VGetArrayPointer(y), N_VGetArrayPointer(yp),
                      g);
}

/* Profiling (dm_solver_set_profiling): timed wrappers installed in place
 * of the plain callbacks only when it is on. The linear solver's setup and
 * solve are wrapped in its ops table; they get no user pointer, so the
 * run's accumulators and the wrapped functions are per thread (a run lives
 * on one thread; sweeps run one per thread). */
static int solver_profiling;
static _Thread_local struct {
  dm_solver_profile *p;
  int (*setup)(SUNLinearSolver, SUNMatrix);
  int (*solve)(SUNLinearSolver, SUNMatrix, N_Vector, N_Vector, realtype);
} solver_tls;

void dm_solver_set_profiling(int on) { solver_profiling = on != 0; }

void dm_solver_profile_free(dm_solver_profile *p) {
  free(p->blame);
  p->blame = NULL;
  p->n_blame = 0;
}

static double solver_now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int solver_res_prof(realtype t, N_Vector y, N_Vector yp, N_Vector r,
                           void *user) {
  solver_ctx *cx = user;
  double t0 = solver_now();
  int rc = solver_res(t, y, yp, r, user);
  cx->prof->res += solver_now() - t0;
  cx->prof->n_res++;
  return rc;
}

static int solver_jac_prof(realtype t, realtype cj, N_Vector y, N_Vector yp,
                           N_Vector r, SUNMatrix J, void *user, N_Vector t1,
                           N_Vector t2, N_Vector t3) {
  solver_ctx *cx = user;
  double t0 = solver_now();
  int rc = solver_jac(t, cj, y, yp, r, J, user, t1, t2, t3);
  cx->prof->jac += solver_now() - t0;
  cx->prof->n_jac++;
  return rc;
}

static int solver_lsetup_prof(SUNLinearSolver S, SUNMatrix A) {
  double t0 = solver_now();
  int rc = solver_tls.setup(S, A);
  solver_tls.p->lsetup += solver_now() - t0;
  solver_tls.p->n_lsetup++;
  return rc;
}

static int solver_lsolve_prof(SUNLinearSolver S, SUNMatrix A, N_Vector x,
                              N_Vector b, realtype tol) {
  double t0 = solver_now();
  int rc = solver_tls.solve(S, A, x, b, tol);
  solver_tls.p->lsolve += solver_now() - t0;
  solver_tls.p->n_lsolve++;
  return rc;
}

/* Profiling: one more root function, constant (never a root), so that IDA
 * calls back once after every accepted step, where the step is blamed on
 * the unknown with the largest weighted local error estimate. Root
 * checks do not change IDA's steps or outputs. */
static int solver_roots_prof(realtype t, N_Vector y, N_Vector yp, realtype *g,
                             void *user) {
  solver_ctx *cx = user;
  dm_solver_profile *p = cx->prof;
  long nst;
  if (IDAGetNumSteps(cx->ida, &nst) == IDA_SUCCESS) {
    if (nst < cx->last_nst)
      cx->last_nst = 0; /* IDA was re-initialized after an event */
    if (nst > cx->last_nst && p->blame &&
        IDAGetErrWeights(cx->ida, cx->ewt) == IDA_SUCCESS &&
        IDAGetEstLocalErrors(cx->ida, cx->ele) == IDA_SUCCESS) {
      const double *w = N_VGetArrayPointer(cx->ewt);
      const double *e = N_VGetArrayPointer(cx->ele);
      size_t worst = 0;
      double wmax = -1.0;
      for (size_t i = 0; i < p->n_blame; i++)
        if (fabs(e[i] * w[i]) > wmax) {
          wmax = fabs(e[i] * w[i]);
          worst = i;
        }
      p->blame[worst]++;
    }
    cx->last_nst = nst;
  }
  g[cx->net->n_roots] = 1.0;
  return cx->net->n_roots ? solver_roots(t, y, yp, g, user) : 0;
}

/* Keeps IDA's last error (never warnings) for the failure report; the
 * library itself prints nothing. */
static void solver_errh(int code, const char *module, const char *fn, char *msg,
                        void *user) {
  solver_ctx *cx = user;
  if (code < 0)
    snprintf(cx->ida_msg, sizeof cx->ida_msg, "%s/%s: %s", module, fn, msg);
}

static void solver_free(solver_ctx *cx) {
  if (cx->ida)
    IDAFree(&cx->ida);
  if (cx->LS)
    SUNLinSolFree(cx->LS);
  if (cx->A)
    SUNMatDestroy(cx->A);
  if (cx->y)
    N_VDestroy(cx->y);
  if (cx->yp)
    N_VDestroy(cx->yp);
  if (cx->atol)
    N_VDestroy(cx->atol);
  if (cx->id)
    N_VDestroy(cx->id);
  if (cx->ewt)
    N_VDestroy(cx->ewt);
  if (cx->ele)
    N_VDestroy(cx->ele);
  free(cx->jac_data);
  dm_fixed_free(cx->fx);
  free(cx->g_prev);
  free(cx->g_new);
  free(cx->found);
  if (cx->sun)
    SUNContext_Free(&cx->sun);
}

/* Names where IDA struggled: the unknown with the largest weighted local
 * error estimate, or, where none is available (initialization), the
 * instance whose callback failed. */
static int solver_callback_flag(int flag) {
  return flag == IDA_RES_FAIL || flag == IDA_REP_RES_ERR ||
         flag == IDA_FIRST_RES_FAIL || flag == IDA_NO_RECOVERY ||
         flag == IDA_LSETUP_FAIL || flag == IDA_RTFUNC_FAIL ||
         flag == IDA_CONV_FAIL || flag == IDA_ERR_FAIL;
}

static void solver_blame(solver_ctx *cx, int flag, int at_ic, double t,
                         char *buf, size_t len) {
  dm_netlist *net = cx->net;
  buf[0] = '\0';
  /* A component's failed callback explains a failure for the flags that
   * come from one, or when it failed at the very time IDA gave up (steps
   * shrinking on repeated recoverable errors); an error recovered from
   * earlier explains nothing. */
  realtype h = 0;
  if (cx->ida)
    IDAGetCurrentStep(cx->ida, &h);
  int recent = fabs(cx->bad_t - t) <= 1e-9 * fmax(1.0, fabs(t)) + fabs(h);
  if (cx->bad >= 0 && (solver_callback_flag(flag) || recent)) {
    const dm_inst *in = &net->inst[cx->bad];
    snprintf(buf, len, "; component '%s' (%s) returned %s", in->pub.name,
             in->pub.type->name,
             cx->bad_rc < 0 ? "a fatal error"
                            : "a recoverable error / non-finite value");
    return;
  }
  if (at_ic)
    return; /* no step taken: no error estimates to read */
  N_Vector ewt = N_VClone(cx->y), ele = N_VClone(cx->y);
  if (!ewt || !ele)
    goto out;
  N_VConst(0.0, ele);
  if (IDAGetErrWeights(cx->ida, ewt) != IDA_SUCCESS ||
      IDAGetEstLocalErrors(cx->ida, ele) != IDA_SUCCESS)
    goto out;
  double *w = N_VGetArrayPointer(ewt), *e = N_VGetArrayPointer(ele);
  size_t worst = 0;
  double wmax = -1;
  for (size_t i = 0; i < net->n; i++) {
    double v = fabs(e[i] * w[i]);
    if (isfinite(v) && v > wmax) {
      wmax = v;
      worst = i;
    }
  }
  if (wmax > 0) {
    char name[256];
    dm_netlist_unknown_name(net, worst, name, sizeof name);
    long ci = dm_netlist_unknown_instance(net, worst);
    if (ci >= 0)
      snprintf(buf, len,
               "; largest weighted error in the %s, at component '%s' (%s)",
               name, net->inst[ci].pub.name, net->inst[ci].pub.type->name);
    else
      snprintf(buf, len, "; largest weighted error in the %s", name);
  }
out:
  if (ewt)
    N_VDestroy(ewt);
  if (ele)
    N_VDestroy(ele);
}

/* When IDA was stopped inside a step (the wall-clock limit), its error
 * estimates are those of the unfinished step, often zero. Names instead the
 * unknown that moved most over the last step, relative to its tolerance
 * (|h y'| times IDA's error weight): what keeps the steps small. */
static void solver_blame_rate(solver_ctx *cx, char *buf, size_t len) {
  dm_netlist *net = cx->net;
  realtype h = 0;
  N_Vector ewt = N_VClone(cx->y);
  if (ewt && IDAGetLastStep(cx->ida, &h) == IDA_SUCCESS &&
      IDAGetErrWeights(cx->ida, ewt) == IDA_SUCCESS) {
    const double *w = N_VGetArrayPointer(ewt), *yp = N_VGetArrayPointer(cx->yp);
    size_t worst = 0;
    double vmax = -1;
    for (size_t i = 0; i < net->n; i++) {
      double v = fabs(h * yp[i] * w[i]);
      if (isfinite(v) && v > vmax) {
        vmax = v;
        worst = i;
      }
    }
    if (vmax > 0) {
      char name[256];
      dm_netlist_unknown_name(net, worst, name, sizeof name);
      long ci = dm_netlist_unknown_instance(net, worst);
      int l = snprintf(buf, len,
                       "; last step %.3g s, the fastest-moving unknown "
                       "(relative to its tolerance) is the %s",
                       h, name);
      if (ci >= 0 && l > 0 && (size_t)l < len)
        snprintf(buf + l, len - (size_t)l, ", at component '%s' (%s)",
                 net->inst[ci].pub.name, net->inst[ci].pub.type->name);
    }
  }
  if (ewt)
    N_VDestroy(ewt);
}

static int solver_fail(solver_ctx *cx, int flag, const char *stage, double t,
                       dm_error *err) {
  char blame[512];
  if (cx->interrupted)
    return dm_error_set(err, DM_EINTR,
                        "%s: %s interrupted at t = %.9g s of t_end = %.9g s "
                        "(signal %d)",
                        cx->net->model->file, stage, t, cx->o->t_end,
                        cx->interrupted);
  if (cx->timed_out) {
    /* Not a component's failure: blame the unknown IDA struggled with. */
    cx->bad = -1;
    int at_ic = strstr(stage, "initial") != NULL;
    solver_blame(cx, IDA_TOO_MUCH_WORK, at_ic, t, blame, sizeof blame);
    if (!blame[0] && !at_ic)
      solver_blame_rate(cx, blame, sizeof blame);
    return dm_error_set(err, DM_ESOLVER,
                        "%s: %s stopped at t = %.9g s of t_end = %.9g s: "
                        "wall-clock limit solver.max_wall_time = %g s "
                        "reached after %.3g s%s",
                        cx->net->model->file, stage, t, cx->o->t_end,
                        cx->o->max_wall_time, solver_wall_elapsed(cx), blame);
  }
  solver_blame(cx, flag, strstr(stage, "initial") != NULL, t, blame,
               sizeof blame);
  char hint[640] = "";
  if (strstr(stage, "initial"))
    dm_netlist_ic_hint(cx->net, hint, sizeof hint);
  return dm_error_set(
      err, DM_ESOLVER, "%s: %s failed at t = %.9g s: %s%s%s%s%s",
      cx->net->model->file, stage, t, dm_solver_flag_words(flag), blame, hint,
      cx->ida_msg[0] ? "\n  IDA said: " : "", cx->ida_msg);
}

static int solver_open(solver_ctx *cx, dm_netlist *net, const dm_solver_opts *o,
                       dm_solver_profile *prof, dm_error *err) {
  memset(cx, 0, sizeof *cx);
  cx->prof = prof;
  cx->net = net;
  cx->o = o;
  cx->bad = -1;
  clock_gettime(CLOCK_MONOTONIC, &cx->wall0);
  sunindextype n = (sunindextype)net->n;
  if (SUNContext_Create(NULL, &cx->sun))
    return dm_error_set(err, DM_ENOMEM, "cannot create a SUNDIALS context");
  cx->y = N_VNew_Serial(n, cx->sun);
  cx->yp = N_VNew_Serial(n, cx->sun);
  cx->atol = N_VNew_Serial(n, cx->sun);
  cx->id = N_VNew_Serial(n, cx->sun);
  cx->jac_data = calloc(net->nnz ? net->nnz : 1, sizeof *cx->jac_data);
  if (!cx->y || !cx->yp || !cx->atol || !cx->id || !cx->jac_data)
    return dm_error_set(err, DM_ENOMEM, "out of memory");
  /* IDA's vectors are clones of y and yp: they inherit the optimized
   * operations (same results, see dm_nvector.h). */
  dm_nvector_fast_ops(cx->y);
  dm_nvector_fast_ops(cx->yp);
  double *at = N_VGetArrayPointer(cx->atol), *id = N_VGetArrayPointer(cx->id);
  for (size_t i = 0; i < net->n; i++) {
    at[i] = o->atol * net->nominal[i];
    id[i] = net->id[i];
  }
  int rc = dm_dae_init(net, o->t0, N_VGetArrayPointer(cx->y),
                       N_VGetArrayPointer(cx->yp), err);
  if (rc)
    return rc;
  cx->ida = IDACreate(cx->sun);
  if (!cx->ida)
    return dm_error_set(err, DM_ENOMEM, "cannot create IDA");
  IDASetErrHandlerFn(cx->ida, solver_errh, cx);
  int f = IDAInit(cx->ida, cx->prof ? solver_res_prof : solver_res, o->t0,
                  cx->y, cx->yp);
  if (f == IDA_SUCCESS)
    f = IDASVtolerances(cx->ida, o->rtol, cx->atol);
  if (f == IDA_SUCCESS)
    f = IDASetUserData(cx->ida, cx);
  if (f == IDA_SUCCESS)
    f = IDASetId(cx->ida, cx->id);
  if (f == IDA_SUCCESS && o->max_step > 0)
    f = IDASetMaxStep(cx->ida, o->max_step);
  if (f == IDA_SUCCESS)
    f = IDASetMaxNumSteps(cx->ida, o->max_steps);
  if (f == IDA_SUCCESS)
    f = IDASetStopTime(cx->ida, o->t_end);
  if (f != IDA_SUCCESS)
    return solver_fail(cx, f, "solver setup", o->t0, err);
  if (o->linsol == DM_LINSOL_KLU) {
    cx->A = SUNSparseMatrix(n, n, (sunindextype)(net->nnz ? net->nnz : 1),
                            CSC_MAT, cx->sun);
    if (cx->A)
      cx->LS = SUNLinSol_KLU(cx->y, cx->A, cx->sun);
  } else {
    cx->A = SUNDenseMatrix(n, n, cx->sun);
    if (cx->A)
      cx->LS = SUNLinSol_Dense(cx->y, cx->A, cx->sun);
  }
  if (cx->LS && cx->prof) {
    solver_tls.p = cx->prof;
    solver_tls.setup = cx->LS->ops->setup;
    solver_tls.solve = cx->LS->ops->solve;
    cx->LS->ops->setup = solver_lsetup_prof;
    cx->LS->ops->solve = solver_lsolve_prof;
  }
  if (!cx->A || !cx->LS)
    return dm_error_set(err, DM_ENOMEM,
                        "cannot allocate the %s linear solver for %zu "
                        "unknowns",
                        o->linsol == DM_LINSOL_KLU ? "KLU" : "dense", net->n);
  f = IDASetLinearSolver(cx->ida, cx->LS, cx->A);
  if (f == IDA_SUCCESS)
    f = IDASetJacFn(cx->ida, cx->prof ? solver_jac_prof : solver_jac);
  if (f == IDA_SUCCESS && cx->prof) {
    cx->ewt = N_VClone(cx->y);
    cx->ele = N_VClone(cx->y);
    if (!cx->ewt || !cx->ele)
      return dm_error_set(err, DM_ENOMEM, "out of memory");
    f = IDARootInit(cx->ida, (int)net->n_roots + 1, solver_roots_prof);
  } else if (f == IDA_SUCCESS && net->n_roots > 0)
    f = IDARootInit(cx->ida, (int)net->n_roots, solver_roots);
  if (f != IDA_SUCCESS)
    return solver_fail(cx, f, "solver setup", o->t0, err);
  if (o->method == DM_METHOD_FIXED) {
    size_t nr = net->n_roots ? net->n_roots : 1;
    cx->g_prev = malloc(nr * sizeof *cx->g_prev);
    cx->g_new = malloc(nr * sizeof *cx->g_new);
    cx->found = calloc(nr + 1, sizeof *cx->found);
    if (!cx->g_prev || !cx->g_new || !cx->found)
      return dm_error_set(err, DM_ENOMEM, "out of memory");
    return dm_fixed_new(net, o, &cx->fx, err);
  }
  return DM_OK;
}

/* Method fixed: the root functions at the stepper's point into g. */
static int solver_fixed_roots(solver_ctx *cx, double t, double *g,
                              dm_error *err) {
  if (!cx->net->n_roots)
    return DM_OK;
  if (dm_dae_roots(cx->net, t, N_VGetArrayPointer(cx->y),
                   N_VGetArrayPointer(cx->yp), g))
    return dm_error_set(err, DM_ESOLVER,
                        "%s: a root function failed at t = %.9g s",
                        cx->net->model->file, t);
  return DM_OK;
}

static int solver_calc_ic(solver_ctx *cx, double t, dm_error *err) {
  double tout1 = t + fmin(cx->o->dt_out, cx->o->t_end - t);
  if (!(tout1 > t))
    tout1 = t + 1e-6;
  cx->bad = -1;
  cx->ida_msg[0] = '\0';
  int f = IDACalcIC(cx->ida, IDA_YA_YDP_INIT, tout1);
  if (f != IDA_SUCCESS)
    return solver_fail(cx, f, "consistent initialization (IDACalcIC)", t, err);
  f = IDAGetConsistentIC(cx->ida, cx->y, cx->yp);
  if (f != IDA_SUCCESS)
    return solver_fail(cx, f, "initialization", t, err);
  if (cx->fx) {
    dm_fixed_reset(cx->fx, t, N_VGetArrayPointer(cx->y),
                   N_VGetArrayPointer(cx->yp));
    return solver_fixed_roots(cx, t, cx->g_prev, err);
  }
  return DM_OK;
}

int dm_solver_initial(dm_netlist *net, const dm_solver_opts *o, double *y,
                      double *yp, dm_error *err) {
  solver_ctx cx;
  int rc = solver_open(&cx, net, o, NULL, err);
  if (!rc)
    rc = solver_calc_ic(&cx, o->t0, err);
  if (!rc) {
    memcpy(y, N_VGetArrayPointer(cx.y), net->n * sizeof *y);
    memcpy(yp, N_VGetArrayPointer(cx.yp), net->n * sizeof *yp);
  }
  solver_free(&cx);
  return rc;
}

/* Lets components react to roots; re-initializes when a discrete state
 * changed. */
static void solver_stats(solver_ctx *cx, dm_solver_stats *st);

/* Lets components react to roots; re-initializes when a discrete state
 * changed (after banking IDA's counters, which IDAReInit resets). */
static int solver_events_found(solver_ctx *cx, double t, const int *found,
                               dm_solver_stats *st, dm_error *err) {
  dm_netlist *net = cx->net;
  int changed = 0, rc = DM_OK;
  const double *y = N_VGetArrayPointer(cx->y);
  const double *yp = N_VGetArrayPointer(cx->yp);
  dm_netlist_update_rates(net, t);
  for (size_t i = 0; i < net->n_inst && !rc; i++) {
    dm_inst *in = &net->inst[i];
    const dm_component_type *ty = in->pub.type;
    if (ty->n_roots <= 0 || !ty->event)
      continue;
    int any = 0;
    for (int k = 0; k < ty->n_roots; k++)
      any |= found[in->root0 + (size_t)k] != 0;
    if (!any)
      continue;
    st->events++;
    dm_netlist_gather(net, in, y, yp);
    dm_eval ev = {.t = t, .y = in->ly, .yp = in->lyp};
    dm_error_clear(err);
    int r = ty->event(&in->pub, &ev, found + in->root0, err);
    if (r < 0) {
      if (!err || !err->msg[0])
        dm_error_set(err, DM_ESOLVER, "returned %d", r);
      if (err)
        err->code = DM_ESOLVER;
      rc = dm_error_prefix(err,
                           "%s: event of component '%s' (%s) at t = "
                           "%.9g s failed: ",
                           net->model->file, in->pub.name, ty->name, t);
      rc = DM_ESOLVER;
    }
    changed |= r > 0;
  }
  if (rc)
    return rc;
  if (changed) {
    solver_stats(cx, st);
    int f = IDAReInit(cx->ida, t, cx->y, cx->yp);
    if (f != IDA_SUCCESS)
      return solver_fail(cx, f, "re-initialization after an event", t, err);
    return solver_calc_ic(cx, t, err);
  }
  return DM_OK;
}

static int solver_events(solver_ctx *cx, double t, dm_solver_stats *st,
                         dm_error *err) {
  int *found = calloc(cx->net->n_roots + 1, sizeof *found); /* + profiling */
  if (!found)
    return dm_error_set(err, DM_ENOMEM, "out of memory");
  IDAGetRootInfo(cx->ida, found);
  int rc = solver_events_found(cx, t, found, st, err);
  free(found);
  return rc;
}

/* Method fixed: steps of at most h to tout (equal ones: (tout - t) / m),
 * the events at the end of the step where a root function changed
 * sign. */
static int solver_fixed_to(solver_ctx *cx, double tout, dm_solver_stats *st,
                           dm_error *err) {
  dm_netlist *net = cx->net;
  double t0 = dm_fixed_time(cx->fx), span = tout - t0;
  if (!(span > 0))
    return DM_OK;
  double mm = ceil(span / cx->o->h - 1e-9);
  long m = mm < 1 ? 1 : (long)mm;
  double *y = N_VGetArrayPointer(cx->y), *yp = N_VGetArrayPointer(cx->yp);
  for (long k = 1; k <= m; k++) {
    double t = dm_fixed_time(cx->fx);
    st->t_reached = t;
    if (solver_out_of_time(cx))
      return solver_fail(cx, IDA_TOO_MUCH_WORK, "integration", t, err);
    double tk = k == m ? tout : t0 + span * (double)k / (double)m;
    long bad;
    int rc = dm_fixed_step(cx->fx, tk - t, y, yp, &bad, err);
    if (rc)
      return rc;
    if (!net->n_roots)
      continue;
    if ((rc = solver_fixed_roots(cx, tk, cx->g_new, err)))
      return rc;
    int any = 0;
    for (size_t r = 0; r < net->n_roots; r++) {
      double a = cx->g_prev[r], b = cx->g_new[r];
      cx->found[r] = a < 0 && b >= 0 ? 1 : a > 0 && b <= 0 ? -1 : 0;
      any |= cx->found[r];
    }
    memcpy(cx->g_prev, cx->g_new, net->n_roots * sizeof *cx->g_new);
    /* an event that changes a state re-initializes (g_prev anew) */
    if (any && (rc = solver_events_found(cx, tk, cx->found, st, err)))
      return rc;
  }
  st->t_reached = tout;
  return DM_OK;
}

/* Adds the fixed stepper's counters to st (once, at the end). */
static void solver_fixed_stats(const solver_ctx *cx, dm_solver_stats *st) {
  dm_fixed_stats f;
  dm_fixed_stats_get(cx->fx, &f);
  st->steps += f.steps;
  st->res_evals += f.res_evals;
  st->jac_evals += f.jac_evals;
  st->nonlin_iters += f.newton_iters;
  st->nonlin_fails += f.newton_retries;
}

/* Adds IDA's counters since the last (re-)initialization to st. */
static void solver_stats(solver_ctx *cx, dm_solver_stats *st) {
  long v;
  if (IDAGetNumSteps(cx->ida, &v) == IDA_SUCCESS)
    st->steps += v;
  if (IDAGetNumResEvals(cx->ida, &v) == IDA_SUCCESS)
    st->res_evals += v;
  if (IDAGetNumJacEvals(cx->ida, &v) == IDA_SUCCESS)
    st->jac_evals += v;
  if (IDAGetNumNonlinSolvIters(cx->ida, &v) == IDA_SUCCESS)
    st->nonlin_iters += v;
  if (IDAGetNumNonlinSolvConvFails(cx->ida, &v) == IDA_SUCCESS)
    st->nonlin_fails += v;
  if (IDAGetNumErrTestFails(cx->ida, &v) == IDA_SUCCESS)
    st->err_fails += v;
}

/* Integrates to tout, letting components react to the roots on the way;
 * y and yp then hold the solution at tout. */
static int solver_to(solver_ctx *cx, double tout, dm_solver_stats *st,
                     dm_error *err) {
  if (cx->fx)
    return solver_fixed_to(cx, tout, st, err);
  dm_netlist *net = cx->net;
  /* A root this close to tout reaches it: IDA cannot step further. */
  double tol = 10.0 * DBL_EPSILON * fmax(1.0, fabs(tout));
  realtype tret = st->t_reached, last_root = NAN;
  int f, repeats = 0, rc = DM_OK;
  for (;;) {
    cx->bad = -1;
    cx->ida_msg[0] = '\0';
    f = IDASolve(cx->ida, tout, &tret, cx->y, cx->yp, IDA_NORMAL);
    st->t_reached = tret;
    if (f != IDA_ROOT_RETURN)
      break;
    if ((rc = solver_events(cx, tret, st, err)))
      return rc;
    if (tret >= tout - tol) {
      f = IDA_SUCCESS;
      break;
    }
    /* A root function that keeps firing without time moving on. */
    repeats = tret == last_root ? repeats + 1 : 0;
    last_root = tret;
    if (repeats > 20)
      return dm_error_set(err, DM_ESOLVER,
                          "%s: integration stuck at t = %.9g s: root "
                          "functions keep firing without time advancing "
                          "(an event that does not change its state?)",
                          net->model->file, tret);
  }
  if (f < 0) {
    realtype tcur = tret;
    IDAGetCurrentTime(cx->ida, &tcur);
    st->t_reached = tret;
    return solver_fail(cx, f, "integration", tcur, err);
  }
  st->t_reached = tout;
  return DM_OK;
}

int dm_solver_run(dm_netlist *net, const dm_solver_opts *o, dm_sample_fn fn,
                  void *user, dm_solver_stats *st, dm_error *err) {
  memset(st, 0, sizeof *st);
  st->t_reached = o->t0;
  dm_solver_profile *prof = solver_profiling ? &st->prof : NULL;
  double wall0 = prof ? solver_now() : 0.0;
  if (prof) {
    prof->blame = calloc(net->n ? net->n : 1, sizeof *prof->blame);
    prof->n_blame = prof->blame ? net->n : 0;
  }
  solver_ctx cx;
  int rc = solver_open(&cx, net, o, prof, err);
  if (!rc)
    rc = solver_calc_ic(&cx, o->t0, err);
  if (!rc) {
    rc = fn(user, o->t0, N_VGetArrayPointer(cx.y), N_VGetArrayPointer(cx.yp),
            err);
    st->n_samples += rc == 0;
  }
  /* Output times are t0 + k dt (not accumulated), the last one exactly
   * t_end; the count allows for the rounding of (t_end - t0) / dt. */
  double r = (o->t_end - o->t0) / o->dt_out;
  size_t n_out = (size_t)ceil(r - 1e-9 * fmax(1.0, r));
  for (size_t k = 1; !rc && k <= n_out; k++) {
    double tout = k == n_out ? o->t_end : o->t0 + (double)k * o->dt_out;
    if (tout > o->t_end)
      tout = o->t_end;
    if ((rc = solver_to(&cx, tout, st, err)))
      break;
    double ts = prof ? solver_now() : 0.0;
    rc = fn(user, tout, N_VGetArrayPointer(cx.y), N_VGetArrayPointer(cx.yp),
            err);
    if (prof) {
      prof->sample += solver_now() - ts;
      prof->n_sample++;
    }
    st->n_samples += rc == 0;
    if (!rc && k < n_out && solver_out_of_time(&cx))
      rc = solver_fail(&cx, IDA_TOO_MUCH_WORK, "integration", tout, err);
  }
  if (cx.ida)
    solver_stats(&cx, st);
  if (cx.fx)
    solver_fixed_stats(&cx, st);
  solver_free(&cx);
  if (prof)
    prof->wall = solver_now() - wall0;
  return rc;
}

struct dm_solver_session {
  solver_ctx cx;
  dm_solver_stats st;
};

int dm_solver_begin(dm_netlist *net, const dm_solver_opts *o, const double *y0,
                    const double *yp0, dm_solver_session **out, dm_error *err) {
  *out = NULL;
  dm_solver_session *s = calloc(1, sizeof *s);
  if (!s)
    return dm_error_set(err, DM_ENOMEM, "out of memory");
  /* the session outlives the caller's options: it keeps its own */
  dm_solver_opts own = *o;
  int rc = solver_open(&s->cx, net, &own, NULL, err);
  s->cx.own = own;
  s->cx.o = &s->cx.own;
  s->st.t_reached = o->t0;
  if (!rc && y0 && yp0) {
    memcpy(N_VGetArrayPointer(s->cx.y), y0, net->n * sizeof *y0);
    memcpy(N_VGetArrayPointer(s->cx.yp), yp0, net->n * sizeof *yp0);
    int f = IDAReInit(s->cx.ida, o->t0, s->cx.y, s->cx.yp);
    if (f != IDA_SUCCESS)
      rc = solver_fail(&s->cx, f, "initialization", o->t0, err);
  }
  if (!rc)
    rc = solver_calc_ic(&s->cx, o->t0, err);
  if (rc) {
    solver_free(&s->cx);
    free(s);
    return rc;
  }
  *out = s;
  return DM_OK;
}

int dm_solver_advance(dm_solver_session *s, double t, dm_error *err) {
  solver_ctx *cx = &s->cx;
  if (!(t > s->st.t_reached))
    return dm_error_set(err, DM_EINPUT,
                        "%s: cannot step to t = %.17g s: the simulation is "
                        "at t = %.17g s",
                        cx->net->model->file, t, s->st.t_reached);
  /* the wall-clock limit is per step here; IDA stops exactly at t, since
   * an input may be valid only up to there */
  clock_gettime(CLOCK_MONOTONIC, &cx->wall0);
  cx->timed_out = 0;
  int f = IDASetStopTime(cx->ida, t);
  if (f != IDA_SUCCESS)
    return solver_fail(cx, f, "integration", s->st.t_reached, err);
  return solver_to(cx, t, &s->st, err);
}

int dm_solver_restart(dm_solver_session *s, dm_error *err) {
  solver_ctx *cx = &s->cx;
  /* fixed steps carry their history over an input's new line (real
   * time: no consistent initialization per communication step) */
  if (cx->fx)
    return DM_OK;
  double t = s->st.t_reached;
  solver_stats(cx, &s->st);
  int f = IDAReInit(cx->ida, t, cx->y, cx->yp);
  if (f != IDA_SUCCESS)
    return solver_fail(cx, f, "re-initialization", t, err);
  return solver_calc_ic(cx, t, err);
}

double dm_solver_time(const dm_solver_session *s) { return s->st.t_reached; }

const double *dm_solver_y(const dm_solver_session *s) {
  return N_VGetArrayPointer(s->cx.y);
}

const double *dm_solver_yp(const dm_solver_session *s) {
  return N_VGetArrayPointer(s->cx.yp);
}

void dm_solver_session_stats(const dm_solver_session *s, dm_solver_stats *st) {
  *st = s->st;
  /* IDA's counters since the last re-initialization, added to a copy */
  solver_ctx *cx = (solver_ctx *)&s->cx;
  solver_stats(cx, st);
  if (cx->fx)
    solver_fixed_stats(cx, st);
}

void dm_solver_end(dm_solver_session *s) {
  if (!s)
    return;
  solver_free(&s->cx);
  free(s);
}

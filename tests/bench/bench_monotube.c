/* Benchmark: where the monotube's time goes. In this process, through the
 * library (no process start, no CSV writing):
 *  - real time: 1 s of a 10 Hz, 10 mm stroke sine (dt_out 0.5 ms), R runs
 *    without profiling: wall min / median / max, the real-time factor of
 *    the median, steps per cycle, IDA's counters;
 *  - the same run profiled (dm_solver_set_profiling): residual, Jacobian,
 *    linear solver factor and solve, sample callback, and the rest (the
 *    driver's and IDA's own work) as shares of the wall time;
 *  - the thesis stencil as `damper sweep` runs it (8 velocities x 8 bleed
 *    clicks, 25 mm stroke, 3 cycles, dt_out = T / 400) on this one
 *    thread: wall, steps and Jacobians per run, and its profile.
 *   bench_monotube MODEL.yaml [R] */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "dm_builtin.h"
#include "dm_solver.h"

static double bench_now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* Per-step blame summed over runs of one model, with the unknowns'
 * names; and a checksum of every sample, to show that a profiled run
 * computes what an unprofiled one does. */
#define BENCH_MAX_UNKNOWNS 256
typedef struct bench_acc {
  size_t n, n_samples;
  long blame[BENCH_MAX_UNKNOWNS];
  char name[BENCH_MAX_UNKNOWNS][160];
  unsigned long long sum;
  const dm_netlist *net;
} bench_acc;

static int bench_sample(void *u, double t, const double *y, const double *yp,
                        dm_error *e) {
  (void)t;
  (void)yp;
  (void)e;
  bench_acc *a = u;
  for (size_t i = 0; i < a->net->n; i++) {
    unsigned long long b;
    memcpy(&b, &y[i], sizeof b);
    a->sum = a->sum * 1099511628211ull + b;
  }
  a->n_samples++;
  return 0;
}

/* One run of path with the overrides; wall time of the solve only. */
static int bench_run(const char *path, const char *const *sets, size_t n_sets,
                     dm_solver_stats *st, double *wall, bench_acc *acc) {
  dm_error err = {0};
  dm_registry *reg = NULL;
  dm_model *m = NULL;
  dm_netlist *net = NULL;
  int rc = dm_registry_new(&reg, &err);
  if (!rc)
    rc = dm_builtin_register(reg, &err);
  if (!rc)
    rc = dm_model_load(path, reg, sets, n_sets, &m, &err);
  if (!rc)
    rc = dm_netlist_build(m, &net, &err);
  if (!rc) {
    acc->net = net;
    double t0 = bench_now();
    rc = dm_solver_run(net, &m->opts, bench_sample, acc, st, &err);
    *wall = bench_now() - t0;
    if (st->prof.blame && net->n <= BENCH_MAX_UNKNOWNS) {
      acc->n = net->n;
      for (size_t i = 0; i < net->n; i++) {
        acc->blame[i] += st->prof.blame[i];
        dm_netlist_unknown_name(net, i, acc->name[i], sizeof acc->name[i]);
      }
    }
    dm_solver_profile_free(&st->prof);
  }
  if (rc)
    fprintf(stderr, "bench_monotube: %s\n", err.msg);
  dm_netlist_free(net);
  dm_model_free(m);
  dm_registry_free(reg);
  return rc;
}

static int bench_cmp(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

static void bench_prof_add(dm_solver_profile *a, const dm_solver_profile *b) {
  a->wall += b->wall;
  a->res += b->res;
  a->jac += b->jac;
  a->lsetup += b->lsetup;
  a->lsolve += b->lsolve;
  a->sample += b->sample;
  a->n_res += b->n_res;
  a->n_jac += b->n_jac;
  a->n_lsetup += b->n_lsetup;
  a->n_lsolve += b->n_lsolve;
  a->n_sample += b->n_sample;
}

static void bench_prof_print(const dm_solver_profile *p, long steps) {
  double rest = p->wall - p->res - p->jac - p->lsetup - p->lsolve - p->sample;
  struct {
    const char *what;
    double t;
    long n;
  } row[] = {
      {"residual", p->res, p->n_res},
      {"Jacobian", p->jac, p->n_jac},
      {"linear factor (KLU)", p->lsetup, p->n_lsetup},
      {"linear solve (KLU)", p->lsolve, p->n_lsolve},
      {"sample callback", p->sample, p->n_sample},
      {"driver + IDA (the rest)", rest, steps},
  };
  printf("  %-24s %9s %7s %9s %10s\n", "where", "time_s", "share", "calls",
         "us/call");
  for (size_t k = 0; k < sizeof row / sizeof row[0]; k++)
    printf("  %-24s %9.4f %6.1f%% %9ld %10.3f\n", row[k].what, row[k].t,
           100.0 * row[k].t / p->wall, row[k].n,
           row[k].n ? 1e6 * row[k].t / (double)row[k].n : 0.0);
  printf("  %-24s %9.4f (rest per step: %.3f us; engine = residual + "
         "Jacobian assembly + driver + IDA: %.1f%% outside the linear "
         "solver)\n",
         "total", p->wall, 1e6 * rest / (double)steps,
         100.0 * (p->wall - p->lsetup - p->lsolve) / p->wall);
}

/* The unknowns that limited the most steps. */
static void bench_blame_print(const bench_acc *a) {
  long tot = 0;
  for (size_t i = 0; i < a->n; i++)
    tot += a->blame[i];
  printf("  steps limited by (largest weighted local error estimate):\n");
  int used[BENCH_MAX_UNKNOWNS] = {0};
  for (int k = 0; k < 6 && tot > 0; k++) {
    size_t best = 0;
    long bv = -1;
    for (size_t i = 0; i < a->n; i++)
      if (!used[i] && a->blame[i] > bv) {
        bv = a->blame[i];
        best = i;
      }
    if (bv <= 0)
      break;
    used[best] = 1;
    printf("    %5.1f%%  %s\n", 100.0 * (double)bv / (double)tot,
           a->name[best]);
  }
}

static void bench_print_stats(const dm_solver_stats *st, double cycles) {
  printf("  steps %ld (%.0f per cycle), residuals %ld, Jacobians %ld, "
         "Newton iterations %ld, Newton failures %ld, error-test "
         "failures %ld\n",
         st->steps, (double)st->steps / cycles, st->res_evals, st->jac_evals,
         st->nonlin_iters, st->nonlin_fails, st->err_fails);
}

/* The real-time case: R unprofiled runs, then one profiled. */
static int bench_realtime(const char *path, int reps) {
  static const char *const sets[] = {
      "dyno.x={type: sine, amplitude: 10 mm, frequency: 10 Hz}",
      "solver.t_end=1 s", "solver.dt_out=0.5 ms"};
  double *w = calloc((size_t)reps, sizeof *w);
  dm_solver_stats st = {0};
  static bench_acc plain, prof;
  if (!w)
    return 1;
  for (int r = 0; r < reps; r++) {
    memset(&plain, 0, sizeof plain);
    if (bench_run(path, sets, 3, &st, &w[r], &plain)) {
      free(w);
      return 1;
    }
  }
  qsort(w, (size_t)reps, sizeof *w, bench_cmp);
  double med = w[reps / 2];
  printf("monotube, 10 Hz, 10 mm stroke, 1 s simulated, %d runs:\n", reps);
  printf("  wall min %.4f / median %.4f / max %.4f s: real-time factor "
         "%.0fx (median; best %.0fx), %.2f us per step\n",
         w[0], med, w[reps - 1], 1.0 / med, 1.0 / w[0],
         1e6 * med / (double)st.steps);
  bench_print_stats(&st, 10.0);
  free(w);
  dm_solver_set_profiling(1);
  double wall;
  int rc = bench_run(path, sets, 3, &st, &wall, &prof);
  dm_solver_set_profiling(0);
  if (rc)
    return 1;
  printf("  profiled run (wall %.4f s, %.0f%% of the median unprofiled; its "
         "%zu samples are %s those of the unprofiled run):\n",
         wall, 100.0 * wall / med, prof.n_samples,
         prof.sum == plain.sum && prof.n_samples == plain.n_samples
             ? "bit for bit"
             : "NOT");
  bench_prof_print(&st.prof, st.steps);
  bench_blame_print(&prof);
  return 0;
}

/* The real-time mode (solver.method fixed, issue 15): 1 s at 10 Hz at
 * fixed steps of h, outputs every step, against the variable-step run,
 * alternately in one process (ratios hold on a loaded machine). */
static int bench_fixed(const char *path, int reps) {
  static const char *const hs[] = {"2 ms", "1 ms", "0.5 ms", "0.25 ms"};
  enum { NH = sizeof hs / sizeof hs[0] };
  double w[NH + 1][16];
  dm_solver_stats st[NH + 1];
  static bench_acc acc;
  if (reps > 16)
    reps = 16;
  for (int r = 0; r < reps; r++)
    for (int i = 0; i <= NH; i++) {
      char h[64], dt[64];
      snprintf(h, sizeof h, "solver.h=%s", i < NH ? hs[i] : "1 ms");
      snprintf(dt, sizeof dt, "solver.dt_out=%s", i < NH ? hs[i] : "0.5 ms");
      const char *sets[] = {
          "dyno.x={type: sine, amplitude: 10 mm, frequency: 10 Hz}",
          "solver.t_end=1 s", dt, "solver.method=fixed", h};
      memset(&acc, 0, sizeof acc);
      if (bench_run(path, sets, i < NH ? 5 : 3, &st[i], &w[i][r], &acc))
        return 1;
    }
  printf("real-time mode (fixed-step BDF2), 10 Hz, 10 mm, 1 s simulated, "
         "%d rounds alternately, solve only:\n",
         reps);
  printf("  %-22s %7s %7s %7s %9s %9s %8s %9s\n", "method", "steps", "Jacs",
         "res", "wall_min", "wall_med", "us/step", "RT factor");
  for (int i = 0; i <= NH; i++) {
    qsort(w[i], (size_t)reps, sizeof w[i][0], bench_cmp);
    double med = w[i][reps / 2];
    char name[64];
    snprintf(name, sizeof name, i < NH ? "fixed h = %s" : "%s",
             i < NH ? hs[i] : "variable (IDA, rtol 1e-6)");
    printf("  %-22s %7ld %7ld %7ld %9.4f %9.4f %8.2f %8.0fx\n", name,
           st[i].steps, st[i].jac_evals, st[i].res_evals, w[i][0], med,
           1e6 * med / (double)st[i].steps, 1.0 / med);
  }
  return 0;
}

/* The stencil as damper sweep runs it, on this thread. */
static int bench_stencil_pass(const char *path, double *wall,
                              dm_solver_stats *tot, long *smin, long *smax,
                              bench_acc *acc) {
  static const double v[] = {0.02, 0.05, 0.075, 0.1, 0.15, 0.2, 0.25, 0.3};
  static const int clicks[] = {0, 1, 3, 5, 10, 15, 20, 40};
  const double A = 0.025;
  memset(tot, 0, sizeof *tot);
  *smin = 1L << 40;
  *smax = 0;
  *wall = 0;
  for (size_t c = 0; c < sizeof clicks / sizeof *clicks; c++)
    for (size_t k = 0; k < sizeof v / sizeof *v; k++) {
      double f = v[k] / (2.0 * M_PI * A), T = 1.0 / f;
      char drive[128], tend[64], dt[64], bleed[64];
      snprintf(drive, sizeof drive,
               "dyno.x={type: sine, amplitude: %.17g, frequency: %.17g}", A, f);
      snprintf(tend, sizeof tend, "solver.t_end=%.17g", 3 * T);
      snprintf(dt, sizeof dt, "solver.dt_out=%.17g", T / 400);
      snprintf(bleed, sizeof bleed, "bleed.clicks=%d", clicks[c]);
      const char *sets[] = {drive, tend, dt, bleed};
      dm_solver_stats st = {0};
      double w;
      if (bench_run(path, sets, 4, &st, &w, acc))
        return 1;
      *wall += w;
      tot->steps += st.steps;
      tot->jac_evals += st.jac_evals;
      tot->res_evals += st.res_evals;
      tot->err_fails += st.err_fails;
      tot->nonlin_fails += st.nonlin_fails;
      bench_prof_add(&tot->prof, &st.prof);
      *smin = st.steps < *smin ? st.steps : *smin;
      *smax = st.steps > *smax ? st.steps : *smax;
    }
  return 0;
}

static int bench_stencil(const char *path, int reps) {
  double w[16], wall;
  dm_solver_stats tot;
  long smin, smax;
  if (reps > 16)
    reps = 16;
  static bench_acc acc;
  for (int r = 0; r < reps; r++)
    if (bench_stencil_pass(path, &w[r], &tot, &smin, &smax, &acc))
      return 1;
  qsort(w, (size_t)reps, sizeof *w, bench_cmp);
  printf("thesis stencil, 64 runs (8 velocities x 8 bleed clicks, 3 "
         "cycles), one thread, solves only, %d passes:\n",
         reps);
  printf("  wall min %.3f / median %.3f / max %.3f s\n", w[0], w[reps / 2],
         w[reps - 1]);
  printf("  per run: %.0f steps (%ld .. %ld), %.0f Jacobians, %.0f "
         "residuals, %.1f error-test and %.1f Newton failures\n",
         (double)tot.steps / 64, smin, smax, (double)tot.jac_evals / 64,
         (double)tot.res_evals / 64, (double)tot.err_fails / 64,
         (double)tot.nonlin_fails / 64);
  memset(&acc, 0, sizeof acc);
  dm_solver_set_profiling(1);
  int rc = bench_stencil_pass(path, &wall, &tot, &smin, &smax, &acc);
  dm_solver_set_profiling(0);
  if (rc)
    return 1;
  printf("  profiled pass (wall %.3f s):\n", wall);
  bench_prof_print(&tot.prof, tot.steps);
  bench_blame_print(&acc);
  return 0;
}

int main(int argc, char **argv) {
  if (argc < 2) {
    fprintf(stderr, "usage: bench_monotube MODEL.yaml [REPEATS]\n");
    return 2;
  }
  int reps = argc > 2 ? atoi(argv[2]) : 7;
  if (reps < 1)
    reps = 1;
  if (bench_realtime(argv[1], reps))
    return 1;
  fflush(stdout);
  if (bench_fixed(argv[1], reps))
    return 1;
  fflush(stdout);
  return bench_stencil(argv[1], reps < 5 ? reps : 5) ? 1 : 0;
}

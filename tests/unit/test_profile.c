/* The solver's profiling mode (dm_solver_set_profiling): a profiled run
 * computes exactly what an unprofiled one does (every sample bit for bit,
 * the same counters, events included), every accepted step is blamed on
 * exactly one unknown, and the timers add up within the run's wall time. */
#include <stdint.h>
#include <string.h>

#include "dm_builtin.h"
#include "dm_solver.h"
#include "dm_test.h"

typedef struct prof_acc {
  const dm_netlist *net;
  uint64_t sum;
  size_t n;
} prof_acc;

static int prof_sample(void *u, double t, const double *y, const double *yp,
                       dm_error *e) {
  (void)e;
  prof_acc *a = u;
  uint64_t b;
  memcpy(&b, &t, sizeof b);
  a->sum = a->sum * 1099511628211u + b;
  for (size_t i = 0; i < a->net->n; i++) {
    memcpy(&b, &y[i], sizeof b);
    a->sum = a->sum * 1099511628211u + b;
    memcpy(&b, &yp[i], sizeof b);
    a->sum = a->sum * 1099511628211u + b;
  }
  a->n++;
  return 0;
}

static int prof_run(const char *path, const char *const *sets, size_t n_sets,
                    int profiled, dm_solver_stats *st, prof_acc *acc) {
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
    dm_solver_set_profiling(profiled);
    rc = dm_solver_run(net, &m->opts, prof_sample, acc, st, &err);
    dm_solver_set_profiling(0);
  }
  if (rc)
    printf("  %s: %s\n", path, err.msg);
  dm_netlist_free(net);
  dm_model_free(m);
  dm_registry_free(reg);
  return rc;
}

static void prof_check(const char *path, const char *const *sets, size_t n_sets,
                       int want_events) {
  dm_solver_stats a = {0}, b = {0};
  prof_acc pa = {0}, pb = {0};
  int ra = prof_run(path, sets, n_sets, 0, &a, &pa);
  int rb = prof_run(path, sets, n_sets, 1, &b, &pb);
  CHECK(ra == 0 && rb == 0, "%s runs", path);
  if (ra || rb)
    return;
  CHECK(pa.n == pb.n && pa.sum == pb.sum,
        "%s: profiled samples differ (%zu vs %zu samples)", path, pb.n, pa.n);
  CHECK(a.steps == b.steps && a.res_evals == b.res_evals &&
            a.jac_evals == b.jac_evals && a.events == b.events,
        "%s: counters differ: steps %ld/%ld residuals %ld/%ld", path, b.steps,
        a.steps, b.res_evals, a.res_evals);
  CHECK(!want_events || a.events > 0, "%s: the case has events (%ld)", path,
        a.events);
  CHECK(a.prof.blame == NULL && a.prof.wall == 0.0,
        "%s: an unprofiled run leaves the profile empty", path);
  long blamed = 0;
  for (size_t i = 0; i < b.prof.n_blame; i++)
    blamed += b.prof.blame[i];
  CHECK(b.prof.blame && blamed == b.steps, "%s: %ld steps blamed, %ld taken",
        path, blamed, b.steps);
  const dm_solver_profile *p = &b.prof;
  double parts = p->res + p->jac + p->lsetup + p->lsolve + p->sample;
  CHECK(p->wall > 0.0 && parts > 0.0 && parts <= p->wall,
        "%s: timers %g s within the wall time %g s", path, parts, p->wall);
  CHECK(p->n_res == b.res_evals && p->n_jac == b.jac_evals &&
            p->n_sample == (long)b.n_samples - 1,
        "%s: timed calls match IDA's counters (res %ld/%ld, jac %ld/%ld)", path,
        p->n_res, b.res_evals, p->n_jac, b.jac_evals);
  dm_solver_profile_free(&b.prof);
}

int main(void) {
  /* no root functions of its own */
  prof_check("../models/default.yaml", NULL, 0, 0);
  /* disc friction: the stack's sliding-direction events re-initialize IDA */
  prof_check("../models/valve_bench.yaml", NULL, 0, 1);
  static const char *const ten[] = {
      "dyno.x={type: sine, amplitude: 10 mm, frequency: 10 Hz}",
      "solver.t_end=0.2 s"};
  prof_check("../models/monotube.yaml", ten, 2, 0);
  return dm_test_end();
}

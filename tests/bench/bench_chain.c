/* Benchmark: a chain of N chamber-orifice stages fed by a flow source and
 * drained to a tank, N = 10 ... 30000 with KLU, and KLU against IDA's
 * dense solver up to N = 500 in the same run. Each case runs in its own
 * child process so that its peak memory (ru_maxrss) is its own.
 *   bench_chain [N_MAX] [DENSE_MAX] */
#define _DEFAULT_SOURCE /* wait4: the peak memory of each child alone */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "dm_builtin.h"
#include "dm_solver.h"

typedef struct bench_result {
  int ok;
  size_t n_unknowns, nnz;
  double wall, build;
  dm_solver_stats st;
} bench_result;

static int bench_sample(void *u, double t, const double *y, const double *yp,
                        dm_error *e) {
  (void)u;
  (void)t;
  (void)y;
  (void)yp;
  (void)e;
  return 0;
}

static void bench_write_model(const char *path, long n, const char *linsol) {
  FILE *f = fopen(path, "w");
  if (!f) {
    perror(path);
    exit(2);
  }
  fprintf(f, "name: chain_%ld\ncomponents:\n", n);
  fprintf(f, "  pump: {type: flow_source, Q: {type: sine, amplitude: 10 "
             "l/min, frequency: 5 Hz, offset: 10 l/min}}\n");
  fprintf(f, "  tank: {type: pressure_source, p: 1 bar}\n");
  for (long i = 0; i < n; i++) {
    fprintf(f, "  c%ld: {type: chamber, V: 10 cm^3, K: 1.5 GPa, p0: 1 bar}\n",
            i);
    fprintf(f, "  o%ld: {type: orifice, Cd: 0.7, A: 5 mm^2}\n", i);
  }
  fprintf(f, "connections:\n  n0: [pump.a, c0.a, o0.a]\n");
  for (long i = 1; i < n; i++)
    fprintf(f, "  n%ld: [o%ld.b, c%ld.a, o%ld.a]\n", i, i - 1, i, i);
  fprintf(f, "  out: [o%ld.b, tank.a]\n", n - 1);
  fprintf(f,
          "solver: {t_end: 0.2 s, dt_out: 1 ms, rtol: 1e-6, atol: 1e-6, "
          "linear_solver: %s}\n",
          linsol);
  fclose(f);
}

static double bench_now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static bench_result bench_child(const char *path) {
  bench_result r = {0};
  dm_error err = {0};
  dm_registry *reg;
  dm_model *m = NULL;
  dm_netlist *net = NULL;
  double t0 = bench_now();
  if (dm_registry_new(&reg, &err) || dm_builtin_register(reg, &err) ||
      dm_model_load(path, reg, NULL, 0, &m, &err) ||
      dm_netlist_build(m, &net, &err)) {
    fprintf(stderr, "bench: %s\n", err.msg);
    return r;
  }
  double t1 = bench_now();
  r.build = t1 - t0;
  r.n_unknowns = net->n;
  r.nnz = net->nnz;
  int rc = dm_solver_run(net, &m->opts, bench_sample, NULL, &r.st, &err);
  r.wall = bench_now() - t1;
  if (rc)
    fprintf(stderr, "bench: %s\n", err.msg);
  r.ok = rc == 0;
  dm_netlist_free(net);
  dm_model_free(m);
  dm_registry_free(reg);
  return r;
}

static int bench_case(long n, const char *linsol, bench_result *r,
                      long *maxrss_kb) {
  char path[64];
  snprintf(path, sizeof path, "/tmp/damperlab_chain_%d_%ld.yaml", (int)getpid(),
           n);
  bench_write_model(path, n, linsol);
  int fd[2];
  if (pipe(fd))
    return -1;
  pid_t pid = fork();
  if (pid == 0) {
    close(fd[0]);
    bench_result res = bench_child(path);
    ssize_t w = write(fd[1], &res, sizeof res);
    _exit(w == (ssize_t)sizeof res ? 0 : 1);
  }
  close(fd[1]);
  ssize_t got = read(fd[0], r, sizeof *r);
  close(fd[0]);
  int status;
  struct rusage ru;
  wait4(pid, &status, 0, &ru);
  *maxrss_kb = ru.ru_maxrss;
  unlink(path);
  return got == (ssize_t)sizeof *r && r->ok ? 0 : -1;
}

int main(int argc, char **argv) {
  /* 100000 stages would be 200002 components, over the loader's bound */
  long n_max = argc > 1 ? atol(argv[1]) : 30000;
  long dense_max = argc > 2 ? atol(argv[2]) : 500;
  static const long sizes[] = {10,   30,   100,   300,   500,
                               1000, 3000, 10000, 30000, 100000};
  printf("chain of N chamber-orifice stages, 0.2 s of a 5 Hz flow sine, "
         "rtol 1e-6\n");
  printf("%7s %6s %8s %8s %8s %7s %7s %9s %9s %10s %9s\n", "N", "solver",
         "unknowns", "nnz", "build_s", "steps", "jacs", "res_evals", "wall_s",
         "us/step/N", "maxrss_MB");
  for (size_t i = 0; i < sizeof sizes / sizeof *sizes; i++) {
    long n = sizes[i];
    if (n > n_max)
      break;
    for (int dense = 0; dense <= (n <= dense_max); dense++) {
      bench_result r;
      long rss;
      if (bench_case(n, dense ? "dense" : "klu", &r, &rss)) {
        printf("%7ld %6s FAILED\n", n, dense ? "dense" : "klu");
        return 1;
      }
      printf("%7ld %6s %8zu %8zu %8.3f %7ld %7ld %9ld %9.3f %10.3f %9.1f\n", n,
             dense ? "dense" : "klu", r.n_unknowns, r.nnz, r.build, r.st.steps,
             r.st.jac_evals, r.st.res_evals, r.wall,
             1e6 * r.wall / (double)r.st.steps / (double)n,
             (double)rss / 1024.0);
      fflush(stdout);
    }
  }
  return 0;
}

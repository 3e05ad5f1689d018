/* The monotube's FMU per 1 ms communication step against `damper run` of
 * the same stroke (25 mm at 1.91 Hz, 1.5 s, samples every ms), measured in
 * one run: the FMU through the test master (tests/fmu/fmu_master.c) with
 * the stroke's rate given and without it; the prepared simulation stepped
 * the same way in-process (what the FMU does under its FMI layer), and
 * the FMU at 5 ms steps (the integrator restarts at each communication
 * point, where the stroke's line changes: fewer points, fewer restarts); the
 * model run in-process (dm_sim_run: `damper run` without process start and
 * CSV) and `damper run` itself. Best of 3 of each.
 *   bench_fmu DAMPER ROOT */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "dm_builtin.h"
#include "dm_sim.h"
#include "fmu_master.h"

#define T_END 1.5
#define H 1e-3
#define REPEAT 3

static double now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static double fmu_run(fm_fmu *f, int rates, double h) {
  fm_log lg = {0};
  fmi2CallbackFunctions cb = fm_callbacks(&lg);
  double t0 = now();
  fmi2Component c = f->instantiate("bench", fmi2CoSimulation, f->guid, f->uri,
                                   &cb, fmi2False, fmi2False);
  if (!c) {
    fprintf(stderr, "fmi2Instantiate: %s\n", lg.last);
    exit(1);
  }
  unsigned vx = fm_find(f, "stroke")->vr, vf = fm_find(f, "dyno.F")->vr;
  double w = 2 * M_PI * 1.91, F, sum = 0;
  f->setupExperiment(c, fmi2False, 0, 0, fmi2True, T_END);
  f->enterInitializationMode(c);
  f->exitInitializationMode(c);
  int n = (int)lround(T_END / h);
  for (int k = 0; k < n; k++) {
    double t = k * h, x = 0.025 * sin(w * t), v = 0.025 * w * cos(w * t);
    fmi2Integer order = 1;
    f->setReal(c, &vx, 1, &x);
    if (rates)
      f->setRealInputDerivatives(c, &vx, 1, &order, &v);
    if (f->doStep(c, t, h, fmi2True) != fmi2OK) {
      fprintf(stderr, "fmi2DoStep at %g s: %s\n", t, lg.last);
      exit(1);
    }
    f->getReal(c, &vf, 1, &F);
    sum += F;
  }
  f->terminate(c);
  f->freeInstance(c);
  double dt = now() - t0;
  if (!isfinite(sum))
    exit(1);
  return dt;
}

static double sim_steps(const char *model, long *steps) {
  dm_error err = {0};
  double t0 = now();
  dm_sim *s;
  int hx, hf;
  if (dm_sim_open(dm_builtin_register, model, NULL, 0, &s, &err) ||
      dm_sim_input(s, "stroke", &hx, &err) ||
      dm_sim_output(s, "dyno.F", &hf, &err)) {
    fprintf(stderr, "%s\n", err.msg);
    exit(1);
  }
  double w = 2 * M_PI * 1.91, F;
  dm_sim_set_input_value(s, hx, 0, 0, 0.025 * w, &err);
  dm_sim_start(s, 0, &err);
  int n = (int)lround(T_END / H);
  for (int k = 0; k < n; k++) {
    double t = k * H;
    dm_sim_set_input_value(s, hx, t, 0.025 * sin(w * t), 0.025 * w * cos(w * t),
                           &err);
    if (dm_sim_step(s, t + H, &err)) {
      fprintf(stderr, "%s\n", err.msg);
      exit(1);
    }
    dm_sim_read(s, &hf, 1, &F, &err);
  }
  dm_sim_stats st;
  dm_sim_stats_get(s, &st);
  *steps = st.steps;
  dm_sim_close(s);
  return now() - t0;
}

static int keep(void *user, double t, const double *v, dm_error *err) {
  (void)t;
  (void)err;
  *(double *)user += v[0];
  return 0;
}

static double sim_run(const char *model, long *steps) {
  dm_error err = {0};
  double t0 = now(), sum = 0;
  dm_sim *s;
  int hf;
  dm_sim_stats st;
  if (dm_sim_open(dm_builtin_register, model, NULL, 0, &s, &err) ||
      dm_sim_output(s, "dyno.F", &hf, &err) ||
      dm_sim_run(s, &hf, 1, keep, &sum, &st, &err)) {
    fprintf(stderr, "%s\n", err.msg);
    exit(1);
  }
  *steps = st.steps;
  dm_sim_close(s);
  return now() - t0;
}

int main(int argc, char **argv) {
  if (argc != 3) {
    fprintf(stderr, "usage: bench_fmu DAMPER ROOT\n");
    return 2;
  }
  const char *damper = argv[1], *root = argv[2], *tmp = getenv("TMPDIR");
  char work[4096], cmd[16384], model[4200], path[4200], why[4096];
  snprintf(work, sizeof work, "%s/bench-fmu-XXXXXX",
           tmp && *tmp ? tmp : "/tmp");
  if (!mkdtemp(work))
    return 1;
  snprintf(model, sizeof model, "%s/models/monotube.yaml", root);
  snprintf(path, sizeof path, "%s/monotube.fmu", work);
  snprintf(cmd, sizeof cmd, "'%s' fmu '%s' -q -o '%s'", damper, model, path);
  if (fm_system(cmd) != 0)
    return 1;
  fm_fmu f;
  if (fm_open(&f, path, why, sizeof why)) {
    fprintf(stderr, "%s\n", why);
    return 1;
  }
  double best[6] = {INFINITY, INFINITY, INFINITY, INFINITY, INFINITY, INFINITY};
  long steps_co = 0, steps_run = 0;
  for (int r = 0; r < REPEAT; r++) {
    best[0] = fmin(best[0], fmu_run(&f, 1, H));
    best[1] = fmin(best[1], fmu_run(&f, 0, H));
    best[5] = fmin(best[5], fmu_run(&f, 1, 5 * H));
    best[2] = fmin(best[2], sim_steps(model, &steps_co));
    best[3] = fmin(best[3], sim_run(model, &steps_run));
    snprintf(cmd, sizeof cmd, "'%s' run '%s' -q -o '%s/run.csv'", damper, model,
             work);
    double t0 = now();
    if (fm_system(cmd) != 0)
      return 1;
    best[4] = fmin(best[4], now() - t0);
  }
  fm_close(&f);
  snprintf(cmd, sizeof cmd, "rm -rf '%s'", work);
  fm_system(cmd);
  int n = (int)lround(T_END / H);
  printf("monotube, 1.5 s of a 25 mm / 1.91 Hz stroke, %d communication "
         "steps of 1 ms (best of %d):\n",
         n, REPEAT);
  printf("  FMU, rate given       %8.3f s  %7.1f us per step\n", best[0],
         1e6 * best[0] / n);
  printf("  FMU, rate extrapolated%8.3f s  %7.1f us per step\n", best[1],
         1e6 * best[1] / n);
  printf("  FMU, 5 ms steps       %8.3f s  %7.1f us per ms\n", best[5],
         1e6 * best[5] / n);
  printf("  dm_sim stepped        %8.3f s  %7.1f us per step  (%ld internal "
         "steps, %.1f per communication step)\n",
         best[2], 1e6 * best[2] / n, steps_co, (double)steps_co / n);
  printf("  dm_sim_run            %8.3f s  %7.1f us per ms     (%ld internal "
         "steps)\n",
         best[3], 1e6 * best[3] / n, steps_run);
  printf("  damper run            %8.3f s  %7.1f us per ms     (process, "
         "load, CSV)\n",
         best[4], 1e6 * best[4] / n);
  printf("FMU per 1 ms step / damper run per ms of the same stroke: %.2f "
         "(/ dm_sim_run: %.2f; FMI layer over dm_sim stepped: %.2f)\n",
         best[0] / best[4], best[0] / best[3], best[0] / best[2]);
  return 0;
}

/* damper sweep: a dyno test program. Each run drives the model's stroke
 * input with a sine of the given amplitude at the frequency that gives
 * the peak velocity asked for, discards the first cycle, and records the
 * peak rebound (max) and compression (min) force; runs go in parallel. */
#include <pthread.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"
#include "cli_resdir.h"
#include "cli_svg.h"
#include "dm_builtin.h"
#include "dm_csv.h"
#include "dm_sim.h"
#include "dm_units.h"

static const char sweep_usage[] =
    "usage: damper sweep MODEL.yaml [--drive COMP.PARAM] [--force PATH]\n"
    "                    [--velocities LIST] [--stroke A] [--cycles N]\n"
    "                    [--over COMP.PARAM=V1,V2,...] [-o DIR] [-j N]\n"
    "                    [--timeout T] [--set C.P=V ...]\n"
    "\n"
    "The dyno program: for every velocity (and every value of --over) the\n"
    "input --drive (default dyno.x) becomes a sine of amplitude --stroke\n"
    "(default 25 mm) at f = v / (2 pi A), run for --cycles cycles (default\n"
    "3, the first discarded). Writes DIR/sweep.csv (one row per run: the\n"
    "--over value, peak velocity, peak rebound force = max of --force\n"
    "(default dyno.F), peak compression force = min, status) and\n"
    "DIR/loop_K.csv (the last cycle: time, x, v, F) per run, the plots\n"
    "DIR/fv.svg and DIR/loops.svg and DIR/report.html. Default\n"
    "velocities: the thesis stencil 20,50,75,100,150,200,250,300 mm/s.\n"
    "Runs in parallel on -j threads (default: all cores); a failing run is\n"
    "reported and the others go on. Ctrl-C (or SIGTERM) stops the runs at\n"
    "their next step and writes the runs that finished, marked partial\n"
    "(a last line '# partial: ...' in sweep.csv, a note in report.html),\n"
    "exit code 130 (143). The files of DIR are replaced as a set: an earlier\n"
    "sweep's loop_K.csv, sweep.csv, plots and report are removed first, and\n"
    "DIR/INCOMPLETE exists while the new ones are written.\n"
    "--timeout T (e.g. '30 s') bounds each run's wall-clock time, as\n"
    "solver.max_wall_time; a run that reaches it is reported as failed.\n"
    "--set changes the model for every run, as for damper run (the stroke\n"
    "and the time span are the program's).\n";

#define SWEEP_MAX_SETS 32

typedef struct sweep_run {
  double v, over; /* peak velocity [m/s], --over value (NaN if none) */
  char over_text[64];
  int done, rc;
  double f_reb, f_comp;
  long steps;
  double *loop; /* the last cycle: rows of time, x, v, F */
  size_t loop_n, loop_cap;
  char msg[sizeof(((dm_error *)0)->msg)];
} sweep_run;

/* The model prepared once per --over value (its value set when the model
 * is read, so that any parameter can be swept, a disc stack's text too),
 * one copy per thread; the drive, x, v and force handles are the same in
 * every copy. */
typedef struct sweep_prep {
  dm_sim_pool *pool;
  int rc;
  char msg[sizeof(((dm_error *)0)->msg)];
} sweep_prep;

typedef struct sweep_ctx {
  const char *model, *drive, *force, *over_key, *dir;
  const char *timeout; /* "solver.max_wall_time=T", or NULL */
  double stroke;
  int cycles;
  sweep_run *runs;
  size_t n_runs, n_vel;
  sweep_prep *prep;                      /* per --over value */
  const char *user_sets[SWEEP_MAX_SETS]; /* --set */
  size_t n_user_sets;
  int h_drive, h_out[3];
  int partial; /* interrupted before every run was done */
  pthread_mutex_t lock;
} sweep_ctx;

typedef struct sweep_loop {
  double t_keep, t_last_cycle;
  double fmax, fmin;
  sweep_run *r; /* the loop is kept in memory, written with the set */
} sweep_loop;

static int sweep_sample(void *user, double t, const double *v, dm_error *err) {
  sweep_loop *s = user;
  double row[4] = {t, v[0], v[1], v[2]};
  if (t >= s->t_keep) {
    s->fmax = fmax(s->fmax, row[3]);
    s->fmin = fmin(s->fmin, row[3]);
  }
  if (t >= s->t_last_cycle) {
    sweep_run *r = s->r;
    if (r->loop_n == r->loop_cap) {
      size_t cap = r->loop_cap ? 2 * r->loop_cap : 512;
      double *p = realloc(r->loop, cap * 4 * sizeof *p);
      if (!p)
        return dm_error_set(err, DM_ENOMEM, "out of memory");
      r->loop = p;
      r->loop_cap = cap;
    }
    memcpy(r->loop + 4 * r->loop_n++, row, sizeof row);
  }
  return 0;
}

/* Reads the model for an --over value (NULL: none) into pp, serially,
 * before the runs. */
static void sweep_prepare(sweep_ctx *cx, sweep_prep *pp, const char *over_text,
                          size_t copies) {
  char over[CLI_MAX_PATH + CLI_MAX_OVER_VALUE + 2];
  const char *sets[SWEEP_MAX_SETS + 2];
  size_t n_sets = 0;
  for (size_t i = 0; i < cx->n_user_sets; i++)
    sets[n_sets++] = cx->user_sets[i];
  if (cx->over_key && over_text) {
    snprintf(over, sizeof over, "%s=%s", cx->over_key, over_text);
    sets[n_sets++] = over;
  }
  if (cx->timeout)
    sets[n_sets++] = cx->timeout;
  dm_error err = {0};
  dm_sim *s = NULL;
  int rc = dm_sim_open(dm_builtin_register, cx->model, sets, n_sets, &s, &err);
  char px[CLI_MAX_PATH + 8], pv[CLI_MAX_PATH + 8];
  const char *dot = strrchr(cx->drive, '.');
  snprintf(px, sizeof px, "%.*s.a.x", (int)(dot - cx->drive), cx->drive);
  snprintf(pv, sizeof pv, "%.*s.a.v", (int)(dot - cx->drive), cx->drive);
  const char *outs[3] = {px, pv, cx->force};
  if (!rc)
    rc = dm_sim_input(s, cx->drive, &cx->h_drive, &err);
  for (int i = 0; !rc && i < 3; i++)
    rc = dm_sim_output(s, outs[i], &cx->h_out[i], &err);
  if (!rc)
    rc = dm_sim_pool_new(s, copies, &pp->pool, &err);
  else
    dm_sim_close(s);
  pp->rc = rc;
  if (rc)
    snprintf(pp->msg, sizeof pp->msg, "%s", err.msg);
}

static void sweep_one(void *ctx, size_t k) {
  sweep_ctx *cx = ctx;
  sweep_run *r = &cx->runs[k];
  const sweep_prep *pp = &cx->prep[k / cx->n_vel];
  double f = r->v / (2.0 * M_PI * cx->stroke), T = 1.0 / f;
  dm_error err = {0};
  sweep_loop s = {.fmax = -HUGE_VAL, .fmin = HUGE_VAL, .r = r};
  dm_sim_stats st = {0};
  int rc = pp->rc;
  if (rc)
    dm_error_set(&err, rc, "%s", pp->msg);
  else {
    dm_sim *sim = dm_sim_pool_take(pp->pool);
    double t0;
    dm_sim_get_time(sim, &t0, NULL, NULL);
    s.t_keep = T * (1.0 - 1e-9);
    s.t_last_cycle = (cx->cycles - 1) * T * (1.0 - 1e-9);
    rc = dm_sim_set_input_sine(sim, cx->h_drive, cx->stroke, f, 0, 0, &err);
    if (!rc)
      rc = dm_sim_set_time(sim, t0, cx->cycles * T, T / 400, &err);
    if (!rc)
      rc = dm_sim_run(sim, cx->h_out, 3, sweep_sample, &s, &st, &err);
    dm_sim_pool_give(pp->pool, sim);
  }
  pthread_mutex_lock(&cx->lock);
  if (rc) { /* only a run that finished keeps its loop */
    free(r->loop);
    r->loop = NULL;
    r->loop_n = 0;
  }
  r->rc = rc;
  r->f_reb = s.fmax;
  r->f_comp = s.fmin;
  r->steps = st.steps;
  if (rc)
    snprintf(r->msg, sizeof r->msg, "%s", err.msg);
  /* stopped by Ctrl-C: not done, and not a failure of the model */
  r->done = !(rc == DM_EINTR || (rc && cli_stop));
  pthread_mutex_unlock(&cx->lock);
}

/* The force-velocity curve (compression at -v, rebound at +v, one series
 * per --over value) and the last-cycle force-displacement loops of the
 * first --over value, as SVG; and an HTML page holding both and the table.
 * Only runs that finished take part. */
static int sweep_report(const sweep_ctx *cx, size_t n_over, size_t n_vel) {
  char path[4096];
  size_t n = 2 * n_vel;
  double *x = calloc(n_over * n + 1, sizeof *x);
  double *y = calloc(n_over * n + 1, sizeof *y);
  svg_series *sr = calloc(n_over + n_vel + 1, sizeof *sr);
  char(*labels)[96] = calloc(n_over + n_vel + 1, sizeof *labels);
  if (!x || !y || !sr || !labels) {
    free(x);
    free(y);
    free(sr);
    free(labels);
    return DM_ENOMEM;
  }
  size_t ns = 0;
  for (size_t a = 0; a < n_over; a++) {
    size_t m = 0;
    double *xs = x + a * n, *ys = y + a * n;
    for (size_t b = n_vel; b-- > 0;) {
      const sweep_run *r = &cx->runs[a * n_vel + b];
      if (r->done && !r->rc) {
        xs[m] = -r->v;
        ys[m++] = r->f_comp;
      }
    }
    for (size_t b = 0; b < n_vel; b++) {
      const sweep_run *r = &cx->runs[a * n_vel + b];
      if (r->done && !r->rc) {
        xs[m] = r->v;
        ys[m++] = r->f_reb;
      }
    }
    if (!m)
      continue;
    snprintf(labels[ns], sizeof labels[ns], "%s%s%s",
             cx->over_key ? cx->over_key : "peak force",
             cx->over_key ? " = " : "",
             cx->over_key ? cx->runs[a * n_vel].over_text : "");
    sr[ns] = (svg_series){xs, ys, m, labels[ns], 1, 0, 0};
    ns++;
  }
  snprintf(path, sizeof path, "%s/fv.svg", cx->dir);
  int rc =
      svg_plot_file(path, "Force-velocity (peak force per stroke velocity)",
                    "velocity [m/s] (compression < 0 < rebound)", "force [N]",
                    sr, ns, 720, 440);
  /* loops of the first --over value (at most 64) */
  size_t nl = 0;
  for (size_t b = 0; !rc && b < n_vel && nl < 64; b++) {
    const sweep_run *r = &cx->runs[b];
    if (!r->done || r->rc || !r->loop_n)
      continue;
    /* x and F columns, copied into contiguous arrays */
    size_t rows = r->loop_n;
    double *lx = malloc(rows * sizeof *lx), *lf = malloc(rows * sizeof *lf);
    if (!lx || !lf) {
      free(lx);
      free(lf);
      continue;
    }
    for (size_t i = 0; i < rows; i++) {
      lx[i] = r->loop[i * 4 + 1];
      lf[i] = r->loop[i * 4 + 3];
    }
    snprintf(labels[n_over + nl], sizeof labels[0], "v = %g m/s", r->v);
    sr[nl] = (svg_series){lx, lf, rows, labels[n_over + nl], 0, 0, 0};
    nl++;
  }
  snprintf(path, sizeof path, "%s/loops.svg", cx->dir);
  if (!rc)
    rc = svg_plot_file(path, "Force-displacement loops (last cycle)",
                       "displacement [m]", "force [N]", sr, nl, 720, 440);
  for (size_t i = 0; i < nl; i++) {
    free((double *)sr[i].x);
    free((double *)sr[i].y);
  }
  free(x);
  free(y);
  free(sr);
  free(labels);
  if (rc)
    return rc;
  /* One self-contained page: both SVGs inline, then the table. */
  const char *svgs[] = {"fv.svg", "loops.svg"};
  dm_file *h;
  FILE *f = svg_report_open(cx->dir, "sweep", cx->model, svgs, 2, &h);
  if (!f)
    return DM_EIO;
  if (cx->partial)
    fprintf(f,
            "<p><b>Partial</b>: interrupted by %s; only the runs that "
            "finished are shown.</p>\n",
            cli_signal_name((int)cli_stop));
  fprintf(f,
          "<table border=\"1\" cellpadding=\"3\"><tr><th>run</th>"
          "<th>%s</th><th>v [m/s]</th><th>F rebound [N]</th>"
          "<th>F compression [N]</th><th>steps</th></tr>\n",
          cx->over_key ? cx->over_key : "");
  for (size_t k = 0; k < cx->n_runs; k++) {
    const sweep_run *r = &cx->runs[k];
    if (!r->done)
      continue;
    if (r->rc)
      fprintf(f,
              "<tr><td>%zu</td><td>%s</td><td>%g</td><td colspan=\"3\">"
              "failed</td></tr>\n",
              k + 1, r->over_text, r->v);
    else
      fprintf(f,
              "<tr><td>%zu</td><td>%s</td><td>%g</td><td>%.1f</td>"
              "<td>%.1f</td><td>%ld</td></tr>\n",
              k + 1, r->over_text, r->v, r->f_reb, r->f_comp, r->steps);
  }
  fputs("</table>\n", f);
  return svg_report_close(h, f);
}

/* A bare velocity above this is a mistake for mm/s (50 means 50 m/s). */
#define SWEEP_BARE_MAX_V 10.0

int cli_sweep(int argc, char **argv) {
  sweep_ctx cx = {.drive = "dyno.x",
                  .force = "dyno.F",
                  .dir = ".",
                  .stroke = 0.025,
                  .cycles = 3};
  const char *vel = "20,50,75,100,150,200,250,300 mm/s", *over = NULL;
  long jobs = sysconf(_SC_NPROCESSORS_ONLN);
  char timeout[256];
  dm_error aerr = {0};
  for (int i = 1; i < argc; i++) {
    const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
    if (cli_is_help(a)) {
      fputs(sweep_usage, stdout);
      return 0;
    } else if (v && (strcmp(a, "--drive") == 0 || strcmp(a, "--force") == 0)) {
      if (cli_path_parse(a, v, &aerr))
        return cli_usage_error("sweep", &aerr);
      *(a[2] == 'd' ? &cx.drive : &cx.force) = argv[++i];
    } else if (v && strcmp(a, "--velocities") == 0) {
      vel = argv[++i];
    } else if (v && strcmp(a, "--over") == 0) {
      over = argv[++i];
    } else if (v && strcmp(a, "--set") == 0) {
      if (cx.n_user_sets == SWEEP_MAX_SETS) {
        fprintf(stderr, "damper sweep: more than %d --set\n", SWEEP_MAX_SETS);
        return DM_EUSAGE;
      }
      cx.user_sets[cx.n_user_sets++] = argv[++i];
    } else if (v && strcmp(a, "-o") == 0) {
      cx.dir = argv[++i];
    } else if (v && strcmp(a, "-j") == 0) {
      if (cli_count_parse(a, argv[++i], 1, 1024, &jobs, &aerr))
        return cli_usage_error("sweep", &aerr);
    } else if (v && strcmp(a, "--timeout") == 0) {
      snprintf(timeout, sizeof timeout, "solver.max_wall_time=%s", argv[++i]);
      cx.timeout = timeout;
    } else if (v && strcmp(a, "--cycles") == 0) {
      long c;
      if (cli_count_parse(a, argv[++i], 2, 10000, &c, &aerr))
        return cli_usage_error("sweep", &aerr);
      cx.cycles = (int)c;
    } else if (v && strcmp(a, "--stroke") == 0) {
      dm_error err = {0};
      if (dm_units_convert(argv[++i], "m", &cx.stroke, &err) ||
          !(cx.stroke > 0)) {
        fprintf(stderr, "damper sweep: --stroke: %s\n",
                err.msg[0] ? err.msg : "must be positive");
        return DM_EUSAGE;
      }
    } else if (a[0] == '-' || cx.model) {
      fprintf(stderr, "damper sweep: unexpected argument '%s'\n\n%s", a,
              sweep_usage);
      return DM_EUSAGE;
    } else {
      cx.model = a;
    }
  }
  if (!cx.model || cx.cycles < 2 || jobs < 1 || !strchr(cx.drive, '.')) {
    fputs(sweep_usage, stderr);
    return DM_EUSAGE;
  }
  /* DIR and its files checked before any run: the model's own files
   * (read once here) must not be among the outputs */
  static const char *const set[] = {"loop_*.csv", "sweep.csv",   "fv.svg",
                                    "loops.svg",  "report.html", NULL};
  const char *extra[] = {cx.model};
  cli_resdir rd = {.extra = extra, .n_extra = 1};
  dm_error derr = {0};
  {
    dm_registry *reg;
    dm_model *m;
    dm_netlist *net;
    if (!cli_load(cx.model, cx.user_sets, cx.n_user_sets, &reg, &m, &net,
                  &derr))
      cli_unload(reg, m, net);
  }
  {
    /* the model, --set, --drive and --force are the same for every run: a
     * mistake there is refused before any run (an --over value's own
     * failure is reported per run) */
    sweep_prep chk = {0};
    sweep_prepare(&cx, &chk, NULL, 1);
    dm_sim_pool_free(chk.pool);
    if (chk.rc) {
      dm_error_set(&derr, chk.rc, "%s", chk.msg);
      return cli_fail(&derr);
    }
  }
  if (cli_resdir_begin(&rd, cx.dir, "sweep", set, 0, &derr))
    return cli_fail(&derr);
  double *vels;
  size_t n_vel;
  /* Velocities with units; bare numbers are m/s, up to 10 m/s. */
  if (cli_numbers_parse("--velocities", vel, "m/s", SWEEP_BARE_MAX_V,
                        "50,100 mm/s", &vels, &n_vel, &aerr))
    return cli_usage_error("sweep", &aerr);
  /* --over comp.param=v1,v2: values kept as text (they may carry units). */
  char over_key[CLI_MAX_PATH + 1], **over_vals = NULL, *no_over[1] = {NULL};
  char **overs = no_over;
  size_t n_over = 1;
  if (over) {
    char *key;
    if (cli_over_parse("--over", over, &key, &over_vals, &n_over, &aerr)) {
      free(vels);
      return cli_usage_error("sweep", &aerr);
    }
    snprintf(over_key, sizeof over_key, "%s", key); /* at most 257 */
    free(key);
    cx.over_key = over_key;
    overs = over_vals;
  }
  if (n_over * n_vel > CLI_MAX_RUNS) {
    fprintf(stderr,
            "damper sweep: %zu velocities x %zu --over values = %zu runs, "
            "at most %d are allowed\n",
            n_vel, n_over, n_over * n_vel, CLI_MAX_RUNS);
    free(vels);
    free(over_vals);
    return DM_EUSAGE;
  }
  cx.n_runs = n_over * n_vel;
  cx.runs = calloc(cx.n_runs, sizeof *cx.runs);
  if (!cx.runs) {
    free(vels);
    free(over_vals);
    return DM_ENOMEM;
  }
  /* what was read, with its unit (the runs' table follows at the end) */
  cli_values_print(stdout, "velocities", vels, n_vel, 1.0, "m/s");
  for (size_t a = 0; a < n_over; a++)
    for (size_t b = 0; b < n_vel; b++) {
      sweep_run *r = &cx.runs[a * n_vel + b];
      r->v = vels[b];
      snprintf(r->over_text, sizeof r->over_text, "%s",
               overs[a] ? overs[a] : "");
    }
  cx.n_vel = n_vel;
  cx.prep = calloc(n_over, sizeof *cx.prep);
  if (!cx.prep) {
    free(over_vals);
    free(vels);
    free(cx.runs);
    return DM_ENOMEM;
  }
  for (size_t a = 0; a < n_over && !cli_stop; a++)
    sweep_prepare(&cx, &cx.prep[a], overs[a] ? overs[a] : "",
                  (size_t)jobs < n_vel ? (size_t)jobs : n_vel);
  free(over_vals);
  free(vels);
  pthread_mutex_init(&cx.lock, NULL);
  int stopped = cli_parallel(cx.n_runs, jobs, sweep_one, &cx) || cli_stop;
  for (size_t k = 0; k < cx.n_runs; k++)
    cx.partial |= !cx.runs[k].done;
  /* The new set replaces the old one from here: marked incomplete until
   * every file is written. */
  dm_error err = {0};
  int rc = cli_resdir_mark(&rd, &err);
  for (size_t k = 0; !rc && k < cx.n_runs; k++) {
    sweep_run *r = &cx.runs[k];
    if (!r->done || r->rc)
      continue;
    static const char *const lcols[] = {"time [s]", "x [m]", "v [m/s]",
                                        "F [N]"};
    char lpath[4096];
    snprintf(lpath, sizeof lpath, "%s/loop_%zu.csv", cx.dir, k + 1);
    dm_csv_writer *lw = NULL;
    rc = dm_csv_writer_open(&lw, lpath, 4, lcols, &err);
    for (size_t i = 0; !rc && i < r->loop_n; i++)
      rc = dm_csv_writer_row(lw, r->loop + 4 * i, &err);
    if (!rc)
      rc = dm_csv_writer_close(lw, &err);
    else if (lw)
      dm_csv_writer_abort(lw);
  }
  /* One tidy row per run that finished, in run order (deterministic
   * whatever the number of threads). */
  char path[4096];
  snprintf(path, sizeof path, "%s/sweep.csv", cx.dir);
  const char *cols[] = {
      "run",   "over", "v [m/s]", "F_rebound [N]", "F_compression [N]",
      "steps", "ok"};
  dm_csv_writer *w = NULL;
  if (!rc)
    rc = dm_csv_writer_open(&w, path, 7, cols, &err);
  size_t failed = 0, done = 0;
  for (size_t k = 0; !rc && k < cx.n_runs; k++) {
    sweep_run *r = &cx.runs[k];
    if (!r->done)
      continue;
    done++;
    if (r->rc) {
      failed++;
      fprintf(stderr, "damper sweep: run %zu (v = %g m/s%s%s) failed: %s\n",
              k + 1, r->v, cx.over_key ? ", " : "",
              cx.over_key ? r->over_text : "", r->msg);
    }
    double ov = cx.over_key ? atof(r->over_text) : 0.0;
    double row[7] = {(double)(k + 1),
                     ov,
                     r->v,
                     r->rc ? 0.0 : r->f_reb,
                     r->rc ? 0.0 : r->f_comp,
                     (double)r->steps,
                     r->rc ? 0.0 : 1.0};
    rc = dm_csv_writer_row(w, row, &err);
  }
  if (w && !rc && cx.partial) {
    char note[256];
    snprintf(note, sizeof note,
             "partial: interrupted by %s; %zu of %zu runs done",
             cli_signal_name((int)cli_stop), done, cx.n_runs);
    rc = dm_csv_writer_note(w, note, &err);
  }
  if (w && !rc)
    rc = dm_csv_writer_close(w, &err);
  else if (w)
    dm_csv_writer_abort(w);
  if (!rc && (rc = sweep_report(&cx, n_over, n_vel)))
    dm_error_set(&err, rc, "%s: cannot write the plots and report", cx.dir);
  if (!rc)
    rc = cli_resdir_commit(&rd, &err);
  if (rc) {
    fprintf(stderr, "damper: %s\n", err.msg);
  } else {
    printf("%zu of %zu runs done, %zu failed; wrote %s, fv.svg, loops.svg "
           "and report.html\n",
           done, cx.n_runs, failed, path);
    printf("%-10s %-12s %12s %14s\n", cx.over_key ? cx.over_key : "", "v [m/s]",
           "F_reb [N]", "F_comp [N]");
    for (size_t k = 0; k < cx.n_runs; k++)
      if (cx.runs[k].done && !cx.runs[k].rc)
        printf("%-10s %-12g %12.1f %14.1f\n", cx.runs[k].over_text,
               cx.runs[k].v, cx.runs[k].f_reb, cx.runs[k].f_comp);
  }
  for (size_t k = 0; k < cx.n_runs; k++)
    free(cx.runs[k].loop);
  free(cx.runs);
  for (size_t a = 0; a < n_over; a++)
    dm_sim_pool_free(cx.prep[a].pool);
  free(cx.prep);
  pthread_mutex_destroy(&cx.lock);
  if (rc)
    return rc;
  if (stopped)
    return 130;
  return failed ? DM_ESOLVER : 0;
}

/* damper bench: the isolated-valve flow-stand program (the shim-valve
 * paper's test). Each run ramps the model's flow input 0 -> Qmax -> 0,
 * records the pressure drop against the flow and measures the loop of the
 * last ramp: hysteresis width H (paper Eq. 5, dm_hyst_width), opening
 * pressure, peak pressure, loop area. Runs go in parallel (cli_parallel). */
#include <pthread.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cli.h"
#include "cli_resdir.h"
#include "cli_svg.h"
#include "dm_builtin.h"
#include "dm_csv.h"
#include "dm_hyst.h"
#include "dm_measured.h"
#include "dm_sim.h"
#include "dm_solver.h"
#include "dm_units.h"

static const char bench_usage[] =
    "usage: damper bench MODEL.yaml [--input COMP.PARAM] [--flow PATH]\n"
    "                    [--dp PATH] [--lift PATH|none] [--qmax LIST]\n"
    "                    [--ramp-time T] [--ramps N] [--open-lift Y]\n"
    "                    [--over COMP.PARAM=V1,V2,...] [--set C.P=V ...]\n"
    "                    [-o DIR] [-j N|--jobs N] [--data FILE ...]\n"
    "\n"
    "The valve flow stand: for every peak flow of --qmax (default 30 l/min)\n"
    "and every value of --over, the input --input (default pump.Q) becomes\n"
    "a ramp 0 -> Qmax in --ramp-time (default 2 s) and back to 0, repeated\n"
    "--ramps times (default 1); the last ramp is measured. The flow is the\n"
    "output --flow (default pump.Q), the pressure drop --dp (default\n"
    "valve.dp), the lift --lift (default valve.lift). Measured: H =\n"
    "max(p_up - p_down) / p_max * 100 % at equal flow (5..95 % of Qmax),\n"
    "the opening pressure (dp where the lift first reaches --open-lift,\n"
    "default 1 % of the run's largest lift), p_max and the loop area.\n"
    "Writes DIR/bench.csv (one row per run), DIR/loop_K.csv (time, Q, dp,\n"
    "lift, branch: +1 rising, -1 falling) per run, DIR/dpq.svg, DIR/h.svg\n"
    "(H against the --over value), each with its data as .csv beside it\n"
    "(flows in the unit --qmax was given in, else l/min; pressures in\n"
    "bar), and DIR/report.html (with the model file, its SHA-256, the --set\n"
    "parameters, the version and the date). Runs in parallel on -j N\n"
    "(-jN, --jobs N) threads (default: all cores); a failing run is\n"
    "reported and the others go on; Ctrl-C keeps the runs that finished.\n"
    "--set changes the model for every run, as for damper run. DIR is\n"
    "created if missing; its files are replaced as a set (DIR/INCOMPLETE\n"
    "while they are written), as for damper sweep.\n"
    "--data FILE (may be repeated): a measured flow-stand run (columns\n"
    "time, Q and dp, units in the header) beside the model: its loop on\n"
    "dpq.svg, its p_max and H against the model's at its peak flow\n"
    "(DIR/data.csv). Without --qmax the runs are at the files' peak\n"
    "flows, and without --ramp-time the ramps take as long as the first\n"
    "file's rise to its peak.\n";

#define BENCH_MAX_SETS 32
#define BENCH_MAX_DATA 64

typedef struct bench_run {
  double qmax;        /* peak flow [m^3/s] */
  char over_text[64]; /* the --over value as written */
  int done, rc;
  dm_hyst h;
  double p_open; /* [Pa], lift threshold; -1: not measured */
  double p_knee; /* [Pa], knee of the rising dp-Q branch; -1: none */
  long steps;
  double *t, *q, *dp, *lift; /* the last ramp */
  size_t n;
  char msg[sizeof(((dm_error *)0)->msg)];
} bench_run;

typedef struct bench_ctx {
  const char *model, *input, *flow, *dp, *lift, *over_key, *dir;
  double t_ramp, open_lift; /* open_lift 0: 1 % of the largest lift */
  int ramps;
  const char *user_sets[BENCH_MAX_SETS]; /* --set */
  /* the flow unit of the plots and the page: the one --qmax was given in
   * (l/min if none), flow = SI / q_scale */
  char q_unit[16];
  double q_scale;
  size_t n_user_sets;
  bench_run *runs;
  size_t n_runs, n_q;
  /* the model prepared once per --over value, a copy per thread; the
   * input and output handles are the same in every copy */
  dm_sim_pool **pools;
  int *prep_rc;
  char (*prep_msg)[sizeof(((dm_error *)0)->msg)];
  int h_input, h_out[3], n_out;
  pthread_mutex_t lock;
  /* --data: the measured loops, their H and p_max, and the model's at
   * their peak flows (NaN outside the peak flows run) */
  size_t n_data;
  dm_measured data[BENCH_MAX_DATA];
  dm_hyst data_h[BENCH_MAX_DATA];
  double data_model[BENCH_MAX_DATA][2]; /* p_max, H */
} bench_ctx;

typedef struct bench_rec {
  int n_out; /* 3 with a lift, else 2 */
  double t_keep;
  double *t, *q, *dp, *lift;
  size_t n, cap;
} bench_rec;

static int bench_sample(void *user, double t, const double *v, dm_error *err) {
  bench_rec *s = user;
  if (t < s->t_keep)
    return 0;
  if (s->n == s->cap) {
    size_t cap = s->cap ? 2 * s->cap : 1024;
    double *b[4] = {s->t, s->q, s->dp, s->lift};
    for (int i = 0; i < 4; i++) {
      double *nb = realloc(b[i], cap * sizeof *nb);
      if (!nb)
        return dm_error_set(err, DM_ENOMEM, "out of memory");
      b[i] = nb;
      /* keep what was moved, so that a later failure frees it */
      if (i == 0)
        s->t = nb;
      else if (i == 1)
        s->q = nb;
      else if (i == 2)
        s->dp = nb;
      else
        s->lift = nb;
    }
    s->cap = cap;
  }
  s->t[s->n] = t;
  s->q[s->n] = v[0];
  s->dp[s->n] = v[1];
  s->lift[s->n] = s->n_out > 2 ? v[2] : 0.0;
  s->n++;
  return 0;
}

static int bench_measure(const bench_ctx *cx, bench_run *r, dm_error *err) {
  int rc = dm_hyst_width(r->q, r->dp, r->n, NULL, &r->h, err);
  if (rc)
    return dm_error_prefix(err, "the loop of --flow %s and --dp %s: ", cx->flow,
                           cx->dp);
  r->p_knee = dm_hyst_knee(r->q, r->dp, r->h.i_top + 1);
  if (isnan(r->p_knee))
    r->p_knee = -1;
  r->p_open = -1;
  if (cx->lift) {
    double ymax = 0;
    for (size_t k = 0; k <= r->h.i_top; k++)
      ymax = fmax(ymax, r->lift[k]);
    double level = cx->open_lift > 0 ? cx->open_lift : 0.01 * ymax;
    double p =
        ymax > 0 ? dm_hyst_first_crossing(r->dp, r->lift, r->h.i_top + 1, level)
                 : NAN;
    if (!isnan(p))
      r->p_open = p;
  }
  return 0;
}

static int bench_write_loop(const bench_ctx *cx, size_t k, dm_error *err) {
  const bench_run *r = &cx->runs[k];
  static const char *const cols[] = {"time [s]", "Q [m^3/s]", "dp [Pa]",
                                     "lift [m]", "branch"};
  char path[4096];
  snprintf(path, sizeof path, "%s/loop_%zu.csv", cx->dir, k + 1);
  dm_csv_writer *w = NULL;
  int rc = dm_csv_writer_open(&w, path, 5, cols, err);
  for (size_t i = 0; !rc && i < r->n; i++) {
    double row[5] = {r->t[i], r->q[i], r->dp[i], r->lift[i],
                     i <= r->h.i_top ? 1.0 : -1.0};
    rc = dm_csv_writer_row(w, row, err);
  }
  if (rc) {
    dm_csv_writer_abort(w);
    return rc;
  }
  return dm_csv_writer_close(w, err);
}

/* The model with the user's --set and the --over value (over_text NULL:
 * none), its flow input and outputs looked up; copies of it in a pool. */
static int bench_prepare(bench_ctx *cx, const char *over_text, size_t copies,
                         dm_sim_pool **out, dm_error *err) {
  const char *sets[BENCH_MAX_SETS + 1];
  char over[1200];
  size_t n_sets = 0;
  *out = NULL;
  for (size_t i = 0; i < cx->n_user_sets; i++)
    sets[n_sets++] = cx->user_sets[i];
  if (cx->over_key && over_text) {
    snprintf(over, sizeof over, "%s=%s", cx->over_key, over_text);
    sets[n_sets++] = over;
  }
  dm_sim *s;
  int rc = dm_sim_open(dm_builtin_register, cx->model, sets, n_sets, &s, err);
  if (rc)
    return rc;
  const char *paths[3] = {cx->flow, cx->dp, cx->lift};
  cx->n_out = cx->lift ? 3 : 2;
  rc = dm_sim_input(s, cx->input, &cx->h_input, err);
  for (int i = 0; !rc && i < cx->n_out; i++)
    rc = dm_sim_output(s, paths[i], &cx->h_out[i], err);
  if (rc) {
    dm_sim_close(s);
    return rc;
  }
  return dm_sim_pool_new(s, copies, out, err);
}

/* One run: the flow program 0, Qmax, 0, Qmax, ... 0 as a table, its
 * duration and sampling; the last up-and-down ramp is recorded. */
static int bench_sim(const bench_ctx *cx, dm_sim *sim, double qmax,
                     bench_rec *s, dm_sim_stats *st, dm_error *err) {
  size_t n = 2 * (size_t)cx->ramps + 1;
  double *t = malloc(n * sizeof *t), *q = malloc(n * sizeof *q);
  if (!t || !q) {
    free(t);
    free(q);
    return dm_error_set(err, DM_ENOMEM, "out of memory");
  }
  for (size_t k = 0; k < n; k++) {
    t[k] = (double)k * cx->t_ramp;
    q[k] = k % 2 ? qmax : 0.0;
  }
  double t0;
  dm_sim_get_time(sim, &t0, NULL, NULL);
  int rc = dm_sim_set_input(sim, cx->h_input, t, q, n, DM_SIM_LINEAR, 0, err);
  free(t);
  free(q);
  if (!rc)
    rc = dm_sim_set_time(sim, t0, 2.0 * cx->ramps * cx->t_ramp,
                         cx->t_ramp / 400, err);
  s->t_keep = 2.0 * (cx->ramps - 1) * cx->t_ramp * (1.0 - 1e-9);
  s->n_out = cx->n_out;
  if (!rc)
    rc =
        dm_sim_run(sim, cx->h_out, (size_t)cx->n_out, bench_sample, s, st, err);
  return rc;
}

static void bench_one(void *ctx, size_t k) {
  bench_ctx *cx = ctx;
  bench_run *r = &cx->runs[k];
  size_t a = k / cx->n_q;
  dm_error err = {0};
  bench_rec s = {0};
  dm_sim_stats st = {0};
  int rc = cx->prep_rc[a];
  if (rc)
    dm_error_set(&err, rc, "%s", cx->prep_msg[a]);
  else {
    dm_sim *sim = dm_sim_pool_take(cx->pools[a]);
    rc = bench_sim(cx, sim, r->qmax, &s, &st, &err);
    dm_sim_pool_give(cx->pools[a], sim);
  }
  r->t = s.t;
  r->q = s.q;
  r->dp = s.dp;
  r->lift = s.lift;
  r->n = s.n;
  if (!rc)
    rc = bench_measure(cx, r, &err);
  pthread_mutex_lock(&cx->lock);
  r->rc = rc;
  r->steps = st.steps;
  if (rc)
    snprintf(r->msg, sizeof r->msg, "%s", err.msg);
  /* stopped by Ctrl-C: not done, and not a failure of the model */
  r->done = !(rc == DM_EINTR || (rc && cli_stop));
  pthread_mutex_unlock(&cx->lock);
}

static int bench_ok(const bench_run *r) { return r->done && !r->rc; }

/* A label for run r: the --over value and the peak flow. */
static void bench_label(const bench_ctx *cx, const bench_run *r, char *buf,
                        size_t size) {
  snprintf(buf, size, "%s%s%s%sQmax %.4g %s", cx->over_key ? cx->over_key : "",
           cx->over_key ? " = " : "", cx->over_key ? r->over_text : "",
           cx->over_key ? ", " : "", r->qmax / cx->q_scale, cx->q_unit);
}

/* dpq.svg: every finished run's loop in l/min and bar, the rising branch
 * solid and labelled, the falling branch dashed in the same colour. */
static int bench_plot_loops(const bench_ctx *cx) {
  size_t n = 0;
  for (size_t k = 0; k < cx->n_runs; k++)
    n += bench_ok(&cx->runs[k]) ? cx->runs[k].n : 0;
  for (size_t j = 0; j < cx->n_data; j++)
    n += cx->data[j].n;
  double *x = malloc((n + 1) * sizeof *x), *y = malloc((n + 1) * sizeof *y);
  svg_series *sr = calloc(2 * cx->n_runs + cx->n_data + 1, sizeof *sr);
  char(*labels)[160] = calloc(cx->n_runs + cx->n_data + 1, sizeof *labels);
  int rc = x && y && sr && labels ? 0 : DM_ENOMEM;
  size_t ns = 0, at = 0;
  for (size_t k = 0; !rc && k < cx->n_runs; k++) {
    const bench_run *r = &cx->runs[k];
    if (!bench_ok(r))
      continue;
    for (size_t i = 0; i < r->n; i++) {
      x[at + i] = r->q[i] / cx->q_scale;
      y[at + i] = r->dp[i] * 1e-5;
    }
    bench_label(cx, r, labels[k], sizeof labels[k]);
    int color = (int)(ns / 2) + 1;
    size_t top = r->h.i_top;
    sr[ns++] = (svg_series){x + at, y + at, top + 1, labels[k], 0, 0, color};
    sr[ns++] =
        (svg_series){x + at + top, y + at + top, r->n - top, NULL, 0, 1, color};
    at += r->n;
  }
  /* each measured loop as dots, in the colour of the run nearest in peak
   * flow (of the first --over value) */
  for (size_t j = 0; !rc && j < cx->n_data; j++) {
    const dm_measured *d = &cx->data[j];
    size_t m = 0, step = d->n / 400 + 1; /* at most ~400 dots */
    for (size_t i = 0; i < d->n; i += step, m++) {
      x[at + m] = d->a[i] / cx->q_scale;
      y[at + m] = d->b[i] * 1e-5;
    }
    size_t near = 0;
    for (size_t b = 1; b < cx->n_q; b++)
      if (fabs(cx->runs[b].qmax - cx->data_h[j].q_max) <
          fabs(cx->runs[near].qmax - cx->data_h[j].q_max))
        near = b;
    const char *base = strrchr(d->path, '/');
    snprintf(labels[cx->n_runs + j], sizeof labels[0],
             "measured %s (Qmax %.3g %s)", base ? base + 1 : d->path,
             cx->data_h[j].q_max / cx->q_scale, cx->q_unit);
    sr[ns++] = (svg_series){x + at, y + at,       m, labels[cx->n_runs + j], 2,
                            0,      (int)near + 1};
    at += m;
  }
  char path[4096], ql[48];
  snprintf(path, sizeof path, "%s/dpq.svg", cx->dir);
  snprintf(ql, sizeof ql, "flow [%s]", cx->q_unit);
  if (!rc)
    rc = svg_plot_file(path, "dp-Q loops (solid: rising flow, dashed: falling)",
                       ql, "pressure drop [bar]", sr, ns, 720, 480);
  free(x);
  free(y);
  free(sr);
  free(labels);
  return rc;
}

/* h.svg: H against the number the --over value starts with, one series
 * per peak flow (only with --over). */
static int bench_plot_h(const bench_ctx *cx, size_t n_over, size_t n_q) {
  double *x = calloc(cx->n_runs + 1, sizeof *x);
  double *y = calloc(cx->n_runs + 1, sizeof *y);
  svg_series *sr = calloc(n_q + 1, sizeof *sr);
  char(*labels)[64] = calloc(n_q + 1, sizeof *labels);
  int rc = x && y && sr && labels ? 0 : DM_ENOMEM;
  size_t ns = 0;
  for (size_t b = 0; !rc && b < n_q; b++) {
    size_t m = 0;
    double *xs = x + b * n_over, *ys = y + b * n_over;
    for (size_t a = 0; a < n_over; a++) {
      const bench_run *r = &cx->runs[a * n_q + b];
      if (bench_ok(r)) {
        xs[m] = atof(r->over_text);
        ys[m++] = r->h.H;
      }
    }
    if (!m)
      continue;
    snprintf(labels[b], sizeof labels[b], "Qmax %.4g %s",
             cx->runs[b].qmax / cx->q_scale, cx->q_unit);
    /* colours after the runs' on dpq.svg: none means two things */
    sr[ns++] =
        (svg_series){xs, ys, m, labels[b], 1, 0, (int)(cx->n_runs + b) + 1};
  }
  char path[4096], xl[CLI_MAX_PATH + 32];
  snprintf(path, sizeof path, "%s/h.svg", cx->dir);
  snprintf(xl, sizeof xl, "%s (as written)", cx->over_key);
  if (!rc)
    rc = svg_plot_file(path, "Hysteresis width H (paper Eq. 5)", xl, "H [%]",
                       sr, ns, 720, 400);
  free(x);
  free(y);
  free(sr);
  free(labels);
  return rc;
}

/* The model's p_max and H at each measured file's peak flow: over the
 * peak flows run (of the first --over value), interpolated linearly. */
static void bench_data_eval(bench_ctx *cx) {
  double *q = malloc((3 * cx->n_q + 1) * sizeof *q);
  double *p = q ? q + cx->n_q : NULL, *hh = q ? p + cx->n_q : NULL;
  size_t m = 0;
  for (size_t j = 0; j < cx->n_data; j++)
    cx->data_model[j][0] = cx->data_model[j][1] = NAN;
  if (!q)
    return;
  for (size_t b = 0; b < cx->n_q; b++) {
    const bench_run *r = &cx->runs[b];
    if (!r->done || r->rc)
      continue;
    q[m] = r->qmax;
    p[m] = r->h.p_max;
    hh[m++] = r->h.H;
  }
  for (size_t j = 0; j < cx->n_data; j++) {
    cx->data_model[j][0] = dm_measured_curve_at(q, p, m, cx->data_h[j].q_max);
    cx->data_model[j][1] = dm_measured_curve_at(q, hh, m, cx->data_h[j].q_max);
  }
  free(q);
}

static void bench_data_free(bench_ctx *cx) {
  for (size_t j = 0; j < cx->n_data; j++)
    dm_measured_free(&cx->data[j]);
}

/* DIR/data.csv: per measured file its peak flow, p_max and H measured
 * and the model's there, the deviations model - measured (p_max also in
 * % of the measured; H in points of %); in_range 0 where the peak flows
 * run do not reach the file's (the model's columns then 0). */
static int bench_data_write(const bench_ctx *cx, dm_error *err) {
  static const char *const cols[] = {"file",
                                     "Qmax [m^3/s]",
                                     "p_max_measured [Pa]",
                                     "p_max_model [Pa]",
                                     "dev_p_max [Pa]",
                                     "dev_p_max [%]",
                                     "H_measured [%]",
                                     "H_model [%]",
                                     "dev_H [%]",
                                     "in_range"};
  char path[4096];
  snprintf(path, sizeof path, "%s/data.csv", cx->dir);
  dm_csv_writer *w = NULL;
  int rc = dm_csv_writer_open(&w, path, 10, cols, err);
  for (size_t j = 0; !rc && j < cx->n_data; j++) {
    const dm_hyst *h = &cx->data_h[j];
    double mp = cx->data_model[j][0], mh = cx->data_model[j][1];
    int in = isfinite(mp) && isfinite(mh);
    double row[10] = {(double)(j + 1),
                      h->q_max,
                      h->p_max,
                      in ? mp : 0.0,
                      in ? mp - h->p_max : 0.0,
                      in ? 100.0 * (mp - h->p_max) / h->p_max : 0.0,
                      h->H,
                      in ? mh : 0.0,
                      in ? mh - h->H : 0.0,
                      in};
    rc = dm_csv_writer_row(w, row, err);
  }
  if (!rc)
    return dm_csv_writer_close(w, err);
  dm_csv_writer_abort(w);
  return rc;
}

static int bench_report(const bench_ctx *cx, size_t n_over, size_t n_q) {
  int rc = bench_plot_loops(cx);
  if (!rc && cx->over_key)
    rc = bench_plot_h(cx, n_over, n_q);
  if (rc)
    return rc;
  const char *svgs[] = {"dpq.svg", "h.svg"};
  dm_file *h;
  FILE *f = svg_report_open(cx->dir, "bench", cx->model, svgs,
                            cx->over_key ? 2 : 1, &h);
  if (!f)
    return DM_EIO;
  svg_report_meta(f, cx->model, cx->user_sets, cx->n_user_sets, cx->over_key);
  fprintf(f,
          "<p>H = max(p_up - p_down) / p_max &times; 100 %% at equal flow "
          "(5..95 %% of Qmax), last of %d ramp(s) of %g s each way; opening "
          "pressure: the pressure drop where the lift first reaches %s; "
          "knee: where the rising branch lies farthest above the diagonal of "
          "its scaled dp-Q box.</p>\n"
          "<table border=\"1\" cellpadding=\"3\"><tr><th>run</th><th>",
          cx->ramps, cx->t_ramp,
          cx->open_lift > 0 ? "--open-lift" : "1 % of its largest value");
  cli_xml_escape(f, cx->over_key ? cx->over_key : "");
  fprintf(f,
          "</th><th>Qmax [%s]</th><th>H [%%]</th><th>opening pressure "
          "[bar]</th><th>knee [bar]</th><th>p_max [bar]</th><th>loop area "
          "[W]</th><th>steps</th></tr>\n",
          cx->q_unit);
  for (size_t k = 0; k < cx->n_runs; k++) {
    const bench_run *r = &cx->runs[k];
    if (!r->done)
      continue;
    fprintf(f, "<tr><td>%zu</td><td>", k + 1);
    cli_xml_escape(f, r->over_text);
    fprintf(f, "</td><td>%.4g</td>", r->qmax / cx->q_scale);
    if (r->rc) {
      fputs("<td colspan=\"6\">failed: ", f);
      cli_xml_escape(f, r->msg);
      fputs("</td></tr>\n", f);
    } else {
      fprintf(f, "<td>%.3f</td>", r->h.H);
      double ps[2] = {r->p_open, r->p_knee};
      for (int i = 0; i < 2; i++)
        fprintf(f, ps[i] < 0 ? "<td>-</td>" : "<td>%.2f</td>", ps[i] * 1e-5);
      fprintf(f, "<td>%.2f</td><td>%.3g</td><td>%ld</td></tr>\n",
              r->h.p_max * 1e-5, r->h.area, r->steps);
    }
  }
  fputs("</table>\n", f);
  if (cx->n_data) {
    fprintf(f,
            "<h2>Measured (--data)</h2>\n<p>Each file's peak pressure drop and "
            "H against the model's at the same peak flow (interpolated between "
            "the peak flows run); deviation = model - measured.</p>\n"
            "<table border=\"1\" cellpadding=\"3\"><tr><th>file</th><th>Qmax "
            "[%s]</th><th>p_max measured [bar]</th><th>p_max model "
            "[bar]</th><th>deviation [bar]</th><th>deviation [%%]</th><th>H "
            "measured [%%]</th><th>H model [%%]</th></tr>\n",
            cx->q_unit);
    for (size_t j = 0; j < cx->n_data; j++) {
      const dm_hyst *dh = &cx->data_h[j];
      double mp = cx->data_model[j][0], mh = cx->data_model[j][1];
      fputs("<tr><td>", f);
      cli_xml_escape(f, cx->data[j].path);
      fprintf(f, "</td><td>%.4g</td><td>%.2f</td>", dh->q_max / cx->q_scale,
              dh->p_max * 1e-5);
      if (isfinite(mp) && isfinite(mh))
        fprintf(f,
                "<td>%.2f</td><td>%.2f</td><td>%.1f</td><td>%.2f</td>"
                "<td>%.2f</td></tr>\n",
                mp * 1e-5, (mp - dh->p_max) * 1e-5,
                100.0 * (mp - dh->p_max) / dh->p_max, dh->H, mh);
      else
        fprintf(f,
                "<td colspan=\"3\">outside the peak flows run</td><td>%.2f"
                "</td><td>-</td></tr>\n",
                dh->H);
    }
    fputs("</table>\n", f);
  }
  return svg_report_close(h, f);
}

static int bench_write_table(const bench_ctx *cx, size_t *done, size_t *failed,
                             dm_error *err) {
  char path[4096];
  snprintf(path, sizeof path, "%s/bench.csv", cx->dir);
  static const char *const cols[] = {
      "run",        "over",        "Qmax [m^3/s]",
      "H [%]",      "p_open [Pa]", "p_knee [Pa]",
      "p_max [Pa]", "area [W]",    "Q_at_H [m^3/s]",
      "steps",      "ok"};
  dm_csv_writer *w = NULL;
  int rc = dm_csv_writer_open(&w, path, 11, cols, err);
  for (size_t k = 0; !rc && k < cx->n_runs; k++) {
    const bench_run *r = &cx->runs[k];
    if (!r->done)
      continue;
    (*done)++;
    int ok = !r->rc;
    if (!ok) {
      (*failed)++;
      fprintf(stderr, "damper bench: run %zu (Qmax = %g %s%s%s) failed: %s\n",
              k + 1, r->qmax / cx->q_scale, cx->q_unit,
              cx->over_key ? ", " : "", cx->over_key ? r->over_text : "",
              r->msg);
    }
    double row[11] = {(double)(k + 1),
                      cx->over_key ? atof(r->over_text) : 0.0,
                      r->qmax,
                      ok ? r->h.H : 0.0,
                      ok ? r->p_open : -1.0,
                      ok ? r->p_knee : -1.0,
                      ok ? r->h.p_max : 0.0,
                      ok ? r->h.area : 0.0,
                      ok ? r->h.q_at : 0.0,
                      (double)r->steps,
                      ok ? 1.0 : 0.0};
    rc = dm_csv_writer_row(w, row, err);
  }
  if (w && !rc && cli_stop) {
    char note[256];
    snprintf(note, sizeof note,
             "partial: interrupted by %s; %zu of %zu runs done",
             cli_signal_name((int)cli_stop), *done, cx->n_runs);
    rc = dm_csv_writer_note(w, note, err);
  }
  if (w && !rc)
    return dm_csv_writer_close(w, err);
  if (w)
    dm_csv_writer_abort(w);
  return rc;
}

/* The summary on stdout: the runs' table and the measured files', the
 * flows in the unit of the plots and the page (cx->q_unit). */
static void bench_print(const bench_ctx *cx, const double *qs, size_t n_q) {
  char qh[32];
  snprintf(qh, sizeof qh, "Qmax [%s]", cx->q_unit);
  cli_values_print(stdout, "peak flows", qs, n_q, 1.0 / cx->q_scale,
                   cx->q_unit);
  printf("%-12s %12s %9s %13s %11s %12s %10s\n",
         cx->over_key ? cx->over_key : "", qh, "H [%]", "p_open [bar]",
         "knee [bar]", "p_max [bar]", "area [W]");
  for (size_t k = 0; k < cx->n_runs; k++) {
    const bench_run *r = &cx->runs[k];
    if (bench_ok(r))
      printf(
          "%-12s %12g %9.3f %13.2f %11.2f %12.2f %10.4g\n", r->over_text,
          r->qmax / cx->q_scale, r->h.H, r->p_open < 0 ? NAN : r->p_open * 1e-5,
          r->p_knee < 0 ? NAN : r->p_knee * 1e-5, r->h.p_max * 1e-5, r->h.area);
  }
  if (cx->n_data)
    printf("measured (--data, wrote data.csv): dev = model - measured\n"
           "%-24s %12s %13s %13s %9s %7s %9s %9s\n",
           "file", qh, "p_max meas.", "p_max model", "dev [bar]", "dev %",
           "H meas.", "H model");
  for (size_t j = 0; j < cx->n_data; j++) {
    const dm_hyst *dh = &cx->data_h[j];
    double mp = cx->data_model[j][0], mh = cx->data_model[j][1];
    const char *base = strrchr(cx->data[j].path, '/');
    base = base ? base + 1 : cx->data[j].path;
    if (isfinite(mp) && isfinite(mh))
      printf("%-24.24s %12.4g %13.2f %13.2f %9.2f %7.1f %9.3f %9.3f\n", base,
             dh->q_max / cx->q_scale, dh->p_max * 1e-5, mp * 1e-5,
             (mp - dh->p_max) * 1e-5, 100.0 * (mp - dh->p_max) / dh->p_max,
             dh->H, mh);
    else
      printf("%-24.24s %12.4g %13.2f %13s %9s %7s %9.3f %9s\n", base,
             dh->q_max / cx->q_scale, dh->p_max * 1e-5, "-", "-", "-", dh->H,
             "-");
  }
}

/* A positive quantity of the given unit, or a usage error naming it. */
static int bench_quantity(const char *opt, const char *text, const char *unit,
                          double *v) {
  dm_error err = {0};
  if (dm_units_convert(text, unit, v, &err) || !(*v > 0)) {
    fprintf(stderr, "damper bench: %s: %s\n", opt,
            err.msg[0] ? err.msg : "must be positive");
    return DM_EUSAGE;
  }
  return 0;
}

/* A bare peak flow above this is a mistake for l/min (30 means
 * 30 m^3/s). */
#define BENCH_BARE_MAX_Q 0.01

int cli_bench(int argc, char **argv) {
  bench_ctx cx = {.input = "pump.Q",
                  .flow = "pump.Q",
                  .dp = "valve.dp",
                  .lift = "valve.lift",
                  .dir = ".",
                  .t_ramp = 2.0,
                  .ramps = 1};
  const char *qlist = "30 l/min", *over = NULL;
  const char *data_paths[BENCH_MAX_DATA];
  int qmax_given = 0, ramp_given = 0;
  long jobs = sysconf(_SC_NPROCESSORS_ONLN);
  dm_error aerr = {0};
  int jr;
  for (int i = 1; i < argc; i++) {
    const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
    if (v &&
        (strcmp(a, "--input") == 0 || strcmp(a, "--flow") == 0 ||
         strcmp(a, "--dp") == 0 ||
         (strcmp(a, "--lift") == 0 && strcmp(v, "none") != 0)) &&
        cli_path_parse(a, v, &aerr))
      return cli_usage_error("bench", &aerr);
    if (cli_is_help(a)) {
      fputs(bench_usage, stdout);
      return 0;
    } else if (v && strcmp(a, "--input") == 0) {
      cx.input = argv[++i];
    } else if (v && strcmp(a, "--flow") == 0) {
      cx.flow = argv[++i];
    } else if (v && strcmp(a, "--dp") == 0) {
      cx.dp = argv[++i];
    } else if (v && strcmp(a, "--lift") == 0) {
      cx.lift = strcmp(v, "none") == 0 ? NULL : v;
      i++;
    } else if (v && strcmp(a, "--set") == 0) {
      if (cx.n_user_sets == BENCH_MAX_SETS) {
        fprintf(stderr, "damper bench: more than %d --set\n", BENCH_MAX_SETS);
        return DM_EUSAGE;
      }
      cx.user_sets[cx.n_user_sets++] = argv[++i];
    } else if (v && strcmp(a, "--qmax") == 0) {
      qlist = argv[++i];
      qmax_given = 1;
    } else if (v && strcmp(a, "--data") == 0) {
      if (cx.n_data == BENCH_MAX_DATA) {
        fprintf(stderr, "damper bench: more than %d --data\n", BENCH_MAX_DATA);
        return DM_EUSAGE;
      }
      data_paths[cx.n_data++] = argv[++i];
    } else if (v && strcmp(a, "--over") == 0) {
      over = argv[++i];
    } else if (v && strcmp(a, "-o") == 0) {
      cx.dir = argv[++i];
    } else if ((jr = cli_jobs_parse(argc, argv, &i, &jobs, &aerr)) != 0) {
      if (jr < 0)
        return cli_usage_error("bench", &aerr);
    } else if (v && strcmp(a, "--ramps") == 0) {
      long r;
      if (cli_count_parse(a, argv[++i], 1, 50, &r, &aerr))
        return cli_usage_error("bench", &aerr);
      cx.ramps = (int)r;
    } else if (v && strcmp(a, "--ramp-time") == 0) {
      if (bench_quantity(a, argv[++i], "s", &cx.t_ramp))
        return DM_EUSAGE;
      ramp_given = 1;
    } else if (v && strcmp(a, "--open-lift") == 0) {
      /* a bare number is m, refused above 1 cm (0.05 is mm) */
      if (cli_quantity_parse(a, argv[++i], "m", 0.01, "0.05 mm", &cx.open_lift,
                             &aerr))
        return cli_usage_error("bench", &aerr);
      if (!(cx.open_lift > 0)) {
        fprintf(stderr, "damper bench: --open-lift: must be positive\n");
        return DM_EUSAGE;
      }
    } else if (a[0] == '-' || cx.model) {
      fprintf(stderr, "damper bench: unexpected argument '%s'\n\n%s", a,
              bench_usage);
      return DM_EUSAGE;
    } else {
      cx.model = a;
    }
  }
  if (!cx.model || cx.ramps < 1 || cx.ramps > 50 || jobs < 1 ||
      !strchr(cx.input, '.')) {
    fputs(bench_usage, stderr);
    return DM_EUSAGE;
  }
  /* From here every exit goes through `out`, which frees what was taken
   * (each pointer NULL until it is). */
  int rc = 0, stopped = 0;
  double *qs = NULL;
  size_t n_q = 0, n_over = 1, failed = 0;
  char *over_key = NULL, **over_vals = NULL;
  pthread_mutex_init(&cx.lock, NULL);
  /* the measured loops, reduced as the model's are */
  for (size_t j = 0; j < cx.n_data; j++) {
    dm_error err = {0};
    rc = dm_measured_load(data_paths[j], DM_MEAS_BENCH, NULL, NULL, &cx.data[j],
                          &err);
    if (!rc && (rc = dm_hyst_width(cx.data[j].a, cx.data[j].b, cx.data[j].n,
                                   NULL, &cx.data_h[j], &err)))
      dm_error_prefix(&err, "--data %s: ", data_paths[j]);
    if (rc) {
      cx.n_data = j + 1;
      rc = cli_fail(&err);
      goto out;
    }
  }
  if (cx.n_data && !ramp_given) {
    const dm_measured *d = &cx.data[0];
    cx.t_ramp = d->t[cx.data_h[0].i_top] - d->t[0];
  }
  /* Peak flows with units; bare numbers are m^3/s, up to 0.01 (600 l/min);
   * with --data and no --qmax, the files' peak flows. */
  cli_display_unit(qmax_given ? qlist : NULL, "m^3/s", "l/min", cx.q_unit,
                   sizeof cx.q_unit, &cx.q_scale);
  if (cx.n_data && !qmax_given) {
    n_q = cx.n_data;
    if (!(qs = malloc(n_q * sizeof *qs))) {
      rc = DM_ENOMEM;
      goto out;
    }
    for (size_t j = 0; j < n_q; j++)
      qs[j] = cx.data_h[j].q_max;
  } else if (cli_numbers_parse("--qmax", qlist, "m^3/s", BENCH_BARE_MAX_Q,
                               "30,60 l/min", &qs, &n_q, &aerr)) {
    rc = cli_usage_error("bench", &aerr);
    goto out;
  }
  for (size_t b = 0; b < n_q; b++)
    if (!(qs[b] > 0)) {
      fprintf(stderr, "damper bench: --qmax: %g m^3/s is not positive\n",
              qs[b]);
      rc = DM_EUSAGE;
      goto out;
    }
  char *no_over[1] = {NULL};
  char **overs = no_over;
  if (over) {
    if (cli_over_parse("--over", over, &over_key, &over_vals, &n_over, &aerr)) {
      rc = cli_usage_error("bench", &aerr);
      goto out;
    }
    cx.over_key = over_key;
    overs = over_vals;
  }
  if (n_over * n_q > CLI_MAX_RUNS) {
    fprintf(stderr,
            "damper bench: %zu peak flows x %zu --over values = %zu runs, at "
            "most %d are allowed\n",
            n_q, n_over, n_over * n_q, CLI_MAX_RUNS);
    rc = DM_EUSAGE;
    goto out;
  }
  cx.n_runs = n_over * n_q;
  cx.runs = calloc(cx.n_runs, sizeof *cx.runs);
  /* The output directory, the model, the flow input and the output paths
   * checked once, before any run: a mistake there would fail every run
   * the same way. */
  cx.n_q = n_q;
  cx.pools = calloc(n_over, sizeof *cx.pools);
  cx.prep_rc = calloc(n_over, sizeof *cx.prep_rc);
  cx.prep_msg = calloc(n_over, sizeof *cx.prep_msg);
  if (!cx.runs || !cx.pools || !cx.prep_rc || !cx.prep_msg) {
    rc = DM_ENOMEM;
    goto out;
  }
  for (size_t a = 0; a < n_over; a++)
    for (size_t b = 0; b < n_q; b++) {
      bench_run *r = &cx.runs[a * n_q + b];
      r->qmax = qs[b];
      snprintf(r->over_text, sizeof r->over_text, "%s",
               overs[a] ? overs[a] : "");
    }
  size_t copies = (size_t)jobs < n_q ? (size_t)jobs : n_q;
  dm_error err = {0};
  {
    /* without --over: the one preparation is the check, and kept */
    dm_sim_pool *p0;
    if ((rc = bench_prepare(&cx, NULL, cx.over_key ? 1 : copies, &p0, &err))) {
      rc = cli_fail(&err);
      goto out;
    }
    if (cx.over_key)
      dm_sim_pool_free(p0);
    else
      cx.pools[0] = p0;
  }
  /* DIR (created if missing) and its files checked before any run: the
   * model and the data files must not be among the outputs */
  static const char *const set[] = {"loop_*.csv",  "bench.csv", "dpq.svg",
                                    "dpq.csv",     "h.svg",     "h.csv",
                                    "report.html", "data.csv",  NULL};
  const char *extra[1 + BENCH_MAX_DATA] = {cx.model};
  for (size_t j = 0; j < cx.n_data; j++)
    extra[1 + j] = data_paths[j];
  cli_resdir rd = {.extra = extra, .n_extra = 1 + cx.n_data};
  if (cli_resdir_begin(&rd, cx.dir, "bench", set, 0, &err)) {
    rc = cli_fail(&err);
    goto out;
  }
  for (size_t a = 0; cx.over_key && a < n_over && !cli_stop; a++) {
    dm_error perr = {0};
    cx.prep_rc[a] = bench_prepare(&cx, cx.runs[a * n_q].over_text, copies,
                                  &cx.pools[a], &perr);
    snprintf(cx.prep_msg[a], sizeof cx.prep_msg[a], "%s", perr.msg);
  }
  stopped = cli_parallel(cx.n_runs, jobs, bench_one, &cx);
  bench_data_eval(&cx);
  /* The new set replaces the old one from here, marked incomplete until
   * every file is written; rows in run order, whatever the number of
   * threads. */
  size_t done = 0;
  rc = cli_resdir_mark(&rd, &err);
  for (size_t k = 0; !rc && k < cx.n_runs; k++)
    if (bench_ok(&cx.runs[k]))
      rc = bench_write_loop(&cx, k, &err);
  if (!rc)
    rc = bench_write_table(&cx, &done, &failed, &err);
  if (!rc && cx.n_data)
    rc = bench_data_write(&cx, &err);
  if (!rc && (rc = bench_report(&cx, n_over, n_q)))
    dm_error_set(&err, rc, "%s: cannot write the plots and report", cx.dir);
  if (!rc)
    rc = cli_resdir_commit(&rd, &err);
  if (rc) {
    fprintf(stderr, "damper: %s\n", err.msg);
    goto out;
  }
  printf("%zu of %zu runs done, %zu failed; wrote %s/bench.csv, dpq.svg%s "
         "and report.html\n",
         done, cx.n_runs, failed, cx.dir, cx.over_key ? ", h.svg" : "");
  bench_print(&cx, qs, n_q);
out:
  for (size_t k = 0; cx.runs && k < cx.n_runs; k++) {
    free(cx.runs[k].t);
    free(cx.runs[k].q);
    free(cx.runs[k].dp);
    free(cx.runs[k].lift);
  }
  free(cx.runs);
  for (size_t a = 0; cx.pools && a < n_over; a++)
    dm_sim_pool_free(cx.pools[a]);
  free(cx.pools);
  free(cx.prep_rc);
  free(cx.prep_msg);
  free(qs);
  bench_data_free(&cx);
  free(over_key);
  free(over_vals);
  pthread_mutex_destroy(&cx.lock);
  if (rc)
    return rc;
  if (stopped)
    return 130;
  return failed ? DM_ESOLVER : 0;
}

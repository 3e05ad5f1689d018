/* damper bench: the isolated-valve flow-stand program (the shim-valve
 * paper's test). Each run ramps the model's flow input 0 -> Qmax -> 0,
 * records the pressure drop against the flow and measures the loop of the
 * last ramp: hysteresis width H (paper Eq. 5, dm_hyst_width), opening
 * pressure, peak pressure, loop area. The runs are analysis/dm_bench.h's,
 * on threads; this file parses the arguments and writes the results. */
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"
#include "cli_resdir.h"
#include "cli_svg.h"
#include "dm_bench.h"
#include "dm_csv.h"
#include "dm_hyst.h"
#include "dm_measured.h"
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

typedef struct bench_ctx {
  dm_bench bn; /* the runs (analysis/dm_bench.h) */
  const char *dir;
  const char *user_sets[BENCH_MAX_SETS]; /* --set */
  size_t n_user_sets;
  /* the flow unit of the plots and the page: the one --qmax was given in
   * (l/min if none), flow = SI / q_scale */
  char q_unit[16];
  double q_scale;
  /* --data: the measured loops, their H and p_max, and the model's at
   * their peak flows (NaN outside the peak flows run) */
  size_t n_data;
  dm_measured data[BENCH_MAX_DATA];
  dm_hyst data_h[BENCH_MAX_DATA];
  double data_model[BENCH_MAX_DATA][2]; /* p_max, H */
} bench_ctx;

static int bench_write_loop(const bench_ctx *cx, size_t k, dm_error *err) {
  const dm_bench_run *r = &cx->bn.runs[k];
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

static int bench_ok(const dm_bench_run *r) { return r->done && !r->rc; }

/* A label for run r: the --over value and the peak flow. */
static void bench_label(const bench_ctx *cx, const dm_bench_run *r, char *buf,
                        size_t size) {
  snprintf(buf, size, "%s%s%s%sQmax %.4g %s",
           cx->bn.over_key ? cx->bn.over_key : "", cx->bn.over_key ? " = " : "",
           cx->bn.over_key ? r->over_text : "", cx->bn.over_key ? ", " : "",
           r->qmax / cx->q_scale, cx->q_unit);
}

/* dpq.svg: every finished run's loop in l/min and bar, the rising branch
 * solid and labelled, the falling branch dashed in the same colour. */
static int bench_plot_loops(const bench_ctx *cx) {
  size_t n = 0;
  for (size_t k = 0; k < cx->bn.n_runs; k++)
    n += bench_ok(&cx->bn.runs[k]) ? cx->bn.runs[k].n : 0;
  for (size_t j = 0; j < cx->n_data; j++)
    n += cx->data[j].n;
  double *x = malloc((n + 1) * sizeof *x), *y = malloc((n + 1) * sizeof *y);
  svg_series *sr = calloc(2 * cx->bn.n_runs + cx->n_data + 1, sizeof *sr);
  char(*labels)[160] = calloc(cx->bn.n_runs + cx->n_data + 1, sizeof *labels);
  int rc = x && y && sr && labels ? 0 : DM_ENOMEM;
  size_t ns = 0, at = 0;
  for (size_t k = 0; !rc && k < cx->bn.n_runs; k++) {
    const dm_bench_run *r = &cx->bn.runs[k];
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
    for (size_t b = 1; b < cx->bn.n_q; b++)
      if (fabs(cx->bn.runs[b].qmax - cx->data_h[j].q_max) <
          fabs(cx->bn.runs[near].qmax - cx->data_h[j].q_max))
        near = b;
    const char *base = strrchr(d->path, '/');
    snprintf(labels[cx->bn.n_runs + j], sizeof labels[0],
             "measured %s (Qmax %.3g %s)", base ? base + 1 : d->path,
             cx->data_h[j].q_max / cx->q_scale, cx->q_unit);
    sr[ns++] = (svg_series){
        x + at, y + at, m, labels[cx->bn.n_runs + j], 2, 0, (int)near + 1};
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
  double *x = calloc(cx->bn.n_runs + 1, sizeof *x);
  double *y = calloc(cx->bn.n_runs + 1, sizeof *y);
  svg_series *sr = calloc(n_q + 1, sizeof *sr);
  char(*labels)[64] = calloc(n_q + 1, sizeof *labels);
  int rc = x && y && sr && labels ? 0 : DM_ENOMEM;
  size_t ns = 0;
  for (size_t b = 0; !rc && b < n_q; b++) {
    size_t m = 0;
    double *xs = x + b * n_over, *ys = y + b * n_over;
    for (size_t a = 0; a < n_over; a++) {
      const dm_bench_run *r = &cx->bn.runs[a * n_q + b];
      if (bench_ok(r)) {
        xs[m] = atof(r->over_text);
        ys[m++] = r->h.H;
      }
    }
    if (!m)
      continue;
    snprintf(labels[b], sizeof labels[b], "Qmax %.4g %s",
             cx->bn.runs[b].qmax / cx->q_scale, cx->q_unit);
    /* colours after the runs' on dpq.svg: none means two things */
    sr[ns++] =
        (svg_series){xs, ys, m, labels[b], 1, 0, (int)(cx->bn.n_runs + b) + 1};
  }
  char path[4096], xl[CLI_MAX_PATH + 32];
  snprintf(path, sizeof path, "%s/h.svg", cx->dir);
  snprintf(xl, sizeof xl, "%s (as written)", cx->bn.over_key);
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
  double *q = malloc((3 * cx->bn.n_q + 1) * sizeof *q);
  double *p = q ? q + cx->bn.n_q : NULL, *hh = q ? p + cx->bn.n_q : NULL;
  size_t m = 0;
  for (size_t j = 0; j < cx->n_data; j++)
    cx->data_model[j][0] = cx->data_model[j][1] = NAN;
  if (!q)
    return;
  for (size_t b = 0; b < cx->bn.n_q; b++) {
    const dm_bench_run *r = &cx->bn.runs[b];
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
  if (!rc && cx->bn.over_key)
    rc = bench_plot_h(cx, n_over, n_q);
  if (rc)
    return rc;
  const char *svgs[] = {"dpq.svg", "h.svg"};
  dm_file *h;
  FILE *f = svg_report_open(cx->dir, "bench", cx->bn.model, svgs,
                            cx->bn.over_key ? 2 : 1, &h);
  if (!f)
    return DM_EIO;
  svg_report_meta(f, cx->bn.model, cx->user_sets, cx->n_user_sets,
                  cx->bn.over_key);
  fprintf(f,
          "<p>H = max(p_up - p_down) / p_max &times; 100 %% at equal flow "
          "(5..95 %% of Qmax), last of %d ramp(s) of %g s each way; opening "
          "pressure: the pressure drop where the lift first reaches %s; "
          "knee: where the rising branch lies farthest above the diagonal of "
          "its scaled dp-Q box.</p>\n"
          "<table border=\"1\" cellpadding=\"3\"><tr><th>run</th><th>",
          cx->bn.ramps, cx->bn.t_ramp,
          cx->bn.open_lift > 0 ? "--open-lift" : "1 % of its largest value");
  cli_xml_escape(f, cx->bn.over_key ? cx->bn.over_key : "");
  fprintf(f,
          "</th><th>Qmax [%s]</th><th>H [%%]</th><th>opening pressure "
          "[bar]</th><th>knee [bar]</th><th>p_max [bar]</th><th>loop area "
          "[W]</th><th>steps</th></tr>\n",
          cx->q_unit);
  for (size_t k = 0; k < cx->bn.n_runs; k++) {
    const dm_bench_run *r = &cx->bn.runs[k];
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
  for (size_t k = 0; !rc && k < cx->bn.n_runs; k++) {
    const dm_bench_run *r = &cx->bn.runs[k];
    if (!r->done)
      continue;
    (*done)++;
    int ok = !r->rc;
    if (!ok) {
      (*failed)++;
      fprintf(stderr, "damper bench: run %zu (Qmax = %g %s%s%s) failed: %s\n",
              k + 1, r->qmax / cx->q_scale, cx->q_unit,
              cx->bn.over_key ? ", " : "", cx->bn.over_key ? r->over_text : "",
              r->msg);
    }
    double row[11] = {(double)(k + 1),
                      cx->bn.over_key ? atof(r->over_text) : 0.0,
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
             cli_signal_name((int)cli_stop), *done, cx->bn.n_runs);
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
         cx->bn.over_key ? cx->bn.over_key : "", qh, "H [%]", "p_open [bar]",
         "knee [bar]", "p_max [bar]", "area [W]");
  for (size_t k = 0; k < cx->bn.n_runs; k++) {
    const dm_bench_run *r = &cx->bn.runs[k];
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
  bench_ctx cx = {.bn = {.input = "pump.Q",
                         .flow = "pump.Q",
                         .dp = "valve.dp",
                         .lift = "valve.lift",
                         .t_ramp = 2.0,
                         .ramps = 1,
                         .stop = &cli_stop},
                  .dir = "."};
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
      cx.bn.input = argv[++i];
    } else if (v && strcmp(a, "--flow") == 0) {
      cx.bn.flow = argv[++i];
    } else if (v && strcmp(a, "--dp") == 0) {
      cx.bn.dp = argv[++i];
    } else if (v && strcmp(a, "--lift") == 0) {
      cx.bn.lift = strcmp(v, "none") == 0 ? NULL : v;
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
      cx.bn.ramps = (int)r;
    } else if (v && strcmp(a, "--ramp-time") == 0) {
      if (bench_quantity(a, argv[++i], "s", &cx.bn.t_ramp))
        return DM_EUSAGE;
      ramp_given = 1;
    } else if (v && strcmp(a, "--open-lift") == 0) {
      /* a bare number is m, refused above 1 cm (0.05 is mm) */
      if (cli_quantity_parse(a, argv[++i], "m", 0.01, "0.05 mm",
                             &cx.bn.open_lift, &aerr))
        return cli_usage_error("bench", &aerr);
      if (!(cx.bn.open_lift > 0)) {
        fprintf(stderr, "damper bench: --open-lift: must be positive\n");
        return DM_EUSAGE;
      }
    } else if (a[0] == '-' || cx.bn.model) {
      fprintf(stderr, "damper bench: unexpected argument '%s'\n\n%s", a,
              bench_usage);
      return DM_EUSAGE;
    } else {
      cx.bn.model = a;
    }
  }
  if (!cx.bn.model || cx.bn.ramps < 1 || cx.bn.ramps > 50 || jobs < 1 ||
      !strchr(cx.bn.input, '.')) {
    fputs(bench_usage, stderr);
    return DM_EUSAGE;
  }
  /* From here every exit goes through `out`, which frees what was taken
   * (each pointer NULL until it is). */
  int rc = 0, stopped = 0;
  double *qs = NULL;
  size_t n_q = 0, n_over = 1, failed = 0;
  char *over_key = NULL, **over_vals = NULL;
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
    cx.bn.t_ramp = d->t[cx.data_h[0].i_top] - d->t[0];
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
    cx.bn.over_key = over_key;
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
  cx.bn.sets = cx.user_sets;
  cx.bn.n_sets = cx.n_user_sets;
  dm_error err = {0};
  if ((rc = dm_bench_setup(&cx.bn, qs, n_q, (const char *const *)overs, n_over,
                           &err)))
    goto out;
  /* The output directory, the model, the flow input and the output paths
   * checked once, before any run: a mistake there would fail every run
   * the same way. */
  if ((rc = dm_bench_check(&cx.bn, (size_t)jobs, &err))) {
    rc = cli_fail(&err);
    goto out;
  }
  /* DIR (created if missing) and its files checked before any run: the
   * model and the data files must not be among the outputs */
  static const char *const set[] = {"loop_*.csv",  "bench.csv", "dpq.svg",
                                    "dpq.csv",     "h.svg",     "h.csv",
                                    "report.html", "data.csv",  NULL};
  const char *extra[1 + BENCH_MAX_DATA] = {cx.bn.model};
  for (size_t j = 0; j < cx.n_data; j++)
    extra[1 + j] = data_paths[j];
  cli_resdir rd = {.extra = extra, .n_extra = 1 + cx.n_data};
  if (cli_resdir_begin(&rd, cx.dir, "bench", set, 0, &err)) {
    rc = cli_fail(&err);
    goto out;
  }
  dm_bench_prepare(&cx.bn, (size_t)jobs);
  cli_runs bar = {.n = cx.bn.n_runs};
  cli_runs_begin(&bar);
  dm_bench_run_all(&cx.bn, (int)(jobs > 256 ? 256 : jobs), cli_runs_done, &bar);
  cli_runs_end(&bar);
  stopped = cli_stop ? 1 : 0;
  bench_data_eval(&cx);
  /* The new set replaces the old one from here, marked incomplete until
   * every file is written; rows in run order, whatever the number of
   * threads. */
  size_t done = 0;
  rc = cli_resdir_mark(&rd, &err);
  for (size_t k = 0; !rc && k < cx.bn.n_runs; k++)
    if (bench_ok(&cx.bn.runs[k]))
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
         done, cx.bn.n_runs, failed, cx.dir, cx.bn.over_key ? ", h.svg" : "");
  bench_print(&cx, qs, n_q);
out:
  dm_bench_free(&cx.bn);
  free(qs);
  bench_data_free(&cx);
  free(over_key);
  free(over_vals);
  if (rc)
    return rc;
  if (stopped)
    return 130;
  return failed ? DM_ESOLVER : 0;
}

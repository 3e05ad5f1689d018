/* damper sweep: a dyno test program. Each run drives the model's stroke
 * input with a sine of the given amplitude at the frequency that gives
 * the peak velocity asked for, keeps the last cycle, and reports it by the
 * dyno conventions (analysis/dm_dyno.h): peak forces, force at peak
 * velocity, raw and gas-force corrected, the lowest chamber pressure. The
 * runs are analysis/dm_sweep.h's, on threads and under mpirun across
 * processes; this file parses the arguments and writes the results. */
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"
#include "cli_resdir.h"
#include "cli_svg.h"
#include "dm_accuracy.h"
#include "dm_csv.h"
#include "dm_dyno.h"
#include "dm_measured.h"
#include "dm_sweep.h"
#include "dm_units.h"

static const char sweep_usage[] =
    "usage: damper sweep MODEL.yaml [--drive COMP.PARAM] [--force PATH]\n"
    "                    [--velocities LIST] [--stroke A] [--cycles N]\n"
    "                    [--over COMP.PARAM=V1,V2,...] [-o DIR]\n"
    "                    [-j N|--jobs N]\n"
    "                    [--timeout T] [--set C.P=V ...] [--window W]\n"
    "                    [--sign rebound|compression] [--p-min P]\n"
    "                    [--data FILE ...] [--resolution R]\n"
    "\n"
    "The dyno program: for every velocity (and every value of --over) the\n"
    "input --drive (default dyno.x) becomes a sine of amplitude --stroke\n"
    "(default 25 mm) at f = v / (2 pi A), run for --cycles cycles (default\n"
    "3), the last cycle evaluated. Writes DIR/sweep.csv (one row per run:\n"
    "the --over value, peak velocity, peak rebound force = max of --force\n"
    "(default dyno.F), peak compression force = min, status, then the gas\n"
    "force (held at rest at mid-stroke), the forces corrected by it, the\n"
    "force at peak velocity raw and corrected, the cycle's own force at\n"
    "v = 0, the lowest chamber pressure and a cavitation flag) and\n"
    "DIR/loop_K.csv (the last cycle: time, x, v, F)\n"
    "per run, the plots DIR/fv.svg, DIR/fv_loops.svg, DIR/loops.svg (each\n"
    "with its data beside it as .csv; velocities and displacements in the\n"
    "units --velocities and --stroke were given in, else mm/s and mm) and\n"
    "DIR/report.html (the model file, its SHA-256, the --set parameters,\n"
    "the version and the date on the page). --velocities takes a list\n"
    "with units or a preset\n"
    "(preset:NAME or NAME: thesis = 20,50,75,100,150,200,250,300 mm/s, the\n"
    "default; octave = 0.131,0.262,0.524,1.047 m/s; 3step = 0.1,0.3,0.6\n"
    "m/s). --window W (e.g. '10 %' of --stroke, or '2 mm') takes the peak\n"
    "forces over |x| <= W around mid-stroke only. --sign compression\n"
    "reports compression forces (and x, v) positive; default rebound.\n"
    "--p-min P: the cavitation threshold of the chambers' lowest pressure\n"
    "(default: each chamber's p_vap + 5 dp_cav; see docs/sweep.md).\n"
    "Runs in parallel on -j N (-jN, --jobs N) threads (default: all\n"
    "cores); a failing run is reported and the others go on. Ctrl-C (or\n"
    "SIGTERM) stops the runs at\n"
    "their next step and writes the runs that finished, marked partial\n"
    "(a last line '# partial: ...' in sweep.csv, a note in report.html),\n"
    "exit code 130 (143). The files of DIR are replaced as a set: an earlier\n"
    "sweep's loop_K.csv, sweep.csv, plots and report are removed first, and\n"
    "DIR/INCOMPLETE exists while the new ones are written.\n"
    "Under mpirun (mpirun -n N damper sweep ...) the runs are shared among\n"
    "the N processes (run k on process k mod N, each on -j threads,\n"
    "default: the cores over the processes on its host); process 0 writes\n"
    "the same files as one process would (docs/scaling.md).\n"
    "--timeout T (e.g. '30 s') bounds each run's wall-clock time, as\n"
    "solver.max_wall_time; a run that reaches it is reported as failed.\n"
    "--set changes the model for every run, as for damper run (the stroke\n"
    "and the time span are the program's).\n"
    "--resolution R (default '0.1 %'): the forces reported are resolved to\n"
    "R of each run's peak force, the lowest pressure to 1 %; the solver\n"
    "runs at rtol = atol = R / 10 (atol as a share of each unknown's\n"
    "nominal scale). --set solver.rtol or solver.atol overrides both, and\n"
    "the resolution is then the user's to judge.\n"
    "--data FILE (may be repeated): a measured dyno run (columns time, x\n"
    "and F, units in the header, the model's sign convention) put beside\n"
    "the model: its force at peak velocity against the model's at the same\n"
    "velocity (DIR/data.csv, the deviation per velocity), its points on\n"
    "fv.svg and its loops on fv_loops.svg and loops.svg. Without\n"
    "--velocities the runs are at the files' peak velocities, and without\n"
    "--stroke at their amplitudes.\n";

#define SWEEP_MAX_SETS 32
/* measured files (--data) */
#define SWEEP_MAX_DATA 64

/* The program's runs (analysis/dm_sweep.h) and what only the command
 * has: where the files go and how they are shown. */
typedef struct sweep_ctx {
  dm_sweep sw;
  const char *model, *dir;
  /* the tolerances from --resolution (none when the user gave his own) */
  char tol_sets[2][64];
  size_t n_tol_sets;
  double stroke;
  double sign; /* +1: rebound positive, -1: compression positive */
  const char *user_sets[SWEEP_MAX_SETS]; /* --set */
  size_t n_user_sets;
  const char *run_sets[SWEEP_MAX_SETS + 2]; /* --set, then the tolerances */
  int partial; /* interrupted before every run was done */
  /* display units of the plots and the page: those --velocities and
   * --stroke were given in (mm/s and mm if none), value = SI / scale */
  char v_unit[16], x_unit[16];
  double v_scale, x_scale;
  /* --data: the measured runs, their rows (t, x, v, F) and their cycle by
   * the same conventions; the model's force at their peak velocities
   * (NaN outside the velocities run) */
  size_t n_data;
  dm_measured data[SWEEP_MAX_DATA];
  double *data_rows[SWEEP_MAX_DATA];
  dm_dyno_cycle data_cyc[SWEEP_MAX_DATA];
  double data_model[SWEEP_MAX_DATA][2];
} sweep_ctx;

static void sweep_data_free(sweep_ctx *cx) {
  for (size_t j = 0; j < cx->n_data; j++) {
    dm_measured_free(&cx->data[j]);
    free(cx->data_rows[j]);
    cx->data_rows[j] = NULL;
  }
}

/* The model's raw force at each measured file's peak velocities: its
 * force-at-peak-velocity curve of the first --over value, interpolated
 * linearly between the velocities run (NaN outside them). */
static void sweep_data_eval(sweep_ctx *cx) {
  double *v = malloc(2 * cx->sw.n_vel * sizeof *v + 1);
  double *f = malloc(2 * cx->sw.n_vel * sizeof *f + 1);
  for (size_t j = 0; j < cx->n_data; j++)
    cx->data_model[j][0] = cx->data_model[j][1] = NAN;
  if (!v || !f) {
    free(v);
    free(f);
    return;
  }
  for (int br = 0; br < 2; br++) {
    size_t m = 0;
    for (size_t b = 0; b < cx->sw.n_vel; b++) {
      const dm_sweep_run *r = &cx->sw.runs[b];
      if (!r->done || r->rc)
        continue;
      v[m] = br ? -r->v : r->v;
      f[m++] = br ? r->cyc.f_at_vmin : r->cyc.f_at_vmax;
    }
    for (size_t j = 0; j < cx->n_data; j++)
      cx->data_model[j][br] = dm_measured_curve_at(
          v, f, m, br ? cx->data_cyc[j].v_min : cx->data_cyc[j].v_max);
  }
  free(v);
  free(f);
}

/* DIR/data.csv: per measured file and direction, the peak velocity, the
 * measured and the model's force there, and the deviation model -
 * measured (N and % of the measured); in_range 0 where the model's
 * velocities do not reach the file's (the model's columns then 0). */
static int sweep_data_write(const sweep_ctx *cx, dm_error *err) {
  static const char *const cols[] = {"file",
                                     "v_peak_rebound [m/s]",
                                     "F_rebound_measured [N]",
                                     "F_rebound_model [N]",
                                     "dev_rebound [N]",
                                     "dev_rebound [%]",
                                     "v_peak_compression [m/s]",
                                     "F_compression_measured [N]",
                                     "F_compression_model [N]",
                                     "dev_compression [N]",
                                     "dev_compression [%]",
                                     "in_range"};
  char path[4096];
  snprintf(path, sizeof path, "%s/data.csv", cx->dir);
  dm_csv_writer *w = NULL;
  int rc = dm_csv_writer_open(&w, path, 12, cols, err);
  for (size_t j = 0; !rc && j < cx->n_data; j++) {
    const dm_dyno_cycle *c = &cx->data_cyc[j];
    double fm[2] = {c->f_at_vmax, c->f_at_vmin};
    double row[12] = {(double)(j + 1)};
    int in = 1;
    for (int br = 0; br < 2; br++) {
      double mo = cx->data_model[j][br];
      in &= isfinite(mo);
      double *q = row + 1 + 5 * br;
      q[0] = cx->sign * (br ? c->v_min : c->v_max);
      q[1] = cx->sign * fm[br];
      q[2] = isfinite(mo) ? cx->sign * mo : 0.0;
      q[3] = isfinite(mo) ? cx->sign * (mo - fm[br]) : 0.0;
      q[4] = isfinite(mo) && fm[br] != 0
                 ? cx->sign * 100.0 * (mo - fm[br]) / fabs(fm[br])
                 : 0.0;
    }
    row[11] = in;
    rc = dm_csv_writer_row(w, row, err);
  }
  if (!rc)
    return dm_csv_writer_close(w, err);
  dm_csv_writer_abort(w);
  return rc;
}

/* A force for a table of one decimal: no "-0.0" for a force that is zero
 * within the solver's tolerance. */
static double sw_t(double f) { return fabs(f) < 0.05 ? 0.0 : f; }

/* Values as reported: in the sign of --sign, raw or less the gas force. */
static double sw_f(const sweep_ctx *cx, double f) { return cx->sign * f; }
static double sw_corr(const sweep_ctx *cx, const dm_sweep_run *r, double f) {
  return cx->sign * (f - r->f_gas);
}

/* A loop of the last cycle of run r: column c against column d (1: x,
 * 2: v, 3: F), in the reported sign, the force less the gas force when
 * corr; the arrays are the caller's to free. */
static int sweep_loop_series(const sweep_ctx *cx, const dm_sweep_run *r,
                             int cx_, int corr, double **px, double **py) {
  size_t rows = r->loop_n;
  double *lx = malloc(rows * sizeof *lx), *lf = malloc(rows * sizeof *lf);
  if (!lx || !lf) {
    free(lx);
    free(lf);
    return DM_ENOMEM;
  }
  for (size_t i = 0; i < rows; i++) {
    const double *row = r->loop + i * cx->sw.stride;
    lx[i] = cx->sign * row[cx_];
    lf[i] = corr ? sw_corr(cx, r, row[3]) : sw_f(cx, row[3]);
  }
  *px = lx;
  *py = lf;
  return 0;
}

/* The force-velocity curve (the gas-corrected force at peak velocity; the
 * rebound and the compression branch drawn apart, never through v = 0,
 * one colour per --over value), the force-velocity loops of the last cycle
 * beside it (gas-corrected), and the force-displacement loops (raw, as
 * measured), the loops for the first --over value, as SVG; and an HTML
 * page holding the three and the table. Only runs that finished take
 * part. */
static int sweep_report(const sweep_ctx *cx, size_t n_over, size_t n_vel) {
  char path[4096];
  size_t n = 2 * n_vel;
  size_t n_sr = 2 * n_over + n_vel + cx->n_data + 2;
  /* the model's curves, then the measured points */
  double *x = calloc(n_over * n + 2 * cx->n_data + 1, sizeof *x);
  double *y = calloc(n_over * n + 2 * cx->n_data + 1, sizeof *y);
  /* the measured points and loops are shifted by the model's gas force
   * (of the first --over value), so that the gap between model and data
   * is the raw deviation */
  double f_gas0 = cx->sw.n_runs && isfinite(cx->sw.runs[0].f_gas)
                      ? cx->sw.runs[0].f_gas
                      : 0.0;
  int loop_col[SWEEP_MAX_DATA];
  svg_series *sr = calloc(n_sr, sizeof *sr);
  char(*labels)[96] = calloc(n_over + n_vel + cx->n_data + 1, sizeof *labels);
  if (!x || !y || !sr || !labels) {
    free(x);
    free(y);
    free(sr);
    free(labels);
    return DM_ENOMEM;
  }
  size_t ns = 0;
  for (size_t a = 0; a < n_over; a++) {
    double *xs = x + a * n, *ys = y + a * n;
    size_t mr = 0, mc = 0; /* rebound in xs[0..], compression after */
    for (size_t b = 0; b < n_vel; b++) {
      const dm_sweep_run *r = &cx->sw.runs[a * n_vel + b];
      double fr = sw_corr(cx, r, r->cyc.f_at_vmax);
      if (r->done && !r->rc && isfinite(fr)) {
        xs[mr] = cx->sign * r->v / cx->v_scale;
        ys[mr++] = fr;
      }
    }
    for (size_t b = 0; b < n_vel; b++) {
      const dm_sweep_run *r = &cx->sw.runs[a * n_vel + b];
      double fc = sw_corr(cx, r, r->cyc.f_at_vmin);
      if (r->done && !r->rc && isfinite(fc)) {
        xs[n_vel + mc] = -cx->sign * r->v / cx->v_scale;
        ys[n_vel + mc++] = fc;
      }
    }
    if (!mr && !mc)
      continue;
    snprintf(labels[a], sizeof labels[a], "%s%s%s",
             cx->sw.over_key ? cx->sw.over_key : "force at peak velocity",
             cx->sw.over_key ? " = " : "",
             cx->sw.over_key ? cx->sw.runs[a * n_vel].over_text : "");
    int col = (int)(a % 1000) + 1;
    if (mr)
      sr[ns++] = (svg_series){xs, ys, mr, labels[a], 1, 0, col};
    if (mc)
      sr[ns++] = (svg_series){xs + n_vel, ys + n_vel, mc, mr ? NULL : labels[a],
                              1,          0,          col};
  }
  if (cx->n_data) {
    double *xs = x + n_over * n, *ys = y + n_over * n;
    for (size_t j = 0; j < cx->n_data; j++) {
      const dm_dyno_cycle *c = &cx->data_cyc[j];
      xs[2 * j] = cx->sign * c->v_max / cx->v_scale;
      ys[2 * j] = cx->sign * (c->f_at_vmax - f_gas0);
      xs[2 * j + 1] = cx->sign * c->v_min / cx->v_scale;
      ys[2 * j + 1] = cx->sign * (c->f_at_vmin - f_gas0);
    }
    sr[ns++] =
        (svg_series){xs, ys, 2 * cx->n_data, "measured (--data)", 2, 0, -1};
  }
  snprintf(path, sizeof path, "%s/fv.svg", cx->dir);
  char vlabel[96], xlabel[96];
  snprintf(vlabel, sizeof vlabel, "velocity [%s] (%s)", cx->v_unit,
           cx->sign > 0 ? "compression < 0 < rebound"
                        : "rebound < 0 < compression");
  snprintf(xlabel, sizeof xlabel, "displacement [%s] (extension %s 0)",
           cx->x_unit, cx->sign > 0 ? ">" : "<");
  int rc = svg_plot_file(
      path, "Force-velocity (force at peak velocity, less the gas force)",
      vlabel, "force [N]", sr, ns, 720, 440);
  /* loops of the first --over value (at most 64): F-v, then F-x */
  for (int plot = 0; plot < 2 && !rc; plot++) {
    size_t nl = 0;
    double loop_v[64];
    for (size_t b = 0; b < n_vel && nl < 64; b++) {
      const dm_sweep_run *r = &cx->sw.runs[b];
      if (!r->done || r->rc || !r->loop_n)
        continue;
      double *lx, *lf;
      if (sweep_loop_series(cx, r, plot ? 1 : 2, !plot, &lx, &lf))
        continue;
      for (size_t i = 0; i < r->loop_n; i++)
        lx[i] /= plot ? cx->x_scale : cx->v_scale;
      snprintf(labels[n_over + nl], sizeof labels[0], "v = %.4g %s",
               r->v / cx->v_scale, cx->v_unit);
      loop_v[nl] = r->v;
      /* a velocity's colour is the same on both loop plots and is none
       * of the --over values' on the F-v curve */
      sr[nl] = (svg_series){
          lx, lf, r->loop_n, labels[n_over + nl], 0, 0, (int)(n_over + nl) + 1};
      nl++;
    }
    /* each measured loop dashed, in the colour of the model's loop
     * nearest in velocity */
    size_t nm = nl;
    for (size_t j = 0; j < cx->n_data; j++) {
      const dm_measured *d = &cx->data[j];
      const double vj = 0.5 * (cx->data_cyc[j].v_max - cx->data_cyc[j].v_min);
      double *lx = malloc(d->n * sizeof *lx), *lf = malloc(d->n * sizeof *lf);
      if (!lx || !lf) {
        free(lx);
        free(lf);
        continue;
      }
      for (size_t i = 0; i < d->n; i++) {
        lx[i] = cx->sign *
                (plot ? d->a[i] / cx->x_scale : d->rate[i] / cx->v_scale);
        lf[i] = cx->sign * (plot ? d->b[i] : d->b[i] - f_gas0);
      }
      size_t near = 0;
      for (size_t q = 1; q < nl; q++)
        if (fabs(loop_v[q] - vj) < fabs(loop_v[near] - vj))
          near = q;
      loop_col[j] = nl ? (int)(n_over + near) + 1 : -1;
      const char *base = strrchr(d->path, '/');
      snprintf(labels[n_over + n_vel + j], sizeof labels[0],
               "measured %s (v = %.3g %s)", base ? base + 1 : d->path,
               vj / cx->v_scale, cx->v_unit);
      sr[nm++] = (svg_series){lx, lf, d->n,       labels[n_over + n_vel + j],
                              0,  1,  loop_col[j]};
    }
    if (plot)
      snprintf(path, sizeof path, "%s/loops.svg", cx->dir);
    else
      snprintf(path, sizeof path, "%s/fv_loops.svg", cx->dir);
    rc = plot ? svg_plot_file(path, "Force-displacement loops (last cycle)",
                              xlabel, "force [N]", sr, nm, 720, 440)
              : svg_plot_file(path,
                              "Force-velocity loops (last cycle, less the gas "
                              "force)",
                              vlabel, "force [N]", sr, nm, 720, 440);
    for (size_t i = 0; i < nm; i++) {
      free((double *)sr[i].x);
      free((double *)sr[i].y);
    }
  }
  free(x);
  free(y);
  free(sr);
  free(labels);
  if (rc)
    return rc;
  /* One self-contained page: the SVGs inline, then the table. */
  const char *svgs[] = {"fv.svg", "fv_loops.svg", "loops.svg"};
  dm_file *h;
  FILE *f = svg_report_open(cx->dir, "sweep", cx->model, svgs, 3, &h);
  if (!f)
    return DM_EIO;
  svg_report_meta(f, cx->model, cx->user_sets, cx->n_user_sets,
                  cx->sw.over_key);
  if (cx->partial)
    fprintf(f,
            "<p><b>Partial</b>: interrupted by %s; only the runs that "
            "finished are shown.</p>\n",
            cli_signal_name((int)cli_stop));
  fprintf(f,
          "<p>%s positive. Peak forces over %s; corrected = less the gas "
          "force (the force at rest at mid-stroke).</p>\n",
          cx->sign > 0 ? "Rebound" : "Compression",
          isfinite(cx->sw.half_window) ? "the window around mid-stroke"
                                       : "the last cycle");
  fprintf(f,
          "<table border=\"1\" cellpadding=\"3\"><tr><th>run</th>"
          "<th>%s</th><th>v [%s]</th><th>F rebound [N]</th>"
          "<th>F compression [N]</th><th>F gas [N]</th>"
          "<th>F rebound corr. [N]</th><th>F compression corr. [N]</th>"
          "<th>F at v peak rebound corr. [N]</th>"
          "<th>F at v peak compression corr. [N]</th>"
          "<th>p min [bar]</th><th>cavitation</th><th>steps</th></tr>\n",
          cx->sw.over_key ? cx->sw.over_key : "", cx->v_unit);
  for (size_t k = 0; k < cx->sw.n_runs; k++) {
    const dm_sweep_run *r = &cx->sw.runs[k];
    if (!r->done)
      continue;
    if (r->rc)
      fprintf(f,
              "<tr><td>%zu</td><td>%s</td><td>%.4g</td><td colspan=\"11\">"
              "failed</td></tr>\n",
              k + 1, r->over_text, r->v / cx->v_scale);
    else {
      char pm[32] = "-";
      if (cx->sw.n_ch)
        snprintf(pm, sizeof pm, "%.3g", r->p_min / 1e5);
      fprintf(f,
              "<tr><td>%zu</td><td>%s</td><td>%.4g</td><td>%.1f</td>"
              "<td>%.1f</td><td>%.1f</td><td>%.1f</td><td>%.1f</td>"
              "<td>%.1f</td><td>%.1f</td><td>%s</td><td>",
              k + 1, r->over_text, r->v / cx->v_scale,
              sw_t(sw_f(cx, r->cyc.f_max)), sw_t(sw_f(cx, r->cyc.f_min)),
              sw_t(sw_f(cx, r->f_gas)), sw_t(sw_corr(cx, r, r->cyc.f_max)),
              sw_t(sw_corr(cx, r, r->cyc.f_min)),
              sw_t(sw_corr(cx, r, r->cyc.f_at_vmax)),
              sw_t(sw_corr(cx, r, r->cyc.f_at_vmin)), pm);
      if (r->cavitation)
        fputs("<b>yes</b> (", f);
      else
        fputs(cx->sw.n_ch ? "no (" : "-", f);
      if (cx->sw.n_ch) {
        cli_xml_escape(f, cx->sw.ch_name[r->p_where]);
        fputs(")", f);
      }
      fprintf(f, "</td><td>%ld</td></tr>\n", r->steps);
    }
  }
  fputs("</table>\n", f);
  if (cx->n_data) {
    fputs("<h2>Measured (--data)</h2>\n<p>The force at peak velocity of each "
          "file, raw, against the model's at the same velocity (interpolated "
          "between the velocities run); deviation = model - measured. On the "
          "plots the measured points and loops are shifted by the model's "
          "gas force, like the model's.</p>\n<table border=\"1\" "
          "cellpadding=\"3\"><tr><th>file</th><th>direction</th><th>v peak "
          "</th><th>measured [N]</th><th>model [N]</th><th>deviation "
          "[N]</th><th>deviation [%]</th></tr>\n",
          f);
    for (size_t j = 0; j < cx->n_data; j++)
      for (int br = 0; br < 2; br++) {
        const dm_dyno_cycle *c = &cx->data_cyc[j];
        double vm = br ? c->v_min : c->v_max;
        double fm = br ? c->f_at_vmin : c->f_at_vmax;
        double mo = cx->data_model[j][br];
        fputs("<tr><td>", f);
        cli_xml_escape(f, cx->data[j].path);
        fprintf(f, "</td><td>%s</td><td>%.4g %s</td><td>%.1f</td>",
                br ? "compression" : "rebound", cx->sign * vm / cx->v_scale,
                cx->v_unit, sw_t(cx->sign * fm));
        if (isfinite(mo))
          fprintf(f, "<td>%.1f</td><td>%.1f</td><td>%.1f</td></tr>\n",
                  sw_t(cx->sign * mo), sw_t(cx->sign * (mo - fm)),
                  fm != 0 ? cx->sign * 100.0 * (mo - fm) / fabs(fm) : 0.0);
        else
          fputs("<td colspan=\"3\">outside the velocities run</td></tr>\n", f);
      }
    fputs("</table>\n", f);
  }
  return svg_report_close(h, f);
}

/* A bare velocity above this is a mistake for mm/s (50 means 50 m/s). */
#define SWEEP_BARE_MAX_V 10.0
/* A bare stroke or window above this is a mistake for mm [m]. */
#define SWEEP_BARE_MAX_X 0.5

/* --resolution: a share in (0, 10] % ("0.1 %"); -1 if it is not one. */
static double sweep_share_parse(const char *text) {
  const char *pc = strchr(text, '%');
  char num[64];
  double w = NAN;
  dm_error err = {0};
  if (!pc || pc[1 + strspn(pc + 1, " ")] || (size_t)(pc - text) >= sizeof num)
    return -1.0;
  snprintf(num, sizeof num, "%.*s", (int)(pc - text), text);
  if (dm_units_convert(num, "1", &w, &err) || !(w > 0 && w <= 10))
    return -1.0;
  return w / 100.0;
}

int cli_sweep(int argc, char **argv) {
  sweep_ctx cx = {.sw = {.drive = "dyno.x",
                         .force = "dyno.F",
                         .cycles = 3,
                         .half_window = HUGE_VAL,
                         .window_share = NAN,
                         .stop = &cli_stop},
                  .dir = ".",
                  .stroke = 0.025,
                  .sign = 1.0};
  const char *window = NULL;
  double resolution = 1e-3; /* share of each run's peak force */
  const char *data_paths[SWEEP_MAX_DATA];
  int vel_given = 0, stroke_given = 0;
  const char *stroke_text = NULL;
  double p_min_thr = NAN;
  const char *vel = "20,50,75,100,150,200,250,300 mm/s", *over = NULL;
  /* the host's cores, shared by the processes mpirun put on it */
  long jobs = sysconf(_SC_NPROCESSORS_ONLN) / dm_dist_launched_local_size();
  if (jobs < 1)
    jobs = 1;
  char timeout[256];
  dm_error aerr = {0};
  int jr;
  for (int i = 1; i < argc; i++) {
    const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
    if (cli_is_help(a)) {
      fputs(sweep_usage, stdout);
      return 0;
    } else if (v && (strcmp(a, "--drive") == 0 || strcmp(a, "--force") == 0)) {
      if (cli_path_parse(a, v, &aerr))
        return cli_usage_error("sweep", &aerr);
      *(a[2] == 'd' ? &cx.sw.drive : &cx.sw.force) = argv[++i];
    } else if (v && strcmp(a, "--velocities") == 0) {
      vel = argv[++i];
      vel_given = 1;
    } else if (v && strcmp(a, "--data") == 0) {
      if (cx.n_data == SWEEP_MAX_DATA) {
        fprintf(stderr, "damper sweep: more than %d --data\n", SWEEP_MAX_DATA);
        return DM_EUSAGE;
      }
      data_paths[cx.n_data++] = argv[++i];
    } else if (v && strcmp(a, "--resolution") == 0) {
      resolution = sweep_share_parse(argv[++i]);
      if (!(resolution > 0)) {
        fprintf(stderr,
                "damper sweep: --resolution: '%s' is not a share of the "
                "peak force in (0, 10] %% (e.g. '0.1 %%')\n",
                argv[i]);
        return DM_EUSAGE;
      }
    } else if (v && strcmp(a, "--window") == 0) {
      window = argv[++i];
    } else if (v && strcmp(a, "--sign") == 0) {
      const char *sg = argv[++i];
      if (strcmp(sg, "rebound") == 0)
        cx.sign = 1.0;
      else if (strcmp(sg, "compression") == 0)
        cx.sign = -1.0;
      else {
        fprintf(stderr,
                "damper sweep: --sign: '%s' is neither 'rebound' nor "
                "'compression' (the direction reported positive)\n",
                sg);
        return DM_EUSAGE;
      }
    } else if (v && strcmp(a, "--p-min") == 0) {
      /* no bare number: Pa and bar are both natural for it */
      if (cli_quantity_parse(a, argv[++i], "Pa", -1, "0.3 bar", &p_min_thr,
                             &aerr))
        return cli_usage_error("sweep", &aerr);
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
    } else if ((jr = cli_jobs_parse(argc, argv, &i, &jobs, &aerr)) != 0) {
      if (jr < 0)
        return cli_usage_error("sweep", &aerr);
    } else if (v && strcmp(a, "--timeout") == 0) {
      snprintf(timeout, sizeof timeout, "solver.max_wall_time=%s", argv[++i]);
      cx.sw.timeout = timeout;
    } else if (v && strcmp(a, "--cycles") == 0) {
      long c;
      if (cli_count_parse(a, argv[++i], 2, 10000, &c, &aerr))
        return cli_usage_error("sweep", &aerr);
      cx.sw.cycles = (int)c;
    } else if (v && strcmp(a, "--stroke") == 0) {
      stroke_given = 1;
      stroke_text = argv[i + 1];
      /* a bare number is m, refused above SWEEP_BARE_MAX_X (25 is mm) */
      if (cli_quantity_parse(a, argv[++i], "m", SWEEP_BARE_MAX_X, "25 mm",
                             &cx.stroke, &aerr))
        return cli_usage_error("sweep", &aerr);
      if (!(cx.stroke > 0)) {
        fprintf(stderr, "damper sweep: --stroke: must be positive\n");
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
  if (!cx.model || cx.sw.cycles < 2 || jobs < 1 || !strchr(cx.sw.drive, '.')) {
    fputs(sweep_usage, stderr);
    return DM_EUSAGE;
  }
  double tol = dm_accuracy_rtol(resolution);
  cx.n_tol_sets =
      dm_accuracy_sets(tol, cx.user_sets, cx.n_user_sets, cx.tol_sets);
  if (window) {
    /* a share of the amplitude ("10 %") or a length ("2 mm"), either side
     * of mid-stroke */
    const char *pc = strchr(window, '%');
    char num[64];
    double w = NAN;
    dm_error err = {0};
    int bad;
    if (pc) {
      const char *e = pc + 1;
      while (*e == ' ')
        e++;
      bad = *e || (size_t)(pc - window) >= sizeof num;
      if (!bad) {
        snprintf(num, sizeof num, "%.*s", (int)(pc - window), window);
        bad = dm_units_convert(num, "1", &w, &err) || !(w > 0 && w <= 100);
        cx.sw.window_share = w / 100.0;
        w *= cx.stroke / 100.0;
      }
    } else {
      dm_error qerr = {0};
      if (cli_quantity_parse("--window", window, "m", SWEEP_BARE_MAX_X, "2 mm",
                             &w, &qerr) &&
          strstr(qerr.msg, "has no unit"))
        return cli_usage_error("sweep", &qerr);
      bad = dm_units_convert(window, "m", &w, &err) || !(w > 0) || !isfinite(w);
    }
    if (bad) {
      fprintf(stderr,
              "damper sweep: --window: '%s' is not a share of the stroke "
              "amplitude in (0, 100] %% or a positive length (e.g. '10 %%' "
              "or '2 mm')\n",
              window);
      return DM_EUSAGE;
    }
    cx.sw.half_window = w;
  }
  cli_display_unit(stroke_text, "m", "mm", cx.x_unit, sizeof cx.x_unit,
                   &cx.x_scale);
  if (strncmp(vel, "preset:", 7) == 0 || dm_dyno_preset(vel)) {
    const char *name = strncmp(vel, "preset:", 7) == 0 ? vel + 7 : vel;
    const char *list = dm_dyno_preset(name);
    if (!list) {
      fprintf(stderr,
              "damper sweep: --velocities: unknown preset '%s'; the presets "
              "are %s\n",
              name, dm_dyno_preset_names());
      return DM_EUSAGE;
    }
    vel = list;
  }
  /* the plots in the unit of the list (a preset's own, the default's
   * mm/s) */
  cli_display_unit(vel, "m/s", "mm/s", cx.v_unit, sizeof cx.v_unit,
                   &cx.v_scale);
  /* DIR and its files checked before any run: the model's own files
   * (read once here) must not be among the outputs */
  static const char *const set[] = {
      "loop_*.csv",   "sweep.csv",    "fv.svg",    "fv.csv",
      "fv_loops.svg", "fv_loops.csv", "loops.svg", "loops.csv",
      "report.html",  "data.csv",     NULL};
  const char *extra[1 + SWEEP_MAX_DATA] = {cx.model};
  for (size_t j = 0; j < cx.n_data; j++)
    extra[1 + j] = data_paths[j];
  cli_resdir rd = {.extra = extra, .n_extra = 1 + cx.n_data};
  dm_error derr = {0};
  cx.sw.model = cx.model;
  for (size_t i = 0; i < cx.n_user_sets; i++)
    cx.run_sets[i] = cx.user_sets[i];
  for (size_t i = 0; i < cx.n_tol_sets; i++)
    cx.run_sets[cx.n_user_sets + i] = cx.tol_sets[i];
  cx.sw.sets = cx.run_sets;
  cx.sw.n_sets = cx.n_user_sets + cx.n_tol_sets;
  dm_sweep_chambers(&cx.sw, cx.user_sets, cx.n_user_sets, p_min_thr);
  /* the model, --set, --drive and --force are the same for every run: a
   * mistake there is refused before any run (an --over value's own
   * failure is reported per run) */
  if (dm_sweep_check(&cx.sw, &derr))
    return cli_fail(&derr);
  /* the measured runs, reduced by the conventions of the model's */
  for (size_t j = 0; j < cx.n_data; j++) {
    int rc = dm_measured_load(data_paths[j], DM_MEAS_DYNO, NULL, NULL,
                              &cx.data[j], &derr);
    const dm_measured *d = &cx.data[j];
    double *rows = rc ? NULL : malloc(4 * d->n * sizeof *rows);
    if (!rc && !rows)
      rc = dm_error_set(&derr, DM_ENOMEM, "out of memory");
    double xlo = HUGE_VAL, xhi = -HUGE_VAL;
    for (size_t i = 0; !rc && i < d->n; i++) {
      double *q = rows + 4 * i;
      q[0] = d->t[i];
      q[1] = d->a[i];
      q[2] = d->rate[i];
      q[3] = d->b[i];
      xlo = fmin(xlo, d->a[i]);
      xhi = fmax(xhi, d->a[i]);
    }
    cx.data_rows[j] = rows;
    if (!rc) {
      double amp = 0.5 * (xhi - xlo);
      dm_dyno_cycle_eval(rows, d->n, 4, 1, 2, 3,
                         isfinite(cx.sw.window_share) ? cx.sw.window_share * amp
                                                      : cx.sw.half_window,
                         &cx.data_cyc[j]);
      if (!(cx.data_cyc[j].v_max > 0 && cx.data_cyc[j].v_min < 0 && amp > 0))
        rc = dm_error_set(&derr, DM_EINPUT,
                          "--data %s: the velocity (from column '%s') does not "
                          "change sign: not a dyno cycle",
                          data_paths[j], d->col_a);
    }
    if (rc) {
      cx.n_data = j + 1;
      sweep_data_free(&cx);
      return cli_fail(&derr);
    }
  }
  /* Velocities with units; bare numbers are m/s, up to 10 m/s: refused
   * before DIR is made. */
  double *vels_read = NULL;
  size_t n_vels_read = 0;
  if ((!cx.n_data || vel_given) &&
      cli_numbers_parse("--velocities", vel, "m/s", SWEEP_BARE_MAX_V,
                        "50,100 mm/s", &vels_read, &n_vels_read, &aerr)) {
    sweep_data_free(&cx);
    return cli_usage_error("sweep", &aerr);
  }
  /* rank 0 alone writes (under mpirun) */
  if (cli_dist.rank == 0 &&
      cli_resdir_begin(&rd, cx.dir, "sweep", set, 0, &derr)) {
    free(vels_read);
    sweep_data_free(&cx);
    return cli_fail(&derr);
  }
  double *vels;
  double *strokes = NULL;
  size_t n_vel;
  if (cx.n_data && !vel_given) {
    /* the files' peak velocities (the mean of the two directions') and,
     * without --stroke, their amplitudes */
    n_vel = cx.n_data;
    vels = malloc(n_vel * sizeof *vels);
    strokes = malloc(n_vel * sizeof *strokes);
    if (!vels || !strokes) {
      free(vels);
      free(strokes);
      free(vels_read);
      sweep_data_free(&cx);
      return DM_ENOMEM;
    }
    for (size_t j = 0; j < n_vel; j++) {
      const dm_measured *d = &cx.data[j];
      double xlo = HUGE_VAL, xhi = -HUGE_VAL;
      for (size_t i = 0; i < d->n; i++) {
        xlo = fmin(xlo, d->a[i]);
        xhi = fmax(xhi, d->a[i]);
      }
      vels[j] = 0.5 * (cx.data_cyc[j].v_max - cx.data_cyc[j].v_min);
      strokes[j] = stroke_given ? cx.stroke : 0.5 * (xhi - xlo);
    }
  } else {
    vels = vels_read;
    n_vel = n_vels_read;
    vels_read = NULL;
  }
  free(vels_read);
  /* --over comp.param=v1,v2: values kept as text (they may carry units). */
  char over_key[CLI_MAX_PATH + 1], **over_vals = NULL, *no_over[1] = {NULL};
  char **overs = no_over;
  size_t n_over = 1;
  if (over) {
    char *key;
    if (cli_over_parse("--over", over, &key, &over_vals, &n_over, &aerr)) {
      free(vels);
      free(strokes);
      sweep_data_free(&cx);
      return cli_usage_error("sweep", &aerr);
    }
    snprintf(over_key, sizeof over_key, "%s", key); /* at most 257 */
    free(key);
    cx.sw.over_key = over_key;
    overs = over_vals;
  }
  if (n_over * n_vel > CLI_MAX_RUNS) {
    fprintf(stderr,
            "damper sweep: %zu velocities x %zu --over values = %zu runs, "
            "at most %d are allowed\n",
            n_vel, n_over, n_over * n_vel, CLI_MAX_RUNS);
    free(vels);
    free(strokes);
    sweep_data_free(&cx);
    free(over_vals);
    return DM_EUSAGE;
  }
  /* what was read, with its unit (the runs' table follows at the end) */
  cli_values_print(stdout, "velocities", vels, n_vel, 1.0, "m/s");
  int rc =
      dm_sweep_setup(&cx.sw, vels, strokes, cx.stroke, n_vel,
                     (const char *const *)overs, n_over, (size_t)jobs, &derr);
  free(over_vals);
  free(vels);
  free(strokes);
  /* every process of mpirun has read the model and prepared its copies:
   * all start the runs, or none */
  int *rcs = calloc((size_t)cli_dist.size, sizeof *rcs);
  if (!rcs && !rc)
    rc = dm_error_set(&derr, DM_ENOMEM, "out of memory");
  if (rc) {
    free(rcs);
    dm_sweep_free(&cx.sw);
    sweep_data_free(&cx);
    return cli_fail(&derr);
  }
  if ((rc = dm_dist_agree(&cli_dist, 0, rcs, &derr)) != 0) {
    for (int r = 1; cli_dist.rank == 0 && r < cli_dist.size; r++)
      if (rcs[r]) {
        fprintf(stderr,
                "damper sweep: process %d of %d (mpirun) stopped before the "
                "runs (its message is marked [process %d of %d]); nothing "
                "written\n",
                r, cli_dist.size, r, cli_dist.size);
        break;
      }
    free(rcs);
    dm_sweep_free(&cx.sw);
    sweep_data_free(&cx);
    return rc;
  }
  free(rcs);
  cli_runs bar = {.n = dm_dist_share(&cli_dist, cx.sw.n_runs),
                  .all = cx.sw.n_runs};
  if (cli_dist.rank == 0)
    cli_runs_begin(&bar);
  rc = dm_sweep_run_all(&cx.sw, &cli_dist, (int)(jobs > 256 ? 256 : jobs),
                        cli_dist.rank == 0 ? cli_runs_done : NULL, &bar, &derr);
  if (cli_dist.rank == 0)
    cli_runs_end(&bar);
  int stopped = cli_stop != 0;
  if (rc || cli_dist.rank != 0) { /* the others' results are rank 0's */
    dm_sweep_free(&cx.sw);
    sweep_data_free(&cx);
    return rc ? cli_fail(&derr) : 0;
  }
  for (size_t k = 0; k < cx.sw.n_runs; k++)
    cx.partial |= !cx.sw.runs[k].done;
  sweep_data_eval(&cx);
  /* The new set replaces the old one from here: marked incomplete until
   * every file is written. */
  dm_error err = {0};
  rc = cli_resdir_mark(&rd, &err);
  for (size_t k = 0; !rc && k < cx.sw.n_runs; k++) {
    dm_sweep_run *r = &cx.sw.runs[k];
    if (!r->done || r->rc)
      continue;
    static const char *const lcols[] = {"time [s]", "x [m]", "v [m/s]",
                                        "F [N]"};
    char lpath[4096];
    snprintf(lpath, sizeof lpath, "%s/loop_%zu.csv", cx.dir, k + 1);
    dm_csv_writer *lw = NULL;
    rc = dm_csv_writer_open(&lw, lpath, 4, lcols, &err);
    for (size_t i = 0; !rc && i < r->loop_n; i++) {
      const double *q = r->loop + cx.sw.stride * i;
      double row[4] = {q[0], cx.sign * q[1], cx.sign * q[2], cx.sign * q[3]};
      rc = dm_csv_writer_row(lw, row, &err);
    }
    if (!rc)
      rc = dm_csv_writer_close(lw, &err);
    else if (lw)
      dm_csv_writer_abort(lw);
  }
  /* One tidy row per run that finished, in run order (deterministic
   * whatever the number of threads). */
  char path[4096];
  snprintf(path, sizeof path, "%s/sweep.csv", cx.dir);
  const char *cols[] = {"run",
                        "over",
                        "v [m/s]",
                        "F_rebound [N]",
                        "F_compression [N]",
                        "steps",
                        "ok",
                        "F_gas [N]",
                        "F_rebound_corr [N]",
                        "F_compression_corr [N]",
                        "F_vpeak_rebound [N]",
                        "F_vpeak_compression [N]",
                        "F_vpeak_rebound_corr [N]",
                        "F_vpeak_compression_corr [N]",
                        "v_peak_rebound [m/s]",
                        "v_peak_compression [m/s]",
                        "F_v0 [N]",
                        "p_min [Pa]",
                        "cavitation"};
  enum { NCOLS = sizeof cols / sizeof cols[0] };
  /* the pressure columns only for a model with a hydraulic chamber */
  size_t ncols = cx.sw.n_ch ? NCOLS : NCOLS - 2;
  dm_csv_writer *w = NULL;
  if (!rc)
    rc = dm_csv_writer_open(&w, path, ncols, cols, &err);
  size_t failed = 0, done = 0;
  for (size_t k = 0; !rc && k < cx.sw.n_runs; k++) {
    dm_sweep_run *r = &cx.sw.runs[k];
    if (!r->done)
      continue;
    done++;
    if (r->rc) {
      failed++;
      fprintf(stderr, "damper sweep: run %zu (v = %g m/s%s%s) failed: %s\n",
              k + 1, r->v, cx.sw.over_key ? ", " : "",
              cx.sw.over_key ? r->over_text : "", r->msg);
    }
    double ov = cx.sw.over_key ? atof(r->over_text) : 0.0;
    const dm_dyno_cycle *c = &r->cyc;
    double row[NCOLS] = {(double)(k + 1),
                         ov,
                         r->v,
                         cx.sign * c->f_max,
                         cx.sign * c->f_min,
                         (double)r->steps,
                         1.0,
                         cx.sign * r->f_gas,
                         cx.sign * (c->f_max - r->f_gas),
                         cx.sign * (c->f_min - r->f_gas),
                         cx.sign * c->f_at_vmax,
                         cx.sign * c->f_at_vmin,
                         cx.sign * (c->f_at_vmax - r->f_gas),
                         cx.sign * (c->f_at_vmin - r->f_gas),
                         cx.sign * c->v_max,
                         cx.sign * c->v_min,
                         cx.sign * c->f_static,
                         r->p_min,
                         r->cavitation};
    if (r->rc) /* a failed run: its status and zeros */
      for (size_t j = 3; j < ncols; j++)
        row[j] = j == 5 ? (double)r->steps : 0.0;
    rc = dm_csv_writer_row(w, row, &err);
  }
  if (w && !rc && cx.partial) {
    char note[256];
    snprintf(note, sizeof note,
             "partial: interrupted by %s; %zu of %zu runs done",
             cli_signal_name((int)cli_stop), done, cx.sw.n_runs);
    rc = dm_csv_writer_note(w, note, &err);
  }
  if (w && !rc)
    rc = dm_csv_writer_close(w, &err);
  else if (w)
    dm_csv_writer_abort(w);
  if (!rc && cx.n_data)
    rc = sweep_data_write(&cx, &err);
  if (!rc && (rc = sweep_report(&cx, n_over, n_vel)))
    dm_error_set(&err, rc, "%s: cannot write the plots and report", cx.dir);
  if (!rc)
    rc = cli_resdir_commit(&rd, &err);
  if (rc) {
    fprintf(stderr, "damper: %s\n", err.msg);
  } else {
    printf("%zu of %zu runs done, %zu failed; wrote %s, fv.svg, fv_loops.svg, "
           "loops.svg and report.html\n",
           done, cx.sw.n_runs, failed, path);
    if (cx.n_tol_sets)
      printf("forces resolved to %.3g %% of each run's peak force, p_min to "
             "1 %%: solver rtol = atol = %.3g (--resolution)\n",
             100.0 * resolution, tol);
    else
      printf("solver tolerances from --set (the resolution of %.3g %% of "
             "the peak force is not applied)\n",
             100.0 * resolution);
    printf("%s positive; peak forces over %s; corr = less the gas force "
           "(at rest at mid-stroke); at v_pk = at peak velocity\n",
           cx.sign > 0 ? "rebound" : "compression",
           isfinite(cx.sw.half_window) ? "the window around mid-stroke"
                                       : "the last cycle");
    printf("%-10s %-10s %10s %10s %9s %10s %10s %11s %11s %10s  %s\n",
           cx.sw.over_key ? cx.sw.over_key : "", "v [m/s]", "F_reb [N]",
           "F_comp [N]", "F_gas [N]", "F_reb_corr", "F_comp_corr", "reb_v_pk",
           "comp_v_pk", "p_min[bar]", "cavitation");
    for (size_t k = 0; k < cx.sw.n_runs; k++) {
      const dm_sweep_run *r = &cx.sw.runs[k];
      if (!r->done || r->rc)
        continue;
      const dm_dyno_cycle *c = &r->cyc;
      char pm[32] = "-";
      if (cx.sw.n_ch)
        snprintf(pm, sizeof pm, "%.3g", r->p_min / 1e5);
      printf("%-10s %-10g %10.1f %10.1f %9.1f %10.1f %11.1f %11.1f %11.1f "
             "%10s  %s%s%s\n",
             r->over_text, r->v, sw_t(cx.sign * c->f_max),
             sw_t(cx.sign * c->f_min), sw_t(cx.sign * r->f_gas),
             sw_t(cx.sign * (c->f_max - r->f_gas)),
             sw_t(cx.sign * (c->f_min - r->f_gas)),
             sw_t(cx.sign * (c->f_at_vmax - r->f_gas)),
             sw_t(cx.sign * (c->f_at_vmin - r->f_gas)), pm,
             cx.sw.n_ch ? (r->cavitation ? "YES (" : "no (") : "-",
             cx.sw.n_ch ? cx.sw.ch_name[r->p_where] : "",
             cx.sw.n_ch ? ")" : "");
    }
    if (cx.n_data)
      printf("measured (--data, wrote data.csv): force at peak velocity, raw; "
             "dev = model - measured\n%-24s %10s %11s %11s %9s %7s\n",
             "file", "v [m/s]", "meas. [N]", "model [N]", "dev [N]", "dev %");
    for (size_t j = 0; j < cx.n_data; j++)
      for (int br = 0; br < 2; br++) {
        const dm_dyno_cycle *c = &cx.data_cyc[j];
        double vm = br ? c->v_min : c->v_max,
               fm = br ? c->f_at_vmin : c->f_at_vmax;
        double mo = cx.data_model[j][br];
        const char *base = strrchr(cx.data[j].path, '/');
        base = base ? base + 1 : cx.data[j].path;
        if (isfinite(mo))
          printf("%-24.24s %10.4g %11.1f %11.1f %9.1f %7.1f\n", base,
                 cx.sign * vm, sw_t(cx.sign * fm), sw_t(cx.sign * mo),
                 sw_t(cx.sign * (mo - fm)),
                 fm != 0 ? cx.sign * 100.0 * (mo - fm) / fabs(fm) : 0.0);
        else
          printf("%-24.24s %10.4g %11.1f %11s %9s %7s\n", base, cx.sign * vm,
                 sw_t(cx.sign * fm), "-", "-", "-");
      }
  }
  dm_sweep_free(&cx.sw);
  sweep_data_free(&cx);
  if (rc)
    return rc;
  if (stopped)
    return 130;
  return failed ? DM_ESOLVER : 0;
}

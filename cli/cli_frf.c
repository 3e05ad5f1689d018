/* damper frf: the frequency response by stepped sines (analysis/dm_frf):
 * parses the command line, runs the frequencies in order and renders
 * DIR/frf.csv, the two plots with their CSV and the report. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "cli_args.h"
#include "cli_progress.h"
#include "cli_resdir.h"
#include "cli_svg.h"
#include "dm_builtin.h"
#include "dm_csv.h"
#include "dm_frf.h"
#include "dm_sim.h"

static const char frf_usage[] =
    "usage: damper frf MODEL.yaml [--amplitude A] [--frequencies F0..F1]\n"
    "                  [--points N] [--cycles N] [--eval N] [--samples N]\n"
    "                  [--drive COMP.PARAM] [--force PATH]\n"
    "                  [--set C.P=V ...] [-o DIR]\n"
    "\n"
    "The frequency response by stepped sines, as NVH engineers characterise\n"
    "dampers and mounts: at each of --points frequencies spaced\n"
    "logarithmically over --frequencies (default 0.5..30 Hz, 12 points; or\n"
    "a list, '1,2,5,10 Hz') the input --drive (default dyno.x) becomes a\n"
    "sine of amplitude --amplitude (default 1 mm) run for --cycles cycles\n"
    "(default 6) with --samples outputs a cycle (default 200); over the\n"
    "last --eval cycles (default 2) the first harmonic of --force (default\n"
    "dyno.F) against the stroke's gives the dynamic stiffness\n"
    "K* = K' + i K'', its magnitude |K*| and loss angle atan(K''/K') (the\n"
    "angle by which the force leads the stroke). Writes DIR/frf.csv (SI:\n"
    "f [Hz], |K*| [N/m], loss angle [deg], K' [N/m], K'' [N/m], force\n"
    "amplitude and mean [N], steps), DIR/frf_mag.svg and DIR/frf_angle.svg\n"
    "(over log frequency, each with its data as .csv beside it; stiffness\n"
    "in N per the unit of --amplitude) and DIR/report.html. DIR (default .) is "
    "created if\n"
    "missing; its frf files are replaced as a set. --set changes the model\n"
    "as for damper run. A bare amplitude or frequency is refused: give a\n"
    "unit.\n";

typedef struct frf_ctx {
  const char *model, *drive, *force, *dir;
  const char *sets[64];
  size_t n_sets;
  dm_frf_opts o;
  double *f;
  size_t n_f;
  dm_frf_point *pts;
  int *ok;
  char x_unit[16];
  double x_scale; /* SI value of one display unit of the amplitude */
} frf_ctx;

/* --frequencies: "F0..F1" with a unit (the last value's serves both), or
 * a list; a bare number refused. */
static int frf_parse_freqs(frf_ctx *cx, const char *text, long points,
                           dm_error *err) {
  const char *dots = strstr(text, "..");
  if (dots && strstr(dots + 2, ".."))
    return dm_error_set(err, DM_EUSAGE,
                        "--frequencies: '%s': a range is F0..F1, e.g. "
                        "'0.5..30 Hz'",
                        text);
  char *copy = strdup(text);
  if (!copy)
    return dm_error_set(err, DM_ENOMEM, "out of memory");
  if (dots) {
    copy[dots - text] = ',';
    memmove(copy + (dots - text) + 1, copy + (dots - text) + 2,
            strlen(copy + (dots - text) + 2) + 1);
  }
  double *v;
  size_t n;
  int rc = cli_numbers_parse("--frequencies", copy, "Hz", -1, "0.5..30 Hz", &v,
                             &n, err);
  free(copy);
  if (rc)
    return rc;
  if (dots && n != 2) {
    free(v);
    return dm_error_set(err, DM_EUSAGE,
                        "--frequencies: '%s': a range is F0..F1, e.g. "
                        "'0.5..30 Hz'",
                        text);
  }
  for (size_t k = 0; k < n; k++)
    if (!(v[k] > 0)) {
      rc = dm_error_set(err, DM_EUSAGE, "--frequencies: %g Hz is not positive",
                        v[k]);
      free(v);
      return rc;
    }
  if (dots && v[0] > v[1])
    rc = dm_error_set(err, DM_EUSAGE,
                      "--frequencies: '%s': F0 (%g Hz) is above F1 (%g Hz)",
                      text, v[0], v[1]);
  else if (dots) {
    cx->n_f = (size_t)points;
    cx->f = malloc(cx->n_f * sizeof *cx->f);
    rc = cx->f ? dm_frf_frequencies(v[0], v[1], cx->n_f, cx->f, err)
               : dm_error_set(err, DM_ENOMEM, "out of memory");
  }
  if (dots || rc) {
    free(v);
  } else {
    cx->f = v;
    cx->n_f = n;
  }
  return rc;
}

static int frf_write_csv(const frf_ctx *cx, dm_error *err) {
  static const char *const names[] = {
      "f [Hz]",       "K_mag [N/m]",     "loss_angle [deg]", "K_storage [N/m]",
      "K_loss [N/m]", "F_amplitude [N]", "F_mean [N]",       "steps"};
  char path[4096];
  snprintf(path, sizeof path, "%s/frf.csv", cx->dir);
  dm_csv_writer *w;
  int rc = dm_csv_writer_open(&w, path, 8, names, err);
  for (size_t k = 0; !rc && k < cx->n_f; k++) {
    if (!cx->ok[k])
      continue;
    const dm_frf_point *p = &cx->pts[k];
    double row[8] = {p->f,      p->k_mag,        p->loss_angle * 180 / M_PI,
                     p->k_re,   p->k_im,         p->f_amp,
                     p->f_mean, (double)p->steps};
    rc = dm_csv_writer_row(w, row, err);
  }
  if (!rc)
    return dm_csv_writer_close(w, err);
  dm_csv_writer_abort(w);
  return rc;
}

/* The two plots (|K*| and the loss angle against f) and the page. */
static int frf_report(const frf_ctx *cx) {
  double *x = malloc((cx->n_f + 1) * sizeof *x);
  double *m = malloc((cx->n_f + 1) * sizeof *m);
  double *a = malloc((cx->n_f + 1) * sizeof *a);
  int rc = x && m && a ? 0 : DM_ENOMEM;
  size_t n = 0;
  for (size_t k = 0; !rc && k < cx->n_f; k++)
    if (cx->ok[k]) {
      x[n] = cx->pts[k].f;
      m[n] = cx->pts[k].k_mag * cx->x_scale;
      a[n++] = cx->pts[k].loss_angle * 180 / M_PI;
    }
  char path[4096], ylab[48], lab[64];
  snprintf(ylab, sizeof ylab, "|K*| [N/%s]", cx->x_unit);
  snprintf(lab, sizeof lab, "amplitude %g %s", cx->o.amplitude / cx->x_scale,
           cx->x_unit);
  svg_series sm = {x, m, n, lab, 1, 0, 1}, sa = {x, a, n, lab, 1, 0, 1};
  /* over the frequency's logarithm, as an NVH engineer reads them */
  svg_axes am = {
      "Dynamic stiffness magnitude", "frequency [Hz]", ylab, 720, 400, 1};
  svg_axes aa = {"Loss angle (force ahead of the stroke)",
                 "frequency [Hz]",
                 "loss angle [deg]",
                 720,
                 400,
                 1};
  if (!rc) {
    snprintf(path, sizeof path, "%s/frf_mag.svg", cx->dir);
    rc = svg_plot_file_axes(path, &am, &sm, 1);
  }
  if (!rc) {
    snprintf(path, sizeof path, "%s/frf_angle.svg", cx->dir);
    rc = svg_plot_file_axes(path, &aa, &sa, 1);
  }
  free(x);
  free(m);
  free(a);
  if (rc)
    return rc;
  const char *svgs[] = {"frf_mag.svg", "frf_angle.svg"};
  dm_file *h;
  FILE *f = svg_report_open(cx->dir, "frf", cx->model, svgs, 2, &h);
  if (!f)
    return DM_EIO;
  svg_report_meta(f, cx->model, cx->sets, cx->n_sets, NULL);
  fprintf(f, "<p>Stepped sines of %g %s on <code>",
          cx->o.amplitude / cx->x_scale, cx->x_unit);
  cli_xml_escape(f, cx->drive);
  fprintf(f,
          "</code>, %d cycles each, the first harmonic of the last %d: "
          "K* = F^/X^ = K' + i K''.</p>\n<table border=\"1\" "
          "cellpadding=\"3\"><tr><th>f [Hz]</th><th>|K*| [N/%s]</th>"
          "<th>loss angle [deg]</th><th>K' [N/%s]</th><th>K'' [N/%s]</th>"
          "<th>force amplitude [N]</th><th>steps</th></tr>\n",
          cx->o.cycles, cx->o.eval_cycles, cx->x_unit, cx->x_unit, cx->x_unit);
  for (size_t k = 0; k < cx->n_f; k++) {
    const dm_frf_point *p = &cx->pts[k];
    if (!cx->ok[k])
      fprintf(f, "<tr><td>%.4g</td><td colspan=\"6\">failed</td></tr>\n",
              cx->f[k]);
    else
      fprintf(f,
              "<tr><td>%.4g</td><td>%.4g</td><td>%.2f</td><td>%.4g</td>"
              "<td>%.4g</td><td>%.4g</td><td>%ld</td></tr>\n",
              p->f, p->k_mag * cx->x_scale, p->loss_angle * 180 / M_PI,
              p->k_re * cx->x_scale, p->k_im * cx->x_scale, p->f_amp, p->steps);
  }
  fputs("</table>\n", f);
  return svg_report_close(h, f);
}

static void frf_free(frf_ctx *cx) {
  free(cx->f);
  free(cx->pts);
  free(cx->ok);
}

int cli_frf(int argc, char **argv) {
  frf_ctx cx = {
      .drive = "dyno.x",
      .force = "dyno.F",
      .dir = ".",
      .o = {.amplitude = 1e-3, .cycles = 6, .eval_cycles = 2, .samples = 200}};
  const char *amp = NULL, *freqs = "0.5..30 Hz";
  long points = 12, cycles = 6, eval = 2, samples = 200;
  dm_error aerr = {0};
  for (int i = 1; i < argc; i++) {
    const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
    if (cli_is_help(a)) {
      fputs(frf_usage, stdout);
      return 0;
    } else if (v && (strcmp(a, "--drive") == 0 || strcmp(a, "--force") == 0)) {
      if (cli_path_parse(a, v, &aerr))
        return cli_usage_error("frf", &aerr);
      *(a[2] == 'd' ? &cx.drive : &cx.force) = argv[++i];
    } else if (v && strcmp(a, "--amplitude") == 0) {
      amp = argv[++i];
    } else if (v && strcmp(a, "--frequencies") == 0) {
      freqs = argv[++i];
    } else if (v && (strcmp(a, "--points") == 0 || strcmp(a, "--cycles") == 0 ||
                     strcmp(a, "--eval") == 0 || strcmp(a, "--samples") == 0)) {
      long *dst = a[2] == 'p'   ? &points
                  : a[2] == 'c' ? &cycles
                  : a[2] == 'e' ? &eval
                                : &samples;
      long lo = a[2] == 'p' || a[2] == 'e' ? 1 : a[2] == 'c' ? 2 : 16;
      if (cli_count_parse(a, argv[++i], lo, 100000, dst, &aerr))
        return cli_usage_error("frf", &aerr);
    } else if (v && strcmp(a, "--set") == 0) {
      if (cx.n_sets == sizeof cx.sets / sizeof *cx.sets) {
        fprintf(stderr, "damper frf: more than %zu --set\n",
                sizeof cx.sets / sizeof *cx.sets);
        return DM_EUSAGE;
      }
      cx.sets[cx.n_sets++] = argv[++i];
    } else if (v && strcmp(a, "-o") == 0) {
      cx.dir = argv[++i];
    } else if (a[0] == '-' || cx.model) {
      fprintf(stderr, "damper frf: unexpected argument '%s'\n\n%s", a,
              frf_usage);
      return DM_EUSAGE;
    } else {
      cx.model = a;
    }
  }
  if (!cx.model) {
    fputs(frf_usage, stderr);
    return DM_EUSAGE;
  }
  if (eval >= cycles) {
    fprintf(stderr,
            "damper frf: --eval %ld: the cycles evaluated must be fewer than "
            "the %ld run (--cycles), the first lets the model settle\n",
            eval, cycles);
    return DM_EUSAGE;
  }
  cx.o.cycles = (int)cycles;
  cx.o.eval_cycles = (int)eval;
  cx.o.samples = (int)samples;
  if (amp && (cli_quantity_parse("--amplitude", amp, "m", -1, "1 mm",
                                 &cx.o.amplitude, &aerr)))
    return cli_usage_error("frf", &aerr);
  if (!(cx.o.amplitude > 0)) {
    fprintf(stderr, "damper frf: --amplitude: must be positive\n");
    return DM_EUSAGE;
  }
  cli_display_unit(amp, "m", "mm", cx.x_unit, sizeof cx.x_unit, &cx.x_scale);
  if (frf_parse_freqs(&cx, freqs, points, &aerr)) {
    frf_free(&cx);
    return cli_usage_error("frf", &aerr);
  }
  dm_error err = {0};
  dm_sim *s = NULL;
  int hd, hf;
  int rc =
      dm_sim_open(dm_builtin_register, cx.model, cx.sets, cx.n_sets, &s, &err);
  if (!rc)
    rc = dm_sim_input(s, cx.drive, &hd, &err);
  if (!rc)
    rc = dm_sim_output(s, cx.force, &hf, &err);
  cx.pts = calloc(cx.n_f, sizeof *cx.pts);
  cx.ok = calloc(cx.n_f, sizeof *cx.ok);
  if (!rc && (!cx.pts || !cx.ok))
    rc = dm_error_set(&err, DM_ENOMEM, "out of memory");
  static const char *const set[] = {
      "frf.csv",       "frf_mag.svg", "frf_mag.csv", "frf_angle.svg",
      "frf_angle.csv", "report.html", NULL};
  const char *extra[1] = {cx.model};
  cli_resdir rd = {.extra = extra, .n_extra = 1};
  if (!rc)
    rc = cli_resdir_begin(&rd, cx.dir, "frf", set, 0, &err);
  if (rc) {
    dm_sim_close(s);
    frf_free(&cx);
    return cli_fail(&err);
  }
  cli_progress pr;
  cli_progress_begin(&pr);
  size_t done = 0, failed = 0;
  for (size_t k = 0; k < cx.n_f && !cli_stop; k++) {
    dm_error e = {0};
    cli_progress_update(&pr, 0, "frf: %zu of %zu frequencies (%.4g Hz)", k,
                        cx.n_f, cx.f[k]);
    if (dm_frf_run(s, hd, hf, cx.f[k], &cx.o, &cx.pts[k], &e)) {
      fprintf(stderr, "damper frf: %.4g Hz failed: %s\n", cx.f[k], e.msg);
      failed++;
    } else
      cx.ok[k] = 1;
    done++;
  }
  cli_progress_update(&pr, 1, "frf: %zu of %zu frequencies", done, cx.n_f);
  cli_progress_end(&pr);
  dm_sim_close(s);
  rc = cli_resdir_mark(&rd, &err);
  if (!rc)
    rc = frf_write_csv(&cx, &err);
  if (!rc && (rc = frf_report(&cx)))
    dm_error_set(&err, rc, "%s: cannot write the plots and report", cx.dir);
  if (!rc)
    rc = cli_resdir_commit(&rd, &err);
  if (rc) {
    fprintf(stderr, "damper: %s\n", err.msg);
  } else {
    printf("%zu of %zu frequencies done, %zu failed; wrote %s/frf.csv, "
           "frf_mag.svg, frf_angle.svg and report.html\n",
           done, cx.n_f, failed, cx.dir);
    /* in N per the amplitude's unit, as the plots and the page */
    char hm[40], hr[40], hi[40];
    snprintf(hm, sizeof hm, "|K*| [N/%s]", cx.x_unit);
    snprintf(hr, sizeof hr, "K' [N/%s]", cx.x_unit);
    snprintf(hi, sizeof hi, "K'' [N/%s]", cx.x_unit);
    printf("%10s %14s %12s %14s %14s\n", "f [Hz]", hm, "loss [deg]", hr, hi);
    for (size_t k = 0; k < cx.n_f; k++)
      if (cx.ok[k])
        printf("%10.4g %14.6g %12.3f %14.6g %14.6g\n", cx.pts[k].f,
               cx.pts[k].k_mag * cx.x_scale, cx.pts[k].loss_angle * 180 / M_PI,
               cx.pts[k].k_re * cx.x_scale, cx.pts[k].k_im * cx.x_scale);
  }
  frf_free(&cx);
  if (!rc && cli_stop)
    return 128 + (int)cli_stop;
  return rc ? rc : failed ? DM_ESOLVER : 0;
}

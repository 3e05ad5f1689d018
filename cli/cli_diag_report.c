/* report.html of damper diagnose: one self-contained page with what was
 * run (svg_report_meta, as sweep and bench), the verdict, the candidates
 * and, per data file, the measured and simulated signal over the
 * excitation and the residuals over time (DIR/signal_K.svg and
 * DIR/residual_K.svg, each with its data as .csv beside it), in the
 * units of the data files' header. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "cli_diag.h"
#include "cli_svg.h"
#include "dm_csv.h"
#include "dm_file.h"
#include "dm_ident.h"

/* At most this many files get plots (the table lists all). */
#define REPORT_MAX_FILES 8

/* The units the page shows the compared signal (y) and the excitation
 * (x) in; a value shown is its SI value / scale. */
typedef struct report_units {
  char y[32], x[32];
  double ys, xs;
} report_units;

/* A command's default display unit for an SI unit, as sweep and bench
 * use them; the SI unit itself for the others. */
static const char *report_default(const char *si) {
  static const char *const map[][2] = {
      {"Pa", "bar"}, {"m^3/s", "l/min"}, {"m/s", "mm/s"}, {"m", "mm"}};
  for (size_t k = 0; k < sizeof map / sizeof *map; k++)
    if (strcmp(si, map[k][0]) == 0)
      return map[k][1];
  return si;
}

/* The unit of column `name` in the header of c, or NULL. */
static const char *report_header_unit(const dm_csv *c, const char *name) {
  size_t col;
  dm_error err;
  return c->n_cols && name && !dm_csv_find(c, name, &col, &err) ? c->units[col]
                                                                : NULL;
}

/* The user's units: those the first data file's header gives the compared
 * column and the drive column in (a dyno's velocity in the stroke's
 * length unit per second), else the defaults (bar, l/min, mm/s). */
static void report_units_of(const dm_diagnosis *dg, report_units *u) {
  const dm_experiment *e = &dg->s.e;
  dm_csv c = {0};
  dm_error err;
  /* read once more for its header (read before: a failure here can only
   * be memory, and leaves c empty: the defaults) */
  if (dg->s.n_data)
    dm_csv_read(dg->s.data[0].path, &c, &err);
  const char *yu = report_header_unit(&c, e->compare[0].column);
  const char *xu =
      e->n_drive ? report_header_unit(&c, e->drive[0].column) : NULL;
  cli_display_unit(yu, e->compare[0].unit, report_default(e->compare[0].unit),
                   u->y, sizeof u->y, &u->ys);
  if (e->kind == DM_EXP_DYNO) {
    char v[48];
    if (xu)
      snprintf(v, sizeof v, "%s/s", xu);
    cli_display_unit(xu ? v : NULL, "m/s", "mm/s", u->x, sizeof u->x, &u->xs);
  } else if (e->n_drive)
    cli_display_unit(xu, e->drive[0].unit, report_default(e->drive[0].unit),
                     u->x, sizeof u->x, &u->xs);
  else
    snprintf(u->x, sizeof u->x, "1"), u->xs = 1.0;
  dm_csv_free(&c);
}

/* A value of the compared signal in the page's unit (a cell, or "-"). */
static void report_cell(FILE *f, double v) {
  if (isfinite(v))
    fprintf(f, "<td>%.4g</td>", v);
  else
    fputs("<td>-</td>", f);
}

/* DIR/signal_K.svg (data, baseline, extended over the excitation) and
 * DIR/residual_K.svg (data - model over time), K = k + 1, with their
 * CSV: 0, DM_ENOMEM or DM_EIO. */
static int report_plots(const char *dir, const dm_diagnosis *dg, size_t k,
                        const report_units *u) {
  const dm_study *s = &dg->s;
  const dm_data *d = &s->data[k];
  size_t nc = s->e.n_compare, n = d->n;
  const dm_fit_result *ext = dm_diagnose_extended_fit(dg);
  const double *pb = dg->base.pred[k * nc], *pe = ext->pred[k * nc];
  double *x = cli_diag_excitation(dg, k);
  double *v = malloc(5 * n * sizeof *v + 1);
  int rc = x && v ? 0 : DM_ENOMEM;
  for (size_t i = 0; !rc && i < n; i++) {
    x[i] /= u->xs;
    v[i] = d->meas[0][i] / u->ys;
    v[n + i] = pb[i] / u->ys;
    v[2 * n + i] = pe[i] / u->ys;
    v[3 * n + i] = (d->meas[0][i] - pb[i]) / u->ys;
    v[4 * n + i] = (d->meas[0][i] - pe[i]) / u->ys;
  }
  char ext_label[128];
  snprintf(ext_label, sizeof ext_label, "extended (%s%s%s)",
           dm_effects[dg->cause].id, dg->cause2 ? " + " : "",
           dg->cause2 ? dm_effects[dg->cause2].id : "");
  /* one colour per model on both plots: the data black (measured, as on
   * the sweep and bench plots), the baseline red and dashed, the extended
   * model green, and each residual in its model's */
  svg_series a[3] = {{x, v, n, "data", 0, 0, -1},
                     {x, v + n, n, "baseline", 0, 1, 2},
                     {x, v + 2 * n, n, ext_label, 0, 0, 3}};
  svg_series r[2] = {{d->t, v + 3 * n, n, "data - baseline", 0, 1, 2},
                     {d->t, v + 4 * n, n, "data - extended", 0, 0, 3}};
  char title[512], ylab[300], xlab[300], path[4096];
  const char *slash = strrchr(d->path, '/');
  snprintf(title, sizeof title, "%s", slash ? slash + 1 : d->path);
  snprintf(ylab, sizeof ylab, "%s [%s]", s->e.compare[0].output, u->y);
  snprintf(xlab, sizeof xlab, "%s [%s]",
           s->e.kind == DM_EXP_DYNO    ? "velocity"
           : s->e.kind == DM_EXP_BENCH ? "flow"
           : s->e.n_drive              ? s->e.drive[0].param
                                       : "drive",
           u->x);
  if (!rc) {
    snprintf(path, sizeof path, "%s/signal_%zu.svg", dir, k + 1);
    rc = svg_plot_file(path, title, xlab, ylab, a, dg->cause ? 3 : 2, 640, 400);
  }
  if (!rc) {
    snprintf(path, sizeof path, "%s/residual_%zu.svg", dir, k + 1);
    rc = svg_plot_file(path, "residual over time", "time [s]", ylab, r,
                       dg->cause ? 2 : 1, 640, 300);
  }
  free(x);
  free(v);
  return rc;
}

/* The verdict, the noise and the gain, in the page's unit. */
static void report_verdict(FILE *f, const dm_diagnosis *dg, const char *u,
                           double us) {
  fprintf(f, "<p id=\"cause\">Cause: <b>%s%s%s</b> &mdash; ", dg->verdict,
          dg->cause2 ? " + " : "", dg->cause2 ? dm_effects[dg->cause2].id : "");
  cli_xml_escape(f, dg->cause ? dm_effects[dg->cause].physics
                    : dg->baseline_misfits
                        ? "the baseline misfits the data beyond noise and "
                          "no candidate explains it"
                        : dm_effects[0].physics);
  if (dg->cause2) {
    fputs("; ", f);
    cli_xml_escape(f, dm_effects[dg->cause2].physics);
  }
  fprintf(f, ".</p>\n<p>Noise estimated from the data: %.4g %s. ",
          dg->noise_rms / us, u);
  const dm_fit_result *ext = dm_diagnose_extended_fit(dg);
  if (dg->cause)
    fprintf(f, "Held-out RMS error %.4g &rarr; %.4g %s (%.1f %% lower).</p>\n",
            dg->base.rms_holdout / us, ext->rms_holdout / us, u,
            100.0 * (dg->base.rms_holdout - ext->rms_holdout) /
                dg->base.rms_holdout);
  else
    fprintf(f, "Baseline held-out RMS error %.4g %s: %s.</p>\n",
            dg->base.rms_holdout / us, u,
            dg->baseline_misfits ? "above the noise, no candidate explains it"
                                 : "within what the noise explains");
  if (dg->baseline_misfits) {
    fputs("<p id=\"phases\">Where the baseline's misfit lives: ", f);
    cli_xml_escape(f, dg->phases.words);
    fputs(".</p>\n", f);
  }
  dm_ident id;
  char words[4096];
  dm_ident_analyze(&dg->base, &id);
  dm_ident_words(&dg->base, &id, words, sizeof words);
  fputs("<p id=\"identifiability\">Baseline identifiability: ", f);
  cli_xml_escape(f, words);
  fputs("</p>\n", f);
  if (!dg->base.converged)
    fprintf(f,
            "<p><b>The baseline fit did not converge in %d "
            "iterations.</b></p>\n",
            dg->base.iterations);
}

static void report_candidates(FILE *f, const dm_diagnosis *dg, const char *u,
                              double us) {
  fprintf(f,
          "<h2>Candidates</h2>\n<table id=\"candidates\" border=\"1\" "
          "cellpadding=\"3\"><tr><th>effect</th><th>train RMS [%s]</th>"
          "<th>held-out RMS [%s]</th><th>BIC</th><th>gain</th>"
          "<th>parameters</th></tr>\n",
          u, u);
  for (size_t k = 0; k < DM_EFFECT_COUNT; k++) {
    const dm_candidate *c = &dg->cand[k];
    const dm_fit_result *r = k ? &c->fit : &dg->base;
    fprintf(f, "<tr><td>%s%s</td>", dm_effects[k].id,
            k == dg->cause ? " (cause)" : "");
    if (k && !c->fitted) {
      fputs("<td colspan=\"5\">", f);
      cli_xml_escape(f, !c->applicable ? "does not apply: "
                        : c->screened  ? ""
                                       : "fit failed: ");
      cli_xml_escape(f, c->reason);
      fputs("</td></tr>\n", f);
      continue;
    }
    report_cell(f, r->rms_train / us);
    report_cell(f, r->rms_holdout / us);
    report_cell(f, r->bic);
    fprintf(f, "<td>%.1f %%</td><td>", k ? 100.0 * c->gain : 0.0);
    for (size_t p = 0; p < r->n_par; p++) {
      /* no unit after a dimensionless value (mu_f) */
      const char *un = strcmp(r->units[p], "1") ? r->units[p] : "";
      cli_xml_escape(f, r->names[p]);
      if (r->at_bound[p])
        fprintf(f, " = %.4g %s (on its %s bound)<br>", r->value[p], un,
                r->at_bound[p] < 0 ? "lower" : "upper");
      else
        fprintf(f, " = %.4g &plusmn; %.2g %s<br>", r->value[p],
                1.96 * r->stderr_[p], un);
    }
    fputs("</td></tr>\n", f);
  }
  fputs("</table>\n", f);
}

static void report_files(FILE *f, const dm_diagnosis *dg,
                         const cli_diag_sig *sig, const char *u, double us) {
  const dm_study *s = &dg->s;
  fprintf(f,
          "<h2>Files</h2>\n<table id=\"files\" border=\"1\" "
          "cellpadding=\"3\"><tr><th>file</th><th>held out</th>"
          "<th>H data [%%]</th><th>H baseline [%%]</th><th>H extended "
          "[%%]</th><th>loop area data [%s]</th><th>baseline</th>"
          "<th>extended</th><th>RMS rising [%s]</th><th>RMS falling "
          "[%s]</th><th>drift [%s]</th><th>RMS baseline [%s]</th>"
          "<th>RMS extended [%s]</th></tr>\n",
          /* dp over flow: W; force over the stroke: J */
          s->e.kind == DM_EXP_BENCH  ? "W"
          : s->e.kind == DM_EXP_DYNO ? "J"
                                     : "SI",
          u, u, u, u, u);
  for (size_t k = 0; k < s->n_data; k++) {
    const cli_diag_sig *g = &sig[k];
    fputs("<tr><td>", f);
    cli_xml_escape(f, s->data[k].path);
    fprintf(f, "</td><td>%s</td>", g->holdout ? "yes" : "no");
    const double v[] = {g->h_data,          g->h_base,           g->h_ext,
                        g->area_data,       g->area_base,        g->area_ext,
                        g->rms_rising / us, g->rms_falling / us, g->drift / us,
                        g->rms_base / us,   g->rms_ext / us};
    for (size_t i = 0; i < sizeof v / sizeof v[0]; i++)
      report_cell(f, v[i]);
    fputs("</tr>\n", f);
  }
  fputs("</table>\n", f);
}

int cli_diag_report(const char *dir, const char *model, const char *const *sets,
                    size_t n_sets, const dm_diagnosis *dg,
                    const cli_diag_sig *sig) {
  const dm_study *s = &dg->s;
  report_units un;
  report_units_of(dg, &un);
  /* several compared signals: the RMS errors are of the scaled signals */
  int one = s->e.n_compare == 1;
  const char *u = one ? un.y : "scaled";
  double us = one ? un.ys : 1.0;
  size_t n_plot = s->n_data < REPORT_MAX_FILES ? s->n_data : REPORT_MAX_FILES;
  int rc = 0;
  for (size_t k = 0; k < n_plot && !rc; k++)
    rc = report_plots(dir, dg, k, &un);
  if (rc)
    return rc;
  dm_file *h;
  FILE *f = svg_report_open(dir, "diagnose", model, NULL, 0, &h);
  if (!f)
    return DM_EIO;
  svg_report_meta(f, model, sets, n_sets, NULL);
  report_verdict(f, dg, u, us);
  report_candidates(f, dg, u, us);
  report_files(f, dg, sig, u, us);
  fputs("<h2>Plots</h2>\n", f);
  for (size_t k = 0; k < n_plot; k++) {
    char a[64], b[64];
    snprintf(a, sizeof a, "signal_%zu.svg", k + 1);
    snprintf(b, sizeof b, "residual_%zu.svg", k + 1);
    const char *svgs[] = {a, b};
    svg_report_inline(f, dir, svgs, 2);
  }
  return svg_report_close(h, f);
}

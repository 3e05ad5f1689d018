/* report.html of damper diagnose: one self-contained page with the
 * verdict, the candidates and, per data file, the measured and simulated
 * signal over the excitation and the residuals over time. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "cli_diag.h"
#include "cli_svg.h"
#include "dm_file.h"
#include "dm_ident.h"

/* At most this many files get plots (the table lists all). */
#define REPORT_MAX_FILES 8

static void report_cell(FILE *f, double v) {
  if (isfinite(v))
    fprintf(f, "<td>%.4g</td>", v);
  else
    fputs("<td>-</td>", f);
}

static int report_file(FILE *f, const dm_diagnosis *dg, size_t k) {
  const dm_study *s = &dg->s;
  const dm_data *d = &s->data[k];
  size_t nc = s->e.n_compare;
  const dm_fit_result *ext = dm_diagnose_extended_fit(dg);
  const double *pb = dg->base.pred[k * nc], *pe = ext->pred[k * nc];
  double *x = cli_diag_excitation(dg, k);
  double *rb = malloc(d->n * sizeof *rb), *re = malloc(d->n * sizeof *re);
  int rc = 0;
  if (!x || !rb || !re) {
    rc = -1;
    goto done;
  }
  for (size_t i = 0; i < d->n; i++) {
    rb[i] = d->meas[0][i] - pb[i];
    re[i] = d->meas[0][i] - pe[i];
  }
  char ext_label[128];
  snprintf(ext_label, sizeof ext_label, "extended (%s%s%s)",
           dm_effects[dg->cause].id, dg->cause2 ? " + " : "",
           dg->cause2 ? dm_effects[dg->cause2].id : "");
  svg_series a[3] = {{x, d->meas[0], d->n, "data", 0, 0, 0},
                     {x, pb, d->n, "baseline", 0, 1, 0},
                     {x, pe, d->n, ext_label, 0, 0, 0}};
  svg_series r[2] = {{d->t, rb, d->n, "data - baseline", 0, 1, 0},
                     {d->t, re, d->n, "data - extended", 0, 0, 0}};
  char title[512], ylab[300];
  const char *slash = strrchr(d->path, '/');
  snprintf(title, sizeof title, "%s", slash ? slash + 1 : d->path);
  snprintf(ylab, sizeof ylab, "%s [%s]", s->e.compare[0].output,
           s->e.compare[0].unit);
  const char *xl = s->e.kind == DM_EXP_DYNO    ? "velocity [m/s]"
                   : s->e.kind == DM_EXP_BENCH ? "flow [m^3/s]"
                                               : s->e.drive[0].param;
  fputs("<div>\n", f);
  rc = svg_plot(f, title, xl, ylab, a, dg->cause ? 3 : 2, 640, 400);
  if (!rc)
    rc = svg_plot(f, "residual over time", "time [s]", ylab, r,
                  dg->cause ? 2 : 1, 640, 300);
  fputs("</div>\n", f);
done:
  free(x);
  free(rb);
  free(re);
  return rc;
}

int cli_diag_report(const char *path, const dm_diagnosis *dg,
                    const cli_diag_sig *sig, dm_error *err) {
  dm_file *h;
  FILE *f;
  int rc = dm_file_open(&h, &f, path, err);
  if (rc)
    return rc;
  const dm_study *s = &dg->s;
  const char *u = s->e.n_compare == 1 ? s->e.compare[0].unit : "scaled";
  fputs("<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\">"
        "<title>damper diagnose</title></head>\n<body style=\"font-family:"
        "sans-serif\">\n<h1>damper diagnose: ",
        f);
  cli_xml_escape(f, s->model);
  fprintf(f, "</h1>\n<p id=\"cause\">Cause: <b>%s%s%s</b> &mdash; ",
          dg->verdict, dg->cause2 ? " + " : "",
          dg->cause2 ? dm_effects[dg->cause2].id : "");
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
          dg->noise_rms, u);
  const dm_fit_result *ext = dm_diagnose_extended_fit(dg);
  if (dg->cause)
    fprintf(f, "Held-out RMS error %.4g &rarr; %.4g %s (%.1f %% lower).</p>\n",
            dg->base.rms_holdout, ext->rms_holdout, u,
            100.0 * (dg->base.rms_holdout - ext->rms_holdout) /
                dg->base.rms_holdout);
  else
    fprintf(f, "Baseline held-out RMS error %.4g %s: %s.</p>\n",
            dg->base.rms_holdout, u,
            dg->baseline_misfits ? "above the noise, no candidate explains it"
                                 : "within what the noise explains");
  if (dg->baseline_misfits) {
    fputs("<p id=\"phases\">Where the baseline's misfit lives: ", f);
    cli_xml_escape(f, dg->phases.words);
    fputs(".</p>\n", f);
  }
  {
    dm_ident id;
    char words[4096];
    dm_ident_analyze(&dg->base, &id);
    dm_ident_words(&dg->base, &id, words, sizeof words);
    fputs("<p id=\"identifiability\">Baseline identifiability: ", f);
    cli_xml_escape(f, words);
    fputs("</p>\n", f);
  }
  if (!dg->base.converged)
    fprintf(f,
            "<p><b>The baseline fit did not converge in %d "
            "iterations.</b></p>\n",
            dg->base.iterations);
  fputs("<h2>Candidates</h2>\n<table id=\"candidates\" border=\"1\" "
        "cellpadding=\"3\"><tr><th>effect</th><th>train RMS</th>"
        "<th>held-out RMS</th><th>BIC</th><th>gain</th><th>parameters</th>"
        "</tr>\n",
        f);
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
    report_cell(f, r->rms_train);
    report_cell(f, r->rms_holdout);
    report_cell(f, r->bic);
    fprintf(f, "<td>%.1f %%</td><td>", k ? 100.0 * c->gain : 0.0);
    for (size_t p = 0; p < r->n_par; p++) {
      cli_xml_escape(f, r->names[p]);
      if (r->at_bound[p])
        fprintf(f, " = %.4g %s (on its %s bound)<br>", r->value[p], r->units[p],
                r->at_bound[p] < 0 ? "lower" : "upper");
      else
        fprintf(f, " = %.4g &plusmn; %.2g %s<br>", r->value[p],
                1.96 * r->stderr_[p], r->units[p]);
    }
    fputs("</td></tr>\n", f);
  }
  fputs("</table>\n<h2>Files</h2>\n<table id=\"files\" border=\"1\" "
        "cellpadding=\"3\"><tr><th>file</th><th>held out</th>"
        "<th>H data [%]</th><th>H baseline [%]</th><th>H extended [%]</th>"
        "<th>loop area data</th><th>baseline</th><th>extended</th>"
        "<th>RMS rising</th><th>RMS falling</th><th>drift</th>"
        "<th>RMS baseline</th><th>RMS extended</th></tr>\n",
        f);
  for (size_t k = 0; k < s->n_data; k++) {
    const cli_diag_sig *g = &sig[k];
    fputs("<tr><td>", f);
    cli_xml_escape(f, s->data[k].path);
    fprintf(f, "</td><td>%s</td>", g->holdout ? "yes" : "no");
    const double v[] = {g->h_data,     g->h_base,      g->h_ext,
                        g->area_data,  g->area_base,   g->area_ext,
                        g->rms_rising, g->rms_falling, g->drift,
                        g->rms_base,   g->rms_ext};
    for (size_t i = 0; i < sizeof v / sizeof v[0]; i++)
      report_cell(f, v[i]);
    fputs("</tr>\n", f);
  }
  fputs("</table>\n<h2>Plots</h2>\n", f);
  for (size_t k = 0; k < s->n_data && k < REPORT_MAX_FILES && !rc; k++)
    if (report_file(f, dg, k))
      rc = dm_error_set(err, DM_ENOMEM, "%s: out of memory", path);
  fputs("</body></html>\n", f);
  if (rc) {
    dm_file_abort(h);
    return rc;
  }
  return dm_file_commit(h, err);
}

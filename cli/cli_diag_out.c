/* Residual signatures and diagnosis.json of damper diagnose. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "cli_diag.h"
#include "dm_file.h"
#include "dm_hyst.h"
#include "dm_signature.h"

double *cli_diag_excitation(const dm_diagnosis *dg, size_t f) {
  const dm_data *d = &dg->s.data[f];
  double *x = malloc(d->n * sizeof *x);
  if (!x)
    return NULL;
  if (dg->s.e.kind == DM_EXP_DYNO)
    dm_data_drive_rate(d, 0, x); /* the stroke's velocity, noise smoothed */
  else
    memcpy(x, d->drive[0], d->n * sizeof *x);
  return x;
}

static double sig_rms(const double *a, const double *b, size_t n) {
  double s = 0;
  size_t k = 0;
  for (size_t i = 0; i < n; i++)
    if (isfinite(b[i])) {
      s += (a[i] - b[i]) * (a[i] - b[i]);
      k++;
    }
  return k ? sqrt(s / (double)k) : NAN;
}

/* H of Eq. 5: on a bench as `damper bench` computes it (one ramp up and
 * down); over a signed, cycling excitation (a dyno's velocity) with both
 * branches told apart by the excitation's direction. */
static double sig_h(dm_exp_kind kind, const double *x, const double *y,
                    size_t n) {
  if (kind == DM_EXP_BENCH) {
    dm_hyst h;
    dm_error e;
    return dm_hyst_width(x, y, n, NULL, &h, &e) ? NAN : h.H;
  }
  return dm_sig_hysteresis(x, y, n, 40);
}

void cli_diag_signatures(const dm_diagnosis *dg, cli_diag_sig *sig) {
  const dm_study *s = &dg->s;
  size_t nc = s->e.n_compare;
  const dm_fit_result *ext = dm_diagnose_extended_fit(dg);
  for (size_t f = 0; f < s->n_data; f++) {
    const dm_data *d = &s->data[f];
    cli_diag_sig *g = &sig[f];
    const double *y = d->meas[0], *pb = dg->base.pred[f * nc],
                 *pe = ext->pred[f * nc];
    double *x = cli_diag_excitation(dg, f);
    double *r = malloc(d->n * sizeof *r);
    g->h_data = g->h_base = g->h_ext = NAN;
    if (x && r) {
      /* H and areas over the loop the data traces: the excitation on the
       * x axis for a bench (flow), the stroke for the dyno's area */
      const double *xa = s->e.kind == DM_EXP_DYNO ? d->drive[0] : x;
      g->h_data = sig_h(s->e.kind, x, y, d->n);
      g->h_base = sig_h(s->e.kind, x, pb, d->n);
      g->h_ext = sig_h(s->e.kind, x, pe, d->n);
      g->area_data = dm_sig_loop_area(xa, y, d->n);
      g->area_base = dm_sig_loop_area(xa, pb, d->n);
      g->area_ext = dm_sig_loop_area(xa, pe, d->n);
      double su = 0, sd = 0, nu = 0, nd = 0, mu = 0, md = 0;
      for (size_t i = 0; i < d->n; i++) {
        r[i] = y[i] - pb[i];
        int up = i + 1 < d->n ? x[i + 1] > x[i] : x[i] > x[i - 1];
        if (up) {
          su += r[i] * r[i];
          mu += r[i];
          nu++;
        } else {
          sd += r[i] * r[i];
          md += r[i];
          nd++;
        }
      }
      g->rms_rising = nu ? sqrt(su / nu) : NAN;
      g->rms_falling = nd ? sqrt(sd / nd) : NAN;
      g->loop_bias = (nd ? md / nd : 0) - (nu ? mu / nu : 0);
      g->drift = dm_sig_slope(d->t, r, d->n) * (d->t[d->n - 1] - d->t[0]);
    }
    g->rms_base = sig_rms(y, pb, d->n);
    g->rms_ext = sig_rms(y, pe, d->n);
    for (size_t i = 0; i < d->n; i++)
      g->holdout |= !s->train[f][i];
    free(x);
    free(r);
  }
}

static void diag_json_fit(FILE *f, const dm_fit_result *r) {
  cli_fit_json(f, r, "      ");
}

int cli_diag_json(const char *path, const dm_diagnosis *dg,
                  const cli_diag_sig *sig, dm_error *err) {
  dm_file *h;
  FILE *f;
  int rc = dm_file_open(&h, &f, path, err);
  if (rc)
    return rc;
  const dm_study *s = &dg->s;
  const dm_candidate *cc = dm_diagnose_extended(dg);
  const dm_fit_result *ext = dm_diagnose_extended_fit(dg);
  fputs("{\n  \"model\": ", f);
  cli_json_str(f, s->model);
  fputs(",\n  \"data\": [", f);
  for (size_t i = 0; i < s->n_data; i++) {
    fprintf(f, "%s", i ? ", " : "");
    cli_json_str(f, s->data[i].path);
  }
  fprintf(f, "],\n  \"kind\": \"%s\",\n  \"cause\": \"%s\",\n  \"physics\": ",
          s->e.kind == DM_EXP_DYNO    ? "dyno"
          : s->e.kind == DM_EXP_BENCH ? "bench"
                                      : "other",
          dg->verdict);
  cli_json_str(f, dg->cause ? dm_effects[dg->cause].physics
                  : dg->baseline_misfits
                      ? "the baseline misfits the data beyond noise and no "
                        "candidate explains it: the model's form is wrong "
                        "where the misfit lives"
                      : dm_effects[0].physics);
  fputs(",\n  \"causes\": [", f);
  if (dg->cause)
    fprintf(f, "\"%s\"", dm_effects[dg->cause].id);
  if (dg->cause2)
    fprintf(f, ", \"%s\"", dm_effects[dg->cause2].id);
  fputs("],\n  \"groups\": ", f);
  if (dg->groups_words[0]) {
    fputs("{\"words\": ", f);
    cli_json_str(f, dg->groups_words);
    fprintf(f, ", \"explained\": %s}", dg->groups_explained ? "true" : "false");
  } else
    fputs("null", f);
  fputs(",\n  \"drive_reconstruction_effect\": ", f);
  cli_json_num(f, dg->drive_effect);
  fputs(",\n  \"misfit_by_phase\": {\"words\": ", f);
  cli_json_str(f, dg->phases.words);
  fputs(", \"drift_share\": ", f);
  cli_json_num(f, dg->phases.drift_share);
  fputs(", \"phases\": [", f);
  for (size_t p = 0; p < DM_PHASE_COUNT; p++) {
    const dm_phase *ph = &dg->phases.ph[p];
    fprintf(f, "%s{\"phase\": ", p ? ", " : "");
    cli_json_str(f, ph->name);
    fputs(", \"share_of_samples\": ", f);
    cli_json_num(f, ph->share_t);
    fputs(", \"share_of_excess\": ", f);
    cli_json_num(f, ph->share);
    fputs(", \"rms\": ", f);
    cli_json_num(f, ph->rms);
    fputs(", \"bias\": ", f);
    cli_json_num(f, ph->bias);
    fputc('}', f);
  }
  fputs("]}", f);
  fputs(",\n  \"rms_unit\": ", f);
  cli_json_str(f, s->e.n_compare == 1 ? s->e.compare[0].unit : "scaled");
  fputs(",\n  \"noise_rms\": ", f);
  cli_json_num(f, dg->noise_rms);
  fprintf(f, ",\n  \"baseline_misfits\": %s",
          dg->baseline_misfits ? "true" : "false");
  fputs(",\n  \"baseline\": {\n", f);
  diag_json_fit(f, &dg->base);
  fputs("\n  },\n  \"extended_all_data\": ", f);
  if (dg->final_ok) {
    fputs("{\n", f);
    diag_json_fit(f, &dg->final);
    fputs("\n  }", f);
  } else
    fputs("null", f);
  fputs(",\n  \"second_round\": [", f);
  int first = 1;
  for (size_t k = 1; dg->cause && k < DM_EFFECT_COUNT; k++) {
    const dm_candidate *c = &dg->second[k];
    if (!c->fitted)
      continue;
    fprintf(f,
            "%s\n    {\"id\": \"%s+%s\", \"wins\": %s, \"null_inside\": %s, "
            "\"effect_at_bound\": %s, \"gain\": ",
            first ? "" : ",", dm_effects[dg->cause].id, dm_effects[k].id,
            c->wins ? "true" : "false", c->null_inside ? "true" : "false",
            c->effect_at_bound ? "true" : "false");
    cli_json_num(f, c->gain);
    fputs(", \"holdout_rms\": ", f);
    cli_json_num(f, c->fit.rms_holdout);
    fputs(", \"bic\": ", f);
    cli_json_num(f, c->fit.bic);
    fputc('}', f);
    first = 0;
  }
  fputs("],\n  \"candidates\": [", f);
  first = 1;
  for (size_t k = 0; k < DM_EFFECT_COUNT; k++) {
    const dm_candidate *c = &dg->cand[k];
    if (!c->applicable)
      continue;
    fprintf(f, "%s\n    {\n      \"id\": \"%s\",\n      \"fitted\": %s,\n",
            first ? "" : ",", dm_effects[k].id, c->fitted ? "true" : "false");
    first = 0;
    fprintf(f,
            "      \"wins\": %s,\n      \"null_inside\": %s,\n      "
            "\"effect_at_bound\": %s,\n      \"gain\": ",
            k && c->wins ? "true" : "false",
            k && c->null_inside ? "true" : "false",
            k && c->effect_at_bound ? "true" : "false");
    cli_json_num(f, k ? c->gain : 0.0);
    fputs(",\n      \"effect_params\": ", f);
    cli_json_str(f, c->effect_params);
    if (k && !c->fitted) {
      fprintf(f, ",\n      \"%s\": ", c->screened ? "screened" : "error");
      cli_json_str(f, c->reason);
      fputs("\n    }", f);
      continue;
    }
    fputs(",\n", f);
    diag_json_fit(f, k ? &c->fit : &dg->base);
    fputs("\n    }", f);
  }
  fputs("\n  ],\n  \"not_applicable\": {", f);
  first = 1;
  for (size_t k = 1; k < DM_EFFECT_COUNT; k++)
    if (!dg->cand[k].applicable) {
      fprintf(f, "%s\"%s\": ", first ? "" : ", ", dm_effects[k].id);
      cli_json_str(f, dg->cand[k].reason);
      first = 0;
    }
  fputs("},\n  \"gain\": {\"holdout_rms_before\": ", f);
  cli_json_num(f, dg->base.rms_holdout);
  fputs(", \"holdout_rms_after\": ", f);
  cli_json_num(f, ext->rms_holdout);
  fputs(", \"absolute\": ", f);
  cli_json_num(f, dg->base.rms_holdout - ext->rms_holdout);
  fputs(", \"fraction\": ", f);
  cli_json_num(f, dg->cause ? (dg->base.rms_holdout - ext->rms_holdout) /
                                  dg->base.rms_holdout
                            : 0.0);
  fputs("},\n  \"effect\": {", f);
  first = 1;
  const dm_fit_result *fr = dg->final_ok ? &dg->final : ext;
  for (size_t k = 0; cc && k < fr->n_par; k++)
    if (dm_diagnose_is_cause_param(dg, fr->names[k])) {
      fprintf(f, "%s", first ? "" : ", ");
      cli_json_str(f, fr->names[k]);
      fputs(": {\"value\": ", f);
      cli_json_num(f, fr->value[k]);
      fputs(", \"stderr\": ", f);
      cli_json_num(f, fr->stderr_[k]);
      fputs(", \"uncertainty\": ", f);
      cli_json_num(f, 1.96 * fr->stderr_[k]);
      fputs(", \"unit\": ", f);
      cli_json_str(f, fr->units[k]);
      fprintf(f, ", \"at_bound\": %s", fr->at_bound[k] ? "true" : "false");
      fprintf(f, ", \"all_data\": %s}", dg->final_ok ? "true" : "false");
      first = 0;
    }
  fputs("},\n  \"files\": [", f);
  for (size_t i = 0; i < s->n_data; i++) {
    const cli_diag_sig *g = &sig[i];
    fprintf(f, "%s\n    {\"file\": ", i ? "," : "");
    cli_json_str(f, s->data[i].path);
    fprintf(f, ", \"held_out\": %s", g->holdout ? "true" : "false");
    const char *names[] = {"H_data",     "H_baseline",    "H_extended",
                           "area_data",  "area_baseline", "area_extended",
                           "rms_rising", "rms_falling",   "loop_bias",
                           "drift",      "rms_baseline",  "rms_extended"};
    const double vals[] = {g->h_data,     g->h_base,      g->h_ext,
                           g->area_data,  g->area_base,   g->area_ext,
                           g->rms_rising, g->rms_falling, g->loop_bias,
                           g->drift,      g->rms_base,    g->rms_ext};
    for (size_t k = 0; k < sizeof vals / sizeof vals[0]; k++) {
      fprintf(f, ", \"%s\": ", names[k]);
      cli_json_num(f, vals[k]);
    }
    fputc('}', f);
  }
  fprintf(f, "\n  ],\n  \"seconds\": %.3f\n}\n", dg->seconds);
  return dm_file_commit(h, err);
}

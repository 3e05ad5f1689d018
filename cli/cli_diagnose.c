/* damper diagnose: what the simulation gets wrong, its physical cause,
 * the extended model and the gain (analysis/dm_diagnose.c). Writes
 * diagnosis.json, extended.yaml, baseline.yaml and report.html. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "cli_diag.h"
#include "cli_progress.h"
#include "cli_resdir.h"
#include "dm_file.h"
#include "dm_ident.h"

static const char diag_usage[] =
    "usage: damper diagnose MODEL.yaml --data A.csv [--data B.csv ...]\n"
    "                       [-o DIR] [--set comp.param=VALUE ...]\n"
    "                       [-j N|--jobs N]\n"
    "                       [--max-iter N] [--starts N] [-q]\n"
    "                       [--group NAME --data A.csv ... --per-group P]\n"
    "\n"
    "Fits the model (its `fit:` parameters and sensor offsets) to the data,\n"
    "then each candidate extension: disc_friction, compressibility,\n"
    "cavitation, gas_release, thermal, seal_friction, compliance (those\n"
    "that apply to the model).\n"
    "Held out from every fit: the last third in time of every file. The\n"
    "cause is the candidate with the\n"
    "lowest held-out error among those that lower the BIC by more than 10\n"
    "and remove more than a quarter of the baseline's misfit above the\n"
    "noise (and more than the noise's scatter);\n"
    "otherwise 'none' (docs/diagnose.md). Writes DIR/diagnosis.json,\n"
    "DIR/extended.yaml (the model with the cause, fitted),\n"
    "DIR/baseline.yaml (the fitted baseline), DIR/candidates/*.yaml and\n"
    "DIR/report.html (DIR defaults to 'diagnosis'; the model file, its\n"
    "SHA-256, the --set values, the version and the date on the page; per\n"
    "file the plots DIR/signal_K.svg and DIR/residual_K.svg, each with its\n"
    "data as .csv beside it, in the units of the data's header). Candidates\n"
    "are fitted in parallel: -j N (-jN, --jobs N) threads (default: all\n"
    "cores).\n";

static const char *diag_unit(const dm_diagnosis *dg) {
  return dg->s.e.n_compare == 1 ? dg->s.e.compare[0].unit : "(scaled)";
}

/* What the candidate table says after a candidate's gain: that it wins,
 * or why a gain does not count. */
static const char *diag_mark(const dm_candidate *c) {
  if (c->wins)
    return "  wins";
  if (c->effect_at_bound)
    return "  (an effect parameter on its bound: it stands in for something "
           "else)";
  if (c->null_inside)
    return "  (its effect is within the interval of none: the gain is the "
           "refit's)";
  return "";
}

static void diag_print(const dm_diagnosis *dg, const cli_diag_sig *sig) {
  const dm_study *s = &dg->s;
  const char *u = diag_unit(dg);
  printf("diagnose: %s on %zu file%s (%zu samples, %zu held out); noise "
         "%.4g %s; solver rtol %.3g\n",
         s->model, s->n_data, s->n_data == 1 ? "" : "s",
         dg->base.n_train + dg->base.n_holdout, dg->base.n_holdout,
         dg->noise_rms, u, dg->rtol);
  printf("  %-18s %12s %14s %12s %8s\n", "candidate", "train RMS",
         "held-out RMS", "BIC", "gain");
  for (size_t k = 0; k < DM_EFFECT_COUNT; k++) {
    const dm_candidate *c = &dg->cand[k];
    const dm_fit_result *r = k ? &c->fit : &dg->base;
    if (k && !c->fitted) {
      printf("  %-18s %s\n", dm_effects[k].id,
             !c->applicable ? "does not apply"
             : c->screened  ? "screened out (alone, no lower held-out error)"
                            : "fit failed");
      continue;
    }
    printf("  %-18s %12.4g %14.4g %12.1f %7.1f%%%s\n", dm_effects[k].id,
           r->rms_train, r->rms_holdout, r->bic, k ? 100.0 * c->gain : 0.0,
           k ? diag_mark(c) : "");
  }
  for (size_t k = 1; dg->cause && k < DM_EFFECT_COUNT; k++) {
    const dm_candidate *c = &dg->second[k];
    if (!c->fitted)
      continue;
    char nm[64];
    snprintf(nm, sizeof nm, "+ %s", dm_effects[k].id);
    printf("  %-18s %12.4g %14.4g %12.1f %7.1f%%%s\n", nm, c->fit.rms_train,
           c->fit.rms_holdout, c->fit.bic, 100.0 * c->gain, diag_mark(c));
  }
  if (!dg->base.converged)
    printf("the baseline fit did NOT converge in %d iterations: the verdict "
           "below rests on a fit that may not be its best\n",
           dg->base.iterations);
  dm_ident id;
  char words[4096];
  dm_ident_analyze(&dg->base, &id);
  dm_ident_words(&dg->base, &id, words, sizeof words);
  printf("  baseline identifiability: %s\n", words);
  const dm_candidate *c = dm_diagnose_extended(dg);
  if (dg->cause2)
    printf("causes: %s + %s (%s; %s)\n", dm_effects[dg->cause].id,
           dm_effects[dg->cause2].id, dm_effects[dg->cause].physics,
           dm_effects[dg->cause2].physics);
  else if (dg->cause)
    printf("cause: %s (%s)\n", dm_effects[dg->cause].id,
           dm_effects[dg->cause].physics);
  else
    printf("cause: %s\n", dg->verdict);
  if (c) {
    printf("  held-out RMS error %.4g -> %.4g %s (%.1f %% lower)\n",
           dg->base.rms_holdout, c->fit.rms_holdout, u,
           100.0 * (dg->base.rms_holdout - c->fit.rms_holdout) /
               dg->base.rms_holdout);
    const dm_fit_result *fr = dg->final_ok ? &dg->final : &c->fit;
    for (size_t k = 0; k < fr->n_par; k++) {
      if (!dm_diagnose_is_cause_param(dg, fr->names[k]))
        continue;
      const char *sp = strcmp(fr->units[k], "1") ? " " : "";
      const char *un = strcmp(fr->units[k], "1") ? fr->units[k] : "";
      if (fr->at_bound[k])
        printf("  %s = %.5g%s%s, on its %s bound: the data push it further "
               "(no interval)\n",
               fr->names[k], fr->value[k], sp, un,
               fr->at_bound[k] < 0 ? "lower" : "upper");
      else
        printf("  %s = %.5g +/- %.2g%s%s (95 %%; refitted on all the "
               "data)\n",
               fr->names[k], fr->value[k], 1.96 * fr->stderr_[k], sp, un);
    }
    if (!dg->final_ok)
      printf("  (the refit on all the data failed: %s)\n", dg->final_msg);
  } else if (strcmp(dg->verdict, "model-form") == 0)
    printf("  the baseline's held-out error %.4g %s is %.1f times the noise "
           "and no candidate explains it: %s\n",
           dg->base.rms_holdout, u, dg->base.rms_holdout / dg->noise_rms,
           dg->phases.words);
  else if (dg->baseline_misfits)
    printf("  the baseline's held-out error %.4g %s is %.2f times the noise "
           "and %.2f %% of the signal's range (model-form needs more than "
           "%.0f times and %.0f %%), and no candidate explains it (%s)\n",
           dg->base.rms_holdout, u, dg->base.rms_holdout / dg->noise_rms,
           100.0 * dg->base.rms_holdout / dg->range, DM_DIAG_MODEL_FORM,
           100.0 * DM_DIAG_MODEL_FORM_RANGE, dg->phases.words);
  else
    printf("  the baseline's held-out error %.4g %s is what the noise "
           "explains\n",
           dg->base.rms_holdout, u);
  if (isfinite(dg->drive_effect))
    printf("  drive reconstruction: driven through every sample instead of "
           "its smoothing, the fitted baseline changes by %.3g %s RMS (at "
           "most that much of the misfit can come from the drive)\n",
           dg->drive_effect, u);
  if (dg->groups_words[0])
    printf("  %s\n", dg->groups_words);
  if (isfinite(sig[0].h_data))
    printf("  H (Eq. 5, %s): data %.2f %%, baseline %.2f %%, extended %.2f "
           "%%\n",
           s->e.kind == DM_EXP_DYNO ? "force over velocity"
                                    : "pressure over flow",
           sig[0].h_data, sig[0].h_base, sig[0].h_ext);
  printf("  %.1f s\n", dg->seconds);
}

/* The diagnosis' stages on stderr, once it has run a second
 * (cli_progress; dm_diagnose calls one at a time). */
static void diag_progress(void *user, const char *what) {
  cli_progress_update(user, 0, "diagnose: %s", what);
}

int cli_diagnose(int argc, char **argv) {
  cli_fit_args a;
  int rc = cli_fit_opts(argc, argv, diag_usage, &a);
  if (rc) {
    cli_fit_args_free(&a);
    return rc < 0 ? 0 : rc;
  }
  const char *dir = a.dir ? a.dir : "diagnosis";
  dm_error err = {0};
  /* Everything is written into a staging directory inside DIR and moved
   * in as a set at the end (cli_resdir.c): an interrupted or failed
   * diagnosis leaves the previous results whole. */
  static const char *const set[] = {"diagnosis.json",    "extended.yaml",
                                    "baseline.yaml",     "report.html",
                                    "signal_*.svg",      "signal_*.csv",
                                    "residual_*.svg",    "residual_*.csv",
                                    "candidates/*.yaml", NULL};
  cli_resdir rd = {0};
  const char **extra = calloc(a.n_data + 1, sizeof *extra);
  if (!extra) {
    cli_fit_args_free(&a);
    fputs("damper: out of memory\n", stderr);
    return DM_ENOMEM;
  }
  extra[0] = a.model;
  for (size_t i = 0; i < a.n_data; i++)
    extra[i + 1] = a.data[i];
  rd.extra = extra;
  rd.n_extra = a.n_data + 1;
  if ((rc = cli_resdir_begin(&rd, dir, "diagnose", set, 1, &err))) {
    free(extra);
    cli_fit_args_free(&a);
    return cli_fail(&err);
  }
  dm_groups grp;
  cli_fit_groups(&a, &grp);
  const char *stage = cli_resdir_where(&rd);
  cli_progress prog;
  cli_progress_begin(&prog);
  dm_diagnose_opts o = {.dir = stage,
                        .sets = a.sets,
                        .n_sets = a.n_sets,
                        .threads = a.threads,
                        .max_iter = a.max_iter,
                        .starts = a.starts,
                        .groups = &grp,
                        .progress = a.quiet ? NULL : diag_progress,
                        .progress_user = &prog};
  dm_diagnosis dg;
  rc = dm_diagnose_run(a.model, a.data, a.n_data, &o, &dg, &err);
  cli_progress_end(&prog);
  if (!rc && cli_stop) { /* fits stopped half way decide nothing */
    dm_diagnose_free(&dg);
    rc = dm_error_set(&err, DM_EINTR,
                      "diagnose interrupted by %s; %s left as it was",
                      cli_signal_name((int)cli_stop), dir);
  }
  if (rc) {
    cli_resdir_abort(&rd);
    free(extra);
    cli_fit_args_free(&a);
    return cli_fail(&err);
  }
  cli_diag_sig *sig = calloc(dg.s.n_data, sizeof *sig);
  if (!sig) {
    cli_resdir_abort(&rd);
    free(extra);
    dm_diagnose_free(&dg);
    cli_fit_args_free(&a);
    fputs("damper: out of memory\n", stderr);
    return DM_ENOMEM;
  }
  cli_diag_signatures(&dg, sig);
  if (!a.quiet)
    diag_print(&dg, sig);
  char path[4096];
  snprintf(path, sizeof path, "%s/diagnosis.json", stage);
  rc = cli_diag_json(path, &dg, sig, &err);
  const dm_candidate *c = dm_diagnose_extended(&dg);
  if (!rc) {
    snprintf(path, sizeof path, "%s/baseline.yaml", stage);
    rc = dm_fit_write_yaml(path, dg.s.model, &dg.s.e, &dg.base,
                           "the baseline, fitted", &err);
  }
  if (!rc) {
    char note[300];
    snprintf(note, sizeof note, "the model extended with '%s%s%s', fitted",
             dm_effects[dg.cause].id, dg.cause2 ? "' and '" : "",
             dg.cause2 ? dm_effects[dg.cause2].id : "");
    snprintf(path, sizeof path, "%s/extended.yaml", stage);
    rc = dg.cause
             ? dm_fit_write_yaml(path, c->path,
                                 dg.final_ok ? &dg.final_e : &c->e,
                                 dg.final_ok ? &dg.final : &c->fit, note, &err)
             : dm_fit_write_yaml(path, dg.s.model, &dg.s.e, &dg.base,
                                 "no cause found: the fitted baseline", &err);
  }
  if (!rc && (rc = cli_diag_report(stage, a.model, a.sets, a.n_sets, &dg, sig)))
    dm_error_set(&err, rc, "%s: cannot write the plots and report", dir);
  if (!rc && cli_stop)
    rc = dm_error_set(&err, DM_EINTR,
                      "diagnose interrupted by %s; %s left as it was",
                      cli_signal_name((int)cli_stop), dir);
  if (!rc)
    rc = cli_resdir_commit(&rd, &err);
  else
    cli_resdir_abort(&rd);
  free(extra);
  if (!rc && !a.quiet)
    printf("wrote %s/diagnosis.json, extended.yaml, baseline.yaml, "
           "report.html (plots signal_K.svg, residual_K.svg and their "
           ".csv)\n",
           dir);
  free(sig);
  dm_diagnose_free(&dg);
  cli_fit_args_free(&a);
  return rc ? cli_fail(&err) : 0;
}

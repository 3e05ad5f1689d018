/* damper diagnose: what the simulation gets wrong, its physical cause,
 * the extended model and the gain (analysis/dm_diagnose.c). Writes
 * diagnosis.json, extended.yaml, baseline.yaml and report.html. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "cli_diag.h"
#include "cli_resdir.h"
#include "dm_file.h"

static const char diag_usage[] =
    "usage: damper diagnose MODEL.yaml --data A.csv [--data B.csv ...]\n"
    "                       [-o DIR] [--set comp.param=VALUE ...] [-j N]\n"
    "                       [--max-iter N] [-q]\n"
    "\n"
    "Fits the model (its `fit:` parameters and sensor offsets) to the data,\n"
    "then each candidate extension: disc_friction, compressibility,\n"
    "cavitation, thermal, seal_friction (those that apply to the model).\n"
    "Held out from every fit: the last third in time of every file. The\n"
    "cause is the candidate with the\n"
    "lowest held-out error among those that lower the BIC by more than 10\n"
    "and remove more than a quarter of the baseline's misfit above the\n"
    "noise (and more than the noise's scatter);\n"
    "otherwise 'none' (docs/diagnose.md). Writes DIR/diagnosis.json,\n"
    "DIR/extended.yaml (the model with the cause, fitted),\n"
    "DIR/baseline.yaml (the fitted baseline), DIR/candidates/*.yaml and\n"
    "DIR/report.html (DIR defaults to 'diagnosis'). Candidates are fitted\n"
    "in parallel on -j threads (default: all cores).\n";

static const char *diag_unit(const dm_diagnosis *dg) {
  return dg->s.e.n_compare == 1 ? dg->s.e.compare[0].unit : "(scaled)";
}

static void diag_print(const dm_diagnosis *dg, const cli_diag_sig *sig) {
  const dm_study *s = &dg->s;
  const char *u = diag_unit(dg);
  printf("diagnose: %s on %zu file%s (%zu samples, %zu held out); noise "
         "%.4g %s\n",
         s->model, s->n_data, s->n_data == 1 ? "" : "s",
         dg->base.n_train + dg->base.n_holdout, dg->base.n_holdout,
         dg->noise_rms, u);
  printf("  %-18s %12s %14s %12s %8s\n", "candidate", "train RMS",
         "held-out RMS", "BIC", "gain");
  for (size_t k = 0; k < DM_EFFECT_COUNT; k++) {
    const dm_candidate *c = &dg->cand[k];
    const dm_fit_result *r = k ? &c->fit : &dg->base;
    if (k && !c->fitted) {
      printf("  %-18s %s\n", dm_effects[k].id,
             c->applicable ? "fit failed" : "does not apply");
      continue;
    }
    printf("  %-18s %12.4g %14.4g %12.1f %7.1f%%%s\n", dm_effects[k].id,
           r->rms_train, r->rms_holdout, r->bic, k ? 100.0 * c->gain : 0.0,
           k && c->wins ? "  wins" : "");
  }
  const dm_candidate *c = &dg->cand[dg->cause];
  printf("cause: %s (%s)\n", dm_effects[dg->cause].id,
         dm_effects[dg->cause].physics);
  if (dg->cause) {
    printf("  held-out RMS error %.4g -> %.4g %s (%.1f %% lower)\n",
           dg->base.rms_holdout, c->fit.rms_holdout, u, 100.0 * c->gain);
    const dm_fit_result *fr = dg->final_ok ? &dg->final : &c->fit;
    for (size_t k = 0; k < fr->n_par; k++)
      if (dm_diagnose_is_effect_param(c->effect_params, fr->names[k]))
        printf("  %s = %.5g +/- %.2g%s%s (95 %%; refitted on all the "
               "data)\n",
               fr->names[k], fr->value[k], 1.96 * fr->stderr_[k],
               strcmp(fr->units[k], "1") ? " " : "",
               strcmp(fr->units[k], "1") ? fr->units[k] : "");
    if (!dg->final_ok)
      printf("  (the refit on all the data failed: %s)\n", dg->final_msg);
  } else
    printf("  the baseline's held-out error %.4g %s is %s\n",
           dg->base.rms_holdout, u,
           dg->baseline_misfits
               ? "above the noise, but no candidate explains it"
               : "what the noise explains");
  if (isfinite(sig[0].h_data))
    printf("  H (Eq. 5, %s): data %.2f %%, baseline %.2f %%, extended %.2f "
           "%%\n",
           s->e.kind == DM_EXP_DYNO ? "force over velocity"
                                    : "pressure over flow",
           sig[0].h_data, sig[0].h_base, sig[0].h_ext);
  printf("  %.1f s\n", dg->seconds);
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
  const char *stage = cli_resdir_where(&rd);
  dm_diagnose_opts o = {.dir = stage,
                        .sets = a.sets,
                        .n_sets = a.n_sets,
                        .threads = a.threads,
                        .max_iter = a.max_iter};
  dm_diagnosis dg;
  rc = dm_diagnose_run(a.model, a.data, a.n_data, &o, &dg, &err);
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
  const dm_candidate *c = &dg.cand[dg.cause];
  if (!rc) {
    snprintf(path, sizeof path, "%s/baseline.yaml", stage);
    rc = dm_fit_write_yaml(path, dg.s.model, &dg.s.e, &dg.base,
                           "the baseline, fitted", &err);
  }
  if (!rc) {
    char note[300];
    snprintf(note, sizeof note, "the model extended with '%s', fitted",
             dm_effects[dg.cause].id);
    snprintf(path, sizeof path, "%s/extended.yaml", stage);
    rc = dg.cause
             ? dm_fit_write_yaml(path, c->path,
                                 dg.final_ok ? &dg.final_e : &c->e,
                                 dg.final_ok ? &dg.final : &c->fit, note, &err)
             : dm_fit_write_yaml(path, dg.s.model, &dg.s.e, &dg.base,
                                 "no cause found: the fitted baseline", &err);
  }
  if (!rc) {
    snprintf(path, sizeof path, "%s/report.html", stage);
    rc = cli_diag_report(path, &dg, sig, &err);
  }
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
           "report.html\n",
           dir);
  free(sig);
  dm_diagnose_free(&dg);
  cli_fit_args_free(&a);
  return rc ? cli_fail(&err) : 0;
}

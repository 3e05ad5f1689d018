/* damper diagnose: fit the baseline, refit every candidate extension of
 * analysis/dm_effects.c, and name the cause by the error on held-out data
 * and the BIC, only when the gain beats what the noise explains.
 *
 * The rule (docs/diagnose.md): with s the noise estimated from the data,
 * h0 and h the baseline's and a candidate's held-out RMS error, n_h the
 * held-out samples, the baseline misfits when
 *   h0^2 > s^2 (1 + max(3 sqrt(2 / n_h), 0.1))
 * (more than noise of that many samples scatters, and at least 5 % in
 * RMS above it), and a candidate wins when its BIC is lower by more than
 * 10, it removes at least a quarter of the baseline's excess over noise
 * (part of the excess may be error no candidate can remove, such as the
 * excitation's reconstruction between samples),
 *   h0^2 - h^2 > 0.25 (h0^2 - s^2),
 * and that gain exceeds the noise scatter, h0^2 - h^2 > 3 s^2 sqrt(2/n_h).
 * Of the winners the lowest held-out error is the cause; none winning,
 * the cause is `none`. The cause's model is then refitted on all the
 * data for its parameters. */
#ifndef DM_DIAGNOSE_H
#define DM_DIAGNOSE_H

/* No candidate winning, the verdict is `model-form` when the baseline's
 * held-out RMS error exceeds DM_DIAG_MODEL_FORM times the noise and
 * DM_DIAG_MODEL_FORM_RANGE of the compared signal's range (an error that
 * matters to an engineer), else `none`. */
#define DM_DIAG_MODEL_FORM 2.0
#define DM_DIAG_MODEL_FORM_RANGE 0.02
/* A candidate's full fit, from the baseline's optimum and its scanned or
 * screened effect, stops after this many iterations (unless --max-iter
 * says). */
#define DM_DIAG_CANDIDATE_ITER 15
/* A candidate's simulation may take this many times the baseline's mean
 * (at least DM_DIAG_SIM_MIN seconds): a candidate that makes the model
 * far stiffer or slower is stopped rather than waited for. */
#define DM_DIAG_SIM_COST 30.0
#define DM_DIAG_SIM_MIN 1.0

#include "dm_effects.h"
#include "dm_group.h"
#include "dm_phase.h"

typedef struct dm_candidate {
  int applicable, fitted, wins;
  char reason[2048];       /* why not applicable, or why the fit failed */
  char path[4096];         /* the candidate model file */
  char effect_params[256]; /* the effect's own fitted parameters */
  dm_experiment e;         /* its experiment (free parameters) */
  dm_fit_result fit;
  double gain; /* (h0 - h) / h0 */
  /* the screening's held-out RMS (NAN: not screened); screened 1: it
   * did not beat the model it extends, so no full fit (reason says so) */
  double screen_rms;
  int screened;
  /* the first own parameter's value at which the candidate is the
   * baseline (dm_effect_write); a candidate wins only if its fitted value
   * differs from it beyond the 95 % interval (else the gain came from
   * refitting the baseline's parameters, not from the effect) */
  double null_value;
  int null_inside; /* 1: the null lies within the interval (reason says) */
  /* 1: one of the effect's own parameters sits on a bound of its range:
   * the effect stands in for something it is not (a seal "friction" as a
   * soft spring on its lowest stiffness), so it does not win */
  int effect_at_bound;
} dm_candidate;

typedef struct dm_diagnosis {
  dm_study s; /* the baseline and the data */
  dm_fit_result base;
  dm_candidate cand[DM_EFFECT_COUNT]; /* [0] is `none`: the baseline */
  size_t cause;                       /* index into dm_effects */
  /* The cause's model refitted on all the data, from where its held-out
   * fit ended: the effect's parameters reported and extended.yaml come
   * from it (the held-out fit judged the model; this one estimates it
   * with every sample). final_ok 0: the cause is none, or the refit
   * failed (final_msg) and the held-out fit stands. */
  dm_fit_result final;
  dm_experiment final_e;
  int final_ok;
  char final_msg[2048];
  double noise_rms; /* in the unit of the RMS errors */
  double range;     /* of the compared signal(s), in that unit */
  double rtol;      /* the solver's, from the noise (dm_study_rtol) */
  int baseline_misfits;
  /* The verdict: an effect's id (the cause), "model-form" (the baseline
   * misfits beyond noise and no candidate explains it: phases says where
   * the misfit lives), or "none" (the baseline explains the data within
   * noise). */
  const char *verdict;
  dm_phase_report phases; /* the baseline's residual by phase */
  /* what the drive's reconstruction can explain of the misfit: the RMS
   * change of the fitted baseline's output when driven through every
   * sample instead of by the smoothing spline (NAN: not measured) */
  double drive_effect;
  /* with data groups: each group's RMS error of the extended model (the
   * baseline's with no cause) and whether the per-group parameters explain
   * the groups' difference (dm_group_words); "" without groups */
  char groups_words[2048];
  int groups_explained;
  /* Forward selection: after the cause, each remaining candidate added to
   * the cause's model (second[k], fitted like the first round) and judged
   * by the same rule against the cause's model; cause2 the one accepted
   * (0: none). */
  dm_candidate second[DM_EFFECT_COUNT];
  size_t cause2;
  double seconds;
  /* the bound on a candidate's simulation [s] and its --set form ("":
   * the user's solver.max_wall_time holds) */
  double sim_cap;
  char cap[64];
} dm_diagnosis;

typedef struct dm_diagnose_opts {
  const char *dir; /* candidate models go to DIR/candidates/ */
  const char *const *sets;
  size_t n_sets;
  int threads, max_iter;
  int starts; /* the baseline's global look (dm_fit_problem.starts); -1:
                 dm_fit_default_starts */
  const dm_groups *groups; /* NULL: one group */
  /* Told what the diagnosis is doing ("fitting the baseline", "round 1:
   * 3 of 6 candidates fitted, compliance done"), from any of its threads,
   * one call at a time; NULL: nothing. The library never prints: the
   * caller shows it. */
  void (*progress)(void *user, const char *what);
  void *progress_user;
} dm_diagnose_opts;

/* The candidate of the verdict (the pair of forward selection when a
 * second effect was accepted; NULL when no cause) and the fit to show as
 * the extended model (the baseline's when no cause). */
const dm_candidate *dm_diagnose_extended(const dm_diagnosis *dg);
const dm_fit_result *dm_diagnose_extended_fit(const dm_diagnosis *dg);
/* Is name one of the accepted effects' own parameters? */
int dm_diagnose_is_cause_param(const dm_diagnosis *dg, const char *name);

int dm_diagnose_run(const char *model, const char *const *data, size_t n_data,
                    const dm_diagnose_opts *o, dm_diagnosis *dg, dm_error *err);
void dm_diagnose_free(dm_diagnosis *dg);
/* Is name in the comma-separated list of an effect's parameters? */
int dm_diagnose_is_effect_param(const char *list, const char *name);

#endif

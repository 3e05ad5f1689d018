/* Where a misfit lives: the baseline's residual split by the phase of the
 * excitation (on a dyno: velocity reversal, mid and high speed in rebound
 * and compression; on a bench: low flow while opening and while closing,
 * mid flow, fully open), and by drift over time, each with its share of
 * the error in excess of the noise. When no candidate explains a misfit,
 * this is what the diagnosis says instead of `none`. */
#ifndef DM_PHASE_H
#define DM_PHASE_H

#include "dm_fit.h"
#include "dm_study.h"

#define DM_PHASE_COUNT 5

typedef struct dm_phase {
  const char *name;
  size_t n;       /* samples in the phase */
  double share_t; /* of all samples */
  double excess;  /* sum of (r^2 - s^2), in the signal's unit squared */
  double share;   /* of the total positive excess */
  double rms;     /* RMS residual (model - data) in the phase */
  double bias;    /* mean residual (model - data) in the phase */
} dm_phase;

typedef struct dm_phase_report {
  dm_phase ph[DM_PHASE_COUNT];
  /* the part of the excess a straight line in time per file explains:
   * a slow drift (heating, a settling offset) */
  double drift_share;
  size_t top;           /* the phase with the largest share */
  double concentration; /* share / share_t of the top phase */
  char words[1024];     /* one sentence, no trailing newline */
} dm_phase_report;

/* The residual of compared signal 0 of fit r (r->pred over every sample)
 * on the study's data, with white noise of RMS noise. */
void dm_phase_analyze(const dm_study *s, const dm_fit_result *r, double noise,
                      dm_phase_report *out);

#endif

/* Data in groups: between two data sets (a 50 psi and a 150 psi charge,
 * two bleed settings) a parameter change is not a missing effect. The
 * shared parameters are fitted once over every file; each parameter named
 * per group gets one value per group, set only on that group's files. */
#ifndef DM_GROUP_H
#define DM_GROUP_H

#include "dm_study.h"

#define DM_GROUP_MAX 16

typedef struct dm_groups {
  size_t n_groups;          /* 0 or 1: no groups */
  const char *const *names; /* per group */
  const size_t *of_file;    /* per data file: its group */
  const char *const *per;   /* names of `fit:` parameters fitted per group */
  size_t n_per;
} dm_groups;

/* Gives every file of s its group and replaces each per-group parameter
 * of s's experiment by one copy per group, named "NAME[GROUP]". Errors
 * name a per-group parameter that is not under `fit:`, or one named
 * twice. */
int dm_group_apply(dm_study *s, const dm_groups *g, dm_error *err);

/* The RMS of (model - data) of compared signal 0 over the files of group
 * g, with pred as dm_fit_result.pred holds it (the offsets included). */
double dm_group_rms(const dm_study *s, double *const *pred, size_t g);

/* In words, for a fit with groups: each group's RMS against the noise,
 * and whether the per-group parameters alone explain the groups'
 * difference (no group misfits by the diagnosis' rule: RMS^2 within
 * s^2 (1 + max(3 sqrt(2/n), 0.1)) over its n samples). Returns 1 when they
 * do. */
int dm_group_words(const dm_study *s, const dm_groups *g, double *const *pred,
                   double noise, char *buf, size_t len);

#endif

/* A model and the data it is to be compared with: the experiment read
 * from the model, every data file loaded and checked against it, and
 * which samples a fit may use (the rest are held out to judge it). */
#ifndef DM_STUDY_H
#define DM_STUDY_H

#include "dm_data.h"

typedef struct dm_study {
  char *model; /* absolute path */
  dm_experiment e;
  size_t n_data;
  dm_data *data;
  unsigned char **train; /* per file, per sample */
  double *noise;         /* per compared signal: white-noise estimate */
  double *scale;         /* per compared signal: measured std deviation */
} dm_study;

int dm_study_load(const char *model, const char *const *data, size_t n_data,
                  const char *const *sets, size_t n_sets, dm_study *s,
                  dm_error *err);
void dm_study_free(dm_study *s);

/* The solver's relative tolerance that a fit on these data needs: a
 * fraction DM_STUDY_RTOL_FRACTION of the smallest noise-to-range ratio of
 * the compared signals (the simulation's error then stays a few percent
 * of the noise), within [1e-7, 1e-3]. */
#define DM_STUDY_RTOL_FRACTION 0.05
double dm_study_rtol(const dm_study *s);

/* Which samples are held out: the last third in time of every file
 * (later cycles of every test condition). */
void dm_study_holdout_auto(dm_study *s);
/* Every sample trains (a plain fit). */
void dm_study_holdout_none(dm_study *s);

#endif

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
  unsigned char **train;   /* per file, per sample */
  double *noise;           /* per compared signal: noise estimate, pooled
                              over the files (dm_noise_estimate) */
  double *scale;           /* per compared signal: measured std deviation */
  dm_noise_est *noise_est; /* per file and compared signal,
                              [file * e.n_compare + c]: each file's estimate
                              and the estimator that decided it */
} dm_study;

int dm_study_load(const char *model, const char *const *data, size_t n_data,
                  const char *const *sets, size_t n_sets, dm_study *s,
                  dm_error *err);
void dm_study_free(dm_study *s);

/* The diagnosis' misfit rule: an RMS error over n samples exceeds white
 * noise of RMS noise when rms^2 > noise^2 (1 + max(3 sqrt(2/n), 0.1)):
 * more than noise of that many samples scatters, and at least 5 % in
 * RMS above it. */
int dm_study_misfits(double rms, double noise, size_t n);

/* The range (max - min) of compared signal c over every file. */
double dm_study_range(const dm_study *s, size_t c);

/* The solver's relative tolerance that a fit on these data needs: a
 * fraction DM_STUDY_RTOL_FRACTION of the smallest noise-to-range ratio of
 * the compared signals (the simulation's error then stays a few percent
 * of the noise), within [1e-7, 1e-3]. */
#define DM_STUDY_RTOL_FRACTION 0.05
double dm_study_rtol(const dm_study *s);

/* Which samples are held out: the last third in time of the motion of
 * every file (later cycles of every test condition). The motion is the
 * file without its leading and trailing rest: the samples at either end
 * where every drive stays within DM_STUDY_REST_NOISE times its noise (or
 * DM_STUDY_REST_RANGE of its range, if more) of its value at that end for
 * at least DM_STUDY_MIN_REST of the file (shorter, it is a turning point),
 * as a dyno file starts and ends with the actuator standing; those train.
 * A file whose motion would be shorter than DM_STUDY_MIN_MOTION of it is
 * taken whole. */
void dm_study_holdout_auto(dm_study *s);

#define DM_STUDY_REST_NOISE 6.0
#define DM_STUDY_REST_RANGE 1e-3
#define DM_STUDY_MIN_REST 0.02
#define DM_STUDY_MIN_MOTION 0.2

/* The motion of file f: samples [*first, *end) (the whole file when it
 * has no rest at its ends). */
void dm_study_motion(const dm_study *s, size_t f, size_t *first, size_t *end);
/* Every sample trains (a plain fit). */
void dm_study_holdout_none(dm_study *s);

#endif

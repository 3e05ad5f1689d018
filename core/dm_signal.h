/* Inputs: functions of time bound to SIGNAL parameters (constant, sine,
 * ramp, triangle, piecewise-linear table, a CSV column). */
#ifndef DM_SIGNAL_H
#define DM_SIGNAL_H

#include "dm_component.h"
#include "dm_yaml.h"

/* Parses an input description: a scalar quantity (constant) or a mapping
 * with `type:` sine | ramp | triangle | table | csv. Values are converted
 * to si_unit; CSV paths are relative to base_dir. */
int dm_signal_parse(const dm_ynode *n, const char *si_unit,
                    const char *base_dir, dm_signal **out, dm_error *err);
int dm_signal_new_const(double value, dm_signal **out, dm_error *err);
/* Piecewise-linear through (t[i], v[i]); copies the arrays. Held constant
 * outside [t[0], t[n-1]]. t must be strictly increasing. */
int dm_signal_new_table(const double *t, const double *v, size_t n,
                        dm_signal **out, dm_error *err);
/* How samples become a function of time (the `interp:` of a table). */
typedef enum dm_signal_interp {
  DM_SIGNAL_LINEAR = 0,
  DM_SIGNAL_SPLINE = 1, /* natural cubic spline through every sample */
  DM_SIGNAL_SMOOTH = 2  /* smoothing spline with residual noise (<= 0:
                           the noise estimated from v) */
} dm_signal_interp;
/* A table of n samples (copied) with that interpolation; every sample must
 * be finite, t strictly increasing. */
int dm_signal_new_series(const double *t, const double *v, size_t n,
                         dm_signal_interp interp, double noise, dm_signal **out,
                         dm_error *err);
/* value + rate (t - t_ref), changed in place by dm_signal_set_linear (which
 * returns -1 for a signal of another kind). */
int dm_signal_new_linear(double t_ref, double value, double rate,
                         dm_signal **out, dm_error *err);
int dm_signal_set_linear(dm_signal *s, double t_ref, double value, double rate);
/* offset + amplitude sin(2 pi frequency t + phase), as {type: sine}. */
int dm_signal_new_sine(double amplitude, double frequency, double phase,
                       double offset, dm_signal **out, dm_error *err);
/* Measured samples that drive a run must cover it, t = t0 .. t1 (to
 * 1 ns): else DM_EINPUT naming the file, the column, both spans and the
 * t_end that would fit. The one rule of {type: csv} inputs and of
 * damper run --drive (dm_measured_drive). */
int dm_signal_check_span(const char *path, const char *column, double first,
                         double last, double t0, double t1, dm_error *err);
/* That rule for a {type: csv} input driving parameter `name` (COMP.PARAM),
 * the message prefixed by where the model names its file and the name;
 * DM_OK for any other signal. */
int dm_signal_check_covers(const dm_signal *s, const char *name, double t0,
                           double t1, dm_error *err);
int dm_signal_clone(const dm_signal *s, dm_signal **out, dm_error *err);
void dm_signal_free(dm_signal *s);

#endif

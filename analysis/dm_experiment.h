/* The `experiment` and `fit` sections of a model: which data column drives
 * which input, which output is compared with which column, and which
 * parameters a fit may change (with an initial value and bounds).
 *
 *   experiment:
 *     time: time                 # the data's time column (default "time")
 *     temperature: T             # a measured oil temperature (optional)
 *     drive: {pump.Q: Q}         # signal parameter <- column; or
 *                                # {column: x, interp: spline | linear |
 *                                #  smooth, noise: 2 um}
 *     compare: {valve.dp: dp}    # output path <- column; or
 *                                # {column: dp, offset: false}, or
 *                                # {column: dp, offset_max: 0.5 bar}
 *   fit:
 *     valve.Cd: {initial: 0.7, min: 0.3, max: 1}
 *     p_release: {targets: [a.p_vap, b.p_vap], initial: 50 kPa,
 *                 min: 2 kPa, max: 3 bar}      # one value, several params
 *     T_start_2: {targets: [oil.T0], initial: 25 degC, min: 0 degC,
 *                 max: 150 degC, file: 2}      # the 2nd data file's only
 *
 * Each compared signal also gets a sensor offset fitted with it, unless
 * `offset: false`. */
#ifndef DM_EXPERIMENT_H
#define DM_EXPERIMENT_H

#include "dm_model.h"
#include "dm_netlist.h"

#define DM_EXP_MAX_TARGETS 16
#define DM_EXP_OFFSET_FRACTION 0.02

typedef enum dm_exp_kind {
  DM_EXP_OTHER = 0,
  DM_EXP_BENCH = 1, /* driven by a flow [m^3/s] */
  DM_EXP_DYNO = 2   /* driven by a displacement [m] */
} dm_exp_kind;

/* How a drive's samples become the model's input (interp: of a csv input). */
typedef enum dm_exp_interp {
  DM_EXP_SMOOTH = 0, /* smoothing spline, residual = the column's noise */
  DM_EXP_SPLINE = 1, /* natural cubic spline through every sample */
  DM_EXP_LINEAR = 2
} dm_exp_interp;

typedef struct dm_exp_drive {
  char *param;  /* "comp.param", a SIGNAL parameter */
  char *column; /* data column */
  const char *unit;
  const dm_ynode *where;
  dm_exp_interp interp; /* smooth unless the drive says otherwise */
  double noise;         /* given noise [unit], or -1: estimated per file */
} dm_exp_drive;

typedef struct dm_exp_compare {
  char *output; /* output path */
  char *column;
  int offset; /* fit a sensor offset */
  /* its bound |offset| <= offset_max (SI; 0: the default, a fraction
   * DM_EXP_OFFSET_FRACTION of the signal's measured range): a sensor's zero
   * error, never large enough to stand in for an opening pressure or a
   * gas force */
  double offset_max;
  const char *unit;
  const dm_ynode *where;
} dm_exp_compare;

typedef struct dm_fit_param {
  char *name; /* the key under `fit:` */
  size_t n_targets;
  char *targets[DM_EXP_MAX_TARGETS]; /* "comp.param" */
  double initial, min, max;          /* SI */
  const char *unit;
  const dm_ynode *where;
  /* 0: one value for every file; g + 1: this copy is the value of the
   * files of data group g only (dm_group_apply) */
  size_t group1;
  /* 0: every file; f + 1: the value of data file f only (`file: F`) */
  size_t file1;
} dm_fit_param;

typedef struct dm_experiment {
  char *time_col;
  /* `temperature: T`: a data column with the measured oil temperature.
   * The baseline does not use it (it is isothermal); the thermal
   * candidate drives its oil's temperature with it instead of inferring
   * the heating from a heat capacity. NULL: none. */
  char *temp_col;
  dm_exp_kind kind;
  size_t n_drive, n_compare, n_free;
  dm_exp_drive *drive;
  dm_exp_compare *compare;
  dm_fit_param *free;
} dm_experiment;

/* Reads both sections of a loaded model and checks every name against it
 * (components, signal parameters, real parameters and their ranges, and
 * output paths against net). A model without `experiment` is an error
 * naming the file; `fit` may be absent (nothing free). */
int dm_experiment_parse(const dm_model *m, const dm_netlist *net,
                        dm_experiment *e, dm_error *err);
void dm_experiment_free(dm_experiment *e);

#endif

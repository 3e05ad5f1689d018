/* Fuzz target: a data file as `damper fit` and `damper diagnose` read it
 * (analysis/dm_data.c on the CSV reader): the input is written to a file
 * and loaded for an experiment that drives pump.Q from column Q [m^3/s]
 * and compares tube.dp with column dp [Pa] (as tests/analysis/
 * laminar_fit.yaml), then the numbers a fit computes from it: the spread
 * of each compared signal over one and two files (dm_data_std), the
 * noise estimate (dm_data_noise), the median spacing (dm_data_spacing),
 * the stroke velocity (dm_data_derivative), and the sums of squares of
 * the differences between the signals (as the fit's residuals are). Units
 * come from the header ("Q [l/min]"), so unit scaling is fuzzed too.
 * Aborts when a load that succeeds gives
 * fewer than DM_DATA_MIN_SAMPLES rows, a time step below DM_DATA_MIN_STEP, a
 * value beyond dm_data_max_abs, or any of those numbers not finite; and
 * when a refusal has no message. */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "dm_data.h"
#include "fuzz_tmp.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static void data_finite(double v) {
  if (!isfinite(v))
    abort();
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  static const char *path;
  if (!path && !(path = fuzz_tmp_path("data.csv")))
    abort();
  if (fuzz_tmp_write(path, data, size) != 0)
    return 0;
  char drive_param[] = "pump.Q", drive_col[] = "Q", out[] = "tube.dp",
       meas_col[] = "dp", time_col[] = "time";
  dm_exp_drive drive = {.param = drive_param,
                        .column = drive_col,
                        .unit = "m^3/s",
                        .interp = DM_EXP_SMOOTH,
                        .noise = -1};
  dm_exp_compare cmp = {
      .output = out, .column = meas_col, .offset = 1, .unit = "Pa"};
  dm_experiment e = {.time_col = time_col,
                     .kind = DM_EXP_BENCH,
                     .n_drive = 1,
                     .n_compare = 1,
                     .drive = &drive,
                     .compare = &cmp};
  dm_data d[2];
  dm_error err = {0};
  int rc = dm_data_load(&e, path, &d[0], &err);
  if (rc) {
    if (!err.msg[0])
      abort();
    return 0;
  }
  size_t n = d[0].n;
  if (n < DM_DATA_MIN_SAMPLES || !d[0].t || !d[0].drive[0] || !d[0].meas[0])
    abort();
  double bound = dm_data_max_abs(n);
  for (size_t i = 0; i < n; i++) {
    if (i && !(d[0].t[i] - d[0].t[i - 1] >= DM_DATA_MIN_STEP))
      abort();
    if (!(fabs(d[0].t[i]) <= bound) || !(fabs(d[0].drive[0][i]) <= bound) ||
        !(fabs(d[0].meas[0][i]) <= bound))
      abort();
  }
  /* the fit's numbers: spread, noise, spacing, velocity, sums of squares */
  data_finite(dm_data_std(&d[0], 1, 0));
  data_finite(dm_data_noise(d[0].meas[0], n));
  data_finite(dm_data_noise(d[0].drive[0], n));
  double dt = dm_data_spacing(&d[0]);
  if (!(dt > 0) || !isfinite(dt))
    abort();
  double *v = malloc(n * sizeof *v);
  if (!v)
    abort();
  dm_data_derivative(&d[0], d[0].drive[0], v);
  for (size_t i = 0; i < n; i++)
    data_finite(v[i]);
  free(v);
  double ss = 0, sm = 0;
  for (size_t i = 0; i < n; i++) {
    double r = d[0].meas[0][i] - d[0].drive[0][i];
    ss += r * r;
    sm += d[0].meas[0][i] * d[0].meas[0][i];
  }
  data_finite(ss);
  data_finite(sm);
  /* the same file twice: the spread over several files */
  if (dm_data_load(&e, path, &d[1], &err) != DM_OK)
    abort();
  data_finite(dm_data_std(d, 2, 0));
  dm_data_free(&d[1]);
  dm_data_free(&d[0]);
  return 0;
}

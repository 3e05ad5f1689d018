/* `damper fmu`: a model as an FMI 2.0 Co-Simulation FMU for x86_64 Linux
 * (docs/fmu.md). The archive (zip, deflate, libzip) holds
 *   modelDescription.xml                 written here from the standard
 *   binaries/linux64/<modelIdentifier>.so  the FMU binary
 *                                          (fmu/fmu_runtime.c, one for all
 *                                          models)
 *   resources/model.yaml                 the model, `extends:` merged,
 *                                          YAML anchors expanded, csv
 *                                          inputs pointing into resources/
 *   resources/csv/NAME                   the csv files its inputs read
 *   resources/damperlab.yaml             what the binary opens
 *                                          (fmu/fmu_desc.h)
 *   documentation/index.html             variables and what the target
 *                                          machine needs
 * The model is loaded back from what is packed (a scratch copy) before
 * the archive is written, so an FMU whose model would not load is never
 * written. Nothing is printed. */
#ifndef DM_FMU_EXPORT_H
#define DM_FMU_EXPORT_H

#include <stddef.h>

#include "dm_error.h"

typedef struct fmu_export_opts {
  const char *model;       /* MODEL.yaml */
  const char *out;         /* the .fmu to write */
  int out_named;           /* named by the user: may replace */
  const char *const *sets; /* --set overrides, as for run */
  size_t n_sets;
  const char *const *inputs; /* NULL: the model's `inputs:` */
  size_t n_inputs;
  const char *const *outputs; /* NULL: the model's `outputs:` */
  size_t n_outputs;
  const char *const *params; /* tunable parameters */
  size_t n_params;
  const char *runtime; /* the FMU binary to pack */
  const char *tool;    /* generationTool, e.g. "damperlab 0.1" */
} fmu_export_opts;

typedef struct fmu_export_info {
  char guid[40];
  char id[160]; /* modelIdentifier */
  size_t n_inputs, n_outputs, n_params, n_csv;
  long long bytes; /* of the archive */
} fmu_export_info;

int fmu_export(const fmu_export_opts *o, fmu_export_info *info, dm_error *err);

#endif

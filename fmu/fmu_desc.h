/* What `damper fmu` tells the FMU's binary: resources/damperlab.yaml, the
 * model file to open (in resources/), the --set overrides it was exported
 * with, the GUID of its modelDescription.xml and one line per variable
 * (causality, base type, value reference, path as dm_sim takes it, start
 * value). The exporter (fmu/fmu_export.c) writes it; the binary
 * (fmu/fmu_runtime.c) reads it at fmi2Instantiate. */
#ifndef DM_FMU_DESC_H
#define DM_FMU_DESC_H

#include <stddef.h>

#include "dm_error.h"

#define FMU_DESC_FILE "damperlab.yaml"
/* The descriptor's own format; a binary refuses any other. */
#define FMU_DESC_FORMAT 1

typedef enum fmu_causality {
  FMU_INPUT = 0,
  FMU_OUTPUT = 1,
  FMU_PARAMETER = 2
} fmu_causality;

typedef enum fmu_type { FMU_REAL = 0, FMU_INTEGER = 1 } fmu_type;

typedef struct fmu_var {
  fmu_causality causality;
  fmu_type type;
  unsigned vr;
  char *path;   /* a dm_sim input, output or parameter path */
  double start; /* SI; inputs and parameters */
} fmu_var;

typedef struct fmu_desc {
  char *guid, *model;
  double rtol, atol; /* the model's solver tolerances, as exported */
  char **sets;
  size_t n_sets;
  fmu_var *vars;
  size_t n_vars;
} fmu_desc;

const char *fmu_causality_name(fmu_causality c);
const char *fmu_type_name(fmu_type t);

/* Reads path into d (zeroed first; free with fmu_desc_free even on
 * error). Errors name the file, line and column. */
int fmu_desc_read(const char *path, fmu_desc *d, dm_error *err);
void fmu_desc_free(fmu_desc *d);

#endif

/* The outputs of damper diagnose: residual signatures, diagnosis.json and
 * the HTML report. */
#ifndef DM_CLI_DIAG_H
#define DM_CLI_DIAG_H

#include "dm_diagnose.h"

/* Per data file: what the misfit looks like. */
typedef struct cli_diag_sig {
  double h_data, h_base, h_ext;          /* Eq. 5 [%] */
  double area_data, area_base, area_ext; /* loop areas */
  double rms_rising, rms_falling;        /* baseline residual on each branch */
  double loop_bias;         /* mean residual falling - rising (data - model) */
  double drift;             /* baseline residual: change over the file */
  double rms_base, rms_ext; /* over the whole file */
  int holdout;              /* the file is (partly) held out */
} cli_diag_sig;

/* The excitation each file is plotted against: flow on a bench, velocity
 * on a dyno (from the measured stroke). Caller frees. */
double *cli_diag_excitation(const dm_diagnosis *dg, size_t f);
void cli_diag_signatures(const dm_diagnosis *dg, cli_diag_sig *sig);
int cli_diag_json(const char *path, const dm_diagnosis *dg,
                  const cli_diag_sig *sig, dm_error *err);
/* DIR/report.html with what was run (the model file as given, its
 * SHA-256, the --set values, the version, the date), the verdict, the
 * tables, and per file (the first 8) DIR/signal_K.svg and
 * DIR/residual_K.svg with their .csv, inline: in the units of the first
 * data file's header (bar, l/min, mm/s when it has none). 0, DM_ENOMEM
 * or DM_EIO. */
int cli_diag_report(const char *dir, const char *model, const char *const *sets,
                    size_t n_sets, const dm_diagnosis *dg,
                    const cli_diag_sig *sig);

#endif

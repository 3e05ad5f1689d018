/* The results of a run as a MATLAB file (MAT version 5, zlib-compressed
 * variables: what MATLAB's `save -v7` writes; read by MATLAB's `load` and
 * by scipy.io.loadmat), written with libmatio.
 *
 * Layout (docs/cli.md): one double column vector per column of the CSV,
 * `time` first, each named by cli_mat_name (dyno.F -> dyno_F); the cell
 * arrays `names` (the paths as in the CSV header, "time" first), `units`
 * (their units) and `variables` (the MATLAB names), row vectors in column
 * order; and the struct `damperlab` with the run's metadata (model,
 * name, version, created, partial, note, samples, t_start, t_end).
 *
 * The samples are kept in memory until the file is closed (a MAT 5
 * variable is written whole); the file itself is written as dm_file
 * writes every output: to an unnamed temporary file in the target's
 * directory, synced, then linked or renamed over the target. */
#ifndef DM_CLI_MAT_H
#define DM_CLI_MAT_H

#include <stddef.h>

#include "dm_error.h"

typedef struct cli_mat cli_mat;

/* What the struct `damperlab` records besides the partial mark. */
typedef struct cli_mat_info {
  const char *model;     /* the model file as given */
  const char *name;      /* the model's name */
  double t_start, t_end; /* the span asked for, s */
} cli_mat_info;

/* Creates the temporary file for path (checked with dm_file_check_output
 * first) for n_cols columns: names[0] is the time, units[j] may be NULL or
 * "" (none). The strings are copied. */
int cli_mat_open(cli_mat **w, const char *path, size_t n_cols,
                 const char *const *names, const char *const *units,
                 const cli_mat_info *info, dm_error *err);
/* Appends a row of n_cols values; NaN/inf are refused (DM_EINTERNAL), as
 * the CSV writer refuses them. */
int cli_mat_row(cli_mat *w, const double *values, dm_error *err);
/* Marks the file partial, with why ("partial: ...", as the CSV's last
 * comment line): damperlab.partial true, damperlab.note the text. */
int cli_mat_note(cli_mat *w, const char *text, dm_error *err);
/* Writes every variable and renames the file into place; frees w even on
 * error (the temporary file is then removed). */
int cli_mat_close(cli_mat *w, dm_error *err);
/* Removes the temporary file, frees w; NULL is fine. */
void cli_mat_abort(cli_mat *w);

/* The MATLAB variable name of a path: every character other than a
 * letter, digit or '_' becomes '_', a name that does not start with a
 * letter (or is a MATLAB keyword) gets an 'x' in front, and it is cut to
 * 63 characters (MATLAB's namelengthmax); out must hold 64 bytes. Names
 * are made unique by cli_mat_open (a suffix _2, _3, ...). */
void cli_mat_name(const char *path, char *out);

#endif

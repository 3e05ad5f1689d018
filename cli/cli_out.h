/* The results file of a run (`damper run -o`), in the format its
 * extension names: CSV text with a header of "path [unit]" columns, or a
 * MATLAB file (cli_mat.h). Both are written atomically (dm_file). */
#ifndef DM_CLI_OUT_H
#define DM_CLI_OUT_H

#include <stdio.h>

#include "dm_error.h"

typedef enum cli_out_format { CLI_OUT_CSV, CLI_OUT_MAT } cli_out_format;

/* The format of an output path by its extension (".csv", ".mat", in any
 * case); "-" (standard output) is CSV. Anything else is DM_EUSAGE:
 *   -o out.txt: unknown output format '.txt'; the formats are .csv (CSV
 *   text) and .mat (MATLAB), or '-' for CSV on standard output */
int cli_out_format_of(const char *path, cli_out_format *fmt, dm_error *err);

/* The CSV column names of a run: "time [s]", then "NAME [UNIT]" for each
 * output ("NAME" alone when its unit is empty or NULL; units may be NULL).
 * The names and units are dm_sim_output_name/unit of the outputs. Free
 * with cli_out_free_header (also on error). */
int cli_out_header(const char *const *names, const char *const *units, size_t n,
                   char ***cols, dm_error *err);
void cli_out_free_header(char **cols, size_t n);

typedef struct cli_out cli_out;

/* What a .mat file records of the run besides its samples. */
typedef struct cli_out_info {
  const char *model, *name; /* the model file as given, its name */
  double t_start, t_end;    /* the span asked for, s */
} cli_out_info;

/* Opens the output for the columns time + names[0..n-1] (in units[0..n-1],
 * SI): path (checked by dm_file_check_output first), or the stream when it
 * is not NULL (CSV only; path is then its name in messages). */
int cli_out_open(cli_out **o, const char *path, FILE *stream,
                 cli_out_format fmt, const char *const *names,
                 const char *const *units, size_t n, const cli_out_info *info,
                 dm_error *err);
/* A row: the time, then the n values. */
int cli_out_row(cli_out *o, const double *row, dm_error *err);
/* The mark of a partial result ("partial: ..."): the CSV's last comment
 * line, the .mat's damperlab.partial and damperlab.note. */
int cli_out_note(cli_out *o, const char *text, dm_error *err);
/* Completes the file and renames it into place; frees o even on error. */
int cli_out_close(cli_out *o, dm_error *err);
/* Removes the temporary file; frees o. NULL is fine. */
void cli_out_abort(cli_out *o);

#endif

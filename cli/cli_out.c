/* The results file of a run, CSV or MATLAB: see cli_out.h. */
#include "cli_out.h"

#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "cli_mat.h"
#include "dm_csv.h"

static const char out_formats[] =
    "the formats are .csv (CSV text) and .mat (MATLAB), or '-' for CSV on "
    "standard output";

int cli_out_format_of(const char *path, cli_out_format *fmt, dm_error *err) {
  if (strcmp(path, "-") == 0) {
    *fmt = CLI_OUT_CSV;
    return DM_OK;
  }
  const char *base = strrchr(path, '/');
  base = base ? base + 1 : path;
  const char *dot = strrchr(base, '.');
  if (dot && strcasecmp(dot, ".csv") == 0) {
    *fmt = CLI_OUT_CSV;
    return DM_OK;
  }
  if (dot && strcasecmp(dot, ".mat") == 0) {
    *fmt = CLI_OUT_MAT;
    return DM_OK;
  }
  if (!dot)
    return dm_error_set(err, DM_EUSAGE,
                        "-o %s: no extension to tell the output format; %s",
                        path, out_formats);
  return dm_error_set(err, DM_EUSAGE,
                      "-o %s: unknown output format '%.32s'; %s", path, dot,
                      out_formats);
}

int cli_out_header(const char *const *names, const char *const *units, size_t n,
                   char ***cols, dm_error *err) {
  *cols = calloc(n + 1, sizeof **cols);
  if (!*cols)
    return dm_error_set(err, DM_ENOMEM, "out of memory");
  for (size_t j = 0; j <= n; j++) {
    const char *name = j ? names[j - 1] : "time";
    const char *unit = j ? (units ? units[j - 1] : NULL) : "s";
    size_t len = strlen(name) + (unit ? strlen(unit) : 0) + 4;
    if (!((*cols)[j] = malloc(len)))
      return dm_error_set(err, DM_ENOMEM, "out of memory");
    if (unit && *unit)
      snprintf((*cols)[j], len, "%s [%s]", name, unit);
    else
      snprintf((*cols)[j], len, "%s", name);
  }
  return DM_OK;
}

void cli_out_free_header(char **cols, size_t n) {
  for (size_t j = 0; cols && j <= n; j++)
    free(cols[j]);
  free(cols);
}

struct cli_out {
  dm_csv_writer *csv;
  cli_mat *mat;
};

int cli_out_open(cli_out **o, const char *path, FILE *stream,
                 cli_out_format fmt, const char *const *names,
                 const char *const *units, size_t n, const cli_out_info *info,
                 dm_error *err) {
  *o = NULL;
  if (stream && fmt != CLI_OUT_CSV)
    return dm_error_set(err, DM_EINTERNAL, "cli_out_open: a .mat stream");
  cli_out *out = calloc(1, sizeof *out);
  char **cols = NULL;
  const char **cunits = calloc(n + 1, sizeof *cunits);
  int rc =
      out && cunits ? DM_OK : dm_error_set(err, DM_ENOMEM, "out of memory");
  if (!rc && fmt == CLI_OUT_CSV) {
    rc = cli_out_header(names, units, n, &cols, err);
    if (!rc && stream)
      rc = dm_csv_writer_open_stream(&out->csv, stream, path, n + 1,
                                     (const char *const *)cols, err);
    else if (!rc)
      rc = dm_csv_writer_open(&out->csv, path, n + 1, (const char *const *)cols,
                              err);
  } else if (!rc) {
    const char **cnames = calloc(n + 1, sizeof *cnames);
    if (!cnames)
      rc = dm_error_set(err, DM_ENOMEM, "out of memory");
    for (size_t j = 0; !rc && j <= n; j++) {
      cnames[j] = j ? names[j - 1] : "time";
      cunits[j] = j ? (units ? units[j - 1] : NULL) : "s";
    }
    cli_mat_info mi = {info ? info->model : NULL, info ? info->name : NULL,
                       info ? info->t_start : 0, info ? info->t_end : 0};
    if (!rc)
      rc = cli_mat_open(&out->mat, path, n + 1, cnames, cunits, &mi, err);
    free(cnames);
  }
  cli_out_free_header(cols, n);
  free(cunits);
  if (rc) {
    free(out);
    return rc;
  }
  *o = out;
  return DM_OK;
}

int cli_out_row(cli_out *o, const double *row, dm_error *err) {
  return o->csv ? dm_csv_writer_row(o->csv, row, err)
                : cli_mat_row(o->mat, row, err);
}

int cli_out_note(cli_out *o, const char *text, dm_error *err) {
  return o->csv ? dm_csv_writer_note(o->csv, text, err)
                : cli_mat_note(o->mat, text, err);
}

int cli_out_close(cli_out *o, dm_error *err) {
  int rc =
      o->csv ? dm_csv_writer_close(o->csv, err) : cli_mat_close(o->mat, err);
  free(o);
  return rc;
}

void cli_out_abort(cli_out *o) {
  if (!o)
    return;
  if (o->csv)
    dm_csv_writer_abort(o->csv);
  else
    cli_mat_abort(o->mat);
  free(o);
}

/* CSV files of measured data and input tables: one header row of column
 * names with optional units ("x [mm]", "F (kN)"), then rows of numbers. */
#ifndef DM_CSV_H
#define DM_CSV_H

#include <stddef.h>
#include <stdio.h>

#include "dm_error.h"

/* Bounds of a file, checked while it is read (before the memory is
 * taken): columns, data rows, and values (rows x columns, 8 bytes each:
 * 256 MiB). */
#define DM_CSV_MAX_COLS 1024
#define DM_CSV_MAX_ROWS 4000000
#define DM_CSV_MAX_VALUES 32000000

typedef struct dm_csv {
  char *path;
  size_t n_rows, n_cols; /* data rows (header excluded) */
  char **names;          /* column names, trimmed, unit part removed */
  char **units; /* unit text from the header ("mm" from "x [mm]" or "x (mm)"),
                   or NULL when none */
  double *data; /* row-major n_rows x n_cols, as read (no unit conversion) */
  size_t *line; /* 1-based source line of each data row, for messages */
} dm_csv;

/* Reads a CSV file with one header row. The separator is ',', or ';' or tab
 * if the header has no comma. Blank lines and lines starting with '#' are
 * skipped (but counted for line numbers); CRLF line endings and a UTF-8 BOM
 * are accepted; fields may be quoted. Errors name the file, the line and the
 * column:
 *   data.csv:14: column 3 ('force'): 'abc' is not a number
 *   data.csv:14: column 3 ('force'): NaN/inf not allowed
 *   data.csv:9: expected 4 fields, found 3
 *   data.csv: no data rows
 *   data.csv: duplicate column name 'x' (columns 2 and 5)
 *   data.csv:1: 20000 columns, at most 1024 are allowed
 *   data.csv:4000002: more than 4000000 data rows, the most a file may have
 *   data.csv: cannot open: No such file or directory       (DM_EIO)
 * Returns DM_OK, DM_EINPUT, DM_EIO or DM_ENOMEM; on error *out is empty and
 * need not be freed (freeing it is harmless). */
int dm_csv_read(const char *path, dm_csv *out, dm_error *err);

/* Index of a column by name; the error lists the columns:
 *   data.csv: no column 'x'; columns are: time, force */
int dm_csv_find(const dm_csv *csv, const char *name, size_t *col,
                dm_error *err);

/* Copies column col into out (n_rows values) converted to si_unit using the
 * header unit; a column without a unit is taken as already SI. E.g.
 *   data.csv: column 'x' has unit 'bar', expected a length [m] */
int dm_csv_column_si(const dm_csv *csv, size_t col, const char *si_unit,
                     double *out, dm_error *err);

/* Checks that column col is strictly increasing (e.g. time):
 *   data.csv:17: column 1 ('time'): not increasing (0.2 after 0.3) */
int dm_csv_check_increasing(const dm_csv *csv, size_t col, dm_error *err);

/* Frees the contents and zeroes *csv; NULL and zeroed structs are fine. */
void dm_csv_free(dm_csv *csv);

/* Writer: writes to a temporary file renamed to path on close (dm_file),
 * so that an interrupted run never leaves a truncated file that looks
 * complete. */
typedef struct dm_csv_writer dm_csv_writer;

/* Creates the temporary file and writes the header (names are quoted if
 * needed). */
int dm_csv_writer_open(dm_csv_writer **w, const char *path, size_t n_cols,
                       const char *const *names, dm_error *err);
/* The same on an open stream (standard output), flushed on close and
 * never closed; name is for messages. */
int dm_csv_writer_open_stream(dm_csv_writer **w, FILE *fp, const char *name,
                              size_t n_cols, const char *const *names,
                              dm_error *err);
/* A comment line "# TEXT" (one line: line breaks become spaces), e.g. the
 * mark of a partial file; readers skip it. */
int dm_csv_writer_note(dm_csv_writer *w, const char *text, dm_error *err);
/* Writes n_cols values with %.10g; NaN/inf are refused (DM_EINTERNAL) since
 * dm_csv_read would refuse them too. */
int dm_csv_writer_row(dm_csv_writer *w, const double *values, dm_error *err);
/* The check every results writer makes before it takes a row: all n
 * values finite, or DM_EINTERNAL naming the file, the row (row_index + 1)
 * and the column (its number and names[j]). */
int dm_csv_row_finite(const char *path, size_t row_index,
                      const char *const *names, const double *values, size_t n,
                      dm_error *err);
/* fflush, fsync, fclose, rename; frees w even on error (the temp file is
 * then removed). */
int dm_csv_writer_close(dm_csv_writer *w, dm_error *err);
/* Closes and removes the temp file; frees w. NULL is fine. */
void dm_csv_writer_abort(dm_csv_writer *w);

#endif

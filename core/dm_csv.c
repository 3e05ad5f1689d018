/* getline, strdup, strndup (CMake also defines it) */
#ifndef _POSIX_C_SOURCE
#define _POSIX_C_SOURCE 200809L
#endif

#include "dm_csv.h"

#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <unistd.h>

#include "dm_file.h"
#include "dm_numfmt.h"
#include "dm_units.h"

/* Messages quote at most this much of a cell. */
enum { CSV_MAX_QUOTE = 100 };

typedef struct csv_fields {
  char **v;
  size_t n, cap;
} csv_fields;

static int csv_quote_len(const char *s) {
  size_t n = strlen(s);
  return n > CSV_MAX_QUOTE ? CSV_MAX_QUOTE : (int)n;
}

/* Whether text read from a file may be quoted in a message: only from a
 * table (two columns or more: a model can point a CSV input at any file,
 * such as /etc/shadow, whose first line must not end up on a terminal or
 * in a log), and only what looks like a column name or a number. */
static int csv_quotable(const dm_csv *csv, const char *s) {
  if (csv->n_cols < 2 || strlen(s) > CSV_MAX_QUOTE)
    return 0;
  for (; *s; s++)
    if (!strchr("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                "0123456789 _.,;+-()[]/*^%#'",
                *s))
      return 0;
  return 1;
}

/* "column 3 ('x')", or "column 3" when the name is not to be shown. */
static const char *csv_col(const dm_csv *csv, size_t j, char *buf, size_t len) {
  if (csv_quotable(csv, csv->names[j]))
    snprintf(buf, len, "column %zu ('%s')", j + 1, csv->names[j]);
  else
    snprintf(buf, len, "column %zu", j + 1);
  return buf;
}

/* "'1,5' is", or "the field is" when it is not to be shown. */
static const char *csv_cell(const dm_csv *csv, const char *cell, char *buf,
                            size_t len) {
  if (csv_quotable(csv, cell))
    snprintf(buf, len, "'%.*s' is", csv_quote_len(cell), cell);
  else
    snprintf(buf, len, "the field is");
  return buf;
}

/* Blanks around fields are trimmed, except the separator itself. */
static int csv_blank(char c, char sep) {
  return (c == ' ' || c == '\t') && c != sep;
}

static int csv_push(csv_fields *f, char *s) {
  if (f->n == f->cap) {
    size_t cap = f->cap ? 2 * f->cap : 16;
    char **v = realloc(f->v, cap * sizeof *v);
    if (!v)
      return DM_ENOMEM;
    f->v = v;
    f->cap = cap;
  }
  f->v[f->n++] = s;
  return DM_OK;
}

/* Splits s in place into trimmed fields. Quoted fields may contain the
 * separator and "" for a quote. On a quoting error returns DM_EINPUT with the
 * 1-based column in *bad and the complaint in *why. */
static int csv_split(char *s, char sep, csv_fields *f, size_t *bad,
                     const char **why) {
  char *p = s;
  f->n = 0;
  for (;;) {
    while (csv_blank(*p, sep))
      p++;
    char *start = p, *end;
    if (*p == '"') {
      char *out = start;
      p++;
      for (;;) {
        if (*p == '\0') {
          *bad = f->n + 1;
          *why = "unterminated quoted field";
          return DM_EINPUT;
        }
        if (*p == '"' && p[1] != '"')
          break;
        if (*p == '"')
          p++;
        *out++ = *p++;
      }
      p++;
      end = out;
      while (csv_blank(*p, sep))
        p++;
      if (*p != sep && *p != '\0') {
        *bad = f->n + 1;
        *why = "text after closing quote";
        return DM_EINPUT;
      }
    } else {
      while (*p != sep && *p != '\0')
        p++;
      end = p;
      while (end > start && csv_blank(end[-1], sep))
        end--;
    }
    int more = *p == sep;
    *end = '\0';
    if (csv_push(f, start) != DM_OK)
      return DM_ENOMEM;
    if (!more)
      return DM_OK;
    p++;
  }
}

/* The first of ',', ';', tab that occurs outside quotes in the header. */
static char csv_detect_sep(const char *header) {
  static const char seps[] = {',', ';', '\t'};
  for (size_t k = 0; k < sizeof seps; k++) {
    int quoted = 0;
    for (const char *p = header; *p; p++) {
      if (*p == '"')
        quoted = !quoted;
      else if (*p == seps[k] && !quoted)
        return seps[k];
    }
  }
  return ',';
}

enum csv_num {
  CSV_NUM_OK,
  CSV_NUM_EMPTY,
  CSV_NUM_BAD,
  CSV_NUM_NONFINITE,
  CSV_NUM_RANGE
};

/* Decimal numbers only: strtod alone would also take hex and "nan". */
static enum csv_num csv_number(const char *s, double *v) {
  char *end;
  if (*s == '\0')
    return CSV_NUM_EMPTY;
  if (strspn(s, "0123456789+-.eE") != strlen(s)) {
    double x = strtod(s, &end);
    return end != s && *end == '\0' && !isfinite(x) ? CSV_NUM_NONFINITE
                                                    : CSV_NUM_BAD;
  }
  double x = strtod(s, &end);
  if (end == s || *end != '\0')
    return CSV_NUM_BAD;
  if (!isfinite(x))
    return CSV_NUM_RANGE;
  *v = x;
  return CSV_NUM_OK;
}

static char *csv_trimmed_dup(const char *s, size_t n) {
  while (n > 0 && (*s == ' ' || *s == '\t'))
    s++, n--;
  while (n > 0 && (s[n - 1] == ' ' || s[n - 1] == '\t'))
    n--;
  return strndup(s, n);
}

/* "x [mm]" and "x (mm)" -> name "x", unit "mm"; an empty unit is none. */
static int csv_name_unit(const char *field, char **name, char **unit) {
  size_t n = strlen(field), pos = n;
  *name = *unit = NULL;
  if (n > 0 && (field[n - 1] == ']' || field[n - 1] == ')')) {
    char open = field[n - 1] == ']' ? '[' : '(';
    for (size_t i = n - 1; i-- > 0;)
      if (field[i] == open) {
        pos = i;
        break;
      }
  }
  *name = csv_trimmed_dup(field, pos);
  if (!*name)
    return DM_ENOMEM;
  if (pos < n) {
    *unit = csv_trimmed_dup(field + pos + 1, n - pos - 2);
    if (!*unit)
      return DM_ENOMEM;
    if (**unit == '\0') {
      free(*unit);
      *unit = NULL;
    }
  }
  return DM_OK;
}

static int csv_nomem(const char *path, dm_error *err) {
  return dm_error_set(err, DM_ENOMEM, "%s: out of memory", path);
}

typedef struct csv_named {
  const char *name;
  size_t col;
} csv_named;

static int csv_named_cmp(const void *a, const void *b) {
  const csv_named *x = a, *y = b;
  int c = strcmp(x->name, y->name);
  if (c)
    return c;
  return x->col < y->col ? -1 : x->col > y->col;
}

/* Duplicate column names in O(n log n) (sorted by name, then column): the
 * pair reported is the one a left-to-right scan meets first, the earliest
 * second occurrence with the first occurrence of its name. */
static int csv_duplicates(const dm_csv *out, dm_error *err) {
  size_t n = out->n_cols;
  if (n < 2)
    return DM_OK;
  csv_named *v = malloc(n * sizeof *v);
  if (!v)
    return csv_nomem(out->path, err);
  for (size_t j = 0; j < n; j++)
    v[j] = (csv_named){out->names[j], j};
  qsort(v, n, sizeof *v, csv_named_cmp);
  size_t first = 0, second = SIZE_MAX;
  for (size_t k = 1; k < n; k++)
    if (strcmp(v[k - 1].name, v[k].name) == 0 &&
        (k < 2 || strcmp(v[k - 2].name, v[k].name) != 0) && v[k].col < second) {
      first = v[k - 1].col;
      second = v[k].col;
    }
  free(v);
  if (second == SIZE_MAX)
    return DM_OK;
  return dm_error_set(err, DM_EINPUT,
                      "%s: duplicate column name '%s' (columns %zu and %zu)",
                      out->path, out->names[second], first + 1, second + 1);
}

static int csv_header(dm_csv *out, const csv_fields *f, size_t lineno,
                      dm_error *err) {
  const char *path = out->path;
  int numeric = 1;
  if (f->n > DM_CSV_MAX_COLS)
    return dm_error_set(err, DM_EINPUT,
                        "%s:%zu: %zu columns, at most %d are allowed", path,
                        lineno, f->n, DM_CSV_MAX_COLS);
  out->names = calloc(f->n, sizeof *out->names);
  out->units = calloc(f->n, sizeof *out->units);
  if (!out->names || !out->units)
    return csv_nomem(path, err);
  out->n_cols = f->n;
  for (size_t j = 0; j < f->n; j++) {
    double v;
    if (csv_name_unit(f->v[j], &out->names[j], &out->units[j]) != DM_OK)
      return csv_nomem(path, err);
    if (out->names[j][0] == '\0')
      return dm_error_set(err, DM_EINPUT, "%s:%zu: column %zu has no name",
                          path, lineno, j + 1);
    numeric &= csv_number(f->v[j], &v) == CSV_NUM_OK;
  }
  /* A file without a header would otherwise lose its first row silently. */
  if (numeric)
    return dm_error_set(err, DM_EINPUT,
                        "%s:%zu: expected a header row with column names, "
                        "found numbers",
                        path, lineno);
  return csv_duplicates(out, err);
}

static int csv_row(dm_csv *out, const csv_fields *f, size_t lineno,
                   size_t *rows_cap, dm_error *err) {
  const char *path = out->path;
  const size_t nc = out->n_cols;
  if (f->n != nc)
    return dm_error_set(err, DM_EINPUT,
                        "%s:%zu: expected %zu fields, found %zu", path, lineno,
                        nc, f->n);
  /* Bounded before the memory is taken, not when it has run out. */
  if (out->n_rows == DM_CSV_MAX_ROWS)
    return dm_error_set(err, DM_EINPUT,
                        "%s:%zu: more than %d data rows, the most a file may "
                        "have",
                        path, lineno, DM_CSV_MAX_ROWS);
  if ((out->n_rows + 1) * nc > DM_CSV_MAX_VALUES)
    return dm_error_set(err, DM_EINPUT,
                        "%s:%zu: more than %d values (rows x %zu columns), "
                        "the most a file may have",
                        path, lineno, DM_CSV_MAX_VALUES, nc);
  if (out->n_rows == *rows_cap) {
    size_t cap = *rows_cap ? 2 * *rows_cap : 64;
    if (cap > SIZE_MAX / nc / sizeof(double))
      return csv_nomem(path, err);
    double *data = realloc(out->data, cap * nc * sizeof *data);
    if (!data)
      return csv_nomem(path, err);
    out->data = data;
    size_t *line = realloc(out->line, cap * sizeof *line);
    if (!line)
      return csv_nomem(path, err);
    out->line = line;
    *rows_cap = cap;
  }
  double *row = out->data + out->n_rows * nc;
  char cb[CSV_MAX_QUOTE + 64], vb[CSV_MAX_QUOTE + 64];
  for (size_t j = 0; j < nc; j++) {
    const char *cell = f->v[j];
    const char *why = NULL;
    switch (csv_number(cell, &row[j])) {
    case CSV_NUM_OK:
      continue;
    case CSV_NUM_EMPTY:
      why = "empty field";
      break;
    case CSV_NUM_NONFINITE:
      why = "NaN/inf not allowed";
      break;
    case CSV_NUM_RANGE:
      return dm_error_set(err, DM_EINPUT, "%s:%zu: %s: %s out of range", path,
                          lineno, csv_col(out, j, cb, sizeof cb),
                          csv_cell(out, cell, vb, sizeof vb));
    case CSV_NUM_BAD:
      return dm_error_set(err, DM_EINPUT, "%s:%zu: %s: %s not a number", path,
                          lineno, csv_col(out, j, cb, sizeof cb),
                          csv_cell(out, cell, vb, sizeof vb));
    }
    return dm_error_set(err, DM_EINPUT, "%s:%zu: %s: %s", path, lineno,
                        csv_col(out, j, cb, sizeof cb), why);
  }
  out->line[out->n_rows++] = lineno;
  return DM_OK;
}

static int csv_read_stream(FILE *fp, dm_csv *out, dm_error *err) {
  const char *path = out->path;
  char *buf = NULL;
  size_t bufcap = 0, lineno = 0, rows_cap = 0;
  csv_fields f = {NULL, 0, 0};
  char sep = ',';
  int have_header = 0, rc = DM_OK;
  ssize_t got;

  while ((got = getline(&buf, &bufcap, fp)) >= 0) {
    size_t n = (size_t)got;
    lineno++;
    /* Spreadsheets like to start UTF-8 files with a byte order mark. */
    if (lineno == 1 && n >= 3 && memcmp(buf, "\xef\xbb\xbf", 3) == 0) {
      memmove(buf, buf + 3, n - 2);
      n -= 3;
    }
    if (strlen(buf) != n) {
      rc = dm_error_set(err, DM_EINPUT,
                        "%s:%zu: NUL byte in line (not a text file?)", path,
                        lineno);
      break;
    }
    while (n > 0 && (buf[n - 1] == '\n' || buf[n - 1] == '\r'))
      buf[--n] = '\0';
    const char *p = buf;
    while (*p == ' ' || *p == '\t')
      p++;
    if (*p == '\0' || *p == '#')
      continue;

    if (!have_header)
      sep = csv_detect_sep(buf);
    size_t bad = 0;
    const char *why = NULL;
    rc = csv_split(buf, sep, &f, &bad, &why);
    if (rc == DM_ENOMEM) {
      rc = csv_nomem(path, err);
      break;
    }
    if (rc != DM_OK) {
      rc = dm_error_set(err, DM_EINPUT, "%s:%zu: column %zu: %s", path, lineno,
                        bad, why);
      break;
    }
    if (!have_header) {
      rc = csv_header(out, &f, lineno, err);
      have_header = 1;
    } else {
      rc = csv_row(out, &f, lineno, &rows_cap, err);
    }
    if (rc != DM_OK)
      break;
  }
  int read_errno = errno;

  if (rc == DM_OK) {
    if (ferror(fp))
      rc = dm_error_set(err, DM_EIO, "%s: read error: %s", path,
                        strerror(read_errno));
    else if (!feof(fp))
      rc = csv_nomem(path, err); /* getline could not grow its buffer */
    else if (!have_header)
      rc = dm_error_set(err, DM_EINPUT, "%s: empty file (no header row)", path);
    else if (out->n_rows == 0)
      rc = dm_error_set(err, DM_EINPUT, "%s: no data rows", path);
  }
  free(buf);
  free(f.v);
  return rc;
}

int dm_csv_read(const char *path, dm_csv *out, dm_error *err) {
  if (!path || !out)
    return dm_error_set(err, DM_EINTERNAL, "dm_csv_read: NULL argument");
  memset(out, 0, sizeof *out);
  /* Data files are regular files: a directory, /dev/zero or a FIFO is
   * refused before it can exhaust memory or block. */
  FILE *fp;
  int orc = dm_file_open_input(path, &fp, NULL, err);
  if (orc)
    return orc;
  out->path = strdup(path);
  int rc = out->path ? csv_read_stream(fp, out, err) : csv_nomem(path, err);
  fclose(fp);
  if (rc != DM_OK)
    dm_csv_free(out);
  return rc;
}

int dm_csv_find(const dm_csv *csv, const char *name, size_t *col,
                dm_error *err) {
  if (!csv || !name || !col)
    return dm_error_set(err, DM_EINTERNAL, "dm_csv_find: NULL argument");
  for (size_t j = 0; j < csv->n_cols; j++)
    if (strcmp(csv->names[j], name) == 0) {
      *col = j;
      return DM_OK;
    }
  /* The list is cut when the message buffer is full; that is enough. */
  char list[sizeof err->msg];
  size_t used = 0;
  list[0] = '\0';
  for (size_t j = 0; j < csv->n_cols && used < sizeof list; j++)
    used += (size_t)snprintf(
        list + used, sizeof list - used, "%s%s", j ? ", " : "",
        csv_quotable(csv, csv->names[j]) ? csv->names[j] : "(not shown)");
  return dm_error_set(err, DM_EINPUT, "%s: no column '%s'; columns are: %s",
                      csv->path, name, list);
}

/* "a length [m]", as dm_units words it. */
static void csv_expected(const char *si_unit, char *buf, size_t len) {
  char q[64];
  dm_units_describe(si_unit, q, sizeof q);
  if (strcmp(q, si_unit) == 0)
    snprintf(buf, len, "unit '%s'", si_unit);
  else if (strcmp(q, "dimensionless") == 0)
    snprintf(buf, len, "a dimensionless number [%s]", si_unit);
  else
    snprintf(buf, len, "%s %s [%s]", q[0] && strchr("aeiou", q[0]) ? "an" : "a",
             q, si_unit);
}

int dm_csv_column_si(const dm_csv *csv, size_t col, const char *si_unit,
                     double *out, dm_error *err) {
  if (!csv || !si_unit || !out || col >= csv->n_cols)
    return dm_error_set(err, DM_EINTERNAL,
                        "dm_csv_column_si: bad argument (column %zu)", col);
  const char *unit = csv->units[col], *name = csv->names[col];
  double scale = 1.0, offset = 0.0;
  if (unit) {
    dm_error uerr;
    if (dm_units_valid(unit, &uerr) != DM_OK)
      return dm_error_set(err, DM_EINPUT, "%s: column '%s': %s", csv->path,
                          name, uerr.msg);
    int rc = dm_units_factor(unit, si_unit, &scale, &offset, &uerr);
    if (rc == DM_EINPUT) {
      char want[256];
      csv_expected(si_unit, want, sizeof want);
      return dm_error_set(err, DM_EINPUT,
                          "%s: column '%s' has unit '%s', expected %s",
                          csv->path, name, unit, want);
    }
    if (rc != DM_OK)
      return dm_error_set(err, rc, "%s", uerr.msg);
  }
  for (size_t i = 0; i < csv->n_rows; i++) {
    double x = csv->data[i * csv->n_cols + col];
    double v = scale * x + offset;
    if (!isfinite(v))
      return dm_error_set(err, DM_EINPUT,
                          "%s:%zu: column %zu ('%s'): %.10g %s is out of range",
                          csv->path, csv->line[i], col + 1, name, x, unit);
    out[i] = v;
  }
  return DM_OK;
}

int dm_csv_check_increasing(const dm_csv *csv, size_t col, dm_error *err) {
  if (!csv || col >= csv->n_cols)
    return dm_error_set(err, DM_EINTERNAL,
                        "dm_csv_check_increasing: bad argument (column %zu)",
                        col);
  for (size_t i = 1; i < csv->n_rows; i++) {
    double a = csv->data[(i - 1) * csv->n_cols + col];
    double b = csv->data[i * csv->n_cols + col];
    if (b > a)
      continue;
    /* Enough digits to show why two close values are out of order. */
    char as[32], bs[32];
    snprintf(as, sizeof as, "%.15g", a);
    snprintf(bs, sizeof bs, "%.15g", b);
    if (a != b && strcmp(as, bs) == 0) {
      snprintf(as, sizeof as, "%.17g", a);
      snprintf(bs, sizeof bs, "%.17g", b);
    }
    return dm_error_set(err, DM_EINPUT,
                        "%s:%zu: column %zu ('%s'): not increasing (%s after "
                        "%s)",
                        csv->path, csv->line[i], col + 1, csv->names[col], bs,
                        as);
  }
  return DM_OK;
}

void dm_csv_free(dm_csv *csv) {
  if (!csv)
    return;
  for (size_t j = 0; j < csv->n_cols; j++) {
    if (csv->names)
      free(csv->names[j]);
    if (csv->units)
      free(csv->units[j]);
  }
  free(csv->names);
  free(csv->units);
  free(csv->data);
  free(csv->line);
  free(csv->path);
  memset(csv, 0, sizeof *csv);
}

struct dm_csv_writer {
  dm_file *h;
  FILE *fp;
  char *path;
  size_t n_cols, n_rows;
  char **names;
};

static void csv_writer_free(dm_csv_writer *w) {
  for (size_t j = 0; w->names && j < w->n_cols; j++)
    free(w->names[j]);
  free(w->names);
  free(w->path);
  free(w);
}

/* Quotes a name that the reader would otherwise split, trim or skip. */
static void csv_write_name(FILE *fp, const char *s) {
  size_t n = strlen(s);
  int quote = strpbrk(s, ",;\t\"") != NULL || s[0] == '#' || s[0] == ' ' ||
              s[n - 1] == ' ';
  if (!quote) {
    fputs(s, fp);
    return;
  }
  fputc('"', fp);
  for (; *s; s++) {
    if (*s == '"')
      fputc('"', fp);
    fputc(*s, fp);
  }
  fputc('"', fp);
}

static int csv_writer_start(dm_csv_writer **w, const char *path, FILE *stream,
                            size_t n_cols, const char *const *names,
                            dm_error *err) {
  if (!w || !path || !names || n_cols == 0)
    return dm_error_set(err, DM_EINTERNAL, "dm_csv_writer_open: bad argument");
  *w = NULL;
  for (size_t j = 0; j < n_cols; j++)
    if (!names[j] || names[j][0] == '\0' || strpbrk(names[j], "\r\n"))
      return dm_error_set(err, DM_EINTERNAL,
                          "%s: column %zu: empty name or line break in name",
                          path, j + 1);
  dm_csv_writer *cw = calloc(1, sizeof *cw);
  if (!cw)
    return csv_nomem(path, err);
  cw->path = strdup(path);
  cw->names = calloc(n_cols, sizeof *cw->names);
  if (!cw->path || !cw->names) {
    csv_writer_free(cw);
    return csv_nomem(path, err);
  }
  cw->n_cols = n_cols;
  for (size_t j = 0; j < n_cols; j++)
    if (!(cw->names[j] = strdup(names[j]))) {
      csv_writer_free(cw);
      return csv_nomem(path, err);
    }
  int rc = stream ? dm_file_open_stream(&cw->h, stream, path, err)
                  : dm_file_open(&cw->h, &cw->fp, path, err);
  if (rc) {
    csv_writer_free(cw);
    return rc;
  }
  if (stream)
    cw->fp = stream;
  for (size_t j = 0; j < n_cols; j++) {
    if (j)
      fputc(',', cw->fp);
    csv_write_name(cw->fp, names[j]);
  }
  fputc('\n', cw->fp);
  if (ferror(cw->fp)) {
    rc = dm_error_set(err, DM_EIO, "%s: write error", cw->path);
    dm_csv_writer_abort(cw);
    return rc;
  }
  *w = cw;
  return DM_OK;
}

int dm_csv_writer_open(dm_csv_writer **w, const char *path, size_t n_cols,
                       const char *const *names, dm_error *err) {
  return csv_writer_start(w, path, NULL, n_cols, names, err);
}

int dm_csv_writer_open_stream(dm_csv_writer **w, FILE *fp, const char *name,
                              size_t n_cols, const char *const *names,
                              dm_error *err) {
  if (!fp)
    return dm_error_set(err, DM_EINTERNAL, "dm_csv_writer_open: NULL stream");
  return csv_writer_start(w, name, fp, n_cols, names, err);
}

int dm_csv_writer_note(dm_csv_writer *w, const char *text, dm_error *err) {
  if (!w || !text)
    return dm_error_set(err, DM_EINTERNAL, "dm_csv_writer_note: NULL argument");
  fputs("# ", w->fp);
  for (; *text; text++)
    fputc(*text == '\n' || *text == '\r' ? ' ' : *text, w->fp);
  if (fputc('\n', w->fp) == EOF)
    return dm_error_set(err, DM_EIO, "%s: write error: %s", w->path,
                        strerror(errno));
  return DM_OK;
}

int dm_csv_row_finite(const char *path, size_t row_index,
                      const char *const *names, const double *values, size_t n,
                      dm_error *err) {
  for (size_t j = 0; j < n; j++)
    if (!isfinite(values[j]))
      return dm_error_set(err, DM_EINTERNAL,
                          "%s: row %zu, column %zu ('%s'): NaN/inf cannot be "
                          "written",
                          path, row_index + 1, j + 1, names[j]);
  return DM_OK;
}

int dm_csv_writer_row(dm_csv_writer *w, const double *values, dm_error *err) {
  if (!w || !values)
    return dm_error_set(err, DM_EINTERNAL, "dm_csv_writer_row: NULL argument");
  /* Checked first so that a refused row leaves no partial line behind. */
  int rc = dm_csv_row_finite(w->path, w->n_rows, (const char *const *)w->names,
                             values, w->n_cols, err);
  if (rc)
    return rc;
  for (size_t j = 0; j < w->n_cols; j++) {
    /* The first column (time) exactly, in its shortest round-trip form, so
     * that close samples late in a long run stay distinct; values with 10
     * significant digits. -0 is written as 0. */
    double v = values[j] == 0.0 ? 0.0 : values[j];
    char buf[40];
    if (j == 0) {
      snprintf(buf, sizeof buf, "%.15g", v);
      if (strtod(buf, NULL) != v)
        snprintf(buf, sizeof buf, "%.17g", v);
    } else {
      dm_numfmt_g10(buf, sizeof buf, v); /* "%.10g", faster */
    }
    if ((j && fputc(',', w->fp) == EOF) || fputs(buf, w->fp) == EOF)
      return dm_error_set(err, DM_EIO, "%s: write error: %s", w->path,
                          strerror(errno));
  }
  if (fputc('\n', w->fp) == EOF)
    return dm_error_set(err, DM_EIO, "%s: write error: %s", w->path,
                        strerror(errno));
  w->n_rows++;
  return DM_OK;
}

int dm_csv_writer_close(dm_csv_writer *w, dm_error *err) {
  if (!w)
    return dm_error_set(err, DM_EINTERNAL, "dm_csv_writer_close: NULL writer");
  int rc = dm_file_commit(w->h, err);
  csv_writer_free(w);
  return rc;
}

void dm_csv_writer_abort(dm_csv_writer *w) {
  if (!w)
    return;
  dm_file_abort(w->h);
  csv_writer_free(w);
}

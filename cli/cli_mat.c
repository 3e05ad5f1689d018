/* The results of a run as a MATLAB file, with libmatio: see cli_mat.h. */
#include "cli_mat.h"

#include <errno.h>
#include <math.h>
#include <matio.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>

#include "dm_csv.h"
#include "dm_file.h"
#include "dm_strmap.h"
#include "dm_version.h"

/* MATLAB's namelengthmax; a MAT 5 variable holds less than 2 GiB. */
enum { MAT_NAME_MAX = 63 };
#define MAT_MAX_BYTES 2147483647.0

struct cli_mat {
  dm_file *h;
  FILE *fp; /* the temporary file's stream (unused: libmatio writes) */
  char *path;
  size_t n_cols, n_rows, cap;
  double *rows; /* n_rows x n_cols, row-major */
  char **names, **units, **vars;
  char *model, *name, *note;
  double t_start, t_end;
};

/* The last message libmatio logged (it would print it on stderr): the CLI
 * prints errors itself. One run writes at a time. */
static char mat_log[256];

static void mat_logger(int level, char *message) {
  (void)level;
  snprintf(mat_log, sizeof mat_log, "%s", message ? message : "");
}

static const char *const mat_keywords[] = {
    "break",  "case",   "catch",     "classdef", "continue",
    "else",   "elseif", "end",       "for",      "function",
    "global", "if",     "otherwise", "parfor",   "persistent",
    "return", "spmd",   "switch",    "try",      "while"};

static int mat_is_keyword(const char *s) {
  for (size_t i = 0; i < sizeof mat_keywords / sizeof *mat_keywords; i++)
    if (strcmp(s, mat_keywords[i]) == 0)
      return 1;
  return 0;
}

static int mat_alpha(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z');
}

void cli_mat_name(const char *path, char *out) {
  size_t n = 0;
  int prefix = !mat_alpha(path[0]) || mat_is_keyword(path);
  if (prefix)
    out[n++] = 'x';
  for (const char *p = path; *p && n < MAT_NAME_MAX; p++)
    out[n++] =
        mat_alpha(*p) || (*p >= '0' && *p <= '9') || *p == '_' ? *p : '_';
  out[n] = '\0';
}

static void mat_free(cli_mat *w) {
  for (size_t j = 0; j < w->n_cols; j++) {
    if (w->names)
      free(w->names[j]);
    if (w->units)
      free(w->units[j]);
    if (w->vars)
      free(w->vars[j]);
  }
  free(w->names);
  free(w->units);
  free(w->vars);
  free(w->rows);
  free(w->model);
  free(w->name);
  free(w->note);
  free(w->path);
  free(w);
}

static char *mat_dup(const char *s) { return strdup(s ? s : ""); }

/* The variable names: each column's, made unique among themselves and
 * against the file's other variables (a suffix _2, _3, ... within the
 * 63 characters). */
static int mat_names(cli_mat *w) {
  static const char *const reserved[] = {"names", "units", "variables",
                                         "damperlab"};
  dm_strmap seen = {0};
  int rc = DM_OK;
  for (size_t i = 0; !rc && i < sizeof reserved / sizeof *reserved; i++)
    if (dm_strmap_put(&seen, reserved[i], -2))
      rc = DM_ENOMEM;
  for (size_t j = 0; !rc && j < w->n_cols; j++) {
    char base[MAT_NAME_MAX + 1], cand[MAT_NAME_MAX + 1];
    cli_mat_name(w->names[j], base);
    snprintf(cand, sizeof cand, "%s", base);
    for (unsigned long k = 2; dm_strmap_get(&seen, cand) != -1; k++) {
      char suffix[24];
      int sl = snprintf(suffix, sizeof suffix, "_%lu", k);
      snprintf(cand, sizeof cand, "%.*s%s", MAT_NAME_MAX - sl, base, suffix);
    }
    if (!(w->vars[j] = strdup(cand)) ||
        dm_strmap_put(&seen, w->vars[j], (long)j))
      rc = DM_ENOMEM;
  }
  dm_strmap_free(&seen);
  return rc;
}

int cli_mat_open(cli_mat **out, const char *path, size_t n_cols,
                 const char *const *names, const char *const *units,
                 const cli_mat_info *info, dm_error *err) {
  *out = NULL;
  if (!path || !names || !info || n_cols == 0)
    return dm_error_set(err, DM_EINTERNAL, "cli_mat_open: bad argument");
  cli_mat *w = calloc(1, sizeof *w);
  if (!w)
    return dm_error_set(err, DM_ENOMEM, "out of memory");
  w->n_cols = n_cols;
  w->names = calloc(n_cols, sizeof *w->names);
  w->units = calloc(n_cols, sizeof *w->units);
  w->vars = calloc(n_cols, sizeof *w->vars);
  w->path = strdup(path);
  w->model = mat_dup(info->model);
  w->name = mat_dup(info->name);
  w->t_start = info->t_start;
  w->t_end = info->t_end;
  int rc =
      !w->names || !w->units || !w->vars || !w->path || !w->model || !w->name
          ? DM_ENOMEM
          : DM_OK;
  for (size_t j = 0; !rc && j < n_cols; j++)
    if (!(w->names[j] = mat_dup(names[j])) ||
        !(w->units[j] = mat_dup(units ? units[j] : NULL)))
      rc = DM_ENOMEM;
  if (!rc)
    rc = mat_names(w);
  if (rc) {
    mat_free(w);
    return dm_error_set(err, DM_ENOMEM, "out of memory");
  }
  if ((rc = dm_file_open(&w->h, &w->fp, path, err))) {
    mat_free(w);
    return rc;
  }
  *out = w;
  return DM_OK;
}

int cli_mat_row(cli_mat *w, const double *values, dm_error *err) {
  if (!w || !values)
    return dm_error_set(err, DM_EINTERNAL, "cli_mat_row: NULL argument");
  int rc = dm_csv_row_finite(w->path, w->n_rows, (const char *const *)w->names,
                             values, w->n_cols, err);
  if (rc)
    return rc;
  if (w->n_rows == w->cap) {
    size_t cap = w->cap ? 2 * w->cap : 256;
    if (cap > SIZE_MAX / sizeof(double) / w->n_cols)
      return dm_error_set(err, DM_ENOMEM, "%s: out of memory", w->path);
    double *rows = realloc(w->rows, cap * w->n_cols * sizeof *rows);
    if (!rows)
      return dm_error_set(err, DM_ENOMEM, "%s: out of memory", w->path);
    w->rows = rows;
    w->cap = cap;
  }
  memcpy(w->rows + w->n_rows * w->n_cols, values, w->n_cols * sizeof *values);
  w->n_rows++;
  return DM_OK;
}

int cli_mat_note(cli_mat *w, const char *text, dm_error *err) {
  if (!w || !text)
    return dm_error_set(err, DM_EINTERNAL, "cli_mat_note: NULL argument");
  char *note = strdup(text);
  if (!note)
    return dm_error_set(err, DM_ENOMEM, "out of memory");
  for (char *p = note; *p; p++)
    if (*p == '\n' || *p == '\r')
      *p = ' ';
  free(w->note);
  w->note = note;
  return DM_OK;
}

/* The number of characters of s if it is UTF-8 of the Basic Multilingual
 * Plane only (what MATLAB's chars hold one by one), else -1. */
static long mat_utf8_chars(const unsigned char *s) {
  long n = 0;
  while (*s) {
    unsigned c = *s;
    size_t len = c < 0x80             ? 1
                 : (c & 0xe0) == 0xc0 ? 2
                 : (c & 0xf0) == 0xe0 ? 3
                                      : 0;
    if (!len)
      return -1;
    unsigned cp = len == 1 ? c : len == 2 ? c & 0x1f : c & 0x0f;
    for (size_t i = 1; i < len; i++) {
      if ((s[i] & 0xc0) != 0x80)
        return -1;
      cp = cp << 6 | (s[i] & 0x3f);
    }
    if ((len == 2 && cp < 0x80) || (len == 3 && cp < 0x800) ||
        (cp >= 0xd800 && cp <= 0xdfff))
      return -1; /* overlong or a surrogate */
    s += len;
    n++;
  }
  return n;
}

/* A char row vector: ASCII as bytes, other UTF-8 as UTF-8 (MATLAB and
 * scipy decode it), anything else with '?' for each byte above 127. */
static matvar_t *mat_str(const char *name, const char *s) {
  size_t len = strlen(s);
  long chars = mat_utf8_chars((const unsigned char *)s);
  size_t dims[2] = {len ? 1 : 0, len};
  if (chars >= 0 && (size_t)chars != len) {
    dims[1] = (size_t)chars;
    return Mat_VarCreate(name, MAT_C_CHAR, MAT_T_UTF8, 2, dims, (void *)s, 0);
  }
  char *ascii = strdup(s);
  if (!ascii)
    return NULL;
  for (char *p = ascii; *p; p++)
    if ((unsigned char)*p > 127)
      *p = '?';
  char empty[1] = {0};
  matvar_t *v = Mat_VarCreate(name, MAT_C_CHAR, MAT_T_UINT8, 2, dims,
                              len ? ascii : empty, 0);
  free(ascii);
  return v;
}

static matvar_t *mat_num(const char *name, double x) {
  size_t dims[2] = {1, 1};
  return Mat_VarCreate(name, MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims, &x, 0);
}

/* A 1 x n cell array of the strings s[0..n-1]. */
static matvar_t *mat_cells(const char *name, char *const *s, size_t n) {
  size_t dims[2] = {1, n};
  matvar_t *c = Mat_VarCreate(name, MAT_C_CELL, MAT_T_CELL, 2, dims, NULL, 0);
  for (size_t i = 0; c && i < n; i++) {
    matvar_t *e = mat_str(NULL, s[i]);
    if (!e) {
      Mat_VarFree(c);
      return NULL;
    }
    Mat_VarFree(Mat_VarSetCell(c, (int)i, e)); /* the cell held none */
  }
  return c;
}

/* "2024-05-01T12:00:00Z": now, or SOURCE_DATE_EPOCH when it is set (for
 * files that are the same byte for byte, run after run). */
static void mat_created(char *buf, size_t len) {
  time_t now = time(NULL);
  const char *sde = getenv("SOURCE_DATE_EPOCH");
  if (sde && *sde) {
    char *end;
    long long v = strtoll(sde, &end, 10);
    if (*end == '\0' && v >= 0)
      now = (time_t)v;
  }
  struct tm tm;
  if (!gmtime_r(&now, &tm) || !strftime(buf, len, "%Y-%m-%dT%H:%M:%SZ", &tm))
    snprintf(buf, len, "unknown");
}

static matvar_t *mat_meta(const cli_mat *w, const char *created) {
  static const char *fields[] = {"model",   "name",    "version",
                                 "created", "partial", "note",
                                 "samples", "t_start", "t_end"};
  size_t dims[2] = {1, 1};
  matvar_t *s = Mat_VarCreateStruct("damperlab", 2, dims, fields,
                                    sizeof fields / sizeof *fields);
  if (!s)
    return NULL;
  unsigned char partial = w->note != NULL;
  matvar_t *f[] = {mat_str(NULL, w->model),
                   mat_str(NULL, w->name),
                   mat_str(NULL, dm_version()),
                   mat_str(NULL, created),
                   Mat_VarCreate(NULL, MAT_C_UINT8, MAT_T_UINT8, 2, dims,
                                 &partial, MAT_F_LOGICAL),
                   mat_str(NULL, w->note ? w->note : ""),
                   mat_num(NULL, (double)w->n_rows),
                   mat_num(NULL, w->t_start),
                   mat_num(NULL, w->t_end)};
  int ok = 1;
  /* each field is taken by the struct (what is returned is the field it
   * held before: none) */
  for (size_t i = 0; i < sizeof f / sizeof *f; i++)
    if (f[i])
      Mat_VarFree(Mat_VarSetStructFieldByName(s, fields[i], 0, f[i]));
    else
      ok = 0;
  if (!ok) {
    Mat_VarFree(s);
    return NULL;
  }
  return s;
}

/* Writes v (and frees it); 0 or -1. */
static int mat_put(mat_t *mat, matvar_t *v) {
  if (!v)
    return -1;
  int bad = Mat_VarWrite(mat, v, MAT_COMPRESSION_ZLIB) != 0;
  Mat_VarFree(v);
  return bad ? -1 : 0;
}

static int mat_write(cli_mat *w, const char *file, dm_error *err) {
  if ((double)w->n_rows * sizeof(double) > MAT_MAX_BYTES)
    return dm_error_set(err, DM_EIO,
                        "%s: %zu samples per column are more than a MAT 5 "
                        "variable can hold (2 GiB); write a CSV file instead",
                        w->path, w->n_rows);
  double *col = malloc((w->n_rows ? w->n_rows : 1) * sizeof *col);
  if (!col)
    return dm_error_set(err, DM_ENOMEM, "%s: out of memory", w->path);
  char created[32], hdr[116];
  mat_created(created, sizeof created);
  int major, minor, release;
  Mat_GetLibraryVersion(&major, &minor, &release);
  snprintf(hdr, sizeof hdr,
           "MATLAB 5.0 MAT-file, Created by: damperlab %s (libmatio "
           "%d.%d.%d) on %s",
           dm_version(), major, minor, release, created);
  mat_log[0] = '\0';
  errno = 0;
  mat_t *mat = Mat_CreateVer(file, hdr, MAT_FT_MAT5);
  int bad = !mat;
  if (!mat && !mat_log[0] && errno)
    snprintf(mat_log, sizeof mat_log, "%s", strerror(errno));
  for (size_t j = 0; !bad && j < w->n_cols; j++) {
    for (size_t i = 0; i < w->n_rows; i++)
      col[i] = w->rows[i * w->n_cols + j];
    size_t dims[2] = {w->n_rows, 1};
    bad = mat_put(mat, Mat_VarCreate(w->vars[j], MAT_C_DOUBLE, MAT_T_DOUBLE, 2,
                                     dims, col, MAT_F_DONT_COPY_DATA));
  }
  free(col);
  if (!bad)
    bad = mat_put(mat, mat_cells("names", w->names, w->n_cols)) ||
          mat_put(mat, mat_cells("units", w->units, w->n_cols)) ||
          mat_put(mat, mat_cells("variables", w->vars, w->n_cols)) ||
          mat_put(mat, mat_meta(w, created));
  if (mat && Mat_Close(mat) != 0)
    bad = 1;
  if (bad)
    return dm_error_set(err, DM_EIO, "%s: cannot write the MAT file%s%s",
                        w->path, mat_log[0] ? ": " : "", mat_log);
  return DM_OK;
}

int cli_mat_close(cli_mat *w, dm_error *err) {
  if (!w)
    return dm_error_set(err, DM_EINTERNAL, "cli_mat_close: NULL writer");
  static int logging;
  if (!logging) {
    Mat_LogInitFunc("damper", mat_logger);
    logging = 1;
  }
  /* libmatio opens files by name: the temporary file's descriptor under
   * /proc names the unnamed file (what dm_file links into place) */
  char file[64];
  int fd = fileno(w->fp);
  snprintf(file, sizeof file, "/proc/self/fd/%d", fd);
  /* opened again by name, the file must be writable by its mode: a
   * read-only file replaced keeps its mode, set back once written */
  struct stat st;
  int have_mode = fstat(fd, &st) == 0;
  if (have_mode && (st.st_mode & 0600) != 0600)
    (void)fchmod(fd, (st.st_mode & 07777) | 0600);
  int rc = mat_write(w, file, err);
  if (have_mode && (st.st_mode & 0600) != 0600)
    (void)fchmod(fd, st.st_mode & 07777);
  if (rc)
    dm_file_abort(w->h);
  else
    rc = dm_file_commit(w->h, err);
  w->h = NULL;
  mat_free(w);
  return rc;
}

void cli_mat_abort(cli_mat *w) {
  if (!w)
    return;
  dm_file_abort(w->h);
  mat_free(w);
}

/* Unit tests for core/dm_csv.c. */
/* mkstemp, mkdtemp (CMake also defines it) */
#ifndef _POSIX_C_SOURCE
#define _POSIX_C_SOURCE 200809L
#endif

#include "dm_csv.h"

#include <dirent.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

static int passed, failed;

#define CHECK(cond)                                                            \
  do {                                                                         \
    if (cond) {                                                                \
      passed++;                                                                \
    } else {                                                                   \
      failed++;                                                                \
      fprintf(stderr, "%s:%d: CHECK failed: %s\n", __FILE__, __LINE__, #cond); \
    }                                                                          \
  } while (0)

/* Temp files made by write_file, removed at the end. */
static char *made[64];
static int n_made;

static const char *write_file_n(const char *content, size_t len) {
  char tmpl[] = "/tmp/dm_csv_test_XXXXXX";
  int fd = mkstemp(tmpl);
  if (fd < 0) {
    perror("mkstemp");
    exit(2);
  }
  if (write(fd, content, len) != (ssize_t)len) {
    perror("write");
    exit(2);
  }
  close(fd);
  if (n_made == (int)(sizeof made / sizeof made[0])) {
    fprintf(stderr, "too many temp files\n");
    exit(2);
  }
  made[n_made] = strdup(tmpl);
  return made[n_made++];
}

static const char *write_file(const char *content) {
  return write_file_n(content, strlen(content));
}

static int exists(const char *path) {
  struct stat st;
  return stat(path, &st) == 0;
}

/* The writer's temporary file is PATH.tmp.XXXXXX (mkstemp). */
static int tmp_exists(const char *path) {
  char dir[256];
  snprintf(dir, sizeof dir, "%s", path);
  char *slash = strrchr(dir, '/');
  if (!slash)
    return 0;
  *slash = '\0';
  char prefix[256];
  snprintf(prefix, sizeof prefix, "%s.tmp.", slash + 1);
  DIR *d = opendir(dir);
  int found = 0;
  for (struct dirent *e; d && (e = readdir(d));)
    found |= strncmp(e->d_name, prefix, strlen(prefix)) == 0;
  if (d)
    closedir(d);
  return found;
}

/* Checks that err holds code and exactly path followed by the formatted
 * suffix. */
static void check_msg(int line, const dm_error *err, int rc, int code,
                      const char *path, const char *fmt, ...) {
  char want[sizeof err->msg], suffix[1024];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(suffix, sizeof suffix, fmt, ap);
  va_end(ap);
  snprintf(want, sizeof want, "%s%s", path, suffix);
  if (rc == code && err->code == code && strcmp(err->msg, want) == 0) {
    passed++;
  } else {
    failed++;
    fprintf(stderr, "%s:%d: rc %d, msg \"%s\"\n    want %d \"%s\"\n", __FILE__,
            line, rc, err->msg, code, want);
  }
}

/* Reads content from a temp file and expects DM_EINPUT with path+suffix. */
static void check_read_error(int line, const char *content, const char *fmt,
                             ...) {
  const char *path = write_file(content);
  char suffix[1024];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(suffix, sizeof suffix, fmt, ap);
  va_end(ap);
  dm_csv csv;
  dm_error err;
  dm_error_clear(&err);
  int rc = dm_csv_read(path, &csv, &err);
  check_msg(line, &err, rc, DM_EINPUT, path, "%s", suffix);
  /* On error the struct is left empty. */
  CHECK(csv.n_rows == 0 && csv.n_cols == 0 && csv.data == NULL &&
        csv.names == NULL && csv.path == NULL);
  dm_csv_free(&csv);
}

static void test_basic(void) {
  const char *path = write_file("time,x [mm],\"F (kN)\", p\n"
                                "0,1.5,2,-3e5\n"
                                "0.125,2.5,3,4\n");
  dm_csv csv;
  dm_error err;
  CHECK(dm_csv_read(path, &csv, &err) == DM_OK);
  CHECK(strcmp(csv.path, path) == 0);
  CHECK(csv.n_rows == 2 && csv.n_cols == 4);
  CHECK(strcmp(csv.names[0], "time") == 0 && csv.units[0] == NULL);
  CHECK(strcmp(csv.names[1], "x") == 0 && strcmp(csv.units[1], "mm") == 0);
  CHECK(strcmp(csv.names[2], "F") == 0 && strcmp(csv.units[2], "kN") == 0);
  CHECK(strcmp(csv.names[3], "p") == 0 && csv.units[3] == NULL);
  CHECK(csv.data[0] == 0.0 && csv.data[1] == 1.5 && csv.data[2] == 2.0 &&
        csv.data[3] == -3e5);
  CHECK(csv.data[4] == 0.125 && csv.data[5] == 2.5 && csv.data[6] == 3.0 &&
        csv.data[7] == 4.0);
  CHECK(csv.line[0] == 2 && csv.line[1] == 3);

  size_t col = 99;
  CHECK(dm_csv_find(&csv, "F", &col, &err) == DM_OK && col == 2);
  CHECK(dm_csv_find(&csv, "time", &col, &err) == DM_OK && col == 0);
  int rc = dm_csv_find(&csv, "x [mm]", &col, &err);
  check_msg(__LINE__, &err, rc, DM_EINPUT, path,
            ": no column 'x [mm]'; columns are: time, x, F, p");

  double v[2];
  CHECK(dm_csv_column_si(&csv, 1, "m", v, &err) == DM_OK);
  CHECK(fabs(v[0] - 1.5e-3) < 1e-18 && fabs(v[1] - 2.5e-3) < 1e-18);
  CHECK(dm_csv_column_si(&csv, 2, "N", v, &err) == DM_OK);
  CHECK(v[0] == 2000.0 && v[1] == 3000.0);
  CHECK(dm_csv_column_si(&csv, 0, "s", v, &err) == DM_OK);
  CHECK(v[0] == 0.0 && v[1] == 0.125);
  /* A column without a unit is taken as SI whatever is expected. */
  CHECK(dm_csv_column_si(&csv, 3, "Pa", v, &err) == DM_OK);
  CHECK(v[0] == -3e5 && v[1] == 4.0);
  CHECK(dm_csv_check_increasing(&csv, 0, &err) == DM_OK);
  CHECK(dm_csv_column_si(&csv, 4, "m", v, &err) == DM_EINTERNAL);
  dm_csv_free(&csv);
  CHECK(csv.data == NULL && csv.n_cols == 0 && csv.path == NULL);
  dm_csv_free(&csv); /* twice is harmless */
  dm_csv_free(NULL);
}

static void test_formats(void) {
  dm_csv csv;
  dm_error err;

  /* Comments and blank lines are skipped but counted. */
  const char *path = write_file("# measured 2024-01-01\n"
                                "\n"
                                "time,force\n"
                                "   # a comment\n"
                                "0,1\n"
                                "  \t \n"
                                "1,2\n");
  CHECK(dm_csv_read(path, &csv, &err) == DM_OK);
  CHECK(csv.n_rows == 2 && csv.n_cols == 2);
  CHECK(csv.line[0] == 5 && csv.line[1] == 7);
  CHECK(csv.data[2] == 1.0 && csv.data[3] == 2.0);
  dm_csv_free(&csv);

  /* Semicolons and CRLF, no final newline. */
  path = write_file("t;x (mm)\r\n0;1.25\r\n\r\n1;-2\r\n2;3");
  CHECK(dm_csv_read(path, &csv, &err) == DM_OK);
  CHECK(csv.n_rows == 3 && csv.n_cols == 2);
  CHECK(strcmp(csv.names[1], "x") == 0 && strcmp(csv.units[1], "mm") == 0);
  CHECK(csv.data[1] == 1.25 && csv.data[3] == -2.0 && csv.data[5] == 3.0);
  CHECK(csv.line[2] == 5);
  dm_csv_free(&csv);

  /* Tabs. */
  path = write_file("t\tx [m]\n0\t1\n1\t2\n");
  CHECK(dm_csv_read(path, &csv, &err) == DM_OK);
  CHECK(csv.n_cols == 2 && csv.n_rows == 2 && csv.data[3] == 2.0);
  CHECK(strcmp(csv.units[1], "m") == 0);
  dm_csv_free(&csv);

  /* Quoted header fields with separators and quotes; quoted numbers; a
   * byte order mark; blanks around fields; an empty unit. */
  path = write_file("\xef\xbb\xbf\"x [mm]\", \"a, b\" ,\"say \"\"hi\"\"\","
                    "y []\n"
                    "1, \"2\" ,3,4\n");
  CHECK(dm_csv_read(path, &csv, &err) == DM_OK);
  CHECK(csv.n_cols == 4 && csv.n_rows == 1);
  CHECK(strcmp(csv.names[0], "x") == 0 && strcmp(csv.units[0], "mm") == 0);
  CHECK(strcmp(csv.names[1], "a, b") == 0 && csv.units[1] == NULL);
  CHECK(strcmp(csv.names[2], "say \"hi\"") == 0);
  CHECK(strcmp(csv.names[3], "y") == 0 && csv.units[3] == NULL);
  CHECK(csv.data[1] == 2.0 && csv.data[3] == 4.0);
  dm_csv_free(&csv);

  /* A header with ';' inside a quoted name and commas outside it. */
  path = write_file("\"a;b\",c\n1,2\n");
  CHECK(dm_csv_read(path, &csv, &err) == DM_OK);
  CHECK(csv.n_cols == 2 && strcmp(csv.names[0], "a;b") == 0);
  dm_csv_free(&csv);

  /* One column. */
  path = write_file("x\n1\n2\n");
  CHECK(dm_csv_read(path, &csv, &err) == DM_OK);
  CHECK(csv.n_cols == 1 && csv.n_rows == 2 && csv.data[1] == 2.0);
  dm_csv_free(&csv);

  /* No fixed line length: 700 columns, then 200 rows to grow the table. */
  size_t cap = 4u << 20, used = 0;
  char *big = malloc(cap);
  for (int j = 0; j < 700; j++)
    used += (size_t)snprintf(big + used, cap - used, "%scolumn_%d",
                             j ? "," : "", j);
  used += (size_t)snprintf(big + used, cap - used, "\n");
  for (int i = 0; i < 200; i++) {
    for (int j = 0; j < 700; j++)
      used += (size_t)snprintf(big + used, cap - used, "%s%d.5", j ? "," : "",
                               i * 1000 + j);
    used += (size_t)snprintf(big + used, cap - used, "\n");
  }
  path = write_file_n(big, used);
  free(big);
  CHECK(dm_csv_read(path, &csv, &err) == DM_OK);
  CHECK(csv.n_cols == 700 && csv.n_rows == 200);
  CHECK(strcmp(csv.names[699], "column_699") == 0);
  CHECK(csv.data[199 * 700 + 699] == 199699.5);
  CHECK(csv.line[199] == 201);
  dm_csv_free(&csv);
}

static void test_read_errors(void) {
  char content[4096];
  size_t used = 0;
  used +=
      (size_t)snprintf(content + used, sizeof content - used, "time,x,force\n");
  for (int i = 2; i <= 13; i++)
    used +=
        (size_t)snprintf(content + used, sizeof content - used, "%d,0,1\n", i);
  snprintf(content + used, sizeof content - used, "14,0,abc\n15,0,1\n");
  check_read_error(__LINE__, content,
                   ":14: column 3 ('force'): 'abc' is not a number");

  check_read_error(__LINE__, "a,b,force [N]\n1,2,3\n1,2,nan\n",
                   ":3: column 3 ('force'): NaN/inf not allowed");
  check_read_error(__LINE__, "a,b\n1,-Infinity\n",
                   ":2: column 2 ('b'): NaN/inf not allowed");
  check_read_error(__LINE__, "a,b\n1,inf\n",
                   ":2: column 2 ('b'): NaN/inf not allowed");
  check_read_error(__LINE__, "a,b\n1,0x10\n",
                   ":2: column 2 ('b'): '0x10' is not a number");
  check_read_error(__LINE__, "a,b\n1,1.5.2\n",
                   ":2: column 2 ('b'): '1.5.2' is not a number");
  check_read_error(__LINE__, "a,b\n1,2 3\n",
                   ":2: column 2 ('b'): '2 3' is not a number");
  check_read_error(__LINE__, "a;b\n1,5;2\n",
                   ":2: column 1 ('a'): '1,5' is not a number");
  check_read_error(__LINE__, "a,b\n1,1e999\n",
                   ":2: column 2 ('b'): '1e999' is out of range");
  check_read_error(__LINE__, "a,b\n1,\n", ":2: column 2 ('b'): empty field");
  check_read_error(__LINE__, "a,b\n ,1\n", ":2: column 1 ('a'): empty field");

  check_read_error(__LINE__,
                   "t,x,y,z\n# c\n1,2,3,4\n\n1,2,3,4\n1,2,3,4\n\n\n1,2,3\n",
                   ":9: expected 4 fields, found 3");
  check_read_error(__LINE__, "t,x\n1,2,3\n", ":2: expected 2 fields, found 3");
  check_read_error(__LINE__, "t,x\n1,2,\n", ":2: expected 2 fields, found 3");

  check_read_error(__LINE__, "time,force\n", ": no data rows");
  check_read_error(__LINE__, "time,force\n# nothing\n\n", ": no data rows");
  check_read_error(__LINE__, "", ": empty file (no header row)");
  check_read_error(__LINE__, "# only\n\n", ": empty file (no header row)");

  check_read_error(__LINE__, "t,x,a,b,x [mm]\n1,2,3,4,5\n",
                   ": duplicate column name 'x' (columns 2 and 5)");
  check_read_error(__LINE__, "t,,x\n1,2,3\n", ":1: column 2 has no name");
  check_read_error(__LINE__, "t,[mm]\n1,2\n", ":1: column 2 has no name");
  check_read_error(__LINE__, "\n0,1.5\n0.1,2\n",
                   ":2: expected a header row with column names, found "
                   "numbers");
  check_read_error(__LINE__, "t,\"x\n1,2\n",
                   ":1: column 2: unterminated quoted field");
  check_read_error(__LINE__, "t,\"x\"y\n1,2\n",
                   ":1: column 2: text after closing quote");

  const char *path = write_file_n("t,x\n1,2\0\n", 9);
  dm_csv csv;
  dm_error err;
  int rc = dm_csv_read(path, &csv, &err);
  check_msg(__LINE__, &err, rc, DM_EINPUT, path,
            ":2: NUL byte in line (not a text file?)");

  rc = dm_csv_read("/tmp/dm_csv_test_no_such_dir/data.csv", &csv, &err);
  check_msg(__LINE__, &err, rc, DM_EIO, "/tmp/dm_csv_test_no_such_dir/data.csv",
            ": cannot open: %s", strerror(ENOENT));
  CHECK(csv.data == NULL && csv.path == NULL);
  /* fopen succeeds on a directory and on /dev/zero: both are refused. */
  rc = dm_csv_read("/tmp", &csv, &err);
  check_msg(__LINE__, &err, rc, DM_EIO, "/tmp", ": not a regular file");
  rc = dm_csv_read("/dev/zero", &csv, &err);
  check_msg(__LINE__, &err, rc, DM_EIO, "/dev/zero", ": not a regular file");
  CHECK(dm_csv_read(NULL, &csv, &err) == DM_EINTERNAL);
  CHECK(dm_csv_read("/tmp/dm_csv_test_no_such_dir/data.csv", &csv, NULL) ==
        DM_EIO);
}

static void test_columns(void) {
  const char *path = write_file("time [ms],x [bar],T [degC],p [bsr],r,"
                                "q [l/min],a [mm^2]\n"
                                "0,1,25,1,1,30,1\n"
                                "1,2,100,1,1,60,2\n");
  dm_csv csv;
  dm_error err;
  CHECK(dm_csv_read(path, &csv, &err) == DM_OK);
  double v[2];
  CHECK(dm_csv_column_si(&csv, 0, "s", v, &err) == DM_OK);
  CHECK(v[0] == 0.0 && v[1] == 1e-3);
  CHECK(dm_csv_column_si(&csv, 2, "K", v, &err) == DM_OK);
  CHECK(v[0] == 298.15 && fabs(v[1] - 373.15) < 1e-12);
  CHECK(dm_csv_column_si(&csv, 5, "m^3/s", v, &err) == DM_OK);
  CHECK(fabs(v[0] - 5e-4) < 1e-18 && fabs(v[1] - 1e-3) < 1e-18);

  int rc = dm_csv_column_si(&csv, 1, "m", v, &err);
  check_msg(__LINE__, &err, rc, DM_EINPUT, path,
            ": column 'x' has unit 'bar', expected a length [m]");
  rc = dm_csv_column_si(&csv, 1, "m^2", v, &err);
  check_msg(__LINE__, &err, rc, DM_EINPUT, path,
            ": column 'x' has unit 'bar', expected an area [m^2]");
  rc = dm_csv_column_si(&csv, 1, "1", v, &err);
  check_msg(__LINE__, &err, rc, DM_EINPUT, path,
            ": column 'x' has unit 'bar', expected a dimensionless number [1]");
  rc = dm_csv_column_si(&csv, 1, "m^5", v, &err);
  check_msg(__LINE__, &err, rc, DM_EINPUT, path,
            ": column 'x' has unit 'bar', expected unit 'm^5'");
  rc = dm_csv_column_si(&csv, 6, "m^3/s", v, &err);
  check_msg(__LINE__, &err, rc, DM_EINPUT, path,
            ": column 'a' has unit 'mm^2', expected a volume flow [m^3/s]");
  rc = dm_csv_column_si(&csv, 3, "Pa", v, &err);
  check_msg(__LINE__, &err, rc, DM_EINPUT, path,
            ": column 'p': unknown unit 'bsr'");
  CHECK(dm_csv_column_si(&csv, 1, "qq", v, &err) == DM_EINTERNAL);
  CHECK(dm_csv_check_increasing(&csv, 0, &err) == DM_OK);
  rc = dm_csv_check_increasing(&csv, 3, &err);
  check_msg(__LINE__, &err, rc, DM_EINPUT, path,
            ":3: column 4 ('p'): not increasing (1 after 1)");
  CHECK(dm_csv_check_increasing(&csv, 7, &err) == DM_EINTERNAL);
  dm_csv_free(&csv);

  path = write_file("x [GPa]\n1e300\n");
  CHECK(dm_csv_read(path, &csv, &err) == DM_OK);
  rc = dm_csv_column_si(&csv, 0, "Pa", v, &err);
  check_msg(__LINE__, &err, rc, DM_EINPUT, path,
            ":2: column 1 ('x'): 1e+300 GPa is out of range");
  dm_csv_free(&csv);
}

/* Headers as dyno and DAQ software write them: names with blanks, units
 * in parentheses or brackets, US units; values exact to the last bit or
 * two (a value times the unit's exact SI factor, rounded twice at most). */
static int csv_ulps(double a, double b, int n) {
  return fabs(a - b) <= n * 2.220446049250313e-16 * fabs(b);
}

static void test_dyno_headers(void) {
  const char *path =
      write_file("Time (sec),Position (in),Velocity (in/s),Force (lbf),"
                 "Pressure (psi),Temp (degF),Flow (gpm),Load (kN),"
                 "Stroke [mm],Oil T (K),Rate [mm/s],T2 [degC],dt (ms),"
                 "Q [l/min],P [bar]\n"
                 "0.000,0,0,0,0,32,0,0,0,300,0,0,0,0,0\n"
                 "0.001,1.5,10,100,150,212,2,1.5,12.5,310.5,125,-40,2.5,30,"
                 "35\n");
  dm_csv csv;
  dm_error err;
  CHECK(dm_csv_read(path, &csv, &err) == DM_OK);
  if (csv.n_cols != 15) {
    CHECK(csv.n_cols == 15);
    dm_csv_free(&csv);
    return;
  }
  static const char *const names[] = {
      "Time", "Position", "Velocity", "Force",  "Pressure",
      "Temp", "Flow",     "Load",     "Stroke", "Oil T",
      "Rate", "T2",       "dt",       "Q",      "P"};
  static const char *const si[] = {"s",   "m",     "m/s", "N",     "Pa",
                                   "K",   "m^3/s", "N",   "m",     "K",
                                   "m/s", "K",     "s",   "m^3/s", "Pa"};
  static const double want0[] = {0, 0,   0, 0,      0, 273.15, 0, 0,
                                 0, 300, 0, 273.15, 0, 0,      0};
  static const double want1[] = {
      0.001,  /* s */
      0.0381, /* 1.5 in */
      0.254,  /* 10 in/s */
      444.82216152605,
      1034213.5939752543,      /* 150 psi = 150 lbf / in^2 */
      373.15,                  /* 212 degF */
      2 * 3.785411784e-3 / 60, /* 2 US gal/min, 231 in^3 each */
      1500.0,
      0.0125,
      310.5,
      0.125,
      233.15, /* -40 degC */
      0.0025,
      5e-4, /* 30 l/min */
      3.5e6};
  for (size_t j = 0; j < 15; j++) {
    double v[2] = {-1, -1};
    CHECK(strcmp(csv.names[j], names[j]) == 0);
    int rc = dm_csv_column_si(&csv, j, si[j], v, &err);
    CHECK(rc == DM_OK);
    if (!(csv_ulps(v[0], want0[j], 2) && csv_ulps(v[1], want1[j], 2))) {
      failed++;
      fprintf(
          stderr, "column %zu ('%s' [%s]): %.17g, %.17g; want %.17g, %.17g\n",
          j + 1, csv.names[j], csv.units[j], v[0], v[1], want0[j], want1[j]);
    }
  }
  /* the time column in seconds may be checked for order like any other */
  CHECK(dm_csv_check_increasing(&csv, 0, &err) == DM_OK);
  double v[2];
  int rc = dm_csv_column_si(&csv, 3, "m", v, &err);
  check_msg(__LINE__, &err, rc, DM_EINPUT, path,
            ": column 'Force' has unit 'lbf', expected a length [m]");
  dm_csv_free(&csv);
}

static void test_increasing(void) {
  char content[4096];
  size_t used = 0;
  used += (size_t)snprintf(content + used, sizeof content - used,
                           "time,force\n# header comment\n");
  for (int line = 3; line <= 14; line++)
    used += (size_t)snprintf(content + used, sizeof content - used, "%.3f,1\n",
                             line / 1000.0);
  snprintf(content + used, sizeof content - used, "\n0.3,1\n0.2,1\n0.4,1\n");
  const char *path = write_file(content);
  dm_csv csv;
  dm_error err;
  CHECK(dm_csv_read(path, &csv, &err) == DM_OK);
  CHECK(dm_csv_check_increasing(&csv, 1, &err) == DM_EINPUT);
  int rc = dm_csv_check_increasing(&csv, 0, &err);
  check_msg(__LINE__, &err, rc, DM_EINPUT, path,
            ":17: column 1 ('time'): not increasing (0.2 after 0.3)");
  dm_csv_free(&csv);

  /* Values that agree to 15 digits are shown with 17. */
  path = write_file("t\n0.30000000000000004\n0.3\n");
  CHECK(dm_csv_read(path, &csv, &err) == DM_OK);
  rc = dm_csv_check_increasing(&csv, 0, &err);
  check_msg(__LINE__, &err, rc, DM_EINPUT, path,
            ":3: column 1 ('t'): not increasing (0.29999999999999999 after "
            "0.30000000000000004)");
  dm_csv_free(&csv);
}

static void test_writer(void) {
  char dir[] = "/tmp/dm_csv_writer_XXXXXX";
  if (!mkdtemp(dir)) {
    perror("mkdtemp");
    exit(2);
  }
  char path[128];
  snprintf(path, sizeof path, "%s/out.csv", dir);

  const char *const names[] = {"time [s]", "x [mm]", "a, \"b\"", "#n"};
  dm_csv_writer *w = NULL;
  dm_error err;
  CHECK(dm_csv_writer_open(&w, path, 4, names, &err) == DM_OK && w != NULL);
  const double rows[3][4] = {{0.0, 1.5, -3.25e-7, 1e10},
                             {0.125, 123456.789, 42.0, -0.0},
                             {0.25, 1.0 / 3.0, 2.0 / 3.0, 1e-300}};
  for (int i = 0; i < 3; i++)
    CHECK(dm_csv_writer_row(w, rows[i], &err) == DM_OK);
  /* Until close the result exists only as an unnamed temporary file
   * (O_TMPFILE), or under the temp name where the file system lacks it. */
  CHECK(!exists(path));

  const double bad[4] = {1.0, NAN, 0.0, 0.0};
  int rc = dm_csv_writer_row(w, bad, &err);
  check_msg(__LINE__, &err, rc, DM_EINTERNAL, path,
            ": row 4, column 2 ('x [mm]'): NaN/inf cannot be written");
  CHECK(dm_csv_writer_close(w, &err) == DM_OK);
  CHECK(exists(path) && !tmp_exists(path));

  dm_csv csv;
  CHECK(dm_csv_read(path, &csv, &err) == DM_OK);
  CHECK(csv.n_rows == 3 && csv.n_cols == 4);
  CHECK(strcmp(csv.names[0], "time") == 0 && strcmp(csv.units[0], "s") == 0);
  CHECK(strcmp(csv.names[1], "x") == 0 && strcmp(csv.units[1], "mm") == 0);
  CHECK(strcmp(csv.names[2], "a, \"b\"") == 0 && csv.units[2] == NULL);
  CHECK(strcmp(csv.names[3], "#n") == 0);
  CHECK(csv.data[0] == 0.0 && csv.data[1] == 1.5 && csv.data[2] == -3.25e-7 &&
        csv.data[3] == 1e10);
  CHECK(csv.data[4] == 0.125 && csv.data[5] == 123456.789 &&
        csv.data[6] == 42.0 && csv.data[7] == 0.0);
  /* %.10g keeps ten significant digits. */
  CHECK(csv.data[9] == 0.3333333333 && csv.data[10] == 0.6666666667 &&
        csv.data[11] == 1e-300);
  dm_csv_free(&csv);

  FILE *fp = fopen(path, "r");
  char head[128] = "";
  CHECK(fp && fgets(head, sizeof head, fp));
  CHECK(strcmp(head, "time [s],x [mm],\"a, \"\"b\"\"\",\"#n\"\n") == 0);
  if (fp)
    fclose(fp);

  /* Abort leaves neither file behind (the old result stays). */
  CHECK(dm_csv_writer_open(&w, path, 4, names, &err) == DM_OK);
  CHECK(dm_csv_writer_row(w, rows[0], &err) == DM_OK);
  dm_csv_writer_abort(w);
  CHECK(!tmp_exists(path) && exists(path));
  remove(path);
  CHECK(dm_csv_writer_open(&w, path, 1, names, &err) == DM_OK);
  dm_csv_writer_abort(w);
  CHECK(!tmp_exists(path) && !exists(path));
  dm_csv_writer_abort(NULL);

  /* A directory (or any file that is not a regular file) as the target:
   * refused at open, before anything is computed, and left alone. */
  char dpath[128];
  snprintf(dpath, sizeof dpath, "%s/isdir", dir);
  mkdir(dpath, 0700);
  rc = dm_csv_writer_open(&w, dpath, 1, names, &err);
  check_msg(__LINE__, &err, rc, DM_EIO, dpath,
            ": not a regular file; refusing to replace it");
  CHECK(!tmp_exists(dpath));
  struct stat dst;
  CHECK(stat(dpath, &dst) == 0 && S_ISDIR(dst.st_mode));
  rmdir(dpath);

  /* Creation failure. */
  char nodir[160];
  snprintf(nodir, sizeof nodir, "%s/missing/out.csv", dir);
  w = (dm_csv_writer *)(void *)&err; /* must be reset on failure */
  rc = dm_csv_writer_open(&w, nodir, 1, names, &err);
  check_msg(__LINE__, &err, rc, DM_EIO, nodir, ": cannot create: %s",
            strerror(ENOENT));
  CHECK(w == NULL);

  const char *const empty[] = {"t", ""};
  rc = dm_csv_writer_open(&w, path, 2, empty, &err);
  check_msg(__LINE__, &err, rc, DM_EINTERNAL, path,
            ": column 2: empty name or line break in name");
  const char *const newline[] = {"a\nb"};
  CHECK(dm_csv_writer_open(&w, path, 1, newline, &err) == DM_EINTERNAL);
  CHECK(dm_csv_writer_open(&w, path, 0, names, &err) == DM_EINTERNAL);
  CHECK(!tmp_exists(path) && !exists(path));
  rmdir(dir);
  CHECK(!exists(dir));
}

int main(void) {
  test_basic();
  test_formats();
  test_read_errors();
  test_columns();
  test_dyno_headers();
  test_increasing();
  test_writer();
  for (int i = 0; i < n_made; i++) {
    remove(made[i]);
    free(made[i]);
  }
  printf("%d passed, %d failed\n", passed, failed);
  return failed != 0;
}

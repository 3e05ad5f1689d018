/* damper regress: run every model of a suite and compare its outputs with
 * the reference CSV beside it, for CI. */
#include <dirent.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "cli_out.h"
#include "dm_csv.h"
#include "dm_file.h"
#include "dm_record.h"
#include "dm_sim.h"

static const char regress_usage[] =
    "usage: damper regress SUITE_DIR [--refs DIR] [--update] [--rtol R]\n"
    "                      [--atol A] [--junit FILE] [--timeout T]\n"
    "\n"
    "Runs every MODEL.yaml in SUITE_DIR and compares each output column\n"
    "with MODEL.ref.csv beside it (or in --refs DIR): a value passes when\n"
    "  |value - ref| <= R |ref| + A max|ref column|\n"
    "(defaults R = 1e-4, A = 1e-6: the absolute floor, relative to the\n"
    "column's scale, serves signals that pass through zero). The columns\n"
    "and output times must be the same. Prints one line per model with the\n"
    "worst deviation (as a fraction of the allowed one) and where it is;\n"
    "exits 5 if any model fails or cannot run.\n"
    "  --update      (re)write the references from this run\n"
    "  --junit FILE  also write a JUnit XML report for CI servers\n"
    "  --timeout T   bound each model's wall-clock time (e.g. '60 s'), as\n"
    "                solver.max_wall_time; a model that reaches it fails\n";

typedef struct regress_result {
  char name[256];
  int ok;
  char msg[2200]; /* room for a whole dm_error message and a prefix */
} regress_result;

/* Runs one model and compares (or writes) its reference. */
static void regress_one(const char *dir, const char *refs, const char *file,
                        int update, double rtol, double atol,
                        const char *timeout, regress_result *res) {
  char path[4096], ref[4096];
  snprintf(path, sizeof path, "%s/%s", dir, file);
  size_t l = strlen(file) - strlen(".yaml");
  snprintf(res->name, sizeof res->name, "%.*s", (int)l, file);
  snprintf(ref, sizeof ref, "%s/%s.ref.csv", refs, res->name);
  res->ok = 0;
  dm_error err = {0};
  dm_sim *sim = NULL;
  const char **paths = NULL, **units = NULL;
  size_t n_probes = 0;
  dm_record s = {0};
  int rc = cli_sim_open(path, &timeout, timeout != NULL, &sim, &err);
  if (!rc)
    rc = cli_sim_columns(sim, &paths, &units, &n_probes, &err);
  size_t n_cols = n_probes + 1;
  if (!rc) {
    s.n_probes = n_cols - 1;
    rc = dm_sim_run(sim, NULL, 0, dm_record_values, &s, NULL, &err);
  }
  if (rc) {
    snprintf(res->msg, sizeof res->msg, "cannot run: %s", err.msg);
    goto done;
  }
  if (update) { /* the header of `damper run`: names with units */
    char **cols = NULL;
    dm_csv_writer *w = NULL;
    rc = cli_out_header(paths, units, n_probes, &cols, &err);
    if (!rc)
      rc = dm_csv_writer_open(&w, ref, n_cols, (const char *const *)cols, &err);
    for (size_t i = 0; !rc && i < s.n; i++)
      rc = dm_csv_writer_row(w, dm_record_row(&s, i), &err);
    if (w && rc)
      dm_csv_writer_abort(w);
    else if (w)
      rc = dm_csv_writer_close(w, &err);
    cli_out_free_header(cols, n_probes);
    res->ok = rc == 0;
    snprintf(res->msg, sizeof res->msg, "%s",
             rc ? err.msg : "reference written");
    goto done;
  }
  dm_csv csv;
  if (dm_csv_read(ref, &csv, &err)) {
    snprintf(res->msg, sizeof res->msg, "no reference: %s (run with --update)",
             err.msg);
    goto done;
  }
  if (csv.n_cols != n_cols || csv.n_rows != s.n) {
    snprintf(res->msg, sizeof res->msg,
             "shape differs: %zu rows x %zu columns, reference %zu x %zu", s.n,
             n_cols, csv.n_rows, csv.n_cols);
    dm_csv_free(&csv);
    goto done;
  }
  double worst = 0;
  size_t wcol = 0, wrow = 0;
  double *refcol = malloc(csv.n_rows * sizeof *refcol);
  if (!refcol)
    snprintf(res->msg, sizeof res->msg, "out of memory");
  for (size_t j = 0; j < n_cols && !res->msg[0]; j++) {
    /* names compare without their units: a reference written before the
     * headers had units ("dyno.F") compares as one with them ("dyno.F
     * [N]"); a column with a unit is read in it ("[bar]" is fine) */
    const char *want = j ? paths[j - 1] : "time";
    if (strcmp(csv.names[j], want) != 0) {
      snprintf(res->msg, sizeof res->msg,
               "column %zu is '%s', reference has '%s'", j + 1, want,
               csv.names[j]);
      break;
    }
    const char *unit = j ? units[j - 1] : "s";
    if (csv.units[j] && unit && *unit) {
      if (dm_csv_column_si(&csv, j, unit, refcol, &err)) {
        snprintf(res->msg, sizeof res->msg, "%s", err.msg);
        break;
      }
      for (size_t i = 0; i < csv.n_rows; i++)
        csv.data[i * csv.n_cols + j] = refcol[i];
    }
    double scale = 0;
    for (size_t i = 0; i < csv.n_rows; i++)
      scale = fmax(scale, fabs(csv.data[i * csv.n_cols + j]));
    for (size_t i = 0; i < csv.n_rows; i++) {
      double r = csv.data[i * csv.n_cols + j];
      double v = dm_record_row(&s, i)[j];
      double allowed = rtol * fabs(r) + atol * scale;
      double e = fabs(v - r) / (allowed > 0 ? allowed : 1e-300);
      if (j == 0 && v != r)
        e = fmax(e, 1e300); /* output times must match exactly */
      if (e > worst) {
        worst = e;
        wcol = j;
        wrow = i;
      }
    }
  }
  if (!res->msg[0]) {
    double r = csv.data[wrow * csv.n_cols + wcol];
    double v = dm_record_row(&s, wrow)[wcol];
    res->ok = worst <= 1.0;
    snprintf(res->msg, sizeof res->msg,
             "worst %.3g of the tolerance: '%s' at t = %.9g s: %.10g vs "
             "reference %.10g",
             worst, csv.names[wcol], dm_record_row(&s, wrow)[0], v, r);
  }
  free(refcol);
  dm_csv_free(&csv);
done:
  free(paths);
  free(units);
  dm_record_free(&s);
  dm_sim_close(sim);
}

static int regress_cmp(const void *a, const void *b) {
  return strcmp(*(char *const *)a, *(char *const *)b);
}

int cli_regress(int argc, char **argv) {
  const char *dir = NULL, *junit = NULL, *refs = NULL;
  int update = 0;
  double rtol = 1e-4, atol = 1e-6;
  char timeout[256] = "";
  for (int i = 1; i < argc; i++) {
    char *end = NULL;
    if (cli_is_help(argv[i])) {
      fputs(regress_usage, stdout);
      return 0;
    } else if (strcmp(argv[i], "--update") == 0) {
      update = 1;
    } else if (strcmp(argv[i], "--timeout") == 0 && i + 1 < argc) {
      snprintf(timeout, sizeof timeout, "solver.max_wall_time=%s", argv[++i]);
    } else if (strcmp(argv[i], "--junit") == 0 && i + 1 < argc) {
      junit = argv[++i];
    } else if (strcmp(argv[i], "--refs") == 0 && i + 1 < argc) {
      refs = argv[++i];
    } else if (strcmp(argv[i], "--rtol") == 0 && i + 1 < argc) {
      rtol = strtod(argv[++i], &end);
      if (*end || !(rtol >= 0))
        goto usage;
    } else if (strcmp(argv[i], "--atol") == 0 && i + 1 < argc) {
      atol = strtod(argv[++i], &end);
      if (*end || !(atol >= 0))
        goto usage;
    } else if (argv[i][0] == '-' || dir) {
      goto usage;
    } else {
      dir = argv[i];
    }
  }
  if (!dir)
    goto usage;
  if (!refs)
    refs = dir;
  /* a JUnit path that cannot be written is found before the models run */
  dm_error jerr;
  if (junit && dm_file_check_output(junit, &jerr)) {
    fprintf(stderr, "damper: --junit: %s\n", jerr.msg);
    return DM_EIO;
  }
  DIR *d = opendir(dir);
  if (!d) {
    fprintf(stderr, "damper: %s: cannot open the suite directory\n", dir);
    return DM_EIO;
  }
  char **files = NULL;
  size_t n = 0;
  for (struct dirent *e; (e = readdir(d));) {
    size_t l = strlen(e->d_name);
    if (l > 5 && strcmp(e->d_name + l - 5, ".yaml") == 0) {
      char **f = realloc(files, (n + 1) * sizeof *f);
      if (!f || !(f[n] = strdup(e->d_name))) {
        closedir(d);
        free(f ? f : files);
        return DM_ENOMEM;
      }
      files = f;
      n++;
    }
  }
  closedir(d);
  if (n == 0) {
    fprintf(stderr, "damper: %s: no *.yaml models in the suite\n", dir);
    free(files);
    return DM_EINPUT;
  }
  qsort(files, n, sizeof *files, regress_cmp); /* deterministic order */
  regress_result *res = calloc(n, sizeof *res);
  if (!res)
    return DM_ENOMEM;
  size_t failed = 0;
  for (size_t i = 0; i < n; i++) {
    regress_one(dir, refs, files[i], update, rtol, atol,
                timeout[0] ? timeout : NULL, &res[i]);
    failed += !res[i].ok;
    printf("%-4s %-28s %s\n", res[i].ok ? "ok" : "FAIL", res[i].name,
           res[i].msg);
  }
  printf("%zu passed, %zu failed\n", n - failed, failed);
  int rc = failed ? DM_ECHECK : 0;
  if (junit) {
    dm_file *h;
    FILE *f;
    dm_error ferr;
    /* again, now that the models and references were read: none of them */
    if (dm_file_check_output(junit, &ferr)) {
      fprintf(stderr, "damper: --junit: %s\n", ferr.msg);
      rc = DM_EIO;
    } else if (dm_file_open(&h, &f, junit, &ferr)) {
      fprintf(stderr, "damper: %s: cannot write the JUnit report\n", junit);
      rc = DM_EIO;
    } else {
      fprintf(f,
              "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
              "<testsuite name=\"damper regress\" tests=\"%zu\" "
              "failures=\"%zu\">\n",
              n, failed);
      for (size_t i = 0; i < n; i++) {
        fputs("  <testcase classname=\"regress\" name=\"", f);
        cli_xml_escape(f, res[i].name);
        fputs("\"", f);
        if (res[i].ok) {
          fputs("/>\n", f);
          continue;
        }
        fputs(">\n    <failure message=\"", f);
        cli_xml_escape(f, res[i].msg);
        fputs("\"/>\n  </testcase>\n", f);
      }
      fputs("</testsuite>\n", f);
      if (dm_file_commit(h, &ferr))
        rc = DM_EIO;
    }
  }
  for (size_t i = 0; i < n; i++)
    free(files[i]);
  free(files);
  free(res);
  return rc;
usage:
  fputs(regress_usage, stderr);
  return DM_EUSAGE;
}

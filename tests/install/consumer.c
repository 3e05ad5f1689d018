/* A program built against the installed damperlab (tests/install): only
 * <damperlab.h>, only libdamperlab.so. It runs the monotube through the
 * prepared-simulation API and checks what a user would:
 *   - the headers and the library it runs with agree (version, ABI);
 *   - at 10 clicks the force equals the one `damper run` wrote for the
 *     same model (REF.csv) at every sample, within 1e-9 relative (the CSV
 *     keeps 10 digits);
 *   - opening the bleed to 20 clicks lowers the peak rebound force
 *     (bleed clicks count from closed: more bypass, less damping);
 *   - errors come back in the caller's dm_error (a misspelt path, a value
 *     out of range), nothing printed by the library.
 * Prints one line per check and "N passed, M failed"; exit 1 on a failure.
 *   consumer MODEL.yaml REF.csv */
#include <damperlab.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int passed, failed;

static void check(int ok, const char *what) {
  printf("%s: %s\n", ok ? "ok" : "FAIL", what);
  if (ok)
    passed++;
  else
    failed++;
}

/* The samples of a run: time, dyno.F, dyno.v. */
typedef struct series {
  size_t n, cap;
  double *t, *F, *v;
} series;

static int keep(void *user, double t, const double *values, dm_error *err) {
  series *s = user;
  if (s->n == s->cap) {
    size_t cap = s->cap ? 2 * s->cap : 2048;
    double *a = realloc(s->t, cap * sizeof *a);
    if (a)
      s->t = a;
    double *b = a ? realloc(s->F, cap * sizeof *b) : NULL;
    if (b)
      s->F = b;
    double *c = b ? realloc(s->v, cap * sizeof *c) : NULL;
    if (c)
      s->v = c;
    if (!c)
      return dm_error_set(err, DM_ENOMEM, "out of memory");
    s->cap = cap;
  }
  s->t[s->n] = t;
  s->F[s->n] = values[0];
  s->v[s->n] = values[1];
  s->n++;
  return 0;
}

static void series_free(series *s) {
  free(s->t);
  free(s->F);
  free(s->v);
  memset(s, 0, sizeof *s);
}

/* The largest force while the rod extends (v > 0: rebound). */
static double peak_rebound(const series *s) {
  double peak = -INFINITY;
  for (size_t i = 0; i < s->n; i++)
    if (s->v[i] > 0 && s->F[i] > peak)
      peak = s->F[i];
  return peak;
}

/* The column of `damper run`'s CSV whose header is name (or "name [unit]").
 */
static int csv_column(const char *header, const char *name) {
  int col = 0;
  size_t len = strlen(name);
  for (const char *p = header; *p; col++) {
    const char *end = p + strcspn(p, ",\r\n");
    if ((size_t)(end - p) >= len && strncmp(p, name, len) == 0 &&
        (p + len == end || p[len] == ' '))
      return col;
    if (*end != ',')
      break;
    p = end + 1;
  }
  return -1;
}

/* Compares the run with REF.csv sample by sample: the worst relative
 * difference of dyno.F (floor 1e-12 N), or INFINITY if the samples do not
 * line up. */
static double compare_csv(const char *path, const series *s, size_t *rows) {
  FILE *f = fopen(path, "r");
  if (!f)
    return INFINITY;
  char line[8192];
  double worst = INFINITY;
  *rows = 0;
  if (fgets(line, sizeof line, f)) {
    int ct = csv_column(line, "time"), cf = csv_column(line, "dyno.F");
    worst = ct < 0 || cf < 0 ? INFINITY : 0.0;
    while (isfinite(worst) && fgets(line, sizeof line, f)) {
      double t = NAN, F = NAN;
      char *p = line;
      for (int c = 0; *p; c++) {
        char *end;
        double x = strtod(p, &end);
        if (c == ct)
          t = x;
        if (c == cf)
          F = x;
        p = end + strcspn(end, ",");
        if (*p == ',')
          p++;
      }
      size_t i = (*rows)++;
      if (i >= s->n || !(fabs(t - s->t[i]) <= 1e-9 * fmax(1.0, fabs(t)))) {
        worst = INFINITY;
        break;
      }
      worst = fmax(worst, fabs(F - s->F[i]) / (fabs(F) + 1e-12));
    }
  }
  fclose(f);
  return *rows == s->n ? worst : INFINITY;
}

int main(int argc, char **argv) {
  if (argc != 3) {
    fprintf(stderr, "usage: consumer MODEL.yaml REF.csv\n");
    return 2;
  }
  char what[512];
  snprintf(what, sizeof what, "library %s (headers %s), ABI %d.%d",
           dm_version(), DAMPERLAB_VERSION, DM_ABI_MAJOR_OF(dm_abi_version()),
           DM_ABI_MINOR_OF(dm_abi_version()));
  check(strcmp(dm_version(), DAMPERLAB_VERSION) == 0 &&
            dm_abi_version() == DM_ABI_VERSION,
        what);

  dm_error err = {0};
  dm_sim *s = NULL;
  if (dm_sim_open(dm_builtin_register, argv[1], NULL, 0, &s, &err)) {
    fprintf(stderr, "consumer: %s\n", err.msg);
    return 1;
  }
  int clicks, out[2];
  int rc = dm_sim_param(s, "bleed.clicks", &clicks, &err);
  if (!rc)
    rc = dm_sim_output(s, "dyno.F", &out[0], &err);
  if (!rc)
    rc = dm_sim_output(s, "dyno.v", &out[1], &err);
  check(rc == DM_OK, rc ? err.msg : "handles of bleed.clicks, dyno.F, dyno.v");
  snprintf(what, sizeof what, "units: %s in %s, %s in %s",
           dm_sim_output_name(s, out[0]), dm_sim_output_unit(s, out[0]),
           dm_sim_param_name(s, clicks), dm_sim_param_unit(s, clicks));
  check(!rc && strcmp(dm_sim_output_unit(s, out[0]), "N") == 0, what);

  /* errors: into err, with the path named */
  int h;
  rc = dm_sim_param(s, "bleed.clickz", &h, &err);
  check(rc == DM_EINPUT && strstr(err.msg, "bleed.clickz"),
        "a misspelt parameter: DM_EINPUT, named");
  rc = dm_sim_set(s, clicks, -1, &err);
  check(rc == DM_EINPUT && strstr(err.msg, "'clicks' of 'bleed'"),
        "-1 clicks: DM_EINPUT, parameter and component named");

  series at10 = {0}, at20 = {0};
  dm_sim_stats st;
  rc = dm_sim_set(s, clicks, 10, &err);
  if (!rc)
    rc = dm_sim_run(s, out, 2, keep, &at10, &st, &err);
  snprintf(what, sizeof what,
           "10 clicks: %zu samples, %ld steps, peak "
           "rebound force %.6g N",
           at10.n, st.steps, peak_rebound(&at10));
  check(rc == DM_OK && at10.n > 100, rc ? err.msg : what);
  rc = dm_sim_set(s, clicks, 20, &err);
  if (!rc)
    rc = dm_sim_run(s, out, 2, keep, &at20, &st, &err);
  snprintf(what, sizeof what,
           "20 clicks: %zu samples, peak rebound force "
           "%.6g N",
           at20.n, peak_rebound(&at20));
  check(rc == DM_OK && at20.n == at10.n, rc ? err.msg : what);
  double p10 = peak_rebound(&at10), p20 = peak_rebound(&at20);
  snprintf(what, sizeof what,
           "the bleed opened from 10 to 20 clicks lowers the peak rebound "
           "force (%.6g -> %.6g N)",
           p10, p20);
  check(p20 < p10 && p20 > 0.5 * p10, what);

  size_t rows = 0;
  double worst = compare_csv(argv[2], &at10, &rows);
  snprintf(what, sizeof what,
           "dyno.F at 10 clicks equals damper run's %s at all %zu samples "
           "(worst relative difference %.3g)",
           argv[2], rows, worst);
  check(worst <= 1e-9, what);

  series_free(&at10);
  series_free(&at20);
  dm_sim_close(s);
  printf("%d passed, %d failed\n", passed, failed);
  return failed ? 1 : 0;
}

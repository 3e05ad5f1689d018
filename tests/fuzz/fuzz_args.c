/* Fuzz target: the command line's values (cli/cli_args.c) and the option
 * parser of fit and diagnose (cli_fit_opts). Byte 0 picks the entry point,
 * the rest is the text (for the option parser: one argument per line).
 * Aborts when a parse that succeeds gives a value that is not finite, an
 * empty or over-long --over value, a count out of its range, or more
 * values than the bound; and when a refusal has no message or is not a
 * usage error (or out of memory). */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "cli_args.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static void args_refused(int rc, const dm_error *err) {
  if ((rc != DM_EUSAGE && rc != DM_ENOMEM) || !err->msg[0])
    abort();
}

static void args_numbers(const char *text, int which) {
  static const char *const units[] = {"m/s", "m^3/s", "1", "Pa", "s"};
  static const double bare[] = {10.0, 0.01, 0.0, 0.0, 1e3};
  double *v = NULL;
  size_t n = 0;
  dm_error err = {0};
  int u = which % 5;
  int rc = cli_numbers_parse("--list", text, units[u], bare[u], "1,2 mm", &v,
                             &n, &err);
  if (rc) {
    args_refused(rc, &err);
    if (v || n)
      abort();
    return;
  }
  if (!v || n == 0 || n > CLI_MAX_LIST)
    abort();
  for (size_t i = 0; i < n; i++)
    if (!isfinite(v[i]))
      abort();
  free(v);
}

static void args_over(const char *text) {
  char *key = NULL, **vals = NULL;
  size_t n = 0;
  dm_error err = {0};
  int rc = cli_over_parse("--over", text, &key, &vals, &n, &err);
  if (rc) {
    args_refused(rc, &err);
    if (key || vals || n)
      abort();
    return;
  }
  if (!key || !*key || strlen(key) > CLI_MAX_PATH || !vals || n == 0 ||
      n > CLI_MAX_LIST)
    abort();
  for (size_t i = 0; i < n; i++)
    if (!vals[i][0] || strlen(vals[i]) > CLI_MAX_OVER_VALUE ||
        strchr(vals[i], ','))
      abort();
  free(key);
  free(vals);
}

static void args_count_path(const char *text) {
  long v = -7;
  dm_error err = {0};
  int rc = cli_count_parse("-j", text, 1, 1024, &v, &err);
  if (rc)
    args_refused(rc, &err);
  else if (v < 1 || v > 1024)
    abort();
  dm_error perr = {0};
  rc = cli_path_parse("--drive", text, &perr);
  if (rc)
    args_refused(rc, &perr);
  else if (!strchr(text, '.') || strlen(text) > CLI_MAX_PATH)
    abort();
}

/* The option parser as `damper fit` runs it: argv[0] "fit", then one
 * argument per line. It prints usage and messages (to a closed stderr
 * under libFuzzer's -close_fd_mask). */
static void args_fit_opts(char *text) {
  char *argv[66];
  int argc = 0;
  argv[argc++] = "fit";
  for (char *s = text; s && argc < 65;) {
    char *nl = strchr(s, '\n');
    if (nl)
      *nl = '\0';
    argv[argc++] = s;
    s = nl ? nl + 1 : NULL;
  }
  argv[argc] = NULL;
  cli_fit_args a;
  memset(&a, 0, sizeof a);
  int rc = cli_fit_opts(argc, argv, "usage: damper fit ...\n", &a);
  if (rc == 0 && (!a.model || a.n_data == 0 || a.threads < 1))
    abort();
  cli_fit_args_free(&a);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  if (size < 1)
    return 0;
  char *text = malloc(size);
  if (!text)
    return 0;
  memcpy(text, data + 1, size - 1);
  text[size - 1] = '\0';
  switch (data[0] % 4) {
  case 0:
    args_numbers(text, data[0] / 4);
    break;
  case 1:
    args_over(text);
    break;
  case 2:
    args_count_path(text);
    break;
  default:
    args_fit_opts(text);
    break;
  }
  free(text);
  return 0;
}

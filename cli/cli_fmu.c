/* damper fmu: the model as an FMI 2.0 Co-Simulation FMU (fmu/fmu_export.h,
 * docs/fmu.md). */
#include <limits.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"
#include "dm_version.h"
#include "fmu_export.h"

/* Where `cmake --install` puts the FMU binary, from the directory of the
 * installed damper. */
#ifndef DM_FMU_RUNTIME_REL
#define DM_FMU_RUNTIME_REL "../lib/damperlab/damperlab_fmu.so"
#endif
#define FMU_RUNTIME_NAME "damperlab_fmu.so"

static const char fmu_usage[] =
    "usage: damper fmu MODEL.yaml [-o OUT.fmu] [--input PATH ...]\n"
    "                  [--output PATH ...] [--parameter C.P ...]\n"
    "                  [--set C.P=VALUE ...] [-q]\n"
    "\n"
    "Writes the model as an FMI 2.0 Co-Simulation FMU for x86_64 Linux\n"
    "(docs/fmu.md): modelDescription.xml, the binary in binaries/linux64,\n"
    "the model and the csv files it reads in resources/.\n"
    "  -o OUT.fmu       the FMU (default: the model's name with .fmu, here;\n"
    "                   an existing file is replaced only when named here)\n"
    "  --input PATH     an input of the FMU (repeatable): an input declared\n"
    "                   under the model's `inputs:` (stroke) or a component's\n"
    "                   input parameter (dyno.x). Default: every declared\n"
    "                   input\n"
    "  --output PATH    an output (repeatable), any path `outputs:` takes\n"
    "                   (dyno.F, rebound.p). Default: the model's `outputs:`\n"
    "  --parameter C.P  a parameter the master may set (repeatable; tunable\n"
    "                   before, during and after initialization)\n"
    "  --set C.P=V      fixed in the FMU, as for run (e.g. 'gas.p0=12 bar')\n"
    "  -q               no summary\n"
    "Plugins cannot be packed (refused). Exit codes as for run: 1 usage,\n"
    "2 bad model or unknown path, 6 output refused or not written.\n";

/* The FMU binary: next to this damper (the build tree), else where it is
 * installed relative to it. */
static int fmu_find_runtime(char *out, size_t len) {
  char exe[PATH_MAX];
  ssize_t n = readlink("/proc/self/exe", exe, sizeof exe - 1);
  if (n <= 0)
    return -1;
  exe[n] = '\0';
  char *slash = strrchr(exe, '/');
  if (!slash)
    return -1;
  *slash = '\0';
  snprintf(out, len, "%s/%s", exe, FMU_RUNTIME_NAME);
  if (access(out, R_OK) == 0)
    return 0;
  snprintf(out, len, "%s/%s", exe, DM_FMU_RUNTIME_REL);
  return access(out, R_OK) == 0 ? 0 : -1;
}

static char *fmu_default_out(const char *model) {
  const char *base = strrchr(model, '/');
  base = base ? base + 1 : model;
  size_t l = strlen(base);
  const char *dot = strrchr(base, '.');
  if (dot && dot != base)
    l = (size_t)(dot - base);
  char *out = malloc(l + 5);
  if (out) {
    memcpy(out, base, l);
    strcpy(out + l, ".fmu");
  }
  return out;
}

static void fmu_list(const char *label, const char *const *v, size_t n) {
  printf("  %-12s", label);
  for (size_t i = 0; i < n; i++)
    printf("%s%s", i ? ", " : "", v[i]);
  printf("%s\n", n ? "" : "(none)");
}

int cli_fmu(int argc, char **argv) {
  const char **lists = calloc(4 * (size_t)argc + 4, sizeof *lists);
  if (!lists)
    return DM_ENOMEM;
  const char **in = lists, **out = lists + argc, **par = lists + 2 * argc,
             **sets = lists + 3 * argc;
  size_t n_in = 0, n_out = 0, n_par = 0, n_sets = 0;
  const char *model = NULL, *out_path = NULL;
  int quiet = 0;
  for (int i = 1; i < argc; i++) {
    const char *a = argv[i];
    int has = i + 1 < argc;
    if (cli_is_help(a)) {
      fputs(fmu_usage, stdout);
      free(lists);
      return 0;
    } else if (strcmp(a, "-o") == 0 && has) {
      out_path = argv[++i];
    } else if (strcmp(a, "--input") == 0 && has) {
      in[n_in++] = argv[++i];
    } else if (strcmp(a, "--output") == 0 && has) {
      out[n_out++] = argv[++i];
    } else if (strcmp(a, "--parameter") == 0 && has) {
      par[n_par++] = argv[++i];
    } else if (strcmp(a, "--set") == 0 && has) {
      sets[n_sets++] = argv[++i];
    } else if (strncmp(a, "--set=", 6) == 0) {
      sets[n_sets++] = a + 6;
    } else if (strcmp(a, "-q") == 0) {
      quiet = 1;
    } else if (a[0] == '-' || model) {
      fprintf(stderr, "damper fmu: unexpected argument '%s'\n\n%s", a,
              fmu_usage);
      free(lists);
      return DM_EUSAGE;
    } else {
      model = a;
    }
  }
  if (!model) {
    fputs(fmu_usage, stderr);
    free(lists);
    return DM_EUSAGE;
  }
  dm_error err = {0};
  char runtime[PATH_MAX + 64];
  char *def_out = NULL;
  int rc = DM_OK;
  if (fmu_find_runtime(runtime, sizeof runtime))
    rc = dm_error_set(&err, DM_EIO,
                      "the FMU binary %s is neither next to this damper nor "
                      "in %s relative to it (build the target "
                      "damperlab_fmu, or install with cmake --install)",
                      FMU_RUNTIME_NAME, DM_FMU_RUNTIME_REL);
  if (!rc && !out_path && !(out_path = def_out = fmu_default_out(model)))
    rc = dm_error_set(&err, DM_ENOMEM, "out of memory");
  char tool[64];
  snprintf(tool, sizeof tool, "damperlab %s", dm_version());
  fmu_export_opts o = {.model = model,
                       .out = out_path,
                       .out_named = def_out == NULL,
                       .sets = sets,
                       .n_sets = n_sets,
                       .inputs = n_in ? in : NULL,
                       .n_inputs = n_in,
                       .outputs = n_out ? out : NULL,
                       .n_outputs = n_out,
                       .params = par,
                       .n_params = n_par,
                       .runtime = runtime,
                       .tool = tool};
  fmu_export_info info;
  if (!rc)
    rc = fmu_export(&o, &info, &err);
  if (rc) {
    cli_fail(&err);
  } else if (!quiet) {
    printf("%s: FMI 2.0 Co-Simulation FMU, modelIdentifier %s, guid %s\n",
           out_path, info.id, info.guid);
    printf("  %zu input%s, %zu output%s, %zu parameter%s; %zu csv file%s in "
           "resources; %lld bytes\n",
           info.n_inputs, info.n_inputs == 1 ? "" : "s", info.n_outputs,
           info.n_outputs == 1 ? "" : "s", info.n_params,
           info.n_params == 1 ? "" : "s", info.n_csv,
           info.n_csv == 1 ? "" : "s", info.bytes);
    if (n_in)
      fmu_list("inputs:", in, n_in);
    if (n_out)
      fmu_list("outputs:", out, n_out);
    if (n_par)
      fmu_list("parameters:", par, n_par);
  }
  free(def_out);
  free(lists);
  return rc;
}

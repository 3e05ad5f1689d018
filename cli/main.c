#include <stdio.h>
#include <string.h>

#include "cli.h"

static const char main_usage[] =
    "usage: damper COMMAND [ARGS]\n"
    "\n"
    "Equation-based simulation of hydraulic shock absorbers.\n"
    "\n"
    "commands:\n"
    "  run MODEL.yaml [-o OUT.csv] [--set comp.param=VALUE ...] [-q]\n"
    "                       simulate a model and write its outputs as CSV\n"
    "  check MODEL.yaml     structural check and Jacobians against finite\n"
    "                       differences at the initial point\n"
    "  list [TYPE]          component types with ports, parameters, units\n"
    "  sweep MODEL.yaml [--velocities LIST] [--over COMP.PARAM=V1,...]\n"
    "                       the dyno program: force-velocity curve, loops\n"
    "  regress SUITE_DIR [--update] [--junit FILE]\n"
    "                       run a suite of models against reference CSVs\n"
    "  stack --discs LIST --clamp R --port-radius R [--preload H] [--dp P]\n"
    "                       shim stack calculator: deflections, opening\n"
    "                       pressure and stiffness from the geometry\n"
    "  fit MODEL.yaml --data A.csv [--data B.csv ...]\n"
    "                       fit the model's free parameters to measured data\n"
    "  diagnose MODEL.yaml --data A.csv [--data B.csv ...] [-o DIR]\n"
    "                       name the physical cause of the model's misfit,\n"
    "                       extend the model and measure the gain\n"
    "\n"
    "'damper COMMAND --help' tells more about each.\n"
    "\n"
    "exit codes: 0 ok, 1 usage, 2 bad input (YAML, CSV, units, values),\n"
    "  3 structural error, 4 solver failure (partial output written),\n"
    "  5 Jacobian check failed, 6 file I/O, 7 out of memory, 8 internal.\n";

int main(int argc, char **argv) {
  if (argc < 2) {
    fputs(main_usage, stderr);
    return 1;
  }
  const char *cmd = argv[1];
  if (cli_is_help(cmd)) {
    fputs(main_usage, stdout);
    return 0;
  }
  if (strcmp(cmd, "run") == 0)
    return cli_run(argc - 1, argv + 1);
  if (strcmp(cmd, "check") == 0)
    return cli_check(argc - 1, argv + 1);
  if (strcmp(cmd, "sweep") == 0)
    return cli_sweep(argc - 1, argv + 1);
  if (strcmp(cmd, "bench") == 0)
    return cli_bench(argc - 1, argv + 1);
  if (strcmp(cmd, "regress") == 0)
    return cli_regress(argc - 1, argv + 1);
  if (strcmp(cmd, "list") == 0)
    return cli_list(argc - 1, argv + 1);
  if (strcmp(cmd, "stack") == 0)
    return cli_stack(argc - 1, argv + 1);
  if (strcmp(cmd, "fit") == 0)
    return cli_fit(argc - 1, argv + 1);
  if (strcmp(cmd, "diagnose") == 0)
    return cli_diagnose(argc - 1, argv + 1);
  fprintf(stderr, "damper: unknown command '%s'\n\n%s", cmd, main_usage);
  return 1;
}

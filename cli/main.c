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
    "  5 Jacobian check failed, 6 file I/O, 7 out of memory, 8 internal,\n"
    "  130 / 143 stopped by SIGINT (Ctrl-C) / SIGTERM (what was computed is\n"
    "  written, marked partial).\n";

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
  static const struct {
    const char *name;
    int (*fn)(int, char **);
  } cmds[] = {{"run", cli_run},          {"check", cli_check},
              {"sweep", cli_sweep},      {"bench", cli_bench},
              {"regress", cli_regress},  {"list", cli_list},
              {"stack", cli_stack},      {"fit", cli_fit},
              {"diagnose", cli_diagnose}};
  for (size_t i = 0; i < sizeof cmds / sizeof *cmds; i++)
    if (strcmp(cmd, cmds[i].name) == 0) {
      cli_signals_install();
      return cli_exit_status(cmds[i].fn(argc - 1, argv + 1));
    }
  fprintf(stderr, "damper: unknown command '%s'\n\n%s", cmd, main_usage);
  return 1;
}

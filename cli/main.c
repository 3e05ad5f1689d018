#include <stdio.h>
#include <string.h>

#include <klu.h>
#include <sundials/sundials_config.h>

#include "cli.h"
#include "dm_component.h"
#include "dm_mpi.h"
#include "dm_version.h"

/* One table of commands: it dispatches and it writes the usage, so that a
 * command cannot be missing from `damper --help`. */
static const struct main_cmd {
  const char *name;
  int (*fn)(int, char **);
  const char *args, *what; /* for the usage */
  int dist;                /* shares its work among mpirun's processes */
} main_cmds[] = {
    {"run", cli_run,
     "MODEL.yaml [-o OUT.csv|OUT.mat] [--set comp.param=VALUE ...]\n"
     "      [--drive comp.param=FILE:COLUMN ...] [-q]",
     "simulate a model and write its outputs as CSV or a MATLAB file", 0},
    {"check", cli_check, "MODEL.yaml",
     "structural check and Jacobians against finite differences at the "
     "initial point",
     0},
    {"list", cli_list, "[TYPE]",
     "component types with ports, parameters, units", 0},
    {"sweep", cli_sweep,
     "MODEL.yaml [--velocities LIST] [--over C.P=V1,...] [--data FILE ...]",
     "the dyno program: force-velocity curve, loops, measured data beside "
     "them (runs shared among processes under mpirun)",
     1},
    {"bench", cli_bench,
     "MODEL.yaml [--qmax LIST] [--over C.P=V1,...] [--data FILE ...]",
     "the valve flow stand: dp-Q loops, hysteresis width H, opening "
     "pressure",
     0},
    {"frf", cli_frf,
     "MODEL.yaml [--amplitude A] [--frequencies F0..F1] [-o DIR]",
     "the frequency response by stepped sines: dynamic stiffness and loss "
     "angle",
     0},
    {"regress", cli_regress, "SUITE_DIR [--update] [--junit FILE]",
     "run a suite of models against reference CSVs", 0},
    {"stack", cli_stack, "--discs LIST --clamp R --port-radius R [--dp P]",
     "shim stack calculator: deflections, opening pressure and stiffness "
     "from the geometry",
     0},
    {"fit", cli_fit, "MODEL.yaml --data A.csv [--data B.csv ...]",
     "fit the model's free parameters to measured data (simulations "
     "shared among processes under mpirun)",
     1},
    {"diagnose", cli_diagnose, "MODEL.yaml --data A.csv [...] [-o DIR]",
     "name the physical cause of the model's misfit, extend the model and "
     "measure the gain",
     0},
    {"fmu", cli_fmu,
     "MODEL.yaml [-o OUT.fmu] [--input P] [--output P] [--parameter C.P]",
     "export the model as an FMI 2.0 Co-Simulation FMU (x86_64 Linux)", 0},
    {NULL, NULL, NULL, NULL, 0}};

static void main_usage(FILE *f) {
  fputs("usage: damper COMMAND [ARGS]\n"
        "\n"
        "Equation-based simulation of hydraulic shock absorbers.\n"
        "\n"
        "commands:\n",
        f);
  for (const struct main_cmd *c = main_cmds; c->name; c++)
    fprintf(f, "  %s %s\n      %s\n", c->name, c->args, c->what);
  fputs("\n"
        "'damper COMMAND --help' tells more about each; 'damper --version'\n"
        "the versions.\n"
        "\n"
        "exit codes: 0 ok, 1 usage, 2 bad input (YAML, CSV, units, values),\n"
        "  3 structural error, 4 solver failure (partial output written),\n"
        "  5 Jacobian check failed, 6 file I/O, 7 out of memory, 8 internal,\n"
        "  130 / 143 stopped by SIGINT (Ctrl-C) / SIGTERM (what was computed "
        "is\n"
        "  written, marked partial).\n",
        f);
}

int main(int argc, char **argv) {
  if (argc < 2) {
    main_usage(stderr);
    return 1;
  }
  const char *cmd = argv[1];
  if (cli_is_help(cmd)) {
    main_usage(stdout);
    return 0;
  }
  if (strcmp(cmd, "--version") == 0) {
    printf("damper %s (SUNDIALS %s, IDA with KLU %d.%d.%d of SuiteSparse "
           "%d.%d.%d; plugin ABI %d.%d)\n",
           dm_version(), SUNDIALS_VERSION, KLU_MAIN_VERSION, KLU_SUB_VERSION,
           KLU_SUBSUB_VERSION, SUITESPARSE_MAIN_VERSION,
           SUITESPARSE_SUB_VERSION, SUITESPARSE_SUBSUB_VERSION, DM_ABI_MAJOR,
           DM_ABI_MINOR);
    char mpi[128];
    printf("processes: %s (mpirun -n N damper sweep)\n",
           dm_mpi_available() ? dm_mpi_version(mpi, sizeof mpi)
                              : "built without MPI");
    return 0;
  }
  for (const struct main_cmd *c = main_cmds; c->name; c++)
    if (strcmp(cmd, c->name) == 0) {
      cli_signals_install();
      int rc = cli_mpi_begin(&argc, &argv, c->name, c->dist);
      if (!rc)
        rc = cli_mpi_end(c->fn(argc - 1, argv + 1));
      return cli_exit_status(rc);
    }
  fprintf(stderr, "damper: unknown command '%s'\n\n", cmd);
  main_usage(stderr);
  return 1;
}

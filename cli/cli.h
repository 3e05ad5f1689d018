/* The `damper` command line: one file per command. */
#ifndef DM_CLI_H
#define DM_CLI_H

#include <signal.h>
#include <stdio.h>

#include "cli_args.h" /* the values of the command line */
#include "cli_progress.h"
#include "dm_dist.h"
#include "dm_model.h"
#include "dm_netlist.h"
#include "dm_probe.h"
#include "dm_registry.h"
#include "dm_sim.h"

int cli_run(int argc, char **argv);
int cli_check(int argc, char **argv);
int cli_list(int argc, char **argv);
int cli_regress(int argc, char **argv);
int cli_sweep(int argc, char **argv);
int cli_bench(int argc, char **argv);
int cli_frf(int argc, char **argv);
int cli_stack(int argc, char **argv);
int cli_fit(int argc, char **argv);
int cli_diagnose(int argc, char **argv);
int cli_fmu(int argc, char **argv);
/* damper stack writing to the given streams (for tests). */
int cli_stack_to(int argc, char **argv, FILE *out, FILE *errf);

/* Registry with the built-in types. */
int cli_registry(dm_registry **reg, dm_error *err);
/* Registry, model (with --set overrides) and netlist in one go. */
int cli_load(const char *path, const char *const *sets, size_t n_sets,
             dm_registry **reg, dm_model **m, dm_netlist **net, dm_error *err);
void cli_unload(dm_registry *reg, dm_model *m, dm_netlist *net);
/* The output paths of a run, resolved: the model's `outputs`, or every
 * unknown when it lists none. Free with cli_free_probes even on error. */
int cli_probes(dm_netlist *net, char ***paths, dm_probe **probes, size_t *n,
               dm_error *err);
void cli_free_probes(char **paths, dm_probe *probes, size_t n);
/* The prepared simulation of a model with the built-in types (and --set
 * overrides), and the names and units of its outputs (the model's
 * `outputs`, or every unknown when it lists none; the strings are the
 * simulation's), checked against the size a run may write. Free the two
 * arrays with free() (also on error); close sim with dm_sim_close. */
int cli_sim_open(const char *path, const char *const *sets, size_t n_sets,
                 dm_sim **sim, dm_error *err);
int cli_sim_columns(const dm_sim *sim, const char ***names, const char ***units,
                    size_t *n, dm_error *err);
/* Prints "damper: <message>" to stderr and returns the code. */
int cli_fail(const dm_error *err);
int cli_is_help(const char *arg);
/* Writes s as XML text or attribute content (<, >, &, ", newline and tab
 * escaped; other control characters, which XML 1.0 cannot hold, as
 * spaces): the JUnit report, the SVG plots, the reports, the FMU's
 * modelDescription.xml. */
void cli_xml_escape(FILE *f, const char *s);
/* JSON: a string with quotes and escapes; a number, or null when it is
 * not finite (JSON has no NaN). */
void cli_json_str(FILE *f, const char *s);
void cli_json_num(FILE *f, double v);

/* Command-line options shared by fit and diagnose. */
typedef struct cli_fit_args {
  const char *model, *dir;
  const char **data, **sets;
  size_t n_data, n_sets;
  int threads, max_iter, holdout, quiet;
  /* --group NAME before --data files: the files' group (a file before
   * any --group is in the first); --per-group P: fitted per group */
  const char **group_names, **per;
  size_t *group_of;
  size_t n_groups, n_per;
  int starts;  /* -1: the command's default */
  int predict; /* --max-iter 0 */
} cli_fit_args;
/* Creates dir and its missing parents (mkdir -p). A component that exists
 * and is not a directory is refused by name:
 *   a/b/c: cannot create the directory: a/b is not a directory */
int cli_mkdirs(const char *dir, dm_error *err);

/* Returns 0, a DM_E* code (message printed), or -1 after --help. */
int cli_fit_opts(int argc, char **argv, const char *usage, cli_fit_args *a);
void cli_fit_args_free(cli_fit_args *a);
struct dm_groups;
void cli_fit_groups(const cli_fit_args *a, struct dm_groups *g);
/* -o DIR of fit: not empty, not "-"; created as cli_mkdirs does. */
int cli_mkdir(const char *dir, dm_error *err);
struct dm_fit_result;
void cli_fit_print(FILE *o, const struct dm_fit_result *r);
/* A result that is not finite is no result: DM_ESOLVER naming the first
 * value that is not (a parameter's value or standard error, an RMS error,
 * the noise estimate), and fit prints and writes nothing. Data within
 * dm_data's bound make this a numerical failure. */
int cli_fit_check_finite(const struct dm_fit_result *r, double noise,
                         dm_error *err);
void cli_fit_json(FILE *f, const struct dm_fit_result *r, const char *ind);
/* "damper CMD: MESSAGE" on stderr for a bad command-line value (parsed by
 * cli_args.h); returns the error's code. */
int cli_usage_error(const char *cmd, const dm_error *err);
/* The progress line of runs on a library pool (dm_sweep, dm_bench,
 * dm_dist): n runs, of all (0: n; more under mpirun: rank 0's share of
 * all); cli_runs_done is its done callback (ctx: the cli_runs). */
typedef struct cli_runs {
  size_t n, all;
  cli_progress pr;
} cli_runs;
void cli_runs_begin(cli_runs *b);
void cli_runs_done(void *ctx, size_t n_done);
void cli_runs_end(cli_runs *b);

/* The processes of the command under mpirun (cli_mpi.c): this one's rank
 * and their number (rank 0 of 1 without mpirun). */
extern dm_dist cli_dist;
/* Before a command: under a launcher (mpirun) with more than one process,
 * starts MPI for a command that shares its work (dist), or refuses one
 * that does not (only the first process says why); the processes but
 * rank 0 write nothing on stdout, and their stderr is kept back (shown
 * if they fail otherwise than rank 0). Returns 0 or an exit code. */
int cli_mpi_begin(int *argc, char ***argv, const char *cmd, int dist);
/* After it, with its exit code: the processes that never reached the
 * command's agreement (dm_dist_agree) agree now, then MPI ends. Returns
 * the exit code. */
int cli_mpi_end(int rc);

/* SIGINT/SIGTERM (cli_signal.c): cli_stop is the signal received, 0 if
 * none; installed by main for every command. */
extern volatile sig_atomic_t cli_stop;
void cli_signals_install(void);
/* rc, or 128 + the signal once one was received. */
int cli_exit_status(int rc);
const char *cli_signal_name(int sig);

#endif

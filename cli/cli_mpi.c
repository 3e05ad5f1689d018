/* The damper program under mpirun (cli.h): MPI is started only when a
 * launcher started several processes (a plain `damper` never loads it into
 * its work); every process parses the same command line and reads the same
 * model, so a mistake is the same everywhere: rank 0 alone reports it, the
 * others' stderr is kept in a temporary file and shown only if they fail
 * otherwise (a model file missing on one host). */
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"
#include "dm_mpi.h"

static FILE *mpi_held;      /* the kept stderr of a rank but 0 */
static int mpi_stderr = -1; /* the real stderr, while it is kept */
static int mpi_started;     /* MPI was started */

/* Rank r > 0: stdout to /dev/null, stderr to a temporary file. */
static void mpi_quiet(void) {
  fflush(stdout);
  fflush(stderr);
  FILE *null = fopen("/dev/null", "w");
  if (null) {
    dup2(fileno(null), STDOUT_FILENO);
    fclose(null);
  }
  mpi_held = tmpfile();
  if (mpi_held) {
    mpi_stderr = dup(STDERR_FILENO);
    if (mpi_stderr < 0 || dup2(fileno(mpi_held), STDERR_FILENO) < 0) {
      fclose(mpi_held);
      mpi_held = NULL;
    }
  }
}

/* The kept stderr, each line marked with the rank, to the real one. */
static void mpi_show(void) {
  fflush(stderr);
  dup2(mpi_stderr, STDERR_FILENO);
  rewind(mpi_held);
  char line[4096];
  int start = 1;
  while (fgets(line, sizeof line, mpi_held)) {
    if (start)
      fprintf(stderr, "[process %d of %d] ", cli_dist.rank, cli_dist.size);
    fputs(line, stderr);
    start = strchr(line, '\n') != NULL;
  }
}

int cli_mpi_begin(int *argc, char ***argv, const char *cmd, int dist) {
  int n = dm_dist_launched_size();
  if (n <= 1)
    return 0;
  int first = dm_dist_launched_rank() == 0;
  if (!dist) {
    if (first)
      fprintf(stderr,
              "damper %s: started by mpirun as one of %d processes, each "
              "would do the same work: run it without mpirun (damper sweep "
              "and damper fit share their simulations among processes)\n",
              cmd, n);
    return DM_EUSAGE;
  }
  dm_error err = {0};
  if (dm_mpi_open(argc, argv, &cli_dist, &err)) {
    if (first)
      fprintf(stderr, "damper %s: %s\n", cmd, err.msg);
    dm_mpi_close();
    return err.code ? err.code : DM_EINTERNAL;
  }
  mpi_started = 1;
  if (cli_dist.rank != 0)
    mpi_quiet();
  return 0;
}

int cli_mpi_end(int rc) {
  if (!mpi_started)
    return rc;
  int *rcs = calloc((size_t)cli_dist.size, sizeof *rcs);
  int mine = rc;
  if (!cli_dist.agreed) {
    dm_error err = {0};
    dm_dist_agree(&cli_dist, rc, rcs, &err);
    /* the same failure as rank 0's is rank 0's to report */
    if (rcs && rcs[0] == mine)
      mine = 0;
  } else if (!cli_dist.agreed_mine && cli_dist.agreed_first) {
    mine = 0; /* stopped because another failed: that one says why */
  }
  if (mpi_held && rc && mine)
    mpi_show();
  free(rcs);
  dm_mpi_close();
  return rc;
}

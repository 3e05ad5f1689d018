/* dm_mpi.h in a build without MPI: a launch by mpirun is refused. */
#include "dm_mpi.h"

#include <stdio.h>

int dm_mpi_available(void) { return 0; }

const char *dm_mpi_version(char *buf, size_t n) {
  snprintf(buf, n, "none");
  return buf;
}

int dm_mpi_open(int *argc, char ***argv, dm_dist *d, dm_error *err) {
  (void)argc;
  (void)argv;
  dm_dist_single(d);
  return dm_error_set(err, DM_EUSAGE,
                      "started by a launcher (mpirun) as one of %d processes, "
                      "but this damper was built without MPI: install Open "
                      "MPI (Debian: libopenmpi-dev openmpi-bin) and build "
                      "again, or run one process with -j N threads",
                      dm_dist_launched_size());
}

void dm_mpi_close(void) {}

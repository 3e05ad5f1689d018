/* MPI as the transport of dm_dist (dm_dist.h), for a program started by
 * mpirun. A separate small library (damperlab_mpi, linked by the damper
 * program only): libdamperlab.so, the Python module and the FMU never load
 * MPI. Built without MPI (no libopenmpi-dev when configured),
 * dm_mpi_open refuses with a message saying so. Never prints. */
#ifndef DM_MPI_H
#define DM_MPI_H

#include "dm_dist.h"

/* 1 if this build has MPI. */
int dm_mpi_available(void);
/* The MPI library's name and version ("Open MPI v4.1.4"), or "none"; into
 * buf of size n (callable before dm_mpi_open). */
const char *dm_mpi_version(char *buf, size_t n);
/* Starts MPI (MPI_Init_thread, funneled: only the calling thread talks to
 * the other ranks) and fills d with this process' rank and the job's size
 * in MPI_COMM_WORLD. */
int dm_mpi_open(int *argc, char ***argv, dm_dist *d, dm_error *err);
/* Ends MPI (after every rank's last message). */
void dm_mpi_close(void);

#endif

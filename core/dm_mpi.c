/* dm_mpi.h on MPI: messages of bytes between ranks of MPI_COMM_WORLD, a
 * message as its length (uint64) and then chunks of at most DM_MPI_CHUNK
 * bytes (an MPI count is an int). */
#include "dm_mpi.h"

#include <mpi.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define DM_MPI_CHUNK (1 << 30)
#define DM_MPI_TAG 7311

int dm_mpi_available(void) { return 1; }

const char *dm_mpi_version(char *buf, size_t n) {
  char v[MPI_MAX_LIBRARY_VERSION_STRING];
  int len = 0;
  if (MPI_Get_library_version(v, &len) != MPI_SUCCESS)
    len = 0;
  v[len] = '\0';
  /* its first part: "Open MPI v4.1.4, package: ..." */
  v[strcspn(v, ",\n")] = '\0';
  snprintf(buf, n, "%s", v);
  return buf;
}

static int mpi_fail(dm_error *err, int code, const char *what, int peer) {
  char msg[MPI_MAX_ERROR_STRING];
  int len = 0;
  if (MPI_Error_string(code, msg, &len) != MPI_SUCCESS)
    len = 0;
  msg[len] = '\0';
  return dm_error_set(err, DM_EIO, "MPI: %s rank %d: %s", what, peer, msg);
}

static int mpi_send(void *ctx, int to, const void *buf, size_t n,
                    dm_error *err) {
  (void)ctx;
  uint64_t len = n;
  int rc = MPI_Send(&len, 1, MPI_UINT64_T, to, DM_MPI_TAG, MPI_COMM_WORLD);
  for (size_t at = 0; rc == MPI_SUCCESS && at < n; at += DM_MPI_CHUNK) {
    size_t c = n - at < DM_MPI_CHUNK ? n - at : DM_MPI_CHUNK;
    rc = MPI_Send((const unsigned char *)buf + at, (int)c, MPI_BYTE, to,
                  DM_MPI_TAG, MPI_COMM_WORLD);
  }
  return rc == MPI_SUCCESS ? 0 : mpi_fail(err, rc, "sending to", to);
}

static int mpi_recv(void *ctx, int from, unsigned char **buf, size_t *n,
                    dm_error *err) {
  (void)ctx;
  uint64_t len = 0;
  *buf = NULL;
  *n = 0;
  int rc = MPI_Recv(&len, 1, MPI_UINT64_T, from, DM_MPI_TAG, MPI_COMM_WORLD,
                    MPI_STATUS_IGNORE);
  if (rc != MPI_SUCCESS)
    return mpi_fail(err, rc, "receiving from", from);
  if (len > SIZE_MAX - 1)
    return dm_error_set(err, DM_ENOMEM, "MPI: rank %d sends %llu bytes", from,
                        (unsigned long long)len);
  unsigned char *p = malloc((size_t)len + 1);
  if (!p)
    return dm_error_set(err, DM_ENOMEM,
                        "out of memory for %llu bytes from rank %d",
                        (unsigned long long)len, from);
  for (size_t at = 0; rc == MPI_SUCCESS && at < len; at += DM_MPI_CHUNK) {
    size_t c = len - at < DM_MPI_CHUNK ? len - at : DM_MPI_CHUNK;
    rc = MPI_Recv(p + at, (int)c, MPI_BYTE, from, DM_MPI_TAG, MPI_COMM_WORLD,
                  MPI_STATUS_IGNORE);
  }
  if (rc != MPI_SUCCESS) {
    free(p);
    return mpi_fail(err, rc, "receiving from", from);
  }
  *buf = p;
  *n = (size_t)len;
  return 0;
}

int dm_mpi_open(int *argc, char ***argv, dm_dist *d, dm_error *err) {
  int provided = 0, rank = 0, size = 1;
  dm_dist_single(d);
  int rc = MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided);
  if (rc != MPI_SUCCESS)
    return mpi_fail(err, rc, "starting as", dm_dist_launched_rank());
  /* errors as return codes: a message, not MPI's abort */
  MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_RETURN);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  *d =
      (dm_dist){.rank = rank, .size = size, .send = mpi_send, .recv = mpi_recv};
  if (provided < MPI_THREAD_FUNNELED)
    return dm_error_set(err, DM_EINTERNAL,
                        "MPI: the library gives no thread support (level %d); "
                        "damper's threads need MPI_THREAD_FUNNELED",
                        provided);
  return 0;
}

void dm_mpi_close(void) {
  int inited = 0, finalized = 0;
  MPI_Initialized(&inited);
  MPI_Finalized(&finalized);
  if (inited && !finalized)
    MPI_Finalize();
}

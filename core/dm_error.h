/* Error reporting: every fallible function returns an int code and fills a
 * caller-owned dm_error. The library never prints and never exits. */
#ifndef DM_ERROR_H
#define DM_ERROR_H

#include <stddef.h>

#include "dm_export.h"

/* Codes double as the CLI's exit codes (see docs/cli.md). */
enum dm_code {
  DM_OK = 0,
  DM_EUSAGE = 1,    /* bad command line */
  DM_EINPUT = 2,    /* YAML, CSV, units, parameter values */
  DM_ESTRUCT = 3,   /* structural check of the netlist */
  DM_ESOLVER = 4,   /* integration failed (partial output written) */
  DM_ECHECK = 5,    /* Jacobian check failed */
  DM_EIO = 6,       /* file could not be read or written */
  DM_ENOMEM = 7,    /* allocation failed */
  DM_EINTERNAL = 8, /* a bug: please report */
  DM_EINTR = 9      /* stopped by a signal (dm_solver_set_interrupt); the
                       CLI exits with 128 + the signal's number instead */
};

typedef struct dm_error {
  int code;
  char msg[2048];
} dm_error;

/* Sets code and message (printf format); returns code so that callers can
 * write `return dm_error_set(err, DM_EINPUT, ...)`. A NULL err is allowed. */
DM_API int dm_error_set(dm_error *err, int code, const char *fmt, ...)
    DM_PRINTF(3, 4);

/* Prefixes the current message with more context ("in model.yaml: ..."). */
DM_API int dm_error_prefix(dm_error *err, const char *fmt, ...) DM_PRINTF(2, 3);

DM_API void dm_error_clear(dm_error *err);

#endif

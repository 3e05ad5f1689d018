/* Text output written atomically: to a unique temporary file next to the
 * target, renamed over it on commit, so that an interrupted run never
 * leaves a truncated report that looks complete. */
#ifndef DM_FILE_H
#define DM_FILE_H

#include <stdio.h>

#include "dm_error.h"

typedef struct dm_file dm_file;

/* Opens the temporary file; *f is the stream to write to. */
int dm_file_open(dm_file **out, FILE **f, const char *path, dm_error *err);
/* Flushes, closes and renames; frees h even on error (the temporary file
 * is then removed). */
int dm_file_commit(dm_file *h, dm_error *err);
/* Closes and removes the temporary file; NULL is fine. */
void dm_file_abort(dm_file *h);

#endif

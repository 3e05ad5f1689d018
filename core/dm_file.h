/* Files in and out.
 *
 * Inputs (models, `extends:` bases, CSV files, plugins) are opened only
 * when they are regular files: opened with O_NONBLOCK and checked with
 * fstat before anything reads them, so a FIFO or a device fails at once
 * instead of blocking or flooding. Each input opened is remembered (device
 * and inode) so that an output can be refused when it would replace one.
 *
 * Text output is written atomically: to an unnamed temporary file in the
 * target's directory (O_TMPFILE; where the file system lacks it, a unique
 * `NAME.tmp.PID.XXXXXX`), flushed to disk (fsync), and on commit linked as
 * the target when there is none, else named `NAME.tmp.PID.XXXXXX` and
 * renamed over it. An interrupted or killed run never leaves a truncated
 * file that looks complete; a SIGKILL leaves a temporary file only in the
 * instant between link and rename (or with the fallback), which the next
 * writer of NAME removes once its process is gone. New files get 0666
 * minus the umask; a replaced file keeps its permissions. */
#ifndef DM_FILE_H
#define DM_FILE_H

#include <stdio.h>

#include "dm_error.h"

typedef struct dm_file dm_file;

/* Opens a regular file for reading (binary), refusing anything else with
 * DM_EIO "PATH: not a regular file" before reading a byte; *size is its
 * size (NULL: not wanted). Remembered as an input (dm_file_is_input). */
int dm_file_open_input(const char *path, FILE **f, long long *size,
                       dm_error *err);
/* The same check without reading (a plugin, which dlopen opens itself). */
int dm_file_check_input(const char *path, dm_error *err);
/* 1 if path is (same device and inode) a file this process read as an
 * input so far (the last 4096 distinct ones), else 0 (also when it does
 * not exist). */
int dm_file_is_input(const char *path);

/* An output path checked before any work: not empty, not a directory (nor
 * ending in '/'), in a directory that exists; if it exists, a regular file
 * (a symbolic link is followed: its target must be one) that is not an
 * input read so far. DM_EIO with a message naming the path otherwise. */
int dm_file_check_output(const char *path, dm_error *err);

/* Opens the temporary file for path (checked as dm_file_check_output); *f
 * is the stream to write to. A symbolic link is written through: its
 * target is replaced, the link stays. */
int dm_file_open(dm_file **out, FILE **f, const char *path, dm_error *err);
/* Writes to an existing stream (standard output) instead: commit flushes
 * it, abort leaves it; neither closes it. name is for messages. */
int dm_file_open_stream(dm_file **out, FILE *f, const char *name,
                        dm_error *err);
/* Flushes, syncs, closes and renames; frees h even on error (the temporary
 * file is then removed). */
int dm_file_commit(dm_file *h, dm_error *err);
/* Closes and removes the temporary file; NULL is fine. */
void dm_file_abort(dm_file *h);
/* The path written to (for messages). */
const char *dm_file_path(const dm_file *h);

/* The path that names `target` (a path as the user gave it, relative to
 * the working directory) from inside a file written at `from` (how
 * `extends:` and CSV paths are resolved: relative to the file holding
 * them). An absolute target stays as it is; otherwise both directories are
 * resolved (realpath) and the result climbs with "..". DM_EIO when a
 * directory cannot be resolved, DM_EINPUT when out is too small. */
int dm_file_relative(const char *target, const char *from, char *out,
                     size_t len, dm_error *err);

/* Syncs a directory (after renames into it); errors are ignored. */
void dm_file_sync_dir(const char *dir);

#endif

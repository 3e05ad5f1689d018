/* A command's result directory, replaced as a set (cli_resdir.c). */
#ifndef DM_CLI_RESDIR_H
#define DM_CLI_RESDIR_H

#include <stddef.h>

#include "dm_error.h"

typedef struct cli_resdir {
  char dir[4096];
  char stage[4200]; /* the staging directory, "" if none */
  const char *cmd;
  /* the command's files in dir, NULL-terminated patterns ("loop_*.csv",
   * "candidates/NAME.yaml" as "candidates/" "*.yaml"): replaced as a whole */
  const char *const *set;
  /* inputs named on the command line (data files), refused as outputs */
  const char *const *extra;
  size_t n_extra;
  int marked; /* DIR/INCOMPLETE written */
} cli_resdir;

/* rd->extra and n_extra are the caller's (zero them if none); the rest is
 * set here. Creates dir if needed, removes staging directories of killed
 * processes, checks the files of the set already there (regular files, no input
 * read so far), and with `stage` makes the staging directory. */
int cli_resdir_begin(cli_resdir *rd, const char *dir, const char *cmd,
                     const char *const *set, int stage, dm_error *err);
/* Where to write the new files: the staging directory, or dir itself. */
const char *cli_resdir_where(const cli_resdir *rd);
/* The check of begin again (after the inputs were read). */
int cli_resdir_check(const cli_resdir *rd, dm_error *err);
/* Writes DIR/INCOMPLETE and removes the old set's files: from here until
 * cli_resdir_commit the directory says it is incomplete. */
int cli_resdir_mark(cli_resdir *rd, dm_error *err);
/* Marks (if not yet), moves the staged files in, removes the mark. */
int cli_resdir_commit(cli_resdir *rd, dm_error *err);
/* Removes the staging directory; the old set stays (unless marked). */
void cli_resdir_abort(cli_resdir *rd);

#endif

/* Result directories (sweep, diagnose): a directory holds either the
 * previous complete set of a command's files, or the new one, or says that
 * it is incomplete.
 *
 * The new files are computed away from the old set: in memory (sweep) or in
 * a staging directory DIR/.damper-stage-PID-XXXXXX (diagnose, whose
 * candidate models must exist as files while it runs). Only once
 * everything is computed, DIR/INCOMPLETE is written, the old set's files
 * are removed, the new ones renamed (or written) into DIR, and INCOMPLETE
 * removed: a kill in that short window leaves the directory marked. An
 * interrupted or failed command removes its staging directory and leaves
 * the old set as it was; a staging directory left by a killed process
 * (SIGKILL) is removed by the next command that writes into DIR. */
#include <dirent.h>
#include <errno.h>
#include <fnmatch.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cli.h"
#include "cli_resdir.h"
#include "dm_file.h"

#define RESDIR_STAGE ".damper-stage-"

/* Removes what a staging directory holds: files, and directories of files
 * (candidates/), without following links. */
static void resdir_rmtree(const char *path, int depth) {
  DIR *d = opendir(path);
  if (d) {
    struct dirent *e;
    while ((e = readdir(d))) {
      if (strcmp(e->d_name, ".") == 0 || strcmp(e->d_name, "..") == 0)
        continue;
      char p[8192];
      snprintf(p, sizeof p, "%s/%s", path, e->d_name);
      struct stat st;
      if (lstat(p, &st) != 0)
        continue;
      if (S_ISDIR(st.st_mode) && depth > 0)
        resdir_rmtree(p, depth - 1);
      else
        unlink(p);
    }
    closedir(d);
  }
  rmdir(path);
}

/* Staging directories of processes that no longer exist (killed). */
static void resdir_clean_stale(const char *dir) {
  DIR *d = opendir(dir);
  if (!d)
    return;
  struct dirent *e;
  size_t pl = strlen(RESDIR_STAGE);
  while ((e = readdir(d))) {
    if (strncmp(e->d_name, RESDIR_STAGE, pl) != 0)
      continue;
    char *end;
    long pid = strtol(e->d_name + pl, &end, 10);
    if (*end != '-' || pid <= 0 || pid == (long)getpid())
      continue;
    if (kill((pid_t)pid, 0) == 0 || errno != ESRCH)
      continue; /* alive, or not ours to tell */
    char p[8192];
    snprintf(p, sizeof p, "%s/%s", dir, e->d_name);
    resdir_rmtree(p, 2);
  }
  closedir(d);
}

/* Calls fn(path) for every existing entry of dir matching one of the
 * set's patterns ("loop_*.csv", or one level down: "candidates/" "*.yaml").
 * Stops at the first non-zero return. */
static int resdir_each(const cli_resdir *rd, const char *dir,
                       int (*fn)(const cli_resdir *, const char *, dm_error *),
                       dm_error *err) {
  for (size_t k = 0; rd->set[k]; k++) {
    const char *pat = rd->set[k], *slash = strchr(pat, '/');
    char sub[4096];
    if (slash)
      snprintf(sub, sizeof sub, "%s/%.*s", dir, (int)(slash - pat), pat);
    else
      snprintf(sub, sizeof sub, "%s", dir);
    const char *leaf = slash ? slash + 1 : pat;
    DIR *d = opendir(sub);
    if (!d)
      continue;
    struct dirent *e;
    int rc = 0;
    while (!rc && (e = readdir(d)))
      if (fnmatch(leaf, e->d_name, FNM_PERIOD) == 0) {
        char p[8192];
        snprintf(p, sizeof p, "%s/%s", sub, e->d_name);
        rc = fn(rd, p, err);
      }
    closedir(d);
    if (rc)
      return rc;
  }
  return 0;
}

static int resdir_check_one(const cli_resdir *rd, const char *path,
                            dm_error *err) {
  struct stat st;
  if (stat(path, &st) != 0)
    return 0;
  if (!S_ISREG(st.st_mode))
    return dm_error_set(err, DM_EIO,
                        "%s: not a regular file; refusing to replace it", path);
  if (dm_file_is_input(path))
    return dm_error_set(err, DM_EIO,
                        "%s: is one of the inputs; refusing to overwrite it "
                        "(choose another -o directory)",
                        path);
  for (size_t i = 0; i < rd->n_extra; i++) {
    struct stat xs;
    if (stat(rd->extra[i], &xs) == 0 && xs.st_dev == st.st_dev &&
        xs.st_ino == st.st_ino)
      return dm_error_set(err, DM_EIO,
                          "%s: is one of the inputs (%s); refusing to "
                          "overwrite it (choose another -o directory)",
                          path, rd->extra[i]);
  }
  return 0;
}

int cli_resdir_check(const cli_resdir *rd, dm_error *err) {
  return resdir_each(rd, rd->dir, resdir_check_one, err);
}

int cli_resdir_begin(cli_resdir *rd, const char *dir, const char *cmd,
                     const char *const *set, int stage, dm_error *err) {
  const char *const *extra = rd->extra; /* set by the caller, kept */
  size_t n_extra = rd->n_extra;
  memset(rd, 0, sizeof *rd);
  rd->extra = extra;
  rd->n_extra = n_extra;
  rd->cmd = cmd;
  rd->set = set;
  if (!dir || !dir[0])
    return dm_error_set(err, DM_EUSAGE, "-o: the directory name is empty");
  if (strcmp(dir, "-") == 0)
    return dm_error_set(err, DM_EUSAGE,
                        "-o -: damper %s writes a directory of files, which "
                        "standard output cannot hold",
                        cmd);
  if (strlen(dir) > sizeof rd->dir - 64)
    return dm_error_set(err, DM_EIO, "%s: path too long", dir);
  snprintf(rd->dir, sizeof rd->dir, "%s", dir);
  int rc = cli_mkdirs(dir, err);
  if (rc)
    return rc;
  if (access(dir, W_OK | X_OK) != 0)
    return dm_error_set(err, DM_EIO, "%s: cannot write into it: %s", dir,
                        strerror(errno));
  resdir_clean_stale(dir);
  rc = cli_resdir_check(rd, err);
  if (rc)
    return rc;
  if (stage) {
    snprintf(rd->stage, sizeof rd->stage, "%s/" RESDIR_STAGE "%ld-XXXXXX", dir,
             (long)getpid());
    if (!mkdtemp(rd->stage)) {
      int e = errno;
      rd->stage[0] = '\0';
      return dm_error_set(err, DM_EIO, "%s: cannot create a directory: %s", dir,
                          strerror(e));
    }
  }
  return DM_OK;
}

const char *cli_resdir_where(const cli_resdir *rd) {
  return rd->stage[0] ? rd->stage : rd->dir;
}

static int resdir_remove_one(const cli_resdir *rd, const char *path,
                             dm_error *err) {
  (void)rd;
  (void)err;
  struct stat st;
  if (lstat(path, &st) == 0 && !S_ISDIR(st.st_mode))
    unlink(path);
  return 0;
}

int cli_resdir_mark(cli_resdir *rd, dm_error *err) {
  if (rd->marked)
    return DM_OK;
  char p[4200];
  snprintf(p, sizeof p, "%s/INCOMPLETE", rd->dir);
  dm_file *h;
  FILE *f;
  int rc = dm_file_open(&h, &f, p, err);
  if (rc)
    return rc;
  fprintf(f,
          "damper %s was replacing the results in this directory when it "
          "stopped:\nthe files here may mix an earlier run's and a later "
          "one's. Run it again.\n",
          rd->cmd);
  if ((rc = dm_file_commit(h, err)))
    return rc;
  rd->marked = 1;
  resdir_each(rd, rd->dir, resdir_remove_one, err);
  return DM_OK;
}

/* Moves what the staging directory holds into DIR (a directory of files,
 * candidates/, as a whole when DIR has none left, else file by file). */
static int resdir_move(const char *from, const char *to, int depth,
                       dm_error *err) {
  DIR *d = opendir(from);
  if (!d)
    return dm_error_set(err, DM_EIO, "%s: cannot read: %s", from,
                        strerror(errno));
  struct dirent *e;
  int rc = DM_OK;
  while (!rc && (e = readdir(d))) {
    if (strcmp(e->d_name, ".") == 0 || strcmp(e->d_name, "..") == 0)
      continue;
    char a[8192], b[8192];
    snprintf(a, sizeof a, "%s/%s", from, e->d_name);
    snprintf(b, sizeof b, "%s/%s", to, e->d_name);
    struct stat st;
    if (lstat(a, &st) != 0)
      continue;
    if (S_ISDIR(st.st_mode) && depth > 0) {
      rmdir(b); /* empty once the old set's files are gone */
      if (rename(a, b) != 0) {
        if (mkdir(b, 0777) != 0 && errno != EEXIST)
          rc = dm_error_set(err, DM_EIO, "%s: cannot create: %s", b,
                            strerror(errno));
        else
          rc = resdir_move(a, b, depth - 1, err);
      }
    } else if (rename(a, b) != 0) {
      rc =
          dm_error_set(err, DM_EIO, "%s: cannot write: %s", b, strerror(errno));
    }
  }
  closedir(d);
  if (!rc)
    dm_file_sync_dir(to);
  return rc;
}

int cli_resdir_commit(cli_resdir *rd, dm_error *err) {
  int rc = cli_resdir_check(rd, err);
  if (!rc)
    rc = cli_resdir_mark(rd, err);
  if (!rc && rd->stage[0])
    rc = resdir_move(rd->stage, rd->dir, 1, err);
  if (rc) {
    cli_resdir_abort(rd);
    return rc;
  }
  if (rd->stage[0]) {
    resdir_rmtree(rd->stage, 2);
    rd->stage[0] = '\0';
  }
  char p[4200];
  snprintf(p, sizeof p, "%s/INCOMPLETE", rd->dir);
  unlink(p);
  dm_file_sync_dir(rd->dir);
  rd->marked = 0;
  return DM_OK;
}

void cli_resdir_abort(cli_resdir *rd) {
  if (rd->stage[0])
    resdir_rmtree(rd->stage, 2);
  rd->stage[0] = '\0';
}

#define _GNU_SOURCE /* O_TMPFILE, linkat */
#include "dm_file.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <pthread.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

struct dm_file {
  FILE *f;
  int fd;     /* -1 for a stream */
  char *path; /* the file renamed into place (a link's target) */
  char *tmp;  /* its temporary name; NULL while unnamed (O_TMPFILE) */
  char *name; /* as given, for messages */
  int stream; /* dm_file_open_stream: flush only */
};

/* The inputs read so far (device, inode), for dm_file_is_input: the last
 * FILE_MAX_INPUTS distinct ones (a ring, so that a process reading
 * millions of files, such as a fuzzer, neither grows nor slows down). */
enum { FILE_MAX_INPUTS = 4096 };
typedef struct file_id {
  dev_t dev;
  ino_t ino;
} file_id;
static pthread_mutex_t file_lock = PTHREAD_MUTEX_INITIALIZER;
static file_id file_inputs[FILE_MAX_INPUTS];
static size_t file_n_inputs, file_next_input;

static int file_seen(dev_t dev, ino_t ino) {
  for (size_t i = 0; i < file_n_inputs; i++)
    if (file_inputs[i].dev == dev && file_inputs[i].ino == ino)
      return 1;
  return 0;
}

static void file_note_input(const struct stat *st) {
  pthread_mutex_lock(&file_lock);
  if (!file_seen(st->st_dev, st->st_ino)) {
    file_inputs[file_next_input] = (file_id){st->st_dev, st->st_ino};
    file_next_input = (file_next_input + 1) % FILE_MAX_INPUTS;
    if (file_n_inputs < FILE_MAX_INPUTS)
      file_n_inputs++;
  }
  pthread_mutex_unlock(&file_lock);
}

int dm_file_is_input(const char *path) {
  struct stat st;
  if (!path || stat(path, &st) != 0)
    return 0;
  pthread_mutex_lock(&file_lock);
  int seen = file_seen(st.st_dev, st.st_ino);
  pthread_mutex_unlock(&file_lock);
  return seen;
}

/* open(O_NONBLOCK) does not wait for a FIFO's writer, fstat then tells
 * what it is; only a regular file goes on (blocking again). */
static int file_open_regular(const char *path, struct stat *st, dm_error *err) {
  int fd = open(path, O_RDONLY | O_NONBLOCK | O_NOCTTY | O_CLOEXEC);
  if (fd < 0)
    return -dm_error_set(err, DM_EIO, "%s: cannot open: %s", path,
                         strerror(errno));
  if (fstat(fd, st) != 0 || !S_ISREG(st->st_mode)) {
    close(fd);
    return -dm_error_set(err, DM_EIO, "%s: not a regular file", path);
  }
  int fl = fcntl(fd, F_GETFL);
  if (fl >= 0)
    (void)fcntl(fd, F_SETFL, fl & ~O_NONBLOCK);
  file_note_input(st);
  return fd;
}

int dm_file_open_input(const char *path, FILE **f, long long *size,
                       dm_error *err) {
  *f = NULL;
  struct stat st;
  int fd = file_open_regular(path, &st, err);
  if (fd < 0)
    return -fd;
  if (!(*f = fdopen(fd, "rb"))) {
    close(fd);
    return dm_error_set(err, DM_ENOMEM, "out of memory");
  }
  if (size)
    *size = (long long)st.st_size;
  return DM_OK;
}

int dm_file_check_input(const char *path, dm_error *err) {
  struct stat st;
  int fd = file_open_regular(path, &st, err);
  if (fd < 0)
    return -fd;
  close(fd);
  return DM_OK;
}

/* The directory part of path ("." when there is none). */
static char *file_dir_of(const char *path) {
  const char *slash = strrchr(path, '/');
  if (!slash)
    return strdup(".");
  if (slash == path)
    return strdup("/");
  return strndup(path, (size_t)(slash - path));
}

int dm_file_check_output(const char *path, dm_error *err) {
  if (!path || !path[0])
    return dm_error_set(err, DM_EIO, "output path is empty");
  size_t n = strlen(path);
  struct stat st;
  if (path[n - 1] == '/' || (stat(path, &st) == 0 && S_ISDIR(st.st_mode)))
    return dm_error_set(err, DM_EIO, "%s: is a directory, not an output file",
                        path);
  char *dir = file_dir_of(path);
  if (!dir)
    return dm_error_set(err, DM_ENOMEM, "out of memory");
  struct stat ds;
  int rc = DM_OK;
  if (stat(dir, &ds) != 0)
    rc = dm_error_set(err, DM_EIO, "%s: cannot write into %s: %s", path, dir,
                      strerror(errno));
  else if (!S_ISDIR(ds.st_mode))
    rc = dm_error_set(err, DM_EIO, "%s: %s is not a directory", path, dir);
  else if (access(dir, W_OK | X_OK) != 0)
    rc = dm_error_set(err, DM_EIO, "%s: cannot write into %s: %s", path, dir,
                      strerror(errno));
  free(dir);
  if (rc)
    return rc;
  if (stat(path, &st) == 0) {
    if (!S_ISREG(st.st_mode))
      return dm_error_set(err, DM_EIO,
                          "%s: not a regular file; refusing to replace it "
                          "(standard output is '-' where a command allows it)",
                          path);
    if (dm_file_is_input(path))
      return dm_error_set(err, DM_EIO,
                          "%s: is one of the inputs; refusing to overwrite it",
                          path);
  } else if (errno != ENOENT) {
    return dm_error_set(err, DM_EIO, "%s: %s", path, strerror(errno));
  }
  return DM_OK;
}

static void file_free(dm_file *h) {
  free(h->path);
  free(h->tmp);
  free(h->name);
  free(h);
}

/* The process's umask, read without changing it for long: once, under
 * the lock (umask() sets as it reads). */
static mode_t file_umask(void) {
  static int have;
  static mode_t mask;
  pthread_mutex_lock(&file_lock);
  if (!have) {
    mask = umask(077);
    umask(mask);
    have = 1;
  }
  pthread_mutex_unlock(&file_lock);
  return mask;
}

/* A fresh name "PATH.tmp.PID.XXXXXX" (XXXXXX for mkstemp): the PID tells
 * a later writer of PATH whether the process that left it is gone. */
static char *file_tmp_name(const char *path) {
  size_t n = strlen(path) + 48;
  char *t = malloc(n);
  if (t)
    snprintf(t, n, "%s.tmp.%ld.XXXXXX", path, (long)getpid());
  return t;
}

/* Removes "PATH.tmp.PID.XXXXXX" files of processes that no longer exist
 * (killed in the instant between naming and renaming, or where there is
 * no O_TMPFILE): what a SIGKILL can leave, cleaned by the next writer. */
static void file_clean_stale(const char *path) {
  char *dir = file_dir_of(path);
  const char *base = strrchr(path, '/');
  base = base ? base + 1 : path;
  DIR *d = dir ? opendir(dir) : NULL;
  size_t bl = strlen(base);
  for (struct dirent *e; d && (e = readdir(d));) {
    if (strncmp(e->d_name, base, bl) != 0 ||
        strncmp(e->d_name + bl, ".tmp.", 5) != 0)
      continue;
    char *end;
    long pid = strtol(e->d_name + bl + 5, &end, 10);
    if (*end != '.' || strlen(end) != 7 || pid <= 0 || pid == (long)getpid())
      continue;
    if (kill((pid_t)pid, 0) == 0 || errno != ESRCH)
      continue;
    size_t n = strlen(dir) + strlen(e->d_name) + 2;
    char *p = malloc(n);
    if (p) {
      snprintf(p, n, "%s/%s", dir, e->d_name);
      unlink(p);
      free(p);
    }
  }
  if (d)
    closedir(d);
  free(dir);
}

int dm_file_open(dm_file **out, FILE **f, const char *path, dm_error *err) {
  *out = NULL;
  *f = NULL;
  if (!path || !path[0])
    return dm_error_set(err, DM_EIO, "output path is empty");
  dm_file *h = calloc(1, sizeof *h);
  if (!h)
    return dm_error_set(err, DM_ENOMEM, "out of memory");
  h->fd = -1;
  h->name = strdup(path);
  struct stat ls, st;
  int exists = stat(path, &st) == 0;
  if (exists && !S_ISREG(st.st_mode)) {
    file_free(h);
    return dm_error_set(err, DM_EIO,
                        "%s: not a regular file; refusing to replace it", path);
  }
  /* a link is written through: its target is what gets replaced */
  if (exists && lstat(path, &ls) == 0 && S_ISLNK(ls.st_mode))
    h->path = realpath(path, NULL);
  else
    h->path = strdup(path);
  char *dir = h->path ? file_dir_of(h->path) : NULL;
  if (!h->name || !h->path || !dir) {
    free(dir);
    file_free(h);
    return dm_error_set(err, DM_ENOMEM, "out of memory");
  }
  mode_t mode = exists ? (st.st_mode & 07777) : (0666 & ~file_umask());
  file_clean_stale(h->path);
  int fd = -1;
#ifdef O_TMPFILE
  fd = open(dir, O_TMPFILE | O_WRONLY | O_CLOEXEC, 0600);
#endif
  int e = errno;
  if (fd < 0) { /* no O_TMPFILE here: a named temporary file */
    if (!(h->tmp = file_tmp_name(h->path))) {
      free(dir);
      file_free(h);
      return dm_error_set(err, DM_ENOMEM, "out of memory");
    }
    fd = mkstemp(h->tmp);
    e = errno;
  }
  free(dir);
  if (fd < 0 || !(h->f = fdopen(fd, "w"))) {
    if (fd >= 0) {
      e = errno;
      close(fd);
      if (h->tmp)
        unlink(h->tmp);
    }
    int rc =
        dm_error_set(err, DM_EIO, "%s: cannot create: %s", path, strerror(e));
    file_free(h);
    return rc;
  }
  (void)fchmod(fd, mode);
  h->fd = fd;
  *out = h;
  *f = h->f;
  return DM_OK;
}

int dm_file_open_stream(dm_file **out, FILE *f, const char *name,
                        dm_error *err) {
  *out = NULL;
  dm_file *h = calloc(1, sizeof *h);
  if (!h || !(h->name = strdup(name))) {
    free(h);
    return dm_error_set(err, DM_ENOMEM, "out of memory");
  }
  h->f = f;
  h->fd = -1;
  h->stream = 1;
  *out = h;
  return DM_OK;
}

const char *dm_file_path(const dm_file *h) { return h->name; }

int dm_file_relative(const char *target, const char *from, char *out,
                     size_t len, dm_error *err) {
  if (target[0] == '/') {
    /* absolute stays absolute, unless both files are in one directory:
     * then the name alone, so that they can move together (a result set
     * written in a staging directory and renamed into place) */
    char *tdir = file_dir_of(target), *fdir = file_dir_of(from);
    char *rt = tdir ? realpath(tdir, NULL) : NULL;
    char *rf = rt && fdir ? realpath(fdir, NULL) : NULL;
    int same = rt && rf && strcmp(rt, rf) == 0;
    free(tdir);
    free(fdir);
    free(rt);
    free(rf);
    const char *base = strrchr(target, '/') + 1;
    if ((size_t)snprintf(out, len, "%s", same ? base : target) >= len)
      return dm_error_set(err, DM_EINPUT, "%s: path too long", target);
    return DM_OK;
  }
  const char *base = strrchr(target, '/');
  base = base ? base + 1 : target;
  char *tdir = file_dir_of(target), *fdir = file_dir_of(from);
  char *rt = tdir ? realpath(tdir, NULL) : NULL;
  int e = errno;
  char *rf = rt && fdir ? realpath(fdir, NULL) : NULL;
  if (rt)
    e = errno;
  int rc = DM_OK;
  if (!rt || !rf) {
    rc = dm_error_set(err, DM_EIO, "%s: cannot resolve the directory: %s",
                      !rt ? target : from, strerror(e));
    goto done;
  }
  /* the longest common prefix of whole components */
  size_t c = 0, i = 0;
  for (;; i++) {
    int et = rt[i] == '\0' || rt[i] == '/', ef = rf[i] == '\0' || rf[i] == '/';
    if (et && ef)
      c = i;
    if (rt[i] != rf[i] || rt[i] == '\0')
      break;
  }
  size_t used = 0;
  out[0] = '\0';
  /* one ".." per component of from's directory below the common part */
  for (const char *q = strcmp(rf, "/") == 0 ? "" : rf + c; *q; q++)
    if (*q == '/' && used + 4 < len) {
      memcpy(out + used, "../", 4);
      used += 3;
    }
  const char *rest = rt + c;
  while (*rest == '/')
    rest++;
  int n =
      snprintf(out + used, len - used, "%s%s%s", rest, *rest ? "/" : "", base);
  if (n < 0 || (size_t)n >= len - used)
    rc = dm_error_set(err, DM_EINPUT, "%s: path too long", target);
done:
  free(tdir);
  free(fdir);
  free(rt);
  free(rf);
  return rc;
}

void dm_file_sync_dir(const char *dir) {
  int fd = open(dir, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd >= 0) {
    (void)fsync(fd);
    close(fd);
  }
}

/* Names the unnamed file: directly as the target when there is none (no
 * temporary name ever exists: *done is set), else a temporary name beside
 * it, renamed over it after (linkat cannot replace a file; rename can). */
static int file_link_tmp(dm_file *h, int *done) {
  char proc[64];
  snprintf(proc, sizeof proc, "/proc/self/fd/%d", h->fd);
  *done = 0;
  if (linkat(AT_FDCWD, proc, AT_FDCWD, h->path, AT_SYMLINK_FOLLOW) == 0) {
    *done = 1;
    return 0;
  }
  if (errno != EEXIST)
    return errno;
  static const char az[] =
      "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789";
  unsigned long r = (unsigned long)getpid() * 2654435761u ^ (unsigned long)h;
  for (int attempt = 0; attempt < 100; attempt++) {
    free(h->tmp);
    if (!(h->tmp = file_tmp_name(h->path)))
      return ENOMEM;
    char *x = h->tmp + strlen(h->tmp) - 6;
    for (int i = 0; i < 6; i++) {
      r = r * 6364136223846793005u + 1442695040888963407u + (unsigned)attempt;
      x[i] = az[(r >> 33) % (sizeof az - 1)];
    }
    if (linkat(AT_FDCWD, proc, AT_FDCWD, h->tmp, AT_SYMLINK_FOLLOW) == 0)
      return 0;
    if (errno != EEXIST) {
      int e = errno;
      free(h->tmp);
      h->tmp = NULL;
      return e;
    }
  }
  free(h->tmp);
  h->tmp = NULL;
  return EEXIST;
}

int dm_file_commit(dm_file *h, dm_error *err) {
  if (h->stream) {
    int bad = fflush(h->f) != 0 || ferror(h->f);
    int rc = bad ? dm_error_set(err, DM_EIO, "%s: cannot write: %s", h->name,
                                strerror(errno))
                 : DM_OK;
    file_free(h);
    return rc;
  }
  int bad = ferror(h->f) != 0, e = EIO;
  if (!bad && fflush(h->f) != 0) {
    bad = 1;
    e = errno;
  }
  if (!bad && fsync(h->fd) != 0 && errno != EINVAL && errno != EROFS) {
    bad = 1;
    e = errno;
  }
  int linked = 0;
  if (!bad && !h->tmp && (e = file_link_tmp(h, &linked)) != 0)
    bad = 1;
  if (fclose(h->f) != 0 && !bad) {
    bad = 1;
    e = errno;
  }
  if (!bad && !linked && rename(h->tmp, h->path) != 0) {
    bad = 1;
    e = errno;
  }
  int rc = DM_OK;
  if (bad) {
    if (h->tmp)
      unlink(h->tmp);
    if (linked) /* there was no file: there is none again */
      unlink(h->path);
    rc =
        dm_error_set(err, DM_EIO, "%s: cannot write: %s", h->name, strerror(e));
  } else {
    char *dir = file_dir_of(h->path);
    if (dir)
      dm_file_sync_dir(dir);
    free(dir);
  }
  file_free(h);
  return rc;
}

void dm_file_abort(dm_file *h) {
  if (!h)
    return;
  if (!h->stream) {
    fclose(h->f);
    if (h->tmp)
      unlink(h->tmp);
  }
  file_free(h);
}

#include "dm_file.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

struct dm_file {
  FILE *f;
  char *path, *tmp;
};

int dm_file_open(dm_file **out, FILE **f, const char *path, dm_error *err) {
  *out = NULL;
  *f = NULL;
  dm_file *h = calloc(1, sizeof *h);
  size_t n = strlen(path);
  if (h) {
    h->path = malloc(n + 1);
    h->tmp = malloc(n + 16);
  }
  if (!h || !h->path || !h->tmp) {
    if (h) {
      free(h->path);
      free(h->tmp);
    }
    free(h);
    return dm_error_set(err, DM_ENOMEM, "out of memory");
  }
  memcpy(h->path, path, n + 1);
  snprintf(h->tmp, n + 16, "%s.tmp.XXXXXX", path);
  int fd = mkstemp(h->tmp);
  if (fd < 0 || !(h->f = fdopen(fd, "w"))) {
    int e = errno;
    if (fd >= 0) {
      close(fd);
      unlink(h->tmp);
    }
    free(h->path);
    free(h->tmp);
    free(h);
    return dm_error_set(err, DM_EIO, "%s: cannot create: %s", path,
                        strerror(e));
  }
  (void)fchmod(fd, 0644); /* mkstemp makes it private; results are not */
  *out = h;
  *f = h->f;
  return DM_OK;
}

static void file_free(dm_file *h) {
  free(h->path);
  free(h->tmp);
  free(h);
}

int dm_file_commit(dm_file *h, dm_error *err) {
  int bad = ferror(h->f) != 0;
  int e = errno;
  if (fclose(h->f) != 0 && !bad) {
    bad = 1;
    e = errno;
  }
  if (!bad && rename(h->tmp, h->path) != 0) {
    bad = 1;
    e = errno;
  }
  int rc = DM_OK;
  if (bad) {
    unlink(h->tmp);
    rc =
        dm_error_set(err, DM_EIO, "%s: cannot write: %s", h->path, strerror(e));
  }
  file_free(h);
  return rc;
}

void dm_file_abort(dm_file *h) {
  if (!h)
    return;
  fclose(h->f);
  unlink(h->tmp);
  file_free(h);
}

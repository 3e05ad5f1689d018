/* mkdtemp */
#ifndef _POSIX_C_SOURCE
#define _POSIX_C_SOURCE 200809L
#endif

#include "fuzz_tmp.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#define FUZZ_TMP_MAX 8

static char dir[64];
static char paths[FUZZ_TMP_MAX][128];
static int n_paths;

static void fuzz_tmp_cleanup(void) {
  for (int i = 0; i < n_paths; i++)
    unlink(paths[i]);
  if (dir[0])
    rmdir(dir);
}

const char *fuzz_tmp_path(const char *name) {
  if (!dir[0]) {
    /* $TMPDIR if set (a memory file system makes the targets that write
     * their input several times faster), else /tmp */
    const char *base = getenv("TMPDIR");
    char tmpl[sizeof dir];
    if (!base || !*base || strlen(base) > sizeof tmpl - 16)
      base = "/tmp";
    snprintf(tmpl, sizeof tmpl, "%s/dm_fuzz_XXXXXX", base);
    if (!mkdtemp(tmpl))
      return NULL;
    strcpy(dir, tmpl);
    atexit(fuzz_tmp_cleanup);
  }
  for (int i = 0; i < n_paths; i++) {
    const char *slash = strrchr(paths[i], '/');
    if (strcmp(slash + 1, name) == 0)
      return paths[i];
  }
  if (n_paths == FUZZ_TMP_MAX)
    return NULL;
  snprintf(paths[n_paths], sizeof paths[n_paths], "%s/%s", dir, name);
  return paths[n_paths++];
}

int fuzz_tmp_write(const char *path, const void *data, size_t len) {
  FILE *f = fopen(path, "wb");
  if (!f)
    return -1;
  size_t put = len ? fwrite(data, 1, len, f) : 0;
  int bad = fclose(f) != 0;
  return bad || put != len ? -1 : 0;
}

/* dm_file (issue 11): inputs only as regular files (a FIFO refused without
 * blocking), outputs checked (empty, directory, device, FIFO, an input),
 * written without a named temporary file, 0666 minus the umask, a link
 * written through; dm_file_relative as `extends:` needs it. */
#include <fcntl.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "dm_file.h"
#include "dm_test.h"

static char dir[64];

static const char *at(const char *name) {
  static char buf[4][256];
  static int k;
  k = (k + 1) % 4;
  snprintf(buf[k], sizeof buf[k], "%s/%s", dir, name);
  return buf[k];
}

static void rel_case(const char *target, const char *from, const char *want) {
  char out[512];
  dm_error err = {0};
  int rc = dm_file_relative(target, from, out, sizeof out, &err);
  CHECK(rc == 0 && strcmp(out, want) == 0, "%s from %s: '%s' (want '%s') %s",
        target, from, rc ? "" : out, want, err.msg);
}

static int count_tmp(void) {
  char cmd[128];
  snprintf(cmd, sizeof cmd, "ls -a %s | grep -c '\\.tmp\\.'", dir);
  FILE *p = popen(cmd, "r");
  int n = -1;
  if (p) {
    if (fscanf(p, "%d", &n) != 1)
      n = -1;
    pclose(p);
  }
  return n;
}

int main(void) {
  snprintf(dir, sizeof dir, "/tmp/dm_file_test_XXXXXX");
  if (!mkdtemp(dir))
    return 2;
  dm_error err = {0};
  FILE *f;

  /* a FIFO as input: refused at once (without O_NONBLOCK this blocks) */
  CHECK(mkfifo(at("fifo"), 0600) == 0, "mkfifo");
  int rc = dm_file_open_input(at("fifo"), &f, NULL, &err);
  char want[512];
  snprintf(want, sizeof want, "%s: not a regular file", at("fifo"));
  CHECK(rc == DM_EIO && strcmp(err.msg, want) == 0, "fifo: %d %s", rc, err.msg);
  CHECK(dm_file_check_input(at("fifo"), &err) == DM_EIO, "fifo check");
  CHECK(dm_file_check_input(dir, &err) == DM_EIO, "directory as input");

  /* an input read is refused as output, under another spelling too */
  FILE *w = fopen(at("in.txt"), "w");
  fputs("x\n", w);
  fclose(w);
  long long size = 0;
  CHECK(dm_file_open_input(at("in.txt"), &f, &size, &err) == 0 && size == 2,
        "open input: %s", err.msg);
  fclose(f);
  CHECK(dm_file_is_input(at("in.txt")), "remembered");
  CHECK(dm_file_check_output(at("./in.txt"), &err) == DM_EIO &&
            strstr(err.msg, ": is one of the inputs; refusing to overwrite it"),
        "%s", err.msg);
  CHECK(dm_file_check_output(at("new.txt"), &err) == 0, "%s", err.msg);
  CHECK(dm_file_check_output("", &err) == DM_EIO &&
            strcmp(err.msg, "output path is empty") == 0,
        "%s", err.msg);
  CHECK(dm_file_check_output(at("sub/"), &err) == DM_EIO, "ends in /");
  CHECK(dm_file_check_output(dir, &err) == DM_EIO &&
            strstr(err.msg, ": is a directory, not an output file"),
        "%s", err.msg);
  CHECK(dm_file_check_output(at("fifo"), &err) == DM_EIO &&
            strstr(err.msg, ": not a regular file; refusing to replace it"),
        "%s", err.msg);
  CHECK(dm_file_check_output(at("missing/x"), &err) == DM_EIO, "no dir");
  CHECK(dm_file_check_output("/dev/null", &err) == DM_EIO, "/dev/null");

  /* output: no named temporary file while writing, mode from the umask */
  mode_t old = umask(027);
  dm_file *h;
  CHECK(dm_file_open(&h, &f, at("out.txt"), &err) == 0, "%s", err.msg);
  fputs("hello\n", f);
  CHECK(count_tmp() == 0, "a named temporary file while writing");
  CHECK(access(at("out.txt"), F_OK) != 0, "the target before commit");
  CHECK(dm_file_commit(h, &err) == 0, "%s", err.msg);
  umask(old);
  struct stat st;
  CHECK(stat(at("out.txt"), &st) == 0 && (st.st_mode & 0777) == 0640, "mode %o",
        st.st_mode & 0777);
  chmod(at("out.txt"), 0604);
  CHECK(dm_file_open(&h, &f, at("out.txt"), &err) == 0, "%s", err.msg);
  dm_file_abort(h);
  CHECK(count_tmp() == 0, "abort leaves a temporary file");
  CHECK(dm_file_open(&h, &f, at("out.txt"), &err) == 0, "%s", err.msg);
  fputs("again\n", f);
  CHECK(dm_file_commit(h, &err) == 0, "%s", err.msg);
  CHECK(stat(at("out.txt"), &st) == 0 && (st.st_mode & 0777) == 0604,
        "a replaced file's mode %o", st.st_mode & 0777);
  /* what a SIGKILL between link and rename left: removed by the next
   * writer when its process is gone, kept while it runs */
  FILE *t = fopen(at("out.txt.tmp.999999999.abcdef"), "w");
  if (t)
    fclose(t);
  char alive[64];
  snprintf(alive, sizeof alive, "out.txt.tmp.%ld.abcdef", (long)getppid());
  t = fopen(at(alive), "w");
  if (t)
    fclose(t);
  CHECK(dm_file_open(&h, &f, at("out.txt"), &err) == 0, "%s", err.msg);
  dm_file_abort(h);
  CHECK(access(at("out.txt.tmp.999999999.abcdef"), F_OK) != 0,
        "a dead process's temporary file kept");
  CHECK(access(at(alive), F_OK) == 0, "a live process's temporary file gone");
  unlink(at(alive));
  /* a link is written through */
  CHECK(symlink("out.txt", at("link.txt")) == 0, "symlink");
  CHECK(dm_file_open(&h, &f, at("link.txt"), &err) == 0, "%s", err.msg);
  fputs("through\n", f);
  CHECK(dm_file_commit(h, &err) == 0, "%s", err.msg);
  struct stat ls;
  CHECK(lstat(at("link.txt"), &ls) == 0 && S_ISLNK(ls.st_mode), "link kept");
  char line[32] = "";
  FILE *r = fopen(at("out.txt"), "r");
  CHECK(r && fgets(line, sizeof line, r) && strcmp(line, "through\n") == 0,
        "target '%s'", line);
  if (r)
    fclose(r);
  CHECK(dm_file_open(&h, &f, at("fifo"), &err) == DM_EIO, "open a FIFO");
  CHECK(dm_file_open(&h, &f, dir, &err) == DM_EIO, "open a directory");

  /* dm_file_relative */
  mkdir(at("a"), 0700);
  mkdir(at("a/b"), 0700);
  mkdir(at("c"), 0700);
  mkdir(at("a/b/cand"), 0700);
  CHECK(chdir(dir) == 0, "chdir");
  rel_case("/abs/model.yaml", "a/b/out.yaml", "/abs/model.yaml");
  /* an absolute path in the written file's own directory: the name alone
   * (a diagnosis's second-round candidate extends a first-round one) */
  char abs_in[1024];
  snprintf(abs_in, sizeof abs_in, "%s/a/b/cause.yaml", dir);
  rel_case(abs_in, "a/b/out.yaml", "cause.yaml");
  snprintf(abs_in, sizeof abs_in, "%s/a/cause.yaml", dir);
  rel_case(abs_in, "a/b/out.yaml", abs_in);
  rel_case("model.yaml", "a/b/out.yaml", "../../model.yaml");
  rel_case("a/b/cand/x.yaml", "a/b/out.yaml", "cand/x.yaml");
  rel_case("c/m.yaml", "a/b/out.yaml", "../../c/m.yaml");
  rel_case("a/m.yaml", "a/b/out.yaml", "../m.yaml");
  rel_case("a/b/m.yaml", "a/out.yaml", "b/m.yaml");
  rel_case("m.yaml", "out.yaml", "m.yaml");
  rel_case("./a/../c/m.yaml", "a/b/out.yaml", "../../c/m.yaml");
  char msg[512];
  snprintf(msg, sizeof msg,
           "nope/m.yaml: cannot resolve the directory: No such file or "
           "directory");
  CHECK(dm_file_relative("nope/m.yaml", "out.yaml", want, sizeof want, &err) ==
                DM_EIO &&
            strcmp(err.msg, msg) == 0,
        "%s", err.msg);
  char rc_out[8];
  CHECK(dm_file_relative("a/b/m.yaml", "out.yaml", rc_out, sizeof rc_out,
                         &err) == DM_EINPUT,
        "too small a buffer");
  CHECK(chdir("/") == 0, "chdir /");
  char cmd[128];
  snprintf(cmd, sizeof cmd, "rm -rf %s", dir);
  if (system(cmd) != 0)
    printf("could not remove %s\n", dir);
  return dm_test_end();
}

/* A progress line on stderr for work that takes longer than a second
 * (cli_progress.h): nothing before the first second, so quick commands
 * print nothing; then, on a terminal, one line redrawn in place, else a
 * line "damper: progress: ..." at most once a second. */
#include "cli_progress.h"

#include <stdarg.h>
#include <stdio.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

static double progress_now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

void cli_progress_begin(cli_progress *p) {
  memset(p, 0, sizeof *p);
  p->t0 = progress_now();
  p->last = p->t0;
  p->tty = isatty(STDERR_FILENO);
}

void cli_progress_update(cli_progress *p, int final, const char *fmt, ...) {
  double now = progress_now();
  if (now - p->t0 < CLI_PROGRESS_AFTER ||
      (!final && p->shown && now - p->last < CLI_PROGRESS_EVERY))
    return;
  if (final && !p->shown)
    return; /* finished within a second of its last line: nothing new */
  char msg[256];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(msg, sizeof msg, fmt, ap);
  va_end(ap);
  if (p->tty)
    fprintf(stderr, "\r%s (%.0f s)\033[K", msg, now - p->t0);
  else
    fprintf(stderr, "damper: progress: %s (%.1f s)\n", msg, now - p->t0);
  fflush(stderr);
  p->shown = 1;
  p->last = now;
}

void cli_progress_end(cli_progress *p) {
  if (p->tty && p->shown)
    fputc('\n', stderr);
  p->shown = 0;
}

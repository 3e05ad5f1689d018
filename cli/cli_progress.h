/* A progress line on stderr for commands that run longer than a second
 * (run, sweep, bench, frf, fit, diagnose): nothing in the first
 * CLI_PROGRESS_AFTER seconds; then on a terminal one line redrawn in place,
 * else a line "damper: progress: MESSAGE (T s)" at most every
 * CLI_PROGRESS_EVERY seconds. One thread at a time. */
#ifndef DM_CLI_PROGRESS_H
#define DM_CLI_PROGRESS_H

#define CLI_PROGRESS_AFTER 1.0
#define CLI_PROGRESS_EVERY 1.0

typedef struct cli_progress {
  double t0, last;
  int tty, shown;
} cli_progress;

void cli_progress_begin(cli_progress *p);
/* A line from fmt if one is due (final: the last state, shown when lines
 * were shown before, so that the last line says where it ended). */
void cli_progress_update(cli_progress *p, int final, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));
/* Ends the line on a terminal. */
void cli_progress_end(cli_progress *p);

#endif

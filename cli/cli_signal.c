/* Ctrl-C and SIGTERM for every command: the first signal (and the second)
 * only set cli_stop, which the solver reads at each residual, Jacobian and
 * output time (dm_solver_set_interrupt) and the worker pool before handing
 * out a task; the runs then end with DM_EINTR, the commands write what was
 * computed, marked partial, and remove their temporaries, and main exits
 * with 128 + the signal (130 for SIGINT, 143 for SIGTERM). A third signal
 * is not caught any more: it ends the process at once. */
#include <signal.h>
#include <string.h>

#include "cli.h"
#include "dm_solver.h"

volatile sig_atomic_t cli_stop;
static volatile sig_atomic_t signal_count;

static void signal_handler(int sig) {
  if (!cli_stop)
    cli_stop = sig;
  if (++signal_count >= 2) {
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = SIG_DFL;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
  }
}

void cli_signals_install(void) {
  struct sigaction sa;
  memset(&sa, 0, sizeof sa);
  sa.sa_handler = signal_handler;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;
  sigaction(SIGINT, &sa, NULL);
  sigaction(SIGTERM, &sa, NULL);
  dm_solver_set_interrupt(&cli_stop);
}

int cli_exit_status(int rc) { return cli_stop ? 128 + (int)cli_stop : rc; }

const char *cli_signal_name(int sig) {
  return sig == SIGINT ? "SIGINT" : sig == SIGTERM ? "SIGTERM" : "a signal";
}

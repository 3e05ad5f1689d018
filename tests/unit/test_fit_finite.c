/* damper fit refuses a result that is not finite (issue 11, item 8): the
 * first value that is not finite is named, and the code is DM_ESOLVER;
 * a finite result passes. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "dm_fit.h"

static int fails;

static void expect_msg(const dm_fit_result *r, double noise, int code,
                       const char *msg) {
  dm_error err = {0};
  int rc = cli_fit_check_finite(r, noise, &err);
  if (rc != code || (msg && strcmp(err.msg, msg) != 0)) {
    printf("FAIL: expected %d '%s', got %d '%s'\n", code, msg ? msg : "", rc,
           err.msg);
    fails++;
  }
}

int main(void) {
  char n0[] = "tube.mu", n1[] = "offset(tube.dp)";
  char *names[] = {n0, n1};
  double value[] = {0.031, 5e3}, se[] = {1e-4, 10};
  dm_fit_result r = {.n_par = 2,
                     .names = names,
                     .value = value,
                     .stderr_ = se,
                     .rms_train0 = 2e4,
                     .rms_train = 1e3,
                     .rms_holdout0 = NAN, /* no held-out data: not shown */
                     .rms_holdout = NAN};
  expect_msg(&r, 789.7, DM_OK, "");
  se[1] = NAN;
  expect_msg(&r, 789.7, DM_ESOLVER,
             "fit: the standard error of 'offset(tube.dp)' is nan: the "
             "result is not finite, nothing is written");
  se[1] = 10;
  value[0] = INFINITY;
  expect_msg(&r, 789.7, DM_ESOLVER,
             "fit: the value of 'tube.mu' is inf: the result is not finite, "
             "nothing is written");
  value[0] = 0.031;
  r.rms_train = INFINITY;
  expect_msg(&r, 789.7, DM_ESOLVER,
             "fit: the RMS error is inf: the result is not finite, nothing "
             "is written");
  r.rms_train = 1e3;
  r.n_holdout = 5;
  expect_msg(&r, 789.7, DM_ESOLVER,
             "fit: the held-out RMS error at the initial values is nan: the "
             "result is not finite, nothing is written");
  r.n_holdout = 0;
  expect_msg(&r, NAN, DM_ESOLVER,
             "fit: the noise estimate is nan: the result is not finite, "
             "nothing is written");
  printf("%d failed\n", fails);
  return fails != 0;
}

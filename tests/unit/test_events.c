/* Root functions and events, and residual faults, through test-only
 * component types registered beside the built-ins. */
#include <string.h>

#include "dm_runsim.h"
#include "dm_test.h"

/* --- relay_pump: flow +Q until p_hi, then -Q until p_lo, and so on. */
enum { RELAY_Q, RELAY_HI, RELAY_LO };
typedef struct relay_data {
  double dir;
} relay_data;
static const dm_port_def relay_ports[] = {{"a", DM_HYDRAULIC, 0u, "out"}};
static const dm_param_def relay_params[] = {
    DM_REAL_POS("Q", "m^3/s", 1e-6, "flow"),
    DM_REAL_POS("p_hi", "Pa", 1e6, "upper switching pressure"),
    DM_REAL_POS("p_lo", "Pa", 4e5, "lower switching pressure"),
};
static const dm_output_def relay_outputs[] = {{"Q", "m^3/s", "flow"}};

static int relay_init(dm_instance *in, double t0, double *y, double *yp,
                      dm_error *err) {
  (void)t0;
  (void)y;
  (void)yp;
  (void)err;
  ((relay_data *)in->data)->dir = 1.0;
  return 0;
}
static int relay_res(dm_instance *in, const dm_eval *ev, double *F) {
  (void)ev;
  F[0] = -((relay_data *)in->data)->dir * in->p[RELAY_Q];
  return 0;
}
static int relay_out(dm_instance *in, const dm_eval *ev, double *out) {
  (void)ev;
  out[0] = ((relay_data *)in->data)->dir * in->p[RELAY_Q];
  return 0;
}
static int relay_setup(dm_instance *in, dm_builder *b, dm_error *err) {
  (void)in;
  (void)b;
  (void)err;
  return 0; /* no Jacobian entries: the flow does not depend on p */
}
static int relay_roots(dm_instance *in, const dm_eval *ev, double *g) {
  g[0] = ev->y[0] - in->p[RELAY_HI];
  g[1] = ev->y[0] - in->p[RELAY_LO];
  return 0;
}
static int relay_event(dm_instance *in, const dm_eval *ev, const int *which,
                       dm_error *err) {
  (void)ev;
  (void)err;
  relay_data *d = in->data;
  if (which[0] > 0 && d->dir > 0) {
    d->dir = -1.0;
    return 1;
  }
  if (which[1] < 0 && d->dir < 0) {
    d->dir = 1.0;
    return 1;
  }
  return 0;
}
static const dm_component_type relay_type = {
    .abi_version = DM_ABI_VERSION,
    .name = "relay_pump",
    .doc = "test: pump reversing at two pressures",
    .ports = relay_ports,
    .n_ports = 1,
    .params = relay_params,
    .n_params = 3,
    .outputs = relay_outputs,
    .n_outputs = 1,
    .instance_size = sizeof(relay_data),
    .setup = relay_setup,
    .init = relay_init,
    .residual = relay_res,
    .output = relay_out,
    .n_roots = 2,
    .roots = relay_roots,
    .event = relay_event,
};

/* --- faulty_pump: a flow source whose residual fails after t_fail:
 * mode 0 fatal (-1), 1 recoverable (+1), 2 NaN. */
static const dm_param_def faulty_params[] = {
    DM_REAL_POS("Q", "m^3/s", 1e-6, "flow"),
    DM_REAL_POS("t_fail", "s", 0.05, "failure time"),
    DM_REAL("mode", "1", 0, 0, 2, "0 fatal, 1 recoverable, 2 NaN"),
};
static int faulty_res(dm_instance *in, const dm_eval *ev, double *F) {
  F[0] = -in->p[0];
  if (ev->t < in->p[1])
    return 0;
  if (in->p[2] == 0)
    return -1;
  if (in->p[2] == 1)
    return 1;
  F[0] = NAN;
  return 0;
}
static const dm_component_type faulty_type = {
    .abi_version = DM_ABI_VERSION,
    .name = "faulty_pump",
    .doc = "test: a residual that fails",
    .ports = relay_ports,
    .n_ports = 1,
    .params = faulty_params,
    .n_params = 3,
    .setup = relay_setup,
    .residual = faulty_res,
};

/* --- timer_pump: reverses its flow at t_sw (a root exactly on an output
 * time); with flip = 0 the event changes nothing. */
static const dm_param_def timer_params[] = {
    DM_REAL_POS("Q", "m^3/s", 1e-6, "flow"),
    DM_REAL_POS("t_sw", "s", 0.05, "switching time"),
    DM_REAL("flip", "1", 1, 0, 1, "1: reverse at t_sw, 0: do nothing"),
};
static int timer_roots(dm_instance *in, const dm_eval *ev, double *g) {
  g[0] = ev->t - in->p[1];
  return 0;
}
static int timer_event(dm_instance *in, const dm_eval *ev, const int *which,
                       dm_error *err) {
  (void)ev;
  (void)err;
  relay_data *d = in->data;
  if (which[0] > 0 && in->p[2] > 0 && d->dir > 0) {
    d->dir = -1.0;
    return 1;
  }
  return 0;
}
static const dm_component_type timer_type = {
    .abi_version = DM_ABI_VERSION,
    .name = "timer_pump",
    .doc = "test: pump reversing at a time",
    .ports = relay_ports,
    .n_ports = 1,
    .params = timer_params,
    .n_params = 3,
    .instance_size = sizeof(relay_data),
    .setup = relay_setup,
    .init = relay_init,
    .residual = relay_res,
    .n_roots = 1,
    .roots = timer_roots,
    .event = timer_event,
};

static const dm_component_type *const ev_types[] = {&relay_type, &faulty_type,
                                                    &timer_type, NULL};

static int ev_simulate(dm_runsim *s, const char *model, const char *const *sets,
                       size_t n_sets, const char *path) {
  const char *paths[] = {path};
  return dm_runsim_run_with(s, ev_types, model, sets, n_sets, paths, 1);
}

static void test_relay(void) {
  dm_runsim s;
  const char *paths[] = {"ch.p", "pump.Q"};
  int rc = dm_runsim_run_with(&s, ev_types, "models/test_types/relay.yaml",
                              NULL, 0, paths, 2);
  CHECK(rc == 0, "%s", s.err.msg);
  /* dp/dt = K Q / V = 1.5e7 Pa/s: 1 -> 10 bar in 0.06 s, then 10 -> 4 bar
   * in 0.04 s, 4 -> 10 bar in 0.04 s, ... */
  double r = 1.5e9 * 1e-6 / 1e-4, worst = 0;
  int switches = 0;
  for (size_t k = 0; k < s.n; k++) {
    if (k > 0 && dm_runsim_at(&s, k, 1) * dm_runsim_at(&s, k - 1, 1) < 0)
      switches++;
    double t = s.t[k], p;
    if (t <= 0.06) {
      p = 1e5 + r * t;
    } else {
      double u = fmod(t - 0.06, 0.08);
      p = u < 0.04 ? 10e5 - r * u : 4e5 + r * (u - 0.04);
    }
    worst = fmax(worst, fabs(dm_runsim_at(&s, k, 0) - p));
  }
  printf("relay pump: %ld root returns, %d switches, max |p - exact| = %.3g "
         "Pa\n",
         s.st.events, switches, worst);
  /* switches at 0.06, 0.10, 0.14, 0.18, 0.22 */
  CHECK(switches == 5, "switches %d", switches);
  CHECK(s.st.events >= 5, "root returns %ld", s.st.events);
  CHECK(worst < 1.0, "pressure error %g Pa (root location)", worst);
  dm_runsim_free(&s);
}

static void test_faults(void) {
  static const char *const want[] = {
      "component 'bad' (faulty_pump) returned a fatal error",
      "component 'bad' (faulty_pump) returned a recoverable error",
      "component 'bad' (faulty_pump) returned a recoverable error"};
  for (int mode = 0; mode < 3; mode++) {
    char set[32];
    snprintf(set, sizeof set, "bad.mode=%d", mode);
    const char *sets[] = {set};
    dm_runsim s;
    int rc = ev_simulate(&s, "models/test_types/faulty.yaml", sets, 1, "ch.p");
    CHECK(rc == DM_ESOLVER, "mode %d: rc %d %s", mode, rc, s.err.msg);
    CHECK(strstr(s.err.msg, want[mode]) != NULL, "mode %d: %s", mode,
          s.err.msg);
    /* The time named is the last one reached; the failing step tried to go
     * past t_fail. Every output time before it was delivered, correct. */
    const char *at = strstr(s.err.msg, "integration failed at t = ");
    double tr = at ? atof(at + strlen("integration failed at t = ")) : -1;
    CHECK(tr > 0 && tr <= 0.05, "mode %d: time not named: %s", mode, s.err.msg);
    CHECK(s.n > 0 && s.t[s.n - 1] <= tr + 1e-9 &&
              s.t[s.n - 1] + 1e-3 > tr - 1e-9,
          "mode %d: %zu samples before the failure at %g", mode, s.n, tr);
    double worst = 0;
    for (size_t k = 0; k < s.n; k++)
      worst =
          fmax(worst, fabs(dm_runsim_at(&s, k, 0) - (1e5 + 1.5e7 * s.t[k])));
    CHECK(worst < 1e-3, "mode %d: samples before the failure wrong by %g", mode,
          worst);
    dm_runsim_free(&s);
  }
}

/* A root exactly on an output time: the run neither hangs nor fails, and
 * every sample is there. */
static void test_root_on_output_time(void) {
  for (int flip = 0; flip < 2; flip++) {
    char set[32];
    snprintf(set, sizeof set, "pump.flip=%d", flip);
    const char *sets[] = {set};
    dm_runsim s;
    int rc = ev_simulate(&s, "models/test_types/timer.yaml", sets, 1, "ch.p");
    CHECK(rc == 0, "flip %d: %s", flip, s.err.msg);
    CHECK(s.n == 101, "flip %d: %zu samples", flip, s.n);
    double worst = 0, r = 1.5e7;
    for (size_t k = 0; k < s.n; k++) {
      double t = s.t[k];
      double p = flip && t > 0.05 ? 1e5 + r * (0.1 - t) : 1e5 + r * t;
      worst = fmax(worst, fabs(dm_runsim_at(&s, k, 0) - p));
    }
    CHECK(worst < 1.0, "flip %d: pressure error %g Pa", flip, worst);
    CHECK(s.st.steps > 0 && s.st.res_evals > s.st.steps,
          "flip %d: counters %ld steps %ld residuals", flip, s.st.steps,
          s.st.res_evals);
    dm_runsim_free(&s);
  }
}

int main(void) {
  test_root_on_output_time();
  test_relay();
  test_faults();
  return dm_test_end();
}

/* shim_stack: shim disc stack valve specified by its geometry.
 *
 * Local unknowns: y[0] = p_a, y[1] = p_b (ports), then
 *   y[2] = p_s   pressure at the valve surface (between port and gap)
 *   y[3] = p_e   elastic pressure: the pressure difference that would hold
 *                the stack in its present shape without friction
 *   y[4] = p_f   friction pressure: disc friction as a pressure on the
 *                loaded annulus (a Dahl presliding state)
 *   y[5] = p_r   p_e through a first-order filter: its rate is the
 *                sliding rate of the discs
 *   y[6] = x     lift state (disc dynamics or lag; 0 when quasi-static)
 *   y[7] = v     lift rate (disc dynamics only)
 * Residual, with dp_v = p_s - p_b the pressure difference on the stack and
 * L(p) the lift law of the stack (stack.h, smoothed at its kinks):
 *   F[0] = Q_gap(p_s - p_b, A_gap)   the flow through the valve, Eq. 3.12
 *   F[1] = -F[0]                     (A_gap = pi D L)
 *   F[2] = p_s - p_b - r (p_a - p_b) ports (Eq. 3.13) and gap in series:
 *          r = (Cp Ap)^2 / ((Cp Ap)^2 + (Cg A_gap)^2), the share of the
 *          drop across the gap when both pass the same flow
 *   F[3] = p_e - (dp_v - p_f)        quasi-static, or p_e - P(x) (dynamics)
 *   F[4] = delta p_f' - s(p_e) p_r' (Phi(p_e) - sigma p_f)   (Dahl)
 *          with s the slip per elastic pressure, Phi the friction bound and
 *          sigma = +-1 the sliding direction, a discrete state switched by
 *          a root function when p_r' reverses
 *   F[5] = t_rate p_r' + p_r - p_e
 *   F[6] = tau x' + x, F[7] = tau v' + v             quasi-static, or
 *   F[6] = x' - v, F[7] = m v' + c v - A_eff (dp_v - p_f - p_e)  dynamics,
 *   or with the lag (tau_open, tau_close > 0) the lift x follows L(p_e)
 *   at first order, faster opening than closing (the squeeze film under
 *   the closing discs), and the gap's area is pi D x:
 *   F[6] = tau(d) x' - d, d = L(p_e) - x, tau(d) blending tau_close
 *   (d < 0) into tau_open (d > 0) over shim_lag_w.
 * shim_stack_thermal (also here): the same with a port heat after b
 * (local 2 = T [K]; the internal unknowns move up by one); the gap law's
 * mu is the viscosity at T_ref and follows T (thermal_visc.h), and
 * F[heat] = -(p_a - p_b) Q hands the dissipated power to the thermal node.
 * See docs/components/shim_stack.md and docs/components/shim_stack_thermal.md.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "dm_component.h"
#include "flow_law.h"
#include "stack.h"
#include "stack_fe.h"
#include "thermal_visc.h"

enum {
  SHIM_DISCS,
  SHIM_R_CLAMP,
  SHIM_R_PORT,
  SHIM_R_SEAT,
  SHIM_H_PRE,
  SHIM_Y_MAX,
  SHIM_E,
  SHIM_NU,
  SHIM_A_PORT,
  SHIM_CD_PORT,
  SHIM_CD_GAP,
  SHIM_A_LEAK,
  SHIM_RHO,
  SHIM_MU,
  SHIM_RE_GAP,
  SHIM_MU_F,
  SHIM_X_PRESL,
  SHIM_M_EFF,
  SHIM_C_EFF,
  SHIM_DP_SMOOTH,
  SHIM_T_RATE,
  SHIM_TAU_OPEN,
  SHIM_TAU_CLOSE,
  SHIM_NPARAMS
};

enum {
  SHIM_PA,
  SHIM_PB,
  SHIM_PS,
  SHIM_PE,
  SHIM_PF,
  SHIM_PR,
  SHIM_X,
  SHIM_V,
  SHIM_N
};

static const double shim_pi = 3.14159265358979323846;
/* Time constant of the unused lift states in the quasi-static mode [s]. */
static const double shim_tau = 1e-3;
/* The seat and the stop of the dynamic mode are this many times stiffer
 * than the stack just after opening. */
static const double shim_seat_factor = 100.0;
/* A reversal of the sliding direction is an event once the load rate
 * opposes the present direction by more than this fraction of the kink
 * half-width
 * per second (hysteresis against chattering at rest). */
static const double shim_rate_th = 0.1;
/* Automatic kink half-width: this fraction of the opening pressure, at
 * least shim_w_min [Pa]. */
static const double shim_w_rel = 0.01;
static const double shim_w_min = 1e4;
/* The lag's time constant turns from tau_close to tau_open over this
 * lift difference L(p_e) - x [m] (smooth, so that Newton sees no kink). */
static const double shim_lag_w = 1e-6;

static const dm_port_def shim_ports[] = {
    {"a", DM_HYDRAULIC, 0u,
     "upstream (port) side: the pressure here opens the stack"},
    {"b", DM_HYDRAULIC, 0u, "downstream side, behind the discs"},
};

/* The table of both types (shim_stack_thermal appends its own). */
#define SHIM_PARAMS                                                            \
  {"discs",                                                                    \
   "1",                                                                        \
   0.0,                                                                        \
   0.0,                                                                        \
   0.0,                                                                        \
   "the disc stack, front disc (facing the ports) first: diameter x "          \
   "thickness in mm, *n repeats, e.g. \"17.6x0.15*5,17.6x0.20,17.6x0.25\"; "   \
   "a disc no larger than the clamp is a spacer",                              \
   DM_PARAM_TEXT,                                                              \
   DM_PARAM_REQUIRED},                                                         \
      DM_REAL_REQ_POS(                                                         \
          "r_clamp", "m",                                                      \
          "clamp radius [m]: the discs are fixed inside it (hub / "            \
          "backup washer)"),                                                   \
      DM_REAL("r_port", "m", 0.0, 0.0, HUGE_VAL,                               \
              "opening radius [m]: the pressure acts on r_port..r_seat; 0: "   \
              "from the port area by thesis Eq. 3.18, r_port = sqrt(r_seat^2 " \
              "- A_port/pi)"),                                                 \
      DM_REAL("r_seat", "m", 0.0, 0.0, HUGE_VAL,                               \
              "seat (land) radius [m], where the lift opens the gap; 0: the "  \
              "front disc's rim"),                                             \
      DM_REAL("h_pre", "m", 0.0, 0.0, HUGE_VAL,                                \
              "preload: height of the seat land above the clamp (hub-land "    \
              "height difference) [m]"),                                       \
      DM_REAL("y_max", "m", 0.0, 0.0, HUGE_VAL,                                \
              "stop: largest lift at the seat [m]; 0: no stop"),               \
      DM_REAL_POS("E", "Pa", 210e9, "Young's modulus of the discs [Pa]"),      \
      {"nu",          "1",                                                     \
       0.3,           -1.0,                                                    \
       0.49,          "Poisson's ratio of the discs [1]",                      \
       DM_PARAM_REAL, DM_PARAM_MIN_OPEN},                                      \
      DM_REAL_REQ_POS("A_port", "m^2",                                         \
                      "total flow area of the ports in series with the gap "   \
                      "[m^2] (thesis Eq. 3.13)"),                              \
      {"Cd_port",     "1",                                                     \
       0.7,           0.0,                                                     \
       1.0,           "discharge coefficient of the ports [1]",                \
       DM_PARAM_REAL, DM_PARAM_MIN_OPEN},                                      \
      {"Cd_gap",                                                               \
       "1",                                                                    \
       0.7,                                                                    \
       0.0,                                                                    \
       1.0,                                                                    \
       "discharge coefficient of the lift gap [1] (thesis Eq. 3.12)",          \
       DM_PARAM_REAL,                                                          \
       DM_PARAM_MIN_OPEN},                                                     \
      DM_REAL_POS("A_leak", "m^2", 1e-9,                                       \
                  "leakage area of the closed valve [m^2]: keeps the gap law " \
                  "smooth on the seat"),                                       \
      DM_REAL_POS("rho", "kg/m^3", 860.0, "oil density [kg/m^3]"),             \
      DM_REAL_POS(                                                             \
          "mu", "Pa*s", 0.017,                                                 \
          "dynamic viscosity of the oil [Pa*s] (shim_stack_thermal: at "       \
          "T_ref)"),                                                           \
      DM_REAL_POS("Re_gap", "1", 12.0,                                         \
                  "critical Reynolds number of the lift gap [1], on the "      \
                  "hydraulic diameter sqrt(4 A / pi) of its area"),            \
      DM_REAL("mu_f", "1", 0.0, 0.0, 2.0,                                      \
              "friction coefficient between discs [1]; 0: frictionless (the "  \
              "paper fits 0.25)"),                                             \
      DM_REAL_POS(                                                             \
          "x_presl", "m", 0.5e-6,                                              \
          "presliding distance of the disc contacts [m]: the slip over "       \
          "which friction builds up after a reversal (Dahl)"),                 \
      DM_REAL(                                                                 \
          "m_eff", "kg", 0.0, 0.0, HUGE_VAL,                                   \
          "effective moving mass of the discs [kg]; 0: quasi-static lift"),    \
      DM_REAL("c_eff", "N*s/m", 0.0, 0.0, HUGE_VAL,                            \
              "damping of the disc motion [N*s/m] (with m_eff > 0)"),          \
      DM_REAL("dp_smooth", "Pa", 0.0, 0.0, HUGE_VAL,                           \
              "half-width over which the kinks of the lift law (opening, "     \
              "contacts, stop) are rounded [Pa]; 0: 1 % of the opening "       \
              "pressure, at least 0.1 bar"),                                   \
      DM_REAL_POS(                                                             \
          "t_rate", "s", 1e-5,                                                 \
          "time constant of the filter that gives the sliding rate of "        \
          "the discs [s]: friction follows the stack's motion with this "      \
          "lag; keep it far below the time scales of the excitation"),         \
      DM_REAL("tau_open", "s", 0.0, 0.0, HUGE_VAL,                             \
              "time constant of the lift following its quasi-static value "    \
              "while opening [s]; 0 (with tau_close 0): no lag"),              \
      DM_REAL("tau_close", "s", 0.0, 0.0, HUGE_VAL,                            \
              "time constant of the lift while closing [s] (the squeeze "      \
              "film under the discs makes it the slower one)")

static const dm_param_def shim_params[] = {SHIM_PARAMS};

/* shim_stack_fe: the discretized discs (stack_fe.h) after the common
 * table. */
enum {
  SHIM_N_ELEM = SHIM_NPARAMS,
  SHIM_MEMBRANE,
  SHIM_DP_MAX,
  SHIM_FE_NPARAMS
};

static const dm_param_def shim_fe_params[] = {
    SHIM_PARAMS,
    {"n_elem", "1", 16.0, 2.0, 256.0,
     "plate elements over the largest disc's free span (clamp to rim); the "
     "load, seat and rim radii are nodes",
     DM_PARAM_REAL, DM_PARAM_INTEGER},
    {"membrane", "1", 1.0, 0.0, 1.0,
     "1: von Karman membrane stretching of every disc (stiffens once the "
     "deflection nears the thickness); 0: bending only",
     DM_PARAM_REAL, DM_PARAM_INTEGER},
    DM_REAL_POS("dp_max", "Pa", 300e5,
                "the stack's path is traced from 0 to this pressure "
                "difference [Pa]; beyond it the lift law goes on with its "
                "last slope"),
};
_Static_assert(sizeof shim_fe_params / sizeof shim_fe_params[0] ==
                   SHIM_FE_NPARAMS,
               "shim_stack_fe parameter table out of step with its enum");
_Static_assert(sizeof shim_params / sizeof shim_params[0] == SHIM_NPARAMS,
               "shim_stack parameter table out of step with its enum");

static const dm_var_def shim_vars[] = {
    {"p_surf", "Pa", 0, 1e5,
     "pressure at the valve surface, between the ports and the gap"},
    {"p_el", "Pa", 0, 1e5,
     "elastic pressure: holds the stack's present shape without friction"},
    {"p_fric", "Pa", 1, 1e5,
     "friction pressure: disc friction referred to the loaded annulus"},
    {"p_rate", "Pa", 1, 1e5,
     "the elastic pressure through a first-order filter (t_rate): its rate "
     "drives the sliding of the discs"},
    {"x", "m", 1, 1e-4, "lift (disc dynamics or lag only, else 0)"},
    {"v", "m/s", 1, 1e-2, "lift rate (disc dynamics only, else 0)"},
};

#define SHIM_OUTPUTS                                                           \
  {"Q", "m^3/s", "flow from a to b, mass flow / rho_ref"},                     \
      {"dp", "Pa", "pressure drop p_a - p_b"},                                 \
      {"lift", "m", "lift of the front disc at the seat"},                     \
      {"p_surf", "Pa", "pressure at the valve surface"},                       \
      {"F_friction", "N",                                                      \
       "disc friction as a force on the lift (friction pressure times the "    \
       "effective area)"},                                                     \
      {"p_friction", "Pa", "friction pressure"},                               \
      {"p_elastic", "Pa", "elastic pressure"},                                 \
      {"N_discs", "N", "sum of the contact forces between discs"},             \
      {"v", "m/s", "lift rate"}, {                                             \
    "V_swept", "m^3",                                                          \
        "volume swept by the loaded face since dp = 0, at the elastic "        \
        "pressure (friction work is the integral of p_friction dV_swept)"      \
  }

static const dm_output_def shim_outputs[] = {SHIM_OUTPUTS, DM_FLOW_QV_OUTPUT};
/* The rows of SHIM_OUTPUTS (shim_output_mu), before the thermal and Qv. */
enum { SHIM_NOUT = 10 };
_Static_assert(sizeof shim_outputs / sizeof shim_outputs[0] == SHIM_NOUT + 1,
               "shim_stack output table out of step with SHIM_NOUT");

/* A smoothed piecewise-linear function: the piece left of x[0] is
 * f0 + s0 (x - x[0]); at each x[k] the value jumps by jump[k] and the
 * slope by kink[k], rounded with the half-width w. Two roundings, with
 * u = x - x[k]:
 *  compact:    t = (u + w) / (2 w) clipped to [0, 1],
 *              step H(u) = t^3 (10 - 15 t + 6 t^2)  (C2, exactly 0 or 1
 *              outside -w..w), ramp sp(u) = 2 w t^4 (5/2 - 3 t + t^2)
 *              (its integral: exactly 0 or u outside);
 *  hyperbolic: r = sqrt(u^2 + w^2), H(u) = (1 + u/r)/2, sp(u) = (u + r)/2
 *              (C-infinity; sp(u) ~ w^2 / (4 |u|) far below the kink).
 * H is monotone, so a continuous function whose pieces all rise rises. */
typedef struct shim_pw {
  int n;
  int hyperbolic; /* 1: hyperbolic rounding, 0: compact */
  double w, f0, s0;
  double x[DM_STACK_MAX_SEGS + 1];
  double jump[DM_STACK_MAX_SEGS + 1];
  double kink[DM_STACK_MAX_SEGS + 1];
} shim_pw;

typedef struct shim_data {
  shim_pw lift; /* L(p_e) [m] */
  shim_pw phi;  /* friction bound Phi(p_e) [Pa] */
  shim_pw slip; /* slip rate s(p_e) [m/Pa] */
  shim_pw ntot; /* normal load between the discs [N] */
  shim_pw pel;  /* P(x) [Pa], dynamic mode */
  shim_pw vol;  /* swept volume of the loaded face V(p_e) [m^3] */
  double A_eff, D_seat, p_open;
  double w; /* kink half-width in use [Pa] */
  int dynamic;
  int lag;   /* tau_open, tau_close > 0: the lift lags L(p_e) */
  int sigma; /* sliding direction: +1 opening, -1 closing (discrete) */
} shim_data;

static double shim_pw_eval(const shim_pw *f, double x, double *dfdx) {
  double v = f->n ? f->f0 + f->s0 * (x - f->x[0]) : f->f0;
  double d = f->n ? f->s0 : 0.0;
  const double w = f->w;
  for (int k = 0; k < f->n; k++) {
    const double u = x - f->x[k];
    if (f->hyperbolic) {
      /* below the kink in the cancellation-free forms
       * (u + r) = w^2 / (r - u) */
      const double r = sqrt(u * u + w * w);
      const double up = u >= 0.0 ? u + r : w * w / (r - u);
      const double H = 0.5 * up / r;
      v += f->jump[k] * H + f->kink[k] * 0.5 * up;
      d += f->jump[k] * 0.5 * w * w / (r * r * r) + f->kink[k] * H;
      continue;
    }
    if (u <= -w)
      continue;
    if (u >= w) {
      v += f->jump[k] + f->kink[k] * u;
      d += f->kink[k];
      continue;
    }
    const double t = (u + w) / (2.0 * w), t2 = t * t;
    const double H = t2 * t * (10.0 + t * (-15.0 + 6.0 * t));
    const double dH = 30.0 * t2 * (1.0 - t) * (1.0 - t) / (2.0 * w);
    const double sp = 2.0 * w * t2 * t2 * (2.5 + t * (-3.0 + t));
    v += f->jump[k] * H + f->kink[k] * sp;
    d += f->jump[k] * dH + f->kink[k] * H;
  }
  if (dfdx)
    *dfdx = d;
  return v;
}

/* Appends a breakpoint where the function changes from the linear piece
 * (fa, sa) to (fb, sb), both given as value and slope at x. */
static void shim_pw_add(shim_pw *f, double x, double fa, double sa, double fb,
                        double sb) {
  f->x[f->n] = x;
  f->jump[f->n] = fb - fa;
  f->kink[f->n] = sb - sa;
  f->n++;
}

/* The gap's orifice law at viscosity mu. */
static dm_orifice_law shim_law(const double *p, double mu) {
  return (dm_orifice_law){.Cd = p[SHIM_CD_GAP],
                          .rho = p[SHIM_RHO],
                          .mu = mu,
                          .Re_cr = p[SHIM_RE_GAP]};
}

/* Per segment of the stack: friction bound (value at p0, slope) and the
 * largest slip rate; zero where the seat or the stop holds the rim. */
static void shim_seg_friction(const dm_stack *s, int k, double mu, double *phi0,
                              double *phi1, double *slip) {
  const dm_stack_seg *sg = &s->seg[k];
  *phi0 = *phi1 = *slip = 0.0;
  int held = sg->on[s->i_seat] || (s->i_stop >= 0 && sg->on[s->i_stop]);
  if (held || !(sg->dV > 0.0))
    return;
  for (int m = 0; m < s->n_con; m++) {
    if (s->con[m].kind != DM_STACK_CONTACT || !sg->on[m])
      continue;
    double a = fabs(sg->ds[m]);
    *phi0 += mu * sg->lam0[m] * a / sg->dV;
    *phi1 += mu * sg->dlam[m] * a / sg->dV;
    *slip = fmax(*slip, a);
  }
}

static double shim_seg_normal(const dm_stack *s, int k, double *slope) {
  const dm_stack_seg *sg = &s->seg[k];
  double n0 = 0.0, n1 = 0.0;
  for (int m = 0; m < s->n_con; m++)
    if (s->con[m].kind == DM_STACK_CONTACT) {
      n0 += sg->lam0[m];
      n1 += sg->dlam[m];
    }
  *slope = n1;
  return n0;
}

/* The smoothed functions of the stack, from its exact piecewise-linear
 * solution. */
static int shim_tables(shim_data *d, const dm_stack *s, const double *p,
                       dm_error *err) {
  const double mu = p[SHIM_MU_F];
  const double w = p[SHIM_DP_SMOOTH] > 0.0
                       ? p[SHIM_DP_SMOOTH]
                       : fmax(shim_w_min, shim_w_rel * s->p_open);
  d->w = w;
  memset(&d->lift, 0, sizeof d->lift);
  memset(&d->phi, 0, sizeof d->phi);
  memset(&d->slip, 0, sizeof d->slip);
  memset(&d->ntot, 0, sizeof d->ntot);
  memset(&d->pel, 0, sizeof d->pel);
  d->lift.w = d->phi.w = d->slip.w = d->ntot.w = w;
  /* the lift fades out below the opening (a disc resting lightly on its
   * seat passes more than one pressed hard): no corner where the gap
   * hands over to the leakage */
  d->lift.hyperbolic = 1;
  double ya = 0.0, sa = 0.0, fa = 0.0, fsa = 0.0, la = 0.0;
  double n1, n0 = shim_seg_normal(s, 0, &n1);
  d->ntot.f0 = n0; /* below dp = 0: the state at dp = 0 */
  double na = n0, nsa = 0.0, va = 0.0, vsa = 0.0;
  memset(&d->vol, 0, sizeof d->vol);
  d->vol.w = w;
  for (int k = 0; k < s->n_seg; k++) {
    const dm_stack_seg *sg = &s->seg[k];
    const double x = sg->p0;
    shim_pw_add(&d->vol, x, va, vsa, va, sg->dV);
    /* lift: continuous, non-decreasing; round-off kept out */
    double dy = sg->dy > 0.0 ? sg->dy : 0.0;
    shim_pw_add(&d->lift, x, ya, sa, ya, dy);
    double phi0, phi1, slip;
    shim_seg_friction(s, k, mu, &phi0, &phi1, &slip);
    shim_pw_add(&d->phi, x, fa, fsa, phi0, phi1);
    shim_pw_add(&d->slip, x, la, 0.0, slip, 0.0);
    n0 = shim_seg_normal(s, k, &n1);
    shim_pw_add(&d->ntot, x, na, nsa, n0, n1);
    if (k + 1 < s->n_seg) {
      const double len = s->seg[k + 1].p0 - x;
      ya += dy * len;
      fa = phi0 + phi1 * len;
      na = n0 + n1 * len;
      va += sg->dV * len;
    }
    vsa = sg->dV;
    sa = dy;
    fsa = phi1;
    la = slip;
    nsa = n1;
  }
  /* P(x) for the disc dynamics: the inverse of the lift law between seat
   * and stop, with stiff linear seat and stop beyond. */
  d->A_eff = s->A_eff;
  int first = -1;
  for (int k = 0; k < s->n_seg && first < 0; k++)
    if (!s->seg[k].on[s->i_seat] && s->seg[k].dy > 0.0)
      first = k;
  if (first < 0 || !(d->A_eff > 0.0))
    return dm_error_set(err, DM_EINPUT,
                        "the stack has no range in which it lifts");
  const double k_open = 1.0 / s->seg[first].dy;
  d->pel.w = w * s->seg[first].dy;
  d->pel.f0 = s->p_open;
  d->pel.s0 = shim_seat_factor * k_open;
  double slope = d->pel.s0, val = s->p_open, yk = 0.0;
  for (int k = first; k < s->n_seg; k++) {
    const dm_stack_seg *sg = &s->seg[k];
    int stop = s->i_stop >= 0 && sg->on[s->i_stop];
    if (sg->on[s->i_seat])
      break;
    double ns = stop           ? shim_seat_factor * k_open
                : sg->dy > 0.0 ? 1.0 / sg->dy
                               : slope;
    double y0 = fmax(sg->y0, yk);
    val += slope * (y0 - yk);
    shim_pw_add(&d->pel, y0, val, slope, val, ns);
    slope = ns;
    yk = y0;
    if (stop)
      break;
  }
  return DM_OK;
}

/* The smoothed functions of the discretized stack, piecewise linear
 * through its traced path (the kinks at the samples rounded like those of
 * the force method's law). Friction acts at every contact, the seat land
 * included, seated or not. */
static int shim_tables_fe(shim_data *d, const dm_stackfe_path *P,
                          const double *p, dm_error *err) {
  const double mu = p[SHIM_MU_F];
  const double w = p[SHIM_DP_SMOOTH] > 0.0
                       ? p[SHIM_DP_SMOOTH]
                       : fmax(shim_w_min, shim_w_rel * P->p_open);
  shim_pw *f[5] = {&d->lift, &d->phi, &d->slip, &d->ntot, &d->vol};
  for (int i = 0; i < 5; i++) {
    memset(f[i], 0, sizeof *f[i]);
    f[i]->w = w;
  }
  memset(&d->pel, 0, sizeof d->pel);
  d->w = w;
  d->lift.hyperbolic = 1;
  const int n = P->n;
  double val[5], slope[5] = {0}, run[5], rs[5] = {0};
  for (int k = 0; k < n; k++) {
    const dm_stackfe_point *q = &P->pt[k], *q1 = &P->pt[k + (k + 1 < n)];
    const double v[5] = {q->lift, mu * q->phi_mu, q->slip, q->N_discs,
                         q->V - P->pt[0].V};
    const double v1[5] = {q1->lift, mu * q1->phi_mu, q1->slip, q1->N_discs,
                          q1->V - P->pt[0].V};
    const double len = q1->dp - q->dp;
    for (int i = 0; i < 5; i++) {
      if (k == 0) {
        f[i]->f0 = v[i];
        run[i] = v[i];
      }
      /* the last piece goes on with the rate at its end */
      slope[i] = len > 0.0 ? (v1[i] - v[i]) / len
                 : i == 0  ? q->dlift
                 : i == 4  ? q->dV
                           : 0.0;
      val[i] = v[i];
    }
    if (slope[0] < 0.0) /* the lift never falls: round-off kept out */
      slope[0] = 0.0;
    for (int i = 0; i < 5; i++) {
      shim_pw_add(f[i], q->dp, run[i], rs[i], val[i], slope[i]);
      run[i] = val[i] + slope[i] * len;
      rs[i] = slope[i];
    }
  }
  /* effective area just after the opening, and P(x) for the disc
   * dynamics: the inverse of the lift law above the opening */
  int first = -1;
  for (int k = 0; k + 1 < n && first < 0; k++)
    if (P->pt[k].dp >= P->p_open && P->pt[k + 1].lift > P->pt[k].lift)
      first = k;
  if (first < 0)
    return dm_error_set(err, DM_EINPUT,
                        "the stack has no range in which it lifts");
  const dm_stackfe_point *o = &P->pt[first], *o1 = &P->pt[first + 1];
  const double dy0 = (o1->lift - o->lift) / (o1->dp - o->dp);
  d->A_eff = (o1->V - o->V) / (o1->lift - o->lift);
  const double k_open = 1.0 / dy0, k_max = shim_seat_factor * k_open;
  d->pel.w = w * dy0;
  d->pel.f0 = o->dp;
  d->pel.s0 = k_max;
  double sl = k_max, pv = o->dp, yk = o->lift;
  for (int k = first; k + 1 < n; k++) {
    const dm_stackfe_point *q = &P->pt[k], *q1 = &P->pt[k + 1];
    const double dy = (q1->lift - q->lift) / (q1->dp - q->dp);
    const double ns = dy > 1.0 / k_max ? 1.0 / dy : k_max;
    const double y0 = fmax(q->lift, yk);
    pv += sl * (y0 - yk);
    shim_pw_add(&d->pel, y0, pv, sl, pv, ns);
    sl = ns;
    yk = y0;
  }
  return DM_OK;
}

/* Local index of base unknown k in a type whose heat port (if any) sits at
 * local 2: off = 0 (shim_stack) or 1 (shim_stack_thermal). */
static int shim_idx(int k, int off) { return k < SHIM_PS ? k : k + off; }

/* Everything but the pattern's heat entries; off as in shim_idx. */
static int shim_setup_off(dm_instance *inst, dm_builder *b, int off, int fe,
                          dm_error *err) {
  const double *p = inst->p;
  shim_data *d = inst->data;
  dm_stack_geom g;
  memset(&g, 0, sizeof g);
  int rc =
      dm_stack_parse_discs(inst->text ? inst->text[SHIM_DISCS] : NULL, &g, err);
  if (rc)
    return dm_error_prefix(err, "parameter discs: ");
  for (int k = SHIM_R_CLAMP; k < SHIM_NPARAMS; k++)
    if (!isfinite(p[k]))
      return dm_error_set(err, DM_EINPUT, "parameter %s must be finite",
                          shim_params[k].name);
  g.r_clamp = p[SHIM_R_CLAMP];
  g.r_seat = p[SHIM_R_SEAT] > 0.0 ? p[SHIM_R_SEAT] : 0.5 * g.d[0];
  if (!(g.r_seat > g.r_clamp && g.r_seat <= 0.5 * g.d[0] * (1 + 1e-12)))
    return dm_error_set(err, DM_EINPUT,
                        "parameter r_seat: the seat radius %g mm must lie "
                        "between r_clamp = %g mm and the front disc's rim "
                        "%g mm",
                        g.r_seat * 1e3, g.r_clamp * 1e3, 0.5e3 * g.d[0]);
  if (p[SHIM_R_PORT] > 0.0) {
    g.r_port = p[SHIM_R_PORT];
  } else {
    /* Eq. 3.18: the annulus r_port..r_seat has the area of the ports. */
    double r2 = g.r_seat * g.r_seat - p[SHIM_A_PORT] / shim_pi;
    if (!(r2 >= g.r_clamp * g.r_clamp))
      return dm_error_set(
          err, DM_EINPUT,
          "parameter A_port: %g mm^2 is more than the "
          "annulus between clamp and seat (%g mm^2), so "
          "Eq. 3.18 gives no opening radius; give r_port",
          p[SHIM_A_PORT] * 1e6,
          shim_pi * (g.r_seat * g.r_seat - g.r_clamp * g.r_clamp) * 1e6);
    g.r_port = sqrt(r2);
  }
  g.preload = p[SHIM_H_PRE];
  g.y_max = p[SHIM_Y_MAX];
  g.E = p[SHIM_E];
  g.nu = p[SHIM_NU];
  if (fe) {
    const dm_stackfe_opt o = {.n_elem = (int)p[SHIM_N_ELEM],
                              .membrane = p[SHIM_MEMBRANE] > 0.0,
                              .k_contact = 0.0};
    dm_stackfe_path *path = malloc(sizeof *path);
    if (!path)
      return dm_error_set(err, DM_ENOMEM, "out of memory");
    /* samples closer than the kink rounding would add nothing */
    rc = dm_stackfe_path_new(
        &g, &o, p[SHIM_DP_MAX],
        p[SHIM_DP_SMOOTH] > 0.0 ? p[SHIM_DP_SMOOTH] : shim_w_min, path, err);
    if (!rc)
      rc = shim_tables_fe(d, path, p, err);
    d->p_open = path->p_open;
    free(path);
  } else {
    dm_stack *s;
    if ((rc = dm_stack_new(&g, &s, err)))
      return rc;
    rc = shim_tables(d, s, p, err);
    d->p_open = s->p_open;
    dm_stack_free(s);
  }
  d->D_seat = 2.0 * g.r_seat;
  if (rc)
    return rc;
  d->dynamic = p[SHIM_M_EFF] > 0.0;
  if (!d->dynamic && p[SHIM_C_EFF] > 0.0)
    return dm_error_set(err, DM_EINPUT,
                        "parameter c_eff needs a moving mass m_eff > 0");
  d->lag = p[SHIM_TAU_OPEN] > 0.0 || p[SHIM_TAU_CLOSE] > 0.0;
  if (d->lag && !(p[SHIM_TAU_OPEN] > 0.0 && p[SHIM_TAU_CLOSE] > 0.0))
    return dm_error_set(err, DM_EINPUT,
                        "parameters tau_open and tau_close: both > 0 for a "
                        "lagging lift, or both 0");
  if (d->lag && d->dynamic)
    return dm_error_set(err, DM_EINPUT,
                        "parameters tau_open/tau_close and m_eff: a lagging "
                        "lift or disc dynamics, not both");

  static const int qs[][2] = {{0, 1}, {0, 2}, {0, 3}, {1, 1}, {1, 2}, {1, 3},
                              {2, 0}, {2, 1}, {2, 2}, {2, 3}, {3, 1}, {3, 2},
                              {3, 3}, {3, 4}, {4, 3}, {4, 4}, {4, 5}, {5, 3},
                              {5, 5}, {6, 6}, {7, 7}};
  static const int dy[][2] = {{0, 1}, {0, 2}, {0, 3}, {1, 1}, {1, 2}, {1, 3},
                              {2, 0}, {2, 1}, {2, 2}, {2, 3}, {3, 3}, {3, 6},
                              {4, 3}, {4, 4}, {4, 5}, {5, 3}, {5, 5}, {6, 6},
                              {6, 7}, {7, 1}, {7, 2}, {7, 3}, {7, 4}, {7, 7}};
  static const int lg[][2] = {{0, 1}, {0, 2}, {0, 6}, {1, 1}, {1, 2}, {1, 6},
                              {2, 0}, {2, 1}, {2, 2}, {2, 6}, {3, 1}, {3, 2},
                              {3, 3}, {3, 4}, {4, 3}, {4, 4}, {4, 5}, {5, 3},
                              {5, 5}, {6, 3}, {6, 6}, {7, 7}};
  const int(*pat)[2] = d->dynamic ? dy : d->lag ? lg : qs;
  size_t np = d->dynamic ? sizeof dy / sizeof dy[0]
              : d->lag   ? sizeof lg / sizeof lg[0]
                         : sizeof qs / sizeof qs[0];
  for (size_t k = 0; k < np; k++)
    if ((rc = dm_builder_depends(b, shim_idx(pat[k][0], off),
                                 shim_idx(pat[k][1], off))))
      return dm_error_set(err, rc, "cannot declare Jacobian entry (%d,%d)",
                          pat[k][0], pat[k][1]);
  return DM_OK;
}

static int shim_setup(dm_instance *inst, dm_builder *b, dm_error *err) {
  return shim_setup_off(inst, b, 0, 0, err);
}

/* x with P(x) = pe (P is increasing), by bisection. */
static double shim_pel_inverse(const shim_data *d, double pe) {
  double lo = -1e-3, hi = 1e-2;
  for (int it = 0; it < 200; it++) {
    double mid = 0.5 * (lo + hi);
    if (shim_pw_eval(&d->pel, mid, NULL) < pe)
      lo = mid;
    else
      hi = mid;
  }
  return 0.5 * (lo + hi);
}

static int shim_init(dm_instance *inst, double t0, double *y, double *yp,
                     dm_error *err) {
  shim_data *d = inst->data;
  (void)t0;
  (void)err;
  y[SHIM_PS] = y[SHIM_PA];
  y[SHIM_PE] = y[SHIM_PA] - y[SHIM_PB];
  y[SHIM_PF] = 0.0;
  y[SHIM_PR] = y[SHIM_PE];
  y[SHIM_X] = d->dynamic ? shim_pel_inverse(d, y[SHIM_PE])
              : d->lag   ? shim_pw_eval(&d->lift, y[SHIM_PE], NULL)
                         : 0.0;
  y[SHIM_V] = 0.0;
  d->sigma = 1; /* the stack is first loaded */
  for (int k = SHIM_PS; k < SHIM_N; k++)
    yp[k] = 0.0;
  return DM_OK;
}

/* Everything the residual and the Jacobian share. */
typedef struct shim_eval {
  double Qg, gg, gA; /* gap flow, dQ/d(p_s - p_b), dQ/dA */
  double gmu;        /* dQ/dmu */
  double r, dr;      /* share of the drop across the gap, dr/dA */
  double L, dL;      /* quasi-static lift L(p_e) and dL/dp_e */
  double x;          /* the gap's lift: L, or the lagging state */
  double tau, dtau;  /* lag: tau(d) and dtau/dd */
  double phi, dphi;  /* friction bound */
  double sl, dsl;    /* slip rate per Pa */
  double sigma;      /* sliding direction */
  double P, dP;      /* dynamic: P(x) */
  double delta;
} shim_eval;

/* At viscosity mu of the oil in the gap. */
static void shim_compute(const dm_instance *inst, const dm_eval *ev, double mu,
                         shim_eval *e) {
  const double *p = inst->p, *y = ev->y;
  const shim_data *d = inst->data;
  const dm_orifice_law gap = shim_law(p, mu);
  e->L = shim_pw_eval(&d->lift, y[SHIM_PE], &e->dL);
  e->x = d->lag ? y[SHIM_X] : e->L;
  e->tau = e->dtau = 0.0;
  if (d->lag) {
    const double th = tanh((e->L - e->x) / shim_lag_w);
    const double h = 0.5 * (p[SHIM_TAU_OPEN] - p[SHIM_TAU_CLOSE]);
    e->tau = 0.5 * (p[SHIM_TAU_OPEN] + p[SHIM_TAU_CLOSE]) + h * th;
    e->dtau = h * (1.0 - th * th) / shim_lag_w;
  }
  const double A = shim_pi * d->D_seat * e->x + p[SHIM_A_LEAK];
  e->Qg = dm_orifice_flow_mu(&gap, A, y[SHIM_PS] - y[SHIM_PB], &e->gg, &e->gA,
                             &e->gmu);
  /* Eqs. 3.12 = 3.13: (Cp Ap)^2 (p_a - p_s) = (Cg A)^2 (p_s - p_b) */
  const double cp = p[SHIM_CD_PORT] * p[SHIM_A_PORT], cg = p[SHIM_CD_GAP] * A;
  const double sum = cp * cp + cg * cg;
  e->r = cp * cp / sum;
  e->dr = -2.0 * cp * cp * cg * p[SHIM_CD_GAP] / (sum * sum);
  e->phi = shim_pw_eval(&d->phi, y[SHIM_PE], &e->dphi);
  e->sl = shim_pw_eval(&d->slip, y[SHIM_PE], &e->dsl);
  e->delta = p[SHIM_X_PRESL];
  e->sigma = d->sigma < 0 ? -1.0 : 1.0;
  if (d->dynamic)
    e->P = shim_pw_eval(&d->pel, y[SHIM_X], &e->dP);
  else
    e->P = e->dP = 0.0;
}

static int shim_residual_mu(dm_instance *inst, const dm_eval *ev, double mu,
                            double *F) {
  const double *p = inst->p, *y = ev->y, *yp = ev->yp;
  const shim_data *d = inst->data;
  shim_eval e;
  shim_compute(inst, ev, mu, &e);
  const double dpv = y[SHIM_PS] - y[SHIM_PB];
  F[SHIM_PA] = e.Qg;
  F[SHIM_PB] = -e.Qg;
  F[SHIM_PS] = dpv - e.r * (y[SHIM_PA] - y[SHIM_PB]);
  F[SHIM_PF] = e.delta * yp[SHIM_PF] -
               e.sl * yp[SHIM_PR] * (e.phi - e.sigma * y[SHIM_PF]);
  F[SHIM_PR] = p[SHIM_T_RATE] * yp[SHIM_PR] + y[SHIM_PR] - y[SHIM_PE];
  if (d->dynamic) {
    F[SHIM_PE] = y[SHIM_PE] - e.P;
    F[SHIM_X] = yp[SHIM_X] - y[SHIM_V];
    F[SHIM_V] = p[SHIM_M_EFF] * yp[SHIM_V] + p[SHIM_C_EFF] * y[SHIM_V] -
                d->A_eff * (dpv - y[SHIM_PF] - y[SHIM_PE]);
  } else {
    F[SHIM_PE] = y[SHIM_PE] - (dpv - y[SHIM_PF]);
    F[SHIM_X] = d->lag ? e.tau * yp[SHIM_X] - (e.L - y[SHIM_X])
                       : shim_tau * yp[SHIM_X] + y[SHIM_X];
    F[SHIM_V] = shim_tau * yp[SHIM_V] + y[SHIM_V];
  }
  for (int k = 0; k < SHIM_N; k++)
    if (!isfinite(F[k]))
      return 1;
  return 0;
}

static int shim_residual(dm_instance *inst, const dm_eval *ev, double *F) {
  return shim_residual_mu(inst, ev, inst->p[SHIM_MU], F);
}

static int shim_jacobian_mu(dm_instance *inst, const dm_eval *ev, double cj,
                            double mu, double *J) {
  const double *p = inst->p, *y = ev->y, *yp = ev->yp;
  const shim_data *d = inst->data;
  shim_eval e;
  shim_compute(inst, ev, mu, &e);
#define SJ(r, c) J[(r)*SHIM_N + (c)]
  /* the flow Q_g(p_s - p_b, A(x)) in at a and out at b, with the gap's
   * lift x = L(p_e), or the lagging state */
  const int ax = d->lag ? SHIM_X : SHIM_PE;
  const double dA_dx = shim_pi * d->D_seat * (d->lag ? 1.0 : e.dL);
  const double dQg_dx = e.gA * dA_dx;
  SJ(SHIM_PA, SHIM_PS) = e.gg;
  SJ(SHIM_PA, SHIM_PB) = -e.gg;
  SJ(SHIM_PA, ax) = dQg_dx;
  SJ(SHIM_PB, SHIM_PS) = -e.gg;
  SJ(SHIM_PB, SHIM_PB) = e.gg;
  SJ(SHIM_PB, ax) = -dQg_dx;
  /* the pressure split p_s - p_b = r(A) (p_a - p_b) */
  SJ(SHIM_PS, SHIM_PA) = -e.r;
  SJ(SHIM_PS, SHIM_PS) = 1.0;
  SJ(SHIM_PS, SHIM_PB) = -1.0 + e.r;
  SJ(SHIM_PS, ax) = -e.dr * dA_dx * (y[SHIM_PA] - y[SHIM_PB]);
  /* friction state: delta p_f' - sl(p_e) p_r' (phi(p_e) - sigma p_f) */
  const double prp = yp[SHIM_PR], g = e.phi - e.sigma * y[SHIM_PF];
  SJ(SHIM_PF, SHIM_PE) = -(e.dsl * g + e.sl * e.dphi) * prp;
  SJ(SHIM_PF, SHIM_PF) = e.sl * prp * e.sigma + cj * e.delta;
  SJ(SHIM_PF, SHIM_PR) = -cj * e.sl * g;
  /* rate filter */
  SJ(SHIM_PR, SHIM_PR) = cj * p[SHIM_T_RATE] + 1.0;
  SJ(SHIM_PR, SHIM_PE) = -1.0;
  if (d->dynamic) {
    SJ(SHIM_PE, SHIM_PE) = 1.0;
    SJ(SHIM_PE, SHIM_X) = -e.dP;
    SJ(SHIM_X, SHIM_X) = cj;
    SJ(SHIM_X, SHIM_V) = -1.0;
    SJ(SHIM_V, SHIM_V) = cj * p[SHIM_M_EFF] + p[SHIM_C_EFF];
    SJ(SHIM_V, SHIM_PS) = -d->A_eff;
    SJ(SHIM_V, SHIM_PB) = d->A_eff;
    SJ(SHIM_V, SHIM_PF) = d->A_eff;
    SJ(SHIM_V, SHIM_PE) = d->A_eff;
  } else {
    SJ(SHIM_PE, SHIM_PE) = 1.0;
    SJ(SHIM_PE, SHIM_PS) = -1.0;
    SJ(SHIM_PE, SHIM_PB) = 1.0;
    SJ(SHIM_PE, SHIM_PF) = 1.0;
    if (d->lag) { /* tau(d) x' - d, d = L(p_e) - x */
      const double xp = yp[SHIM_X];
      SJ(SHIM_X, SHIM_X) = cj * e.tau - e.dtau * xp + 1.0;
      SJ(SHIM_X, SHIM_PE) = (e.dtau * xp - 1.0) * e.dL;
    } else
      SJ(SHIM_X, SHIM_X) = cj * shim_tau + 1.0;
    SJ(SHIM_V, SHIM_V) = cj * shim_tau + 1.0;
  }
#undef SJ
  for (int k = 0; k < SHIM_N * SHIM_N; k++)
    if (!isfinite(J[k]))
      return 1;
  return 0;
}

static int shim_jacobian(dm_instance *inst, const dm_eval *ev, double cj,
                         double *J) {
  return shim_jacobian_mu(inst, ev, cj, inst->p[SHIM_MU], J);
}

/* The sliding direction reverses when the filtered elastic rate p_r' (the
 * discs slide at s p_r') opposes it by more than the threshold. Without
 * friction there is nothing to switch. */
static int shim_roots(dm_instance *inst, const dm_eval *ev, double *g) {
  const shim_data *d = inst->data;
  const double *p = inst->p, *yp = ev->yp;
  if (!(p[SHIM_MU_F] > 0.0)) {
    g[0] = 1.0;
    return 0;
  }
  const double rate = yp[SHIM_PR];
  g[0] = (d->sigma < 0 ? -rate : rate) + shim_rate_th * d->w;
  return 0;
}

static int shim_event(dm_instance *inst, const dm_eval *ev, const int *which,
                      dm_error *err) {
  shim_data *d = inst->data;
  (void)ev;
  (void)err;
  /* only a falling g is a reversal; a rising one (g recovering after the
   * re-initialization) changes nothing */
  if (which[0] >= 0)
    return 0;
  d->sigma = d->sigma < 0 ? 1 : -1;
  return 1;
}

static void shim_output_mu(dm_instance *inst, const dm_eval *ev, double mu,
                           double *out) {
  const shim_data *d = inst->data;
  const double *y = ev->y, *yp = ev->yp;
  shim_eval e;
  shim_compute(inst, ev, mu, &e);
  out[0] = e.Qg;
  out[1] = y[SHIM_PA] - y[SHIM_PB];
  out[2] = e.x;
  out[3] = y[SHIM_PS];
  out[4] = d->A_eff * y[SHIM_PF];
  out[5] = y[SHIM_PF];
  out[6] = y[SHIM_PE];
  out[7] = shim_pw_eval(&d->ntot, y[SHIM_PE], NULL);
  out[8] = d->dynamic ? y[SHIM_V] : d->lag ? yp[SHIM_X] : e.dL * yp[SHIM_PE];
  out[9] = shim_pw_eval(&d->vol, y[SHIM_PE], NULL);
}

static int shim_output(dm_instance *inst, const dm_eval *ev, double *out) {
  shim_output_mu(inst, ev, inst->p[SHIM_MU], out);
  out[SHIM_NOUT] = dm_flow_volume(out[0], ev->y[SHIM_PA], ev->y[SHIM_PB]);
  return 0;
}

#define SHIM_DOC                                                               \
  "Shim disc stack valve from its geometry: the discs (diameter x "            \
  "thickness), clamp, port and seat radii and the preload give, by "           \
  "annular plate theory and the force method with unilateral disc "            \
  "contacts, the lift as a function of the pressure difference; the "          \
  "flow passes the ports and the lift gap in series. Optional disc "           \
  "friction (Dahl, Coulomb coefficient mu_f) makes the opening and "           \
  "closing curves differ; optional disc mass makes the lift "                  \
  "dynamic. Q > 0 flows from a to b; reverse flow only leaks."

const dm_component_type dm_type_shim_stack = {
    .abi_version = DM_ABI_VERSION,
    .name = "shim_stack",
    .doc = SHIM_DOC,
    .ports = shim_ports,
    .n_ports = sizeof shim_ports / sizeof shim_ports[0],
    .params = shim_params,
    .n_params = SHIM_NPARAMS,
    .vars = shim_vars,
    .n_vars = sizeof shim_vars / sizeof shim_vars[0],
    .outputs = shim_outputs,
    .n_outputs = sizeof shim_outputs / sizeof shim_outputs[0],
    .instance_size = sizeof(shim_data),
    .setup = shim_setup,
    .init = shim_init,
    .residual = shim_residual,
    .jacobian = shim_jacobian,
    .output = shim_output,
    .n_roots = 1,
    .roots = shim_roots,
    .event = shim_event,
};

/* ---- shim_stack_fe: the same DAE on the discretized discs ---------------- */

static int shim_fe_setup(dm_instance *inst, dm_builder *b, dm_error *err) {
  return shim_setup_off(inst, b, 0, 1, err);
}

const dm_component_type dm_type_shim_stack_fe = {
    .abi_version = DM_ABI_VERSION,
    .name = "shim_stack_fe",
    .doc = "shim_stack with radially discretized discs: Kirchhoff annular "
           "plate elements (optional membrane stretching), contact wherever "
           "neighbouring discs meet over the radius, friction at every "
           "contact and at the seat land; the lift law and the friction "
           "bound from the traced frictionless path. " SHIM_DOC,
    .ports = shim_ports,
    .n_ports = sizeof shim_ports / sizeof shim_ports[0],
    .params = shim_fe_params,
    .n_params = SHIM_FE_NPARAMS,
    .vars = shim_vars,
    .n_vars = sizeof shim_vars / sizeof shim_vars[0],
    .outputs = shim_outputs,
    .n_outputs = sizeof shim_outputs / sizeof shim_outputs[0],
    .instance_size = sizeof(shim_data),
    .setup = shim_fe_setup,
    .init = shim_init,
    .residual = shim_residual,
    .jacobian = shim_jacobian,
    .output = shim_output,
    .n_roots = 1,
    .roots = shim_roots,
    .event = shim_event,
};

/* ---- shim_stack_thermal: the same with a heat port ---------------------- */

enum { SHIM_HEAT = 2, SHIM_NT = SHIM_N + 1 };

static const dm_port_def shim_thermal_ports[] = {
    {"a", DM_HYDRAULIC, 0u,
     "upstream (port) side: the pressure here opens the stack"},
    {"b", DM_HYDRAULIC, 0u, "downstream side, behind the discs"},
    DM_THERMAL_HEAT_PORT,
};

static const dm_param_def shim_thermal_params[] = {SHIM_PARAMS,
                                                   DM_THERMAL_VISC_PARAMS};
_Static_assert(sizeof shim_thermal_params / sizeof shim_thermal_params[0] ==
                   SHIM_NPARAMS + DM_TV_NPARAMS,
               "shim_stack_thermal parameter table out of step with its enum");

static const dm_output_def shim_thermal_outputs[] = {
    SHIM_OUTPUTS, DM_THERMAL_VISC_OUTPUTS, DM_FLOW_QV_OUTPUT};

/* The base's view of the thermal type's local unknowns (the heat port
 * taken out), in caller-owned arrays. */
static void shim_thermal_view(const dm_eval *ev, double *y, double *yp,
                              dm_eval *base) {
  for (int k = 0; k < SHIM_N; k++) {
    y[k] = ev->y[shim_idx(k, 1)];
    yp[k] = ev->yp[shim_idx(k, 1)];
  }
  base->t = ev->t;
  base->y = y;
  base->yp = yp;
}

static double shim_thermal_mu(const dm_instance *inst, double T,
                              double *dmu_dT) {
  return dm_thermal_visc_mu(inst->p + SHIM_NPARAMS, inst->p[SHIM_MU], T,
                            dmu_dT);
}

static int shim_thermal_setup(dm_instance *inst, dm_builder *b, dm_error *err) {
  int rc = dm_thermal_visc_check(inst->p + SHIM_NPARAMS, err);
  if (rc || (rc = shim_setup_off(inst, b, 1, 0, err)))
    return rc;
  /* the gap flow feels T; the heat row is -(p_a - p_b) Q(p_s - p_b, x, T)
   * with the gap's lift x = L(p_e) or the lagging state */
  const int lag = ((const shim_data *)inst->data)->lag;
  const int heat[][2] = {{SHIM_PA, SHIM_HEAT},
                         {SHIM_PB, SHIM_HEAT},
                         {SHIM_HEAT, SHIM_PA},
                         {SHIM_HEAT, SHIM_PB},
                         {SHIM_HEAT, SHIM_HEAT},
                         {SHIM_HEAT, shim_idx(SHIM_PS, 1)},
                         {SHIM_HEAT, shim_idx(lag ? SHIM_X : SHIM_PE, 1)}};
  return dm_builder_depends_list(b, heat, sizeof heat / sizeof heat[0], err);
}

static int shim_thermal_init(dm_instance *inst, double t0, double *y,
                             double *yp, dm_error *err) {
  double by[SHIM_N], byp[SHIM_N];
  for (int k = 0; k < SHIM_N; k++) {
    by[k] = y[shim_idx(k, 1)];
    byp[k] = yp[shim_idx(k, 1)];
  }
  const int rc = shim_init(inst, t0, by, byp, err);
  for (int k = 0; k < SHIM_N; k++) {
    y[shim_idx(k, 1)] = by[k];
    yp[shim_idx(k, 1)] = byp[k];
  }
  return rc;
}

static int shim_thermal_residual(dm_instance *inst, const dm_eval *ev,
                                 double *F) {
  double y[SHIM_N], yp[SHIM_N], Fb[SHIM_N];
  dm_eval be;
  shim_thermal_view(ev, y, yp, &be);
  const double mu = shim_thermal_mu(inst, ev->y[SHIM_HEAT], NULL);
  if (!isfinite(mu))
    return 1; /* at or below T_eta: IDA retries with a smaller step */
  const int rc = shim_residual_mu(inst, &be, mu, Fb);
  for (int k = 0; k < SHIM_N; k++)
    F[shim_idx(k, 1)] = Fb[k];
  F[SHIM_HEAT] = -(ev->y[SHIM_PA] - ev->y[SHIM_PB]) * Fb[SHIM_PA];
  return rc ? rc : (isfinite(F[SHIM_HEAT]) ? 0 : 1);
}

static int shim_thermal_jacobian(dm_instance *inst, const dm_eval *ev,
                                 double cj, double *J) {
  double y[SHIM_N], yp[SHIM_N], Jb[SHIM_N * SHIM_N] = {0};
  dm_eval be;
  shim_thermal_view(ev, y, yp, &be);
  double dmu;
  const double mu = shim_thermal_mu(inst, ev->y[SHIM_HEAT], &dmu);
  if (!isfinite(mu))
    return 1;
  const int rc = shim_jacobian_mu(inst, &be, cj, mu, Jb);
  for (int r = 0; r < SHIM_N; r++)
    for (int c = 0; c < SHIM_N; c++)
      J[shim_idx(r, 1) * SHIM_NT + shim_idx(c, 1)] = Jb[r * SHIM_N + c];
  shim_eval e;
  shim_compute(inst, &be, mu, &e);
  const shim_data *d = inst->data;
  const double dQ_dT = e.gmu * dmu;
  /* the gap's area follows x: L(p_e), or the lagging state */
  const double dQ_dx = e.gA * shim_pi * d->D_seat * (d->lag ? 1.0 : e.dL);
  const double dp = ev->y[SHIM_PA] - ev->y[SHIM_PB];
#define TJ(r, c) J[(r)*SHIM_NT + (c)]
  TJ(SHIM_PA, SHIM_HEAT) = dQ_dT;
  TJ(SHIM_PB, SHIM_HEAT) = -dQ_dT;
  /* F_heat = -dp Q_g(p_s - p_b, p_e, T) */
  TJ(SHIM_HEAT, SHIM_PA) = -e.Qg;
  TJ(SHIM_HEAT, SHIM_PB) = e.Qg + dp * e.gg;
  TJ(SHIM_HEAT, shim_idx(SHIM_PS, 1)) = -dp * e.gg;
  TJ(SHIM_HEAT, shim_idx(d->lag ? SHIM_X : SHIM_PE, 1)) = -dp * dQ_dx;
  TJ(SHIM_HEAT, SHIM_HEAT) = -dp * dQ_dT;
#undef TJ
  for (int k = 0; k < SHIM_NT * SHIM_NT; k++)
    if (!isfinite(J[k]))
      return 1;
  return rc;
}

static int shim_thermal_roots(dm_instance *inst, const dm_eval *ev, double *g) {
  double y[SHIM_N], yp[SHIM_N];
  dm_eval be;
  shim_thermal_view(ev, y, yp, &be);
  return shim_roots(inst, &be, g);
}

static int shim_thermal_event(dm_instance *inst, const dm_eval *ev,
                              const int *which, dm_error *err) {
  double y[SHIM_N], yp[SHIM_N];
  dm_eval be;
  shim_thermal_view(ev, y, yp, &be);
  return shim_event(inst, &be, which, err);
}

static int shim_thermal_output(dm_instance *inst, const dm_eval *ev,
                               double *out) {
  double y[SHIM_N], yp[SHIM_N];
  dm_eval be;
  shim_thermal_view(ev, y, yp, &be);
  const double mu = shim_thermal_mu(inst, ev->y[SHIM_HEAT], NULL);
  shim_output_mu(inst, &be, mu, out);
  const size_t nb = SHIM_NOUT;
  out[nb] = ev->y[SHIM_HEAT];
  out[nb + 1] = mu;
  out[nb + 2] = out[1] * out[0]; /* dp Q */
  out[nb + 3] = dm_flow_volume(out[0], be.y[SHIM_PA], be.y[SHIM_PB]);
  return 0;
}

const dm_component_type dm_type_shim_stack_thermal = {
    .abi_version = DM_ABI_VERSION,
    .name = "shim_stack_thermal",
    .doc = "shim_stack with a heat port: the viscosity of the gap flow "
           "follows the oil temperature at heat (Vogel law, mu at T_ref), "
           "and the dissipated power dp Q flows into the heat port's "
           "node. " SHIM_DOC,
    .ports = shim_thermal_ports,
    .n_ports = sizeof shim_thermal_ports / sizeof shim_thermal_ports[0],
    .params = shim_thermal_params,
    .n_params = sizeof shim_thermal_params / sizeof shim_thermal_params[0],
    .vars = shim_vars,
    .n_vars = sizeof shim_vars / sizeof shim_vars[0],
    .outputs = shim_thermal_outputs,
    .n_outputs = sizeof shim_thermal_outputs / sizeof shim_thermal_outputs[0],
    .instance_size = sizeof(shim_data),
    .setup = shim_thermal_setup,
    .init = shim_thermal_init,
    .residual = shim_thermal_residual,
    .jacobian = shim_thermal_jacobian,
    .output = shim_thermal_output,
    .n_roots = 1,
    .roots = shim_thermal_roots,
    .event = shim_thermal_event,
};

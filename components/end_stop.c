/* end_stop: penalty contact between two translational nodes (bump stop,
 * rebound stop), Hunt-Crossley force law, one- or two-sided.
 *
 * Local unknowns: y[0] = x_a, y[1] = x_b [m]; the residual uses their
 * derivatives. With s = x_b - x_a, the penetrations
 *   d1 = s_min - s   (bump: the ends come closer than s_min)
 *   d2 = s - s_max   (rebound: they separate further than s_max)
 * each give a compressive contact force F_i, and with the net force
 * pushing the ends apart N = F_1 - F_2:
 *   F[0] = +N, F[1] = -N   (forces the nodes apply to the stop).
 *
 * Two laws, chosen by the parameter restitution:
 *
 * - restitution not given (-1, the default): the smooth law, no events.
 *     P(d) = k_c d_ref (r(d)/d_ref)^e,   F_i = P(d_i) h(1 + alpha_c d_i'),
 *   r(d) = w ln(1 + exp(d/w)) the penetration smoothed over a width w
 *   (softplus: C-infinity, -> d for d >> w, -> 0 for d << -w), h a C1 ramp
 *   of width 0.1 that keeps the factor >= 0 (a stop never pulls).
 *
 * - restitution r in [0, 1]: an event-located contact with a discrete
 *   state per side (free, contact, hold) and the raw penetration,
 *   P(d) = k_c d_ref (d/d_ref)^e. Root functions find contact (d = 0)
 *   and separation (the force reaching 0) exactly, so the force is smooth
 *   within each state and IDA never steps across a switch.
 *     r > 0: Hunt-Crossley F = P(d) (1 + alpha d'), alpha = p(r) / v_i
 *            with v_i = max(impact speed, v_min) recorded at contact and
 *            p(r) the exact inverse of the Hunt-Crossley restitution
 *            relation: a free body rebounds at exactly r v_i whatever
 *            k_c, e and its mass. Separation when d = 0 or the factor
 *            1 + alpha d' = 0 (force continuous, never negative).
 *     r = 0: plastic. Loaded along P(d) (no damping); at the maximum
 *            penetration (d' = 0) the stop yields: its surface moves to
 *            the body (the dent u), the force drops to 0 and the body is
 *            held by P(d - u) + c_h d' (c_h critical for the body just
 *            stopped), released when that force would pull.
 * See docs/components/end_stop.md. */
#include <math.h>

#include "dm_component.h"

enum {
  END_STOP_K,
  END_STOP_E,
  END_STOP_DREF,
  END_STOP_ALPHA,
  END_STOP_S_MIN,
  END_STOP_S_MAX,
  END_STOP_W,
  END_STOP_R,
  END_STOP_V_MIN,
  END_STOP_NPARAMS
};

/* Width of the ramp that clips the Hunt-Crossley factor 1 + alpha d' at
 * 0: below 0.1 the damping is smoothly cut off. */
#define END_STOP_H_WIDTH 0.1

static const dm_port_def end_stop_ports[] = {
    {"a", DM_TRANSLATIONAL, DM_PORT_DERIV, "first body (e.g. cylinder)"},
    {"b", DM_TRANSLATIONAL, DM_PORT_DERIV,
     "second body (e.g. rod); s = x_b - x_a must stay in [s_min, s_max]"},
};

static const dm_param_def end_stop_params[] = {
    DM_REAL_POS("k_c", "N/m", 1e6,
                "contact stiffness [N/m]: secant stiffness k_c = F/d at "
                "penetration d = d_ref (for e = 1 the stiffness itself)"),
    DM_REAL("e", "1", 1.0, 1.0, 10.0,
            "force exponent [1], in [1, 10]: F = k_c d_ref (d/d_ref)^e; 1 "
            "linear, 1.5 Hertz, > 1 progressive (elastomer bump stop)"),
    DM_REAL_POS("d_ref", "m", 1e-3,
                "reference penetration of k_c [m] (no effect for e = 1)"),
    DM_REAL("alpha_c", "s/m", 0.2, 0.0, HUGE_VAL,
            "Hunt-Crossley damping [s/m], >= 0: F = P(d) (1 + alpha_c d'); "
            "restitution coefficient about 1 - 2/3 alpha_c v_impact. Not "
            "used when restitution is given"),
    DM_REAL("s_min", "m", 0.0, -HUGE_VAL, HUGE_VAL,
            "bump stop [m]: contact when x_b - x_a < s_min"),
    DM_REAL("s_max", "m", HUGE_VAL, -HUGE_VAL, HUGE_VAL,
            "rebound stop [m]: contact when x_b - x_a > s_max; default "
            "none (one-sided)"),
    DM_REAL_POS("w", "m", 1e-5,
                "smoothing width of the contact onset [m]: the penetration "
                "d enters as w ln(1 + exp(d/w)), a surface layer about w "
                "thick (force k_c w ln 2 at touch for e = 1). With "
                "restitution: the law starts as a cubic over the first w "
                "of penetration (e <= 3), slope 0 at touch"),
    DM_REAL("restitution", "1", -1.0, -1.0, 1.0,
            "coefficient of restitution [1] in [0, 1]: rebound speed / "
            "impact speed of a free body, exact for impacts faster than "
            "v_min; selects the event-located contact (Hunt-Crossley "
            "damping from r and the impact speed; 0 plastic: the stop "
            "yields and holds the body, no rebound). -1 (default): none, "
            "the smooth law with alpha_c and w"),
    DM_REAL_POS("v_min", "m/s", 0.01,
                "with restitution > 0: impact speed below which the "
                "damping stops growing [m/s], alpha = p(r) / max(v_i, "
                "v_min); slower impacts rebound with more than r"),
};
_Static_assert(sizeof end_stop_params / sizeof end_stop_params[0] ==
                   END_STOP_NPARAMS,
               "end_stop parameter table out of step with its enum");

static const dm_output_def end_stop_outputs[] = {
    {"F", "N",
     "contact force pushing a and b apart (> 0 at the bump stop, < 0 at "
     "the rebound stop)"},
    {"penetration", "m", "penetration of the stop in contact, >= 0"},
    {"in_contact", "1",
     "1 while a stop is penetrated (with restitution: in contact, the hold "
     "included), 0 otherwise"},
    {"s", "m", "x_b - x_a"},
    {"P", "W",
     "power the stop absorbs, -N s' (its work over a contact is the "
     "kinetic energy it takes)"},
    {"contacts", "1",
     "with restitution: contacts begun since the start (both stops)"},
    {"dent", "m",
     "with restitution 0: penetration at which the stop yielded (the "
     "surface of the held body), 0 when free"},
    {"v_impact", "m/s",
     "with restitution: impact speed of the current or last contact"},
};

/* ---- the smooth law (restitution not given) ---------------------------- */

/* C1 ramp of width w: 0 for x <= 0, 2x^2/w - x^3/w^2 on (0, w), x above;
 * *dr = dr/dx. Below the identity by x (1 - x/w)^2 inside (0, w). */
static double end_stop_ramp(double x, double w, double *dr) {
  if (x <= 0.0) {
    *dr = 0.0;
    return 0.0;
  }
  if (x >= w) {
    *dr = 1.0;
    return x;
  }
  const double u = x / w;
  *dr = u * (4.0 - 3.0 * u);
  return x * u * (2.0 - u);
}

/* Smoothed penetration (softplus of width w): w ln(1 + exp(d/w)), C-inf,
 * above d by w ln 2 at d = 0 and by less than w exp(-d/w) for d > 0,
 * below w exp(d/w) for d < 0; *dr = 1 / (1 + exp(-d/w)). Exactly 0 for
 * d < -36 w, where exp(d/w) < 2.3e-16: the value and slope dropped there
 * are below double precision relative to w and 1. */
#define END_STOP_SOFT_CUT 36.0
static double end_stop_soft(double d, double w, double *dr) {
  const double u = d / w;
  if (u > 0.0) {
    const double e = exp(-u);
    *dr = 1.0 / (1.0 + e);
    return d + w * log1p(e);
  }
  if (u < -END_STOP_SOFT_CUT) {
    *dr = 0.0;
    return 0.0;
  }
  const double e = exp(u);
  *dr = e / (1.0 + e);
  return w * log1p(e);
}

/* Compressive force of one side at penetration d, rate dd; partials. */
static double end_stop_side(const double *p, double d, double dd, double *dF_dd,
                            double *dF_ddd) {
  double dr, dh;
  const double r = end_stop_soft(d, p[END_STOP_W], &dr);
  if (r <= 0.0) { /* far from contact */
    *dF_dd = *dF_ddd = 0.0;
    return 0.0;
  }
  const double k = p[END_STOP_K], e = p[END_STOP_E], dref = p[END_STOP_DREF];
  const double q = pow(r / dref, e - 1.0); /* (r/d_ref)^(e-1) */
  const double P = k * r * q;
  const double dP = k * e * q * dr;
  const double alpha = p[END_STOP_ALPHA];
  const double h = end_stop_ramp(1.0 + alpha * dd, END_STOP_H_WIDTH, &dh);
  *dF_dd = dP * h;
  *dF_ddd = P * alpha * dh;
  return P * h;
}

/* ---- the event-located law (restitution given) ------------------------- */

enum { ES_FREE = 0, ES_CONTACT = 1, ES_HOLD = 2 };
#define ES_NROOTS 3 /* per side */

typedef struct es_side {
  int state;      /* ES_FREE, ES_CONTACT or ES_HOLD */
  int n_contacts; /* contacts begun */
  double u;       /* surface offset [m]: the force acts on d - u (plastic) */
  double alpha;   /* Hunt-Crossley damping of this contact [s/m] */
  double v_i;     /* impact speed of this contact [m/s] */
  double t0;      /* time it began [s] */
  double c_h;     /* hold: damping [N*s/m], faded in over tau from t_y */
  double t_y;     /* hold: time of the yield [s] */
  double tau;     /* hold: fade-in time of the damping [s] */
  double f_eps;   /* hold: released when the force would pull by this */
} es_side;

typedef struct es_data {
  double p; /* alpha v_i = p(r), the inverse of the restitution relation */
  es_side side[2];
} es_data;

static int es_on(const double *p) { return p[END_STOP_R] >= 0.0; }
static int es_plastic(const double *p) { return p[END_STOP_R] == 0.0; }

/* Hunt-Crossley restitution: a free body of speed v0 in, v_out out of
 * m d'' = -P(d) (1 + alpha d') obeys (with d as the variable)
 *   g(p) = h(q),  g(p) = p - ln(1 + p),  h(q) = -q - ln(1 - q),
 *   p = alpha v0, q = alpha v_out, r = q/p.
 * Given r in (0, 1), h(q) - g(q/r) is negative on (0, 1 - r] and rises
 * to +inf at q = 1: one root, found by bisection; returns p = q/r. */
static double es_hc_p(double r) {
  double lo = 1.0 - r, hi = 1.0;
  for (int i = 0; i < 200 && hi - lo > 0.0; i++) {
    const double q = 0.5 * (lo + hi);
    if (q <= lo || q >= hi)
      break;
    const double pq = q / r;
    const double f = (-q - log1p(-q)) - (pq - log1p(pq));
    if (f < 0.0)
      lo = q;
    else
      hi = q;
  }
  return 0.5 * (lo + hi) / r;
}

/* The power law k_c d_ref (d/d_ref)^e for d >= 0 and its slope. */
static double es_pow_raw(const double *p, double d, double *dP) {
  const double k = p[END_STOP_K], e = p[END_STOP_E];
  if (e == 1.0) {
    *dP = k;
    return k * d;
  }
  const double dref = p[END_STOP_DREF], a = d / dref;
  const double q = pow(a, e - 1.0);
  *dP = k * e * q;
  return k * dref * a * q;
}

/* The contact law of the restitution mode, P(d) and P' = dP/dd: the power
 * law, odd beyond d = 0 (where a state may be evaluated before its root
 * is located), and for e <= 3 below d = w the cubic a d^2 + b d^3 that
 * meets it with its slope at w: C1 at contact, P'(0) = 0. (A kink there,
 * P' = k_c at once for e = 1, would make the solver's error test on the
 * algebraic reaction forces fail right after the contact event, whose
 * re-initialization leaves their rates at the free values.) The cubic is
 * monotone for e <= 3 and is the law itself at e = 3; the restitution
 * relation holds for any P(d). */
static double es_pow(const double *p, double d, double *dP) {
  const double x = fabs(d), w = p[END_STOP_W];
  double P;
  if (x >= w || p[END_STOP_E] > 3.0)
    P = es_pow_raw(p, x, dP);
  else {
    double dPw;
    const double Pw = es_pow_raw(p, w, &dPw);
    const double a = (3.0 * Pw - dPw * w) / (w * w);
    const double b = (dPw * w - 2.0 * Pw) / (w * w * w);
    P = x * x * (a + b * x);
    *dP = x * (2.0 * a + 3.0 * b * x);
  }
  return copysign(P, d);
}

/* The hold's damping at time t: c_h faded in from the yield over tau
 * (C1, 3x^2 - 2x^3), so that the hold starts at force 0 exactly whatever
 * the velocity the solver's re-initialization gives the body. */
static double es_hold_c(const es_side *sd, double t) {
  const double x = sd->tau > 0.0 ? (t - sd->t_y) / sd->tau : 1.0;
  if (x <= 0.0)
    return 0.0;
  if (x >= 1.0)
    return sd->c_h;
  return sd->c_h * x * x * (3.0 - 2.0 * x);
}

/* Compressive force of one side in its state at penetration d, rate dd,
 * time t; partials. */
static double es_side_force(const double *p, const es_side *sd, double t,
                            double d, double dd, double *dF_dd,
                            double *dF_ddd) {
  *dF_dd = *dF_ddd = 0.0;
  if (sd->state == ES_FREE)
    return 0.0;
  double dP;
  const double P = es_pow(p, d - sd->u, &dP);
  if (sd->state == ES_HOLD) { /* released by its root before it pulls */
    const double c = es_hold_c(sd, t);
    *dF_dd = dP;
    *dF_ddd = c;
    return P + c * dd;
  }
  if (es_plastic(p)) { /* loading of the plastic stop: elastic */
    *dF_dd = dP;
    return P;
  }
  const double fac = 1.0 + sd->alpha * dd;
  *dF_dd = dP * fac;
  *dF_ddd = P * sd->alpha;
  return P * fac;
}

/* The three root functions of one side (see the event for their use). */
static void es_side_roots(const double *p, const es_side *sd, double t,
                          double d, double dd, double *g) {
  const int plastic = es_plastic(p);
  double dP;
  switch (sd->state) {
  case ES_FREE:
    g[0] = d; /* contact from outside */
    /* inside (d > 0) after letting go: back in contact when the factor
     * turns positive (Hunt-Crossley) or the body turns inwards (plastic) */
    g[1] = plastic ? 1.0 : 1.0 + sd->alpha * dd;
    g[2] = plastic ? dd : 1.0;
    break;
  case ES_CONTACT:
    g[0] = d - sd->u;                            /* separation at the surface */
    g[1] = plastic ? 1.0 : 1.0 + sd->alpha * dd; /* factor 0: force 0 */
    g[2] = plastic ? dd : 1.0;                   /* plastic: the yield */
    break;
  default: /* ES_HOLD: released when the force would pull by f_eps */
    g[0] = 1.0;
    g[1] = es_pow(p, d - sd->u, &dP) + es_hold_c(sd, t) * dd + sd->f_eps;
    g[2] = 1.0;
    break;
  }
}

/* A contact begins at time t, speed v (>= 0) into the stop, surface u. */
static void es_begin(const double *p, const es_data *D, es_side *sd, double t,
                     double v, double u) {
  sd->state = ES_CONTACT;
  sd->n_contacts++;
  sd->u = u;
  sd->v_i = fmax(v, 0.0);
  sd->t0 = t;
  sd->alpha = D->p / fmax(sd->v_i, p[END_STOP_V_MIN]);
}

/* A contact ends at penetration d, rate dd. A plastic stop whose body is
 * still inside and not moving out loads again from where the body is
 * (its turn would otherwise be missed: the turn root starts there). */
static void es_release(const double *p, const es_data *D, es_side *sd, double t,
                       double d, double dd) {
  if (es_plastic(p) && d > 0.0 && dd >= 0.0) {
    es_begin(p, D, sd, t, 0.0, d);
    return;
  }
  sd->state = ES_FREE;
  sd->u = 0.0;
}

/* Plastic yield at maximum penetration d (d' = 0 up to the solver's
 * error): the surface moves to the body, which is then held by
 * P(d - u) + c_h d'. c_h = (4/pi) P'(d - u_old) t_load is 2 sqrt(k m)
 * for a body of mass m stopped on a linear stop in the quarter period
 * t_load = (pi/2) sqrt(m/k): critical damping. It fades in over
 * tau = t_load / 10, so that the hold starts at force 0 exactly: the
 * body's velocity after the re-initialization is 0 only up to the
 * solver's error, and c_h times that error would start the hold pulling
 * or pushing. The hold lets go when its force falls below -f_eps, 1e-6
 * of the force at the yield, so that a body left at rest (moving at the
 * solver's error) is held, not released and caught again by noise. */
static void es_yield(const double *p, es_side *sd, double t, double d) {
  double dP;
  const double P = es_pow(p, d - sd->u, &dP);
  sd->c_h = fmax(4.0 / 3.14159265358979323846 * dP * (t - sd->t0), 0.0);
  sd->t_y = t;
  sd->tau = 0.1 * fmax(t - sd->t0, 0.0);
  sd->f_eps = 1e-6 * fabs(P) + 1e-12 * p[END_STOP_K] * p[END_STOP_DREF];
  sd->u = d;
  sd->state = ES_HOLD;
}

/* One side's state machine; which[k] is +1 rising, -1 falling, 0 none.
 * Returns 1 if the state changed. */
static int es_side_event(const double *p, es_data *D, es_side *sd, double t,
                         double d, double dd, const int *which) {
  const int plastic = es_plastic(p);
  switch (sd->state) {
  case ES_FREE:
    if (which[0] > 0) { /* in from outside: a new impact */
      es_begin(p, D, sd, t, dd, 0.0);
      return 1;
    }
    if (d > 0.0 && !plastic && which[1] > 0) { /* back in, same contact */
      sd->state = ES_CONTACT;
      return 1;
    }
    if (d > 0.0 && plastic && which[2] > 0) { /* turns in: loads from here */
      es_begin(p, D, sd, t, 0.0, d);
      return 1;
    }
    return 0;
  case ES_CONTACT:
    if (which[0] < 0 || (!plastic && which[1] < 0)) {
      es_release(p, D, sd, t, d, dd);
      return 1;
    }
    if (plastic && which[2] < 0) {
      es_yield(p, sd, t, d);
      return 1;
    }
    return 0;
  default:
    if (which[1] < 0) { /* the hold would pull: let go */
      es_release(p, D, sd, t, d, dd);
      return 1;
    }
    return 0;
  }
}

/* Penetration and its rate of side i at s, s'. */
static void es_pen(const double *p, int i, double s, double sd, double *d,
                   double *dd) {
  if (i == 0) {
    *d = p[END_STOP_S_MIN] - s;
    *dd = -sd;
  } else {
    *d = s - p[END_STOP_S_MAX];
    *dd = sd;
  }
}

static int es_nsides(const double *p) {
  return isfinite(p[END_STOP_S_MAX]) ? 2 : 1;
}

/* ---- both laws ---------------------------------------------------------- */

/* Net force N pushing the ends apart and dN/ds, dN/ds'. */
static double end_stop_net(const dm_instance *inst, double t, double s,
                           double sd, double *dN_ds, double *dN_dsd) {
  const double *p = inst->p;
  double a1, b1, a2 = 0.0, b2 = 0.0, F1, F2 = 0.0;
  if (es_on(p)) {
    const es_data *D = inst->data;
    double d, dd;
    es_pen(p, 0, s, sd, &d, &dd);
    F1 = es_side_force(p, &D->side[0], t, d, dd, &a1, &b1);
    if (es_nsides(p) == 2) {
      es_pen(p, 1, s, sd, &d, &dd);
      F2 = es_side_force(p, &D->side[1], t, d, dd, &a2, &b2);
    }
  } else {
    F1 = end_stop_side(p, p[END_STOP_S_MIN] - s, -sd, &a1, &b1);
    if (isfinite(p[END_STOP_S_MAX]))
      F2 = end_stop_side(p, s - p[END_STOP_S_MAX], sd, &a2, &b2);
  }
  /* d(d1)/ds = -1, d(d2)/ds = +1 */
  *dN_ds = -a1 - a2;
  *dN_dsd = -b1 - b2;
  return F1 - F2;
}

static int end_stop_setup(dm_instance *inst, dm_builder *b, dm_error *err) {
  const double *p = inst->p;
  if (!(isfinite(p[END_STOP_K]) && p[END_STOP_K] > 0.0))
    return dm_error_set(err, DM_EINPUT,
                        "parameter k_c must be finite and > 0 (got %g N/m)",
                        p[END_STOP_K]);
  if (!(p[END_STOP_E] >= 1.0 && p[END_STOP_E] <= 10.0))
    return dm_error_set(err, DM_EINPUT,
                        "parameter e must be in [1, 10] (got %g); e < 1 "
                        "would give an infinite stiffness at contact",
                        p[END_STOP_E]);
  if (!(isfinite(p[END_STOP_DREF]) && p[END_STOP_DREF] > 0.0))
    return dm_error_set(err, DM_EINPUT,
                        "parameter d_ref must be finite and > 0 (got %g m)",
                        p[END_STOP_DREF]);
  if (!(isfinite(p[END_STOP_ALPHA]) && p[END_STOP_ALPHA] >= 0.0))
    return dm_error_set(err, DM_EINPUT,
                        "parameter alpha_c must be finite and >= 0 (got %g "
                        "s/m)",
                        p[END_STOP_ALPHA]);
  if (!(isfinite(p[END_STOP_W]) && p[END_STOP_W] > 0.0))
    return dm_error_set(err, DM_EINPUT,
                        "parameter w must be finite and > 0 (got %g m)",
                        p[END_STOP_W]);
  if (!isfinite(p[END_STOP_S_MIN]) || isnan(p[END_STOP_S_MAX]) ||
      p[END_STOP_S_MAX] == -HUGE_VAL)
    return dm_error_set(err, DM_EINPUT,
                        "parameter s_min must be finite and s_max finite or "
                        "absent (got %g m, %g m)",
                        p[END_STOP_S_MIN], p[END_STOP_S_MAX]);
  if (!(p[END_STOP_S_MAX] > p[END_STOP_S_MIN]))
    return dm_error_set(err, DM_EINPUT,
                        "parameter s_max (%g m) must be > s_min (%g m): the "
                        "free travel between the stops",
                        p[END_STOP_S_MAX], p[END_STOP_S_MIN]);
  const double r = p[END_STOP_R];
  if (!(r == -1.0 || (r >= 0.0 && r <= 1.0)))
    return dm_error_set(err, DM_EINPUT,
                        "parameter restitution must be in [0, 1], or -1 for "
                        "none (got %g)",
                        r);
  if (!(isfinite(p[END_STOP_V_MIN]) && p[END_STOP_V_MIN] > 0.0))
    return dm_error_set(err, DM_EINPUT,
                        "parameter v_min must be finite and > 0 (got %g m/s)",
                        p[END_STOP_V_MIN]);
  es_data *D = inst->data;
  D->p = r > 0.0 && r < 1.0 ? es_hc_p(r) : 0.0;
  if (!isfinite(D->p))
    return dm_error_set(err, DM_EINPUT,
                        "parameter restitution %g gives no usable damping", r);
  return dm_builder_depends_dense(b, err);
}

/* The discrete state at t0 from the initial positions: a side already
 * penetrated starts in contact (as if it had arrived at its current
 * speed). Called again after the sources, so it sees their values. */
static int end_stop_init(dm_instance *inst, double t0, double *y, double *yp,
                         dm_error *err) {
  (void)err;
  const double *p = inst->p;
  es_data *D = inst->data;
  for (int i = 0; i < 2; i++)
    D->side[i] = (es_side){.state = ES_FREE};
  if (!es_on(p))
    return DM_OK;
  for (int i = 0; i < es_nsides(p); i++) {
    double d, dd;
    es_pen(p, i, y[1] - y[0], yp[1] - yp[0], &d, &dd);
    /* at the surface and moving in: in contact too (the root d would
     * start at 0 and never be seen to cross it) */
    if (d > 0.0 || (d == 0.0 && dd > 0.0))
      es_begin(p, D, &D->side[i], t0, dd, 0.0);
  }
  return DM_OK;
}

static int end_stop_residual(dm_instance *inst, const dm_eval *ev, double *F) {
  double dNs, dNsd;
  const double N = end_stop_net(inst, ev->t, ev->y[1] - ev->y[0],
                                ev->yp[1] - ev->yp[0], &dNs, &dNsd);
  F[0] = N;
  F[1] = -N;
  return isfinite(N) ? 0 : 1;
}

static int end_stop_jacobian(dm_instance *inst, const dm_eval *ev, double cj,
                             double *J) {
  double dNs, dNsd;
  (void)end_stop_net(inst, ev->t, ev->y[1] - ev->y[0], ev->yp[1] - ev->yp[0],
                     &dNs, &dNsd);
  const double g = dNs + cj * dNsd; /* dN/dx_b; dN/dx_a = -g */
  J[0] = -g;                        /* dF0/dx_a */
  J[1] = g;                         /* dF0/dx_b */
  J[2] = g;                         /* dF1/dx_a */
  J[3] = -g;                        /* dF1/dx_b */
  return isfinite(g) ? 0 : 1;
}

static int end_stop_roots(dm_instance *inst, const dm_eval *ev, double *g) {
  const double *p = inst->p;
  const es_data *D = inst->data;
  const double s = ev->y[1] - ev->y[0], sd = ev->yp[1] - ev->yp[0];
  for (int i = 0; i < 2; i++) {
    double *gi = g + ES_NROOTS * i;
    if (!es_on(p) || i >= es_nsides(p)) {
      gi[0] = gi[1] = gi[2] = 1.0; /* never a root */
      continue;
    }
    double d, dd;
    es_pen(p, i, s, sd, &d, &dd);
    es_side_roots(p, &D->side[i], ev->t, d, dd, gi);
  }
  return 0;
}

static int end_stop_event(dm_instance *inst, const dm_eval *ev,
                          const int *which, dm_error *err) {
  (void)err;
  const double *p = inst->p;
  es_data *D = inst->data;
  if (!es_on(p))
    return 0;
  const double s = ev->y[1] - ev->y[0], sd = ev->yp[1] - ev->yp[0];
  int changed = 0;
  for (int i = 0; i < es_nsides(p); i++) {
    const int *w = which + ES_NROOTS * i;
    if (!w[0] && !w[1] && !w[2])
      continue;
    double d, dd;
    es_pen(p, i, s, sd, &d, &dd);
    changed |= es_side_event(p, D, &D->side[i], ev->t, d, dd, w);
  }
  return changed;
}

static int end_stop_output(dm_instance *inst, const dm_eval *ev, double *out) {
  const double *p = inst->p;
  const double s = ev->y[1] - ev->y[0], sd = ev->yp[1] - ev->yp[0];
  double dNs, dNsd;
  out[0] = end_stop_net(inst, ev->t, s, sd, &dNs, &dNsd);
  double pen = fmax(0.0, p[END_STOP_S_MIN] - s);
  if (isfinite(p[END_STOP_S_MAX]))
    pen = fmax(pen, s - p[END_STOP_S_MAX]);
  out[1] = pen;
  out[2] = pen > 0.0 ? 1.0 : 0.0;
  out[3] = s;
  out[4] = -out[0] * sd;
  out[5] = out[6] = out[7] = 0.0;
  if (es_on(p)) {
    const es_data *D = inst->data;
    double vi_t = -1.0;
    int any = 0;
    for (int i = 0; i < es_nsides(p); i++) {
      const es_side *si = &D->side[i];
      out[5] += si->n_contacts;
      any |= si->state != ES_FREE;
      if (si->state == ES_HOLD)
        out[6] = si->u;
      if (si->n_contacts > 0 && si->t0 > vi_t) { /* the latest contact */
        vi_t = si->t0;
        out[7] = si->v_i;
      }
    }
    out[2] = any ? 1.0 : 0.0;
  }
  return 0;
}

const dm_component_type dm_type_end_stop = {
    .abi_version = DM_ABI_VERSION,
    .name = "end_stop",
    .doc = "End stop (bump stop, rebound stop) between nodes a and b as a "
           "penalty contact: free while s_min <= x_b - x_a <= s_max, beyond "
           "that a compressive Hunt-Crossley force k_c d_ref (d/d_ref)^e "
           "(1 + alpha_c d') on the penetration d, continuous at contact "
           "(the damping grows with the penetration) and never pulling. "
           "One-sided unless s_max is given. With restitution r in [0, 1]: "
           "contact and separation located as events, the damping set "
           "per impact so that a free body rebounds at r times its impact "
           "speed; r = 0 a plastic stop that yields and holds the body.",
    .ports = end_stop_ports,
    .n_ports = sizeof end_stop_ports / sizeof end_stop_ports[0],
    .params = end_stop_params,
    .n_params = END_STOP_NPARAMS,
    .vars = NULL,
    .n_vars = 0,
    .outputs = end_stop_outputs,
    .n_outputs = sizeof end_stop_outputs / sizeof end_stop_outputs[0],
    .instance_size = sizeof(es_data),
    .setup = end_stop_setup,
    .init = end_stop_init,
    .residual = end_stop_residual,
    .jacobian = end_stop_jacobian,
    .output = end_stop_output,
    .n_roots = 2 * ES_NROOTS,
    .roots = end_stop_roots,
    .event = end_stop_event,
};

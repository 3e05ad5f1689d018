/* The shim disc stack with radially discretized discs (a helper, not a
 * component type): every disc of dm_stack_geom (stack.h) is a row of
 * annular plate elements (plate_fe.h) from the clamp to its rim, clamped
 * at r_clamp (w = w' = u = 0); neighbouring discs touch wherever their
 * gap closes, at every node of the common radial mesh, through a smooth
 * penalty; the front disc rests on the seat land at r_seat, raised by the
 * preload (hub-land height difference), and meets the stop, if any.
 *
 * At a pressure difference dp on the front disc's face r_port..r_seat the
 * frictionless equilibrium is found by Newton's method on the total
 * potential energy (bending, optional membrane stretching, contact
 * penalties, load) with a backtracking line search, from the present
 * state. The tangent at the equilibrium gives the rates d/d(dp) of the
 * lift, of the swept volume of the loaded face and of the slip at every
 * contact (disc on disc and disc on the seat land), and with the contact
 * forces the friction bound per unit friction coefficient,
 *   phi_mu = sum_contacts N |ds/d(dp)| / (dV/d(dp)),
 * the virtual-work pressure of friction mu N opposing every slip. See
 * docs/components/shim_stack.md. */
#ifndef DM_STACK_FE_H
#define DM_STACK_FE_H

#include "dm_error.h"
#include "stack.h"

typedef struct dm_stackfe_opt {
  int n_elem;       /* elements over the largest free span a_max - r_clamp */
  int membrane;     /* 1: von Karman membrane stretching of every disc */
  double k_contact; /* penalty per unit area [Pa/m]; 0: automatic */
} dm_stackfe_opt;

/* The equilibrium at one dp and its rates. */
typedef struct dm_stackfe_point {
  double dp;        /* [Pa] */
  double lift;      /* at the seat, >= 0 [m] */
  double F_seat;    /* seat land force [N] */
  double F_stop;    /* stop force [N] */
  double V;         /* swept volume of the loaded face [m^3] */
  double N_discs;   /* sum of the contact forces between discs [N] */
  double dlift, dV; /* d/d(dp) [m/Pa], [m^3/Pa] */
  double fric;      /* sum N |ds/d(dp)| over every contact [N*m/Pa] */
  double phi_mu;    /* fric / dV [1]: the friction bound per unit mu */
  double slip;      /* friction-weighted slip rate [m/Pa] */
  int iterations;   /* Newton iterations taken */
} dm_stackfe_point;

typedef struct dm_stackfe dm_stackfe;

/* Checks the geometry (as dm_stack_new), builds the mesh, the unknowns and
 * the candidate contacts, and solves at dp = 0. */
int dm_stackfe_new(const dm_stack_geom *g, const dm_stackfe_opt *o,
                   dm_stackfe **out, dm_error *err);
void dm_stackfe_free(dm_stackfe *s);

/* The equilibrium at dp, starting from the present state. */
int dm_stackfe_solve(dm_stackfe *s, double dp, dm_stackfe_point *pt,
                     dm_error *err);

/* After a solve: deflection (and slope) of disc k at r (0 for a spacer or
 * outside the disc), radial displacement of its mid-plane (0 without
 * membrane). */
double dm_stackfe_w(const dm_stackfe *s, int k, double r, double *slope);
double dm_stackfe_u(const dm_stackfe *s, int k, double r);

/* After a solve: the contacts between discs, one per node and pair of
 * facing discs: radius, front disc i, disc j behind, normal force [N] and
 * the tributary area of the node [m^2]. */
int dm_stackfe_n_contacts(const dm_stackfe *s);
double dm_stackfe_contact(const dm_stackfe *s, int m, double *r, int *i, int *j,
                          double *area);

/* The opening pressure (the seat gap reaches zero), by secant steps. */
int dm_stackfe_open(dm_stackfe *s, double *p_open, dm_error *err);

#define DM_STACKFE_MAX_PTS 160

/* The path from dp = 0 to dp_max: up to DM_STACKFE_MAX_PTS - 8 points,
 * 12 below the opening, the opening itself, and the rest spaced
 * quadratically (finest just after the opening, where the contacts
 * change), none closer than dp_step to the one before. */
typedef struct dm_stackfe_path {
  int n;
  double p_open;
  dm_stackfe_point pt[DM_STACKFE_MAX_PTS];
} dm_stackfe_path;

int dm_stackfe_path_new(const dm_stack_geom *g, const dm_stackfe_opt *o,
                        double dp_max, double dp_step, dm_stackfe_path *path,
                        dm_error *err);

#endif

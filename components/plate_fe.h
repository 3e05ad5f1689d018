/* Axisymmetric annular plate elements (a helper of the discretized shim
 * stack, not a component type): Kirchhoff bending with optional von
 * Karman membrane stretching, Hermite cubic in the radius.
 *
 * An element spans r0..r1 of a plate of flexural rigidity
 * D = E t^3 / (12 (1 - nu^2)) and membrane stiffness C = E t / (1 - nu^2).
 * Its local unknowns are the deflection and slope at both ends,
 * [w0, w0', w1, w1'], and with membrane stretching also the radial
 * displacement and its derivative, [u0, u0', u1, u1']. The strain energy
 * over the element (dA = 2 pi r dr) is
 *   U_b = int D/2 (k_r^2 + 2 nu k_r k_t + k_t^2) dA,  k_r = w'', k_t = w'/r
 *   U_m = int 1/2 (N_r e_r + N_t e_t) dA,   e_r = u' + w'^2/2, e_t = u/r,
 *         N_r = C (e_r + nu e_t), N_t = C (e_t + nu e_r),
 * integrated by 5-point Gauss-Legendre (exact for the polynomial parts).
 * dm_platefe_solve assembles them into one plate under the loads and
 * edges of plate.h (bending only): the discretized counterpart of
 * dm_plate_solve, which the tests converge to it. See
 * docs/components/shim_stack.md. */
#ifndef DM_PLATE_FE_H
#define DM_PLATE_FE_H

#include "dm_error.h"
#include "plate.h"

typedef struct dm_platefe_mat {
  double D;  /* flexural rigidity [N*m] */
  double C;  /* membrane stiffness [N/m] */
  double nu; /* Poisson's ratio */
} dm_platefe_mat;

dm_platefe_mat dm_platefe_material(double E, double nu, double t);

/* Energy of the element at local unknowns x (4 values, or 8 with
 * membrane); adds its gradient to g and its Hessian (row-major, 4 x 4 or
 * 8 x 8) to H when they are not NULL. */
double dm_platefe_element(double r0, double r1, const dm_platefe_mat *m,
                          int membrane, const double *x, double *g, double *H);

/* Adds the consistent nodal loads of a pressure q [Pa] on the whole
 * element, int q N_i 2 pi r dr, to f[0..3] (the w unknowns). */
void dm_platefe_pressure(double r0, double r1, double q, double *f);

/* Value and slope of the cubic with end values (w0, s0, w1, s1) at r. */
double dm_platefe_interp(double r0, double r1, const double *x, double r,
                         double *slope);

#define DM_PLATEFE_MAX_NODES 1025

/* Nodal deflections and slopes of one discretized plate. */
typedef struct dm_platefe_sol {
  int n_nodes;
  double r[DM_PLATEFE_MAX_NODES];
  double w[DM_PLATEFE_MAX_NODES], s[DM_PLATEFE_MAX_NODES];
} dm_platefe_sol;

/* The plate of plate.h under up to DM_PLATE_MAX_LOADS loads (ring loads
 * on nodes, pressures on whole elements: the load radii are nodes), with
 * about n_elem elements over b..a (each interval between load radii gets
 * its share, at least one). Bending only. */
int dm_platefe_solve(const dm_plate *p, const dm_plate_load *loads, int n_loads,
                     int n_elem, dm_platefe_sol *s, dm_error *err);

/* Deflection (and slope) at r by the elements' cubics. */
double dm_platefe_eval(const dm_platefe_sol *s, double r, double *slope);

#endif

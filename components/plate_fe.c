/* Annular plate elements: Hermite cubics in r, Kirchhoff bending and von
 * Karman membrane stretching; a single-plate solver for validation. See
 * plate_fe.h. */
#include "plate_fe.h"

#include <math.h>
#include <string.h>

#include "band.h"

static const double pfe_pi = 3.14159265358979323846;
/* 5-point Gauss-Legendre on [0, 1] */
static const double pfe_gx[5] = {0.0469100770306680, 0.2307653449471585, 0.5,
                                 0.7692346550528415, 0.9530899229693320};
static const double pfe_gw[5] = {0.1184634425280945, 0.2393143352496832,
                                 0.2844444444444444, 0.2393143352496832,
                                 0.1184634425280945};

dm_platefe_mat dm_platefe_material(double E, double nu, double t) {
  return (dm_platefe_mat){.D = E * t * t * t / (12.0 * (1.0 - nu * nu)),
                          .C = E * t / (1.0 - nu * nu),
                          .nu = nu};
}

/* Hermite shape functions at xi in [0, 1] on an element of length h: value,
 * first and second derivative in r. */
static void pfe_shape(double xi, double h, double N[4], double d1[4],
                      double d2[4]) {
  const double x2 = xi * xi, x3 = x2 * xi;
  N[0] = 1.0 - 3.0 * x2 + 2.0 * x3;
  N[1] = h * (xi - 2.0 * x2 + x3);
  N[2] = 3.0 * x2 - 2.0 * x3;
  N[3] = h * (x3 - x2);
  d1[0] = (-6.0 * xi + 6.0 * x2) / h;
  d1[1] = 1.0 - 4.0 * xi + 3.0 * x2;
  d1[2] = (6.0 * xi - 6.0 * x2) / h;
  d1[3] = 3.0 * x2 - 2.0 * xi;
  d2[0] = (-6.0 + 12.0 * xi) / (h * h);
  d2[1] = (-4.0 + 6.0 * xi) / h;
  d2[2] = (6.0 - 12.0 * xi) / (h * h);
  d2[3] = (-2.0 + 6.0 * xi) / h;
}

double dm_platefe_element(double r0, double r1, const dm_platefe_mat *m,
                          int membrane, const double *x, double *g, double *H) {
  const double h = r1 - r0, nu = m->nu;
  const int nd = membrane ? 8 : 4;
  double U = 0.0;
  for (int q = 0; q < 5; q++) {
    double N[4], d1[4], d2[4];
    pfe_shape(pfe_gx[q], h, N, d1, d2);
    const double r = r0 + pfe_gx[q] * h;
    const double wt = pfe_gw[q] * h * 2.0 * pfe_pi * r;
    double kr = 0.0, wp = 0.0;
    for (int i = 0; i < 4; i++) {
      kr += d2[i] * x[i];
      wp += d1[i] * x[i];
    }
    const double kt = wp / r;
    U += wt * 0.5 * m->D * (kr * kr + 2.0 * nu * kr * kt + kt * kt);
    double bt[4]; /* d k_t / dx */
    for (int i = 0; i < 4; i++)
      bt[i] = d1[i] / r;
    if (g)
      for (int i = 0; i < 4; i++)
        g[i] += wt * m->D * ((kr + nu * kt) * d2[i] + (kt + nu * kr) * bt[i]);
    if (H)
      for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++)
          H[i * nd + j] +=
              wt * m->D *
              (d2[i] * d2[j] + nu * (d2[i] * bt[j] + bt[i] * d2[j]) +
               bt[i] * bt[j]);
    if (!membrane)
      continue;
    double u = 0.0, up = 0.0;
    for (int i = 0; i < 4; i++) {
      u += N[i] * x[4 + i];
      up += d1[i] * x[4 + i];
    }
    const double er = up + 0.5 * wp * wp, et = u / r;
    const double Nr = m->C * (er + nu * et), Nt = m->C * (et + nu * er);
    U += wt * 0.5 * (Nr * er + Nt * et);
    double ar[8], at[8]; /* d e_r / dx, d e_t / dx */
    for (int i = 0; i < 4; i++) {
      ar[i] = wp * d1[i];
      ar[4 + i] = d1[i];
      at[i] = 0.0;
      at[4 + i] = N[i] / r;
    }
    if (g)
      for (int i = 0; i < 8; i++)
        g[i] += wt * (Nr * ar[i] + Nt * at[i]);
    if (H) {
      for (int i = 0; i < 8; i++)
        for (int j = 0; j < 8; j++)
          H[i * 8 + j] +=
              wt * m->C *
              (ar[i] * ar[j] + nu * (ar[i] * at[j] + at[i] * ar[j]) +
               at[i] * at[j]);
      for (int i = 0; i < 4; i++) /* d2 e_r / dw dw = w'_i w'_j */
        for (int j = 0; j < 4; j++)
          H[i * 8 + j] += wt * Nr * d1[i] * d1[j];
    }
  }
  return U;
}

void dm_platefe_pressure(double r0, double r1, double q, double *f) {
  const double h = r1 - r0;
  for (int k = 0; k < 5; k++) {
    double N[4], d1[4], d2[4];
    pfe_shape(pfe_gx[k], h, N, d1, d2);
    const double wt = pfe_gw[k] * h * 2.0 * pfe_pi * (r0 + pfe_gx[k] * h);
    for (int i = 0; i < 4; i++)
      f[i] += wt * q * N[i];
  }
}

double dm_platefe_interp(double r0, double r1, const double *x, double r,
                         double *slope) {
  const double h = r1 - r0;
  double N[4], d1[4], d2[4];
  pfe_shape((r - r0) / h, h, N, d1, d2);
  double w = 0.0, s = 0.0;
  for (int i = 0; i < 4; i++) {
    w += N[i] * x[i];
    s += d1[i] * x[i];
  }
  if (slope)
    *slope = s;
  return w;
}

/* Which of a node's two unknowns (w, w') an edge fixes. */
static void pfe_edge_fix(dm_plate_edge e, int fix[2]) {
  fix[0] = e == DM_PLATE_FIXED || e == DM_PLATE_SIMPLE;
  fix[1] = e == DM_PLATE_FIXED || e == DM_PLATE_GUIDED;
}

int dm_platefe_solve(const dm_plate *p, const dm_plate_load *loads, int n_loads,
                     int n_elem, dm_platefe_sol *s, dm_error *err) {
  memset(s, 0, sizeof *s);
  dm_plate_sol exact; /* checks the plate, the edges and the loads */
  int rc = dm_plate_solve(p, loads, n_loads, &exact, err);
  if (rc)
    return rc;
  if (n_elem < 1 || n_elem > DM_PLATEFE_MAX_NODES - 1 - 2 * DM_PLATE_MAX_LOADS)
    return dm_error_set(err, DM_EINPUT, "plate elements: %d (1..%d)", n_elem,
                        DM_PLATEFE_MAX_NODES - 1 - 2 * DM_PLATE_MAX_LOADS);
  /* nodes: the region bounds of the exact solution, each interval cut in
   * its share of n_elem equal elements */
  const double a = p->a, b = p->b;
  int nn = 0;
  for (int k = 0; k < exact.n_reg; k++) {
    const double lo = exact.rho[k] * a, hi = exact.rho[k + 1] * a;
    int ne = (int)ceil(n_elem * (hi - lo) / (a - b) - 1e-9);
    if (ne < 1)
      ne = 1;
    if (nn + ne + 1 > DM_PLATEFE_MAX_NODES)
      return dm_error_set(err, DM_EINPUT, "plate elements: too many");
    for (int i = 0; i < ne; i++)
      s->r[nn++] = lo + (hi - lo) * i / ne;
  }
  s->r[nn++] = a;
  s->n_nodes = nn;
  const int n = 2 * nn;
  dm_band K;
  double f[2 * DM_PLATEFE_MAX_NODES] = {0};
  if (dm_band_init(&K, n, 3))
    return dm_error_set(err, DM_ENOMEM, "out of memory");
  const dm_platefe_mat m = dm_platefe_material(p->E, p->nu, p->t);
  const double zero[4] = {0};
  for (int e = 0; e + 1 < nn; e++) {
    double Hl[16] = {0}, g[4] = {0};
    dm_platefe_element(s->r[e], s->r[e + 1], &m, 0, zero, g, Hl);
    for (int i = 0; i < 4; i++)
      for (int j = 0; j <= i; j++)
        dm_band_add(&K, 2 * e + i, 2 * e + j, Hl[i * 4 + j]);
    const double mid = 0.5 * (s->r[e] + s->r[e + 1]);
    for (int l = 0; l < n_loads; l++) {
      const dm_plate_load *L = &loads[l];
      if (L->kind == DM_PLATE_PRESSURE && mid > fmin(L->r0, L->r1) &&
          mid < fmax(L->r0, L->r1))
        dm_platefe_pressure(s->r[e], s->r[e + 1], L->value, f + 2 * e);
    }
  }
  for (int l = 0; l < n_loads; l++) {
    const dm_plate_load *L = &loads[l];
    if (L->kind != DM_PLATE_RING)
      continue;
    int at = 0;
    for (int k = 1; k < nn; k++)
      if (fabs(s->r[k] - L->r0) < fabs(s->r[at] - L->r0))
        at = k;
    f[2 * at] += L->value;
  }
  /* edges: a fixed unknown keeps its row and column only on the
   * diagonal */
  int fix[2][2];
  pfe_edge_fix(p->inner, fix[0]);
  pfe_edge_fix(p->outer, fix[1]);
  for (int side = 0; side < 2; side++)
    for (int c = 0; c < 2; c++) {
      if (!fix[side][c])
        continue;
      const int i = side ? 2 * (nn - 1) + c : c;
      for (int j = i - 3; j <= i + 3; j++)
        if (j >= 0 && j < n && j != i)
          dm_band_add(&K, i, j, -dm_band_get(&K, i, j));
      f[i] = 0.0;
    }
  rc = dm_band_factor(&K);
  if (rc) {
    dm_band_free(&K);
    return dm_error_set(err, DM_EINTERNAL,
                        "plate elements: stiffness not positive definite");
  }
  dm_band_solve(&K, f);
  dm_band_free(&K);
  for (int k = 0; k < nn; k++) {
    s->w[k] = f[2 * k];
    s->s[k] = f[2 * k + 1];
  }
  return DM_OK;
}

double dm_platefe_eval(const dm_platefe_sol *s, double r, double *slope) {
  int e = 0;
  while (e < s->n_nodes - 2 && r > s->r[e + 1])
    e++;
  const double x[4] = {s->w[e], s->s[e], s->w[e + 1], s->s[e + 1]};
  return dm_platefe_interp(s->r[e], s->r[e + 1], x, r, slope);
}

/* The discretized shim stack: mesh, unknowns, contacts, Newton on the
 * potential energy, rates from the tangent, the traced path. See
 * stack_fe.h and docs/components/shim_stack.md. */
#include "stack_fe.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "band.h"
#include "plate_fe.h"

#define SFE_MAX_NODES 513

static const double sfe_pi = 3.14159265358979323846;
/* Automatic penalty: this many times the bending stiffness per unit area
 * of the stiffest disc on one element, D / h^4. */
static const double sfe_k_factor = 100.0;
/* Half-width of the penalty's rounding, relative to the thinnest disc. */
static const double sfe_eps_rel = 1e-5;
/* Newton: step tolerance relative to the unknowns' scales. */
static const double sfe_tol = 1e-9;
static const int sfe_max_iter = 200;

typedef struct sfe_con {
  int n, i, j;     /* node, front disc, disc behind */
  double g0, area; /* initial gap [m], tributary area [m^2] */
} sfe_con;

struct dm_stackfe {
  dm_stack_geom g;
  dm_stackfe_opt o;
  int nn, nd;
  double r[SFE_MAX_NODES];
  int last[DM_STACK_MAX_DISCS]; /* last node of disc k, -1: spacer */
  dm_platefe_mat mat[DM_STACK_MAX_DISCS];
  int *dof; /* [(k * nn + n) * nd + c]: index or -1 (fixed) */
  int n_dof;
  int n_con;
  sfe_con *con;
  int seat; /* node of the seat */
  double kc, eps, k_seat, L;
  double dp;
  double *x, *dx, *R, *f1, *xt, *v;
  dm_band K;
};

/* ---- the penalty: a C2 ramp of half-width w and its integral ----------- */

static double sfe_ramp(double u, double w, double *H, double *R2) {
  if (u <= -w) {
    *H = 0.0;
    *R2 = 0.0;
    return 0.0;
  }
  if (u >= w) {
    *H = 1.0;
    *R2 = 4.0 * w * w / 7.0 + 0.5 * (u * u - w * w);
    return u;
  }
  const double t = (u + w) / (2.0 * w), t2 = t * t, t4 = t2 * t2;
  *H = t2 * t * (10.0 + t * (-15.0 + 6.0 * t));
  *R2 = 4.0 * w * w * t4 * t * (0.5 - 0.5 * t + t2 / 7.0);
  return 2.0 * w * t4 * (2.5 + t * (-3.0 + t));
}

/* ---- mesh and unknowns --------------------------------------------------- */

static int sfe_dof(const dm_stackfe *s, int k, int n, int c) {
  return s->dof[(k * s->nn + n) * s->nd + c];
}

static int sfe_cmp(const void *a, const void *b) {
  const double x = *(const double *)a, y = *(const double *)b;
  return x < y ? -1 : x > y;
}

static int sfe_mesh(dm_stackfe *s, dm_error *err) {
  const dm_stack_geom *g = &s->g;
  double br[DM_STACK_MAX_DISCS + 3];
  int nb = 0;
  double amax = 0.0;
  br[nb++] = g->r_clamp;
  br[nb++] = g->r_port;
  br[nb++] = g->r_seat;
  for (int k = 0; k < g->n; k++)
    if (dm_stack_is_plate(g, k)) {
      br[nb++] = 0.5 * g->d[k];
      amax = fmax(amax, 0.5 * g->d[k]);
    }
  qsort(br, (size_t)nb, sizeof br[0], sfe_cmp);
  const double tol = 1e-9 * amax;
  s->L = amax - g->r_clamp;
  const double h = s->L / s->o.n_elem;
  s->nn = 0;
  s->r[s->nn++] = br[0];
  for (int i = 1; i < nb; i++) {
    const double lo = s->r[s->nn - 1], hi = br[i];
    if (hi <= lo + tol)
      continue;
    int ne = (int)ceil((hi - lo) / h - 1e-9);
    if (ne < 1)
      ne = 1;
    if (s->nn + ne > SFE_MAX_NODES)
      return dm_error_set(err, DM_EINPUT,
                          "discretized stack: more than %d nodes (n_elem "
                          "%d)",
                          SFE_MAX_NODES, s->o.n_elem);
    for (int e = 1; e <= ne; e++)
      s->r[s->nn++] = e == ne ? hi : lo + (hi - lo) * e / ne;
  }
  s->seat = -1;
  for (int n = 0; n < s->nn; n++)
    if (fabs(s->r[n] - g->r_seat) <= tol)
      s->seat = n;
  for (int k = 0; k < g->n; k++) {
    s->last[k] = -1;
    if (!dm_stack_is_plate(g, k))
      continue;
    for (int n = 0; n < s->nn; n++)
      if (fabs(s->r[n] - 0.5 * g->d[k]) <= tol)
        s->last[k] = n;
    s->mat[k] = dm_platefe_material(g->E, g->nu, g->t[k]);
  }
  return DM_OK;
}

/* Node-major numbering (node, then disc, then w, w', u, u'), so that the
 * band is a node's unknowns wide. The clamp node keeps only u'. */
static int sfe_number(dm_stackfe *s, dm_error *err) {
  const dm_stack_geom *g = &s->g;
  const size_t sz = (size_t)g->n * (size_t)s->nn * (size_t)s->nd;
  s->dof = malloc(sz * sizeof *s->dof);
  if (!s->dof)
    return dm_error_set(err, DM_ENOMEM, "out of memory");
  for (size_t i = 0; i < sz; i++)
    s->dof[i] = -1;
  int idx = 0;
  for (int n = 0; n < s->nn; n++)
    for (int k = 0; k < g->n; k++) {
      if (s->last[k] < n)
        continue;
      for (int c = 0; c < s->nd; c++)
        if (n > 0 || c == 3)
          s->dof[(k * s->nn + n) * s->nd + c] = idx++;
    }
  s->n_dof = idx;
  int bw = 0;
  for (int k = 0; k < g->n; k++)
    for (int n = 0; n < s->last[k]; n++) {
      int lo = idx, hi = -1;
      for (int m = n; m <= n + 1; m++)
        for (int c = 0; c < s->nd; c++) {
          const int d = sfe_dof(s, k, m, c);
          if (d >= 0) {
            lo = d < lo ? d : lo;
            hi = d > hi ? d : hi;
          }
        }
      bw = hi - lo > bw ? hi - lo : bw;
    }
  /* contacts couple the discs at one node */
  for (int n = 1; n < s->nn; n++) {
    int lo = idx, hi = -1;
    for (int k = 0; k < g->n; k++) {
      const int d = s->last[k] >= n ? sfe_dof(s, k, n, 0) : -1;
      if (d >= 0) {
        lo = d < lo ? d : lo;
        hi = d > hi ? d : hi;
      }
    }
    bw = hi - lo > bw ? hi - lo : bw;
  }
  const size_t n = (size_t)s->n_dof;
  s->x = calloc(6 * n, sizeof *s->x);
  if (!s->x || dm_band_init(&s->K, s->n_dof, bw))
    return dm_error_set(err, DM_ENOMEM, "out of memory");
  s->dx = s->x + n;
  s->R = s->dx + n;
  s->f1 = s->R + n;
  s->xt = s->f1 + n;
  s->v = s->xt + n;
  return DM_OK;
}

/* Every node where two discs face each other with no disc between that
 * covers the radius; the initial gap is the thickness of the discs between
 * (spacers and smaller discs). */
static int sfe_contacts(dm_stackfe *s, dm_error *err) {
  const dm_stack_geom *g = &s->g;
  s->con = malloc((size_t)s->nn * (size_t)g->n * sizeof *s->con);
  if (!s->con)
    return dm_error_set(err, DM_ENOMEM, "out of memory");
  s->n_con = 0;
  for (int n = 1; n < s->nn; n++) {
    int prev = -1;
    for (int k = 0; k < g->n; k++) {
      if (s->last[k] < n)
        continue;
      if (prev >= 0) {
        double g0 = 0.0;
        for (int m = prev + 1; m < k; m++)
          g0 += g->t[m];
        double len = 0.5 * (s->r[n] - s->r[n - 1]);
        if (n + 1 < s->nn && s->last[prev] > n && s->last[k] > n)
          len += 0.5 * (s->r[n + 1] - s->r[n]);
        s->con[s->n_con++] =
            (sfe_con){n, prev, k, g0, 2.0 * sfe_pi * s->r[n] * len};
      }
      prev = k;
    }
  }
  return DM_OK;
}

/* The unit pressure on the front disc's face r_port..r_seat. */
static void sfe_load(dm_stackfe *s) {
  memset(s->f1, 0, (size_t)s->n_dof * sizeof *s->f1);
  const double tol = 1e-9 * s->L;
  for (int n = 0; n < s->last[0]; n++) {
    if (s->r[n] < s->g.r_port - tol || s->r[n + 1] > s->g.r_seat + tol)
      continue;
    double f[4] = {0};
    dm_platefe_pressure(s->r[n], s->r[n + 1], 1.0, f);
    const int d[4] = {sfe_dof(s, 0, n, 0), sfe_dof(s, 0, n, 1),
                      sfe_dof(s, 0, n + 1, 0), sfe_dof(s, 0, n + 1, 1)};
    for (int i = 0; i < 4; i++)
      if (d[i] >= 0)
        s->f1[d[i]] += f[i];
  }
}

/* ---- energy, gradient, tangent ------------------------------------------- */

static double sfe_xv(const double *x, int d) { return d >= 0 ? x[d] : 0.0; }

/* Total potential energy at x and dp; adds the gradient to R and the
 * tangent to K when they are not NULL. */
static double sfe_assemble(dm_stackfe *s, const double *x, double dp, double *R,
                           dm_band *K) {
  const dm_stack_geom *g = &s->g;
  const int mem = s->o.membrane, nl = mem ? 8 : 4;
  /* local order: w0 w0' w1 w1' (u0 u0' u1 u1') */
  static const int node_of[8] = {0, 0, 1, 1, 0, 0, 1, 1};
  static const int comp_of[8] = {0, 1, 0, 1, 2, 3, 2, 3};
  double U = 0.0;
  for (int k = 0; k < g->n; k++)
    for (int n = 0; n < s->last[k]; n++) {
      int d[8];
      double xl[8], gl[8] = {0}, Hl[64] = {0};
      for (int i = 0; i < nl; i++) {
        d[i] = sfe_dof(s, k, n + node_of[i], comp_of[i]);
        xl[i] = sfe_xv(x, d[i]);
      }
      U += dm_platefe_element(s->r[n], s->r[n + 1], &s->mat[k], mem, xl,
                              R ? gl : NULL, K ? Hl : NULL);
      for (int i = 0; i < nl; i++) {
        if (d[i] < 0)
          continue;
        if (R)
          R[d[i]] += gl[i];
        if (K)
          for (int j = 0; j <= i; j++)
            if (d[j] >= 0)
              dm_band_add(K, d[i], d[j], Hl[i * nl + j]);
      }
    }
  for (int m = 0; m < s->n_con; m++) {
    const sfe_con *c = &s->con[m];
    const int di = sfe_dof(s, c->i, c->n, 0), dj = sfe_dof(s, c->j, c->n, 0);
    const double gap = c->g0 + x[dj] - x[di];
    double H, R2;
    const double F = c->area * s->kc * sfe_ramp(-gap, s->eps, &H, &R2);
    U += c->area * s->kc * R2;
    if (R) {
      R[dj] -= F;
      R[di] += F;
    }
    if (K) {
      const double kt = c->area * s->kc * H;
      dm_band_add(K, di, di, kt);
      dm_band_add(K, dj, dj, kt);
      dm_band_add(K, di, dj, -kt);
    }
  }
  const int d0 = sfe_dof(s, 0, s->seat, 0);
  double H, R2;
  const double gs = x[d0] - g->preload;
  const double Fs = s->k_seat * sfe_ramp(-gs, s->eps, &H, &R2);
  U += s->k_seat * R2;
  if (R)
    R[d0] -= Fs;
  if (K)
    dm_band_add(K, d0, d0, s->k_seat * H);
  if (g->y_max > 0.0) {
    const double gt = g->preload + g->y_max - x[d0];
    const double Ft = s->k_seat * sfe_ramp(-gt, s->eps, &H, &R2);
    U += s->k_seat * R2;
    if (R)
      R[d0] += Ft;
    if (K)
      dm_band_add(K, d0, d0, s->k_seat * H);
  }
  for (int i = 0; i < s->n_dof; i++) {
    U -= dp * s->f1[i] * x[i];
    if (R)
      R[i] -= dp * s->f1[i];
  }
  return U;
}

/* Scale of each kind of unknown for the step test. */
static void sfe_scales(const dm_stackfe *s, double sc[4]) {
  double tmin = HUGE_VAL, wmax = 0.0;
  for (int k = 0; k < s->g.n; k++)
    tmin = fmin(tmin, s->g.t[k]);
  for (int k = 0; k < s->g.n; k++)
    for (int n = 1; n <= s->last[k]; n++)
      wmax = fmax(wmax, fabs(s->x[sfe_dof(s, k, n, 0)]));
  const double W = fmax(wmax, tmin);
  sc[0] = W;
  sc[1] = W / s->L;
  sc[2] = 1e-3 * W;
  sc[3] = 1e-3 * W / s->L;
}

static int sfe_factor(dm_stackfe *s, double dp, dm_error *err) {
  dm_band_zero(&s->K);
  memset(s->R, 0, (size_t)s->n_dof * sizeof *s->R);
  sfe_assemble(s, s->x, dp, s->R, &s->K);
  if (dm_band_factor(&s->K))
    return dm_error_set(err, DM_EINPUT,
                        "discretized stack: tangent stiffness not positive "
                        "definite at dp = %g bar (the discs buckle?)",
                        dp * 1e-5);
  return DM_OK;
}

static int sfe_newton(dm_stackfe *s, double dp, int *iters, dm_error *err) {
  const int n = s->n_dof;
  double sc[4];
  for (int it = 0; it < sfe_max_iter; it++) {
    int rc = sfe_factor(s, dp, err);
    if (rc)
      return rc;
    const double U0 = sfe_assemble(s, s->x, dp, NULL, NULL);
    double dec = 0.0;
    for (int i = 0; i < n; i++)
      s->dx[i] = -s->R[i];
    dm_band_solve(&s->K, s->dx);
    for (int i = 0; i < n; i++)
      dec -= s->dx[i] * s->R[i];
    sfe_scales(s, sc);
    double step = 0.0;
    for (int k = 0; k < s->g.n; k++)
      for (int m = 0; m <= s->last[k]; m++)
        for (int c = 0; c < s->nd; c++) {
          const int d = sfe_dof(s, k, m, c);
          if (d >= 0)
            step = fmax(step, fabs(s->dx[d]) / sc[c]);
        }
    double alpha = 1.0;
    for (int ls = 0; ls < 40; ls++) {
      for (int i = 0; i < n; i++)
        s->xt[i] = s->x[i] + alpha * s->dx[i];
      const double U1 = sfe_assemble(s, s->xt, dp, NULL, NULL);
      if (U1 <= U0 - 1e-4 * alpha * dec ||
          fabs(U1 - U0) <= 1e-13 * (fabs(U0) + fabs(U1)) || step < sfe_tol)
        break;
      alpha *= 0.5;
    }
    memcpy(s->x, s->xt, (size_t)n * sizeof *s->x);
    if (alpha * step < sfe_tol) {
      *iters = it + 1;
      s->dp = dp;
      return sfe_factor(s, dp, err);
    }
  }
  return dm_error_set(err, DM_EINPUT,
                      "discretized stack: Newton did not converge at dp = %g "
                      "bar",
                      dp * 1e-5);
}

/* Rates and forces at the converged state (K factored there). */
static void sfe_point(dm_stackfe *s, dm_stackfe_point *pt) {
  const dm_stack_geom *g = &s->g;
  const int n = s->n_dof;
  memcpy(s->v, s->f1, (size_t)n * sizeof *s->v);
  dm_band_solve(&s->K, s->v);
  memset(pt, 0, sizeof *pt);
  pt->dp = s->dp;
  const int d0 = sfe_dof(s, 0, s->seat, 0);
  double H, R2;
  const double gs = s->x[d0] - g->preload;
  pt->F_seat = s->k_seat * sfe_ramp(-gs, s->eps, &H, &R2);
  pt->lift = gs + pt->F_seat / s->k_seat;
  pt->dlift = s->v[d0] * (1.0 - H);
  if (g->y_max > 0.0) {
    pt->F_stop =
        s->k_seat * sfe_ramp(s->x[d0] - g->preload - g->y_max, s->eps, &H, &R2);
    pt->lift -= pt->F_stop / s->k_seat;
    pt->dlift -= s->v[d0] * H;
  }
  for (int i = 0; i < n; i++) {
    pt->V += s->f1[i] * s->x[i];
    pt->dV += s->f1[i] * s->v[i];
  }
  const int mem = s->o.membrane;
  double fric = 0.0, fric_s = 0.0;
  for (int m = 0; m < s->n_con; m++) {
    const sfe_con *c = &s->con[m];
    const int di = sfe_dof(s, c->i, c->n, 0), dj = sfe_dof(s, c->j, c->n, 0);
    const double gap = c->g0 + s->x[dj] - s->x[di];
    const double N = c->area * s->kc * sfe_ramp(-gap, s->eps, &H, &R2);
    double ds = 0.5 * (g->t[c->i] * s->v[sfe_dof(s, c->i, c->n, 1)] +
                       g->t[c->j] * s->v[sfe_dof(s, c->j, c->n, 1)]);
    if (mem)
      ds += s->v[sfe_dof(s, c->j, c->n, 2)] - s->v[sfe_dof(s, c->i, c->n, 2)];
    pt->N_discs += N;
    fric += N * fabs(ds);
    fric_s += N * ds * ds;
  }
  /* the front disc's face slides on the land */
  double ds = 0.5 * g->t[0] * s->v[sfe_dof(s, 0, s->seat, 1)];
  if (mem)
    ds += s->v[sfe_dof(s, 0, s->seat, 2)];
  fric += (pt->F_seat + pt->F_stop) * fabs(ds);
  fric_s += (pt->F_seat + pt->F_stop) * ds * ds;
  pt->fric = fric;
  pt->phi_mu = pt->dV > 0.0 ? fric / pt->dV : 0.0;
  pt->slip = fric > 0.0 ? fric_s / fric : 0.0;
}

/* ---- public ------------------------------------------------------------- */

int dm_stackfe_new(const dm_stack_geom *g, const dm_stackfe_opt *o,
                   dm_stackfe **out, dm_error *err) {
  *out = NULL;
  dm_stack *fm; /* the force method checks the geometry */
  int rc = dm_stack_new(g, &fm, err);
  if (rc)
    return rc;
  dm_stack_free(fm);
  if (o->n_elem < 2 || o->n_elem > 256)
    return dm_error_set(err, DM_EINPUT,
                        "n_elem must be 2..256 elements (got %d)", o->n_elem);
  dm_stackfe *s = calloc(1, sizeof *s);
  if (!s)
    return dm_error_set(err, DM_ENOMEM, "out of memory");
  s->g = *g;
  s->o = *o;
  s->nd = o->membrane ? 4 : 2;
  if ((rc = sfe_mesh(s, err)) || (rc = sfe_number(s, err)) ||
      (rc = sfe_contacts(s, err))) {
    dm_stackfe_free(s);
    return rc;
  }
  sfe_load(s);
  double Dmax = 0.0, tmin = HUGE_VAL;
  for (int k = 0; k < g->n; k++) {
    tmin = fmin(tmin, g->t[k]);
    if (s->last[k] >= 0)
      Dmax = fmax(Dmax, s->mat[k].D);
  }
  const double h = s->L / o->n_elem;
  s->kc =
      o->k_contact > 0.0 ? o->k_contact : sfe_k_factor * Dmax / (h * h * h * h);
  s->eps = sfe_eps_rel * tmin;
  /* the land as one node's area of contact */
  s->k_seat = s->kc * 2.0 * sfe_pi * g->r_seat * h;
  int it;
  if ((rc = sfe_newton(s, 0.0, &it, err))) {
    dm_stackfe_free(s);
    return rc;
  }
  *out = s;
  return DM_OK;
}

void dm_stackfe_free(dm_stackfe *s) {
  if (!s)
    return;
  dm_band_free(&s->K);
  free(s->x);
  free(s->dof);
  free(s->con);
  free(s);
}

int dm_stackfe_solve(dm_stackfe *s, double dp, dm_stackfe_point *pt,
                     dm_error *err) {
  /* predictor: the tangent at the present state */
  const double step = dp - s->dp;
  if (step != 0.0) {
    memcpy(s->v, s->f1, (size_t)s->n_dof * sizeof *s->v);
    dm_band_solve(&s->K, s->v);
    for (int i = 0; i < s->n_dof; i++)
      s->x[i] += step * s->v[i];
  }
  int it = 0, rc = sfe_newton(s, dp, &it, err);
  if (rc)
    return rc;
  if (pt) {
    sfe_point(s, pt);
    pt->iterations = it;
  }
  return DM_OK;
}

/* The element of disc k holding r, or -1 outside the disc. */
static int sfe_element(const dm_stackfe *s, int k, double r) {
  if (k < 0 || k >= s->g.n || s->last[k] < 1 || r < s->r[0] ||
      r > s->r[s->last[k]] * (1.0 + 1e-12))
    return -1;
  int e = 0;
  while (e < s->last[k] - 1 && r > s->r[e + 1])
    e++;
  return e;
}

double dm_stackfe_w(const dm_stackfe *s, int k, double r, double *slope) {
  const int e = sfe_element(s, k, r);
  if (slope)
    *slope = 0.0;
  if (e < 0)
    return 0.0;
  const double x[4] = {sfe_xv(s->x, sfe_dof(s, k, e, 0)),
                       sfe_xv(s->x, sfe_dof(s, k, e, 1)),
                       sfe_xv(s->x, sfe_dof(s, k, e + 1, 0)),
                       sfe_xv(s->x, sfe_dof(s, k, e + 1, 1))};
  return dm_platefe_interp(s->r[e], s->r[e + 1], x, r, slope);
}

double dm_stackfe_u(const dm_stackfe *s, int k, double r) {
  const int e = sfe_element(s, k, r);
  if (e < 0 || !s->o.membrane)
    return 0.0;
  const double x[4] = {sfe_xv(s->x, sfe_dof(s, k, e, 2)),
                       sfe_xv(s->x, sfe_dof(s, k, e, 3)),
                       sfe_xv(s->x, sfe_dof(s, k, e + 1, 2)),
                       sfe_xv(s->x, sfe_dof(s, k, e + 1, 3))};
  return dm_platefe_interp(s->r[e], s->r[e + 1], x, r, NULL);
}

int dm_stackfe_n_contacts(const dm_stackfe *s) { return s->n_con; }

double dm_stackfe_contact(const dm_stackfe *s, int m, double *r, int *i, int *j,
                          double *area) {
  const sfe_con *c = &s->con[m];
  const double gap =
      c->g0 + s->x[sfe_dof(s, c->j, c->n, 0)] - s->x[sfe_dof(s, c->i, c->n, 0)];
  double H, R2;
  if (r)
    *r = s->r[c->n];
  if (i)
    *i = c->i;
  if (j)
    *j = c->j;
  if (area)
    *area = c->area;
  return c->area * s->kc * sfe_ramp(-gap, s->eps, &H, &R2);
}

/* The seat force falls linearly in dp while the contacts keep their state:
 * Newton steps on F_seat(dp) = 0 inside a bracket, else bisection. */
int dm_stackfe_open(dm_stackfe *s, double *p_open, dm_error *err) {
  dm_stackfe_point pt;
  int rc = dm_stackfe_solve(s, s->dp, &pt, err);
  if (rc)
    return rc;
  const double F0 = pt.F_seat;
  const int d0 = sfe_dof(s, 0, s->seat, 0);
  double lo = s->dp, hi = HUGE_VAL, p = s->dp;
  for (int it = 0; it < 200 && F0 > 0.0; it++) {
    /* d F_seat / d dp from the tangent (s->v = dx/d(dp) after a solve) */
    double H, R2;
    sfe_ramp(s->g.preload - s->x[d0], s->eps, &H, &R2);
    const double rate = -s->k_seat * H * s->v[d0];
    double next = pt.F_seat > 0.0 && rate < 0.0 ? p - pt.F_seat / rate : NAN;
    if (!(next > lo && next < hi))
      next = isfinite(hi) ? 0.5 * (lo + hi) : 2.0 * p + 1e5;
    p = next;
    if ((rc = dm_stackfe_solve(s, p, &pt, err)))
      return rc;
    if (pt.F_seat > 0.0)
      lo = p;
    else
      hi = p;
    if ((pt.F_seat > 0.0 && pt.F_seat <= 1e-9 * F0) ||
        (isfinite(hi) && hi - lo <= 1e-10 * hi)) {
      *p_open = pt.F_seat > 0.0 ? p : 0.5 * (lo + hi);
      return DM_OK;
    }
  }
  if (!(F0 > 0.0)) {
    *p_open = s->dp;
    return DM_OK;
  }
  return dm_error_set(err, DM_EINPUT,
                      "discretized stack: no opening pressure found");
}

int dm_stackfe_path_new(const dm_stack_geom *g, const dm_stackfe_opt *o,
                        double dp_max, double dp_step, dm_stackfe_path *path,
                        dm_error *err) {
  memset(path, 0, sizeof *path);
  dm_stackfe *s;
  int rc = dm_stackfe_new(g, o, &s, err);
  if (rc)
    return rc;
  double p_open;
  if ((rc = dm_stackfe_open(s, &p_open, err)))
    goto done;
  path->p_open = p_open;
  if (!(p_open < dp_max)) {
    rc = dm_error_set(err, DM_EINPUT,
                      "the stack opens at %g bar, above dp_max = %g bar",
                      p_open * 1e-5, dp_max * 1e-5);
    goto done;
  }
  enum { below = 12, above = DM_STACKFE_MAX_PTS - 8 - below - 1 };
  double ps[DM_STACKFE_MAX_PTS];
  int np = 0;
  const double gap = fmax(dp_step, 1.0);
  for (int k = 0; k < below; k++)
    if (k == 0 || p_open * k / below > ps[np - 1] + gap)
      ps[np++] = p_open * k / below;
  if (p_open > ps[np - 1] + 1.0)
    ps[np++] = p_open;
  for (int k = 1; k <= above; k++) {
    const double f = (double)k / above, pk = p_open + (dp_max - p_open) * f * f;
    if (k == above || pk > ps[np - 1] + gap)
      ps[np++] = pk;
  }
  /* trace upwards from dp = 0 */
  for (int k = 0; k < np; k++)
    if ((rc = dm_stackfe_solve(s, ps[k], &path->pt[k], err)))
      goto done;
  path->n = np;
done:
  dm_stackfe_free(s);
  return rc;
}

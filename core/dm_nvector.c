/* Optimized serial N_Vector operations with SUNDIALS' arithmetic; see
 * dm_nvector.h. Reductions keep their order (no reassociation), so they
 * round as the library's loops do. */
#include "dm_nvector.h"

#include <math.h>

#define NVEC_N(v) ((long)NV_LENGTH_S(v))
#define NVEC_D(v) (NV_DATA_S(v))

/* z = a x + b y, with SUNDIALS' special cases: those that round
 * differently from a x + b y (c (x + y), c (x - y)) are kept as such. */
static void nvec_linearsum(realtype a, N_Vector x, realtype b, N_Vector y,
                           N_Vector z) {
  const long n = NVEC_N(x);
  realtype *xd = NVEC_D(x), *yd = NVEC_D(y), *zd = NVEC_D(z);
  if ((b == 1.0 && z == y) || (a == 1.0 && z == x)) {
    /* y += a x (or x += b y) */
    const realtype c = b == 1.0 && z == y ? a : b;
    const realtype *s = b == 1.0 && z == y ? xd : yd;
    realtype *d = zd;
    if (c == 1.0)
      for (long i = 0; i < n; i++)
        d[i] += s[i];
    else if (c == -1.0)
      for (long i = 0; i < n; i++)
        d[i] -= s[i];
    else
      for (long i = 0; i < n; i++)
        d[i] += c * s[i];
    return;
  }
  if (a == 1.0 && b == 1.0) {
    for (long i = 0; i < n; i++)
      zd[i] = xd[i] + yd[i];
    return;
  }
  if ((a == 1.0 && b == -1.0) || (a == -1.0 && b == 1.0)) {
    const realtype *p = a == 1.0 ? xd : yd, *m = a == 1.0 ? yd : xd;
    for (long i = 0; i < n; i++)
      zd[i] = p[i] - m[i];
    return;
  }
  if (a == 1.0 || b == 1.0) {
    /* c v + w with w the vector of coefficient 1 */
    const realtype c = a == 1.0 ? b : a;
    const realtype *v = a == 1.0 ? yd : xd, *w = a == 1.0 ? xd : yd;
    for (long i = 0; i < n; i++)
      zd[i] = c * v[i] + w[i];
    return;
  }
  if (a == -1.0 || b == -1.0) {
    /* c v - w with w the vector of coefficient -1 */
    const realtype c = a == -1.0 ? b : a;
    const realtype *v = a == -1.0 ? yd : xd, *w = a == -1.0 ? xd : yd;
    for (long i = 0; i < n; i++)
      zd[i] = c * v[i] - w[i];
    return;
  }
  if (a == b) {
    for (long i = 0; i < n; i++)
      zd[i] = a * (xd[i] + yd[i]);
    return;
  }
  if (a == -b) {
    for (long i = 0; i < n; i++)
      zd[i] = a * (xd[i] - yd[i]);
    return;
  }
  for (long i = 0; i < n; i++)
    zd[i] = a * xd[i] + b * yd[i];
}

static void nvec_const(realtype c, N_Vector z) {
  const long n = NVEC_N(z);
  realtype *zd = NVEC_D(z);
  for (long i = 0; i < n; i++)
    zd[i] = c;
}

static void nvec_prod(N_Vector x, N_Vector y, N_Vector z) {
  const long n = NVEC_N(x);
  const realtype *xd = NVEC_D(x), *yd = NVEC_D(y);
  realtype *zd = NVEC_D(z);
  for (long i = 0; i < n; i++)
    zd[i] = xd[i] * yd[i];
}

static void nvec_div(N_Vector x, N_Vector y, N_Vector z) {
  const long n = NVEC_N(x);
  const realtype *xd = NVEC_D(x), *yd = NVEC_D(y);
  realtype *zd = NVEC_D(z);
  for (long i = 0; i < n; i++)
    zd[i] = xd[i] / yd[i];
}

/* z = c x; c = 1 and -1 are exact copies / negations either way. */
static void nvec_scale(realtype c, N_Vector x, N_Vector z) {
  const long n = NVEC_N(x);
  const realtype *xd = NVEC_D(x);
  realtype *zd = NVEC_D(z);
  for (long i = 0; i < n; i++)
    zd[i] = c * xd[i];
}

static void nvec_abs(N_Vector x, N_Vector z) {
  const long n = NVEC_N(x);
  const realtype *xd = NVEC_D(x);
  realtype *zd = NVEC_D(z);
  for (long i = 0; i < n; i++)
    zd[i] = fabs(xd[i]);
}

static void nvec_inv(N_Vector x, N_Vector z) {
  const long n = NVEC_N(x);
  const realtype *xd = NVEC_D(x);
  realtype *zd = NVEC_D(z);
  for (long i = 0; i < n; i++)
    zd[i] = 1.0 / xd[i];
}

static void nvec_addconst(N_Vector x, realtype b, N_Vector z) {
  const long n = NVEC_N(x);
  const realtype *xd = NVEC_D(x);
  realtype *zd = NVEC_D(z);
  for (long i = 0; i < n; i++)
    zd[i] = xd[i] + b;
}

static realtype nvec_maxnorm(N_Vector x) {
  const long n = NVEC_N(x);
  const realtype *xd = NVEC_D(x);
  realtype m = 0.0;
  for (long i = 0; i < n; i++)
    if (fabs(xd[i]) > m)
      m = fabs(xd[i]);
  return m;
}

static realtype nvec_min(N_Vector x) {
  const long n = NVEC_N(x);
  const realtype *xd = NVEC_D(x);
  realtype m = n > 0 ? xd[0] : 0.0;
  for (long i = 1; i < n; i++)
    if (xd[i] < m)
      m = xd[i];
  return m;
}

static realtype nvec_wsqrsum(N_Vector x, N_Vector w) {
  const long n = NVEC_N(x);
  const realtype *xd = NVEC_D(x), *wd = NVEC_D(w);
  realtype s = 0.0;
  for (long i = 0; i < n; i++) {
    const realtype p = xd[i] * wd[i];
    s += p * p;
  }
  return s;
}

static realtype nvec_wsqrsummask(N_Vector x, N_Vector w, N_Vector id) {
  const long n = NVEC_N(x);
  const realtype *xd = NVEC_D(x), *wd = NVEC_D(w), *md = NVEC_D(id);
  realtype s = 0.0;
  for (long i = 0; i < n; i++)
    if (md[i] > 0.0) {
      const realtype p = xd[i] * wd[i];
      s += p * p;
    }
  return s;
}

static realtype nvec_wrmsnorm(N_Vector x, N_Vector w) {
  return sqrt(nvec_wsqrsum(x, w) / (realtype)NVEC_N(x));
}

static realtype nvec_wrmsnormmask(N_Vector x, N_Vector w, N_Vector id) {
  return sqrt(nvec_wsqrsummask(x, w, id) / (realtype)NVEC_N(x));
}

void dm_nvector_fast_ops(N_Vector v) {
  N_Vector_Ops o = v->ops;
  o->nvlinearsum = nvec_linearsum;
  o->nvconst = nvec_const;
  o->nvprod = nvec_prod;
  o->nvdiv = nvec_div;
  o->nvscale = nvec_scale;
  o->nvabs = nvec_abs;
  o->nvinv = nvec_inv;
  o->nvaddconst = nvec_addconst;
  o->nvmaxnorm = nvec_maxnorm;
  o->nvmaxnormlocal = nvec_maxnorm;
  o->nvmin = nvec_min;
  o->nvminlocal = nvec_min;
  o->nvwrmsnorm = nvec_wrmsnorm;
  o->nvwrmsnormmask = nvec_wrmsnormmask;
  o->nvwsqrsumlocal = nvec_wsqrsum;
  o->nvwsqrsummasklocal = nvec_wsqrsummask;
}

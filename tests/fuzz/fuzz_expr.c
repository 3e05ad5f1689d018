/* Fuzz target: the YAML-equation expression compiler (dm_expr) and its
 * evaluator. The first byte selects the flags (bit 0: an equation
 * "lhs = rhs"), the rest is the source text. A compiled expression is
 * evaluated at three points with and without gradient, and its Jacobian
 * row is accumulated, each in a workspace of exactly dm_expr_work_size()
 * doubles, so that ASan sees any write past it. Invariants that abort:
 * a successful evaluation gives a finite value, the same value with and
 * without gradient, and dependencies inside the symbol table. */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "dm_expr.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

/* Names an equation type gives an expression: parameters, the ports'
 * across values, internal unknowns, time. */
static const dm_expr_sym syms[] = {
    {"Cd", DM_EXPR_PARAM, 0},    {"A", DM_EXPR_PARAM, 1},
    {"dp_cr", DM_EXPR_PARAM, 2}, {"k", DM_EXPR_PARAM, 3},
    {"a.p", DM_EXPR_Y, 0},       {"b.p", DM_EXPR_Y, 1},
    {"Q", DM_EXPR_Y, 2},         {"x", DM_EXPR_Y, 3},
    {"v", DM_EXPR_Y, 4},         {"t", DM_EXPR_T, 0},
};
enum { N_SYMS = sizeof syms / sizeof syms[0], N_Y = 5 };

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  if (size < 1 || size > DM_EXPR_MAX_LEN + 64)
    return 0;
  unsigned flags = (data[0] & 1u) ? DM_EXPR_EQUATION : 0;
  char *src = malloc(size);
  if (!src)
    return 0;
  memcpy(src, data + 1, size - 1);
  src[size - 1] = '\0';
  dm_error err = {0};
  dm_expr *e = NULL;
  int rc = dm_expr_compile(src, syms, N_SYMS, flags, &e, &err);
  free(src);
  if (rc != DM_OK) {
    if (e || !err.msg[0] || (rc != DM_EINPUT && rc != DM_ENOMEM))
      abort(); /* a refusal names its reason and returns nothing */
    return 0;
  }
  size_t nd = dm_expr_n_deps(e), nw = dm_expr_work_size(e);
  for (size_t k = 0; k < nd; k++) {
    int deriv, slot;
    dm_expr_dep(e, k, &deriv, &slot);
    if ((deriv != 0 && deriv != 1) || slot < 0 || slot >= N_Y)
      abort();
  }
  double *work = malloc((nw ? nw : 1) * sizeof *work);
  double *grad = malloc((nd ? nd : 1) * sizeof *grad);
  double row[N_Y];
  static const double p[4] = {0.7, 1e-6, 10.0, 2e4};
  static const double pts[3][2][N_Y] = {
      {{50e5, 1e5, 1e-4, 0.01, 0.5}, {0, 0, 0, 0.5, -3}},
      {{0, 0, 0, 0, 0}, {0, 0, 0, 0, 0}},
      {{-2.5, 1e300, -1e-300, -7, 3}, {1, -1, 2, -2, 0.25}}};
  for (int i = 0; work && grad && i < 3; i++) {
    dm_expr_env env = {.t = 0.25 * i, .p = p, .y = pts[i][0], .yp = pts[i][1]};
    double v1, v2;
    int r1 = dm_expr_eval(e, &env, work, &v1, NULL);
    int r2 = dm_expr_eval(e, &env, work, &v2, grad);
    if (r1 == 0 && !isfinite(v1))
      abort();
    if (r1 == 0 && r2 == 0 && memcmp(&v1, &v2, sizeof v1) != 0)
      abort();
    memset(row, 0, sizeof row);
    dm_expr_add_jacobian(e, &env, work, 2.0, -1.0, row);
  }
  free(work);
  free(grad);
  dm_expr_free(e);
  return 0;
}

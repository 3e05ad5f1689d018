/* "%.10g" without printf's slow path; see dm_numfmt.h. */
#include "dm_numfmt.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>

/* 10^k, k = 0..27: exact in long double (5^27 < 2^63), so scaling by one
 * of them is a single correctly rounded operation. */
static const long double numfmt_p10[28] = {
    1e0L,  1e1L,  1e2L,  1e3L,  1e4L,  1e5L,  1e6L,  1e7L,  1e8L,  1e9L,
    1e10L, 1e11L, 1e12L, 1e13L, 1e14L, 1e15L, 1e16L, 1e17L, 1e18L, 1e19L,
    1e20L, 1e21L, 1e22L, 1e23L, 1e24L, 1e25L, 1e26L, 1e27L};

/* |v| * 10^(9 - e) in long double, or -1 when 9 - e is out of the table. */
static long double numfmt_scale(double a, int e) {
  const int k = 9 - e;
  if (k >= 0)
    return k <= 27 ? (long double)a * numfmt_p10[k] : -1.0L;
  return -k <= 27 ? (long double)a / numfmt_p10[-k] : -1.0L;
}

int dm_numfmt_g10(char *buf, size_t len, double v) {
  const double a = fabs(v);
  /* long double must carry at least 64 bits for the guard below */
  if (sizeof(long double) < 10 || !(a >= 1e-18 && a < 1e37) || len < 32)
    return snprintf(buf, len, "%.10g", v);
  int e = (int)floor(log10(a));
  long double m = numfmt_scale(a, e);
  if (m >= 0.0L && m < 1e9L)
    m = numfmt_scale(a, --e);
  else if (m >= 1e10L)
    m = numfmt_scale(a, ++e);
  if (!(m >= 1e9L && m < 1e10L))
    return snprintf(buf, len, "%.10g", v);
  /* m carries a relative error below 2^-64 (< 6e-10 absolute): a
   * fraction that far from 1/2 rounds as the exact value does. */
  const long double r = floorl(m), f = m - r;
  if (fabsl(f - 0.5L) < 1e-7L)
    return snprintf(buf, len, "%.10g", v);
  uint64_t R = (uint64_t)r + (f > 0.5L);
  if (R == 10000000000u) {
    R = 1000000000u;
    e++;
  }
  char d[10];
  for (int i = 9; i >= 0; i--) {
    d[i] = (char)('0' + R % 10u);
    R /= 10u;
  }
  int nd = 10; /* significant digits left after dropping trailing zeros */
  while (nd > 1 && d[nd - 1] == '0')
    nd--;
  char *p = buf;
  if (v < 0)
    *p++ = '-';
  if (e < -4 || e >= 10) {
    *p++ = d[0];
    if (nd > 1) {
      *p++ = '.';
      for (int i = 1; i < nd; i++)
        *p++ = d[i];
    }
    *p++ = 'e';
    *p++ = e < 0 ? '-' : '+';
    const int x = e < 0 ? -e : e;
    *p++ = (char)('0' + x / 10);
    *p++ = (char)('0' + x % 10);
  } else if (e >= 0) {
    for (int i = 0; i <= e; i++)
      *p++ = d[i];
    if (nd > e + 1) {
      *p++ = '.';
      for (int i = e + 1; i < nd; i++)
        *p++ = d[i];
    }
  } else {
    *p++ = '0';
    *p++ = '.';
    for (int i = 0; i < -e - 1; i++)
      *p++ = '0';
    for (int i = 0; i < nd; i++)
      *p++ = d[i];
  }
  *p = '\0';
  return (int)(p - buf);
}

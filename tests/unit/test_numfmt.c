/* dm_numfmt_g10 writes what snprintf "%.10g" writes, character for
 * character: random values over the whole fast range and beyond, values
 * next to rounding ties of the tenth digit, next to powers of ten (where
 * the exponent and the notation change), integers, and special values. */
#include <float.h>
#include <stdint.h>
#include <string.h>

#include "dm_numfmt.h"
#include "dm_test.h"

static long numfmt_bad;

static void numfmt_one(double v) {
  char want[64], got[64];
  int nw = snprintf(want, sizeof want, "%.10g", v);
  int ng = dm_numfmt_g10(got, sizeof got, v);
  if (strcmp(want, got) != 0 || nw != ng) {
    if (numfmt_bad++ < 10)
      printf("  %.17g: snprintf '%s', dm_numfmt_g10 '%s' (%d)\n", v, want, got,
             ng);
  }
}

/* xorshift64*: a fixed sequence, so a failure reproduces */
static uint64_t numfmt_state = 0x9e3779b97f4a7c15u;
static uint64_t numfmt_rand(void) {
  numfmt_state ^= numfmt_state >> 12;
  numfmt_state ^= numfmt_state << 25;
  numfmt_state ^= numfmt_state >> 27;
  return numfmt_state * 2685821657736338717u;
}
static double numfmt_unit(void) {
  return (double)(numfmt_rand() >> 11) * 0x1.0p-53;
}

int main(void) {
  /* random mantissas and exponents, 1e-25 .. 1e40, both signs */
  for (long i = 0; i < 2000000; i++) {
    double v = pow(10.0, -25.0 + 65.0 * numfmt_unit());
    numfmt_one(i & 1 ? -v : v);
  }
  CHECK(numfmt_bad == 0, "%ld random values differ", numfmt_bad);
  numfmt_bad = 0;
  /* random bit patterns: any finite double */
  for (long i = 0; i < 500000; i++) {
    uint64_t b = numfmt_rand();
    double v;
    memcpy(&v, &b, sizeof v);
    if (isfinite(v))
      numfmt_one(v);
  }
  CHECK(numfmt_bad == 0, "%ld random bit patterns differ", numfmt_bad);
  numfmt_bad = 0;
  /* ties and near-ties of the tenth significant digit: k + 1/2 in units
   * of the tenth digit, and the neighbouring doubles */
  for (int e = -20; e <= 38; e++)
    for (int i = 0; i < 2000; i++) {
      double k = floor(1e9 + 9e9 * numfmt_unit());
      double v = (k + 0.5) * pow(10.0, e - 9);
      numfmt_one(v);
      numfmt_one(nextafter(v, 0.0));
      numfmt_one(nextafter(v, HUGE_VAL));
    }
  CHECK(numfmt_bad == 0, "%ld near-ties differ", numfmt_bad);
  numfmt_bad = 0;
  /* powers of ten and the values that round up to them */
  for (int e = -22; e <= 40; e++) {
    double p = pow(10.0, e);
    const double near[] = {p,
                           nextafter(p, 0.0),
                           nextafter(p, HUGE_VAL),
                           p * (1.0 - 4e-11),
                           p * (1.0 - 5e-11),
                           p * (1.0 - 6e-11),
                           p * (1.0 + 5e-10)};
    for (size_t j = 0; j < sizeof near / sizeof *near; j++) {
      numfmt_one(near[j]);
      numfmt_one(-near[j]);
    }
  }
  CHECK(numfmt_bad == 0, "%ld values at powers of ten differ", numfmt_bad);
  numfmt_bad = 0;
  /* integers, small fractions and special values */
  for (long k = -100000; k <= 100000; k++) {
    numfmt_one((double)k);
    numfmt_one((double)k / 1024.0);
    numfmt_one((double)k * 1e-5);
  }
  const double special[] = {0.0,
                            -0.0,
                            DBL_MIN,
                            DBL_MAX,
                            -DBL_MAX,
                            DBL_TRUE_MIN,
                            1e-18,
                            1e37,
                            9.99999999949999e36,
                            0.0001,
                            0.00001,
                            123456789.0,
                            1234567890.0,
                            12345678901.0,
                            HUGE_VAL,
                            -HUGE_VAL,
                            NAN};
  for (size_t j = 0; j < sizeof special / sizeof *special; j++)
    numfmt_one(special[j]);
  CHECK(numfmt_bad == 0, "%ld integers / special values differ", numfmt_bad);
  return dm_test_end();
}

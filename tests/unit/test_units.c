/* Unit tests for core/dm_units.c. */
#include "dm_units.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

static int passed, failed;

#define CHECK(cond)                                                            \
  do {                                                                         \
    if (cond) {                                                                \
      passed++;                                                                \
    } else {                                                                   \
      failed++;                                                                \
      fprintf(stderr, "%s:%d: CHECK failed: %s\n", __FILE__, __LINE__, #cond); \
    }                                                                          \
  } while (0)

static int near(double a, double b) {
  return fabs(a - b) <= 1e-12 * fabs(b) || a == b;
}

/* Converts text and checks the SI value (relative 1e-12). */
static void check_value(const char *text, const char *si, double want,
                        int line) {
  dm_error err;
  double v = -12345.0;
  dm_error_clear(&err);
  int rc = dm_units_convert(text, si, &v, &err);
  if (rc == DM_OK && near(v, want)) {
    passed++;
  } else {
    failed++;
    fprintf(stderr, "%s:%d: '%s' -> [%s]: rc %d, got %.17g, want %.17g (%s)\n",
            __FILE__, line, text, si, rc, v, want, err.msg);
  }
}
#define CHECK_VALUE(text, si, want) check_value(text, si, want, __LINE__)

/* Converts text, expects DM_EINPUT and a message equal to msg. */
static void check_error(const char *text, const char *si, int code,
                        const char *msg, int line) {
  dm_error err;
  double v = 7.0;
  dm_error_clear(&err);
  int rc = dm_units_convert(text, si, &v, &err);
  if (rc == code && err.code == code && strcmp(err.msg, msg) == 0 && v == 7.0) {
    passed++;
  } else {
    failed++;
    fprintf(stderr, "%s:%d: '%s' -> [%s]: rc %d, msg \"%s\", want %d \"%s\"\n",
            __FILE__, line, text, si, rc, err.msg, code, msg);
  }
}
#define CHECK_ERROR(text, si, msg)                                             \
  check_error(text, si, DM_EINPUT, msg, __LINE__)

static void test_examples(void) {
  CHECK_VALUE("17.6 mm", "m", 0.0176);
  CHECK_VALUE("35 bar", "Pa", 3.5e6);
  CHECK_VALUE("30 l/min", "m^3/s", 5e-4);
  CHECK_VALUE("0.017 Pa*s", "Pa*s", 0.017);
  CHECK_VALUE("25 degC", "K", 298.15);
  CHECK_VALUE("5 kN", "N", 5000.0);
  CHECK_VALUE("1e-3", "Pa", 1e-3);
  CHECK_VALUE("-2.5e5 Pa", "Pa", -2.5e5);
  CHECK_VALUE("1 mm^2", "m^2", 1e-6);
  CHECK_VALUE("3 N*s/m", "N*s/m", 3.0);
  CHECK_VALUE("1.5 GPa", "Pa", 1.5e9);
  CHECK_VALUE("10 %", "1", 0.1);
  CHECK_VALUE("1 psi", "Pa", 6894.757293168361);
  CHECK_VALUE("1 h", "s", 3600.0);
  CHECK_VALUE("2 ms", "s", 0.002);
  CHECK_VALUE("1 ml", "m^3", 1e-6);
  CHECK_VALUE("100 cSt", "m^2/s", 1e-4);
}

/* Decimal units shift the exponent of the number text, so these are the
 * exact doubles a reader would get from the SI literal. */
static void test_exact(void) {
  double v;
  CHECK(dm_units_convert("17.6 mm", "m", &v, NULL) == DM_OK && v == 0.0176);
  CHECK(dm_units_convert("35 bar", "Pa", &v, NULL) == DM_OK && v == 3.5e6);
  CHECK(dm_units_convert("10 %", "1", &v, NULL) == DM_OK && v == 0.1);
  CHECK(dm_units_convert("1.2e-2 km", "m", &v, NULL) == DM_OK && v == 12.0);
  CHECK(dm_units_convert("2 kg", "kg", &v, NULL) == DM_OK && v == 2.0);
  CHECK(dm_units_convert("3 g", "kg", &v, NULL) == DM_OK && v == 0.003);
}

static void test_more_units(void) {
  CHECK_VALUE("35bar", "Pa", 3.5e6);
  CHECK_VALUE("  35 bar  ", "Pa", 3.5e6);
  CHECK_VALUE("+.5 m", "m", 0.5);
  CHECK_VALUE("5. m", "m", 5.0);
  CHECK_VALUE("2E3 Pa", "Pa", 2000.0);
  CHECK_VALUE("1 mbar", "Pa", 100.0);
  CHECK_VALUE("1 hPa", "Pa", 100.0);
  CHECK_VALUE("1 MPa", "Pa", 1e6);
  CHECK_VALUE("1 daN", "N", 10.0);
  CHECK_VALUE("1 dl", "m^3", 1e-4);
  CHECK_VALUE("1 L", "m^3", 1e-3);
  CHECK_VALUE("1 um", "m", 1e-6);
  CHECK_VALUE("1 \xc2\xb5m", "m", 1e-6);
  CHECK_VALUE("1 \xce\xbcm", "m", 1e-6);
  CHECK_VALUE("1 nm", "m", 1e-9);
  CHECK_VALUE("1 pm", "m", 1e-12);
  CHECK_VALUE("1 cm", "m", 0.01);
  CHECK_VALUE("1 min", "s", 60.0);
  CHECK_VALUE("1 in", "m", 0.0254);
  CHECK_VALUE("1 ft", "m", 0.3048);
  CHECK_VALUE("1 lbf", "N", 4.4482216152605);
  CHECK_VALUE("1 atm", "Pa", 101325.0);
  CHECK_VALUE("1 kHz", "Hz", 1000.0);
  CHECK_VALUE("2 Hz", "1/s", 2.0);
  CHECK_VALUE("1 kJ", "J", 1000.0);
  CHECK_VALUE("1 kW", "W", 1000.0);
  CHECK_VALUE("1 J", "N*m", 1.0);
  CHECK_VALUE("1 W", "J/s", 1.0);
  CHECK_VALUE("1 N", "kg*m/s^2", 1.0);
  CHECK_VALUE("1 Pa", "N/m^2", 1.0);
  CHECK_VALUE("1 Pa", "N*m^-2", 1.0);
  CHECK_VALUE("5 cP", "Pa*s", 0.005);
  CHECK_VALUE("1 St", "m^2/s", 1e-4);
  CHECK_VALUE("180 deg", "1", 3.141592653589793);
  CHECK_VALUE("2 mrad", "rad", 0.002);
  CHECK_VALUE("1 rad", "1", 1.0);
  CHECK_VALUE("1 mK", "K", 1e-3);
  CHECK_VALUE("212 degF", "K", 373.15);
  CHECK_VALUE("32 degF", "K", 273.15);
  CHECK_VALUE("-40 degF", "K", 233.15);
  /* what dyno and DAQ software write in headers, from the exact
   * definitions (in = 0.0254 m, lbf = 4.4482216152605 N, US gal = 231 in^3)
   */
  CHECK_VALUE("1 sec", "s", 1.0);
  CHECK_VALUE("250 msec", "s", 0.25);
  CHECK_VALUE("1 ms", "s", 1e-3);
  CHECK_VALUE("3 in", "m", 0.0762);
  CHECK_VALUE("1 in/s", "m/s", 0.0254);
  CHECK_VALUE("1 in/sec", "m/s", 0.0254);
  CHECK_VALUE("125 mm/s", "m/s", 0.125);
  CHECK_VALUE("1 kN", "N", 1000.0);
  CHECK_VALUE("100 lbf", "N", 444.82216152605);
  CHECK_VALUE("150 psi", "Pa", 1034213.5939752543);
  CHECK_VALUE("1 lbf/in^2", "Pa", 6894.757293168361);
  CHECK_VALUE("1 gal", "m^3", 3.785411784e-3);
  CHECK_VALUE("231 in^3", "m^3", 3.785411784e-3);
  CHECK_VALUE("1 gpm", "m^3/s", 3.785411784e-3 / 60.0);
  CHECK_VALUE("60 gpm", "m^3/s", 3.785411784e-3);
  CHECK_VALUE("1 gal/min", "m^3/s", 3.785411784e-3 / 60.0);
  CHECK_VALUE("30 l/min", "m^3/s", 5e-4);
  CHECK_VALUE("98.6 degF", "K", 310.15);
  CHECK_VALUE("0 degF", "K", 255.37222222222223);
  CHECK_VALUE("-17.5 degC", "K", 255.65);
  /* kgf from the standard g0; "lbs" is how dyno exports label force (lbf);
   * the degree sign (UTF-8) as dyno exports write temperatures */
  CHECK_VALUE("1 kgf", "N", 9.80665);
  CHECK_VALUE("100 kgf", "N", 980.665);
  CHECK_VALUE("1 kgf/cm^2", "Pa", 98066.5);
  CHECK_VALUE("100 lbs", "N", 444.82216152605);
  CHECK_VALUE("80 \xc2\xb0"
              "C",
              "K", 353.15);
  CHECK_VALUE("212 \xc2\xb0"
              "F",
              "K", 373.15);
  CHECK_VALUE("7 1", "1", 7.0);
  CHECK_VALUE("2 1/s", "Hz", 2.0);
  CHECK_VALUE("3 N * s / m", "kg/s", 3.0);
  CHECK_VALUE("2 l/min/bar", "m^3/s/Pa", 2e-3 / 60.0 / 1e5);
  CHECK_VALUE("850 kg/m^3", "kg/m^3", 850.0);
  CHECK_VALUE("1 g/cm^3", "kg/m^3", 1000.0);
  CHECK_VALUE("9.81 m/s^2", "m/s^2", 9.81);
  CHECK_VALUE("1 km/h", "m/s", 1000.0 / 3600.0);
  CHECK_VALUE("1 mm^-1", "1/m", 1000.0);
  CHECK_VALUE("100 N/mm", "N/m", 1e5);
  CHECK_VALUE("1 1/bar", "1/Pa", 1e-5);
  CHECK_VALUE("0 Pa", "Pa", 0.0);
  CHECK_VALUE("0.0e-400 m", "m", 0.0);
  /* A non-SI target is converted to as well. */
  CHECK_VALUE("1 m", "mm", 1000.0);
  CHECK_VALUE("300 K", "degC", 300.0 - 273.15);
  CHECK_VALUE("17.6", "mm", 17.6);
}

static void test_errors(void) {
  CHECK_ERROR("35 bsr", "Pa", "unknown unit 'bsr' in '35 bsr'");
  CHECK_ERROR("35 bar/xs", "Pa", "unknown unit 'xs' in '35 bar/xs'");
  CHECK_ERROR("1 mmin", "s", "unknown unit 'mmin' in '1 mmin'");
  CHECK_ERROR("1 kpsi", "Pa", "unknown unit 'kpsi' in '1 kpsi'");
  CHECK_ERROR("5 kN", "Pa", "'5 kN' is a force [N], expected a pressure [Pa]");
  CHECK_ERROR("30 l/min", "m^3",
              "'30 l/min' is a volume flow [m^3/s], expected a volume [m^3]");
  CHECK_ERROR("3 N*s/m", "N/m",
              "'3 N*s/m' is a damping coefficient [N*s/m], expected a "
              "stiffness [N/m]");
  CHECK_ERROR("10 %", "Pa",
              "'10 %' is a dimensionless number [1], expected a pressure "
              "[Pa]");
  CHECK_ERROR("1 m^5", "m^4",
              "'1 m^5' is a quantity in [m^5], expected a quantity in [m^4]");
  CHECK_ERROR("1 N*m^5", "Pa",
              "'1 N*m^5' is a quantity in [m^6*kg/s^2], expected a pressure "
              "[Pa]");
  CHECK_ERROR("1 Hz/kg", "Pa",
              "'1 Hz/kg' is a quantity in [1/kg/s], expected a pressure [Pa]");
  CHECK_ERROR("12 mm xyz", "m", "'12 mm xyz' is not a number with a unit");
  CHECK_ERROR("abc", "m", "'abc' is not a number with a unit");
  CHECK_ERROR("mm", "m", "'mm' is not a number with a unit");
  CHECK_ERROR("1 N.s/m", "N*s/m", "'1 N.s/m' is not a number with a unit");
  CHECK_ERROR("1 N*", "N", "'1 N*' is not a number with a unit");
  CHECK_ERROR("1 /s", "Hz", "'1 /s' is not a number with a unit");
  CHECK_ERROR("1 N**m", "J", "'1 N**m' is not a number with a unit");
  CHECK_ERROR("0x10", "1", "unknown unit 'x' in '0x10'");
  CHECK_ERROR("", "m", "empty value (expected a number with a unit)");
  CHECK_ERROR("   ", "m", "empty value (expected a number with a unit)");
  CHECK_ERROR("nan", "m", "'nan': NaN/inf not allowed");
  CHECK_ERROR("-inf", "m", "'-inf': NaN/inf not allowed");
  CHECK_ERROR("Infinity Pa", "Pa", "'Infinity Pa': NaN/inf not allowed");
  CHECK_ERROR("1e400", "m", "'1e400' is out of range");
  CHECK_ERROR("1e305 GPa", "Pa", "'1e305 GPa' is out of range");
  CHECK_ERROR("1e-400 m", "m", "'1e-400 m' is too small (underflows)");
  CHECK_ERROR("1e-300 nm^2", "m^2", "'1e-300 nm^2' is too small (underflows)");
  CHECK_ERROR("1 m2", "m^2",
              "'1 m2': powers are written with '^', as in 'm^2'");
  CHECK_ERROR("1 m^", "m",
              "bad power in '1 m^' (expected a nonzero integer after '^')");
  CHECK_ERROR("1 m^0", "1",
              "bad power in '1 m^0' (expected a nonzero integer after '^')");
  CHECK_ERROR("1 m^1000", "1",
              "bad power in '1 m^1000' (expected a nonzero integer after '^')");
  CHECK_ERROR("1 m^x", "1",
              "bad power in '1 m^x' (expected a nonzero integer after '^')");
  CHECK_ERROR("25 degC/s", "K/s",
              "degC cannot be combined with other units in '25 degC/s'");
  CHECK_ERROR("25 K*degC", "K^2",
              "degC cannot be combined with other units in '25 K*degC'");
  CHECK_ERROR("25 degF^2", "K^2",
              "degF cannot be combined with other units in '25 degF^2'");
  CHECK_ERROR("1 mdegC", "K", "unknown unit 'mdegC' in '1 mdegC'");

  char longnum[160];
  memset(longnum, '1', 120);
  strcpy(longnum + 120, " m");
  dm_error err;
  double v;
  CHECK(dm_units_convert(longnum, "m", &v, &err) == DM_EINPUT &&
        strstr(err.msg, "number too long") != NULL);

  /* A bad expected unit is the caller's bug. */
  check_error("1 m", "mx", DM_EINTERNAL,
              "invalid expected unit 'mx': unknown unit 'mx'", __LINE__);
  CHECK(dm_units_convert(NULL, "m", &v, &err) == DM_EINTERNAL);
  CHECK(dm_units_convert("1 m", "m", &v, NULL) == DM_OK && v == 1.0);
  CHECK(dm_units_convert("1 bsr", "m", &v, NULL) == DM_EINPUT);
}

static void test_factor(void) {
  dm_error err;
  double scale = 0, offset = 1;
  CHECK(dm_units_factor("mm", "m", &scale, &offset, &err) == DM_OK);
  CHECK(scale == 1e-3 && offset == 0.0);
  CHECK(dm_units_factor("degC", "K", &scale, &offset, &err) == DM_OK);
  CHECK(scale == 1.0 && offset == 273.15);
  CHECK(dm_units_factor("degF", "K", &scale, &offset, &err) == DM_OK);
  CHECK(near(scale, 5.0 / 9.0) && near(offset, 459.67 * 5.0 / 9.0));
  CHECK(near(scale * 212 + offset, 373.15));
  CHECK(dm_units_factor("bar", "Pa", &scale, &offset, &err) == DM_OK);
  CHECK(scale == 1e5 && offset == 0.0);
  CHECK(dm_units_factor("l/min", "m^3/s", &scale, &offset, &err) == DM_OK);
  CHECK(near(scale, 1e-3 / 60.0) && offset == 0.0);
  CHECK(dm_units_factor(" kN ", "N", &scale, &offset, &err) == DM_OK);
  CHECK(scale == 1000.0);
  CHECK(dm_units_factor("m", "mm", &scale, &offset, &err) == DM_OK);
  CHECK(scale == 1000.0 && offset == 0.0);

  scale = 42.0;
  CHECK(dm_units_factor("bar", "m", &scale, &offset, &err) == DM_EINPUT);
  CHECK(strcmp(err.msg, "'bar' is a pressure [Pa], expected a length [m]") ==
        0);
  CHECK(scale == 42.0);
  CHECK(dm_units_factor("bsr", "Pa", &scale, &offset, &err) == DM_EINPUT);
  CHECK(strcmp(err.msg, "unknown unit 'bsr'") == 0);
  CHECK(dm_units_factor("bsr/s", "Pa", &scale, &offset, &err) == DM_EINPUT);
  CHECK(strcmp(err.msg, "unknown unit 'bsr' in 'bsr/s'") == 0);
  CHECK(dm_units_factor("", "Pa", &scale, &offset, &err) == DM_EINPUT);
  CHECK(strcmp(err.msg, "empty unit expression") == 0);
  CHECK(dm_units_factor("m m", "m^2", &scale, &offset, &err) == DM_EINPUT);
  CHECK(strcmp(err.msg, "'m m' is not a unit expression") == 0);
  CHECK(dm_units_factor("degC*s", "K*s", &scale, &offset, &err) == DM_EINPUT);
  CHECK(strcmp(err.msg,
               "degC cannot be combined with other units in 'degC*s'") == 0);
  CHECK(dm_units_factor("m", "q", &scale, &offset, &err) == DM_EINTERNAL);

  /* header units: the scale is the double nearest the exact factor */
  CHECK(dm_units_factor("in", "m", &scale, &offset, &err) == DM_OK);
  CHECK(scale == 0.0254 && offset == 0.0);
  CHECK(dm_units_factor("in/s", "m/s", &scale, &offset, &err) == DM_OK);
  CHECK(scale == 0.0254 && offset == 0.0);
  CHECK(dm_units_factor("sec", "s", &scale, &offset, &err) == DM_OK);
  CHECK(scale == 1.0 && offset == 0.0);
  CHECK(dm_units_factor("ms", "s", &scale, &offset, &err) == DM_OK);
  CHECK(scale == 1e-3);
  CHECK(dm_units_factor("lbf", "N", &scale, &offset, &err) == DM_OK);
  CHECK(scale == 4.4482216152605);
  CHECK(dm_units_factor("psi", "Pa", &scale, &offset, &err) == DM_OK);
  CHECK(scale == 6894.757293168362);
  CHECK(dm_units_factor("kN", "N", &scale, &offset, &err) == DM_OK);
  CHECK(scale == 1000.0);
  CHECK(dm_units_factor("gal", "m^3", &scale, &offset, &err) == DM_OK);
  CHECK(scale == 3.785411784e-3);
  CHECK(dm_units_factor("gpm", "m^3/s", &scale, &offset, &err) == DM_OK);
  CHECK(near(scale, 3.785411784e-3 / 60.0));
  CHECK(dm_units_factor("mm/s", "m/s", &scale, &offset, &err) == DM_OK);
  CHECK(scale == 1e-3);
  CHECK(dm_units_factor("gpm", "m^3", &scale, &offset, &err) == DM_EINPUT);
  CHECK(dm_units_factor("sec", "m", &scale, &offset, &err) == DM_EINPUT);
  CHECK(strcmp(err.msg, "'sec' is a time [s], expected a length [m]") == 0);
}

/* A difference of two temperatures has no offset. */
static void test_diff(void) {
  dm_error err;
  double v = 0;
  CHECK(dm_units_convert_diff("2 degC", "K", &v, &err) == DM_OK && v == 2.0);
  CHECK(dm_units_convert_diff("0.9 degF", "K", &v, &err) == DM_OK &&
        near(v, 0.5));
  CHECK(dm_units_convert_diff("2 um", "m", &v, &err) == DM_OK && v == 2e-6);
  CHECK(dm_units_convert_diff("0.5", "N", &v, &err) == DM_OK && v == 0.5);
  CHECK(dm_units_convert("2 degC", "K", &v, &err) == DM_OK && v == 275.15);
  CHECK(dm_units_convert_diff("2 bar", "m", &v, &err) == DM_EINPUT);
  CHECK(strcmp(err.msg, "'2 bar' is a pressure [Pa], expected a length [m]") ==
        0);
}

static void test_valid(void) {
  static const char *const good[] = {
      "Pa",   "m^3/s", "m^3",      "m^2",    "m",     "N",  "kg",
      "N/m",  "N*s/m", "Pa*s",     "kg/m^3", "m/s",   "s",  "K",
      "1",    "Hz",    "m^3/s/Pa", "1/Pa",   "m/s^2", "J",  "W",
      "degC", "%",     "rad",      "bar",    "l/min", "mm", " m "};
  dm_error err;
  for (size_t i = 0; i < sizeof good / sizeof good[0]; i++) {
    dm_error_clear(&err);
    int rc = dm_units_valid(good[i], &err);
    if (rc != DM_OK)
      fprintf(stderr, "valid('%s'): %s\n", good[i], err.msg);
    CHECK(rc == DM_OK);
  }
  CHECK(dm_units_valid("m^3/(s*Pa)", &err) == DM_EINPUT);
  CHECK(strcmp(err.msg, "'m^3/(s*Pa)' is not a unit expression") == 0);
  CHECK(dm_units_valid("furlong", &err) == DM_EINPUT);
  CHECK(strcmp(err.msg, "unknown unit 'furlong'") == 0);
  CHECK(dm_units_valid("m3", &err) == DM_EINPUT);
  CHECK(strcmp(err.msg, "'m3': powers are written with '^', as in 'm^2'") == 0);
  CHECK(dm_units_valid("", &err) == DM_EINPUT);
  CHECK(dm_units_valid(NULL, &err) == DM_EINTERNAL);
  CHECK(dm_units_valid("m", NULL) == DM_OK);
}

static void test_describe(void) {
  char buf[64];
  CHECK(strcmp(dm_units_describe("Pa", buf, sizeof buf), "pressure") == 0);
  CHECK(strcmp(dm_units_describe("bar", buf, sizeof buf), "pressure") == 0);
  CHECK(strcmp(dm_units_describe("m^3/s", buf, sizeof buf), "volume flow") ==
        0);
  CHECK(strcmp(dm_units_describe("l/min", buf, sizeof buf), "volume flow") ==
        0);
  CHECK(strcmp(dm_units_describe("kN", buf, sizeof buf), "force") == 0);
  CHECK(strcmp(dm_units_describe("mm", buf, sizeof buf), "length") == 0);
  CHECK(strcmp(dm_units_describe("1", buf, sizeof buf), "dimensionless") == 0);
  CHECK(strcmp(dm_units_describe("%", buf, sizeof buf), "dimensionless") == 0);
  CHECK(strcmp(dm_units_describe("degC", buf, sizeof buf), "temperature") == 0);
  CHECK(strcmp(dm_units_describe("Pa*s", buf, sizeof buf),
               "dynamic viscosity") == 0);
  CHECK(strcmp(dm_units_describe("cSt", buf, sizeof buf),
               "kinematic viscosity") == 0);
  CHECK(strcmp(dm_units_describe("N*s/m", buf, sizeof buf),
               "damping coefficient") == 0);
  CHECK(strcmp(dm_units_describe("m^3/s/Pa", buf, sizeof buf),
               "flow conductance") == 0);
  CHECK(strcmp(dm_units_describe("bar/s", buf, sizeof buf), "pressure rate") ==
        0);
  CHECK(strcmp(dm_units_describe("m^5", buf, sizeof buf), "m^5") == 0);
  CHECK(strcmp(dm_units_describe("bsr", buf, sizeof buf), "bsr") == 0);
  char small[5];
  CHECK(strcmp(dm_units_describe("Pa", small, sizeof small), "pres") == 0);
  CHECK(strcmp(dm_units_describe("Pa", NULL, 0), "") == 0);
  CHECK(strcmp(dm_units_describe(NULL, buf, sizeof buf), "") == 0);
}

int main(void) {
  test_examples();
  test_exact();
  test_more_units();
  test_errors();
  test_factor();
  test_diff();
  test_valid();
  test_describe();
  printf("%d passed, %d failed\n", passed, failed);
  return failed != 0;
}

#include "dm_units.h"

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum { UNITS_NDIM = 4 }; /* exponents of m, kg, s, K */

/* Numbers longer than this are refused rather than handled by a second,
 * less exact conversion path. */
enum { UNITS_MAX_NUMBER = 100 };

/* Messages quote at most this much of the user's text. */
enum { UNITS_MAX_QUOTE = 400 };

/* value_SI = factor * 10^exp10 * value + offset. The power of ten is kept
 * apart so that decimal units convert by shifting the exponent of the number
 * text: "17.6 mm" then gives exactly the double nearest to 0.0176. */
typedef struct units_q {
  double factor;
  int exp10;
  double offset;
  int dim[UNITS_NDIM];
} units_q;

enum units_flags {
  UNITS_PREFIX = 1u << 0, /* accepts SI prefixes */
  UNITS_AFFINE = 1u << 1  /* has an offset: must stand alone */
};

typedef struct units_atom {
  const char *name;
  double factor;
  int exp10;
  double offset;
  signed char dim[UNITS_NDIM];
  unsigned flags;
} units_atom;

#define UNITS_LENGTH                                                           \
  { 1, 0, 0, 0 }
#define UNITS_TIME                                                             \
  { 0, 0, 1, 0 }
#define UNITS_FORCE                                                            \
  { 1, 1, -2, 0 }
#define UNITS_PRESSURE                                                         \
  { -1, 1, -2, 0 }
#define UNITS_NONE                                                             \
  { 0, 0, 0, 0 }

static const units_atom units_atoms[] = {
    {"m", 1, 0, 0, UNITS_LENGTH, UNITS_PREFIX},
    {"g", 1, -3, 0, {0, 1, 0, 0}, UNITS_PREFIX},
    {"s", 1, 0, 0, UNITS_TIME, UNITS_PREFIX},
    /* as dyno and DAQ software write it in headers: "Time (sec)", "msec" */
    {"sec", 1, 0, 0, UNITS_TIME, UNITS_PREFIX},
    {"K", 1, 0, 0, {0, 0, 0, 1}, UNITS_PREFIX},
    {"N", 1, 0, 0, UNITS_FORCE, UNITS_PREFIX},
    {"Pa", 1, 0, 0, UNITS_PRESSURE, UNITS_PREFIX},
    {"bar", 1, 5, 0, UNITS_PRESSURE, UNITS_PREFIX},
    {"atm", 101325, 0, 0, UNITS_PRESSURE, 0},
    /* lbf/in^2, from the exact definitions of lb, g0 and in */
    {"psi", 6894.757293168362, 0, 0, UNITS_PRESSURE, 0},
    {"J", 1, 0, 0, {2, 1, -2, 0}, UNITS_PREFIX},
    {"W", 1, 0, 0, {2, 1, -3, 0}, UNITS_PREFIX},
    {"Hz", 1, 0, 0, {0, 0, -1, 0}, UNITS_PREFIX},
    {"l", 1, -3, 0, {3, 0, 0, 0}, UNITS_PREFIX},
    {"L", 1, -3, 0, {3, 0, 0, 0}, UNITS_PREFIX},
    /* US liquid gallon, 231 in^3 exactly; gpm is US gal/min */
    {"gal", 3785411784.0, -12, 0, {3, 0, 0, 0}, 0},
    {"gpm", 3785411784.0 / 60.0, -12, 0, {3, 0, -1, 0}, 0},
    {"min", 60, 0, 0, UNITS_TIME, 0},
    {"h", 3600, 0, 0, UNITS_TIME, 0},
    {"in", 254, -4, 0, UNITS_LENGTH, 0},
    {"ft", 3048, -4, 0, UNITS_LENGTH, 0},
    {"lbf", 4.4482216152605, 0, 0, UNITS_FORCE, 0},
    /* "lbs" as dyno exports label a force column ("Force (lbs)"): lbf */
    {"lbs", 4.4482216152605, 0, 0, UNITS_FORCE, 0},
    /* kilogram-force, the standard g0 = 9.80665 m/s^2 exactly */
    {"kgf", 9.80665, 0, 0, UNITS_FORCE, 0},
    /* poise and stokes, for oil data sheets in cP and cSt */
    {"P", 1, -1, 0, {-1, 1, -1, 0}, UNITS_PREFIX},
    {"St", 1, -4, 0, {2, 0, -1, 0}, UNITS_PREFIX},
    {"rad", 1, 0, 0, UNITS_NONE, UNITS_PREFIX},
    {"deg", 0.017453292519943295, 0, 0, UNITS_NONE, 0}, /* pi/180 */
    {"%", 1, -2, 0, UNITS_NONE, 0},
    {"1", 1, 0, 0, UNITS_NONE, 0},
    {"degC", 1, 0, 273.15, {0, 0, 0, 1}, UNITS_AFFINE},
    {"\xc2\xb0"
     "C",
     1,
     0,
     273.15,
     {0, 0, 0, 1},
     UNITS_AFFINE}, /* °C */
    /* 255.37... = 459.67 * 5/9, correctly rounded */
    {"degF", 5.0 / 9.0, 0, 255.37222222222223, {0, 0, 0, 1}, UNITS_AFFINE},
    {"\xc2\xb0"
     "F",
     5.0 / 9.0,
     0,
     255.37222222222223,
     {0, 0, 0, 1},
     UNITS_AFFINE}, /* °F */
};

typedef struct units_prefix {
  const char *name;
  int exp10;
} units_prefix;

/* "da" comes before "d" so that it is tried first. */
static const units_prefix units_prefixes[] = {
    {"da", 1},        {"T", 12},  {"G", 9},         {"M", 6},  {"k", 3},
    {"h", 2},         {"d", -1},  {"c", -2},        {"m", -3}, {"u", -6},
    {"n", -9},        {"p", -12}, {"\xc2\xb5", -6}, /* MICRO SIGN */
    {"\xce\xbc", -6},                               /* GREEK SMALL LETTER MU */
};

typedef struct units_name {
  const char *name;   /* for dm_units_describe */
  const char *phrase; /* for messages: "'5 kN' is a force [N]" */
  const char *si;
  signed char dim[UNITS_NDIM];
} units_name;

/* Where two quantities share a dimension, the one a damper model meets wins:
 * kg/s is a damping coefficient here, not a mass flow. */
static const units_name units_names[] = {
    {"dimensionless", "a dimensionless number", "1", UNITS_NONE},
    {"length", "a length", "m", UNITS_LENGTH},
    {"area", "an area", "m^2", {2, 0, 0, 0}},
    {"volume", "a volume", "m^3", {3, 0, 0, 0}},
    {"mass", "a mass", "kg", {0, 1, 0, 0}},
    {"time", "a time", "s", UNITS_TIME},
    {"temperature", "a temperature", "K", {0, 0, 0, 1}},
    {"frequency", "a frequency", "Hz", {0, 0, -1, 0}},
    {"velocity", "a velocity", "m/s", {1, 0, -1, 0}},
    {"acceleration", "an acceleration", "m/s^2", {1, 0, -2, 0}},
    {"force", "a force", "N", UNITS_FORCE},
    {"pressure", "a pressure", "Pa", UNITS_PRESSURE},
    {"energy", "an energy", "J", {2, 1, -2, 0}},
    {"power", "a power", "W", {2, 1, -3, 0}},
    {"volume flow", "a volume flow", "m^3/s", {3, 0, -1, 0}},
    {"density", "a density", "kg/m^3", {-3, 1, 0, 0}},
    {"dynamic viscosity", "a dynamic viscosity", "Pa*s", {-1, 1, -1, 0}},
    {"kinematic viscosity", "a kinematic viscosity", "m^2/s", {2, 0, -1, 0}},
    {"stiffness", "a stiffness", "N/m", {0, 1, -2, 0}},
    {"damping coefficient", "a damping coefficient", "N*s/m", {0, 1, -1, 0}},
    {"flow conductance", "a flow conductance", "m^3/s/Pa", {4, -1, 1, 0}},
    {"compressibility", "a compressibility", "1/Pa", {1, -1, 2, 0}},
    {"pressure rate", "a pressure rate", "Pa/s", {-1, 1, -3, 0}},
};

#define UNITS_COUNT(a) (sizeof(a) / sizeof((a)[0]))

static int units_blank(char c) { return c == ' ' || c == '\t'; }

static int units_digit(char c) { return c >= '0' && c <= '9'; }

/* Bytes >= 0x80 belong to atoms so that UTF-8 "µm" lexes as one atom. */
static int units_letter(char c) {
  unsigned char u = (unsigned char)c;
  return (u >= 'a' && u <= 'z') || (u >= 'A' && u <= 'Z') || u >= 0x80;
}

static int units_quote_len(size_t n) {
  return n > UNITS_MAX_QUOTE ? UNITS_MAX_QUOTE : (int)n;
}

static void units_trim(const char **s, size_t *n) {
  while (*n > 0 && units_blank(**s)) {
    (*s)++;
    (*n)--;
  }
  while (*n > 0 && units_blank((*s)[*n - 1]))
    (*n)--;
}

static const units_atom *units_find_atom(const char *s, size_t n) {
  for (size_t i = 0; i < UNITS_COUNT(units_atoms); i++)
    if (strlen(units_atoms[i].name) == n &&
        memcmp(units_atoms[i].name, s, n) == 0)
      return &units_atoms[i];
  return NULL;
}

/* The whole atom is tried before prefix + atom, so "h" is an hour, "min" a
 * minute and "Pa" a pascal, while "hPa", "mm" and "ms" still work. */
static const units_atom *units_lookup(const char *s, size_t n, int *pexp) {
  const units_atom *a = units_find_atom(s, n);
  *pexp = 0;
  if (a)
    return a;
  for (size_t i = 0; i < UNITS_COUNT(units_prefixes); i++) {
    size_t pl = strlen(units_prefixes[i].name);
    if (pl >= n || memcmp(s, units_prefixes[i].name, pl) != 0)
      continue;
    a = units_find_atom(s + pl, n - pl);
    if (a && (a->flags & UNITS_PREFIX)) {
      *pexp = units_prefixes[i].exp10;
      return a;
    }
  }
  return NULL;
}

static const units_name *units_name_of(const int dim[UNITS_NDIM]) {
  for (size_t i = 0; i < UNITS_COUNT(units_names); i++) {
    int same = 1;
    for (int d = 0; d < UNITS_NDIM; d++)
      same &= units_names[i].dim[d] == dim[d];
    if (same)
      return &units_names[i];
  }
  return NULL;
}

static int units_same_dim(const units_q *a, const units_q *b) {
  for (int d = 0; d < UNITS_NDIM; d++)
    if (a->dim[d] != b->dim[d])
      return 0;
  return 1;
}

/* The dimension as a unit expression this parser accepts, e.g. "kg/m/s^2":
 * positive powers first, then each negative one as a quotient. */
static void units_dim_text(const int dim[UNITS_NDIM], char *buf, size_t len) {
  static const char *const base[UNITS_NDIM] = {"m", "kg", "s", "K"};
  size_t used = 0;
  buf[0] = '\0';
  for (int pass = 0; pass < 2; pass++)
    for (int d = 0; d < UNITS_NDIM && used < len; d++) {
      int p = pass ? -dim[d] : dim[d];
      if (p <= 0)
        continue;
      const char *op = pass ? (used ? "/" : "1/") : (used ? "*" : "");
      used += (size_t)snprintf(buf + used, len - used, "%s%s", op, base[d]);
      if (p != 1 && used < len)
        used += (size_t)snprintf(buf + used, len - used, "^%d", p);
    }
  if (used == 0)
    snprintf(buf, len, "1");
}

/* "a pressure [Pa]"; bracket overrides the SI name of the quantity. */
static void units_phrase(const units_q *q, const char *bracket, char *buf,
                         size_t len) {
  const units_name *nm = units_name_of(q->dim);
  if (nm) {
    snprintf(buf, len, "%s [%s]", nm->phrase, bracket ? bracket : nm->si);
  } else {
    char d[128];
    units_dim_text(q->dim, d, sizeof d);
    snprintf(buf, len, "a quantity in [%s]", bracket ? bracket : d);
  }
}

/* Parses the unit expression s[0..n). Messages quote whole[0..wl) and call
 * malformed input "'whole' <syntax>". */
static int units_parse(const char *s, size_t n, const char *whole, size_t wl,
                       const char *syntax, units_q *q, dm_error *err) {
  const int wq = units_quote_len(wl);
  units_q acc = {1.0, 0, 0.0, {0, 0, 0, 0}};
  const units_atom *affine = NULL;
  int affine_power = 0, nterms = 0, sign = 1;
  size_t i = 0;

  units_trim(&s, &n);
  if (n == 0)
    return dm_error_set(err, DM_EINPUT, "empty unit expression");
  for (;;) {
    while (i < n && units_blank(s[i]))
      i++;
    size_t a = i;
    if (i < n && (s[i] == '%' || s[i] == '1'))
      i++;
    else
      while (i < n && units_letter(s[i]))
        i++;
    if (i == a)
      return dm_error_set(err, DM_EINPUT, "'%.*s' %s", wq, whole, syntax);

    int pexp;
    const units_atom *atom = units_lookup(s + a, i - a, &pexp);
    if (!atom) {
      int al = units_quote_len(i - a);
      if (i - a == wl && memcmp(s + a, whole, wl) == 0)
        return dm_error_set(err, DM_EINPUT, "unknown unit '%.*s'", al, s + a);
      return dm_error_set(err, DM_EINPUT, "unknown unit '%.*s' in '%.*s'", al,
                          s + a, wq, whole);
    }

    int power = 1;
    if (i < n && s[i] == '^') {
      int neg = 0, digits = 0;
      power = 0;
      i++;
      if (i < n && (s[i] == '-' || s[i] == '+'))
        neg = s[i++] == '-';
      while (i < n && units_digit(s[i]) && digits < 3) {
        power = power * 10 + (s[i++] - '0');
        digits++;
      }
      if (digits == 0 || power == 0 || power > 99 ||
          (i < n && units_digit(s[i])))
        return dm_error_set(err, DM_EINPUT,
                            "bad power in '%.*s' (expected a nonzero integer "
                            "after '^')",
                            wq, whole);
      if (neg)
        power = -power;
    } else if (i < n && units_digit(s[i])) {
      return dm_error_set(err, DM_EINPUT,
                          "'%.*s': powers are written with '^', as in 'm^2'",
                          wq, whole);
    }
    power *= sign;

    for (int k = 0; k < (power < 0 ? -power : power); k++)
      acc.factor =
          power < 0 ? acc.factor / atom->factor : acc.factor * atom->factor;
    acc.exp10 += power * (atom->exp10 + pexp);
    for (int d = 0; d < UNITS_NDIM; d++)
      acc.dim[d] += power * atom->dim[d];
    /* Bounds the sums so that absurdly long expressions cannot overflow. */
    if (acc.exp10 > 10000 || acc.exp10 < -10000 || acc.factor == 0 ||
        !isfinite(acc.factor))
      return dm_error_set(err, DM_EINPUT, "unit '%.*s' is out of range", wq,
                          whole);
    for (int d = 0; d < UNITS_NDIM; d++)
      if (acc.dim[d] > 1000 || acc.dim[d] < -1000)
        return dm_error_set(err, DM_EINPUT, "unit '%.*s' is out of range", wq,
                            whole);
    if (atom->flags & UNITS_AFFINE) {
      affine = atom;
      affine_power = power;
      acc.offset = atom->offset;
    }
    nterms++;

    while (i < n && units_blank(s[i]))
      i++;
    if (i == n)
      break;
    if (s[i] == '*')
      sign = 1;
    else if (s[i] == '/')
      sign = -1;
    else
      return dm_error_set(err, DM_EINPUT, "'%.*s' %s", wq, whole, syntax);
    i++;
  }

  /* An offset scale has no meaning inside a product or a power. */
  if (affine && (nterms != 1 || affine_power != 1))
    return dm_error_set(err, DM_EINPUT,
                        "%s cannot be combined with other units in '%.*s'",
                        affine->name, wq, whole);
  *q = acc;
  return DM_OK;
}

/* Parses an expected unit; failure is a bug in the caller's tables. */
static int units_parse_target(const char *si_unit, units_q *q, dm_error *err) {
  dm_error tmp;
  size_t n = strlen(si_unit);
  if (units_parse(si_unit, n, si_unit, n, "is not a unit expression", q,
                  &tmp) != DM_OK)
    return dm_error_set(err, DM_EINTERNAL, "invalid expected unit '%.*s': %s",
                        units_quote_len(n), si_unit, tmp.msg);
  return DM_OK;
}

static int units_mismatch(const char *what, size_t wl, const units_q *uq,
                          const units_q *tq, const char *si_unit,
                          dm_error *err) {
  char have[256], want[256];
  units_phrase(uq, NULL, have, sizeof have);
  units_phrase(tq, si_unit, want, sizeof want);
  return dm_error_set(err, DM_EINPUT, "'%.*s' is %s, expected %s",
                      units_quote_len(wl), what, have, want);
}

static double units_pow10(int e) {
  char b[24];
  snprintf(b, sizeof b, "1e%d", e);
  return strtod(b, NULL);
}

/* Length of the decimal number at the start of s[0..n), 0 if there is none;
 * *mant is its length without the exponent part. No hex, no inf/nan. */
static size_t units_scan_number(const char *s, size_t n, size_t *mant) {
  size_t i = 0, digits = 0;
  if (i < n && (s[i] == '+' || s[i] == '-'))
    i++;
  while (i < n && units_digit(s[i]))
    i++, digits++;
  if (i < n && s[i] == '.') {
    i++;
    while (i < n && units_digit(s[i]))
      i++, digits++;
  }
  if (digits == 0)
    return 0;
  *mant = i;
  if (i < n && (s[i] == 'e' || s[i] == 'E')) {
    size_t j = i + 1;
    if (j < n && (s[j] == '+' || s[j] == '-'))
      j++;
    if (j < n && units_digit(s[j])) {
      while (j < n && units_digit(s[j]))
        j++;
      i = j;
    }
  }
  return i;
}

/* diff: a difference of two values (a noise level, a tolerance), in which
 * the offset of degC or degF cancels. */
static int units_convert(const char *text, const char *si_unit, int diff,
                         double *value, dm_error *err) {
  if (!text || !si_unit || !value)
    return dm_error_set(err, DM_EINTERNAL, "dm_units_convert: NULL argument");
  const char *s = text;
  size_t n = strlen(text);
  units_trim(&s, &n);
  const int wq = units_quote_len(n);
  if (n == 0)
    return dm_error_set(err, DM_EINPUT,
                        "empty value (expected a number with a unit)");

  size_t mant = 0, len = units_scan_number(s, n, &mant);
  if (len == 0) {
    char *end;
    double v = strtod(s, &end);
    if (end != s && !isfinite(v))
      return dm_error_set(err, DM_EINPUT, "'%.*s': NaN/inf not allowed", wq, s);
    return dm_error_set(err, DM_EINPUT, "'%.*s' is not a number with a unit",
                        wq, s);
  }
  if (mant > UNITS_MAX_NUMBER)
    return dm_error_set(err, DM_EINPUT, "'%.*s': number too long", wq, s);

  units_q uq = {1.0, 0, 0.0, {0, 0, 0, 0}}, tq = uq;
  if (len < n) {
    int rc = units_parse(s + len, n - len, s, n, "is not a number with a unit",
                         &uq, err);
    if (rc != DM_OK)
      return rc;
    rc = units_parse_target(si_unit, &tq, err);
    if (rc != DM_OK)
      return rc;
    if (!units_same_dim(&uq, &tq))
      return units_mismatch(s, n, &uq, &tq, si_unit, err);
  }

  /* The number's own exponent, saturated: anything this large over- or
   * underflows anyway. */
  long own = 0;
  if (len > mant) {
    size_t j = mant + 1;
    int neg = 0;
    if (s[j] == '+' || s[j] == '-')
      neg = s[j++] == '-';
    for (; j < len; j++)
      if (own < 1000000)
        own = own * 10 + (s[j] - '0');
    if (neg)
      own = -own;
  }
  char buf[UNITS_MAX_NUMBER + 32];
  snprintf(buf, sizeof buf, "%.*se%ld", (int)mant, s,
           own + uq.exp10 - tq.exp10);
  double v = strtod(buf, NULL);
  if (uq.factor != tq.factor)
    v *= uq.factor / tq.factor;
  if (!diff)
    v += (uq.offset - tq.offset) / (tq.factor * units_pow10(tq.exp10));
  if (!isfinite(v))
    return dm_error_set(err, DM_EINPUT, "'%.*s' is out of range", wq, s);
  /* A nonzero number that underflowed to 0 (or to a subnormal) would be
   * taken as a different value: refuse it. */
  int zero = 1;
  for (size_t j = 0; j < mant; j++)
    if (s[j] >= '1' && s[j] <= '9')
      zero = 0;
  if (!zero && fabs(v) < DBL_MIN)
    return dm_error_set(err, DM_EINPUT, "'%.*s' is too small (underflows)", wq,
                        s);
  *value = v;
  return DM_OK;
}

int dm_units_convert(const char *text, const char *si_unit, double *value,
                     dm_error *err) {
  return units_convert(text, si_unit, 0, value, err);
}

int dm_units_convert_diff(const char *text, const char *si_unit, double *value,
                          dm_error *err) {
  return units_convert(text, si_unit, 1, value, err);
}

int dm_units_factor(const char *unit, const char *si_unit, double *scale,
                    double *offset, dm_error *err) {
  if (!unit || !si_unit || !scale || !offset)
    return dm_error_set(err, DM_EINTERNAL, "dm_units_factor: NULL argument");
  const char *s = unit;
  size_t n = strlen(unit);
  units_trim(&s, &n);
  units_q uq, tq;
  int rc = units_parse(s, n, s, n, "is not a unit expression", &uq, err);
  if (rc != DM_OK)
    return rc;
  rc = units_parse_target(si_unit, &tq, err);
  if (rc != DM_OK)
    return rc;
  if (!units_same_dim(&uq, &tq))
    return units_mismatch(s, n, &uq, &tq, si_unit, err);
  /* One rounding where the ratio is an integer (in = 254e-4 m, gal =
   * 3785411784e-12 m^3): the scale is then the double nearest the exact
   * value, as a quantity's conversion gives. */
  double ratio = uq.factor / tq.factor;
  if (ratio == floor(ratio) && fabs(ratio) < 1e15) {
    char b[48];
    snprintf(b, sizeof b, "%.0fe%d", ratio, uq.exp10 - tq.exp10);
    *scale = strtod(b, NULL);
  } else {
    *scale = ratio * units_pow10(uq.exp10 - tq.exp10);
  }
  *offset = (uq.offset - tq.offset) / (tq.factor * units_pow10(tq.exp10));
  return DM_OK;
}

int dm_units_valid(const char *unit, dm_error *err) {
  if (!unit)
    return dm_error_set(err, DM_EINTERNAL, "dm_units_valid: NULL argument");
  const char *s = unit;
  size_t n = strlen(unit);
  units_trim(&s, &n);
  units_q q;
  return units_parse(s, n, s, n, "is not a unit expression", &q, err);
}

const char *dm_units_describe(const char *unit, char *buf, size_t len) {
  if (!buf || len == 0)
    return "";
  if (!unit) {
    buf[0] = '\0';
    return buf;
  }
  units_q q;
  const units_name *nm = NULL;
  if (units_parse(unit, strlen(unit), "", 0, "", &q, NULL) == DM_OK)
    nm = units_name_of(q.dim);
  snprintf(buf, len, "%s", nm ? nm->name : unit);
  return buf;
}

#include "dm_signal.h"

#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dm_csv.h"
#include "dm_smooth.h"
#include "dm_units.h"

enum signal_kind {
  SIG_CONST,
  SIG_SINE,
  SIG_RAMP,
  SIG_TRIANGLE,
  SIG_TABLE,
  SIG_LINEAR /* v0 + amp (t - t0): a co-simulation input */
};

struct dm_signal {
  enum signal_kind kind;
  double amp, freq, phase, offset; /* sine, triangle */
  double t0, t1, v0, v1;           /* ramp */
  size_t n;                        /* table */
  double *t, *v;
  double *m2; /* spline: second derivative at each point; NULL: linear */
  /* a {type: csv} input: its file, column and where the model names the
   * file ("model.yaml:12:11"), for dm_signal_check_covers; else NULL */
  char *src_path, *src_column, *src_where;
};

double dm_signal_eval(const dm_signal *s, double t, double *dvdt) {
  double d = 0.0, v = 0.0;
  switch (s->kind) {
  case SIG_CONST:
    v = s->offset;
    break;
  case SIG_SINE: {
    double w = 2.0 * M_PI * s->freq;
    v = s->offset + s->amp * sin(w * t + s->phase);
    d = s->amp * w * cos(w * t + s->phase);
    break;
  }
  case SIG_RAMP:
    if (t <= s->t0) {
      v = s->v0;
    } else if (t >= s->t1) {
      v = s->v1;
    } else {
      d = (s->v1 - s->v0) / (s->t1 - s->t0);
      v = s->v0 + d * (t - s->t0);
    }
    break;
  case SIG_LINEAR:
    v = s->v0 + s->amp * (t - s->t0);
    d = s->amp;
    break;
  case SIG_TRIANGLE: {
    /* Same phase as a sine: 0 at t = 0, +amp at a quarter period. */
    double u = t * s->freq + s->phase / (2.0 * M_PI) + 0.25;
    u -= floor(u);
    double slope = 4.0 * s->amp * s->freq;
    if (u < 0.5) {
      v = s->offset - s->amp + 4.0 * s->amp * u;
      d = slope;
    } else {
      v = s->offset + s->amp - 4.0 * s->amp * (u - 0.5);
      d = -slope;
    }
    break;
  }
  case SIG_TABLE: {
    /* the rate is right-continuous: at the first point it is the first
     * segment's slope, which a run starting there needs to begin
     * consistently; at the last point it is the last segment's, so that
     * a run ending where a measured drive ends sees its motion to the
     * end (held constant only after it) */
    if (t < s->t[0] || s->n == 1) {
      v = s->v[0];
    } else if (t > s->t[s->n - 1]) {
      v = s->v[s->n - 1];
    } else {
      size_t lo = 0, hi = s->n - 1; /* t[lo] <= t < t[hi], or t = t[hi] */
      while (hi - lo > 1) {
        size_t mid = lo + (hi - lo) / 2;
        if (s->t[mid] <= t)
          lo = mid;
        else
          hi = mid;
      }
      double h = s->t[hi] - s->t[lo];
      d = (s->v[hi] - s->v[lo]) / h;
      v = s->v[lo] + d * (t - s->t[lo]);
      if (s->m2) {
        /* cubic on the segment with end curvatures m2[lo], m2[hi] */
        double a = (s->t[hi] - t) / h, b = 1.0 - a;
        double ml = s->m2[lo], mh = s->m2[hi];
        v += ((a * a * a - a) * ml + (b * b * b - b) * mh) * h * h / 6.0;
        d += ((1.0 - 3.0 * a * a) * ml + (3.0 * b * b - 1.0) * mh) * h / 6.0;
      }
    }
    break;
  }
  }
  if (dvdt)
    *dvdt = d;
  return v;
}

void dm_signal_free(dm_signal *s) {
  if (!s)
    return;
  free(s->t);
  free(s->v);
  free(s->m2);
  free(s->src_path);
  free(s->src_column);
  free(s->src_where);
  free(s);
}

static int signal_alloc(enum signal_kind k, dm_signal **out, dm_error *err) {
  *out = calloc(1, sizeof **out);
  if (!*out)
    return dm_error_set(err, DM_ENOMEM, "out of memory");
  (*out)->kind = k;
  return DM_OK;
}

int dm_signal_new_const(double value, dm_signal **out, dm_error *err) {
  int rc = signal_alloc(SIG_CONST, out, err);
  if (!rc)
    (*out)->offset = value;
  return rc;
}

int dm_signal_new_table(const double *t, const double *v, size_t n,
                        dm_signal **out, dm_error *err) {
  if (n < 1)
    return dm_error_set(err, DM_EINPUT, "a table needs at least one point");
  for (size_t i = 0; i + 1 < n; i++)
    if (!(t[i + 1] > t[i]))
      return dm_error_set(err, DM_EINPUT,
                          "table times must increase (point %zu: %g after %g)",
                          i + 2, t[i + 1], t[i]);
  int rc = signal_alloc(SIG_TABLE, out, err);
  if (rc)
    return rc;
  dm_signal *s = *out;
  s->t = malloc(n * sizeof *s->t);
  s->v = malloc(n * sizeof *s->v);
  if (!s->t || !s->v) {
    dm_signal_free(s);
    *out = NULL;
    return dm_error_set(err, DM_ENOMEM, "out of memory");
  }
  memcpy(s->t, t, n * sizeof *t);
  memcpy(s->v, v, n * sizeof *v);
  s->n = n;
  return DM_OK;
}

/* Makes a table a natural cubic spline (zero curvature at both ends):
 * value, slope and curvature are continuous, so a model driven by
 * measured samples sees a smooth rate instead of one step per sample.
 * Tridiagonal system for the curvatures, solved by elimination. */
static int signal_make_spline(dm_signal *s, dm_error *err) {
  size_t n = s->n;
  s->m2 = calloc(n, sizeof *s->m2);
  double *c = calloc(n, sizeof *c);
  if (!s->m2 || !c) {
    free(c);
    return dm_error_set(err, DM_ENOMEM, "out of memory");
  }
  for (size_t i = 1; i + 1 < n; i++) {
    double h0 = s->t[i] - s->t[i - 1], h1 = s->t[i + 1] - s->t[i];
    double r =
        6.0 * ((s->v[i + 1] - s->v[i]) / h1 - (s->v[i] - s->v[i - 1]) / h0);
    double diag = 2.0 * (h0 + h1) - h0 * c[i - 1];
    c[i] = h1 / diag;
    s->m2[i] = (r - h0 * s->m2[i - 1]) / diag;
  }
  for (size_t i = n - 1; i-- > 1;)
    s->m2[i] -= c[i] * s->m2[i + 1];
  free(c);
  return DM_OK;
}

/* The table's values become those of the smoothing spline whose residual
 * is sigma. */
static int signal_smooth(dm_signal *s, double sigma, dm_error *err) {
  if (s->n < 3)
    return DM_OK;
  double *g = malloc(s->n * sizeof *g);
  s->m2 = calloc(s->n, sizeof *s->m2);
  if (!g || !s->m2) {
    free(g);
    return dm_error_set(err, DM_ENOMEM, "out of memory");
  }
  int rc = dm_smooth_spline(s->t, s->v, s->n, sigma, g, s->m2, NULL, err);
  if (rc) {
    free(g);
    return rc;
  }
  free(s->v);
  s->v = g;
  return DM_OK;
}

/* interp: smooth: the table's values become the smoothing spline's,
 * whose residual is the noise (given, or estimated from the values). */
static int signal_make_smooth(const dm_ynode *map, const char *unit,
                              dm_signal *s, dm_error *err) {
  const dm_ynode *nn = dm_yaml_get(map, "noise");
  double sigma;
  if (nn) {
    if (nn->kind != DM_Y_SCALAR)
      return dm_yaml_error(err, nn, "'noise' must be a number with a unit");
    if (dm_units_convert_diff(nn->str, unit, &sigma, err) != DM_OK)
      return dm_error_prefix(err, "%s:%d:%d: input key 'noise': ", nn->file,
                             nn->line, nn->col);
    if (!(sigma >= 0))
      return dm_yaml_error(err, nn, "'noise' must not be negative");
  } else {
    sigma = dm_smooth_noise(s->v, s->n);
    if (isnan(sigma))
      return dm_error_set(err, DM_ENOMEM, "out of memory");
  }
  int rc = signal_smooth(s, sigma, err);
  if (rc)
    return dm_error_prefix(err, "%s:%d:%d: interp: smooth: ", map->file,
                           map->line, map->col);
  return DM_OK;
}

/* The optional `interp: linear | spline | smooth` of a table or csv input
 * (and `noise`, which only smooth reads). */
static int signal_interp(const dm_ynode *map, const char *unit, dm_signal *s,
                         dm_error *err) {
  const dm_ynode *n = dm_yaml_get(map, "interp");
  int smooth = n && n->kind == DM_Y_SCALAR && strcmp(n->str, "smooth") == 0;
  const dm_ynode *nn = dm_yaml_get(map, "noise");
  if (nn && !smooth)
    return dm_yaml_error(err, nn, "'noise' needs 'interp: smooth'");
  if (!n)
    return DM_OK;
  if (n->kind == DM_Y_SCALAR && strcmp(n->str, "linear") == 0)
    return DM_OK;
  if (n->kind == DM_Y_SCALAR && strcmp(n->str, "spline") == 0)
    return s->n >= 3 ? signal_make_spline(s, err) : DM_OK;
  if (smooth)
    return signal_make_smooth(map, unit, s, err);
  return dm_yaml_error(err, n, "'interp' must be linear, spline or smooth");
}

/* Reads an optional quantity key of a signal mapping. */
static int signal_opt(const dm_ynode *map, const char *key, const char *unit,
                      double def, double *out, dm_error *err) {
  const dm_ynode *n = dm_yaml_get(map, key);
  *out = def;
  if (!n)
    return DM_OK;
  char what[96];
  snprintf(what, sizeof what, "input key '%s'", key);
  return dm_yaml_quantity(n, unit, what, out, err);
}

static int signal_req(const dm_ynode *map, const char *key, const char *unit,
                      double *out, dm_error *err) {
  if (!dm_yaml_get(map, key))
    return dm_yaml_error(err, map, "input of type '%s' needs key '%s'",
                         dm_yaml_get(map, "type")->str, key);
  return signal_opt(map, key, unit, 0.0, out, err);
}

static int signal_parse_table(const dm_ynode *map, const char *unit,
                              dm_signal **out, dm_error *err) {
  static const char *const keys[] = {"type", "points", "interp", "noise", NULL};
  int rc = dm_yaml_check_keys(map, keys, "a table input", err);
  if (rc)
    return rc;
  const dm_ynode *pts = dm_yaml_get(map, "points");
  if (!pts)
    return dm_yaml_error(err, map, "input of type 'table' needs key 'points'");
  if ((rc = dm_yaml_expect(pts, DM_Y_SEQ, "key 'points'", err)))
    return rc;
  if (pts->n < 1)
    return dm_yaml_error(err, pts, "key 'points' needs at least one point");
  double *t = malloc(pts->n * sizeof *t), *v = malloc(pts->n * sizeof *v);
  if (!t || !v) {
    free(t);
    free(v);
    return dm_error_set(err, DM_ENOMEM, "out of memory");
  }
  for (size_t i = 0; i < pts->n && !rc; i++) {
    const dm_ynode *p = pts->items[i];
    if (p->kind != DM_Y_SEQ || p->n != 2) {
      rc = dm_yaml_error(err, p, "a table point must be a pair [time, value]");
      break;
    }
    rc = dm_yaml_quantity(p->items[0], "s", "table time", &t[i], err);
    if (!rc)
      rc = dm_yaml_quantity(p->items[1], unit, "table value", &v[i], err);
    if (!rc && i > 0 && !(t[i] > t[i - 1]))
      rc = dm_yaml_error(err, p->items[0],
                         "table times must increase (%g after %g)", t[i],
                         t[i - 1]);
  }
  if (!rc)
    rc = dm_signal_new_table(t, v, pts->n, out, err);
  if (!rc && (rc = signal_interp(map, unit, *out, err))) {
    dm_signal_free(*out);
    *out = NULL;
  }
  free(t);
  free(v);
  return rc;
}

static char *signal_strdup(const char *t) {
  size_t n = strlen(t) + 1;
  char *c = malloc(n);
  return c ? memcpy(c, t, n) : NULL;
}

static int signal_set_source(dm_signal *s, const char *path, const char *column,
                             const char *where, dm_error *err) {
  s->src_path = signal_strdup(path);
  s->src_column = signal_strdup(column);
  s->src_where = signal_strdup(where);
  if (!s->src_path || !s->src_column || !s->src_where)
    return dm_error_set(err, DM_ENOMEM, "out of memory");
  return DM_OK;
}

static int signal_parse_csv(const dm_ynode *map, const char *unit,
                            const char *base_dir, dm_signal **out,
                            dm_error *err) {
  static const char *const keys[] = {"type",   "file",  "time", "column",
                                     "interp", "noise", NULL};
  int rc = dm_yaml_check_keys(map, keys, "a csv input", err);
  if (rc)
    return rc;
  const dm_ynode *file = dm_yaml_get(map, "file");
  const dm_ynode *col = dm_yaml_get(map, "column");
  const dm_ynode *tcol = dm_yaml_get(map, "time");
  if (!file || !col)
    return dm_yaml_error(err, map,
                         "input of type 'csv' needs keys 'file' "
                         "and 'column'");
  if ((rc = dm_yaml_expect(file, DM_Y_SCALAR, "key 'file'", err)) ||
      (rc = dm_yaml_expect(col, DM_Y_SCALAR, "key 'column'", err)) ||
      (tcol && (rc = dm_yaml_expect(tcol, DM_Y_SCALAR, "key 'time'", err))))
    return rc;
  char path[4096];
  if (file->str[0] == '/' || !base_dir || !*base_dir ||
      strcmp(base_dir, ".") == 0)
    snprintf(path, sizeof path, "%s", file->str);
  else
    snprintf(path, sizeof path, "%s/%s", base_dir, file->str);
  dm_csv csv;
  rc = dm_csv_read(path, &csv, err);
  if (rc)
    return dm_error_prefix(err, "%s:%d:%d: ", file->file, file->line,
                           file->col);
  size_t ti, vi;
  const char *tname = tcol ? tcol->str : "time";
  double *t = NULL, *v = NULL;
  if ((rc = dm_csv_find(&csv, tname, &ti, err)) != DM_OK) {
    dm_error_prefix(err, "%s:%d:%d: ", (tcol ? tcol : map)->file,
                    (tcol ? tcol : map)->line, (tcol ? tcol : map)->col);
    goto done;
  }
  if ((rc = dm_csv_find(&csv, col->str, &vi, err)) != DM_OK) {
    dm_error_prefix(err, "%s:%d:%d: ", col->file, col->line, col->col);
    goto done;
  }
  t = malloc(csv.n_rows * sizeof *t);
  v = malloc(csv.n_rows * sizeof *v);
  if (!t || !v) {
    rc = dm_error_set(err, DM_ENOMEM, "out of memory");
    goto done;
  }
  if ((rc = dm_csv_check_increasing(&csv, ti, err)) ||
      (rc = dm_csv_column_si(&csv, ti, "s", t, err)) ||
      (rc = dm_csv_column_si(&csv, vi, unit, v, err))) {
    dm_error_prefix(err, "%s:%d:%d: ", col->file, col->line, col->col);
    goto done;
  }
  char where[4200];
  snprintf(where, sizeof where, "%s:%d:%d", file->file, file->line, file->col);
  rc = dm_signal_new_table(t, v, csv.n_rows, out, err);
  if (!rc && ((rc = signal_interp(map, unit, *out, err)) ||
              (rc = signal_set_source(*out, path, col->str, where, err)))) {
    dm_signal_free(*out);
    *out = NULL;
  }
done:
  free(t);
  free(v);
  dm_csv_free(&csv);
  return rc;
}

int dm_signal_parse(const dm_ynode *n, const char *si_unit,
                    const char *base_dir, dm_signal **out, dm_error *err) {
  *out = NULL;
  if (n->kind == DM_Y_SCALAR) {
    double v;
    int rc = dm_yaml_quantity(n, si_unit, "input value", &v, err);
    return rc ? rc : dm_signal_new_const(v, out, err);
  }
  if (n->kind != DM_Y_MAP)
    return dm_yaml_error(err, n,
                         "an input must be a value or a mapping with "
                         "'type', not a list");
  const dm_ynode *type = dm_yaml_get(n, "type");
  if (!type || type->kind != DM_Y_SCALAR)
    return dm_yaml_error(err, n,
                         "an input mapping needs 'type: constant | "
                         "sine | ramp | triangle | table | csv'");
  const char *k = type->str;
  int rc;
  if (strcmp(k, "table") == 0)
    return signal_parse_table(n, si_unit, out, err);
  if (strcmp(k, "csv") == 0)
    return signal_parse_csv(n, si_unit, base_dir, out, err);
  if (strcmp(k, "constant") == 0) {
    static const char *const keys[] = {"type", "value", NULL};
    double v;
    if ((rc = dm_yaml_check_keys(n, keys, "a constant input", err)) ||
        (rc = signal_req(n, "value", si_unit, &v, err)))
      return rc;
    return dm_signal_new_const(v, out, err);
  }
  if (strcmp(k, "sine") == 0 || strcmp(k, "triangle") == 0) {
    static const char *const keys[] = {
        "type", "amplitude", "frequency", "period", "phase", "offset", NULL};
    double amp, f, T, ph, off;
    if ((rc = dm_yaml_check_keys(n, keys, "a periodic input", err)) ||
        (rc = signal_req(n, "amplitude", si_unit, &amp, err)) ||
        (rc = signal_opt(n, "frequency", "Hz", 0.0, &f, err)) ||
        (rc = signal_opt(n, "period", "s", 0.0, &T, err)) ||
        (rc = signal_opt(n, "phase", "1", 0.0, &ph, err)) ||
        (rc = signal_opt(n, "offset", si_unit, 0.0, &off, err)))
      return rc;
    int has_f = dm_yaml_get(n, "frequency") != NULL;
    int has_T = dm_yaml_get(n, "period") != NULL;
    if (has_f == has_T)
      return dm_yaml_error(err, n,
                           "a %s input needs exactly one of "
                           "'frequency' and 'period'",
                           k);
    if (has_T)
      f = T > 0 ? 1.0 / T : -1.0;
    if (!(f > 0))
      return dm_yaml_error(err, n, "the %s frequency must be positive", k);
    if ((rc = signal_alloc(k[0] == 's' ? SIG_SINE : SIG_TRIANGLE, out, err)))
      return rc;
    (*out)->amp = amp;
    (*out)->freq = f;
    (*out)->phase = ph;
    (*out)->offset = off;
    return DM_OK;
  }
  if (strcmp(k, "ramp") == 0) {
    static const char *const keys[] = {"type",  "from",     "to",
                                       "start", "duration", NULL};
    double v0, v1, t0, dur;
    if ((rc = dm_yaml_check_keys(n, keys, "a ramp input", err)) ||
        (rc = signal_opt(n, "from", si_unit, 0.0, &v0, err)) ||
        (rc = signal_req(n, "to", si_unit, &v1, err)) ||
        (rc = signal_opt(n, "start", "s", 0.0, &t0, err)) ||
        (rc = signal_req(n, "duration", "s", &dur, err)))
      return rc;
    if (!(dur > 0))
      return dm_yaml_error(err, dm_yaml_get(n, "duration"),
                           "the ramp duration must be positive");
    if ((rc = signal_alloc(SIG_RAMP, out, err)))
      return rc;
    (*out)->v0 = v0;
    (*out)->v1 = v1;
    (*out)->t0 = t0;
    (*out)->t1 = t0 + dur;
    return DM_OK;
  }
  return dm_yaml_error(err, type,
                       "unknown input type '%s'; known: constant, sine, "
                       "ramp, triangle, table, csv",
                       k);
}

int dm_signal_new_series(const double *t, const double *v, size_t n,
                         dm_signal_interp interp, double noise, dm_signal **out,
                         dm_error *err) {
  for (size_t i = 0; i < n; i++)
    if (!isfinite(t[i]) || !isfinite(v[i]))
      return dm_error_set(err, DM_EINPUT,
                          "sample %zu is not finite (t = %g, value = %g)",
                          i + 1, t[i], v[i]);
  int rc = dm_signal_new_table(t, v, n, out, err);
  if (rc)
    return rc;
  if (interp == DM_SIGNAL_SPLINE && n >= 3)
    rc = signal_make_spline(*out, err);
  else if (interp == DM_SIGNAL_SMOOTH) {
    double sigma = noise > 0 ? noise : dm_smooth_noise(v, n);
    rc = isnan(sigma) ? dm_error_set(err, DM_ENOMEM, "out of memory")
                      : signal_smooth(*out, sigma, err);
  }
  if (rc) {
    dm_signal_free(*out);
    *out = NULL;
  }
  return rc;
}

int dm_signal_new_linear(double t_ref, double value, double rate,
                         dm_signal **out, dm_error *err) {
  int rc = signal_alloc(SIG_LINEAR, out, err);
  if (!rc)
    dm_signal_set_linear(*out, t_ref, value, rate);
  return rc;
}

int dm_signal_set_linear(dm_signal *s, double t_ref, double value,
                         double rate) {
  if (s->kind != SIG_LINEAR)
    return -1;
  s->t0 = t_ref;
  s->v0 = value;
  s->amp = rate;
  return 0;
}

int dm_signal_clone(const dm_signal *s, dm_signal **out, dm_error *err) {
  int rc;
  *out = malloc(sizeof **out);
  if (!*out)
    return dm_error_set(err, DM_ENOMEM, "out of memory");
  dm_signal *c = *out;
  *c = *s;
  c->t = c->v = c->m2 = NULL;
  c->src_path = c->src_column = c->src_where = NULL;
  if (s->src_path && (rc = signal_set_source(c, s->src_path, s->src_column,
                                             s->src_where, err))) {
    dm_signal_free(c);
    *out = NULL;
    return rc;
  }
  if (s->n) {
    c->t = malloc(s->n * sizeof *c->t);
    c->v = malloc(s->n * sizeof *c->v);
    c->m2 = s->m2 ? malloc(s->n * sizeof *c->m2) : NULL;
    if (!c->t || !c->v || (s->m2 && !c->m2)) {
      dm_signal_free(c);
      *out = NULL;
      return dm_error_set(err, DM_ENOMEM, "out of memory");
    }
    memcpy(c->t, s->t, s->n * sizeof *c->t);
    memcpy(c->v, s->v, s->n * sizeof *c->v);
    if (s->m2)
      memcpy(c->m2, s->m2, s->n * sizeof *c->m2);
  }
  return DM_OK;
}

int dm_signal_new_sine(double amplitude, double frequency, double phase,
                       double offset, dm_signal **out, dm_error *err) {
  int rc = signal_alloc(SIG_SINE, out, err);
  if (!rc) {
    (*out)->amp = amplitude;
    (*out)->freq = frequency;
    (*out)->phase = phase;
    (*out)->offset = offset;
  }
  return rc;
}

int dm_signal_check_span(const char *path, const char *column, double first,
                         double last, double t0, double t1, dm_error *err) {
  /* 1 ns of slack: a file written with %.10g may end a rounding short */
  double slack = 1e-9 * fmax(1.0, fabs(t1));
  if (first > t0 + slack || last < t1 - slack)
    return dm_error_set(err, DM_EINPUT,
                        "%s: column '%s' covers t = %.9g .. %.9g s, but the "
                        "run is t = %.9g .. %.9g s (solver.t_start .. t_end); "
                        "shorten the run (--set solver.t_end=%.9g s) or give "
                        "a file that covers it",
                        path, column, first, last, t0, t1, last);
  return DM_OK;
}

int dm_signal_check_covers(const dm_signal *s, const char *name, double t0,
                           double t1, dm_error *err) {
  if (!s || !s->src_path || s->kind != SIG_TABLE || !s->n)
    return DM_OK;
  int rc = dm_signal_check_span(s->src_path, s->src_column, s->t[0],
                                s->t[s->n - 1], t0, t1, err);
  if (rc)
    dm_error_prefix(err, "%s: input %s: ", s->src_where, name);
  return rc;
}

/* Fuzz target: a plugin's type tables. Each input builds one component
 * type the way a plugin's author might get it wrong: counts with or
 * without their tables (NULL, or an array of exactly that many entries,
 * so that a read past it is an ASan report), names NULL, empty, long or
 * of any bytes, domains, kinds and flags of any value, units from a list
 * or the input, any doubles for ranges, defaults and nominals, missing
 * functions, negative root counts, huge instance sizes. It is registered
 * beside the built-ins (dm_registry_add, as dm_plugin_load does).
 * Aborts when a refusal has no message or changes the registry, when an
 * accepted type breaks a rule the registry promises (tables present,
 * names identifiers and unique, units valid, ranges ordered), or when a
 * second registration of the same type is not refused. */
#include <ctype.h>
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "dm_builtin.h"
#include "dm_registry.h"
#include "dm_units.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

typedef struct rd {
  const uint8_t *p;
  size_t n;
} rd;

static unsigned rd_byte(rd *r) {
  if (!r->n)
    return 0;
  r->n--;
  return *r->p++;
}

static double rd_double(rd *r) {
  static const double pick[] = {0.0,       1.0, -1.0,  1e-3, 1e5,    HUGE_VAL,
                                -HUGE_VAL, NAN, 1e308, -0.0, 5e-324, 2.5};
  unsigned b = rd_byte(r);
  if (b < 0xf0)
    return pick[b % (sizeof pick / sizeof *pick)];
  double v = 0;
  unsigned char raw[sizeof v];
  for (size_t i = 0; i < sizeof raw; i++)
    raw[i] = (unsigned char)rd_byte(r);
  memcpy(&v, raw, sizeof v);
  return v;
}

/* Strings live in one arena per input, freed at the end. */
typedef struct arena {
  char *s[512];
  size_t n;
} arena;

static const char *rd_string(rd *r, arena *a) {
  static const char *const pick[] = {
      "a",   "b", "x",  "Q",   "p",   "G",    "m^3/s/Pa", "m^3/s",
      "Pa",  "1", "N",  "m",   "bar", "",     "a b",      "bsr",
      "m/s", "K", "_x", "2ab", "a.b", "type", "m^",       "kg*m/s^2"};
  unsigned b = rd_byte(r);
  if (b == 0)
    return NULL;
  if (b < 0xe0 || a->n == sizeof a->s / sizeof *a->s)
    return pick[b % (sizeof pick / sizeof *pick)];
  size_t len = rd_byte(r);
  if (len == 255)
    len = 200 + rd_byte(r); /* past the 128-character bound */
  char *s = malloc(len + 1);
  if (!s)
    return NULL;
  for (size_t i = 0; i < len; i++) {
    unsigned c = rd_byte(r);
    s[i] = (char)(c ? c : 'a');
  }
  s[len] = '\0';
  a->s[a->n++] = s;
  return s;
}

/* A count: mostly small, sometimes at the bound (4096, a table of that
 * many entries) or past it (4097, SIZE_MAX, 2^13 .. 2^17). */
static size_t rd_count(rd *r) {
  unsigned b = rd_byte(r);
  if (b < 0xf8)
    return b % 6;
  if (b == 0xf8)
    return 4096;
  if (b == 0xf9)
    return 4097;
  if (b == 0xfa)
    return SIZE_MAX;
  return (size_t)1 << (b - 0xfb + 13);
}

/* A table of n entries of size sz, or NULL (as the input says). A count
 * past the registry's bound gets NULL or a table of one entry: the
 * registry must refuse the count before it reads past that entry. */
static void *rd_table(rd *r, size_t n, size_t sz, size_t *alloc) {
  *alloc = 0;
  if (n == 0 || rd_byte(r) % 8 == 0)
    return NULL;
  /* A table shorter than its count cannot be told from a right one (C
   * arrays carry no length): only counts past the bound get one entry. */
  size_t k = n > 4096 ? 1 : n;
  *alloc = k;
  return calloc(k, sz);
}

static int fz_residual(dm_instance *in, const dm_eval *ev, double *F) {
  (void)in;
  (void)ev;
  (void)F;
  return 0;
}
static int fz_output(dm_instance *in, const dm_eval *ev, double *out) {
  (void)in;
  (void)ev;
  (void)out;
  return 0;
}
static int fz_roots(dm_instance *in, const dm_eval *ev, double *g) {
  (void)in;
  (void)ev;
  (void)g;
  return 0;
}

static int fz_ident(const char *s) {
  if (!s || !*s || strlen(s) > 128 ||
      !(isalpha((unsigned char)*s) || *s == '_'))
    return 0;
  for (; *s; s++)
    if (!(isalnum((unsigned char)*s) || *s == '_'))
      return 0;
  return 1;
}

static void fz_unit_ok(const char *u) {
  dm_error e = {0};
  if (!u || dm_units_valid(u, &e) != DM_OK)
    abort();
}

/* What an accepted type must be. */
static void fz_check_accepted(const dm_component_type *t) {
  if (!fz_ident(t->name) || DM_ABI_MAJOR_OF(t->abi_version) != DM_ABI_MAJOR ||
      DM_ABI_MINOR_OF(t->abi_version) > DM_ABI_MINOR || !t->residual)
    abort();
  if ((t->n_ports && !t->ports) || (t->n_params && !t->params) ||
      (t->n_vars && !t->vars) || (t->n_outputs && !t->outputs))
    abort();
  if (t->n_roots < 0 || (t->n_roots && !t->roots) ||
      (t->n_outputs && !t->output))
    abort();
  for (size_t i = 0; i < t->n_ports; i++) {
    if (!fz_ident(t->ports[i].name) || (unsigned)t->ports[i].domain > 2)
      abort();
    for (size_t k = 0; k < i; k++)
      if (strcmp(t->ports[k].name, t->ports[i].name) == 0)
        abort();
  }
  for (size_t i = 0; i < t->n_params; i++) {
    const dm_param_def *p = &t->params[i];
    if (!fz_ident(p->name) || (unsigned)p->kind > 2)
      abort();
    for (size_t k = 0; k < i; k++)
      if (strcmp(t->params[k].name, p->name) == 0)
        abort();
    if (p->kind == DM_PARAM_TEXT)
      continue;
    fz_unit_ok(p->unit);
    if (!(p->min <= p->max))
      abort();
  }
  for (size_t i = 0; i < t->n_vars; i++) {
    if (!fz_ident(t->vars[i].name) || !(t->vars[i].nominal > 0) ||
        !isfinite(t->vars[i].nominal))
      abort();
    fz_unit_ok(t->vars[i].unit);
  }
  for (size_t i = 0; i < t->n_outputs; i++) {
    if (!fz_ident(t->outputs[i].name))
      abort();
    fz_unit_ok(t->outputs[i].unit);
    for (size_t k = 0; k < t->n_ports; k++)
      if (strcmp(t->ports[k].name, t->outputs[i].name) == 0)
        abort();
  }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  static dm_registry *reg;
  dm_error err = {0};
  if (!reg && (dm_registry_new(&reg, &err) || dm_builtin_register(reg, &err)))
    abort();
  rd r = {data, size};
  arena a = {.n = 0};
  dm_component_type t;
  memset(&t, 0, sizeof t);
  size_t alloc;
  unsigned flags = rd_byte(&r);
  /* another major, a newer or an older minor (ABI rule, dm_component.h) */
  unsigned ab = flags & 1 ? rd_byte(&r) : 0;
  t.abi_version = flags & 1 ? DM_ABI_MAKE(DM_ABI_MAJOR + (int)(ab & 3) - 1,
                                          (int)(ab >> 2) % (DM_ABI_MINOR + 2))
                            : DM_ABI_VERSION;
  t.name = rd_string(&r, &a);
  t.doc = rd_string(&r, &a);
  t.residual = flags & 2 ? NULL : fz_residual;
  t.output = flags & 4 ? NULL : fz_output;
  t.roots = flags & 8 ? NULL : fz_roots;
  t.n_roots = (int)(signed char)rd_byte(&r);
  t.instance_size = flags & 16 ? (size_t)rd_byte(&r) << (rd_byte(&r) % 40) : 0;

  t.n_ports = rd_count(&r);
  dm_port_def *ports = rd_table(&r, t.n_ports, sizeof *ports, &alloc);
  for (size_t i = 0; i < alloc; i++) {
    ports[i].name = rd_string(&r, &a);
    ports[i].domain = (dm_domain)(int)(signed char)rd_byte(&r);
    ports[i].flags = rd_byte(&r) % 4 ? rd_byte(&r) % 8 : rd_byte(&r);
    ports[i].doc = rd_string(&r, &a);
  }
  t.ports = ports;

  t.n_params = rd_count(&r);
  dm_param_def *params = rd_table(&r, t.n_params, sizeof *params, &alloc);
  for (size_t i = 0; i < alloc; i++) {
    params[i].name = rd_string(&r, &a);
    params[i].unit = rd_string(&r, &a);
    params[i].def = rd_double(&r);
    params[i].min = rd_double(&r);
    params[i].max = rd_double(&r);
    params[i].doc = rd_string(&r, &a);
    params[i].kind = (dm_param_kind)(int)(signed char)(rd_byte(&r) % 5 - 1);
    params[i].flags = rd_byte(&r) % 16;
  }
  t.params = params;

  t.n_vars = rd_count(&r);
  dm_var_def *vars = rd_table(&r, t.n_vars, sizeof *vars, &alloc);
  for (size_t i = 0; i < alloc; i++) {
    vars[i].name = rd_string(&r, &a);
    vars[i].unit = rd_string(&r, &a);
    vars[i].differential = (int)(signed char)rd_byte(&r) % 3;
    vars[i].nominal = rd_double(&r);
    vars[i].doc = rd_string(&r, &a);
  }
  t.vars = vars;

  t.n_outputs = rd_count(&r);
  dm_output_def *outs = rd_table(&r, t.n_outputs, sizeof *outs, &alloc);
  for (size_t i = 0; i < alloc; i++) {
    outs[i].name = rd_string(&r, &a);
    outs[i].unit = rd_string(&r, &a);
    outs[i].doc = rd_string(&r, &a);
  }
  t.outputs = outs;

  size_t before = dm_registry_count(reg);
  int rc = dm_registry_add(reg, &t, &err);
  if (rc) {
    if (rc != DM_EINPUT || !err.msg[0] || dm_registry_count(reg) != before)
      abort();
  } else {
    fz_check_accepted(&t);
    /* an older minor's table is read through a copy: the same fields, the
     * ones it lacks absent */
    const dm_component_type *got = dm_registry_find(reg, t.name);
    if (DM_ABI_MINOR_OF(t.abi_version) == DM_ABI_MINOR
            ? got != &t
            : !got || got == &t || got->rate ||
                  memcmp(got, &t, offsetof(dm_component_type, rate)) != 0)
      abort();
    dm_error e2 = {0};
    if (dm_registry_add(reg, &t, &e2) == DM_OK || !e2.msg[0])
      abort();
    (void)dm_registry_suggest(reg, t.name);
    dm_registry_remove(reg, &t);
    if (dm_registry_count(reg) != before)
      abort();
  }
  free(ports);
  free(params);
  free(vars);
  free(outs);
  for (size_t i = 0; i < a.n; i++)
    free(a.s[i]);
  return 0;
}

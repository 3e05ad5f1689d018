#include "dm_effects.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dm_file.h"
#include "dm_fit.h"
#include "dm_simexp.h"

/* Restrictions and their variants with a heat port (viscosity at the
 * port's temperature, dissipated power into it), and the gas spring at the
 * oil's temperature (a charge 13 % higher after 40 K; the last entry: it
 * alone does not make the candidate apply). */
static const char *const effects_thermal_swap[][2] = {
    {"bleed", "bleed_thermal"},
    {"annular_leakage", "annular_leakage_thermal"},
    {"orifice", "orifice_thermal"},
    {"laminar_restriction", "laminar_restriction_thermal"},
    {"check_valve", "check_valve_thermal"},
    {"shim_stack", "shim_stack_thermal"},
    {"gas_spring", "gas_spring_heated"}};
#define EFFECTS_THERMAL_GAS                                                    \
  (sizeof effects_thermal_swap / sizeof effects_thermal_swap[0] - 1)

typedef struct effects_out {
  char comps[8192], conns[8192], fit[8192], exp[1024];
  size_t nc, nn, nf, nx;
  /* what an effect works on */
  const dm_registry *reg;
  const dm_model *m;
  const dm_study *s;
  const char *const *sets;
  size_t n_sets;
  char *why, *ep; /* why it does not apply; its own parameters */
  size_t wl, el;
  /* the value of the first own parameter at which the candidate is the
   * baseline (INFINITY: as it grows without bound; NAN: none) */
  double null;
  dm_error *err;
} effects_out;

static void effects_add(char *buf, size_t cap, size_t *len, const char *fmt,
                        ...) __attribute__((format(printf, 4, 5)));
static void effects_add(char *buf, size_t cap, size_t *len, const char *fmt,
                        ...) {
  va_list ap;
  va_start(ap, fmt);
  if (*len < cap) {
    int n = vsnprintf(buf + *len, cap - *len, fmt, ap);
    if (n > 0)
      *len += (size_t)n;
  }
  va_end(ap);
}

static int effects_is(const dm_model *m, size_t ci, const char *type) {
  return strcmp(m->comps[ci].type->name, type) == 0;
}

/* The node's port list as written in `connections`, plus extra. */
static void effects_node(effects_out *o, const dm_model *m, long ni,
                         const char *extra) {
  const dm_model_node *nd = &m->nodes[ni];
  effects_add(o->conns, sizeof o->conns, &o->nn, "  %s: [", nd->name);
  for (size_t i = 0; i < nd->n_ports; i++) {
    const dm_model_comp *c = &m->comps[nd->ports[i].comp];
    effects_add(o->conns, sizeof o->conns, &o->nn, "%s%s.%s", i ? ", " : "",
                c->name, c->type->ports[nd->ports[i].port].name);
  }
  effects_add(o->conns, sizeof o->conns, &o->nn, ", %s]\n", extra);
}

/* Is "comp.param" fitted in the baseline? */
static int effects_fitted(const dm_study *s, const char *target) {
  for (size_t k = 0; k < s->e.n_free; k++)
    for (size_t t = 0; t < s->e.free[k].n_targets; t++)
      if (strcmp(s->e.free[k].targets[t], target) == 0)
        return 1;
  return 0;
}

/* One fitted value tied to param of every component of the given types
 * that the baseline does not fit already. Returns the number of targets. */
static size_t effects_free_tied(effects_out *o, const dm_model *m,
                                const dm_study *s, const char *const *types,
                                size_t n_types, const char *param,
                                const char *name, double initial, double lo,
                                double hi) {
  char tg[4096];
  size_t len = 0, n = 0;
  for (size_t ci = 0; ci < m->n_comps; ci++) {
    int match = 0;
    for (size_t t = 0; t < n_types; t++)
      match |= effects_is(m, ci, types[t]);
    char key[512];
    snprintf(key, sizeof key, "%s.%s", m->comps[ci].name, param);
    if (!match || dm_type_find_param(m->comps[ci].type, param) < 0 ||
        effects_fitted(s, key) || n >= DM_EXP_MAX_TARGETS)
      continue;
    effects_add(tg, sizeof tg, &len, "%s%s", n ? ", " : "", key);
    n++;
  }
  if (n)
    effects_add(o->fit, sizeof o->fit, &o->nf,
                "  %s: {targets: [%s], initial: %.17g, min: %.17g, "
                "max: %.17g}\n",
                name, tg, initial, lo, hi);
  return n;
}

/* The baseline's own value of param in the first component of a type. */
static double effects_value(const dm_model *m, const char *type,
                            const char *param, double fallback) {
  for (size_t ci = 0; ci < m->n_comps; ci++)
    if (effects_is(m, ci, type)) {
      long pi = dm_type_find_param(m->comps[ci].type, param);
      if (pi >= 0)
        return m->comps[ci].p[pi];
    }
  return fallback;
}

/* The node of the first port of the component that the experiment's
 * first drive acts on (the dyno's rod, the bench's pump outlet). */
static long effects_driven_node(const dm_model *m, const dm_study *s) {
  const char *p = s->e.drive[0].param, *dot = strrchr(p, '.');
  char comp[DM_MODEL_MAX_NAME + 1];
  snprintf(comp, sizeof comp, "%.*s", (int)(dot - p), p);
  long ci = dm_model_find_comp(m, comp);
  return ci < 0 ? -1 : m->comps[ci].port_node[0];
}

static long effects_fixed_node(const dm_model *m) {
  for (size_t ci = 0; ci < m->n_comps; ci++)
    if (effects_is(m, ci, "fixed"))
      return m->comps[ci].port_node[0];
  return -1;
}

static int effects_name_free(const dm_model *m, const char *name) {
  return dm_model_find_comp(m, name) < 0 && dm_model_find_node(m, name) < 0;
}

/* Each effect writes its part of the candidate into o and returns 1, or
 * returns 0 with the reason in o->why when it cannot apply to the model,
 * or a negated DM_E* code. */
static int effect_none(effects_out *o) {
  (void)o;
  return 1;
}

static int effect_disc_friction(effects_out *o) {
  const dm_model *m = o->m;
  const dm_study *s = o->s;
  char *why = o->why, *ep = o->ep;
  size_t wl = o->wl, el = o->el;
  static const char *const types[] = {"shim_stack", "shim_stack_thermal"};
  if (!effects_free_tied(o, m, s, types, 2, "mu_f", "disc_friction.mu_f", 0.1,
                         0.0, 1.0)) {
    snprintf(why, wl, "no shim stack whose disc friction is not fitted");
    return 0;
  }
  snprintf(ep, el, "disc_friction.mu_f");
  o->null = effects_value(m, "shim_stack", "mu_f", 0.0);
  return 1;
}

static int effect_compressibility(effects_out *o) {
  const dm_model *m = o->m;
  const dm_study *s = o->s;
  char *why = o->why, *ep = o->ep;
  size_t wl = o->wl, el = o->el;
  static const char *const types[] = {"piston_chamber"};
  double x0 = effects_value(m, "piston_chamber", "x_air", 0.0);
  if (effects_free_tied(o, m, s, types, 1, "x_air", "compressibility.x_air",
                        fmax(2.0 * x0, 0.005), 0.0, 0.3)) {
    snprintf(ep, el, "compressibility.x_air");
    o->null = x0;
    return 1;
  }
  /* a flow bench: the oil volume on the node the flow is fed into (the
   * rig's) gets a bulk modulus of its own, fitted: entrained air, a hose */
  long ni = effects_driven_node(m, s);
  for (size_t i = 0; ni >= 0 && i < m->nodes[ni].n_ports; i++) {
    size_t ci = m->nodes[ni].ports[i].comp;
    const dm_model_comp *c = &m->comps[ci];
    char key[512];
    snprintf(key, sizeof key, "%s.K", c->name);
    if (!effects_is(m, ci, "chamber") || strchr(c->name, '.') ||
        effects_fitted(s, key))
      continue;
    long pk = dm_type_find_param(c->type, "K");
    effects_add(o->fit, sizeof o->fit, &o->nf,
                "  compressibility.K: {targets: [%s], initial: %.17g, min: "
                "1e6, max: 1e11}\n",
                key, fmin(fmax(0.5 * c->p[pk], 2e6), 5e10));
    snprintf(ep, el, "compressibility.K");
    o->null = c->p[pk];
    return 1;
  }
  /* no oil volume at all: a compliant volume on that node */
  if (ni < 0 || m->nodes[ni].n_ports == 0 ||
      m->comps[m->nodes[ni].ports[0].comp].type->ports[0].domain !=
          DM_HYDRAULIC) {
    snprintf(why, wl, "no oil volume and no driven hydraulic node");
    return 0;
  }
  if (!effects_name_free(m, "effect_volume")) {
    snprintf(why, wl, "the name 'effect_volume' is taken");
    return 0;
  }
  double p0;
  int rc = dm_simexp_initial(s->model, &s->e, &s->data[0], o->sets, o->n_sets,
                             m->nodes[ni].name, &p0, o->err);
  if (rc)
    return -rc;
  effects_add(o->comps, sizeof o->comps, &o->nc,
              "  # the oil between the pump and the valve, with its "
              "effective bulk modulus\n"
              "  effect_volume: {type: chamber, V: 1e-4, K: 1.5e9, "
              "p0: %.17g}\n",
              p0);
  effects_node(o, m, ni, "effect_volume.a");
  effects_add(o->fit, sizeof o->fit, &o->nf,
              "  compressibility.K: {targets: [effect_volume.K], initial: "
              "1e11, min: 1e6, max: 1e12}\n");
  snprintf(ep, el, "compressibility.K");
  o->null = INFINITY;
  return 1;
}

static int effect_cavitation(effects_out *o) {
  const dm_model *m = o->m;
  const dm_study *s = o->s;
  char *why = o->why, *ep = o->ep;
  size_t wl = o->wl, el = o->el;
  static const char *const types[] = {"piston_chamber"};
  /* the oil law needs the release pressure below the reference pressure
   * of its free air */
  double p_ref = effects_value(m, "piston_chamber", "p_ref", 101325.0);
  if (!effects_free_tied(o, m, s, types, 1, "p_vap", "cavitation.p_vap",
                         0.3 * p_ref, 1e3, 0.99 * p_ref)) {
    snprintf(why, wl, "no oil chamber whose cavitation pressure is free");
    return 0;
  }
  snprintf(ep, el, "cavitation.p_vap");
  o->null = effects_value(m, "piston_chamber", "p_vap", 0.0);
  return 1;
}

/* Air out of solution: a gas_release on the node of every oil chamber (its
 * liquid volume and oil as the chamber's), with one release pressure and
 * one absorption time over them all. Below the release pressure the gas
 * comes out within milliseconds and holds the pressure there; above it, it
 * dissolves back over a fraction of a second, so the chamber carries a
 * cushion past the reversal (vapour, the `cavitation` candidate, collapses
 * at once). */
static int effect_gas_release(effects_out *o) {
  const dm_model *m = o->m;
  char rel[4096], abs_[4096], on[DM_EFFECT_MAX_NODES];
  size_t rl = 0, al = 0, n = 0;
  if (!dm_registry_find(o->reg, "gas_release")) {
    snprintf(o->why, o->wl, "the gas_release type is not available");
    return 0;
  }
  unsigned char *sel = calloc(m->n_comps ? m->n_comps : 1, 1);
  if (!sel)
    return -DM_ENOMEM;
  memset(on, 0, sizeof on);
  for (size_t ci = 0; ci < m->n_comps && n < DM_EXP_MAX_TARGETS; ci++) {
    const dm_model_comp *c = &m->comps[ci];
    long ni = m->comps[ci].port_node[0];
    if (!effects_is(m, ci, "piston_chamber") || strchr(c->name, '.') ||
        ni < 0 || ni >= DM_EFFECT_MAX_NODES)
      continue;
    char name[DM_MODEL_MAX_NAME + 16];
    snprintf(name, sizeof name, "effect_gas_%s", c->name);
    if (!effects_name_free(m, name))
      continue;
    static const char *const oil[] = {"K", "p_ref", "p_vap", "dp_cav"};
    double v[4];
    for (size_t k = 0; k < 4; k++) {
      long pk = dm_type_find_param(c->type, oil[k]);
      v[k] = pk >= 0 ? c->p[pk] : NAN;
    }
    long pv = dm_type_find_param(c->type, "V0");
    if (pv < 0 || !(c->p[pv] > 0) || !isfinite(v[0]) || !isfinite(v[1]))
      continue;
    effects_add(o->comps, sizeof o->comps, &o->nc,
                "  %s: {type: gas_release, p_rel: 50 kPa, V_l: %.17g, "
                "tau_rel: 2 ms, tau_abs: 0.3 s, K: %.17g, p_ref: %.17g, "
                "p_vap: %.17g, dp_cav: %.17g}\n",
                name, c->p[pv], v[0], v[1], v[2], v[3]);
    effects_add(rel, sizeof rel, &rl, "%s%s.p_rel", n ? ", " : "", name);
    effects_add(abs_, sizeof abs_, &al, "%s%s.tau_abs", n ? ", " : "", name);
    on[ni] = 1;
    sel[ci] = 1;
    n++;
  }
  if (!n) {
    free(sel);
    snprintf(o->why, o->wl, "no oil chamber to release gas into");
    return 0;
  }
  /* each node once, with every chamber's gas on it */
  for (size_t ni = 0; ni < m->n_nodes && ni < DM_EFFECT_MAX_NODES; ni++) {
    if (!on[ni])
      continue;
    char extra[2048];
    size_t xl = 0;
    for (size_t ci = 0; ci < m->n_comps; ci++)
      if (sel[ci] && m->comps[ci].port_node[0] == (long)ni)
        effects_add(extra, sizeof extra, &xl, "%seffect_gas_%s.a",
                    xl ? ", " : "", m->comps[ci].name);
    effects_node(o, m, (long)ni, extra);
  }
  free(sel);
  effects_add(o->fit, sizeof o->fit, &o->nf,
              "  gas_release.p_rel: {targets: [%s], initial: 50 kPa, min: "
              "5 kPa, max: 0.99 atm}\n"
              "  gas_release.tau_abs: {targets: [%s], initial: 0.3 s, min: "
              "10 ms, max: 30 s}\n",
              rel, abs_);
  snprintf(o->ep, o->el, "gas_release.p_rel, gas_release.tau_abs");
  /* no release below any pressure a chamber reaches */
  o->null = 0.0;
  return 1;
}

static int effect_thermal(effects_out *o) {
  const dm_registry *reg = o->reg;
  const dm_model *m = o->m;
  char *why = o->why, *ep = o->ep;
  size_t wl = o->wl, el = o->el;
  char heat[4096], visc[4096];
  size_t hl = 0, vl = 0, n = 0, nv = 0;
  double B_mu = 0.0; /* the thermal variants' default */
  if (!dm_registry_find(reg, "heat_capacity") ||
      !dm_registry_find(reg, "thermal_conductance") ||
      !dm_registry_find(reg, "temperature_source")) {
    snprintf(why, wl, "the thermal components are not available");
    return 0;
  }
  for (size_t ci = 0; ci < m->n_comps; ci++)
    for (size_t k = 0;
         k < sizeof effects_thermal_swap / sizeof effects_thermal_swap[0]; k++)
      /* a part inside a composite (its name has a dot) cannot be
       * retyped from outside the composite: left as it is */
      if (effects_is(m, ci, effects_thermal_swap[k][0]) &&
          !strchr(m->comps[ci].name, '.') &&
          dm_registry_find(reg, effects_thermal_swap[k][1])) {
        effects_add(o->comps, sizeof o->comps, &o->nc, "  %s: {type: %s}\n",
                    m->comps[ci].name, effects_thermal_swap[k][1]);
        effects_add(heat, sizeof heat, &hl, "%s.heat, ", m->comps[ci].name);
        if (k != EFFECTS_THERMAL_GAS && nv < DM_EXP_MAX_TARGETS) {
          const dm_component_type *ty =
              dm_registry_find(reg, effects_thermal_swap[k][1]);
          long pb = dm_type_find_param(ty, "B_mu");
          if (pb >= 0) {
            B_mu = ty->params[pb].def;
            effects_add(visc, sizeof visc, &vl, "%s%s.B_mu", nv++ ? ", " : "",
                        m->comps[ci].name);
          }
        }
        n += k != EFFECTS_THERMAL_GAS;
      }
  if (!n) {
    snprintf(why, wl, "no restriction whose flow depends on viscosity");
    return 0;
  }
  if (!effects_name_free(m, "effect_oil") ||
      !effects_name_free(m, "effect_ambient")) {
    snprintf(why, wl, "the names 'effect_oil'/'effect_ambient' are taken");
    return 0;
  }
  if (o->s->e.temp_col) {
    /* the oil's temperature was measured: it drives the restrictions'
     * heat ports, nothing about the heating is inferred */
    effects_add(o->comps, sizeof o->comps, &o->nc,
                "  # the oil at its measured temperature\n"
                "  effect_oil: {type: temperature_source, T: 298.15}\n");
    effects_add(o->conns, sizeof o->conns, &o->nn,
                "  effect_oil_node: [%seffect_oil.a]\n", heat);
    effects_add(o->exp, sizeof o->exp, &o->nx,
                "  drive: {effect_oil.T: \"%s\"}\n", o->s->e.temp_col);
    /* how fast the viscosity falls with the temperature (the oil's
     * viscosity index, rarely known: the Vogel law's default is one light
     * damper oil); no null value, since the gas warms too */
    if (nv) {
      effects_add(o->fit, sizeof o->fit, &o->nf,
                  "  thermal.B_mu: {targets: [%s], initial: %.17g, min: 0, "
                  "max: 5000}\n",
                  visc, B_mu);
      snprintf(ep, el, "thermal.B_mu");
    } else
      ep[0] = '\0';
    o->null = NAN;
    return 1;
  }
  /* the oil and the damper body as one heat capacity, cooled to the
   * ambient at 25 C (the restrictions' reference temperature) */
  effects_add(o->comps, sizeof o->comps, &o->nc,
              "  effect_oil: {type: heat_capacity, C: 500, T0: 298.15}\n"
              "  effect_cooling: {type: thermal_conductance, G: 2}\n"
              "  effect_ambient: {type: temperature_source, T: 298.15}\n");
  effects_add(o->conns, sizeof o->conns, &o->nn,
              "  effect_oil_node: [%seffect_oil.a, effect_cooling.a]\n"
              "  effect_ambient_node: [effect_cooling.b, effect_ambient.a]\n",
              heat);
  effects_add(o->fit, sizeof o->fit, &o->nf,
              "  thermal.C: {targets: [effect_oil.C], initial: 300, min: 5, "
              "max: 1e5}\n");
  /* each file starts at its own temperature (the cycles of a warm-up run
   * kept early, midway and late; a damper tested after another run):
   * one start per file, up to 16 files */
  if (o->s->n_data > 1 && o->s->n_data <= 16)
    for (size_t f = 0; f < o->s->n_data; f++)
      effects_add(o->fit, sizeof o->fit, &o->nf,
                  "  thermal.T_start_%zu: {targets: [effect_oil.T0], "
                  "initial: 298.15, min: 278.15, max: 423.15, file: %zu}\n",
                  f + 1, f + 1);
  snprintf(ep, el, "thermal.C");
  o->null = INFINITY;
  return 1;
}

static int effect_seal_friction(effects_out *o) {
  const dm_model *m = o->m;
  const dm_study *s = o->s;
  char *why = o->why, *ep = o->ep;
  size_t wl = o->wl, el = o->el;
  long rod = effects_driven_node(m, s), body = effects_fixed_node(m);
  if (s->e.kind != DM_EXP_DYNO || rod < 0 || body < 0 ||
      m->comps[m->nodes[rod].ports[0].comp]
              .type->ports[m->nodes[rod].ports[0].port]
              .domain != DM_TRANSLATIONAL) {
    snprintf(why, wl, "not a dyno test with a driven rod and a fixed body");
    return 0;
  }
  if (!effects_name_free(m, "effect_seal")) {
    snprintf(why, wl, "the name 'effect_seal' is taken");
    return 0;
  }
  /* a real seal presses elastically before it slides (its lip, the
   * band's elastomer: tens of um), so the friction is LuGre with its
   * pre-sliding stiffness free (the distance Fc / sigma0 from 0.1 um to
   * 50 mm); a force that flips at each reversal would miss the shape of
   * every reversal a dyno records */
  effects_add(o->comps, sizeof o->comps, &o->nc,
              "  # Coulomb friction between the rod and the body, with its "
              "pre-sliding\n"
              "  effect_seal: {type: seal_friction, model: 1, Fc: 20, Fs: "
              "20, sigma0: 1e6, sigma2: 0}\n");
  effects_node(o, m, rod, "effect_seal.a");
  effects_node(o, m, body, "effect_seal.b");
  effects_add(o->fit, sizeof o->fit, &o->nf,
              "  seal_friction.Fc: {targets: [effect_seal.Fc, "
              "effect_seal.Fs], initial: 20, min: 1, max: 5000}\n"
              "  seal_friction.sigma0: {targets: [effect_seal.sigma0], "
              "initial: 1e6, min: 1e4, max: 1e8}\n");
  snprintf(ep, el, "seal_friction.Fc,seal_friction.sigma0");
  o->null = 0.0;
  return 1;
}

/* A stiffness between the actuator and the damper (the rig, the eyes,
 * the load cell, the bushings): the actuator drives one end of a spring,
 * the rod and its eye (a small mass) sit on the other, and the force the
 * dyno measures is the spring's. The force lags the stroke after every
 * reversal, the dominant misfit of real dyno data. */
static int effect_compliance(effects_out *o) {
  const dm_model *m = o->m;
  const dm_study *s = o->s;
  long rod = effects_driven_node(m, s);
  const char *p = s->e.drive[0].param, *dot = strrchr(p, '.');
  char comp[DM_MODEL_MAX_NAME + 1];
  snprintf(comp, sizeof comp, "%.*s", (int)(dot - p), p);
  long ci = dm_model_find_comp(m, comp);
  if (s->e.kind != DM_EXP_DYNO || rod < 0 || ci < 0 ||
      !effects_is(m, (size_t)ci, "position_source") ||
      !dm_registry_find(o->reg, "spring") ||
      !dm_registry_find(o->reg, "mass")) {
    snprintf(o->why, o->wl,
             "not a dyno test whose actuator is a position source");
    return 0;
  }
  if (!effects_name_free(m, "effect_rig") ||
      !effects_name_free(m, "effect_eye") ||
      !effects_name_free(m, "effect_actuator")) {
    snprintf(o->why, o->wl,
             "the names 'effect_rig'/'effect_eye'/'effect_actuator' are "
             "taken");
    return 0;
  }
  /* the rod starts where the stroke starts, at the stroke's rate, and
   * the rig carries the damper's force there (the measured one: the gas
   * force at rest), whatever its stiffness; unloaded, it would start
   * every file with a ring-down */
  const dm_data *d = &s->data[0];
  double x0 = d->drive[0][0];
  size_t j = d->n > 6 ? 5 : d->n - 1;
  double v0 = (d->drive[0][j] - d->drive[0][0]) / (d->t[j] - d->t[0]);
  double f0 = 0.0;
  char fout[DM_MODEL_MAX_NAME + 3];
  snprintf(fout, sizeof fout, "%s.F", comp);
  for (size_t c = 0; c < s->e.n_compare && c < d->n_meas; c++)
    if (strcmp(s->e.compare[c].output, fout) == 0)
      f0 = -d->meas[c][0];
  effects_add(o->comps, sizeof o->comps, &o->nc,
              "  # the rig's stiffness between the actuator and the rod, "
              "whose eye and rod\n  # end are a small mass\n"
              "  effect_rig: {type: spring, k: 2e5, f0: %.17g}\n"
              "  effect_eye: {type: mass, m: 0.5, x0: %.17g, v0: %.17g}\n",
              isfinite(f0) ? f0 : 0.0, x0, v0);
  const dm_model_node *nd = &m->nodes[rod];
  /* With the rod free to move, a regularized Coulomb seal (tanh of the
   * velocity, a Stribeck drop) makes it chatter at every reversal and IDA
   * fails there; the seal's presliding model (LuGre, the same Coulomb and
   * break-away forces) resolves the sticking the compliance brings. */
  for (size_t i = 0; i < nd->n_ports; i++) {
    const dm_model_comp *c = &m->comps[nd->ports[i].comp];
    if (!strchr(c->name, '.') &&
        effects_is(m, nd->ports[i].comp, "seal_friction")) {
      long pm = dm_type_find_param(c->type, "model");
      long pf = dm_type_find_param(c->type, "Fc");
      if (pm >= 0 && pf >= 0 && c->p[pm] == 0 && c->p[pf] > 0)
        effects_add(o->comps, sizeof o->comps, &o->nc, "  %s: {model: 1}\n",
                    c->name);
    }
  }
  effects_add(o->conns, sizeof o->conns, &o->nn, "  %s: [", nd->name);
  for (size_t i = 0; i < nd->n_ports; i++) {
    const dm_model_comp *c = &m->comps[nd->ports[i].comp];
    if (nd->ports[i].comp == (size_t)ci)
      continue;
    effects_add(o->conns, sizeof o->conns, &o->nn, "%s.%s, ", c->name,
                c->type->ports[nd->ports[i].port].name);
  }
  effects_add(o->conns, sizeof o->conns, &o->nn,
              "effect_rig.b, effect_eye.a]\n"
              "  effect_actuator: [%s.%s, effect_rig.a]\n",
              comp, m->comps[ci].type->ports[0].name);
  effects_add(o->fit, sizeof o->fit, &o->nf,
              "  compliance.k: {targets: [effect_rig.k], initial: 2e5, min: "
              "1e4, max: 1e8}\n");
  snprintf(o->ep, o->el, "compliance.k");
  o->null = INFINITY;
  return 1;
}

const dm_effect dm_effects[DM_EFFECT_COUNT] = {
    {"none", "the baseline explains the data within noise", effect_none},
    {"disc_friction", "Coulomb friction between the shim discs (mu_f)",
     effect_disc_friction},
    {"compressibility",
     "low effective bulk modulus: entrained air in the oil, or a compliant "
     "volume ahead of the valve",
     effect_compressibility},
    {"cavitation", "chamber pressure held at the vapour (cavitation) pressure",
     effect_cavitation},
    {"gas_release",
     "air out of the oil below a release pressure, dissolving back slowly",
     effect_gas_release},
    {"thermal",
     "the oil warms with the dissipated power and its viscosity falls",
     effect_thermal},
    {"seal_friction", "Coulomb friction of the rod and piston seals",
     effect_seal_friction},
    {"compliance",
     "a series stiffness between actuator and damper (rig, eyes, load "
     "cell, bushings): the force lags the stroke after every reversal",
     effect_compliance}};

int dm_effect_write(size_t k, const dm_registry *reg, const dm_model *m,
                    const dm_study *s, const char *const *sets, size_t n_sets,
                    const dm_fit_result *base, const char *path,
                    int *applicable, char *reason, size_t reason_len,
                    char *effect_params, size_t ep_len, double *null_value,
                    dm_error *err) {
  effects_out *o = calloc(1, sizeof *o);
  if (!o)
    return dm_error_set(err, DM_ENOMEM, "out of memory");
  o->null = NAN;
  reason[0] = effect_params[0] = '\0';
  /* the baseline's parameters start where the baseline fit ended; one
   * on a bound (a baseline that lacks the effect may push it there to make
   * up for it) starts 2 % of its range inside, from where the fit can
   * come back. Restarting it from its initial value instead left the
   * candidate far from the baseline's optimum (on the independent dyno
   * data a port area on its bound: every candidate ended above the
   * baseline) */
  for (size_t i = 0; base && i < s->e.n_free; i++) {
    const dm_fit_param *f = &s->e.free[i];
    double v = dm_fit_inside(f, base->value[i], base->at_bound[i] ? 0.02 : 0);
    effects_add(o->fit, sizeof o->fit, &o->nf, "  %s: {initial: %.17g}\n",
                f->name, v);
  }
  o->reg = reg;
  o->m = m;
  o->s = s;
  o->sets = sets;
  o->n_sets = n_sets;
  o->why = reason;
  o->wl = reason_len;
  o->ep = effect_params;
  o->el = ep_len;
  o->err = err;
  const char *id = dm_effects[k].id;
  int ok = dm_effects[k].write(o);
  if (ok < 0) {
    free(o);
    return -ok;
  }
  *applicable = ok;
  *null_value = o->null;
  int rc = DM_OK;
  if (ok) {
    dm_file *h;
    FILE *f;
    char rel[4096]; /* the model as seen from the candidate's file */
    if (!(rc = dm_file_relative(s->model, path, rel, sizeof rel, err)) &&
        !(rc = dm_file_open(&h, &f, path, err))) {
      fprintf(f, "# candidate '%s': %s\n# written by damper diagnose\n", id,
              dm_effects[k].physics);
      fprintf(f, "extends: \"");
      for (const char *c = rel; *c; c++)
        fprintf(f, (*c == '"' || *c == '\\') ? "\\%c" : "%c", *c);
      fprintf(f, "\"\n");
      if (o->nc)
        fprintf(f, "components:\n%s", o->comps);
      if (o->nn)
        fprintf(f, "connections:\n%s", o->conns);
      if (o->nf)
        fprintf(f, "fit:\n%s", o->fit);
      if (o->nx)
        fprintf(f, "experiment:\n%s", o->exp);
      rc = dm_file_commit(h, err);
    }
  }
  free(o);
  return rc;
}

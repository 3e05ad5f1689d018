#include "dm_probe.h"

#include <stdio.h>
#include <string.h>

static int probe_node(const dm_netlist *net, size_t nd, const char *rest,
                      dm_probe *out) {
  const dm_domain_info *di = dm_domain_get(net->nodes[nd].domain);
  out->index = nd;
  out->inst = -1;
  if (!*rest || strcmp(rest, di->across) == 0) {
    out->kind = DM_PROBE_Y;
    out->unit = di->across_unit;
    return 1;
  }
  if (strcmp(rest, di->rate) == 0) {
    out->kind = DM_PROBE_YP;
    out->unit = di->rate_unit;
    return 1;
  }
  return 0;
}

/* What a component offers, for the error message. */
static void probe_offers(const dm_component_type *t, char *buf, size_t len) {
  buf[0] = '\0';
#define PROBE_ADD(fmt, ...)                                                    \
  do {                                                                         \
    size_t l_ = strlen(buf);                                                   \
    snprintf(buf + l_, len - l_, "%s" fmt, l_ ? ", " : "", __VA_ARGS__);       \
  } while (0)
  for (size_t k = 0; k < t->n_outputs; k++)
    PROBE_ADD("%s", t->outputs[k].name);
  for (size_t k = 0; k < t->n_vars; k++)
    PROBE_ADD("%s", t->vars[k].name);
  for (size_t k = 0; k < t->n_ports; k++) {
    const char *nm = t->ports[k].name;
    dm_domain d = t->ports[k].domain;
    PROBE_ADD("%s, %s.%s, %s.%s, %s.%s", nm, nm, dm_domain_across_name(d), nm,
              dm_domain_get(d)->rate, nm, dm_domain_through_name(d));
  }
#undef PROBE_ADD
}

/* The component or node a path starts with, copied into head; its length.
 * Names of inner components of composites hold dots (piston.stack), so
 * the longest component name wins, then the longest node name, else the
 * first segment (for the error message). */
static size_t probe_head(const dm_model *m, const char *path, char *head,
                         size_t len) {
  size_t n = strlen(path);
  for (int pass = 0; pass < 2; pass++)
    for (size_t l = n; l > 0; l--) {
      if ((path[l] && path[l] != '.') || l >= len)
        continue;
      memcpy(head, path, l);
      head[l] = '\0';
      if (pass ? dm_model_find_node(m, head) >= 0
               : dm_model_find_comp(m, head) >= 0)
        return l;
    }
  /* Not found: name the first segment that no component path continues
   * (valve.nope in valve.nope.p, when valve is a composite). */
  size_t l = 0;
  for (;;) {
    const char *dot = strchr(path + l + (l > 0), '.');
    size_t next = dot ? (size_t)(dot - path) : n;
    int more = 0;
    for (size_t c = 0; dot && !more && c < m->n_comps; c++)
      more = strncmp(m->comps[c].name, path, next + 1) == 0;
    l = next;
    if (!more)
      break;
  }
  if (l < len) {
    memcpy(head, path, l);
    head[l] = '\0';
  }
  return l;
}

int dm_probe_resolve(const dm_netlist *net, const char *path,
                     const dm_ynode *where, dm_probe *out, dm_error *err) {
  const dm_model *m = net->model;
  char head[256];
  size_t hl = probe_head(m, path, head, sizeof head);
  if (hl == 0 || hl >= sizeof head)
    return dm_yaml_error(err, where, "output '%s' is not a valid path", path);
  const char *rest = path[hl] ? path + hl + 1 : "";
  long ci = dm_model_find_comp(m, head);
  if (ci < 0) {
    long nd = dm_model_find_node(m, head);
    if (nd >= 0 && probe_node(net, (size_t)nd, rest, out))
      return DM_OK;
    if (nd >= 0)
      return dm_yaml_error(err, where,
                           "output '%s': node '%s' has '%s' and '%s'", path,
                           head, dm_domain_across_name(net->nodes[nd].domain),
                           dm_domain_get(net->nodes[nd].domain)->rate);
    return dm_yaml_error(
        err, where, "output '%s': no component or node named '%s'", path, head);
  }
  const dm_inst *in = &net->inst[ci];
  const dm_component_type *t = in->pub.type;
  out->inst = ci;
  char offers[1024];
  if (!*rest) {
    probe_offers(t, offers, sizeof offers);
    return dm_yaml_error(err, where,
                         "output '%s': name a quantity of component '%s' "
                         "(%s): %s",
                         path, head, t->name, offers);
  }
  for (size_t k = 0; k < t->n_outputs; k++)
    if (strcmp(t->outputs[k].name, rest) == 0) {
      out->kind = DM_PROBE_OUTPUT;
      out->index = k;
      out->unit = t->outputs[k].unit;
      return DM_OK;
    }
  for (size_t k = 0; k < t->n_vars; k++)
    if (strcmp(t->vars[k].name, rest) == 0) {
      out->kind = DM_PROBE_Y;
      out->index = in->gidx[t->n_ports + k];
      out->unit = t->vars[k].unit;
      return DM_OK;
    }
  for (size_t k = 0; k < t->n_ports; k++) {
    size_t pl = strlen(t->ports[k].name);
    if (strncmp(rest, t->ports[k].name, pl) != 0 ||
        (rest[pl] && rest[pl] != '.'))
      continue;
    const char *q = rest[pl] ? rest + pl + 1 : "";
    dm_domain d = t->ports[k].domain;
    if (strcmp(q, dm_domain_through_name(d)) == 0) {
      out->kind = DM_PROBE_THROUGH;
      out->index = k;
      out->unit = dm_domain_get(d)->through_unit;
      return DM_OK;
    }
    if (probe_node(net, in->gidx[k], q, out))
      return DM_OK;
  }
  probe_offers(t, offers, sizeof offers);
  return dm_yaml_error(err, where,
                       "output '%s': component '%s' (%s) has no '%s'; it has: "
                       "%s",
                       path, head, t->name, rest, offers);
}

int dm_probe_eval(dm_netlist *net, const dm_probe *pr, size_t n, double t,
                  const double *y, const double *yp, double *out) {
  dm_netlist_update_rates(net, t);
  long done = -1; /* instance whose callbacks were last evaluated */
  for (size_t k = 0; k < n; k++) {
    const dm_probe *p = &pr[k];
    if (p->kind == DM_PROBE_Y) {
      out[k] = y[p->index];
      continue;
    }
    if (p->kind == DM_PROBE_YP) {
      out[k] = dm_netlist_yp(net, p->index, yp);
      continue;
    }
    dm_inst *in = &net->inst[p->inst];
    if (done != p->inst) {
      dm_netlist_gather(net, in, y, yp);
      dm_eval ev = {.t = t, .y = in->ly, .yp = in->lyp};
      memset(in->lF, 0, in->n_local * sizeof *in->lF);
      int rc = in->pub.type->residual(&in->pub, &ev, in->lF);
      if (!rc && in->pub.type->output)
        rc = in->pub.type->output(&in->pub, &ev, in->lout);
      if (rc)
        return rc;
      done = p->inst;
    }
    out[k] = p->kind == DM_PROBE_OUTPUT ? in->lout[p->index] : in->lF[p->index];
  }
  return 0;
}

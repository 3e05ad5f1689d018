#include "dm_netlist.h"

#include <btf.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

struct dm_builder {
  size_t n_local;
  int *r, *c;
  size_t n, cap;
  int bad; /* an index was out of range */
};

int dm_builder_depends(dm_builder *b, int row, int col) {
  if (row < 0 || col < 0 || (size_t)row >= b->n_local ||
      (size_t)col >= b->n_local) {
    b->bad = 1;
    return DM_EINTERNAL;
  }
  if (b->n == b->cap) {
    size_t cap = b->cap ? 2 * b->cap : 16;
    int *r = realloc(b->r, cap * sizeof *r);
    if (!r)
      return DM_ENOMEM;
    b->r = r;
    int *c = realloc(b->c, cap * sizeof *c);
    if (!c)
      return DM_ENOMEM;
    b->c = c;
    b->cap = cap;
  }
  b->r[b->n] = row;
  b->c[b->n] = col;
  b->n++;
  return DM_OK;
}

int dm_builder_depends_list(dm_builder *b, const int (*entries)[2], size_t n,
                            dm_error *err) {
  for (size_t k = 0; k < n; k++) {
    int rc = dm_builder_depends(b, entries[k][0], entries[k][1]);
    if (rc)
      return dm_error_set(err, rc, "cannot declare Jacobian entry (%d,%d)",
                          entries[k][0], entries[k][1]);
  }
  return DM_OK;
}

int dm_builder_depends_dense(dm_builder *b, dm_error *err) {
  for (size_t r = 0; r < b->n_local; r++)
    for (size_t c = 0; c < b->n_local; c++) {
      int rc = dm_builder_depends(b, (int)r, (int)c);
      if (rc)
        return dm_error_set(err, rc, "cannot declare Jacobian entry (%zu,%zu)",
                            r, c);
    }
  return DM_OK;
}

void dm_netlist_free(dm_netlist *net) {
  if (!net)
    return;
  for (size_t i = 0; i < net->n_inst; i++) {
    dm_inst *in = &net->inst[i];
    if (in->pub.type && in->pub.type->destroy && in->pub.data)
      in->pub.type->destroy(&in->pub);
    free(in->pub.data);
    free(in->gidx);
    free(in->grow);
    free(in->ly);
    free(in->pat_r);
    free(in->pat_c);
    free(in->slot);
    free(in->presc_col);
    free(in->lJ0);
  }
  free(net->presc_node);
  free(net->presc_inst);
  free(net->presc_port);
  free(net->node_presc);
  free(net->node_rate);
  free(net->rate_buf);
  free(net->inst);
  free(net->nodes);
  free(net->nominal);
  free(net->id);
  free(net->owner);
  free(net->local);
  free(net->colptr);
  free(net->rowval);
  free(net);
}

static int netlist_alloc_inst(dm_inst *in, dm_error *err) {
  size_t n = in->n_local ? in->n_local : 1;
  const dm_component_type *t = in->pub.type;
  size_t nout = t->n_outputs ? t->n_outputs : 1;
  in->gidx = calloc(n, sizeof *in->gidx);
  in->grow = calloc(n, sizeof *in->grow);
  /* One block for all double workspace: y, y', F, F2, J, outputs. */
  in->ly = calloc(4 * n + n * n + nout, sizeof *in->ly);
  if (t->instance_size)
    in->pub.data = calloc(1, t->instance_size);
  if (!in->gidx || !in->grow || !in->ly || (t->instance_size && !in->pub.data))
    return dm_error_set(err, DM_ENOMEM, "out of memory");
  in->lyp = in->ly + n;
  in->lF = in->ly + 2 * n;
  in->lF2 = in->ly + 3 * n;
  in->lJ = in->ly + 4 * n;
  in->lout = in->lJ + n * n;
  return DM_OK;
}

/* Calls setup and keeps the declared pattern (dense if none). */
static int netlist_setup_inst(dm_inst *in, const dm_model_comp *mc,
                              dm_error *err) {
  dm_builder b = {.n_local = in->n_local};
  int rc = DM_OK;
  if (in->pub.type->setup) {
    dm_error_clear(err);
    rc = in->pub.type->setup(&in->pub, &b, err);
    if (rc || b.bad) {
      free(b.r);
      free(b.c);
      if (b.bad && !rc)
        return dm_error_set(err, DM_EINTERNAL,
                            "type '%s' declared a pattern entry outside its "
                            "%zu local unknowns",
                            mc->type->name, in->n_local);
      if (err && !err->msg[0])
        dm_error_set(err, DM_EINPUT, "setup failed");
      if (err)
        err->code = rc > 0 ? rc : DM_EINPUT;
      return dm_error_prefix(
          err, "%s:%d:%d: component '%s' (%s): ", mc->where->file,
          mc->where->line, mc->where->col, mc->name, mc->type->name);
    }
  }
  if (!in->pub.type->setup) {
    for (size_t r = 0; r < in->n_local; r++)
      for (size_t c = 0; c < in->n_local; c++)
        if ((rc = dm_builder_depends(&b, (int)r, (int)c)))
          break;
  }
  in->n_pat = b.n;
  in->pat_r = b.r;
  in->pat_c = b.c;
  in->slot = calloc(b.n ? b.n : 1, sizeof *in->slot);
  if (rc || !in->slot)
    return dm_error_set(err, DM_ENOMEM, "out of memory");
  return DM_OK;
}

static int netlist_cmp_u64(const void *a, const void *b) {
  uint64_t x = *(const uint64_t *)a, y = *(const uint64_t *)b;
  return x < y ? -1 : x > y;
}

/* Unions the local patterns into one CSC pattern and finds each local
 * entry's slot, once, so that Jacobian values go straight into place. */
static int netlist_pattern(dm_netlist *net, dm_error *err) {
  size_t total = 0;
  for (size_t i = 0; i < net->n_inst; i++)
    total += net->inst[i].n_pat;
  uint64_t *keys = malloc((total ? total : 1) * sizeof *keys);
  net->colptr = calloc(net->n + 1, sizeof *net->colptr);
  if (!keys || !net->colptr) {
    free(keys);
    return dm_error_set(err, DM_ENOMEM, "out of memory");
  }
  size_t k = 0;
  for (size_t i = 0; i < net->n_inst; i++) {
    const dm_inst *in = &net->inst[i];
    for (size_t e = 0; e < in->n_pat; e++)
      keys[k++] =
          (uint64_t)in->gidx[in->pat_c[e]] * net->n + in->grow[in->pat_r[e]];
  }
  qsort(keys, total, sizeof *keys, netlist_cmp_u64);
  size_t nnz = 0;
  for (size_t e = 0; e < total; e++)
    if (nnz == 0 || keys[e] != keys[nnz - 1])
      keys[nnz++] = keys[e];
  net->nnz = nnz;
  net->rowval = malloc((nnz ? nnz : 1) * sizeof *net->rowval);
  if (!net->rowval) {
    free(keys);
    return dm_error_set(err, DM_ENOMEM, "out of memory");
  }
  for (size_t e = 0; e < nnz; e++) {
    net->rowval[e] = (int64_t)(keys[e] % net->n);
    net->colptr[keys[e] / net->n + 1]++;
  }
  for (size_t c = 0; c < net->n; c++)
    net->colptr[c + 1] += net->colptr[c];
  for (size_t i = 0; i < net->n_inst; i++) {
    dm_inst *in = &net->inst[i];
    for (size_t e = 0; e < in->n_pat; e++) {
      uint64_t key =
          (uint64_t)in->gidx[in->pat_c[e]] * net->n + in->grow[in->pat_r[e]];
      const uint64_t *hit =
          bsearch(&key, keys, nnz, sizeof *keys, netlist_cmp_u64);
      in->slot[e] = (int64_t)(hit - keys);
    }
  }
  free(keys);
  return DM_OK;
}

void dm_netlist_unknown_name(const dm_netlist *net, size_t i, char *buf,
                             size_t len) {
  if (i < net->n_nodes) {
    const dm_node *nd = &net->nodes[i];
    snprintf(buf, len, "%s of node '%s'", dm_domain_get(nd->domain)->quantity,
             nd->name);
    return;
  }
  const dm_inst *in = &net->inst[net->owner[i]];
  snprintf(buf, len, "variable '%s' of '%s' (%s)",
           in->pub.type->vars[net->local[i]].name, in->pub.name,
           in->pub.type->name);
}

void dm_netlist_equation_name(const dm_netlist *net, size_t i, char *buf,
                              size_t len) {
  if (i < net->n_nodes) {
    const dm_node *nd = &net->nodes[i];
    snprintf(buf, len, "%s balance of node '%s'",
             dm_domain_get(nd->domain)->balance, nd->name);
    return;
  }
  const dm_inst *in = &net->inst[net->owner[i]];
  snprintf(buf, len, "equation for '%s' of '%s' (%s)",
           in->pub.type->vars[net->local[i]].name, in->pub.name,
           in->pub.type->name);
}

long dm_netlist_unknown_instance(const dm_netlist *net, size_t i) {
  if (i >= net->n_nodes)
    return net->owner[i];
  const dm_model_node *mn = &net->model->nodes[i];
  for (size_t k = 0; k < mn->n_ports; k++) {
    const dm_model_port_ref *r = &mn->ports[k];
    unsigned f = net->inst[r->comp].pub.type->ports[r->port].flags;
    if (f & (DM_PORT_STATE | DM_PORT_PRESCRIBES))
      return (long)r->comp;
  }
  return mn->n_ports ? (long)mn->ports[0].comp : -1;
}

/* Lists the ports of a node ("ch1.a, or1.a") for messages. */
static void netlist_node_ports(const dm_netlist *net, size_t node, char *buf,
                               size_t len) {
  const dm_model_node *mn = &net->model->nodes[node];
  buf[0] = '\0';
  for (size_t k = 0; k < mn->n_ports; k++) {
    size_t l = strlen(buf);
    if (l + 4 >= len)
      break;
    snprintf(buf + l, len - l, "%s%s", k ? ", " : "", mn->ports[k].where->str);
  }
}

/* Structural regularity: a maximum transversal of the pattern must match
 * every equation to a distinct unknown. */
static int netlist_matching(dm_netlist *net, dm_error *err) {
  size_t n = net->n;
  SuiteSparse_long *match = malloc(n * sizeof *match);
  SuiteSparse_long *work = malloc(5 * n * sizeof *work);
  SuiteSparse_long *cmatch = malloc(n * sizeof *cmatch);
  if (!match || !work || !cmatch) {
    free(match);
    free(work);
    free(cmatch);
    return dm_error_set(err, DM_ENOMEM, "out of memory");
  }
  double w;
  SuiteSparse_long rank = btf_l_maxtrans(
      (SuiteSparse_long)n, (SuiteSparse_long)n, (SuiteSparse_long *)net->colptr,
      (SuiteSparse_long *)net->rowval, 0.0, &w, match, work);
  int rc = DM_OK;
  if ((size_t)rank < n) {
    for (size_t j = 0; j < n; j++)
      cmatch[j] = -1;
    for (size_t i = 0; i < n; i++)
      if (match[i] >= 0)
        cmatch[match[i]] = (SuiteSparse_long)i;
    char rows[768] = "", cols[768] = "", name[256];
    size_t nr = 0, ncl = 0;
    for (size_t i = 0; i < n; i++) {
      if (match[i] >= 0)
        continue;
      if (nr++ < 4) {
        dm_netlist_equation_name(net, i, name, sizeof name);
        size_t l = strlen(rows);
        snprintf(rows + l, sizeof rows - l, "%s%s", l ? "; " : "", name);
      }
    }
    for (size_t j = 0; j < n; j++) {
      if (cmatch[j] >= 0)
        continue;
      if (ncl++ < 4) {
        dm_netlist_unknown_name(net, j, name, sizeof name);
        if (j < net->n_nodes) {
          char ports[256];
          netlist_node_ports(net, j, ports, sizeof ports);
          size_t l = strlen(name);
          snprintf(name + l, sizeof name - l, " (ports: %s)", ports);
        }
        size_t l = strlen(cols);
        snprintf(cols + l, sizeof cols - l, "%s%s", l ? "; " : "", name);
      }
    }
    /* Point at the first equation left over: its node or component. */
    const dm_ynode *at = NULL;
    for (size_t i = 0; i < n && !at; i++)
      if (match[i] < 0)
        at = i < net->n_nodes ? net->model->nodes[i].where
                              : net->model->comps[net->owner[i]].where;
    char loc[300];
    if (at)
      snprintf(loc, sizeof loc, "%s:%d:%d", at->file, at->line, at->col);
    else
      snprintf(loc, sizeof loc, "%s", net->model->file);
    rc = dm_error_set(err, DM_ESTRUCT,
                      "%s: structurally singular model: %zu of %zu equations "
                      "cannot be matched to distinct unknowns.\n"
                      "  over-determined (equations left over): %s%s\n"
                      "  under-determined (unknowns no equation fixes): %s%s",
                      loc, n - (size_t)rank, n, rows, nr > 4 ? "; ..." : "",
                      cols, ncl > 4 ? "; ..." : "");
  }
  free(match);
  free(work);
  free(cmatch);
  return rc;
}

/* Structural errors point at the YAML too, but exit with their own code. */
static int netlist_struct_at(int rc, dm_error *err) {
  (void)rc;
  if (err)
    err->code = DM_ESTRUCT;
  return DM_ESTRUCT;
}

/* Every port on a node; a node both prescribed and a state is index > 1. */
static int netlist_nodes(dm_netlist *net, dm_error *err) {
  const dm_model *m = net->model;
  for (size_t i = 0; i < m->n_comps; i++) {
    const dm_component_type *t = m->comps[i].type;
    for (size_t p = 0; p < t->n_ports; p++) {
      long nd = m->comps[i].port_node[p];
      if (nd < 0)
        return netlist_struct_at(
            dm_yaml_error(
                err, m->comps[i].where,
                "component '%s' (%s): port '%s' is not connected (add "
                "'%s.%s' to a node under 'connections')",
                m->comps[i].name, t->name, t->ports[p].name, m->comps[i].name,
                t->ports[p].name),
            err);
      net->inst[i].gidx[p] = (size_t)nd;
      net->inst[i].grow[p] = (size_t)nd;
    }
  }
  for (size_t nd = 0; nd < m->n_nodes; nd++) {
    dm_node *node = &net->nodes[nd];
    const dm_model_node *mn = &m->nodes[nd];
    node->name = mn->name;
    node->prescribed = -1;
    const dm_model_port_ref *state_ref = NULL;
    for (size_t k = 0; k < mn->n_ports; k++) {
      const dm_model_port_ref *r = &mn->ports[k];
      const dm_port_def *pd = &m->comps[r->comp].type->ports[r->port];
      node->domain = pd->domain;
      if (pd->flags & DM_PORT_STATE) {
        /* Two bodies holding one position as their state would tie their
         * velocities by a hidden constraint (index 2). */
        if (state_ref)
          return netlist_struct_at(
              dm_yaml_error(err, r->where,
                            "node '%s': both '%s' (%s) and '%s' (%s) hold "
                            "its position as a state; join them into one "
                            "body, or put a spring between them",
                            mn->name, m->comps[state_ref->comp].name,
                            m->comps[state_ref->comp].type->name,
                            m->comps[r->comp].name,
                            m->comps[r->comp].type->name),
              err);
        state_ref = r;
      }
      if (pd->flags & (DM_PORT_STATE | DM_PORT_DERIV))
        node->state = 1;
      if (pd->flags & DM_PORT_PRESCRIBES) {
        if (node->prescribed >= 0)
          return netlist_struct_at(
              dm_yaml_error(err, r->where,
                            "node '%s': %s is prescribed by both '%s' and "
                            "'%s'",
                            mn->name, dm_domain_across_name(pd->domain),
                            m->comps[node->prescribed].name,
                            m->comps[r->comp].name),
              err);
        node->prescribed = (long)r->comp;
      }
    }
    if (node->prescribed >= 0)
      node->state = 0; /* the source supplies value and derivative */
    if (state_ref && node->prescribed >= 0)
      return netlist_struct_at(
          dm_yaml_error(
              err, mn->where,
              "node '%s': '%s' prescribes its %s but '%s' (%s) holds it as a "
              "state; the model would be a higher-index DAE. Drive the state "
              "through a spring or a force instead, or remove one of them",
              mn->name, m->comps[node->prescribed].name,
              dm_domain_across_name(node->domain),
              m->comps[state_ref->comp].name,
              m->comps[state_ref->comp].type->name),
          err);
  }
  return DM_OK;
}

/* Prescribed nodes whose source knows the rate, and the instances that
 * read those nodes' derivatives through a port. */
static int netlist_prescribed(dm_netlist *net, dm_error *err) {
  const dm_model *m = net->model;
  size_t max_ports = 1;
  for (size_t i = 0; i < net->n_inst; i++)
    if (net->inst[i].pub.type->n_ports > max_ports)
      max_ports = net->inst[i].pub.type->n_ports;
  net->presc_node = calloc(net->n_nodes + 1, sizeof *net->presc_node);
  net->presc_inst = calloc(net->n_nodes + 1, sizeof *net->presc_inst);
  net->presc_port = calloc(net->n_nodes + 1, sizeof *net->presc_port);
  net->node_presc = calloc(net->n_nodes + 1, 1);
  net->node_rate = calloc(net->n_nodes + 1, sizeof *net->node_rate);
  net->rate_buf = calloc(max_ports, sizeof *net->rate_buf);
  if (!net->presc_node || !net->presc_inst || !net->presc_port ||
      !net->node_presc || !net->node_rate || !net->rate_buf)
    return dm_error_set(err, DM_ENOMEM, "out of memory");
  unsigned char *is_presc = calloc(net->n_nodes + 1, 1);
  if (!is_presc)
    return dm_error_set(err, DM_ENOMEM, "out of memory");
  for (size_t nd = 0; nd < net->n_nodes; nd++) {
    long src = net->nodes[nd].prescribed;
    if (src < 0 || !net->inst[src].pub.type->rate)
      continue;
    const dm_component_type *t = net->inst[src].pub.type;
    for (size_t p = 0; p < t->n_ports; p++)
      if (m->comps[src].port_node[p] == (long)nd &&
          (t->ports[p].flags & DM_PORT_PRESCRIBES)) {
        net->presc_node[net->n_presc] = nd;
        net->presc_inst[net->n_presc] = (size_t)src;
        net->presc_port[net->n_presc] = p;
        net->n_presc++;
        is_presc[nd] = 1;
        net->node_presc[nd] = 1;
        break;
      }
  }
  int rc = DM_OK;
  for (size_t i = 0; i < net->n_inst && !rc && net->n_presc; i++) {
    dm_inst *in = &net->inst[i];
    const dm_component_type *t = in->pub.type;
    int any = 0;
    for (size_t p = 0; p < t->n_ports; p++)
      any |= is_presc[in->gidx[p]];
    if (!any)
      continue;
    in->presc_col = calloc(in->n_local, 1);
    in->lJ0 = calloc(in->n_local * in->n_local, sizeof *in->lJ0);
    if (!in->presc_col || !in->lJ0) {
      rc = dm_error_set(err, DM_ENOMEM, "out of memory");
      break;
    }
    for (size_t p = 0; p < t->n_ports; p++)
      in->presc_col[p] = is_presc[in->gidx[p]];
  }
  free(is_presc);
  return rc;
}

void dm_netlist_update_rates(dm_netlist *net, double t) {
  for (size_t k = 0; k < net->n_presc; k++) {
    dm_inst *src = &net->inst[net->presc_inst[k]];
    size_t nd = net->presc_node[k];
    /* A rate that fails leaves IDA's y' in use for that node. */
    net->node_presc[nd] = src->pub.type->rate(&src->pub, t, net->rate_buf) == 0;
    net->node_rate[nd] = net->rate_buf[net->presc_port[k]];
  }
}

void dm_netlist_gather(const dm_netlist *net, dm_inst *in, const double *y,
                       const double *yp) {
  for (size_t k = 0; k < in->n_local; k++) {
    in->ly[k] = y[in->gidx[k]];
    in->lyp[k] = yp[in->gidx[k]];
  }
  if (in->presc_col)
    for (size_t k = 0; k < in->pub.type->n_ports; k++)
      if (in->presc_col[k] && net->node_presc[in->gidx[k]])
        in->lyp[k] = net->node_rate[in->gidx[k]];
}

int dm_netlist_build(const dm_model *m, dm_netlist **out, dm_error *err) {
  return dm_netlist_build_ex(m, 0u, out, err);
}

int dm_netlist_build_ex(const dm_model *m, unsigned flags, dm_netlist **out,
                        dm_error *err) {
  *out = NULL;
  dm_netlist *net = calloc(1, sizeof *net);
  if (!net)
    return dm_error_set(err, DM_ENOMEM, "out of memory");
  net->model = m;
  net->n_inst = m->n_comps;
  net->n_nodes = m->n_nodes;
  net->inst = calloc(m->n_comps ? m->n_comps : 1, sizeof *net->inst);
  net->nodes = calloc(m->n_nodes ? m->n_nodes : 1, sizeof *net->nodes);
  int rc = DM_ENOMEM;
  if (!net->inst || !net->nodes) {
    dm_error_set(err, rc, "out of memory");
    goto fail;
  }
  size_t n = m->n_nodes;
  for (size_t i = 0; i < m->n_comps; i++) {
    const dm_model_comp *mc = &m->comps[i];
    dm_inst *in = &net->inst[i];
    in->pub.type = mc->type;
    in->pub.name = mc->name;
    in->pub.p = mc->p;
    in->pub.sig = (const dm_signal *const *)mc->sig;
    in->pub.text = (const char *const *)mc->text;
    in->n_local = dm_type_n_local(mc->type);
    if ((rc = netlist_alloc_inst(in, err)))
      goto fail;
    in->root0 = net->n_roots;
    net->n_roots += (size_t)(mc->type->n_roots > 0 ? mc->type->n_roots : 0);
    for (size_t v = 0; v < mc->type->n_vars; v++) {
      in->gidx[mc->type->n_ports + v] = n;
      in->grow[mc->type->n_ports + v] = n;
      n++;
    }
  }
  net->n = n;
  /* Unconnected ports first: their message is clearer than "no unknowns". */
  if ((rc = netlist_nodes(net, err)))
    goto fail;
  if (n == 0) {
    rc =
        dm_error_set(err, DM_ESTRUCT, "%s: the model has no unknowns", m->file);
    goto fail;
  }
  net->nominal = calloc(n, sizeof *net->nominal);
  net->id = calloc(n, sizeof *net->id);
  net->owner = calloc(n, sizeof *net->owner);
  net->local = calloc(n, sizeof *net->local);
  if (!net->nominal || !net->id || !net->owner || !net->local) {
    rc = dm_error_set(err, DM_ENOMEM, "out of memory");
    goto fail;
  }
  for (size_t i = 0; i < m->n_nodes; i++) {
    net->nominal[i] = dm_domain_across_nominal(net->nodes[i].domain);
    net->id[i] = net->nodes[i].state ? 1.0 : 0.0;
    net->owner[i] = -1;
    net->local[i] = i;
  }
  for (size_t i = 0; i < m->n_comps; i++) {
    const dm_component_type *t = m->comps[i].type;
    for (size_t v = 0; v < t->n_vars; v++) {
      size_t g = net->inst[i].gidx[t->n_ports + v];
      net->nominal[g] = t->vars[v].nominal;
      net->id[g] = t->vars[v].differential ? 1.0 : 0.0;
      net->owner[g] = (long)i;
      net->local[g] = v;
    }
  }
  for (size_t i = 0; i < m->n_comps; i++)
    if ((rc = netlist_setup_inst(&net->inst[i], &m->comps[i], err)))
      goto fail;
  if ((rc = netlist_prescribed(net, err)))
    goto fail;
  if ((rc = netlist_pattern(net, err)) ||
      (!(flags & DM_NETLIST_NO_MATCHING) && (rc = netlist_matching(net, err))))
    goto fail;
  *out = net;
  return DM_OK;
fail:
  dm_netlist_free(net);
  return rc;
}

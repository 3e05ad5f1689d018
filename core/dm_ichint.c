/* What an initialization failure most likely comes from (dm_netlist.h,
 * dm_netlist_ic_hint): the nodes where two components each set an initial
 * pressure, and whether they disagree, and the known mistake of a chamber
 * on a gas reservoir's node (the reservoir is the node's capacitance). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "dm_netlist.h"

/* At most this many components per node are named. */
#define ICHINT_MAX 8

size_t dm_netlist_ic_hint(const dm_netlist *net, char *buf, size_t len) {
  const dm_model *m = net->model;
  size_t used = 0;
  if (len)
    buf[0] = '\0';
  for (size_t k = 0; k < net->n_nodes && used + 1 < len; k++) {
    size_t who[ICHINT_MAX], port[ICHINT_MAX], n = 0;
    int reservoir = 0, disagree = 0;
    double p_first = NAN;
    for (size_t c = 0; c < m->n_comps && n < ICHINT_MAX; c++) {
      const dm_model_comp *mc = &m->comps[c];
      long ip = dm_type_find_param(mc->type, "p0");
      if (ip < 0 || !mc->port_node)
        continue;
      for (size_t j = 0; j < mc->type->n_ports; j++)
        if (mc->port_node[j] == (long)k &&
            mc->type->ports[j].domain == DM_HYDRAULIC) {
          double p0 = mc->p[ip];
          if (n == 0)
            p_first = p0;
          else if (fabs(p0 - p_first) > 1e-9 * fabs(p_first))
            disagree = 1;
          reservoir |= strcmp(mc->type->name, "gas_reservoir") == 0;
          who[n] = c;
          port[n++] = j;
          break;
        }
    }
    if (n < 2)
      continue;
    used += (size_t)snprintf(buf + used, len - used,
                             "\n  node '%s': %zu components set its initial "
                             "pressure%s:",
                             net->nodes[k].name, n,
                             disagree ? ", and they disagree" : "");
    for (size_t i = 0; i < n && used + 1 < len; i++) {
      const dm_model_comp *mc = &m->comps[who[i]];
      used += (size_t)snprintf(
          buf + used, len - used, "%s %s.%s (%s, p0 = %g bar)", i ? "," : "",
          mc->name, mc->type->ports[port[i]].name, mc->type->name,
          mc->p[dm_type_find_param(mc->type, "p0")] / 1e5);
    }
    if (reservoir && used + 1 < len)
      used += (size_t)snprintf(
          buf + used, len - used,
          "\n  hint: two volumes on a reservoir's node: a gas_reservoir is "
          "its node's capacitance (its oil volume and gas); a chamber there "
          "is a second one. Remove it, or connect it through a restriction");
  }
  return used < len ? used : len ? len - 1 : 0;
}

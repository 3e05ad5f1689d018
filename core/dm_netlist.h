/* Instances, nodes and ports -> global unknowns, equations and the CSC
 * sparsity pattern (MNA style). Unknown i and equation (row) i belong to the
 * same owner: rows [0, n_nodes) are node balances whose unknowns are the
 * node across variables; the rest are internal equations and unknowns of
 * instances, in instance order. */
#ifndef DM_NETLIST_H
#define DM_NETLIST_H

#include <stdint.h>

#include "dm_component.h"
#include "dm_domain.h"
#include "dm_model.h"

/* Engine-side instance: the public part plus index maps and workspace, so
 * that residual and Jacobian calls never allocate. */
typedef struct dm_inst {
  dm_instance pub;
  size_t n_local;
  size_t *gidx; /* local unknown -> global unknown */
  size_t *grow; /* local residual -> global row */
  double *ly, *lyp, *lF, *lF2, *lJ, *lout;
  size_t n_pat; /* declared local pattern entries */
  int *pat_r, *pat_c;
  int64_t *slot; /* CSC data index of each pattern entry */
  size_t root0;  /* first global root function index */
  /* Local columns that are prescribed nodes with a known rate: their y'
   * is not IDA's, so their Jacobian column is dF/dy alone (lJ0 holds the
   * block at cj = 0). NULL when the instance touches none. */
  unsigned char *presc_col;
  double *lJ0;
} dm_inst;

typedef struct dm_node {
  const char *name;
  dm_domain domain;
  int state;       /* differential: a port uses its derivative, and no
                      source prescribes it */
  long prescribed; /* instance that prescribes it, or -1 */
} dm_node;

typedef struct dm_netlist {
  const dm_model *model;
  size_t n_inst, n_nodes, n;
  dm_inst *inst;
  dm_node *nodes;
  double *nominal; /* per unknown */
  double *id;      /* per unknown: 1 differential, 0 algebraic */
  long *owner;     /* per unknown: instance owning it, -1 for a node */
  size_t *local;   /* per unknown: index among the owner's vars */
  size_t nnz;
  int64_t *colptr, *rowval; /* CSC pattern of dF/dy + cj dF/dy' */
  size_t n_roots;
  /* Nodes whose across variable a source prescribes with a known rate. */
  size_t n_presc;
  size_t *presc_node, *presc_inst, *presc_port;
  unsigned char *node_presc; /* per node: prescribed with a known rate */
  double *node_rate;         /* per node: that rate, at the last update */
  double *rate_buf; /* one rate vector, as long as the largest port list */
} dm_netlist;

/* Updates the exact rates of the prescribed nodes at t (before a gather). */
void dm_netlist_update_rates(dm_netlist *net, double t);
/* Gathers an instance's local y and y' from the global vectors, with the
 * prescribed nodes' exact rates in place of IDA's y'. */
void dm_netlist_gather(const dm_netlist *net, dm_inst *in, const double *y,
                       const double *yp);
/* y'_i as the components see it. */
static inline double dm_netlist_yp(const dm_netlist *net, size_t i,
                                   const double *yp) {
  return i < net->n_nodes && net->node_presc && net->node_presc[i]
             ? net->node_rate[i]
             : yp[i];
}

/* For a failed initialization: lines ("\n  node 'N': ...") naming each
 * hydraulic node where two or more components set the initial pressure
 * (a p0), with their values and whether they disagree, and a hint for a
 * chamber on a gas reservoir's node. Writes at most len bytes (with the
 * NUL) into buf and returns the length; "" when nothing is suspect. */
size_t dm_netlist_ic_hint(const dm_netlist *net, char *buf, size_t len);

/* Builds instances (setup is called here), the unknowns and the pattern,
 * and runs the structural check. */
int dm_netlist_build(const dm_model *m, dm_netlist **out, dm_error *err);
/* Skips the matching (for harnesses that study one component alone). */
#define DM_NETLIST_NO_MATCHING 1u
int dm_netlist_build_ex(const dm_model *m, unsigned flags, dm_netlist **out,
                        dm_error *err);
void dm_netlist_free(dm_netlist *net);

/* Human name of unknown / equation i, e.g. "pressure of node 'n1'" or
 * "variable 'Q' of 'tank' (pressure_source)". */
void dm_netlist_unknown_name(const dm_netlist *net, size_t i, char *buf,
                             size_t len);
void dm_netlist_equation_name(const dm_netlist *net, size_t i, char *buf,
                              size_t len);
/* The instance most responsible for unknown i: its owner, or for a node
 * the first instance on it that makes it a state or prescribes it. */
long dm_netlist_unknown_instance(const dm_netlist *net, size_t i);

#endif

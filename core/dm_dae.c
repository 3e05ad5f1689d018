#include "dm_dae.h"
#include "dm_yaml.h"

#include <float.h>
#include <stdlib.h>
#include <string.h>

#define dae_gather(in, y, yp) dm_netlist_gather(net, in, y, yp)

static int dae_local_residual(dm_inst *in, double t, double *F) {
  dm_eval ev = {.t = t, .y = in->ly, .yp = in->lyp};
  for (size_t k = 0; k < in->n_local; k++)
    F[k] = 0.0;
  int rc = in->pub.type->residual(&in->pub, &ev, F);
  if (rc == 0)
    for (size_t k = 0; k < in->n_local; k++)
      if (!isfinite(F[k]))
        return 1; /* let IDA retry with a smaller step */
  return rc;
}

int dm_dae_residual(dm_netlist *net, double t, const double *y,
                    const double *yp, double *F, long *bad) {
  dm_netlist_update_rates(net, t);
  memset(F, 0, net->n * sizeof *F);
  *bad = -1;
  for (size_t i = 0; i < net->n_inst; i++) {
    dm_inst *in = &net->inst[i];
    dae_gather(in, y, yp);
    int rc = dae_local_residual(in, t, in->lF);
    if (rc) {
      *bad = (long)i;
      return rc;
    }
    for (size_t k = 0; k < in->n_local; k++)
      F[in->grow[k]] += in->lF[k];
  }
  return 0;
}

/* Forward differences of this instance only: still sparse, still cheap.
 * Perturbing y_j by h and y'_j by cj h gives column j of dF/dy + cj dF/dy'
 * in one residual call. */
static int dae_fd_jacobian(dm_netlist *net, dm_inst *in, double t, double cj) {
  size_t n = in->n_local;
  int rc = dae_local_residual(in, t, in->lF);
  if (rc)
    return rc;
  for (size_t j = 0; j < n; j++) {
    double y0 = in->ly[j], yp0 = in->lyp[j];
    double scale = fmax(fabs(y0), net->nominal[in->gidx[j]]);
    double h = sqrt(DBL_EPSILON) * scale;
    in->ly[j] = y0 + h;
    in->lyp[j] = yp0 + cj * h;
    h = in->ly[j] - y0; /* the step actually taken */
    rc = dae_local_residual(in, t, in->lF2);
    in->ly[j] = y0;
    in->lyp[j] = yp0;
    if (rc)
      return rc;
    for (size_t r = 0; r < n; r++)
      in->lJ[r * n + j] = (in->lF2[r] - in->lF[r]) / h;
  }
  return 0;
}

static int dae_local_jac(dm_netlist *net, dm_inst *in, double t, double cj) {
  size_t n = in->n_local;
  memset(in->lJ, 0, n * n * sizeof *in->lJ);
  if (!in->pub.type->jacobian)
    return dae_fd_jacobian(net, in, t, cj);
  dm_eval ev = {.t = t, .y = in->ly, .yp = in->lyp};
  return in->pub.type->jacobian(&in->pub, &ev, cj, in->lJ);
}

int dm_dae_local_jacobian(dm_netlist *net, size_t i, double t, const double *y,
                          const double *yp, double cj) {
  dm_inst *in = &net->inst[i];
  dm_netlist_update_rates(net, t);
  dae_gather(in, y, yp);
  return dae_local_jac(net, in, t, cj);
}

int dm_dae_jacobian(dm_netlist *net, double t, const double *y,
                    const double *yp, double cj, double *data, long *bad) {
  dm_netlist_update_rates(net, t);
  memset(data, 0, net->nnz * sizeof *data);
  *bad = -1;
  for (size_t i = 0; i < net->n_inst; i++) {
    dm_inst *in = &net->inst[i];
    dae_gather(in, y, yp);
    size_t n = in->n_local;
    int rc = 0;
    if (in->presc_col) {
      /* Columns of prescribed nodes: y' is the source's, not IDA's, so
       * only dF/dy counts there. */
      rc = dae_local_jac(net, in, t, 0.0);
      if (!rc) {
        memcpy(in->lJ0, in->lJ, n * n * sizeof *in->lJ);
        rc = dae_local_jac(net, in, t, cj);
      }
      for (size_t c = 0; c < n && !rc; c++)
        if (in->presc_col[c])
          for (size_t r = 0; r < n; r++)
            in->lJ[r * n + c] = in->lJ0[r * n + c];
    } else {
      rc = dae_local_jac(net, in, t, cj);
    }
    if (rc) {
      *bad = (long)i;
      return rc;
    }
    for (size_t e = 0; e < in->n_pat; e++)
      data[in->slot[e]] += in->lJ[(size_t)in->pat_r[e] * n + in->pat_c[e]];
  }
  return 0;
}

static int dae_is_source(const dm_component_type *t) {
  for (size_t p = 0; p < t->n_ports; p++)
    if (t->ports[p].flags & DM_PORT_PRESCRIBES)
      return 1;
  return 0;
}

/* Names a node value for a conflict message ("20 bar" style is up to the
 * reader: SI with the unit). */
static const char *dae_node_unit(const dm_netlist *net, size_t node) {
  return dm_domain_get(net->nodes[node].domain)->across_unit;
}

int dm_dae_init(dm_netlist *net, double t0, double *y, double *yp,
                dm_error *err) {
  memset(y, 0, net->n * sizeof *y);
  memset(yp, 0, net->n * sizeof *yp);
  /* Nodes start at the domain's reference (1 bar, 0 m, 20 C) unless told. */
  for (size_t i = 0; i < net->n_nodes; i++)
    y[i] = dm_domain_get(net->nodes[i].domain)->reference;
  /* Pass 0 shows every non-source the reference values of the nodes, so
   * that what it changes there is its own opinion whatever the order of
   * the components; two different opinions on one node are an error. */
  long *set_by = malloc((net->n_nodes ? net->n_nodes : 1) * sizeof *set_by);
  double *ref = malloc((net->n_nodes ? net->n_nodes : 1) * sizeof *ref);
  if (!set_by || !ref) {
    free(set_by);
    free(ref);
    return dm_error_set(err, DM_ENOMEM, "out of memory");
  }
  for (size_t i = 0; i < net->n_nodes; i++) {
    set_by[i] = -1;
    ref[i] = y[i];
  }
  int rc = DM_OK;
  /* Then the sources (a prescribed value wins), then both again, so that a
   * component whose initial state depends on what a source prescribes (a
   * valve's equilibrium lift) sees it. */
  for (int pass = 0; pass < 4 && !rc; pass++) {
    for (size_t i = 0; i < net->n_inst && !rc; i++) {
      dm_inst *in = &net->inst[i];
      const dm_component_type *t = in->pub.type;
      int source = dae_is_source(t);
      if (!t->init || source != (pass & 1))
        continue;
      dae_gather(in, y, yp);
      if (pass == 0)
        for (size_t k = 0; k < t->n_ports; k++)
          in->ly[k] = ref[in->gidx[k]];
      dm_error_clear(err);
      rc = t->init(&in->pub, t0, in->ly, in->lyp, err);
      if (rc) {
        if (err && !err->msg[0])
          dm_error_set(err, DM_EINPUT, "initialization failed");
        if (err)
          err->code = rc > 0 ? rc : DM_EINPUT;
        const dm_ynode *w = net->model->comps[i].where;
        rc = dm_error_prefix(err, "%s:%d:%d: component '%s' (%s): ", w->file,
                             w->line, w->col, in->pub.name, t->name);
        break;
      }
      for (size_t k = 0; k < in->n_local && !rc; k++) {
        size_t g = in->gidx[k];
        if (pass == 0 && k < t->n_ports) {
          if (in->ly[k] == ref[g])
            continue; /* no opinion on this node */
          if (set_by[g] >= 0 && y[g] != in->ly[k]) {
            const dm_ynode *w = net->model->nodes[g].where;
            rc = dm_yaml_error(
                err, w,
                "node '%s': '%s' starts it at %g %s but '%s' at %g %s; give "
                "them the same initial value",
                net->nodes[g].name, net->inst[set_by[g]].pub.name, y[g],
                dae_node_unit(net, g), in->pub.name, in->ly[k],
                dae_node_unit(net, g));
            break;
          }
          set_by[g] = (long)i;
        }
        y[g] = in->ly[k];
        yp[g] = in->lyp[k];
      }
    }
  }
  free(ref);
  free(set_by);
  return rc;
}

int dm_dae_roots(dm_netlist *net, double t, const double *y, const double *yp,
                 double *g) {
  dm_netlist_update_rates(net, t);
  for (size_t i = 0; i < net->n_inst; i++) {
    dm_inst *in = &net->inst[i];
    if (in->pub.type->n_roots <= 0)
      continue;
    dae_gather(in, y, yp);
    dm_eval ev = {.t = t, .y = in->ly, .yp = in->lyp};
    int rc = in->pub.type->roots(&in->pub, &ev, g + in->root0);
    if (rc)
      return rc;
  }
  return 0;
}

const char *dm_dae_local_name(const dm_netlist *net, size_t i, int k) {
  const dm_component_type *t = net->inst[i].pub.type;
  if ((size_t)k < t->n_ports)
    return t->ports[k].name;
  return t->vars[(size_t)k - t->n_ports].name;
}

int dm_dae_check_instance(dm_netlist *net, size_t i, double t, const double *y,
                          const double *yp, double cj, dm_jac_report *rep) {
  dm_inst *in = &net->inst[i];
  size_t n = in->n_local;
  memset(rep, 0, sizeof *rep);
  rep->row = rep->col = rep->out_row = rep->out_col = -1;
  rep->has_analytic = in->pub.type->jacobian != NULL;
  double *fd = calloc(2 * n * n + 3 * n + 1, sizeof *fd);
  unsigned char *mask = calloc(n * n + 1, 1);
  if (!fd || !mask) {
    free(fd);
    free(mask);
    return DM_ENOMEM;
  }
  double *noise = fd + n * n, *fp = noise + n * n, *fm = fp + n, *nom = fm + n;
  for (size_t e = 0; e < in->n_pat; e++)
    mask[(size_t)in->pat_r[e] * n + in->pat_c[e]] = 1;
  int rc = 0;
  dm_netlist_update_rates(net, t);
  dae_gather(in, y, yp);
  /* Central differences at h and h/2, combined by Richardson
   * extrapolation (error O(h^4)): laminar regions narrower than the
   * nominal scale (an orifice's dp_cr of a few Pa) stay resolved. */
  for (size_t j = 0; j < n && !rc; j++) {
    double y0 = in->ly[j], yp0 = in->lyp[j];
    nom[j] = fmax(fabs(y0), net->nominal[in->gidx[j]]);
    for (int s = 0; s < 2 && !rc; s++) {
      double h = 1e-7 * nom[j] / (s ? 2.0 : 1.0);
      in->ly[j] = y0 + h;
      in->lyp[j] = yp0 + cj * h;
      rc = dae_local_residual(in, t, fp);
      in->ly[j] = y0 - h;
      in->lyp[j] = yp0 - cj * h;
      if (!rc)
        rc = dae_local_residual(in, t, fm);
      in->ly[j] = y0;
      in->lyp[j] = yp0;
      for (size_t r = 0; r < n && !rc; r++) {
        fd[r * n + j] =
            s ? (4.0 * (fp[r] - fm[r]) / (2 * h) - fd[r * n + j]) / 3.0
              : (fp[r] - fm[r]) / (2 * h);
        /* Roundoff of the differences, which no step this small can
         * resolve: each residual is rounded to about eps |F| / 2, so the
         * differences at h1 and h1/2 carry eps |F| / (2 h1) and
         * eps |F| / h1, the extrapolation 1.5 eps |F| / h1. Four times
         * that (residuals are sums of a few rounded terms) is discounted:
         * it matters where a large term of F does not depend on y_j, as a
         * moving chamber wall's V_x x' at cj = 0. */
        if (s)
          noise[r * n + j] =
              6.0 * DBL_EPSILON * fmax(fabs(fp[r]), fabs(fm[r])) / (2 * h);
      }
    }
  }
  if (!rc)
    rc = dae_local_jac(net, in, t, cj);
  if (rc) {
    free(fd);
    free(mask);
    return rc;
  }
  /* Compare responses to a nominal change of each unknown, relative to the
   * largest response in the row: a unit-free measure. */
  for (size_t r = 0; r < n; r++) {
    double rowscale = 0;
    for (size_t c = 0; c < n; c++)
      rowscale =
          fmax(rowscale,
               fmax(fabs(fd[r * n + c]), fabs(in->lJ[r * n + c])) * nom[c]);
    if (rowscale == 0)
      continue;
    for (size_t c = 0; c < n; c++) {
      double a = in->lJ[r * n + c], f = fd[r * n + c];
      double e = fmax(fabs(a - f) - noise[r * n + c], 0.0) * nom[c] / rowscale;
      int nonzero = fmax(fabs(a), fabs(f)) * nom[c] > 1e-9 * rowscale;
      if (!mask[r * n + c] && nonzero) {
        if (!rep->outside++) {
          rep->out_row = (int)r;
          rep->out_col = (int)c;
        }
      }
      if (rep->has_analytic && e > rep->max_err) {
        rep->max_err = e;
        rep->row = (int)r;
        rep->col = (int)c;
        rep->analytic = a;
        rep->fd = f;
      }
    }
  }
  free(fd);
  free(mask);
  return 0;
}

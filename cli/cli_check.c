#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "dm_dae.h"
#include "dm_solver.h"

static const char check_usage[] =
    "usage: damper check MODEL.yaml [--set comp.param=VALUE ...] [--tol T]\n"
    "\n"
    "Loads the model, runs the structural check (every port connected, a\n"
    "perfect matching of equations to unknowns), computes the consistent\n"
    "initial point, and compares each component's analytic Jacobian with\n"
    "central finite differences there. Prints the worst scaled relative\n"
    "error per component; exits 5 if any exceeds T (default 1e-5) or a\n"
    "nonzero lies outside the declared sparsity pattern, 4 if no consistent\n"
    "initial point was found (the Jacobians are then checked at the\n"
    "initial guess), 2 or 3 for input or structural errors.\n";

int cli_check(int argc, char **argv) {
  const char *model = NULL;
  const char **sets = calloc((size_t)argc, sizeof *sets);
  size_t n_sets = 0;
  double tol = 1e-5;
  if (!sets)
    return DM_ENOMEM;
  for (int i = 1; i < argc; i++) {
    if (cli_is_help(argv[i])) {
      fputs(check_usage, stdout);
      free(sets);
      return 0;
    } else if (strcmp(argv[i], "--set") == 0 && i + 1 < argc) {
      sets[n_sets++] = argv[++i];
    } else if (strncmp(argv[i], "--set=", 6) == 0) {
      sets[n_sets++] = argv[i] + 6;
    } else if (strcmp(argv[i], "--tol") == 0 && i + 1 < argc) {
      char *end;
      tol = strtod(argv[++i], &end);
      if (*end || !(tol > 0)) {
        fprintf(stderr, "damper check: --tol '%s' is not a positive number\n",
                argv[i]);
        free(sets);
        return DM_EUSAGE;
      }
    } else if (argv[i][0] == '-' || model) {
      fprintf(stderr, "damper check: unexpected argument '%s'\n\n%s", argv[i],
              check_usage);
      free(sets);
      return DM_EUSAGE;
    } else {
      model = argv[i];
    }
  }
  if (!model || !(tol > 0)) {
    fputs(check_usage, stderr);
    free(sets);
    return DM_EUSAGE;
  }
  dm_error err = {0};
  dm_registry *reg;
  dm_model *m;
  dm_netlist *net;
  int rc = cli_load(model, sets, n_sets, &reg, &m, &net, &err);
  free(sets);
  if (!rc)
    rc = dm_model_check_covers(m, m->opts.t0, m->opts.t_end, &err);
  if (!rc) {
    char **paths;
    dm_probe *probes;
    size_t n_paths;
    rc = cli_probes(net, &paths, &probes, &n_paths, &err);
    cli_free_probes(paths, probes, n_paths);
  }
  if (rc) {
    cli_fail(&err);
    cli_unload(reg, m, net);
    return rc;
  }
  size_t n_diff = 0;
  for (size_t i = 0; i < net->n; i++)
    n_diff += net->id[i] != 0;
  printf("%s: %zu components, %zu nodes\n", m->name, m->n_comps, m->n_nodes);
  printf("structure: %zu unknowns (%zu differential, %zu algebraic), %zu "
         "equations, %zu nonzeros; structurally nonsingular\n",
         net->n, n_diff, net->n - n_diff, net->n, net->nnz);
  double *y = calloc(2 * net->n, sizeof *y);
  if (!y) {
    cli_unload(reg, m, net);
    return DM_ENOMEM;
  }
  double *yp = y + net->n;
  int ic = dm_solver_initial(net, &m->opts, y, yp, &err);
  if (ic) {
    fprintf(stderr, "damper: %s\n", err.msg);
    printf("initial point: NOT consistent (exit %d); checking Jacobians at "
           "the initial guess\n",
           ic);
    dm_error e2 = {0};
    dm_dae_init(net, m->opts.t0, y, yp, &e2);
  } else {
    printf("initial point: consistent (IDACalcIC)\n");
  }
  double cj = 1.0 / m->opts.dt_out;
  printf("%-20s %-22s %-10s %12s  %s\n", "component", "type", "jacobian",
         "worst error", "where");
  int failed = 0;
  for (size_t i = 0; i < net->n_inst; i++) {
    dm_jac_report r;
    int jr = dm_dae_check_instance(net, i, m->opts.t0, y, yp, cj, &r);
    const dm_inst *in = &net->inst[i];
    char where[160] = "";
    int bad = 0;
    if (jr) {
      snprintf(where, sizeof where, "callback returned %d", jr);
      bad = 1;
    } else if (r.outside) {
      snprintf(where, sizeof where,
               "%d nonzero(s) outside the declared pattern, first dF[%s]/d%s",
               r.outside, dm_dae_local_name(net, i, r.out_row),
               dm_dae_local_name(net, i, r.out_col));
      bad = 1;
    } else if (r.has_analytic && r.row >= 0) {
      snprintf(where, sizeof where, "dF[%s]/d%s: analytic %.6g, FD %.6g",
               dm_dae_local_name(net, i, r.row),
               dm_dae_local_name(net, i, r.col), r.analytic, r.fd);
      bad = r.max_err > tol;
    }
    failed |= bad;
    char errs[32];
    if (r.has_analytic && !jr)
      snprintf(errs, sizeof errs, "%.2e", r.max_err);
    else
      snprintf(errs, sizeof errs, "-");
    printf("%-20s %-22s %-10s %12s  %s%s\n", in->pub.name, in->pub.type->name,
           r.has_analytic ? "analytic" : "FD", errs, bad ? "FAIL " : "", where);
  }
  free(y);
  cli_unload(reg, m, net);
  if (failed) {
    printf("check FAILED (tolerance %g)\n", tol);
    return DM_ECHECK;
  }
  if (ic)
    return ic; /* 2 for a bad initial value, 4 for IDACalcIC */
  printf("check passed (tolerance %g)\n", tol);
  return 0;
}

/* damper fit: least-squares estimation of the parameters a model marks as
 * free, on measured data (analysis/dm_fit.c). */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cli.h"
#include "cli_progress.h"
#include "dm_csv.h"
#include "dm_file.h"
#include "dm_fit.h"
#include "dm_group.h"
#include "dm_ident.h"
#include "dm_study.h"

static const char fit_usage[] =
    "usage: damper fit MODEL.yaml --data A.csv [--data B.csv ...] [-o DIR]\n"
    "                  [--set comp.param=VALUE ...] [--holdout auto|none]\n"
    "                  [-j N|--jobs N] [--max-iter N] [--starts N] [-q]\n"
    "                  [--group NAME --data A.csv ... --per-group P ...]\n"
    "\n"
    "Fits the parameters under the model's `fit:` section (initial value\n"
    "and bounds each) and a sensor offset per compared signal, to the data\n"
    "files, by least squares (GSL, trust-region Levenberg-Marquardt). The\n"
    "model is driven by the measured excitation as its `experiment:` says.\n"
    "Prints the values with standard errors, their correlations and the\n"
    "RMS error before and after; writes DIR/fit.json and DIR/fitted.yaml\n"
    "(the model with the fitted values; DIR defaults to 'fit').\n"
    "--holdout auto keeps some data out of the fit and reports the error\n"
    "on it (see docs/diagnose.md); -j N (-jN, --jobs N): simulations in\n"
    "parallel (default: all cores; under mpirun -n N each batch is shared\n"
    "among the N processes, docs/scaling.md). --starts N: a global look at N\n"
    "points of a Latin hypercube over the free parameters before the local\n"
    "search (default: 4 per free parameter plus 4, at most 40; 0: from the\n"
    "initial values only). --max-iter 0 fits nothing but the sensor\n"
    "offsets: the model as it is, applied to other data (a prediction).\n"
    "--group NAME puts the --data files after it in a group; --per-group\n"
    "P fits the `fit:` parameter P once per group (shared parameters once\n"
    "over all), and the fit says whether that explains the groups' "
    "difference.\n";

int cli_fit_opts(int argc, char **argv, const char *usage, cli_fit_args *a) {
  memset(a, 0, sizeof *a);
  a->dir = NULL;
  a->starts = -1;
  /* the host's cores, shared by the processes mpirun put on it */
  a->threads =
      (int)(sysconf(_SC_NPROCESSORS_ONLN) / dm_dist_launched_local_size());
  if (a->threads < 1)
    a->threads = 1;
  a->data = calloc((size_t)argc, sizeof *a->data);
  a->sets = calloc((size_t)argc, sizeof *a->sets);
  a->group_names = calloc((size_t)argc + 1, sizeof *a->group_names);
  a->per = calloc((size_t)argc, sizeof *a->per);
  a->group_of = calloc((size_t)argc, sizeof *a->group_of);
  if (!a->data || !a->sets || !a->group_names || !a->per || !a->group_of) {
    fputs("damper: out of memory\n", stderr);
    return DM_ENOMEM;
  }
  long jobs;
  dm_error jerr = {0};
  int jr;
  for (int i = 1; i < argc; i++) {
    const char *s = argv[i];
    int more = i + 1 < argc;
    if (cli_is_help(s)) {
      fputs(usage, stdout);
      return -1;
    } else if (strcmp(s, "--data") == 0 && more) {
      if (!a->n_groups)
        a->group_names[a->n_groups++] = "1";
      a->group_of[a->n_data] = a->n_groups - 1;
      a->data[a->n_data++] = argv[++i];
    } else if (strcmp(s, "--group") == 0 && more) {
      const char *g = argv[++i];
      if (!*g || strpbrk(g, "[]=,\"")) {
        fprintf(stderr,
                "damper: --group '%s': a name without '[', ']', '=', ',' "
                "or '\"'\n",
                g);
        return DM_EUSAGE;
      }
      for (size_t k = 0; k < a->n_groups; k++)
        if (strcmp(a->group_names[k], g) == 0) {
          fprintf(stderr, "damper: --group '%s' is given twice\n", g);
          return DM_EUSAGE;
        }
      /* the implicit first group, still empty, is replaced */
      if (a->n_groups == 1 && a->n_data == 0)
        a->n_groups = 0;
      a->group_names[a->n_groups++] = g;
    } else if (strcmp(s, "--per-group") == 0 && more)
      a->per[a->n_per++] = argv[++i];
    else if (strcmp(s, "--set") == 0 && more)
      a->sets[a->n_sets++] = argv[++i];
    else if (strcmp(s, "-o") == 0 && more)
      a->dir = argv[++i];
    else if ((jr = cli_jobs_parse(argc, argv, &i, &jobs, &jerr)) != 0) {
      if (jr < 0)
        return cli_usage_error(argv[0], &jerr);
      a->threads = (int)jobs;
    } else if (strcmp(s, "--max-iter") == 0 && more) {
      char *end;
      long j = strtol(argv[++i], &end, 10);
      if (*end || j < 0 || j > 10000 || !*argv[i]) {
        fprintf(stderr, "damper: --max-iter '%s': expected 0 to 10000\n",
                argv[i]);
        return DM_EUSAGE;
      }
      a->max_iter = (int)j;
      a->predict = j == 0;
    } else if (strcmp(s, "--starts") == 0 && more) {
      char *end;
      long j = strtol(argv[++i], &end, 10);
      if (*end || j < 0 || j > 1000 || !*argv[i]) {
        fprintf(stderr, "damper: --starts '%s': expected 0 to 1000\n", argv[i]);
        return DM_EUSAGE;
      }
      a->starts = (int)j;
    } else if (strcmp(s, "--holdout") == 0 && more) {
      const char *h = argv[++i];
      if (strcmp(h, "auto") && strcmp(h, "none")) {
        fprintf(stderr, "damper: --holdout '%s': expected auto or none\n", h);
        return DM_EUSAGE;
      }
      a->holdout = strcmp(h, "auto") == 0;
    } else if (strcmp(s, "-q") == 0)
      a->quiet = 1;
    else if (s[0] == '-' || a->model) {
      fprintf(stderr, "damper: unexpected argument '%s'\n\n%s", s, usage);
      return DM_EUSAGE;
    } else
      a->model = s;
  }
  if (!a->model) {
    fputs(usage, stderr);
    return DM_EUSAGE;
  }
  if (!a->n_data) {
    fprintf(stderr, "damper: no data: give --data FILE.csv\n");
    return DM_EUSAGE;
  }
  for (size_t g = 0; g < a->n_groups; g++) {
    size_t n = 0;
    for (size_t f = 0; f < a->n_data; f++)
      n += a->group_of[f] == g;
    if (!n) {
      fprintf(stderr, "damper: --group '%s' has no --data file after it\n",
              a->group_names[g]);
      return DM_EUSAGE;
    }
  }
  if (a->n_per && a->n_groups < 2) {
    fprintf(stderr, "damper: --per-group needs two --group of data or more\n");
    return DM_EUSAGE;
  }
  if (a->n_groups > DM_GROUP_MAX) {
    fprintf(stderr, "damper: %zu groups; at most %d\n", a->n_groups,
            DM_GROUP_MAX);
    return DM_EUSAGE;
  }
  return DM_OK;
}

void cli_fit_groups(const cli_fit_args *a, dm_groups *g) {
  g->n_groups = a->n_groups;
  g->names = a->group_names;
  g->of_file = a->group_of;
  g->per = a->per;
  g->n_per = a->n_per;
}

void cli_fit_args_free(cli_fit_args *a) {
  free(a->data);
  free(a->sets);
  free(a->group_names);
  free(a->per);
  free(a->group_of);
}

int cli_mkdir(const char *dir, dm_error *err) {
  if (!dir[0])
    return dm_error_set(err, DM_EUSAGE, "-o: the directory name is empty");
  if (strcmp(dir, "-") == 0)
    return dm_error_set(err, DM_EUSAGE,
                        "-o -: the command writes a directory of files, "
                        "which standard output cannot hold");
  return cli_mkdirs(dir, err);
}

void cli_fit_print(FILE *o, const dm_fit_result *r) {
  fprintf(o, "  %-28s %14s %12s %12s  %s\n", "parameter", "value", "stderr",
          "initial", "unit");
  for (size_t k = 0; k < r->n_par; k++) {
    /* a value on its bound has no interval: the data push it further */
    if (r->at_bound[k])
      fprintf(o, "  %-28s %14.6g %12s %12.6g  %s  (on its %s bound)\n",
              r->names[k], r->value[k], "-", r->initial[k], r->units[k],
              r->at_bound[k] < 0 ? "lower" : "upper");
    else
      fprintf(o, "  %-28s %14.6g %12.3g %12.6g  %s\n", r->names[k], r->value[k],
              r->stderr_[k], r->initial[k], r->units[k]);
  }
  dm_ident id;
  char words[4096];
  dm_ident_analyze(r, &id);
  dm_ident_words(r, &id, words, sizeof words);
  fprintf(o, "  identifiability: %s\n", words);
}

/* "key": {"name": value, ...} over the fitted parameters. */
static void fit_json_map(FILE *f, const dm_fit_result *r, const char *key,
                         const double *num, const char *const *str) {
  fprintf(f, "\"%s\": {", key);
  for (size_t k = 0; k < r->n_par; k++) {
    fprintf(f, "%s", k ? ", " : "");
    cli_json_str(f, r->names[k]);
    fputs(": ", f);
    if (num)
      cli_json_num(f, num[k]);
    else
      cli_json_str(f, str[k]);
  }
  fputc('}', f);
}

void cli_fit_json(FILE *f, const dm_fit_result *r, const char *ind) {
  fputs(ind, f);
  fit_json_map(f, r, "params", r->value, NULL);
  fprintf(f, ",\n%s", ind);
  fit_json_map(f, r, "stderr", r->stderr_, NULL);
  fprintf(f, ",\n%s", ind);
  fit_json_map(f, r, "stderr_numerical", r->stderr_num, NULL);
  fprintf(f, ",\n%s", ind);
  fit_json_map(f, r, "units", NULL, r->units);
  fprintf(f, ",\n%s", ind);
  fit_json_map(f, r, "lower_bound", r->lo, NULL);
  fprintf(f, ",\n%s", ind);
  fit_json_map(f, r, "upper_bound", r->hi, NULL);
  fprintf(f, ",\n%s\"at_bound\": [", ind);
  int first = 1;
  for (size_t k = 0; k < r->n_par; k++)
    if (r->at_bound[k]) {
      fprintf(f, "%s", first ? "" : ", ");
      cli_json_str(f, r->names[k]);
      first = 0;
    }
  dm_ident id;
  char words[4096];
  dm_ident_analyze(r, &id);
  dm_ident_words(r, &id, words, sizeof words);
  fprintf(f, "],\n%s\"identifiability\": {\"state\": {", ind);
  for (size_t k = 0; k < id.n_par; k++) {
    fprintf(f, "%s", k ? ", " : "");
    cli_json_str(f, r->names[k]);
    fputs(": ", f);
    cli_json_str(f, dm_ident_state_name(id.state[k]));
  }
  fputs("}, \"tradeoffs\": [", f);
  for (size_t i = 0; i < id.n_pairs; i++) {
    fprintf(f, "%s[", i ? ", " : "");
    cli_json_str(f, r->names[id.pair[i][0]]);
    fputs(", ", f);
    cli_json_str(f, r->names[id.pair[i][1]]);
    fputs(", ", f);
    cli_json_num(f, id.pair_r[i]);
    fputc(']', f);
  }
  fputs("], \"words\": ", f);
  cli_json_str(f, words);
  fputc('}', f);
  fprintf(f, ",\n%s\"starts\": %d", ind, r->starts_tried);
  fprintf(f, ",\n%s\"correlation\": [", ind);
  for (size_t a = 0; a < r->n_par; a++) {
    fprintf(f, "%s[", a ? ", " : "");
    for (size_t b = 0; b < r->n_par; b++) {
      fprintf(f, "%s", b ? ", " : "");
      cli_json_num(f, r->corr[a * r->n_par + b]);
    }
    fputc(']', f);
  }
  fprintf(f, "],\n%s\"train_rms_initial\": ", ind);
  cli_json_num(f, r->rms_train0);
  fprintf(f, ",\n%s\"train_rms\": ", ind);
  cli_json_num(f, r->rms_train);
  fprintf(f, ",\n%s\"holdout_rms_initial\": ", ind);
  cli_json_num(f, r->rms_holdout0);
  fprintf(f, ",\n%s\"holdout_rms\": ", ind);
  cli_json_num(f, r->rms_holdout);
  fprintf(f, ",\n%s\"bic\": ", ind);
  cli_json_num(f, r->bic);
  fprintf(f, ",\n%s\"residual_correlation_time\": ", ind);
  cli_json_num(f, r->tau);
  fprintf(f,
          ",\n%s\"n_train\": %zu,\n%s\"n_holdout\": %zu,\n%s\"iterations\": "
          "%d,\n%s\"converged\": %s,\n%s\"simulations\": %ld",
          ind, r->n_train, ind, r->n_holdout, ind, r->iterations, ind,
          r->converged ? "true" : "false", ind, r->simulations);
}

static int fit_write_json(const char *path, const dm_study *s,
                          const dm_fit_result *r, dm_error *err) {
  dm_file *h;
  FILE *f;
  int rc = dm_file_open(&h, &f, path, err);
  if (rc)
    return rc;
  fputs("{\n  \"model\": ", f);
  cli_json_str(f, s->model);
  fputs(",\n  \"data\": [", f);
  for (size_t i = 0; i < s->n_data; i++) {
    fprintf(f, "%s", i ? ", " : "");
    cli_json_str(f, s->data[i].path);
  }
  fputs("],\n  \"noise_rms\": ", f);
  cli_json_num(f, s->noise[0]);
  fputs(",\n", f);
  cli_fit_json(f, r, "  ");
  fputs("\n}\n", f);
  return dm_file_commit(h, err);
}

/* DIR/trace_K.csv per data file: time, and per compared signal the
 * measured value, the fitted model's (with its sensor offset: pred holds
 * it) and their difference, in SI, so that the fit can be plotted again
 * and its misfit read where it lives. Rows the model did not reach are
 * left out. */
static int fit_write_traces(const char *dir, const dm_study *s,
                            const dm_fit_result *r, dm_error *err) {
  size_t nc = s->e.n_compare, ncol = 1 + 3 * nc;
  char **names = calloc(ncol, sizeof *names);
  double *row = malloc(ncol * sizeof *row);
  int rc = names && row
               ? DM_OK
               : dm_error_set(err, DM_ENOMEM, "out of memory for the traces");
  if (!rc && !(names[0] = strdup("time [s]")))
    rc = dm_error_set(err, DM_ENOMEM, "out of memory for the traces");
  static const char *const what[3] = {"measured", "model", "residual"};
  for (size_t c = 0; !rc && c < nc; c++)
    for (int w = 0; !rc && w < 3; w++) {
      const dm_exp_compare *cp = &s->e.compare[c];
      size_t len = strlen(cp->column) + strlen(cp->unit) + 16;
      char *nm = malloc(len);
      if (!nm) {
        rc = dm_error_set(err, DM_ENOMEM, "out of memory for the traces");
        break;
      }
      snprintf(nm, len, "%s %s [%s]", cp->column, what[w], cp->unit);
      names[1 + 3 * c + (size_t)w] = nm;
    }
  for (size_t f = 0; !rc && f < s->n_data; f++) {
    const dm_data *d = &s->data[f];
    char path[4096];
    dm_csv_writer *w;
    snprintf(path, sizeof path, "%s/trace_%zu.csv", dir, f + 1);
    if ((rc = dm_csv_writer_open(&w, path, ncol, (const char *const *)names,
                                 err)))
      break;
    for (size_t i = 0; !rc && i < d->n; i++) {
      int ok = 1;
      row[0] = d->t[i];
      for (size_t c = 0; c < nc; c++) {
        double m = r->pred[f * nc + c][i];
        ok &= isfinite(m);
        row[1 + 3 * c] = d->meas[c][i];
        row[2 + 3 * c] = m;
        row[3 + 3 * c] = d->meas[c][i] - m;
      }
      if (ok)
        rc = dm_csv_writer_row(w, row, err);
    }
    if (rc)
      dm_csv_writer_abort(w);
    else
      rc = dm_csv_writer_close(w, err);
  }
  for (size_t k = 0; names && k < ncol; k++)
    free(names[k]);
  free(names);
  free(row);
  return rc;
}

int cli_fit_check_finite(const dm_fit_result *r, double noise, dm_error *err) {
  const char *what = NULL, *name = "";
  double bad = 0;
  for (size_t k = 0; !what && k < r->n_par; k++) {
    name = r->names[k];
    if (!isfinite(r->value[k]))
      what = "the value of", bad = r->value[k];
    else if (!isfinite(r->stderr_[k]))
      what = "the standard error of", bad = r->stderr_[k];
  }
  if (!what) {
    name = "";
    if (!isfinite(r->rms_train0))
      what = "the RMS error at the initial values", bad = r->rms_train0;
    else if (!isfinite(r->rms_train))
      what = "the RMS error", bad = r->rms_train;
    else if (r->n_holdout && !isfinite(r->rms_holdout0))
      what = "the held-out RMS error at the initial values",
      bad = r->rms_holdout0;
    else if (r->n_holdout && !isfinite(r->rms_holdout))
      what = "the held-out RMS error", bad = r->rms_holdout;
    else if (!isfinite(noise))
      what = "the noise estimate", bad = noise;
  }
  if (!what)
    return DM_OK;
  return dm_error_set(err, DM_ESOLVER,
                      "fit: %s%s%s%s is %g: the result is not finite, nothing "
                      "is written",
                      what, *name ? " '" : "", name, *name ? "'" : "", bad);
}

/* The fit's stage on stderr once it has run a second (cli_progress). */
static void fit_progress(void *user, const char *what) {
  cli_progress_update(user, 0, "fit: %s", what);
}

int cli_fit(int argc, char **argv) {
  cli_fit_args a;
  int rc = cli_fit_opts(argc, argv, fit_usage, &a);
  if (rc) {
    cli_fit_args_free(&a);
    return rc < 0 ? 0 : rc;
  }
  const char *dir = a.dir ? a.dir : "fit";
  dm_error err = {0};
  dm_study s;
  dm_fit_result r;
  rc = dm_study_load(a.model, a.data, a.n_data, a.sets, a.n_sets, &s, &err);
  if (rc) {
    cli_fit_args_free(&a);
    return cli_fail(&err);
  }
  dm_groups grp;
  cli_fit_groups(&a, &grp);
  if ((rc = dm_group_apply(&s, &grp, &err))) {
    dm_study_free(&s);
    cli_fit_args_free(&a);
    return cli_fail(&err);
  }
  if (a.holdout)
    dm_study_holdout_auto(&s);
  cli_progress prog;
  dm_fit_problem pb = {
      .model = s.model,
      .e = &s.e,
      .data = s.data,
      .n_data = s.n_data,
      .train = s.train,
      .sets = a.sets,
      .n_sets = a.n_sets,
      .threads = a.threads,
      .max_iter = a.max_iter,
      .predict = a.predict,
      .rtol = dm_study_rtol(&s),
      .starts = a.starts >= 0 ? a.starts : dm_fit_default_starts(s.e.n_free),
      .progress = a.quiet ? NULL : fit_progress,
      .progress_user = &prog,
      .dist = &cli_dist};
  if (cli_dist.rank != 0) { /* under mpirun: a share of rank 0's batches */
    rc = dm_fit_serve(&pb, &err);
    dm_study_free(&s);
    cli_fit_args_free(&a);
    return rc ? cli_fail(&err) : 0;
  }
  /* DIR and its two files checked before the fit: neither may be one of
   * the inputs just read (refitting DIR/fitted.yaml into DIR would replace
   * the model being fitted) */
  char path[4096];
  if (!(rc = cli_mkdir(dir, &err))) {
    snprintf(path, sizeof path, "%s/fit.json", dir);
    rc = dm_file_check_output(path, &err);
  }
  if (!rc) {
    snprintf(path, sizeof path, "%s/fitted.yaml", dir);
    rc = dm_file_check_output(path, &err);
  }
  if (!rc) {
    cli_progress_begin(&prog);
    rc = dm_fit_run(&pb, &r, &err);
    cli_progress_end(&prog);
  }
  if (!rc && cli_stop) { /* a fit stopped half way is no result */
    dm_fit_result_free(&r, s.n_data * s.e.n_compare);
    rc =
        dm_error_set(&err, DM_EINTR, "fit interrupted by %s; %s left as it was",
                     cli_signal_name((int)cli_stop), dir);
  }
  if (rc) {
    dm_study_free(&s);
    cli_fit_args_free(&a);
    return cli_fail(&err);
  }
  const char *u = s.e.n_compare == 1 ? s.e.compare[0].unit : "(scaled)";
  if ((rc = cli_fit_check_finite(&r, s.noise[0], &err))) {
    dm_fit_result_free(&r, s.n_data * s.e.n_compare);
    dm_study_free(&s);
    cli_fit_args_free(&a);
    return cli_fail(&err);
  }
  if (!a.quiet) {
    printf("fit: %s on %zu file%s, %zu samples (%zu held out)\n", a.model,
           s.n_data, s.n_data == 1 ? "" : "s", r.n_train + r.n_holdout,
           r.n_holdout);
    cli_fit_print(stdout, &r);
    printf("  RMS error: %.4g -> %.4g %s on the fitted data", r.rms_train0,
           r.rms_train, u);
    if (r.n_holdout)
      printf(", %.4g -> %.4g on held-out data", r.rms_holdout0, r.rms_holdout);
    printf("\n  noise (estimated from the data): %.4g %s; solver rtol %.3g "
           "from it%s\n",
           s.noise[0], u, dm_study_rtol(&s),
           dm_fit_user_rtol(a.sets, a.n_sets)
               ? " (--set solver.rtol overrides it)"
               : "");
    if (grp.n_groups > 1) {
      char words[2048];
      dm_group_words(&s, &grp, r.pred, s.noise[0], words, sizeof words);
      printf("  %s\n", words);
    }
    if (a.predict)
      printf("  a prediction: the model as given, only the sensor offsets "
             "fitted\n");
    else
      printf("  %d iterations, %ld simulations%s\n", r.iterations,
             r.simulations,
             r.converged ? "" : ", NOT converged (see the iteration limit)");
  }
  snprintf(path, sizeof path, "%s/fit.json", dir);
  rc = fit_write_json(path, &s, &r, &err);
  if (!rc) {
    snprintf(path, sizeof path, "%s/fitted.yaml", dir);
    rc = dm_fit_write_yaml(path, s.model, &s.e, &r, "the fitted model", &err);
  }
  if (!rc)
    rc = fit_write_traces(dir, &s, &r, &err);
  if (!rc && !a.quiet)
    printf("wrote %s/fit.json, %s/fitted.yaml and the traces %s/trace_K.csv\n",
           dir, dir, dir);
  dm_fit_result_free(&r, s.n_data * s.e.n_compare);
  dm_study_free(&s);
  cli_fit_args_free(&a);
  return rc ? cli_fail(&err) : 0;
}

#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "cli.h"
#include "cli_out.h"
#include "cli_progress.h"
#include "dm_file.h"
#include "dm_measured.h"
#include "dm_sim.h"

static const char run_usage[] =
    "usage: damper run MODEL.yaml [-o OUT.csv|OUT.mat] [--set comp.param=VALUE "
    "...] [--drive C.P=FILE:COLUMN ...] [--interp spline|smooth|linear]\n"
    "                  [--timeout T] [-q]\n"
    "\n"
    "Simulates the model from solver.t_start to solver.t_end and writes the\n"
    "model's outputs (every node and internal unknown if it lists none) at\n"
    "each output time as CSV: a 'time [s]' column, then one column per path\n"
    "with its unit ('dyno.F [N]'); or as a MATLAB file (OUT.mat).\n"
    "  -o OUT        output file, its format by its extension: .csv or .mat\n"
    "                (default: MODEL's name with .csv, here); '-' is CSV on\n"
    "                standard output (the summary then goes to stderr).\n"
    "                Refused: another extension (exit 1), a directory, a\n"
    "                file that is not a regular file, one of the model's\n"
    "                own input files (exit 6)\n"
    "  --set A.B=V   override parameter B of component A (or solver.KEY)\n"
    "                with a value such as '35 bar'; may be repeated\n"
    "  --drive C.P=FILE:COLUMN\n"
    "                drive input C.P (a signal parameter such as dyno.x, or\n"
    "                an input declared under inputs:) with a column of a\n"
    "                CSV file (its time column: time, t or Time, any case;\n"
    "                units from the header, e.g. 'x [mm]'), replacing what\n"
    "                the model gives it; the file must cover solver.t_start\n"
    "                .. t_end; may be repeated\n"
    "  --interp I    how --drive samples become a function of time: spline\n"
    "                (default: a measured motion's rate stays continuous),\n"
    "                smooth (a smoothing spline for noisy data) or linear\n"
    "  --timeout T   stop after T of wall-clock time (e.g. '10 s'), as\n"
    "                --set solver.max_wall_time=T; exit code 4\n"
    "  -q            no summary on stdout\n"
    "If the solver fails, the samples computed so far are still written and\n"
    "the exit code is 4; a run that fails before its first sample writes\n"
    "no file. Ctrl-C (SIGINT) or SIGTERM stops the run at the next step and\n"
    "writes the samples so far, exit code 130 or 143. A partial file ends\n"
    "with a comment line '# partial: ...' saying why.\n";

typedef struct run_out {
  size_t n;
  double *row; /* time + n values */
  double *first, *last;
  cli_out *w;
  double t_end;
  cli_progress pr; /* a line on stderr for a run longer than a second */
} run_out;

static int run_sample(void *user, double t, const double *values,
                      dm_error *err) {
  run_out *o = user;
  o->row[0] = t;
  memcpy(o->row + 1, values, o->n * sizeof *values);
  if (o->first[0] != o->first[0])
    memcpy(o->first, o->row, (o->n + 1) * sizeof *o->row);
  memcpy(o->last, o->row, (o->n + 1) * sizeof *o->row);
  cli_progress_update(&o->pr, 0, "t = %.4g of %.4g s", t, o->t_end);
  return cli_out_row(o->w, o->row, err);
}

static char *run_default_out(const char *model) {
  const char *base = strrchr(model, '/');
  base = base ? base + 1 : model;
  size_t l = strlen(base);
  const char *dot = strrchr(base, '.');
  if (dot)
    l = (size_t)(dot - base);
  char *out = malloc(l + 5);
  if (out) {
    memcpy(out, base, l);
    strcpy(out + l, ".csv");
  }
  return out;
}

int cli_run(int argc, char **argv) {
  const char *model = NULL, *out_path = NULL;
  const char **sets = calloc((size_t)argc, sizeof *sets);
  const char **drives = calloc((size_t)argc, sizeof *drives);
  size_t n_sets = 0, n_drives = 0;
  dm_sim_interp interp = DM_SIM_SPLINE;
  int quiet = 0;
  char timeout[256];
  if (!sets || !drives) {
    free(sets);
    free(drives);
    return DM_ENOMEM;
  }
  for (int i = 1; i < argc; i++) {
    if (cli_is_help(argv[i])) {
      fputs(run_usage, stdout);
      free(sets);
      free(drives);
      return 0;
    } else if (strcmp(argv[i], "-o") == 0 && i + 1 < argc) {
      out_path = argv[++i];
    } else if (strcmp(argv[i], "--set") == 0 && i + 1 < argc) {
      sets[n_sets++] = argv[++i];
    } else if (strncmp(argv[i], "--set=", 6) == 0) {
      sets[n_sets++] = argv[i] + 6;
    } else if (strcmp(argv[i], "--timeout") == 0 && i + 1 < argc) {
      snprintf(timeout, sizeof timeout, "solver.max_wall_time=%s", argv[++i]);
      sets[n_sets++] = timeout;
    } else if (strcmp(argv[i], "--drive") == 0 && i + 1 < argc) {
      drives[n_drives++] = argv[++i];
    } else if (strcmp(argv[i], "--interp") == 0 && i + 1 < argc) {
      const char *v = argv[++i];
      if (strcmp(v, "spline") == 0)
        interp = DM_SIM_SPLINE;
      else if (strcmp(v, "smooth") == 0)
        interp = DM_SIM_SMOOTH;
      else if (strcmp(v, "linear") == 0)
        interp = DM_SIM_LINEAR;
      else {
        fprintf(stderr,
                "damper run: --interp: '%s' is not spline, smooth or "
                "linear\n",
                v);
        free(sets);
        free(drives);
        return DM_EUSAGE;
      }
    } else if (strcmp(argv[i], "-q") == 0) {
      quiet = 1;
    } else if (argv[i][0] == '-' || model) {
      fprintf(stderr, "damper run: unexpected argument '%s'\n\n%s", argv[i],
              run_usage);
      free(sets);
      free(drives);
      return DM_EUSAGE;
    } else {
      model = argv[i];
    }
  }
  if (!model) {
    fputs(run_usage, stderr);
    free(sets);
    free(drives);
    return DM_EUSAGE;
  }
  /* --drive C.P=FILE:COLUMN, checked before the model is read */
  for (size_t k = 0; k < n_drives; k++) {
    const char *d = drives[k], *eq = strchr(d, '='),
               *colon = eq ? strrchr(eq, ':') : NULL;
    if (!eq || eq == d || !colon || colon == eq + 1 || !colon[1]) {
      fprintf(stderr,
              "damper run: --drive '%s' is not COMP.PARAM=FILE:COLUMN (e.g. "
              "dyno.x=dyno.csv:x)\n",
              d);
      free(sets);
      free(drives);
      return DM_EUSAGE;
    }
  }
  dm_error err = {0};
  dm_sim *sim = NULL;
  dm_sim_info mi = {0};
  const char **paths = NULL, **units = NULL;
  char *def_out = NULL;
  run_out ro = {0};
  size_t n_paths = 0;
  int rc = cli_sim_open(model, sets, n_sets, &sim, &err);
  for (size_t k = 0; !rc && k < n_drives; k++) {
    const char *d = drives[k], *eq = strchr(d, '='), *colon = strrchr(eq, ':');
    char input[CLI_MAX_PATH + 1], file[4096];
    snprintf(input, sizeof input, "%.*s", (int)(eq - d), d);
    snprintf(file, sizeof file, "%.*s", (int)(colon - eq - 1), eq + 1);
    if ((rc = dm_measured_drive(sim, input, file, colon + 1, interp, &err)))
      dm_error_prefix(&err, "--drive %s: ", input);
  }
  if (!rc) {
    dm_sim_get_info(sim, &mi, sizeof mi);
    rc = cli_sim_columns(sim, &paths, &units, &n_paths, &err);
  }
  if (!rc) {
    ro.n = n_paths;
    ro.row = calloc(3 * (n_paths + 1), sizeof *ro.row);
    if (!ro.row)
      rc = dm_error_set(&err, DM_ENOMEM, "out of memory");
  }
  if (!rc && !out_path && !(out_path = def_out = run_default_out(model)))
    rc = dm_error_set(&err, DM_ENOMEM, "out of memory");
  /* the output is checked before the integration (and against the files
   * the model read: the model, its bases, its CSV inputs) */
  int to_stdout = out_path && strcmp(out_path, "-") == 0;
  if (!rc && !to_stdout)
    rc = dm_file_check_output(out_path, &err);
  /* the format by the extension: an unknown one is a usage error */
  cli_out_format fmt = CLI_OUT_CSV;
  if (!rc)
    rc = cli_out_format_of(out_path, &fmt, &err);
  FILE *info = to_stdout ? stderr : stdout;
  if (!rc) {
    ro.first = ro.row + n_paths + 1;
    ro.last = ro.first + n_paths + 1;
    ro.first[0] = NAN;
    cli_out_info oi = {model, mi.model, mi.t_start, mi.t_end};
    rc = cli_out_open(&ro.w, to_stdout ? "standard output" : out_path,
                      to_stdout ? stdout : NULL, fmt, paths, units, n_paths,
                      &oi, &err);
  }
  dm_sim_stats st = {0};
  if (!rc) {
    struct timespec t0, t1;
    clock_gettime(CLOCK_MONOTONIC, &t0);
    ro.t_end = mi.t_end;
    cli_progress_begin(&ro.pr);
    rc = dm_sim_run(sim, NULL, 0, run_sample, &ro, &st, &err);
    cli_progress_update(&ro.pr, 1, "t = %.4g of %.4g s", st.t_reached,
                        mi.t_end);
    cli_progress_end(&ro.pr);
    clock_gettime(CLOCK_MONOTONIC, &t1);
    dm_error cerr = {0};
    /* The samples computed so far are kept even when the solver failed;
     * a run that computed none (initialization failed) writes no file,
     * and leaves an earlier one in place. */
    int crc = 0;
    if (rc && st.n_samples == 0) {
      cli_out_abort(ro.w);
      crc = -1;
    } else {
      if (rc) { /* the mark of a partial file, in the file itself */
        char note[512];
        const char *nl = strchr(err.msg, '\n');
        if (rc == DM_EINTR)
          snprintf(note, sizeof note,
                   "partial: interrupted by %s; %zu samples up to t = %.9g s "
                   "of t_end = %.9g s",
                   cli_signal_name((int)cli_stop), st.n_samples, st.t_reached,
                   mi.t_end);
        else
          snprintf(note, sizeof note,
                   "partial: the run failed; %zu samples up to t = %.9g s of "
                   "t_end = %.9g s; %.*s",
                   st.n_samples, st.t_reached, mi.t_end,
                   nl ? (int)(nl - err.msg) : (int)strlen(err.msg), err.msg);
        crc = cli_out_note(ro.w, note, &cerr);
      }
      if (crc)
        cli_out_abort(ro.w);
      else
        crc = cli_out_close(ro.w, &cerr);
    }
    if (crc > 0 && !rc) {
      rc = crc;
      err = cerr;
    } else if (rc && !crc) {
      size_t l = strlen(err.msg);
      snprintf(err.msg + l, sizeof err.msg - l,
               "\n  the %zu sample%s computed up to t = %.9g s %s in %s",
               st.n_samples, st.n_samples == 1 ? "" : "s", st.t_reached,
               st.n_samples == 1 ? "is" : "are",
               to_stdout ? "standard output" : out_path);
    }
    double wall = (double)(t1.tv_sec - t0.tv_sec) +
                  1e-9 * (double)(t1.tv_nsec - t0.tv_nsec);
    if (!quiet && !crc) {
      fprintf(info,
              "%s: %zu components, %zu nodes, %zu unknowns, %zu Jacobian "
              "nonzeros\n",
              mi.model, mi.n_components, mi.n_nodes, mi.n_unknowns, mi.nnz);
      fprintf(info,
              "solver: %s+%s, t = %g .. %g s, %ld steps, %ld residual and %ld "
              "Jacobian evaluations, %.3f s wall\n",
              mi.solver, mi.linsol, mi.t_start, st.t_reached, st.steps,
              st.res_evals, st.jac_evals, wall);
      if (st.n_samples > 0) {
        fprintf(info, "%-28s %14s %14s  %s\n", "output", "at start", "at end",
                "unit");
        for (size_t i = 0; i < n_paths && i < 20; i++)
          fprintf(info, "%-28s %14.6g %14.6g  %s\n", paths[i], ro.first[i + 1],
                  ro.last[i + 1], units[i]);
        if (n_paths > 20)
          fprintf(info, "... and %zu more columns\n", n_paths - 20);
      }
      fprintf(info, "wrote %zu rows x %zu columns to %s%s\n", st.n_samples,
              n_paths + 1, to_stdout ? "standard output" : out_path,
              rc == DM_EINTR ? " (partial: interrupted)"
              : rc           ? " (partial: the run failed)"
                             : "");
    }
  }
  if (rc)
    cli_fail(&err);
  free(paths);
  free(units);
  free(ro.row);
  free(def_out);
  free(sets);
  free(drives);
  dm_sim_close(sim);
  return rc;
}

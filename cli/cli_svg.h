/* Line plots as self-contained SVG (no external fonts, scripts or files)
 * and the report page around them, for sweep, bench, frf and diagnose. */
#ifndef DM_CLI_SVG_H
#define DM_CLI_SVG_H

#include <stddef.h>
#include <stdio.h>

#include "dm_file.h"

typedef struct svg_series {
  const double *x, *y;
  size_t n;
  const char *label;
  int markers; /* 1: a dot at each point; 2: dots only, no line (measured
                  points) */
  int dashed;  /* dashed line (e.g. the falling branch of a loop) */
  int color;   /* palette entry + 1; 0: the series' own position; -1:
                  black (measured data) */
} svg_series;

/* A plot's frame: its title, the axes' labels, its size in px, and
 * whether the x axis is logarithmic (frequencies: ticks at 1, 2, 5 or
 * every 1..9 of each decade; a point with x <= 0 is not drawn). */
typedef struct svg_axes {
  const char *title, *xlabel, *ylabel;
  int width, height;
  int log_x;
} svg_axes;

/* Writes one plot with axes, ticks, labels and a legend. Returns 0, or -1
 * on a write error. */
int svg_plot_axes(FILE *f, const svg_axes *ax, const svg_series *s,
                  size_t n_series);
/* The same on linear axes. */
int svg_plot(FILE *f, const char *title, const char *xlabel, const char *ylabel,
             const svg_series *s, size_t n_series, int width, int height);

/* The ticks of a logarithmic axis over [lo, hi] (decades, log10 of the
 * values): at most max values v[] (ascending, the values themselves) and
 * whether each is labelled; returns how many. Spans of up to 12 decades
 * get a grid line at 1..9 of each decade (labels at every one below one
 * decade, at 1, 2 and 5 below three, else at 1); wider spans a line per
 * decade or per few decades, each labelled. */
size_t svg_log_ticks(double lo, double hi, double *v, int *label, size_t max);

/* The plot's data as CSV, to re-plot it: one row per point, "series"
 * (the label; an unlabelled line continues the one before), "line" (the
 * series' position, 1-based), then x and y headed by the axis labels. */
int svg_plot_csv(FILE *f, const char *xlabel, const char *ylabel,
                 const svg_series *s, size_t n_series);

/* svg_plot_axes into a file of its own (PATH.svg) and its data beside it
 * (PATH.csv, svg_plot_csv: the values, never their logarithms), each
 * written atomically: 0 or DM_EIO. */
int svg_plot_file_axes(const char *path, const svg_axes *ax,
                       const svg_series *s, size_t n_series);
/* The same on linear axes. */
int svg_plot_file(const char *path, const char *title, const char *xlabel,
                  const char *ylabel, const svg_series *s, size_t n_series,
                  int width, int height);

/* DIR/report.html begun: a self-contained page titled "damper COMMAND:
 * SUBJECT" with the plots DIR/svgs[0..n-1] inline (a missing one is left
 * out), written to a temporary file (*h) renamed into place by
 * svg_report_close, so that an interrupted run leaves no half page. The
 * caller adds its table and ends with svg_report_close. NULL if it cannot
 * be written. */
FILE *svg_report_open(const char *dir, const char *command, const char *subject,
                      const char *const *svgs, size_t n, dm_file **h);
/* The plots DIR/svgs[0..n-1] inline at this point of the page, each in a
 * <div> (a missing one is left out): for a page whose plots come after
 * its text (the diagnosis). */
void svg_report_inline(FILE *f, const char *dir, const char *const *svgs,
                       size_t n);
/* The page's provenance (table id="provenance"): the model file, its
 * SHA-256, the parameters set on the command line (sets[0..n_sets-1] as
 * given) and the --over key if any, the damperlab version and the date
 * (SOURCE_DATE_EPOCH if set, else now; UTC). */
void svg_report_meta(FILE *f, const char *model, const char *const *sets,
                     size_t n_sets, const char *over_key);
/* Ends the page and renames it into place: 0, or DM_EIO. */
int svg_report_close(dm_file *h, FILE *f);

#endif

#include "cli_svg.h"

#include "cli.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

static const char *const svg_colors[] = {"#1f77b4", "#d62728", "#2ca02c",
                                         "#ff7f0e", "#9467bd", "#8c564b",
                                         "#e377c2", "#17becf"};

/* A "nice" tick step for a span: 1, 2 or 5 times a power of ten. */
static double svg_step(double span) {
  double raw = span / 6.0, p = pow(10.0, floor(log10(raw)));
  double m = raw / p;
  return (m < 1.5 ? 1.0 : m < 3.5 ? 2.0 : m < 7.5 ? 5.0 : 10.0) * p;
}

/* An axis range that can be drawn: finite, lo < hi, and wide enough that
 * lo + k step is distinct for every tick (a constant 1e20 N force, or values
 * equal to 15 digits, would otherwise give a zero step). */
static void svg_range(double *lo, double *hi) {
  double a = *lo, b = *hi;
  if (!(a <= b)) { /* no finite point */
    a = -1.0;
    b = 1.0;
  }
  double mag = fmax(fabs(a), fabs(b));
  if (!isfinite(b - a)) { /* -1e308 .. 1e308: the span overflows */
    a /= 4.0;
    b /= 4.0;
    mag /= 4.0;
  }
  if (!(b - a > 1e-9 * mag) || b - a < 1e-280) { /* 1e-280: steps stay normal */
    double mid = a / 2.0 + b / 2.0;
    double half = fmax(fabs(mid) * 1e-3, 1.0);
    a = mid - half;
    b = mid + half;
  }
  *lo = a;
  *hi = b;
}

/* A pixel coordinate, kept finite and near the plot (the points of a
 * series may lie far outside a clamped range). */
static double svg_px(double v) {
  return v != v ? 0.0 : fmin(fmax(v, -1e5), 1e5);
}

/* At most this many grid lines per axis, whatever the values. */
#define SVG_MAX_TICKS 40

int svg_plot(FILE *f, const char *title, const char *xlabel, const char *ylabel,
             const svg_series *s, size_t n_series, int width, int height) {
  double x0 = HUGE_VAL, x1 = -HUGE_VAL, y0 = HUGE_VAL, y1 = -HUGE_VAL;
  for (size_t k = 0; k < n_series; k++)
    for (size_t i = 0; i < s[k].n; i++) {
      if (!isfinite(s[k].x[i]) || !isfinite(s[k].y[i]))
        continue; /* not drawn */
      x0 = fmin(x0, s[k].x[i]);
      x1 = fmax(x1, s[k].x[i]);
      y0 = fmin(y0, s[k].y[i]);
      y1 = fmax(y1, s[k].y[i]);
    }
  svg_range(&x0, &x1);
  svg_range(&y0, &y1);
  const double L = 70, R = 20, T = 40, B = 50;
  const double pw = width - L - R, ph = height - T - B;
#define SX(v) svg_px(L + ((v)-x0) / (x1 - x0) * pw)
#define SY(v) svg_px(T + (y1 - (v)) / (y1 - y0) * ph)
  fprintf(f,
          "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%d\" "
          "height=\"%d\" viewBox=\"0 0 %d %d\" font-family=\"sans-serif\" "
          "font-size=\"12\">\n<rect width=\"100%%\" height=\"100%%\" "
          "fill=\"white\"/>\n<text x=\"%g\" y=\"22\" font-size=\"15\">",
          width, height, width, height, L);
  cli_xml_escape(f, title);
  fputs("</text>\n", f);
  /* ticks at first + k step, k counted (never v += step, which stops
   * advancing when step is below v's resolution) */
  double sx = svg_step(x1 - x0), sy = svg_step(y1 - y0);
  double fx = ceil(x0 / sx) * sx, fy = ceil(y0 / sy) * sy;
  for (int k = 0; k < SVG_MAX_TICKS; k++) {
    double v = fx + k * sx;
    /* near DBL_MAX a tick or the bound itself may overflow */
    if (!isfinite(v) || !(v - x1 <= 1e-9 * sx))
      break;
    fprintf(f,
            "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" "
            "stroke=\"#ddd\"/><text x=\"%.1f\" y=\"%.1f\" "
            "text-anchor=\"middle\">%g</text>\n",
            SX(v), T, SX(v), T + ph, SX(v), T + ph + 16,
            fabs(v) < 1e-12 * sx ? 0.0 : v);
  }
  for (int k = 0; k < SVG_MAX_TICKS; k++) {
    double v = fy + k * sy;
    if (!isfinite(v) || !(v - y1 <= 1e-9 * sy))
      break;
    fprintf(f,
            "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" "
            "stroke=\"#ddd\"/><text x=\"%.1f\" y=\"%.1f\" "
            "text-anchor=\"end\">%g</text>\n",
            L, SY(v), L + pw, SY(v), L - 6, SY(v) + 4,
            fabs(v) < 1e-12 * sy ? 0.0 : v);
  }
  fprintf(f,
          "<rect x=\"%g\" y=\"%g\" width=\"%g\" height=\"%g\" fill=\"none\" "
          "stroke=\"black\"/>\n<text x=\"%g\" y=\"%d\" "
          "text-anchor=\"middle\">",
          L, T, pw, ph, L + pw / 2, height - 12);
  cli_xml_escape(f, xlabel);
  fprintf(f,
          "</text>\n<text transform=\"translate(16 %g) rotate(-90)\" "
          "text-anchor=\"middle\">",
          T + ph / 2);
  cli_xml_escape(f, ylabel);
  fputs("</text>\n", f);
  size_t n_legend = 0; /* unlabelled series take no legend line */
  for (size_t k = 0; k < n_series; k++) {
    size_t ci = s[k].color > 0 ? (size_t)s[k].color - 1 : k;
    const char *c =
        s[k].color < 0
            ? "#000000"
            : svg_colors[ci % (sizeof svg_colors / sizeof *svg_colors)];
    if (s[k].markers != 2)
      fprintf(f,
              "<polyline class=\"series\" fill=\"none\" stroke=\"%s\" "
              "stroke-width=\"1.5\"%s points=\"",
              c, s[k].dashed ? " stroke-dasharray=\"6 4\"" : "");
    for (size_t i = 0, first = 1; s[k].markers != 2 && i < s[k].n; i++)
      if (isfinite(s[k].x[i]) && isfinite(s[k].y[i])) {
        fprintf(f, "%s%.1f,%.1f", first ? "" : " ", SX(s[k].x[i]),
                SY(s[k].y[i]));
        first = 0;
      }
    if (s[k].markers != 2)
      fputs("\"/>\n", f);
    for (size_t i = 0; s[k].markers && i < s[k].n; i++)
      if (isfinite(s[k].x[i]) && isfinite(s[k].y[i]))
        fprintf(f, "<circle cx=\"%.1f\" cy=\"%.1f\" r=\"3\" fill=\"%s\"/>\n",
                SX(s[k].x[i]), SY(s[k].y[i]), c);
    if (s[k].label) {
      fprintf(f, "<text x=\"%g\" y=\"%g\" fill=\"%s\">", L + 12,
              T + 16 + 15.0 * (double)n_legend++, c);
      cli_xml_escape(f, s[k].label);
      fputs("</text>\n", f);
    }
  }
#undef SX
#undef SY
  fputs("</svg>\n", f);
  return ferror(f) ? -1 : 0;
}

int svg_plot_file(const char *path, const char *title, const char *xlabel,
                  const char *ylabel, const svg_series *s, size_t n_series,
                  int width, int height) {
  dm_file *h;
  FILE *f;
  dm_error err;
  if (dm_file_open(&h, &f, path, &err))
    return DM_EIO;
  if (svg_plot(f, title, xlabel, ylabel, s, n_series, width, height)) {
    dm_file_abort(h);
    return DM_EIO;
  }
  return dm_file_commit(h, &err) ? DM_EIO : 0;
}

FILE *svg_report_open(const char *dir, const char *command, const char *subject,
                      const char *const *svgs, size_t n, dm_file **h) {
  char path[4096];
  snprintf(path, sizeof path, "%s/report.html", dir);
  FILE *f;
  dm_error err;
  if (dm_file_open(h, &f, path, &err))
    return NULL;
  fputs("<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>damper ",
        f);
  cli_xml_escape(f, command);
  fputs("</title></head>\n<body style=\"font-family:sans-serif\">\n<h1>damper ",
        f);
  cli_xml_escape(f, command);
  fputs(": ", f);
  cli_xml_escape(f, subject);
  fputs("</h1>\n", f);
  for (size_t k = 0; k < n; k++) {
    snprintf(path, sizeof path, "%s/%s", dir, svgs[k]);
    FILE *in = fopen(path, "r");
    if (!in)
      continue;
    fputs("<div>\n", f);
    char buf[4096];
    size_t got;
    while ((got = fread(buf, 1, sizeof buf, in)) > 0)
      fwrite(buf, 1, got, f);
    fclose(in);
    fputs("</div>\n", f);
  }
  return f;
}

int svg_report_close(dm_file *h, FILE *f) {
  fputs("</body></html>\n", f);
  dm_error err;
  return dm_file_commit(h, &err) ? DM_EIO : 0;
}

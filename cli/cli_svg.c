#include "cli_svg.h"

#include "cli.h"
#include "cli_sha256.h"
#include "dm_version.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

/* Ten colours (Tableau 10); past them the same colours in another line
 * style, so that no two series of a plot look alike up to 40. */
static const char *const svg_colors[] = {
    "#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd",
    "#8c564b", "#e377c2", "#17becf", "#bcbd22", "#7f7f7f"};
enum { SVG_NCOLORS = sizeof svg_colors / sizeof *svg_colors };
/* the line style of each round of the palette: solid, dotted, dash-dot,
 * long dashes */
static const char *const svg_styles[] = {NULL, "1.5 3", "9 3 2 3", "14 5"};
enum { SVG_NSTYLES = sizeof svg_styles / sizeof *svg_styles };

/* The colour and dash pattern of series s at position k: a dashed series
 * (a falling branch, a measured loop) is dashed "6 4" in the first round,
 * and in the later rounds keeps the round's pattern, paler. */
static void svg_look(const svg_series *s, size_t k, const char **color,
                     const char **dash, double *opacity) {
  size_t ci = s->color > 0 ? (size_t)s->color - 1 : k;
  const char *st = svg_styles[(ci / SVG_NCOLORS) % SVG_NSTYLES];
  *color = s->color < 0 ? "#000000" : svg_colors[ci % SVG_NCOLORS];
  *dash = st ? st : s->dashed ? "6 4" : NULL;
  *opacity = st && s->dashed ? 0.55 : 1.0;
}

/* The legend's width for these labels: about 7 px a character at 12 px
 * sans-serif, the line sample and the gaps, at most 420 px. */
static double svg_legend_width(const svg_series *s, size_t n) {
  size_t w = 0;
  for (size_t k = 0; k < n; k++)
    if (s[k].label && strlen(s[k].label) > w)
      w = strlen(s[k].label);
  return w ? fmin(44.0 + 7.0 * (double)w, 420.0) : 0.0;
}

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
/* ... and on a logarithmic axis (1..9 of up to 12 decades). */
#define SVG_MAX_LOG_TICKS 120

size_t svg_log_ticks(double lo, double hi, double *v, int *label, size_t max) {
  double span = hi - lo;
  if (!(span > 0) || !isfinite(span))
    return 0;
  /* wide spans: a line every `step` decades, at most about 12 */
  double step = span > 12 ? ceil(span / 12) : 1;
  int minor = span <= 12;
  size_t n = 0;
  for (double d = floor(lo / step) * step; d <= hi && n < max; d += step)
    for (int m = 1; m <= (minor ? 9 : 1) && n < max; m++) {
      double lv = d + log10((double)m);
      if (lv < lo - 1e-9 * span || lv > hi + 1e-9 * span)
        continue;
      v[n] = m * pow(10.0, d);
      label[n++] = m == 1 || span < 1 || (span < 3 && (m == 2 || m == 5));
    }
  return n;
}

/* The x a point is drawn at: its value, or its logarithm (NaN for x <= 0,
 * which a logarithmic axis cannot show). */
static double svg_xv(double x, int log_x) {
  return !log_x ? x : x > 0 ? log10(x) : NAN;
}

int svg_plot(FILE *f, const char *title, const char *xlabel, const char *ylabel,
             const svg_series *s, size_t n_series, int width, int height) {
  svg_axes ax = {title, xlabel, ylabel, width, height, 0};
  return svg_plot_axes(f, &ax, s, n_series);
}

int svg_plot_axes(FILE *f, const svg_axes *ax, const svg_series *s,
                  size_t n_series) {
  const char *title = ax->title, *xlabel = ax->xlabel, *ylabel = ax->ylabel;
  int width = ax->width, height = ax->height, lg = ax->log_x;
  double x0 = HUGE_VAL, x1 = -HUGE_VAL, y0 = HUGE_VAL, y1 = -HUGE_VAL;
  for (size_t k = 0; k < n_series; k++)
    for (size_t i = 0; i < s[k].n; i++) {
      double xv = svg_xv(s[k].x[i], lg);
      if (!isfinite(xv) || !isfinite(s[k].y[i]))
        continue; /* not drawn */
      x0 = fmin(x0, xv);
      x1 = fmax(x1, xv);
      y0 = fmin(y0, s[k].y[i]);
      y1 = fmax(y1, s[k].y[i]);
    }
  svg_range(&x0, &x1);
  svg_range(&y0, &y1);
  /* the legend in a column right of the plot, never over a curve; the
   * page grows downwards if it is longer than the plot is high */
  const double lw = svg_legend_width(s, n_series);
  size_t n_labels = 0;
  for (size_t k = 0; k < n_series; k++)
    n_labels += s[k].label != NULL;
  const double L = 70, R = 20 + lw, T = 40, B = 50;
  const double pw = fmax(width - L - 20, 100.0), ph = height - T - B;
  width = (int)(L + pw + R); /* the plot keeps its size, the page widens */
  if (T + 16.0 * (double)n_labels + 8 > height)
    height = (int)(T + 16.0 * (double)n_labels + 8);
#define SX(v) svg_px(L + (svg_xv(v, lg) - x0) / (x1 - x0) * pw)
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
  double lt[SVG_MAX_LOG_TICKS];
  int ll[SVG_MAX_LOG_TICKS];
  size_t nlt = lg ? svg_log_ticks(x0, x1, lt, ll, SVG_MAX_LOG_TICKS) : 0;
  for (size_t k = 0; k < nlt; k++) {
    fprintf(f,
            "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" "
            "stroke=\"%s\"/>",
            SX(lt[k]), T, SX(lt[k]), T + ph, ll[k] ? "#ddd" : "#eee");
    if (ll[k])
      fprintf(f,
              "<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"middle\">%g"
              "</text>",
              SX(lt[k]), T + ph + 16, lt[k]);
    fputc('\n', f);
  }
  for (int k = 0; !lg && k < SVG_MAX_TICKS; k++) {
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
          "stroke=\"black\"/>\n<text x=\"%g\" y=\"%g\" "
          "text-anchor=\"middle\">",
          L, T, pw, ph, L + pw / 2, T + ph + B - 12);
  cli_xml_escape(f, xlabel);
  fprintf(f,
          "</text>\n<text transform=\"translate(16 %g) rotate(-90)\" "
          "text-anchor=\"middle\">",
          T + ph / 2);
  cli_xml_escape(f, ylabel);
  fputs("</text>\n", f);
  size_t n_legend = 0; /* unlabelled series take no legend line */
  for (size_t k = 0; k < n_series; k++) {
    const char *c, *dash;
    double op;
    svg_look(&s[k], k, &c, &dash, &op);
    char style[64] = "";
    if (dash)
      snprintf(style, sizeof style, " stroke-dasharray=\"%s\"", dash);
    if (op < 1.0)
      snprintf(style + strlen(style), sizeof style - strlen(style),
               " stroke-opacity=\"%g\"", op);
    if (s[k].markers != 2)
      fprintf(f,
              "<polyline class=\"series\" fill=\"none\" stroke=\"%s\" "
              "stroke-width=\"1.5\"%s points=\"",
              c, style);
    for (size_t i = 0, first = 1; s[k].markers != 2 && i < s[k].n; i++)
      if (isfinite(svg_xv(s[k].x[i], lg)) && isfinite(s[k].y[i])) {
        fprintf(f, "%s%.1f,%.1f", first ? "" : " ", SX(s[k].x[i]),
                SY(s[k].y[i]));
        first = 0;
      }
    if (s[k].markers != 2)
      fputs("\"/>\n", f);
    for (size_t i = 0; s[k].markers && i < s[k].n; i++)
      if (isfinite(svg_xv(s[k].x[i], lg)) && isfinite(s[k].y[i]))
        fprintf(f, "<circle cx=\"%.1f\" cy=\"%.1f\" r=\"3\" fill=\"%s\"/>\n",
                SX(s[k].x[i]), SY(s[k].y[i]), c);
    if (s[k].label) {
      /* the entry: a sample of the line (or the dot) and the label */
      double ly = T + 8 + 16.0 * (double)n_legend++, lx = L + pw + 12;
      fputs("<g class=\"legend\">", f);
      if (s[k].markers != 2)
        fprintf(f,
                "<line x1=\"%g\" y1=\"%g\" x2=\"%g\" y2=\"%g\" "
                "stroke=\"%s\" stroke-width=\"1.5\"%s/>",
                lx, ly, lx + 24, ly, c, style);
      if (s[k].markers)
        fprintf(f, "<circle cx=\"%g\" cy=\"%g\" r=\"3\" fill=\"%s\"/>", lx + 12,
                ly, c);
      fprintf(f, "<text x=\"%g\" y=\"%g\">", lx + 30, ly + 4);
      cli_xml_escape(f, s[k].label);
      fputs("</text></g>\n", f);
    }
  }
#undef SX
#undef SY
  fputs("</svg>\n", f);
  return ferror(f) ? -1 : 0;
}

/* A CSV field: quoted if it holds a comma, a quote or a line break. */
static void svg_csv_field(FILE *f, const char *t) {
  if (!strpbrk(t, ",\"\r\n")) {
    fputs(t, f);
    return;
  }
  fputc('"', f);
  for (; *t; t++) {
    if (*t == '"')
      fputc('"', f);
    fputc(*t, f);
  }
  fputc('"', f);
}

int svg_plot_csv(FILE *f, const char *xlabel, const char *ylabel,
                 const svg_series *s, size_t n_series) {
  fputs("series,line,", f);
  svg_csv_field(f, xlabel);
  fputc(',', f);
  svg_csv_field(f, ylabel);
  fputc('\n', f);
  const char *name = "";
  for (size_t k = 0; k < n_series; k++) {
    if (s[k].label)
      name = s[k].label; /* an unlabelled line continues the one before */
    for (size_t i = 0; i < s[k].n; i++) {
      svg_csv_field(f, name);
      fprintf(f, ",%zu,%.10g,%.10g\n", k + 1, s[k].x[i], s[k].y[i]);
    }
  }
  return ferror(f) ? -1 : 0;
}

/* The plot (csv 0) or its data (csv 1) written atomically: 0 or DM_EIO. */
static int svg_write(const char *path, const svg_axes *ax, const svg_series *s,
                     size_t n_series, int csv) {
  dm_file *h;
  FILE *f;
  dm_error err;
  if (dm_file_open(&h, &f, path, &err))
    return DM_EIO;
  if (csv ? svg_plot_csv(f, ax->xlabel, ax->ylabel, s, n_series)
          : svg_plot_axes(f, ax, s, n_series)) {
    dm_file_abort(h);
    return DM_EIO;
  }
  return dm_file_commit(h, &err) ? DM_EIO : 0;
}

int svg_plot_file_axes(const char *path, const svg_axes *ax,
                       const svg_series *s, size_t n_series) {
  char csv[4096];
  size_t n = strlen(path);
  if (n < 4 || n >= sizeof csv || strcmp(path + n - 4, ".svg") != 0)
    return DM_EIO;
  memcpy(csv, path, n - 4);
  strcpy(csv + n - 4, ".csv");
  int rc = svg_write(path, ax, s, n_series, 0);
  return rc ? rc : svg_write(csv, ax, s, n_series, 1);
}

int svg_plot_file(const char *path, const char *title, const char *xlabel,
                  const char *ylabel, const svg_series *s, size_t n_series,
                  int width, int height) {
  svg_axes ax = {title, xlabel, ylabel, width, height, 0};
  return svg_plot_file_axes(path, &ax, s, n_series);
}

/* The report's date: SOURCE_DATE_EPOCH if set (reproducible outputs, as
 * reproducible builds use it), else now; UTC, ISO 8601. */
static void svg_date(char *buf, size_t size) {
  const char *e = getenv("SOURCE_DATE_EPOCH");
  char *end;
  long long sec = e ? strtoll(e, &end, 10) : 0;
  time_t t = e && *e && !*end && sec >= 0 ? (time_t)sec : time(NULL);
  struct tm tm;
  if (gmtime_r(&t, &tm))
    strftime(buf, size, "%Y-%m-%d %H:%M:%S UTC", &tm);
  else
    snprintf(buf, size, "unknown");
}

void svg_report_meta(FILE *f, const char *model, const char *const *sets,
                     size_t n_sets, const char *over_key) {
  char hex[65], date[64];
  svg_date(date, sizeof date);
  fputs("<table id=\"provenance\" border=\"1\" cellpadding=\"3\">\n"
        "<tr><th align=\"left\">model file</th><td>",
        f);
  cli_xml_escape(f, model);
  fputs("</td></tr>\n<tr><th align=\"left\">SHA-256</th><td><code>", f);
  fputs(cli_sha256_file(model, hex) ? "(cannot be read)" : hex, f);
  fputs("</code></td></tr>\n<tr><th align=\"left\">parameters set "
        "(--set)</th><td>",
        f);
  for (size_t k = 0; k < n_sets; k++) {
    fputs(k ? "<br>" : "", f);
    fputs("<code>", f);
    cli_xml_escape(f, sets[k]);
    fputs("</code>", f);
  }
  fputs(n_sets ? "" : "none: the model as written", f);
  if (over_key) {
    fputs("</td></tr>\n<tr><th align=\"left\">varied (--over)</th><td><code>",
          f);
    cli_xml_escape(f, over_key);
    fputs("</code>", f);
  }
  fprintf(f,
          "</td></tr>\n<tr><th align=\"left\">damperlab</th><td>%s</td></tr>"
          "\n<tr><th align=\"left\">date</th><td>%s</td></tr>\n</table>\n",
          dm_version(), date);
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
  svg_report_inline(f, dir, svgs, n);
  return f;
}

void svg_report_inline(FILE *f, const char *dir, const char *const *svgs,
                       size_t n) {
  for (size_t k = 0; k < n; k++) {
    char path[4096];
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
}

int svg_report_close(dm_file *h, FILE *f) {
  fputs("</body></html>\n", f);
  dm_error err;
  return dm_file_commit(h, &err) ? DM_EIO : 0;
}

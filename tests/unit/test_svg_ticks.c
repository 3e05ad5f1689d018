/* The SVG plots (cli_svg, used by sweep, bench and the diagnosis report)
 * end, stay small and hold no NaN for degenerate and extreme data: a
 * constant 1e20 (once an endless tick loop filling the disk), values equal
 * to 15 digits, a zero range at 0, +-1e308 (the span overflows), denormals,
 * non-finite points, no points at all. And the look of many series: no
 * two of 24 alike (ten colours, then line styles), the legend right of the
 * plot's frame and within the page, the data as CSV. The logarithmic x
 * axis (damper frf): its ticks, points spaced by their logarithm, points
 * at x <= 0 left out. */
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli_svg.h"
#include "dm_test.h"

static size_t svg_count(const char *s, const char *what) {
  size_t n = 0;
  for (const char *p = s; (p = strstr(p, what)); p++)
    n++;
  return n;
}

static void svg_case(const char *name, const double *x, const double *y,
                     size_t n) {
  char *buf = NULL;
  size_t len = 0;
  FILE *f = open_memstream(&buf, &len);
  svg_series s = {x, y, n, "series", 1, 0, 0};
  int rc = svg_plot(f, name, "x", "y", &s, 1, 720, 440);
  fclose(f);
  CHECK(rc == 0, "%s: svg_plot returned %d", name, rc);
  CHECK(len < 64 * 1024, "%s: %zu bytes", name, len);
  size_t lines = svg_count(buf, "<line ");
  CHECK(lines >= 2 && lines <= 80, "%s: %zu grid lines", name, lines);
  CHECK(!strstr(buf, "nan") && !strstr(buf, "inf"), "%s: NaN or inf in %s",
        name, buf);
  CHECK(strstr(buf, "</svg>\n") != NULL, "%s: not closed", name);
  free(buf);
}

/* The value of attribute `name="` in the element starting at p, or NAN. */
static double svg_attr(const char *p, const char *name) {
  const char *end = strchr(p, '>'), *a = strstr(p, name);
  return a && a < end ? atof(a + strlen(name)) : NAN;
}

static void test_looks(void) {
  enum { N = 24 };
  double x[2] = {0, 1}, y[N][2];
  svg_series s[N];
  char labels[N][16];
  for (int k = 0; k < N; k++) {
    y[k][0] = k;
    y[k][1] = k + 0.5;
    snprintf(labels[k], sizeof labels[k], "series %d", k + 1);
    s[k] = (svg_series){x, y[k], 2, k == 1 ? NULL : labels[k], 0, 0, 0};
  }
  char *buf = NULL;
  size_t len = 0;
  FILE *f = open_memstream(&buf, &len);
  CHECK(svg_plot(f, "looks", "x [m]", "y, raw [N]", s, N, 720, 300) == 0,
        "svg_plot");
  fclose(f);
  /* every polyline's colour and dash pattern: distinct */
  char looks[N][64];
  int n = 0;
  for (const char *p = buf; (p = strstr(p, "<polyline")) && n < N; p++, n++) {
    const char *c = strstr(p, "stroke=\""), *d = strstr(p, "dasharray=\"");
    const char *e = strchr(p, '>');
    snprintf(looks[n], sizeof looks[n], "%.7s %.12s", c + 8,
             d && d < e ? d + 11 : "solid");
    char *q = strchr(looks[n] + 8, '"');
    if (q)
      *q = '\0';
  }
  CHECK(n == N, "%d polylines", n);
  int same = 0;
  for (int a = 0; a < n; a++)
    for (int b = a + 1; b < n; b++)
      same += strcmp(looks[a], looks[b]) == 0;
  CHECK(same == 0, "%d pairs of series look alike (series 1: %s, 11: %s)", same,
        looks[0], looks[10]);
  CHECK(strncmp(looks[0], looks[10], 7) == 0 && strcmp(looks[0], looks[10]),
        "series 11 takes series 1's colour in another style: %s, %s", looks[0],
        looks[10]);
  /* the frame, then the legend: 23 entries, right of it, on the page */
  const char *fr = strstr(buf, "<rect x=");
  double right = svg_attr(fr, "x=\"") + svg_attr(fr, "width=\"");
  double height = svg_attr(buf, "height=\""), worst_x = INFINITY, low_y = 0;
  size_t entries = 0;
  for (const char *p = buf; (p = strstr(p, "<g class=\"legend\">")); p++) {
    const char *t = strstr(p, "<text");
    worst_x = fmin(worst_x, svg_attr(p, "x1=\""));
    low_y = fmax(low_y, svg_attr(t, "y=\""));
    entries++;
  }
  CHECK(entries == N - 1, "%zu legend entries", entries);
  CHECK(worst_x > right, "a legend entry at x = %g, inside the frame (to %g)",
        worst_x, right);
  CHECK(low_y < height, "the legend reaches y = %g, the page is %g high", low_y,
        height);
  free(buf);
  /* the CSV: a header, one row per point; the unlabelled line continues
   * the one before; a label with a comma quoted */
  buf = NULL;
  f = open_memstream(&buf, &len);
  CHECK(svg_plot_csv(f, "x [m]", "y, raw [N]", s, N) == 0, "svg_plot_csv");
  fclose(f);
  CHECK(svg_count(buf, "\n") == 2 * N + 1, "%zu lines", svg_count(buf, "\n"));
  CHECK(strncmp(buf, "series,line,x [m],\"y, raw [N]\"\n", 31) == 0, "%.40s",
        buf);
  CHECK(strstr(buf, "\nseries 1,2,0,1\nseries 1,2,1,1.5\n") != NULL,
        "the second line: %s", buf);
  free(buf);
}

/* The labelled ticks of svg_log_ticks over [a, b] as "v v v", and how
 * many ticks in all. */
static size_t log_labels(double a, double b, char *out, size_t size) {
  double v[200];
  int lab[200];
  size_t n = svg_log_ticks(log10(a), log10(b), v, lab, 200);
  out[0] = '\0';
  for (size_t k = 0; k < n; k++)
    if (lab[k])
      snprintf(out + strlen(out), size - strlen(out), "%s%g", out[0] ? " " : "",
               v[k]);
  return n;
}

/* The x coordinates of the first polyline's points, at most max. */
static size_t poly_x(const char *buf, double *x, size_t max) {
  const char *p = strstr(buf, "points=\"");
  size_t n = 0;
  for (p = p ? p + 8 : NULL; p && *p != '"' && n < max; n++) {
    char *end;
    x[n] = strtod(p, &end);
    p = end + strcspn(end, " \"");
    p += *p == ' ';
  }
  return n;
}

static void test_log_axis(void) {
  char got[512];
  size_t n = log_labels(0.5, 30, got, sizeof got);
  /* 0.5..0.9, 1..9, 10, 20, 30; labelled at 1, 2, 5 of each decade */
  CHECK(n == 17, "0.5..30: %zu ticks", n);
  CHECK(strcmp(got, "0.5 1 2 5 10 20") == 0, "0.5..30: labels %s", got);
  log_labels(2, 6, got, sizeof got);
  CHECK(strcmp(got, "2 3 4 5 6") == 0, "2..6: labels %s", got);
  n = log_labels(1e-3, 1e9, got, sizeof got);
  CHECK(n == 9 * 12 + 1, "12 decades: %zu ticks", n);
  CHECK(strcmp(got, "0.001 0.01 0.1 1 10 100 1000 10000 100000 1e+06 1e+07 "
                    "1e+08 1e+09") == 0,
        "12 decades: labels %s", got);
  n = log_labels(1e-300, 1e300, got, sizeof got);
  CHECK(n == 13 && strcmp(got, "1e-300 1e-250 1e-200 1e-150 1e-100 1e-50 1 "
                               "1e+50 1e+100 1e+150 1e+200 1e+250 1e+300") == 0,
        "600 decades: %zu ticks, labels %s", n, got);
  /* 1, 10, 100 evenly spaced across the frame (70 to 70 + 630 px); 0 and
   * -1 not drawn */
  double x[5] = {-1, 0, 1, 10, 100}, y[5] = {5, 4, 1, 2, 3}, px[8];
  svg_series s = {x, y, 5, NULL, 1, 0, 0}; /* no legend, no dot there */
  svg_axes ax = {"log", "f [Hz]", "y", 720, 300, 1};
  char *buf = NULL;
  size_t len = 0;
  FILE *f = open_memstream(&buf, &len);
  CHECK(svg_plot_axes(f, &ax, &s, 1) == 0, "svg_plot_axes");
  fclose(f);
  n = poly_x(buf, px, 8);
  CHECK(n == 3, "%zu points drawn of 1, 10, 100", n);
  CHECK(n == 3 && fabs(px[0] - 70) < 0.06 && fabs(px[1] - 385) < 0.06 &&
            fabs(px[2] - 700) < 0.06,
        "1, 10, 100 at x = %g, %g, %g", px[0], px[1], px[2]);
  CHECK(svg_count(buf, "<circle") == 3, "%zu dots", svg_count(buf, "<circle"));
  CHECK(strstr(buf, "text-anchor=\"middle\">10</text>") != NULL,
        "the decade 10 labelled");
  CHECK(!strstr(buf, "nan") && !strstr(buf, "inf"), "NaN or inf: %s", buf);
  free(buf);
  /* nothing positive: an empty plot, no NaN */
  double neg[3] = {-3, -2, 0};
  s = (svg_series){neg, y, 3, "s", 1, 0, 0};
  buf = NULL;
  f = open_memstream(&buf, &len);
  CHECK(svg_plot_axes(f, &ax, &s, 1) == 0, "svg_plot_axes, x <= 0");
  fclose(f);
  CHECK(!strstr(buf, "nan") && !strstr(buf, "inf") &&
            strstr(buf, "</svg>\n") != NULL,
        "x <= 0: %s", buf);
  free(buf);
}

int main(void) {
  test_looks();
  test_log_axis();
  double x[4] = {-0.3, -0.1, 0.1, 0.3};
  double y[4];
  for (int i = 0; i < 4; i++)
    y[i] = 1e20;
  svg_case("constant 1e20", x, y, 4);
  double near[4] = {1e20, nextafter(1e20, 2e20), 1e20, 1e20};
  svg_case("nearly equal 1e20", x, near, 4);
  double big[4] = {1e300, 1e300, 1e300, -1e300};
  svg_case("1e300 both signs", x, big, 4);
  double huge[4] = {-DBL_MAX, DBL_MAX, 0, 1};
  svg_case("span overflows", huge, huge, 4);
  double zero[4] = {0, 0, 0, 0};
  svg_case("zero range", zero, zero, 4);
  double tiny[4] = {DBL_TRUE_MIN, 2 * DBL_TRUE_MIN, 0, DBL_TRUE_MIN};
  svg_case("denormals", tiny, tiny, 4);
  double bad[4] = {NAN, 1, INFINITY, 2};
  svg_case("non-finite points", bad, bad, 4);
  svg_case("no points", x, y, 0);
  double ramp[4] = {1e20, 1e20 + 1e5, 1e20 + 2e5, 1e20 + 3e5};
  svg_case("1e20 plus a small ramp", ramp, ramp, 4);
  return dm_test_end();
}

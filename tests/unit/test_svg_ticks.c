/* The SVG plots (cli_svg, used by sweep, bench and the diagnosis report)
 * end, stay small and hold no NaN for degenerate and extreme data: a
 * constant 1e20 (once an endless tick loop filling the disk), values equal
 * to 15 digits, a zero range at 0, +-1e308 (the span overflows), denormals,
 * non-finite points, no points at all. */
#include <float.h>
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

int main(void) {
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

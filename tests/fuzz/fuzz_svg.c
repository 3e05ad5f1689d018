/* Fuzz target: the SVG plot writer (cli/cli_svg.c) and the HTML report
 * around it, with extreme and degenerate values: series of 0 to 64 points
 * of any doubles (NaN, infinities, denormals, 1e308, constant, nearly
 * equal values far from zero, a single point), any labels and titles
 * (markup characters, bytes of any value), any colour index, the plot
 * sizes the commands use and degenerate ones. The plot goes to memory;
 * the report to a private temp directory. Aborts when the plot fails,
 * is larger than 4 MB (ticks must be bounded), does not end with
 * </svg>, or holds "nan" or "inf" (a coordinate that no viewer draws),
 * and when the report cannot be written. A hang is a libFuzzer timeout. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli_svg.h"
#include "fuzz_tmp.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

typedef struct rd {
  const uint8_t *p;
  size_t n;
} rd;

static unsigned rd_byte(rd *r) {
  if (!r->n)
    return 0;
  r->n--;
  return *r->p++;
}

/* A value: from a table of awkward ones, near a base (nearly equal
 * values), or any 8 bytes. */
static double rd_double(rd *r, double base) {
  static const double pick[] = {0.0,
                                1.0,
                                -1.0,
                                1e20,
                                -1e20,
                                1e308,
                                -1e308,
                                5e-324,
                                1e-300,
                                HUGE_VAL,
                                -HUGE_VAL,
                                NAN,
                                0.02,
                                -0.3,
                                1e-9,
                                123.456,
                                1.7976931348623157e308};
  unsigned b = rd_byte(r);
  if (b < 0x80)
    return pick[b % (sizeof pick / sizeof *pick)];
  if (b < 0xe0)
    return base * (1.0 + (double)(b - 0x80) * 1e-17 * (double)rd_byte(r));
  double v = 0;
  unsigned char raw[sizeof v];
  for (size_t i = 0; i < sizeof raw; i++)
    raw[i] = (unsigned char)rd_byte(r);
  memcpy(&v, raw, sizeof v);
  return v;
}

static char *rd_text(rd *r) {
  size_t len = rd_byte(r) % 40;
  char *s = malloc(len + 1);
  if (!s)
    abort();
  for (size_t i = 0; i < len; i++) {
    unsigned c = rd_byte(r);
    /* no 'n': a label cannot spell the "nan" or "inf" looked for */
    s[i] = (char)(c == 0 ? '<' : c == 'n' ? '&' : c);
  }
  s[len] = '\0';
  return s;
}

/* The check of the output is not what is fuzzed: kept out of libFuzzer's
 * coverage tracing (which made the target ten times slower). */
#if defined(__clang__)
#define SVG_NO_COVERAGE __attribute__((no_sanitize("coverage")))
#else
#define SVG_NO_COVERAGE
#endif

/* Whether the output holds "nan", or "inf" other than as a whole tick
 * text ">inf<" / ">-inf<" when known (the open finding) is tolerated. */
SVG_NO_COVERAGE static int svg_bad_number(const char *buf, size_t len,
                                          int known) {
  for (size_t i = 0; i + 3 <= len; i++) {
    if (buf[i] == 'n' && buf[i + 1] == 'a' && buf[i + 2] == 'n')
      return 1;
    if (buf[i] == 'i' && buf[i + 1] == 'n' && buf[i + 2] == 'f' &&
        !(known && i > 0 &&
          (buf[i - 1] == '>' ||
           (buf[i - 1] == '-' && i > 1 && buf[i - 2] == '>')) &&
          i + 3 < len && buf[i + 3] == '<'))
      return 1;
  }
  return 0;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  static const int sizes[][2] = {{640, 400}, {720, 440}, {480, 320},
                                 {100, 100}, {90, 90},   {1, 1}};
  rd r = {data, size};
  unsigned head = rd_byte(&r);
  const int *wh = sizes[head % 6];
  size_t n_series = (head / 6) % 5;
  svg_series s[4];
  double *vals[4] = {NULL, NULL, NULL, NULL};
  char *labels[4] = {NULL, NULL, NULL, NULL};
  char *title = rd_text(&r), *xl = rd_text(&r), *yl = rd_text(&r);
  for (size_t k = 0; k < n_series; k++) {
    unsigned f = rd_byte(&r);
    size_t n = rd_byte(&r) % 65;
    vals[k] = malloc((2 * n + 1) * sizeof *vals[k]);
    if (!vals[k])
      abort();
    double bx = rd_double(&r, 1.0), by = rd_double(&r, 1.0);
    for (size_t i = 0; i < n; i++) {
      vals[k][i] = rd_double(&r, bx);
      vals[k][n + i] = rd_double(&r, by);
    }
    labels[k] = f & 1 ? rd_text(&r) : NULL;
    s[k] = (svg_series){.x = vals[k],
                        .y = vals[k] + n,
                        .n = n,
                        .label = labels[k],
                        .markers = (f >> 1) & 1,
                        .dashed = (f >> 2) & 1,
                        .color = (int)(f >> 3)};
  }
  char *buf = NULL;
  size_t len = 0;
  FILE *f = open_memstream(&buf, &len);
  if (!f)
    abort();
  /* a logarithmic x axis too (damper frf) */
  svg_axes ax = {title, xl, yl, wh[0], wh[1], (int)(head / 30) & 1};
  int rc = svg_plot_axes(f, &ax, s, n_series);
  if (fclose(f) != 0 || rc != 0)
    abort();
  if (len > (4u << 20) || len < 7 || strcmp(buf + len - 7, "</svg>\n") != 0)
    abort();
  if (svg_bad_number(buf, len, 0))
    abort();
  /* every fourth input also as a report page with the plot inline */
  if (head % 4 == 0) {
    static char dir[128];
    static const char *plot;
    if (!plot) {
      /* registered so that the cleanup at exit removes them */
      if (!(plot = fuzz_tmp_path("p.svg")) || !fuzz_tmp_path("report.html"))
        abort();
      snprintf(dir, sizeof dir, "%.*s", (int)(strrchr(plot, '/') - plot), plot);
    }
    if (svg_plot_file_axes(plot, &ax, s, n_series))
      abort();
    const char *svgs[] = {"p.svg", "missing.svg"};
    dm_file *h = NULL;
    FILE *rep = svg_report_open(dir, title, xl, svgs, 2, &h);
    if (!rep)
      abort();
    fputs("<p>table</p>\n", rep);
    if (svg_report_close(h, rep))
      abort();
  }
  free(buf);
  for (size_t k = 0; k < 4; k++) {
    free(vals[k]);
    free(labels[k]);
  }
  free(title);
  free(xl);
  free(yl);
  return 0;
}

#include "cli_args.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dm_units.h"

/* A value as a message may quote it: at most 40 characters. */
#define ARGS_QUOTE(s)                                                          \
  (strlen(s) > 40 ? 40 : (int)strlen(s)), (s), (strlen(s) > 40 ? "..." : "")

static char *args_trim(char *s) {
  while (*s == ' ' || *s == '\t')
    s++;
  size_t n = strlen(s);
  while (n > 0 && (s[n - 1] == ' ' || s[n - 1] == '\t'))
    s[--n] = '\0';
  return s;
}

/* The length of the decimal number at the start of s ([+-] digits [.
 * digits] [e [+-] digits], at least one digit before the exponent), or 0
 * when s does not start with one. */
static size_t args_number_len(const char *s) {
  size_t i = 0, digits = 0;
  if (s[i] == '+' || s[i] == '-')
    i++;
  while (isdigit((unsigned char)s[i]))
    i++, digits++;
  if (s[i] == '.') {
    i++;
    while (isdigit((unsigned char)s[i]))
      i++, digits++;
  }
  if (!digits)
    return 0;
  if (s[i] == 'e' || s[i] == 'E') {
    size_t j = i + 1;
    if (s[j] == '+' || s[j] == '-')
      j++;
    if (isdigit((unsigned char)s[j])) {
      while (isdigit((unsigned char)s[j]))
        j++;
      i = j;
    }
  }
  return i;
}

/* Splits text at commas into a private copy: *copy (free it), *toks (free
 * it) and *n trimmed tokens. Empty tokens are kept (the caller refuses
 * them by position). */
static int args_split(const char *opt, const char *text, char **copy,
                      char ***toks, size_t *n, dm_error *err) {
  *copy = NULL;
  *toks = NULL;
  *n = 0;
  size_t commas = 0;
  for (const char *c = text; *c; c++)
    commas += *c == ',';
  if (commas >= CLI_MAX_LIST)
    return dm_error_set(err, DM_EUSAGE, "%s: more than %d values", opt,
                        CLI_MAX_LIST);
  if (!(*copy = strdup(text)) ||
      !(*toks = malloc((commas + 1) * sizeof **toks))) {
    free(*copy);
    *copy = NULL;
    return dm_error_set(err, DM_ENOMEM, "out of memory");
  }
  char *s = *copy;
  for (;;) {
    char *comma = strchr(s, ',');
    if (comma)
      *comma = '\0';
    (*toks)[(*n)++] = args_trim(s);
    if (!comma)
      break;
    s = comma + 1;
  }
  return DM_OK;
}

static void args_free_split(char *copy, char **toks) {
  free(copy);
  free(toks);
}

void cli_display_unit(const char *text, const char *si_unit, const char *dflt,
                      char *unit, size_t size, double *scale) {
  const char *u = NULL;
  for (const char *p = text ? text : ""; *p; p++)
    if ((isalpha((unsigned char)*p) || *p == '%') &&
        (p == text || isspace((unsigned char)p[-1]) ||
         isdigit((unsigned char)p[-1]) || p[-1] == '.'))
      u = p; /* the last word that starts after a number or a space */
  char buf[64] = "";
  if (u) {
    size_t n = strcspn(u, ", \t");
    if (n < sizeof buf)
      memcpy(buf, u, n), buf[n] = '\0';
  }
  double off;
  dm_error err;
  if (!buf[0] || dm_units_factor(buf, si_unit, scale, &off, &err) || off != 0)
    snprintf(buf, sizeof buf, "%s", dflt);
  if (dm_units_factor(buf, si_unit, scale, &off, &err))
    *scale = 1.0;
  snprintf(unit, size, "%s", buf);
}

int cli_numbers_parse(const char *opt, const char *text, const char *unit,
                      double bare_max, const char *example, double **out,
                      size_t *n, dm_error *err) {
  *out = NULL;
  *n = 0;
  char *copy, **toks;
  size_t nt;
  int rc = args_split(opt, text, &copy, &toks, &nt, err);
  if (rc)
    return rc;
  if (nt == 1 && !*toks[0]) {
    args_free_split(copy, toks);
    return dm_error_set(err, DM_EUSAGE, "%s: no values", opt);
  }
  /* The unit of the last value serves the values that have none. */
  const char *list_unit = "";
  size_t last = args_number_len(toks[nt - 1]);
  if (last)
    list_unit = toks[nt - 1] + last; /* may be "", spaces skipped below */
  double *v = malloc(nt * sizeof *v);
  if (!v) {
    args_free_split(copy, toks);
    return dm_error_set(err, DM_ENOMEM, "out of memory");
  }
  for (size_t i = 0; i < nt && !rc; i++) {
    const char *tok = toks[i];
    size_t len = args_number_len(tok);
    if (!*tok) {
      rc = dm_error_set(err, DM_EUSAGE, "%s: value %zu of %zu is empty", opt,
                        i + 1, nt);
      break;
    }
    if (!len) {
      rc = dm_error_set(err, DM_EUSAGE,
                        "%s: '%.*s%s' is not a number (NaN and infinity are "
                        "refused)",
                        opt, ARGS_QUOTE(tok));
      break;
    }
    const char *own = tok + len;
    while (*own == ' ' || *own == '\t')
      own++;
    const char *u = *own ? own : list_unit;
    while (*u == ' ' || *u == '\t')
      u++;
    size_t qlen = len + 1 + strlen(u) + 1;
    char *q = malloc(qlen);
    if (!q) {
      rc = dm_error_set(err, DM_ENOMEM, "out of memory");
      break;
    }
    snprintf(q, qlen, "%.*s%s%s", (int)len, tok, *u ? " " : "", u);
    dm_error e = {0};
    if (dm_units_convert(q, unit, &v[i], &e)) {
      rc = dm_error_set(err, DM_EUSAGE, "%s: value %zu of %zu: %s", opt, i + 1,
                        nt, e.msg);
    } else if (!isfinite(v[i])) {
      rc = dm_error_set(err, DM_EUSAGE, "%s: '%.*s%s' is not finite", opt,
                        ARGS_QUOTE(tok));
    } else if (!*u && bare_max < 0) {
      rc = dm_error_set(err, DM_EUSAGE,
                        "%s: '%.*s%s' has no unit; give one, e.g. '%s'", opt,
                        ARGS_QUOTE(tok), example);
    } else if (!*u && bare_max > 0 && fabs(v[i]) > bare_max) {
      rc = dm_error_set(err, DM_EUSAGE,
                        "%s: '%.*s%s' has no unit: a bare number is %s, and "
                        "%g %s is more than the %g %s that is plausible; "
                        "give a unit, e.g. '%s'",
                        opt, ARGS_QUOTE(tok), unit, v[i], unit, bare_max, unit,
                        example);
    }
    free(q);
  }
  args_free_split(copy, toks);
  if (rc) {
    free(v);
    return rc;
  }
  *out = v;
  *n = nt;
  return DM_OK;
}

int cli_over_parse(const char *opt, const char *text, char **key, char ***vals,
                   size_t *n, dm_error *err) {
  *key = NULL;
  *vals = NULL;
  *n = 0;
  const char *eq = strchr(text, '=');
  if (!eq || eq == text)
    return dm_error_set(err, DM_EUSAGE, "%s wants COMP.PARAM=V1,V2,...", opt);
  size_t klen = (size_t)(eq - text);
  if (klen > CLI_MAX_PATH)
    return dm_error_set(err, DM_EUSAGE,
                        "%s: COMP.PARAM longer than %d characters", opt,
                        CLI_MAX_PATH);
  char *copy, **toks;
  size_t nt;
  int rc = args_split(opt, eq + 1, &copy, &toks, &nt, err);
  if (rc)
    return rc;
  char *k = malloc(klen + 1);
  if (!k) {
    args_free_split(copy, toks);
    return dm_error_set(err, DM_ENOMEM, "out of memory");
  }
  memcpy(k, text, klen);
  k[klen] = '\0';
  if (nt == 1 && !*toks[0])
    rc = dm_error_set(err, DM_EUSAGE, "%s %s: no values", opt, k);
  for (size_t i = 0; i < nt && !rc; i++) {
    if (!*toks[i])
      rc = dm_error_set(err, DM_EUSAGE, "%s %s: value %zu of %zu is empty", opt,
                        k, i + 1, nt);
    else if (strlen(toks[i]) > CLI_MAX_OVER_VALUE)
      rc = dm_error_set(err, DM_EUSAGE,
                        "%s %s: value %zu is longer than %d characters", opt, k,
                        i + 1, CLI_MAX_OVER_VALUE);
  }
  if (rc) {
    free(k);
    args_free_split(copy, toks);
    return rc;
  }
  /* One block: the pointers, then the text they point into. */
  size_t tlen = strlen(eq + 1) + 1;
  char **block = malloc(nt * sizeof *block + tlen);
  if (!block) {
    free(k);
    args_free_split(copy, toks);
    return dm_error_set(err, DM_ENOMEM, "out of memory");
  }
  char *text_copy = (char *)(block + nt);
  memcpy(text_copy, copy, tlen);
  for (size_t i = 0; i < nt; i++)
    block[i] = text_copy + (toks[i] - copy);
  args_free_split(copy, toks);
  *key = k;
  *vals = block;
  *n = nt;
  return DM_OK;
}

int cli_count_parse(const char *opt, const char *text, long min, long max,
                    long *out, dm_error *err) {
  char *end;
  errno = 0;
  long v = strtol(text, &end, 10);
  if (!*text || *end || end == text || errno == ERANGE || v < min || v > max ||
      !(isdigit((unsigned char)text[0]) ||
        (text[0] == '-' && isdigit((unsigned char)text[1]))))
    return dm_error_set(err, DM_EUSAGE,
                        "%s: '%.*s%s' is not a whole number in [%ld, %ld]", opt,
                        ARGS_QUOTE(text), min, max);
  *out = v;
  return DM_OK;
}

int cli_jobs_parse(int argc, char *const *argv, int *i, long *jobs,
                   dm_error *err) {
  const char *a = argv[*i], *opt, *text;
  if (strcmp(a, "--jobs") == 0 || strcmp(a, "-j") == 0) {
    opt = a;
    if (*i + 1 >= argc) {
      dm_error_set(err, DM_EUSAGE,
                   "%s: missing its value, a whole number in [1, %d]", opt,
                   CLI_MAX_JOBS);
      return -1;
    }
    text = argv[++*i];
  } else if (strncmp(a, "-j", 2) == 0) {
    opt = "-j";
    text = a + 2;
  } else
    return 0;
  if (cli_count_parse(opt, text, 1, CLI_MAX_JOBS, jobs, err))
    return -1;
  return 1;
}

int cli_path_parse(const char *opt, const char *text, dm_error *err) {
  const char *dot = strchr(text, '.');
  if (strlen(text) > CLI_MAX_PATH)
    return dm_error_set(err, DM_EUSAGE, "%s: longer than %d characters", opt,
                        CLI_MAX_PATH);
  size_t len = strlen(text);
  if (!dot || dot == text || text[len - 1] == '.')
    return dm_error_set(err, DM_EUSAGE, "%s: '%.*s%s' is not COMP.NAME", opt,
                        ARGS_QUOTE(text));
  return DM_OK;
}

void cli_values_print(FILE *f, const char *label, const double *v, size_t n,
                      double scale, const char *unit) {
  fprintf(f, "%s:", label);
  for (size_t i = 0; i < n; i++)
    fprintf(f, "%s %g", i ? "," : "", v[i] * scale);
  fprintf(f, " %s\n", unit);
}

int cli_quantity_parse(const char *opt, const char *text, const char *unit,
                       double bare_max, const char *example, double *out,
                       dm_error *err) {
  double *v;
  size_t n;
  int rc = cli_numbers_parse(opt, text, unit, bare_max, example, &v, &n, err);
  if (rc)
    return rc;
  if (n != 1)
    rc = dm_error_set(err, DM_EUSAGE, "%s: one value, not a list of %zu", opt,
                      n);
  else
    *out = v[0];
  free(v);
  return rc;
}

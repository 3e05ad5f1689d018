#include <string.h>

#include "cli.h"

static const char list_usage[] =
    "usage: damper list [TYPE]\n"
    "\n"
    "Without TYPE: every component type with a one-line description.\n"
    "With TYPE: its ports, parameters (unit, default, range), internal\n"
    "unknowns and outputs, generated from the component tables.\n";

/* The first sentence of a doc string ("." followed by a space or the end),
 * shortened at a word boundary if long. */
static void list_first_line(const char *s, char *buf, size_t len) {
  size_t n = 0;
  while (s[n] && s[n] != '\n' &&
         !(s[n] == '.' && (s[n + 1] == ' ' || !s[n + 1])))
    n++;
  if (n >= len) {
    n = len - 4;
    while (n > 0 && s[n] != ' ')
      n--;
    memcpy(buf, s, n);
    strcpy(buf + n, "...");
    return;
  }
  memcpy(buf, s, n);
  buf[n] = '\0';
}

static void list_range(const dm_param_def *p, char *buf, size_t len) {
  char lo[24], hi[24];
  if (isinf(p->min))
    snprintf(lo, sizeof lo, "-inf");
  else
    snprintf(lo, sizeof lo, "%g", p->min);
  if (isinf(p->max))
    snprintf(hi, sizeof hi, "inf");
  else
    snprintf(hi, sizeof hi, "%g", p->max);
  snprintf(buf, len, "%s%s, %s]", (p->flags & DM_PARAM_MIN_OPEN) ? "(" : "[",
           lo, hi);
}

static void list_type(const dm_component_type *t) {
  printf("%s\n  %s\n\nports:\n", t->name, t->doc ? t->doc : "");
  for (size_t i = 0; i < t->n_ports; i++) {
    const dm_port_def *p = &t->ports[i];
    printf("  %-10s %-13s %s%s%s\n", p->name, dm_domain_get(p->domain)->name,
           p->doc ? p->doc : "", (p->flags & DM_PORT_STATE) ? " [state]" : "",
           (p->flags & DM_PORT_PRESCRIBES) ? " [prescribes]" : "");
  }
  if (t->n_params) {
    printf("\nparameters:\n  %-10s %-10s %-12s %-18s %s\n", "name", "unit",
           "default", "range", "description");
    for (size_t i = 0; i < t->n_params; i++) {
      const dm_param_def *p = &t->params[i];
      char def[32], range[80];
      if (p->kind == DM_PARAM_TEXT || (p->flags & DM_PARAM_REQUIRED))
        snprintf(def, sizeof def, "required");
      else
        snprintf(def, sizeof def, "%g", p->def);
      if (p->kind == DM_PARAM_TEXT)
        snprintf(range, sizeof range, "text");
      else
        list_range(p, range, sizeof range);
      printf("  %-10s %-10s %-12s %-18s %s%s\n", p->name,
             p->kind == DM_PARAM_TEXT ? "-" : p->unit, def, range,
             p->kind == DM_PARAM_SIGNAL ? "(input) " : "", p->doc);
    }
  }
  if (t->n_vars) {
    printf("\ninternal unknowns:\n  %-10s %-10s %-12s %-9s %s\n", "name",
           "unit", "kind", "nominal", "description");
    for (size_t i = 0; i < t->n_vars; i++)
      printf("  %-10s %-10s %-12s %-9g %s\n", t->vars[i].name, t->vars[i].unit,
             t->vars[i].differential ? "differential" : "algebraic",
             t->vars[i].nominal, t->vars[i].doc ? t->vars[i].doc : "");
  }
  if (t->n_outputs) {
    printf("\noutputs:\n");
    for (size_t i = 0; i < t->n_outputs; i++)
      printf("  %-10s %-10s %s\n", t->outputs[i].name, t->outputs[i].unit,
             t->outputs[i].doc ? t->outputs[i].doc : "");
  }
  printf("\njacobian: %s\n", t->jacobian ? "analytic" : "finite differences");
}

int cli_list(int argc, char **argv) {
  const char *which = NULL;
  for (int i = 1; i < argc; i++) {
    if (cli_is_help(argv[i])) {
      fputs(list_usage, stdout);
      return 0;
    }
    if (which || argv[i][0] == '-') {
      fprintf(stderr, "damper list: unexpected argument '%s'\n\n%s", argv[i],
              list_usage);
      return DM_EUSAGE;
    }
    which = argv[i];
  }
  dm_error err = {0};
  dm_registry *reg;
  int rc = cli_registry(&reg, &err);
  if (rc) {
    dm_registry_free(reg);
    return cli_fail(&err);
  }
  if (which) {
    const dm_component_type *t = dm_registry_find(reg, which);
    if (!t) {
      const char *s = dm_registry_suggest(reg, which);
      if (s)
        dm_error_set(&err, DM_EINPUT,
                     "unknown component type '%s' (did you mean '%s'?)", which,
                     s);
      else
        dm_error_set(&err, DM_EINPUT,
                     "unknown component type '%s' (see 'damper list')", which);
      dm_registry_free(reg);
      return cli_fail(&err);
    }
    list_type(t);
  } else {
    for (size_t i = 0; i < dm_registry_count(reg); i++) {
      const dm_component_type *t = dm_registry_at(reg, i);
      char line[120];
      list_first_line(t->doc ? t->doc : "", line, sizeof line);
      printf("%-22s %s\n", t->name, line);
    }
  }
  dm_registry_free(reg);
  return 0;
}

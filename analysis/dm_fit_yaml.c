/* The fitted model as YAML (dm_fit_write_yaml). */
#include <string.h>

#include "dm_file.h"
#include "dm_fit.h"

int dm_fit_write_yaml(const char *path, const char *model,
                      const dm_experiment *e, const dm_fit_result *res,
                      const char *note, dm_error *err) {
  dm_file *h;
  FILE *f;
  int rc = dm_file_open(&h, &f, path, err);
  if (rc)
    return rc;
  if (note)
    fprintf(f, "# %s\n", note);
  fprintf(f, "# Values in SI units. Written by damper; extends the model "
             "it was fitted on.\n");
  for (size_t k = e->n_free; k < res->n_par; k++)
    fprintf(f, "# sensor %s = %.6g %s (not part of the model)\n", res->names[k],
            res->value[k], res->units[k]);
  /* the model as seen from the written file (`extends:` is resolved
   * relative to the file holding it, not to the working directory) */
  char rel[4096];
  if ((rc = dm_file_relative(model, path, rel, sizeof rel, err))) {
    dm_file_abort(h);
    return rc;
  }
  fprintf(f, "extends: \"");
  for (const char *s = rel; *s; s++)
    fprintf(f, (*s == '"' || *s == '\\') ? "\\%c" : "%c", *s);
  fprintf(f, "\"\ncomponents:\n");
  /* one mapping per component, in the order the targets first name it */
  for (size_t k = 0; k < e->n_free; k++)
    for (size_t t = 0; t < e->free[k].n_targets; t++) {
      const char *tg = e->free[k].targets[t], *dot = strrchr(tg, '.');
      size_t len = (size_t)(dot - tg);
      int seen = 0;
      for (size_t k2 = 0; k2 <= k && !seen; k2++)
        for (size_t t2 = 0; t2 < e->free[k2].n_targets; t2++) {
          if (k2 == k && t2 == t)
            break;
          const char *o = e->free[k2].targets[t2];
          if (strncmp(o, tg, len) == 0 && o[len] == '.' &&
              !strchr(o + len + 1, '.'))
            seen = 1;
        }
      if (seen)
        continue;
      fprintf(f, "  %.*s:\n", (int)len, tg);
      for (size_t k2 = 0; k2 < e->n_free; k2++)
        for (size_t t2 = 0; t2 < e->free[k2].n_targets; t2++) {
          const char *o = e->free[k2].targets[t2];
          if (strncmp(o, tg, len) == 0 && o[len] == '.' &&
              !strchr(o + len + 1, '.'))
            fprintf(f, "    %s: %.10g  # +/- %.3g (fit '%s')\n", o + len + 1,
                    res->value[k2], res->stderr_[k2], e->free[k2].name);
        }
    }
  if (!e->n_free)
    fprintf(f, "  {}\n");
  /* the fit section's starts at the fitted values (the bounds merge from
   * the model): refitting starts at the optimum, and `fit --max-iter 0`
   * predicts with the fitted model, not with the base's initial values.
   * %.17g keeps a value on its bound inside [min, max]. */
  if (e->n_free)
    fprintf(f, "fit:\n");
  for (size_t k = 0; k < e->n_free; k++)
    fprintf(f, "  \"%s\": {initial: %.17g}\n", e->free[k].name, res->value[k]);
  return dm_file_commit(h, err);
}

#include "dm_group.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int group_copy(dm_fit_param *dst, const dm_fit_param *src,
                      const char *gname, size_t g) {
  *dst = *src;
  size_t n = strlen(src->name) + strlen(gname) + 3;
  if (!(dst->name = malloc(n)))
    return 0;
  snprintf(dst->name, n, "%s[%s]", src->name, gname);
  for (size_t t = 0; t < src->n_targets; t++)
    dst->targets[t] = NULL;
  for (size_t t = 0; t < src->n_targets; t++)
    if (!(dst->targets[t] = strdup(src->targets[t])))
      return 0;
  dst->group1 = g + 1;
  return 1;
}

static void group_free_param(dm_fit_param *f) {
  free(f->name);
  for (size_t t = 0; t < f->n_targets; t++)
    free(f->targets[t]);
}

int dm_group_apply(dm_study *s, const dm_groups *g, dm_error *err) {
  if (!g || g->n_groups < 2)
    return DM_OK;
  for (size_t f = 0; f < s->n_data; f++)
    s->data[f].group = g->of_file[f];
  dm_experiment *e = &s->e;
  for (size_t i = 0; i < g->n_per; i++) {
    for (size_t j = 0; j < i; j++)
      if (strcmp(g->per[i], g->per[j]) == 0)
        return dm_error_set(err, DM_EUSAGE, "--per-group '%s' is given twice",
                            g->per[i]);
    size_t k = 0;
    while (k < e->n_free &&
           (e->free[k].group1 || strcmp(e->free[k].name, g->per[i])))
      k++;
    if (k == e->n_free)
      return dm_error_set(err, DM_EUSAGE,
                          "--per-group '%s': %s has no such parameter under "
                          "'fit:'",
                          g->per[i], s->model);
    dm_fit_param *nf = calloc(e->n_free + g->n_groups - 1, sizeof *nf),
                 orig = e->free[k];
    if (!nf)
      return dm_error_set(err, DM_ENOMEM, "out of memory");
    size_t m = 0;
    for (size_t j = 0; j < e->n_free; j++)
      if (j != k)
        nf[m++] = e->free[j];
    for (size_t q = 0; q < g->n_groups; q++)
      if (!group_copy(&nf[m++], &orig, g->names[q], q)) {
        for (size_t r = e->n_free - 1; r < m; r++)
          group_free_param(&nf[r]);
        free(nf);
        return dm_error_set(err, DM_ENOMEM, "out of memory");
      }
    group_free_param(&orig);
    free(e->free);
    e->free = nf;
    e->n_free = m;
  }
  return DM_OK;
}

static double group_rms_n(const dm_study *s, double *const *pred, size_t g,
                          size_t *count) {
  double ss = 0;
  size_t n = 0;
  for (size_t f = 0; f < s->n_data; f++) {
    const dm_data *d = &s->data[f];
    const double *p = pred[f * s->e.n_compare];
    if (d->group != g || !p)
      continue;
    for (size_t i = 0; i < d->n; i++)
      if (isfinite(p[i])) {
        double r = p[i] - d->meas[0][i];
        ss += r * r;
        n++;
      }
  }
  *count = n;
  return n ? sqrt(ss / (double)n) : NAN;
}

double dm_group_rms(const dm_study *s, double *const *pred, size_t g) {
  size_t n;
  return group_rms_n(s, pred, g, &n);
}

int dm_group_words(const dm_study *s, const dm_groups *g, double *const *pred,
                   double noise, char *buf, size_t len) {
  size_t n = 0;
  int ok = 1;
  const char *u = s->e.n_compare ? s->e.compare[0].unit : "";
  buf[0] = '\0';
  n += (size_t)snprintf(buf, len, "RMS error per group:");
  double worst = 0;
  size_t wg = 0;
  for (size_t q = 0; q < g->n_groups && n < len; q++) {
    size_t cnt;
    double r = group_rms_n(s, pred, q, &cnt);
    n += (size_t)snprintf(buf + n, len - n, "%s %s %.4g %s", q ? "," : "",
                          g->names[q], r, u);
    /* the diagnosis' rule; a group with no sample (r NAN) is not
     * explained either */
    if (r != r || dm_study_misfits(r, noise, cnt))
      ok = 0;
    if (r / noise > worst) {
      worst = r / noise;
      wg = q;
    }
  }
  if (n < len) {
    char per[512];
    size_t k = 0;
    per[0] = '\0';
    for (size_t i = 0; i < g->n_per && k < sizeof per; i++)
      k += (size_t)snprintf(per + k, sizeof per - k, "%s%s", i ? ", " : "",
                            g->per[i]);
    if (!g->n_per)
      snprintf(per, sizeof per, "no parameter");
    if (ok)
      snprintf(buf + n, len - n,
               " (noise %.4g %s): %s per group explain%s the difference "
               "between the groups",
               noise, u, per, g->n_per > 1 ? "" : "s");
    else
      snprintf(buf + n, len - n,
               " (noise %.4g %s): %s per group do%s not explain the "
               "difference between the groups; group %s misfits at %.1f "
               "times the noise",
               noise, u, per, g->n_per > 1 ? "" : "es", g->names[wg], worst);
  }
  return ok;
}

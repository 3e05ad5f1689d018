#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "cli.h"
#include "dm_builtin.h"
#include "dm_simexp.h"
#include "dm_units.h"

/* This process among mpirun's (set by cli_mpi_begin): alone by default. */
dm_dist cli_dist = {.rank = 0, .size = 1};

int cli_registry(dm_registry **reg, dm_error *err) {
  int rc = dm_registry_new(reg, err);
  if (!rc)
    rc = dm_builtin_register(*reg, err);
  return rc;
}

int cli_load(const char *path, const char *const *sets, size_t n_sets,
             dm_registry **reg, dm_model **m, dm_netlist **net, dm_error *err) {
  return dm_simexp_load(path, sets, n_sets, reg, m, net, err);
}

void cli_unload(dm_registry *reg, dm_model *m, dm_netlist *net) {
  dm_simexp_unload(reg, m, net);
}

int cli_fail(const dm_error *err) {
  fprintf(stderr, "damper: %s\n", err->msg);
  return err->code ? err->code : DM_EINTERNAL;
}

int cli_is_help(const char *arg) {
  return strcmp(arg, "-h") == 0 || strcmp(arg, "--help") == 0;
}

int cli_probes(dm_netlist *net, char ***paths, dm_probe **probes, size_t *n,
               dm_error *err) {
  const dm_model *m = net->model;
  size_t cnt = m->n_outputs ? m->n_outputs : net->n;
  *n = 0;
  *paths = NULL;
  *probes = NULL;
  int rc = dm_model_check_output(m, cnt, err);
  if (rc)
    return rc;
  *paths = calloc(cnt, sizeof **paths);
  *probes = calloc(cnt, sizeof **probes);
  if (!*paths || !*probes)
    return dm_error_set(err, DM_ENOMEM, "out of memory");
  for (size_t i = 0; i < cnt; i++) {
    char buf[512];
    const dm_ynode *where = NULL;
    if (m->n_outputs) {
      snprintf(buf, sizeof buf, "%s", m->outputs[i].path);
      where = m->outputs[i].where;
    } else if (i < net->n_nodes) {
      snprintf(buf, sizeof buf, "%s.%s", net->nodes[i].name,
               dm_domain_across_name(net->nodes[i].domain));
    } else {
      const dm_inst *in = &net->inst[net->owner[i]];
      snprintf(buf, sizeof buf, "%s.%s", in->pub.name,
               in->pub.type->vars[net->local[i]].name);
    }
    (*paths)[i] = strdup(buf);
    if (!(*paths)[i])
      return dm_error_set(err, DM_ENOMEM, "out of memory");
    *n = i + 1;
    rc = dm_probe_resolve(net, buf, where, &(*probes)[i], err);
    if (rc)
      return rc;
  }
  return DM_OK;
}

void cli_free_probes(char **paths, dm_probe *probes, size_t n) {
  for (size_t i = 0; paths && i < n; i++)
    free(paths[i]);
  free(paths);
  free(probes);
}

int cli_sim_open(const char *path, const char *const *sets, size_t n_sets,
                 dm_sim **sim, dm_error *err) {
  return dm_sim_open(dm_builtin_register, path, sets, n_sets, sim, err);
}

int cli_sim_columns(const dm_sim *sim, const char ***names, const char ***units,
                    size_t *n, dm_error *err) {
  size_t cnt = dm_sim_n_model_outputs(sim);
  dm_sim_info info;
  double t0, t1, dt;
  *n = 0;
  *names = calloc(cnt ? cnt : 1, sizeof **names);
  *units = calloc(cnt ? cnt : 1, sizeof **units);
  if (!*names || !*units)
    return dm_error_set(err, DM_ENOMEM, "out of memory");
  dm_sim_get_info(sim, &info, sizeof info);
  dm_sim_get_time(sim, &t0, &t1, &dt);
  int rc = dm_model_check_span(info.file, t0, t1, dt, cnt, err);
  if (rc)
    return rc;
  for (size_t i = 0; i < cnt; i++) {
    (*names)[i] = dm_sim_output_name(sim, (int)i);
    (*units)[i] = dm_sim_output_unit(sim, (int)i);
  }
  *n = cnt;
  return DM_OK;
}

void cli_xml_escape(FILE *f, const char *s) {
  for (const unsigned char *p = (const unsigned char *)s; *p; p++) {
    if (*p == '<')
      fputs("&lt;", f);
    else if (*p == '>')
      fputs("&gt;", f);
    else if (*p == '&')
      fputs("&amp;", f);
    else if (*p == '"')
      fputs("&quot;", f);
    else if (*p == '\n')
      fputs("&#10;", f);
    else if (*p == '\t')
      fputs("&#9;", f);
    else if (*p < 0x20)
      fputc(' ', f); /* not representable in XML 1.0 */
    else
      fputc(*p, f);
  }
}

void cli_json_str(FILE *f, const char *s) {
  fputc('"', f);
  for (; *s; s++) {
    unsigned char c = (unsigned char)*s;
    if (c == '"' || c == '\\')
      fprintf(f, "\\%c", c);
    else if (c < 0x20)
      fprintf(f, "\\u%04x", c);
    else
      fputc(c, f);
  }
  fputc('"', f);
}

void cli_json_num(FILE *f, double v) {
  if (isfinite(v))
    fprintf(f, "%.10g", v);
  else
    fputs("null", f);
}

int cli_usage_error(const char *cmd, const dm_error *err) {
  fprintf(stderr, "damper %s: %s\n", cmd, err->msg);
  return err->code ? err->code : DM_EUSAGE;
}

int cli_mkdirs(const char *dir, dm_error *err) {
  char p[4096];
  size_t len = strlen(dir);
  if (len >= sizeof p)
    return dm_error_set(err, DM_EIO, "%.64s...: path too long", dir);
  memcpy(p, dir, len + 1);
  /* each prefix ending before a '/' (not the root's), then the whole */
  for (size_t k = 1; k <= len; k++) {
    if ((p[k] != '/' && p[k] != '\0') || p[k - 1] == '/')
      continue;
    char c = p[k];
    p[k] = '\0';
    if (mkdir(p, 0777) != 0) {
      int e = errno;
      struct stat st;
      if (stat(p, &st) != 0)
        return dm_error_set(err, DM_EIO,
                            "%s: cannot create the directory %s: %s", dir, p,
                            strerror(e));
      if (!S_ISDIR(st.st_mode))
        return dm_error_set(err, DM_EIO,
                            "%s: cannot create the directory: %s is not a "
                            "directory",
                            dir, p);
    }
    p[k] = c;
  }
  return DM_OK;
}

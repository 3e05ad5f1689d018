#include "fmu_master.h"

#include <dlfcn.h>
#include <errno.h>
#include <ftw.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>
#include <zip.h>

static int fm_why(char *why, size_t len, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));
static int fm_why(char *why, size_t len, const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(why, len, fmt, ap);
  va_end(ap);
  return -1;
}

/* Unzips every entry of path into dir (names checked: no "..", no
 * absolute paths). */
static int fm_unzip(const char *path, const char *dir, char *why, size_t len) {
  int ze;
  zip_t *z = zip_open(path, ZIP_RDONLY, &ze);
  if (!z)
    return fm_why(why, len, "%s: not a zip archive (libzip error %d)", path,
                  ze);
  zip_int64_t n = zip_get_num_entries(z, 0);
  int rc = 0;
  for (zip_int64_t i = 0; !rc && i < n; i++) {
    const char *name = zip_get_name(z, (zip_uint64_t)i, 0);
    if (!name || name[0] == '/' || strstr(name, "..")) {
      rc = fm_why(why, len, "%s: bad entry name '%s'", path, name ? name : "?");
      break;
    }
    char out[4400];
    snprintf(out, sizeof out, "%s/%s", dir, name);
    /* the directories on the way */
    for (char *p = out + strlen(dir) + 1; *p; p++)
      if (*p == '/') {
        *p = '\0';
        if (mkdir(out, 0700) && errno != EEXIST)
          rc = fm_why(why, len, "%s: %s", out, strerror(errno));
        *p = '/';
      }
    if (rc || name[strlen(name) - 1] == '/')
      continue;
    zip_file_t *zf = zip_fopen_index(z, (zip_uint64_t)i, 0);
    FILE *o = zf ? fopen(out, "wb") : NULL;
    if (!zf || !o) {
      rc = fm_why(why, len, "%s: cannot extract %s", path, name);
    } else {
      char buf[65536];
      zip_int64_t got;
      while ((got = zip_fread(zf, buf, sizeof buf)) > 0)
        if (fwrite(buf, 1, (size_t)got, o) != (size_t)got)
          rc = fm_why(why, len, "%s: write error", out);
      if (got < 0)
        rc = fm_why(why, len, "%s: %s: read error", path, name);
    }
    if (o)
      fclose(o);
    if (zf)
      zip_fclose(zf);
  }
  zip_discard(z);
  return rc;
}

static char *fm_read(const char *path) {
  FILE *f = fopen(path, "rb");
  if (!f)
    return NULL;
  fseek(f, 0, SEEK_END);
  long n = ftell(f);
  fseek(f, 0, SEEK_SET);
  char *s = n >= 0 ? malloc((size_t)n + 1) : NULL;
  if (s && fread(s, 1, (size_t)n, f) != (size_t)n) {
    free(s);
    s = NULL;
  }
  if (s)
    s[n] = '\0';
  fclose(f);
  return s;
}

/* The value of attribute name in the tag starting at tag (up to its '>'),
 * unescaped, or NULL. */
static char *fm_attr(const char *tag, const char *name) {
  const char *end = strchr(tag, '>');
  size_t l = strlen(name);
  for (const char *p = tag + 1; p < end; p++) {
    if ((p[-1] == ' ' || p[-1] == '\n' || p[-1] == '\t') &&
        strncmp(p, name, l) == 0 && p[l] == '=' && p[l + 1] == '"') {
      const char *v = p + l + 2, *q = strchr(v, '"');
      if (!q)
        return NULL;
      char *out = malloc((size_t)(q - v) + 1), *o = out;
      for (const char *s = v; s < q;) {
        static const struct {
          const char *e;
          char c;
        } ents[] = {{"&lt;", '<'},   {"&gt;", '>'},   {"&amp;", '&'},
                    {"&quot;", '"'}, {"&#10;", '\n'}, {"&#9;", '\t'}};
        size_t k = 0;
        while (k < 6 && strncmp(s, ents[k].e, strlen(ents[k].e)) != 0)
          k++;
        if (*s == '&' && k < 6) {
          *o++ = ents[k].c;
          s += strlen(ents[k].e);
        } else {
          *o++ = *s++;
        }
      }
      *o = '\0';
      return out;
    }
  }
  return NULL;
}

static int fm_parse(fm_fmu *f, char *why, size_t len) {
  const char *root = strstr(f->xml, "<fmiModelDescription");
  const char *cs = strstr(f->xml, "<CoSimulation");
  if (!root || !cs)
    return fm_why(why, len, "modelDescription.xml: no %s",
                  root ? "CoSimulation element" : "fmiModelDescription");
  char *guid = fm_attr(root, "guid"), *ver = fm_attr(root, "fmiVersion"),
       *id = fm_attr(cs, "modelIdentifier");
  if (guid)
    snprintf(f->guid, sizeof f->guid, "%s", guid);
  if (ver)
    snprintf(f->fmi_version, sizeof f->fmi_version, "%s", ver);
  if (id)
    snprintf(f->id, sizeof f->id, "%s", id);
  int ok = guid && ver && id;
  free(guid);
  free(ver);
  free(id);
  if (!ok)
    return fm_why(why, len,
                  "modelDescription.xml: guid, fmiVersion or "
                  "modelIdentifier missing");
  for (const char *p = strstr(f->xml, "<ScalarVariable"); p;
       p = strstr(p + 1, "<ScalarVariable")) {
    fm_var *v = realloc(f->vars, (f->n_vars + 1) * sizeof *v);
    if (!v)
      return fm_why(why, len, "out of memory");
    f->vars = v;
    v += f->n_vars++;
    memset(v, 0, sizeof *v);
    v->name = fm_attr(p, "name");
    v->causality = fm_attr(p, "causality");
    char *vr = fm_attr(p, "valueReference");
    const char *t = strchr(p, '>');
    t = t ? strchr(t, '<') : NULL;
    if (!v->name || !vr || !t)
      return fm_why(why, len,
                    "modelDescription.xml: a ScalarVariable "
                    "without name, valueReference or type");
    v->vr = (unsigned)strtoul(vr, NULL, 10);
    free(vr);
    size_t tl = strcspn(t + 1, " />");
    v->type = malloc(tl + 1);
    memcpy(v->type, t + 1, tl);
    v->type[tl] = '\0';
    if (!v->causality)
      v->causality = strdup("local");
  }
  return 0;
}

#define FM_SYM(field, name)                                                    \
  do {                                                                         \
    *(void **)&f->field = dlsym(f->so, #name);                                 \
    if (!f->field)                                                             \
      return fm_why(why, len, "%s: no symbol %s", so, #name);                  \
  } while (0)

int fm_open(fm_fmu *f, const char *path, char *why, size_t len) {
  memset(f, 0, sizeof *f);
  const char *tmp = getenv("TMPDIR");
  snprintf(f->dir, sizeof f->dir, "%s/fmu-master-XXXXXX",
           tmp && *tmp ? tmp : "/tmp");
  if (!mkdtemp(f->dir)) {
    f->dir[0] = '\0';
    return fm_why(why, len, "mkdtemp: %s", strerror(errno));
  }
  if (fm_unzip(path, f->dir, why, len))
    return -1;
  char p[4400];
  snprintf(p, sizeof p, "%s/modelDescription.xml", f->dir);
  if (!(f->xml = fm_read(p)))
    return fm_why(why, len, "%s: no modelDescription.xml", path);
  if (fm_parse(f, why, len))
    return -1;
  snprintf(f->uri, sizeof f->uri, "file://%s/resources", f->dir);
  char so[4400];
  snprintf(so, sizeof so, "%s/binaries/linux64/%s.so", f->dir, f->id);
  if (!(f->so = dlopen(so, RTLD_NOW | RTLD_LOCAL)))
    return fm_why(why, len, "dlopen %s: %s", so, dlerror());
  FM_SYM(getTypesPlatform, fmi2GetTypesPlatform);
  FM_SYM(getVersion, fmi2GetVersion);
  FM_SYM(setDebugLogging, fmi2SetDebugLogging);
  FM_SYM(instantiate, fmi2Instantiate);
  FM_SYM(freeInstance, fmi2FreeInstance);
  FM_SYM(setupExperiment, fmi2SetupExperiment);
  FM_SYM(enterInitializationMode, fmi2EnterInitializationMode);
  FM_SYM(exitInitializationMode, fmi2ExitInitializationMode);
  FM_SYM(terminate, fmi2Terminate);
  FM_SYM(reset, fmi2Reset);
  FM_SYM(getReal, fmi2GetReal);
  FM_SYM(getInteger, fmi2GetInteger);
  FM_SYM(getBoolean, fmi2GetBoolean);
  FM_SYM(getString, fmi2GetString);
  FM_SYM(setReal, fmi2SetReal);
  FM_SYM(setInteger, fmi2SetInteger);
  FM_SYM(setBoolean, fmi2SetBoolean);
  FM_SYM(setString, fmi2SetString);
  FM_SYM(getFMUstate, fmi2GetFMUstate);
  FM_SYM(setFMUstate, fmi2SetFMUstate);
  FM_SYM(freeFMUstate, fmi2FreeFMUstate);
  FM_SYM(serializedFMUstateSize, fmi2SerializedFMUstateSize);
  FM_SYM(serializeFMUstate, fmi2SerializeFMUstate);
  FM_SYM(deSerializeFMUstate, fmi2DeSerializeFMUstate);
  FM_SYM(getDirectionalDerivative, fmi2GetDirectionalDerivative);
  FM_SYM(setRealInputDerivatives, fmi2SetRealInputDerivatives);
  FM_SYM(getRealOutputDerivatives, fmi2GetRealOutputDerivatives);
  FM_SYM(doStep, fmi2DoStep);
  FM_SYM(cancelStep, fmi2CancelStep);
  FM_SYM(getStatus, fmi2GetStatus);
  FM_SYM(getRealStatus, fmi2GetRealStatus);
  FM_SYM(getIntegerStatus, fmi2GetIntegerStatus);
  FM_SYM(getBooleanStatus, fmi2GetBooleanStatus);
  FM_SYM(getStringStatus, fmi2GetStringStatus);
  return 0;
}

static int fm_rm(const char *path, const struct stat *st, int flag,
                 struct FTW *ftw) {
  (void)st;
  (void)flag;
  (void)ftw;
  return remove(path);
}

void fm_close(fm_fmu *f) {
  if (f->so)
    dlclose(f->so);
  if (f->dir[0])
    nftw(f->dir, fm_rm, 16, FTW_DEPTH | FTW_PHYS);
  for (size_t i = 0; i < f->n_vars; i++) {
    free(f->vars[i].name);
    free(f->vars[i].causality);
    free(f->vars[i].type);
  }
  free(f->vars);
  free(f->xml);
  memset(f, 0, sizeof *f);
}

const fm_var *fm_find(const fm_fmu *f, const char *name) {
  for (size_t i = 0; i < f->n_vars; i++)
    if (strcmp(f->vars[i].name, name) == 0)
      return &f->vars[i];
  return NULL;
}

void fm_logger(fmi2ComponentEnvironment env, fmi2String instance,
               fmi2Status status, fmi2String category, fmi2String message,
               ...) {
  fm_log *lg = env;
  if (!lg)
    return;
  va_list ap;
  va_start(ap, message);
  vsnprintf(lg->last, sizeof lg->last, message, ap);
  va_end(ap);
  snprintf(lg->category, sizeof lg->category, "%s", category ? category : "");
  lg->status = (int)status;
  lg->calls++;
  if (lg->verbose)
    fprintf(stderr, "[%s %s %d] %s\n", instance ? instance : "?", lg->category,
            (int)status, lg->last);
}

fmi2CallbackFunctions fm_callbacks(fm_log *lg) {
  fmi2CallbackFunctions cb = {fm_logger, calloc, free, NULL, lg};
  return cb;
}

int fm_system(const char *cmd) {
  int st = system(cmd);
  if (st == -1 || !WIFEXITED(st))
    return -1;
  return WEXITSTATUS(st);
}

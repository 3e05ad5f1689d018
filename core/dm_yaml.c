#include "dm_yaml.h"

#include <errno.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <yaml.h>

#include "dm_file.h"
#include "dm_registry.h" /* dm_edit_distance */
#include "dm_strmap.h"
#include "dm_units.h"

struct dm_ydoc {
  char *file;
  dm_ynode *root;
  size_t budget; /* nodes left to convert: aliases are copied, and a few
                    nested aliases could otherwise expand to billions */
};

static void yaml_node_free(dm_ynode *n) {
  if (!n)
    return;
  for (size_t i = 0; i < n->n; i++) {
    yaml_node_free(n->items[i]);
    if (n->keys)
      yaml_node_free(n->keys[i]);
  }
  free(n->items);
  free(n->keys);
  free(n->str);
  free(n);
}

void dm_yaml_free(dm_ydoc *doc) {
  if (!doc)
    return;
  yaml_node_free(doc->root);
  free(doc->file);
  free(doc);
}

const dm_ynode *dm_yaml_root(const dm_ydoc *doc) { return doc->root; }

int dm_yaml_error(dm_error *err, const dm_ynode *at, const char *fmt, ...) {
  char msg[1536];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(msg, sizeof msg, fmt, ap);
  va_end(ap);
  if (at)
    return dm_error_set(err, DM_EINPUT, "%s:%d:%d: %s", at->file, at->line,
                        at->col, msg);
  return dm_error_set(err, DM_EINPUT, "%s", msg);
}

static dm_ynode *yaml_convert(dm_ydoc *doc, yaml_document_t *yd,
                              yaml_node_t *yn, int depth, dm_error *err);

/* Appends a pair to a mapping node, growing its arrays. Takes ownership of
 * k and v (freed on failure). */
static int yaml_map_push(dm_ynode *n, size_t *cap, dm_ynode *k, dm_ynode *v,
                         dm_error *err) {
  if (n->n == *cap) {
    size_t c = *cap ? 2 * *cap : 8;
    dm_ynode **ks = realloc(n->keys, c * sizeof *ks);
    if (ks)
      n->keys = ks;
    dm_ynode **vs = ks ? realloc(n->items, c * sizeof *vs) : NULL;
    if (vs)
      n->items = vs;
    if (!ks || !vs) {
      yaml_node_free(k);
      yaml_node_free(v);
      return dm_error_set(err, DM_ENOMEM, "out of memory");
    }
    *cap = c;
  }
  n->keys[n->n] = k;
  n->items[n->n] = v;
  n->n++;
  return DM_OK;
}

/* Moves the pairs of a merged mapping into n, except keys n already has
 * (explicit keys win, then earlier merges: YAML's merge key '<<'). */
static int yaml_merge_from(dm_ynode *n, size_t *cap, dm_strmap *seen,
                           dm_ynode *src, dm_error *err) {
  if (src->kind != DM_Y_MAP)
    return dm_yaml_error(err, src,
                         "a merge key '<<' takes a mapping (an "
                         "alias such as *oil) or a list of them");
  for (size_t i = 0; i < src->n; i++) {
    dm_ynode *k = src->keys[i], *v = src->items[i];
    src->keys[i] = src->items[i] = NULL;
    if (dm_strmap_get(seen, k->str) >= 0) {
      yaml_node_free(k);
      yaml_node_free(v);
      continue;
    }
    int rc = yaml_map_push(n, cap, k, v, err);
    if (!rc && dm_strmap_put(seen, k->str, (long)(n->n - 1)))
      rc = dm_error_set(err, DM_ENOMEM, "out of memory");
    if (rc)
      return rc;
  }
  return DM_OK;
}

static int yaml_convert_map(dm_ydoc *doc, yaml_document_t *yd, yaml_node_t *yn,
                            dm_ynode *n, int depth, dm_error *err) {
  size_t cnt =
      (size_t)(yn->data.mapping.pairs.top - yn->data.mapping.pairs.start);
  size_t cap = 0;
  dm_strmap seen = {0}; /* duplicate keys in linear time */
  int rc = DM_OK;
  /* Explicit keys first, merges after, so that explicit keys win. */
  for (int pass = 0; pass < 2 && !rc; pass++)
    for (size_t i = 0; i < cnt && !rc; i++) {
      yaml_node_pair_t *pr = &yn->data.mapping.pairs.start[i];
      yaml_node_t *k = yaml_document_get_node(yd, pr->key);
      int merge = k->type == YAML_SCALAR_NODE && k->data.scalar.length == 2 &&
                  memcmp(k->data.scalar.value, "<<", 2) == 0 &&
                  k->data.scalar.style == YAML_PLAIN_SCALAR_STYLE;
      if (merge != pass)
        continue;
      yaml_node_t *v = yaml_document_get_node(yd, pr->value);
      dm_ynode *vn = yaml_convert(doc, yd, v, depth + 1, err);
      if (!vn) {
        rc = err ? err->code : DM_EINPUT;
        break;
      }
      if (merge) {
        if (vn->kind == DM_Y_SEQ)
          for (size_t j = 0; j < vn->n && !rc; j++)
            rc = yaml_merge_from(n, &cap, &seen, vn->items[j], err);
        else
          rc = yaml_merge_from(n, &cap, &seen, vn, err);
        yaml_node_free(vn);
        continue;
      }
      dm_ynode *kn = yaml_convert(doc, yd, k, depth + 1, err);
      if (!kn) {
        yaml_node_free(vn);
        rc = err ? err->code : DM_EINPUT;
        break;
      }
      if (kn->kind != DM_Y_SCALAR) {
        rc = dm_yaml_error(err, kn, "mapping keys must be plain names");
        yaml_node_free(kn);
        yaml_node_free(vn);
        break;
      }
      long first = dm_strmap_get(&seen, kn->str);
      if (first >= 0) {
        rc = dm_yaml_error(err, kn, "duplicate key '%s' (first at line %d)",
                           kn->str, n->keys[first]->line);
        yaml_node_free(kn);
        yaml_node_free(vn);
        break;
      }
      if ((rc = yaml_map_push(n, &cap, kn, vn, err)))
        break;
      if (dm_strmap_put(&seen, kn->str, (long)(n->n - 1)))
        rc = dm_error_set(err, DM_ENOMEM, "out of memory");
    }
  dm_strmap_free(&seen);
  return rc;
}

static dm_ynode *yaml_convert(dm_ydoc *doc, yaml_document_t *yd,
                              yaml_node_t *yn, int depth, dm_error *err) {
  dm_ynode *n = calloc(1, sizeof *n);
  if (!n) {
    dm_error_set(err, DM_ENOMEM, "out of memory");
    return NULL;
  }
  n->file = doc->file;
  n->line = (int)yn->start_mark.line + 1;
  n->col = (int)yn->start_mark.column + 1;
  if (doc->budget == 0) {
    dm_yaml_error(err, n,
                  "aliases expand to too many nodes (more than twice the "
                  "document's own, plus %d)",
                  DM_YAML_EXTRA_NODES);
    free(n);
    return NULL;
  }
  doc->budget--;
  if (depth > DM_YAML_MAX_DEPTH) {
    dm_yaml_error(err, n, "nesting deeper than %d levels", DM_YAML_MAX_DEPTH);
    free(n);
    return NULL;
  }
  switch (yn->type) {
  case YAML_SCALAR_NODE:
    n->kind = DM_Y_SCALAR;
    n->plain = yn->data.scalar.style == YAML_PLAIN_SCALAR_STYLE;
    n->str = malloc(yn->data.scalar.length + 1);
    if (!n->str)
      goto oom;
    memcpy(n->str, yn->data.scalar.value, yn->data.scalar.length);
    n->str[yn->data.scalar.length] = '\0';
    if (strlen(n->str) != yn->data.scalar.length) {
      dm_yaml_error(err, n, "NUL byte in a value");
      goto fail;
    }
    return n;
  case YAML_SEQUENCE_NODE: {
    n->kind = DM_Y_SEQ;
    size_t cnt =
        (size_t)(yn->data.sequence.items.top - yn->data.sequence.items.start);
    n->items = calloc(cnt ? cnt : 1, sizeof *n->items);
    if (!n->items)
      goto oom;
    for (size_t i = 0; i < cnt; i++) {
      yaml_node_t *c =
          yaml_document_get_node(yd, yn->data.sequence.items.start[i]);
      n->items[i] = yaml_convert(doc, yd, c, depth + 1, err);
      if (!n->items[i])
        goto fail;
      n->n++;
    }
    return n;
  }
  case YAML_MAPPING_NODE:
    n->kind = DM_Y_MAP;
    if (yaml_convert_map(doc, yd, yn, n, depth, err))
      goto fail;
    return n;
  default:
    dm_yaml_error(err, n, "empty YAML node");
    goto fail;
  }
oom:
  dm_error_set(err, DM_ENOMEM, "out of memory");
fail:
  yaml_node_free(n);
  return NULL;
}

/* Line and column of a byte offset (libyaml's reader errors give only the
 * offset). */
static void yaml_offset_pos(const char *text, size_t len, size_t off, int *line,
                            int *col) {
  *line = 1;
  *col = 1;
  for (size_t i = 0; i < off && i < len; i++) {
    if (text[i] == '\n') {
      (*line)++;
      *col = 1;
    } else {
      (*col)++;
    }
  }
}

/* One open collection of the pre-scan: its entries so far, where it
 * starts and the key it is the value of. */
typedef struct yaml_frame {
  size_t n;
  int map, line, col;
  char name[48]; /* the key this collection is the value of, or "" */
  char key[48];  /* a mapping's current key */
} yaml_frame;

static int yaml_bound_error(const char *file, const yaml_frame *f,
                            dm_error *err) {
  char what[80];
  if (f->name[0])
    snprintf(what, sizeof what, "'%s'", f->name);
  else
    snprintf(what, sizeof what, "a %s", f->map ? "mapping" : "list");
  return dm_error_set(err, DM_EINPUT,
                      "%s:%d:%d: %s has more than %d entries: at most %d are "
                      "allowed",
                      file, f->line, f->col, what, DM_YAML_MAX_ENTRIES,
                      DM_YAML_MAX_ENTRIES);
}

/* The bounds on a model's size, checked while the text is read as a
 * stream of events, before libyaml builds its document and before the
 * tree: at most DM_YAML_MAX_NODES nodes and DM_YAML_MAX_ENTRIES entries
 * in one mapping or list (the components, the connections). A file past
 * them is refused where it passes them, in time and memory proportional
 * to that point. Errors of the YAML itself are left to the loader (its
 * messages), except running out of memory. */
static int yaml_prescan(const char *file, const char *text, size_t len,
                        dm_error *err) {
  yaml_parser_t p;
  if (!yaml_parser_initialize(&p))
    return dm_error_set(err, DM_ENOMEM, "out of memory");
  yaml_parser_set_input_string(&p, (const unsigned char *)text, len);
  yaml_frame st[DM_YAML_MAX_DEPTH + 1];
  size_t depth = 0, nodes = 0;
  int rc = DM_OK, done = 0;
  while (!rc && !done) {
    yaml_event_t ev;
    if (!yaml_parser_parse(&p, &ev)) {
      if (p.error == YAML_MEMORY_ERROR)
        rc = dm_error_set(err, DM_ENOMEM, "%s: out of memory reading YAML",
                          file);
      break;
    }
    int node = ev.type == YAML_SCALAR_EVENT || ev.type == YAML_ALIAS_EVENT ||
               ev.type == YAML_SEQUENCE_START_EVENT ||
               ev.type == YAML_MAPPING_START_EVENT;
    if (node && ++nodes > DM_YAML_MAX_NODES)
      rc = dm_error_set(err, DM_EINPUT,
                        "%s:%d:%d: more than %d YAML nodes (values, lists "
                        "and mappings): at most %d are allowed in a model",
                        file, (int)ev.start_mark.line + 1,
                        (int)ev.start_mark.column + 1, DM_YAML_MAX_NODES,
                        DM_YAML_MAX_NODES);
    yaml_frame *top =
        depth > 0 && depth <= DM_YAML_MAX_DEPTH + 1 ? &st[depth - 1] : NULL;
    if (!rc && node && top) {
      /* a mapping counts key and value: one entry per two nodes */
      if (top->map && top->n % 2 == 0 && ev.type == YAML_SCALAR_EVENT)
        snprintf(top->key, sizeof top->key, "%.40s",
                 (const char *)ev.data.scalar.value);
      else if (top->map && top->n % 2 == 0)
        top->key[0] = '\0';
      top->n++;
      if ((top->map ? top->n / 2 : top->n) > DM_YAML_MAX_ENTRIES)
        rc = yaml_bound_error(file, top, err);
    }
    if (!rc && (ev.type == YAML_SEQUENCE_START_EVENT ||
                ev.type == YAML_MAPPING_START_EVENT)) {
      if (depth < DM_YAML_MAX_DEPTH + 1) {
        yaml_frame *f = &st[depth];
        f->n = 0;
        f->map = ev.type == YAML_MAPPING_START_EVENT;
        f->line = (int)ev.start_mark.line + 1;
        f->col = (int)ev.start_mark.column + 1;
        /* the key this collection is the value of, if any */
        f->name[0] = f->key[0] = '\0';
        if (top && top->map && top->n % 2 == 0 && top->key[0])
          snprintf(f->name, sizeof f->name, "%s", top->key);
      }
      depth++;
    } else if (ev.type == YAML_SEQUENCE_END_EVENT ||
               ev.type == YAML_MAPPING_END_EVENT) {
      depth--;
    } else if (ev.type == YAML_STREAM_END_EVENT) {
      done = 1;
    }
    yaml_event_delete(&ev);
  }
  yaml_parser_delete(&p);
  return rc;
}

static int yaml_parse(dm_ydoc *doc, yaml_parser_t *parser, const char *text,
                      size_t len, dm_error *err) {
  int prc = yaml_prescan(doc->file, text, len, err);
  if (prc)
    return prc;
  yaml_document_t yd;
  if (!yaml_parser_load(parser, &yd)) {
    if (parser->error == YAML_MEMORY_ERROR)
      return dm_error_set(err, DM_ENOMEM, "%s: out of memory reading YAML",
                          doc->file);
    const char *what = parser->problem ? parser->problem : "syntax error";
    int line = (int)parser->problem_mark.line + 1;
    int col = (int)parser->problem_mark.column + 1;
    if (parser->error == YAML_READER_ERROR)
      yaml_offset_pos(text, len, parser->problem_offset, &line, &col);
    int rc =
        dm_error_set(err, DM_EINPUT, "%s:%d:%d: malformed YAML: %s%s%s",
                     doc->file, line, col, what, parser->context ? " " : "",
                     parser->context ? parser->context : "");
    return rc;
  }
  yaml_node_t *root = yaml_document_get_root_node(&yd);
  int rc = DM_OK;
  if (!root) {
    rc = dm_error_set(err, DM_EINPUT, "%s: the file is empty", doc->file);
  } else {
    doc->budget =
        2 * (size_t)(yd.nodes.top - yd.nodes.start) + DM_YAML_EXTRA_NODES;
    doc->root = yaml_convert(doc, &yd, root, 0, err);
    if (!doc->root)
      rc = err ? err->code : DM_EINPUT;
  }
  yaml_document_delete(&yd);
  if (rc)
    return rc;
  /* A second document ('---') would be silently ignored: refuse it. */
  if (!yaml_parser_load(parser, &yd))
    return dm_error_set(err, DM_EINPUT, "%s:%d:%d: malformed YAML: %s",
                        doc->file, (int)parser->problem_mark.line + 1,
                        (int)parser->problem_mark.column + 1,
                        parser->problem ? parser->problem : "syntax error");
  yaml_node_t *second = yaml_document_get_root_node(&yd);
  if (second)
    rc = dm_error_set(err, DM_EINPUT,
                      "%s:%d:%d: a second YAML document: a model is one "
                      "document",
                      doc->file, (int)second->start_mark.line + 1,
                      (int)second->start_mark.column + 1);
  yaml_document_delete(&yd);
  return rc;
}

static int yaml_new_doc(const char *name, dm_ydoc **out, dm_error *err) {
  *out = calloc(1, sizeof **out);
  if (!*out || !((*out)->file = strdup(name))) {
    free(*out);
    *out = NULL;
    return dm_error_set(err, DM_ENOMEM, "out of memory");
  }
  return DM_OK;
}

int dm_yaml_load_string(const char *name, const char *text, size_t len,
                        dm_ydoc **out, dm_error *err) {
  if (len > DM_YAML_MAX_BYTES)
    return dm_error_set(err, DM_EINPUT, "%s: larger than %d MiB", name,
                        DM_YAML_MAX_BYTES >> 20);
  int rc = yaml_new_doc(name, out, err);
  if (rc)
    return rc;
  yaml_parser_t parser;
  yaml_parser_initialize(&parser);
  yaml_parser_set_input_string(&parser, (const unsigned char *)text, len);
  rc = yaml_parse(*out, &parser, text, len, err);
  yaml_parser_delete(&parser);
  if (rc) {
    dm_yaml_free(*out);
    *out = NULL;
  }
  return rc;
}

/* Reads a whole regular file (the model), so that reader errors can be
 * located and hostile inputs (a directory, /dev/zero) refused early. */
int dm_yaml_load_file(const char *path, dm_ydoc **out, dm_error *err) {
  FILE *f;
  long long size;
  /* a FIFO or a device is refused before anything blocks on it */
  int orc = dm_file_open_input(path, &f, &size, err);
  if (orc)
    return orc;
  if (size > DM_YAML_MAX_BYTES) {
    fclose(f);
    return dm_error_set(err, DM_EINPUT, "%s: larger than %d MiB", path,
                        DM_YAML_MAX_BYTES >> 20);
  }
  size_t len = (size_t)size;
  char *text = malloc(len + 1);
  if (!text) {
    fclose(f);
    return dm_error_set(err, DM_ENOMEM, "out of memory");
  }
  size_t got = fread(text, 1, len, f);
  int bad = ferror(f);
  fclose(f);
  if (bad || got != len) {
    free(text);
    return dm_error_set(err, DM_EIO, "%s: read error", path);
  }
  text[len] = '\0';
  int rc = dm_yaml_load_string(path, text, len, out, err);
  free(text);
  return rc;
}

const dm_ynode *dm_yaml_get(const dm_ynode *map, const char *key) {
  if (!map || map->kind != DM_Y_MAP)
    return NULL;
  for (size_t i = 0; i < map->n; i++)
    if (strcmp(map->keys[i]->str, key) == 0)
      return map->items[i];
  return NULL;
}

const dm_ynode *dm_yaml_key(const dm_ynode *map, const char *key) {
  if (!map || map->kind != DM_Y_MAP)
    return NULL;
  for (size_t i = 0; i < map->n; i++)
    if (strcmp(map->keys[i]->str, key) == 0)
      return map->keys[i];
  return NULL;
}

const char *dm_yaml_kind_name(dm_ykind k) {
  switch (k) {
  case DM_Y_SCALAR:
    return "a value";
  case DM_Y_SEQ:
    return "a list";
  case DM_Y_MAP:
    return "a mapping";
  }
  return "?";
}

int dm_yaml_expect(const dm_ynode *n, dm_ykind kind, const char *what,
                   dm_error *err) {
  if (n->kind == kind)
    return DM_OK;
  return dm_yaml_error(err, n, "%s must be %s, not %s", what,
                       dm_yaml_kind_name(kind), dm_yaml_kind_name(n->kind));
}

int dm_yaml_check_keys(const dm_ynode *map, const char *const *allowed,
                       const char *what, dm_error *err) {
  for (size_t i = 0; i < map->n; i++) {
    const char *k = map->keys[i]->str;
    const char *best = NULL;
    size_t best_d = 3;
    int ok = 0;
    for (const char *const *a = allowed; *a; a++) {
      if (strcmp(*a, k) == 0) {
        ok = 1;
        break;
      }
      size_t d = dm_edit_distance(k, *a);
      if (d < best_d) {
        best_d = d;
        best = *a;
      }
    }
    if (ok)
      continue;
    char list[512] = "";
    for (const char *const *a = allowed; *a; a++) {
      size_t l = strlen(list);
      snprintf(list + l, sizeof list - l, "%s%s", l ? ", " : "", *a);
    }
    if (best)
      return dm_yaml_error(err, map->keys[i],
                           "unknown key '%s' in %s (did you mean '%s'?)", k,
                           what, best);
    return dm_yaml_error(err, map->keys[i],
                         "unknown key '%s' in %s; allowed: %s", k, what, list);
  }
  return DM_OK;
}

int dm_yaml_quantity(const dm_ynode *n, const char *si_unit, const char *what,
                     double *out, dm_error *err) {
  if (n->kind != DM_Y_SCALAR)
    return dm_yaml_error(err, n, "%s must be a number with a unit, not %s",
                         what, dm_yaml_kind_name(n->kind));
  if (dm_units_convert(n->str, si_unit, out, err) != DM_OK)
    return dm_error_prefix(err, "%s:%d:%d: %s: ", n->file, n->line, n->col,
                           what);
  return DM_OK;
}

/* A deep copy; file names keep pointing into the documents the nodes came
 * from, which the caller keeps alive. */
static dm_ynode *yaml_clone(const dm_ynode *n) {
  dm_ynode *c = calloc(1, sizeof *c);
  if (!c)
    return NULL;
  *c = (dm_ynode){.kind = n->kind,
                  .file = n->file,
                  .line = n->line,
                  .col = n->col,
                  .plain = n->plain};
  if (n->str && !(c->str = strdup(n->str)))
    goto fail;
  if (n->n) {
    c->items = calloc(n->n, sizeof *c->items);
    if (!c->items)
      goto fail;
    if (n->keys && !(c->keys = calloc(n->n, sizeof *c->keys)))
      goto fail;
    for (size_t i = 0; i < n->n; i++) {
      c->n = i + 1;
      if (!(c->items[i] = yaml_clone(n->items[i])) ||
          (n->keys && !(c->keys[i] = yaml_clone(n->keys[i]))))
        goto fail;
    }
  }
  return c;
fail:
  yaml_node_free(c);
  return NULL;
}

/* over on top of base: mappings merge key by key (recursively), anything
 * else in over replaces base. `skip` is a top-level key left out. */
static dm_ynode *yaml_merge(const dm_ynode *base, const dm_ynode *over,
                            const char *skip) {
  if (!base || base->kind != DM_Y_MAP || over->kind != DM_Y_MAP)
    return yaml_clone(over);
  dm_ynode *m = calloc(1, sizeof *m);
  if (!m)
    return NULL;
  *m = (dm_ynode){.kind = DM_Y_MAP,
                  .file = over->file,
                  .line = over->line,
                  .col = over->col};
  size_t cap = base->n + over->n;
  m->items = calloc(cap ? cap : 1, sizeof *m->items);
  m->keys = calloc(cap ? cap : 1, sizeof *m->keys);
  if (!m->items || !m->keys)
    goto fail;
  /* Base keys in their order (merged with over where both have them),
   * then the keys only over has. */
  for (int pass = 0; pass < 2; pass++) {
    const dm_ynode *src = pass ? over : base;
    for (size_t i = 0; i < src->n; i++) {
      const char *k = src->keys[i]->str;
      if (skip && strcmp(k, skip) == 0)
        continue;
      const dm_ynode *o = dm_yaml_get(over, k);
      if (pass == 1 && dm_yaml_get(base, k))
        continue; /* done in the first pass */
      dm_ynode *v = pass ? yaml_clone(src->items[i])
                         : (o ? yaml_merge(src->items[i], o, NULL)
                              : yaml_clone(src->items[i]));
      dm_ynode *kc =
          yaml_clone(pass || !o ? src->keys[i] : dm_yaml_key(over, k));
      m->keys[m->n] = kc;
      m->items[m->n] = v;
      m->n++;
      if (!v || !kc)
        goto fail;
    }
  }
  return m;
fail:
  yaml_node_free(m);
  return NULL;
}

int dm_yaml_merge(const dm_ynode *base, const dm_ynode *over, const char *skip,
                  const char *name, dm_ydoc **out, dm_error *err) {
  int rc = yaml_new_doc(name, out, err);
  if (rc)
    return rc;
  (*out)->root = yaml_merge(base, over, skip);
  if (!(*out)->root) {
    dm_yaml_free(*out);
    *out = NULL;
    return dm_error_set(err, DM_ENOMEM, "out of memory");
  }
  return DM_OK;
}

dm_ynode *dm_yaml_clone(const dm_ynode *n) { return yaml_clone(n); }

void dm_yaml_node_free(dm_ynode *n) { yaml_node_free(n); }

int dm_yaml_adopt(const char *name, dm_ynode *root, dm_ydoc **out,
                  dm_error *err) {
  int rc = yaml_new_doc(name, out, err);
  if (rc) {
    yaml_node_free(root);
    return rc;
  }
  (*out)->root = root;
  return DM_OK;
}

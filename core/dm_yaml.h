/* A YAML tree in which every node keeps its file:line:column, so that any
 * later error can point at the text the user wrote. Built on libyaml. */
#ifndef DM_YAML_H
#define DM_YAML_H

#include <stddef.h>

#include "dm_error.h"

typedef enum dm_ykind { DM_Y_SCALAR, DM_Y_SEQ, DM_Y_MAP } dm_ykind;

typedef struct dm_ynode dm_ynode;
struct dm_ynode {
  dm_ykind kind;
  const char *file; /* owned by the document */
  int line, col;    /* 1-based */
  char *str;        /* scalar text */
  int plain;        /* scalar was unquoted */
  size_t n;         /* sequence items or mapping pairs */
  dm_ynode **items; /* sequence items, or mapping values */
  dm_ynode **keys;  /* mapping keys (scalars) */
};

typedef struct dm_ydoc dm_ydoc;

/* Limits against hostile input: nesting depth (alias loops too), the
 * model's size in bytes, nodes and entries, and how far aliases may expand
 * (copies of nodes beyond twice the document's own plus this many). */
#define DM_YAML_MAX_DEPTH 64
#define DM_YAML_MAX_BYTES (16 << 20)
/* Checked while the text is read, before any tree is built: nodes in the
 * document (about 300 bytes of memory each while loading: 600 MB), and
 * entries in one mapping or list (the components and the connections:
 * DM_MODEL_MAX_COMPONENTS). */
#define DM_YAML_MAX_NODES 2000000
#define DM_YAML_MAX_ENTRIES 100000
#define DM_YAML_EXTRA_NODES 100000

int dm_yaml_load_file(const char *path, dm_ydoc **out, dm_error *err);
int dm_yaml_load_string(const char *name, const char *text, size_t len,
                        dm_ydoc **out, dm_error *err);
void dm_yaml_free(dm_ydoc *doc);
const dm_ynode *dm_yaml_root(const dm_ydoc *doc);

/* Value of key in a mapping, or NULL. */
const dm_ynode *dm_yaml_get(const dm_ynode *map, const char *key);
/* Key node of key in a mapping (for error locations), or NULL. */
const dm_ynode *dm_yaml_key(const dm_ynode *map, const char *key);
const char *dm_yaml_kind_name(dm_ykind k);

/* Sets DM_EINPUT with "file:line:col: " + message. */
int dm_yaml_error(dm_error *err, const dm_ynode *at, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));
/* Checks a node's kind; error names `what` (e.g. "key 'components'"). */
int dm_yaml_expect(const dm_ynode *n, dm_ykind kind, const char *what,
                   dm_error *err);
/* Checks that every key of a mapping is in the NULL-terminated `allowed`
 * list; the error suggests the closest allowed key. */
int dm_yaml_check_keys(const dm_ynode *map, const char *const *allowed,
                       const char *what, dm_error *err);

/* A new document: over on top of base (mappings merge key by key,
 * recursively; anything else in over replaces base), without the
 * top-level key `skip` (may be NULL). Nodes keep their file:line:col,
 * whose file names belong to the source documents: keep those alive. */
int dm_yaml_merge(const dm_ynode *base, const dm_ynode *over, const char *skip,
                  const char *name, dm_ydoc **out, dm_error *err);

/* Building documents (used to flatten composite components). A deep copy
 * of n, keeping every file:line:col (so keep the source documents alive);
 * NULL when out of memory. */
dm_ynode *dm_yaml_clone(const dm_ynode *n);
/* Frees a tree of nodes from dm_yaml_clone or built with malloc, which no
 * document owns; each node and string is owned by exactly one parent. */
void dm_yaml_node_free(dm_ynode *n);
/* A document that owns root (freed on failure too). */
int dm_yaml_adopt(const char *name, dm_ynode *root, dm_ydoc **out,
                  dm_error *err);

/* A scalar quantity with optional unit, converted to SI for si_unit; the
 * error names the location and `what` (e.g. "parameter 'V' of 'ch1'"). */
int dm_yaml_quantity(const dm_ynode *n, const char *si_unit, const char *what,
                     double *out, dm_error *err);
#endif

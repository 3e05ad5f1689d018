/* Composite components: a component type made of other components and
 * their connections, declared under `composites:` in a model file and
 * flattened into plain components when the model loads (see
 * docs/composites.md). The rest of the engine never sees a composite. */
#ifndef DM_COMPOSITE_H
#define DM_COMPOSITE_H

#include <stddef.h>

#include "dm_error.h"
#include "dm_registry.h"
#include "dm_yaml.h"

/* A composite may contain composites, this many deep. */
#define DM_COMPOSITE_MAX_DEPTH 8
/* The flat components may take this many YAML nodes (a bound against
 * hostile files: composites multiply). */
#define DM_COMPOSITE_MAX_NODES 1000000

/* A command-line override COMP.KEY=VALUE (COMP may contain dots: the path
 * of an inner component or of a composite instance). */
typedef struct dm_composite_set {
  char *comp, *key;
  const dm_ynode *value;
  int used;
} dm_composite_set;

/* If root has `composites:`, *out is a new document: root without that
 * key, with every instance of a composite replaced by its inner components
 * (named "outer.inner"), its inner nodes ("outer.node"), its ports by the
 * parent's nodes they are connected to, and each parameter reference
 * `$name` by the value the instance gives (or --set, or the default).
 * --set values addressed to a composite instance's parameters are marked
 * used. The new nodes keep the file:line:col of the text they came from
 * (inner components: inside the composite's definition), so root's
 * documents must outlive *out. Without `composites:`, *out is NULL and
 * root is to be used as it is. reg: the types already known, which a
 * composite may not redefine. */
int dm_composite_flatten(const dm_ynode *root, const dm_registry *reg,
                         dm_composite_set *sets, size_t n_sets, dm_ydoc **out,
                         dm_error *err);

#endif

/* Component types by name: built-ins and plugins share one table. */
#ifndef DM_REGISTRY_H
#define DM_REGISTRY_H

#include "dm_component.h"

/* dm_registry_add and dm_registry_add_all are public: dm_component.h. A
 * type of an older minor ABI is registered as a copy whose fields beyond
 * its table are zero (dm_registry_find returns the copy; dm_registry_remove
 * takes either). */
int dm_registry_new(dm_registry **out, dm_error *err);
void dm_registry_free(dm_registry *reg);
const dm_component_type *dm_registry_find(const dm_registry *reg,
                                          const char *name);
size_t dm_registry_count(const dm_registry *reg);
const dm_component_type *dm_registry_at(const dm_registry *reg, size_t i);
/* Closest registered name to `name` (edit distance), or NULL. */
const char *dm_registry_suggest(const dm_registry *reg, const char *name);

/* Keeps a plugin's library handle open until dm_registry_free (whose types
 * live in it). */
int dm_registry_keep_handle(dm_registry *reg, void *handle, dm_error *err);
/* Forgets the types added after the first n (a plugin that failed half
 * way). */
void dm_registry_truncate(dm_registry *reg, size_t n);
/* Forgets one type (a model's equation types, when the model is freed). */
void dm_registry_remove(dm_registry *reg, const dm_component_type *type);

/* The ABI rule (dm_component.h): DM_OK if a table or plugin built for
 * ABI abi may be used, else DM_EINPUT with "WHAT was built for component
 * ABI 2.0, this damperlab has ABI 1.1; REBUILD" (a newer minor: "...;
 * update damperlab or REBUILD"). */
int dm_registry_abi_check(int abi, const char *what, const char *rebuild,
                          dm_error *err);

/* Small helpers shared by the registry and the model loader. */
size_t dm_edit_distance(const char *a, const char *b);

#endif

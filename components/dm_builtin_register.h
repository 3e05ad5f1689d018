/* The built-in component types, for a prepared simulation:
 * dm_sim_open(dm_builtin_register, "model.yaml", ...). Public (installed);
 * the tables of the types themselves are in dm_builtin.h. */
#ifndef DM_BUILTIN_REGISTER_H
#define DM_BUILTIN_REGISTER_H

#include "dm_component.h"
#include "dm_error.h"
#include "dm_export.h"

/* Adds every built-in type to reg (a dm_sim_types_fn, core/dm_sim.h). A
 * function of your own may call it and then dm_registry_add your types. */
DM_API int dm_builtin_register(dm_registry *reg, dm_error *err);

#endif

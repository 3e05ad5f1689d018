/* The built-in component types, for the registry. */
#ifndef DM_BUILTIN_H
#define DM_BUILTIN_H

#include "dm_builtin_register.h"
#include "dm_component.h"
#include "dm_registry.h"

/* Groups of built-in types, each NULL-terminated, in the order `damper
 * list` shows them. Each group is listed in its own file (dm_builtin.c for
 * the basic set, group_<name>.c for the others), so that adding a type
 * touches one small table. */
extern const dm_component_type *const dm_types_basic[];
extern const dm_component_type *const dm_types_volumes[];
extern const dm_component_type *const dm_types_restrictions[];
extern const dm_component_type *const dm_types_valves[];
extern const dm_component_type *const dm_types_mechanics[];
/* All groups, NULL-terminated. */
extern const dm_component_type *const *const dm_builtin_groups[];

extern const dm_component_type dm_type_chamber;
extern const dm_component_type dm_type_orifice;
extern const dm_component_type dm_type_laminar_restriction;
extern const dm_component_type dm_type_flow_source;
extern const dm_component_type dm_type_pressure_source;
extern const dm_component_type dm_type_mass;
extern const dm_component_type dm_type_spring;
extern const dm_component_type dm_type_linear_damper;
extern const dm_component_type dm_type_fixed;
extern const dm_component_type dm_type_position_source;
extern const dm_component_type dm_type_force_source;

#endif

/* Valves: shim disc stacks from geometry, check valves and blow-offs. */
#include "dm_builtin.h"

extern const dm_component_type dm_type_shim_stack;
extern const dm_component_type dm_type_shim_stack_thermal;
extern const dm_component_type dm_type_shim_stack_fe;

const dm_component_type *const dm_types_valves[] = {
    &dm_type_shim_stack,
    &dm_type_shim_stack_thermal,
    &dm_type_shim_stack_fe,
    NULL,
};

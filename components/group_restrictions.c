/* Restrictions: bleed needle with clicks, annular piston leakage, check
 * valves and blow-offs; the thermal variants of the viscous restrictions
 * (a heat port: viscosity from the oil temperature, dissipation out). */
#include "dm_builtin.h"

extern const dm_component_type dm_type_bleed;
extern const dm_component_type dm_type_annular_leakage;
extern const dm_component_type dm_type_check_valve;
extern const dm_component_type dm_type_check_valve_dynamic;
extern const dm_component_type dm_type_bleed_thermal;

const dm_component_type *const dm_types_restrictions[] = {
    &dm_type_bleed,         &dm_type_annular_leakage,
    &dm_type_check_valve,   &dm_type_check_valve_dynamic,
    &dm_type_bleed_thermal, NULL,
};

/* Restrictions: bleed needle with clicks, annular piston leakage, check
 * valves and blow-offs; the thermal variants of the viscous restrictions
 * (a heat port: viscosity from the oil temperature, dissipation out). */
#include "dm_builtin.h"

extern const dm_component_type dm_type_bleed;
extern const dm_component_type dm_type_annular_leakage;
extern const dm_component_type dm_type_check_valve;
extern const dm_component_type dm_type_check_valve_dynamic;
extern const dm_component_type dm_type_bleed_thermal;
extern const dm_component_type dm_type_orifice_thermal;
extern const dm_component_type dm_type_laminar_restriction_thermal;
extern const dm_component_type dm_type_annular_leakage_thermal;
extern const dm_component_type dm_type_check_valve_thermal;

/* One type per line, so that adding one is one line. */
/* clang-format off */
const dm_component_type *const dm_types_restrictions[] = {
    &dm_type_bleed,
    &dm_type_annular_leakage,
    &dm_type_check_valve,
    &dm_type_check_valve_dynamic,
    &dm_type_bleed_thermal,
    &dm_type_orifice_thermal,
    &dm_type_laminar_restriction_thermal,
    &dm_type_annular_leakage_thermal,
    &dm_type_check_valve_thermal,
    NULL,
};
/* clang-format on */

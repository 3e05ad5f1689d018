/* Oil volumes: moving-boundary chambers with cavitation, gas springs, reserve
 * chambers, gas coming out of solution; and the heat the oil stores and loses
 * (the thermal domain: heat capacity, conductance to the ambient, ambient
 * temperature). */
#include "dm_builtin.h"

extern const dm_component_type dm_type_piston_chamber;
extern const dm_component_type dm_type_gas_spring;
extern const dm_component_type dm_type_gas_spring_thermal;
extern const dm_component_type dm_type_gas_spring_heated;
extern const dm_component_type dm_type_gas_reservoir;
extern const dm_component_type dm_type_gas_release;
extern const dm_component_type dm_type_heat_capacity;
extern const dm_component_type dm_type_thermal_conductance;
extern const dm_component_type dm_type_temperature_source;

/* One type per line, so that adding one is one line. */
/* clang-format off */
const dm_component_type *const dm_types_volumes[] = {
    &dm_type_piston_chamber,
    &dm_type_gas_spring,
    &dm_type_gas_spring_thermal,
    &dm_type_gas_spring_heated,
    &dm_type_gas_reservoir,
    &dm_type_gas_release,
    &dm_type_heat_capacity,
    &dm_type_thermal_conductance,
    &dm_type_temperature_source,
    NULL,
};
/* clang-format on */

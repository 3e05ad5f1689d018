/* Physical units: parsing quantities such as "35 bar" and converting them to
 * SI.
 *
 * A unit expression is a product of atoms, each with an optional SI prefix
 * and an optional integer power, joined by '*' and '/' and read strictly left
 * to right: "N*s/m" is N*s*m^-1 and "m^3/s/Pa" is m^3*s^-1*Pa^-1 (there are
 * no parentheses). Spaces are allowed around '*' and '/'. "1" is the
 * dimensionless unit. degC and degF are absolute temperatures and must stand
 * alone. Dimensions are checked over m, kg, s and K; angles (rad, deg) are
 * dimensionless. */
#ifndef DM_UNITS_H
#define DM_UNITS_H

#include <stddef.h>

#include "dm_error.h"

/* Parses a quantity such as "17.6 mm", "35 bar", "30 l/min", "25 degC" or
 * "1e-3" and converts it to the expected unit expression si_unit ("Pa",
 * "m^3/s", "1", ...). A bare number is taken as already in si_unit. On error
 * returns DM_EINPUT with a message without location (the caller prefixes
 * file:line:col), e.g.
 *   unknown unit 'bsr' in '35 bsr'
 *   '5 kN' is a force [N], expected a pressure [Pa]
 *   '12 mm xyz' is not a number with a unit
 * An si_unit that is not a valid unit expression is a bug: DM_EINTERNAL. */
int dm_units_convert(const char *text, const char *si_unit, double *value,
                     dm_error *err);

/* As dm_units_convert, for a difference of two values such as a noise
 * level: the offset of degC and degF is not applied, so "2 degC" is 2 K
 * and "0.9 degF" is 0.5 K. */
int dm_units_convert_diff(const char *text, const char *si_unit, double *value,
                          dm_error *err);

/* Scale and offset such that value_SI = scale * value_in_unit + offset, for
 * a unit expression like "mm", "bar", "l/min", "degC"; checks that it has the
 * dimension of si_unit. Used for CSV column headers like "x [mm]". */
int dm_units_factor(const char *unit, const char *si_unit, double *scale,
                    double *offset, dm_error *err);

/* Checks that a unit expression is understood (used to validate the units
 * declared in component tables). */
int dm_units_valid(const char *unit, dm_error *err);

/* Human name of the quantity of a unit expression, e.g. "pressure" for "Pa"
 * or "bar", "volume flow" for "m^3/s", "dimensionless" for "1"; the unit
 * expression itself if no name is known or it does not parse. Writes into buf
 * (truncating) and returns buf ("" if buf is NULL or len is 0). */
const char *dm_units_describe(const char *unit, char *buf, size_t len);

#endif

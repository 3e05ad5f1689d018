/* damperlab: the one header a program that embeds the simulator includes
 * (docs/api.md). It declares everything libdamperlab.so exports:
 *   dm_error.h      error codes and the caller-owned message
 *   dm_sim.h        the prepared simulation: open a model once, handles
 *                   for parameters, inputs and outputs, run or step
 *   dm_component.h  the component ABI: a type table of your own, for a
 *                   plugin or for dm_registry_add in a dm_sim_types_fn
 *   dm_builtin_register.h  the built-in types (a dm_sim_types_fn)
 *   dm_version.h    the library's version and ABI
 * Link with `pkg-config --libs damperlab` or CMake's damperlab::damperlab.
 * The library never prints; one dm_sim is used by one thread at a time. */
#ifndef DAMPERLAB_H
#define DAMPERLAB_H

/* The system headers the others use, outside extern "C" (C++'s math.h
 * declares templates). */
#include <math.h>
#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

#include "dm_builtin_register.h"
#include "dm_component.h"
#include "dm_error.h"
#include "dm_sim.h"
#include "dm_version.h"

#ifdef __cplusplus
}
#endif

#endif

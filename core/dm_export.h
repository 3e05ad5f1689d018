/* What libdamperlab.so exports. The library is compiled with hidden
 * visibility: only declarations marked DM_API are visible to programs and
 * plugins; everything else (model, netlist, solver internals) stays
 * private to the library. Installed with the public headers. */
#ifndef DM_EXPORT_H
#define DM_EXPORT_H

#if defined(__GNUC__) || defined(__clang__)
#define DM_API __attribute__((visibility("default")))
/* A printf-like function: the compiler checks the format's arguments. */
#define DM_PRINTF(fmt, args) __attribute__((format(printf, fmt, args)))
/* Every function declared between DM_API_BEGIN and DM_API_END is
 * exported: for a header that is public as a whole (core/dm_sim.h). */
#define DM_API_BEGIN _Pragma("GCC visibility push(default)")
#define DM_API_END _Pragma("GCC visibility pop")
#else
#define DM_API
#define DM_PRINTF(fmt, args)
#define DM_API_BEGIN
#define DM_API_END
#endif

#endif

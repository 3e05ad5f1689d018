/* The component interface: one static, const table per component type.
 *
 * A component sees only its local unknowns, numbered
 *   [0, n_ports)                across variable of each port (p, x or T)
 *   [n_ports, n_ports + n_vars) its internal unknowns
 * and writes one local residual per local unknown:
 *   F[k], k < n_ports   the through variable INTO the component at port k
 *                       (flow Q, force F or heat flow Q_flow); the engine
 *                       adds it to the balance equation of the node the
 *                       port sits on;
 *   F[n_ports + j]      the residual of internal equation j.
 * The engine gathers y, y' into local arrays and scatters F and the local
 * Jacobian into the global residual and CSC matrix. A component never sees
 * IDA, never allocates in residual/jacobian, never prints. */
#ifndef DM_COMPONENT_H
#define DM_COMPONENT_H

#include <math.h>
#include <stddef.h>

#include "dm_error.h"
#include "dm_export.h"

/* The version of this interface, major.minor (SQLite's iVersion rule).
 *   major  bumped on an incompatible change: a type built for another
 *          major is refused ("rebuild it");
 *   minor  bumped when fields are appended to struct dm_component_type
 *          (which is append-only): a type built for an older minor of the
 *          same major is accepted, and the fields its shorter table lacks
 *          read as absent (NULL, 0); a newer minor than the library's is
 *          refused.
 * A type stores both in abi_version, major in the low 16 bits and minor
 * above (so the 1 of the first plugins reads as 1.0). History: 1.0 the
 * table up to destroy; 1.1 appended rate. */
#define DM_ABI_MAJOR 1
#define DM_ABI_MINOR 1
#define DM_ABI_MAKE(major, minor)                                              \
  ((int)((unsigned)(major) | (unsigned)(minor) << 16))
#define DM_ABI_MAJOR_OF(v) ((int)((unsigned)(v)&0xffffu))
#define DM_ABI_MINOR_OF(v) ((int)((unsigned)(v) >> 16 & 0x7fffu))
#define DM_ABI_VERSION DM_ABI_MAKE(DM_ABI_MAJOR, DM_ABI_MINOR)

/* Append-only (plugins store these numbers). Through is always INTO the
 * component; core/dm_domain.h holds the names, units and scales. */
typedef enum dm_domain {
  DM_HYDRAULIC = 0,     /* across p [Pa], through Q [m^3/s] */
  DM_TRANSLATIONAL = 1, /* across x [m], through F [N] */
  DM_THERMAL = 2        /* across T [K] (absolute), through heat flow [W] */
} dm_domain;

enum dm_port_flags {
  /* The across variable is a state of this component's own dynamics (a
   * mass: x' = v with m v' = F). The node is differential and must not be
   * prescribed by a source: that would be a higher-index DAE. */
  DM_PORT_STATE = 1u << 0,
  /* The component prescribes this across variable (a source). */
  DM_PORT_PRESCRIBES = 1u << 1,
  /* The equations use the time derivative of the across variable (a
   * chamber's p', a damper's x'). The node is differential unless a source
   * prescribes it (then the source supplies the derivative at t0). */
  DM_PORT_DERIV = 1u << 2
};

typedef struct dm_port_def {
  const char *name;
  dm_domain domain;
  unsigned flags;
  const char *doc;
} dm_port_def;

typedef enum dm_param_kind {
  DM_PARAM_REAL = 0,   /* a number with a unit */
  DM_PARAM_SIGNAL = 1, /* a function of time: number, input name or inline */
  DM_PARAM_TEXT = 2    /* free text, parsed by the component's setup */
} dm_param_kind;

enum dm_param_flags {
  DM_PARAM_REQUIRED = 1u << 0, /* no default: must be given */
  DM_PARAM_MIN_OPEN = 1u << 1, /* value must be > min (not >=) */
  DM_PARAM_INTEGER = 1u << 2   /* value must be a whole number */
};

typedef struct dm_param_def {
  const char *name;
  const char *unit; /* SI unit expression, "1" for dimensionless */
  double def;       /* default value in SI (ignored if REQUIRED or TEXT) */
  double min, max;  /* valid range, inclusive unless MIN_OPEN */
  const char *doc;
  dm_param_kind kind;
  unsigned flags;
} dm_param_def;

/* Positional initializers so that no field is silently zero. */
#define DM_REAL(n, u, d, lo, hi, doc)                                          \
  { (n), (u), (d), (lo), (hi), (doc), DM_PARAM_REAL, 0u }
#define DM_REAL_POS(n, u, d, doc)                                              \
  { (n), (u), (d), 0.0, HUGE_VAL, (doc), DM_PARAM_REAL, DM_PARAM_MIN_OPEN }
#define DM_REAL_REQ(n, u, lo, hi, doc)                                         \
  { (n), (u), 0.0, (lo), (hi), (doc), DM_PARAM_REAL, DM_PARAM_REQUIRED }
#define DM_REAL_REQ_POS(n, u, doc)                                             \
  {                                                                            \
    (n), (u), 0.0, 0.0, HUGE_VAL, (doc), DM_PARAM_REAL,                        \
        DM_PARAM_REQUIRED | DM_PARAM_MIN_OPEN                                  \
  }
#define DM_SIGNAL(n, u, d, doc)                                                \
  { (n), (u), (d), -HUGE_VAL, HUGE_VAL, (doc), DM_PARAM_SIGNAL, 0u }

typedef struct dm_var_def {
  const char *name;
  const char *unit;
  int differential; /* 1: its derivative appears (a state); 0: algebraic */
  double nominal;   /* typical magnitude: scales absolute tolerance */
  const char *doc;
} dm_var_def;

typedef struct dm_output_def {
  const char *name;
  const char *unit;
  const char *doc;
} dm_output_def;

/* A function of time (input): value and derivative (dvdt may be NULL).
 * Opaque. */
typedef struct dm_signal dm_signal;
DM_API double dm_signal_eval(const dm_signal *s, double t, double *dvdt);

typedef struct dm_component_type dm_component_type;

/* Instance memory is owned by the engine; `data` is instance_size bytes,
 * zeroed, for the type's own use (precomputed constants, discrete state). */
typedef struct dm_instance {
  const dm_component_type *type;
  const char *name;
  const double *p;             /* parameter values, SI, in table order;
                                  fixed from setup on (a fit re-creates
                                  the instances) */
  const dm_signal *const *sig; /* per parameter; set for SIGNAL kind */
  const char *const *text;     /* per parameter; set for TEXT kind */
  void *data;
} dm_instance;

typedef struct dm_eval {
  double t;
  const double *y;  /* local unknowns */
  const double *yp; /* their time derivatives */
} dm_eval;

/* Given to setup: declares which local Jacobian entries can be nonzero. */
typedef struct dm_builder dm_builder;
/* Entry (row, col) of the local Jacobian may be nonzero (in y or y').
 * Returns 0, or DM_ENOMEM / DM_EINTERNAL (index out of range). The pattern
 * is what setup declares (possibly empty); a type without setup gets a
 * dense local block. */
DM_API int dm_builder_depends(dm_builder *b, int row, int col);
/* Declares every entry of the local block, or the n listed (row, col)
 * entries; on failure err names the entry. */
DM_API int dm_builder_depends_dense(dm_builder *b, dm_error *err);
DM_API int dm_builder_depends_list(dm_builder *b, const int (*entries)[2],
                                   size_t n, dm_error *err);

struct dm_component_type {
  int abi_version; /* DM_ABI_VERSION: major and minor, see above */
  const char *name;
  const char *doc;
  const dm_port_def *ports;
  size_t n_ports;
  const dm_param_def *params;
  size_t n_params;
  const dm_var_def *vars;
  size_t n_vars;
  const dm_output_def *outputs;
  size_t n_outputs;
  size_t instance_size;

  /* Checks parameters together, precomputes, declares the pattern.
   * Optional. Errors name the parameter; the engine adds the instance. */
  int (*setup)(dm_instance *inst, dm_builder *b, dm_error *err);
  /* Initial values and guesses of the local unknowns. y and yp arrive
   * holding the current guesses; write only what the type knows. Called
   * twice: all non-sources, then sources, then both again, so that a type
   * can start from what a source prescribes. Optional (internal unknowns
   * then start at 0). */
  int (*init)(dm_instance *inst, double t0, double *y, double *yp,
              dm_error *err);
  /* Residual: 0 ok, >0 recoverable (IDA retries with smaller step), <0
   * fatal. Required. */
  int (*residual)(dm_instance *inst, const dm_eval *ev, double *F);
  /* dF/dy + cj dF/dy' as a row-major n_local x n_local block, zeroed by the
   * engine. Optional: without it the engine uses local finite differences. */
  int (*jacobian)(dm_instance *inst, const dm_eval *ev, double cj, double *J);
  /* Values of the named outputs (n_outputs of them). Optional. */
  int (*output)(dm_instance *inst, const dm_eval *ev, double *out);
  /* Root functions for discrete events; optional. */
  int n_roots;
  int (*roots)(dm_instance *inst, const dm_eval *ev, double *g);
  /* Called when roots were found (which[k] = +1 rising, -1 falling, 0 not).
   * Returns 1 if a discrete state changed (the engine re-initializes), 0 if
   * not, <0 on error. */
  int (*event)(dm_instance *inst, const dm_eval *ev, const int *which,
               dm_error *err);
  void (*destroy)(dm_instance *inst);
  /* For types with DM_PORT_PRESCRIBES ports: the exact time derivative at
   * t of each prescribed across variable (rate[k] for port k; entries of
   * other ports are ignored). The engine hands it to every component on
   * that node in place of IDA's y', so a prescribed motion driving a
   * damper stays an index-1 DAE. Optional: without it, IDA's y' (a BDF
   * difference of the prescribed values) is used. Since ABI 1.1 (a 1.0
   * table has none). */
  int (*rate)(dm_instance *inst, double t, double *rate);
  /* ABI 1.1 ends here. A new field goes below, with DM_ABI_MINOR bumped and
   * the new table size listed in core/dm_registry.c. */
};

/* The registry a simulation looks types up in (core/dm_sim.h: a
 * dm_sim_types_fn fills it). Opaque. */
typedef struct dm_registry dm_registry;
/* Validates a type table (ABI version, names, units, ranges, defaults)
 * and adds it; errors name the type and the field. The table must outlive
 * the registry (a static const table does). */
DM_API int dm_registry_add(dm_registry *reg, const dm_component_type *type,
                           dm_error *err);
/* Adds each type of a NULL-terminated list. */
DM_API int dm_registry_add_all(dm_registry *reg,
                               const dm_component_type *const *types,
                               dm_error *err);

static inline size_t dm_type_n_local(const dm_component_type *t) {
  return t->n_ports + t->n_vars;
}

#endif

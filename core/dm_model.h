/* YAML -> model description. Every value keeps the YAML node it came from
 * so that later stages (netlist, solver) can point at the user's text. */
#ifndef DM_MODEL_H
#define DM_MODEL_H

#include "dm_component.h"
#include "dm_registry.h"
#include "dm_signal.h"
#include "dm_strmap.h"
#include "dm_yaml.h"

/* Component and node names are at most this long (paths and messages are
 * built from them). */
#define DM_MODEL_MAX_NAME 128
/* At most this many components, and nodes in `connections` (far beyond a
 * damper; a bound so that a generated or hostile file fails with a message
 * rather than exhausting memory in the netlist and the solver). */
#define DM_MODEL_MAX_COMPONENTS 100000
/* A model may extend another, which may extend another: this many deep. */
#define DM_MODEL_MAX_EXTENDS 8

typedef enum dm_linsol { DM_LINSOL_KLU = 0, DM_LINSOL_DENSE = 1 } dm_linsol;
/* IDA's variable steps, or fixed steps of h for real time (dm_fixed.h). */
typedef enum dm_method {
  DM_METHOD_VARIABLE = 0,
  DM_METHOD_FIXED = 1
} dm_method;

typedef struct dm_solver_opts {
  double t0, t_end, dt_out;
  double rtol, atol; /* atol scales each unknown's nominal value */
  double max_step;   /* 0: no limit */
  long max_steps;    /* internal steps between two output times */
  dm_linsol linsol;
  double max_wall_time; /* s of wall-clock time per run; 0: no limit */
  dm_method method;
  double h;        /* the fixed step [s] (method fixed) */
  long max_newton; /* Newton iterations per fixed step */
} dm_solver_opts;

typedef struct dm_model_comp {
  char *name;
  const dm_component_type *type;
  const dm_ynode *where;  /* the component's mapping */
  double *p;              /* per parameter, SI */
  dm_signal **sig;        /* per parameter (SIGNAL kind) */
  char **text;            /* per parameter (TEXT kind) */
  const dm_ynode **pnode; /* where each parameter was given, NULL: default */
  long *port_node;        /* per port: node index, -1 while unconnected */
} dm_model_comp;

typedef struct dm_model_port_ref {
  size_t comp, port;
  const dm_ynode *where;
} dm_model_port_ref;

typedef struct dm_model_node {
  char *name;
  const dm_ynode *where;
  size_t n_ports;
  dm_model_port_ref *ports;
} dm_model_node;

typedef struct dm_model_output {
  char *path;
  const dm_ynode *where;
} dm_model_output;

typedef struct dm_model {
  char *file, *dir, *name;
  size_t n_docs;
  dm_ydoc **docs; /* the model file and --set values; own every node */
  size_t n_comps, n_nodes, n_outputs;
  dm_model_comp *comps;
  dm_model_node *nodes;
  dm_model_output *outputs;
  dm_solver_opts opts;
  /* The model file's mapping after `extends` (sections the model itself
   * does not read, such as `experiment` and `fit`, are found here). */
  const dm_ynode *root;
  dm_strmap comp_index, node_index; /* names -> indices */
  /* Types declared by equations under `types:`; registered in `reg` while
   * the model lives. */
  size_t n_types;
  dm_component_type **types;
  dm_registry *reg;
} dm_model;

/* Every {type: csv} input of the model covers the run t = t0 .. t1
 * (dm_signal_check_covers): one held constant past its data would drive
 * the run with a made-up motion. Checked at each run (the run's span may
 * differ from the file's solver section) and by damper check. */
int dm_model_check_covers(const dm_model *m, double t0, double t1,
                          dm_error *err);

/* Loads path; `sets` are n_sets command-line overrides "comp.param=VALUE"
 * or "solver.key=VALUE", applied as if written in the file. The plugins
 * the model lists are loaded into reg. */
int dm_model_load(const char *path, dm_registry *reg, const char *const *sets,
                  size_t n_sets, dm_model **out, dm_error *err);
/* As dm_model_load, from YAML text of len bytes; name stands for the file
 * in messages, and relative paths in the text start from dir (NULL: the
 * working directory). */
int dm_model_load_string(const char *name, const char *dir, const char *text,
                         size_t len, dm_registry *reg, const char *const *sets,
                         size_t n_sets, dm_model **out, dm_error *err);
void dm_model_free(dm_model *m);
/* Checks a value for parameter k of component c against its table (range,
 * whole number, finite); the message names parameter, component and type,
 * without a location. */
int dm_model_check_value(const dm_model_comp *c, size_t k, double v,
                         dm_error *err);
/* The values a run may write (samples x columns, time included): about
 * 17 bytes each as CSV text, so 850 MB. */
#define DM_MODEL_MAX_OUTPUT_VALUES 50000000
/* Refuses, before the run, output of more than DM_MODEL_MAX_OUTPUT_VALUES
 * values: the samples from t_start to t_end at dt_out times n_cols output
 * columns plus time. */
int dm_model_check_output(const dm_model *m, size_t n_cols, dm_error *err);
/* The same check for a time span and output step of a model file (a
 * prepared simulation's, dm_sim_get_time). */
int dm_model_check_span(const char *file, double t0, double t_end,
                        double dt_out, size_t n_cols, dm_error *err);
/* Index of a component by name, or -1. */
long dm_model_find_comp(const dm_model *m, const char *name);
long dm_model_find_node(const dm_model *m, const char *name);
/* Index of a parameter of a type by name, or -1. */
long dm_type_find_param(const dm_component_type *t, const char *name);
long dm_type_find_port(const dm_component_type *t, const char *name);

#endif

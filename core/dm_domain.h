/* What the engine knows about each physical domain of dm_component.h, in
 * one table: names and units for messages, probes and `damper list`, the
 * nominal scale of the across variable (tolerances) and the value a node
 * starts from. Adding a domain: append it to dm_domain (dm_component.h)
 * and one row here (dm_domain.c); nothing else in the engine names a
 * domain. */
#ifndef DM_DOMAIN_H
#define DM_DOMAIN_H

#include "dm_component.h"

typedef struct dm_domain_info {
  const char *name;         /* "hydraulic": YAML, messages, `damper list` */
  const char *across;       /* probe / symbol name of the across variable */
  const char *across_unit;  /* its SI unit */
  const char *quantity;     /* "pressure": in messages */
  const char *rate;         /* probe name of its time derivative */
  const char *rate_unit;    /* SI unit of the derivative */
  const char *through;      /* probe name of the through variable */
  const char *through_unit; /* its SI unit */
  const char *balance;      /* "flow": the node's balance equation */
  double nominal;           /* typical magnitude of the across variable */
  double reference;         /* where a node starts unless told */
} dm_domain_info;

/* 1 if d is a known domain. */
int dm_domain_valid(int d);
/* The row of a valid domain (the hydraulic row for an invalid one, so that
 * a message never dereferences NULL; check with dm_domain_valid first). */
const dm_domain_info *dm_domain_get(dm_domain d);
/* The domain named name ("hydraulic", "translational", "thermal"); 0, or
 * -1 if there is none. */
int dm_domain_parse(const char *name, dm_domain *out);
/* The names of every domain, "a, b or c", for messages. */
const char *dm_domain_names(void);

/* Shorthands for the fields the engine uses most. */
double dm_domain_across_nominal(dm_domain d);
const char *dm_domain_across_name(dm_domain d);  /* "p", "x" or "T" */
const char *dm_domain_through_name(dm_domain d); /* "Q", "F" or "Q_flow" */

#endif

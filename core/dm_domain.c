#include "dm_domain.h"

#include <string.h>

/* Indexed by dm_domain. Nominals: 1 bar, 1 cm, 300 K. Temperatures are
 * absolute, so a thermal node starts at 20 C, never at 0 K. */
static const dm_domain_info domain_table[] = {
    [DM_HYDRAULIC] = {"hydraulic", "p", "Pa", "pressure", "dpdt", "Pa/s", "Q",
                      "m^3/s", "flow", 1e5, 1e5},
    [DM_TRANSLATIONAL] = {"translational", "x", "m", "position", "v", "m/s",
                          "F", "N", "force", 1e-2, 0.0},
    [DM_THERMAL] = {"thermal", "T", "K", "temperature", "dTdt", "K/s", "Q_flow",
                    "W", "heat flow", 300.0, 293.15},
};

enum { DOMAIN_N = sizeof domain_table / sizeof domain_table[0] };

int dm_domain_valid(int d) { return d >= 0 && d < DOMAIN_N; }

const dm_domain_info *dm_domain_get(dm_domain d) {
  return &domain_table[dm_domain_valid((int)d) ? (int)d : 0];
}

int dm_domain_parse(const char *name, dm_domain *out) {
  for (int d = 0; d < DOMAIN_N; d++)
    if (name && strcmp(name, domain_table[d].name) == 0) {
      *out = (dm_domain)d;
      return 0;
    }
  return -1;
}

const char *dm_domain_names(void) {
  return "hydraulic, translational or thermal";
}

double dm_domain_across_nominal(dm_domain d) {
  return dm_domain_get(d)->nominal;
}
const char *dm_domain_across_name(dm_domain d) {
  return dm_domain_get(d)->across;
}
const char *dm_domain_through_name(dm_domain d) {
  return dm_domain_get(d)->through;
}

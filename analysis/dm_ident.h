/* What measured data fix in a fit, in words a damper engineer reads:
 * which parameters are determined, which only loosely, which sit on a
 * bound (so their interval means nothing), and which pairs trade off
 * (the data fix a combination of them, not each one). */
#ifndef DM_IDENT_H
#define DM_IDENT_H

#include "dm_fit.h"

#define DM_IDENT_MAX_PAIRS 32
/* |correlation| above this: a trade-off */
#define DM_IDENT_CORR 0.95

typedef enum dm_ident_state {
  DM_IDENT_DETERMINED = 0, /* 95 % interval within 25 % of the value, or
                              within 10 % of the range */
  DM_IDENT_LOOSE = 1,      /* wider than that */
  DM_IDENT_AT_BOUND = 2    /* on a bound: the data push it further */
} dm_ident_state;

typedef struct dm_ident {
  size_t n_par;
  dm_ident_state state[128];
  size_t n_pairs;
  size_t pair[DM_IDENT_MAX_PAIRS][2];
  double pair_r[DM_IDENT_MAX_PAIRS];
} dm_ident;

void dm_ident_analyze(const dm_fit_result *r, dm_ident *id);
/* One paragraph (no trailing newline) into buf. */
void dm_ident_words(const dm_fit_result *r, const dm_ident *id, char *buf,
                    size_t len);
const char *dm_ident_state_name(dm_ident_state s);

#endif

/* The candidate model extensions of a diagnosis, one per physical effect
 * of the design notes ([Design] of docs/references.md), section 6. Each is a
 * real change built from the component library, written as a model file that
 * `extends` the baseline: a parameter the baseline holds fixed is freed (disc
 * friction between the shims, entrained air, the gas-release pressure), a
 * component is added (a seal, a compliant volume), or components are swapped
 * for their richer variants (restrictions with a heat port, and the oil's heat
 * capacity). The fit section of the file frees the effect's parameters
 * and starts the baseline's from their fitted values. */
#ifndef DM_EFFECTS_H
#define DM_EFFECTS_H

#include "dm_fit.h"
#include "dm_study.h"

#define DM_EFFECT_COUNT 8
/* nodes a candidate may add components to */
#define DM_EFFECT_MAX_NODES 256

struct effects_out;
/* One entry of the table of candidates: its id, its physics in one line,
 * and the operation that writes its part of a candidate model (returns 1,
 * 0 when the effect cannot apply to the model, or a negated DM_E* code) */
typedef struct dm_effect {
  const char *id;
  const char *physics;
  int (*write)(struct effects_out *o);
} dm_effect;

/* none, disc_friction, compressibility, cavitation, gas_release, thermal,
 * seal_friction, compliance */
extern const dm_effect dm_effects[DM_EFFECT_COUNT];

/* Writes the candidate of effect k for the baseline study s (with the
 * loaded baseline model m, its registry and its fit base) to path. When the
 * effect cannot apply to this model (no component it acts on), writes nothing,
 * sets *applicable = 0 and says why in reason. The names of the effect's
 * own fitted parameters go to effect_params (comma-separated), and to
 * null_value the value of the first of them at which the candidate is the
 * baseline (INFINITY: as it grows without bound, a heat capacity or a
 * stiffness; NAN: the effect has no parameter). */
int dm_effect_write(size_t k, const dm_registry *reg, const dm_model *m,
                    const dm_study *s, const char *const *sets, size_t n_sets,
                    const dm_fit_result *base, const char *path,
                    int *applicable, char *reason, size_t reason_len,
                    char *effect_params, size_t ep_len, double *null_value,
                    dm_error *err);

#endif

/* Solver tolerances from the accuracy a command reports (issue 15): a
 * command states the resolution of its figures as a share of their scale
 * (a sweep's forces as a share of each run's peak force) and runs the
 * solver at a tenth of it. The tolerances are IDA's: rtol, and atol as a
 * share of each unknown's nominal scale (the var defs' nominals: Pa for a
 * pressure, m for a lift), so that one share serves every unknown. A
 * user's --set solver.rtol / solver.atol wins. */
#ifndef DM_ACCURACY_H
#define DM_ACCURACY_H

#include <stddef.h>

/* Measured on the monotube's thesis stencil (docs/performance.md): the
 * sweep's forces move by about rtol times the run's peak force (0.9 to
 * 1.4), so a tenth of the resolution keeps them within it with margin. */
#define DM_ACCURACY_SAFETY 10.0

/* The rtol (and the atol share of the nominals) for figures resolved to
 * share of their scale, clamped to [1e-9, 1e-3]. */
double dm_accuracy_rtol(double share);

/* Which of solver.rtol and solver.atol the sets ("comp.param=value")
 * give: bit 1 rtol, bit 2 atol. */
int dm_accuracy_user_tol(const char *const *sets, size_t n_sets);

/* The --set texts that apply tol as rtol and atol, in the caller's
 * buffers of 64 chars each: returns how many (0 or 2) were written to
 * out[]. None if the user gave either: a user's rtol keeps the model's
 * atol and the other way round (a reference run at a tight rtol must not
 * get a loose atol from here). */
size_t dm_accuracy_sets(double tol, const char *const *sets, size_t n_sets,
                        char out[2][64]);

#endif

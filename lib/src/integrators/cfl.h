/* cfl: the adaptive time step (integrator.adaptive): the smallest of integrator.dt and the
 * scheme's CFL limit from the current rates (Monaghan's velocity and force criteria).
 *
 * Invariants: the maxima are exact, so the step does not depend on the thread or rank
 * count. */
#ifndef SPH_CFL_H
#define SPH_CFL_H

#include "state.h"

#ifdef __cplusplus
extern "C" {
#endif

double cfl_dt(const sph_sim *sim);

#ifdef __cplusplus
}
#endif
#endif

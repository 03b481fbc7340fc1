/* boundary: wall collisions (docs/METHOD.md (4.12)): a particle that crossed a wall is put
 * back on it and its velocity becomes v - (1 + lambda)(v . n) n when it moves outward.
 *
 * Invariants:
 * - Walls are the domain box faces (unless the scene turns them off; the face opposite
 *   gravity is open when walls.open_top, and an outlet face has no wall), the scene's planes
 *   and the surfaces of its solids (boundary.solids, against the nearest surface point and
 *   its outward normal), applied in that fixed order, so the result does not depend on
 *   thread count.
 * - The mechanical energy the responses change (kinetic + potential, put-back included) is
 *   summed per particle and returned as wall_loss (positive = removed). */
#ifndef SPH_BOUNDARY_H
#define SPH_BOUNDARY_H

#include "state.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Response of one velocity to a wall with unit normal n pointing into the fluid: only an
 * outward-moving particle (v . n < 0) is reflected. */
static inline void boundary_reflect(int dim, double *v, const double *n, double lambda)
{
    double vn = 0.0;
    for (int k = 0; k < dim; k++)
        vn += v[k] * n[k];
    if (vn < 0.0)
        for (int k = 0; k < dim; k++)
            v[k] -= (1.0 + lambda) * vn * n[k];
}

/* Applies every wall to positions and velocities (and to the integrator's second velocity
 * f.vel_aux, when it has one). Returns the energy removed (J). */
double boundary_apply(sph_sim *sim);

/* Outlets (boundary.outlets): fluid particles beyond an outlet face leave the registry;
 * their mass and energy (kinetic + potential) go to sim->stats (outflow_mass,
 * outflow_energy). Collective; the kept particles keep their order. Out of memory: nothing
 * is removed this step (the domain check then names the particle). */
void boundary_outflow(sph_sim *sim);

/* Inlet buffers (boundary.inlets): a fluid particle less than one kernel support downstream
 * of an inlet's face, within its extent, moves at the inlet's velocity (and so does the
 * integrator's second velocity): the entering layers keep their spacing and the inflow its
 * rate. The kinetic energy this imposes is added to sim->stats.inflow_energy. Collective. */
void boundary_inlet_buffer(sph_sim *sim);

#ifdef __cplusplus
}
#endif
#endif

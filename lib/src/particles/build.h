/* build: the particles a scene starts with and adds: fluid blocks on a lattice, wall
 * particles outside the walled faces and in the obstacles, emitters, inlets, and the particle
 * mass.
 *
 * Invariants:
 * - Lattice points lie at cell centres lo + (i + 1/2) s, x fastest; ids are assigned in
 *   creation order from build.next_id (blocks, then walls, then emitters in emission
 *   order), so ids and positions do not depend on the thread or rank count.
 * - Jitter comes from one seeded generator (fluid.seed) drawn in lattice order.
 * - Under MPI every rank makes every block and wall particle (decomp keeps its own); an
 *   emitted or inflowing particle is added by the rank that owns its position, and every
 *   rank counts its id.
 * - An inlet lets in whole lattice layers, one every spacing / |velocity| seconds: its rate
 *   follows from its face, its spacing and its speed, and the layers stay one spacing apart
 *   whatever the step. */
#ifndef SPH_BUILD_H
#define SPH_BUILD_H

#include "state.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The particle mass at which the summation density of an infinite lattice at fluid.spacing
 * equals `density`. */
double build_lattice_mass(const sph_sim *sim, double density);
/* The density at which the equation of state gives pressure p (the scheme's). */
typedef double (*build_eos_inverse)(const sph_sim *sim, double p);
/* The fluid blocks (less what lies in obstacles); with scheme.hydrostatic_start each
 * particle's density is that of a column at rest, through density_of. */
sph_status build_blocks(sph_sim *sim, build_eos_inverse density_of);
/* Wall particles (when the scene has them): layers outside every walled face, obstacles. */
sph_status build_walls(sph_sim *sim);
/* Emitted particles due by time t. */
sph_status build_emit(sph_sim *sim, double t);
/* The inlets' lattice layers due by time t (boundary.inlets); the mass and energy let in
 * into sim->stats (inflow_mass, inflow_energy), the same on every rank. */
sph_status build_inlets(sph_sim *sim, double t);

#ifdef __cplusplus
}
#endif
#endif

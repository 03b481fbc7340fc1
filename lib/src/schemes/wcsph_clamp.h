/* wcsph_clamp: the weakly-compressible scheme's pressure clamp (fluid.clamp_negative_pressure)
 * shaped by a tension limit (fluid.pressure_floor) and the particles it acts on
 * (fluid.clamp_region: all, surface or band), docs/METHOD.md "The tension limit".
 *
 * Invariants:
 * - Off (floor 0, region all) the clamp is p = max(0, Tait) on every particle, as it was:
 *   no pass runs and the pressure keeps its bits.
 * - The region is found in the equation of state's own evaluation, from this evaluation's
 *   positions and masses alone (the rest volume m_j / rho_0 in the renormalisation matrix):
 *   no value of an earlier evaluation is read, so nothing crosses a step and a restart
 *   continues exactly with no new state.
 * - Gather loops over this rank's cells in (cell, id) order (physics/neighbour_loop.inc);
 *   the band reads its neighbours' surface flags after a halo refresh: bit-identical for
 *   any thread or rank count.
 * - Wall particles are never in the region (their pressure is the wall rule's). */
#ifndef SPH_WCSPH_CLAMP_H
#define SPH_WCSPH_CLAMP_H

#include <stdint.h>

#include "state.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The clamped equation of state, p = max(p_floor, p_Tait): the floor (<= 0) is the largest
 * tension the fluid holds (0: none). */
static inline double phys_pressure_floor(double p_tait, double p_floor)
{
    return p_tait < p_floor ? p_floor : p_tait;
}

/* The free-surface test of the region: lambda_min of the renormalisation matrix below 0.55
 * (the test the particle shifting takes, schemes/wcsph_renorm_pairs.h). */
static inline int phys_clamp_on_surface(double lambda_min) { return lambda_min < 0.55; }

/* The per-particle flags of the clamp's region (1 = clamped) for this rank's particles, or
 * NULL when the region is every particle (fluid.clamp_region all). Runs the region's passes;
 * or-s a failure into sim->pass_failed. */
const uint8_t *wcsph_clamp_region(sph_sim *sim);

#ifdef __cplusplus
}
#endif
#endif

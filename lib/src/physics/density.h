/* density: the summation density rho_i = sum_j m_j W(r_ij) (docs/METHOD.md (2.15)), the
 * pass both schemes run when the density is summed rather than integrated.
 *
 * Invariants:
 * - Self term included; neighbours in (cell, id) order, so rho is bit-identical for any
 *   thread or rank count.
 * - With sim->density_mask (the scheme's force pass reads it) it leaves f.nmask, the
 *   candidates that passed its distance test, and sets mask_valid: the later passes of the
 *   same rate evaluation read their neighbours from it. Without, it writes no mask.
 * - With the poly6 kernel from AVX2 on it runs by row clusters (physics/cluster_loop.inc),
 *   otherwise by cells; both give the same bits. */
#ifndef SPH_DENSITY_H
#define SPH_DENSITY_H

#include "state.h"

#ifdef __cplusplus
extern "C" {
#endif

void density_summation(sph_sim *sim);

#ifdef __cplusplus
}
#endif
#endif

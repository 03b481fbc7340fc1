/* fromfile: the particles of fluid.files, added to a fresh run after the blocks.
 *
 * Invariants:
 * - Files in item order, each in the file's row order; ids continue from build.next_id,
 *   so they follow the blocks' and do not depend on the thread or rank count (every rank
 *   adds every particle, as for the blocks; decomp keeps its own).
 * - Mass: the file's (a snapshot with /particles/mass), else model.mass0 (fluid.mass, or
 *   the lattice mass at fluid.spacing). Density: the file's when the density is integrated
 *   (continuity) and the file has one, else rho_0 as a block's. Internal energy: the
 *   file's when the scene integrates it and the file has one, else 0.
 * - The scene read and checked the files (scene/files.c): nothing here can fail but the
 *   memory. */
#ifndef SPH_FROMFILE_H
#define SPH_FROMFILE_H

#include "state.h"

#ifdef __cplusplus
extern "C" {
#endif

sph_status build_files(sph_sim *sim);

#ifdef __cplusplus
}
#endif
#endif

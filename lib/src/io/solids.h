/* io/solids: the solids' surfaces of a scene (the container's walled faces, the wall
 * planes, boundary.obstacles and boundary.solids) in one small HDF5 file, <name>_solids.h5,
 * which every time step of the XDMF series shows as a second grid next to the particles.
 *
 * Invariants:
 * - The file holds /solids/points (P x dim, float64), /solids/connectivity (C x nv, int64:
 *   triangles in 3D, nv 3; segments in 2D, nv 2), /solids/solid (C, int64: the particles'
 *   `solid` numbering: 0 the container, k obstacle k-1, nobstacles + 1 + s solid s) and the
 *   root attributes dimension and cell_count. Points are per cell (geometry/tess.h).
 * - What it holds is a function of the scene (and the faces the model leaves open) only:
 *   a restart writes the same bytes again.
 * - Written by one process under "<final>.tmp" and committed by io_commit_tmp, so a torn
 *   solids file is never left under its own name.
 * - A scene without walls, obstacles or solids has an empty mesh: no file is written and
 *   the series is unchanged.
 * - No exit, no abort, no global mutable state; HDF5's error printing is silenced while
 *   the file is written. */
#ifndef SPH_IO_SOLIDS_H
#define SPH_IO_SOLIDS_H

#include <stddef.h>

#include "base/common.h"
#include "geometry/tess.h"
#include "scene/scene.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The surfaces of every solid of sc into m (tess_init'ed here; the caller frees it):
 * walls.box on the faces with open[axis][upper] == 0 (open may be NULL: every face walled),
 * walls.planes clipped to the domain, boundary.obstacles, boundary.solids (tess_shape at
 * fluid.spacing over the domain). SPH_ERR_RUNTIME when out of memory. */
sph_status io_solids_build(const scene *sc, const int (*open)[2], tess_mesh *m, sph_error *err);

/* Write m, each cell moved by pose[its solid] (pose NULL or npose 0: as it is), to
 * <dir>/<file> atomically. A moving solid is written per output time by calling this with
 * that time's poses and a file name of its own. */
sph_status io_solids_write(const char *dir, const char *file, const tess_mesh *m,
                           const tess_pose *pose, int npose, sph_error *err);

#ifdef __cplusplus
}
#endif
#endif

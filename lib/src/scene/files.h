/* scene/files: fluid.files, the fluid regions read from particle files: each file read
 * (io/particle_file) and checked against the scene by scene_finalize, so `sph check`
 * refuses what a run would.
 *
 * Invariants:
 * - scene->file_data holds one io_pfile per item, in item order, NULL without items; the
 *   rows keep the file's order, the offset added and the velocity override applied.
 * - Every error names the scene file, line and item key, then the particle file and its
 *   line (CSV) or dataset and row (HDF5) and the point: outside the domain, behind a wall
 *   plane, inside an obstacle or a solid; a spacing too far from fluid.spacing; a digest
 *   other than the one the scene gives.
 * - The path becomes absolute and the digest is derived (unless given), so the resolved
 *   scene, and with it a snapshot's scene text and the restart check, names the file's
 *   content. */
#ifndef SPH_SCENE_FILES_H
#define SPH_SCENE_FILES_H

#include "scene/scene.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Reads and checks every fluid.files item (after the shapes: solids are checked).
 * Idempotent: the files are read again. */
sph_status scene_files_finalize(scene *s, sph_error *err);
/* The highest file particle against gravity (its height above floor_point, m; 0 when none
 * or no gravity) and the largest file particle speed (m/s), for the derived speeds. */
void scene_files_extent(const scene *s, double *top, double *vmax);
/* The particles the files hold (the particle-count and memory limits). */
double scene_files_count(const scene *s);
/* Frees scene->file_data. */
void scene_files_free(scene *s);

#ifdef __cplusplus
}
#endif
#endif

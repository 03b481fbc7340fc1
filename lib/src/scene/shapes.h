/* scene/shapes: geometry.shapes, the blocks' shape and velocity keys and boundary.solids:
 * their checks and the geometry they describe (scene->geom), built by scene_finalize.
 *
 * Invariants:
 * - Errors name FILE:LINE:key (or --set KEY) of the item key at fault.
 * - scene->geom is NULL when the scene has no shapes; otherwise it holds every shape in
 *   list order (shape index = item index), with blocks' and solids' shape_index resolved.
 * - The limits below bound what a scene can make a run spend on its shapes. */
#ifndef SPH_SCENE_SHAPES_H
#define SPH_SCENE_SHAPES_H

#include "scene/scene.h"

#ifdef __cplusplus
extern "C" {
#endif

#define SCENE_MAX_STL_TRIANGLES ((size_t)1 << 20) /* triangles of one STL file */
#define SCENE_MAX_STL_BYTES ((size_t)300 << 20)   /* bytes of one STL file */
#define SCENE_MAX_SHAPE_VISITS 256                /* shapes one evaluation visits */
#define SCENE_MAX_SOLID_POINTS 5e7                /* lattice points a solid's bounds hold */

/* Checks the shape keys, resolves names and (re)builds scene->geom, reading STL files
 * relative to the scene file. Called by scene_finalize. */
sph_status scene_shapes_finalize(scene *s, sph_error *err);
/* The largest initial speed over block b's box (its velocity with the linear and rotating
 * parts), m/s: the expected top speed's share of the block. */
double scene_block_speed_bound(const scene *s, const scene_block *b);

#ifdef __cplusplus
}
#endif
#endif

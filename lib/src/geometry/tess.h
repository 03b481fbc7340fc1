/* geometry/tess: surfaces of solids for drawing: triangles in 3D, line segments in 2D, each
 * cell tagged with a solid id. Exact tessellations of the primitives (box faces, a plane
 * clipped to a box, a sphere or disc, a cylinder, a mesh's own triangles) and, for any shape
 * of a geom_set, the zero level of its signed distance extracted on a grid (marching
 * tetrahedra in 3D, marching triangles in 2D); docs/METHOD.md, "Solids' surfaces".
 *
 * Invariants:
 * - A tess_mesh is a cell soup: every cell stores its own points (3 doubles each, the third
 *   0 in 2D), so cells can be moved per solid without an index map. Points shared by
 *   neighbouring cells are computed by the same expression from the same numbers, so they
 *   are equal bit for bit: the surface of a closed shape is watertight under an exact
 *   vertex comparison (every edge in exactly two triangles; every 2D point in two segments).
 * - Cells face outwards: a triangle's (b - a) x (c - a) and a segment's (dy, -dx) point out
 *   of the solid (into the fluid for a wall plane).
 * - Deterministic: the output depends only on the arguments (no threads, no global state);
 *   the grid of a level set is bounded (TESS_MAX_GRID_WORK), coarsened by halving when it
 *   would exceed it, so no accepted scene makes it unbounded.
 * - Out of memory sets `failed` and stops adding; no exit, no abort. */
#ifndef SPH_GEOMETRY_TESS_H
#define SPH_GEOMETRY_TESS_H

#include <stddef.h>
#include <stdint.h>

#include "geometry/shape.h"

#ifdef __cplusplus
extern "C" {
#endif

#define TESS_MIN_SEGMENTS 16   /* around a sphere, disc or cylinder */
#define TESS_MAX_SEGMENTS 512
#define TESS_MAX_GRID_WORK 8.0e6 /* level set: grid points x shapes per evaluation */

typedef struct tess_mesh {
    int dim;          /* 2: segments (2 points a cell), 3: triangles (3 points a cell) */
    size_t ncells, cap;
    double *pts;      /* cell c's point k at pts + 3 (c nv + k) */
    int64_t *solid;   /* per cell */
    int failed;       /* 1 after an allocation failed */
} tess_mesh;

/* A rigid motion x' = centre + R (x - centre) + shift (R row-major). */
typedef struct tess_pose {
    double rot[9];
    double centre[3];
    double shift[3];
} tess_pose;

static inline int tess_nv(const tess_mesh *m) { return m->dim == 2 ? 2 : 3; }

void tess_init(tess_mesh *m, int dim);
void tess_free(tess_mesh *m);
/* One cell of tess_nv(m) points (3 doubles each); 0 when out of memory. */
int tess_add(tess_mesh *m, const double *p, int64_t solid);

/* The faces of the box [lo, hi]: 2 triangles a face in 3D, 1 segment a side in 2D, facing
 * out of the box; face (axis a, upper u) is left out when skip != NULL and skip[a][u]. */
void tess_box(tess_mesh *m, const double *lo, const double *hi, const int (*skip)[2],
              int64_t solid);
/* The part of the plane (x - point) . normal = 0 inside the box [lo, hi]: a convex polygon
 * fanned into triangles in 3D, a segment in 2D, facing along +normal. Nothing when the plane
 * misses the box or only touches an edge or corner. */
void tess_plane_in_box(tess_mesh *m, const double *point, const double *normal,
                       const double *lo, const double *hi, int64_t solid);
/* A sphere (3D: nseg meridians, nseg/2 bands, vertices on the sphere) or a disc's circle
 * (2D: nseg segments). nseg is rounded up to a multiple of 4 (so the bounds are c +- r). */
void tess_sphere(tess_mesh *m, const double *c, double r, int nseg, int64_t solid);
/* A closed cylinder: nseg side quads (two triangles each) and two fanned caps. */
void tess_cylinder(tess_mesh *m, const double *c, const double *axis, double r, double half,
                   int nseg, int64_t solid);
/* ntri triangles (9 doubles each) as given. */
void tess_triangles(tess_mesh *m, const double *v, size_t ntri, int64_t solid);
/* The zero level of shape s's signed distance on the grid lo + i h over [lo, hi] (h
 * doubled until the grid's work is within TESS_MAX_GRID_WORK). Closed where the shape
 * lies inside the grid with a point's margin. */
void tess_level_set(tess_mesh *m, const geom_set *g, int s, const double *lo, const double *hi,
                    double h, int64_t solid);
/* Segments around a circle of radius r for the point spacing h: 2 pi r / (h / 2), within
 * TESS_MIN_SEGMENTS .. TESS_MAX_SEGMENTS. */
int tess_segments(double r, double h);
/* Shape s of g: exact for the primitives (a half-space as its plane clipped to [lo, hi], a
 * mesh as its triangles), the level set at spacing h over its bounds within [lo, hi] (one
 * spacing beyond them) for a combination. */
void tess_shape(tess_mesh *m, const geom_set *g, int s, const double *lo, const double *hi,
                double h, int64_t solid);

/* Total area (3D) or length (2D) of the cells. */
double tess_area(const tess_mesh *m);
/* The volume (3D) or area (2D) enclosed by the cells, by the divergence theorem: exact for
 * a closed outward-facing surface. */
double tess_volume(const tess_mesh *m);
/* Apply pose[solid] to every cell whose solid id is below npose (NULL poses: nothing). */
void tess_move(tess_mesh *m, const tess_pose *pose, int npose);

#ifdef __cplusplus
}
#endif
#endif

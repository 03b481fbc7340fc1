/* geometry/shape: solid shapes for fluid regions and solids: primitives (box, sphere (a disc
 * in 2D), cylinder, half-space), closed triangle meshes (geometry/mesh.c, read from STL) and
 * their union, difference and intersection. Each shape answers inside(x) and its signed
 * distance with the nearest surface point and the outward normal there (docs/METHOD.md,
 * "Shapes").
 *
 * Invariants:
 * - Pure functions of a const geom_set: no global state, no allocation after the set is
 *   built, safe to call from any number of threads at once.
 * - Signed distance is negative inside, positive outside; the normal is a unit vector
 *   pointing out of the shape. Points are double[3]; in 2D the third component is ignored
 *   (shapes of a 2D set use components 0 and 1 only).
 * - Shapes are closed, with a tolerance: a point within GEOM_TOL times the size of the
 *   numbers that place a primitive (its coordinates, radius, length; a mesh's bounds) of
 *   its surface is inside, so a lattice point on a face is inside whatever the rounding of
 *   its coordinates, for a box and for the same box as a mesh alike. A mesh's inside is
 *   that, or else the majority of three ray-parity votes along fixed generic directions
 *   (rays from a lattice point then do not run along an axis-aligned mesh's edges).
 * - A combination names its children by index into the same set; the set builder refuses
 *   cycles (geom_set_check), so evaluation always terminates. */
#ifndef SPH_GEOMETRY_SHAPE_H
#define SPH_GEOMETRY_SHAPE_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

#define GEOM_MAX_OF 16 /* children of one combination */
#define GEOM_TOL 1e-10 /* relative tolerance of the closed shapes' surfaces */

typedef enum geom_kind {
    GEOM_BOX = 0,
    GEOM_SPHERE,
    GEOM_CYLINDER,
    GEOM_HALFSPACE,
    GEOM_MESH,
    GEOM_UNION,
    GEOM_DIFFERENCE,    /* the first child less every other */
    GEOM_INTERSECTION,
    GEOM_KIND_COUNT
} geom_kind;

/* A closed triangle mesh with a bounding-volume hierarchy over its triangles. */
typedef struct geom_bvh_node {
    double lo[3], hi[3];
    unsigned first, count; /* leaf: triangles order[first .. first+count); inner: count 0 */
    unsigned left, right;  /* inner: children */
} geom_bvh_node;

typedef struct geom_mesh {
    size_t ntri;
    double *v;         /* 9 doubles per triangle: three vertices */
    double *fn;        /* 3 per triangle: unit face normal (zero for a degenerate one) */
    unsigned *order;   /* triangle indices in leaf order */
    geom_bvh_node *nodes;
    size_t nnodes;
    double lo[3], hi[3];
} geom_mesh;

typedef struct geom_shape {
    geom_kind kind;
    double a[3]; /* box: lo; sphere, cylinder: centre; half-space: a point on its plane */
    double b[3]; /* box: hi; cylinder: unit axis; half-space: unit outward normal */
    double r;    /* sphere, cylinder: radius */
    double half; /* cylinder: half its length */
    const geom_mesh *mesh; /* GEOM_MESH (owned by the set) */
    int nof, of[GEOM_MAX_OF]; /* combinations: children */
} geom_shape;

typedef struct geom_set {
    int dim; /* 2 or 3 */
    int n;
    geom_shape *shapes; /* owned */
    geom_mesh **meshes; /* owned, one per GEOM_MESH shape (NULL elsewhere) */
} geom_set;

/* Whether x lies in shape s of g. */
int geom_inside(const geom_set *g, int s, const double *x);
/* Signed distance from x to the surface of shape s (negative inside); p (may be NULL) gets
 * the nearest surface point and n (may be NULL) the outward unit normal there. For a
 * combination it is the usual min/max composition (exact outside a union's children and
 * inside an intersection's; a bound near the seams, see docs/METHOD.md). */
double geom_distance(const geom_set *g, int s, const double *x, double *p, double *n);
/* Axis-aligned bounds of shape s; returns 0 when unbounded along some axis (a half-space)
 * with the bounded axes filled and the others +-HUGE_VAL, and -1 when provably empty. */
int geom_bounds(const geom_set *g, int s, double *lo, double *hi);

/* A set of n shapes, all zero (kind GEOM_BOX) and no meshes; NULL when out of memory. */
geom_set *geom_set_new(int dim, int n);
void geom_set_free(geom_set *g);
/* The first shape that reaches itself through its children, or -1 when there is none. */
int geom_set_find_cycle(const geom_set *g);
/* Shapes one evaluation of s visits (a shape reached twice counts twice); only for a set
 * without cycles. Bounds the cost of inside and distance. */
double geom_set_cost(const geom_set *g, int s);

/* ---- meshes (geometry/mesh.c) ---- */

/* A mesh of ntri triangles (9 doubles each), copied; NULL when out of memory. Does not
 * check closure: see geom_mesh_open_edge. */
geom_mesh *geom_mesh_new(const double *v, size_t ntri);
void geom_mesh_free(geom_mesh *m);
/* The first edge, in triangle order (edges v0v1, v1v2, v2v0 of each), that is not used by
 * exactly two triangles (vertices compared exactly). Returns 1 with the edge's two vertices,
 * or 0 when every edge is used twice (the mesh is closed). */
int geom_mesh_open_edge(const double *v, size_t ntri, double *e0, double *e1);
/* Reads a binary or ASCII STL with ADMesh, scales each vertex by `scale` and adds `offset`,
 * refuses more than max_tri triangles, a file larger than max_bytes, and an open mesh
 * (naming its first open edge). On failure returns NULL with a message in msg. */
geom_mesh *geom_mesh_read_stl(const char *path, double scale, const double *offset,
                              size_t max_tri, size_t max_bytes, char *msg, size_t msglen);
/* Inside by three ray-parity votes; distance by the nearest triangle (exact). */
int geom_mesh_inside(const geom_mesh *m, const double *x);
double geom_mesh_distance(const geom_mesh *m, const double *x, double *p, double *n);

#ifdef __cplusplus
}
#endif
#endif

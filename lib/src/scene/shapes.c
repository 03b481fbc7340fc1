/* scene/shapes: the checks of geometry.shapes, the blocks' shape and velocity keys and
 * boundary.solids, and the geometry they describe (scene->geom, geometry/shape.h), built by
 * scene_finalize.
 *
 * Invariants:
 * - Every failure names the key where it was set ("FILE:LINE: key 'geometry.shapes.N.K':
 *   ..." or "--set ...").
 * - The geometry is rebuilt from the keys on every finalize (idempotent, follows --set);
 *   STL files are read here, relative to the scene file's directory, and the file key
 *   becomes the absolute path (so the resolved scene reads the same file from anywhere).
 * - What drives the cost is bounded: triangles and bytes of an STL file, the shapes one
 *   evaluation visits (combinations may share children), the lattice points a solid's
 *   wall particles are sought among. */
#include "scene/shapes.h"

#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "scene/keys.h"

_Static_assert((int)SHAPE_BOX == (int)GEOM_BOX && (int)SHAPE_STL == (int)GEOM_MESH &&
                   (int)SHAPE_INTERSECTION == (int)GEOM_INTERSECTION &&
                   (int)SHAPE_TYPE_COUNT == (int)GEOM_KIND_COUNT,
               "scene_shape_type follows geom_kind");
_Static_assert(SCENE_MAX_FIELDS <= GEOM_MAX_OF, "a combination's names fit geom_shape.of");
_Static_assert(SCENE_MAX_ITEMS <= 256, "geom_set_find_cycle's marks");

/* Whether a shape's key holds other than its default (a dump lists every key, so what
 * was given is told by the value). */
static int nondefault(const scene_shape *sh, const char *key)
{
    static const struct { const char *key; size_t off; int n; } vals[] = {
        {"lo", offsetof(scene_shape, lo), 3},         {"hi", offsetof(scene_shape, hi), 3},
        {"centre", offsetof(scene_shape, centre), 3}, {"radius", offsetof(scene_shape, radius), 1},
        {"axis", offsetof(scene_shape, axis), 3},     {"length", offsetof(scene_shape, length), 1},
        {"point", offsetof(scene_shape, point), 3},   {"normal", offsetof(scene_shape, normal), 3},
        {"offset", offsetof(scene_shape, offset), 3},
    };
    if (strcmp(key, "scale") == 0)
        return sh->scale != 1.0;
    if (strcmp(key, "file") == 0)
        return sh->file[0] != '\0';
    if (strcmp(key, "of") == 0)
        return sh->nof != 0;
    for (size_t i = 0; i < sizeof vals / sizeof vals[0]; i++)
        if (strcmp(vals[i].key, key) == 0) {
            const double *v = (const double *)((const char *)sh + vals[i].off);
            for (int a = 0; a < vals[i].n; a++)
                if (v[a] != 0.0)
                    return 1;
        }
    return 0;
}

/* Normalises v (dim components) unless already of unit length; 0 when it is zero. */
static int normalise(double *v, int dim)
{
    double len2 = 0.0;
    for (int a = 0; a < dim; a++)
        len2 += v[a] * v[a];
    double len = sqrt(len2);
    if (!(len > 0.0) || !isfinite(len))
        return 0;
    if (fabs(len - 1.0) > 4e-16)
        for (int a = 0; a < dim; a++)
            v[a] /= len;
    return 1;
}

static int find_shape(const scene *s, const char *name)
{
    for (int k = 0; k < s->nshapes; k++)
        if (strcmp(s->shapes[k].name, name) == 0)
            return k;
    return -1;
}

/* The keys each type reads (besides name and type); any other given is an error. */
static const char *const type_keys[SHAPE_TYPE_COUNT][5] = {
    [SHAPE_BOX] = {"lo", "hi"},
    [SHAPE_SPHERE] = {"centre", "radius"},
    [SHAPE_CYLINDER] = {"centre", "axis", "radius", "length"},
    [SHAPE_HALFSPACE] = {"point", "normal"},
    [SHAPE_STL] = {"file", "scale", "offset"},
    [SHAPE_UNION] = {"of"},
    [SHAPE_DIFFERENCE] = {"of"},
    [SHAPE_INTERSECTION] = {"of"},
};

static sph_status check_keys_of_type(const scene *s, int k, sph_error *err)
{
    const scene_shape *sh = &s->shapes[k];
    for (int j = 0; j < shape_list.nkeys; j++) {
        const char *key = shape_list.keys[j].path;
        if (strcmp(key, "name") == 0 || strcmp(key, "type") == 0 || !nondefault(sh, key))
            continue;
        int reads = 0;
        for (int q = 0; q < 5 && type_keys[sh->type][q]; q++)
            reads |= strcmp(type_keys[sh->type][q], key) == 0;
        if (!reads)
            return scene_fail_item(s, &shape_list, "geometry.shapes", k, key, err,
                             "a %s shape has no key '%s' (it reads: %s%s%s%s%s%s%s)",
                             shape_type_names[sh->type], key, type_keys[sh->type][0],
                             type_keys[sh->type][1] ? ", " : "",
                             type_keys[sh->type][1] ? type_keys[sh->type][1] : "",
                             type_keys[sh->type][2] ? ", " : "",
                             type_keys[sh->type][2] ? type_keys[sh->type][2] : "",
                             type_keys[sh->type][3] ? ", " : "",
                             type_keys[sh->type][3] ? type_keys[sh->type][3] : "");
    }
    return SPH_OK;
}

/* The path of an STL file named in the scene: relative to the scene file's directory. */
static void stl_path(const scene *s, const char *file, char *out, size_t n)
{
    const char *slash = strrchr(s->file, '/');
    if (file[0] == '/' || !slash)
        snprintf(out, n, "%s", file);
    else
        snprintf(out, n, "%.*s/%s", (int)(slash - s->file), s->file, file);
}

/* One shape's own checks and its entry in the set (children resolved later). */
static sph_status build_shape(scene *s, int k, geom_set *g, sph_error *err)
{
    scene_shape *sh = &s->shapes[k];
    geom_shape *gs = &g->shapes[k];
    const int dim = s->dim;
    const char *L = "geometry.shapes";
    char x[40], y[40];
    sph_status st;
    for (int q = 0; q < k; q++)
        if (strcmp(s->shapes[q].name, sh->name) == 0)
            return scene_fail_item(s, &shape_list, L, k, "name", err,
                             "the name '%s' is already that of geometry.shapes.%d", sh->name, q);
    if ((st = check_keys_of_type(s, k, err)))
        return st;
    gs->kind = (geom_kind)sh->type;
    switch ((scene_shape_type)sh->type) {
    case SHAPE_BOX:
        for (int a = 0; a < dim; a++)
            if (!(sh->lo[a] < sh->hi[a])) {
                fmt_num(x, sizeof x, sh->hi[a]);
                fmt_num(y, sizeof y, sh->lo[a]);
                return scene_fail_item(s, &shape_list, L, k, "hi", err,
                                 "component %c: hi %s is not above lo %s (an empty shape)",
                                 'x' + a, x, y);
            }
        memcpy(gs->a, sh->lo, sizeof gs->a);
        memcpy(gs->b, sh->hi, sizeof gs->b);
        break;
    case SHAPE_SPHERE:
        if (!(sh->radius > 0.0))
            return scene_fail_item(s, &shape_list, L, k, "radius", err,
                             "a sphere needs a radius above 0 (an empty shape)");
        memcpy(gs->a, sh->centre, sizeof gs->a);
        gs->r = sh->radius;
        break;
    case SHAPE_CYLINDER:
        if (dim == 2)
            return scene_fail_item(s, &shape_list, L, k, "type", err,
                             "a cylinder is a 3D shape; in 2D a disc is a sphere");
        if (!(sh->radius > 0.0) || !(sh->length > 0.0))
            return scene_fail_item(s, &shape_list, L, k, sh->radius > 0.0 ? "length" : "radius", err,
                             "a cylinder needs a radius and a length above 0 (an empty shape)");
        if (!normalise(sh->axis, 3))
            return scene_fail_item(s, &shape_list, L, k, "axis", err, "the axis has zero length");
        memcpy(gs->a, sh->centre, sizeof gs->a);
        memcpy(gs->b, sh->axis, sizeof gs->b);
        gs->r = sh->radius;
        gs->half = 0.5 * sh->length;
        break;
    case SHAPE_HALFSPACE:
        if (!normalise(sh->normal, dim))
            return scene_fail_item(s, &shape_list, L, k, "normal", err, "the normal has zero length");
        memcpy(gs->a, sh->point, sizeof gs->a);
        memcpy(gs->b, sh->normal, sizeof gs->b);
        break;
    case SHAPE_STL: {
        if (dim == 2)
            return scene_fail_item(s, &shape_list, L, k, "type", err,
                             "an STL mesh is a 3D shape (give a 3D scene)");
        if (!sh->file[0])
            return scene_fail_item(s, &shape_list, L, k, "file", err, "an stl shape needs a file");
        char path[1024], full[PATH_MAX], msg[SPH_ERRMSG_LEN / 2];
        stl_path(s, sh->file, path, sizeof path);
        /* The key keeps the absolute path: the resolved scene (the dump, a snapshot's scene)
         * then finds the file wherever it is read from, and finalizing again finds it too. */
        if (!realpath(path, full))
            return scene_fail_item(s, &shape_list, L, k, "file", err, "cannot open STL file '%s'",
                             path);
        if (strlen(full) >= sizeof sh->file)
            return scene_fail_item(s, &shape_list, L, k, "file", err,
                             "the STL file's absolute path '%s' is longer than %zu characters",
                             full, sizeof sh->file - 1);
        memcpy(path, full, strlen(full) + 1);
        memcpy(sh->file, full, strlen(full) + 1);
        g->meshes[k] = geom_mesh_read_stl(path, sh->scale, sh->offset, SCENE_MAX_STL_TRIANGLES,
                                          SCENE_MAX_STL_BYTES, msg, sizeof msg);
        if (!g->meshes[k])
            return scene_fail_item(s, &shape_list, L, k, "file", err, "%s", msg);
        gs->mesh = g->meshes[k];
        break;
    }
    case SHAPE_UNION:
    case SHAPE_DIFFERENCE:
    case SHAPE_INTERSECTION:
        if (sh->nof == 0)
            return scene_fail_item(s, &shape_list, L, k, "of", err,
                             "a %s needs the names of the shapes it combines (an empty shape)",
                             shape_type_names[sh->type]);
        for (int i = 0; i < sh->nof; i++) {
            int c = find_shape(s, sh->of[i]);
            if (c < 0)
                return scene_fail_item(s, &shape_list, L, k, "of", err,
                                 "no shape is named '%s' in geometry.shapes", sh->of[i]);
            gs->of[i] = c;
        }
        gs->nof = sh->nof;
        break;
    case SHAPE_TYPE_COUNT: break;
    }
    return SPH_OK;
}

static sph_status resolve_name(const scene *s, const list_def *L, const char *lpath, int k,
                               const char *name, int *index, sph_error *err)
{
    *index = find_shape(s, name);
    if (*index < 0)
        return scene_fail_item(s, L, lpath, k, "shape", err, "no shape is named '%s' in "
                         "geometry.shapes", name);
    return SPH_OK;
}

/* Lattice points of the domain lattice in shape s's bounds (clipped to the domain). */
static double solid_scan_points(const scene *s, int shape)
{
    double lo[3], hi[3], n = 1.0;
    if (geom_bounds(s->geom, shape, lo, hi) < 0)
        return 0.0;
    for (int a = 0; a < s->dim; a++) {
        double l = lo[a] > s->domain.lo[a] ? lo[a] : s->domain.lo[a];
        double h = hi[a] < s->domain.hi[a] ? hi[a] : s->domain.hi[a];
        n *= h > l ? floor((h - l) / s->spacing) + 2.0 : 0.0;
    }
    return n;
}

sph_status scene_shapes_finalize(scene *s, sph_error *err)
{
    sph_status st;
    geom_set_free(s->geom);
    s->geom = NULL;
    for (int b = 0; b < s->nblocks; b++) {
        scene_block *bl = &s->blocks[b];
        bl->shape_index = -1;
        if (s->dim == 3 && bl->angular_speed != 0.0 && !normalise(bl->rotation_axis, 3))
            return scene_fail_item(s, &block_list, "fluid.blocks", b, "rotation_axis", err,
                             "the rotation axis has zero length");
    }
    for (int k = 0; k < s->nsolids; k++)
        s->solids[k].shape_index = -1;
    if (s->nshapes == 0) {
        for (int b = 0; b < s->nblocks; b++)
            if (s->blocks[b].shape[0])
                return scene_fail_item(s, &block_list, "fluid.blocks", b, "shape", err,
                                 "no shape is named '%s' (geometry.shapes is empty)",
                                 s->blocks[b].shape);
        if (s->nsolids > 0)
            return scene_fail_item(s, &solid_list, "boundary.solids", 0, "shape", err,
                             "no shape is named '%s' (geometry.shapes is empty)",
                             s->solids[0].shape);
        return SPH_OK;
    }
    geom_set *g = geom_set_new(s->dim, s->nshapes);
    if (!g)
        return err_set(err, SPH_ERR_RUNTIME, "out of memory for geometry.shapes");
    s->geom = g;
    for (int k = 0; k < s->nshapes; k++)
        if ((st = build_shape(s, k, g, err)))
            return st;
    int cyc = geom_set_find_cycle(g);
    if (cyc >= 0)
        return scene_fail_item(s, &shape_list, "geometry.shapes", cyc, "of", err,
                         "shape '%s' contains itself through its 'of' names (a cycle)",
                         s->shapes[cyc].name);
    for (int k = 0; k < s->nshapes; k++) {
        double lo[3], hi[3], cost = geom_set_cost(g, k);
        if (cost > SCENE_MAX_SHAPE_VISITS)
            return scene_fail_item(s, &shape_list, "geometry.shapes", k, "of", err,
                             "one evaluation of shape '%s' visits %.0f shapes (shared "
                             "children count each time); the limit is %d",
                             s->shapes[k].name, cost, SCENE_MAX_SHAPE_VISITS);
        if (geom_bounds(g, k, lo, hi) < 0)
            return scene_fail_item(s, &shape_list, "geometry.shapes", k, "of", err,
                             "shape '%s' is empty (the bounds of what it combines do not "
                             "meet)", s->shapes[k].name);
    }
    for (int b = 0; b < s->nblocks; b++)
        if (s->blocks[b].shape[0] &&
            (st = resolve_name(s, &block_list, "fluid.blocks", b, s->blocks[b].shape,
                               &s->blocks[b].shape_index, err)))
            return st;
    for (int k = 0; k < s->nsolids; k++) {
        if ((st = resolve_name(s, &solid_list, "boundary.solids", k, s->solids[k].shape,
                               &s->solids[k].shape_index, err)))
            return st;
        double n = solid_scan_points(s, s->solids[k].shape_index);
        if (n > SCENE_MAX_SOLID_POINTS)
            return scene_fail_item(s, &solid_list, "boundary.solids", k, "shape", err,
                             "the solid's bounds hold %.3g lattice points of fluid.spacing "
                             "in the domain; the limit is %.3g",
                             n, (double)SCENE_MAX_SOLID_POINTS);
    }
    return SPH_OK;
}

double scene_block_speed_bound(const scene *s, const scene_block *b)
{
    /* |v| is convex and v linear in x, so its largest value over the box is at a corner */
    double best = 0.0;
    for (int corner = 0; corner < (1 << s->dim); corner++) {
        double r[3] = {0, 0, 0}, v[3] = {0, 0, 0}, v2 = 0.0;
        for (int a = 0; a < s->dim; a++)
            r[a] = ((corner >> a & 1) ? b->box.hi[a] : b->box.lo[a]) - b->velocity_centre[a];
        const double *col[3] = {b->dv_dx, b->dv_dy, b->dv_dz};
        const double *ax = b->rotation_axis, w = b->angular_speed;
        for (int a = 0; a < s->dim; a++) {
            v[a] = b->velocity[a];
            for (int j = 0; j < s->dim; j++)
                v[a] += r[j] * col[j][a];
        }
        if (s->dim == 2) {
            v[0] -= w * r[1];
            v[1] += w * r[0];
        } else {
            v[0] += w * (ax[1] * r[2] - ax[2] * r[1]);
            v[1] += w * (ax[2] * r[0] - ax[0] * r[2]);
            v[2] += w * (ax[0] * r[1] - ax[1] * r[0]);
        }
        for (int a = 0; a < s->dim; a++)
            v2 += v[a] * v[a];
        best = sqrt(v2) > best ? sqrt(v2) : best;
    }
    return best;
}

/* scene/files: see files.h. */
#include "scene/files.h"

#include <inttypes.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "io/particle_file.h"
#include "scene/keys.h"

_Static_assert(SCENE_FILE_AUTO == (int)IO_PFILE_AUTO && SCENE_FILE_SPH == (int)IO_PFILE_SPH &&
                   SCENE_FILE_HDF5 == (int)IO_PFILE_HDF5 && SCENE_FILE_CSV == (int)IO_PFILE_CSV,
               "fluid.files formats");

void scene_files_free(scene *s)
{
    if (!s->file_data)
        return;
    for (int k = 0; k < s->nfiles; k++)
        io_pfile_free(&s->file_data[k]);
    free(s->file_data);
    s->file_data = NULL;
}

/* The file named in the scene: relative to the scene file's directory. */
static void file_path(const scene *s, const char *file, char *out, size_t n)
{
    const char *slash = strrchr(s->file, '/');
    if (file[0] == '/' || !slash)
        snprintf(out, n, "%s", file);
    else
        snprintf(out, n, "%.*s/%s", (int)(slash - s->file), s->file, file);
}

/* Where point i lies wrong, or "" when it is fine: outside the domain, behind a wall plane,
 * inside an obstacle or a solid (as the lattice blocks leave out). */
static void point_fault(const scene *s, const double *x, char *out, size_t cap)
{
    const int dim = s->dim;
    static const char axis[3] = {'x', 'y', 'z'};
    out[0] = '\0';
    for (int a = 0; a < dim; a++)
        if (!(x[a] >= s->domain.lo[a] && x[a] <= s->domain.hi[a])) {
            snprintf(out, cap, "lies outside the domain (component %c, domain %.17g .. %.17g)",
                     axis[a], s->domain.lo[a], s->domain.hi[a]);
            return;
        }
    for (int p = 0; p < s->nplanes; p++) {
        double d = 0.0;
        for (int a = 0; a < dim; a++)
            d += (x[a] - s->planes[p].point[a]) * s->planes[p].normal[a];
        if (d < 0.0) {
            snprintf(out, cap, "lies behind wall plane walls.planes.%d (outside its fluid side)", p);
            return;
        }
    }
    for (int o = 0; o < s->nobstacles; o++) {
        int in = 1;
        for (int a = 0; a < dim; a++)
            in &= x[a] > s->obstacles[o].lo[a] && x[a] < s->obstacles[o].hi[a];
        if (in) {
            snprintf(out, cap, "lies inside obstacle boundary.obstacles.%d", o);
            return;
        }
    }
    for (int o = 0; s->geom && o < s->nsolids; o++)
        if (geom_inside(s->geom, s->solids[o].shape_index, x)) {
            snprintf(out, cap, "lies inside solid boundary.solids.%d (shape '%s')", o,
                     s->solids[o].shape);
            return;
        }
}

/* ------------------------------------------------------------------------------------ */
/* The median nearest-neighbour distance: points binned in cells of size R (sorted by
 * cell), each point's nearest within R among its cell and the adjacent ones; a point with
 * none within R counts as R. Over a fixed sample of at most NN_SAMPLE rows (every
 * n / NN_SAMPLE-th in the file's order) against all points: the median of the sample
 * estimates the whole file's, at a cost the sort of the cells dominates. */
#define NN_SAMPLE 4096

typedef struct nn_cell {
    int64_t c[3];
    size_t i;
} nn_cell;

static int cmp_cell3(const int64_t *a, const int64_t *b)
{
    for (int k = 2; k >= 0; k--)
        if (a[k] != b[k])
            return a[k] < b[k] ? -1 : 1;
    return 0;
}

static int cmp_nn(const void *pa, const void *pb)
{
    const nn_cell *a = pa, *b = pb;
    int c = cmp_cell3(a->c, b->c);
    return c ? c : (a->i < b->i ? -1 : a->i > b->i);
}

static int cmp_double(const void *pa, const void *pb)
{
    const double a = *(const double *)pa, b = *(const double *)pb;
    return a < b ? -1 : a > b;
}

/* First entry of the sorted cells with cell >= c. */
static size_t lower_bound(const nn_cell *e, size_t n, const int64_t *c)
{
    size_t lo = 0, hi = n;
    while (lo < hi) {
        size_t mid = lo + (hi - lo) / 2;
        if (cmp_cell3(e[mid].c, c) < 0)
            lo = mid + 1;
        else
            hi = mid;
    }
    return lo;
}

/* 1 and *median, or 0 (no memory). */
static int median_nn(const scene *s, const io_pfile *p, double R, double *median)
{
    const int dim = s->dim;
    const size_t stride = p->n > NN_SAMPLE ? p->n / NN_SAMPLE : 1;
    const size_t ns = (p->n + stride - 1) / stride;
    nn_cell *e = malloc(p->n * sizeof *e);
    double *d = malloc(ns * sizeof *d);
    size_t *slot = malloc(p->n * sizeof *slot); /* row -> its place in the sorted cells */
    if (!e || !d || !slot) {
        free(e);
        free(d);
        free(slot);
        return 0;
    }
    for (size_t i = 0; i < p->n; i++) {
        e[i].i = i;
        for (int a = 0; a < 3; a++)
            e[i].c[a] = a < dim ? (int64_t)floor((p->x[i * (size_t)dim + a] - s->domain.lo[a]) / R)
                                : 0;
    }
    qsort(e, p->n, sizeof *e, cmp_nn);
    for (size_t q = 0; q < p->n; q++)
        slot[e[q].i] = q;
    for (size_t t = 0; t < ns; t++) {
        const size_t i = t * stride, q = slot[i];
        const double *xi = p->x + i * (size_t)dim;
        double best = R * R;
        for (int dz = (dim == 3 ? -1 : 0); dz <= (dim == 3 ? 1 : 0); dz++)
            for (int dy = -1; dy <= 1; dy++)
                for (int dx = -1; dx <= 1; dx++) {
                    const int64_t c[3] = {e[q].c[0] + dx, e[q].c[1] + dy, e[q].c[2] + dz};
                    for (size_t r = lower_bound(e, p->n, c); r < p->n && !cmp_cell3(e[r].c, c);
                         r++) {
                        if (e[r].i == i)
                            continue;
                        const double *xj = p->x + e[r].i * (size_t)dim;
                        double r2 = 0.0;
                        for (int a = 0; a < dim; a++)
                            r2 += (xi[a] - xj[a]) * (xi[a] - xj[a]);
                        if (r2 < best)
                            best = r2;
                    }
                }
        d[t] = sqrt(best);
    }
    qsort(d, ns, sizeof *d, cmp_double);
    *median = ns % 2 ? d[ns / 2] : 0.5 * (d[ns / 2 - 1] + d[ns / 2]);
    free(e);
    free(d);
    free(slot);
    return 1;
}

/* ------------------------------------------------------------------------------------ */

static sph_status finalize_one(scene *s, int k, io_pfile *p, sph_error *err)
{
    scene_file *fi = &s->files[k];
    const int dim = s->dim;
    char path[1024], full[PATH_MAX], where[1200], fault[256], given[sizeof fi->path];
    if (!fi->path[0])
        return scene_fail_item(s, &file_list, "fluid.files", k, "path", err, "a file region needs a path");
    file_path(s, fi->path, path, sizeof path);
    /* The key keeps the absolute path: the resolved scene (the dump, a snapshot's scene
     * text) then finds the file wherever it is read from. */
    if (!realpath(path, full))
        return scene_fail_item(s, &file_list, "fluid.files", k, "path", err, "cannot open particle file '%s' (%s)", fi->path,
                         path);
    if (strlen(full) >= sizeof fi->path)
        return scene_fail_item(s, &file_list, "fluid.files", k, "path", err, "the file's absolute path '%s' is longer than %zu "
                         "characters", full, sizeof fi->path - 1);
    memcpy(given, fi->path, sizeof given); /* messages name the file as the scene does */
    memcpy(fi->path, full, strlen(full) + 1);
    sph_error e2;
    memset(&e2, 0, sizeof e2);
    if (io_pfile_read(fi->path, given, (io_pfile_format)fi->format, dim, p, &e2) != SPH_OK)
        return scene_fail_item(s, &file_list, "fluid.files", k, "path", err, "%s", e2.msg);
    /* The digest: derived, or the file must have the one given. */
    char hex[24];
    snprintf(hex, sizeof hex, "%016" PRIx64, p->digest);
    const scene_priv *pv = s->priv;
    const int jd = find_item_key(&file_list, "digest");
    if (pv->item[LIST_FILES][k][jd].src != SRC_DEFAULT && fi->digest[0]) {
        if (strcmp(fi->digest, hex) != 0)
            return scene_fail_item(s, &file_list, "fluid.files", k, "digest", err, "the file %s has digest %s, the scene gives %s "
                             "(the file changed since the scene was written)", given, hex,
                             fi->digest);
    } else
        memcpy(fi->digest, hex, sizeof hex);
    /* Positions moved by the offset (only along the axes it moves: the bits stay otherwise),
     * the velocity override. */
    for (int a = 0; a < dim; a++)
        if (fi->offset[a] != 0.0)
            for (size_t i = 0; i < p->n; i++)
                p->x[i * (size_t)dim + a] += fi->offset[a];
    if (fi->override_velocity || !p->v) {
        if (!p->v && !(p->v = malloc(p->n * (size_t)dim * sizeof *p->v)))
            return err_set(err, SPH_ERR_RUNTIME, "out of memory for %zu particles", p->n);
        for (size_t i = 0; i < p->n; i++)
            for (int a = 0; a < dim; a++)
                p->v[i * (size_t)dim + a] = fi->velocity[a];
    }
    for (size_t i = 0; i < p->n; i++) {
        const double *x = p->x + i * (size_t)dim;
        int finite = 1;
        for (int a = 0; a < dim; a++)
            finite &= isfinite(x[a]);
        if (!finite)
            snprintf(fault, sizeof fault, "is not finite after the offset");
        else
            point_fault(s, x, fault, sizeof fault);
        if (fault[0]) {
            io_pfile_where(p, given, i, where, sizeof where);
            char pt[128];
            fmt_vec(pt, sizeof pt, x, dim);
            return scene_fail_item(s, &file_list, "fluid.files", k, "path", err, "%s: point %zu %s %s", where, i, pt, fault);
        }
    }
    if (fi->spacing_tolerance > 0.0 && p->n >= 2) {
        double med = 0.0;
        if (!median_nn(s, p, 2.0 * s->spacing, &med))
            return err_set(err, SPH_ERR_RUNTIME, "out of memory for %zu particles", p->n);
        if (fabs(med - s->spacing) > fi->spacing_tolerance * s->spacing)
            return scene_fail_item(s, &file_list, "fluid.files", k, "spacing_tolerance", err,
                             "the particles of %s lie %s%.6g m from their nearest neighbour "
                             "(the median), fluid.spacing is %.6g m: more than %.3g %% apart "
                             "(the particles' mass and h follow fluid.spacing; set it to the "
                             "file's spacing, or spacing_tolerance 0 to accept)",
                             given, med >= 2.0 * s->spacing ? "at least " : "", med,
                             s->spacing, 100.0 * fi->spacing_tolerance);
    }
    return SPH_OK;
}

sph_status scene_files_finalize(scene *s, sph_error *err)
{
    scene_files_free(s);
    if (s->nfiles == 0)
        return SPH_OK;
    if (!(s->file_data = calloc((size_t)s->nfiles, sizeof *s->file_data)))
        return err_set(err, SPH_ERR_RUNTIME, "out of memory (fluid.files)");
    for (int k = 0; k < s->nfiles; k++) {
        sph_status st = finalize_one(s, k, &s->file_data[k], err);
        if (st != SPH_OK) {
            scene_files_free(s);
            return st;
        }
    }
    return SPH_OK;
}

void scene_files_extent(const scene *s, double *top, double *vmax)
{
    *top = 0.0;
    *vmax = 0.0;
    if (!s->file_data)
        return;
    const int dim = s->dim;
    double g2 = 0.0, up[3] = {0, 0, 0};
    for (int a = 0; a < dim; a++)
        g2 += s->gravity[a] * s->gravity[a];
    for (int a = 0; a < dim && g2 > 0.0; a++)
        up[a] = -s->gravity[a] / sqrt(g2);
    for (int k = 0; k < s->nfiles; k++) {
        const io_pfile *p = &s->file_data[k];
        for (size_t i = 0; i < p->n; i++) {
            double h = 0.0, vv = 0.0;
            for (int a = 0; a < dim; a++) {
                h += (p->x[i * (size_t)dim + a] - s->floor_point[a]) * up[a];
                vv += p->v[i * (size_t)dim + a] * p->v[i * (size_t)dim + a];
            }
            if (h > *top)
                *top = h;
            if (sqrt(vv) > *vmax)
                *vmax = sqrt(vv);
        }
    }
}

double scene_files_count(const scene *s)
{
    double n = 0.0;
    for (int k = 0; s->file_data && k < s->nfiles; k++)
        n += (double)s->file_data[k].n;
    return n;
}

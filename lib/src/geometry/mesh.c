/* geometry/mesh: closed triangle meshes (see shape.h): STL reading through ADMesh, the
 * closure check, a bounding-volume hierarchy, exact point-triangle distance and inside by
 * ray parity. */
#include "geometry/shape.h"

#include <admesh/stl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#define LEAF_TRIS 4

static const double *tri(const geom_mesh *m, size_t t) { return m->v + 9 * t; }

static void sub3(const double *a, const double *b, double *o)
{
    for (int k = 0; k < 3; k++)
        o[k] = a[k] - b[k];
}
static double dot3(const double *a, const double *b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
static void cross3(const double *a, const double *b, double *o)
{
    o[0] = a[1] * b[2] - a[2] * b[1];
    o[1] = a[2] * b[0] - a[0] * b[2];
    o[2] = a[0] * b[1] - a[1] * b[0];
}

/* ---- the hierarchy ------------------------------------------------------------------- */

typedef struct key_idx {
    double key;
    unsigned idx;
} key_idx;

static int cmp_key(const void *pa, const void *pb)
{
    const key_idx *a = pa, *b = pb;
    if (a->key != b->key)
        return a->key < b->key ? -1 : 1;
    return a->idx < b->idx ? -1 : (a->idx > b->idx);
}

/* Node over order[first .. first+count): split at the median centroid of the longest axis
 * (ties by triangle index, so the tree is one for any input order of equal keys). */
static unsigned build_node(geom_mesh *m, key_idx *tmp, unsigned first, unsigned count)
{
    unsigned id = (unsigned)m->nnodes++;
    geom_bvh_node *nd = &m->nodes[id];
    double clo[3] = {HUGE_VAL, HUGE_VAL, HUGE_VAL}, chi[3] = {-HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
    for (int k = 0; k < 3; k++) {
        nd->lo[k] = HUGE_VAL;
        nd->hi[k] = -HUGE_VAL;
    }
    for (unsigned i = first; i < first + count; i++) {
        const double *t = tri(m, m->order[i]);
        for (int k = 0; k < 3; k++) {
            double c = (t[k] + t[3 + k] + t[6 + k]) / 3.0;
            clo[k] = c < clo[k] ? c : clo[k];
            chi[k] = c > chi[k] ? c : chi[k];
            for (int v = 0; v < 3; v++) {
                nd->lo[k] = t[3 * v + k] < nd->lo[k] ? t[3 * v + k] : nd->lo[k];
                nd->hi[k] = t[3 * v + k] > nd->hi[k] ? t[3 * v + k] : nd->hi[k];
            }
        }
    }
    nd->first = first;
    nd->count = count;
    nd->left = nd->right = 0;
    if (count <= LEAF_TRIS)
        return id;
    int ax = 0;
    for (int k = 1; k < 3; k++)
        if (chi[k] - clo[k] > chi[ax] - clo[ax])
            ax = k;
    for (unsigned i = 0; i < count; i++) {
        const double *t = tri(m, m->order[first + i]);
        tmp[i].key = t[ax] + t[3 + ax] + t[6 + ax];
        tmp[i].idx = m->order[first + i];
    }
    qsort(tmp, count, sizeof *tmp, cmp_key);
    for (unsigned i = 0; i < count; i++)
        m->order[first + i] = tmp[i].idx;
    unsigned half = count / 2;
    m->nodes[id].count = 0;
    unsigned l = build_node(m, tmp, first, half);
    unsigned r = build_node(m, tmp, first + half, count - half);
    m->nodes[id].left = l;
    m->nodes[id].right = r;
    return id;
}

geom_mesh *geom_mesh_new(const double *v, size_t ntri)
{
    if (ntri == 0 || ntri > (size_t)1 << 28)
        return NULL;
    geom_mesh *m = calloc(1, sizeof *m);
    if (!m)
        return NULL;
    m->ntri = ntri;
    m->v = malloc(ntri * 9 * sizeof *m->v);
    m->fn = malloc(ntri * 3 * sizeof *m->fn);
    m->order = malloc(ntri * sizeof *m->order);
    m->nodes = malloc(2 * ntri * sizeof *m->nodes);
    key_idx *tmp = malloc(ntri * sizeof *tmp);
    if (!m->v || !m->fn || !m->order || !m->nodes || !tmp) {
        free(tmp);
        geom_mesh_free(m);
        return NULL;
    }
    memcpy(m->v, v, ntri * 9 * sizeof *m->v);
    for (int k = 0; k < 3; k++) {
        m->lo[k] = HUGE_VAL;
        m->hi[k] = -HUGE_VAL;
    }
    for (size_t t = 0; t < ntri; t++) {
        const double *p = tri(m, t);
        double e1[3], e2[3], c[3];
        sub3(p + 3, p, e1);
        sub3(p + 6, p, e2);
        cross3(e1, e2, c);
        double len = sqrt(dot3(c, c));
        for (int k = 0; k < 3; k++) {
            m->fn[3 * t + k] = len > 0.0 ? c[k] / len : 0.0;
            for (int q = 0; q < 3; q++) {
                m->lo[k] = p[3 * q + k] < m->lo[k] ? p[3 * q + k] : m->lo[k];
                m->hi[k] = p[3 * q + k] > m->hi[k] ? p[3 * q + k] : m->hi[k];
            }
        }
        m->order[t] = (unsigned)t;
    }
    build_node(m, tmp, 0, (unsigned)ntri);
    free(tmp);
    return m;
}

void geom_mesh_free(geom_mesh *m)
{
    if (!m)
        return;
    free(m->v);
    free(m->fn);
    free(m->order);
    free(m->nodes);
    free(m);
}

/* ---- closure ------------------------------------------------------------------------- */

typedef struct edge_rec {
    double a[3], b[3]; /* the lexicographically smaller vertex first */
} edge_rec;

static int cmp_vert(const double *a, const double *b)
{
    for (int k = 0; k < 3; k++)
        if (a[k] != b[k])
            return a[k] < b[k] ? -1 : 1;
    return 0;
}

static int cmp_edge(const void *pa, const void *pb)
{
    const edge_rec *a = pa, *b = pb;
    int c = cmp_vert(a->a, b->a);
    return c ? c : cmp_vert(a->b, b->b);
}

static void make_edge(const double *p, const double *q, edge_rec *e)
{
    const int sw = cmp_vert(p, q) > 0;
    memcpy(e->a, sw ? q : p, sizeof e->a);
    memcpy(e->b, sw ? p : q, sizeof e->b);
}

int geom_mesh_open_edge(const double *v, size_t ntri, double *e0, double *e1)
{
    size_t ne = 3 * ntri;
    edge_rec *all = malloc((ne ? ne : 1) * sizeof *all);
    if (!all) { /* cannot tell: report the first edge rather than accept */
        memcpy(e0, v, 3 * sizeof *e0);
        memcpy(e1, v + 3, 3 * sizeof *e1);
        return 1;
    }
    for (size_t t = 0; t < ntri; t++)
        for (int j = 0; j < 3; j++)
            make_edge(v + 9 * t + 3 * j, v + 9 * t + 3 * ((j + 1) % 3), &all[3 * t + j]);
    qsort(all, ne, sizeof *all, cmp_edge);
    int found = 0;
    for (size_t t = 0; t < ntri && !found; t++)
        for (int j = 0; j < 3 && !found; j++) {
            const double *p = v + 9 * t + 3 * j, *q = v + 9 * t + 3 * ((j + 1) % 3);
            edge_rec e;
            make_edge(p, q, &e);
            /* the run of equal edges: first by bisection, then its length */
            size_t lo = 0, hi = ne;
            while (lo < hi) {
                size_t mid = lo + (hi - lo) / 2;
                if (cmp_edge(&all[mid], &e) < 0)
                    lo = mid + 1;
                else
                    hi = mid;
            }
            size_t cnt = 0;
            while (lo + cnt < ne && cmp_edge(&all[lo + cnt], &e) == 0)
                cnt++;
            if (cnt != 2) {
                memcpy(e0, p, 3 * sizeof *e0);
                memcpy(e1, q, 3 * sizeof *e1);
                found = 1;
            }
        }
    free(all);
    return found;
}

/* ---- queries ------------------------------------------------------------------------- */

/* Closest point of triangle (a, b, c) to x (Ericson, Real-Time Collision Detection 5.1.5). */
static void closest_on_triangle(const double *x, const double *a, const double *b,
                                const double *c, double *out)
{
    double ab[3], ac[3], ap[3], bp[3], cp[3];
    sub3(b, a, ab);
    sub3(c, a, ac);
    sub3(x, a, ap);
    double d1 = dot3(ab, ap), d2 = dot3(ac, ap);
    if (d1 <= 0.0 && d2 <= 0.0) {
        memcpy(out, a, 3 * sizeof *out);
        return;
    }
    sub3(x, b, bp);
    double d3 = dot3(ab, bp), d4 = dot3(ac, bp);
    if (d3 >= 0.0 && d4 <= d3) {
        memcpy(out, b, 3 * sizeof *out);
        return;
    }
    double vc = d1 * d4 - d3 * d2;
    if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) {
        double w = d1 / (d1 - d3);
        for (int k = 0; k < 3; k++)
            out[k] = a[k] + w * ab[k];
        return;
    }
    sub3(x, c, cp);
    double d5 = dot3(ab, cp), d6 = dot3(ac, cp);
    if (d6 >= 0.0 && d5 <= d6) {
        memcpy(out, c, 3 * sizeof *out);
        return;
    }
    double vb = d5 * d2 - d1 * d6;
    if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) {
        double w = d2 / (d2 - d6);
        for (int k = 0; k < 3; k++)
            out[k] = a[k] + w * ac[k];
        return;
    }
    double va = d3 * d6 - d5 * d4;
    if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0) {
        double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
        for (int k = 0; k < 3; k++)
            out[k] = b[k] + w * (c[k] - b[k]);
        return;
    }
    double den = 1.0 / (va + vb + vc);
    double v = vb * den, w = vc * den;
    for (int k = 0; k < 3; k++)
        out[k] = a[k] + ab[k] * v + ac[k] * w;
}

static double box_dist2(const geom_bvh_node *nd, const double *x)
{
    double s = 0.0;
    for (int k = 0; k < 3; k++) {
        double d = x[k] < nd->lo[k] ? nd->lo[k] - x[k] : (x[k] > nd->hi[k] ? x[k] - nd->hi[k] : 0.0);
        s += d * d;
    }
    return s;
}

/* The nearest triangle (lowest index among equals) and its nearest point. */
static double nearest(const geom_mesh *m, const double *x, double *bp, size_t *bt)
{
    unsigned stack[128];
    int sp = 0;
    double best = HUGE_VAL;
    *bt = 0;
    stack[sp++] = 0;
    while (sp > 0) {
        const geom_bvh_node *nd = &m->nodes[stack[--sp]];
        if (box_dist2(nd, x) > best)
            continue;
        if (nd->count > 0) {
            for (unsigned i = nd->first; i < nd->first + nd->count; i++) {
                const double *t = tri(m, m->order[i]);
                double q[3], d[3];
                closest_on_triangle(x, t, t + 3, t + 6, q);
                sub3(x, q, d);
                double d2 = dot3(d, d);
                if (d2 < best || (d2 == best && m->order[i] < *bt)) {
                    best = d2;
                    *bt = m->order[i];
                    memcpy(bp, q, 3 * sizeof *bp);
                }
            }
            continue;
        }
        /* nearer child last, so it is visited first */
        double dl = box_dist2(&m->nodes[nd->left], x), dr = box_dist2(&m->nodes[nd->right], x);
        if (sp + 2 > (int)(sizeof stack / sizeof stack[0]))
            return best; /* deeper than a balanced tree of 2^64 triangles: cannot happen */
        if (dl <= dr) {
            stack[sp++] = nd->right;
            stack[sp++] = nd->left;
        } else {
            stack[sp++] = nd->left;
            stack[sp++] = nd->right;
        }
    }
    return best;
}

static int ray_box(const geom_bvh_node *nd, const double *o, const double *inv)
{
    double t0 = 0.0, t1 = HUGE_VAL;
    for (int k = 0; k < 3; k++) {
        double a = (nd->lo[k] - o[k]) * inv[k], b = (nd->hi[k] - o[k]) * inv[k];
        if (a > b) {
            double s = a;
            a = b;
            b = s;
        }
        t0 = a > t0 ? a : t0;
        t1 = b < t1 ? b : t1;
        if (t0 > t1)
            return 0;
    }
    return 1;
}

/* Moller-Trumbore: whether the ray o + t d, t > 0, crosses triangle p. */
static int ray_tri(const double *o, const double *d, const double *p)
{
    double e1[3], e2[3], h[3], s[3], q[3];
    sub3(p + 3, p, e1);
    sub3(p + 6, p, e2);
    cross3(d, e2, h);
    double a = dot3(e1, h);
    if (a == 0.0)
        return 0;
    double f = 1.0 / a;
    sub3(o, p, s);
    double u = f * dot3(s, h);
    if (u < 0.0 || u > 1.0)
        return 0;
    cross3(s, e1, q);
    double v = f * dot3(d, q);
    if (v < 0.0 || u + v > 1.0)
        return 0;
    return f * dot3(e2, q) > 0.0;
}

static int ray_parity(const geom_mesh *m, const double *x, const double *d)
{
    double inv[3];
    for (int k = 0; k < 3; k++)
        inv[k] = 1.0 / d[k];
    unsigned stack[128];
    int sp = 0, hits = 0;
    stack[sp++] = 0;
    while (sp > 0) {
        const geom_bvh_node *nd = &m->nodes[stack[--sp]];
        if (!ray_box(nd, x, inv))
            continue;
        if (nd->count > 0) {
            for (unsigned i = nd->first; i < nd->first + nd->count; i++)
                hits += ray_tri(x, d, tri(m, m->order[i]));
            continue;
        }
        if (sp + 2 > (int)(sizeof stack / sizeof stack[0]))
            break;
        stack[sp++] = nd->left;
        stack[sp++] = nd->right;
    }
    return hits & 1;
}

/* The size of the numbers that place the mesh (its bounds), for the surface tolerance. */
static double mesh_tol(const geom_mesh *m)
{
    double s = 0.0;
    for (int k = 0; k < 3; k++) {
        s = fabs(m->lo[k]) > s ? fabs(m->lo[k]) : s;
        s = fabs(m->hi[k]) > s ? fabs(m->hi[k]) : s;
    }
    return GEOM_TOL * s;
}

/* Whether some triangle lies within tol of x. */
static int near_surface(const geom_mesh *m, const double *x, double tol)
{
    unsigned stack[128];
    int sp = 0;
    const double t2 = tol * tol;
    stack[sp++] = 0;
    while (sp > 0) {
        const geom_bvh_node *nd = &m->nodes[stack[--sp]];
        if (box_dist2(nd, x) > t2)
            continue;
        if (nd->count > 0) {
            for (unsigned i = nd->first; i < nd->first + nd->count; i++) {
                const double *t = tri(m, m->order[i]);
                double q[3], d[3];
                closest_on_triangle(x, t, t + 3, t + 6, q);
                sub3(x, q, d);
                if (dot3(d, d) <= t2)
                    return 1;
            }
            continue;
        }
        if (sp + 2 > (int)(sizeof stack / sizeof stack[0]))
            break;
        stack[sp++] = nd->left;
        stack[sp++] = nd->right;
    }
    return 0;
}

int geom_mesh_inside(const geom_mesh *m, const double *x)
{
    const double tol = mesh_tol(m);
    for (int k = 0; k < 3; k++)
        if (!(x[k] >= m->lo[k] - tol && x[k] <= m->hi[k] + tol))
            return 0;
    if (near_surface(m, x, tol))
        return 1;
    /* Three fixed directions with no rational ratio between components that a lattice or
     * an axis-aligned mesh would share; the majority decides a ray that grazes an edge. */
    static const double dirs[3][3] = {{0.5773502691896258, 0.4472135954999579, 0.6831300510639732},
                                      {-0.3826834323650898, 0.7071067811865476, -0.5946035575013605},
                                      {0.2679491924311227, -0.5176380902050415, 0.8124038404635961}};
    int votes = 0;
    for (int r = 0; r < 3; r++)
        votes += ray_parity(m, x, dirs[r]);
    return votes >= 2;
}

double geom_mesh_distance(const geom_mesh *m, const double *x, double *p, double *n)
{
    double q[3];
    size_t t;
    double d2 = nearest(m, x, q, &t);
    double d = sqrt(d2);
    const int in = geom_mesh_inside(m, x);
    double nn[3];
    double scale = fabs(m->hi[0] - m->lo[0]) + fabs(m->hi[1] - m->lo[1]) + fabs(m->hi[2] - m->lo[2]);
    if (d > 1e-12 * scale) {
        for (int k = 0; k < 3; k++)
            nn[k] = (in ? q[k] - x[k] : x[k] - q[k]) / d;
    } else {
        for (int k = 0; k < 3; k++)
            nn[k] = m->fn[3 * t + k];
    }
    for (int k = 0; k < 3; k++) {
        if (p)
            p[k] = q[k];
        if (n)
            n[k] = nn[k];
    }
    return in ? -d : d;
}

/* ---- reading ------------------------------------------------------------------------- */

geom_mesh *geom_mesh_read_stl(const char *path, double scale, const double *offset,
                              size_t max_tri, size_t max_bytes, char *msg, size_t msglen)
{
    struct stat stt;
    /* stat before opening: a FIFO or a device must be refused, not waited on */
    if (stat(path, &stt) != 0) {
        snprintf(msg, msglen, "cannot open STL file '%s'", path);
        return NULL;
    }
    if (!S_ISREG(stt.st_mode)) {
        snprintf(msg, msglen, "STL file '%s' is not a regular file", path);
        return NULL;
    }
    FILE *f = fopen(path, "rb");
    if (!f) {
        snprintf(msg, msglen, "cannot open STL file '%s'", path);
        return NULL;
    }
    fclose(f);
    if ((unsigned long long)stt.st_size > (unsigned long long)max_bytes) {
        snprintf(msg, msglen, "STL file '%s' has %lld bytes; the limit is %zu", path,
                 (long long)stt.st_size, max_bytes);
        return NULL;
    }
    if (stt.st_size < 15) {
        snprintf(msg, msglen, "STL file '%s' is too short to hold a triangle", path);
        return NULL;
    }
    stl_file stl;
    memset(&stl, 0, sizeof stl);
    char pbuf[4096];
    snprintf(pbuf, sizeof pbuf, "%s", path);
    stl_open(&stl, pbuf);
    if (stl_get_error(&stl) || stl.stats.number_of_facets <= 0) {
        snprintf(msg, msglen, "STL file '%s' cannot be read as binary or ASCII STL", path);
        stl_clear_error(&stl); /* stl_close frees nothing while the error is set */
        stl_close(&stl);
        return NULL;
    }
    size_t nt = (size_t)stl.stats.number_of_facets;
    if (nt > max_tri) {
        snprintf(msg, msglen, "STL file '%s' has %zu triangles; the limit is %zu", path, nt,
                 max_tri);
        stl_close(&stl);
        return NULL;
    }
    double *v = malloc(nt * 9 * sizeof *v);
    if (!v) {
        snprintf(msg, msglen, "out of memory reading STL file '%s'", path);
        stl_close(&stl);
        return NULL;
    }
    for (size_t t = 0; t < nt; t++)
        for (int q = 0; q < 3; q++) {
            const stl_vertex *sv = &stl.facet_start[t].vertex[q];
            v[9 * t + 3 * q] = sv->x;
            v[9 * t + 3 * q + 1] = sv->y;
            v[9 * t + 3 * q + 2] = sv->z;
        }
    stl_close(&stl);
    /* closure on the file's own coordinates, so the message shows them */
    double e0[3], e1[3];
    geom_mesh *m = NULL;
    int finite = 1, open = geom_mesh_open_edge(v, nt, e0, e1);
    for (size_t i = 0; i < 9 * nt; i++) {
        v[i] = v[i] * scale + offset[i % 3];
        finite &= isfinite(v[i]);
    }
    if (open)
        snprintf(msg, msglen,
                 "the mesh in STL file '%s' is not closed: its edge (%g, %g, %g)-(%g, %g, %g) "
                 "belongs to a number of triangles other than two",
                 path, e0[0], e0[1], e0[2], e1[0], e1[1], e1[2]);
    else if (!finite)
        snprintf(msg, msglen, "STL file '%s' scaled and offset holds a vertex that is not a "
                 "finite number", path);
    else if (!(m = geom_mesh_new(v, nt)))
        snprintf(msg, msglen, "out of memory for the mesh of STL file '%s'", path);
    free(v);
    return m;
}

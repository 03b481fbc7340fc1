/* geometry/tess: see tess.h. */
#include "geometry/tess.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static const double PI = 3.14159265358979323846;

void tess_init(tess_mesh *m, int dim)
{
    memset(m, 0, sizeof *m);
    m->dim = dim == 2 ? 2 : 3;
}

void tess_free(tess_mesh *m)
{
    free(m->pts);
    free(m->solid);
    m->pts = NULL;
    m->solid = NULL;
    m->ncells = m->cap = 0;
}

int tess_add(tess_mesh *m, const double *p, int64_t solid)
{
    const size_t nv = (size_t)tess_nv(m);
    if (m->failed)
        return 0;
    if (m->ncells == m->cap) {
        size_t cap = m->cap < 64 ? 64 : 2 * m->cap;
        if (cap > SIZE_MAX / (3 * nv * sizeof(double))) {
            m->failed = 1;
            return 0;
        }
        double *pts = realloc(m->pts, cap * 3 * nv * sizeof *pts);
        if (pts)
            m->pts = pts;
        int64_t *sid = pts ? realloc(m->solid, cap * sizeof *sid) : NULL;
        if (!sid) {
            m->failed = 1;
            return 0;
        }
        m->solid = sid;
        m->cap = cap;
    }
    memcpy(m->pts + 3 * nv * m->ncells, p, 3 * nv * sizeof *p);
    m->solid[m->ncells++] = solid;
    return 1;
}

/* ---- small vector helpers ---- */

static void sub3(const double *a, const double *b, double *o)
{
    for (int k = 0; k < 3; k++)
        o[k] = a[k] - b[k];
}

static void cross3(const double *a, const double *b, double *o)
{
    o[0] = a[1] * b[2] - a[2] * b[1];
    o[1] = a[2] * b[0] - a[0] * b[2];
    o[2] = a[0] * b[1] - a[1] * b[0];
}

static double dot3(const double *a, const double *b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

/* A triangle, turned so that its normal has a non-negative component along `out`. */
static void add_tri(tess_mesh *m, const double *a, const double *b, const double *c,
                    const double *out, int64_t solid)
{
    double e1[3], e2[3], n[3], p[9];
    sub3(b, a, e1);
    sub3(c, a, e2);
    cross3(e1, e2, n);
    const int flip = dot3(n, out) < 0.0;
    memcpy(p, a, 3 * sizeof *p);
    memcpy(p + 3, flip ? c : b, 3 * sizeof *p);
    memcpy(p + 6, flip ? b : c, 3 * sizeof *p);
    tess_add(m, p, solid);
}

/* A segment, turned so that (dy, -dx) points along `out`. */
static void add_seg(tess_mesh *m, const double *a, const double *b, const double *out,
                    int64_t solid)
{
    const double dx = b[0] - a[0], dy = b[1] - a[1];
    const int flip = dy * out[0] - dx * out[1] < 0.0;
    double p[6] = {0};
    const double *f = flip ? b : a, *s = flip ? a : b;
    p[0] = f[0], p[1] = f[1];
    p[3] = s[0], p[4] = s[1];
    tess_add(m, p, solid);
}

/* ---- primitives ---- */

void tess_box(tess_mesh *m, const double *lo, const double *hi, const int (*skip)[2],
              int64_t solid)
{
    const int dim = m->dim;
    for (int a = 0; a < dim; a++)
        for (int u = 0; u < 2; u++) {
            if (skip && skip[a][u])
                continue;
            double out[3] = {0, 0, 0};
            out[a] = u ? 1.0 : -1.0;
            const int b = (a + 1) % dim, c = (a + 2) % dim;
            if (dim == 2) {
                double p0[3] = {0}, p1[3] = {0};
                p0[a] = p1[a] = u ? hi[a] : lo[a];
                p0[b] = lo[b];
                p1[b] = hi[b];
                add_seg(m, p0, p1, out, solid);
                continue;
            }
            double q[4][3];
            for (int k = 0; k < 4; k++) {
                q[k][a] = u ? hi[a] : lo[a];
                q[k][b] = (k == 1 || k == 2) ? hi[b] : lo[b];
                q[k][c] = (k >= 2) ? hi[c] : lo[c];
            }
            add_tri(m, q[0], q[1], q[2], out, solid);
            add_tri(m, q[0], q[2], q[3], out, solid);
        }
}

/* An orthonormal pair (u, v) perpendicular to the unit vector n. */
static void perp_basis(const double *n, double *u, double *v)
{
    double t[3] = {0, 0, 0};
    int k = fabs(n[0]) <= fabs(n[1]) ? (fabs(n[0]) <= fabs(n[2]) ? 0 : 2)
                                     : (fabs(n[1]) <= fabs(n[2]) ? 1 : 2);
    t[k] = 1.0;
    cross3(n, t, u);
    double l = sqrt(dot3(u, u));
    for (int i = 0; i < 3; i++)
        u[i] /= l;
    cross3(n, u, v);
}

typedef struct poly_pt {
    double x[3];
    double ang;
} poly_pt;

static int ang_cmp(const void *a, const void *b)
{
    double x = ((const poly_pt *)a)->ang, y = ((const poly_pt *)b)->ang;
    return (x > y) - (x < y);
}

void tess_plane_in_box(tess_mesh *m, const double *point, const double *normal,
                       const double *lo, const double *hi, int64_t solid)
{
    const int dim = m->dim, nc = 1 << dim;
    double n[3] = {normal[0], normal[1], dim == 3 ? normal[2] : 0.0};
    double len = sqrt(dot3(n, n));
    if (!(len > 0.0))
        return;
    for (int k = 0; k < 3; k++)
        n[k] /= len;
    double corner[8][3], s[8];
    for (int c = 0; c < nc; c++) {
        for (int k = 0; k < 3; k++)
            corner[c][k] = k < dim ? ((c >> k) & 1 ? hi[k] : lo[k]) : 0.0;
        double d[3];
        sub3(corner[c], (double[3]){point[0], point[1], dim == 3 ? point[2] : 0.0}, d);
        s[c] = dot3(d, n);
    }
    /* The corners on the plane and the crossings of the box's edges (corner pairs one bit
     * apart), each edge once. */
    poly_pt p[24];
    int np = 0;
    for (int c = 0; c < nc; c++) {
        if (s[c] == 0.0)
            memcpy(p[np++].x, corner[c], sizeof corner[c]);
        for (int k = 0; k < dim; k++) {
            const int e = c | (1 << k);
            if (e == c)
                continue;
            if ((s[c] < 0.0 && s[e] > 0.0) || (s[c] > 0.0 && s[e] < 0.0)) {
                const double t = s[c] / (s[c] - s[e]);
                for (int i = 0; i < 3; i++)
                    p[np].x[i] = corner[c][i] + t * (corner[e][i] - corner[c][i]);
                np++;
            }
        }
    }
    if (np < dim)
        return;
    double cen[3] = {0, 0, 0};
    for (int i = 0; i < np; i++)
        for (int k = 0; k < 3; k++)
            cen[k] += p[i].x[k] / np;
    if (dim == 2) {
        /* The extreme points along the line. */
        const double dir[2] = {-n[1], n[0]};
        int a = 0, b = 0;
        for (int i = 1; i < np; i++) {
            double t = p[i].x[0] * dir[0] + p[i].x[1] * dir[1];
            if (t < p[a].x[0] * dir[0] + p[a].x[1] * dir[1])
                a = i;
            if (t > p[b].x[0] * dir[0] + p[b].x[1] * dir[1])
                b = i;
        }
        if (p[a].x[0] != p[b].x[0] || p[a].x[1] != p[b].x[1])
            add_seg(m, p[a].x, p[b].x, n, solid);
        return;
    }
    double u[3], v[3];
    perp_basis(n, u, v);
    for (int i = 0; i < np; i++) {
        double d[3];
        sub3(p[i].x, cen, d);
        p[i].ang = atan2(dot3(d, v), dot3(d, u));
    }
    qsort(p, (size_t)np, sizeof *p, ang_cmp);
    /* Drop repeated points (a corner on the plane is also where its edges cross it). */
    int k = 0;
    for (int i = 0; i < np; i++)
        if (k == 0 || memcmp(p[i].x, p[k - 1].x, sizeof p[i].x) != 0)
            p[k++] = p[i];
    if (k > 1 && memcmp(p[0].x, p[k - 1].x, sizeof p[0].x) == 0)
        k--;
    for (int i = 1; i + 1 < k; i++)
        add_tri(m, p[0].x, p[i].x, p[i + 1].x, n, solid);
}

int tess_segments(double r, double h)
{
    double n = h > 0.0 ? ceil(2.0 * PI * r / (0.5 * h)) : TESS_MIN_SEGMENTS;
    if (!(n >= TESS_MIN_SEGMENTS))
        n = TESS_MIN_SEGMENTS;
    if (n > TESS_MAX_SEGMENTS)
        n = TESS_MAX_SEGMENTS;
    return (int)n;
}

static int round4(int nseg)
{
    if (nseg < 4)
        nseg = 4;
    if (nseg > TESS_MAX_SEGMENTS)
        nseg = TESS_MAX_SEGMENTS;
    return (nseg + 3) / 4 * 4;
}

/* The point of ring i (0 .. nr, pole to pole) and meridian j of a sphere; the poles are
 * exact (sin pi is not 0 in floating point). */
static void sphere_pt(const double *c, double r, int nr, int ns, int i, int j, double *x)
{
    j %= ns;
    if (i == 0 || i == nr) {
        x[0] = c[0];
        x[1] = c[1];
        x[2] = c[2] + (i == 0 ? r : -r);
        return;
    }
    const double th = PI * i / nr, ph = 2.0 * PI * j / ns;
    x[0] = c[0] + r * sin(th) * cos(ph);
    x[1] = c[1] + r * sin(th) * sin(ph);
    x[2] = c[2] + r * cos(th);
}

void tess_sphere(tess_mesh *m, const double *c, double r, int nseg, int64_t solid)
{
    const int ns = round4(nseg);
    if (m->dim == 2) {
        for (int j = 0; j < ns; j++) {
            double a[3] = {0}, b[3] = {0}, out[3] = {0};
            const double p0 = 2.0 * PI * j / ns, p1 = 2.0 * PI * ((j + 1) % ns) / ns;
            a[0] = c[0] + r * cos(p0), a[1] = c[1] + r * sin(p0);
            b[0] = c[0] + r * cos(p1), b[1] = c[1] + r * sin(p1);
            out[0] = 0.5 * (a[0] + b[0]) - c[0], out[1] = 0.5 * (a[1] + b[1]) - c[1];
            add_seg(m, a, b, out, solid);
        }
        return;
    }
    const int nr = ns / 2;
    for (int i = 0; i < nr; i++)
        for (int j = 0; j < ns; j++) {
            double q[4][3], out[3];
            sphere_pt(c, r, nr, ns, i, j, q[0]);
            sphere_pt(c, r, nr, ns, i, j + 1, q[1]);
            sphere_pt(c, r, nr, ns, i + 1, j + 1, q[2]);
            sphere_pt(c, r, nr, ns, i + 1, j, q[3]);
            for (int k = 0; k < 3; k++)
                out[k] = 0.25 * (q[0][k] + q[1][k] + q[2][k] + q[3][k]) - c[k];
            if (i > 0)
                add_tri(m, q[0], q[1], q[2], out, solid);
            if (i < nr - 1)
                add_tri(m, q[0], q[2], q[3], out, solid);
        }
}

void tess_cylinder(tess_mesh *m, const double *c, const double *axis, double r, double half,
                   int nseg, int64_t solid)
{
    if (m->dim != 3)
        return;
    const int ns = round4(nseg);
    double u[3], v[3];
    perp_basis(axis, u, v);
    double cap[2][3];
    for (int k = 0; k < 3; k++) {
        cap[0][k] = c[k] - half * axis[k];
        cap[1][k] = c[k] + half * axis[k];
    }
    for (int j = 0; j < ns; j++) {
        double q[2][2][3]; /* [end][j or j+1] */
        for (int t = 0; t < 2; t++) {
            const double ph = 2.0 * PI * ((j + t) % ns) / ns, cp = cos(ph), sp = sin(ph);
            for (int e = 0; e < 2; e++)
                for (int k = 0; k < 3; k++)
                    q[e][t][k] = cap[e][k] + r * (cp * u[k] + sp * v[k]);
        }
        double out[3];
        const double ph = 2.0 * PI * (j + 0.5) / ns;
        for (int k = 0; k < 3; k++)
            out[k] = cos(ph) * u[k] + sin(ph) * v[k];
        add_tri(m, q[0][0], q[0][1], q[1][1], out, solid);
        add_tri(m, q[0][0], q[1][1], q[1][0], out, solid);
        double down[3] = {-axis[0], -axis[1], -axis[2]};
        add_tri(m, cap[0], q[0][0], q[0][1], down, solid);
        add_tri(m, cap[1], q[1][0], q[1][1], axis, solid);
    }
}

void tess_triangles(tess_mesh *m, const double *v, size_t ntri, int64_t solid)
{
    if (m->dim != 3)
        return;
    for (size_t t = 0; t < ntri; t++)
        tess_add(m, v + 9 * t, solid);
}

/* ---- level sets ---- */

typedef struct lgrid {
    const geom_set *g;
    int s;
    double lo[3], h;
    long n[3];     /* points along each axis */
    double *f;     /* signed distance at each point, x fastest */
} lgrid;

static long lg_index(const lgrid *G, const long *i) { return i[0] + G->n[0] * (i[1] + G->n[1] * i[2]); }

static void lg_point(const lgrid *G, const long *i, double *x)
{
    for (int k = 0; k < 3; k++)
        x[k] = G->lo[k] + (double)i[k] * G->h;
}

/* Where the zero level crosses the grid edge between points i and j (signs differ),
 * computed from the lower-indexed end, so both cells sharing the edge get the same bits. */
static void lg_cross(const lgrid *G, const long *i, const long *j, double *x)
{
    const long *a = i, *b = j;
    if (lg_index(G, j) < lg_index(G, i))
        a = j, b = i;
    double xa[3], xb[3];
    lg_point(G, a, xa);
    lg_point(G, b, xb);
    const double fa = G->f[lg_index(G, a)], fb = G->f[lg_index(G, b)];
    const double t = fa / (fa - fb);
    for (int k = 0; k < 3; k++)
        x[k] = xa[k] + t * (xb[k] - xa[k]);
}

/* One simplex (dim + 1 grid points): its piece of the zero level, facing out. */
static void lg_simplex(tess_mesh *m, const lgrid *G, long (*v)[3], int nv, int64_t solid)
{
    int in[4], out[4], ni = 0, no = 0;
    for (int k = 0; k < nv; k++) {
        if (G->f[lg_index(G, v[k])] < 0.0)
            in[ni++] = k;
        else
            out[no++] = k;
    }
    if (ni == 0 || no == 0)
        return;
    double ci[3] = {0, 0, 0}, co[3] = {0, 0, 0}, dir[3];
    for (int k = 0; k < ni; k++) {
        double x[3];
        lg_point(G, v[in[k]], x);
        for (int c = 0; c < 3; c++)
            ci[c] += x[c] / ni;
    }
    for (int k = 0; k < no; k++) {
        double x[3];
        lg_point(G, v[out[k]], x);
        for (int c = 0; c < 3; c++)
            co[c] += x[c] / no;
    }
    sub3(co, ci, dir);
    if (nv == 3) { /* a triangle of the 2D grid: one segment */
        int lone = ni == 1 ? in[0] : out[0];
        int o1 = ni == 1 ? out[0] : in[0], o2 = ni == 1 ? out[1] : in[1];
        double a[3], b[3];
        lg_cross(G, v[lone], v[o1], a);
        lg_cross(G, v[lone], v[o2], b);
        a[2] = b[2] = 0.0;
        add_seg(m, a, b, dir, solid);
        return;
    }
    if (ni == 1 || no == 1) {
        int lone = ni == 1 ? in[0] : out[0];
        const int *oth = ni == 1 ? out : in;
        double a[3], b[3], c[3];
        lg_cross(G, v[lone], v[oth[0]], a);
        lg_cross(G, v[lone], v[oth[1]], b);
        lg_cross(G, v[lone], v[oth[2]], c);
        add_tri(m, a, b, c, dir, solid);
        return;
    }
    /* Two in, two out: the quad in0-out0, in0-out1, in1-out1, in1-out0. */
    double q[4][3];
    lg_cross(G, v[in[0]], v[out[0]], q[0]);
    lg_cross(G, v[in[0]], v[out[1]], q[1]);
    lg_cross(G, v[in[1]], v[out[1]], q[2]);
    lg_cross(G, v[in[1]], v[out[0]], q[3]);
    add_tri(m, q[0], q[1], q[2], dir, solid);
    add_tri(m, q[0], q[2], q[3], dir, solid);
}

void tess_level_set(tess_mesh *m, const geom_set *g, int s, const double *lo, const double *hi,
                    double h, int64_t solid)
{
    const int dim = m->dim;
    lgrid G = {.g = g, .s = s, .h = h, .n = {1, 1, 1}};
    double cost = geom_set_cost(g, s);
    if (!(cost >= 1.0))
        cost = 1.0;
    if (!(h > 0.0))
        return;
    for (int k = 0; k < dim; k++)
        if (!(hi[k] > lo[k]) || !isfinite(lo[k]) || !isfinite(hi[k]))
            return;
    for (;;) {
        double work = cost;
        for (int k = 0; k < dim; k++)
            work *= floor((hi[k] - lo[k]) / G.h) + 2.0;
        if (work <= TESS_MAX_GRID_WORK)
            break;
        G.h *= 2.0;
    }
    size_t total = 1;
    for (int k = 0; k < 3; k++) {
        G.lo[k] = k < dim ? lo[k] : 0.0;
        if (k < dim)
            G.n[k] = (long)floor((hi[k] - lo[k]) / G.h) + 2;
        total *= (size_t)G.n[k];
    }
    G.f = malloc(total * sizeof *G.f);
    if (!G.f) {
        m->failed = 1;
        return;
    }
    long i[3];
    for (i[2] = 0; i[2] < G.n[2]; i[2]++)
        for (i[1] = 0; i[1] < G.n[1]; i[1]++)
            for (i[0] = 0; i[0] < G.n[0]; i[0]++) {
                double x[3];
                lg_point(&G, i, x);
                double f = geom_distance(g, s, x, NULL, NULL);
                /* No zero at a grid point: a crossing then never lands on one, which would
                 * make degenerate cells. */
                if (f == 0.0 || !isfinite(f))
                    f = isnan(f) ? 1.0 : (f == 0.0 ? 1e-9 * G.h : f);
                G.f[lg_index(&G, i)] = f;
            }
    if (dim == 2) {
        /* Each square split along its (0,0)-(1,1) diagonal. */
        for (i[1] = 0; i[1] + 1 < G.n[1]; i[1]++)
            for (i[0] = 0; i[0] + 1 < G.n[0]; i[0]++) {
                long c0[3] = {i[0], i[1], 0}, c1[3] = {i[0] + 1, i[1], 0},
                     c2[3] = {i[0], i[1] + 1, 0}, c3[3] = {i[0] + 1, i[1] + 1, 0};
                long t1[3][3], t2[3][3];
                memcpy(t1[0], c0, sizeof c0), memcpy(t1[1], c1, sizeof c1), memcpy(t1[2], c3, sizeof c3);
                memcpy(t2[0], c0, sizeof c0), memcpy(t2[1], c2, sizeof c2), memcpy(t2[2], c3, sizeof c3);
                lg_simplex(m, &G, t1, 3, solid);
                lg_simplex(m, &G, t2, 3, solid);
            }
    } else {
        /* Each cube split into the 6 tetrahedra around its main diagonal (Kuhn): the
         * faces' diagonals agree between neighbouring cubes, so the pieces join. */
        static const int perm[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2},
                                       {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
        for (i[2] = 0; i[2] + 1 < G.n[2]; i[2]++)
            for (i[1] = 0; i[1] + 1 < G.n[1]; i[1]++)
                for (i[0] = 0; i[0] + 1 < G.n[0]; i[0]++)
                    for (int t = 0; t < 6; t++) {
                        long v[4][3];
                        memcpy(v[0], i, sizeof v[0]);
                        memcpy(v[1], v[0], sizeof v[0]);
                        v[1][perm[t][0]]++;
                        memcpy(v[2], v[1], sizeof v[0]);
                        v[2][perm[t][1]]++;
                        memcpy(v[3], v[2], sizeof v[0]);
                        v[3][perm[t][2]]++;
                        lg_simplex(m, &G, v, 4, solid);
                    }
    }
    free(G.f);
}

void tess_shape(tess_mesh *m, const geom_set *g, int s, const double *lo, const double *hi,
                double h, int64_t solid)
{
    const geom_shape *sh = &g->shapes[s];
    switch (sh->kind) {
    case GEOM_BOX: tess_box(m, sh->a, sh->b, NULL, solid); return;
    case GEOM_SPHERE: tess_sphere(m, sh->a, sh->r, tess_segments(sh->r, h), solid); return;
    case GEOM_CYLINDER:
        tess_cylinder(m, sh->a, sh->b, sh->r, sh->half, tess_segments(sh->r, h), solid);
        return;
    case GEOM_HALFSPACE: tess_plane_in_box(m, sh->a, sh->b, lo, hi, solid); return;
    case GEOM_MESH: tess_triangles(m, sh->mesh->v, sh->mesh->ntri, solid); return;
    default: break;
    }
    double blo[3], bhi[3];
    if (geom_bounds(g, s, blo, bhi) < 0)
        return;
    for (int k = 0; k < m->dim; k++) {
        blo[k] = fmax(blo[k], lo[k]) - h;
        bhi[k] = fmin(bhi[k], hi[k]) + h;
    }
    tess_level_set(m, g, s, blo, bhi, h, solid);
}

double tess_area(const tess_mesh *m)
{
    double sum = 0.0;
    for (size_t c = 0; c < m->ncells; c++) {
        const double *p = m->pts + 3 * (size_t)tess_nv(m) * c;
        double e1[3], e2[3], n[3];
        sub3(p + 3, p, e1);
        if (m->dim == 2) {
            sum += sqrt(e1[0] * e1[0] + e1[1] * e1[1]);
            continue;
        }
        sub3(p + 6, p, e2);
        cross3(e1, e2, n);
        sum += 0.5 * sqrt(dot3(n, n));
    }
    return sum;
}

double tess_volume(const tess_mesh *m)
{
    double sum = 0.0;
    for (size_t c = 0; c < m->ncells; c++) {
        const double *p = m->pts + 3 * (size_t)tess_nv(m) * c;
        if (m->dim == 2) {
            sum += 0.5 * (p[0] * p[4] - p[3] * p[1]);
            continue;
        }
        double n[3];
        cross3(p + 3, p + 6, n);
        sum += dot3(p, n) / 6.0;
    }
    return sum;
}

void tess_move(tess_mesh *m, const tess_pose *pose, int npose)
{
    if (!pose)
        return;
    const int nv = tess_nv(m);
    for (size_t c = 0; c < m->ncells; c++) {
        if (m->solid[c] < 0 || m->solid[c] >= npose)
            continue;
        const tess_pose *q = &pose[m->solid[c]];
        for (int k = 0; k < nv; k++) {
            double *x = m->pts + 3 * ((size_t)nv * c + (size_t)k), d[3], y[3];
            sub3(x, q->centre, d);
            for (int r = 0; r < 3; r++)
                y[r] = q->centre[r] + dot3(q->rot + 3 * r, d) + q->shift[r];
            memcpy(x, y, sizeof y);
        }
    }
}

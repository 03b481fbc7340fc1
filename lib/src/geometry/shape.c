/* geometry/shape: see shape.h. */
#include "geometry/shape.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* ---- primitives ---------------------------------------------------------------------- */

/* Box: inside is the largest face distance (negative), outside the distance to the clamped
 * point. Ties go to the lowest axis. */
static double box_distance(int dim, const double *lo, const double *hi, const double *x,
                           double *p, double *n)
{
    double q[3] = {0, 0, 0}, c[3] = {0, 0, 0}, out2 = 0.0;
    int outside = 0;
    for (int k = 0; k < dim; k++) {
        c[k] = x[k] < lo[k] ? lo[k] : (x[k] > hi[k] ? hi[k] : x[k]);
        double d = x[k] - c[k];
        out2 += d * d;
        outside |= d != 0.0;
        q[k] = d;
    }
    if (outside) {
        double d = sqrt(out2);
        for (int k = 0; k < dim; k++) {
            if (p)
                p[k] = c[k];
            if (n)
                n[k] = q[k] / d;
        }
        return d;
    }
    int best = 0;
    double bd = -HUGE_VAL, sgn = 1.0;
    for (int k = 0; k < dim; k++) {
        double dl = lo[k] - x[k], dh = x[k] - hi[k]; /* both <= 0 */
        if (dl > bd) {
            bd = dl;
            best = k;
            sgn = -1.0;
        }
        if (dh > bd) {
            bd = dh;
            best = k;
            sgn = 1.0;
        }
    }
    for (int k = 0; k < dim; k++) {
        if (p)
            p[k] = k == best ? (sgn > 0 ? hi[k] : lo[k]) : x[k];
        if (n)
            n[k] = k == best ? sgn : 0.0;
    }
    return bd;
}

/* A unit vector normal to the unit vector a (for a point on an axis). */
static void any_normal(const double *a, double *u)
{
    int k = fabs(a[0]) <= fabs(a[1]) ? (fabs(a[0]) <= fabs(a[2]) ? 0 : 2)
                                     : (fabs(a[1]) <= fabs(a[2]) ? 1 : 2);
    double e[3] = {0, 0, 0};
    e[k] = 1.0;
    double d = e[0] * a[0] + e[1] * a[1] + e[2] * a[2], len2 = 0.0;
    for (int i = 0; i < 3; i++) {
        u[i] = e[i] - d * a[i];
        len2 += u[i] * u[i];
    }
    for (int i = 0; i < 3; i++)
        u[i] /= sqrt(len2);
}

static double sphere_distance(int dim, const double *c, double r, const double *x, double *p,
                              double *n)
{
    double d[3] = {0, 0, 0}, len2 = 0.0;
    for (int k = 0; k < dim; k++) {
        d[k] = x[k] - c[k];
        len2 += d[k] * d[k];
    }
    double len = sqrt(len2);
    double u[3] = {1, 0, 0};
    if (len > 0.0)
        for (int k = 0; k < dim; k++)
            u[k] = d[k] / len;
    for (int k = 0; k < dim; k++) {
        if (p)
            p[k] = c[k] + r * u[k];
        if (n)
            n[k] = u[k];
    }
    return len - r;
}

/* Finite cylinder (3D): centre c, unit axis a, radius r, half length hl. */
static double cylinder_distance(const double *c, const double *a, double r, double hl,
                                const double *x, double *p, double *n)
{
    double d[3], t = 0.0, rv[3], rho2 = 0.0;
    for (int k = 0; k < 3; k++) {
        d[k] = x[k] - c[k];
        t += d[k] * a[k];
    }
    for (int k = 0; k < 3; k++) {
        rv[k] = d[k] - t * a[k];
        rho2 += rv[k] * rv[k];
    }
    double rho = sqrt(rho2), u[3];
    if (rho > 0.0)
        for (int k = 0; k < 3; k++)
            u[k] = rv[k] / rho;
    else
        any_normal(a, u);
    const double sg = t < 0.0 ? -1.0 : 1.0;
    const double dr = rho - r, da = fabs(t) - hl;
    double pp[3], nn[3], dist;
    if (dr > 0.0 && da > 0.0) { /* nearest the rim */
        dist = sqrt(dr * dr + da * da);
        for (int k = 0; k < 3; k++) {
            pp[k] = c[k] + sg * hl * a[k] + r * u[k];
            nn[k] = (x[k] - pp[k]) / dist;
        }
    } else if (dr >= da) { /* the curved side */
        dist = dr;
        for (int k = 0; k < 3; k++) {
            pp[k] = c[k] + t * a[k] + r * u[k];
            nn[k] = u[k];
        }
    } else { /* an end cap */
        dist = da;
        for (int k = 0; k < 3; k++) {
            pp[k] = x[k] - da * sg * a[k];
            nn[k] = sg * a[k];
        }
    }
    for (int k = 0; k < 3; k++) {
        if (p)
            p[k] = pp[k];
        if (n)
            n[k] = nn[k];
    }
    return dist;
}

static double halfspace_distance(int dim, const double *pt, const double *nv, const double *x,
                                 double *p, double *n)
{
    double s = 0.0;
    for (int k = 0; k < dim; k++)
        s += (x[k] - pt[k]) * nv[k];
    for (int k = 0; k < dim; k++) {
        if (p)
            p[k] = x[k] - s * nv[k];
        if (n)
            n[k] = nv[k];
    }
    return s;
}

/* ---- evaluation ---------------------------------------------------------------------- */

/* The tolerance of closed shapes: GEOM_TOL times the size of the numbers that place it. */
static double tol_of(int dim, const double *a, const double *b, double r)
{
    double m = r;
    for (int k = 0; k < dim; k++) {
        m = fabs(a[k]) > m ? fabs(a[k]) : m;
        if (b)
            m = fabs(b[k]) > m ? fabs(b[k]) : m;
    }
    return GEOM_TOL * m;
}

int geom_inside(const geom_set *g, int s, const double *x)
{
    const geom_shape *sh = &g->shapes[s];
    const int dim = g->dim;
    switch (sh->kind) {
    case GEOM_BOX: {
        const double tol = tol_of(dim, sh->a, sh->b, 0.0);
        for (int k = 0; k < dim; k++)
            if (!(x[k] >= sh->a[k] - tol && x[k] <= sh->b[k] + tol))
                return 0;
        return 1;
    }
    case GEOM_SPHERE: {
        double r2 = 0.0, r = sh->r + tol_of(dim, sh->a, NULL, sh->r);
        for (int k = 0; k < dim; k++)
            r2 += (x[k] - sh->a[k]) * (x[k] - sh->a[k]);
        return r2 <= r * r;
    }
    case GEOM_CYLINDER: {
        double t = 0.0, r2 = 0.0;
        const double tol = tol_of(3, sh->a, NULL, sh->r + sh->half), r = sh->r + tol;
        for (int k = 0; k < 3; k++)
            t += (x[k] - sh->a[k]) * sh->b[k];
        if (!(fabs(t) <= sh->half + tol))
            return 0;
        for (int k = 0; k < 3; k++) {
            double e = x[k] - sh->a[k] - t * sh->b[k];
            r2 += e * e;
        }
        return r2 <= r * r;
    }
    case GEOM_HALFSPACE: {
        double s2 = 0.0;
        for (int k = 0; k < dim; k++)
            s2 += (x[k] - sh->a[k]) * sh->b[k];
        return s2 <= tol_of(dim, sh->a, NULL, 0.0);
    }
    case GEOM_MESH: return geom_mesh_inside(sh->mesh, x);
    case GEOM_UNION:
        for (int i = 0; i < sh->nof; i++)
            if (geom_inside(g, sh->of[i], x))
                return 1;
        return 0;
    case GEOM_INTERSECTION:
        for (int i = 0; i < sh->nof; i++)
            if (!geom_inside(g, sh->of[i], x))
                return 0;
        return sh->nof > 0;
    case GEOM_DIFFERENCE:
        if (sh->nof == 0 || !geom_inside(g, sh->of[0], x))
            return 0;
        for (int i = 1; i < sh->nof; i++)
            if (geom_inside(g, sh->of[i], x))
                return 0;
        return 1;
    case GEOM_KIND_COUNT: break;
    }
    return 0;
}

double geom_distance(const geom_set *g, int s, const double *x, double *p, double *n)
{
    const geom_shape *sh = &g->shapes[s];
    const int dim = g->dim;
    switch (sh->kind) {
    case GEOM_BOX: return box_distance(dim, sh->a, sh->b, x, p, n);
    case GEOM_SPHERE: return sphere_distance(dim, sh->a, sh->r, x, p, n);
    case GEOM_CYLINDER: return cylinder_distance(sh->a, sh->b, sh->r, sh->half, x, p, n);
    case GEOM_HALFSPACE: return halfspace_distance(dim, sh->a, sh->b, x, p, n);
    case GEOM_MESH: return geom_mesh_distance(sh->mesh, x, p, n);
    case GEOM_UNION:
    case GEOM_INTERSECTION:
    case GEOM_DIFFERENCE: {
        /* union: min; intersection: max; difference: max(d_0, -d_1, ...). The child that
         * attains it gives the point and the normal (negated for a subtracted one). */
        double best = sh->kind == GEOM_UNION ? HUGE_VAL : -HUGE_VAL;
        double bp[3] = {0, 0, 0}, bn[3] = {0, 0, 0};
        for (int i = 0; i < sh->nof; i++) {
            double cp[3] = {0, 0, 0}, cn[3] = {0, 0, 0};
            double d = geom_distance(g, sh->of[i], x, cp, cn);
            const int neg = sh->kind == GEOM_DIFFERENCE && i > 0;
            if (neg) {
                d = -d;
                for (int k = 0; k < 3; k++)
                    cn[k] = -cn[k];
            }
            const int better = sh->kind == GEOM_UNION ? d < best : d > best;
            if (better) {
                best = d;
                memcpy(bp, cp, sizeof bp);
                memcpy(bn, cn, sizeof bn);
            }
        }
        for (int k = 0; k < dim; k++) {
            if (p)
                p[k] = bp[k];
            if (n)
                n[k] = bn[k];
        }
        return best;
    }
    case GEOM_KIND_COUNT: break;
    }
    return HUGE_VAL;
}

int geom_bounds(const geom_set *g, int s, double *lo, double *hi)
{
    const geom_shape *sh = &g->shapes[s];
    const int dim = g->dim;
    for (int k = 0; k < 3; k++) {
        lo[k] = k < dim ? -HUGE_VAL : 0.0;
        hi[k] = k < dim ? HUGE_VAL : 0.0;
    }
    switch (sh->kind) {
    case GEOM_BOX:
        for (int k = 0; k < dim; k++) {
            lo[k] = sh->a[k];
            hi[k] = sh->b[k];
        }
        return 1;
    case GEOM_SPHERE:
        for (int k = 0; k < dim; k++) {
            lo[k] = sh->a[k] - sh->r;
            hi[k] = sh->a[k] + sh->r;
        }
        return 1;
    case GEOM_CYLINDER:
        for (int k = 0; k < 3; k++) {
            double ax = sh->b[k] * sh->b[k];
            double e = sh->half * fabs(sh->b[k]) + sh->r * sqrt(ax < 1.0 ? 1.0 - ax : 0.0);
            lo[k] = sh->a[k] - e;
            hi[k] = sh->a[k] + e;
        }
        return 1;
    case GEOM_HALFSPACE:
        /* Bounded only on the side its normal points to along an axis it is normal to. */
        for (int k = 0; k < dim; k++) {
            int other = 0;
            for (int j = 0; j < dim; j++)
                other |= j != k && sh->b[j] != 0.0;
            if (!other && sh->b[k] > 0.0)
                hi[k] = sh->a[k];
            if (!other && sh->b[k] < 0.0)
                lo[k] = sh->a[k];
        }
        return 0;
    case GEOM_MESH:
        for (int k = 0; k < 3; k++) {
            lo[k] = sh->mesh->lo[k];
            hi[k] = sh->mesh->hi[k];
        }
        return 1;
    case GEOM_UNION:
    case GEOM_INTERSECTION:
    case GEOM_DIFFERENCE: {
        if (sh->nof == 0)
            return -1;
        int any = 0;
        for (int i = 0; i < (sh->kind == GEOM_DIFFERENCE ? 1 : sh->nof); i++) {
            double cl[3], ch[3];
            int r = geom_bounds(g, sh->of[i], cl, ch);
            if (sh->kind == GEOM_UNION) {
                if (r < 0)
                    continue;
                for (int k = 0; k < dim; k++) {
                    lo[k] = any && lo[k] < cl[k] ? lo[k] : cl[k];
                    hi[k] = any && hi[k] > ch[k] ? hi[k] : ch[k];
                }
                any = 1;
            } else {
                if (r < 0)
                    return -1;
                for (int k = 0; k < dim; k++) {
                    lo[k] = i > 0 && lo[k] > cl[k] ? lo[k] : cl[k];
                    hi[k] = i > 0 && hi[k] < ch[k] ? hi[k] : ch[k];
                }
            }
        }
        if (sh->kind == GEOM_UNION && !any)
            return -1;
        int finite = 1;
        for (int k = 0; k < dim; k++) {
            if (lo[k] > hi[k])
                return -1;
            finite &= isfinite(lo[k]) && isfinite(hi[k]);
        }
        return finite;
    }
    case GEOM_KIND_COUNT: break;
    }
    return -1;
}

/* ---- sets ---------------------------------------------------------------------------- */

geom_set *geom_set_new(int dim, int n)
{
    geom_set *g = calloc(1, sizeof *g);
    if (!g)
        return NULL;
    g->dim = dim;
    g->n = n;
    g->shapes = calloc(n > 0 ? (size_t)n : 1, sizeof *g->shapes);
    g->meshes = calloc(n > 0 ? (size_t)n : 1, sizeof *g->meshes);
    if (!g->shapes || !g->meshes) {
        geom_set_free(g);
        return NULL;
    }
    return g;
}

void geom_set_free(geom_set *g)
{
    if (!g)
        return;
    for (int i = 0; g->meshes && i < g->n; i++)
        geom_mesh_free(g->meshes[i]);
    free(g->meshes);
    free(g->shapes);
    free(g);
}

/* Depth-first colouring: 1 = on the current path, 2 = done. Returns the first shape found
 * on a cycle, or -1. */
static int cycle_from(const geom_set *g, int s, unsigned char *mark)
{
    mark[s] = 1;
    const geom_shape *sh = &g->shapes[s];
    for (int i = 0; sh->kind >= GEOM_UNION && i < sh->nof; i++) {
        int c = sh->of[i];
        if (mark[c] == 1)
            return c;
        if (mark[c] == 0) {
            int r = cycle_from(g, c, mark);
            if (r >= 0)
                return r;
        }
    }
    mark[s] = 2;
    return -1;
}

int geom_set_find_cycle(const geom_set *g)
{
    unsigned char mark[256];
    if (g->n > (int)sizeof mark)
        return 0;
    memset(mark, 0, sizeof mark);
    for (int s = 0; s < g->n; s++)
        if (mark[s] == 0) {
            int r = cycle_from(g, s, mark);
            if (r >= 0)
                return r;
        }
    return -1;
}

static double cost_memo(const geom_set *g, int s, double *memo)
{
    if (memo[s] > 0.0)
        return memo[s];
    const geom_shape *sh = &g->shapes[s];
    double c = 1.0;
    for (int i = 0; sh->kind >= GEOM_UNION && i < sh->nof; i++)
        c += cost_memo(g, sh->of[i], memo);
    return memo[s] = c;
}

double geom_set_cost(const geom_set *g, int s)
{
    double memo[256];
    if (g->n > 256)
        return HUGE_VAL;
    memset(memo, 0, sizeof memo);
    return cost_memo(g, s, memo);
}

/* periodic: see periodic.h. */
#include "particles/periodic.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "base/common.h"

/* The cell coordinate along axis k, unclamped, computed as cells_index_of computes it. */
static long axis_cell(const cells_grid *g, int k, double x)
{
    return (long)((x - g->lo[k]) * g->inv_size[k]);
}

/* Rounding moves a coordinate by a few units in the last place at most: a bound on the
 * steps that put it on the right side of a cell edge. */
#define PERIODIC_MAX_NUDGE 64

double periodic_image(const cells_grid *g, int k, double x, int dir)
{
    double y = x + (double)dir * g->period[k];
    const long top = g->n[k] - g->pad[k];
    for (int q = 0; q < PERIODIC_MAX_NUDGE; q++) {
        long c = axis_cell(g, k, y);
        if (dir > 0 && c < top)
            y = nextafter(y, INFINITY);
        else if (dir < 0 && c >= g->pad[k])
            y = nextafter(y, -INFINITY);
        else
            break;
    }
    return y;
}

static double wrap_coord(const cells_grid *g, int k, double x)
{
    const double L = g->period[k], p = g->plo[k];
    if (!isfinite(x)) /* the checks stop the run */
        return x;
    if (x < p || x >= p + L)
        x -= L * floor((x - p) / L);
    const long top = g->n[k] - g->pad[k];
    for (int q = 0; q < PERIODIC_MAX_NUDGE; q++) {
        long c = axis_cell(g, k, x);
        if (c < g->pad[k])
            x = nextafter(x, INFINITY);
        else if (c >= top)
            x = nextafter(x, -INFINITY);
        else
            break;
    }
    return x;
}

void periodic_wrap(const cells_grid *g, double *x, size_t n)
{
    const int dim = g->dim;
#pragma omp parallel for schedule(static) if(n >= SPH_PAR_MIN)
    for (size_t i = 0; i < n; i++)
        for (int k = 0; k < dim; k++)
            if (g->pad[k])
                x[i * (size_t)dim + k] = wrap_coord(g, k, x[i * (size_t)dim + k]);
}

void periodic_free(periodic_state *ps)
{
    free(ps->root);
    ps->root = NULL;
    ps->cap = 0;
}

static int reserve(periodic_state *ps, size_t n)
{
    if (n <= ps->cap)
        return 1;
    size_t cap = n + n / 2 + 64;
    int64_t *a = realloc(ps->root, cap * sizeof *a);
    if (!a)
        return 0;
    ps->root = a;
    ps->cap = cap;
    return 1;
}

/* Particle `from`'s element of every field into particle `to`. */
static void copy_particle(fields_registry *r, size_t from, size_t to)
{
    for (int f = 0; f < r->count; f++) {
        size_t eb = fields_elem_bytes(&r->f[f]);
        char *d = r->f[f].data;
        memcpy(d + to * eb, d + from * eb, eb);
    }
}

/* Which side's image particle i needs along k: +1 near the lower face (its image goes
 * beyond the upper one), -1 near the upper face, 0 neither. */
static int image_side(const cells_grid *g, int k, double x)
{
    const long c = axis_cell(g, k, x), pad = g->pad[k], n = g->n[k];
    if (c >= pad && c < 2 * pad)
        return 1;
    if (c >= n - 2 * pad && c < n - pad)
        return -1;
    return 0;
}

int periodic_build(periodic_state *ps, fields_registry *r, cells_grid *g, int f_pos, int f_id)
{
    const int dim = g->dim;
    const size_t n0 = r->n;
    ps->nimg = 0;
    ps->base = 0;
    ps->n_local = n0;
    if (!reserve(ps, n0))
        return 0;
    for (size_t i = 0; i < n0; i++)
        ps->root[i] = -1;
    for (int k = 0; k < dim; k++) {
        if (!ps->local[k])
            continue;
        const size_t m = r->n;
        size_t add = 0;
        const double *x = fields_data(r, f_pos);
        for (size_t i = 0; i < m; i++)
            add += image_side(g, k, x[i * (size_t)dim + k]) != 0;
        if (add == 0)
            continue;
        if (!fields_resize(r, m + add) || !reserve(ps, m + add))
            return 0;
        double *xw = fields_data(r, f_pos);
        size_t at = m;
        for (size_t i = 0; i < m; i++) {
            int side = image_side(g, k, xw[i * (size_t)dim + k]);
            if (!side)
                continue;
            copy_particle(r, i, at);
            xw[at * (size_t)dim + k] = periodic_image(g, k, xw[i * (size_t)dim + k], side);
            ps->root[at] = ps->root[i] >= 0 ? ps->root[i] : (int64_t)i;
            at++;
        }
    }
    ps->nimg = r->n - n0;
    ps->n_local = r->n;
    if (ps->nimg == 0)
        return 1;
    if (!cells_sort(g, fields_data(r, f_pos), fields_data(r, f_id), r->n))
        return 0;
    fields_permute(r, g->perm, FIELD_SORT);
    return periodic_permuted(ps, g->perm, r->n);
}

int periodic_permuted(periodic_state *ps, const uint32_t *perm, size_t n)
{
    if (ps->nimg == 0)
        return 1;
    const size_t b = ps->base, m = ps->n_local;
    int64_t *old = malloc(sizeof *old * (m ? m : 1));
    size_t *inv = malloc(sizeof *inv * (n ? n : 1));
    if (!old || !inv) {
        free(old), free(inv);
        return 0;
    }
    memcpy(old, ps->root, sizeof *old * m);
    for (size_t i = 0; i < n; i++)
        inv[perm[i]] = i;
    /* The block [b, b + m) maps onto itself: the halo lies in other slab layers. */
    for (size_t i = b; i < b + m; i++) {
        int64_t o = old[perm[i] - b];
        ps->root[i - b] = o >= 0 ? (int64_t)inv[o] : -1;
    }
    free(old), free(inv);
    return 1;
}

void periodic_shifted(periodic_state *ps, size_t nlo)
{
    ps->base += nlo;
    for (size_t i = 0; i < ps->n_local && ps->nimg; i++)
        if (ps->root[i] >= 0)
            ps->root[i] += (int64_t)nlo;
}

void periodic_refresh(const periodic_state *ps, fields_registry *r, const int *fields,
                      int nfields)
{
    if (ps->nimg == 0)
        return;
    for (int q = 0; q < nfields; q++) {
        const fields_desc *d = &r->f[fields[q]];
        const size_t eb = fields_elem_bytes(d);
        char *a = d->data;
        for (size_t i = 0; i < ps->n_local; i++)
            if (ps->root[i] >= 0)
                memcpy(a + (ps->base + i) * eb, a + (size_t)ps->root[i] * eb, eb);
    }
}

void periodic_strip(periodic_state *ps, fields_registry *r)
{
    if (ps->nimg == 0)
        return;
    unsigned char *keep = malloc(r->n ? r->n : 1);
    if (keep) {
        for (size_t i = 0; i < r->n; i++)
            keep[i] = ps->root[i] < 0;
        fields_compact(r, keep);
        free(keep);
    } else { /* no memory for the mask: the images are the ones with a root, kept in order */
        size_t w = 0;
        for (size_t i = 0; i < r->n; i++)
            if (ps->root[i] < 0) {
                if (w != i)
                    fields_move_range(r, i, w, 1);
                w++;
            }
        r->n = w;
    }
    ps->nimg = 0;
    ps->base = 0;
    ps->n_local = r->n;
}

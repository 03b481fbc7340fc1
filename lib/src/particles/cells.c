/* cells: see cells.h. */
#include "particles/cells.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "base/common.h"

int cells_setup(cells_grid *g, int dim, const double *lo, const double *hi, double support)
{
    return cells_setup_axis(g, dim, lo, hi, support, dim - 1);
}

int cells_setup_axis(cells_grid *g, int dim, const double *lo, const double *hi, double support,
                     int slab_axis)
{
    return cells_setup_periodic(g, dim, lo, hi, support, slab_axis, NULL);
}

int cells_setup_periodic(cells_grid *g, int dim, const double *lo, const double *hi,
                         double support, int slab_axis, const int *periodic)
{
    memset(g, 0, sizeof *g);
    if ((dim != 2 && dim != 3) || !(support > 0) || slab_axis < 0 || slab_axis >= dim)
        return 0;
    g->dim = dim;
    size_t total = 1;
    for (int k = 0; k < 3; k++) {
        if (k < dim) {
            double len = hi[k] - lo[k];
            if (!(len > 0))
                return 0;
            double nc = floor(len * CELLS_REACH / support);
            if (nc < 1)
                nc = 1;
            if (nc > 1 << 20)
                return 0;
            g->n[k] = (int)nc;
            g->lo[k] = lo[k];
            g->size[k] = len / nc;
            g->inv_size[k] = nc / len;
            if (periodic && periodic[k]) {
                /* the images' layers beyond both faces, on the same cell edges */
                if (nc < 2 * CELLS_REACH)
                    return 0;
                g->pad[k] = CELLS_REACH;
                g->period[k] = len;
                g->plo[k] = lo[k];
                g->n[k] += 2 * CELLS_REACH;
                g->lo[k] = lo[k] - CELLS_REACH * g->size[k];
            }
        } else {
            g->n[k] = 1;
            g->size[k] = 1;
        }
        if (!size_mul(total, (size_t)g->n[k], &total))
            return 0;
    }
    if (total >= UINT32_MAX)
        return 0;
    /* Numbering order: the other axes in their natural order, the slab axis last. */
    int q = 0;
    for (int k = 0; k < dim; k++)
        if (k != slab_axis)
            g->axis[q++] = k;
    g->axis[q++] = slab_axis;
    if (dim == 2)
        g->axis[2] = 2;
    size_t st = 1;
    for (int k = 0; k < 3; k++) {
        g->stride[g->axis[k]] = st;
        st *= (size_t)g->n[g->axis[k]];
    }
    g->nlayers = g->n[slab_axis];
    g->layer_cells = total / (size_t)g->nlayers;
    g->ncells = total;
    g->start = calloc(total + 1, sizeof *g->start);
    return g->start != NULL;
}

void cells_free(cells_grid *g)
{
    free(g->start);
    free(g->cell);
    free(g->perm);
    free(g->tmp);
    memset(g, 0, sizeof *g);
}

static int cells_reserve(cells_grid *g, size_t n)
{
    if (n <= g->cap)
        return 1;
    size_t cap = n + n / 2 + 64;
    uint32_t *a = realloc(g->cell, cap * sizeof *a);
    if (!a)
        return 0;
    g->cell = a;
    a = realloc(g->perm, cap * sizeof *a);
    if (!a)
        return 0;
    g->perm = a;
    a = realloc(g->tmp, cap * sizeof *a);
    if (!a)
        return 0;
    g->tmp = a;
    g->cap = cap;
    return 1;
}

int cells_sort(cells_grid *g, const double *pos, const int64_t *id, size_t n)
{
    if (!cells_reserve(g, n))
        return 0;
    const int dim = g->dim;
    uint32_t *key = g->tmp;
#pragma omp parallel for schedule(static) if(n >= SPH_PAR_MIN)
    for (size_t i = 0; i < n; i++)
        key[i] = cells_index_of(g, pos + i * (size_t)dim);

    /* Counting sort by cell: serial count and scatter keep it stable and simple; it is a
     * small share of a step next to the pair loops. */
    uint32_t *start = g->start;
    memset(start, 0, (g->ncells + 1) * sizeof *start);
    for (size_t i = 0; i < n; i++)
        start[key[i] + 1]++;
    for (size_t c = 0; c < g->ncells; c++)
        start[c + 1] += start[c];
    uint32_t *cursor = malloc(g->ncells * sizeof *cursor);
    if (!cursor)
        return 0;
    memcpy(cursor, start, g->ncells * sizeof *cursor);
    for (size_t i = 0; i < n; i++)
        g->perm[cursor[key[i]]++] = (uint32_t)i;
    free(cursor);

    /* Inside each cell, ids ascending. Insertion sort: cells hold tens of particles and
     * are almost always already in order from the previous step. */
#pragma omp parallel for schedule(dynamic, 256) if(n >= SPH_PAR_MIN)
    for (size_t c = 0; c < g->ncells; c++) {
        uint32_t b = start[c], e = start[c + 1];
        for (uint32_t i = b + 1; i < e; i++) {
            uint32_t p = g->perm[i];
            int64_t pid = id[p];
            uint32_t j = i;
            while (j > b && id[g->perm[j - 1]] > pid) {
                g->perm[j] = g->perm[j - 1];
                j--;
            }
            g->perm[j] = p;
        }
        for (uint32_t i = b; i < e; i++)
            g->cell[i] = (uint32_t)c;
    }
    return 1;
}

int cells_neighbour_ranges(const cells_grid *g, size_t c, uint32_t *begin, uint32_t *end)
{
    /* a: the fastest axis (contiguous rows), b and s: the others, in numbering order. */
    const int a = g->axis[0], b = g->axis[1], s = g->axis[2];
    const int na = g->n[a], nb = g->n[b], ns = g->n[s];
    /* 32-bit divisions (cell indices fit: cells_setup checks) are several times faster
     * than 64-bit ones, and this runs for every occupied cell of every pass. */
    const uint32_t c32 = (uint32_t)c, rowc = c32 / (uint32_t)na;
    int ca = (int)(c32 - rowc * (uint32_t)na);
    int cs = (int)(rowc / (uint32_t)nb);
    int cb = (int)(rowc - (uint32_t)cs * (uint32_t)nb);
    const int R = CELLS_REACH;
    int a0 = ca > R ? ca - R : 0, a1 = ca < na - 1 - R ? ca + R : na - 1;
    int b0 = cb > R ? cb - R : 0, b1 = cb < nb - 1 - R ? cb + R : nb - 1;
    int s0 = cs > R ? cs - R : 0, s1 = cs < ns - 1 - R ? cs + R : ns - 1;
    int count = 0;
    for (int z = s0; z <= s1; z++)
        for (int y = b0; y <= b1; y++) {
            size_t row = ((size_t)z * (size_t)nb + (size_t)y) * (size_t)na;
            uint32_t bb = g->start[row + (size_t)a0], e = g->start[row + (size_t)a1 + 1];
            if (bb < e) {
                begin[count] = bb;
                end[count] = e;
                count++;
            }
        }
    return count;
}

/* decomp: see decomp.h. */
#include "decomp.h"

#include <stdlib.h>
#include <string.h>

#include "base/comm.h"

/* ---------------------------------------------------------------- records of particles */

/* Bytes of one particle's record: the fields carrying all flags of `mask`. */
static size_t record_bytes(const fields_registry *r, unsigned mask)
{
    size_t b = 0;
    for (int k = 0; k < r->count; k++)
        if ((r->f[k].flags & mask) == mask)
            b += fields_type_size(r->f[k].type) * (size_t)r->f[k].ncomp;
    return b;
}

/* Packs particles idx[0..n) into buf (n * record_bytes). */
static void pack(const fields_registry *r, unsigned mask, const size_t *idx, size_t n, char *buf)
{
    const size_t rb = record_bytes(r, mask);
    size_t off = 0;
    for (int k = 0; k < r->count; k++) {
        const fields_desc *d = &r->f[k];
        if ((d->flags & mask) != mask)
            continue;
        const size_t eb = fields_type_size(d->type) * (size_t)d->ncomp;
        for (size_t q = 0; q < n; q++)
            memcpy(buf + q * rb + off, (const char *)d->data + idx[q] * eb, eb);
        off += eb;
    }
}

/* Unpacks n records into particles [at, at + n) (already allocated). */
static void unpack(fields_registry *r, unsigned mask, const char *buf, size_t n, size_t at)
{
    const size_t rb = record_bytes(r, mask);
    size_t off = 0;
    for (int k = 0; k < r->count; k++) {
        fields_desc *d = &r->f[k];
        if ((d->flags & mask) != mask)
            continue;
        const size_t eb = fields_type_size(d->type) * (size_t)d->ncomp;
        for (size_t q = 0; q < n; q++)
            memcpy((char *)d->data + (at + q) * eb, buf + q * rb + off, eb);
        off += eb;
    }
}

/* Moves particles [from, from + n) to [to, to + n) in every field (ranges may overlap). */
static void move_range(fields_registry *r, size_t from, size_t to, size_t n)
{
    if (from == to || n == 0)
        return;
    for (int k = 0; k < r->count; k++) {
        const size_t eb = fields_type_size(r->f[k].type) * (size_t)r->f[k].ncomp;
        char *d = r->f[k].data;
        memmove(d + to * eb, d + from * eb, n * eb);
    }
}

/* Keeps particles with keep[i] != 0, in order. */
static void compact(fields_registry *r, const unsigned char *keep)
{
    size_t w = 0;
    for (size_t i = 0; i < r->n; i++)
        if (keep[i]) {
            if (w != i)
                for (int k = 0; k < r->count; k++) {
                    const size_t eb = fields_type_size(r->f[k].type) * (size_t)r->f[k].ncomp;
                    char *d = r->f[k].data;
                    memcpy(d + w * eb, d + i * eb, eb);
                }
            w++;
        }
    r->n = w;
}

/* ---------------------------------------------------------------- ownership */

static int owner_of_layer(const sph_sim *sim, int layer)
{
    int lo = 0, hi = sim->nranks - 1;
    while (lo < hi) { /* the last rank whose first layer is <= layer */
        int mid = (lo + hi + 1) / 2;
        if (sim->bounds[mid] <= layer)
            lo = mid;
        else
            hi = mid - 1;
    }
    return lo;
}

static int layer_of_particle(const sph_sim *sim, size_t i)
{
    const double *x = fields_data(&sim->reg, sim->f_pos);
    return cells_layer_of(&sim->grid, x + i * (size_t)sim->sc.dim);
}

int decomp_owns(const sph_sim *sim, const double *x)
{
    if (sim->nranks <= 1)
        return 1;
    int l = cells_layer_of(&sim->grid, x);
    return l >= sim->layer_lo && l < sim->layer_hi;
}

int decomp_split(const int64_t *hist, int nlayers, int P, int min_layers, int *bounds)
{
    if (nlayers < P * min_layers)
        return 0;
    int64_t total = 0;
    for (int l = 0; l < nlayers; l++)
        total += hist[l];
    bounds[0] = 0;
    int64_t cum = 0;
    int l = 0;
    for (int r = 1; r < P; r++) {
        /* Rank r-1 takes layers until the cumulative count reaches r/P of the total, within
         * the room the other ranks need; of the two cut points around the target, the one
         * nearer it. */
        int first = bounds[r - 1] + min_layers;
        int last = nlayers - (P - r) * min_layers;
        while (l < bounds[r - 1])
            cum += hist[l++];
        int64_t target = total * r / P;
        int cut = first;
        int64_t c = cum;
        for (int q = bounds[r - 1]; q < first; q++)
            c += hist[q];
        while (cut < last && c + hist[cut] <= target) {
            c += hist[cut];
            cut++;
        }
        if (cut < last && (target - c) > (c + hist[cut] - target))
            cut++;
        bounds[r] = cut;
    }
    bounds[P] = nlayers;
    return 1;
}

static sph_status set_bounds_from(sph_sim *sim, int64_t *hist)
{
    const int P = sim->nranks, L = sim->grid.nlayers;
    /* One rank needs no halo, so any grid will do. */
    if (!decomp_split(hist, L, P, P > 1 ? CELLS_REACH : 1, sim->bounds))
        return err_set(&sim->err, SPH_ERR_INPUT,
                       "%s: %d ranks need at least %d cell layers along the slab axis, the grid has "
                       "%d (cells of %g m); use fewer ranks or a larger domain",
                       sim->sc.file, P, P * CELLS_REACH, L, sim->grid.size[sim->slab_axis]);
    sim->layer_lo = sim->bounds[sim->rank];
    sim->layer_hi = sim->bounds[sim->rank + 1];
    sim->cell_lo = (size_t)sim->layer_lo * sim->grid.layer_cells;
    sim->cell_hi = (size_t)sim->layer_hi * sim->grid.layer_cells;
    /* max / mean of the per-rank counts the bounds give */
    int64_t total = 0, worst = 0;
    for (int r = 0; r < P; r++) {
        int64_t c = 0;
        for (int l = sim->bounds[r]; l < sim->bounds[r + 1]; l++)
            c += hist[l];
        total += c;
        if (c > worst)
            worst = c;
    }
    sim->imbalance = total > 0 ? (double)worst * P / (double)total : 1.0;
    return SPH_OK;
}

static void local_histogram(const sph_sim *sim, int64_t *hist)
{
    memset(hist, 0, sizeof *hist * (size_t)sim->grid.nlayers);
    for (size_t i = 0; i < sim->reg.n; i++)
        hist[layer_of_particle(sim, i)]++;
}

void decomp_keep_own(sph_sim *sim)
{
    if (sim->nranks <= 1)
        return;
    unsigned char *keep = malloc(sim->reg.n ? sim->reg.n : 1);
    if (!keep)
        return;
    for (size_t i = 0; i < sim->reg.n; i++) {
        int l = layer_of_particle(sim, i);
        keep[i] = l >= sim->layer_lo && l < sim->layer_hi;
    }
    compact(&sim->reg, keep);
    free(keep);
}

sph_status decomp_init(sph_sim *sim)
{
    sim->nranks = comm_size();
    sim->rank = comm_rank();
    free(sim->bounds);
    sim->bounds = calloc((size_t)sim->nranks + 1, sizeof *sim->bounds);
    int64_t *hist = calloc((size_t)sim->grid.nlayers, sizeof *hist);
    if (!sim->bounds || !hist) {
        free(hist);
        return err_set(&sim->err, SPH_ERR_RUNTIME, "out of memory (decomposition)");
    }
    /* Every rank holds every particle here: its own histogram is the global one. */
    local_histogram(sim, hist);
    sph_status st = set_bounds_from(sim, hist);
    free(hist);
    if (st == SPH_OK)
        decomp_keep_own(sim);
    return st;
}

sph_status decomp_balance(sph_sim *sim)
{
    if (sim->nranks <= 1)
        return SPH_OK;
    int64_t *hist = calloc((size_t)sim->grid.nlayers, sizeof *hist);
    if (!hist)
        return err_set(&sim->err, SPH_ERR_RUNTIME, "out of memory (load balance)");
    local_histogram(sim, hist);
    comm_sum_l_array(hist, sim->grid.nlayers);
    sph_status st = set_bounds_from(sim, hist);
    free(hist);
    return st;
}

sph_status decomp_migrate(sph_sim *sim)
{
    if (sim->nranks <= 1)
        return SPH_OK;
    fields_registry *r = &sim->reg;
    const int P = sim->nranks;
    const size_t n = r->n, rb = record_bytes(r, FIELD_SORT);
    size_t *counts = calloc((size_t)P * 2, sizeof *counts);
    int *dest = malloc(sizeof *dest * (n ? n : 1));
    unsigned char *keep = malloc(n ? n : 1);
    size_t *idx = malloc(sizeof *idx * (n ? n : 1));
    size_t leaving = 0;
    if (!counts || !dest || !keep || !idx) {
        free(counts), free(dest), free(keep), free(idx);
        return err_set(&sim->err, SPH_ERR_RUNTIME, "out of memory (migration)");
    }
    for (size_t i = 0; i < n; i++) {
        int l = layer_of_particle(sim, i);
        dest[i] = (l >= sim->layer_lo && l < sim->layer_hi) ? sim->rank : owner_of_layer(sim, l);
        keep[i] = dest[i] == sim->rank;
        if (!keep[i]) {
            counts[dest[i]] += rb;
            leaving++;
        }
    }
    /* Records grouped by destination rank, in particle order within each. */
    size_t *offset = counts + P, pos = 0;
    for (int q = 0; q < P; q++) {
        offset[q] = pos;
        pos += counts[q] / (rb ? rb : 1);
    }
    for (size_t i = 0; i < n; i++)
        if (!keep[i])
            idx[offset[dest[i]]++] = i;
    char *sendbuf = malloc(leaving * rb + 1);
    sph_status st = SPH_OK;
    if (!sendbuf)
        st = err_set(&sim->err, SPH_ERR_RUNTIME, "out of memory (migration)");
    else
        pack(r, FIELD_SORT, idx, leaving, sendbuf);
    st = comm_agree(st, &sim->err);
    void *recv = NULL;
    size_t recv_bytes = 0;
    if (st == SPH_OK) {
        if (!comm_alltoallv_bytes(sendbuf, counts, &recv, &recv_bytes, NULL))
            st = err_set(&sim->err, SPH_ERR_RUNTIME, "out of memory (migration)");
        st = comm_agree(st, &sim->err);
    }
    if (st == SPH_OK) {
        compact(r, keep);
        size_t arrived = rb ? recv_bytes / rb : 0, at = r->n;
        if (!fields_resize(r, at + arrived))
            st = err_set(&sim->err, SPH_ERR_RUNTIME, "out of memory (migration)");
        else
            unpack(r, FIELD_SORT, recv, arrived, at);
        sim->migrated = (int64_t)arrived;
    }
    free(recv), free(sendbuf), free(counts), free(dest), free(keep), free(idx);
    return comm_agree(st, &sim->err);
}

/* The owned particles in layers [l0, l1): a contiguous range of the sorted owned array. */
static void layer_range(const sph_sim *sim, int l0, int l1, size_t *b, size_t *e)
{
    const cells_grid *g = &sim->grid;
    *b = g->start[(size_t)l0 * g->layer_cells];
    *e = g->start[(size_t)l1 * g->layer_cells];
}

/* Sends `mask` records of owned particles in the boundary layers to both neighbours and
 * returns what arrived from below and from above. */
static sph_status exchange(sph_sim *sim, unsigned mask, const int *fields, int nfields,
                           void **from_lo, size_t *n_lo, void **from_hi, size_t *n_hi)
{
    fields_registry *r = &sim->reg;
    const int below = sim->rank > 0 ? sim->rank - 1 : -1;
    const int above = sim->rank < sim->nranks - 1 ? sim->rank + 1 : -1;
    /* The grid indexes the current local array: owned only in the halo build, the whole
     * [halo | owned | halo] array in a refresh; either way the starts of my boundary layers
     * are the indices of the particles to send. */
    size_t lb, le, hb, he;
    layer_range(sim, sim->layer_lo, sim->layer_lo + CELLS_REACH, &lb, &le);
    layer_range(sim, sim->layer_hi - CELLS_REACH, sim->layer_hi, &hb, &he);
    size_t rb = 0;
    if (mask)
        rb = record_bytes(r, mask);
    else
        for (int k = 0; k < nfields; k++)
            rb += fields_type_size(r->f[fields[k]].type) * (size_t)r->f[fields[k]].ncomp;
    size_t nl = le - lb, nh = he - hb;
    char *bl = malloc(nl * rb + 1), *bh = malloc(nh * rb + 1);
    sph_status st = SPH_OK;
    if (!bl || !bh)
        st = err_set(&sim->err, SPH_ERR_RUNTIME, "out of memory (halo)");
    else if (mask) {
        size_t *idx = malloc(sizeof *idx * (nl + nh + 1));
        if (!idx)
            st = err_set(&sim->err, SPH_ERR_RUNTIME, "out of memory (halo)");
        else {
            for (size_t q = 0; q < nl; q++)
                idx[q] = lb + q;
            pack(r, mask, idx, nl, bl);
            for (size_t q = 0; q < nh; q++)
                idx[q] = hb + q;
            pack(r, mask, idx, nh, bh);
            free(idx);
        }
    } else {
        size_t off = 0;
        for (int k = 0; k < nfields; k++) {
            const fields_desc *d = &r->f[fields[k]];
            const size_t eb = fields_type_size(d->type) * (size_t)d->ncomp;
            for (size_t q = 0; q < nl; q++)
                memcpy(bl + q * rb + off, (const char *)d->data + (lb + q) * eb, eb);
            for (size_t q = 0; q < nh; q++)
                memcpy(bh + q * rb + off, (const char *)d->data + (hb + q) * eb, eb);
            off += eb;
        }
    }
    st = comm_agree(st, &sim->err);
    size_t got_lo = 0, got_hi = 0;
    *from_lo = *from_hi = NULL;
    if (st == SPH_OK) {
        /* Upward: my top layers go to the rank above, the rank below's top layers arrive. */
        int ok = comm_sendrecv_bytes(bh, nh * rb, above, from_lo, &got_lo, below);
        ok &= comm_sendrecv_bytes(bl, nl * rb, below, from_hi, &got_hi, above);
        if (!ok)
            st = err_set(&sim->err, SPH_ERR_RUNTIME, "out of memory (halo)");
    }
    free(bl);
    free(bh);
    *n_lo = rb ? got_lo / rb : 0;
    *n_hi = rb ? got_hi / rb : 0;
    return comm_agree(st, &sim->err);
}

sph_status decomp_halo_build(sph_sim *sim)
{
    sim->halo_lo = sim->halo_hi = 0;
    sim->n_owned = sim->reg.n;
    if (sim->nranks <= 1)
        return SPH_OK;
    void *lo, *hi;
    size_t nlo, nhi;
    sph_status st = exchange(sim, FIELD_HALO, NULL, 0, &lo, &nlo, &hi, &nhi);
    if (st == SPH_OK) {
        fields_registry *r = &sim->reg;
        size_t own = r->n;
        if (!fields_resize(r, own + nlo + nhi))
            st = err_set(&sim->err, SPH_ERR_RUNTIME, "out of memory (halo)");
        else {
            move_range(r, 0, nlo, own);
            unpack(r, FIELD_HALO, lo, nlo, 0);
            unpack(r, FIELD_HALO, hi, nhi, nlo + own);
            sim->halo_lo = nlo;
            sim->halo_hi = nhi;
        }
    }
    free(lo);
    free(hi);
    return comm_agree(st, &sim->err);
}

sph_status decomp_halo_refresh(sph_sim *sim, const int *fields, int nfields)
{
    if (sim->nranks <= 1)
        return SPH_OK;
    void *lo, *hi;
    size_t nlo, nhi;
    sph_status st = exchange(sim, 0, fields, nfields, &lo, &nlo, &hi, &nhi);
    if (st == SPH_OK && (nlo != sim->halo_lo || nhi != sim->halo_hi))
        st = err_set(&sim->err, SPH_ERR_RUNTIME, "halo refresh: %zu/%zu particles arrived, "
                     "%zu/%zu expected", nlo, nhi, sim->halo_lo, sim->halo_hi);
    if (st == SPH_OK) {
        fields_registry *r = &sim->reg;
        size_t rb = 0, off = 0;
        for (int k = 0; k < nfields; k++)
            rb += fields_type_size(r->f[fields[k]].type) * (size_t)r->f[fields[k]].ncomp;
        for (int k = 0; k < nfields; k++) {
            fields_desc *d = &r->f[fields[k]];
            const size_t eb = fields_type_size(d->type) * (size_t)d->ncomp;
            for (size_t q = 0; q < nlo; q++)
                memcpy((char *)d->data + q * eb, (const char *)lo + q * rb + off, eb);
            size_t at = r->n - nhi;
            for (size_t q = 0; q < nhi; q++)
                memcpy((char *)d->data + (at + q) * eb, (const char *)hi + q * rb + off, eb);
            off += eb;
        }
    }
    free(lo);
    free(hi);
    return comm_agree(st, &sim->err);
}

void decomp_halo_strip(sph_sim *sim)
{
    if (sim->nranks <= 1 || (sim->halo_lo == 0 && sim->halo_hi == 0))
        return;
    move_range(&sim->reg, sim->halo_lo, 0, sim->n_owned);
    sim->reg.n = sim->n_owned;
    sim->halo_lo = sim->halo_hi = 0;
}

sph_status decomp_gather(sph_sim *sim, unsigned mask, fields_registry *out)
{
    fields_registry *r = &sim->reg;
    fields_init(out);
    for (int k = 0; k < r->count; k++)
        if (r->f[k].flags & mask)
            if (fields_add(out, r->f[k].name, r->f[k].unit, r->f[k].type, r->f[k].ncomp,
                           r->f[k].flags) < 0)
                return err_set(&sim->err, SPH_ERR_RUNTIME, "out of memory (gather)");
    /* Records of every field in `out`, in out's order. */
    size_t rb = 0;
    for (int k = 0; k < out->count; k++)
        rb += fields_type_size(out->f[k].type) * (size_t)out->f[k].ncomp;
    char *buf = malloc(r->n * rb + 1);
    if (!buf)
        return err_set(&sim->err, SPH_ERR_RUNTIME, "out of memory (gather)");
    size_t off = 0;
    for (int k = 0; k < out->count; k++) {
        const fields_desc *d = &r->f[fields_find(r, out->f[k].name)];
        const size_t eb = fields_type_size(d->type) * (size_t)d->ncomp;
        for (size_t i = 0; i < r->n; i++)
            memcpy(buf + i * rb + off, (const char *)d->data + i * eb, eb);
        off += eb;
    }
    void *all = NULL;
    size_t bytes = 0;
    sph_status st = SPH_OK;
    if (!comm_gatherv_bytes(buf, r->n * rb, &all, &bytes, 0))
        st = err_set(&sim->err, SPH_ERR_RUNTIME, "out of memory (gather)");
    free(buf);
    if (st == SPH_OK && sim->rank == 0) {
        size_t n = rb ? bytes / rb : 0;
        if (!fields_resize(out, n))
            st = err_set(&sim->err, SPH_ERR_RUNTIME, "out of memory (gather)");
        else {
            off = 0;
            for (int k = 0; k < out->count; k++) {
                fields_desc *d = &out->f[k];
                const size_t eb = fields_type_size(d->type) * (size_t)d->ncomp;
                for (size_t i = 0; i < n; i++)
                    memcpy((char *)d->data + i * eb, (char *)all + i * rb + off, eb);
                off += eb;
            }
        }
    }
    free(all);
    return st;
}

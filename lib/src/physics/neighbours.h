/* neighbours: what every neighbour pass shares: the per-thread neighbour buffer, one cell's
 * candidate ranges, and the density pass's neighbour mask.
 *
 * A pass gathers a particle's neighbours from the candidate ranges of its cell into the
 * buffer (physics/gather.inc, per dimension), then runs its pair physics over that short
 * list in cell order. The buffer lives only while one particle is processed.
 *
 * Invariants:
 * - Neighbours are listed in candidate order, which is (cell, id) order: every sum over
 *   them is bit-identical for any thread count.
 * - The mask holds NBR_MASK_WORDS 64-bit words per particle: bit q is set when candidate q
 *   passed the density pass's distance test. A later pass at the same positions and with
 *   the same support reads its neighbours from it and selects exactly the same list. */
#ifndef SPH_NEIGHBOURS_H
#define SPH_NEIGHBOURS_H

#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>

#include "particles/cells.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Candidates a particle's neighbour mask can hold: 5^3 half-support cells of about one
 * particle each give about 125; denser cells fall back to the full test. */
#define NBR_MASK_WORDS 3
#define NBR_MASK_BITS (64 * NBR_MASK_WORDS)

typedef struct nbr_buf {
    size_t cap;
    uint32_t *idx;
    uint32_t *pos; /* candidate position of each neighbour (density pass) */
    double *r2;
    double *dx; /* up to 3 per neighbour, the pass's dimension apart */
} nbr_buf;

#define NBR_BUF_INIT {0, NULL, NULL, NULL, NULL}

/* The particles of one cell, [first, end), and the candidate ranges around it. */
typedef struct nbr_cell {
    uint32_t first, end;
    int nr;
    uint32_t rb[CELLS_MAX_RANGES], re[CELLS_MAX_RANGES];
    size_t ncand;
} nbr_cell;

/* Room for `need` neighbours; 0 when memory ran out (the buffer keeps what it had). */
static inline int nbr_buf_fit(nbr_buf *b, size_t need)
{
    if (need <= b->cap)
        return 1;
    size_t cap = need + need / 2 + 64;
    uint32_t *idx = realloc(b->idx, cap * sizeof *idx);
    if (idx)
        b->idx = idx;
    uint32_t *pos = realloc(b->pos, cap * sizeof *pos);
    if (pos)
        b->pos = pos;
    double *r2 = realloc(b->r2, cap * sizeof *r2);
    if (r2)
        b->r2 = r2;
    double *dx = realloc(b->dx, cap * 3 * sizeof *dx);
    if (dx)
        b->dx = dx;
    if (!idx || !pos || !r2 || !dx)
        return 0;
    b->cap = cap;
    return 1;
}

static inline void nbr_buf_free(nbr_buf *b)
{
    free(b->idx);
    free(b->pos);
    free(b->r2);
    free(b->dx);
}

static inline size_t nbr_candidates(const uint32_t *rb, const uint32_t *re, int nr)
{
    size_t c = 0;
    for (int r = 0; r < nr; r++)
        c += re[r] - rb[r];
    return c;
}

#ifdef __cplusplus
}
#endif
#endif

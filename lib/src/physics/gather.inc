/* gather.inc: a particle's neighbours into the neighbour buffer (physics/neighbours.h),
 * specialised per dimension: included once per dimension with DIM (2 or 3) and NB(name)
 * naming the specialisation, by every file that defines a neighbour pass.
 *
 * The candidate test is taken for about one candidate in six, so a branch there would
 * mispredict often: the gathers compact branch-free (every candidate is written, the count
 * advances only when it passes). */

/* Neighbours j != i of particle i with r^2 < s2, in range order, with their separation
 * vectors x_i - x_j. Returns the count. */
static inline size_t NB(gather)(const double *SPH_RESTRICT x, uint32_t i, const nbr_cell *cell,
                                double s2, nbr_buf *b)
{
    const double *xi = x + (size_t)i * DIM;
    const double x0 = xi[0], x1 = xi[1], x2 = DIM == 3 ? xi[DIM - 1] : 0.0;
    uint32_t *SPH_RESTRICT idx = b->idx;
    double *SPH_RESTRICT r2o = b->r2, *SPH_RESTRICT dxo = b->dx;
    size_t n = 0;
    for (int r = 0; r < cell->nr; r++)
        for (uint32_t j = cell->rb[r]; j < cell->re[r]; j++) {
            const double *xj = x + (size_t)j * DIM;
            double d0 = x0 - xj[0], d1 = x1 - xj[1], d2 = DIM == 3 ? x2 - xj[DIM - 1] : 0.0;
            double r2 = d0 * d0 + d1 * d1;
            if (DIM == 3)
                r2 += d2 * d2;
            idx[n] = j;
            r2o[n] = r2;
            dxo[n * DIM] = d0;
            dxo[n * DIM + 1] = d1;
            if (DIM == 3)
                dxo[n * DIM + DIM - 1] = d2;
            n += (size_t)((r2 < s2) & (j != i));
        }
    return n;
}

/* The density pass's neighbours of i with r^2 < s2, self included, and, when mk is not NULL,
 * the bit mask of the candidates that passed, in candidate order (the caller checks that the
 * candidates fit NBR_MASK_BITS). The candidate positions are compacted like the indices, so
 * the mask costs a few operations per neighbour, not per candidate. */
static inline size_t NB(gather_density)(const double *SPH_RESTRICT x, uint32_t i,
                                        const nbr_cell *cell, double s2, nbr_buf *b, uint64_t *mk)
{
    const double *xi = x + (size_t)i * DIM;
    const double x0 = xi[0], x1 = xi[1], x2 = DIM == 3 ? xi[DIM - 1] : 0.0;
    uint32_t *SPH_RESTRICT idx = b->idx, *SPH_RESTRICT pos = b->pos;
    double *SPH_RESTRICT r2o = b->r2;
    size_t n = 0;
    uint32_t q = 0;
    for (int r = 0; r < cell->nr; r++)
        for (uint32_t j = cell->rb[r]; j < cell->re[r]; j++, q++) {
            const double *xj = x + (size_t)j * DIM;
            double d0 = x0 - xj[0], d1 = x1 - xj[1], d2 = DIM == 3 ? x2 - xj[DIM - 1] : 0.0;
            double r2 = d0 * d0 + d1 * d1;
            if (DIM == 3)
                r2 += d2 * d2;
            idx[n] = j;
            pos[n] = q;
            r2o[n] = r2;
            n += (size_t)(r2 < s2);
        }
    if (mk) {
        for (int w = 0; w < NBR_MASK_WORDS; w++)
            mk[w] = 0;
        for (size_t k = 0; k < n; k++)
            mk[pos[k] >> 6] |= (uint64_t)1 << (pos[k] & 63u);
    }
    return n;
}

/* The neighbours j != i of i from the density pass's mask: the list NB(gather) makes,
 * without the distance test of every candidate. */
static inline size_t NB(gather_mask)(const double *SPH_RESTRICT x, uint32_t i,
                                     const nbr_cell *cell, const uint64_t *mask, nbr_buf *b)
{
    const double *xi = x + (size_t)i * DIM;
    const uint32_t *rb = cell->rb, *re = cell->re;
    uint32_t *SPH_RESTRICT idx = b->idx;
    double *SPH_RESTRICT r2o = b->r2, *SPH_RESTRICT dxo = b->dx;
    size_t n = 0;
    int r = 0;
    uint32_t first = 0; /* candidate position of range r's first particle */
    for (int w = 0; w < NBR_MASK_WORDS; w++) {
        uint64_t bits = mask[w];
        while (bits) {
            uint32_t pos = (uint32_t)w * 64u + (uint32_t)__builtin_ctzll(bits);
            bits &= bits - 1;
            while (pos >= first + (re[r] - rb[r])) {
                first += re[r] - rb[r];
                r++;
            }
            uint32_t j = rb[r] + (pos - first);
            if (j == i)
                continue;
            const double *xj = x + (size_t)j * DIM;
            double r2 = 0.0;
            for (int k = 0; k < DIM; k++) {
                double d = xi[k] - xj[k];
                dxo[n * DIM + k] = d;
                r2 += d * d;
            }
            idx[n] = j;
            r2o[n] = r2;
            n++;
        }
    }
    return n;
}

/* The force passes' list: from the mask when it is valid for this cell, else by the test. */
static inline size_t NB(gather_pass)(const double *SPH_RESTRICT x, uint32_t i,
                                     const nbr_cell *cell, double s2, const uint64_t *nmask,
                                     int use_mask, nbr_buf *b)
{
    return use_mask ? NB(gather_mask)(x, i, cell, nmask + (size_t)i * NBR_MASK_WORDS, b)
                    : NB(gather)(x, i, cell, s2, b);
}

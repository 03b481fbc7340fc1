/* neighbour_loop.inc: the one neighbour-loop skeleton, instantiated once per pass and
 * dimension (the way SWIFT's runner_doiact template is). It owns what every pass repeats:
 * the parallel region, the per-thread neighbour buffer, this rank's cells, their candidate
 * ranges and the out-of-memory flag. A pass supplies only its work on one cell.
 *
 * Define before including:
 *   LOOP_NAME  the function to create
 *   LOOP_CTX   the pass's context type (the arrays it reads and writes, its constants)
 *   LOOP_CELL  the pass's work on one cell, a function
 *                void LOOP_CELL(const LOOP_CTX *ctx, const nbr_cell *cell, nbr_buf *b)
 *              over the particles cell->first .. cell->end - 1 (b has room for every
 *              candidate of the cell)
 * Creates:
 *   SIMD_FN static int LOOP_NAME(const cells_grid *g, size_t c_lo, size_t c_hi, size_t n,
 *                        const LOOP_CTX *ctx)
 *   which runs LOOP_CELL over the non-empty cells [c_lo, c_hi) (n: particles in the local
 *   array, which decides whether threads pay off) and returns 1 when a thread's buffer
 *   could not grow (its cells were skipped: the caller reports the pass as failed).
 * Optional:
 *   LOOP_TESTS a member of LOOP_CTX, a uint64_t pointer (or NULL) to which the loop adds the
 *              distance tests its cells counted in b->tests (an integer sum: any order)
 * SIMD_FN (physics/per_dimension.inc, per_dimension_isa.inc) compiles it for the ISA.
 * The three names are undefined at the end, ready for the next instantiation.
 *
 * Gather form: LOOP_CELL writes only the outputs of its own cell's particles, so cells run
 * in any order on any thread without atomics and give the same bits. */

SIMD_FN static int LOOP_NAME(const cells_grid *g, size_t c_lo, size_t c_hi, size_t n, const LOOP_CTX *ctx)
{
    int failed = 0;
    uint64_t tests = 0;
#pragma omp parallel reduction(| : failed) reduction(+ : tests) if(n >= SPH_PAR_MIN_PAIRS)
    {
        nbr_buf b = NBR_BUF_INIT;
#pragma omp for schedule(dynamic, 32)
        for (size_t c = c_lo; c < c_hi; c++) {
            nbr_cell cell;
            cell.first = g->start[c];
            cell.end = g->start[c + 1];
            if (cell.first == cell.end)
                continue;
            cell.nr = cells_neighbour_ranges(g, c, cell.rb, cell.re);
            cell.ncand = nbr_candidates(cell.rb, cell.re, cell.nr);
            if (!nbr_buf_fit(&b, cell.ncand)) {
                failed = 1;
                continue;
            }
            LOOP_CELL(ctx, &cell, &b);
        }
        tests += b.tests;
        nbr_buf_free(&b);
    }
#ifdef LOOP_TESTS
    if (ctx->LOOP_TESTS)
        *ctx->LOOP_TESTS += tests;
#else
    (void)tests;
#endif
    return failed;
}

#undef LOOP_NAME
#undef LOOP_CTX
#undef LOOP_CELL
#undef LOOP_TESTS

/* density: see density.h. */
#include "physics/density.h"

#include <string.h>

#include "physics/neighbours.h"

typedef struct density_ctx {
    const double *x, *m;
    double *rho;
    int64_t *nbr;    /* neighbour counts, when asked for */
    uint64_t *nmask; /* the masks left for the later passes */
    kernel_t kd;
    const cells_grid *g; /* the row clusters' grid */
} density_ctx;

#define PER_DIM_FILE "physics/density_loops.inc"
#include "physics/per_dimension_isa.inc"

void density_summation(sph_sim *sim)
{
    const fields_registry *r = &sim->reg;
    const density_ctx ctx = {fields_data(r, sim->f.pos),  fields_data(r, sim->f.mass),
                             fields_data(r, sim->f.rho),  fields_data(r, sim->f.nbr),
                             sim->density_mask ? fields_data(r, sim->f.nmask) : NULL,
                             sim->model.kd, &sim->grid};
    /* This rank's cells only: halo particles are neighbours, not outputs. */
    const size_t lo = sim->dc.cell_lo, hi = sim->dc.cell_hi;
    const int dim = sim->sc.dim;
    /* the row clusters with the poly6 kernel from AVX2 on; at the baseline's two lanes the
     * cells are faster (docs/RESULTS.md) */
    if (ctx.kd.kind == KERNEL_POLY6 && simd_level() >= SIMD_AVX2 && !sim->clusters_off) {
        if (dim == 2)
            SIMD_PICK(density_rows_loop_2d)(&sim->grid, lo, hi, r->n, &ctx);
        else
            SIMD_PICK(density_rows_loop_3d)(&sim->grid, lo, hi, r->n, &ctx);
    } else {
        sim->pass_failed |= dim == 2 ? SIMD_PICK(density_loop_2d)(&sim->grid, lo, hi, r->n, &ctx)
                                     : SIMD_PICK(density_loop_3d)(&sim->grid, lo, hi, r->n, &ctx);
    }
    sim->mask_valid = sim->density_mask;
}

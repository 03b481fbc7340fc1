/* wcsph_clamp: see wcsph_clamp.h. */
#include "schemes/wcsph_clamp.h"

#include <string.h>

#include "physics/neighbours.h"
#include "schemes/wcsph_pairs.h"
#include "schemes/wcsph_renorm_pairs.h"

typedef struct wcsph_clamp_ctx {
    const double *x, *m;
    const uint8_t *wall;
    uint8_t *surf; /* 1: lambda_min < 0.55 (fluid only) */
    uint8_t *band; /* 1: in the region (surface, or band with a surface fluid neighbour) */
    kernel_t k;
    double s2, wcg, wih, inv_rho0;
    int wend;
} wcsph_clamp_ctx;

#define PER_DIM_FILE "schemes/wcsph_clamp_loops.inc"
#include "physics/per_dimension.inc"

const uint8_t *wcsph_clamp_region(sph_sim *sim)
{
    if (sim->sc.clamp_region == CLAMP_REGION_ALL || sim->f.clamp_surface < 0)
        return NULL;
    const fields_registry *r = &sim->reg;
    const kernel_t k = sim->model.kp;
    wcsph_clamp_ctx c = {fields_data(r, sim->f.pos), fields_data(r, sim->f.mass),
                         sim->f.wall >= 0 ? fields_data(r, sim->f.wall) : NULL,
                         fields_data(r, sim->f.clamp_surface), fields_data(r, sim->f.clamp_band),
                         k, sim->model.support * sim->model.support, k.cg / k.h, 0.5 / k.h,
                         1.0 / sim->sc.rest_density, k.kind == KERNEL_WENDLAND};
    /* the halo copies' flags are read only by the band (after the refresh); the rest of the
     * array is defined all the same */
    memset(c.surf, 0, r->n);
    memset(c.band, 0, r->n);
    const size_t lo = sim->dc.cell_lo, hi = sim->dc.cell_hi;
    sim->pass_failed |= sim->sc.dim == 2 ? wcsph_clamp_surface_loop_2d(&sim->grid, lo, hi, r->n, &c)
                                         : wcsph_clamp_surface_loop_3d(&sim->grid, lo, hi, r->n, &c);
    if (sim->sc.clamp_region == CLAMP_REGION_SURFACE)
        return c.surf;
    const int refresh[1] = {sim->f.clamp_surface};
    if (decomp_halo_refresh(&sim->dc, refresh, 1) != SPH_OK)
        sim->pass_failed = 1;
    sim->pass_failed |= sim->sc.dim == 2 ? wcsph_clamp_band_loop_2d(&sim->grid, lo, hi, r->n, &c)
                                         : wcsph_clamp_band_loop_3d(&sim->grid, lo, hi, r->n, &c);
    return c.band;
}

/* wcsph_clamp_loops.inc: the clamp region's passes, per dimension (wcsph_clamp.c): the free
 * surface from lambda_min of M_i = -sum_j V_j dW/dr / r (x_ij (x) x_ij) with V_j = m_j / rho_0,
 * then the band (a fluid particle with a surface fluid neighbour in its support). */
#include "physics/gather.inc"

static void NB(wcsph_clamp_surface_cell)(const wcsph_clamp_ctx *ctx, const nbr_cell *cell,
                                         nbr_buf *b)
{
    const double *SPH_RESTRICT x = ctx->x, *SPH_RESTRICT m = ctx->m;
    const uint8_t *SPH_RESTRICT wall = ctx->wall;
    const kernel_t k = ctx->k;
    for (uint32_t i = cell->first; i < cell->end; i++) {
        if (wall && wall[i])
            continue; /* never in the region */
        const size_t n = NB(gather)(x, i, cell, ctx->s2, b);
        double mm[DIM * DIM] = {0};
        for (size_t q = 0; q < n; q++) {
            const double r2 = b->r2[q];
            if (r2 == 0.0)
                continue; /* coincident particles: no direction */
            const double rr = sqrt(r2);
            const double dwr = ctx->wend ? phys_wendland_dwdr_r(ctx->wcg, ctx->wih, rr)
                                         : kernel_dwdr(&k, rr) / rr;
            phys_renorm_matrix_add(DIM, mm, m[b->idx[q]] * ctx->inv_rho0, dwr, b->dx + q * DIM);
        }
        const uint8_t on = (uint8_t)phys_clamp_on_surface(phys_renorm_lambda_min(DIM, mm));
        ctx->surf[i] = on;
        ctx->band[i] = on;
    }
}

#define LOOP_NAME NB(wcsph_clamp_surface_loop)
#define LOOP_CTX wcsph_clamp_ctx
#define LOOP_CELL NB(wcsph_clamp_surface_cell)
#include "physics/neighbour_loop.inc"

static void NB(wcsph_clamp_band_cell)(const wcsph_clamp_ctx *ctx, const nbr_cell *cell, nbr_buf *b)
{
    const uint8_t *SPH_RESTRICT wall = ctx->wall, *SPH_RESTRICT surf = ctx->surf;
    for (uint32_t i = cell->first; i < cell->end; i++) {
        if ((wall && wall[i]) || surf[i])
            continue; /* walls stay out; a surface particle is in already */
        const size_t n = NB(gather)(ctx->x, i, cell, ctx->s2, b);
        uint8_t near = 0;
        for (size_t q = 0; q < n && !near; q++)
            near = surf[b->idx[q]]; /* walls' flags are 0 */
        ctx->band[i] = near;
    }
}

#define LOOP_NAME NB(wcsph_clamp_band_loop)
#define LOOP_CTX wcsph_clamp_ctx
#define LOOP_CELL NB(wcsph_clamp_band_cell)
#include "physics/neighbour_loop.inc"

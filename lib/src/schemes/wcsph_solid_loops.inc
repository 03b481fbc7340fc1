/* wcsph_solid_loops.inc: the force of the fluid on each wall particle, per dimension
 * (wcsph_solid.c). */
#include "physics/gather.inc"

/* F_w = -sum_f m_f a_{f<-w} = m_w sum_f -m_f (P_w + P_f + Pi_wf) grad_w W_wf over the fluid
 * neighbours f of wall particle w: the reaction of the pair force the force pass gives the
 * fluid (P = p / rho^2). Fluid particles get zero. */
static void NB(wcsph_solid_cell)(const wcsph_solid_ctx *ctx, const nbr_cell *cell, nbr_buf *b)
{
    const double *x = ctx->x, *v = ctx->v, *m = ctx->m, *rho = ctx->rho, *p = ctx->p;
    const uint8_t *wall = ctx->wall;
    const kernel_t k = ctx->k;
    for (uint32_t i = cell->first; i < cell->end; i++) {
        double *fi = ctx->f + (size_t)i * DIM;
        for (int a = 0; a < DIM; a++)
            fi[a] = 0.0;
        if (!wall[i])
            continue;
        const size_t n = NB(gather)(x, i, cell, ctx->s2, b);
        const double pri = p[i] / (rho[i] * rho[i]);
        const double *vi = v + (size_t)i * DIM;
        double f[DIM] = {0};
        for (size_t q = 0; q < n; q++) {
            const uint32_t j = b->idx[q];
            const double r2 = b->r2[q];
            if (wall[j] || r2 == 0.0)
                continue;
            const double rr = sqrt(r2);
            const double *dx = b->dx + q * DIM, *vj = v + (size_t)j * DIM;
            const double dwr = ctx->wend ? phys_wendland_dwdr_r(ctx->wcg, ctx->wih, rr)
                                         : kernel_dwdr(&k, rr) / rr;
            double vdx = 0.0;
            for (int a = 0; a < DIM; a++)
                vdx += (vi[a] - vj[a]) * dx[a];
            const double pij =
                ctx->use_visc ? phys_monaghan_pi(ctx->ach, ctx->h2, vdx, r2, rho[i], rho[j]) : 0.0;
            const double prj = p[j] / (rho[j] * rho[j]);
            const double fa = phys_wc_accel_factor(m[j], pri, prj, pij, dwr);
            for (int a = 0; a < DIM; a++)
                f[a] += fa * dx[a];
        }
        for (int a = 0; a < DIM; a++)
            fi[a] = m[i] * f[a];
    }
}

#define LOOP_NAME NB(wcsph_solid_loop)
#define LOOP_CTX wcsph_solid_ctx
#define LOOP_CELL NB(wcsph_solid_cell)
#include "physics/neighbour_loop.inc"

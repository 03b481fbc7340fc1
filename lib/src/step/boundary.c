/* boundary: see boundary.h. */
#include "step/boundary.h"

#include "base/exact_sum.h"
#include "step/energy.h"

#include <string.h>

/* All walls on one particle; returns 1 if any wall acted. */
static int boundary_particle(const sph_sim *sim, double *x, double *v, double *vh)
{
    const scene *sc = &sim->sc;
    const int dim = sc->dim;
    int hit = 0;
    if (sc->box_walls) {
        for (int k = 0; k < dim; k++) {
            if (sc->periodic[k]) /* no walls: the rate evaluation wraps */
                continue;
            /* The open face is the one gravity points away from. */
            int open_hi = sc->box_open_top && sim->model.zhat[k] > 0.5;
            int open_lo = sc->box_open_top && sim->model.zhat[k] < -0.5;
            double n[3] = {0, 0, 0};
            if (!open_lo && x[k] < sc->domain.lo[k]) {
                x[k] = sc->domain.lo[k];
                n[k] = 1.0;
            } else if (!open_hi && x[k] > sc->domain.hi[k]) {
                x[k] = sc->domain.hi[k];
                n[k] = -1.0;
            } else
                continue;
            boundary_reflect(dim, v, n, sc->box_restitution);
            if (vh)
                boundary_reflect(dim, vh, n, sc->box_restitution);
            hit = 1;
        }
    }
    for (int w = 0; w < sc->nplanes; w++) {
        const scene_plane *pl = &sc->planes[w];
        double s = 0.0;
        for (int k = 0; k < dim; k++)
            s += (x[k] - pl->point[k]) * pl->normal[k];
        if (s >= 0.0)
            continue;
        for (int k = 0; k < dim; k++)
            x[k] -= s * pl->normal[k];
        boundary_reflect(dim, v, pl->normal, pl->restitution);
        if (vh)
            boundary_reflect(dim, vh, pl->normal, pl->restitution);
        hit = 1;
    }
    return hit;
}

double boundary_apply(sph_sim *sim)
{
    const size_t n = sim->reg.n;
    const int dim = sim->sc.dim;
    double *x = fields_data(&sim->reg, sim->f.pos);
    double *v = fields_data(&sim->reg, sim->f.vel);
    double *vh = sim->f.vel_aux >= 0 ? fields_data(&sim->reg, sim->f.vel_aux) : NULL;
    double *loss = sim->reg.scratch; /* one double per particle fits: scratch >= n * 8 */
    /* Wall particles sit outside the domain on purpose and never move. */
    const uint8_t *wall = sim->f.wall >= 0 ? fields_data(&sim->reg, sim->f.wall) : NULL;
#pragma omp parallel for schedule(static) if(n >= SPH_PAR_MIN)
    for (size_t i = 0; i < n; i++) {
        double *xi = x + i * (size_t)dim, *vi = v + i * (size_t)dim;
        loss[i] = 0.0;
        if (wall && wall[i])
            continue;
        double before = energy_particle(sim, i, vi);
        if (boundary_particle(sim, xi, vi, vh ? vh + i * (size_t)dim : NULL))
            loss[i] = before - energy_particle(sim, i, vi);
    }
    return exact_sum(loss, n);
}

/* initial: see initial.h. */
#include "particles/initial.h"

sph_status initial_apply(sph_sim *sim, build_eos_inverse density_of)
{
    const scene *sc = &sim->sc;
    if (sc->initial_velocity != SCENE_INITIAL_TAYLOR_GREEN)
        return SPH_OK;
    fields_registry *r = &sim->reg;
    const int dim = sc->dim;
    const size_t n = r->n;
    const double *x = fields_data(r, sim->f.pos);
    double *v = fields_data(r, sim->f.vel);
    double *rho = fields_data(r, sim->f.rho);
    const uint8_t *wall = sim->f.wall >= 0 ? fields_data(r, sim->f.wall) : NULL;
    const double L = sc->domain.hi[0] - sc->domain.lo[0];
    const int set_rho = sim->model.continuity && density_of;
    for (size_t i = 0; i < n; i++) {
        if (wall && wall[i])
            continue;
        const double *xi = x + i * (size_t)dim;
        double u, w, p;
        initial_taylor_green(sc->initial_amplitude, L, sc->rest_density, xi[0] - sc->domain.lo[0],
                             xi[1] - sc->domain.lo[1], &u, &w, &p);
        v[i * (size_t)dim] = u;
        v[i * (size_t)dim + 1] = w;
        if (set_rho)
            rho[i] = density_of(sim, p);
    }
    return SPH_OK;
}

/* fromfile: see fromfile.h. */
#include "particles/fromfile.h"

#include <string.h>

#include "io/particle_file.h"

sph_status build_files(sph_sim *sim)
{
    const scene *sc = &sim->sc;
    if (sc->nfiles == 0)
        return SPH_OK;
    if (!sc->file_data)
        return err_set(&sim->err, SPH_ERR_RUNTIME, "%s: fluid.files were not read", sc->file);
    const int dim = sc->dim;
    fields_registry *r = &sim->reg;
    for (int k = 0; k < sc->nfiles; k++) {
        const io_pfile *p = &sc->file_data[k];
        const size_t n0 = r->n;
        if (!fields_resize(r, n0 + p->n))
            return err_set(&sim->err, SPH_ERR_RUNTIME,
                           "out of memory for %zu particles of fluid.files.%d", p->n, k);
        double *x = fields_data(r, sim->f.pos), *v = fields_data(r, sim->f.vel);
        double *m = fields_data(r, sim->f.mass);
        int64_t *id = fields_data(r, sim->f.id);
        memcpy(x + n0 * (size_t)dim, p->x, p->n * (size_t)dim * sizeof *x);
        memcpy(v + n0 * (size_t)dim, p->v, p->n * (size_t)dim * sizeof *v);
        for (size_t i = 0; i < p->n; i++) {
            const size_t j = n0 + i;
            m[j] = p->mass ? p->mass[i] : sim->model.mass0;
            id[j] = sim->build.next_id++;
            if (sim->f.alpha >= 0)
                ((double *)fields_data(r, sim->f.alpha))[j] = 1.0;
            if (sim->model.continuity)
                ((double *)fields_data(r, sim->f.rho))[j] = p->rho ? p->rho[i] : sc->rest_density;
            if (sim->f.e >= 0 && p->u)
                ((double *)fields_data(r, sim->f.e))[j] = p->u[i];
            if (sim->f.wall >= 0)
                ((uint8_t *)fields_data(r, sim->f.wall))[j] = 0;
        }
    }
    return SPH_OK;
}

/* euler: semi-implicit Euler (docs/METHOD.md (4.16, 4.17)): v += dt a, x += dt v_new. */
#include "base/exact_sum.h"
#include "integrators/integrator.h"
#include "integrators/update.h"

static sph_status euler_step(sph_sim *sim, double dt)
{
    const size_t nd = sim->reg.n * (size_t)sim->sc.dim;
    const int dim = sim->sc.dim;
    double *x = fields_data(&sim->reg, sim->f.pos), *v = fields_data(&sim->reg, sim->f.vel);
    const double *a = fields_data(&sim->reg, sim->f.acc);
    const double *fext = sim->model.fext, *fs = sim->model.fsched;
    const double *m = fields_data(&sim->reg, sim->f.mass);
    double *w = update_has_scheduled(sim) ? sim->reg.scratch : NULL;
#pragma omp parallel for schedule(static) if(nd >= SPH_PAR_MIN)
    for (size_t k = 0; k < nd; k++)
        v[k] += dt * (a[k] + fext[k % (size_t)dim]);
    update_xsph(sim, v);
#pragma omp parallel for schedule(static) if(sim->reg.n >= SPH_PAR_MIN)
    for (size_t i = 0; i < sim->reg.n; i++) {
        double s = 0.0;
        for (int k = 0; k < dim; k++) {
            double dx = dt * v[i * (size_t)dim + k];
            x[i * (size_t)dim + k] += dx;
            s += fs[k] * dx;
        }
        if (w)
            w[i] = m[i] * s;
    }
    sim->stats.forced_work = w ? exact_sum(w, sim->reg.n) : 0.0;
    update_internal_energy(sim, dt);
    update_density_kicked(sim, dt, 1.0);
    return SPH_OK;
}

static int euler_register(sph_sim *sim) { return 1; }

const integrator_ops integrator_euler = {
    .name = "euler",
    .id = INTEG_EULER,
    .density_kick = 1,
    .register_fields = euler_register,
    .step = euler_step,
};

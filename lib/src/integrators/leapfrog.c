/* leapfrog: the leap-frog of docs/METHOD.md (4.18-4.20): v^{t+1/2} = v^{t-1/2} + dt a^t,
 * x^{t+1} = x^t + dt v^{t+1/2}, started by a half step of Euler backwards
 * (v^{-1/2} = v^0 - dt/2 a^0). The velocity the rates see at t+1 (viscosity, XSPH) is
 * v^{t+1/2} + dt/2 a^t, since the seed's average (v^{t+1/2} + v^{t+3/2})/2 is known only
 * after the next step.
 *
 * Invariants: v^{t+1/2} is state (f.vel_aux: sorted, haloed, restarted, reflected by the
 * walls with v); whether the half step back was taken is saved as leapfrog_started. */
#include <stdlib.h>

#include "base/exact_sum.h"
#include "integrators/integrator.h"
#include "integrators/update.h"

typedef struct leapfrog_data {
    int started;
} leapfrog_data;

static sph_status leapfrog_step(sph_sim *sim, double dt)
{
    const int dim = sim->sc.dim;
    fields_registry *r = &sim->reg;
    leapfrog_data *lf = sim->integ_data;
    double *x = fields_data(r, sim->f.pos), *v = fields_data(r, sim->f.vel);
    double *vh = fields_data(r, sim->f.vel_aux);
    const double *a = fields_data(r, sim->f.acc);
    const double *fext = sim->model.fext, *fs = sim->model.fsched;
    const size_t n = r->n, nd = n * (size_t)dim;
    if (!lf->started) {
#pragma omp parallel for schedule(static) if(nd >= SPH_PAR_MIN)
        for (size_t k = 0; k < nd; k++)
            vh[k] = v[k] - 0.5 * dt * (a[k] + fext[k % (size_t)dim]);
        lf->started = 1;
    }
    const double *s = sim->model.xsph ? fields_data(r, sim->f.xsph) : NULL;
    const double eps = sim->sc.xsph_eps;
    const double *m = fields_data(r, sim->f.mass);
    double *w = r->scratch;
#pragma omp parallel for schedule(static) if(n >= SPH_PAR_MIN)
    for (size_t i = 0; i < n; i++) {
        double work = 0.0;
        for (int k = 0; k < dim; k++) {
            size_t q = i * (size_t)dim + (size_t)k;
            double ak = a[q] + fext[k];
            vh[q] += dt * ak;
            if (s)
                vh[q] -= eps * s[q];
            x[q] += dt * vh[q];
            v[q] = vh[q] + 0.5 * dt * ak;
            work += fs[k] * dt * vh[q];
        }
        w[i] = m[i] * work;
    }
    sim->stats.forced_work = exact_sum(w, n);
    update_internal_energy(sim, dt);
    update_density_kicked(sim, dt, 0.5);
    return SPH_OK;
}

static int leapfrog_register(sph_sim *sim)
{
    leapfrog_data *lf = calloc(1, sizeof *lf);
    if (!lf)
        return 0;
    sim->integ_data = lf;
    sim->f.vel_aux = fields_add(&sim->reg, "velocity_half", "m/s", FIELD_F64, sim->sc.dim,
                                FIELD_SORT | FIELD_HALO | FIELD_RESTART);
    return sim->f.vel_aux >= 0;
}

static void leapfrog_save(const sph_sim *sim, io_meta *m)
{
    const int64_t l = ((const leapfrog_data *)sim->integ_data)->started;
    io_meta_put_l(m, "leapfrog_started", &l, 1);
}

static sph_status leapfrog_restore(sph_sim *sim, const io_meta *m, const char *path)
{
    const io_attr *a = io_meta_get(m, "leapfrog_started");
    ((leapfrog_data *)sim->integ_data)->started = a ? (int)a->l[0] : 0;
    return SPH_OK;
}

const integrator_ops integrator_leapfrog = {
    .name = "leapfrog",
    .id = INTEG_LEAPFROG,
    .density_kick = 1,
    .register_fields = leapfrog_register,
    .step = leapfrog_step,
    .save = leapfrog_save,
    .restore = leapfrog_restore,
};

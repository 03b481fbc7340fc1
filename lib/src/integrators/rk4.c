/* rk4: classical fourth-order Runge-Kutta on (x, v) (and rho with the continuity density):
 * k1..k4 of dx/dt = v and dv/dt = a(x, v), weights 1, 2, 2, 1. */
#include "integrators/integrator.h"
#include "integrators/update.h"
#include "step/rates.h"

static sph_status rk4_step(sph_sim *sim, double dt)
{
    const int dim = sim->sc.dim;
    fields_registry *r = &sim->reg;
    const stage_fields *sf = stage_of(sim);
    const double *fext = sim->model.fext;
    stage_begin(sim, dt);
    static const double stage_c[3] = {0.5, 0.5, 1.0};
    static const double weight[4] = {1.0, 2.0, 2.0, 1.0};
    for (int s = 0; s < 4; s++) {
        if (s > 0) {
            sim->motion.stage_time = sim->clock.time + stage_c[s - 1] * dt; /* motion */
            sph_status st = rates_compute(sim);
            if (st != SPH_OK)
                return st;
        }
        double *x = fields_data(r, sim->f.pos), *v = fields_data(r, sim->f.vel);
        double *kx = fields_data(r, sf->kx), *kv = fields_data(r, sf->kv);
        const double *a = fields_data(r, sim->f.acc);
        const double *x0 = fields_data(r, sf->x0), *v0 = fields_data(r, sf->v0);
        const size_t nd = r->n * (size_t)dim;
        const double wgt = weight[s];
        const int last = s == 3;
        const double c = last ? 0.0 : stage_c[s];
#pragma omp parallel for schedule(static) if(nd >= SPH_PAR_MIN)
        for (size_t k = 0; k < nd; k++) {
            double ak = a[k] + fext[k % (size_t)dim];
            double vk = v[k];
            if (s == 0) {
                kx[k] = vk;
                kv[k] = ak;
            } else {
                kx[k] += wgt * vk;
                kv[k] += wgt * ak;
            }
            if (!last) {
                x[k] = x0[k] + c * dt * vk;
                v[k] = v0[k] + c * dt * ak;
            } else {
                x[k] = x0[k] + dt / 6.0 * kx[k];
                v[k] = v0[k] + dt / 6.0 * kv[k];
            }
        }
        if (last)
            stage_density_rk4_end(sim, wgt, dt);
        else
            stage_density_predict(sim, c * dt, s == 0, wgt);
    }
    sim->stats.forced_work =
        update_scheduled_work(sim, fields_data(r, sf->x0), fields_data(r, sim->f.pos));
    return SPH_OK;
}

static int rk4_register(sph_sim *sim) { return stage_register(sim, "stage_kv", "m/s", 1); }

const integrator_ops integrator_rk4 = {
    .name = "rk4",
    .id = INTEG_RK4,
    .density_kick = 0,
    .register_fields = rk4_register,
    .step = rk4_step,
};

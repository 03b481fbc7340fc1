/* two_stage: the two integrators of two rate evaluations per step (docs/METHOD.md, time
 * integration):
 * modified Euler (Heun): x* = x0 + dt v0, v* = v0 + dt a(x0,v0); x = x0 + dt/2 (v0 + v*),
 *                        v = v0 + dt/2 (a0 + a*)
 * midpoint:              x* = x0 + dt/2 v0, v* = v0 + dt/2 a(x0,v0); x = x0 + dt v*,
 *                        v = v0 + dt a*.
 * With the continuity density, rho is a stage variable like x and v. */
#include "integrators/integrator.h"
#include "integrators/update.h"
#include "step/rates.h"

static sph_status two_stage_step(sph_sim *sim, double dt, int heun)
{
    const int dim = sim->sc.dim;
    fields_registry *r = &sim->reg;
    const stage_fields *sf = stage_of(sim);
    const double *fext = sim->model.fext;
    stage_begin(sim, dt);
    double *x = fields_data(r, sim->f.pos), *v = fields_data(r, sim->f.vel);
    double *a1 = fields_data(r, sf->kv);
    const double *a = fields_data(r, sim->f.acc);
    const double c = heun ? dt : 0.5 * dt;
    size_t nd = r->n * (size_t)dim;
#pragma omp parallel for schedule(static) if(nd >= SPH_PAR_MIN)
    for (size_t k = 0; k < nd; k++) {
        double ak = a[k] + fext[k % (size_t)dim];
        a1[k] = ak;
        x[k] += c * v[k];
        v[k] += c * ak;
    }
    stage_density_predict(sim, c, 1, 0.0);
    sim->motion.stage_time = sim->clock.time + c; /* motion: the second evaluation's time */
    sph_status st = rates_compute(sim);
    if (st != SPH_OK)
        return st;
    x = fields_data(r, sim->f.pos);
    v = fields_data(r, sim->f.vel);
    a1 = fields_data(r, sf->kv);
    a = fields_data(r, sim->f.acc);
    const double *x0 = fields_data(r, sf->x0), *v0 = fields_data(r, sf->v0);
    nd = r->n * (size_t)dim;
#pragma omp parallel for schedule(static) if(nd >= SPH_PAR_MIN)
    for (size_t k = 0; k < nd; k++) {
        double a2 = a[k] + fext[k % (size_t)dim];
        if (heun) {
            x[k] = x0[k] + 0.5 * dt * (v0[k] + v[k]);
            v[k] = v0[k] + 0.5 * dt * (a1[k] + a2);
        } else {
            x[k] = x0[k] + dt * v[k];
            v[k] = v0[k] + dt * a2;
        }
    }
    if (heun)
        stage_density_heun(sim, 0.5 * dt);
    else /* rho0 + dt rate*, like x (krho is not read again) */
        stage_density_predict(sim, dt, 1, 0.0);
    sim->stats.forced_work = update_scheduled_work(sim, x0, x);
    return SPH_OK;
}

static sph_status heun_step(sph_sim *sim, double dt) { return two_stage_step(sim, dt, 1); }
static sph_status midpoint_step(sph_sim *sim, double dt) { return two_stage_step(sim, dt, 0); }
static int two_stage_register(sph_sim *sim) { return stage_register(sim, "stage_a1", "m/s^2", 0); }

const integrator_ops integrator_modified_euler = {
    .name = "modified-euler",
    .id = INTEG_MODEULER,
    .density_kick = 0,
    .register_fields = two_stage_register,
    .step = heun_step,
};

const integrator_ops integrator_midpoint = {
    .name = "midpoint",
    .id = INTEG_MIDPOINT,
    .density_kick = 0,
    .register_fields = two_stage_register,
    .step = midpoint_step,
};

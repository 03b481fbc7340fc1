/* update: see update.h. */
#include "integrators/update.h"

#include <stdlib.h>
#include <string.h>

#include "base/exact_sum.h"

void update_xsph(sph_sim *sim, double *v)
{
    if (!sim->model.xsph)
        return;
    const size_t nd = sim->reg.n * (size_t)sim->sc.dim;
    const double *s = fields_data(&sim->reg, sim->f.xsph);
    const double eps = sim->sc.xsph_eps;
#pragma omp parallel for schedule(static) if(nd >= SPH_PAR_MIN)
    for (size_t k = 0; k < nd; k++)
        v[k] -= eps * s[k];
}

void update_internal_energy(sph_sim *sim, double dt)
{
    if (!sim->model.internal_energy)
        return;
    const size_t n = sim->reg.n;
    double *e = fields_data(&sim->reg, sim->f.e);
    const double *de = fields_data(&sim->reg, sim->f.de);
#pragma omp parallel for schedule(static) if(n >= SPH_PAR_MIN)
    for (size_t i = 0; i < n; i++)
        e[i] += dt * de[i];
}

/* Density and velocity then form a symplectic pair (the scheme's continuity kick). Adami
 * walls' rates are 0: their density is set from the fluid at the next rates call. */
void update_density_kicked(sph_sim *sim, double dt, double kick)
{
    if (!sim->model.continuity)
        return;
    const size_t n = sim->reg.n;
    double *rho = fields_data(&sim->reg, sim->f.rho);
    const double *dr = fields_data(&sim->reg, sim->f.drho);
    const double *dk = fields_data(&sim->reg, sim->f.drho_kick);
    const double c = kick * dt;
#pragma omp parallel for schedule(static) if(n >= SPH_PAR_MIN)
    for (size_t i = 0; i < n; i++)
        rho[i] += dt * (dr[i] + c * dk[i]);
}

int update_has_scheduled(const sph_sim *sim)
{
    double fs2 = 0.0;
    for (int k = 0; k < sim->sc.dim; k++)
        fs2 += sim->model.fsched[k] * sim->model.fsched[k];
    return fs2 > 0.0;
}

double update_scheduled_work(sph_sim *sim, const double *xold, const double *xnew)
{
    if (!update_has_scheduled(sim))
        return 0.0;
    const int dim = sim->sc.dim;
    const size_t n = sim->reg.n;
    const double *m = fields_data(&sim->reg, sim->f.mass);
    const double *fs = sim->model.fsched;
    double *w = sim->reg.scratch;
#pragma omp parallel for schedule(static) if(n >= SPH_PAR_MIN)
    for (size_t i = 0; i < n; i++) {
        double s = 0.0;
        for (int k = 0; k < dim; k++)
            s += fs[k] * (xnew[i * (size_t)dim + k] - xold[i * (size_t)dim + k]);
        w[i] = m[i] * s;
    }
    return exact_sum(w, n);
}

int stage_register(sph_sim *sim, const char *kv_name, const char *kv_unit, int with_kx)
{
    stage_fields *sf = malloc(sizeof *sf);
    if (!sf)
        return 0;
    sim->integ_data = sf;
    fields_registry *r = &sim->reg;
    const int dim = sim->sc.dim;
    sf->kx = sf->rho0 = sf->krho = -1;
    sf->x0 = fields_add(r, "stage_x0", "m", FIELD_F64, dim, FIELD_SORT);
    sf->v0 = fields_add(r, "stage_v0", "m/s", FIELD_F64, dim, FIELD_SORT);
    if (with_kx)
        sf->kx = fields_add(r, "stage_kx", "m", FIELD_F64, dim, FIELD_SORT);
    sf->kv = fields_add(r, kv_name, kv_unit, FIELD_F64, dim, FIELD_SORT);
    int ok = sf->x0 >= 0 && sf->v0 >= 0 && sf->kv >= 0 && (!with_kx || sf->kx >= 0);
    if (ok && sim->model.continuity) {
        sf->rho0 = fields_add(r, "stage_rho0", "kg/m^3", FIELD_F64, 1, FIELD_SORT);
        sf->krho = fields_add(r, "stage_krho", "kg/m^3/s", FIELD_F64, 1, FIELD_SORT);
        ok = sf->rho0 >= 0 && sf->krho >= 0;
    }
    return ok;
}

stage_fields *stage_of(const sph_sim *sim) { return sim->integ_data; }

void stage_begin(sph_sim *sim, double dt)
{
    update_xsph(sim, fields_data(&sim->reg, sim->f.vel));
    stage_save(sim);
    update_internal_energy(sim, dt);
}

void stage_save(sph_sim *sim)
{
    const stage_fields *sf = stage_of(sim);
    size_t bytes = sim->reg.n * (size_t)sim->sc.dim * sizeof(double);
    memcpy(fields_data(&sim->reg, sf->x0), fields_data(&sim->reg, sim->f.pos), bytes);
    memcpy(fields_data(&sim->reg, sf->v0), fields_data(&sim->reg, sim->f.vel), bytes);
    if (sim->model.continuity)
        memcpy(fields_data(&sim->reg, sf->rho0), fields_data(&sim->reg, sim->f.rho),
               sim->reg.n * sizeof(double));
}

/* The arrays a stage's density update reads and writes. */
typedef struct stage_rho {
    size_t n;
    double *rho, *kr;
    const double *dr, *r0;
} stage_rho;

static stage_rho stage_rho_of(sph_sim *sim)
{
    const stage_fields *sf = stage_of(sim);
    stage_rho v = {sim->reg.n, fields_data(&sim->reg, sim->f.rho), fields_data(&sim->reg, sf->krho),
                   fields_data(&sim->reg, sim->f.drho), fields_data(&sim->reg, sf->rho0)};
    return v;
}

void stage_density_predict(sph_sim *sim, double c, int first, double w)
{
    if (!sim->model.continuity)
        return;
    const stage_rho s = stage_rho_of(sim);
#pragma omp parallel for schedule(static) if(s.n >= SPH_PAR_MIN)
    for (size_t i = 0; i < s.n; i++) {
        s.kr[i] = first ? s.dr[i] : s.kr[i] + w * s.dr[i];
        s.rho[i] = s.r0[i] + c * s.dr[i];
    }
}

void stage_density_heun(sph_sim *sim, double c)
{
    if (!sim->model.continuity)
        return;
    const stage_rho s = stage_rho_of(sim);
#pragma omp parallel for schedule(static) if(s.n >= SPH_PAR_MIN)
    for (size_t i = 0; i < s.n; i++)
        s.rho[i] = s.r0[i] + c * (s.kr[i] + s.dr[i]);
}

void stage_density_rk4_end(sph_sim *sim, double w, double dt)
{
    if (!sim->model.continuity)
        return;
    const stage_rho s = stage_rho_of(sim);
#pragma omp parallel for schedule(static) if(s.n >= SPH_PAR_MIN)
    for (size_t i = 0; i < s.n; i++) {
        s.kr[i] = s.kr[i] + w * s.dr[i];
        s.rho[i] = s.r0[i] + dt / 6.0 * s.kr[i];
    }
}

/* physics: the density, EOS and force passes; see physics.h. */
#include "physics.h"

#include <math.h>
#include <stdlib.h>

#define DIM 2
#define PHYS_FN(name) physics_##name##_2d
#include "physics_loops.inc"
#undef DIM
#undef PHYS_FN
#define DIM 3
#define PHYS_FN(name) physics_##name##_3d
#include "physics_loops.inc"
#undef DIM
#undef PHYS_FN

void physics_density(sph_sim *sim)
{
    if (sim->sc.dim == 2)
        physics_density_2d(sim);
    else
        physics_density_3d(sim);
}

void physics_eos(sph_sim *sim)
{
    const size_t n = sim->reg.n;
    const double *rho = fields_data(&sim->reg, sim->f_rho);
    double *p = fields_data(&sim->reg, sim->f_p);
    if (sim->pass.wcsph) {
        const double b = sim->tait_b, rho0 = sim->sc.rest_density, gam = sim->sc.eos_gamma;
        const int clampw = sim->sc.clamp_pressure;
        /* Dynamic walls never go below rho_0: a wall in tension would hold the fluid that
         * leaves it (the rule of DualSPHysics' dynamic boundaries). Adami walls are set from
         * the fluid later. */
        uint8_t *wall = sim->f_wall >= 0 && !sim->pass.adami ? fields_data(&sim->reg, sim->f_wall) : NULL;
        double *rw = (double *)rho;
#pragma omp parallel for schedule(static) if(n >= SPH_PAR_MIN)
        for (size_t i = 0; i < n; i++) {
            if (wall && wall[i] && rw[i] < rho0)
                rw[i] = rho0;
            double pi = phys_tait_pressure(b, rho0, gam, rho[i]);
            p[i] = clampw && pi < 0.0 ? 0.0 : pi;
        }
        return;
    }
    const double k = sim->sc.stiffness, rho0 = sim->sc.rest_density;
    const int clamp = sim->sc.clamp_pressure;
#pragma omp parallel for schedule(static) if(n >= SPH_PAR_MIN)
    for (size_t i = 0; i < n; i++)
        p[i] = phys_pressure(k, rho0, rho[i], clamp);
}

void physics_forces(sph_sim *sim)
{
    if (sim->pass.wcsph) {
        if (sim->sc.dim == 2)
            physics_forces_wcsph_2d(sim);
        else
            physics_forces_wcsph_3d(sim);
    } else if (sim->sc.dim == 2)
        physics_forces_2d(sim);
    else
        physics_forces_3d(sim);
}

void physics_continuity_kick(sph_sim *sim)
{
    if (sim->sc.dim == 2)
        physics_continuity_kick_2d(sim);
    else
        physics_continuity_kick_3d(sim);
}

void physics_wall_pressure(sph_sim *sim)
{
    if (sim->sc.dim == 2)
        physics_wall_pressure_2d(sim);
    else
        physics_wall_pressure_3d(sim);
}

void physics_volumes(sph_sim *sim)
{
    const size_t n = sim->reg.n;
    const double *m = fields_data(&sim->reg, sim->f_mass);
    const double *rho = fields_data(&sim->reg, sim->f_rho);
    const double *p = fields_data(&sim->reg, sim->f_p);
    double *vol = fields_data(&sim->reg, sim->f_vol), *pvol = fields_data(&sim->reg, sim->f_pvol);
    if (sim->pass.wcsph) {
#pragma omp parallel for schedule(static) if(n >= SPH_PAR_MIN)
        for (size_t i = 0; i < n; i++) {
            vol[i] = m[i] / rho[i];
            pvol[i] = p[i] / (rho[i] * rho[i]);
        }
        return;
    }
#pragma omp parallel for schedule(static) if(n >= SPH_PAR_MIN)
    for (size_t i = 0; i < n; i++) {
        vol[i] = m[i] / rho[i];
        pvol[i] = p[i] * vol[i];
    }
}

/* integrators: the table of integrators (integrator.h) and the step every one shares.
 * Adding an integrator: its file and one line here. */
#include "integrators/integrator.h"

#include "integrators/cfl.h"
#include "schemes/scheme.h"
#include "step/moving.h"
#include "step/rates.h"

extern const integrator_ops integrator_euler, integrator_modified_euler, integrator_midpoint,
    integrator_rk4, integrator_leapfrog, integrator_energy_bounded;

static const integrator_ops *const table[] = {
    &integrator_euler, &integrator_modified_euler, &integrator_midpoint,
    &integrator_rk4,   &integrator_leapfrog,       &integrator_energy_bounded};

const integrator_ops *integrator_for(scene_integrator id)
{
    for (size_t k = 0; k < sizeof table / sizeof table[0]; k++)
        if (table[k]->id == id)
            return table[k];
    return NULL;
}

sph_status integrator_step(sph_sim *sim)
{
    sim->motion.stage_time = sim->clock.time; /* motion: the first evaluation's time */
    sph_status st = rates_compute(sim);
    if (st != SPH_OK)
        return st;
    sim->clock.dt = sim->sc.adaptive ? cfl_dt(sim) : sim->sc.dt;
    /* The last step ends the run at run.end_time exactly rather than past it (a run asked
     * for more steps than end_time holds keeps its step after end_time). */
    const double left = sim->sc.t_end - sim->clock.time;
    if (left > SIM_TIME_TOL * sim->clock.dt && sim->clock.dt > left)
        sim->clock.dt = left;
    if ((st = sim->integ->step(sim, sim->clock.dt)) != SPH_OK)
        return st;
    if ((st = moving_end_step(sim, sim->clock.dt)) != SPH_OK) /* motion: the walls at the step's end */
        return st;
    if (sim->scheme->shift) /* the scheme's position correction, if any */
        sim->scheme->shift(sim, sim->clock.dt);
    return st;
}

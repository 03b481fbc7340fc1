/* moving: the wall particles of moving obstacles and solids (boundary.motions) set from
 * their motion at each stage time, and the work the moving solids do on the fluid.
 *
 * Invariants:
 * - Positions, velocities (and, with Adami walls, accelerations) of a moving body's wall
 *   particles are set from scene/motion at the time of each rate evaluation
 *   (sim->motion.stage_time, set by the integrators) and at the end of each step, never
 *   integrated: any thread or rank count gives the same bits, and a restart recomputes them
 *   from the time and the built positions (the field motion_ref, FIELD_RESTART).
 * - A scene without boundary.motions registers no field and runs none of this. */
#ifndef SPH_STEP_MOVING_H
#define SPH_STEP_MOVING_H

#include "state.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Registers motion_body, motion_ref (and motion_accel with Adami walls) when the scene has
 * motions; sets the indices to -1 otherwise. Returns 0 when out of memory. */
int moving_register_fields(sph_sim *sim);
/* The wall particle just appended (index i, at its built position) belongs to obstacle
 * `obstacle` (or solid `solid` when >= 0): tags it with its motion, if any. */
void moving_tag(sph_sim *sim, size_t i, int obstacle, int solid);
/* Sets every owned moving wall particle from its motion at time t. */
void moving_apply(sph_sim *sim, double t);
/* With the halo present after the force pass: the power the moving wall particles give the
 * fluid, -sum_w F_w . v_w (the scheme's wall_forces), into sim->motion.power. Collective. */
void moving_power(sph_sim *sim);
/* After the integrator's step of dt from sim->clock.time: the walls set at the step's end,
 * and the step's work power * dt. A moving wall particle more than a kernel support outside
 * the domain is an error (SPH_ERR_INPUT naming the motion), agreed over ranks. */
sph_status moving_end_step(sph_sim *sim, double dt);

#ifdef __cplusplus
}
#endif
#endif

/* update: the per-particle updates the integrators share: XSPH, the internal energy, the
 * continuity density of the one-stage steps, the scheduled forces' work, and the stage
 * scratch of the multi-stage integrators.
 *
 * Invariants: element-wise loops (bit-identical for any thread count); sums through
 * exact_sum. */
#ifndef SPH_UPDATE_H
#define SPH_UPDATE_H

#include "state.h"

#ifdef __cplusplus
extern "C" {
#endif

/* v <- v - eps S (XSPH, 2.18), when the scene uses it. */
void update_xsph(sph_sim *sim, double *v);
/* e += dt de/dt, when the scene integrates the internal energy. */
void update_internal_energy(sph_sim *sim, double dt);
/* Continuity in the one-stage integrators: rho += dt (d rho/dt + kick dt d(d rho/dt)/dt),
 * the rate at the velocity after the kick (kick = 1) or at the half step (kick = 1/2). */
void update_density_kicked(sph_sim *sim, double dt, double kick);
/* Work of the scheduled forces on the displacement x_new - x_old (J), summed in particle
 * order. Uses the registry scratch. */
double update_scheduled_work(sph_sim *sim, const double *xold, const double *xnew);
/* |scheduled forces|^2 > 0. */
int update_has_scheduled(const sph_sim *sim);

/* Stage scratch of the multi-stage integrators: x, v (and rho with the continuity density)
 * at the step's start, and the stage sums. -1 where unused. */
typedef struct stage_fields {
    int x0, v0, kx, kv, rho0, krho;
} stage_fields;

/* Registers x0, v0, kv (named kv_name) and, when with_kx, kx; rho0 and krho with the
 * continuity density. Allocates sim->integ_data as a stage_fields. 0 on failure. */
int stage_register(sph_sim *sim, const char *kv_name, const char *kv_unit, int with_kx);
stage_fields *stage_of(const sph_sim *sim);
/* x0, v0 (and rho0) <- x, v (and rho). */
void stage_save(sph_sim *sim);
/* A multi-stage step's start: XSPH applied to v, the state saved, the internal energy
 * advanced with the rate at the start. */
void stage_begin(sph_sim *sim, double dt);
/* Density of a stage: krho <- d rho/dt (first) or krho + w d rho/dt; rho <- rho0 + c rate. */
void stage_density_predict(sph_sim *sim, double c, int first, double w);
/* Heun's end: rho <- rho0 + c (krho + d rho/dt). */
void stage_density_heun(sph_sim *sim, double c);
/* RK4's end: rho <- rho0 + dt/6 krho, after krho += w d rho/dt. */
void stage_density_rk4_end(sph_sim *sim, double w, double dt);

#ifdef __cplusplus
}
#endif
#endif

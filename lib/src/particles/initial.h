/* initial: the analytic initial velocity fields (fluid.initial_velocity), set on the fluid
 * particles of a fresh run after the lattice is built.
 *
 * Invariants:
 * - A field is a pure function of position (initial_taylor_green), applied particle by
 *   particle: the result does not depend on the thread or rank count.
 * - Wall particles keep their zero velocity; with the continuity density the field's
 *   pressure sets each particle's density through the scheme's EOS inverse. */
#ifndef SPH_INITIAL_H
#define SPH_INITIAL_H

#include <math.h>

#include "particles/build.h"
#include "state.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The Taylor-Green vortex of amplitude u0 and period L at t = 0 (k = 2 pi / L):
 * u = -u0 cos(k x) sin(k y), v = u0 sin(k x) cos(k y),
 * p = -rho0 u0^2 / 4 (cos(2 k x) + cos(2 k y)), relative to the mean pressure. */
static inline void initial_taylor_green(double u0, double L, double rho0, double x, double y,
                                        double *u, double *v, double *p)
{
    const double k = 2.0 * M_PI / L;
    *u = -u0 * cos(k * x) * sin(k * y);
    *v = u0 * sin(k * x) * cos(k * y);
    *p = -0.25 * rho0 * u0 * u0 * (cos(2.0 * k * x) + cos(2.0 * k * y));
}

/* Applies the scene's initial velocity field (nothing when it is none). */
sph_status initial_apply(sph_sim *sim, build_eos_inverse density_of);

#ifdef __cplusplus
}
#endif
#endif

/* motion: prescribed rigid motions of obstacles and solids (boundary.motions): the pose, the
 * velocity and the acceleration of a body at any time, from its time function (sine, ramp:
 * scene/timefn.h, shared with the scheduled forces) or its table (a CSV read and checked by
 * scene_finalize).
 *
 * A point p of the body in its built position is at x(t) = R(t) p + x0(t), with
 * R the rotation by theta(t) about the unit axis k and x0 = pivot + d - R pivot;
 * v = d' + theta' k x (x - pivot - d); a = d'' + theta'' k x r + theta' k x (theta' k x r).
 *
 * Invariants:
 * - Pure functions of (motion, t): positions and velocities are set, never integrated, so a
 *   run is bit-identical for any thread and rank count and a restart needs nothing stored.
 * - Before `start` a body is at rest in its built position. */
#ifndef SPH_SCENE_MOTION_H
#define SPH_SCENE_MOTION_H

#include "scene/scene.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct motion_state {
    double d[3], v[3], a[3];          /* displacement, its velocity and acceleration */
    double theta, omega, alpha;       /* angle, angular speed and acceleration about axis */
    double axis[3], pivot[3];
    double R[3][3];
} motion_state;

/* The body's state at time t. */
void motion_eval(const scene_motion *m, double t, motion_state *s);
/* The pose at t: a built point p is at R p + x0 (for drawing the solid's geometry). */
void motion_pose(const scene_motion *m, double t, double x0[3], double R[3][3]);
/* A built point p at the state: its position x, velocity v and acceleration a (any may be
 * NULL). */
void motion_point(const motion_state *s, const double p[3], double x[3], double v[3],
                  double a[3]);
/* The inverse: the built point p of the world point x. */
void motion_to_body(const motion_state *s, const double x[3], double p[3]);
/* The motion of obstacle o (solid < 0) or of solid `solid`, or -1. */
int motion_of(const scene *sc, int obstacle, int solid);

/* Checks boundary.motions (one target each, not two motions on one body, a frequency for a
 * sine, a ramp_time for a ramp, a file for a table) and reads the tables (errors name
 * FILE:LINE of the CSV). Called by scene_finalize. */
sph_status scene_motions_finalize(scene *s, sph_error *err);
/* Frees the tables (scene_free). */
void scene_motions_free(scene *s);

#ifdef __cplusplus
}
#endif
#endif

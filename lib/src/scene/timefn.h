/* timefn: the time functions of scheduled forces (physics.forces) and of prescribed motions
 * (boundary.motions): constant, sine and ramp, with their integral from 0 and their first
 * and second derivatives, so a motion gives position, velocity and acceleration exactly.
 *
 * Invariants:
 * - Pure static inline functions of (kind, frequency, phase, ramp_time, s) with s the time
 *   since the function's start; value() is the expression the forces have always used, so
 *   their bits are unchanged.
 * - The kinds are scene_force_kind's values: FORCE_CONSTANT, FORCE_SINE, FORCE_RAMP. */
#ifndef SPH_SCENE_TIMEFN_H
#define SPH_SCENE_TIMEFN_H

#include <math.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

#ifdef __cplusplus
extern "C" {
#endif

/* f(s): 1; sin(2 pi frequency s + phase); min(1, s / ramp_time). */
static inline double timefn_value(int kind, double frequency, double phase, double ramp_time,
                                  double s)
{
    switch (kind) {
    case 1: /* FORCE_SINE */
        return sin(2.0 * M_PI * frequency * s + phase);
    case 2: /* FORCE_RAMP */
        return s < ramp_time ? s / ramp_time : 1.0;
    default:
        return 1.0;
    }
}

/* f, its integral F(s) = int_0^s f, f' and f'' at s >= 0 (out: F, f, f', f''). The sine's
 * integral is the one of a displacement that starts at 0; a ramp's f' is 1/ramp_time while
 * it ramps (f'' = 0 apart from its two corners). */
static inline void timefn_eval(int kind, double frequency, double phase, double ramp_time,
                               double s, double out[4])
{
    const double w = 2.0 * M_PI * frequency;
    switch (kind) {
    case 1: { /* FORCE_SINE */
        const double sn = sin(w * s + phase), cs = cos(w * s + phase);
        out[0] = (cos(phase) - cs) / w;
        out[1] = sn;
        out[2] = w * cs;
        out[3] = -w * w * sn;
        return;
    }
    case 2: /* FORCE_RAMP */
        if (s < ramp_time) {
            out[0] = 0.5 * s * s / ramp_time;
            out[1] = s / ramp_time;
            out[2] = 1.0 / ramp_time;
        } else {
            out[0] = s - 0.5 * ramp_time;
            out[1] = 1.0;
            out[2] = 0.0;
        }
        out[3] = 0.0;
        return;
    default:
        out[0] = s;
        out[1] = 1.0;
        out[2] = out[3] = 0.0;
    }
}

#ifdef __cplusplus
}
#endif
#endif

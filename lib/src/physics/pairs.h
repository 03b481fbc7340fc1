/* pairs: the pair terms both schemes share: XSPH (docs/METHOD.md (2.18)) and the colour
 * field with its surface flag (4.10, 4.11).
 *
 * Invariants: pure static inline functions of one pair (or one particle's finished sums), so
 * a test can hold a loop against a brute-force sum of the same functions. */
#ifndef SPH_PAIRS_H
#define SPH_PAIRS_H

#include <math.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* XSPH sum term: sum_j m_j / rho_j (v_i - v_j) W_ij; returns the factor of (v_i - v_j). */
static inline double phys_xsph_factor(double vj, double w) { return vj * w; }

/* The colour field's end for particle i: c_i = sum_j V_j W (self included), its normal
 * n_i = sum_j V_j grad W, and the surface flag |n_i| > threshold (4.11). */
static inline void phys_surface_finish(int dim, const double *nv, double ci, double threshold,
                                       double *colour, double *normal, uint8_t *surface)
{
    double nn = 0.0;
    for (int a = 0; a < dim; a++) {
        normal[a] = nv[a];
        nn += nv[a] * nv[a];
    }
    *colour = ci;
    *surface = sqrt(nn) > threshold ? 1 : 0;
}

#ifdef __cplusplus
}
#endif
#endif

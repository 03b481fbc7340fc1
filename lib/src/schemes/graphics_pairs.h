/* graphics_pairs: the pair physics of the seed's graphics scheme (Müller et al. 2003):
 * the equation of state (docs/METHOD.md (4.7)), pressure and viscosity forces (4.6) and the
 * internal-energy rate (4.8), with the seed's typos corrected (docs/METHOD.md says which).
 *
 * Invariants: pure static inline functions of one pair, apart from the loops (tests hold the
 * loop against brute-force sums of them). The pair functions take the neighbour's volume
 * V_j = m_j / rho_j and P_j = p_j V_j, computed once per particle, which removes the
 * divisions from the pair loop. */
#ifndef SPH_GRAPHICS_PAIRS_H
#define SPH_GRAPHICS_PAIRS_H

#ifdef __cplusplus
extern "C" {
#endif

/* p = k (rho - rho_0)  (4.7); optionally clamped at 0 (no tension). */
static inline double phys_pressure(double k, double rho0, double rho, int clamp)
{
    double p = k * (rho - rho0);
    return clamp && p < 0.0 ? 0.0 : p;
}

/* Pressure force on i from j (the seed's stray mu removed):
 * f_i += -m_j (p_i + p_j) / (2 rho_j) grad W(x_i - x_j) = -(p_i V_j + P_j) / 2 grad W;
 * returns the scalar factor that multiplies (x_i - x_j). dwdr_r = dW/dr / r. */
static inline double phys_pressure_factor(double pi, double vj, double pvj, double dwdr_r)
{
    return -0.5 * (pi * vj + pvj) * dwdr_r;
}

/* Viscosity force on i from j (the seed's stray minus removed):
 * f_i += mu m_j (v_j - v_i) / rho_j lap W; returns the factor of (v_j - v_i). */
static inline double phys_viscosity_factor(double mu, double vj, double lapw) { return mu * vj * lapw; }

/* Internal energy, first part of (4.8):
 * 1/2 m_j (p_i + p_j) / (rho_i rho_j) (v_i - v_j) . grad W = (p_i V_j + P_j) / (2 rho_i) ...
 * given vdotx = (v_i - v_j) . (x_i - x_j) and dwdr_r. */
static inline double phys_energy_pressure(double pi, double vj, double pvj, double rhoi,
                                          double vdotx, double dwdr_r)
{
    return 0.5 * (pi * vj + pvj) / rhoi * vdotx * dwdr_r;
}

/* Viscous heating of (4.8): mu / (2 rho_i) sum_ab eps_ab^2 with
 * eps_ab = G_ab + G_ba - 2/3 tr(G) delta_ab, G_ab = sum_j m_j/rho_j (v_b,j - v_b,i) dW/dx_a. */
static inline double phys_viscous_heating(int dim, const double *G, double mu, double rhoi)
{
    double tr = 0.0;
    for (int a = 0; a < dim; a++)
        tr += G[a * 3 + a];
    double s = 0.0;
    for (int a = 0; a < dim; a++)
        for (int b = 0; b < dim; b++) {
            double e = G[a * 3 + b] + G[b * 3 + a] - (a == b ? 2.0 / 3.0 * tr : 0.0);
            s += e * e;
        }
    return mu / (2.0 * rhoi) * s;
}

#ifdef __cplusplus
}
#endif
#endif

/* physics: the SPH rates of METHOD.md: density by summation (2.15), the equation of state
 * (4.7), pressure and viscosity forces (4.6), XSPH (2.18), the internal-energy rate (4.8) and
 * the colour field (4.10, 4.11).
 *
 * Invariants:
 * - Pair physics lives in the static inline functions below, apart from the loops, so tests
 *   can hold the loops against brute-force sums of the same functions.
 * - Loops are gather loops: particle i sums over its neighbours and writes only its own
 *   outputs; neighbours are visited in (cell, id) order, so every sum is bit-identical for
 *   any thread count.
 * - The loops are specialised per dimension at compile time (physics_loops.inc included
 *   once per dimension); no dimension branch inside a pair loop. */
#ifndef SPH_PHYSICS_H
#define SPH_PHYSICS_H

#include "kernels.h"
#include "sim_internal.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Candidates a particle's neighbour mask can hold: 5^3 half-support cells of about one
 * particle each give about 125; denser cells fall back to the full test. */
#define PHYS_MASK_WORDS 3
#define PHYS_MASK_BITS (64 * PHYS_MASK_WORDS)

/* p = k (rho - rho_0)  (4.7); optionally clamped at 0 (no tension). */
static inline double phys_pressure(double k, double rho0, double rho, int clamp)
{
    double p = k * (rho - rho0);
    return clamp && p < 0.0 ? 0.0 : p;
}

/* The pair functions take the neighbour's volume V_j = m_j / rho_j and P_j = p_j V_j, both
 * computed once per particle (physics_volumes), which removes the divisions from the pair
 * loop. */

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

/* XSPH sum term: sum_j m_j / rho_j (v_i - v_j) W_ij; returns the factor of (v_i - v_j). */
static inline double phys_xsph_factor(double vj, double w) { return vj * w; }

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

/* ---- The weakly-compressible scheme (scheme.name wcsph) ----
 * Tait EOS, the symmetric pressure gradient, Monaghan's artificial viscosity, the continuity
 * equation with delta-SPH, and the wall pressure of Adami, Hu & Adams (2012). The loop
 * precomputes P_j = p_j / rho_j^2 per particle (in f_pvol) and V_j = m_j / rho_j (f_vol). */

/* Tait: p = B ((rho / rho_0)^gamma - 1). gamma = 7 by multiplications: pow is slower and
 * not needed for the common case. */
static inline double phys_tait_pressure(double b, double rho0, double gamma, double rho)
{
    const double x = rho / rho0;
    if (gamma == 7.0) {
        const double x2 = x * x, x3 = x2 * x;
        return b * (x3 * x3 * x - 1.0);
    }
    return b * (pow(x, gamma) - 1.0);
}

/* The density of pressure p under the Tait EOS (p > -B). */
static inline double phys_tait_density(double b, double rho0, double gamma, double p)
{
    return rho0 * pow(1.0 + p / b, 1.0 / gamma);
}

/* Monaghan's Pi_ij: -alpha c_0 mu_ij / rho_ij with mu_ij = h v_ij.x_ij / (r^2 + 0.01 h^2),
 * for approaching pairs only (v_ij . x_ij < 0); rho_ij the mean density. */
static inline double phys_monaghan_pi(double alpha_c0_h, double h2, double vdotx, double r2,
                                      double rhoi, double rhoj)
{
    if (vdotx >= 0.0)
        return 0.0;
    const double mu = vdotx / (r2 + 0.01 * h2);
    return -alpha_c0_h * mu / (0.5 * (rhoi + rhoj));
}

/* Momentum: a_i += -m_j (p_i/rho_i^2 + p_j/rho_j^2 + Pi_ij) grad W; returns the factor of
 * (x_i - x_j). */
static inline double phys_wc_accel_factor(double mj, double pri, double prj, double pi_ij,
                                          double dwdr_r)
{
    return -mj * (pri + prj + pi_ij) * dwdr_r;
}

/* Continuity: d rho_i/dt += m_j (v_i - v_j) . grad W = m_j vdotx dW/dr / r. */
static inline double phys_continuity(double mj, double vdotx, double dwdr_r)
{
    return mj * vdotx * dwdr_r;
}

/* delta-SPH (Molteni & Colagrossi 2009): d rho_i/dt += delta h c_0 V_j psi_ij . grad W with
 * psi_ij = 2 (rho_j - rho_i - drho_H) (x_j - x_i) / r^2, i.e.
 * -2 (rho_j - rho_i - drho_H) V_j dW/dr / r: density diffuses from the denser neighbour
 * (dW/dr < 0). drho_H = rho_0 / c_0^2 g . (x_j - x_i) is the hydrostatic part of the
 * difference (Fourtakas et al. 2019), which is not diffused: without it a column at rest
 * loses density at its floor, where the neighbours above are lighter and the walls take
 * no part. dhc = delta h c_0. */
static inline double phys_delta_diffusion(double dhc, double vj, double rhoi, double rhoj,
                                          double drho_h, double dwdr_r)
{
    return -2.0 * dhc * (rhoj - rhoi - drho_h) * vj * dwdr_r;
}

/* Internal energy: de_i/dt += 1/2 m_j (p_i/rho_i^2 + p_j/rho_j^2 + Pi_ij) v_ij . grad W. */
static inline double phys_wc_energy(double mj, double pri, double prj, double pi_ij,
                                    double vdotx, double dwdr_r)
{
    return 0.5 * mj * (pri + prj + pi_ij) * vdotx * dwdr_r;
}

/* The passes. Each returns SPH_OK; they cannot fail once the grid is sorted. */
void physics_density(sph_sim *sim);
void physics_eos(sph_sim *sim);
void physics_forces(sph_sim *sim);
/* V_i = m_i / rho_i and P_i = p_i V_i (graphics) or p_i / rho_i^2 (wcsph) for every local
 * particle (halo copies included). */
void physics_volumes(sph_sim *sim);
/* Adami walls: p_w = (sum_f p_f W + (g - a_w) . sum_f rho_f (x_w - x_f) W) / sum_f W over the
 * fluid neighbours f of each owned wall particle w (a_w = 0: walls are fixed), clamped at 0
 * so that a wall never pulls the fluid; rho_w from the Tait EOS inverted. A wall with no
 * fluid neighbour gets p = 0, rho = rho_0. */
void physics_wall_pressure(sph_sim *sim);
/* Continuity with a one-stage integrator: f_drho_kick = sum_j m_j (A_i - A_j) . grad W, A the
 * total acceleration, after the force pass (halo accelerations refreshed). */
void physics_continuity_kick(sph_sim *sim);

#ifdef __cplusplus
}
#endif
#endif

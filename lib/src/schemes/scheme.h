/* scheme: the hooks a scheme provides, and the table that picks one by scene.scheme.
 *
 * A scheme is one file (graphics.c, wcsph.c) with its pair functions beside it; nothing
 * outside this folder, the table in schemes.c and the scene key table names a scheme. A
 * rate evaluation (step/rates.c) calls the hooks in the order they are listed here.
 *
 * Invariants:
 * - Hooks are pure functions of the state they are handed; they write only the fields their
 *   comment names, for the particles the neighbour loops own (halo copies are refreshed by
 *   the caller).
 * - A NULL hook means the scheme has no such pass; the caller skips it. */
#ifndef SPH_SCHEME_H
#define SPH_SCHEME_H

#include "state.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The scheme's part of the CFL time step: the signal speed c of the acoustic limit
 * cfl h / (c + |v|max), the factor f of the force limit f sqrt(h / |a|max), and any other
 * limit of its own (INFINITY when none). */
typedef struct scheme_cfl {
    double sound_speed;
    double force_factor;
    double other_dt;
} scheme_cfl;

struct scheme_ops {
    const char *name; /* as in the key table (scheme.name) */
    scene_scheme id;
    /* 1 when scheme.density may choose the continuity equation (else the density is always
     * summed). */
    int continuity;

    /* ---- at init */
    /* Cross-key checks of the resolved scene that concern this scheme (file:line:key, by
     * scene_fail_key), after the scene's own; run by `sph check` too. */
    sph_status (*check_scene)(const scene *sc, sph_error *err);
    /* Checks of the kernel choice, at init once the kernels are set up; may be NULL. */
    sph_status (*check_kernels)(const scene *sc, sph_error *err);
    /* The kernel of each use (density, pressure, viscosity, colour). */
    void (*kernels)(const scene *sc, kernel_kind out[4]);
    /* Model switches and constants: sets model->viscosity from the scene and allocates the
     * scheme's own constants into sim->scheme_data (freed by the caller). 0 on no memory. */
    int (*setup)(sph_sim *sim);
    /* The density an initial lattice's summation density must equal (it sets the mass). */
    double (*lattice_density)(const scene *sc);
    /* The density at which the EOS gives pressure p (hydrostatic start); NULL: none. */
    double (*density_of_pressure)(const sph_sim *sim, double p);

    /* ---- each rate evaluation, in this order */
    /* f.p from f.rho (and the rules for wall densities). */
    void (*eos)(sph_sim *sim);
    /* After the halo refresh of rho and p: wall particles' rho and p from the fluid. */
    void (*wall_pressure)(sph_sim *sim);
    /* f.vol = m / rho and f.pvol, the per-particle pressure term of the force pass. */
    void (*volumes)(sph_sim *sim);
    /* f.acc (internal acceleration), and where the scene asks: f.drho, f.de, f.xsph, the
     * colour field. */
    void (*forces)(sph_sim *sim);
    /* Continuity with a one-stage integrator: f.drho_kick, after the halo refresh of f.acc. */
    void (*continuity_kick)(sph_sim *sim);

    /* ---- time step: what the CFL step (integrators/cfl.c) needs of the scheme */
    scheme_cfl (*cfl)(const sph_sim *sim);
    /* ---- measurement (measure/probes): with the halo present after the density stage */
    /* The force of the fluid on each wall particle of this rank's cells (f: dim per local
     * particle, zero for fluid ones); NULL: the scheme has no wall particles. */
    void (*wall_forces)(sph_sim *sim, double *f);
    /* ---- after the integrator's step dt (integrators/integrators.c): a position
     * correction (particle shifting) from what the step's last rate evaluation left;
     * NULL: none. */
    void (*shift)(sph_sim *sim, double dt);
    /* ---- energy bound (integrators/energy_bounded.c, integrator.energy_bound total): the
     * equation of state's compressive energy per unit mass at density rho, J/kg
     * (schemes/eos_energy.h); NULL: the scheme defines none. */
    double (*compressive_energy)(const sph_sim *sim, double rho);
    /* ---- neighbours: whether the force pass reads the density pass's neighbour mask
     * (physics/neighbours.h); NULL: it does. A force pass that takes its own distance test
     * (the graphics scheme's row clusters) spares the density pass the mask. */
    int (*reads_density_mask)(const sph_sim *sim);
};

/* Whether the run's force pass reads the density pass's mask (the hook, or yes). The mask
 * field is registered that wide only then (model.c), so a reader also needs the width. */
static inline int scheme_reads_density_mask(const scheme_ops *s, const sph_sim *sim)
{
    return !s->reads_density_mask || s->reads_density_mask(sim);
}

/* The scheme of scene id, or NULL. */
const scheme_ops *scheme_for(scene_scheme id);

#ifdef __cplusplus
}
#endif
#endif

/* graphics: the seed's scheme, after Müller et al. (2003): summation density,
 * p = k (rho - rho_0), the symmetric pressure force and the viscosity-kernel laplacian, with
 * optional XSPH, internal energy and colour field (docs/METHOD.md, chapter 4).
 *
 * Invariants:
 * - The force pass is a gather loop over the density pass's neighbours (its mask when the
 *   supports agree), in (cell, id) order: bit-identical for any thread or rank count. The
 *   fast path from AVX2 on runs by row clusters with its own distance test (the density
 *   pass then writes no mask): each lane adds its neighbours in the same order, so the
 *   same bits.
 * - The seed's default pair (spiky pressure, viscosity-kernel laplacian, no internal energy
 *   or colour field) has a fast path with the kernels written out; it computes the same
 *   expressions as the general path. */
#include <math.h>
#include <string.h>

#include "physics/neighbours.h"
#include "physics/pairs.h"
#include "schemes/eos_energy.h"
#include "schemes/graphics_pairs.h"
#include "schemes/scheme.h"

typedef struct graphics_force_ctx {
    const double *x, *v, *rho, *p, *vol, *pvol;
    double *acc, *de, *xs, *col, *nrm;
    uint8_t *surf;
    const uint64_t *nmask;
    kernel_t kp, kv, kd, kc;
    double s2, mu, thr;
    int use_visc, use_xsph, use_e, use_surf, fast, have_mask;
} graphics_force_ctx;

#define PER_DIM_FILE "schemes/graphics_loops.inc"
#include "physics/per_dimension_isa.inc"

static void graphics_kernels(const scene *sc, kernel_kind out[4])
{
    out[0] = sc->k_density;
    out[1] = sc->k_pressure;
    out[2] = sc->k_viscosity;
    out[3] = sc->k_colour;
}

/* The graphics scheme collides particles with geometric walls and sums its density: wall
 * particles and a hydrostatic start (which sets densities the summation would overwrite)
 * are not its. */
static sph_status graphics_check_scene(const scene *sc, sph_error *err)
{
    if (sc->wall_particles != WALLP_NONE)
        return scene_fail_key(sc, "boundary.particles", err,
                              "boundary particles need scheme.name: wcsph (the graphics scheme "
                              "uses geometric collisions)");
    if (sc->hydrostatic_start)
        return scene_fail_key(sc, "scheme.hydrostatic_start", err,
                              "needs scheme.name: wcsph with scheme.density: continuity (a "
                              "summed density follows the positions)");
    return SPH_OK;
}

/* Checked with the kernels set up, as before the run starts. */
static sph_status graphics_check_kernels(const scene *sc, sph_error *err)
{
    if (sc->k_density == KERNEL_VISCOSITY)
        return err_set(err, SPH_ERR_INPUT,
                       "%s: key 'kernel.density': the viscosity kernel is singular at r = 0 and "
                       "cannot sum densities", sc->file);
    return SPH_OK;
}

static int graphics_setup(sph_sim *sim)
{
    sim->model.viscosity = sim->sc.use_viscosity && sim->sc.viscosity > 0.0;
    return 1;
}

static double graphics_lattice_density(const scene *sc) { return sc->mass_density; }

static void graphics_eos(sph_sim *sim)
{
    const size_t n = sim->reg.n;
    const double *rho = fields_data(&sim->reg, sim->f.rho);
    double *p = fields_data(&sim->reg, sim->f.p);
    const double k = sim->sc.stiffness, rho0 = sim->sc.rest_density;
    const int clamp = sim->sc.clamp_pressure;
#pragma omp parallel for schedule(static) if(n >= SPH_PAR_MIN)
    for (size_t i = 0; i < n; i++)
        p[i] = phys_pressure(k, rho0, rho[i], clamp);
}

/* V_i = m_i / rho_i and P_i = p_i V_i, for every local particle (halo copies included). */
static void graphics_volumes(sph_sim *sim)
{
    const size_t n = sim->reg.n;
    const double *m = fields_data(&sim->reg, sim->f.mass);
    const double *rho = fields_data(&sim->reg, sim->f.rho);
    const double *p = fields_data(&sim->reg, sim->f.p);
    double *vol = fields_data(&sim->reg, sim->f.vol), *pvol = fields_data(&sim->reg, sim->f.pvol);
#pragma omp parallel for schedule(static) if(n >= SPH_PAR_MIN)
    for (size_t i = 0; i < n; i++) {
        vol[i] = m[i] / rho[i];
        pvol[i] = p[i] * vol[i];
    }
}

/* The fast path: the seed's default pair of kernels, written out (graphics_loops.inc). */
static int graphics_fast(const sim_model *md)
{
    return md->kp.kind == KERNEL_SPIKY && md->kv.kind == KERNEL_VISCOSITY && !md->internal_energy &&
           !md->surface && md->kp.h == md->kv.h;
}

/* The fast path by row clusters, which take their own distance test: XSPH there needs the
 * poly6 density kernel. At the baseline's two lanes the clusters are slower than the cells
 * (docs/RESULTS.md), so they need AVX2. */
static int graphics_row_clusters(const sph_sim *sim)
{
    const sim_model *md = &sim->model;
    return graphics_fast(md) && (!md->xsph || md->kd.kind == KERNEL_POLY6) &&
           simd_level() >= SIMD_AVX2 && !sim->clusters_off;
}

static int graphics_reads_density_mask(const sph_sim *sim) { return !graphics_row_clusters(sim); }

static void graphics_forces(sph_sim *sim)
{
    const fields_registry *r = &sim->reg;
    const sim_model *md = &sim->model;
    const double s2 = md->support * md->support;
    const double mu = sim->sc.viscosity;
    const int use_e = md->internal_energy, use_surf = md->surface;
    graphics_force_ctx c = {
        fields_data(r, sim->f.pos),    fields_data(r, sim->f.vel),    fields_data(r, sim->f.rho),
        fields_data(r, sim->f.p),      fields_data(r, sim->f.vol),    fields_data(r, sim->f.pvol),
        fields_data(r, sim->f.acc),    fields_data(r, sim->f.de),     fields_data(r, sim->f.xsph),
        fields_data(r, sim->f.colour), fields_data(r, sim->f.normal), fields_data(r, sim->f.surface),
        fields_data(r, sim->f.nmask),  md->kp, md->kv, md->kd, md->kc, s2, mu,
        sim->sc.surface_threshold,     md->viscosity && mu > 0.0,     md->xsph, use_e, use_surf,
        0, 0};
    c.fast = graphics_fast(md);
    /* The masks hold the density kernel's neighbours: usable when its support is the
     * force pass's. */
    c.have_mask = sim->mask_valid && md->kd.support2 == s2;
    const size_t lo = sim->dc.cell_lo, hi = sim->dc.cell_hi;
    if (graphics_row_clusters(sim)) {
        if (sim->sc.dim == 2)
            SIMD_PICK(graphics_forces_rows_2d)(&sim->grid, lo, hi, r->n, &c);
        else
            SIMD_PICK(graphics_forces_rows_3d)(&sim->grid, lo, hi, r->n, &c);
        return;
    }
    sim->pass_failed |= sim->sc.dim == 2
                            ? SIMD_PICK(graphics_forces_loop_2d)(&sim->grid, lo, hi, r->n, &c)
                            : SIMD_PICK(graphics_forces_loop_3d)(&sim->grid, lo, hi, r->n, &c);
}

/* The sound speed of p = k (rho - rho_0) is sqrt(k); the force criterion keeps its fixed
 * 0.25, and with viscosity the viscous limit 0.125 h^2 rho_0 / mu applies. */
static scheme_cfl graphics_cfl(const sph_sim *sim)
{
    scheme_cfl c = {sqrt(sim->sc.stiffness), 0.25, INFINITY};
    const double h = sim->model.kd.h;
    if (sim->model.viscosity && sim->sc.viscosity > 0.0 && sim->sc.rest_density > 0.0)
        c.other_dt = 0.125 * h * h * sim->sc.rest_density / sim->sc.viscosity;
    return c;
}

/* energy bound: phi(rho) of p = k (rho - rho_0), the bound's compressive energy per kg. */
static double graphics_compressive_energy(const sph_sim *sim, double rho)
{
    return phys_compressive_linear_eos(sim->sc.stiffness, sim->sc.rest_density, rho,
                                       sim->sc.clamp_pressure);
}

const scheme_ops scheme_graphics = {
    .name = "graphics",
    .id = SCHEME_GRAPHICS,
    .continuity = 0,
    .check_scene = graphics_check_scene,
    .check_kernels = graphics_check_kernels,
    .kernels = graphics_kernels,
    .setup = graphics_setup,
    .lattice_density = graphics_lattice_density,
    .density_of_pressure = NULL,
    .eos = graphics_eos,
    .wall_pressure = NULL,
    .volumes = graphics_volumes,
    .forces = graphics_forces,
    .continuity_kick = NULL,
    .cfl = graphics_cfl,
    .compressive_energy = graphics_compressive_energy, /* energy bound */
    .reads_density_mask = graphics_reads_density_mask,
};

/* model: what a scene runs, chosen once at init: the scheme and the integrator from their
 * tables, the passes (model.*), the kernels and the grid, the fields, the particle mass,
 * and the body forces of each step.
 *
 * Invariants:
 * - A field is registered only when a pass the scene runs needs it; the registration order
 *   (and so the snapshot's dataset order and the MPI record layout) depends only on the
 *   scene.
 * - Nothing here runs per pair: after init the step code tests only model.* switches and
 *   calls the scheme's and the integrator's hooks. */
#include "model.h"

#include <math.h>
#include <string.h>

#include "integrators/integrator.h"
#include "particles/build.h"
#include "physics/neighbours.h"
#include "schemes/scheme.h"

sph_status model_finalize_scene(scene *sc, sph_error *err)
{
    sph_status st = scene_finalize(sc, err);
    const scheme_ops *sch = scheme_for(sc->scheme);
    if (st == SPH_OK && sch)
        st = sch->check_scene(sc, err);
    return st;
}

sph_status model_choose(sph_sim *sim)
{
    const scene *sc = &sim->sc;
    sim_model *md = &sim->model;
    sim->scheme = scheme_for(sc->scheme);
    sim->integ = integrator_for(sc->integrator);
    if (!sim->scheme || !sim->integ)
        return err_set(&sim->err, SPH_ERR_INPUT, "%s: unknown scheme or integrator", sc->file);
    md->summation = !sim->scheme->continuity || sc->density == DENSITY_SUMMATION;
    md->continuity = !md->summation;
    md->walls = sc->wall_particles != WALLP_NONE && (sc->box_walls || sc->nobstacles > 0);
    md->adami = md->walls && sc->wall_particles == WALLP_ADAMI;
    md->kick = md->continuity && sim->integ->density_kick;
    md->xsph = sc->use_xsph && sc->xsph_eps > 0.0;
    md->internal_energy = sc->use_internal_energy;
    md->surface = sc->use_surface;
    if (!sim->scheme->setup(sim))
        return err_set(&sim->err, SPH_ERR_RUNTIME, "out of memory (scheme)");
    double g2 = 0.0;
    for (int k = 0; k < sc->dim; k++)
        g2 += sc->gravity[k] * sc->gravity[k];
    md->g = sqrt(g2);
    for (int k = 0; k < 3; k++)
        md->zhat[k] = md->g > 0 && k < sc->dim ? -sc->gravity[k] / md->g : 0.0;
    return SPH_OK;
}

void model_set_mass(sph_sim *sim)
{
    const scene *sc = &sim->sc;
    /* The integrated density needs no lattice normalisation: m = rho_0 s^dim keeps the
     * momentum equation's lattice moment free of the kernel's lattice-sum error. */
    if (sc->mass > 0)
        sim->model.mass0 = sc->mass;
    else if (sim->model.continuity)
        sim->model.mass0 = sc->rest_density * pow(sc->spacing, sc->dim);
    else
        sim->model.mass0 = build_lattice_mass(sim, sim->scheme->lattice_density(sc));
}

static int add_field(sph_sim *sim, int *slot, const char *name, const char *unit, fields_type t,
                     int ncomp, unsigned flags)
{
    *slot = fields_add(&sim->reg, name, unit, t, ncomp, flags);
    return *slot >= 0;
}

static int want_output(const scene *sc, const char *name)
{
    if (sc->nfields == 0)
        return 1;
    for (int i = 0; i < sc->nfields; i++)
        if (strcmp(sc->fields[i], name) == 0)
            return 1;
    return 0;
}

sph_status model_register_fields(sph_sim *sim)
{
    const scene *sc = &sim->sc;
    const int dim = sc->dim;
    const unsigned state = FIELD_SORT | FIELD_HALO | FIELD_OUTPUT | FIELD_RESTART;
    memset(&sim->f, 0xff, sizeof sim->f); /* every index -1 */
    /* Under the continuity equation the density is state: restart needs it. */
    const unsigned rho_state = sim->model.continuity ? FIELD_RESTART : 0;
    unsigned out_rho = want_output(sc, "density") ? FIELD_OUTPUT : 0;
    unsigned out_p = want_output(sc, "pressure") ? FIELD_OUTPUT : 0;
    unsigned out_a = (sc->nfields > 0 && want_output(sc, "acceleration")) ? FIELD_OUTPUT : 0;
    int ok = add_field(sim, &sim->f.pos, "position", "m", FIELD_F64, dim, state) &&
             add_field(sim, &sim->f.vel, "velocity", "m/s", FIELD_F64, dim, state) &&
             add_field(sim, &sim->f.mass, "mass", "kg", FIELD_F64, 1, state) &&
             add_field(sim, &sim->f.id, "id", "1", FIELD_I64, 1, state) &&
             add_field(sim, &sim->f.rho, "density", "kg/m^3", FIELD_F64, 1,
                       FIELD_SORT | FIELD_HALO | out_rho | rho_state) &&
             add_field(sim, &sim->f.p, "pressure", "Pa", FIELD_F64, 1,
                       FIELD_SORT | FIELD_HALO | out_p) &&
             add_field(sim, &sim->f.acc, "acceleration", "m/s^2", FIELD_F64, dim,
                       FIELD_SORT | out_a) &&
             add_field(sim, &sim->f.vol, "volume", "m^3", FIELD_F64, 1, FIELD_SORT) &&
             /* the scheme's per-particle pressure term (p V, or p / rho^2): its unit is the
              * scheme's */
             add_field(sim, &sim->f.pvol, "pressure_term", "-", FIELD_F64, 1, FIELD_SORT) &&
             add_field(sim, &sim->f.nmask, "neighbour_mask", "1", FIELD_I64, NBR_MASK_WORDS, 0);
    if (ok && sim->model.walls) /* always written: a reader must tell walls from fluid */
        ok = add_field(sim, &sim->f.wall, "boundary", "1", FIELD_U8, 1, state);
    if (ok && sim->model.continuity)
        ok = add_field(sim, &sim->f.drho, "density_rate", "kg/m^3/s", FIELD_F64, 1, FIELD_SORT);
    if (ok && sim->model.kick)
        ok = add_field(sim, &sim->f.drho_kick, "density_rate_kick", "kg/m^3/s^2", FIELD_F64, 1,
                       FIELD_SORT);
    if (ok && sim->model.internal_energy)
        ok = add_field(sim, &sim->f.e, "internal_energy", "J/kg", FIELD_F64, 1, state) &&
             add_field(sim, &sim->f.de, "internal_energy_rate", "W/kg", FIELD_F64, 1, FIELD_SORT);
    if (ok && sim->model.xsph)
        ok = add_field(sim, &sim->f.xsph, "xsph_sum", "m/s", FIELD_F64, dim, FIELD_SORT);
    if (ok && sim->model.surface) {
        unsigned oc = want_output(sc, "colour") ? FIELD_OUTPUT : 0;
        unsigned on = want_output(sc, "normal") ? FIELD_OUTPUT : 0;
        unsigned os = want_output(sc, "surface") ? FIELD_OUTPUT : 0;
        ok = add_field(sim, &sim->f.colour, "colour", "1", FIELD_F64, 1, FIELD_SORT | oc) &&
             add_field(sim, &sim->f.normal, "normal", "1/m", FIELD_F64, dim, FIELD_SORT | on) &&
             add_field(sim, &sim->f.surface, "surface", "1", FIELD_U8, 1, FIELD_SORT | os);
    }
    /* A diagnostic only when asked for by name: not part of "all fields". */
    if (ok && sc->nfields > 0 && want_output(sc, "neighbours"))
        ok = add_field(sim, &sim->f.nbr, "neighbours", "1", FIELD_I64, 1, FIELD_SORT | FIELD_OUTPUT);
    if (ok)
        ok = sim->integ->register_fields(sim);
    if (ok && sim->f.alpha >= 0 && !want_output(sc, "alpha"))
        sim->reg.f[sim->f.alpha].flags &= ~(unsigned)FIELD_OUTPUT;
    if (!ok)
        return err_set(&sim->err, SPH_ERR_RUNTIME, "cannot register particle fields (memory)");
    return SPH_OK;
}

sph_status model_setup_kernels(sph_sim *sim)
{
    const scene *sc = &sim->sc;
    sim_model *md = &sim->model;
    kernel_kind kind[4];
    sim->scheme->kernels(sc, kind);
    if (!kernel_setup(&md->kd, kind[0], sc->dim, sc->h) ||
        !kernel_setup(&md->kp, kind[1], sc->dim, sc->h) ||
        !kernel_setup(&md->kv, kind[2], sc->dim, sc->h) ||
        !kernel_setup(&md->kc, kind[3], sc->dim, sc->h))
        return err_set(&sim->err, SPH_ERR_INPUT, "%s: invalid kernel setup (h = %g)", sc->file, sc->h);
    md->support = md->kd.support;
    const kernel_t *ks[3] = {&md->kp, &md->kv, &md->kc};
    for (int i = 0; i < 3; i++)
        if ((i != 1 || sc->use_viscosity) && (i != 2 || sc->use_surface))
            if (ks[i]->support > md->support)
                md->support = ks[i]->support;
    sph_status st = sim->scheme->check_kernels ? sim->scheme->check_kernels(sc, &sim->err) : SPH_OK;
    if (st != SPH_OK)
        return st;
    int axis = sc->slab_axis - 1;
    if (sc->slab_axis == 0) { /* auto: the longest axis, the first of equals */
        axis = 0;
        for (int k = 1; k < sc->dim; k++)
            if (sc->domain.hi[k] - sc->domain.lo[k] > sc->domain.hi[axis] - sc->domain.lo[axis])
                axis = k;
    }
    if (axis >= sc->dim)
        return err_set(&sim->err, SPH_ERR_INPUT,
                       "%s: key 'decomposition.axis': axis %c does not exist in %dD", sc->file,
                       'x' + axis, sc->dim);
    sim->dc.slab_axis = axis;
    /* Wall particles lie outside the domain: the grid covers their layers too. */
    double glo[3], ghi[3];
    md->wall_layers = 0;
    if (md->walls)
        md->wall_layers = sc->wall_layers > 0 ? sc->wall_layers
                                               : (int)ceil(md->support / sc->spacing - 1e-9);
    for (int k = 0; k < 3; k++) {
        glo[k] = sc->domain.lo[k] - md->wall_layers * sc->spacing;
        ghi[k] = sc->domain.hi[k] + md->wall_layers * sc->spacing;
    }
    if (!cells_setup_axis(&sim->grid, sc->dim, glo, ghi, md->support, axis))
        return err_set(&sim->err, SPH_ERR_INPUT,
                       "%s: the domain cannot be gridded with cells of %g m (too many cells?)",
                       sc->file, md->support);
    return SPH_OK;
}

void model_body_forces(sph_sim *sim)
{
    const scene *sc = &sim->sc;
    for (int k = 0; k < 3; k++) {
        sim->model.fsched[k] = 0.0;
        for (int f = 0; f < sc->nforces; f++)
            if (sim->clock.time >= sc->forces[f].start && sim->clock.time < sc->forces[f].stop)
                sim->model.fsched[k] += sc->forces[f].accel[k];
        sim->model.fext[k] = sc->gravity[k] + sim->model.fsched[k];
    }
}


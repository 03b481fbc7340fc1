/* model: what a scene runs, chosen once at init: the scheme and the integrator from their
 * tables, the passes (model.*), the kernels and the grid, the fields, the particle mass,
 * and the body forces of each step.
 *
 * Invariants:
 * - A field is registered only when a pass the scene runs needs it; the registration order
 *   (and so the snapshot's dataset order and the MPI record layout) depends only on the
 *   scene.
 * - model_finalize_scene is every check `check` and `run` make before building anything:
 *   what `check` accepts, `run` accepts (up to the state at the start and the disk).
 * - Nothing here runs per pair: after init the step code tests only model.* switches and
 *   calls the scheme's and the integrator's hooks. */
#include "model.h"

#include <math.h>
#include <stdint.h>
#include <string.h>
#include <unistd.h>

#include "base/comm.h"
#include "integrators/integrator.h"
#include "measure/probes.h"
#include "particles/build.h"
#include "physics/neighbours.h"
#include "scene/files.h"
#include "schemes/scheme.h"
#include "scene/timefn.h"
#include "step/moving.h"

/* The kernels of each use (density, pressure, viscosity, colour) and the support of the
 * passes the scene runs: the largest support among the kernels it uses. 0 when a kernel
 * cannot be set up at the scene's h. */
static int scene_kernels(const scene *sc, const scheme_ops *sch, kernel_t k[4], double *support)
{
    kernel_kind kind[4];
    sch->kernels(sc, kind);
    for (int i = 0; i < 4; i++)
        if (!kernel_setup(&k[i], kind[i], sc->dim, sc->h))
            return 0;
    *support = k[0].support;
    for (int i = 1; i < 4; i++)
        if ((i != 2 || sc->use_viscosity) && (i != 3 || sc->use_surface))
            if (k[i].support > *support)
                *support = k[i].support;
    return 1;
}

/* decomposition.axis as an axis index; auto = the longest axis, the first of equals. */
static int scene_slab_axis(const scene *sc)
{
    if (sc->slab_axis != 0)
        return sc->slab_axis - 1;
    int axis = 0;
    for (int k = 1; k < sc->dim; k++)
        if (sc->domain.hi[k] - sc->domain.lo[k] > sc->domain.hi[axis] - sc->domain.lo[axis])
            axis = k;
    return axis;
}

static int scene_has_walls(const scene *sc)
{
    return sc->wall_particles != WALLP_NONE &&
           (sc->box_walls || sc->nobstacles > 0 || sc->nsolids > 0 /* shapes */);
}

/* Layers of wall particles: enough to fill one support unless boundary.layers says. */
static int scene_wall_layers(const scene *sc, double support)
{
    if (!scene_has_walls(sc))
        return 0;
    return sc->wall_layers > 0 ? sc->wall_layers : (int)ceil(support / sc->spacing - 1e-9);
}

/* Lattice points of a box at spacing sp, in double: the count of a bad scene may not fit
 * an integer. */
static double box_points(const scene *sc, const scene_box *b, double sp)
{
    double n = 1.0;
    for (int k = 0; k < sc->dim; k++)
        n *= floor((b->hi[k] - b->lo[k]) / sp + 1e-9);
    return n;
}

/* The particles a run can reach: blocks, walls, what the emitters and inlets add by
 * run.end_time (*emitted of them; an outlet's removals are not counted: an upper bound). */
static double scene_particle_estimate(const scene *sc, int layers, double *emitted)
{
    double n = 0.0;
    *emitted = 0.0;
    for (int b = 0; b < sc->nblocks; b++)
        n += box_points(sc, &sc->blocks[b].box,
                        sc->blocks[b].spacing > 0 ? sc->blocks[b].spacing : sc->spacing);
    for (int o = 0; o < sc->nobstacles && scene_has_walls(sc); o++)
        n += box_points(sc, &sc->obstacles[o], sc->spacing);
    if (sc->box_walls && layers > 0) {
        double in = 1.0, all = 1.0;
        for (int k = 0; k < sc->dim; k++) {
            double c = floor((sc->domain.hi[k] - sc->domain.lo[k]) / sc->spacing + 1e-9);
            in *= c;
            all *= c + 2.0 * layers;
        }
        n += all - in;
    }
    for (int e = 0; e < sc->nemitters; e++) {
        const scene_emitter *em = &sc->emitters[e];
        double t1 = em->stop >= 0 && em->stop < sc->t_end ? em->stop : sc->t_end;
        if (t1 > em->start)
            *emitted += floor(em->rate * (t1 - em->start));
    }
    for (int q = 0; q < sc->ninlets; q++) { /* every layer an inlet lets in by the end */
        const scene_inlet *in = &sc->inlets[q];
        const double sp = in->spacing > 0 ? in->spacing : sc->spacing;
        const int axis = scene_inlet_axis(in, sc->dim);
        const double u = fabs(in->velocity[axis]);
        double across = 1.0;
        for (int k = 0; k < sc->dim; k++)
            if (k != axis)
                across *= floor((in->box.hi[k] - in->box.lo[k]) / sp + 1e-9);
        const double t1 = in->stop >= 0 && in->stop < sc->t_end ? in->stop : sc->t_end;
        if (t1 >= in->start)
            *emitted += across * (floor((t1 - in->start) * u / sp) + 1.0);
    }
    n += scene_files_count(sc); /* fluid.files */
    return n + *emitted;
}

/* The grid's extent along axis a as model_setup_kernels makes it: the domain and its wall
 * layers on both sides (none on a periodic axis, whose images pad it instead), by the same
 * expression, so that the check's cells are the run's. */
static double grid_axis_length(const scene *sc, int a, int layers)
{
    const int wl = sc->periodic[a] ? 0 : layers;
    return (sc->domain.hi[a] + wl * sc->spacing) - (sc->domain.lo[a] - wl * sc->spacing);
}

/* The bytes a particle needs at least (check_costs): position, velocity, acceleration, the
 * scalar fields every scheme has, the neighbour mask at the width the run chooses
 * (model_register_fields: the density pass's words with a summed density, the force pass's
 * words for the continuity kick from the cells' edges, nbr_mask_words_for, or one word), the
 * continuity's rates, the permutation scratch (the widest sorted element, the position) and
 * the grid's per-particle arrays. The grid's edges are cells_setup_periodic's over the
 * domain and the wall layers, as model_setup_kernels makes them. */
static double particle_bytes(const scene *sc, const scheme_ops *sch, double support, int layers)
{
    const integrator_ops *in = integrator_for(sc->integrator);
    const int summation = !sch->continuity || sc->density == DENSITY_SUMMATION;
    const int kick = !summation && in && in->density_kick;
    /* a scheme that may skip the density mask (reads_density_mask) counts one word: this
     * is the least a particle needs */
    int words = summation && !sch->reads_density_mask ? NBR_MASK_WORDS : 1;
    if (kick) {
        double size[3] = {1.0, 1.0, 1.0};
        for (int a = 0; a < sc->dim; a++) {
            const double len = grid_axis_length(sc, a, layers);
            const double nc = fmax(1.0, floor(len * CELLS_REACH / support));
            size[a] = len / nc;
        }
        words = nbr_mask_words_for(sc->dim, size, sc->spacing);
    }
    return 3.0 * sc->dim * sizeof(double) + 6.0 * sizeof(double) +
           (double)words * sizeof(int64_t) + (summation ? 0.0 : kick ? 2.0 : 1.0) * sizeof(double) +
           sc->dim * sizeof(double) + 3.0 * sizeof(uint32_t);
}

double model_check_bytes_per_particle(const scene *sc)
{
    const scheme_ops *sch = scheme_for(sc->scheme);
    kernel_t k[4];
    double support = 0.0;
    if (!sch || !scene_kernels(sc, sch, k, &support) || !(support > 0.0))
        return 0.0;
    return particle_bytes(sc, sch, support, scene_wall_layers(sc, support));
}

/* The limits that need the kernels' support: the support against the domain, the
 * decomposition axis against the dimension, the cells of the grid, and the memory the
 * particles and cells need against this machine's (estimated from the counts, before any
 * allocation). Messages name the key that sets the value (scene_fail_key). */
static sph_status check_costs(const scene *sc, const scheme_ops *sch, int plan_ranks,
                              int plan_node_ranks, sph_error *err)
{
    const char *hkey = scene_h_key(sc);
    kernel_t k[4];
    double support = 0.0;
    if (!scene_kernels(sc, sch, k, &support))
        return scene_fail_key(sc, hkey, err, "no kernel can be set up with h = %g m", sc->h);
    double ext = 0.0;
    for (int a = 0; a < sc->dim; a++)
        if (sc->domain.hi[a] - sc->domain.lo[a] > ext)
            ext = sc->domain.hi[a] - sc->domain.lo[a];
    if (!(support <= ext))
        return scene_fail_key(sc, hkey, err,
                              "the kernel support %g m (h = %g m) exceeds the domain's largest "
                              "extent %g m",
                              support, sc->h, ext);
    const int axis = scene_slab_axis(sc);
    if (axis >= sc->dim)
        return scene_fail_key(sc, "decomposition.axis", err, "axis %c does not exist in %dD",
                              'x' + axis, sc->dim);
    /* The grid as cells_setup_axis makes it, over the domain and its wall layers. */
    const int layers = scene_wall_layers(sc, support);
    double cells = 1.0;
    for (int a = 0; a < sc->dim; a++) {
        /* A periodic axis: no wall layers; a period of 2 supports at least, so that the
         * images of its two faces never overlap; its image pads. */
        const double period = sc->domain.hi[a] - sc->domain.lo[a];
        if (sc->periodic[a] && !(floor(period * CELLS_REACH / support) >= 2 * CELLS_REACH))
            return scene_fail_key(sc, "domain.periodic", err,
                                  "the period along %c, %g m, is shorter than 2 kernel "
                                  "supports (2 x %g m, h = %g m): the limit",
                                  'x' + a, period, support, sc->h);
        const double len = grid_axis_length(sc, a, layers);
        double nc = floor(len * CELLS_REACH / support) + (sc->periodic[a] ? 2 * CELLS_REACH : 0);
        if (nc > (double)(1 << 20))
            return scene_fail_key(sc, hkey, err,
                                  "the grid would have %.3g cells along %c (support %g m); "
                                  "the limit is %d",
                                  nc, 'x' + a, support, 1 << 20);
        cells *= nc < 1.0 ? 1.0 : nc;
    }
    if (cells >= (double)UINT32_MAX)
        return scene_fail_key(sc, hkey, err,
                              "the grid would have %.3g cells (support %g m); the limit is %.3g",
                              cells, support, (double)UINT32_MAX);
    double emitted;
    const double n = scene_particle_estimate(sc, layers, &emitted);
    const char *nkey = emitted > 0.5 * n ? "fluid.emitters" : "fluid.spacing";
    if (n >= (double)UINT32_MAX)
        return scene_fail_key(sc, nkey, err,
                              "the run would hold %.3g particles; the limit is %.3g", n,
                              (double)UINT32_MAX);
    const double per = particle_bytes(sc, sch, support, layers);
    /* Under MPI (or a plan: sph_sim_plan_ranks) a rank holds its slab and the halo layers on
     * both sides of it (its grid window: particles/cells.h), and a node holds the most ranks
     * any node holds; the share assumes the particles spread evenly over the layers. A slab
     * needs CELLS_REACH layers at least, as the decomposition does (particles/decomp.c). */
    const int ranks = plan_ranks > 0 ? plan_ranks : comm_size();
    const int per_node = plan_ranks > 0 ? plan_node_ranks : comm_node_ranks();
    double share = 1.0;
    if (ranks > 1) {
        /* the slab axis's layers as model_setup_kernels grids it */
        const double len = grid_axis_length(sc, axis, layers);
        const double nl = fmax(1.0, floor(len * CELLS_REACH / support));
        if ((double)ranks * CELLS_REACH > nl)
            return scene_fail_key(sc, "decomposition.axis", err,
                                  "%d ranks need at least %d cell layers along %c, the grid has "
                                  "%.0f (cells of %g m); use fewer ranks or a larger domain",
                                  ranks, ranks * CELLS_REACH, 'x' + axis, nl,
                                  support / CELLS_REACH);
        share = fmin(1.0, (ceil(nl / ranks) + 2.0 * CELLS_REACH) / nl);
    }
    const double node_share = fmin(1.0, share * per_node);
    const double bytes = (n * per + cells * sizeof(uint32_t)) * node_share;
    const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGESIZE);
    const double avail = pages > 0 && page > 0 ? (double)pages * (double)page : INFINITY;
    const char *key = n * per >= cells * sizeof(uint32_t) ? nkey : hkey;
    if (bytes > avail && ranks == 1)
        return scene_fail_key(sc, key, err,
                              "the run needs at least %.3g GB (%.3g particles of %.0f bytes, "
                              "%.3g cells); this machine has %.3g GB",
                              bytes / 1e9, n, per, cells, avail / 1e9);
    if (bytes > avail)
        return scene_fail_key(sc, key, err,
                              "the run needs at least %.3g GB a node (%.3g particles of %.0f "
                              "bytes, %.3g cells, over %d ranks, %d on a node); this node has "
                              "%.3g GB",
                              bytes / 1e9, n, per, cells, ranks, per_node, avail / 1e9);
    return SPH_OK;
}

sph_status model_finalize_scene(scene *sc, int plan_ranks, int plan_node_ranks, sph_error *err)
{
    sph_status st = scene_finalize(sc, err);
    const scheme_ops *sch = scheme_for(sc->scheme);
    if (st == SPH_OK && sch)
        st = sch->check_scene(sc, err);
    if (st == SPH_OK && sch)
        st = check_costs(sc, sch, plan_ranks, plan_node_ranks, err);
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
    md->walls = scene_has_walls(sc);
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
    /* Which domain faces are open: the top (walls.open_top: the face gravity points away
     * from) and the outlets. */
    for (int k = 0; k < 3; k++) {
        md->face_open[k][0] = sc->box_open_top && md->zhat[k] < -0.5;
        md->face_open[k][1] = sc->box_open_top && md->zhat[k] > 0.5;
    }
    for (int o = 0; o < sc->noutlets; o++)
        md->face_open[sc->outlets[o].face / 2][sc->outlets[o].face % 2] = 2;
    for (int k = 0; k < sc->dim; k++)
        if (sc->periodic[k])
            md->face_open[k][0] = md->face_open[k][1] = 3;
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
             /* the density pass's mask (summation, when the force pass reads it), the force
              * pass's words for the continuity kick (physics/neighbours.h), or one unused
              * word */
             (sim->mask_words =
                  sim->model.summation && scheme_reads_density_mask(sim->scheme, sim) ? NBR_MASK_WORDS
                  : sim->model.summation ? 1
                  : sim->model.kick    ? nbr_mask_words_for(dim, sim->grid.size, sc->spacing)
                                       : 1) > 0 &&
             add_field(sim, &sim->f.nmask, "neighbour_mask", "1", FIELD_I64, sim->mask_words, 0);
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
    /* the walls' no-slip velocity for the laminar viscosity (Adami), from the fluid's */
    if (ok && sim->model.adami && sc->use_viscosity && sc->laminar_nu > 0.0)
        ok = add_field(sim, &sim->f.vwall, "wall_velocity", "m/s", FIELD_F64, dim,
                       FIELD_SORT | FIELD_HALO);
    /* the renormalised density gradient (halo: the pair term reads both) and the shift */
    if (ok && sim->model.continuity && sc->diffusion == DIFFUSION_ANTUONO && sc->delta > 0.0)
        ok = add_field(sim, &sim->f.rho_grad, "density_gradient", "kg/m^4", FIELD_F64, dim,
                       FIELD_HALO);
    if (ok && sc->shifting != SHIFTING_NONE)
        ok = add_field(sim, &sim->f.shift, "shift", "m", FIELD_F64, dim, 0) &&
             add_field(sim, &sim->f.shift_normal, "shift_normal", "1", FIELD_F64, dim, 0) &&
             add_field(sim, &sim->f.shift_lambda, "shift_lambda", "1", FIELD_F64, 1, FIELD_HALO);
    /* the local shift speed, and the transport velocity's background-pressure acceleration
     * (halo: the A term reads both ends of a pair); both live within one step */
    if (ok && sc->shifting != SHIFTING_NONE && sc->shift_speed == SHIFT_SPEED_LOCAL)
        ok = add_field(sim, &sim->f.shift_speed, "shift_speed", "m/s", FIELD_F64, 1, 0);
    if (ok && sc->transport_velocity)
        ok = add_field(sim, &sim->f.tvf_accel, "transport_acceleration", "m/s^2", FIELD_F64, dim,
                       FIELD_HALO);
    /* the tension limit's clamp region (halo: the band reads its neighbours' surface flag) */
    if (ok && sc->clamp_pressure && sc->clamp_region != CLAMP_REGION_ALL)
        ok = add_field(sim, &sim->f.clamp_surface, "clamp_surface", "1", FIELD_U8, 1,
                       FIELD_HALO) &&
             add_field(sim, &sim->f.clamp_band, "clamp_band", "1", FIELD_U8, 1, 0);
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
    if (ok) /* motion: the moving bodies' built positions (step/moving) */
        ok = moving_register_fields(sim);
    if (ok)
        ok = sim->integ->register_fields(sim);
    if (ok && probes_register_fields(sim) != SPH_OK) /* the probes' fields, when any */
        return SPH_ERR_RUNTIME;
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
    kernel_t k[4];
    /* model_finalize_scene has checked the kernels, the axis and the grid (so `check`
     * says what `run` would); a failure here is a scene changed since. */
    if (!scene_kernels(sc, sim->scheme, k, &md->support))
        return err_set(&sim->err, SPH_ERR_INPUT, "%s: invalid kernel setup (h = %g)", sc->file, sc->h);
    md->kd = k[0];
    md->kp = k[1];
    md->kv = k[2];
    md->kc = k[3];
    sph_status st = sim->scheme->check_kernels ? sim->scheme->check_kernels(sc, &sim->err) : SPH_OK;
    if (st != SPH_OK)
        return st;
    const int axis = scene_slab_axis(sc);
    if (axis >= sc->dim)
        return scene_fail_key(sc, "decomposition.axis", &sim->err,
                              "axis %c does not exist in %dD", 'x' + axis, sc->dim);
    sim->dc.slab_axis = axis;
    /* Wall particles lie outside the domain: the grid covers their layers too. */
    double glo[3], ghi[3];
    md->wall_layers = md->walls ? scene_wall_layers(sc, md->support) : 0;
    for (int j = 0; j < 3; j++) {
        /* a periodic axis: no wall layers, the images' pads instead (cells_setup_periodic) */
        const int wl = sc->periodic[j] ? 0 : md->wall_layers;
        glo[j] = sc->domain.lo[j] - wl * sc->spacing;
        ghi[j] = sc->domain.hi[j] + wl * sc->spacing;
    }
    if (!cells_setup_periodic(&sim->grid, sc->dim, glo, ghi, md->support, axis, sc->periodic))
        return err_set(&sim->err, SPH_ERR_INPUT,
                       "%s: the domain cannot be gridded with cells of %g m (too many cells?)",
                       sc->file, md->support);
    return SPH_OK;
}

/* The time function of a scheduled force at t (its window checked by the caller). */
static double force_factor(const scene_force *f, double t)
{
    return timefn_value(f->kind, f->frequency, f->phase, f->ramp_time, t - f->start);
}

void model_body_forces(sph_sim *sim)
{
    const scene *sc = &sim->sc;
    const double t = sim->clock.time;
    for (int k = 0; k < 3; k++)
        sim->model.fsched[k] = 0.0;
    for (int f = 0; f < sc->nforces; f++)
        if (t >= sc->forces[f].start && t < sc->forces[f].stop) {
            const double c = force_factor(&sc->forces[f], t);
            for (int k = 0; k < 3; k++)
                sim->model.fsched[k] += c * sc->forces[f].accel[k];
        }
    for (int k = 0; k < 3; k++)
        sim->model.fext[k] = sc->gravity[k] + sim->model.fsched[k];
}


/* sim: the sph_sim handle: scene loading, building particles and passes, the step loop with
 * its observation (energy, checks, log, snapshots) and restart.
 *
 * Invariants:
 * - The passes and fields are chosen once in sph_sim_init from the scene; step code tests
 *   only the sim->pass switches.
 * - A step is: emit -> integrate (rates inside: sort, density, EOS, forces) -> walls ->
 *   checks -> observe. Every particle sum goes through sim_sum, so logs and snapshots are
 *   bit-identical for any thread count.
 * - A snapshot holds all state needed to continue bit-identically (RESTART fields plus the
 *   counters written as attributes); restart reads them back and continues the same loop. */
#include "sim_internal.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>

#include <gsl/gsl_rng.h>

#include "boundary.h"
#include "base/comm.h"
#include "decomp.h"
#include "integrate.h"
#include "physics.h"

double sim_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

const char *sph_version(void) { return SPH_VERSION_STRING; }

/* Sum over every rank's x[0..n) that does not depend on the grouping: each value is scaled
 * by a power of two (exact) so the largest magnitude anywhere is about 2^70, truncated to a
 * 128-bit integer and summed exactly. Values below 2^-70 of the largest lose their low bits;
 * the result is otherwise the correctly rounded sum, identical for any thread and rank
 * count. */
double sim_sum(const double *x, size_t n)
{
    double amax = 0.0;
    int nonfinite = 0;
#pragma omp parallel for reduction(max : amax) reduction(| : nonfinite) schedule(static) if(n >= SPH_PAR_MIN)
    for (size_t i = 0; i < n; i++) {
        double a = fabs(x[i]);
        if (!isfinite(x[i]))
            nonfinite |= x[i] != x[i] ? 2 : 1;
        else if (a > amax)
            amax = a;
    }
    nonfinite = (int)comm_max_d((double)nonfinite);
    if (nonfinite)
        return (nonfinite & 2) ? NAN : INFINITY;
    amax = comm_max_d(amax);
    if (amax == 0.0)
        return 0.0;
    int e;
    frexp(amax, &e);
    const double up = ldexp(1.0, 70 - e);
    __int128 total = 0;
#pragma omp parallel if(n >= SPH_PAR_MIN)
    {
        __int128 part = 0;
#pragma omp for schedule(static) nowait
        for (size_t i = 0; i < n; i++)
            part += (__int128)(x[i] * up);
#pragma omp critical(sim_sum_total)
        total += part; /* integer addition: the order does not matter */
    }
    int64_t mine[2] = {(int64_t)(total >> 64), (int64_t)(uint64_t)total}, *all = mine;
    const int P = comm_size();
    int64_t stackbuf[64];
    if (P > 1) {
        all = P <= 32 ? stackbuf : malloc(sizeof *all * 2 * (size_t)P);
        if (!all)
            return NAN; /* cannot happen in practice; NaN makes the failure visible */
        comm_allgather_l(mine, 2, all);
        total = 0;
        for (int r = 0; r < P; r++)
            total += (__int128)(((unsigned __int128)(uint64_t)all[2 * r] << 64) |
                                (uint64_t)all[2 * r + 1]);
        if (all != stackbuf)
            free(all);
    }
    return (double)total / up;
}

double sim_particle_energy(const sph_sim *sim, size_t i, const double *v)
{
    const int dim = sim->sc.dim;
    const double *x = (const double *)sim->reg.f[sim->f_pos].data + i * (size_t)dim;
    const double m = ((const double *)sim->reg.f[sim->f_mass].data)[i];
    double h = 0.0, vv = 0.0;
    for (int k = 0; k < dim; k++) {
        h += (x[k] - sim->sc.floor_point[k]) * sim->zhat[k];
        vv += v[k] * v[k];
    }
    return m * sim->g * h + 0.5 * m * vv;
}

/* ---------------------------------------------------------------- handle and scene */

sph_status sph_sim_create(sph_sim **out)
{
    sph_sim *s = calloc(1, sizeof *s);
    *out = s;
    if (!s)
        return SPH_ERR_RUNTIME;
    fields_init(&s->reg);
    comm_init();
    s->nranks = 1; /* until sph_sim_init sets up the decomposition */
    s->rank = comm_rank();
    return SPH_OK;
}

void sph_sim_destroy(sph_sim *sim)
{
    if (!sim)
        return;
    io_energy_close(&sim->log);
    io_series_free(&sim->series);
    cells_free(&sim->grid);
    fields_free(&sim->reg);
    if (sim->scene_loaded)
        scene_free(&sim->sc);
    free(sim->resolved);
    free(sim->plain);
    free(sim->bounds);
    free(sim);
}

const char *sph_sim_error(const sph_sim *sim) { return sim ? sim->err.msg : "no handle"; }

static sph_status sim_after_load(sph_sim *sim, sph_status st)
{
    if (st == SPH_OK)
        sim->scene_loaded = 1;
    return st;
}

sph_status sph_sim_load_scene_file(sph_sim *sim, const char *path)
{
    if (sim->scene_loaded)
        scene_free(&sim->sc);
    sim->scene_loaded = 0;
    return sim_after_load(sim, scene_load_file(&sim->sc, path, &sim->err));
}

sph_status sph_sim_load_scene_text(sph_sim *sim, const char *text, const char *name)
{
    if (sim->scene_loaded)
        scene_free(&sim->sc);
    sim->scene_loaded = 0;
    return sim_after_load(sim, scene_parse(&sim->sc, text, name, &sim->err));
}

sph_status sph_sim_load_default_scene(sph_sim *sim)
{
    return sph_sim_load_scene_text(sim, scene_default_text(), "<built-in dam_break_3d.yaml>");
}

sph_status sph_sim_set(sph_sim *sim, const char *key, const char *value)
{
    if (!sim->scene_loaded)
        return err_set(&sim->err, SPH_ERR_INPUT, "--set %s: no scene loaded", key);
    if (sim->initialised)
        return err_set(&sim->err, SPH_ERR_INPUT, "--set %s: the simulation already started", key);
    return scene_set(&sim->sc, key, value, &sim->err);
}

sph_status sph_sim_resolved_scene(sph_sim *sim, const char **yaml)
{
    if (!sim->scene_loaded)
        return err_set(&sim->err, SPH_ERR_INPUT, "no scene loaded");
    sph_status st = scene_finalize(&sim->sc, &sim->err);
    if (st != SPH_OK)
        return st;
    free(sim->resolved);
    free(sim->plain);
    sim->plain = NULL;
    sim->resolved = scene_dump(&sim->sc);
    if (!sim->resolved)
        return err_set(&sim->err, SPH_ERR_RUNTIME, "out of memory writing the resolved scene");
    *yaml = sim->resolved;
    return SPH_OK;
}

const char *sph_sim_scene_name(const sph_sim *sim) { return sim->scene_loaded ? sim->sc.name : ""; }

/* ---------------------------------------------------------------- building the state */

static int add_field(sph_sim *sim, int *slot, const char *name, const char *unit, fields_type t,
                     int ncomp, unsigned flags)
{
    *slot = fields_add(&sim->reg, name, unit, t, ncomp, flags);
    return *slot >= 0;
}

/* The particle mass at fluid.spacing when the scene does not give one: the summation density
 * of an infinite lattice at that spacing then equals `density` exactly (fluid.mass_density,
 * or rho_0 under wcsph, whose Tait EOS would turn a lattice-sum error into pressure). */
static double lattice_mass(const sph_sim *sim, double density)
{
    const int dim = sim->sc.dim;
    const double sp = sim->sc.spacing;
    const int reach = (int)ceil(sim->kd.support / sp) + 1;
    double sum = 0.0;
    for (int a = -reach; a <= reach; a++)
        for (int b = -reach; b <= reach; b++)
            for (int c = (dim == 3 ? -reach : 0); c <= (dim == 3 ? reach : 0); c++) {
                double r2 = sp * sp * (double)(a * a + b * b + c * c);
                sum += kernel_w(&sim->kd, r2);
            }
    return density / sum;
}

static size_t lattice_count(const scene_box *b, double sp, int dim, long *nper)
{
    size_t total = 1;
    for (int k = 0; k < 3; k++) {
        long c = k < dim ? (long)floor((b->hi[k] - b->lo[k]) / sp + 1e-9) : 1;
        if (c < 1)
            c = k < dim ? 0 : 1;
        nper[k] = c;
        total *= (size_t)c;
    }
    return total;
}

/* Lattice point `idx` of a box (x fastest), at cell centres lo + (i + 1/2) sp. */
static void lattice_point(const scene_box *b, double sp, int dim, const long *nper, size_t idx,
                          double *x)
{
    for (int k = 0; k < dim; k++) {
        long i = (long)(idx % (size_t)nper[k]);
        idx /= (size_t)nper[k];
        x[k] = b->lo[k] + ((double)i + 0.5) * sp;
    }
}

/* Appends particles; positions and velocities given, ids sequential from next_id. */
static sph_status append_particle(sph_sim *sim, const double *x, const double *v, double m)
{
    fields_registry *r = &sim->reg;
    size_t i = r->n;
    if (!fields_resize(r, i + 1))
        return err_set(&sim->err, SPH_ERR_RUNTIME, "out of memory adding particle %zu", i);
    const int dim = sim->sc.dim;
    double *px = fields_data(r, sim->f_pos), *pv = fields_data(r, sim->f_vel);
    for (int k = 0; k < dim; k++) {
        px[i * (size_t)dim + k] = x[k];
        pv[i * (size_t)dim + k] = v[k];
    }
    ((double *)fields_data(r, sim->f_mass))[i] = m;
    ((int64_t *)fields_data(r, sim->f_id))[i] = sim->next_id++;
    if (sim->f_alpha >= 0)
        ((double *)fields_data(r, sim->f_alpha))[i] = 1.0;
    if (sim->pass.continuity) /* the integrated density starts at rest */
        ((double *)fields_data(r, sim->f_rho))[i] = sim->sc.rest_density;
    if (sim->f_wall >= 0)
        ((uint8_t *)fields_data(r, sim->f_wall))[i] = 0;
    return SPH_OK;
}

static int in_obstacle(const scene *sc, const double *x)
{
    for (int o = 0; o < sc->nobstacles; o++) {
        int in = 1;
        for (int k = 0; k < sc->dim; k++)
            in &= x[k] > sc->obstacles[o].lo[k] && x[k] < sc->obstacles[o].hi[k];
        if (in)
            return 1;
    }
    return 0;
}

/* scheme.hydrostatic_start: the last particle's density is that of a column at rest whose
 * free surface is the block's top (against gravity): p = rho_0 |g| depth, inverted through
 * the Tait EOS, so the start needs no settling. */
static void hydrostatic_density(sph_sim *sim, const scene_block *b, const double *x)
{
    double depth = 0.0;
    for (int k = 0; k < sim->sc.dim; k++) {
        double top = sim->zhat[k] > 0.0 ? b->box.hi[k] : b->box.lo[k];
        depth += (top - x[k]) * sim->zhat[k];
    }
    double p = sim->sc.rest_density * sim->g * (depth > 0.0 ? depth : 0.0);
    ((double *)fields_data(&sim->reg, sim->f_rho))[sim->reg.n - 1] =
        phys_tait_density(sim->tait_b, sim->sc.rest_density, sim->sc.eos_gamma, p);
}

/* Wall particles (boundary.particles): `wall_layers` layers on every walled face of the
 * domain, just outside it, on the fluid lattice continued (lo - (l + 1/2) s, hi + (l + 1/2) s;
 * edges and corners filled), then the obstacles' lattice points. At rest, mass of a fluid
 * particle, density rho_0. */
static sph_status fill_walls(sph_sim *sim)
{
    if (!sim->pass.walls)
        return SPH_OK;
    const scene *sc = &sim->sc;
    const int dim = sc->dim, L = sim->wall_layers;
    const double sp = sc->spacing, zero[3] = {0, 0, 0};
    sph_status st = SPH_OK;
    if (sc->box_walls) {
        /* Per axis: L outside points below, the interior lattice, L outside points above
         * (none above the open top). */
        long cnt[3] = {1, 1, 1}, nin[3] = {0, 0, 0}, nlo[3] = {0, 0, 0}, idx[3] = {0, 0, 0};
        for (int k = 0; k < dim; k++) {
            int open_hi = sc->box_open_top && sim->zhat[k] > 0.5;
            int open_lo = sc->box_open_top && sim->zhat[k] < -0.5;
            nin[k] = (long)floor((sc->domain.hi[k] - sc->domain.lo[k]) / sp + 1e-9);
            nlo[k] = open_lo ? 0 : L;
            cnt[k] = nlo[k] + nin[k] + (open_hi ? 0 : L);
        }
        for (idx[2] = 0; idx[2] < cnt[2] && st == SPH_OK; idx[2]++)
            for (idx[1] = 0; idx[1] < cnt[1] && st == SPH_OK; idx[1]++)
                for (idx[0] = 0; idx[0] < cnt[0] && st == SPH_OK; idx[0]++) {
                    double x[3] = {0, 0, 0};
                    int outside = 0;
                    for (int k = 0; k < dim; k++) {
                        long i = idx[k] - nlo[k];
                        if (i < 0) {
                            x[k] = sc->domain.lo[k] + ((double)i + 0.5) * sp;
                            outside = 1;
                        } else if (i >= nin[k]) {
                            x[k] = sc->domain.hi[k] + ((double)(i - nin[k]) + 0.5) * sp;
                            outside = 1;
                        } else
                            x[k] = sc->domain.lo[k] + ((double)i + 0.5) * sp;
                    }
                    if (!outside)
                        continue;
                    if ((st = append_particle(sim, x, zero, sim->mass0)) == SPH_OK)
                        ((uint8_t *)fields_data(&sim->reg, sim->f_wall))[sim->reg.n - 1] = 1;
                }
    }
    for (int o = 0; o < sc->nobstacles && st == SPH_OK; o++) {
        long nper[3];
        size_t n = lattice_count(&sc->obstacles[o], sp, dim, nper);
        for (size_t q = 0; q < n && st == SPH_OK; q++) {
            double x[3] = {0, 0, 0};
            lattice_point(&sc->obstacles[o], sp, dim, nper, q, x);
            if ((st = append_particle(sim, x, zero, sim->mass0)) == SPH_OK)
                ((uint8_t *)fields_data(&sim->reg, sim->f_wall))[sim->reg.n - 1] = 1;
        }
    }
    return st;
}

static sph_status fill_blocks(sph_sim *sim)
{
    const scene *sc = &sim->sc;
    gsl_rng *rng = NULL;
    if (sc->jitter > 0.0) {
        rng = gsl_rng_alloc(gsl_rng_mt19937);
        if (!rng)
            return err_set(&sim->err, SPH_ERR_RUNTIME, "out of memory (rng)");
        gsl_rng_set(rng, sc->seed);
    }
    sph_status st = SPH_OK;
    for (int bi = 0; bi < sc->nblocks && st == SPH_OK; bi++) {
        const scene_block *b = &sc->blocks[bi];
        double sp = b->spacing > 0 ? b->spacing : sc->spacing;
        long nper[3];
        size_t cnt = lattice_count(&b->box, sp, sc->dim, nper);
        double m = sim->mass0 * pow(sp / sc->spacing, sc->dim);
        if (!fields_reserve(&sim->reg, sim->reg.n + cnt)) {
            st = err_set(&sim->err, SPH_ERR_RUNTIME, "out of memory for %zu particles of block %d",
                         cnt, bi);
            break;
        }
        for (size_t q = 0; q < cnt && st == SPH_OK; q++) {
            double x[3] = {0, 0, 0};
            lattice_point(&b->box, sp, sc->dim, nper, q, x);
            if (rng)
                for (int k = 0; k < sc->dim; k++)
                    x[k] += sc->jitter * sp * (2.0 * gsl_rng_uniform(rng) - 1.0);
            if (in_obstacle(sc, x))
                continue;
            st = append_particle(sim, x, b->velocity, m);
            if (st == SPH_OK && sc->hydrostatic_start)
                hydrostatic_density(sim, b, x);
        }
    }
    if (rng)
        gsl_rng_free(rng);
    return st;
}

/* Emitters add particles on their lattice, cycling through it, so that the total emitted by
 * time t is floor(rate (t - start)). Ids continue from next_id in emitter order. */
static sph_status emit(sph_sim *sim, double t)
{
    const scene *sc = &sim->sc;
    for (int e = 0; e < sc->nemitters; e++) {
        const scene_emitter *em = &sc->emitters[e];
        if (t < em->start)
            continue;
        double tt = (em->stop >= 0 && t > em->stop) ? em->stop : t;
        int64_t target = (int64_t)floor(em->rate * (tt - em->start));
        if (target <= sim->emitted[e])
            continue;
        double sp = em->spacing > 0 ? em->spacing : sc->spacing;
        long nper[3];
        size_t cnt = lattice_count(&em->box, sp, sc->dim, nper);
        if (cnt == 0)
            return err_set(&sim->err, SPH_ERR_INPUT, "emitter %d: its box holds no lattice point", e);
        double m = sim->mass0 * pow(sp / sc->spacing, sc->dim);
        for (int64_t k = sim->emitted[e]; k < target; k++) {
            double x[3] = {0, 0, 0};
            lattice_point(&em->box, sp, sc->dim, nper, (size_t)k % cnt, x);
            if (!decomp_owns(sim, x)) { /* another rank's: it takes the same id */
                sim->next_id++;
                continue;
            }
            sph_status st = append_particle(sim, x, em->velocity, m);
            if (st != SPH_OK)
                return st;
        }
        sim->emitted[e] = target;
    }
    return SPH_OK;
}

static void update_external(sph_sim *sim)
{
    const scene *sc = &sim->sc;
    for (int k = 0; k < 3; k++) {
        sim->fsched[k] = 0.0;
        for (int f = 0; f < sc->nforces; f++)
            if (sim->time >= sc->forces[f].start && sim->time < sc->forces[f].stop)
                sim->fsched[k] += sc->forces[f].accel[k];
        sim->fext[k] = sc->gravity[k] + sim->fsched[k];
    }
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

static sph_status register_fields(sph_sim *sim)
{
    const scene *sc = &sim->sc;
    const int dim = sc->dim;
    const unsigned state = FIELD_SORT | FIELD_HALO | FIELD_OUTPUT | FIELD_RESTART;
    sim->f_pos = sim->f_vel = sim->f_mass = sim->f_id = sim->f_rho = sim->f_p = sim->f_acc = -1;
    sim->f_e = sim->f_de = sim->f_alpha = sim->f_colour = sim->f_normal = sim->f_surface = -1;
    sim->f_xsph = sim->f_vhalf = sim->f_x0 = sim->f_v0 = sim->f_kx = sim->f_kv = -1;
    sim->f_budget = sim->f_nbr = -1;
    sim->f_wall = sim->f_drho = sim->f_rho0 = sim->f_krho = sim->f_drho_kick = -1;
    /* Under the continuity equation the density is state: restart needs it. */
    const unsigned rho_state = sim->pass.continuity ? FIELD_RESTART : 0;
    unsigned out_rho = want_output(sc, "density") ? FIELD_OUTPUT : 0;
    unsigned out_p = want_output(sc, "pressure") ? FIELD_OUTPUT : 0;
    unsigned out_a = (sc->nfields > 0 && want_output(sc, "acceleration")) ? FIELD_OUTPUT : 0;
    int ok = add_field(sim, &sim->f_pos, "position", "m", FIELD_F64, dim, state) &&
             add_field(sim, &sim->f_vel, "velocity", "m/s", FIELD_F64, dim, state) &&
             add_field(sim, &sim->f_mass, "mass", "kg", FIELD_F64, 1, state) &&
             add_field(sim, &sim->f_id, "id", "1", FIELD_I64, 1, state) &&
             add_field(sim, &sim->f_rho, "density", "kg/m^3", FIELD_F64, 1,
                       FIELD_SORT | FIELD_HALO | out_rho | rho_state) &&
             add_field(sim, &sim->f_p, "pressure", "Pa", FIELD_F64, 1,
                       FIELD_SORT | FIELD_HALO | out_p) &&
             add_field(sim, &sim->f_acc, "acceleration", "m/s^2", FIELD_F64, dim,
                       FIELD_SORT | out_a) &&
             add_field(sim, &sim->f_vol, "volume", "m^3", FIELD_F64, 1, FIELD_SORT) &&
             add_field(sim, &sim->f_pvol, "pressure_volume", "J", FIELD_F64, 1, FIELD_SORT) &&
             add_field(sim, &sim->f_nmask, "neighbour_mask", "1", FIELD_I64, PHYS_MASK_WORDS, 0);
    if (ok && sim->pass.walls) /* always written: a reader must tell walls from fluid */
        ok = add_field(sim, &sim->f_wall, "boundary", "1", FIELD_U8, 1, state);
    if (ok && sim->pass.continuity)
        ok = add_field(sim, &sim->f_drho, "density_rate", "kg/m^3/s", FIELD_F64, 1, FIELD_SORT);
    if (ok && sim->pass.kick)
        ok = add_field(sim, &sim->f_drho_kick, "density_rate_kick", "kg/m^3/s^2", FIELD_F64, 1,
                       FIELD_SORT);
    if (ok && sim->pass.internal_energy)
        ok = add_field(sim, &sim->f_e, "internal_energy", "J/kg", FIELD_F64, 1, state) &&
             add_field(sim, &sim->f_de, "internal_energy_rate", "W/kg", FIELD_F64, 1, FIELD_SORT);
    if (ok && sim->pass.xsph)
        ok = add_field(sim, &sim->f_xsph, "xsph_sum", "m/s", FIELD_F64, dim, FIELD_SORT);
    if (ok && sim->pass.surface) {
        unsigned oc = want_output(sc, "colour") ? FIELD_OUTPUT : 0;
        unsigned on = want_output(sc, "normal") ? FIELD_OUTPUT : 0;
        unsigned os = want_output(sc, "surface") ? FIELD_OUTPUT : 0;
        ok = add_field(sim, &sim->f_colour, "colour", "1", FIELD_F64, 1, FIELD_SORT | oc) &&
             add_field(sim, &sim->f_normal, "normal", "1/m", FIELD_F64, dim, FIELD_SORT | on) &&
             add_field(sim, &sim->f_surface, "surface", "1", FIELD_U8, 1, FIELD_SORT | os);
    }
    /* A diagnostic only when asked for by name: not part of "all fields". */
    if (ok && sc->nfields > 0 && want_output(sc, "neighbours"))
        ok = add_field(sim, &sim->f_nbr, "neighbours", "1", FIELD_I64, 1, FIELD_SORT | FIELD_OUTPUT);
    if (ok)
        ok = integrate_register_fields(sim);
    if (ok && sim->f_alpha >= 0 && !want_output(sc, "alpha"))
        sim->reg.f[sim->f_alpha].flags &= ~(unsigned)FIELD_OUTPUT;
    if (!ok)
        return err_set(&sim->err, SPH_ERR_RUNTIME, "cannot register particle fields (memory)");
    return SPH_OK;
}

static sph_status setup_kernels(sph_sim *sim)
{
    const scene *sc = &sim->sc;
    /* wcsph: one kernel for every sum (the colour field keeps its own). */
    const int wc = sim->pass.wcsph;
    if (!kernel_setup(&sim->kd, wc ? sc->k_scheme : sc->k_density, sc->dim, sc->h) ||
        !kernel_setup(&sim->kp, wc ? sc->k_scheme : sc->k_pressure, sc->dim, sc->h) ||
        !kernel_setup(&sim->kv, wc ? sc->k_scheme : sc->k_viscosity, sc->dim, sc->h) ||
        !kernel_setup(&sim->kc, sc->k_colour, sc->dim, sc->h))
        return err_set(&sim->err, SPH_ERR_INPUT, "%s: invalid kernel setup (h = %g)", sc->file, sc->h);
    sim->support = sim->kd.support;
    const kernel_t *ks[3] = {&sim->kp, &sim->kv, &sim->kc};
    for (int i = 0; i < 3; i++)
        if ((i != 1 || sc->use_viscosity) && (i != 2 || sc->use_surface))
            if (ks[i]->support > sim->support)
                sim->support = ks[i]->support;
    if (!wc && sc->k_density == KERNEL_VISCOSITY)
        return err_set(&sim->err, SPH_ERR_INPUT,
                       "%s: key 'kernel.density': the viscosity kernel is singular at r = 0 and "
                       "cannot sum densities", sc->file);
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
    sim->slab_axis = axis;
    /* Wall particles lie outside the domain: the grid covers their layers too. */
    double glo[3], ghi[3];
    sim->wall_layers = 0;
    if (sim->pass.walls)
        sim->wall_layers = sc->wall_layers > 0 ? sc->wall_layers
                                               : (int)ceil(sim->support / sc->spacing - 1e-9);
    for (int k = 0; k < 3; k++) {
        glo[k] = sc->domain.lo[k] - sim->wall_layers * sc->spacing;
        ghi[k] = sc->domain.hi[k] + sim->wall_layers * sc->spacing;
    }
    if (!cells_setup_axis(&sim->grid, sc->dim, glo, ghi, sim->support, axis))
        return err_set(&sim->err, SPH_ERR_INPUT,
                       "%s: the domain cannot be gridded with cells of %g m (too many cells?)",
                       sc->file, sim->support);
    return SPH_OK;
}

/* Sort + bin, then (with several ranks) migration, load balance and the halo. */
static sph_status sim_prepare(sph_sim *sim)
{
    fields_registry *r = &sim->reg;
    double t0 = sim_now();
    sph_status st = SPH_OK;
    if (sim->nranks > 1) {
        long every = sim->sc.balance_interval;
        if (every > 0 && sim->step % every == 0 && sim->balanced_step != sim->step) {
            sim->balanced_step = sim->step;
            st = decomp_balance(sim);
        }
        if (st == SPH_OK)
            st = decomp_migrate(sim);
        if (st != SPH_OK)
            return st;
    }
    double t1 = sim_now();
    if (!cells_sort(&sim->grid, fields_data(r, sim->f_pos), fields_data(r, sim->f_id), r->n))
        st = err_set(&sim->err, SPH_ERR_RUNTIME, "out of memory sorting %zu particles", r->n);
    st = comm_agree(st, &sim->err);
    if (st != SPH_OK)
        return st;
    fields_permute(r, sim->grid.perm, FIELD_SORT);
    double t2 = sim_now();
    if ((st = decomp_halo_build(sim)) != SPH_OK)
        return st;
    if (sim->halo_lo + sim->halo_hi > 0) {
        /* The array is [halo | owned | halo], already in (cell, id) order: this only bins,
         * and the permutation it finds is the identity, which needs no copy. */
        if (!cells_sort(&sim->grid, fields_data(r, sim->f_pos), fields_data(r, sim->f_id), r->n))
            st = err_set(&sim->err, SPH_ERR_RUNTIME, "out of memory sorting %zu particles", r->n);
        else {
            size_t i = 0;
            while (i < r->n && sim->grid.perm[i] == i)
                i++;
            if (i < r->n)
                fields_permute(r, sim->grid.perm, FIELD_SORT);
        }
    }
    /* Outside the branch: a rank without halo particles takes part in the verdict too. */
    if ((st = comm_agree(st, &sim->err)) != SPH_OK)
        return st;
    double t3 = sim_now();
    sim->timer[SIM_T_SORT] += t2 - t1;
    sim->timer[SIM_T_COMM] += (t1 - t0) + (t3 - t2);
    return SPH_OK;
}

/* Every rank's verdict on the neighbour passes just run (one could lack scratch memory). */
static sph_status agree_passes(sph_sim *sim)
{
    return comm_agree(sim->pass_failed ? err_set(&sim->err, SPH_ERR_RUNTIME,
                                                 "out of memory for neighbour lists")
                                       : SPH_OK,
                      &sim->err);
}

/* Density and pressure of the owned particles, and their halo copies refreshed. */
static sph_status sim_density_pass(sph_sim *sim)
{
    sph_status st = sim_prepare(sim);
    if (st != SPH_OK)
        return st;
    double t1 = sim_now();
    sim->mask_valid = 0;
    if (sim->pass.summation) {
        physics_density(sim);
        sim->mask_valid = 1;
    }
    physics_eos(sim);
    double t2 = sim_now();
    sim->timer[SIM_T_DENSITY] += t2 - t1;
    st = agree_passes(sim);
    if (st != SPH_OK)
        return st;
    const int refresh[2] = {sim->f_rho, sim->f_p};
    st = decomp_halo_refresh(sim, refresh, 2);
    sim->timer[SIM_T_COMM] += sim_now() - t2;
    if (st == SPH_OK && sim->pass.adami) {
        /* The walls read the fluid's pressure, halo copies included, so they come after the
         * refresh, and their own copies need one more. */
        double t3 = sim_now();
        physics_wall_pressure(sim);
        double t4 = sim_now();
        sim->timer[SIM_T_DENSITY] += t4 - t3;
        st = agree_passes(sim);
        if (st == SPH_OK)
            st = decomp_halo_refresh(sim, refresh, 2);
        sim->timer[SIM_T_COMM] += sim_now() - t4;
    }
    return st;
}

sph_status sim_density_only(sph_sim *sim)
{
    sph_status st = sim_density_pass(sim);
    decomp_halo_strip(sim);
    return st;
}

sph_status sim_rates(sph_sim *sim)
{
    sph_status st = sim_density_pass(sim);
    if (st == SPH_OK) {
        double t0 = sim_now();
        physics_volumes(sim);
        physics_forces(sim);
        sim->timer[SIM_T_FORCES] += sim_now() - t0;
        st = agree_passes(sim);
        if (st == SPH_OK && sim->pass.kick) {
            double t1 = sim_now();
            const int refresh[1] = {sim->f_acc};
            st = decomp_halo_refresh(sim, refresh, 1);
            double t2 = sim_now();
            sim->timer[SIM_T_COMM] += t2 - t1;
            if (st == SPH_OK) {
                physics_continuity_kick(sim);
                sim->timer[SIM_T_FORCES] += sim_now() - t2;
                st = agree_passes(sim);
            }
        }
    }
    decomp_halo_strip(sim);
    return st;
}

/* ---------------------------------------------------------------- outputs */

static sph_status make_dir(sph_sim *sim, const char *dir)
{
    if (!dir || !*dir)
        return SPH_OK;
    char buf[1024];
    snprintf(buf, sizeof buf, "%s", dir);
    for (char *p = buf + 1; *p; p++)
        if (*p == '/') {
            *p = '\0';
            if (mkdir(buf, 0755) != 0 && errno != EEXIST)
                return err_set(&sim->err, SPH_ERR_RUNTIME, "cannot create directory %s: %s", buf,
                               strerror(errno));
            *p = '/';
        }
    if (mkdir(buf, 0755) != 0 && errno != EEXIST)
        return err_set(&sim->err, SPH_ERR_RUNTIME, "cannot create directory %s: %s", buf,
                       strerror(errno));
    return SPH_OK;
}

/* The resolved scene without its provenance comments: what a snapshot stores, so that a run
 * restarted from it stores the very same text again (the comments would name the snapshot
 * as the source and differ). Header lines start with '#'; a key's comment follows "  # ". */
static char *plain_scene_text(const char *dump)
{
    size_t n = strlen(dump);
    char *out = malloc(n + 1), *o = out;
    if (!out)
        return NULL;
    const char *p = dump;
    while (*p) {
        const char *eol = strchr(p, '\n');
        size_t len = eol ? (size_t)(eol - p) : strlen(p);
        if (p[0] != '#') {
            size_t keep = len;
            for (size_t k = 0; k + 3 < len; k++)
                if (p[k] == ' ' && p[k + 1] == ' ' && p[k + 2] == '#' && p[k + 3] == ' ')
                    keep = k;
            memcpy(o, p, keep);
            o += keep;
            *o++ = '\n';
        }
        p += len + (eol ? 1 : 0);
    }
    *o = '\0';
    return out;
}

static void fill_meta(sph_sim *sim, io_meta *m)
{
    memset(m, 0, sizeof *m);
    m->time = sim->time;
    m->dt = sim->dt;
    m->step = sim->step;
    m->dim = sim->sc.dim;
    m->scene_name = sim->sc.name;
    /* The resolved scene (every key, overrides applied) is what ran, and what a restart
     * without a scene file re-reads. */
    if (!sim->resolved)
        sim->resolved = scene_dump(&sim->sc);
    if (!sim->plain && sim->resolved)
        sim->plain = plain_scene_text(sim->resolved);
    m->scene_text = sim->plain ? sim->plain : sim->sc.text;
    io_meta_put_s(m, "kernel_density", scene_kernel_name(sim->sc.k_density));
    int64_t l;
    l = sim->next_id;
    io_meta_put_l(m, "next_id", &l, 1);
    l = sim->leapfrog_started;
    io_meta_put_l(m, "leapfrog_started", &l, 1);
    if (sim->sc.nemitters > 0)
        io_meta_put_l(m, "emitted", sim->emitted, sim->sc.nemitters);
    io_meta_put_d(m, "energy_quantum", &sim->scale.quantum, 1);
    io_meta_put_d(m, "energy_start", &sim->energy0, 1);
    io_meta_put_d(m, "energy_check_reference", &sim->energy_ref, 1);
    io_meta_put_d(m, "mass0", &sim->mass0, 1);
    io_meta_put_d(m, "next_output_time", &sim->next_output_time, 1);
    io_meta_put_d(m, "smoothing_length", &sim->kd.h, 1);
    io_meta_put_d(m, "kernel_support", &sim->kd.support, 1);
    io_meta_put_d(m, "rest_density", &sim->sc.rest_density, 1);
    io_meta_put_d(m, "mass_density", &sim->sc.mass_density, 1);
}

sph_status sph_sim_write_snapshot(sph_sim *sim)
{
    if (!sim->initialised)
        return err_set(&sim->err, SPH_ERR_INPUT, "snapshot before init");
    if (!sim->opt.write_outputs)
        return SPH_OK;
    /* Density and pressure at the snapshot's own positions (the step computed them at its
     * start). The sort is canonical, so this does not change the run. */
    sph_status st = sim_density_only(sim);
    if (st != SPH_OK)
        return st;
    io_meta *m = NULL;
    char file[1024];
    if (sim->nranks > 1 && comm_hdf5_parallel()) {
        /* Every rank writes its owned particles into the one file, at the offset of the
         * particles of the lower ranks: the local order is the global order, so the rows
         * are those of a one-rank run. The XDMF series is rank 0's. */
        const int64_t offset = comm_exscan_l((int64_t)sim->reg.n);
        const int64_t total = comm_sum_l((int64_t)sim->reg.n);
        m = malloc(sizeof *m);
        if (!m)
            st = err_set(&sim->err, SPH_ERR_RUNTIME, "out of memory (snapshot)");
        st = comm_agree(st, &sim->err);
        if (st == SPH_OK) {
            fill_meta(sim, m);
            /* Attributes must be written with the same values by every rank: take rank 0's
             * numbers (the scene strings are every rank's own copies of the same text). */
            const char *scene_name = m->scene_name, *scene_text = m->scene_text;
            comm_bcast_bytes(m, sizeof *m, 0);
            m->scene_name = scene_name;
            m->scene_text = scene_text;
            st = io_write_snapshot_parallel(sim->out_dir, sim->sc.name, &sim->reg, m, offset,
                                            total, file, &sim->err);
        }
        if (st == SPH_OK && sim->rank == 0)
            st = io_series_add(&sim->series, sim->out_dir, sim->sc.name, sim->time, sim->step,
                               (size_t)total, file, &sim->err);
        free(m);
        st = comm_agree(st, &sim->err);
        if (st == SPH_OK)
            sim->last_snapshot_step = sim->step;
        return st;
    }
    /* Serial HDF5 with several ranks: rank 0 gathers every particle in global order and
     * writes alone; the file is the same as a one-rank run's. */
    fields_registry gathered, *reg = &sim->reg;
    int gathered_used = 0;
    if (sim->nranks > 1) {
        st = decomp_gather(sim, FIELD_OUTPUT | FIELD_RESTART, &gathered);
        gathered_used = 1;
        reg = &gathered;
    }
    if (st == SPH_OK && sim->rank == 0) {
        m = malloc(sizeof *m);
        if (!m)
            st = err_set(&sim->err, SPH_ERR_RUNTIME, "out of memory (snapshot)");
        else {
            fill_meta(sim, m);
            st = io_write_snapshot(sim->out_dir, sim->sc.name, reg, m, file, &sim->err);
        }
        if (st == SPH_OK)
            st = io_series_add(&sim->series, sim->out_dir, sim->sc.name, sim->time, sim->step,
                               reg->n, file, &sim->err);
    }
    free(m);
    if (gathered_used)
        fields_free(&gathered);
    st = comm_agree(st, &sim->err);
    if (st == SPH_OK)
        sim->last_snapshot_step = sim->step;
    return st;
}

static void setup_series_fields(sph_sim *sim)
{
    io_series *s = &sim->series;
    s->dim = sim->sc.dim;
    s->nfields = 0;
    for (int i = 0; i < sim->reg.count && s->nfields < 32; i++) {
        const fields_desc *d = &sim->reg.f[i];
        if (!(d->flags & (FIELD_OUTPUT | FIELD_RESTART)) || strcmp(d->name, "position") == 0)
            continue;
        snprintf(s->field_name[s->nfields], sizeof s->field_name[0], "%s", d->name);
        s->field_ncomp[s->nfields] = d->ncomp;
        s->field_type[s->nfields] = d->type == FIELD_F64 ? 'd' : d->type == FIELD_I64 ? 'l' : 'b';
        s->nfields++;
    }
}

/* ---------------------------------------------------------------- observation */

static void observe(sph_sim *sim)
{
    fields_registry *r = &sim->reg;
    const size_t n = r->n;
    const int dim = sim->sc.dim;
    const double *v = fields_data(r, sim->f_vel), *x = fields_data(r, sim->f_pos);
    const double *m = fields_data(r, sim->f_mass);
    /* Wall particles are fixed: their energy is no part of the fluid's. */
    const uint8_t *wall = sim->f_wall >= 0 ? fields_data(r, sim->f_wall) : NULL;
    double *buf = r->scratch;
    sph_energy *e = &sim->energy;
#pragma omp parallel for schedule(static) if(n >= SPH_PAR_MIN)
    for (size_t i = 0; i < n; i++) {
        double vv = 0.0;
        for (int k = 0; k < dim; k++)
            vv += v[i * (size_t)dim + k] * v[i * (size_t)dim + k];
        buf[i] = wall && wall[i] ? 0.0 : 0.5 * m[i] * vv;
    }
    e->kinetic = sim_sum(buf, n);
#pragma omp parallel for schedule(static) if(n >= SPH_PAR_MIN)
    for (size_t i = 0; i < n; i++) {
        double h = 0.0;
        for (int k = 0; k < dim; k++)
            h += (x[i * (size_t)dim + k] - sim->sc.floor_point[k]) * sim->zhat[k];
        buf[i] = wall && wall[i] ? 0.0 : m[i] * sim->g * h;
    }
    e->potential = sim_sum(buf, n);
    e->internal = 0.0;
    if (sim->f_e >= 0) {
        const double *ie = fields_data(r, sim->f_e);
#pragma omp parallel for schedule(static) if(n >= SPH_PAR_MIN)
        for (size_t i = 0; i < n; i++)
            buf[i] = m[i] * ie[i];
        e->internal = sim_sum(buf, n);
    }
    e->total = e->kinetic + e->potential + e->internal;
    sim->n_global = (size_t)comm_sum_l((int64_t)n);
    e->wall_loss = sim->stats.wall_loss;
    e->forced_work = sim->stats.forced_work;
    e->carry_left = sim->stats.carry_left;
    e->alpha_mean = 1.0;
    e->alpha_min = 1.0;
    e->alpha_clamped_fraction = 0.0;
    if (sim->f_alpha >= 0 && sim->n_global > 0) {
        const double *al = fields_data(r, sim->f_alpha);
        double amin = 1.0;
#pragma omp parallel for reduction(min : amin) schedule(static) if(n >= SPH_PAR_MIN)
        for (size_t i = 0; i < n; i++)
            amin = al[i] < amin ? al[i] : amin;
        /* Walls hold alpha = 1 and take no part: the mean is over the fluid. */
        const double ng = sim->n_global > sim->n_walls ? (double)(sim->n_global - sim->n_walls) : 1.0;
        e->alpha_mean = (sim_sum(al, n) - (double)sim->n_walls) / ng;
        e->alpha_min = comm_min_d(amin);
        e->alpha_clamped_fraction = (double)comm_sum_l((int64_t)sim->stats.alpha_clamped) / ng;
    }
}

/* Failure detection (checks.*): non-finite state, particles outside the domain, densities
 * outside the scene's band. Stops with the step, the particle and the check named. */
static sph_status particle_failure(sph_sim *sim, size_t i, const char *what)
{
    const int dim = sim->sc.dim;
    const double *x = (const double *)fields_data(&sim->reg, sim->f_pos) + i * (size_t)dim;
    const double *v = (const double *)fields_data(&sim->reg, sim->f_vel) + i * (size_t)dim;
    const double rho = ((const double *)fields_data(&sim->reg, sim->f_rho))[i];
    const long long id = (long long)((const int64_t *)fields_data(&sim->reg, sim->f_id))[i];
    return err_set(&sim->err, SPH_ERR_RUNTIME,
                   "step %ld (t = %.6g s): particle id %lld: %s; position (%g, %g, %g) m, "
                   "velocity (%g, %g, %g) m/s, density %g kg/m^3",
                   sim->step, sim->time, id, what, x[0], x[1], dim == 3 ? x[2] : 0.0, v[0], v[1],
                   dim == 3 ? v[2] : 0.0, rho);
}

static sph_status check_state(sph_sim *sim)
{
    fields_registry *r = &sim->reg;
    const size_t n = r->n;
    const int dim = sim->sc.dim;
    const scene *sc = &sim->sc;
    const double *x = fields_data(r, sim->f_pos), *v = fields_data(r, sim->f_vel);
    const double *rho = fields_data(r, sim->f_rho);
    size_t bad_nan = n, bad_dom = n, bad_rho = n;
    const double slack = sim->support;
    const int dom = sc->check_domain;
    const double rmin = sc->check_density_min, rmax = sc->check_density_max;
    const uint8_t *wall = sim->f_wall >= 0 ? fields_data(r, sim->f_wall) : NULL;
#pragma omp parallel for reduction(min : bad_nan, bad_dom, bad_rho) schedule(static) if(n >= SPH_PAR_MIN)
    for (size_t i = 0; i < n; i++) {
        int finite = 1, outside = 0;
        const int fluid = !(wall && wall[i]); /* walls lie outside the domain, at rest */
        for (int k = 0; k < dim; k++) {
            double xi = x[i * (size_t)dim + k], vi = v[i * (size_t)dim + k];
            finite &= isfinite(xi) && isfinite(vi);
            int open_hi = sc->box_open_top && sim->zhat[k] > 0.5;
            int open_lo = sc->box_open_top && sim->zhat[k] < -0.5;
            /* An open face lets splashes out, but not without end: a particle ten times the
             * domain's extent beyond it has left for good (a blow-up upward). */
            const double ext = 10.0 * (sc->domain.hi[k] - sc->domain.lo[k]);
            const double slo = open_lo ? ext : slack, shi = open_hi ? ext : slack;
            if (xi < sc->domain.lo[k] - slo || xi > sc->domain.hi[k] + shi)
                outside = 1;
        }
        if (!finite && i < bad_nan)
            bad_nan = i;
        if (dom && fluid && outside && i < bad_dom)
            bad_dom = i;
        if (((fluid && ((rmin > 0 && rho[i] < rmin) || (rmax > 0 && rho[i] > rmax))) ||
             !isfinite(rho[i])) &&
            i < bad_rho)
            bad_rho = i;
    }
    if (bad_nan < n)
        return particle_failure(sim, bad_nan, "check non-finite: position or velocity is not "
                                              "finite (blow-up)");
    if (bad_dom < n)
        return particle_failure(sim, bad_dom, "check domain: left the domain by more than one "
                                              "kernel support");
    if (bad_rho < n) {
        char what[160];
        snprintf(what, sizeof what, "check density: outside the band [%g, %g] kg/m^3 "
                 "(checks.density_min/max)", rmin, rmax > 0 ? rmax : INFINITY);
        return particle_failure(sim, bad_rho, what);
    }
    return SPH_OK;
}

/* checks.energy_factor, after the energies of the step are summed. */
static sph_status check_energy(sph_sim *sim)
{
    const double f = sim->sc.check_energy_factor;
    const double e = sim->energy.total;
    const int finite = isfinite(e);
    if (finite && !(f > 0))
        return SPH_OK;
    if (finite && sim->energy_ref == 0.0)
        sim->energy_ref = fabs(e);
    if (finite && (sim->energy_ref == 0.0 || e <= f * sim->energy_ref))
        return SPH_OK;
    /* Name the particle with the largest mechanical energy: the likeliest culprit. */
    const size_t n = sim->reg.n;
    const double *v = fields_data(&sim->reg, sim->f_vel);
    size_t worst = 0;
    double emax = -INFINITY;
    for (size_t i = 0; i < n; i++) {
        double ei = sim_particle_energy(sim, i, v + i * (size_t)sim->sc.dim);
        if (ei > emax || !isfinite(ei)) {
            emax = ei;
            worst = i;
            if (!isfinite(ei))
                break;
        }
    }
    /* Across ranks: the lowest rank holding the global maximum names its particle. */
    double gmax = comm_max_d(isfinite(emax) ? emax : INFINITY);
    int holder = (emax == gmax || !isfinite(emax)) ? sim->rank : sim->nranks;
    holder = (int)comm_min_d((double)holder);
    if (holder != sim->rank)
        return err_set(&sim->err, SPH_ERR_RUNTIME, "energy check failed on another rank");
    char what[200];
    if (!finite)
        snprintf(what, sizeof what, "check non-finite: the total energy is %g (blow-up); this "
                 "particle holds the most, %g J", e, emax);
    else
        snprintf(what, sizeof what, "check energy: total energy %.6g J exceeds %g times its "
                 "start %.6g J (checks.energy_factor); this particle holds the most, %.6g J",
                 e, f, sim->energy_ref, emax);
    return particle_failure(sim, worst, what);
}

static sph_status write_log_line(sph_sim *sim)
{
    if (!sim->opt.write_outputs || sim->rank != 0)
        return SPH_OK;
    io_energy_row row;
    memset(&row, 0, sizeof row);
    const sph_energy *e = &sim->energy;
    row.step = sim->step;
    row.time = sim->time;
    row.dt = sim->dt;
    row.kinetic = e->kinetic;
    row.potential = e->potential;
    row.internal = e->internal;
    row.total = e->total;
    row.wall_loss = e->wall_loss;
    row.alpha_mean = e->alpha_mean;
    row.alpha_min = e->alpha_min;
    row.alpha_clamped_fraction = e->alpha_clamped_fraction;
    row.carry_left = e->carry_left;
    row.forced_work = e->forced_work;
    row.particles = sim->n_global;
    row.ranks = sim->nranks;
    row.imbalance = sim->imbalance;
    row.wall_seconds = sim->wall_step;
    return io_energy_write(&sim->log, &row, &sim->err);
}

/* ---------------------------------------------------------------- init, restart */

static sph_status open_outputs(sph_sim *sim, int append)
{
    snprintf(sim->xdmf_path, sizeof sim->xdmf_path, "%s%s%s.xdmf", sim->out_dir,
             *sim->out_dir ? "/" : "", sim->sc.name);
    if (!sim->opt.write_outputs || sim->rank != 0)
        return SPH_OK;
    sph_status st = make_dir(sim, sim->out_dir);
    if (st != SPH_OK)
        return st;
    snprintf(sim->xdmf_path, sizeof sim->xdmf_path, "%s%s%s.xdmf", sim->out_dir,
             *sim->out_dir ? "/" : "", sim->sc.name);
    st = io_energy_open(&sim->log, sim->out_dir, sim->sc.name, append, sim->step + 1, &sim->err);
    if (st != SPH_OK)
        return st;
    if (!sim->resolved)
        sim->resolved = scene_dump(&sim->sc);
    if (sim->resolved) {
        char path[1200];
        snprintf(path, sizeof path, "%s%s%s_used.yaml", sim->out_dir, *sim->out_dir ? "/" : "",
                 sim->sc.name);
        st = io_write_text_atomic(path, sim->resolved, &sim->err);
    }
    return st;
}

static sph_status restore(sph_sim *sim, const char *path)
{
    io_meta *m = calloc(1, sizeof *m);
    char *strings = NULL;
    if (!m)
        return err_set(&sim->err, SPH_ERR_RUNTIME, "out of memory (restart)");
    sph_status st = io_read_snapshot(path, &sim->reg, m, &strings, &sim->err);
    if (st == SPH_OK) {
        if (m->dim != sim->sc.dim)
            st = err_set(&sim->err, SPH_ERR_INPUT, "%s: snapshot is %dD, scene is %dD", path, m->dim,
                         sim->sc.dim);
    }
    if (st == SPH_OK) {
        sim->time = m->time;
        sim->dt = m->dt;
        sim->step = m->step;
        const io_attr *a;
        if ((a = io_meta_get(m, "next_id")))
            sim->next_id = a->l[0];
        if ((a = io_meta_get(m, "leapfrog_started")))
            sim->leapfrog_started = (int)a->l[0];
        if ((a = io_meta_get(m, "emitted")))
            for (int e = 0; e < a->count && e < SCENE_MAX_ITEMS; e++)
                sim->emitted[e] = a->l[e];
        if ((a = io_meta_get(m, "energy_quantum")))
            sim->scale.quantum = a->d[0];
        if ((a = io_meta_get(m, "energy_start")))
            sim->energy0 = a->d[0];
        if ((a = io_meta_get(m, "energy_check_reference")))
            sim->energy_ref = a->d[0];
        if ((a = io_meta_get(m, "mass0")))
            sim->mass0 = a->d[0];
        if ((a = io_meta_get(m, "next_output_time")))
            sim->next_output_time = a->d[0];
        if (!io_meta_get(m, "next_id") || !io_meta_get(m, "energy_quantum"))
            st = err_set(&sim->err, SPH_ERR_INPUT, "%s: not a libsph restartable snapshot "
                         "(attribute next_id or energy_quantum missing)", path);
    }
    free(strings);
    free(m);
    return st;
}

sph_status sph_sim_init(sph_sim *sim, const sph_run_options *options, const char *restart_file)
{
    if (!sim->scene_loaded)
        return err_set(&sim->err, SPH_ERR_INPUT, "no scene loaded");
    if (sim->initialised)
        return err_set(&sim->err, SPH_ERR_INPUT, "already initialised");
    sph_status st = scene_finalize(&sim->sc, &sim->err);
    if (st != SPH_OK)
        return st;
    scene *sc = &sim->sc;
    if (options)
        sim->opt = *options;
    else {
        memset(&sim->opt, 0, sizeof sim->opt);
        sim->opt.write_outputs = 1;
    }
    snprintf(sim->out_dir, sizeof sim->out_dir, "%s", sim->opt.out_dir ? sim->opt.out_dir : "");

    sim->pass.wcsph = sc->scheme == SCHEME_WCSPH;
    sim->pass.summation = !sim->pass.wcsph || sc->density == DENSITY_SUMMATION;
    sim->pass.continuity = !sim->pass.summation;
    sim->pass.walls = sc->wall_particles != WALLP_NONE && (sc->box_walls || sc->nobstacles > 0);
    sim->pass.adami = sim->pass.walls && sc->wall_particles == WALLP_ADAMI;
    sim->pass.kick = sim->pass.continuity &&
                     (sc->integrator == INTEG_EULER || sc->integrator == INTEG_LEAPFROG ||
                      sc->integrator == INTEG_BOUNDED);
    sim->pass.viscosity = sc->use_viscosity &&
                          (sim->pass.wcsph ? sc->av_alpha > 0.0 : sc->viscosity > 0.0);
    sim->tait_b = sc->sound_speed * sc->sound_speed * sc->rest_density / sc->eos_gamma;
    sim->pass.xsph = sc->use_xsph && sc->xsph_eps > 0.0;
    sim->pass.internal_energy = sc->use_internal_energy;
    sim->pass.surface = sc->use_surface;
    double g2 = 0.0;
    for (int k = 0; k < sc->dim; k++)
        g2 += sc->gravity[k] * sc->gravity[k];
    sim->g = sqrt(g2);
    for (int k = 0; k < 3; k++)
        sim->zhat[k] = sim->g > 0 && k < sc->dim ? -sc->gravity[k] / sim->g : 0.0;

    if ((st = setup_kernels(sim)) != SPH_OK || (st = register_fields(sim)) != SPH_OK)
        return st;
    /* The integrated density needs no lattice normalisation: m = rho_0 s^dim keeps the
     * momentum equation's lattice moment free of the kernel's lattice-sum error. */
    if (sc->mass > 0)
        sim->mass0 = sc->mass;
    else if (sim->pass.continuity)
        sim->mass0 = sc->rest_density * pow(sc->spacing, sc->dim);
    else
        sim->mass0 = lattice_mass(sim, sim->pass.wcsph ? sc->rest_density : sc->mass_density);
    sim->dt = sc->dt;
    sim->last_snapshot_step = -1;

    if (restart_file) {
        if ((st = restore(sim, restart_file)) != SPH_OK)
            return st;
    } else {
        if ((st = fill_blocks(sim)) != SPH_OK || (st = fill_walls(sim)) != SPH_OK ||
            (st = emit(sim, 0.0)) != SPH_OK)
            return st;
        if (sim->reg.n == 0 && sc->nemitters == 0)
            return err_set(&sim->err, SPH_ERR_INPUT, "%s: the fluid blocks hold no particle "
                           "(block smaller than the spacing?)", sc->file);
        /* The fixed-point unit of the hand-on scan: from the largest particle energy scale at
         * the start (the domain height bounds the potential part). */
        double hmax = 0.0;
        for (int k = 0; k < sc->dim; k++)
            hmax += fabs(sc->domain.hi[k] - sc->domain.lo[k]);
        double vmax = 1.0;
        sim->scale = bounded_scale_for(sim->mass0 * (sim->g * hmax + 0.5 * vmax * vmax));
        sim->next_output_time = sc->output_interval;
    }
    /* Every rank made (or read) every particle; the decomposition keeps each rank's own. */
    if ((st = decomp_init(sim)) != SPH_OK)
        return st;
    sim->balanced_step = sim->step;
    sim->first_step = sim->step;
    sim->n_walls = 0;
    if (sim->pass.walls) {
        const uint8_t *w = fields_data(&sim->reg, sim->f_wall);
        int64_t nw = 0;
        for (size_t i = 0; i < sim->reg.n; i++)
            nw += w[i];
        sim->n_walls = (size_t)comm_sum_l(nw); /* walls never move: counted once */
    }
    update_external(sim);
    /* Every rank, with particles or not: the pass holds collectives. */
    if ((st = sim_density_only(sim)) != SPH_OK)
        return st;
    observe(sim);
    if (!restart_file) {
        sim->energy0 = sim->energy.kinetic + sim->energy.potential;
        sim->energy_ref = fabs(sim->energy.total);
    }
    setup_series_fields(sim);
    sim->initialised = 1;
    st = open_outputs(sim, restart_file != NULL);
    if (st == SPH_OK && restart_file && sim->opt.write_outputs && sim->rank == 0)
        st = io_series_scan(&sim->series, sim->out_dir, sc->name, sim->step, &sim->err);
    if ((st = comm_agree(st, &sim->err)) != SPH_OK)
        return st;
    if (restart_file)
        sim->last_snapshot_step = sim->step;
    sim->wall_start = sim_now();
    if (!restart_file) {
        if ((st = comm_agree(write_log_line(sim), &sim->err)) != SPH_OK)
            return st;
        if ((st = sph_sim_write_snapshot(sim)) != SPH_OK)
            return st;
    }
    /* Stage timers count the steps, not the set-up. */
    memset(sim->timer, 0, sizeof sim->timer);
    return SPH_OK;
}

/* ---------------------------------------------------------------- the step */

int sph_sim_done(const sph_sim *sim)
{
    if (!sim->initialised)
        return 1;
    if (sim->opt.steps > 0)
        return sim->step - sim->first_step >= sim->opt.steps;
    if (sim->sc.max_steps > 0 && sim->step >= sim->sc.max_steps)
        return 1;
    /* Half a step of tolerance so round-off in the accumulated time cannot add a step. */
    return sim->time >= sim->sc.t_end - 0.5 * sim->dt;
}

static int snapshot_due(sph_sim *sim)
{
    if (sim->opt.snapshot_every > 0)
        return sim->step % sim->opt.snapshot_every == 0;
    if (sim->sc.output_interval <= 0)
        return 0;
    if (sim->time >= sim->next_output_time - 1e-9 * sim->sc.output_interval) {
        while (sim->next_output_time <= sim->time + 1e-9 * sim->sc.output_interval)
            sim->next_output_time += sim->sc.output_interval;
        return 1;
    }
    return 0;
}

/* A failed check: write the last state for inspection, keeping the check's message (a
 * failure of that snapshot must not hide the first one). */
static sph_status fail_with_snapshot(sph_sim *sim, sph_status st)
{
    sph_error keep = sim->err;
    if (sim->opt.write_outputs)
        sph_sim_write_snapshot(sim);
    sim->err = keep;
    return st;
}

static double rates_seconds(const sph_sim *sim)
{
    return sim->timer[SIM_T_SORT] + sim->timer[SIM_T_DENSITY] + sim->timer[SIM_T_FORCES] +
           sim->timer[SIM_T_COMM];
}

sph_status sph_sim_step(sph_sim *sim)
{
    if (!sim->initialised)
        return err_set(&sim->err, SPH_ERR_INPUT, "step before init");
    double t0 = sim_now();
    memset(&sim->stats, 0, sizeof sim->stats);
    sph_status st = SPH_OK;
    update_external(sim);
    if (sim->sc.nemitters > 0 && (st = emit(sim, sim->time)) != SPH_OK)
        return st;
    /* Every rank steps, even one that holds no particle now: the step's collectives need
     * all ranks. The integrate timer excludes the rate evaluations it asked for. */
    double rates0 = rates_seconds(sim);
    if ((st = integrate_step(sim)) != SPH_OK)
        return st;
    double tb = sim_now();
    sim->timer[SIM_T_INTEGRATE] += (tb - t0) - (rates_seconds(sim) - rates0);
    sim->stats.wall_loss = boundary_apply(sim);
    sim->timer[SIM_T_WALLS] += sim_now() - tb;
    sim->time += sim->dt;
    sim->step++;
    if ((st = comm_agree(check_state(sim), &sim->err)) != SPH_OK)
        return fail_with_snapshot(sim, st);
    double tc = sim_now();
    observe(sim);
    if ((st = comm_agree(check_energy(sim), &sim->err)) != SPH_OK)
        return fail_with_snapshot(sim, st);
    sim->wall_step = sim_now() - t0;
    st = comm_agree(write_log_line(sim), &sim->err);
    double td = sim_now();
    sim->timer[SIM_T_OBSERVE] += td - tc;
    if (st != SPH_OK)
        return st;
    if (snapshot_due(sim) && (st = sph_sim_write_snapshot(sim)) != SPH_OK)
        return st;
    sim->timer[SIM_T_OUTPUT] += sim_now() - td;
    return SPH_OK;
}

sph_status sph_sim_finish(sph_sim *sim)
{
    sph_status st = SPH_OK;
    if (sim->initialised && sim->opt.write_outputs && sim->last_snapshot_step != sim->step)
        st = sph_sim_write_snapshot(sim);
    io_energy_close(&sim->log);
    return st;
}

sph_status sph_sim_load_scene_from_snapshot(sph_sim *sim, const char *path)
{
    io_meta *m = calloc(1, sizeof *m);
    fields_registry empty;
    char *strings = NULL;
    if (!m)
        return err_set(&sim->err, SPH_ERR_RUNTIME, "out of memory (restart)");
    fields_init(&empty);
    sph_status st = io_read_snapshot(path, &empty, m, &strings, &sim->err);
    if (st == SPH_OK && (!m->scene_text || !*m->scene_text))
        st = err_set(&sim->err, SPH_ERR_INPUT, "%s: snapshot holds no scene text", path);
    if (st == SPH_OK) {
        char name[1100];
        snprintf(name, sizeof name, "%s:/scene_text", path);
        st = sph_sim_load_scene_text(sim, m->scene_text, name);
    }
    fields_free(&empty);
    free(strings);
    free(m);
    return st;
}

/* ---------------------------------------------------------------- accessors */

int sph_sim_stage_times(const sph_sim *sim, double *seconds, const char **names, int max)
{
    static const char *const stage_names[SIM_T_COUNT] = {"sort",      "density", "forces",
                                                         "integrate", "walls",   "observe",
                                                         "output",    "comm"};
    int n = max < SIM_T_COUNT ? max : SIM_T_COUNT;
    for (int i = 0; i < n; i++) {
        if (seconds)
            seconds[i] = sim->timer[i];
        if (names)
            names[i] = stage_names[i];
    }
    return SIM_T_COUNT;
}

size_t sph_sim_bytes_per_particle(const sph_sim *sim)
{
    size_t b = 0;
    for (int i = 0; i < sim->reg.count; i++)
        b += fields_type_size(sim->reg.f[i].type) * (size_t)sim->reg.f[i].ncomp;
    /* the permutation scratch (largest field) and the grid's per-particle arrays */
    size_t maxf = 0;
    for (int i = 0; i < sim->reg.count; i++) {
        size_t e = fields_type_size(sim->reg.f[i].type) * (size_t)sim->reg.f[i].ncomp;
        maxf = e > maxf ? e : maxf;
    }
    return b + maxf + 3 * sizeof(uint32_t);
}

long sph_sim_step_index(const sph_sim *sim) { return sim->step; }
int sph_sim_ranks(const sph_sim *sim) { return sim->nranks; }
int sph_sim_is_root(const sph_sim *sim) { return sim->rank == 0; }
void sph_finalize(void) { comm_finalize(); }
double sph_sim_time(const sph_sim *sim) { return sim->time; }
double sph_sim_end_time(const sph_sim *sim) { return sim->sc.t_end; }
double sph_sim_dt(const sph_sim *sim) { return sim->dt; }
size_t sph_sim_particle_count(const sph_sim *sim) { return sim->n_global; }
int sph_sim_dimension(const sph_sim *sim) { return sim->sc.dim; }
void sph_sim_energy(const sph_sim *sim, sph_energy *e) { *e = sim->energy; }
const char *sph_sim_xdmf_path(const sph_sim *sim) { return sim->xdmf_path; }

sph_status sph_sim_field(const sph_sim *sim, const char *name, const void **data, int *components,
                         char *type)
{
    int i = fields_find(&sim->reg, name);
    if (i < 0)
        return SPH_ERR_INPUT;
    *data = sim->reg.f[i].data;
    if (components)
        *components = sim->reg.f[i].ncomp;
    if (type)
        *type = sim->reg.f[i].type == FIELD_F64 ? 'd' : sim->reg.f[i].type == FIELD_I64 ? 'l' : 'b';
    return SPH_OK;
}

sph_status sph_snapshot_info(const char *path, char **out, char *err, size_t errlen)
{
    sph_error e;
    e.msg[0] = '\0';
    sph_status st = io_snapshot_info(path, out, &e);
    if (st != SPH_OK && err && errlen)
        snprintf(err, errlen, "%s", e.msg);
    return st;
}

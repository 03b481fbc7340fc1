/* build: see build.h. */
#include "particles/build.h"

#include <math.h>

#include <gsl/gsl_rng.h>
/* The particle mass at fluid.spacing when the scene does not give one: the summation density
 * of an infinite lattice at that spacing then equals `density` exactly (fluid.mass_density,
 * or the scheme's lattice density, e.g. rho_0 where a stiff EOS would turn a lattice-sum
 * error into pressure). */
double build_lattice_mass(const sph_sim *sim, double density)
{
    const int dim = sim->sc.dim;
    const double sp = sim->sc.spacing;
    const int reach = (int)ceil(sim->model.kd.support / sp) + 1;
    double sum = 0.0;
    for (int a = -reach; a <= reach; a++)
        for (int b = -reach; b <= reach; b++)
            for (int c = (dim == 3 ? -reach : 0); c <= (dim == 3 ? reach : 0); c++) {
                /* in double: the same exact integer, and no int overflow */
                double r2 = sp * sp * ((double)a * a + (double)b * b + (double)c * c);
                sum += kernel_w(&sim->model.kd, r2);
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
    double *px = fields_data(r, sim->f.pos), *pv = fields_data(r, sim->f.vel);
    for (int k = 0; k < dim; k++) {
        px[i * (size_t)dim + k] = x[k];
        pv[i * (size_t)dim + k] = v[k];
    }
    ((double *)fields_data(r, sim->f.mass))[i] = m;
    ((int64_t *)fields_data(r, sim->f.id))[i] = sim->build.next_id++;
    if (sim->f.alpha >= 0)
        ((double *)fields_data(r, sim->f.alpha))[i] = 1.0;
    if (sim->model.continuity) /* the integrated density starts at rest */
        ((double *)fields_data(r, sim->f.rho))[i] = sim->sc.rest_density;
    if (sim->f.wall >= 0)
        ((uint8_t *)fields_data(r, sim->f.wall))[i] = 0;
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
 * the scheme's EOS, so the start needs no settling. */
static void hydrostatic_density(sph_sim *sim, const scene_block *b, const double *x,
                                build_eos_inverse density_of)
{
    double depth = 0.0;
    for (int k = 0; k < sim->sc.dim; k++) {
        double top = sim->model.zhat[k] > 0.0 ? b->box.hi[k] : b->box.lo[k];
        depth += (top - x[k]) * sim->model.zhat[k];
    }
    double p = sim->sc.rest_density * sim->model.g * (depth > 0.0 ? depth : 0.0);
    ((double *)fields_data(&sim->reg, sim->f.rho))[sim->reg.n - 1] =
        density_of(sim, p);
}

/* Wall particles (boundary.particles): `wall_layers` layers on every walled face of the
 * domain, just outside it, on the fluid lattice continued (lo - (l + 1/2) s, hi + (l + 1/2) s;
 * edges and corners filled), then the obstacles' lattice points. At rest, mass of a fluid
 * particle, density rho_0. */
sph_status build_walls(sph_sim *sim)
{
    if (!sim->model.walls)
        return SPH_OK;
    const scene *sc = &sim->sc;
    const int dim = sc->dim, L = sim->model.wall_layers;
    const double sp = sc->spacing, zero[3] = {0, 0, 0};
    sph_status st = SPH_OK;
    if (sc->box_walls) {
        /* Per axis: L outside points below, the interior lattice, L outside points above
         * (none above the open top). */
        long cnt[3] = {1, 1, 1}, nin[3] = {0, 0, 0}, nlo[3] = {0, 0, 0}, idx[3] = {0, 0, 0};
        for (int k = 0; k < dim; k++) {
            /* a periodic axis has no walls: no layers beyond its faces */
            int open_hi = (sc->box_open_top && sim->model.zhat[k] > 0.5) || sc->periodic[k];
            int open_lo = (sc->box_open_top && sim->model.zhat[k] < -0.5) || sc->periodic[k];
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
                    if ((st = append_particle(sim, x, zero, sim->model.mass0)) == SPH_OK)
                        ((uint8_t *)fields_data(&sim->reg, sim->f.wall))[sim->reg.n - 1] = 1;
                }
    }
    for (int o = 0; o < sc->nobstacles && st == SPH_OK; o++) {
        long nper[3];
        size_t n = lattice_count(&sc->obstacles[o], sp, dim, nper);
        for (size_t q = 0; q < n && st == SPH_OK; q++) {
            double x[3] = {0, 0, 0};
            lattice_point(&sc->obstacles[o], sp, dim, nper, q, x);
            if ((st = append_particle(sim, x, zero, sim->model.mass0)) == SPH_OK)
                ((uint8_t *)fields_data(&sim->reg, sim->f.wall))[sim->reg.n - 1] = 1;
        }
    }
    return st;
}

sph_status build_blocks(sph_sim *sim, build_eos_inverse density_of)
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
        double m = sim->model.mass0 * pow(sp / sc->spacing, sc->dim);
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
            if (st == SPH_OK && sc->hydrostatic_start && density_of)
                hydrostatic_density(sim, b, x, density_of);
        }
    }
    if (rng)
        gsl_rng_free(rng);
    return st;
}

/* Emitters add particles on their lattice, cycling through it, so that the total emitted by
 * time t is floor(rate (t - start)). Ids continue from next_id in emitter order. */
sph_status build_emit(sph_sim *sim, double t)
{
    const scene *sc = &sim->sc;
    for (int e = 0; e < sc->nemitters; e++) {
        const scene_emitter *em = &sc->emitters[e];
        if (t < em->start)
            continue;
        double tt = (em->stop >= 0 && t > em->stop) ? em->stop : t;
        int64_t target = (int64_t)floor(em->rate * (tt - em->start));
        if (target <= sim->build.emitted[e])
            continue;
        double sp = em->spacing > 0 ? em->spacing : sc->spacing;
        long nper[3];
        size_t cnt = lattice_count(&em->box, sp, sc->dim, nper);
        if (cnt == 0)
            return err_set(&sim->err, SPH_ERR_INPUT, "emitter %d: its box holds no lattice point", e);
        double m = sim->model.mass0 * pow(sp / sc->spacing, sc->dim);
        for (int64_t k = sim->build.emitted[e]; k < target; k++) {
            double x[3] = {0, 0, 0};
            lattice_point(&em->box, sp, sc->dim, nper, (size_t)k % cnt, x);
            if (!decomp_owns(&sim->dc, x)) { /* another rank's: it takes the same id */
                sim->build.next_id++;
                continue;
            }
            sph_status st = append_particle(sim, x, em->velocity, m);
            if (st != SPH_OK)
                return st;
        }
        sim->build.emitted[e] = target;
    }
    return SPH_OK;
}


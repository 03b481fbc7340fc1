/* build: see build.h. */
#include "particles/build.h"

#include <math.h>
#include <stdlib.h>

#include <gsl/gsl_rng.h>

#include "step/moving.h"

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

/* shapes: whether a block's lattice point x is filled (inside the block's shape, outside
 * every solid), and its initial velocity (constant + linear + rigid rotation about the
 * block's velocity_centre). The extra terms are added only when given, so a block without
 * them keeps its velocity's exact bits. */
static int shapes_fill(const scene *sc, const scene_block *b, const double *x, double *v)
{
    const int dim = sc->dim;
    for (int k = 0; k < 3; k++)
        v[k] = k < dim ? b->velocity[k] : 0.0;
    if (sc->geom && b->shape_index >= 0 && !geom_inside(sc->geom, b->shape_index, x))
        return 0;
    for (int o = 0; sc->geom && o < sc->nsolids; o++)
        if (geom_inside(sc->geom, sc->solids[o].shape_index, x))
            return 0;
    double r[3] = {0, 0, 0};
    for (int k = 0; k < dim; k++)
        r[k] = x[k] - b->velocity_centre[k];
    const double *col[3] = {b->dv_dx, b->dv_dy, b->dv_dz};
    for (int j = 0; j < dim; j++)
        for (int k = 0; k < dim; k++)
            if (col[j][k] != 0.0)
                v[k] += r[j] * col[j][k];
    if (b->angular_speed != 0.0) {
        const double w = b->angular_speed;
        if (dim == 2) {
            v[0] -= w * r[1];
            v[1] += w * r[0];
        } else {
            const double *a = b->rotation_axis;
            v[0] += w * (a[1] * r[2] - a[2] * r[1]);
            v[1] += w * (a[2] * r[0] - a[0] * r[2]);
            v[2] += w * (a[0] * r[1] - a[1] * r[0]);
        }
    }
    return 1;
}

/* shapes: wall particles of the solids: the domain's lattice points (domain.lo + (i + 1/2) s)
 * inside a solid within `depth` of its surface, z slowest, x fastest, solid by solid; a
 * point inside an earlier solid is that one's. */
static sph_status build_solid_walls(sph_sim *sim, double depth)
{
    const scene *sc = &sim->sc;
    const int dim = sc->dim;
    const double sp = sc->spacing, zero[3] = {0, 0, 0};
    sph_status st = SPH_OK;
    for (int o = 0; o < sc->nsolids && st == SPH_OK; o++) {
        const int shp = sc->solids[o].shape_index;
        double lo[3], hi[3];
        long i0[3] = {0, 0, 0}, i1[3] = {1, 1, 1};
        if (geom_bounds(sc->geom, shp, lo, hi) < 0)
            continue;
        for (int k = 0; k < dim; k++) {
            long nin = (long)floor((sc->domain.hi[k] - sc->domain.lo[k]) / sp + 1e-9);
            double a = (lo[k] - sc->domain.lo[k]) / sp - 0.5, c = (hi[k] - sc->domain.lo[k]) / sp - 0.5;
            i0[k] = a > (double)nin ? nin : (a > 0.0 ? (long)ceil(a) : 0);
            i1[k] = c < (double)(nin - 1) ? (c < 0.0 ? 0 : (long)floor(c) + 1) : nin;
        }
        for (long iz = i0[2]; iz < i1[2] && st == SPH_OK; iz++)
            for (long iy = i0[1]; iy < i1[1] && st == SPH_OK; iy++)
                for (long ix = i0[0]; ix < i1[0] && st == SPH_OK; ix++) {
                    const long id[3] = {ix, iy, iz};
                    double x[3] = {0, 0, 0};
                    for (int k = 0; k < dim; k++)
                        x[k] = sc->domain.lo[k] + ((double)id[k] + 0.5) * sp;
                    if (!geom_inside(sc->geom, shp, x) ||
                        !(geom_distance(sc->geom, shp, x, NULL, NULL) > -depth))
                        continue;
                    int earlier = 0;
                    for (int q = 0; q < o && !earlier; q++)
                        earlier = geom_inside(sc->geom, sc->solids[q].shape_index, x);
                    if (earlier)
                        continue;
                    if ((st = append_particle(sim, x, zero, sim->model.mass0)) == SPH_OK)
                        ((uint8_t *)fields_data(&sim->reg, sim->f.wall))[sim->reg.n - 1] = 1;
                    if (st == SPH_OK && sim->f.solid >= 0) /* for force probes */
                        ((int64_t *)fields_data(&sim->reg, sim->f.solid))[sim->reg.n - 1] =
                            sc->nobstacles + o + 1;
                    if (st == SPH_OK) /* motion */
                        moving_tag(sim, sim->reg.n - 1, -1, o);
                }
    }
    return st;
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
            const int open_lo = sim->model.face_open[k][0], open_hi = sim->model.face_open[k][1];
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
            /* which solid the particle belongs to (0: the container walls), when a
             * measurement needs it */
            if (st == SPH_OK && sim->f.solid >= 0)
                ((int64_t *)fields_data(&sim->reg, sim->f.solid))[sim->reg.n - 1] = o + 1;
            if (st == SPH_OK) /* motion */
                moving_tag(sim, sim->reg.n - 1, o, -1);
        }
    }
    if (st == SPH_OK && sc->nsolids > 0) /* shapes */
        st = build_solid_walls(sim, L * sp);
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
        const size_t n0 = sim->reg.n;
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
            double v[3];
            if (in_obstacle(sc, x) || !shapes_fill(sc, b, x, v))
                continue;
            st = append_particle(sim, x, v, m);
            if (st == SPH_OK && sc->hydrostatic_start && density_of)
                hydrostatic_density(sim, b, x, density_of);
        }
        if (st == SPH_OK && sim->reg.n == n0 && b->shape_index >= 0)
            st = err_set(&sim->err, SPH_ERR_INPUT,
                         "%s: key 'fluid.blocks.%d.shape': shape '%s' leaves no lattice point "
                         "of the block's box filled (an empty region)",
                         sc->file, bi, b->shape);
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

/* Inlets: layer k of an inlet enters at t_k = start + k s / |u| (k = 0, 1, ...; none after
 * stop) on the face's lattice half a spacing downstream of the face, moved on by u (t - t_k)
 * when it is added at t >= t_k, so the layers stay exactly one spacing apart whatever the
 * step. Ids continue from next_id in inlet, layer and lattice order; the rank owning a
 * position adds the particle, every rank counts its id. The mass and the energy (kinetic +
 * potential) let in go to the step's statistics. */
sph_status build_inlets(sph_sim *sim, double t)
{
    const scene *sc = &sim->sc;
    const int dim = sc->dim;
    /* Every rank walks every entering lattice point in the same order, so these sums are
     * the same on every rank and for any rank count without a reduction. */
    double mass_in = 0.0, energy_in = 0.0;
    sph_status st = SPH_OK;
    for (int q = 0; q < sc->ninlets && st == SPH_OK; q++) {
        const scene_inlet *in = &sc->inlets[q];
        if (t < in->start)
            continue;
        const double sp = in->spacing > 0 ? in->spacing : sc->spacing;
        const int axis = scene_inlet_axis(in, dim);
        const double u = in->velocity[axis], speed = fabs(u);
        const double tt = (in->stop >= 0 && t > in->stop) ? in->stop : t;
        const int64_t due = (int64_t)floor((tt - in->start) * speed / sp) + 1;
        scene_box face = in->box; /* one lattice layer, downstream of the face */
        face.lo[axis] = u > 0 ? in->box.lo[axis] : in->box.lo[axis] - sp;
        face.hi[axis] = face.lo[axis] + sp;
        long nper[3];
        const size_t cnt = lattice_count(&face, sp, dim, nper);
        const double m = sim->model.mass0 * pow(sp / sc->spacing, dim);
        for (int64_t k = sim->build.inlet_layers[q]; k < due && st == SPH_OK; k++) {
            const double shift = u * (t - (in->start + (double)k * sp / speed));
            for (size_t p = 0; p < cnt && st == SPH_OK; p++) {
                double x[3] = {0, 0, 0}, h = 0.0, uu = 0.0;
                lattice_point(&face, sp, dim, nper, p, x);
                x[axis] += shift;
                for (int a = 0; a < dim; a++) {
                    h += (x[a] - sc->floor_point[a]) * sim->model.zhat[a];
                    uu += in->velocity[a] * in->velocity[a];
                }
                mass_in += m;
                energy_in += m * sim->model.g * h + 0.5 * m * uu;
                if (!decomp_owns(&sim->dc, x)) { /* another rank's: it takes the same id */
                    sim->build.next_id++;
                    continue;
                }
                st = append_particle(sim, x, in->velocity, m);
            }
        }
        if (due > sim->build.inlet_layers[q])
            sim->build.inlet_layers[q] = due;
    }
    sim->stats.inflow_mass = mass_in;
    sim->stats.inflow_energy = energy_in;
    return st;
}

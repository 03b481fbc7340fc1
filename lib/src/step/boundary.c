/* boundary: see boundary.h. */
#include "step/boundary.h"

#include "base/exact_sum.h"
#include "scene/motion.h"
#include "step/energy.h"

#include <stdlib.h>
#include <string.h>

/* motion: the collision with a moving solid, in its frame: x taken to the body's built
 * frame, put back on the surface there, the velocity relative to the surface's reflected;
 * *work gets m (v' - v) . v_surface (the work the solid does on the particle). Returns 1 if
 * the solid acted. */
static int moving_collision(const sph_sim *sim, int shp, const motion_state *ms, double lambda,
                            double m, double *x, double *v, double *vh, double *work)
{
    const int dim = sim->sc.dim;
    int hit = 0;
    for (int pass = 0; pass < 4; pass++) {
        double xw[3] = {0, 0, 0}, p[3], q[3] = {0, 0, 0}, nb[3] = {0, 0, 0};
        for (int k = 0; k < dim; k++)
            xw[k] = x[k];
        motion_to_body(ms, xw, p);
        if (dim == 2)
            p[2] = 0.0;
        if (!geom_inside(sim->sc.geom, shp, p) || !(geom_distance(sim->sc.geom, shp, p, q, nb) < 0.0))
            break;
        double xs[3], vs[3], n[3] = {0, 0, 0};
        motion_point(ms, q, xs, vs, NULL);
        for (int i = 0; i < 3; i++)
            for (int k = 0; k < 3; k++)
                n[i] += ms->R[i][k] * nb[k];
        for (int k = 0; k < dim; k++)
            x[k] = xs[k];
        double vr[3] = {0, 0, 0};
        for (int k = 0; k < dim; k++)
            vr[k] = v[k] - vs[k];
        boundary_reflect(dim, vr, n, lambda);
        for (int k = 0; k < dim; k++) {
            const double vn = vr[k] + vs[k];
            *work += m * (vn - v[k]) * vs[k];
            v[k] = vn;
        }
        if (vh) {
            for (int k = 0; k < dim; k++)
                vr[k] = vh[k] - vs[k];
            boundary_reflect(dim, vr, n, lambda);
            for (int k = 0; k < dim; k++)
                vh[k] = vr[k] + vs[k];
        }
        hit = 1;
    }
    return hit;
}

/* All walls on one particle; returns 1 if any wall acted. ms: the motions' states (NULL
 * without boundary.motions), m and *work: the particle's mass and the moving solids' work
 * on it. */
static int boundary_particle(const sph_sim *sim, double *x, double *v, double *vh,
                             const motion_state *ms, double m, double *work)
{
    const scene *sc = &sim->sc;
    const int dim = sc->dim;
    int hit = 0;
    if (sc->box_walls) {
        for (int k = 0; k < dim; k++) {
            /* No wall on the open top, an outlet or a periodic axis (the rate evaluation
             * wraps there). */
            const int open_lo = sim->model.face_open[k][0], open_hi = sim->model.face_open[k][1];
            double n[3] = {0, 0, 0};
            if (!open_lo && x[k] < sc->domain.lo[k]) {
                x[k] = sc->domain.lo[k];
                n[k] = 1.0;
            } else if (!open_hi && x[k] > sc->domain.hi[k]) {
                x[k] = sc->domain.hi[k];
                n[k] = -1.0;
            } else
                continue;
            boundary_reflect(dim, v, n, sc->box_restitution);
            if (vh)
                boundary_reflect(dim, vh, n, sc->box_restitution);
            hit = 1;
        }
    }
    for (int w = 0; w < sc->nplanes; w++) {
        const scene_plane *pl = &sc->planes[w];
        double s = 0.0;
        for (int k = 0; k < dim; k++)
            s += (x[k] - pl->point[k]) * pl->normal[k];
        if (s >= 0.0)
            continue;
        for (int k = 0; k < dim; k++)
            x[k] -= s * pl->normal[k];
        boundary_reflect(dim, v, pl->normal, pl->restitution);
        if (vh)
            boundary_reflect(dim, vh, pl->normal, pl->restitution);
        hit = 1;
    }
    /* shapes: solids, in list order; a particle inside is put back on the nearest surface
     * point and reflected about the outward normal there. A combination's nearest point can
     * lie inside another of its children: a few more passes settle it. */
    for (int o = 0; o < sc->nsolids; o++) {
        const int shp = sc->solids[o].shape_index;
        const int mk = ms ? motion_of(sc, -1, o) : -1;
        if (mk >= 0) { /* motion */
            hit |= moving_collision(sim, shp, &ms[mk], sc->solids[o].restitution, m, x, v, vh, work);
            continue;
        }
        for (int pass = 0; pass < 4; pass++) {
            double p[3] = {0, 0, 0}, n[3] = {0, 0, 0}, xx[3] = {0, 0, 0};
            for (int k = 0; k < dim; k++)
                xx[k] = x[k];
            /* inside first: it rejects a far particle by the shape's bounds, cheaply */
            if (!geom_inside(sc->geom, shp, xx) || !(geom_distance(sc->geom, shp, xx, p, n) < 0.0))
                break;
            for (int k = 0; k < dim; k++)
                x[k] = p[k];
            boundary_reflect(dim, v, n, sc->solids[o].restitution);
            if (vh)
                boundary_reflect(dim, vh, n, sc->solids[o].restitution);
            hit = 1;
        }
    }
    return hit;
}

double boundary_apply(sph_sim *sim)
{
    const size_t n = sim->reg.n;
    const int dim = sim->sc.dim;
    double *x = fields_data(&sim->reg, sim->f.pos);
    double *v = fields_data(&sim->reg, sim->f.vel);
    double *vh = sim->f.vel_aux >= 0 ? fields_data(&sim->reg, sim->f.vel_aux) : NULL;
    double *loss = sim->reg.scratch; /* one double per particle fits: scratch >= n * 8 */
    /* Wall particles sit outside the domain on purpose and never move. */
    const uint8_t *wall = sim->f.wall >= 0 ? fields_data(&sim->reg, sim->f.wall) : NULL;
    /* motion: the moving solids' surfaces at the step's end, and their work */
    const scene *sc = &sim->sc;
    motion_state ms[SCENE_MAX_ITEMS];
    double *work = NULL;
    const int moving = sc->nmotions > 0 && sc->nsolids > 0;
    if (moving) {
        for (int k = 0; k < sc->nmotions; k++)
            motion_eval(&sc->motions[k], sim->clock.time + sim->clock.dt, &ms[k]);
        work = calloc(n ? n : 1, sizeof *work);
    }
    const double *mass = fields_data(&sim->reg, sim->f.mass);
#pragma omp parallel for schedule(static) if(n >= SPH_PAR_MIN)
    for (size_t i = 0; i < n; i++) {
        double *xi = x + i * (size_t)dim, *vi = v + i * (size_t)dim;
        loss[i] = 0.0;
        if (wall && wall[i])
            continue;
        double before = energy_particle(sim, i, vi), wi = 0.0;
        if (boundary_particle(sim, xi, vi, vh ? vh + i * (size_t)dim : NULL, work ? ms : NULL,
                              mass[i], &wi)) {
            loss[i] = before - energy_particle(sim, i, vi);
            if (work) { /* E' - E = work - loss */
                loss[i] += wi;
                work[i] = wi;
            }
        }
    }
    if (moving) { /* collective: every rank sums, even one short of memory (no terms) */
        sim->motion.work += exact_sum(work, work ? n : 0);
        free(work);
    }
    return exact_sum(loss, n);
}

void boundary_outflow(sph_sim *sim)
{
    sim->stats.outflow_mass = sim->stats.outflow_energy = 0.0;
    const scene *sc = &sim->sc;
    if (sc->noutlets == 0)
        return;
    fields_registry *r = &sim->reg;
    const size_t n = r->n;
    const int dim = sc->dim;
    const double *x = fields_data(r, sim->f.pos), *v = fields_data(r, sim->f.vel);
    const double *m = fields_data(r, sim->f.mass);
    const uint8_t *wall = sim->f.wall >= 0 ? fields_data(r, sim->f.wall) : NULL;
    unsigned char *keep = malloc(n ? n : 1);
    double *buf = malloc(2 * (n ? n : 1) * sizeof *buf);
    size_t gone = 0;
    if (keep && buf) {
#pragma omp parallel for reduction(+ : gone) schedule(static) if(n >= SPH_PAR_MIN)
        for (size_t i = 0; i < n; i++) {
            int out = 0;
            for (int o = 0; o < sc->noutlets && !(wall && wall[i]); o++) {
                const int a = sc->outlets[o].face / 2, upper = sc->outlets[o].face % 2;
                const double xa = x[i * (size_t)dim + (size_t)a];
                out |= upper ? xa > sc->domain.hi[a] : xa < sc->domain.lo[a];
            }
            keep[i] = (unsigned char)!out;
            buf[i] = out ? m[i] : 0.0;
            buf[n + i] = out ? energy_particle(sim, i, v + i * (size_t)dim) : 0.0;
            gone += (size_t)out;
        }
    }
    /* collective: every rank sums, even one short of memory (no terms) */
    const size_t terms = keep && buf ? n : 0;
    sim->stats.outflow_mass = exact_sum(terms ? buf : NULL, terms);
    sim->stats.outflow_energy = exact_sum(terms ? buf + n : NULL, terms);
    if (gone > 0)
        fields_compact(r, keep);
    free(buf);
    free(keep);
}

/* The buffer of inlet q: the particles across its face (within its transverse extent) and
 * less than one kernel support downstream of it. */
static int in_inlet_buffer(const sph_sim *sim, const scene_inlet *in, const double *x)
{
    const int dim = sim->sc.dim, axis = scene_inlet_axis(in, dim);
    const double d = (x[axis] - in->box.lo[axis]) * (in->velocity[axis] > 0 ? 1.0 : -1.0);
    if (!(d >= 0.0 && d < sim->model.support))
        return 0;
    for (int a = 0; a < dim; a++)
        if (a != axis && (x[a] < in->box.lo[a] || x[a] > in->box.hi[a]))
            return 0;
    return 1;
}

void boundary_inlet_buffer(sph_sim *sim)
{
    const scene *sc = &sim->sc;
    if (sc->ninlets == 0)
        return;
    fields_registry *r = &sim->reg;
    const size_t n = r->n;
    const int dim = sc->dim;
    const double *x = fields_data(r, sim->f.pos);
    double *v = fields_data(r, sim->f.vel);
    double *vh = sim->f.vel_aux >= 0 ? fields_data(r, sim->f.vel_aux) : NULL;
    const uint8_t *wall = sim->f.wall >= 0 ? fields_data(r, sim->f.wall) : NULL;
    double *work = r->scratch; /* one double per particle fits: scratch >= n * 8 */
#pragma omp parallel for schedule(static) if(n >= SPH_PAR_MIN)
    for (size_t i = 0; i < n; i++) {
        work[i] = 0.0;
        if (wall && wall[i])
            continue;
        for (int q = 0; q < sc->ninlets; q++) {
            const scene_inlet *in = &sc->inlets[q];
            if (!in_inlet_buffer(sim, in, x + i * (size_t)dim))
                continue;
            double *vi = v + i * (size_t)dim;
            const double before = energy_particle(sim, i, vi);
            for (int k = 0; k < dim; k++) {
                vi[k] = in->velocity[k];
                if (vh)
                    vh[i * (size_t)dim + k] = in->velocity[k];
            }
            work[i] = energy_particle(sim, i, vi) - before;
            break;
        }
    }
    sim->stats.inflow_energy += exact_sum(work, n);
}

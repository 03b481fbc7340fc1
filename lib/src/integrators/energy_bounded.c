/* energy_bounded: the seed's energy-bounded two-step Euler (docs/METHOD.md (3.4)): per
 * particle an alpha in [0, 1] scales the internal forces' velocity change so that the
 * particle's mechanical energy stays within its budget, and the hand-on (3.4.4) passes each
 * particle's unused budget to the next in (cell, id) order (integrators/bounded.h holds the
 * alpha rules and the exact fixed-point scan).
 *
 * Invariants:
 * - XSPH is part of the internal velocity change alpha scales, so the bound holds with it;
 *   the scheduled forces' work along the unbounded path is granted to the budget.
 * - The scan runs on int64 fixed-point values in the global particle order, so its result
 *   does not depend on the thread or rank count; the fixed-point unit (energy_quantum) is
 *   set at the run's start and saved for restarts.
 * - Wall particles stay at rest, outside the bound and the hand-on chain. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "base/comm.h"
#include "base/exact_sum.h"
#include "integrators/bounded.h"
#include "integrators/integrator.h"
#include "integrators/update.h"
#include "step/energy.h"

typedef struct bounded_data {
    int budget;               /* B_i of the last step (J; tests read it) */
    int fixed;                /* d_i = B_i - E_i(1) in fixed point */
    int carry;                /* c_{i-1}, the carry each particle receives, in fixed point */
    bounded_scan_scale scale; /* the fixed-point unit */
} bounded_data;

/* The seed's energy-bounded two-step Euler (3.51-3.53) with the hand-on scan (3.4.4).
 * "Next particle" is the next one in the (cell, id) order of this step. The carry left
 * after the last particle is not handed anywhere: it is energy the step removes, logged as
 * carry_left. */
static sph_status bounded_step(sph_sim *sim, double dt)
{
    const int dim = sim->sc.dim;
    fields_registry *r = &sim->reg;
    const bounded_data *bd = sim->integ_data;
    const size_t n = r->n;
    double *x = fields_data(r, sim->f.pos), *v = fields_data(r, sim->f.vel);
    const double *a = fields_data(r, sim->f.acc);
    const double *m = fields_data(r, sim->f.mass);
    const double *s = sim->model.xsph ? fields_data(r, sim->f.xsph) : NULL;
    double *alpha = fields_data(r, sim->f.alpha), *budget = fields_data(r, bd->budget);
    int64_t *dfix = fields_data(r, bd->fixed), *carry = fields_data(r, bd->carry);
    const double eps = sim->sc.xsph_eps, g = sim->model.g;
    const double *z = sim->model.zhat;
    const bounded_scan_scale sc = bd->scale;
    const double *floor_pt = sim->sc.floor_point;
    /* Wall particles stay at rest outside the bound and the hand-on chain. */
    const uint8_t *wall = sim->f.wall >= 0 ? fields_data(r, sim->f.wall) : NULL;

    /* The scheduled forces' work per particle, until it is summed (the scratch buffer then
     * holds the bound's excess). */
    double *work_of = r->scratch;

    /* Pass 1: d_i = E_i^t + W_i - E_i(1), with W_i the scheduled forces' work along the
     * unbounded path, which the budget grants (the bound limits what internal forces add). */
#pragma omp parallel for schedule(static) if(n >= SPH_PAR_MIN)
    for (size_t i = 0; i < n; i++) {
        if (wall && wall[i]) {
            budget[i] = 0.0;
            dfix[i] = 0;
            work_of[i] = 0.0;
            continue;
        }
        double u[3] = {0, 0, 0}, wv[3] = {0, 0, 0}, hgt = 0.0, work = 0.0;
        for (int k = 0; k < dim; k++) {
            size_t q = i * (size_t)dim + (size_t)k;
            u[k] = v[q] + dt * sim->model.fext[k];
            wv[k] = dt * a[q] - (s ? eps * s[q] : 0.0);
            hgt += (x[q] - floor_pt[k]) * z[k];
            work += sim->model.fsched[k] * dt * u[k];
        }
        bounded_quad qd = bounded_energy_quad(dim, m[i], g, z, hgt, dt, u, wv);
        double e_now = energy_particle(sim, i, v + i * (size_t)dim);
        budget[i] = e_now + m[i] * work;
        dfix[i] = bounded_to_fixed(sc, budget[i] - bounded_eval(qd, 1.0));
        work_of[i] = m[i] * work;
    }
    sim->stats.forced_work = exact_sum(work_of, n);
    int64_t left = 0;
    if (sim->sc.hand_on) {
        /* Across ranks the global order is rank 0's particles, then rank 1's...: compose
         * the lower ranks' segment operators (exact integers) for this rank's first carry. */
        int64_t carry0 = 0;
        if (sim->dc.nranks > 1) {
            bounded_op mine = bounded_op_segment(dfix, n);
            int64_t pair[2] = {mine.a, mine.b};
            int64_t *all = malloc(sizeof *all * 2 * (size_t)sim->dc.nranks);
            if (!all)
                return err_set(&sim->err, SPH_ERR_RUNTIME, "out of memory (hand-on scan)");
            comm_allgather_l(pair, 2, all);
            int64_t c = 0;
            for (int q = 0; q < sim->dc.nranks; q++) {
                if (q == sim->dc.rank)
                    carry0 = c;
                bounded_op f = {all[2 * q], all[2 * q + 1]};
                c = bounded_op_apply(f, c);
            }
            free(all);
            left = c;
            if (n > 0)
                bounded_scan(dfix, carry, n, carry0);
        } else {
            left = bounded_scan(dfix, carry, n, 0);
        }
    } else
        memset(carry, 0, n * sizeof *carry);
    sim->stats.carry_left = bounded_from_fixed(sc, left);

    /* Pass 2: alpha against B_i = E_i^t + W_i + c_{i-1}, then v = u + alpha w, x += dt v. */
    double *excess = r->scratch; /* the work is summed: the buffer is free */
    size_t clamped = 0, infeasible = 0;
#pragma omp parallel for schedule(static) reduction(+ : clamped, infeasible) if(n >= SPH_PAR_MIN)
    for (size_t i = 0; i < n; i++) {
        if (wall && wall[i]) {
            alpha[i] = 1.0;
            excess[i] = 0.0;
            continue;
        }
        double u[3] = {0, 0, 0}, wv[3] = {0, 0, 0}, hgt = 0.0;
        for (int k = 0; k < dim; k++) {
            size_t q = i * (size_t)dim + (size_t)k;
            u[k] = v[q] + dt * sim->model.fext[k];
            wv[k] = dt * a[q] - (s ? eps * s[q] : 0.0);
            hgt += (x[q] - floor_pt[k]) * z[k];
        }
        bounded_quad qd = bounded_energy_quad(dim, m[i], g, z, hgt, dt, u, wv);
        double b = budget[i] + bounded_from_fixed(sc, carry[i]);
        bounded_case why;
        double al = bounded_alpha(qd, b, &why);
        alpha[i] = al;
        budget[i] = b;
        double e_new = bounded_eval(qd, al);
        excess[i] = e_new > b ? e_new - b : 0.0;
        if (why == BOUNDED_CLAMPED0 || why == BOUNDED_NOROOT || why == BOUNDED_ABOVE1)
            infeasible++;
        if (al < 1.0 - sim->sc.alpha_clamp_tol)
            clamped++;
        for (int k = 0; k < dim; k++) {
            size_t q = i * (size_t)dim + (size_t)k;
            v[q] = u[k] + al * wv[k];
            x[q] += dt * v[q];
        }
    }
    sim->stats.bound_excess = exact_sum(excess, n);
    sim->stats.infeasible = infeasible;
    sim->stats.alpha_clamped = clamped;
    update_internal_energy(sim, dt);
    if (sim->model.continuity) {
        /* The kick each particle took is alpha_i of the full one: its density follows that
         * (its neighbours' alphas are not known to this loop; alpha_j = alpha_i is assumed). */
        double *rho = fields_data(r, sim->f.rho);
        const double *dr = fields_data(r, sim->f.drho), *dk = fields_data(r, sim->f.drho_kick);
#pragma omp parallel for schedule(static) if(n >= SPH_PAR_MIN)
        for (size_t i = 0; i < n; i++)
            rho[i] += dt * (dr[i] + alpha[i] * dt * dk[i]);
    }
    return SPH_OK;
}


static int bounded_register(sph_sim *sim)
{
    bounded_data *bd = calloc(1, sizeof *bd);
    if (!bd)
        return 0;
    sim->integ_data = bd;
    fields_registry *r = &sim->reg;
    sim->f.alpha = fields_add(r, "alpha", "1", FIELD_F64, 1, FIELD_SORT | FIELD_OUTPUT);
    bd->budget = fields_add(r, "energy_budget", "J", FIELD_F64, 1, FIELD_SORT);
    bd->fixed = fields_add(r, "bounded_fixed", "1", FIELD_I64, 1, FIELD_SORT);
    bd->carry = fields_add(r, "bounded_carry", "1", FIELD_I64, 1, FIELD_SORT);
    return sim->f.alpha >= 0 && bd->budget >= 0 && bd->fixed >= 0 && bd->carry >= 0;
}

/* The fixed-point unit of the hand-on scan, from the largest particle energy scale at the
 * start (the domain's extent bounds the potential part). */
static void bounded_start(sph_sim *sim)
{
    const scene *sc = &sim->sc;
    double hmax = 0.0;
    for (int k = 0; k < sc->dim; k++)
        hmax += fabs(sc->domain.hi[k] - sc->domain.lo[k]);
    double vmax = 1.0;
    ((bounded_data *)sim->integ_data)->scale =
        bounded_scale_for(sim->model.mass0 * (sim->model.g * hmax + 0.5 * vmax * vmax));
}

static void bounded_save(const sph_sim *sim, io_meta *m)
{
    io_meta_put_d(m, "energy_quantum", &((const bounded_data *)sim->integ_data)->scale.quantum, 1);
}

static sph_status bounded_restore(sph_sim *sim, const io_meta *m, const char *path)
{
    const io_attr *a = io_meta_get(m, "energy_quantum");
    if (!a)
        return err_set(&sim->err, SPH_ERR_INPUT, "%s: not an energy-bounded run's snapshot "
                       "(attribute energy_quantum missing)", path);
    /* The fixed-point unit of every budget and carry: 0, negative or NaN would divide by
     * it or flip every sign. */
    if (a->is_int != IO_ATTR_DOUBLE || !isfinite(a->d[0]) || !(a->d[0] > 0))
        return err_set(&sim->err, SPH_ERR_INPUT, "%s: attribute energy_quantum holds %g (must be "
                       "finite and > 0)", path, a->is_int == IO_ATTR_DOUBLE ? a->d[0] : 0.0);
    ((bounded_data *)sim->integ_data)->scale.quantum = a->d[0];
    return SPH_OK;
}

const integrator_ops integrator_energy_bounded = {
    .name = "energy-bounded",
    .id = INTEG_BOUNDED,
    .density_kick = 1,
    .register_fields = bounded_register,
    .start = bounded_start,
    .step = bounded_step,
    .save = bounded_save,
    .restore = bounded_restore,
};

/* The per-particle budget of the last step, for tests: -1 when the integrator is another. */
int energy_bounded_budget_field(const sph_sim *sim)
{
    return sim->integ == &integrator_energy_bounded ? ((const bounded_data *)sim->integ_data)->budget
                                                    : -1;
}

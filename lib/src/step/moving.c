/* moving: see moving.h. */
#include "step/moving.h"

#include <stdlib.h>

#include "base/comm.h"
#include "base/exact_sum.h"
#include "scene/motion.h"
#include "schemes/scheme.h"

int moving_register_fields(sph_sim *sim)
{
    sim_motion *mo = &sim->motion;
    mo->f_body = mo->f_ref = mo->f_accel = -1;
    mo->stage_time = mo->power = mo->work = 0.0;
    const scene *sc = &sim->sc;
    if (sc->nmotions == 0 || !sim->model.walls)
        return 1;
    const unsigned st = FIELD_SORT | FIELD_RESTART;
    if ((mo->f_body = fields_add(&sim->reg, "motion_body", "1", FIELD_U8, 1, st | FIELD_HALO)) < 0 ||
        (mo->f_ref = fields_add(&sim->reg, "motion_ref", "m", FIELD_F64, sc->dim, st)) < 0)
        return 0;
    if (sim->model.adami &&
        (mo->f_accel = fields_add(&sim->reg, "motion_accel", "m/s^2", FIELD_F64, sc->dim,
                                  FIELD_SORT)) < 0)
        return 0;
    return 1;
}

void moving_tag(sph_sim *sim, size_t i, int obstacle, int solid)
{
    const sim_motion *mo = &sim->motion;
    if (sim->sc.nmotions == 0 || mo->f_body < 0)
        return;
    const int k = motion_of(&sim->sc, obstacle, solid);
    const int dim = sim->sc.dim;
    ((uint8_t *)fields_data(&sim->reg, mo->f_body))[i] = (uint8_t)(k + 1);
    const double *x = (const double *)fields_data(&sim->reg, sim->f.pos) + i * (size_t)dim;
    double *ref = (double *)fields_data(&sim->reg, mo->f_ref) + i * (size_t)dim;
    for (int a = 0; a < dim; a++)
        ref[a] = x[a];
}

void moving_apply(sph_sim *sim, double t)
{
    const scene *sc = &sim->sc;
    const sim_motion *mo = &sim->motion;
    if (sc->nmotions == 0 || mo->f_body < 0)
        return;
    motion_state st[SCENE_MAX_ITEMS];
    for (int k = 0; k < sc->nmotions; k++)
        motion_eval(&sc->motions[k], t, &st[k]);
    fields_registry *r = &sim->reg;
    const size_t n = r->n;
    const int dim = sc->dim;
    const uint8_t *body = fields_data(r, mo->f_body);
    const double *ref = fields_data(r, mo->f_ref);
    double *x = fields_data(r, sim->f.pos), *v = fields_data(r, sim->f.vel);
    double *vh = sim->f.vel_aux >= 0 ? fields_data(r, sim->f.vel_aux) : NULL;
    double *acc = mo->f_accel >= 0 ? fields_data(r, mo->f_accel) : NULL;
#pragma omp parallel for schedule(static) if(n >= SPH_PAR_MIN)
    for (size_t i = 0; i < n; i++) {
        if (!body[i]) {
            if (acc)
                for (int a = 0; a < dim; a++)
                    acc[i * (size_t)dim + a] = 0.0;
            continue;
        }
        double p[3] = {0, 0, 0}, xx[3], vv[3], aa[3];
        for (int a = 0; a < dim; a++)
            p[a] = ref[i * (size_t)dim + a];
        motion_point(&st[body[i] - 1], p, xx, vv, aa);
        for (int a = 0; a < dim; a++) {
            x[i * (size_t)dim + a] = xx[a];
            v[i * (size_t)dim + a] = vv[a];
            if (vh)
                vh[i * (size_t)dim + a] = vv[a];
            if (acc)
                acc[i * (size_t)dim + a] = aa[a];
        }
    }
}

void moving_power(sph_sim *sim)
{
    const sim_motion *mo = &sim->motion;
    if (sim->sc.nmotions == 0 || mo->f_body < 0 || !sim->scheme->wall_forces)
        return;
    fields_registry *r = &sim->reg;
    const size_t n = r->n, lo = sim->dc.halo_lo, hi = n - sim->dc.halo_hi;
    const int dim = sim->sc.dim;
    double *f = malloc((n ? n : 1) * (size_t)dim * sizeof *f);
    double *pw = malloc((n ? n : 1) * sizeof *pw);
    size_t terms = 0;
    if (f && pw) {
        sim->scheme->wall_forces(sim, f);
        const uint8_t *body = fields_data(r, mo->f_body);
        const double *v = fields_data(r, sim->f.vel);
        for (size_t i = lo; i < hi; i++) {
            double s = 0.0;
            if (body[i])
                for (int a = 0; a < dim; a++)
                    s -= f[i * (size_t)dim + a] * v[i * (size_t)dim + a];
            pw[terms++] = s;
        }
    } else
        sim->pass_failed = 1;
    /* collective: every rank sums, even one short of memory (no terms) */
    sim->motion.power = exact_sum(pw, f && pw ? terms : 0);
    free(f);
    free(pw);
}

sph_status moving_end_step(sph_sim *sim, double dt)
{
    if (sim->sc.nmotions == 0)
        return SPH_OK;
    const double t = sim->clock.time + dt;
    moving_apply(sim, t);
    sim->motion.work = sim->motion.power * dt;
    if (sim->motion.f_body < 0)
        return SPH_OK;
    /* A moving body's wall particles stay within a kernel support of the domain (the grid's
     * reach): one that leaves it is the scene's error, named with the motion. */
    const scene *sc = &sim->sc;
    const fields_registry *r = &sim->reg;
    const uint8_t *body = fields_data(r, sim->motion.f_body);
    const double *x = fields_data(r, sim->f.pos);
    const double slack = sim->model.support;
    const int dim = sc->dim;
    long bad = -1;
    for (size_t i = 0; i < r->n && bad < 0; i++)
        for (int a = 0; body[i] && a < dim; a++) {
            const double xa = x[i * (size_t)dim + a];
            if (!(xa >= sc->domain.lo[a] - slack && xa <= sc->domain.hi[a] + slack))
                bad = body[i] - 1;
        }
    sph_status st = SPH_OK;
    if (bad >= 0)
        st = err_set(&sim->err, SPH_ERR_INPUT,
                     "%s: step %ld (t = %.6g s): the body moved by boundary.motions.%ld has "
                     "left the domain (more than a kernel support outside it): keep its motion "
                     "inside",
                     sc->file, sim->clock.step, t, bad);
    return comm_agree(st, &sim->err);
}

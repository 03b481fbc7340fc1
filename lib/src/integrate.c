/* integrate: see integrate.h. */
#include "integrate.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "bounded.h"
#include "base/comm.h"

static int register_stage_fields(sph_sim *sim)
{
    fields_registry *r = &sim->reg;
    const int dim = sim->sc.dim;
    switch (sim->sc.integrator) {
    case INTEG_MODEULER:
    case INTEG_MIDPOINT:
        sim->f_x0 = fields_add(r, "stage_x0", "m", FIELD_F64, dim, FIELD_SORT);
        sim->f_v0 = fields_add(r, "stage_v0", "m/s", FIELD_F64, dim, FIELD_SORT);
        sim->f_kv = fields_add(r, "stage_a1", "m/s^2", FIELD_F64, dim, FIELD_SORT);
        return sim->f_x0 >= 0 && sim->f_v0 >= 0 && sim->f_kv >= 0;
    case INTEG_RK4:
        sim->f_x0 = fields_add(r, "stage_x0", "m", FIELD_F64, dim, FIELD_SORT);
        sim->f_v0 = fields_add(r, "stage_v0", "m/s", FIELD_F64, dim, FIELD_SORT);
        sim->f_kx = fields_add(r, "stage_kx", "m", FIELD_F64, dim, FIELD_SORT);
        sim->f_kv = fields_add(r, "stage_kv", "m/s", FIELD_F64, dim, FIELD_SORT);
        return sim->f_x0 >= 0 && sim->f_v0 >= 0 && sim->f_kx >= 0 && sim->f_kv >= 0;
    case INTEG_LEAPFROG:
        sim->f_vhalf = fields_add(r, "velocity_half", "m/s", FIELD_F64, dim,
                                  FIELD_SORT | FIELD_HALO | FIELD_RESTART);
        return sim->f_vhalf >= 0;
    case INTEG_BOUNDED:
        sim->f_alpha = fields_add(r, "alpha", "1", FIELD_F64, 1, FIELD_SORT | FIELD_OUTPUT);
        sim->f_budget = fields_add(r, "energy_budget", "J", FIELD_F64, 1, FIELD_SORT);
        sim->f_x0 = fields_add(r, "bounded_fixed", "1", FIELD_I64, 1, FIELD_SORT);
        sim->f_v0 = fields_add(r, "bounded_carry", "1", FIELD_I64, 1, FIELD_SORT);
        return sim->f_alpha >= 0 && sim->f_budget >= 0 && sim->f_x0 >= 0 && sim->f_v0 >= 0;
    default: return 1;
    }
}

int integrate_register_fields(sph_sim *sim)
{
    if (!register_stage_fields(sim))
        return 0;
    /* The integrated density needs its own stage scratch in the multi-stage schemes. */
    const scene_integrator it = sim->sc.integrator;
    if (sim->pass.continuity && (it == INTEG_MODEULER || it == INTEG_MIDPOINT || it == INTEG_RK4)) {
        sim->f_rho0 = fields_add(&sim->reg, "stage_rho0", "kg/m^3", FIELD_F64, 1, FIELD_SORT);
        sim->f_krho = fields_add(&sim->reg, "stage_krho", "kg/m^3/s", FIELD_F64, 1, FIELD_SORT);
        return sim->f_rho0 >= 0 && sim->f_krho >= 0;
    }
    return 1;
}

double integrate_cfl_dt(const sph_sim *sim)
{
    const size_t n = sim->reg.n;
    const int dim = sim->sc.dim;
    const double *v = fields_data(&sim->reg, sim->f_vel);
    const double *a = fields_data(&sim->reg, sim->f_acc);
    double vmax2 = 0.0, amax2 = 0.0;
    /* max is exact, so the reduction order cannot change the result. */
#pragma omp parallel for reduction(max : vmax2, amax2) schedule(static) if(n >= SPH_PAR_MIN)
    for (size_t i = 0; i < n; i++) {
        double vv = 0.0, aa = 0.0;
        for (int k = 0; k < dim; k++) {
            double ak = a[i * (size_t)dim + k] + sim->fext[k];
            vv += v[i * (size_t)dim + k] * v[i * (size_t)dim + k];
            aa += ak * ak;
        }
        vmax2 = vv > vmax2 ? vv : vmax2;
        amax2 = aa > amax2 ? aa : amax2;
    }
    vmax2 = comm_max_d(vmax2); /* exact: every rank gets the one-rank value */
    amax2 = comm_max_d(amax2);
    /* Sound speed of p = k (rho - rho_0): c^2 = dp/drho = k; the wcsph scheme's c_0. */
    const double h = sim->kd.h, c = sim->pass.wcsph ? sim->sc.sound_speed : sqrt(sim->sc.stiffness);
    double dt = sim->sc.dt;
    double dtv = sim->sc.cfl * h / (c + sqrt(vmax2));
    if (dtv < dt)
        dt = dtv;
    if (amax2 > 0.0) {
        /* Monaghan's force criterion; the graphics scheme keeps its fixed 0.25. */
        double dta = (sim->pass.wcsph ? sim->sc.cfl : 0.25) * sqrt(h / sqrt(amax2));
        if (dta < dt)
            dt = dta;
    }
    if (!sim->pass.wcsph && sim->pass.viscosity && sim->sc.viscosity > 0.0 &&
        sim->sc.rest_density > 0.0) {
        double dtmu = 0.125 * h * h * sim->sc.rest_density / sim->sc.viscosity;
        if (dtmu < dt)
            dt = dtmu;
    }
    return dt;
}

static void apply_xsph(sph_sim *sim, double *v)
{
    if (!sim->pass.xsph)
        return;
    const size_t nd = sim->reg.n * (size_t)sim->sc.dim;
    const double *s = fields_data(&sim->reg, sim->f_xsph);
    const double eps = sim->sc.xsph_eps;
#pragma omp parallel for schedule(static) if(nd >= SPH_PAR_MIN)
    for (size_t k = 0; k < nd; k++)
        v[k] -= eps * s[k];
}

static void advance_energy(sph_sim *sim, double dt)
{
    if (!sim->pass.internal_energy)
        return;
    const size_t n = sim->reg.n;
    double *e = fields_data(&sim->reg, sim->f_e);
    const double *de = fields_data(&sim->reg, sim->f_de);
#pragma omp parallel for schedule(static) if(n >= SPH_PAR_MIN)
    for (size_t i = 0; i < n; i++)
        e[i] += dt * de[i];
}

/* Continuity in the one-stage integrators: rho += dt (d rho/dt + kick dt d(d rho/dt)/dt along
 * the kick), i.e. the rate at the velocity after the kick (kick = 1, Euler and energy-bounded)
 * or at the half step (kick = 1/2, leap-frog), so that density and velocity form a symplectic
 * pair (physics_continuity_kick); the energy-bounded integrator scales the kick by each
 * particle's alpha (step_bounded). Adami walls' rates are 0: their density is set from the
 * fluid at the next rates call. */
static void advance_density(sph_sim *sim, double dt, double kick)
{
    if (!sim->pass.continuity)
        return;
    const size_t n = sim->reg.n;
    double *rho = fields_data(&sim->reg, sim->f_rho);
    const double *dr = fields_data(&sim->reg, sim->f_drho);
    const double *dk = fields_data(&sim->reg, sim->f_drho_kick);
    const double c = kick * dt;
#pragma omp parallel for schedule(static) if(n >= SPH_PAR_MIN)
    for (size_t i = 0; i < n; i++)
        rho[i] += dt * (dr[i] + c * dk[i]);
}

/* Multi-stage continuity: stage `s` of the scheme sets rho from the saved rho0 and the
 * current rate, as the x and v loops do. mode 0: first stage of Heun/midpoint (krho = rate,
 * rho = rho0 + c rate); 1: Heun's end (rho0 + c (krho + rate)); 2: midpoint's end
 * (rho0 + c rate); 3: RK4 stage with weight w (krho += w rate, or = at w < 0) and
 * rho = rho0 + c rate, or at the end (c < 0) rho0 + dt/6 krho. */
static void stage_density(sph_sim *sim, int mode, double c, double w, double dt)
{
    if (!sim->pass.continuity)
        return;
    const size_t n = sim->reg.n;
    double *rho = fields_data(&sim->reg, sim->f_rho);
    const double *dr = fields_data(&sim->reg, sim->f_drho);
    const double *r0 = fields_data(&sim->reg, sim->f_rho0);
    double *kr = fields_data(&sim->reg, sim->f_krho);
#pragma omp parallel for schedule(static) if(n >= SPH_PAR_MIN)
    for (size_t i = 0; i < n; i++) {
        switch (mode) {
        case 0:
            kr[i] = dr[i];
            rho[i] = r0[i] + c * dr[i];
            break;
        case 1: rho[i] = r0[i] + c * (kr[i] + dr[i]); break;
        case 2: rho[i] = r0[i] + c * dr[i]; break;
        default:
            kr[i] = w < 0.0 ? dr[i] : kr[i] + w * dr[i];
            rho[i] = c < 0.0 ? r0[i] + dt / 6.0 * kr[i] : r0[i] + c * dr[i];
        }
    }
}

/* Work done by the scheduled forces on the displacement dx = x_new - x_old (J), summed in
 * particle order. Uses the registry scratch as a per-particle buffer. */
static double scheduled_work(sph_sim *sim, const double *xold, const double *xnew)
{
    const int dim = sim->sc.dim;
    double fs2 = 0.0;
    for (int k = 0; k < dim; k++)
        fs2 += sim->fsched[k] * sim->fsched[k];
    if (fs2 == 0.0)
        return 0.0;
    const size_t n = sim->reg.n;
    const double *m = fields_data(&sim->reg, sim->f_mass);
    double *w = sim->reg.scratch;
#pragma omp parallel for schedule(static) if(n >= SPH_PAR_MIN)
    for (size_t i = 0; i < n; i++) {
        double s = 0.0;
        for (int k = 0; k < dim; k++)
            s += sim->fsched[k] * (xnew[i * (size_t)dim + k] - xold[i * (size_t)dim + k]);
        w[i] = m[i] * s;
    }
    return sim_sum(w, n);
}

/* Semi-implicit Euler (4.16, 4.17): v += dt a, x += dt v_new. */
static sph_status step_euler(sph_sim *sim, double dt)
{
    const size_t nd = sim->reg.n * (size_t)sim->sc.dim;
    const int dim = sim->sc.dim;
    double *x = fields_data(&sim->reg, sim->f_pos), *v = fields_data(&sim->reg, sim->f_vel);
    const double *a = fields_data(&sim->reg, sim->f_acc);
    double fs2 = 0.0;
    for (int k = 0; k < dim; k++)
        fs2 += sim->fsched[k] * sim->fsched[k];
    double work = 0.0;
    const double *m = fields_data(&sim->reg, sim->f_mass);
    double *w = fs2 > 0.0 ? sim->reg.scratch : NULL;
#pragma omp parallel for schedule(static) if(nd >= SPH_PAR_MIN)
    for (size_t k = 0; k < nd; k++)
        v[k] += dt * (a[k] + sim->fext[k % (size_t)dim]);
    apply_xsph(sim, v);
#pragma omp parallel for schedule(static) if(sim->reg.n >= SPH_PAR_MIN)
    for (size_t i = 0; i < sim->reg.n; i++) {
        double s = 0.0;
        for (int k = 0; k < dim; k++) {
            double dx = dt * v[i * (size_t)dim + k];
            x[i * (size_t)dim + k] += dx;
            s += sim->fsched[k] * dx;
        }
        if (w)
            w[i] = m[i] * s;
    }
    if (w)
        work = sim_sum(w, sim->reg.n);
    sim->stats.forced_work = work;
    advance_energy(sim, dt);
    advance_density(sim, dt, 1.0);
    return SPH_OK;
}

/* Copies x, v into the stage-0 scratch. */
static void save_state(sph_sim *sim)
{
    size_t bytes = sim->reg.n * (size_t)sim->sc.dim * sizeof(double);
    memcpy(fields_data(&sim->reg, sim->f_x0), fields_data(&sim->reg, sim->f_pos), bytes);
    memcpy(fields_data(&sim->reg, sim->f_v0), fields_data(&sim->reg, sim->f_vel), bytes);
    if (sim->pass.continuity)
        memcpy(fields_data(&sim->reg, sim->f_rho0), fields_data(&sim->reg, sim->f_rho),
               sim->reg.n * sizeof(double));
}

/* Modified Euler (Heun) and midpoint: two rate evaluations.
 * Heun:     x* = x0 + dt v0, v* = v0 + dt a(x0,v0); x = x0 + dt/2 (v0 + v*),
 *           v = v0 + dt/2 (a0 + a*)
 * midpoint: x* = x0 + dt/2 v0, v* = v0 + dt/2 a(x0,v0); x = x0 + dt v*, v = v0 + dt a*. */
static sph_status step_two_stage(sph_sim *sim, double dt, int heun)
{
    const int dim = sim->sc.dim;
    fields_registry *r = &sim->reg;
    apply_xsph(sim, fields_data(r, sim->f_vel));
    save_state(sim);
    advance_energy(sim, dt);
    double *x = fields_data(r, sim->f_pos), *v = fields_data(r, sim->f_vel);
    double *a1 = fields_data(r, sim->f_kv);
    const double *a = fields_data(r, sim->f_acc);
    const double c = heun ? dt : 0.5 * dt;
    size_t nd = r->n * (size_t)dim;
#pragma omp parallel for schedule(static) if(nd >= SPH_PAR_MIN)
    for (size_t k = 0; k < nd; k++) {
        double ak = a[k] + sim->fext[k % (size_t)dim];
        a1[k] = ak;
        x[k] += c * v[k];
        v[k] += c * ak;
    }
    stage_density(sim, 0, c, 0.0, dt);
    sph_status st = sim_rates(sim);
    if (st != SPH_OK)
        return st;
    x = fields_data(r, sim->f_pos);
    v = fields_data(r, sim->f_vel);
    a1 = fields_data(r, sim->f_kv);
    a = fields_data(r, sim->f_acc);
    const double *x0 = fields_data(r, sim->f_x0), *v0 = fields_data(r, sim->f_v0);
    nd = r->n * (size_t)dim;
#pragma omp parallel for schedule(static) if(nd >= SPH_PAR_MIN)
    for (size_t k = 0; k < nd; k++) {
        double a2 = a[k] + sim->fext[k % (size_t)dim];
        if (heun) {
            x[k] = x0[k] + 0.5 * dt * (v0[k] + v[k]);
            v[k] = v0[k] + 0.5 * dt * (a1[k] + a2);
        } else {
            x[k] = x0[k] + dt * v[k];
            v[k] = v0[k] + dt * a2;
        }
    }
    stage_density(sim, heun ? 1 : 2, heun ? 0.5 * dt : dt, 0.0, dt);
    sim->stats.forced_work = scheduled_work(sim, x0, x);
    return SPH_OK;
}

/* Classical RK4 on (x, v): k1..k4 of dx/dt = v and dv/dt = a(x, v). */
static sph_status step_rk4(sph_sim *sim, double dt)
{
    const int dim = sim->sc.dim;
    fields_registry *r = &sim->reg;
    apply_xsph(sim, fields_data(r, sim->f_vel));
    save_state(sim);
    advance_energy(sim, dt);
    static const double stage_c[3] = {0.5, 0.5, 1.0};
    static const double weight[4] = {1.0, 2.0, 2.0, 1.0};
    for (int s = 0; s < 4; s++) {
        if (s > 0) {
            sph_status st = sim_rates(sim);
            if (st != SPH_OK)
                return st;
        }
        double *x = fields_data(r, sim->f_pos), *v = fields_data(r, sim->f_vel);
        double *kx = fields_data(r, sim->f_kx), *kv = fields_data(r, sim->f_kv);
        const double *a = fields_data(r, sim->f_acc);
        const double *x0 = fields_data(r, sim->f_x0), *v0 = fields_data(r, sim->f_v0);
        const size_t nd = r->n * (size_t)dim;
        const double wgt = weight[s];
        const int last = s == 3;
        const double c = last ? 0.0 : stage_c[s];
#pragma omp parallel for schedule(static) if(nd >= SPH_PAR_MIN)
        for (size_t k = 0; k < nd; k++) {
            double ak = a[k] + sim->fext[k % (size_t)dim];
            double vk = v[k];
            if (s == 0) {
                kx[k] = vk;
                kv[k] = ak;
            } else {
                kx[k] += wgt * vk;
                kv[k] += wgt * ak;
            }
            if (!last) {
                x[k] = x0[k] + c * dt * vk;
                v[k] = v0[k] + c * dt * ak;
            } else {
                x[k] = x0[k] + dt / 6.0 * kx[k];
                v[k] = v0[k] + dt / 6.0 * kv[k];
            }
        }
        stage_density(sim, 3, last ? -1.0 : c * dt, s == 0 ? -1.0 : wgt, dt);
    }
    sim->stats.forced_work =
        scheduled_work(sim, fields_data(r, sim->f_x0), fields_data(r, sim->f_pos));
    return SPH_OK;
}

/* Leap-frog (4.18-4.20): v^{t+1/2} = v^{t-1/2} + dt a^t, x^{t+1} = x^t + dt v^{t+1/2},
 * started by a half step of Euler backwards (v^{-1/2} = v^0 - dt/2 a^0). The velocity the
 * rates see at t+1 (viscosity, XSPH) is v^{t+1/2} + dt/2 a^t, since the seed's average
 * (v^{t+1/2} + v^{t+3/2})/2 is known only after the next step. */
static sph_status step_leapfrog(sph_sim *sim, double dt)
{
    const int dim = sim->sc.dim;
    fields_registry *r = &sim->reg;
    double *x = fields_data(r, sim->f_pos), *v = fields_data(r, sim->f_vel);
    double *vh = fields_data(r, sim->f_vhalf);
    const double *a = fields_data(r, sim->f_acc);
    const size_t n = r->n, nd = n * (size_t)dim;
    if (!sim->leapfrog_started) {
#pragma omp parallel for schedule(static) if(nd >= SPH_PAR_MIN)
        for (size_t k = 0; k < nd; k++)
            vh[k] = v[k] - 0.5 * dt * (a[k] + sim->fext[k % (size_t)dim]);
        sim->leapfrog_started = 1;
    }
    const double *s = sim->pass.xsph ? fields_data(r, sim->f_xsph) : NULL;
    const double eps = sim->sc.xsph_eps;
    const double *m = fields_data(r, sim->f_mass);
    double *w = r->scratch;
#pragma omp parallel for schedule(static) if(n >= SPH_PAR_MIN)
    for (size_t i = 0; i < n; i++) {
        double work = 0.0;
        for (int k = 0; k < dim; k++) {
            size_t q = i * (size_t)dim + (size_t)k;
            double ak = a[q] + sim->fext[k];
            vh[q] += dt * ak;
            if (s)
                vh[q] -= eps * s[q];
            x[q] += dt * vh[q];
            v[q] = vh[q] + 0.5 * dt * ak;
            work += sim->fsched[k] * dt * vh[q];
        }
        w[i] = m[i] * work;
    }
    sim->stats.forced_work = sim_sum(w, n);
    advance_energy(sim, dt);
    advance_density(sim, dt, 0.5);
    return SPH_OK;
}

/* The seed's energy-bounded two-step Euler (3.51-3.53) with the hand-on scan (3.4.4).
 * "Next particle" is the next one in the (cell, id) order of this step. The carry left
 * after the last particle is not handed anywhere: it is energy the step removes, logged as
 * carry_left. */
static sph_status step_bounded(sph_sim *sim, double dt)
{
    const int dim = sim->sc.dim;
    fields_registry *r = &sim->reg;
    const size_t n = r->n;
    double *x = fields_data(r, sim->f_pos), *v = fields_data(r, sim->f_vel);
    const double *a = fields_data(r, sim->f_acc);
    const double *m = fields_data(r, sim->f_mass);
    const double *s = sim->pass.xsph ? fields_data(r, sim->f_xsph) : NULL;
    double *alpha = fields_data(r, sim->f_alpha), *budget = fields_data(r, sim->f_budget);
    int64_t *dfix = fields_data(r, sim->f_x0), *carry = fields_data(r, sim->f_v0);
    const double eps = sim->sc.xsph_eps, g = sim->g;
    double z[3] = {sim->zhat[0], sim->zhat[1], sim->zhat[2]};
    const bounded_scan_scale sc = sim->scale;
    const double *floor_pt = sim->sc.floor_point;
    /* Wall particles stay at rest outside the bound and the hand-on chain. */
    const uint8_t *wall = sim->f_wall >= 0 ? fields_data(r, sim->f_wall) : NULL;

    /* Pass 1: d_i = E_i^t + W_i - E_i(1), with W_i the scheduled forces' work along the
     * unbounded path, which the budget grants (the bound limits what internal forces add). */
#pragma omp parallel for schedule(static) if(n >= SPH_PAR_MIN)
    for (size_t i = 0; i < n; i++) {
        if (wall && wall[i]) {
            budget[i] = 0.0;
            dfix[i] = 0;
            alpha[i] = 0.0; /* no work: the stash below */
            continue;
        }
        double u[3] = {0, 0, 0}, wv[3] = {0, 0, 0}, hgt = 0.0, work = 0.0;
        for (int k = 0; k < dim; k++) {
            size_t q = i * (size_t)dim + (size_t)k;
            u[k] = v[q] + dt * sim->fext[k];
            wv[k] = dt * a[q] - (s ? eps * s[q] : 0.0);
            hgt += (x[q] - floor_pt[k]) * z[k];
            work += sim->fsched[k] * dt * u[k];
        }
        bounded_quad qd = bounded_energy_quad(dim, m[i], g, z, hgt, dt, u, wv);
        double e_now = sim_particle_energy(sim, i, v + i * (size_t)dim);
        budget[i] = e_now + m[i] * work;
        dfix[i] = bounded_to_fixed(sc, budget[i] - bounded_eval(qd, 1.0));
        alpha[i] = m[i] * work; /* stash the work for the stats below */
    }
    sim->stats.forced_work = sim_sum(alpha, n);
    int64_t left = 0;
    if (sim->sc.hand_on) {
        /* Across ranks the global order is rank 0's particles, then rank 1's...: compose
         * the lower ranks' segment operators (exact integers) for this rank's first carry. */
        int64_t carry0 = 0;
        if (sim->nranks > 1) {
            bounded_op mine = bounded_op_segment(dfix, n);
            int64_t pair[2] = {mine.a, mine.b};
            int64_t *all = malloc(sizeof *all * 2 * (size_t)sim->nranks);
            if (!all)
                return err_set(&sim->err, SPH_ERR_RUNTIME, "out of memory (hand-on scan)");
            comm_allgather_l(pair, 2, all);
            int64_t c = 0;
            for (int q = 0; q < sim->nranks; q++) {
                if (q == sim->rank)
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
    double *excess = r->scratch;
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
            u[k] = v[q] + dt * sim->fext[k];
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
    sim->stats.bound_excess = sim_sum(excess, n);
    sim->stats.infeasible = infeasible;
    sim->stats.alpha_clamped = clamped;
    advance_energy(sim, dt);
    if (sim->pass.continuity) {
        /* The kick each particle took is alpha_i of the full one: its density follows that
         * (its neighbours' alphas are not known to this loop; alpha_j = alpha_i is assumed). */
        double *rho = fields_data(r, sim->f_rho);
        const double *dr = fields_data(r, sim->f_drho), *dk = fields_data(r, sim->f_drho_kick);
#pragma omp parallel for schedule(static) if(n >= SPH_PAR_MIN)
        for (size_t i = 0; i < n; i++)
            rho[i] += dt * (dr[i] + alpha[i] * dt * dk[i]);
    }
    return SPH_OK;
}

sph_status integrate_step(sph_sim *sim)
{
    sph_status st = sim_rates(sim);
    if (st != SPH_OK)
        return st;
    if (sim->sc.adaptive)
        sim->dt = integrate_cfl_dt(sim);
    else
        sim->dt = sim->sc.dt;
    const double dt = sim->dt;
    switch (sim->sc.integrator) {
    case INTEG_EULER: return step_euler(sim, dt);
    case INTEG_MODEULER: return step_two_stage(sim, dt, 1);
    case INTEG_MIDPOINT: return step_two_stage(sim, dt, 0);
    case INTEG_RK4: return step_rk4(sim, dt);
    case INTEG_LEAPFROG: return step_leapfrog(sim, dt);
    case INTEG_BOUNDED: return step_bounded(sim, dt);
    default: return err_set(&sim->err, SPH_ERR_INPUT, "unknown integrator");
    }
}

/* cfl: see cfl.h. */
#include "integrators/cfl.h"

#include <math.h>

#include "base/comm.h"
#include "schemes/scheme.h"

double cfl_dt(const sph_sim *sim)
{
    const size_t n = sim->reg.n;
    const int dim = sim->sc.dim;
    const double *v = fields_data(&sim->reg, sim->f.vel);
    const double *a = fields_data(&sim->reg, sim->f.acc);
    const double *fext = sim->model.fext;
    double vmax2 = 0.0, amax2 = 0.0;
    /* max is exact, so the reduction order cannot change the result. */
#pragma omp parallel for reduction(max : vmax2, amax2) schedule(static) if(n >= SPH_PAR_MIN)
    for (size_t i = 0; i < n; i++) {
        double vv = 0.0, aa = 0.0;
        for (int k = 0; k < dim; k++) {
            double ak = a[i * (size_t)dim + k] + fext[k];
            vv += v[i * (size_t)dim + k] * v[i * (size_t)dim + k];
            aa += ak * ak;
        }
        vmax2 = vv > vmax2 ? vv : vmax2;
        amax2 = aa > amax2 ? aa : amax2;
    }
    vmax2 = comm_max_d(vmax2); /* exact: every rank gets the one-rank value */
    amax2 = comm_max_d(amax2);
    const scheme_cfl sch = sim->scheme->cfl(sim);
    const double h = sim->model.kd.h;
    double dt = sim->sc.dt;
    double dtv = sim->sc.cfl * h / (sch.sound_speed + sqrt(vmax2));
    if (dtv < dt)
        dt = dtv;
    if (amax2 > 0.0) {
        double dta = sch.force_factor * sqrt(h / sqrt(amax2));
        if (dta < dt)
            dt = dta;
    }
    return sch.other_dt < dt ? sch.other_dt : dt;
}

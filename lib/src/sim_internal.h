/* sim_internal: the simulation state behind the opaque sph_sim handle, shared by the
 * modules that run a step (physics, integrate, boundary, sim).
 *
 * Invariants:
 * - Per-particle data lives only in `reg` (the field registry); the f_* members are
 *   registry indices, -1 when the scene does not need the field.
 * - `pass` is fixed at init from the scene: a stage the scene does not use is never run and
 *   its fields are never allocated.
 * - All sums over particles (energies, statistics) are done in particle order by one
 *   thread-count-independent reduction (sim_sum), so logs are bit-identical across runs. */
#ifndef SPH_SIM_INTERNAL_H
#define SPH_SIM_INTERNAL_H

#include "bounded.h"
#include "cells.h"
#include "base/common.h"
#include "fields.h"
#include "io.h"
#include "kernels.h"
#include "scene.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Stage timers (seconds, accumulated since init), for benchmarks and the README. */
enum { SIM_T_SORT = 0, SIM_T_DENSITY, SIM_T_FORCES, SIM_T_INTEGRATE, SIM_T_WALLS, SIM_T_OBSERVE,
       SIM_T_OUTPUT, SIM_T_COMM, SIM_T_COUNT };

typedef struct sim_passes {
    int viscosity, xsph, internal_energy, surface;
    int wcsph;      /* scheme.name wcsph: Tait EOS and the wcsph force loop */
    int summation;  /* the density pass runs (graphics, or wcsph with summation) */
    int continuity; /* rho is integrated from d rho/dt (f_drho) */
    int walls;      /* wall particles exist (f_wall) */
    int adami;      /* wall pressure extrapolated from the fluid */
    int kick;       /* continuity with a one-stage integrator: the kick pass runs */
} sim_passes;

typedef struct sim_step_stats {
    double wall_loss;     /* J removed by walls this step */
    double forced_work;   /* J added by scheduled forces this step */
    double alpha_sum, alpha_min;
    size_t alpha_clamped;
    double carry_left;    /* J */
    double bound_excess;  /* J by which infeasible particles exceeded their budget */
    size_t infeasible;    /* particles with no alpha meeting their budget */
} sim_step_stats;

struct sph_sim {
    sph_error err;
    scene sc;
    int scene_loaded, initialised;

    fields_registry reg;
    int f_pos, f_vel, f_mass, f_id, f_rho, f_p, f_acc;
    int f_e, f_de, f_alpha, f_colour, f_normal, f_surface, f_xsph, f_vhalf;
    int f_x0, f_v0, f_kx, f_kv; /* multi-stage integrator scratch */
    int f_budget;               /* energy-bounded: B_i of the last step (tests) */
    int f_nbr;                  /* neighbours in the density sum, self included (diagnostic) */
    int f_vol, f_pvol;          /* m/rho and p m/rho, per rate evaluation (pair loop inputs) */
    int f_nmask;                /* density-pass neighbour bits reused by the force pass */
    int f_wall;                 /* 1 = wall particle (boundary particles), else 0 */
    int f_drho;                 /* continuity: d rho / dt */
    int f_drho_kick;            /* continuity, one-stage integrators: its rate along the kick */
    int f_rho0, f_krho;         /* continuity with a multi-stage integrator: stage scratch */

    kernel_t kd, kp, kv, kc; /* density, pressure, viscosity, colour kernels */
    double support;          /* largest support: the cell size */
    cells_grid grid;
    sim_passes pass;
    int pass_failed; /* a pass could not get scratch memory */
    int mask_valid;  /* f_nmask holds this rates call's density neighbours */

    /* wcsph constants */
    double tait_b;    /* B = c0^2 rho0 / gamma, Pa */
    int wall_layers;  /* layers of wall particles outside the walled faces */
    size_t n_walls;   /* wall particles over all ranks */

    double g;          /* |gravity| */
    double zhat[3];    /* -gravity / |gravity| (0 when no gravity) */
    double fext[3];    /* gravity + scheduled forces active this step */
    double fsched[3];  /* scheduled forces only */
    double mass0;      /* particle mass at fluid.spacing */

    /* decomposition (decomp.h); one rank: bounds [0, nlayers], no halo */
    int nranks, rank;
    int slab_axis;
    int *bounds;               /* nranks + 1 layer boundaries */
    int layer_lo, layer_hi;    /* this rank's layers */
    size_t cell_lo, cell_hi;   /* this rank's cells: the pair loops run over these */
    size_t n_owned, halo_lo, halo_hi;
    size_t n_global;           /* particles over all ranks */
    double imbalance;          /* max / mean particles per rank at the last balance */
    int64_t migrated;          /* particles received by migration in the last rates call */
    long balanced_step;        /* step of the last load balance */

    double time, dt;
    long step, first_step;
    int leapfrog_started;
    int64_t next_id;
    int64_t emitted[SCENE_MAX_ITEMS];
    bounded_scan_scale scale;
    double energy0;    /* kinetic + potential at the start of the run (step 0) */
    double energy_ref; /* |total energy| the energy check compares against */

    sim_step_stats stats;
    sph_energy energy;

    /* run control and outputs */
    sph_run_options opt;
    char out_dir[1024];
    char xdmf_path[1200];
    io_series series;
    io_energy_log log;
    long last_snapshot_step;
    double next_output_time;
    double wall_start; /* seconds */
    double wall_step;  /* seconds of the last step */
    double timer[SIM_T_COUNT];
    char *resolved; /* resolved scene with provenance comments (_used.yaml) */
    char *plain;    /* the same without comments (stored in snapshots) */
};

/* Rates at the current state: sort + bin, density, EOS, forces (internal acceleration in
 * f_acc, de/dt in f_de, XSPH sum in f_xsph, colour field). Sorting permutes every SORT
 * field, so integrator scratch flagged SORT follows the particles. */
sph_status sim_rates(sph_sim *sim);
/* Density and pressure only (for snapshots), after a sort. */
sph_status sim_density_only(sph_sim *sim);

double sim_now(void);

/* Sum of x[i] over i < n in a fixed blocked order (bit-identical for any thread count). */
double sim_sum(const double *x, size_t n);
/* Mechanical energy of particle i: m g h + 1/2 m |v|^2. */
double sim_particle_energy(const sph_sim *sim, size_t i, const double *v);

#ifdef __cplusplus
}
#endif
#endif

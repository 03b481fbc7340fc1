/* state: the simulation state behind the opaque sph_sim handle, grouped by the module that
 * owns each part. A module writes only the part it owns; the others read it.
 *
 *   f, reg             particles/fields   the per-particle fields and their registry indices
 *   grid               particles/cells    the neighbour grid and the (cell, id) order
 *   dc                 particles/decomp   the slab decomposition and the halo
 *   build              particles/build    ids and emitter counters
 *   model              sim.c (at init)    what the scene runs: kernels, passes, body forces
 *   scheme, scheme_data schemes/          the scheme's hooks and its own constants
 *   integ, integ_data  integrators/       the integrator's hooks and its own state
 *   clock              integrators/, sim  time, dt, step
 *   stats, energy      step/energy        the step's energy book-keeping and checks
 *   out                io/checkpoint      run options, output paths, series, energy log
 *   ctl                sim.c              the stop and checkpoint decisions of the step loop
 *
 * Invariants:
 * - Per-particle data lives only in `reg`; the f.* members are registry indices, -1 when
 *   the scene does not need the field.
 * - model, scheme and integ are fixed at init from the scene: a pass the scene does not use
 *   is never run and its fields are never allocated.
 * - Every sum over particles (energies, statistics) goes through exact_sum, so logs are
 *   bit-identical for any thread and rank count. */
#ifndef SPH_STATE_H
#define SPH_STATE_H

#include "base/common.h"
#include "io/energy_log.h"
#include "io/snapshot.h"
#include "io/xdmf.h"
#include "particles/cells.h"
#include "particles/decomp.h"
#include "particles/fields.h"
#include "physics/kernels.h"
#include "scene/scene.h"

/* A part of a step below this fraction of it, left before run.end_time, is rounding of the
 * summed time, not a step to take: the run is done (sph_sim_done) and no step is clamped to
 * it (integrator_step). */
#define SIM_TIME_TOL 1e-6

#ifdef __cplusplus
extern "C" {
#endif

typedef struct scheme_ops scheme_ops;
typedef struct integrator_ops integrator_ops;

/* Stage timers (seconds, accumulated since init), for --timings and the benchmarks. */
enum { SIM_T_SORT = 0, SIM_T_DENSITY, SIM_T_FORCES, SIM_T_INTEGRATE, SIM_T_WALLS, SIM_T_OBSERVE,
       SIM_T_OUTPUT, SIM_T_COMM, SIM_T_COUNT };

/* Registry indices of the fields every module may read (-1: not in this scene). */
typedef struct particle_fields {
    int pos, vel, mass, id, rho, p, acc;
    int e, de;                   /* internal energy and its rate */
    int colour, normal, surface; /* colour field (surface detection) */
    int xsph;                    /* XSPH sum */
    int vel_aux;   /* a second velocity the integrator carries (reflected by walls with v) */
    int alpha;     /* the integrator's per-particle scale of the internal forces (stats) */
    int nbr;       /* neighbours in the density sum, self included (diagnostic) */
    int vol, pvol; /* m/rho and the scheme's pressure term, per rate evaluation */
    int nmask;     /* density-pass neighbour bits reused by the later passes */
    int wall;      /* 1 = wall particle (boundary particles), else 0 */
    int drho;      /* continuity: d rho / dt */
    int drho_kick; /* continuity, one-stage integrators: its rate along the kick */
    int solid;     /* wall particles: 0 = the container's walls, k = boundary.obstacles k-1,
                      nobstacles + 1 + s = boundary.solids s */
    int vwall;     /* Adami walls under the laminar viscosity: the no-slip wall velocity */
    /* the renormalisation pass: the renormalised density gradient (scheme.diffusion
     * antuono) and the shift of the step (scheme.shifting), both per rate evaluation */
    int rho_grad, shift, shift_normal, shift_lambda;
    int shift_speed; /* scheme.shifting_speed local: the shift's speed scale of the step */
    int tvf_accel;   /* scheme.transport_velocity: the background-pressure acceleration */
    /* fluid.clamp_region surface or band: the clamp's region, per equation-of-state call */
    int clamp_surface, clamp_band;
    /* density reuse (step/rates.c): each particle's position when its summed density was
     * last computed, then 1 once computed (dim + 1 components); -1: every pass sums */
    int rho_at;
    /* the total bound's compressive-energy memo (step/energy.c energy_compressive_memo):
     * per particle the last (m, rho, m phi(rho)) evaluated, not permuted; -1: none */
    int phi_memo;
} particle_fields;

/* What the scene runs, chosen once at init. */
typedef struct sim_model {
    int viscosity, xsph, internal_energy, surface;
    int summation;  /* the density pass runs */
    int continuity; /* rho is integrated from d rho/dt (f.drho) */
    int walls;      /* wall particles exist (f.wall) */
    int adami;      /* wall pressure extrapolated from the fluid */
    int kick;       /* continuity with a one-stage integrator: the kick pass runs */
    kernel_t kd, kp, kv, kc; /* density, pressure, viscosity, colour kernels */
    double support;          /* largest support: twice the cell size */
    int wall_layers;         /* layers of wall particles outside the walled faces */
    size_t n_walls;          /* wall particles over all ranks */
    double g;                /* |gravity| */
    double zhat[3];          /* -gravity / |gravity| (0 when no gravity) */
    double fext[3];          /* gravity + scheduled forces active this step */
    double fsched[3];        /* scheduled forces only */
    double mass0;            /* particle mass at fluid.spacing */
    /* face_open[axis][upper]: 0 = a walled face, 1 = the open top, 2 = an outlet, 3 = a
     * periodic axis (no box wall acts there and no wall particles lie beyond it; an outlet
     * removes what crosses, a periodic axis wraps it). */
    int face_open[3][2];
} sim_model;

typedef struct sim_clock {
    double time, dt;
    long step, first_step;
} sim_clock;

typedef struct sim_build {
    int64_t next_id;
    int64_t emitted[SCENE_MAX_ITEMS];
    int64_t inlet_layers[SCENE_MAX_ITEMS]; /* lattice layers each inlet has let in */
} sim_build;

typedef struct sim_step_stats {
    double wall_loss;    /* J removed by walls this step */
    double forced_work;  /* J added by scheduled forces this step */
    size_t alpha_clamped;
    double carry_left;   /* J */
    double bound_excess; /* J by which infeasible particles exceeded their budget */
    size_t infeasible;   /* particles with no alpha meeting their budget */
    /* open boundaries, this step, over all ranks: mass (kg) and energy (kinetic +
     * potential, J) of what the inlets let in and the outlets took out */
    double inflow_mass, inflow_energy, outflow_mass, outflow_energy;
} sim_step_stats;

typedef struct sim_energy_ref {
    double energy0;    /* kinetic + potential at the start of the run (step 0) */
    double energy_ref; /* |total energy| the energy check compares against */
} sim_energy_ref;

typedef struct sim_outputs {
    sph_run_options opt;
    char out_dir[1024];
    char xdmf_path[1200];
    io_series series;
    io_energy_log log;
    long last_snapshot_step;
    double next_output_time;
    char *resolved; /* resolved scene with provenance comments (_used.yaml) */
    char *plain;    /* the same without comments (stored in snapshots) */
    int rows_spread; /* the restart read only this rank's rows (decomp_init_spread) */
    double write_seconds; /* wall-clock seconds of the last snapshot write (0: none yet) */
    double written_at;    /* now_seconds() when it ended (0: none yet) */
    char last_file[1300]; /* rank 0: the last snapshot, joined to out_dir */
    /* moving solids, rank 0: the built solids' mesh, posed per snapshot (io/checkpoint.c) */
    struct tess_mesh *solids_mesh;
    /* output layouts (io/outlayout): this rank's rows of the run's static file, or NULL */
    struct outlayout_statics *statics;
} sim_outputs;

/* The step loop's stop and checkpoint decisions (sim.c). Wall-clock figures are rank 0's:
 * its clock decides, and one reduction per step gives every rank the same verdict. */
typedef struct sim_control {
    double created;     /* now_seconds() at sph_sim_create: the run's wall-clock origin */
    double init_seconds; /* create to the end of init: the write estimate before any write */
    double max_step;    /* longest step so far, s */
    int stop_reason;    /* sph_stop_reason once agreed, else SPH_STOP_NONE */
    int stop_signal;    /* the signal of SPH_STOP_SIGNAL */
} sim_control;

/* motion (step/moving): the prescribed motions of obstacles and solids (boundary.motions).
 * Owned by step/moving; the integrators set stage_time before each rate evaluation. */
typedef struct sim_motion {
    int f_body;        /* field: 0 = not moving, k + 1 = boundary.motions k (-1: no motions) */
    int f_ref;         /* field: the particle's built position (the body frame) */
    int f_accel;       /* field: the wall's acceleration (Adami), or -1 */
    double stage_time; /* s: the time of the rate evaluation about to run */
    double power;      /* W: the solids' power on the fluid at the step's first evaluation */
    double work;       /* J: the solids' work on the fluid this step (energy log solid_work) */
} sim_motion;

struct sph_sim {
    sph_error err;
    scene sc;
    int scene_loaded, initialised;

    fields_registry reg;
    particle_fields f;
    cells_grid grid;
    decomp_state dc;
    sim_build build;
    sim_model model;
    const scheme_ops *scheme;
    void *scheme_data;
    const integrator_ops *integ;
    void *integ_data;
    size_t n_global; /* particles over all ranks, at the last observation */
    int pass_failed; /* a pass could not get scratch memory */
    int mask_valid;  /* f.nmask holds this rates call's density neighbours */
    int plan_ranks, plan_node_ranks; /* sph_sim_plan_ranks; 0: the ranks running */
    /* The neighbour words a scheme's force pass keeps for the continuity kick
     * (physics/neighbours.h). */
    int mask_words;        /* f.nmask's 64-bit words per particle */
    int kick_mask_valid;   /* f.nmask holds this rates call's force-pass words */
    int nbr_keep_off;      /* every pass takes the distance test (a switch for the tests) */
    int density_mask;      /* the density pass leaves f.nmask (step/rates asks the scheme) */
    int clusters_off;      /* the passes run by cells, not by row clusters (for the tests) */
    uint64_t nbr_tests[2]; /* distance tests of the force and kick passes since init */

    sim_clock clock;
    sim_step_stats stats;
    sim_energy_ref eref;
    sph_energy energy;
    sim_outputs out;
    sim_control ctl;

    double wall_start; /* seconds */
    double wall_step;  /* seconds of the last step */
    double timer[SIM_T_COUNT];

    void *probes; /* measure/probes: its state, NULL when the scene declares no probe */
    sim_motion motion; /* step/moving */
};

#ifdef __cplusplus
}
#endif
#endif

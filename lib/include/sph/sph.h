/* libsph public API: an opaque simulation handle, status codes and the calls a driver
 * needs to load a scene, run it, observe it and write its outputs.
 *
 * Invariants: every call returns an sph_status; on failure the handle keeps a message that
 * names the cause (file:line and key for scene errors, the HDF5 call for I/O errors, the
 * particle and step for a blow-up). The library never exits the process.
 *
 * Exit codes of a driver (the sph program's): 0 the run completed; 1 SPH_ERR_RUNTIME; 2
 * SPH_ERR_INPUT; 3 stopped early and resumable (sph_sim_stop_reason != SPH_STOP_NONE: a
 * snapshot of the last step was written, continue from it with a restart). */
#ifndef SPH_SPH_H
#define SPH_SPH_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define SPH_VERSION_MAJOR 0
#define SPH_VERSION_MINOR 3
#define SPH_VERSION_PATCH 0
#define SPH_VERSION_STRING "0.3.0"

typedef enum sph_status {
    SPH_OK = 0,
    SPH_ERR_RUNTIME = 1, /* blow-up, I/O failure, out of memory: exit code 1 */
    SPH_ERR_INPUT = 2    /* bad scene, bad option value, unreadable file: exit code 2 */
} sph_status;

typedef struct sph_sim sph_sim;

/* Run options a driver sets between scene loading and sph_sim_init. */
typedef struct sph_run_options {
    const char *out_dir;  /* directory for outputs; NULL or "" = current directory */
    long steps;           /* > 0: run this many steps from the start (or restart) step */
    long snapshot_every;  /* > 0: snapshot every N steps instead of the scene's interval */
    int write_outputs;    /* 0: no files at all (tests, benchmarks) */
    int overwrite;        /* a fresh run into a directory that already holds a run of this
                             scene (its xdmf, a snapshot or its energy log): 0 = refuse with
                             SPH_ERR_INPUT naming the files, 1 = remove that series first
                             (snapshots, checkpoints, xdmf, energy log, used.yaml). A restart
                             continues in place either way. */
} sph_run_options;

const char *sph_version(void);
/* Ends MPI if the library started it (call once, after the last handle is destroyed). */
void sph_finalize(void);

/* Create an empty handle. Never fails except for memory; *out is NULL then. */
sph_status sph_sim_create(sph_sim **out);
void sph_sim_destroy(sph_sim *sim);

/* The last error message ("" when none). Valid until the next call on the handle. */
const char *sph_sim_error(const sph_sim *sim);

/* Scene loading: from a file, from text (name is used in messages as the file name), or the
 * built-in default scene. Overrides (dotted key paths) apply on top, before init. */
sph_status sph_sim_load_scene_file(sph_sim *sim, const char *path);
sph_status sph_sim_load_scene_text(sph_sim *sim, const char *text, const char *name);
sph_status sph_sim_load_default_scene(sph_sim *sim);
sph_status sph_sim_set(sph_sim *sim, const char *key, const char *value);
/* The scene a snapshot was written with (its resolved text), for restarts without a file.
 * Collective under MPI (every rank calls it with the same path: the ranks check the file's
 * digest together). */
sph_status sph_sim_load_scene_from_snapshot(sph_sim *sim, const char *path);

/* Check the scene for a run on `ranks` ranks, `ranks_per_node` of them on a node, rather
 * than on the ranks running now (`sph check --ranks N:K` on a login node): the memory check
 * then counts a rank's slab with its halo, a node's ranks against this machine's memory, and
 * refuses more ranks than the slab axis has layers for, as the run would. Only the checks
 * use it; a run decomposes over the ranks it has. Before init; 1 <= ranks <= 2^20,
 * 1 <= ranks_per_node <= ranks. */
#define SPH_PLAN_MAX_RANKS (1 << 20)
sph_status sph_sim_plan_ranks(sph_sim *sim, int ranks, int ranks_per_node);

/* The resolved scene as YAML, each key commented with "file" or "default". The returned
 * string is owned by the handle. Available after loading. */
sph_status sph_sim_resolved_scene(sph_sim *sim, const char **yaml);
const char *sph_sim_scene_name(const sph_sim *sim);

/* Build particles and passes from the scene; with restart_file != NULL the state is read
 * from that snapshot instead. Opens outputs when options->write_outputs. */
sph_status sph_sim_init(sph_sim *sim, const sph_run_options *options, const char *restart_file);

/* One time step plus observation (energy log line, snapshot when due). */
sph_status sph_sim_step(sph_sim *sim);
/* 1 when the run length (scene end time or options.steps) is reached. */
int sph_sim_done(const sph_sim *sim);
/* Write a snapshot now (also done automatically on schedule and at the end). */
sph_status sph_sim_write_snapshot(sph_sim *sim);
/* Flush and close outputs; writes a final snapshot if the last step has none. */
sph_status sph_sim_finish(sph_sim *sim);

/* Stopping early without losing work. A driver's signal handler (SIGTERM, SIGINT, SIGUSR1)
 * calls sph_request_stop(signo): it only stores into a volatile sig_atomic_t, so it is
 * async-signal-safe; signo 0 is a request without a signal (a host program's). At the end of
 * every step the ranks agree, in one reduction, whether any of them was asked to stop,
 * whether rank 0 sees the file "stop" in the output directory, and whether rank 0's clock
 * leaves room for another step before run.max_wall_time (the margin is twice the longest
 * step plus 1.5 times the last snapshot write). If so, unless that step ends the run anyway,
 * every rank writes a snapshot of that step (a scheduled one, never pruned), the stop file
 * is removed, sph_sim_done becomes 1 and sph_sim_stop_reason says why; sph_sim_finish then
 * closes the outputs as usual. The request is process-wide and cleared once acted on. The
 * same reduction agrees on checkpoints (output.checkpoint_interval). */
typedef enum sph_stop_reason {
    SPH_STOP_NONE = 0,
    SPH_STOP_SIGNAL = 1,   /* sph_request_stop(signo > 0): sph_sim_stop_signal gives signo */
    SPH_STOP_REQUEST = 2,  /* sph_request_stop(0) */
    SPH_STOP_FILE = 3,     /* the file <out_dir>/stop appeared (rank 0 looks) */
    SPH_STOP_WALL_TIME = 4 /* run.max_wall_time would be passed before the next step ends */
} sph_stop_reason;

void sph_request_stop(int signo);
sph_stop_reason sph_sim_stop_reason(const sph_sim *sim);
int sph_sim_stop_signal(const sph_sim *sim);
/* The wall-time limit in force (run.max_wall_time, s; 0 = none) and the wall-clock seconds
 * since sph_sim_create (rank 0's clock). */
double sph_sim_wall_limit(const sph_sim *sim);
double sph_sim_wall_elapsed(const sph_sim *sim);
/* The last snapshot written, joined to the output directory (rank 0; "" before any). */
const char *sph_sim_last_snapshot(const sph_sim *sim);
/* What sph_sim_init noted for the user, one line each ("" = nothing; rank 0): a restart's
 * per-step solids files that were missing or unreadable (the series shows the built ones). */
const char *sph_sim_warnings(const sph_sim *sim);

/* `--restart latest`: the newest snapshot in dir (by step) that passes the restart check,
 * into path. The scene's name when one is loaded, else any (dir must then hold one scene's
 * snapshots). Each newer file that fails the check adds a line "skipping FILE: why" to
 * skipped (rank 0's; may be NULL). SPH_ERR_INPUT when none passes. Collective. */
sph_status sph_sim_find_latest_snapshot(sph_sim *sim, const char *dir, char *path, size_t cap,
                                        char *skipped, size_t skipped_cap);

/* OpenMP threads a parallel loop of this process uses (1 without OpenMP). */
int sph_max_threads(void);

/* Observation. */
typedef struct sph_energy {
    double kinetic, potential, internal, total; /* J */
    double wall_loss;                           /* J removed by walls this step */
    double alpha_mean, alpha_min, alpha_clamped_fraction;
    double carry_left; /* J of hand-on surplus left after the last particle */
    double forced_work; /* J added by scheduled body forces this step (beyond gravity) */
} sph_energy;

long sph_sim_step_index(const sph_sim *sim);
/* MPI ranks the simulation runs on (1 without MPI or without mpiexec). */
int sph_sim_ranks(const sph_sim *sim);
/* 1 on the rank that writes outputs and should print (rank 0). */
int sph_sim_is_root(const sph_sim *sim);
double sph_sim_time(const sph_sim *sim);
double sph_sim_end_time(const sph_sim *sim);
double sph_sim_dt(const sph_sim *sim);
/* Particles over all ranks. Under MPI each rank holds only its own: loop over a field with
 * sph_sim_local_count (or the count sph_sim_field returns), never with this one. */
size_t sph_sim_particle_count(const sph_sim *sim);
/* Particles this rank holds (equal to sph_sim_particle_count on one rank). */
size_t sph_sim_local_count(const sph_sim *sim);
int sph_sim_dimension(const sph_sim *sim);
void sph_sim_energy(const sph_sim *sim, sph_energy *e);
const char *sph_sim_xdmf_path(const sph_sim *sim);
/* Accumulated seconds per stage since init (sort, density, forces, integrate, walls,
 * observe, output); fills up to max entries, returns the number of stages. */
int sph_sim_stage_times(const sph_sim *sim, double *seconds, const char **names, int max);
/* Bytes of per-particle storage: every registered field, the permutation scratch and the
 * grid's per-particle indices (capacity slack excluded). */
size_t sph_sim_bytes_per_particle(const sph_sim *sim);
/* What the slab decomposition moved on this rank since init (halo builds and refreshes,
 * migrations: counts, records, bytes, messages; the owned particles and cell layers summed
 * over the halo builds, for the halo share). Fills up to max entries, returns the number of
 * counters; all zero on one rank. Not collective. */
int sph_sim_comm_traffic(const sph_sim *sim, int64_t *counts, const char **names, int max);
/* This process's MPI rank (0 without MPI). */
int sph_sim_rank(const sph_sim *sim);

/* Read-only access to a per-particle field of this rank by registry name ("position",
 * "velocity", "density", "id", ...). *count (may be NULL) receives the number of particles
 * in the array: this rank's, sph_sim_local_count. The array holds *components values per
 * particle, back to back. Particles are in the library's (cell, id) order, which changes
 * from step to step (and, under MPI, particles move between ranks): the "id" field is the
 * one that tracks a particle. *type is 'd' (double), 'l' (int64) or 'b' (uint8). The
 * pointer is valid until the next step. Returns SPH_ERR_INPUT if the field is absent. */
sph_status sph_sim_field(const sph_sim *sim, const char *name, const void **data, size_t *count,
                         int *components, char *type);

/* Snapshot header without loading a simulation: for `sph info`. Writes text to *out
 * (malloc'ed, caller frees). */
sph_status sph_snapshot_info(const char *path, char **out, char *err, size_t errlen);

/* Whether a snapshot can be trusted for a restart, without a scene (`sph info --verify`):
 * every dataset's checksum and every attribute's and value's range. SPH_OK, or
 * SPH_ERR_INPUT with the file and what is wrong in err. */
sph_status sph_snapshot_verify(const char *path, char *err, size_t errlen);

#ifdef __cplusplus
}
#endif
#endif

/* energy_log: <dir>/<name>_energy.csv, one line per step with the energy budget and the
 * run's load figures.
 *
 * Invariants:
 * - Header first, the one line
 *     step,time,dt,kinetic,potential,internal,total,wall_loss,alpha_mean,alpha_min,
 *     alpha_clamped_fraction,carry_left,forced_work,particles,ranks,imbalance,wall_seconds
 *   (units are documented in the README, not in the file).
 * - Values are printed with %.17g so they read back bit-exactly; every line is flushed.
 * - On restart (append = 1) lines with step >= first_step are dropped (file rewritten
 *   through a temp file, io_write_text_atomic) and new ones appended; a missing file is
 *   created. A torn last line of a killed run is dropped too.
 * - No exit, no abort, no global mutable state. */
#ifndef SPH_IO_ENERGY_LOG_H
#define SPH_IO_ENERGY_LOG_H

#include <stddef.h>
#include <stdio.h>

#include "base/common.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct io_energy_row {
    long step;
    double time, dt, kinetic, potential, internal, total, wall_loss, alpha_mean, alpha_min,
        alpha_clamped_fraction, carry_left, forced_work;
    size_t particles;
    int ranks;        /* MPI ranks */
    double imbalance; /* max / mean particles per rank */
    double wall_seconds;
    /* open boundaries (written only by a log opened with flows): kg and J this step */
    double inflow_mass, outflow_mass, inflow_energy, outflow_energy;
    double solid_work; /* motion: J the moving solids did on the fluid this step (solids) */
} io_energy_row;

typedef struct io_energy_log {
    FILE *fp;
    char path[1024];
    int flows; /* the four open-boundary columns follow wall_seconds */
    int solids; /* motion: the column solid_work follows (a scene with boundary.motions) */
} io_energy_log;

/* flows: the scene has inlets or outlets; the log then has the columns inflow_mass,
 * outflow_mass, inflow_energy, outflow_energy after wall_seconds (a scene without them keeps
 * the columns it always had). */
/* motion: `flows` is a set of IO_ENERGY_* bits; IO_ENERGY_SOLIDS adds the last column
 * solid_work (the work of the moving solids on the fluid this step, J). */
enum { IO_ENERGY_FLOWS = 1, IO_ENERGY_SOLIDS = 2 };
sph_status io_energy_open(io_energy_log *log, const char *dir, const char *name, int append,
                          long first_step, int flows, sph_error *err);
sph_status io_energy_write(io_energy_log *log, const io_energy_row *row, sph_error *err);
void io_energy_close(io_energy_log *log);

#ifdef __cplusplus
}
#endif
#endif

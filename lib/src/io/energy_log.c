/* energy_log: see energy_log.h. */
#include "io/energy_log.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "io/files.h"

static const char energy_header_plain[] =
    "step,time,dt,kinetic,potential,internal,total,wall_loss,alpha_mean,alpha_min,"
    "alpha_clamped_fraction,carry_left,forced_work,particles,ranks,imbalance,wall_seconds\n";
static const char energy_header_flows[] =
    "step,time,dt,kinetic,potential,internal,total,wall_loss,alpha_mean,alpha_min,"
    "alpha_clamped_fraction,carry_left,forced_work,particles,ranks,imbalance,wall_seconds,"
    "inflow_mass,outflow_mass,inflow_energy,outflow_energy\n";

/* A restart keeps the lines of steps < first_step (the header is written again). */
static int before_step(const char *line, void *ctx)
{
    char *end;
    errno = 0;
    long step = strtol(line, &end, 10);
    return end != line && *end == ',' && errno == 0 && step < *(const long *)ctx;
}

sph_status io_energy_open(io_energy_log *log, const char *dir, const char *name, int append,
                          long first_step, int flows, sph_error *err)
{
    log->fp = NULL;
    log->flows = flows & IO_ENERGY_FLOWS;
    log->solids = (flows & IO_ENERGY_SOLIDS) != 0; /* motion: the solids' work column */
    const char *base = log->flows ? energy_header_flows : energy_header_plain;
    char energy_header[sizeof energy_header_flows + 16];
    snprintf(energy_header, sizeof energy_header, "%.*s%s\n", (int)strlen(base) - 1, base,
             log->solids ? ",solid_work" : "");
    return io_log_open(&log->fp, log->path, sizeof log->path, dir, name, "_energy.csv",
                       "energy log", energy_header, append, before_step, &first_step, err);
}

sph_status io_energy_write(io_energy_log *log, const io_energy_row *w, sph_error *err)
{
    if (!log->fp)
        return err_set(err, SPH_ERR_RUNTIME, "energy log %s is not open", log->path);
    /* One whole line per write: formatted first, then written at once through the
     * unbuffered stream, so a full disk can tear only this line, which is cut off again. */
    char line[512];
    int k = snprintf(line, sizeof line,
                     "%ld,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,"
                     "%.17g,%zu,%d,%.17g,%.17g\n",
                     w->step, w->time, w->dt, w->kinetic, w->potential, w->internal, w->total,
                     w->wall_loss, w->alpha_mean, w->alpha_min, w->alpha_clamped_fraction,
                     w->carry_left, w->forced_work, w->particles, w->ranks, w->imbalance,
                     w->wall_seconds);
    if (log->flows && k > 0 && (size_t)k < sizeof line) /* the open-boundary columns */
        k += snprintf(line + k - 1, sizeof line - (size_t)(k - 1), ",%.17g,%.17g,%.17g,%.17g\n",
                      w->inflow_mass, w->outflow_mass, w->inflow_energy, w->outflow_energy) - 1;
    if (log->solids && k > 0 && (size_t)k < sizeof line) /* motion: the solids' work */
        k += snprintf(line + k - 1, sizeof line - (size_t)(k - 1), ",%.17g\n", w->solid_work) - 1;
    if (k < 0 || (size_t)k >= sizeof line)
        return err_set(err, SPH_ERR_RUNTIME, "cannot format a line of %s", log->path);
    return io_append_whole(log->fp, log->path, line, (size_t)k, err);
}

void io_energy_close(io_energy_log *log)
{
    if (log->fp)
        fclose(log->fp);
    log->fp = NULL;
}

/* checkpoint: see checkpoint.h. */
#include "io/checkpoint.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/comm.h"
#include "io/files.h"
#include "integrators/integrator.h"
#include "scene/scene.h"
#include "step/rates.h"

/* The resolved scene without its provenance comments: what a snapshot stores, so that a run
 * restarted from it stores the very same text again (the comments would name the snapshot
 * as the source and differ). Header lines start with '#'; a key's comment follows "  # ". */
static char *plain_scene_text(const char *dump)
{
    size_t n = strlen(dump);
    char *out = malloc(n + 1), *o = out;
    if (!out)
        return NULL;
    const char *p = dump;
    while (*p) {
        const char *eol = strchr(p, '\n');
        size_t len = eol ? (size_t)(eol - p) : strlen(p);
        if (p[0] != '#') {
            size_t keep = len;
            for (size_t k = 0; k + 3 < len; k++)
                if (p[k] == ' ' && p[k + 1] == ' ' && p[k + 2] == '#' && p[k + 3] == ' ')
                    keep = k;
            memcpy(o, p, keep);
            o += keep;
            *o++ = '\n';
        }
        p += len + (eol ? 1 : 0);
    }
    *o = '\0';
    return out;
}

static void fill_meta(sph_sim *sim, io_meta *m)
{
    memset(m, 0, sizeof *m);
    m->time = sim->clock.time;
    m->dt = sim->clock.dt;
    m->step = sim->clock.step;
    m->dim = sim->sc.dim;
    m->scene_name = sim->sc.name;
    /* The resolved scene (every key, overrides applied) is what ran, and what a restart
     * without a scene file re-reads. */
    if (!sim->out.resolved)
        sim->out.resolved = scene_dump(&sim->sc);
    if (!sim->out.plain && sim->out.resolved)
        sim->out.plain = plain_scene_text(sim->out.resolved);
    m->scene_text = sim->out.plain ? sim->out.plain : sim->sc.text;
    io_meta_put_s(m, "kernel_density", scene_kernel_name(sim->sc.k_density));
    int64_t l;
    l = sim->build.next_id;
    io_meta_put_l(m, "next_id", &l, 1);
    if (sim->sc.nemitters > 0)
        io_meta_put_l(m, "emitted", sim->build.emitted, sim->sc.nemitters);
    io_meta_put_d(m, "energy_start", &sim->eref.energy0, 1);
    io_meta_put_d(m, "energy_check_reference", &sim->eref.energy_ref, 1);
    io_meta_put_d(m, "mass0", &sim->model.mass0, 1);
    io_meta_put_d(m, "next_output_time", &sim->out.next_output_time, 1);
    io_meta_put_d(m, "smoothing_length", &sim->model.kd.h, 1);
    io_meta_put_d(m, "kernel_support", &sim->model.kd.support, 1);
    io_meta_put_d(m, "rest_density", &sim->sc.rest_density, 1);
    io_meta_put_d(m, "mass_density", &sim->sc.mass_density, 1);
    if (sim->integ->save) /* the integrator's own restart state */
        sim->integ->save(sim, m);
}

sph_status checkpoint_write(sph_sim *sim)
{
    if (!sim->out.opt.write_outputs)
        return SPH_OK;
    /* Density and pressure at the snapshot's own positions (the step computed them at its
     * start). The sort is canonical, so this does not change the run. */
    sph_status st = rates_density_only(sim);
    if (st != SPH_OK)
        return st;
    io_meta *m = NULL;
    char file[1024];
    if (sim->dc.nranks > 1 && comm_hdf5_parallel()) {
        /* Every rank writes its owned particles into the one file, at the offset of the
         * particles of the lower ranks: the local order is the global order, so the rows
         * are those of a one-rank run. The XDMF series is rank 0's. */
        const int64_t offset = comm_exscan_l((int64_t)sim->reg.n);
        const int64_t total = comm_sum_l((int64_t)sim->reg.n);
        m = malloc(sizeof *m);
        if (!m)
            st = err_set(&sim->err, SPH_ERR_RUNTIME, "out of memory (snapshot)");
        st = comm_agree(st, &sim->err);
        if (st == SPH_OK) {
            fill_meta(sim, m);
            /* Attributes must be written with the same values by every rank: take rank 0's
             * numbers (the scene strings are every rank's own copies of the same text). */
            const char *scene_name = m->scene_name, *scene_text = m->scene_text;
            comm_bcast_bytes(m, sizeof *m, 0);
            m->scene_name = scene_name;
            m->scene_text = scene_text;
            st = io_write_snapshot_parallel(sim->out.out_dir, sim->sc.name, &sim->reg, m, offset,
                                            total, file, &sim->err);
        }
        if (st == SPH_OK && sim->dc.rank == 0)
            st = io_series_add(&sim->out.series, sim->out.out_dir, sim->sc.name, sim->clock.time, sim->clock.step,
                               (size_t)total, file, &sim->err);
        free(m);
        st = comm_agree(st, &sim->err);
        if (st == SPH_OK)
            sim->out.last_snapshot_step = sim->clock.step;
        return st;
    }
    /* Serial HDF5 with several ranks: rank 0 gathers every particle in global order and
     * writes alone; the file is the same as a one-rank run's. */
    fields_registry gathered, *reg = &sim->reg;
    int gathered_used = 0;
    if (sim->dc.nranks > 1) {
        st = decomp_gather(&sim->dc, FIELD_OUTPUT | FIELD_RESTART, &gathered);
        gathered_used = 1;
        reg = &gathered;
    }
    if (st == SPH_OK && sim->dc.rank == 0) {
        m = malloc(sizeof *m);
        if (!m)
            st = err_set(&sim->err, SPH_ERR_RUNTIME, "out of memory (snapshot)");
        else {
            fill_meta(sim, m);
            st = io_write_snapshot(sim->out.out_dir, sim->sc.name, reg, m, file, &sim->err);
        }
        if (st == SPH_OK)
            st = io_series_add(&sim->out.series, sim->out.out_dir, sim->sc.name, sim->clock.time, sim->clock.step,
                               reg->n, file, &sim->err);
    }
    free(m);
    if (gathered_used)
        fields_free(&gathered);
    st = comm_agree(st, &sim->err);
    if (st == SPH_OK)
        sim->out.last_snapshot_step = sim->clock.step;
    return st;
}

void checkpoint_series_fields(sph_sim *sim)
{
    io_series *s = &sim->out.series;
    s->dim = sim->sc.dim;
    s->nfields = 0;
    for (int i = 0; i < sim->reg.count && s->nfields < 32; i++) {
        const fields_desc *d = &sim->reg.f[i];
        if (!(d->flags & (FIELD_OUTPUT | FIELD_RESTART)) || strcmp(d->name, "position") == 0)
            continue;
        snprintf(s->field_name[s->nfields], sizeof s->field_name[0], "%s", d->name);
        s->field_ncomp[s->nfields] = d->ncomp;
        s->field_type[s->nfields] = d->type == FIELD_F64 ? 'd' : d->type == FIELD_I64 ? 'l' : 'b';
        s->nfields++;
    }
}

sph_status checkpoint_log_line(sph_sim *sim)
{
    if (!sim->out.opt.write_outputs || sim->dc.rank != 0)
        return SPH_OK;
    io_energy_row row;
    memset(&row, 0, sizeof row);
    const sph_energy *e = &sim->energy;
    row.step = sim->clock.step;
    row.time = sim->clock.time;
    row.dt = sim->clock.dt;
    row.kinetic = e->kinetic;
    row.potential = e->potential;
    row.internal = e->internal;
    row.total = e->total;
    row.wall_loss = e->wall_loss;
    row.alpha_mean = e->alpha_mean;
    row.alpha_min = e->alpha_min;
    row.alpha_clamped_fraction = e->alpha_clamped_fraction;
    row.carry_left = e->carry_left;
    row.forced_work = e->forced_work;
    row.particles = sim->n_global;
    row.ranks = sim->dc.nranks;
    row.imbalance = sim->dc.imbalance;
    row.wall_seconds = sim->wall_step;
    return io_energy_write(&sim->out.log, &row, &sim->err);
}

sph_status checkpoint_open_outputs(sph_sim *sim, int append)
{
    snprintf(sim->out.xdmf_path, sizeof sim->out.xdmf_path, "%s%s%s.xdmf", sim->out.out_dir,
             *sim->out.out_dir ? "/" : "", sim->sc.name);
    if (!sim->out.opt.write_outputs || sim->dc.rank != 0)
        return SPH_OK;
    sph_status st = io_make_dirs(sim->out.out_dir, &sim->err);
    if (st != SPH_OK)
        return st;
    snprintf(sim->out.xdmf_path, sizeof sim->out.xdmf_path, "%s%s%s.xdmf", sim->out.out_dir,
             *sim->out.out_dir ? "/" : "", sim->sc.name);
    st = io_energy_open(&sim->out.log, sim->out.out_dir, sim->sc.name, append, sim->clock.step + 1, &sim->err);
    if (st != SPH_OK)
        return st;
    if (!sim->out.resolved)
        sim->out.resolved = scene_dump(&sim->sc);
    if (sim->out.resolved) {
        char path[1200];
        snprintf(path, sizeof path, "%s%s%s_used.yaml", sim->out.out_dir, *sim->out.out_dir ? "/" : "",
                 sim->sc.name);
        st = io_write_text_atomic(path, sim->out.resolved, &sim->err);
    }
    return st;
}

sph_status checkpoint_restore(sph_sim *sim, const char *path)
{
    io_meta *m = calloc(1, sizeof *m);
    char *strings = NULL;
    if (!m)
        return err_set(&sim->err, SPH_ERR_RUNTIME, "out of memory (restart)");
    sph_status st = io_read_snapshot(path, &sim->reg, m, &strings, &sim->err);
    if (st == SPH_OK) {
        if (m->dim != sim->sc.dim)
            st = err_set(&sim->err, SPH_ERR_INPUT, "%s: snapshot is %dD, scene is %dD", path, m->dim,
                         sim->sc.dim);
    }
    if (st == SPH_OK) {
        sim->clock.time = m->time;
        sim->clock.dt = m->dt;
        sim->clock.step = m->step;
        const io_attr *a;
        if ((a = io_meta_get(m, "next_id")))
            sim->build.next_id = a->l[0];
        if ((a = io_meta_get(m, "emitted")))
            for (int e = 0; e < a->count && e < SCENE_MAX_ITEMS; e++)
                sim->build.emitted[e] = a->l[e];
        if ((a = io_meta_get(m, "energy_start")))
            sim->eref.energy0 = a->d[0];
        if ((a = io_meta_get(m, "energy_check_reference")))
            sim->eref.energy_ref = a->d[0];
        if ((a = io_meta_get(m, "mass0")))
            sim->model.mass0 = a->d[0];
        if ((a = io_meta_get(m, "next_output_time")))
            sim->out.next_output_time = a->d[0];
        if (!io_meta_get(m, "next_id"))
            st = err_set(&sim->err, SPH_ERR_INPUT, "%s: not a libsph restartable snapshot "
                         "(attribute next_id missing)", path);
        else if (sim->integ->restore) /* the integrator's own restart state */
            st = sim->integ->restore(sim, m, path);
    }
    free(strings);
    free(m);
    return st;
}

int checkpoint_due(sph_sim *sim)
{
    if (sim->out.opt.snapshot_every > 0)
        return sim->clock.step % sim->out.opt.snapshot_every == 0;
    if (sim->sc.output_interval <= 0)
        return 0;
    const double iv = sim->sc.output_interval, tol = 1e-9 * iv;
    double *next = &sim->out.next_output_time;
    if (sim->clock.time >= *next - tol) {
        /* One interval at a time, as the series always has; but a step over many intervals,
         * or a time so large that adding one changes nothing (a restart at 1e308), jumps
         * straight to the first interval after the time instead of looping for ever. */
        if ((sim->clock.time - *next) / iv > 64.0 || *next + iv == *next)
            *next = (floor((sim->clock.time + tol) / iv) + 1.0) * iv;
        while (*next <= sim->clock.time + tol && *next + iv != *next)
            *next += iv;
        return 1;
    }
    return 0;
}

sph_status checkpoint_scene_text(const char *path, char **text, sph_error *err)
{
    io_meta *m = calloc(1, sizeof *m);
    fields_registry empty;
    char *strings = NULL;
    *text = NULL;
    if (!m)
        return err_set(err, SPH_ERR_RUNTIME, "out of memory (restart)");
    fields_init(&empty);
    sph_status st = io_read_snapshot(path, &empty, m, &strings, err);
    if (st == SPH_OK && (!m->scene_text || !*m->scene_text))
        st = err_set(err, SPH_ERR_INPUT, "%s: snapshot holds no scene text", path);
    if (st == SPH_OK && !(*text = str_dup(m->scene_text)))
        st = err_set(err, SPH_ERR_RUNTIME, "out of memory (restart)");
    fields_free(&empty);
    free(strings);
    free(m);
    return st;
}

/* io: HDF5 snapshots, the XDMF time series over them, and the per-step energy CSV.
 *
 * Invariants:
 * - A snapshot holds every field of the registry flagged OUTPUT or RESTART under
 *   /particles/<name> (N x ncomp, or N for ncomp == 1), with a "unit" attribute each, plus
 *   /particles/index (0..N-1, int64) for XDMF connectivity, and root attributes: time, step,
 *   dt, dimension, scene_name, scene_text, version, particle_count, and every io_attr the
 *   caller passes (restart state).
 * - Files are written under "<final>.tmp" and renamed when complete and closed, so a killed
 *   run never leaves a torn snapshot or series file.
 * - With several ranks and parallel HDF5 a snapshot is written by all ranks into one file
 *   (io_write_snapshot_parallel); its content (datasets, shapes, attributes, row order) is
 *   that of the one-rank file. io never names MPI: the MPI-IO property lists are set in
 *   comm. Reading needs no MPI: every reader opens the whole file with the default driver.
 * - The XDMF file is rewritten whole after each snapshot: one Polyvertex grid per snapshot in
 *   a temporal collection, relative paths, Precision="8" on 8-byte items, an explicit
 *   connectivity DataItem, one <Time Value=...> per grid, GeometryType XY in 2D.
 * - io functions never exit; HDF5's own error printing is silenced and failures are reported
 *   with the HDF5 call and file that failed. */
#ifndef SPH_IO_H
#define SPH_IO_H

#include <stdio.h>

#include "base/common.h"
#include "particles/fields.h"

#ifdef __cplusplus
extern "C" {
#endif

#define IO_MAX_ATTRS 64

/* Kinds of io_attr (the values of io_attr.is_int). */
enum { IO_ATTR_DOUBLE = 0, IO_ATTR_INT = 1, IO_ATTR_STRING = 2 };

typedef struct io_attr {
    char name[48];
    int is_int;     /* 1: int64 values, 0: double values, 2: the string in s */
    int count;      /* number of values (1..16; 1 for a string) */
    double d[16];
    int64_t l[16];
    char s[64];     /* IO_ATTR_STRING: nul-terminated value (short tags such as a kernel name) */
} io_attr;

typedef struct io_meta {
    double time, dt;
    long step;
    int dim;
    const char *scene_name;
    const char *scene_text;
    int nattrs;
    io_attr attrs[IO_MAX_ATTRS];
} io_meta;

/* Helpers to fill / look up io_meta attributes. A put with an existing name replaces it;
 * count is clamped to 1..16, names to 47 characters, strings to 63; a put beyond
 * IO_MAX_ATTRS attributes is ignored. io_meta_get returns NULL if absent.
 * Attribute names must not be one of the fixed root attributes (time, step, dt, dimension,
 * scene_name, scene_text, version, particle_count): io_write_snapshot rejects them. */
void io_meta_put_d(io_meta *m, const char *name, const double *v, int count);
void io_meta_put_l(io_meta *m, const char *name, const int64_t *v, int count);
void io_meta_put_s(io_meta *m, const char *name, const char *value);
const io_attr *io_meta_get(const io_meta *m, const char *name);

/* Write <dir>/<name>_<step %06ld>.h5 (dir NULL or "" = current directory). `path_out` (may
 * be NULL, size >= 1024) receives the file name without the directory.
 * Storage: F64 as IEEE F64LE, I64 as STD_I64LE, U8 as STD_U8LE, contiguous, uncompressed.
 * Strings (unit, scene_name, scene_text, version, string io_attrs) are scalar variable-length
 * UTF-8 string attributes: they live in the global heap, so the 64 KiB object-header limit on
 * attributes does not bound scene_text. Numeric io_attrs with count 1 are scalar attributes,
 * others 1-D arrays. The root attribute particle_count (int64) holds N. */
sph_status io_write_snapshot(const char *dir, const char *name, const fields_registry *r,
                             const io_meta *m, char *path_out, sph_error *err);

/* The same file written by all ranks together (collective; every rank calls it with the
 * same dir, name and m): r holds this rank's rows, which are rows [offset, offset + r->n)
 * of the `total` in the file (offset from comm_exscan_l of the counts, total from
 * comm_sum_l), so the file equals the one io_write_snapshot makes from all rows in rank
 * order. Every rank opens the temporary file through MPI-IO, creates the same datasets with
 * the global shape and writes its hyperslab with a collective transfer (a rank without rows
 * still takes part); attributes are written with the same values by all. After the
 * collective close rank 0 syncs and renames; every rank returns the same status (the
 * message of the lowest failing rank). Needs parallel HDF5 (comm_hdf5_parallel()); without
 * it the MPI-IO setup fails with SPH_ERR_RUNTIME. */
sph_status io_write_snapshot_parallel(const char *dir, const char *name,
                                      const fields_registry *r, const io_meta *m,
                                      int64_t offset, int64_t total, char *path_out,
                                      sph_error *err);

/* Read a snapshot: every field already registered in `r` with FIELD_RESTART must be present
 * with the same type and ncomp (else SPH_ERR_INPUT naming the dataset); r is resized to N
 * and filled. Fields without FIELD_RESTART are not read (new elements are zero). Meta
 * attributes are read into m (scene_text and scene_name point to strings malloc'ed into
 * *strings, which the caller frees; "" when absent). time, step, dt and dimension are
 * required. Every other numeric root attribute with 1..16 values goes into m->attrs, and
 * every other string attribute shorter than 64 bytes as IO_ATTR_STRING. A file that cannot
 * be opened is SPH_ERR_INPUT; nothing in r changes unless all datasets pass the checks. */
sph_status io_read_snapshot(const char *path, fields_registry *r, io_meta *m, char **strings,
                            sph_error *err);

/* Text header of a snapshot for `sph info`: time, step, particles, dimension, scene name,
 * version, datasets with shapes and units. malloc'ed into *out. */
sph_status io_snapshot_info(const char *path, char **out, sph_error *err);

/* The time series. */
typedef struct io_series_entry {
    double time;
    long step;
    size_t n;
    char file[256]; /* relative to the xdmf's directory */
} io_series_entry;

typedef struct io_series {
    int dim;
    int count, cap;
    io_series_entry *e;
    /* attributes written for every grid: name, ncomp, 'd'/'l'/'b' */
    int nfields;
    char field_name[32][32];
    int field_ncomp[32];
    char field_type[32];
} io_series;

/* Record a snapshot and rewrite <dir>/<name>.xdmf whole (temp + rename).
 * - Entries with step >= `step` are dropped first (a restarted run re-adds later steps), so
 *   the series stays sorted by step.
 * - s->dim == 0 or s->nfields == 0: taken from the snapshot <dir>/<file> (its "dimension"
 *   attribute; every /particles dataset except position and index, in name order).
 *   Otherwise the caller's list is used as is and the file is not opened.
 * - Geometry reads /particles/position with s->dim components (XY in 2D, XYZ in 3D);
 *   connectivity is /particles/index. Attributes: ncomp 1 Scalar, ncomp == dim Vector,
 *   6 Tensor6, 9 Tensor, anything else Matrix. */
sph_status io_series_add(io_series *s, const char *dir, const char *name, double time, long step,
                         size_t n, const char *file, sph_error *err);
void io_series_free(io_series *s);
/* Rebuild a series from the snapshots <dir>/<name>_*.h5 with step <= max_step (on restart,
 * so the continued run's xdmf lists earlier snapshots too). Missing files are skipped.
 * Only names <name>_<6 or more digits>.h5 count; unreadable ones are skipped; entries are
 * sorted by step; the xdmf itself is rewritten by the next io_series_add. dim and the field
 * list are filled from the first snapshot when zero (as in io_series_add). */
sph_status io_series_scan(io_series *s, const char *dir, const char *name, long max_step,
                          sph_error *err);

/* Energy log: <dir>/<name>_energy.csv. Header first, the one line
 *   step,time,dt,kinetic,potential,internal,total,wall_loss,alpha_mean,alpha_min,
 *   alpha_clamped_fraction,carry_left,forced_work,particles,ranks,imbalance,wall_seconds
 * (units are documented in the README, not in the file). Values are printed with %.17g so
 * they read back bit-exactly; every line is flushed. On restart (append = 1) lines with
 * step >= first_step are dropped (file rewritten through a temp file) and new ones appended;
 * a missing file is created. */
typedef struct io_energy_row {
    long step;
    double time, dt, kinetic, potential, internal, total, wall_loss, alpha_mean, alpha_min,
        alpha_clamped_fraction, carry_left, forced_work;
    size_t particles;
    int ranks;        /* MPI ranks */
    double imbalance; /* max / mean particles per rank */
    double wall_seconds;
} io_energy_row;

typedef struct io_energy_log {
    FILE *fp;
    char path[1024];
} io_energy_log;

sph_status io_energy_open(io_energy_log *log, const char *dir, const char *name, int append,
                          long first_step, sph_error *err);
sph_status io_energy_write(io_energy_log *log, const io_energy_row *row, sph_error *err);
void io_energy_close(io_energy_log *log);

/* Write a text file atomically (temp + rename): used for <name>_used.yaml. */
sph_status io_write_text_atomic(const char *path, const char *text, sph_error *err);

#ifdef __cplusplus
}
#endif
#endif

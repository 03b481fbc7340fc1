/* xdmf: the time series over the snapshots, <name>.xdmf, that lets ParaView open every
 * output time of a run as one data set.
 *
 * Invariants:
 * - The XDMF file is rewritten whole after each snapshot: one Polyvertex grid per snapshot in
 *   a temporal collection, relative paths, Precision="8" on 8-byte items, an explicit
 *   connectivity DataItem, one <Time Value=...> per grid, GeometryType XY in 2D.
 * - The XDMF text is generated from the io_series only (no reading back or patching of a
 *   previous xdmf), with relative paths, so a directory of outputs can be moved as a whole.
 * - The file is written under "<final>.tmp" and renamed (io_write_text_atomic, files.h).
 * - A series scan reads each snapshot's seal (digest.h: time, particle count, kind) and no
 *   HDF5; a file without a sound seal is not part of the series. HDF5 opens a snapshot only
 *   to list its fields, after its whole digest is checked.
 * - With a solids file (io_series.solids_file) each time step is a spatial collection of
 *   two uniform grids, the particles (first) and the solids (triangles or segments with a
 *   cell attribute `solid`), with the Time on the collection; without one the text is
 *   byte for byte what it was before solids were drawn.
 * - No exit, no abort, no global mutable state; HDF5's error printing is silenced while a
 *   snapshot is read for the series. */
#ifndef SPH_IO_XDMF_H
#define SPH_IO_XDMF_H

#include <stddef.h>

#include "base/common.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct io_series_entry {
    double time;
    long step;
    size_t n;
    char file[256]; /* relative to the xdmf's directory */
    int checkpoint; /* 1: a checkpoint (root attribute checkpoint = 1), which may be pruned */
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
    /* The solids' grid (io/solids.h) shown at every time step next to the particles: a file
     * relative to the xdmf's directory ("" = none: each time step is the particles' grid
     * alone, as before), its cells (triangles in 3D, segments in 2D). Set by the caller;
     * io_series_scan leaves it. */
    char solids_file[256];
    size_t solids_cells;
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
 * Only names <name>_<6 or more digits>.h5 with a sound seal count (others are skipped); entries are
 * sorted by step; the xdmf itself is rewritten by the next io_series_add. dim and the field
 * list are filled from the first snapshot when zero (as in io_series_add). A file whose
 * seal says checkpoint 1 is marked as a checkpoint. */
sph_status io_series_scan(io_series *s, const char *dir, const char *name, long max_step,
                          sph_error *err);
/* Keep the newest `keep` checkpoint entries: the older ones leave the series, the xdmf is
 * rewritten without them, and only then are their files removed, so the series never names
 * a missing file. Entries that are not checkpoints (scheduled snapshots) are never touched. */
sph_status io_series_prune(io_series *s, const char *dir, const char *name, int keep,
                           sph_error *err);

#ifdef __cplusplus
}
#endif
#endif

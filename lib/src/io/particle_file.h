/* particle_file: particles read from a file for a fluid region (fluid.files): a libsph
 * snapshot, a plain HDF5 file with a `position` dataset, or a CSV file with a header.
 *
 * Invariants:
 * - The rows come back in the file's order; nothing is sorted, merged or dropped.
 * - Every value is checked before it is kept: a wrong column count, a value that does not
 *   read as a number or is not finite, a dimension that is not the scene's, an empty file,
 *   more rows than IO_PFILE_MAX_ROWS or a file above IO_PFILE_MAX_BYTES are SPH_ERR_INPUT
 *   naming the file and its line (CSV) or dataset and row (HDF5).
 * - A libsph snapshot is read by io/snapshot.c's reader (its seal, digest, checksums and
 *   row checks), never by a second HDF5 reader; a plain HDF5 file is read through HDF5.
 * - `digest` is the XXH3-64 of the file's bytes, whatever its format: a changed file has
 *   another digest.
 * - A snapshot's wall particles (dataset boundary = 1) are left out: a scene makes its own
 *   walls. The fluid rows keep their order.
 * - No global state; HDF5's error printing is silenced for the call. */
#ifndef SPH_IO_PARTICLE_FILE_H
#define SPH_IO_PARTICLE_FILE_H

#include <stddef.h>
#include <stdint.h>

#include "base/common.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum io_pfile_format {
    IO_PFILE_AUTO = 0, /* ".csv" (any case): csv; else sph when the file has a libsph seal, else hdf5 */
    IO_PFILE_SPH,      /* a libsph snapshot: /particles/position, velocity, and mass, density,
                          internal_energy when present */
    IO_PFILE_HDF5,     /* datasets `position` (N x dim) and optional `velocity` (N x dim) */
    IO_PFILE_CSV,      /* a header line naming the columns x, y[, z][, vx, vy[, vz]] */
    IO_PFILE_FORMAT_COUNT
} io_pfile_format;

#define IO_PFILE_MAX_ROWS ((size_t)1 << 24)          /* particles of one file */
#define IO_PFILE_MAX_BYTES ((uint64_t)4 << 30)       /* bytes of one file */
#define IO_PFILE_MAX_LINE 4096                       /* bytes of one CSV line */

typedef struct io_pfile {
    size_t n;        /* rows */
    int dim;         /* components of x and v */
    double *x;       /* n x dim */
    double *v;       /* n x dim, NULL: the file has no velocity */
    double *mass;    /* n, NULL: none (only a snapshot has them) */
    double *rho;     /* n, NULL: none */
    double *u;       /* n, NULL: none (internal energy) */
    long *line;      /* n: where each row was read: its CSV line (1-based) or its row in
                        the HDF5 dataset (0-based; a snapshot's walls left out move them) */
    size_t skipped;  /* a snapshot's wall particles (boundary = 1), left out */
    int format;      /* the format read (never AUTO) */
    uint64_t digest; /* XXH3-64 of the file's bytes */
} io_pfile;

/* Reads `path` as `format` for a scene of dimension `dim`. On failure *out holds nothing
 * and err->msg names the file as `name` and what is wrong ("data.csv:7: 2 values, the
 * header names 4 columns"); the snapshot reader's own messages name `path`. */
sph_status io_pfile_read(const char *path, const char *name, io_pfile_format format, int dim,
                         io_pfile *out, sph_error *err);
void io_pfile_free(io_pfile *p);
/* Where row i was read, for messages: "data.csv:9" (the line) or "data.h5: dataset
 * position row 7" (path: the file's name in the message). */
void io_pfile_where(const io_pfile *p, const char *path, size_t i, char *out, size_t cap);

#ifdef __cplusplus
}
#endif
#endif

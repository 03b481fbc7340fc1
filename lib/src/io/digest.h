/* digest: the whole-file seal of a snapshot, kept in the 512-byte HDF5 user block at the
 * start of the file, so that a restart, `sph info --verify` or a series scan can tell a
 * damaged or foreign file before HDF5 parses a byte of it.
 *
 * Invariants:
 * - A sealed file is a 512-byte user block followed by an HDF5 file whose base address is
 *   512 (H5Pset_userblock); HDF5, h5py and ParaView skip the user block.
 * - The user block is text, NUL-padded, lines in this order (the header line's value is the
 *   XXH3-64 of every byte before it, so a damaged header is told from a damaged body):
 *       libsph-snapshot 1
 *       size <file size in bytes, user block included>
 *       digest xxh3-64/4194304 <16 hex digits>
 *       step <step>
 *       time <time, %.17g>
 *       particle_count <N>
 *       checkpoint <0 or 1>
 *       header <16 hex digits>
 * - The body digest: the bytes after the user block cut into 4 MiB blocks (the last one
 *   shorter), each hashed with XXH3-64, and the little-endian array of the block hashes
 *   hashed again. Blocks are independent, so P ranks hash 1/P of the file each and get the
 *   same digest as one process; the digest does not depend on how the file was written.
 * - The body is hashed before the header is parsed as trusted: a file whose size, digest or
 *   header hash disagrees is SPH_ERR_INPUT naming the file and what disagreed. A file with
 *   no seal (not written by libsph >= 0.3) is SPH_ERR_INPUT too, except where a function
 *   says it accepts one (io_digest_read_header's `sealed` output).
 * - No exit, no abort, no global mutable state; the collective functions are called by
 *   every rank with the same path (they use base/comm.h, never MPI directly). */
#ifndef SPH_IO_DIGEST_H
#define SPH_IO_DIGEST_H

#include <stddef.h>
#include <stdint.h>

#include "base/common.h"

#ifdef __cplusplus
extern "C" {
#endif

#define IO_USERBLOCK 512
#define IO_DIGEST_BLOCK ((size_t)4 << 20)

/* What the user block says of its file. */
typedef struct io_seal {
    uint64_t size;   /* bytes, user block included */
    uint64_t digest; /* of the body */
    long step;
    double time;
    int64_t particle_count;
    int checkpoint;
} io_seal;

/* The user block text for s (out: IO_USERBLOCK bytes, NUL-padded). */
void io_seal_format(const io_seal *s, unsigned char out[IO_USERBLOCK]);

/* The digest of a body held in memory (len bytes: the file after its user block). */
uint64_t io_digest_memory(const void *body, size_t len);

/* Read and check the user block of path (not the body): *sealed = 0 and SPH_OK when the
 * file has no libsph seal (it may be any HDF5 file); a seal whose text or header hash is
 * wrong, or whose size differs from the file's, is SPH_ERR_INPUT. */
sph_status io_seal_read(const char *path, io_seal *s, int *sealed, sph_error *err);

/* Read the seal and hash the whole body in this process: SPH_OK only for a sealed file whose
 * body matches. */
sph_status io_digest_check(const char *path, io_seal *s, sph_error *err);

/* The same, collective: rank r hashes blocks r, r + P, ...; every rank returns the same
 * status (the message of the lowest failing rank). */
sph_status io_digest_check_all(const char *path, io_seal *s, sph_error *err);

/* Collective: hash the body of the closed, complete file `tmp` (written with a user block
 * and not yet sealed) across the ranks and have rank 0 write its seal (s->size and
 * s->digest are filled in). Every rank returns the same status. */
sph_status io_digest_seal_all(const char *tmp, io_seal *s, sph_error *err);

#ifdef __cplusplus
}
#endif
#endif

/* comm: the one module that talks to MPI. With SPH_HAVE_MPI it wraps MPI_COMM_WORLD; without
 * it, a serial fallback with the same calls stands in (one rank; reductions are identities,
 * exchanges copy or do nothing).
 *
 * Invariants:
 * - No other file includes mpi.h.
 * - Every collective here is called by all ranks in the same order; a rank that fails
 *   still reaches the next comm_agree, which gives every rank the same verdict and the
 *   message of the lowest failing rank.
 * - MPI is started here only when the process was launched by mpiexec (or the host program
 *   started MPI itself), so a plain serial run never pays for MPI_Init.
 * - With SPH_HDF5_PARALLEL (the Open MPI build of HDF5) the MPI-IO settings of HDF5 property
 *   lists are made here too, so io.c never names MPI; the parallel hdf5.h includes mpi.h by
 *   itself, which is HDF5's business, not a second MPI module. */
#ifndef SPH_COMM_H
#define SPH_COMM_H

#include <stddef.h>
#include <stdint.h>

#include "base/common.h"

#ifdef __cplusplus
extern "C" {
#endif

void comm_init(void);
void comm_finalize(void);
int comm_rank(void);
int comm_size(void);
/* The most ranks that share one node (1 without MPI): counted once by comm_init, which every
 * rank calls, so it needs no collective afterwards and is the same on every rank. */
int comm_node_ranks(void);

/* The worst status over all ranks; on failure every rank's err holds the message of the
 * lowest failing rank. */
sph_status comm_agree(sph_status local, sph_error *err);

double comm_max_d(double x);
double comm_min_d(double x);
int64_t comm_sum_l(int64_t x);
/* In-place element-wise sum of an int64 array over ranks. */
void comm_sum_l_array(int64_t *x, int count);
/* In-place element-wise maximum of an int64 array over ranks: the step loop's one
 * reduction that agrees on its stop and checkpoint decisions. */
void comm_max_l_array(int64_t *x, int count);
/* out[r * count + k] = rank r's in[k]. */
void comm_allgather_l(const int64_t *in, int count, int64_t *out);
/* Sum of x over lower ranks (0 on rank 0). */
int64_t comm_exscan_l(int64_t x);
void comm_bcast_bytes(void *buf, size_t bytes, int root);

/* Personalised exchange: rank r sends sendcounts[q] bytes (from send at the offsets the
 * counts imply) to each rank q. *recv is malloc'ed, *recv_bytes its size; recvcounts[q]
 * (may be NULL) receives the bytes that came from q. 0 on allocation failure. */
int comm_alltoallv_bytes(const void *send, const size_t *sendcounts, void **recv,
                         size_t *recv_bytes, size_t *recvcounts);
/* Send to rank `to` and receive from rank `from` (either may be -1 for none); *recv is
 * malloc'ed. 0 on allocation failure. */
int comm_sendrecv_bytes(const void *send, size_t send_bytes, int to, void **recv,
                        size_t *recv_bytes, int from);
/* Gather variable-sized byte blocks on root; *recv (root only) malloc'ed. 0 on failure. */
int comm_gatherv_bytes(const void *send, size_t send_bytes, void **recv, size_t *recv_bytes,
                       int root);

/* Parallel HDF5. comm_hdf5_parallel: 1 when snapshots can be written collectively (HDF5
 * built with MPI-IO and more than one rank running), else 0. The setters take an hid_t
 * (int64_t in HDF5 >= 1.10) so this header needs no hdf5.h: comm_hdf5_set_mpio makes a
 * file-access list open files on MPI_COMM_WORLD through MPI-IO, comm_hdf5_set_collective
 * makes a transfer list collective. They return 1 on success, 0 on failure or without
 * parallel HDF5. */
int comm_hdf5_parallel(void);
int comm_hdf5_set_mpio(int64_t fapl_id);
int comm_hdf5_set_collective(int64_t dxpl_id);

#ifdef __cplusplus
}
#endif
#endif

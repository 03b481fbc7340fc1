/* comm: see comm.h. */
#include "base/comm.h"

#include <stdlib.h>
#include <string.h>

#ifdef SPH_HAVE_MPI
#include <mpi.h>
#ifdef SPH_HDF5_PARALLEL
#include <hdf5.h>
#endif

static int comm_started_here; /* process-wide by nature: MPI itself is process-wide */
static int comm_node_most = 1;  /* the most ranks one node holds, counted once (comm_init) */
static int comm_node_counted;

static int comm_active(void)
{
    int ok = 0, fin = 0;
    MPI_Initialized(&ok);
    MPI_Finalized(&fin);
    return ok && !fin;
}

/* The ranks sharing a node (MPI_COMM_TYPE_SHARED), the most over all nodes, so that every
 * rank holds the same figure and a check that uses it gives every rank the same verdict. */
static void comm_count_node_ranks(void)
{
    if (comm_node_counted || !comm_active())
        return;
    comm_node_counted = 1;
    int n = 1;
    MPI_Comm node;
    if (MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, 0, MPI_INFO_NULL, &node) ==
        MPI_SUCCESS) {
        MPI_Comm_size(node, &n);
        MPI_Comm_free(&node);
    }
    MPI_Allreduce(MPI_IN_PLACE, &n, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
    comm_node_most = n;
}

void comm_init(void)
{
    /* Launched by mpiexec (Open MPI, MPICH/Hydra, Slurm's PMI): start MPI; otherwise stay
     * serial, so a plain run needs no MPI runtime. */
    if (!comm_active() &&
        (getenv("OMPI_COMM_WORLD_SIZE") || getenv("PMI_SIZE") || getenv("PMIX_RANK"))) {
        int provided;
        MPI_Init_thread(NULL, NULL, MPI_THREAD_FUNNELED, &provided);
        comm_started_here = 1;
    }
    comm_count_node_ranks();
}

int comm_node_ranks(void) { return comm_active() ? comm_node_most : 1; }

void comm_finalize(void)
{
    if (comm_started_here && comm_active())
        MPI_Finalize();
    comm_started_here = 0;
}

int comm_rank(void)
{
    int r = 0;
    if (comm_active())
        MPI_Comm_rank(MPI_COMM_WORLD, &r);
    return r;
}

int comm_size(void)
{
    int s = 1;
    if (comm_active())
        MPI_Comm_size(MPI_COMM_WORLD, &s);
    return s;
}

sph_status comm_agree(sph_status local, sph_error *err)
{
    if (!comm_active() || comm_size() == 1)
        return local;
    int in = (int)local, worst = 0;
    MPI_Allreduce(&in, &worst, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
    if (worst == 0)
        return SPH_OK;
    int me = comm_rank(), cand = local != SPH_OK ? me : comm_size(), first = 0;
    MPI_Allreduce(&cand, &first, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
    int code = (int)local;
    MPI_Bcast(&code, 1, MPI_INT, first, MPI_COMM_WORLD);
    if (err)
        MPI_Bcast(err->msg, SPH_ERRMSG_LEN, MPI_CHAR, first, MPI_COMM_WORLD);
    return (sph_status)code;
}

double comm_max_d(double x)
{
    double y = x;
    if (comm_active())
        MPI_Allreduce(&x, &y, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
    return y;
}

double comm_min_d(double x)
{
    double y = x;
    if (comm_active())
        MPI_Allreduce(&x, &y, 1, MPI_DOUBLE, MPI_MIN, MPI_COMM_WORLD);
    return y;
}

int64_t comm_sum_l(int64_t x)
{
    int64_t y = x;
    if (comm_active())
        MPI_Allreduce(&x, &y, 1, MPI_INT64_T, MPI_SUM, MPI_COMM_WORLD);
    return y;
}

void comm_sum_l_array(int64_t *x, int count)
{
    if (comm_active() && count > 0)
        MPI_Allreduce(MPI_IN_PLACE, x, count, MPI_INT64_T, MPI_SUM, MPI_COMM_WORLD);
}

void comm_max_l_array(int64_t *x, int count)
{
    if (comm_active() && count > 0)
        MPI_Allreduce(MPI_IN_PLACE, x, count, MPI_INT64_T, MPI_MAX, MPI_COMM_WORLD);
}

void comm_allgather_l(const int64_t *in, int count, int64_t *out)
{
    if (comm_active())
        MPI_Allgather(in, count, MPI_INT64_T, out, count, MPI_INT64_T, MPI_COMM_WORLD);
    else
        memcpy(out, in, (size_t)count * sizeof *in);
}

int64_t comm_exscan_l(int64_t x)
{
    int64_t y = 0;
    if (comm_active()) {
        MPI_Exscan(&x, &y, 1, MPI_INT64_T, MPI_SUM, MPI_COMM_WORLD);
        if (comm_rank() == 0)
            y = 0; /* MPI leaves rank 0's result undefined */
    }
    return y;
}

void comm_bcast_bytes(void *buf, size_t bytes, int root)
{
    if (comm_active() && bytes > 0)
        MPI_Bcast(buf, (int)bytes, MPI_BYTE, root, MPI_COMM_WORLD);
}

/* Byte counts travel as MPI_INT; blocks over 2 GiB per peer are refused. */
static int to_int_counts(const size_t *c, int *out, int n)
{
    for (int i = 0; i < n; i++) {
        if (c[i] > 0x7fffffff)
            return 0;
        out[i] = (int)c[i];
    }
    return 1;
}

int comm_alltoallv_bytes(const void *send, const size_t *sendcounts, void **recv,
                         size_t *recv_bytes, size_t *recvcounts)
{
    const int P = comm_size();
    int *sc = malloc(sizeof *sc * (size_t)P * 4), ok = 1;
    if (!sc)
        return 0;
    int *rc = sc + P, *sd = sc + 2 * P, *rd = sc + 3 * P;
    ok = to_int_counts(sendcounts, sc, P);
    MPI_Alltoall(sc, 1, MPI_INT, rc, 1, MPI_INT, MPI_COMM_WORLD);
    size_t total = 0, stotal = 0;
    for (int q = 0; q < P; q++) {
        sd[q] = (int)stotal;
        rd[q] = (int)total;
        stotal += (size_t)sc[q];
        total += (size_t)rc[q];
        if (recvcounts)
            recvcounts[q] = (size_t)rc[q];
    }
    *recv = malloc(total ? total : 1);
    if (!*recv)
        ok = 0;
    else
        MPI_Alltoallv(send, sc, sd, MPI_BYTE, *recv, rc, rd, MPI_BYTE, MPI_COMM_WORLD);
    *recv_bytes = total;
    free(sc);
    return ok;
}

int comm_sendrecv_bytes(const void *send, size_t send_bytes, int to, void **recv,
                        size_t *recv_bytes, int from)
{
    long long sb = (long long)send_bytes, rb = 0;
    int dst = to >= 0 ? to : MPI_PROC_NULL, src = from >= 0 ? from : MPI_PROC_NULL;
    MPI_Sendrecv(&sb, 1, MPI_LONG_LONG, dst, 71, &rb, 1, MPI_LONG_LONG, src, 71, MPI_COMM_WORLD,
                 MPI_STATUS_IGNORE);
    if (src == MPI_PROC_NULL)
        rb = 0;
    *recv = malloc(rb ? (size_t)rb : 1);
    *recv_bytes = (size_t)rb;
    if (!*recv)
        return 0;
    MPI_Sendrecv(send, (int)sb, MPI_BYTE, dst, 72, *recv, (int)rb, MPI_BYTE, src, 72,
                 MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    return 1;
}

int comm_gatherv_bytes(const void *send, size_t send_bytes, void **recv, size_t *recv_bytes,
                       int root)
{
    const int P = comm_size(), me = comm_rank();
    int mine = (int)send_bytes;
    int *counts = malloc(sizeof *counts * (size_t)P * 2);
    if (!counts)
        return 0;
    int *displ = counts + P;
    MPI_Gather(&mine, 1, MPI_INT, counts, 1, MPI_INT, root, MPI_COMM_WORLD);
    size_t total = 0;
    if (me == root)
        for (int q = 0; q < P; q++) {
            displ[q] = (int)total;
            total += (size_t)counts[q];
        }
    void *buf = NULL;
    if (me == root) {
        buf = malloc(total ? total : 1);
        if (!buf) {
            free(counts);
            return 0;
        }
    }
    MPI_Gatherv(send, mine, MPI_BYTE, buf, counts, displ, MPI_BYTE, root, MPI_COMM_WORLD);
    free(counts);
    if (me == root) {
        *recv = buf;
        *recv_bytes = total;
    }
    return 1;
}

#ifdef SPH_HDF5_PARALLEL
_Static_assert(sizeof(hid_t) == sizeof(int64_t), "hid_t travels as int64_t");

int comm_hdf5_parallel(void) { return comm_active() && comm_size() > 1; }

int comm_hdf5_set_mpio(int64_t fapl_id)
{
    return comm_active() && H5Pset_fapl_mpio((hid_t)fapl_id, MPI_COMM_WORLD, MPI_INFO_NULL) >= 0;
}

int comm_hdf5_set_collective(int64_t dxpl_id)
{
    return comm_active() && H5Pset_dxpl_mpio((hid_t)dxpl_id, H5FD_MPIO_COLLECTIVE) >= 0;
}
#else
int comm_hdf5_parallel(void) { return 0; }
int comm_hdf5_set_mpio(int64_t fapl_id) { return 0; }
int comm_hdf5_set_collective(int64_t dxpl_id) { return 0; }
#endif

#else /* serial fallback */

void comm_init(void) {}
void comm_finalize(void) {}
int comm_rank(void) { return 0; }
int comm_size(void) { return 1; }
int comm_node_ranks(void) { return 1; }
sph_status comm_agree(sph_status local, sph_error *err) { return local; }
double comm_max_d(double x) { return x; }
double comm_min_d(double x) { return x; }
int64_t comm_sum_l(int64_t x) { return x; }
void comm_sum_l_array(int64_t *x, int count) {}
void comm_max_l_array(int64_t *x, int count) {}
void comm_allgather_l(const int64_t *in, int count, int64_t *out)
{
    memcpy(out, in, (size_t)count * sizeof *in);
}
int64_t comm_exscan_l(int64_t x) { return 0; }
void comm_bcast_bytes(void *buf, size_t bytes, int root) {}

static int copy_bytes(const void *send, size_t n, void **recv, size_t *recv_bytes)
{
    *recv = malloc(n ? n : 1);
    if (!*recv)
        return 0;
    if (n)
        memcpy(*recv, send, n);
    *recv_bytes = n;
    return 1;
}

int comm_alltoallv_bytes(const void *send, const size_t *sendcounts, void **recv,
                         size_t *recv_bytes, size_t *recvcounts)
{
    if (recvcounts)
        recvcounts[0] = sendcounts[0];
    return copy_bytes(send, sendcounts[0], recv, recv_bytes);
}

int comm_sendrecv_bytes(const void *send, size_t send_bytes, int to, void **recv,
                        size_t *recv_bytes, int from)
{
    /* One rank has no neighbours: nothing arrives. */
    return copy_bytes(send, 0, recv, recv_bytes);
}

int comm_gatherv_bytes(const void *send, size_t send_bytes, void **recv, size_t *recv_bytes,
                       int root)
{
    return copy_bytes(send, send_bytes, recv, recv_bytes);
}

int comm_hdf5_parallel(void) { return 0; }
int comm_hdf5_set_mpio(int64_t fapl_id) { return 0; }
int comm_hdf5_set_collective(int64_t dxpl_id) { return 0; }
#endif

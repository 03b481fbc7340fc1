/* pmpi_count: counts the MPI calls of a run through the MPI profiling interface (PMPI), for
 * the scaling model's collectives per step (bench/scaling_model.py). Not part of the build:
 *
 *   mpicc -shared -fPIC -O2 bench/mpi_count/pmpi_count.c -o /tmp/libpmpi_count.so
 *   mpiexec -x LD_PRELOAD=/tmp/libpmpi_count.so -n 2 BUILD/drivers/sph run SCENE --steps N ...
 *
 * Each rank prints its counts at MPI_Finalize; the difference between two runs of N1 and N2
 * steps over N2 - N1 is the count per step (initialisation and the final snapshot cancel). */
#include <mpi.h>
#include <stdio.h>
static long n_allreduce, n_bcast, n_alltoall, n_alltoallv, n_sendrecv;
int MPI_Allreduce(const void *s, void *r, int c, MPI_Datatype t, MPI_Op o, MPI_Comm m){n_allreduce++;return PMPI_Allreduce(s,r,c,t,o,m);}
int MPI_Bcast(void *b, int c, MPI_Datatype t, int root, MPI_Comm m){n_bcast++;return PMPI_Bcast(b,c,t,root,m);}
int MPI_Alltoall(const void *s, int sc, MPI_Datatype st, void *r, int rc, MPI_Datatype rt, MPI_Comm m){n_alltoall++;return PMPI_Alltoall(s,sc,st,r,rc,rt,m);}
int MPI_Alltoallv(const void *s, const int *sc, const int *sd, MPI_Datatype st, void *r, const int *rc, const int *rd, MPI_Datatype rt, MPI_Comm m){n_alltoallv++;return PMPI_Alltoallv(s,sc,sd,st,r,rc,rd,rt,m);}
int MPI_Sendrecv(const void *sb, int sc, MPI_Datatype st, int d, int stag, void *rb, int rc, MPI_Datatype rt, int src, int rtag, MPI_Comm m, MPI_Status *s){n_sendrecv++;return PMPI_Sendrecv(sb,sc,st,d,stag,rb,rc,rt,src,rtag,m,s);}
int MPI_Finalize(void){int r;PMPI_Comm_rank(MPI_COMM_WORLD,&r);fprintf(stderr,"pmpi: rank %d allreduce %ld bcast %ld alltoall %ld alltoallv %ld sendrecv %ld\n",r,n_allreduce,n_bcast,n_alltoall,n_alltoallv,n_sendrecv);return PMPI_Finalize();}

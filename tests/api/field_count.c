/* field_count: sph_sim_field under several ranks. Every rank holds only its own particles:
 * the count sph_sim_field returns must be sph_sim_local_count, the local counts must add up
 * to sph_sim_particle_count, and the "id" field must name every particle exactly once over
 * all ranks (ids track particles whatever rank or order they are in).
 *
 *   mpiexec -n 3 field_count SCENE.yaml STEPS
 *
 * Prints one line per rank and "field_count: ok" on rank 0; exits 1 on any failure (every
 * rank agrees on the verdict). */
#include <mpi.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

#include "sph/sph.h"

static int cmp_i64(const void *a, const void *b)
{
    int64_t x = *(const int64_t *)a, y = *(const int64_t *)b;
    return (x > y) - (x < y);
}

int main(int argc, char **argv)
{
    if (argc != 3) {
        fprintf(stderr, "usage: field_count SCENE.yaml STEPS\n");
        return 2;
    }
    sph_sim *sim = NULL;
    sph_run_options opt = {NULL, 0, 0, 0, 0};
    if (sph_sim_create(&sim) != SPH_OK || sph_sim_load_scene_file(sim, argv[1]) != SPH_OK ||
        sph_sim_init(sim, &opt, NULL) != SPH_OK) {
        fprintf(stderr, "field_count: %s\n", sim ? sph_sim_error(sim) : "no memory");
        return 2;
    }
    for (long s = 0; s < atol(argv[2]); s++)
        if (sph_sim_step(sim) != SPH_OK) {
            fprintf(stderr, "field_count: step: %s\n", sph_sim_error(sim));
            return 2;
        }
    int rank, size, bad = 0;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &size);
    const void *ids = NULL, *pos = NULL;
    size_t nid = 0, npos = 0;
    int cid = 0, cpos = 0;
    char tid = 0, tpos = 0;
    if (sph_sim_field(sim, "id", &ids, &nid, &cid, &tid) != SPH_OK ||
        sph_sim_field(sim, "position", &pos, &npos, &cpos, &tpos) != SPH_OK) {
        fprintf(stderr, "field_count: rank %d: a field is missing\n", rank);
        bad = 1;
    }
    const size_t local = sph_sim_local_count(sim), global = sph_sim_particle_count(sim);
    if (nid != local || npos != local || cid != 1 || tid != 'l' || tpos != 'd' ||
        cpos != sph_sim_dimension(sim)) {
        fprintf(stderr, "field_count: rank %d: field counts %zu/%zu, local count %zu\n", rank,
                nid, npos, local);
        bad = 1;
    }
    if (size > 1 && local >= global) {
        fprintf(stderr, "field_count: rank %d holds %zu of %zu particles: not decomposed\n",
                rank, local, global);
        bad = 1;
    }
    long long mine = (long long)local, total = 0;
    MPI_Allreduce(&mine, &total, 1, MPI_LONG_LONG, MPI_SUM, MPI_COMM_WORLD);
    if ((size_t)total != global) {
        fprintf(stderr, "field_count: rank %d: local counts add up to %lld, global %zu\n", rank,
                total, global);
        bad = 1;
    }
    /* Every id exactly once over the ranks. */
    int n = (int)local, *counts = malloc(sizeof *counts * (size_t)size);
    int *displs = malloc(sizeof *displs * (size_t)size);
    int64_t *all = rank == 0 ? malloc(sizeof *all * (size_t)(total > 0 ? total : 1)) : NULL;
    MPI_Gather(&n, 1, MPI_INT, counts, 1, MPI_INT, 0, MPI_COMM_WORLD);
    if (rank == 0)
        for (int r = 0, d = 0; r < size; r++) {
            displs[r] = d;
            d += counts[r];
        }
    MPI_Gatherv(ids, n, MPI_INT64_T, all, counts, displs, MPI_INT64_T, 0, MPI_COMM_WORLD);
    if (rank == 0) {
        qsort(all, (size_t)total, sizeof *all, cmp_i64);
        for (long long k = 1; k < total; k++)
            if (all[k] == all[k - 1]) {
                fprintf(stderr, "field_count: id %lld appears twice\n", (long long)all[k]);
                bad = 1;
                break;
            }
    }
    printf("field_count: rank %d of %d holds %zu of %zu particles\n", rank, size, local, global);
    int verdict = 0;
    MPI_Allreduce(&bad, &verdict, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
    if (rank == 0 && !verdict)
        printf("field_count: ok\n");
    free(counts);
    free(displs);
    free(all);
    sph_sim_destroy(sim);
    sph_finalize();
    return verdict ? 1 : 0;
}

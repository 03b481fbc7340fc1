/* checkpoint: what a run writes and reads back: snapshots (serial, gathered, or written by
 * every rank into one file), the XDMF series, the energy log line of every step, the
 * resolved scene, and the restart from a snapshot.
 *
 * Invariants:
 * - A snapshot holds all state needed to continue bit-identically: every RESTART field and,
 *   as attributes, the counters of the run, the build, the energy reference and whatever
 *   the integrator saves (integrator_ops.save/restore). Its rows are in the global
 *   (cell, id) order, whatever the rank count.
 * - The scene stored in a snapshot is the resolved dump without its provenance comments, so
 *   a run restarted from it stores the very same text again.
 * - A restart trusts nothing it reads: io_read_snapshot checks checksums and ranges (see
 *   snapshot.h), and a scene file given with the snapshot must hold the snapshot's scene up
 *   to --set keys and the keys that leave the physics alone (output.*, run.end_time,
 *   run.max_steps, checks.*, decomposition.*); every refusal is SPH_ERR_INPUT naming the file and what.
 * - What each rank reads on a restart: every rank the root attributes (the scene text
 *   among them); with several ranks, rank 0 the positions and ids of every row (to check
 *   the ids' uniqueness and find the slab split: the rows are in the global (cell, id)
 *   order, so a rank's particles are one row range), and then every rank only the rows of
 *   its own slab of every RESTART dataset. A file whose rows are not in that order is read
 *   whole by every rank, as a one-rank file is. The state is the same bits either way.
 * - Every function here is collective under MPI and returns the same status on every rank;
 *   rank 0 alone writes the series, the log and the resolved scene. */
#ifndef SPH_CHECKPOINT_H
#define SPH_CHECKPOINT_H

#include "state.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Output directory, the energy log (appending on a restart), <name>_used.yaml. A fresh run
 * (append = 0) first claims the directory (io_rundir_claim: refuse, or with
 * options.overwrite remove, an earlier series of the same name). */
sph_status checkpoint_open_outputs(sph_sim *sim, int append);
/* The XDMF attributes: every OUTPUT or RESTART field but the position. */
void checkpoint_series_fields(sph_sim *sim);
/* Density and pressure at the current positions, then the snapshot and its series entry. */
sph_status checkpoint_write(sph_sim *sim);
/* moving solids: frees the kept solids' mesh (sph_sim_destroy). */
void checkpoint_free(sph_sim *sim);
/* What the outputs' start noted for the user ("" = nothing): a restart's per-step solids
 * files that were missing or unreadable. */
const char *checkpoint_warnings(const sph_sim *sim);
/* The same; is_checkpoint = 1 marks it a checkpoint (root attribute checkpoint = 1), and
 * only the newest output.keep_checkpoints checkpoints stay (files and series entries).
 * Either way sim->out records the file and the seconds the write took. */
sph_status checkpoint_write_as(sph_sim *sim, int is_checkpoint);
/* The energy log's line of this step (rank 0). */
sph_status checkpoint_log_line(sph_sim *sim);
/* 1 when a snapshot is due after this step (--snapshot-every, or output.interval). */
int checkpoint_due(sph_sim *sim);
/* The state of a snapshot into the initialised fields and counters: the whole file's digest
 * is checked first by all ranks together (each hashes 1/P of it), then each rank reads its
 * rows. */
sph_status checkpoint_restore(sph_sim *sim, const char *path);
/* The scene text a snapshot stores, malloc'ed into *text (the caller frees it). Collective:
 * the file's digest is checked by all ranks together. */
sph_status checkpoint_scene_text(const char *path, char **text, sph_error *err);

#ifdef __cplusplus
}
#endif
#endif

/* rundir: a run's output directory as a whole: which files belong to a scene's series, the
 * guard that keeps a fresh run from mixing its files with an earlier run's, and the newest
 * snapshot a restart can trust.
 *
 * Invariants:
 * - A series is the files of one scene name: <name>.xdmf, <name>_<step>.h5 (scheduled
 *   snapshots and checkpoints), <name>_energy.csv, <name>_used.yaml, <name>_solids.h5, the
 *   moving solids' <name>_<step>_solids.h5, and the ".tmp" of any of them that a killed run
 *   left. Nothing else in the directory is ever touched.
 * - A directory "holds a run" of a scene when it has its xdmf, a snapshot or its energy log.
 * - No exit, no abort, no global mutable state; rank 0 calls these, the caller agrees. */
#ifndef SPH_IO_RUNDIR_H
#define SPH_IO_RUNDIR_H

#include <stddef.h>

#include "base/common.h"
#include "base/strbuf.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Before a fresh run writes into dir: SPH_OK when dir (NULL or "" = the current one) does not
 * exist or holds no run of `name`. Otherwise, with overwrite = 0, SPH_ERR_INPUT naming the
 * files; with overwrite = 1 the whole series is removed first. */
sph_status io_rundir_claim(const char *dir, const char *name, int overwrite, sph_error *err);

/* The newest snapshot of dir, by step, that passes io_snapshot_verify, into path (its file
 * joined to dir). name NULL: any scene, but the directory must hold one scene's snapshots
 * only (else SPH_ERR_INPUT naming them). Every newer file that fails the check adds one line
 * to *skipped ("skipping X: why"). SPH_ERR_INPUT when none passes. */
sph_status io_rundir_latest(const char *dir, const char *name, char *path, size_t cap,
                            strbuf *skipped, sph_error *err);

#ifdef __cplusplus
}
#endif
#endif

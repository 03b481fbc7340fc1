/* probe_log: <dir>/<name>_probes.csv, one line per probe sample (measure/probes).
 *
 * Invariants:
 * - Header first: "time," then one column per quantity, named by the caller
 *   ("p1.pressure[Pa]"); values printed with %.17g so they read back bit-exactly.
 * - Every line goes out whole by one write(2) on an unbuffered stream; a write that fails
 *   (ENOSPC) cuts the file back to its last whole line, as the energy log does.
 * - On restart (append = 1) the header is written afresh and the rows with time <= keep_time
 *   are kept (the file rewritten through a temp file); later rows and a torn last line go.
 * - No exit, no abort, no global mutable state. */
#ifndef SPH_IO_PROBE_LOG_H
#define SPH_IO_PROBE_LOG_H

#include <stdio.h>

#include "base/common.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct io_probe_log {
    FILE *fp;
    char path[1024];
} io_probe_log;

sph_status io_probe_open(io_probe_log *log, const char *dir, const char *name,
                         const char *header, int append, double keep_time, sph_error *err);
/* One row: time then n values. */
sph_status io_probe_write(io_probe_log *log, double time, const double *v, int n,
                          sph_error *err);
void io_probe_close(io_probe_log *log);

#ifdef __cplusplus
}
#endif
#endif

/* probe_log: see probe_log.h. */
#include "io/probe_log.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>

#include "base/strbuf.h"
#include "io/files.h"

/* A restart keeps the rows with time <= keep_time (the header is written again). */
static int up_to_time(const char *line, void *ctx)
{
    char *end;
    double t = strtod(line, &end);
    return end != line && *end == ',' && t <= *(const double *)ctx;
}

sph_status io_probe_open(io_probe_log *log, const char *dir, const char *name,
                         const char *header, int append, double keep_time, sph_error *err)
{
    return io_log_open(&log->fp, log->path, sizeof log->path, dir, name, "_probes.csv",
                       "probe file", header, append, up_to_time, &keep_time, err);
}

sph_status io_probe_write(io_probe_log *log, double time, const double *v, int n,
                          sph_error *err)
{
    if (!log->fp)
        return err_set(err, SPH_ERR_RUNTIME, "probe file %s is not open", log->path);
    strbuf b = STRBUF_INIT;
    sb_printf(&b, "%.17g", time);
    for (int i = 0; i < n; i++)
        sb_printf(&b, ",%.17g", v[i]);
    sb_printf(&b, "\n");
    char *line = sb_take(&b);
    if (!line)
        return err_set(err, SPH_ERR_RUNTIME, "out of memory formatting a line of %s", log->path);
    sph_status st = io_append_whole(log->fp, log->path, line, strlen(line), err);
    free(line);
    return st;
}

void io_probe_close(io_probe_log *log)
{
    if (log->fp)
        fclose(log->fp);
    log->fp = NULL;
}

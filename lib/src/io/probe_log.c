/* probe_log: see probe_log.h. */
#include "io/probe_log.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <unistd.h>

#include "base/strbuf.h"
#include "io/files.h"

/* The header, then the whole rows of the old file with time <= keep_time. */
static sph_status probe_truncate(const char *path, const char *header, double keep_time,
                                 sph_error *err)
{
    FILE *in = fopen(path, "r");
    if (!in) {
        if (errno == ENOENT)
            return SPH_OK;
        return err_set(err, SPH_ERR_RUNTIME, "cannot read %s: %s", path, strerror(errno));
    }
    strbuf b = STRBUF_INIT;
    sb_printf(&b, "%s", header);
    char *line = NULL;
    size_t cap = 0;
    ssize_t len;
    while ((len = getline(&line, &cap, in)) > 0) {
        char *end;
        double t = strtod(line, &end);
        if (end == line || *end != ',' || !(t <= keep_time) || line[len - 1] != '\n')
            continue; /* header, a row to redo, or the torn last line of a killed run */
        sb_printf(&b, "%s", line);
    }
    int rerr = ferror(in);
    free(line);
    fclose(in);
    if (rerr) {
        sb_free(&b);
        return err_set(err, SPH_ERR_RUNTIME, "cannot read %s", path);
    }
    char *text = sb_take(&b);
    if (!text)
        return err_set(err, SPH_ERR_RUNTIME, "out of memory rewriting %s", path);
    sph_status st = io_write_text_atomic(path, text, err);
    free(text);
    return st;
}

/* Writes text[0..k) at the end of the file in whole, or cuts the file back to where it was. */
static sph_status write_whole(io_probe_log *log, const char *text, size_t k, sph_error *err)
{
    const int fd = fileno(log->fp);
    const off_t whole = lseek(fd, 0, SEEK_END);
    size_t done = 0;
    while (done < k) {
        ssize_t r = write(fd, text + done, k - done);
        if (r < 0 && errno == EINTR)
            continue;
        if (r <= 0) {
            int e = r < 0 ? errno : ENOSPC;
            int cut = whole >= 0 && ftruncate(fd, whole) == 0;
            return err_set(err, SPH_ERR_RUNTIME, "cannot write %s: %s (%s)", log->path,
                           strerror(e), cut ? "the file ends at its last whole line"
                                            : "the last line may be torn");
        }
        done += (size_t)r;
    }
    return SPH_OK;
}

sph_status io_probe_open(io_probe_log *log, const char *dir, const char *name,
                         const char *header, int append, double keep_time, sph_error *err)
{
    log->fp = NULL;
    char file[512];
    int k = snprintf(file, sizeof file, "%s_probes.csv", name);
    if (k < 0 || (size_t)k >= sizeof file || !io_join_path(log->path, sizeof log->path, dir, file))
        return err_set(err, SPH_ERR_INPUT, "probe file path too long: %s/%s", dir ? dir : "",
                       name);
    int fresh = 1;
    if (append) {
        sph_status st = probe_truncate(log->path, header, keep_time, err);
        if (st != SPH_OK)
            return st;
        struct stat sb;
        fresh = stat(log->path, &sb) != 0;
    }
    log->fp = fopen(log->path, fresh ? "w" : "a");
    if (!log->fp)
        return err_set(err, SPH_ERR_RUNTIME, "cannot open %s: %s", log->path, strerror(errno));
    setvbuf(log->fp, NULL, _IONBF, 0);
    sph_status st = fresh ? write_whole(log, header, strlen(header), err) : SPH_OK;
    if (st != SPH_OK)
        io_probe_close(log);
    return st;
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
    sph_status st = write_whole(log, line, strlen(line), err);
    free(line);
    return st;
}

void io_probe_close(io_probe_log *log)
{
    if (log->fp)
        fclose(log->fp);
    log->fp = NULL;
}

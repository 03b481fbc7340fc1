/* files: see files.h. */
#include "io/files.h"

#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "base/strbuf.h"

int io_join_path(char *out, size_t cap, const char *dir, const char *file)
{
    int k = (dir && dir[0]) ? snprintf(out, cap, "%s/%s", dir, file) : snprintf(out, cap, "%s", file);
    return k >= 0 && (size_t)k < cap;
}

long io_snapshot_step(const char *file, const char *name, size_t *stem_len)
{
    size_t ln;
    if (name)
        ln = strlen(name);
    else {
        const char *u = strrchr(file, '_');
        if (!u || u == file)
            return -1;
        ln = (size_t)(u - file);
    }
    if ((name && strncmp(file, name, ln) != 0) || file[ln] != '_')
        return -1;
    const char *p = file + ln + 1, *q = p;
    while (*q >= '0' && *q <= '9')
        q++;
    if (q - p < 6 || q - p > 18 || strcmp(q, ".h5") != 0)
        return -1;
    if (stem_len)
        *stem_len = ln;
    return strtol(p, NULL, 10);
}

int io_tmp_name(char *out, size_t cap, const char *path)
{
    int k = snprintf(out, cap, "%s.tmp", path);
    return k >= 0 && (size_t)k < cap;
}

/* Flush a closed file's data to stable storage before the rename makes it visible. */
static int fsync_path(const char *path)
{
    int fd = open(path, O_RDONLY);
    if (fd < 0)
        return -1;
    int rc = fsync(fd);
    close(fd);
    return rc;
}

/* Persist the rename itself; failure is harmless (some file systems refuse), so ignored. */
static void fsync_dir_of(const char *path)
{
    char dir[IO_PATH_MAX];
    snprintf(dir, sizeof dir, "%s", path);
    char *slash = strrchr(dir, '/');
    if (slash == dir)
        slash[1] = '\0';
    else if (slash)
        *slash = '\0';
    else
        snprintf(dir, sizeof dir, ".");
    int fd = open(dir, O_RDONLY);
    if (fd >= 0) {
        (void)fsync(fd);
        close(fd);
    }
}

/* The last step of both writers: tmp's data is already on disk. */
static sph_status rename_tmp(const char *tmp, const char *path, sph_error *err)
{
    if (rename(tmp, path) != 0) {
        int e = errno;
        remove(tmp);
        return err_set(err, SPH_ERR_RUNTIME, "cannot rename %s to %s: %s", tmp, path, strerror(e));
    }
    fsync_dir_of(path);
    return SPH_OK;
}

sph_status io_commit_tmp(const char *tmp, const char *path, sph_error *err)
{
    if (fsync_path(tmp) != 0) {
        int e = errno;
        remove(tmp);
        return err_set(err, SPH_ERR_RUNTIME, "cannot sync %s: %s", tmp, strerror(e));
    }
    return rename_tmp(tmp, path, err);
}

sph_status io_write_bytes_atomic(const char *path, const void *data, size_t len, sph_error *err)
{
    return io_write_parts_atomic(path, NULL, 0, data, len, err);
}

sph_status io_write_parts_atomic(const char *path, const void *head, size_t head_len,
                                 const void *data, size_t len, sph_error *err)
{
    char tmp[IO_PATH_MAX + 8];
    if (!io_tmp_name(tmp, sizeof tmp, path))
        return err_set(err, SPH_ERR_INPUT, "path too long: %s", path);
    FILE *fp = fopen(tmp, "w");
    if (!fp)
        return err_set(err, SPH_ERR_RUNTIME, "cannot create %s: %s", tmp, strerror(errno));
    int bad = (head_len && fwrite(head, 1, head_len, fp) != head_len) ||
              fwrite(data, 1, len, fp) != len ||
              fflush(fp) != 0 || fsync(fileno(fp)) != 0;
    int e = errno;
    if (fclose(fp) != 0 && !bad) {
        bad = 1;
        e = errno;
    }
    if (bad) {
        remove(tmp);
        return err_set(err, SPH_ERR_RUNTIME, "cannot write %s: %s", tmp, strerror(e));
    }
    return rename_tmp(tmp, path, err);
}

sph_status io_write_text_atomic(const char *path, const char *text, sph_error *err)
{
    return io_write_bytes_atomic(path, text, strlen(text), err);
}

sph_status io_make_dirs(const char *dir, sph_error *err)
{
    if (!dir || !*dir)
        return SPH_OK;
    char buf[1024];
    snprintf(buf, sizeof buf, "%s", dir);
    /* Each prefix ending before a '/', then the whole path. */
    for (char *p = buf + 1;; p++) {
        if (*p != '/' && *p != '\0')
            continue;
        const char c = *p;
        *p = '\0';
        if (mkdir(buf, 0755) != 0 && errno != EEXIST)
            return err_set(err, SPH_ERR_RUNTIME, "cannot create directory %s: %s", buf,
                           strerror(errno));
        if (c == '\0')
            return SPH_OK;
        *p = c;
    }
}

sph_status io_append_whole(FILE *fp, const char *path, const char *text, size_t len,
                           sph_error *err)
{
    const int fd = fileno(fp);
    const off_t whole = lseek(fd, 0, SEEK_END); /* the end of the last whole line */
    size_t done = 0;
    while (done < len) {
        ssize_t r = write(fd, text + done, len - done);
        if (r < 0 && errno == EINTR)
            continue;
        if (r <= 0) {
            int e = r < 0 ? errno : ENOSPC;
            int cut = whole >= 0 && ftruncate(fd, whole) == 0;
            return err_set(err, SPH_ERR_RUNTIME, "cannot write %s: %s (%s)", path, strerror(e),
                           cut ? "the file ends at its last whole line"
                               : "the last line may be torn");
        }
        done += (size_t)r;
    }
    return SPH_OK;
}

sph_status io_keep_rows(const char *path, const char *header,
                        int (*keep)(const char *line, void *ctx), void *ctx, sph_error *err)
{
    FILE *in = fopen(path, "r");
    if (!in) {
        if (errno == ENOENT)
            return SPH_OK; /* nothing to keep: opened fresh by the caller */
        return err_set(err, SPH_ERR_RUNTIME, "cannot read %s: %s", path, strerror(errno));
    }
    strbuf b = STRBUF_INIT;
    sb_printf(&b, "%s", header);
    char *line = NULL;
    size_t cap = 0;
    ssize_t len;
    while ((len = getline(&line, &cap, in)) > 0)
        if (line[len - 1] == '\n' && keep(line, ctx)) /* not the torn last line of a kill */
            sb_printf(&b, "%s", line);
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

sph_status io_log_open(FILE **fp, char *path, size_t cap, const char *dir, const char *name,
                       const char *suffix, const char *what, const char *header, int append,
                       int (*keep)(const char *line, void *ctx), void *ctx, sph_error *err)
{
    *fp = NULL;
    char file[512];
    int k = snprintf(file, sizeof file, "%s%s", name, suffix);
    if (k < 0 || (size_t)k >= sizeof file || !io_join_path(path, cap, dir, file))
        return err_set(err, SPH_ERR_INPUT, "%s path too long: %s/%s", what, dir ? dir : "",
                       name);
    int fresh = 1;
    if (append) {
        sph_status st = io_keep_rows(path, header, keep, ctx, err);
        if (st != SPH_OK)
            return st;
        struct stat sb;
        fresh = stat(path, &sb) != 0;
    }
    if (!(*fp = fopen(path, fresh ? "w" : "a")))
        return err_set(err, SPH_ERR_RUNTIME, "cannot open %s: %s", path, strerror(errno));
    setvbuf(*fp, NULL, _IONBF, 0); /* lines go out whole by write(2): io_append_whole */
    sph_status st = fresh ? io_append_whole(*fp, path, header, strlen(header), err) : SPH_OK;
    if (st != SPH_OK) {
        fclose(*fp);
        *fp = NULL;
    }
    return st;
}

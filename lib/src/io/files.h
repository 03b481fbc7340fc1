/* files: the file-system side of every output: paths joined from a directory and a name,
 * directories made with their parents, and files written atomically (a temporary, fsync'ed
 * and renamed onto the final name).
 *
 * Invariants:
 * - Files are written under "<final>.tmp" and renamed when complete and closed, so a killed
 *   run never leaves a torn snapshot or series file.
 * - The temporary is closed and fsync'ed before rename(2) makes it visible; on any failure
 *   it is removed, so neither a torn nor a stray file is left behind.
 * - No exit, no abort, no global mutable state. */
#ifndef SPH_IO_FILES_H
#define SPH_IO_FILES_H

#include <stddef.h>
#include <stdio.h>

#include "base/common.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Room for "<dir>/<file>" with a 1023-byte file name and a directory of some length. */
#define IO_PATH_MAX 1280

/* "<dir>/<file>" into out, or file alone when dir is NULL or ""; 0 if it does not fit. */
int io_join_path(char *out, size_t cap, const char *dir, const char *file);

/* The step of a snapshot file name "<name>_<6 to 18 digits>.h5", or -1 when file is not
 * one. name NULL accepts any stem (everything before the last '_') and puts its length in
 * *stem_len (may be NULL). */
long io_snapshot_step(const char *file, const char *name, size_t *stem_len);

/* "<path>.tmp" into out; 0 if it does not fit. */
int io_tmp_name(char *out, size_t cap, const char *path);

/* Make a closed, complete temporary file the final one: fsync tmp, rename it onto path and
 * sync the directory. On failure tmp is removed. */
sph_status io_commit_tmp(const char *tmp, const char *path, sph_error *err);

/* `len` bytes written to a temporary name, synced and renamed to path (a serial snapshot's
 * image); on failure the temporary is removed and path left alone. */
sph_status io_write_bytes_atomic(const char *path, const void *data, size_t len, sph_error *err);
/* The same with `head_len` bytes of head before the data (head may be NULL when 0). */
sph_status io_write_parts_atomic(const char *path, const void *head, size_t head_len,
                                 const void *data, size_t len, sph_error *err);
/* Write a text file atomically (temp + rename): used for <name>_used.yaml. */
sph_status io_write_text_atomic(const char *path, const char *text, sph_error *err);

/* Append text[0..len) to the unbuffered stream fp (the file `path`, for messages) whole: on
 * a failed write(2) (a full disk) the file is cut back to where it ended, so a log never
 * holds a torn line, and the error says so ("... (the file ends at its last whole line)"). */
sph_status io_append_whole(FILE *fp, const char *path, const char *text, size_t len,
                           sph_error *err);

/* Rewrite the CSV file path atomically as `header` followed by its whole lines (ending in a
 * newline) that keep(line, ctx) accepts: a restart drops the rows it will write again and
 * the torn last line of a killed run. A missing file is left missing (SPH_OK). */
sph_status io_keep_rows(const char *path, const char *header,
                        int (*keep)(const char *line, void *ctx), void *ctx, sph_error *err);

/* Open the CSV log "<dir>/<name><suffix>" (path, cap >= 1024, receives its path) for
 * appending whole lines through an unbuffered stream: fresh (header written), or with
 * append the old file first rewritten by io_keep_rows(keep, ctx) and continued (a missing
 * one starts fresh). *fp is NULL on failure. `what` names the log in messages. */
sph_status io_log_open(FILE **fp, char *path, size_t cap, const char *dir, const char *name,
                       const char *suffix, const char *what, const char *header, int append,
                       int (*keep)(const char *line, void *ctx), void *ctx, sph_error *err);

/* Create dir and its missing parents (mode 0755); existing ones are fine. NULL or "" is the
 * current directory: nothing to do. The path is cut to 1023 bytes. */
sph_status io_make_dirs(const char *dir, sph_error *err);

#ifdef __cplusplus
}
#endif
#endif

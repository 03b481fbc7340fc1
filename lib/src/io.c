/* io: HDF5 snapshots, the XDMF time series over them, and the per-step energy CSV.
 *
 * Job: turn the field registry and a little metadata into one self-describing HDF5 file per
 * output time, read such a file back for a restart, keep <name>.xdmf listing every snapshot
 * for ParaView, and keep <name>_energy.csv one line per step.
 *
 * Invariants:
 * - Every file is written under "<final>.tmp", closed, fsync'ed and then rename(2)d onto its
 *   final name; on any failure the temporary is removed, so neither a torn nor a stray file
 *   is left behind.
 * - The snapshot writer iterates the registry (fields flagged OUTPUT or RESTART); it keeps no
 *   list of its own. The reader checks every RESTART field (presence, type, shape) before it
 *   touches the registry.
 * - HDF5's automatic error printing is switched off for the duration of each call here and
 *   restored afterwards (the caller's handler is saved on the stack, not in a global); every
 *   failure message names the HDF5 call and the file: "HDF5 H5Fcreate failed on X: ...".
 * - The XDMF text is generated from the io_series only (no reading back or patching of a
 *   previous xdmf), with relative paths, so a directory of outputs can be moved as a whole.
 * - No exit, no abort, no global mutable state. */
#include "io.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <hdf5.h>
#include <inttypes.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "base/comm.h"

#define IO_PATH_MAX 1280

/* Root attributes with a fixed meaning; everything else at the root is an io_attr. */
static const char *const fixed_attrs[] = {"time",       "step",       "dt",      "dimension",
                                          "scene_name", "scene_text", "version", "particle_count"};

static int is_fixed_attr(const char *name)
{
    for (size_t i = 0; i < sizeof fixed_attrs / sizeof fixed_attrs[0]; i++)
        if (strcmp(name, fixed_attrs[i]) == 0)
            return 1;
    return 0;
}

/* ---------------------------------------------------------------- small helpers */

typedef struct h5_quiet {
    H5E_auto2_t fn;
    void *data;
} h5_quiet;

static void quiet_begin(h5_quiet *q)
{
    q->fn = NULL;
    q->data = NULL;
    H5Eget_auto2(H5E_DEFAULT, &q->fn, &q->data);
    H5Eset_auto2(H5E_DEFAULT, NULL, NULL);
}

static void quiet_end(const h5_quiet *q) { H5Eset_auto2(H5E_DEFAULT, q->fn, q->data); }

/* The innermost description on the HDF5 error stack: usually the most specific one
 * ("unable to open file: name = ..., errno = 2, ..."). */
static herr_t first_error_cb(unsigned n, const H5E_error2_t *e, void *data)
{
    char *out = data;
    if (n == 0 && e->desc && e->desc[0])
        snprintf(out, 256, "%s", e->desc);
    return 0;
}

/* Must run right after the failing call: any further HDF5 call clears the stack. */
static sph_status h5_fail(sph_error *err, sph_status code, const char *call, const char *file,
                           const char *what)
{
    char detail[256] = "";
    H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, first_error_cb, detail);
    if (what)
        return err_set(err, code, "HDF5 %s failed on %s (%s)%s%s", call, file, what,
                       detail[0] ? ": " : "", detail);
    return err_set(err, code, "HDF5 %s failed on %s%s%s", call, file, detail[0] ? ": " : "",
                   detail);
}

static int join_path(char *out, size_t cap, const char *dir, const char *file)
{
    int k = (dir && dir[0]) ? snprintf(out, cap, "%s/%s", dir, file) : snprintf(out, cap, "%s", file);
    return k >= 0 && (size_t)k < cap;
}

static int tmp_name(char *out, size_t cap, const char *path)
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

static sph_status commit_tmp(const char *tmp, const char *path, sph_error *err)
{
    if (fsync_path(tmp) != 0) {
        int e = errno;
        remove(tmp);
        return err_set(err, SPH_ERR_RUNTIME, "cannot sync %s: %s", tmp, strerror(e));
    }
    if (rename(tmp, path) != 0) {
        int e = errno;
        remove(tmp);
        return err_set(err, SPH_ERR_RUNTIME, "cannot rename %s to %s: %s", tmp, path, strerror(e));
    }
    fsync_dir_of(path);
    return SPH_OK;
}

/* A growing text buffer; a failed allocation sticks (checked once at the end). */
typedef struct strbuf {
    char *p;
    size_t len, cap;
    int failed;
} strbuf;

static void sb_reserve(strbuf *b, size_t extra)
{
    if (b->failed)
        return;
    if (extra > SIZE_MAX - b->len - 1) {
        b->failed = 1;
        return;
    }
    size_t need = b->len + extra + 1;
    if (need <= b->cap)
        return;
    size_t cap = b->cap ? b->cap : 4096;
    while (cap < need)
        cap = cap > SIZE_MAX / 2 ? need : cap * 2;
    char *p = realloc(b->p, cap);
    if (!p) {
        b->failed = 1;
        return;
    }
    b->p = p;
    b->cap = cap;
}

#ifdef __GNUC__
__attribute__((format(printf, 2, 3)))
#endif
static void sb_printf(strbuf *b, const char *fmt, ...)
{
    if (b->failed)
        return;
    va_list ap;
    va_start(ap, fmt);
    int k = vsnprintf(NULL, 0, fmt, ap);
    va_end(ap);
    if (k < 0) {
        b->failed = 1;
        return;
    }
    sb_reserve(b, (size_t)k);
    if (b->failed)
        return;
    va_start(ap, fmt);
    vsnprintf(b->p + b->len, (size_t)k + 1, fmt, ap);
    va_end(ap);
    b->len += (size_t)k;
}

static void sb_xml(strbuf *b, const char *s)
{
    for (; *s; s++) {
        switch (*s) {
        case '&': sb_printf(b, "&amp;"); break;
        case '<': sb_printf(b, "&lt;"); break;
        case '>': sb_printf(b, "&gt;"); break;
        case '"': sb_printf(b, "&quot;"); break;
        case '\'': sb_printf(b, "&apos;"); break;
        default: sb_printf(b, "%c", *s);
        }
    }
}

/* Shortest %g text that reads back to the same double (times in the xdmf stay readable). */
static void fmt_double(char *out, size_t cap, double x)
{
    for (int prec = 15; prec <= 17; prec++) {
        snprintf(out, cap, "%.*g", prec, x);
        if (strtod(out, NULL) == x)
            return;
    }
}

/* ---------------------------------------------------------------- io_meta */

static io_attr *meta_slot(io_meta *m, const char *name)
{
    for (int i = 0; i < m->nattrs; i++)
        if (strncmp(m->attrs[i].name, name, sizeof m->attrs[i].name - 1) == 0)
            return &m->attrs[i];
    if (m->nattrs < 0 || m->nattrs >= IO_MAX_ATTRS)
        return NULL;
    io_attr *a = &m->attrs[m->nattrs++];
    memset(a, 0, sizeof *a);
    snprintf(a->name, sizeof a->name, "%s", name);
    return a;
}

static int clamp_count(int count) { return count < 1 ? 1 : count > 16 ? 16 : count; }

void io_meta_put_d(io_meta *m, const char *name, const double *v, int count)
{
    io_attr *a = meta_slot(m, name);
    if (!a)
        return;
    a->is_int = IO_ATTR_DOUBLE;
    a->count = clamp_count(count);
    for (int i = 0; i < a->count; i++)
        a->d[i] = v[i];
}

void io_meta_put_l(io_meta *m, const char *name, const int64_t *v, int count)
{
    io_attr *a = meta_slot(m, name);
    if (!a)
        return;
    a->is_int = IO_ATTR_INT;
    a->count = clamp_count(count);
    for (int i = 0; i < a->count; i++)
        a->l[i] = v[i];
}

void io_meta_put_s(io_meta *m, const char *name, const char *value)
{
    io_attr *a = meta_slot(m, name);
    if (!a)
        return;
    a->is_int = IO_ATTR_STRING;
    a->count = 1;
    snprintf(a->s, sizeof a->s, "%s", value ? value : "");
}

const io_attr *io_meta_get(const io_meta *m, const char *name)
{
    for (int i = 0; i < m->nattrs; i++)
        if (strcmp(m->attrs[i].name, name) == 0)
            return &m->attrs[i];
    return NULL;
}

/* ---------------------------------------------------------------- HDF5 helpers */

static hid_t file_type_of(fields_type t)
{
    switch (t) {
    case FIELD_F64: return H5T_IEEE_F64LE;
    case FIELD_I64: return H5T_STD_I64LE;
    case FIELD_U8: return H5T_STD_U8LE;
    }
    return H5T_IEEE_F64LE;
}

static hid_t mem_type_of(fields_type t)
{
    switch (t) {
    case FIELD_F64: return H5T_NATIVE_DOUBLE;
    case FIELD_I64: return H5T_NATIVE_INT64;
    case FIELD_U8: return H5T_NATIVE_UINT8;
    }
    return H5T_NATIVE_DOUBLE;
}

static const char *type_label(fields_type t)
{
    return t == FIELD_F64 ? "float64" : t == FIELD_I64 ? "int64" : "uint8";
}

/* A variable-length UTF-8 string type; the caller closes it. */
static hid_t vstr_type(void)
{
    hid_t t = H5Tcopy(H5T_C_S1);
    if (t < 0)
        return t;
    if (H5Tset_size(t, H5T_VARIABLE) < 0 || H5Tset_cset(t, H5T_CSET_UTF8) < 0) {
        H5Tclose(t);
        return -1;
    }
    return t;
}

/* Writes a scalar string attribute; returns the failing call's name or NULL. */
static const char *put_str_attr(hid_t loc, const char *name, const char *value)
{
    const char *failed = NULL;
    hid_t t = vstr_type(), sp = -1, a = -1;
    if (t < 0)
        return "H5Tcopy";
    if ((sp = H5Screate(H5S_SCALAR)) < 0)
        failed = "H5Screate";
    else if ((a = H5Acreate2(loc, name, t, sp, H5P_DEFAULT, H5P_DEFAULT)) < 0)
        failed = "H5Acreate2";
    else if (H5Awrite(a, t, &value) < 0)
        failed = "H5Awrite";
    if (a >= 0)
        H5Aclose(a);
    if (sp >= 0)
        H5Sclose(sp);
    H5Tclose(t);
    return failed;
}

/* Numeric attribute: scalar for count 1, 1-D array otherwise. */
static const char *put_num_attr(hid_t loc, const char *name, hid_t ftype, hid_t mtype,
                                const void *v, int count)
{
    const char *failed = NULL;
    hsize_t dims[1] = {(hsize_t)count};
    hid_t sp = count == 1 ? H5Screate(H5S_SCALAR) : H5Screate_simple(1, dims, NULL), a = -1;
    if (sp < 0)
        return "H5Screate";
    if ((a = H5Acreate2(loc, name, ftype, sp, H5P_DEFAULT, H5P_DEFAULT)) < 0)
        failed = "H5Acreate2";
    else if (H5Awrite(a, mtype, v) < 0)
        failed = "H5Awrite";
    if (a >= 0)
        H5Aclose(a);
    H5Sclose(sp);
    return failed;
}

/* Reads a one-value numeric attribute (any numeric file type, converted). 1 if read. */
static int get_num_attr(hid_t loc, const char *name, hid_t mtype, void *out)
{
    if (H5Aexists(loc, name) <= 0)
        return 0;
    hid_t a = H5Aopen(loc, name, H5P_DEFAULT);
    if (a < 0)
        return 0;
    int ok = 0;
    hid_t t = H5Aget_type(a), sp = H5Aget_space(a);
    if (t >= 0 && sp >= 0) {
        H5T_class_t c = H5Tget_class(t);
        if ((c == H5T_INTEGER || c == H5T_FLOAT) && H5Sget_simple_extent_npoints(sp) == 1)
            ok = H5Aread(a, mtype, out) >= 0;
    }
    if (sp >= 0)
        H5Sclose(sp);
    if (t >= 0)
        H5Tclose(t);
    H5Aclose(a);
    return ok;
}

/* Reads a scalar string attribute, fixed or variable length; malloc'ed, NULL if absent. */
static char *get_str_attr_id(hid_t a)
{
    char *out = NULL;
    hid_t t = H5Aget_type(a), sp = H5Aget_space(a), mt = -1;
    if (t < 0 || sp < 0 || H5Tget_class(t) != H5T_STRING || H5Sget_simple_extent_npoints(sp) != 1)
        goto done;
    htri_t var = H5Tis_variable_str(t);
    if (var > 0) {
        if ((mt = vstr_type()) < 0)
            goto done;
        char *p = NULL;
        if (H5Aread(a, mt, &p) >= 0 && p) {
            out = str_dup(p);
            H5free_memory(p);
        }
    } else if (var == 0) {
        size_t n = H5Tget_size(t);
        if (n == 0 || (mt = H5Tcopy(t)) < 0)
            goto done;
        char *p = calloc(1, n + 1);
        if (p && H5Aread(a, mt, p) >= 0)
            out = p;
        else
            free(p);
    }
done:
    if (mt >= 0)
        H5Tclose(mt);
    if (sp >= 0)
        H5Sclose(sp);
    if (t >= 0)
        H5Tclose(t);
    return out;
}

static char *get_str_attr(hid_t loc, const char *name)
{
    if (H5Aexists(loc, name) <= 0)
        return NULL;
    hid_t a = H5Aopen(loc, name, H5P_DEFAULT);
    if (a < 0)
        return NULL;
    char *s = get_str_attr_id(a);
    H5Aclose(a);
    return s;
}

/* ---------------------------------------------------------------- snapshot write */

typedef struct h5_handles {
    hid_t f, g, d, sp;
} h5_handles;

static void close_handles(h5_handles *h)
{
    if (h->d >= 0)
        H5Dclose(h->d);
    if (h->sp >= 0)
        H5Sclose(h->sp);
    if (h->g >= 0)
        H5Gclose(h->g);
    if (h->f >= 0)
        H5Fclose(h->f);
    h->f = h->g = h->d = h->sp = -1;
}

/* Which rows of a snapshot this process writes: rows [offset, offset + n) of `total`, the
 * local registry holding n rows. Serial: offset 0, total n, dxpl H5P_DEFAULT. */
typedef struct io_rows {
    size_t n, offset, total;
    hid_t dxpl;
    int parallel;
} io_rows;

/* One dataset /particles/<name> (total x c, or total for c == 1) with its "unit" attribute;
 * this process writes its rows. In parallel every rank makes the same calls (dataset and
 * attribute creation are collective), and every rank takes part in the collective write
 * even with no rows of its own. */
static sph_status write_dataset(h5_handles *h, const char *file, const char *name,
                                fields_type type, int ncomp, const io_rows *rows,
                                const void *data, const char *unit, sph_error *err)
{
    char what[96];
    snprintf(what, sizeof what, "dataset /particles/%s", name);
    const int rank = ncomp == 1 ? 1 : 2;
    hsize_t dims[2] = {(hsize_t)rows->total, (hsize_t)ncomp};
    if ((h->sp = H5Screate_simple(rank, dims, NULL)) < 0)
        return h5_fail(err, SPH_ERR_RUNTIME, "H5Screate_simple", file, what);
    h->d = H5Dcreate2(h->g, name, file_type_of(type), h->sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    if (h->d < 0)
        return h5_fail(err, SPH_ERR_RUNTIME, "H5Dcreate2", file, what);
    if (!rows->parallel) {
        /* An empty selection still wants a buffer in some HDF5 versions: skip the write. */
        if (rows->n > 0 &&
            H5Dwrite(h->d, mem_type_of(type), H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0)
            return h5_fail(err, SPH_ERR_RUNTIME, "H5Dwrite", file, what);
    } else if (rows->total > 0) {
        /* total is the same on every rank, so either all ranks write or none does. */
        static const double none[1] = {0.0}; /* a buffer for an empty selection */
        hsize_t start[2] = {(hsize_t)rows->offset, 0};
        hsize_t count[2] = {(hsize_t)rows->n, (hsize_t)ncomp}, one[2] = {1, (hsize_t)ncomp};
        hid_t mem = H5Screate_simple(rank, rows->n > 0 ? count : one, NULL);
        if (mem < 0)
            return h5_fail(err, SPH_ERR_RUNTIME, "H5Screate_simple", file, what);
        const char *call = NULL;
        if (rows->n > 0) {
            if (H5Sselect_hyperslab(h->sp, H5S_SELECT_SET, start, NULL, count, NULL) < 0)
                call = "H5Sselect_hyperslab";
        } else if (H5Sselect_none(h->sp) < 0 || H5Sselect_none(mem) < 0) {
            call = "H5Sselect_none";
        }
        if (call) {
            sph_status st = h5_fail(err, SPH_ERR_RUNTIME, call, file, what);
            H5Sclose(mem);
            return st;
        }
        herr_t rc = H5Dwrite(h->d, mem_type_of(type), mem, h->sp, rows->dxpl,
                             rows->n > 0 ? data : (const void *)none);
        H5Sclose(mem);
        if (rc < 0)
            return h5_fail(err, SPH_ERR_RUNTIME, "H5Dwrite", file, what);
    }
    const char *failed = put_str_attr(h->d, "unit", unit && unit[0] ? unit : "1");
    if (failed)
        return h5_fail(err, SPH_ERR_RUNTIME, failed, file, what);
    H5Dclose(h->d);
    H5Sclose(h->sp);
    h->d = h->sp = -1;
    return SPH_OK;
}

/* `index` holds rows->n values (NULL when 0), made by the caller. `fapl` is H5P_DEFAULT or
 * the MPI-IO access list. */
static sph_status write_snapshot_file(const char *tmp, const fields_registry *r, const io_meta *m,
                                      const io_rows *rows, hid_t fapl, const int64_t *index,
                                      sph_error *err)
{
    h5_handles h = {-1, -1, -1, -1};
    sph_status st = SPH_OK;

    if ((h.f = H5Fcreate(tmp, H5F_ACC_TRUNC, H5P_DEFAULT, fapl)) < 0)
        return h5_fail(err, SPH_ERR_RUNTIME, "H5Fcreate", tmp, NULL);
    if ((h.g = H5Gcreate2(h.f, "particles", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT)) < 0) {
        st = h5_fail(err, SPH_ERR_RUNTIME, "H5Gcreate2", tmp, "group /particles");
        goto fail;
    }
    for (int i = 0; i < r->count; i++) {
        const fields_desc *f = &r->f[i];
        if (!(f->flags & (FIELD_OUTPUT | FIELD_RESTART)))
            continue;
        if (strcmp(f->name, "index") == 0) {
            st = err_set(err, SPH_ERR_RUNTIME,
                         "%s: field name 'index' is reserved for the XDMF connectivity", tmp);
            goto fail;
        }
        st = write_dataset(&h, tmp, f->name, f->type, f->ncomp, rows, f->data, f->unit, err);
        if (st)
            goto fail;
    }
    if ((st = write_dataset(&h, tmp, "index", FIELD_I64, 1, rows, index, "1", err)))
        goto fail;

    /* Root attributes (in parallel every rank writes the same values). */
    const int64_t step = m->step, dim = m->dim, count = (int64_t)rows->total;
    struct {
        const char *name;
        hid_t ft, mt;
        const void *v;
    } nums[] = {{"time", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &m->time},
                {"step", H5T_STD_I64LE, H5T_NATIVE_INT64, &step},
                {"dt", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &m->dt},
                {"dimension", H5T_STD_I64LE, H5T_NATIVE_INT64, &dim},
                {"particle_count", H5T_STD_I64LE, H5T_NATIVE_INT64, &count}};
    for (size_t i = 0; i < sizeof nums / sizeof nums[0]; i++) {
        const char *failed = put_num_attr(h.f, nums[i].name, nums[i].ft, nums[i].mt, nums[i].v, 1);
        if (failed) {
            char what[80];
            snprintf(what, sizeof what, "attribute %s", nums[i].name);
            st = h5_fail(err, SPH_ERR_RUNTIME, failed, tmp, what);
            goto fail;
        }
    }
    const char *strs[3][2] = {{"scene_name", m->scene_name ? m->scene_name : ""},
                              {"scene_text", m->scene_text ? m->scene_text : ""},
                              {"version", SPH_VERSION_STRING}};
    for (int i = 0; i < 3; i++) {
        const char *failed = put_str_attr(h.f, strs[i][0], strs[i][1]);
        if (failed) {
            char what[80];
            snprintf(what, sizeof what, "attribute %s", strs[i][0]);
            st = h5_fail(err, SPH_ERR_RUNTIME, failed, tmp, what);
            goto fail;
        }
    }
    for (int i = 0; i < m->nattrs; i++) {
        const io_attr *a = &m->attrs[i];
        const char *failed;
        if (a->is_int == IO_ATTR_STRING)
            failed = put_str_attr(h.f, a->name, a->s);
        else if (a->is_int == IO_ATTR_INT)
            failed = put_num_attr(h.f, a->name, H5T_STD_I64LE, H5T_NATIVE_INT64, a->l, a->count);
        else
            failed = put_num_attr(h.f, a->name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, a->d, a->count);
        if (failed) {
            char what[80];
            snprintf(what, sizeof what, "attribute %s", a->name);
            st = h5_fail(err, SPH_ERR_RUNTIME, failed, tmp, what);
            goto fail;
        }
    }

    H5Gclose(h.g);
    h.g = -1;
    /* Close errors matter: this is where buffered data reaches the file. */
    herr_t rc = H5Fclose(h.f);
    h.f = -1;
    if (rc < 0)
        return h5_fail(err, SPH_ERR_RUNTIME, "H5Fclose", tmp, NULL);
    return SPH_OK;
fail:
    close_handles(&h);
    return st;
}

/* Paths of a snapshot and the checks shared by both writers. */
static sph_status snapshot_paths(const char *dir, const char *name, const io_meta *m,
                                 char *file, char *path, char *tmp, sph_error *err)
{
    int k = snprintf(file, 1024, "%s_%06ld.h5", name, m->step);
    if (k < 0 || k >= 1024 || !join_path(path, IO_PATH_MAX, dir, file) ||
        !tmp_name(tmp, IO_PATH_MAX + 8, path))
        return err_set(err, SPH_ERR_INPUT, "snapshot path too long: %s/%s", dir ? dir : "", name);
    for (int i = 0; i < m->nattrs; i++) {
        const io_attr *a = &m->attrs[i];
        if (!a->name[0] || is_fixed_attr(a->name) || a->count < 1 || a->count > 16)
            return err_set(err, SPH_ERR_INPUT,
                           "%s: attribute '%s' is reserved or has a bad count (%d)", path,
                           a->name, a->count);
    }
    return SPH_OK;
}

/* index[i] = first + i, for the /particles/index rows; *out NULL when n == 0. */
static sph_status make_index(size_t n, size_t first, int64_t **out, const char *file,
                             sph_error *err)
{
    *out = NULL;
    if (n == 0)
        return SPH_OK;
    size_t bytes;
    if (!size_mul(n, sizeof **out, &bytes) || !(*out = malloc(bytes)))
        return err_set(err, SPH_ERR_RUNTIME, "out of memory writing %s", file);
    for (size_t i = 0; i < n; i++)
        (*out)[i] = (int64_t)(first + i);
    return SPH_OK;
}

sph_status io_write_snapshot(const char *dir, const char *name, const fields_registry *r,
                             const io_meta *m, char *path_out, sph_error *err)
{
    char file[1024], path[IO_PATH_MAX], tmp[IO_PATH_MAX + 8];
    sph_status st = snapshot_paths(dir, name, m, file, path, tmp, err);
    if (st != SPH_OK)
        return st;
    int64_t *index = NULL;
    if ((st = make_index(r->n, 0, &index, tmp, err)) != SPH_OK)
        return st;
    const io_rows rows = {r->n, 0, r->n, H5P_DEFAULT, 0};
    h5_quiet q;
    quiet_begin(&q);
    st = write_snapshot_file(tmp, r, m, &rows, H5P_DEFAULT, index, err);
    quiet_end(&q);
    free(index);
    if (st != SPH_OK) {
        remove(tmp);
        return st;
    }
    if ((st = commit_tmp(tmp, path, err)) != SPH_OK)
        return st;
    if (path_out)
        snprintf(path_out, 1024, "%s", file);
    return SPH_OK;
}

sph_status io_write_snapshot_parallel(const char *dir, const char *name,
                                      const fields_registry *r, const io_meta *m,
                                      int64_t offset, int64_t total, char *path_out,
                                      sph_error *err)
{
    char file[1024], path[IO_PATH_MAX], tmp[IO_PATH_MAX + 8];
    int64_t *index = NULL;
    hid_t fapl = -1, dxpl = -1;
    /* Local failures (paths, memory, property lists) are agreed on before the first
     * collective HDF5 call, so no rank is left waiting in one. */
    sph_status st = snapshot_paths(dir, name, m, file, path, tmp, err);
    if (st == SPH_OK && (offset < 0 || total < offset || (uint64_t)(total - offset) < r->n))
        st = err_set(err, SPH_ERR_RUNTIME, "%s: rows %" PRId64 "+%zu outside the %" PRId64
                     " of the snapshot", tmp, offset, r->n, total);
    if (st == SPH_OK)
        st = make_index(r->n, (size_t)offset, &index, tmp, err);
    h5_quiet q;
    quiet_begin(&q);
    if (st == SPH_OK) {
        if ((fapl = H5Pcreate(H5P_FILE_ACCESS)) < 0)
            st = h5_fail(err, SPH_ERR_RUNTIME, "H5Pcreate", tmp, "file access list");
        else if (!comm_hdf5_set_mpio(fapl))
            st = h5_fail(err, SPH_ERR_RUNTIME, "H5Pset_fapl_mpio", tmp, NULL);
        else if ((dxpl = H5Pcreate(H5P_DATASET_XFER)) < 0)
            st = h5_fail(err, SPH_ERR_RUNTIME, "H5Pcreate", tmp, "transfer list");
        else if (!comm_hdf5_set_collective(dxpl))
            st = h5_fail(err, SPH_ERR_RUNTIME, "H5Pset_dxpl_mpio", tmp, NULL);
    }
    const int attempted = (st = comm_agree(st, err)) == SPH_OK; /* the same on every rank */
    if (attempted) {
        const io_rows rows = {r->n, (size_t)offset, (size_t)total, dxpl, 1};
        st = write_snapshot_file(tmp, r, m, &rows, fapl, index, err);
    }
    if (dxpl >= 0)
        H5Pclose(dxpl);
    if (fapl >= 0)
        H5Pclose(fapl);
    quiet_end(&q);
    free(index);
    /* Every rank has closed the file (H5Fclose is collective): rank 0 alone commits it. */
    st = comm_agree(st, err);
    if (attempted && comm_rank() == 0) {
        if (st != SPH_OK)
            remove(tmp);
        else
            st = commit_tmp(tmp, path, err);
    }
    if ((st = comm_agree(st, err)) != SPH_OK)
        return st;
    if (path_out)
        snprintf(path_out, 1024, "%s", file);
    return SPH_OK;
}

/* ---------------------------------------------------------------- snapshot read */

typedef struct attr_ctx {
    io_meta *m;
} attr_ctx;

static herr_t collect_attr(hid_t loc, const char *name, const H5A_info_t *info, void *data)
{
    (void)info;
    io_meta *m = ((attr_ctx *)data)->m;
    if (is_fixed_attr(name) || strlen(name) >= sizeof m->attrs[0].name ||
        m->nattrs >= IO_MAX_ATTRS)
        return 0;
    hid_t a = H5Aopen(loc, name, H5P_DEFAULT);
    if (a < 0)
        return 0;
    hid_t t = H5Aget_type(a), sp = H5Aget_space(a);
    if (t >= 0 && sp >= 0) {
        H5T_class_t c = H5Tget_class(t);
        hssize_t np = H5Sget_simple_extent_npoints(sp);
        if ((c == H5T_FLOAT || c == H5T_INTEGER) && np >= 1 && np <= 16) {
            double d[16];
            int64_t l[16];
            if (c == H5T_FLOAT && H5Aread(a, H5T_NATIVE_DOUBLE, d) >= 0)
                io_meta_put_d(m, name, d, (int)np);
            else if (c == H5T_INTEGER && H5Aread(a, H5T_NATIVE_INT64, l) >= 0)
                io_meta_put_l(m, name, l, (int)np);
        } else if (c == H5T_STRING) {
            char *s = get_str_attr_id(a);
            if (s && strlen(s) < sizeof m->attrs[0].s)
                io_meta_put_s(m, name, s);
            free(s);
        }
    }
    if (sp >= 0)
        H5Sclose(sp);
    if (t >= 0)
        H5Tclose(t);
    H5Aclose(a);
    return 0;
}

/* Does the dataset's file type hold `type` exactly (class, size, signedness)? */
static int type_matches(hid_t t, fields_type type)
{
    H5T_class_t c = H5Tget_class(t);
    size_t size = H5Tget_size(t);
    switch (type) {
    case FIELD_F64: return c == H5T_FLOAT && size == 8;
    case FIELD_I64: return c == H5T_INTEGER && size == 8 && H5Tget_sign(t) == H5T_SGN_2;
    case FIELD_U8: return c == H5T_INTEGER && size == 1 && H5Tget_sign(t) == H5T_SGN_NONE;
    }
    return 0;
}

static sph_status read_snapshot_file(const char *path, hid_t f, fields_registry *r, io_meta *m,
                                     char **strings, sph_error *err)
{
    sph_status st = SPH_OK;
    hid_t g = -1, ds[FIELDS_MAX];
    for (int i = 0; i < FIELDS_MAX; i++)
        ds[i] = -1;
    int64_t step = 0, dim = 0, count = -1;
    if (!get_num_attr(f, "time", H5T_NATIVE_DOUBLE, &m->time) ||
        !get_num_attr(f, "dt", H5T_NATIVE_DOUBLE, &m->dt) ||
        !get_num_attr(f, "step", H5T_NATIVE_INT64, &step) ||
        !get_num_attr(f, "dimension", H5T_NATIVE_INT64, &dim))
        return err_set(err, SPH_ERR_INPUT,
                       "%s: not a snapshot (root attributes time, dt, step, dimension required)",
                       path);
    m->step = (long)step;
    m->dim = (int)dim;
    int have_count = get_num_attr(f, "particle_count", H5T_NATIVE_INT64, &count) && count >= 0;

    char *name = get_str_attr(f, "scene_name"), *text = get_str_attr(f, "scene_text");
    size_t ln = name ? strlen(name) : 0, lt = text ? strlen(text) : 0;
    char *block = malloc(ln + lt + 2);
    if (!block) {
        free(name);
        free(text);
        return err_set(err, SPH_ERR_RUNTIME, "out of memory reading %s", path);
    }
    memcpy(block, name ? name : "", ln + 1);
    memcpy(block + ln + 1, text ? text : "", lt + 1);
    free(name);
    free(text);
    *strings = block;
    m->scene_name = block;
    m->scene_text = block + ln + 1;

    attr_ctx ctx = {m};
    hsize_t idx = 0;
    H5Aiterate2(f, H5_INDEX_NAME, H5_ITER_INC, &idx, collect_attr, &ctx);

    /* Check every RESTART dataset before touching the registry. */
    if ((g = H5Gopen2(f, "particles", H5P_DEFAULT)) < 0) {
        st = err_set(err, SPH_ERR_INPUT, "%s: group /particles missing", path);
        goto done;
    }
    hsize_t n = have_count ? (hsize_t)count : 0;
    int n_known = have_count;
    for (int i = 0; i < r->count; i++) {
        const fields_desc *fd = &r->f[i];
        if (!(fd->flags & FIELD_RESTART))
            continue;
        if (H5Lexists(g, fd->name, H5P_DEFAULT) <= 0 ||
            (ds[i] = H5Dopen2(g, fd->name, H5P_DEFAULT)) < 0) {
            st = err_set(err, SPH_ERR_INPUT, "%s: dataset /particles/%s missing", path, fd->name);
            goto done;
        }
        hid_t t = H5Dget_type(ds[i]), sp = H5Dget_space(ds[i]);
        int tok = t >= 0 && type_matches(t, fd->type);
        hsize_t dims[3] = {0, 0, 0};
        int rank = sp >= 0 ? H5Sget_simple_extent_ndims(sp) : -1;
        if (rank >= 1 && rank <= 2)
            H5Sget_simple_extent_dims(sp, dims, NULL);
        if (t >= 0)
            H5Tclose(t);
        if (sp >= 0)
            H5Sclose(sp);
        if (!tok) {
            st = err_set(err, SPH_ERR_INPUT, "%s: dataset /particles/%s type mismatch (%s expected)",
                         path, fd->name, type_label(fd->type));
            goto done;
        }
        hsize_t comps = rank == 1 ? 1 : dims[1];
        int shape_ok = (rank == 1 || rank == 2) && comps == (hsize_t)fd->ncomp &&
                       (!n_known || dims[0] == n);
        if (!shape_ok) {
            st = err_set(err, SPH_ERR_INPUT,
                         "%s: dataset /particles/%s shape mismatch (rank %d, %llu x %llu in the "
                         "file; %llu x %d expected)",
                         path, fd->name, rank, (unsigned long long)dims[0],
                         (unsigned long long)comps, (unsigned long long)n, fd->ncomp);
            goto done;
        }
        n = dims[0];
        n_known = 1;
    }
    if ((uint64_t)n > SIZE_MAX || !fields_resize(r, (size_t)n)) {
        st = err_set(err, SPH_ERR_RUNTIME, "%s: cannot hold %llu particles", path,
                     (unsigned long long)n);
        goto done;
    }
    for (int i = 0; i < r->count; i++) {
        if (ds[i] < 0 || n == 0)
            continue;
        if (H5Dread(ds[i], mem_type_of(r->f[i].type), H5S_ALL, H5S_ALL, H5P_DEFAULT,
                    r->f[i].data) < 0) {
            char what[96];
            snprintf(what, sizeof what, "dataset /particles/%s", r->f[i].name);
            st = h5_fail(err, SPH_ERR_RUNTIME, "H5Dread", path, what);
            goto done;
        }
    }
done:
    for (int i = 0; i < FIELDS_MAX; i++)
        if (ds[i] >= 0)
            H5Dclose(ds[i]);
    if (g >= 0)
        H5Gclose(g);
    return st;
}

sph_status io_read_snapshot(const char *path, fields_registry *r, io_meta *m, char **strings,
                            sph_error *err)
{
    *strings = NULL;
    memset(m, 0, sizeof *m);
    m->scene_name = m->scene_text = "";
    h5_quiet q;
    quiet_begin(&q);
    sph_status st;
    hid_t f = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT);
    if (f < 0) {
        st = h5_fail(err, SPH_ERR_INPUT, "H5Fopen", path, NULL);
    } else {
        st = read_snapshot_file(path, f, r, m, strings, err);
        H5Fclose(f);
    }
    quiet_end(&q);
    if (st != SPH_OK) {
        free(*strings);
        *strings = NULL;
        m->scene_name = m->scene_text = "";
    }
    return st;
}

/* ---------------------------------------------------------------- snapshot info */

typedef struct info_ctx {
    strbuf *b;
    const char *path;
} info_ctx;

static herr_t info_dataset(hid_t g, const char *name, const H5L_info_t *li, void *data)
{
    (void)li;
    info_ctx *c = data;
    hid_t d = H5Dopen2(g, name, H5P_DEFAULT);
    if (d < 0)
        return 0;
    hid_t t = H5Dget_type(d), sp = H5Dget_space(d);
    hsize_t dims[8] = {0};
    int rank = sp >= 0 ? H5Sget_simple_extent_ndims(sp) : -1;
    if (rank >= 0 && rank <= 8)
        H5Sget_simple_extent_dims(sp, dims, NULL);
    const char *tl = "other";
    if (t >= 0) {
        H5T_class_t cl = H5Tget_class(t);
        size_t sz = H5Tget_size(t);
        if (cl == H5T_FLOAT)
            tl = sz == 8 ? "float64" : "float32";
        else if (cl == H5T_INTEGER)
            tl = sz == 8 ? (H5Tget_sign(t) == H5T_SGN_NONE ? "uint64" : "int64")
                 : sz == 1 ? (H5Tget_sign(t) == H5T_SGN_NONE ? "uint8" : "int8")
                           : "integer";
    }
    char *unit = get_str_attr(d, "unit");
    sb_printf(c->b, "  /particles/%-24s %-8s ", name, tl);
    for (int i = 0; i < rank && i < 8; i++)
        sb_printf(c->b, "%s%llu", i ? " x " : "", (unsigned long long)dims[i]);
    sb_printf(c->b, "  [%s]\n", unit ? unit : "?");
    free(unit);
    if (sp >= 0)
        H5Sclose(sp);
    if (t >= 0)
        H5Tclose(t);
    H5Dclose(d);
    return 0;
}

sph_status io_snapshot_info(const char *path, char **out, sph_error *err)
{
    *out = NULL;
    h5_quiet q;
    quiet_begin(&q);
    sph_status st = SPH_OK;
    hid_t f = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT), g = -1;
    strbuf b = {0};
    if (f < 0) {
        st = h5_fail(err, SPH_ERR_INPUT, "H5Fopen", path, NULL);
        goto done;
    }
    double time = 0, dt = 0;
    int64_t step = 0, dim = 0, count = 0;
    int ok = get_num_attr(f, "time", H5T_NATIVE_DOUBLE, &time) &&
             get_num_attr(f, "step", H5T_NATIVE_INT64, &step);
    get_num_attr(f, "dt", H5T_NATIVE_DOUBLE, &dt);
    get_num_attr(f, "dimension", H5T_NATIVE_INT64, &dim);
    get_num_attr(f, "particle_count", H5T_NATIVE_INT64, &count);
    if (!ok) {
        st = err_set(err, SPH_ERR_INPUT, "%s: not a snapshot (no time/step attributes)", path);
        goto done;
    }
    char *name = get_str_attr(f, "scene_name"), *version = get_str_attr(f, "version");
    char tbuf[40], dbuf[40];
    fmt_double(tbuf, sizeof tbuf, time);
    fmt_double(dbuf, sizeof dbuf, dt);
    sb_printf(&b,
              "file: %s\nscene: %s\nversion: %s\nstep: %" PRId64 "\ntime: %s s\ndt: %s s\n"
              "particles: %" PRId64 "\ndimension: %" PRId64 "\n",
              path, name ? name : "?", version ? version : "?", step, tbuf, dbuf, count, dim);
    free(name);
    free(version);

    /* Restart attributes written by the caller, then the datasets. */
    io_meta m;
    memset(&m, 0, sizeof m);
    attr_ctx ctx = {&m};
    hsize_t idx = 0;
    H5Aiterate2(f, H5_INDEX_NAME, H5_ITER_INC, &idx, collect_attr, &ctx);
    if (m.nattrs > 0)
        sb_printf(&b, "attributes:\n");
    for (int i = 0; i < m.nattrs; i++) {
        const io_attr *a = &m.attrs[i];
        sb_printf(&b, "  %s =", a->name);
        if (a->is_int == IO_ATTR_STRING)
            sb_printf(&b, " %s", a->s);
        for (int j = 0; a->is_int != IO_ATTR_STRING && j < a->count; j++) {
            if (a->is_int == IO_ATTR_INT)
                sb_printf(&b, " %" PRId64, a->l[j]);
            else {
                fmt_double(tbuf, sizeof tbuf, a->d[j]);
                sb_printf(&b, " %s", tbuf);
            }
        }
        sb_printf(&b, "\n");
    }
    sb_printf(&b, "datasets:\n");
    if ((g = H5Gopen2(f, "particles", H5P_DEFAULT)) >= 0) {
        info_ctx ic = {&b, path};
        hsize_t li = 0;
        H5Literate(g, H5_INDEX_NAME, H5_ITER_INC, &li, info_dataset, &ic);
    }
    if (b.failed || !b.p) {
        st = err_set(err, SPH_ERR_RUNTIME, "out of memory describing %s", path);
        goto done;
    }
    *out = b.p;
    b.p = NULL;
done:
    free(b.p);
    if (g >= 0)
        H5Gclose(g);
    if (f >= 0)
        H5Fclose(f);
    quiet_end(&q);
    return st;
}

/* ---------------------------------------------------------------- XDMF series */

typedef struct list_ctx {
    io_series *s;
} list_ctx;

static herr_t list_field(hid_t g, const char *name, const H5L_info_t *li, void *data)
{
    (void)li;
    io_series *s = ((list_ctx *)data)->s;
    if (strcmp(name, "position") == 0 || strcmp(name, "index") == 0 || s->nfields >= 32 ||
        strlen(name) >= sizeof s->field_name[0])
        return 0;
    hid_t d = H5Dopen2(g, name, H5P_DEFAULT);
    if (d < 0)
        return 0;
    hid_t t = H5Dget_type(d), sp = H5Dget_space(d);
    if (t >= 0 && sp >= 0) {
        int rank = H5Sget_simple_extent_ndims(sp);
        hsize_t dims[2] = {0, 1};
        char kind = 0;
        H5T_class_t c = H5Tget_class(t);
        size_t size = H5Tget_size(t);
        if (c == H5T_FLOAT && size == 8)
            kind = 'd';
        else if (c == H5T_INTEGER && size == 8)
            kind = 'l';
        else if (c == H5T_INTEGER && size == 1)
            kind = 'b';
        if (kind && (rank == 1 || rank == 2) && H5Sget_simple_extent_dims(sp, dims, NULL) >= 0) {
            int k = s->nfields++;
            snprintf(s->field_name[k], sizeof s->field_name[k], "%s", name);
            s->field_ncomp[k] = rank == 1 ? 1 : (int)dims[1];
            s->field_type[k] = kind;
        }
    }
    if (sp >= 0)
        H5Sclose(sp);
    if (t >= 0)
        H5Tclose(t);
    H5Dclose(d);
    return 0;
}

/* Fill s->dim and/or s->field_* from a snapshot; 1 on success. */
static int series_describe_from(io_series *s, const char *path)
{
    h5_quiet q;
    quiet_begin(&q);
    int ok = 0;
    hid_t f = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT);
    if (f >= 0) {
        int64_t dim = 0;
        ok = 1;
        if (s->dim == 0) {
            ok = get_num_attr(f, "dimension", H5T_NATIVE_INT64, &dim) && (dim == 2 || dim == 3);
            if (ok)
                s->dim = (int)dim;
        }
        if (ok && s->nfields == 0) {
            hid_t g = H5Gopen2(f, "particles", H5P_DEFAULT);
            ok = g >= 0;
            if (ok) {
                list_ctx c = {s};
                hsize_t idx = 0;
                ok = H5Literate(g, H5_INDEX_NAME, H5_ITER_INC, &idx, list_field, &c) >= 0;
                H5Gclose(g);
            }
        }
        H5Fclose(f);
    }
    quiet_end(&q);
    return ok;
}

static void xdmf_item(strbuf *b, const char *indent, size_t n, int ncomp, char kind,
                      const char *file, const char *dataset)
{
    const char *nt = kind == 'd' ? "Float" : kind == 'l' ? "Int" : "UChar";
    int prec = kind == 'b' ? 1 : 8;
    sb_printf(b, "%s<DataItem Dimensions=\"%zu", indent, n);
    if (ncomp > 1)
        sb_printf(b, " %d", ncomp);
    sb_printf(b, "\" NumberType=\"%s\" Precision=\"%d\" Format=\"HDF\">", nt, prec);
    sb_xml(b, file);
    sb_printf(b, ":/particles/");
    sb_xml(b, dataset);
    sb_printf(b, "</DataItem>\n");
}

static const char *attribute_kind(int ncomp, int dim)
{
    if (ncomp == 1)
        return "Scalar";
    if (ncomp == dim)
        return "Vector";
    if (ncomp == 6)
        return "Tensor6";
    if (ncomp == 9)
        return "Tensor";
    return "Matrix";
}

static char *series_xml(const io_series *s, const char *name)
{
    strbuf b = {0};
    const int dim = s->dim == 2 ? 2 : 3;
    sb_printf(&b, "<?xml version=\"1.0\" encoding=\"utf-8\"?>\n"
                  "<Xdmf xmlns:xi=\"http://www.w3.org/2001/XInclude\" Version=\"3.0\">\n"
                  "  <Domain>\n    <Grid Name=\"");
    sb_xml(&b, name);
    sb_printf(&b, "\" GridType=\"Collection\" CollectionType=\"Temporal\">\n");
    for (int i = 0; i < s->count; i++) {
        const io_series_entry *e = &s->e[i];
        char tbuf[40];
        fmt_double(tbuf, sizeof tbuf, e->time);
        sb_printf(&b, "      <Grid Name=\"");
        sb_xml(&b, name);
        sb_printf(&b, "_%06ld\" GridType=\"Uniform\">\n", e->step);
        sb_printf(&b, "        <Time Value=\"%s\"/>\n", tbuf);
        sb_printf(&b,
                  "        <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"%zu\" "
                  "NodesPerElement=\"1\">\n",
                  e->n);
        xdmf_item(&b, "          ", e->n, 1, 'l', e->file, "index");
        sb_printf(&b, "        </Topology>\n");
        sb_printf(&b, "        <Geometry GeometryType=\"%s\">\n", dim == 2 ? "XY" : "XYZ");
        xdmf_item(&b, "          ", e->n, dim, 'd', e->file, "position");
        sb_printf(&b, "        </Geometry>\n");
        for (int k = 0; k < s->nfields; k++) {
            sb_printf(&b, "        <Attribute Name=\"");
            sb_xml(&b, s->field_name[k]);
            sb_printf(&b, "\" AttributeType=\"%s\" Center=\"Node\">\n",
                      attribute_kind(s->field_ncomp[k], dim));
            xdmf_item(&b, "          ", e->n, s->field_ncomp[k], s->field_type[k], e->file,
                      s->field_name[k]);
            sb_printf(&b, "        </Attribute>\n");
        }
        sb_printf(&b, "      </Grid>\n");
    }
    sb_printf(&b, "    </Grid>\n  </Domain>\n</Xdmf>\n");
    if (b.failed) {
        free(b.p);
        return NULL;
    }
    return b.p;
}

static sph_status series_write(const io_series *s, const char *dir, const char *name,
                               sph_error *err)
{
    char file[512], path[IO_PATH_MAX];
    int k = snprintf(file, sizeof file, "%s.xdmf", name);
    if (k < 0 || (size_t)k >= sizeof file || !join_path(path, sizeof path, dir, file))
        return err_set(err, SPH_ERR_INPUT, "series path too long: %s/%s", dir ? dir : "", name);
    char *text = series_xml(s, name);
    if (!text)
        return err_set(err, SPH_ERR_RUNTIME, "out of memory writing %s", path);
    sph_status st = io_write_text_atomic(path, text, err);
    free(text);
    return st;
}

static int series_reserve(io_series *s, int need)
{
    if (need <= s->cap)
        return 1;
    int cap = s->cap < 16 ? 16 : s->cap;
    while (cap < need) {
        if (cap > INT32_MAX / 2)
            return 0;
        cap *= 2;
    }
    size_t bytes;
    if (!size_mul((size_t)cap, sizeof *s->e, &bytes))
        return 0;
    io_series_entry *e = realloc(s->e, bytes);
    if (!e)
        return 0;
    s->e = e;
    s->cap = cap;
    return 1;
}

sph_status io_series_add(io_series *s, const char *dir, const char *name, double time, long step,
                         size_t n, const char *file, sph_error *err)
{
    if (!file || strlen(file) >= sizeof s->e[0].file)
        return err_set(err, SPH_ERR_INPUT, "snapshot name too long for the series: %s",
                       file ? file : "(null)");
    if (s->dim == 0 || s->nfields == 0) {
        char path[IO_PATH_MAX];
        int ok = join_path(path, sizeof path, dir, file) && series_describe_from(s, path);
        if (!ok && s->dim == 0)
            return err_set(err, SPH_ERR_RUNTIME,
                           "cannot read the dimension and fields for the series from %s/%s",
                           dir ? dir : ".", file);
    }
    int keep = 0;
    while (keep < s->count && s->e[keep].step < step)
        keep++;
    s->count = keep;
    if (!series_reserve(s, s->count + 1))
        return err_set(err, SPH_ERR_RUNTIME, "out of memory growing the series %s", name);
    io_series_entry *e = &s->e[s->count++];
    memset(e, 0, sizeof *e);
    e->time = time;
    e->step = step;
    e->n = n;
    snprintf(e->file, sizeof e->file, "%s", file);
    return series_write(s, dir, name, err);
}

void io_series_free(io_series *s)
{
    free(s->e);
    s->e = NULL;
    s->count = s->cap = 0;
}

static int entry_cmp(const void *a, const void *b)
{
    long x = ((const io_series_entry *)a)->step, y = ((const io_series_entry *)b)->step;
    return (x > y) - (x < y);
}

/* <name>_<6 or more digits>.h5 -> step; -1 otherwise. */
static long parse_snapshot_name(const char *file, const char *name)
{
    size_t ln = strlen(name);
    if (strncmp(file, name, ln) != 0 || file[ln] != '_')
        return -1;
    const char *p = file + ln + 1, *q = p;
    while (*q >= '0' && *q <= '9')
        q++;
    if (q - p < 6 || q - p > 18 || strcmp(q, ".h5") != 0)
        return -1;
    return strtol(p, NULL, 10);
}

sph_status io_series_scan(io_series *s, const char *dir, const char *name, long max_step,
                          sph_error *err)
{
    const char *d = dir && dir[0] ? dir : ".";
    DIR *dp = opendir(d);
    if (!dp)
        return err_set(err, SPH_ERR_INPUT, "cannot list %s: %s", d, strerror(errno));
    s->count = 0;
    sph_status st = SPH_OK;
    h5_quiet q;
    quiet_begin(&q);
    struct dirent *de;
    while ((de = readdir(dp))) {
        long step = parse_snapshot_name(de->d_name, name);
        if (step < 0 || step > max_step || strlen(de->d_name) >= sizeof s->e[0].file)
            continue;
        char path[IO_PATH_MAX];
        if (!join_path(path, sizeof path, dir, de->d_name))
            continue;
        hid_t f = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT);
        if (f < 0)
            continue;
        double time = 0;
        int64_t count = -1;
        int ok = get_num_attr(f, "time", H5T_NATIVE_DOUBLE, &time) &&
                 get_num_attr(f, "particle_count", H5T_NATIVE_INT64, &count) && count >= 0;
        H5Fclose(f);
        if (!ok)
            continue;
        if (!series_reserve(s, s->count + 1)) {
            st = err_set(err, SPH_ERR_RUNTIME, "out of memory scanning %s", d);
            break;
        }
        io_series_entry *e = &s->e[s->count++];
        memset(e, 0, sizeof *e);
        e->time = time;
        e->step = step;
        e->n = (size_t)count;
        snprintf(e->file, sizeof e->file, "%s", de->d_name);
    }
    quiet_end(&q);
    closedir(dp);
    if (st != SPH_OK)
        return st;
    qsort(s->e, (size_t)s->count, sizeof *s->e, entry_cmp);
    if (s->count > 0 && (s->dim == 0 || s->nfields == 0)) {
        char path[IO_PATH_MAX];
        if (join_path(path, sizeof path, dir, s->e[0].file))
            series_describe_from(s, path);
    }
    return SPH_OK;
}

/* ---------------------------------------------------------------- text files, energy log */

sph_status io_write_text_atomic(const char *path, const char *text, sph_error *err)
{
    char tmp[IO_PATH_MAX + 8];
    if (!tmp_name(tmp, sizeof tmp, path))
        return err_set(err, SPH_ERR_INPUT, "path too long: %s", path);
    FILE *fp = fopen(tmp, "w");
    if (!fp)
        return err_set(err, SPH_ERR_RUNTIME, "cannot create %s: %s", tmp, strerror(errno));
    size_t len = strlen(text);
    int bad = fwrite(text, 1, len, fp) != len || fflush(fp) != 0 || fsync(fileno(fp)) != 0;
    int e = errno;
    if (fclose(fp) != 0 && !bad) {
        bad = 1;
        e = errno;
    }
    if (bad) {
        remove(tmp);
        return err_set(err, SPH_ERR_RUNTIME, "cannot write %s: %s", tmp, strerror(e));
    }
    if (rename(tmp, path) != 0) {
        e = errno;
        remove(tmp);
        return err_set(err, SPH_ERR_RUNTIME, "cannot rename %s to %s: %s", tmp, path, strerror(e));
    }
    fsync_dir_of(path);
    return SPH_OK;
}

static const char energy_header[] =
    "step,time,dt,kinetic,potential,internal,total,wall_loss,alpha_mean,alpha_min,"
    "alpha_clamped_fraction,carry_left,forced_work,particles,ranks,imbalance,wall_seconds\n";

/* Keep the header and the lines of steps < first_step; everything else goes. */
static sph_status energy_truncate(const char *path, long first_step, sph_error *err)
{
    FILE *in = fopen(path, "r");
    if (!in) {
        if (errno == ENOENT)
            return SPH_OK; /* nothing to keep: opened fresh by the caller */
        return err_set(err, SPH_ERR_RUNTIME, "cannot read %s: %s", path, strerror(errno));
    }
    strbuf b = {0};
    sb_printf(&b, "%s", energy_header);
    char *line = NULL;
    size_t cap = 0;
    ssize_t len;
    while ((len = getline(&line, &cap, in)) > 0) {
        char *end;
        errno = 0;
        long step = strtol(line, &end, 10);
        if (end == line || *end != ',' || errno != 0 || step >= first_step)
            continue; /* header, torn last line of a killed run, or a step to redo */
        if (line[len - 1] != '\n')
            continue;
        sb_printf(&b, "%s", line);
    }
    int rerr = ferror(in);
    free(line);
    fclose(in);
    if (rerr) {
        free(b.p);
        return err_set(err, SPH_ERR_RUNTIME, "cannot read %s", path);
    }
    if (b.failed) {
        free(b.p);
        return err_set(err, SPH_ERR_RUNTIME, "out of memory rewriting %s", path);
    }
    sph_status st = io_write_text_atomic(path, b.p, err);
    free(b.p);
    return st;
}

sph_status io_energy_open(io_energy_log *log, const char *dir, const char *name, int append,
                          long first_step, sph_error *err)
{
    log->fp = NULL;
    char file[512];
    int k = snprintf(file, sizeof file, "%s_energy.csv", name);
    if (k < 0 || (size_t)k >= sizeof file || !join_path(log->path, sizeof log->path, dir, file))
        return err_set(err, SPH_ERR_INPUT, "energy log path too long: %s/%s", dir ? dir : "",
                       name);
    int fresh = 1;
    if (append) {
        sph_status st = energy_truncate(log->path, first_step, err);
        if (st != SPH_OK)
            return st;
        struct stat sb;
        fresh = stat(log->path, &sb) != 0;
    }
    log->fp = fopen(log->path, fresh ? "w" : "a");
    if (!log->fp)
        return err_set(err, SPH_ERR_RUNTIME, "cannot open %s: %s", log->path, strerror(errno));
    if (fresh && (fputs(energy_header, log->fp) < 0 || fflush(log->fp) != 0)) {
        int e = errno;
        fclose(log->fp);
        log->fp = NULL;
        return err_set(err, SPH_ERR_RUNTIME, "cannot write %s: %s", log->path, strerror(e));
    }
    return SPH_OK;
}

sph_status io_energy_write(io_energy_log *log, const io_energy_row *w, sph_error *err)
{
    if (!log->fp)
        return err_set(err, SPH_ERR_RUNTIME, "energy log %s is not open", log->path);
    int k = fprintf(log->fp,
                    "%ld,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,"
                    "%zu,%d,%.17g,%.17g\n",
                    w->step, w->time, w->dt, w->kinetic, w->potential, w->internal, w->total,
                    w->wall_loss, w->alpha_mean, w->alpha_min, w->alpha_clamped_fraction,
                    w->carry_left, w->forced_work, w->particles, w->ranks, w->imbalance,
                    w->wall_seconds);
    if (k < 0 || fflush(log->fp) != 0)
        return err_set(err, SPH_ERR_RUNTIME, "cannot write %s: %s", log->path, strerror(errno));
    return SPH_OK;
}

void io_energy_close(io_energy_log *log)
{
    if (log->fp)
        fclose(log->fp);
    log->fp = NULL;
}

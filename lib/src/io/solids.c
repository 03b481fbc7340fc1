/* io/solids: see solids.h. */
#include "io/solids.h"

#include <hdf5.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "io/files.h"
#include "io/h5util.h"

sph_status io_solids_build(const scene *sc, const int (*open)[2], tess_mesh *m, sph_error *err)
{
    tess_init(m, sc->dim);
    const double *lo = sc->domain.lo, *hi = sc->domain.hi;
    if (sc->box_walls) {
        int skip[3][2] = {{0, 0}, {0, 0}, {0, 0}};
        for (int a = 0; open && a < 3; a++)
            for (int u = 0; u < 2; u++)
                skip[a][u] = open[a][u] != 0;
        tess_box(m, lo, hi, (const int(*)[2])skip, 0);
    }
    for (int p = 0; p < sc->nplanes; p++)
        tess_plane_in_box(m, sc->planes[p].point, sc->planes[p].normal, lo, hi, 0);
    for (int o = 0; o < sc->nobstacles; o++)
        tess_box(m, sc->obstacles[o].lo, sc->obstacles[o].hi, NULL, o + 1);
    for (int s = 0; sc->geom && s < sc->nsolids; s++)
        tess_shape(m, sc->geom, sc->solids[s].shape_index, lo, hi, sc->spacing,
                   sc->nobstacles + 1 + s);
    if (m->failed) {
        tess_free(m);
        return err_set(err, SPH_ERR_RUNTIME, "out of memory building the solids' surfaces");
    }
    return SPH_OK;
}

static int write_data(hid_t g, const char *name, int rank, const hsize_t *dims, const void *data,
                     hid_t mtype, hid_t ftype)
{
    hid_t sp = H5Screate_simple(rank, dims, NULL);
    if (sp < 0)
        return 0;
    /* No modification times in the object headers: the same mesh gives the same bytes. */
    hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
    hid_t d = dcpl >= 0 && H5Pset_obj_track_times(dcpl, 0) >= 0
                  ? H5Dcreate2(g, name, ftype, sp, H5P_DEFAULT, dcpl, H5P_DEFAULT)
                  : -1;
    if (dcpl >= 0)
        H5Pclose(dcpl);
    int ok = d >= 0 && (dims[0] == 0 || H5Dwrite(d, mtype, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) >= 0);
    if (d >= 0)
        ok = H5Dclose(d) >= 0 && ok;
    H5Sclose(sp);
    return ok;
}

static int put_attr(hid_t f, const char *name, int64_t v)
{
    hid_t sp = H5Screate(H5S_SCALAR);
    if (sp < 0)
        return 0;
    hid_t a = H5Acreate2(f, name, H5T_STD_I64LE, sp, H5P_DEFAULT, H5P_DEFAULT);
    int ok = a >= 0 && H5Awrite(a, H5T_NATIVE_INT64, &v) >= 0;
    if (a >= 0)
        ok = H5Aclose(a) >= 0 && ok;
    H5Sclose(sp);
    return ok;
}

sph_status io_solids_write(const char *dir, const char *file, const tess_mesh *m,
                           const tess_pose *pose, int npose, sph_error *err)
{
    char path[IO_PATH_MAX], tmp[IO_PATH_MAX + 8];
    if (!io_join_path(path, sizeof path, dir, file) || !io_tmp_name(tmp, sizeof tmp, path))
        return err_set(err, SPH_ERR_INPUT, "solids file path too long: %s/%s", dir ? dir : "",
                       file);
    const int dim = m->dim, nv = tess_nv(m);
    const size_t nc = m->ncells, np = nc * (size_t)nv;
    double *pts = malloc((np ? np : 1) * (size_t)dim * sizeof *pts);
    int64_t *conn = malloc((np ? np : 1) * sizeof *conn);
    tess_mesh moved = *m;
    double *all = NULL;
    if (pose && npose > 0 && pts && conn) {
        all = malloc((np ? np : 1) * 3 * sizeof *all);
        if (all) {
            memcpy(all, m->pts, np * 3 * sizeof *all);
            moved.pts = all;
            tess_move(&moved, pose, npose);
        }
    }
    if (!pts || !conn || (pose && npose > 0 && !all)) {
        free(pts), free(conn), free(all);
        return err_set(err, SPH_ERR_RUNTIME, "out of memory writing %s", path);
    }
    for (size_t i = 0; i < np; i++) {
        for (int k = 0; k < dim; k++)
            pts[(size_t)dim * i + (size_t)k] = moved.pts[3 * i + (size_t)k];
        conn[i] = (int64_t)i;
    }
    free(all);
    io_h5_quiet q;
    io_h5_quiet_begin(&q);
    const char *failed = NULL;
    hid_t f = H5Fcreate(tmp, H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    if (f < 0)
        failed = "H5Fcreate";
    hid_t gcpl = H5Pcreate(H5P_GROUP_CREATE);
    if (gcpl >= 0)
        H5Pset_obj_track_times(gcpl, 0);
    hid_t g = f >= 0 && gcpl >= 0 ? H5Gcreate2(f, "solids", H5P_DEFAULT, gcpl, H5P_DEFAULT) : -1;
    if (gcpl >= 0)
        H5Pclose(gcpl);
    if (!failed && g < 0)
        failed = "H5Gcreate2";
    const hsize_t dp[2] = {np, (hsize_t)dim}, dc[2] = {nc, (hsize_t)nv}, ds[1] = {nc};
    if (!failed && !write_data(g, "points", 2, dp, pts, H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE))
        failed = "H5Dwrite (points)";
    if (!failed && !write_data(g, "connectivity", 2, dc, conn, H5T_NATIVE_INT64, H5T_STD_I64LE))
        failed = "H5Dwrite (connectivity)";
    if (!failed && !write_data(g, "solid", 1, ds, m->solid, H5T_NATIVE_INT64, H5T_STD_I64LE))
        failed = "H5Dwrite (solid)";
    if (!failed && (!put_attr(f, "dimension", dim) || !put_attr(f, "cell_count", (int64_t)nc)))
        failed = "H5Awrite";
    if (g >= 0 && H5Gclose(g) < 0 && !failed)
        failed = "H5Gclose";
    if (f >= 0 && H5Fclose(f) < 0 && !failed)
        failed = "H5Fclose";
    io_h5_quiet_end(&q);
    free(pts);
    free(conn);
    if (failed) {
        remove(tmp);
        return err_set(err, SPH_ERR_RUNTIME, "HDF5 %s failed on %s", failed, tmp);
    }
    return io_commit_tmp(tmp, path, err);
}

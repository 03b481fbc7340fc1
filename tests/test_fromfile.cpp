// fluid.files: particles read from a CSV file, a plain HDF5 file and a libsph snapshot load
// to exactly the values written (held against the values the test wrote itself, and
// against a snapshot read through HDF5 directly), a file region equal to a lattice block runs
// the same bits as the block, a restart continues exactly and refuses a changed file, and
// the limits hold.
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <hdf5.h>

#include "test_sim.h"
#include "test_util.h"

extern "C" {
#include "scene/scene.h"
}

using sphtest::make_temp_dir;
using sphtest::read_file;
using sphtest::run;
using sphtest::sph_exe;

namespace {

void write_text(const std::string &path, const std::string &text)
{
    std::ofstream f(path, std::ios::binary);
    f << text;
}

std::string num(double v)
{
    char b[40];
    std::snprintf(b, sizeof b, "%.17g", v);
    return b;
}

// A dataset read through HDF5 directly (not through libsph's reader), as doubles.
std::vector<double> read_h5(const std::string &file, const char *name, hsize_t *rows = nullptr)
{
    std::vector<double> out;
    hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    EXPECT_GE(f, 0) << file;
    if (f < 0)
        return out;
    hid_t d = H5Dopen2(f, name, H5P_DEFAULT);
    EXPECT_GE(d, 0) << name;
    if (d >= 0) {
        hid_t sp = H5Dget_space(d);
        hsize_t dims[2] = {0, 1};
        H5Sget_simple_extent_dims(sp, dims, nullptr);
        if (rows)
            *rows = dims[0];
        out.resize(dims[0] * (H5Sget_simple_extent_ndims(sp) == 2 ? dims[1] : 1));
        H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data());
        H5Sclose(sp);
        H5Dclose(d);
    }
    H5Fclose(f);
    return out;
}

// The energy log less the columns that describe the run, not the physics.
std::vector<std::map<std::string, std::string>> energy_log(const std::string &path)
{
    std::istringstream in(read_file(path));
    std::string line;
    std::vector<std::string> head;
    std::vector<std::map<std::string, std::string>> rows;
    auto split = [](const std::string &s) {
        std::vector<std::string> v;
        std::stringstream ss(s);
        std::string c;
        while (std::getline(ss, c, ','))
            v.push_back(c);
        return v;
    };
    while (std::getline(in, line)) {
        if (line.empty() || line[0] == '#')
            continue;
        if (head.empty()) {
            head = split(line);
            continue;
        }
        std::vector<std::string> v = split(line);
        std::map<std::string, std::string> r;
        for (size_t k = 0; k < v.size() && k < head.size(); k++)
            if (head[k] != "wall_seconds" && head[k] != "ranks" && head[k] != "imbalance")
                r[head[k]] = v[k];
        rows.push_back(r);
    }
    return rows;
}

// This rank's particles by id: id -> index.
std::map<int64_t, size_t> by_id(const sphtest::Sim &s)
{
    std::map<int64_t, size_t> m;
    const int64_t *id = s.field<int64_t>(s.sim->f.id);
    for (size_t i = 0; i < s.sim->reg.n; i++)
        m[id[i]] = i;
    return m;
}

const char *kScene2D = R"(scene:
  name: ff
  dimension: 2
domain:
  lo: [0, 0]
  hi: [1, 1]
fluid:
  spacing: 0.05
  mass: 0.125
)";

} // namespace

// A CSV file: columns in any order, comments and blank lines skipped, CRLF lines; the
// particles follow a block's ids, keep the file's order, positions and velocities bit for
// bit; a second item of the same file moved by an offset with its velocity overridden.
TEST(FromFile, CsvLoadsExactlyTheValuesWritten)
{
    const std::string d = make_temp_dir("ff_csv");
    std::vector<double> x, y, vx, vy;
    std::string text = "# written by the test\nvy, x ,vx,y\n";
    for (int j = 0; j < 5; j++)
        for (int i = 0; i < 6; i++) {
            const int k = j * 6 + i;
            x.push_back(0.3 + 0.05 * i + 1e-3 * std::sin(1.0 + k));
            y.push_back(0.2 + 0.05 * j + 1e-3 * std::cos(2.0 + k));
            vx.push_back(std::sqrt(2.0) * (k - 7));
            vy.push_back(-1.0 / (3.0 + k));
            text += num(vy.back()) + "," + num(x.back()) + ", " + num(vx.back()) + "," +
                    num(y.back()) + (k % 3 == 0 ? "\r\n" : "\n");
            if (k == 10)
                text += "\n# a comment between rows\n";
        }
    write_text(d + "/pts.csv", text);
    std::string sc = std::string(kScene2D) + R"(  blocks:
    - lo: [0, 0]
      hi: [0.2, 0.1]
  files:
    - path: )" + d + R"(/pts.csv
    - path: )" + d + R"(/pts.csv
      offset: [0.125, 0.5]
      override_velocity: true
      velocity: [1.5, -2]
run:
  end_time: 0.01
)";
    sphtest::Sim s;
    ASSERT_EQ(s.start(sc), SPH_OK) << s.sim->err.msg;
    const size_t nblock = 4 * 2, nf = x.size();
    ASSERT_EQ(s.sim->reg.n, nblock + 2 * nf);
    auto idx = by_id(s);
    const double *px = s.field<double>(s.sim->f.pos), *pv = s.field<double>(s.sim->f.vel);
    const double *pm = s.field<double>(s.sim->f.mass);
    for (size_t k = 0; k < nf; k++) {
        const size_t a = idx.at((int64_t)(nblock + k)), b = idx.at((int64_t)(nblock + nf + k));
        EXPECT_EQ(px[2 * a], x[k]) << k;
        EXPECT_EQ(px[2 * a + 1], y[k]) << k;
        EXPECT_EQ(pv[2 * a], vx[k]) << k;
        EXPECT_EQ(pv[2 * a + 1], vy[k]) << k;
        EXPECT_EQ(pm[a], 0.125);
        EXPECT_EQ(px[2 * b], x[k] + 0.125) << k;
        EXPECT_EQ(px[2 * b + 1], y[k] + 0.5) << k;
        EXPECT_EQ(pv[2 * b], 1.5);
        EXPECT_EQ(pv[2 * b + 1], -2.0);
    }
    // The block's particles come first (ids 0..7) and lie on its lattice.
    for (size_t k = 0; k < nblock; k++) {
        const size_t a = idx.at((int64_t)k);
        EXPECT_EQ(px[2 * a], 0.0 + ((double)(k % 4) + 0.5) * 0.05) << k;
    }
}

// A plain HDF5 file (position float64, velocity float32, converted by HDF5) in 3D, without
// fluid.mass: the mass is the lattice mass at fluid.spacing (the blocks' mass0).
TEST(FromFile, Hdf5LoadsExactlyTheValuesWritten)
{
    const std::string d = make_temp_dir("ff_h5"), path = d + "/pts.h5";
    const hsize_t n = 27;
    std::vector<double> x(n * 3);
    std::vector<float> v(n * 3);
    for (hsize_t k = 0; k < n; k++)
        for (int a = 0; a < 3; a++) {
            const int i = a == 0 ? (int)(k % 3) : a == 1 ? (int)(k / 3 % 3) : (int)(k / 9);
            x[k * 3 + a] = 0.4 + 0.1 * i + 1e-3 * std::sin(3.0 * k + a);
            v[k * 3 + a] = (float)(0.25 * a - 0.01 * (double)k);
        }
    {
        hid_t f = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
        hsize_t dims[2] = {n, 3};
        hid_t sp = H5Screate_simple(2, dims, nullptr);
        hid_t dx = H5Dcreate2(f, "position", H5T_IEEE_F64LE, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
        hid_t dv = H5Dcreate2(f, "velocity", H5T_IEEE_F32LE, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
        H5Dwrite(dx, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, x.data());
        H5Dwrite(dv, H5T_NATIVE_FLOAT, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
        H5Dclose(dx);
        H5Dclose(dv);
        H5Sclose(sp);
        H5Fclose(f);
    }
    const std::string sc = R"(scene:
  name: ff3
domain:
  lo: [0, 0, 0]
  hi: [1, 1, 1]
fluid:
  spacing: 0.1
  files:
    - path: )" + path + R"(
run:
  end_time: 0.01
)";
    sphtest::Sim s;
    ASSERT_EQ(s.start(sc), SPH_OK) << s.sim->err.msg;
    ASSERT_EQ(s.sim->reg.n, (size_t)n);
    auto idx = by_id(s);
    const double *px = s.field<double>(s.sim->f.pos), *pv = s.field<double>(s.sim->f.vel);
    const double *pm = s.field<double>(s.sim->f.mass);
    for (hsize_t k = 0; k < n; k++) {
        const size_t i = idx.at((int64_t)k);
        for (int a = 0; a < 3; a++) {
            EXPECT_EQ(px[3 * i + a], x[k * 3 + a]) << k;
            EXPECT_EQ(pv[3 * i + a], (double)v[k * 3 + a]) << k;
        }
        EXPECT_EQ(pm[i], s.sim->model.mass0);
    }
    EXPECT_GT(s.sim->model.mass0, 0.0);
}

namespace {
// A small 2D tank: dynamic wall particles, the continuity density, a fixed sound speed.
std::string tank(const std::string &fluid)
{
    return R"(scene:
  name: tank
  dimension: 2
domain:
  lo: [0, 0]
  hi: [0.6, 0.4]
fluid:
  spacing: 0.02
  rest_density: 1000
)" + fluid + R"(scheme:
  name: wcsph
  sound_speed: 20
  density: continuity
boundary:
  particles: dynamic
integrator:
  name: leapfrog
  dt: 2.0e-4
run:
  end_time: 1
)";
}
const char *kBlock = "  blocks:\n    - lo: [0, 0]\n      hi: [0.2, 0.3]\n";

// The block's lattice (x fastest, at lo + (i + 1/2) s) as a CSV file, written with 17 digits.
void lattice_csv(const std::string &path)
{
    std::string t = "x,y\n";
    for (int j = 0; j < 15; j++)
        for (int i = 0; i < 10; i++)
            t += num(0.0 + ((double)i + 0.5) * 0.02) + "," + num(0.0 + ((double)j + 0.5) * 0.02) + "\n";
    write_text(path, t);
}
} // namespace

// A snapshot of another run as a file region: the fluid rows of the snapshot (its wall
// particles left out) load in their order with the snapshot's positions, velocities, masses
// and densities, bit for bit (the snapshot read through HDF5 here, not libsph's reader).
TEST(FromFile, SnapshotOfAnotherRunReproducesItsState)
{
    const std::string d = make_temp_dir("ff_snap");
    write_text(d + "/a.yaml", tank(kBlock));
    std::string out;
    ASSERT_EQ(run(sph_exe() + " run " + d + "/a.yaml --steps 60 --quiet --out " + d + "/a", &out), 0) << out;
    const std::string snap = d + "/a/tank_000060.h5";
    hsize_t rows = 0;
    std::vector<double> x = read_h5(snap, "/particles/position", &rows), v = read_h5(snap, "/particles/velocity"),
                        m = read_h5(snap, "/particles/mass"), rho = read_h5(snap, "/particles/density"),
                        wall = read_h5(snap, "/particles/boundary");
    ASSERT_EQ(wall.size(), rows);
    // The particles moved: the file is not the lattice.
    write_text(d + "/b.yaml", tank("  files:\n    - path: a/tank_000060.h5\n      spacing_tolerance: 0\n"));
    sphtest::Sim s;
    ASSERT_EQ(sph_sim_load_scene_file(s.sim, (d + "/b.yaml").c_str()), SPH_OK) << s.sim->err.msg;
    sph_run_options o{};
    o.write_outputs = 0;
    ASSERT_EQ(sph_sim_init(s.sim, &o, nullptr), SPH_OK) << s.sim->err.msg;
    auto idx = by_id(s);
    const double *px = s.field<double>(s.sim->f.pos), *pv = s.field<double>(s.sim->f.vel);
    const double *pm = s.field<double>(s.sim->f.mass), *pr = s.field<double>(s.sim->f.rho);
    const uint8_t *pw = s.field<uint8_t>(s.sim->f.wall);
    int64_t k = 0;
    size_t moved = 0;
    for (hsize_t r = 0; r < rows; r++) {
        if (wall[r] != 0.0)
            continue;
        const size_t i = idx.at(k++);
        EXPECT_EQ(pw[i], 0);
        for (int a = 0; a < 2; a++) {
            EXPECT_EQ(px[2 * i + a], x[2 * r + a]) << r;
            EXPECT_EQ(pv[2 * i + a], v[2 * r + a]) << r;
        }
        EXPECT_EQ(pm[i], m[r]) << r;
        EXPECT_EQ(pr[i], rho[r]) << r;
        moved += pv[2 * i] != 0.0 || pv[2 * i + 1] != 0.0;
    }
    EXPECT_EQ(k, 150); // the block's 10 x 15 particles, the walls left out
    EXPECT_GT(moved, 0u);
}

// A CSV file holding a block's lattice runs the same bits as the block: the energy log
// (less the wall-clock columns) and the last snapshot's positions, with 1 and 2 threads.
TEST(FromFile, FileEqualToABlockRunsTheSameBits)
{
    const std::string d = make_temp_dir("ff_block");
    lattice_csv(d + "/lattice.csv");
    write_text(d + "/block.yaml", tank(kBlock));
    write_text(d + "/file.yaml", tank("  files:\n    - path: lattice.csv\n"));
    std::string out;
    ASSERT_EQ(run(sph_exe() + " run " + d + "/block.yaml --steps 80 --quiet --out " + d + "/b", &out), 0) << out;
    ASSERT_EQ(run(sph_exe() + " run " + d + "/file.yaml --steps 80 --quiet --out " + d + "/f", &out), 0) << out;
    ASSERT_EQ(run("OMP_NUM_THREADS=2 " + sph_exe() + " run " + d + "/file.yaml --steps 80 --quiet --out " + d + "/f2", &out), 0) << out;
    auto lb = energy_log(d + "/b/tank_energy.csv"), lf = energy_log(d + "/f/tank_energy.csv"),
         lf2 = energy_log(d + "/f2/tank_energy.csv");
    ASSERT_EQ(lb.size(), 81u);
    EXPECT_TRUE(lb == lf) << "the energy logs of the block and the file differ";
    EXPECT_TRUE(lf == lf2) << "the file's energy log differs with 2 threads";
    const std::vector<double> xb = read_h5(d + "/b/tank_000080.h5", "/particles/position"),
                              xf = read_h5(d + "/f/tank_000080.h5", "/particles/position"),
                              xf2 = read_h5(d + "/f2/tank_000080.h5", "/particles/position");
    ASSERT_FALSE(xb.empty());
    EXPECT_TRUE(xb == xf);
    EXPECT_TRUE(xf == xf2);
    const std::vector<double> x0 = read_h5(d + "/b/tank_000000.h5", "/particles/position");
    EXPECT_FALSE(x0 == xb); // the fluid moved
}

// A restart of a file region continues exactly (its particles come from the snapshot), and
// a restart after the file changed is refused, naming the digest.
TEST(FromFile, RestartContinuesAndRefusesAChangedFile)
{
    const std::string d = make_temp_dir("ff_restart");
    lattice_csv(d + "/lattice.csv");
    write_text(d + "/file.yaml", tank("  files:\n    - path: lattice.csv\n"));
    std::string out;
    ASSERT_EQ(run(sph_exe() + " run " + d + "/file.yaml --steps 40 --snapshot-every 20 --quiet --out " + d + "/full", &out), 0) << out;
    ASSERT_EQ(run(sph_exe() + " run " + d + "/file.yaml --steps 20 --restart " + d +
                      "/full/tank_000020.h5 --quiet --out " + d + "/r", &out), 0) << out;
    EXPECT_TRUE(read_h5(d + "/full/tank_000040.h5", "/particles/position") ==
                read_h5(d + "/r/tank_000040.h5", "/particles/position"));
    EXPECT_TRUE(read_h5(d + "/full/tank_000040.h5", "/particles/velocity") ==
                read_h5(d + "/r/tank_000040.h5", "/particles/velocity"));
    // The same restart with its own scene text (the file named absolute, its digest given).
    ASSERT_EQ(run(sph_exe() + " run --steps 20 --restart " + d + "/full/tank_000020.h5 --quiet --out " + d + "/r2", &out), 0) << out;
    EXPECT_TRUE(read_h5(d + "/full/tank_000040.h5", "/particles/position") ==
                read_h5(d + "/r2/tank_000040.h5", "/particles/position"));
    // One digit of the file changed: both restarts are refused.
    std::string t = read_file(d + "/lattice.csv");
    t.replace(t.find("0.01,"), 5, "0.011,");
    write_text(d + "/lattice.csv", t);
    EXPECT_EQ(run(sph_exe() + " run " + d + "/file.yaml --steps 20 --restart " + d +
                      "/full/tank_000020.h5 --quiet --out " + d + "/r3", &out), 2) << out;
    EXPECT_NE(out.find("digest"), std::string::npos) << out;
    EXPECT_EQ(run(sph_exe() + " run --steps 20 --restart " + d + "/full/tank_000020.h5 --quiet --out " + d + "/r4", &out), 2) << out;
    EXPECT_NE(out.find("fluid.files.0.digest"), std::string::npos) << out;
    EXPECT_NE(out.find("the file changed"), std::string::npos) << out;
}

// The row limit holds before anything is allocated: a dataset declared with one row more
// than the limit (chunked and never written, so the file stays small) is refused.
TEST(FromFile, RowLimitIsCheckedBeforeReading)
{
    const std::string d = make_temp_dir("ff_limit"), path = d + "/big.h5";
    {
        hid_t f = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
        hsize_t dims[2] = {((hsize_t)1 << 24) + 1, 2}, chunk[2] = {1024, 2};
        hid_t sp = H5Screate_simple(2, dims, nullptr), pl = H5Pcreate(H5P_DATASET_CREATE);
        H5Pset_chunk(pl, 2, chunk);
        hid_t dx = H5Dcreate2(f, "position", H5T_IEEE_F64LE, sp, H5P_DEFAULT, pl, H5P_DEFAULT);
        H5Dclose(dx);
        H5Pclose(pl);
        H5Sclose(sp);
        H5Fclose(f);
    }
    const std::string sc = std::string(kScene2D) + "  files:\n    - path: " + path + "\nrun:\n  end_time: 1\n";
    scene s;
    sph_error err;
    std::memset(&s, 0, sizeof s);
    std::memset(&err, 0, sizeof err);
    ASSERT_EQ(scene_parse(&s, sc.c_str(), "limit.yaml", &err), SPH_OK) << err.msg;
    EXPECT_EQ(scene_finalize(&s, &err), SPH_ERR_INPUT);
    EXPECT_NE(std::string(err.msg).find("limit.yaml:11: key 'fluid.files.0.path'"), std::string::npos) << err.msg;
    EXPECT_NE(std::string(err.msg).find("has 16777217 rows; the limit of a particle file is 16777216"),
              std::string::npos) << err.msg;
    scene_free(&s);
}

// A FIFO is refused without being opened (opening it would block until a writer came).
TEST(FromFile, NonRegularFileIsRefused)
{
    const std::string d = make_temp_dir("ff_fifo");
    ASSERT_EQ(run("mkfifo " + d + "/p.csv"), 0);
    const std::string sc = std::string(kScene2D) + "  files:\n    - path: " + d + "/p.csv\nrun:\n  end_time: 1\n";
    scene s;
    sph_error err;
    std::memset(&s, 0, sizeof s);
    std::memset(&err, 0, sizeof err);
    ASSERT_EQ(scene_parse(&s, sc.c_str(), "fifo.yaml", &err), SPH_OK) << err.msg;
    EXPECT_EQ(scene_finalize(&s, &err), SPH_ERR_INPUT);
    EXPECT_NE(std::string(err.msg).find("not a regular file"), std::string::npos) << err.msg;
    scene_free(&s);
}

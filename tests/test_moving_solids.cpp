// Moving solids in the XDMF series: a scene with boundary.motions writes, next to each
// snapshot, the solids' surfaces posed at the snapshot's time (<stem>_solids.h5), and the
// series references them; restarts, --overwrite and checkpoint pruning know these files.
// The piston of drivers/scenes/wave_flume_2d.yaml (obstacle 0, solid id 1) moves by
// d(t) = A sin(2 pi f t) along x with A = 0.02 m, f = 1 Hz (scene/motion.h, a sine from
// rest): its drawn points must be the built ones shifted by d at the snapshot's time.
#include <gtest/gtest.h>

#include <hdf5.h>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "test_util.h"

using namespace sphtest;

namespace {

const double kPi = 3.14159265358979323846;
const char *kName = "wave_flume_2d";

template <typename T>
std::vector<T> read_dataset(const std::string &file, const char *name, hid_t type,
                            hsize_t *rows = nullptr)
{
    std::vector<T> out;
    hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    if (f < 0)
        return out;
    hid_t d = H5Dopen2(f, name, H5P_DEFAULT);
    if (d >= 0) {
        hid_t sp = H5Dget_space(d);
        hsize_t dims[2] = {0, 1};
        const int rank = H5Sget_simple_extent_dims(sp, dims, nullptr);
        out.resize((size_t)(dims[0] * (rank == 2 ? dims[1] : 1)));
        if (!out.empty())
            H5Dread(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data());
        if (rows)
            *rows = dims[0];
        H5Sclose(sp);
        H5Dclose(d);
    }
    H5Fclose(f);
    return out;
}

double snapshot_time(const std::string &file)
{
    double t = NAN;
    hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    if (f < 0)
        return t;
    hid_t a = H5Aopen(f, "time", H5P_DEFAULT);
    if (a >= 0) {
        H5Aread(a, H5T_NATIVE_DOUBLE, &t);
        H5Aclose(a);
    }
    H5Fclose(f);
    return t;
}

std::string stem(long step)
{
    char b[64];
    snprintf(b, sizeof b, "%s_%06ld", kName, step);
    return b;
}

size_t count_of(const std::string &text, const std::string &what)
{
    size_t n = 0;
    for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1))
        n++;
    return n;
}

// The per-step file of `step` holds the shared (built) file's cells, the piston's points
// shifted by d(t) along x and every other cell where it was built.
void expect_posed(const std::string &dir, long step)
{
    SCOPED_TRACE("step " + std::to_string(step));
    const std::string built = dir + "/" + kName + "_solids.h5";
    const std::string moved = dir + "/" + stem(step) + "_solids.h5";
    const double t = snapshot_time(dir + "/" + stem(step) + ".h5");
    ASSERT_TRUE(std::isfinite(t));
    const double d = 0.02 * std::sin(2.0 * kPi * 1.0 * t);
    const std::vector<double> p0 = read_dataset<double>(built, "/solids/points", H5T_NATIVE_DOUBLE),
                              p1 = read_dataset<double>(moved, "/solids/points", H5T_NATIVE_DOUBLE);
    const std::vector<int64_t> s0 = read_dataset<int64_t>(built, "/solids/solid", H5T_NATIVE_INT64),
                               s1 = read_dataset<int64_t>(moved, "/solids/solid", H5T_NATIVE_INT64);
    ASSERT_FALSE(p0.empty());
    ASSERT_EQ(p0.size(), p1.size());
    ASSERT_EQ(s0, s1);
    ASSERT_EQ(p0.size(), s0.size() * 4); // 2D segments: 2 points of 2 coordinates a cell
    size_t piston = 0;
    for (size_t c = 0; c < s0.size(); c++)
        for (int k = 0; k < 2; k++) {
            const double *a = &p0[4 * c + 2 * (size_t)k], *b = &p1[4 * c + 2 * (size_t)k];
            if (s0[c] == 1) { // the piston
                EXPECT_NEAR(b[0], a[0] + d, 1e-12) << "cell " << c;
                EXPECT_EQ(b[1], a[1]) << "cell " << c;
                piston++;
            } else {
                EXPECT_EQ(b[0], a[0]) << "cell " << c;
                EXPECT_EQ(b[1], a[1]) << "cell " << c;
            }
        }
    EXPECT_EQ(piston, 8u); // the piston's box: 4 sides of 2 points
    if (step > 0)
        EXPECT_GT(std::fabs(d), 1e-4); // the check can fail: the piston has moved
}

std::string sph_run(const std::string &args)
{
    return "OMP_NUM_THREADS=2 timeout 300 " + sph_exe() + " run " + args + " --quiet";
}

std::vector<std::string> step_solids(const std::string &dir)
{
    std::vector<std::string> v;
    for (const std::string &f : list_dir(dir))
        if (f.size() > 10 && f.compare(f.size() - 10, 10, "_solids.h5") == 0 &&
            f != std::string(kName) + "_solids.h5")
            v.push_back(f);
    return v;
}

} // namespace

TEST(MovingSolidsRun, EachSnapshotDrawsThePistonAtItsTimeAndARestartKeepsThem)
{
    const std::string d = make_temp_dir("moving_solids");
    const std::string sc = source_dir() + "/drivers/scenes/wave_flume_2d.yaml";
    std::string out;
    ASSERT_EQ(run(sph_run(sc + " --steps 40 --snapshot-every 20 --out " + d), &out), 0) << out;
    for (long step : {0L, 20L, 40L})
        expect_posed(d, step);
    const std::string xdmf = read_file(d + "/" + kName + ".xdmf");
    for (long step : {0L, 20L, 40L})
        EXPECT_EQ(count_of(xdmf, stem(step) + "_solids.h5:/solids/points"), 1u) << step;
    EXPECT_EQ(count_of(xdmf, std::string(kName) + "_solids.h5:"), 0u); // no step shows the built one
    const std::string at40 = read_file(d + "/" + stem(40) + "_solids.h5");

    // A restart from step 20: the rebuilt series names the earlier steps' files, step 40's
    // is written again with the same bytes, and step 60 gets its own.
    ASSERT_EQ(run(sph_run("--restart " + d + "/" + stem(20) + ".h5 --steps 40 --snapshot-every 20 "
                          "--out " + d), &out), 0) << out;
    EXPECT_EQ(read_file(d + "/" + stem(40) + "_solids.h5"), at40);
    expect_posed(d, 60);
    const std::string again = read_file(d + "/" + kName + ".xdmf");
    for (long step : {0L, 20L, 40L, 60L})
        EXPECT_EQ(count_of(again, stem(step) + "_solids.h5:/solids/points"), 1u) << step;

    // A missing or torn per-step file does not break a restart: those steps fall back to
    // the built surfaces, with a warning naming the first.
    ASSERT_EQ(std::remove((d + "/" + stem(0) + "_solids.h5").c_str()), 0);
    {
        FILE *f = std::fopen((d + "/" + stem(20) + "_solids.h5").c_str(), "w");
        ASSERT_NE(f, nullptr);
        std::fputs("torn\n", f);
        std::fclose(f);
    }
    ASSERT_EQ(run("OMP_NUM_THREADS=2 timeout 300 " + sph_exe() + " run --restart " + d + "/" +
                  stem(60) + ".h5 --steps 20 --snapshot-every 20 --out " + d + " 2>&1", &out), 0)
        << out;
    EXPECT_NE(out.find("warning"), std::string::npos) << out;
    EXPECT_NE(out.find(stem(0) + "_solids.h5"), std::string::npos) << out;
    const std::string fallback = read_file(d + "/" + kName + ".xdmf");
    EXPECT_NE(out.find("2 per-step solids files"), std::string::npos) << out;
    EXPECT_EQ(count_of(fallback, std::string(kName) + "_solids.h5:/solids/points"), 2u);
    EXPECT_EQ(count_of(fallback, stem(40) + "_solids.h5:/solids/points"), 1u);
    EXPECT_EQ(count_of(fallback, stem(80) + "_solids.h5:/solids/points"), 1u);
    expect_posed(d, 80);

    // A fresh run into the directory is refused (the message counts the per-step files),
    // and --overwrite removes them with the rest of the old series.
    EXPECT_EQ(run(sph_run(sc + " --steps 20 --snapshot-every 20 --out " + d) + " 2>&1", &out), 2)
        << out;
    EXPECT_NE(out.find("4 per-step solids files"), std::string::npos) << out; // 20 .. 80
    ASSERT_EQ(run(sph_run(sc + " --steps 20 --snapshot-every 20 --overwrite --out " + d), &out), 0)
        << out;
    const std::vector<std::string> left = step_solids(d);
    ASSERT_EQ(left.size(), 2u);
    EXPECT_EQ(left[0], stem(0) + "_solids.h5");
    EXPECT_EQ(left[1], stem(20) + "_solids.h5");
}

TEST(MovingSolidsRun, PruningACheckpointRemovesItsSolidsFile)
{
    // A checkpoint after every step (any positive interval has passed by the next step's end
    // only when the step takes longer: 1e-9 s always has), keeping 2.
    const std::string d = make_temp_dir("moving_solids_prune");
    const std::string sc = source_dir() + "/drivers/scenes/wave_flume_2d.yaml";
    std::string out;
    ASSERT_EQ(run(sph_run(sc + " --steps 6 --snapshot-every 1000 --checkpoint-every 0.000000001 "
                          "--keep-checkpoints 2 --out " + d), &out), 0) << out;
    std::vector<long> snaps;
    for (const std::string &f : list_dir(d)) {
        const std::string p = std::string(kName) + "_";
        if (f.rfind(p, 0) == 0 && f.size() == p.size() + 9 && f.compare(f.size() - 3, 3, ".h5") == 0 &&
            f.find_first_not_of("0123456789", p.size()) == p.size() + 6)
            snaps.push_back(std::stol(f.substr(p.size(), 6)));
    }
    std::sort(snaps.begin(), snaps.end());
    // every snapshot left has its solids file and no solids file is left without its snapshot
    const std::vector<std::string> sol = step_solids(d);
    ASSERT_EQ(sol.size(), snaps.size());
    for (long s : snaps)
        EXPECT_TRUE(file_exists(d + "/" + stem(s) + "_solids.h5")) << s;
    // step 0 (scheduled), the 2 newest checkpoints and the final snapshot: some of the six
    // checkpoints were pruned, and their solids files with them
    EXPECT_LE(snaps.size(), 4u);
    EXPECT_GE(snaps.size(), 3u);
    EXPECT_EQ(snaps.front(), 0);
    EXPECT_EQ(snaps.back(), 6);
    EXPECT_FALSE(file_exists(d + "/" + stem(1) + "_solids.h5"));
}

// verify: restarts refuse corrupt or foreign snapshots. A byte changed anywhere in a file
// (its seal: the whole-file digest in the user block, checked before HDF5 opens it), a bit
// flipped in any dataset's data behind a recomputed seal (Fletcher32), every range check of
// io_read_snapshot / checkpoint_restore on crafted files (tests/verify/craft.py writes them
// with h5py and reseals them with its own implementation of the seal), a scene file whose
// physics differ from the snapshot's, and `sph info --verify`. Multi-rank cases (3 ranks
// writing, restart reading per rank) are in tests/mpi/mpi_tests.sh (mpi.verify, mpi.restart).
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "io/snapshot.h"
#include "test_util.h"

namespace {

using sphtest::file_exists;
using sphtest::list_dir;
using sphtest::make_temp_dir;
using sphtest::run;
using sphtest::sph_exe;
using sphtest::source_dir;

// One serial run of block_in_box (2D, energy-bounded: it saves energy_quantum) with a few
// snapshots, shared by the suite.
class Verify : public ::testing::Test {
protected:
    static std::string dir, snap;
    static void SetUpTestSuite()
    {
        dir = make_temp_dir("verify");
        const std::string cmd = "OMP_NUM_THREADS=1 " + sph_exe() + " run " + scene("block_in_box") +
                                " --out " + dir + "/run --steps 20 --snapshot-every 10 --quiet";
        ASSERT_EQ(run(cmd), 0) << cmd;
        snap = dir + "/run/block_in_box_000010.h5";
    }
    static std::string scene(const std::string &name)
    {
        return source_dir() + "/drivers/scenes/" + name + ".yaml";
    }
    // A copy of the snapshot with one thing broken (see craft.py); "" if crafting failed.
    static std::string craft(const std::string &what)
    {
        std::string tag = what;
        for (char &c : tag)
            if (c == ':')
                c = '_';
        const std::string out = dir + "/c_" + tag + ".h5";
        const std::string cmd = "/usr/bin/python3 " + source_dir() + "/tests/verify/craft.py " +
                                snap + " " + out + " " + what;
        return run(cmd) == 0 ? out : "";
    }
    static sph_status verify(const std::string &path, std::string *msg)
    {
        sph_error err = {{0}};
        sph_status st = io_snapshot_verify(path.c_str(), &err);
        *msg = err.msg;
        return st;
    }
    // `sph run --restart path` (the snapshot's own scene, or `scene_args`); exit code.
    static int restart(const std::string &path, const std::string &scene_args, std::string *out)
    {
        static int k = 0;
        const std::string cmd = "OMP_NUM_THREADS=1 " + sph_exe() + " run " + scene_args +
                                " --restart " + path + " --out " + dir + "/r" +
                                std::to_string(k++) + " --steps 2 --quiet";
        return run(cmd, out);
    }
};
std::string Verify::dir, Verify::snap;

TEST_F(Verify, EverySnapshotOfASerialRunPasses)
{
    int n = 0;
    for (const std::string &f : list_dir(dir + "/run")) {
        if (f.size() < 3 || f.compare(f.size() - 3, 3, ".h5") != 0 ||
            f.find("_solids.h5") != std::string::npos) // the solids' surfaces: no snapshot
            continue;
        std::string msg;
        EXPECT_EQ(verify(dir + "/run/" + f, &msg), SPH_OK) << f << ": " << msg;
        n++;
    }
    EXPECT_EQ(n, 3); // steps 0, 10, 20
}

TEST_F(Verify, TheSealEqualsAnIndependentImplementations)
{
    // craft.py's own XXH3 seal of the unchanged file (python3-xxhash) must equal libsph's,
    // byte for byte: the format in digest.h is what is written.
    const std::string f = craft("reseal");
    ASSERT_FALSE(f.empty());
    EXPECT_EQ(run("cmp -s " + f + " " + snap), 0);
}

TEST_F(Verify, ABitFlipInEveryDatasetIsRefusedByTheSealAndBehindItByTheChecksum)
{
    const std::vector<std::string> names = {"alpha", "density", "id", "index",
                                            "mass", "position", "pressure", "velocity"};
    for (const std::string &name : names) {
        SCOPED_TRACE(name);
        std::string f = craft("flip:" + name), msg;
        ASSERT_FALSE(f.empty());
        EXPECT_EQ(verify(f, &msg), SPH_ERR_INPUT);
        EXPECT_NE(msg.find(f + ": the file's digest "), std::string::npos) << msg;
        EXPECT_NE(msg.find("(the file is damaged)"), std::string::npos) << msg;
        // The same flip in a file whose seal was recomputed: the chunk's Fletcher32 holds.
        f = craft("flip_resealed:" + name);
        ASSERT_FALSE(f.empty());
        EXPECT_EQ(verify(f, &msg), SPH_ERR_INPUT);
        EXPECT_NE(msg.find(f + ": dataset /particles/" + name + ": checksum mismatch"),
                  std::string::npos)
            << msg;
    }
    // A restart reads the RESTART datasets: a flip in one of them stops it with exit 2.
    std::string out;
    EXPECT_EQ(restart(craft("flip:position"), "", &out), 2);
    EXPECT_NE(out.find("the file's digest"), std::string::npos) << out;
    EXPECT_EQ(restart(craft("flip_resealed:position"), "", &out), 2);
    EXPECT_NE(out.find("dataset /particles/position: checksum mismatch"), std::string::npos) << out;
}

TEST_F(Verify, AByteChangedAnywhereIsRefusedBeforeHdf5OpensTheFile)
{
    // Offsets spread over the whole file: the seal itself, HDF5's superblock and object
    // headers, the attribute heap and the chunks. Each is refused by the seal (its header
    // hash, or the body's digest), so HDF5 never parses damaged metadata.
    const char *fractions[] = {"0.001", "0.02", "0.05", "0.1", "0.15", "0.2", "0.3", "0.4",
                               "0.5", "0.6", "0.7", "0.8", "0.9", "0.95", "0.999"};
    for (const char *fr : fractions) {
        SCOPED_TRACE(fr);
        const std::string f = craft(std::string("byte:") + fr);
        ASSERT_FALSE(f.empty());
        std::string msg, out;
        EXPECT_EQ(verify(f, &msg), SPH_ERR_INPUT);
        EXPECT_TRUE(msg.find(f + ": the file's digest") != std::string::npos ||
                    msg.find(f + ": seal: ") != std::string::npos ||
                    msg.find(f + ": no libsph seal") != std::string::npos)
            << msg;
        EXPECT_EQ(run(sph_exe() + " info " + f, &out), 2) << out;
    }
    const std::string cut = craft("truncate");
    ASSERT_FALSE(cut.empty());
    std::string msg, out;
    EXPECT_EQ(verify(cut, &msg), SPH_ERR_INPUT);
    EXPECT_NE(msg.find("its seal says"), std::string::npos) << msg;
    EXPECT_NE(msg.find("(truncated or appended to)"), std::string::npos) << msg;
    EXPECT_EQ(restart(cut, "", &out), 2) << out;
}

struct RangeCase {
    const char *craft, *message;
};

TEST_F(Verify, EveryRangeCheckRefusesWithExit2NamingTheFileAndWhat)
{
    const RangeCase cases[] = {
        {"mass_negative", "dataset /particles/mass: row 17 holds -1 (masses must be > 0"},
        {"mass_nan", "dataset /particles/mass: row 3 holds nan"},
        {"position_nan", "dataset /particles/position: row 3 component 1 holds nan"},
        {"velocity_inf", "dataset /particles/velocity: row 4 component 0 holds inf"},
        {"ids_all_zero", "dataset /particles/id: rows 0 and 1 both hold 0 (ids must be unique)"},
        {"id_negative", "dataset /particles/id: row 2 holds -3"},
        {"id_at_next_id", "dataset /particles/id: row 5 holds 400 (ids must be >= 0 and < next_id"},
        {"particle_count_negative", "attribute particle_count holds -1"},
        {"particle_count_wrong", "shape mismatch"},
        {"time_nan", "attribute time holds nan"},
        {"time_negative", "attribute time holds -1"},
        {"step_negative", "attribute step holds -5"},
        {"dt_zero", "attribute dt holds 0"},
        {"dt_inf", "attribute dt holds inf"},
        {"energy_quantum_zero", "attribute energy_quantum holds 0"},
        {"energy_quantum_nan", "attribute energy_quantum holds nan"},
        {"next_id_zero", "attribute next_id holds 0"},
        {"version_major", "attribute version: written by libsph 99.0.0"},
        {"version_minor", "newer than this"},
        {"version_garbage", "attribute version holds \"banana\""},
        {"dimension_four", "attribute dimension holds 4"},
        {"scene_text_swapped", "attribute scene_hash holds"},
    };
    for (const RangeCase &c : cases) {
        SCOPED_TRACE(c.craft);
        const std::string f = craft(c.craft);
        ASSERT_FALSE(f.empty());
        std::string msg, out;
        EXPECT_EQ(verify(f, &msg), SPH_ERR_INPUT);
        EXPECT_NE(msg.find(f + ": "), std::string::npos) << msg;
        EXPECT_NE(msg.find(c.message), std::string::npos) << msg;
        EXPECT_EQ(restart(f, "", &out), 2) << out;
        EXPECT_NE(out.find(c.message), std::string::npos) << out;
    }
}

TEST_F(Verify, AnotherScenesFileIsRefusedNamingBothAndTheKey)
{
    std::string out;
    EXPECT_EQ(restart(snap, scene("dam_break_2d"), &out), 2);
    EXPECT_NE(out.find(snap + ": the scene " + scene("dam_break_2d") + " differs from the "
                       "snapshot's: first differing key scene.name"),
              std::string::npos)
        << out;
    // The same name, other physics (a copy with another XSPH epsilon).
    const std::string edited = dir + "/block_in_box.yaml";
    ASSERT_EQ(run("sed 's/xsph_eps: 0.4/xsph_eps: 0.3/' " + scene("block_in_box") + " > " + edited),
              0);
    EXPECT_EQ(restart(snap, edited, &out), 2);
    EXPECT_NE(out.find("first differing key physics.xsph_eps (0.3 here, 0.4 in the snapshot)"),
              std::string::npos)
        << out;
    // A key of a list item is named with the item's index.
    const std::string moved = dir + "/block_in_box_moved.yaml";
    ASSERT_EQ(run("sed 's/hi: \\[0.9, 1.1\\]/hi: [0.9, 1.0]/' " + scene("block_in_box") + " > " +
                  moved),
              0);
    EXPECT_EQ(restart(snap, moved, &out), 2);
    EXPECT_NE(out.find("first differing key fluid.blocks.0.hi ([0.9, 1] here, [0.9, 1.1] in the "
                       "snapshot)"),
              std::string::npos)
        << out;
    // A 3D scene: the dimension.
    EXPECT_EQ(restart(snap, scene("dam_break_3d"), &out), 2);
    EXPECT_NE(out.find("snapshot is 2D, scene is 3D"), std::string::npos) << out;
}

TEST_F(Verify, SetOnlyAndFreeKeyDifferencesAreAccepted)
{
    std::string out;
    EXPECT_EQ(restart(snap, scene("block_in_box"), &out), 0) << out;
    EXPECT_EQ(restart(snap, scene("block_in_box") + " --set physics.xsph_eps=0.3", &out), 0) << out;
    EXPECT_EQ(restart(snap, "--set integrator.dt=0.0005", &out), 0) << out; // the stored scene
    // Keys that leave the physics alone may differ in the file itself.
    const std::string edited = dir + "/block_in_box_free.yaml";
    ASSERT_EQ(run("sed -e 's/end_time: 4/end_time: 5/' -e 's/interval: 0.04/interval: 0.1/' " +
                  scene("block_in_box") + " > " + edited +
                  " && printf 'decomposition:\\n  balance_interval: 5\\n' >> " + edited),
              0);
    EXPECT_EQ(restart(snap, edited, &out), 0) << out;
}

TEST_F(Verify, InfoVerifyExitCodes)
{
    std::string out;
    EXPECT_EQ(run(sph_exe() + " info " + snap + " --verify", &out), 0) << out;
    EXPECT_NE(out.find("verified: checksums and ranges OK"), std::string::npos) << out;
    EXPECT_NE(out.find("particles: 400"), std::string::npos) << out; // the header too
    EXPECT_NE(out.find("seal: verified ("), std::string::npos) << out;
    const std::string bad = craft("flip_resealed:mass");
    ASSERT_FALSE(bad.empty());
    EXPECT_EQ(run(sph_exe() + " info --verify " + bad, &out), 2) << out;
    EXPECT_NE(out.find("dataset /particles/mass: checksum mismatch"), std::string::npos) << out;
    EXPECT_EQ(out.find("verified:"), std::string::npos) << out;
    // Without --verify the seal is checked but the datasets are not read.
    EXPECT_EQ(run(sph_exe() + " info " + bad, &out), 0) << out;
    EXPECT_EQ(run(sph_exe() + " info " + craft("flip:mass"), &out), 2) << out;
    EXPECT_EQ(run(sph_exe() + " info " + dir + "/none.h5 --verify", &out), 2) << out;
    EXPECT_EQ(run(sph_exe() + " info " + snap + " --verfy", &out), 2) << out;
}

TEST_F(Verify, RestartContinuesBitIdentically)
{
    // 10 steps + a restart for 10 more equals the 20 steps of the plain run.
    const std::string r = dir + "/again";
    ASSERT_EQ(run("OMP_NUM_THREADS=1 " + sph_exe() + " run --restart " + snap + " --out " + r +
                  " --steps 10 --snapshot-every 10 --quiet"),
              0);
    ASSERT_TRUE(file_exists(r + "/block_in_box_000020.h5"));
    EXPECT_EQ(run("h5diff -q " + dir + "/run/block_in_box_000020.h5 " + r +
                  "/block_in_box_000020.h5"),
              0);
}

} // namespace

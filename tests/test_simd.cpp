// The instruction-set paths of the neighbour passes (base/simd.h): every path the CPU has
// (the x86-64 baseline, AVX2, AVX-512) runs the same scenes to the same bits
// (test_neighbours.cpp and test_wcsph.cpp hold the passes against brute force).
#include <gtest/gtest.h>

#include <cstring>
#include <string>
#include <vector>

#include "base/simd.h"
#include "state.h"
#include "test_util.h"

using namespace sphtest;

namespace {

std::string scene_file(const std::string &name)
{
    return source_dir() + "/drivers/scenes/" + name + ".yaml";
}

// The positions, velocities and densities after `steps` steps of `scene` with `sets`
// (key, value pairs) applied, at instruction-set level `cap`, the passes by cells instead of
// row clusters with `by_cells`; empty on failure.
std::vector<double> run_at(int cap, const std::string &scene,
                           const std::vector<std::pair<std::string, std::string>> &sets,
                           int steps, bool by_cells = false)
{
    const int old = simd_set_cap(cap);
    std::vector<double> out;
    sph_sim *sim = nullptr;
    EXPECT_EQ(sph_sim_create(&sim), SPH_OK);
    const std::string text = read_file(scene_file(scene));
    sim->clusters_off = by_cells;
    sph_status st = sph_sim_load_scene_text(sim, text.c_str(), scene.c_str());
    for (const auto &kv : sets)
        if (st == SPH_OK)
            st = sph_sim_set(sim, kv.first.c_str(), kv.second.c_str());
    sph_run_options o{};
    o.write_outputs = 0;
    if (st == SPH_OK)
        st = sph_sim_init(sim, &o, nullptr);
    for (int s = 0; s < steps && st == SPH_OK; s++)
        st = sph_sim_step(sim);
    EXPECT_EQ(st, SPH_OK) << scene << ": " << sph_sim_error(sim);
    if (st == SPH_OK) {
        const int dim = sim->sc.dim;
        const size_t n = sim->reg.n;
        for (int f : {sim->f.pos, sim->f.vel, sim->f.rho}) {
            const double *d = (const double *)fields_data(&sim->reg, f);
            const size_t len = f == sim->f.rho ? n : n * (size_t)dim;
            out.insert(out.end(), d, d + len);
        }
    }
    sph_sim_destroy(sim);
    simd_set_cap(old);
    return out;
}

void expect_same_bits_on_every_path(const std::string &scene,
                                    const std::vector<std::pair<std::string, std::string>> &sets,
                                    int steps)
{
    const std::vector<double> base = run_at(SIMD_BASE, scene, sets, steps);
    ASSERT_FALSE(base.empty()) << scene;
    const int old = simd_set_cap(SIMD_AVX512);
    const int top = simd_level(); // the CPU's widest
    simd_set_cap(old);
    for (int lv = SIMD_AVX2; lv <= top; lv++) {
        const std::vector<double> got = run_at(lv, scene, sets, steps);
        ASSERT_EQ(got.size(), base.size()) << scene << " at " << simd_level_name(lv);
        EXPECT_EQ(std::memcmp(got.data(), base.data(), base.size() * sizeof(double)), 0)
            << scene << ": " << simd_level_name(lv) << " differs from the baseline path";
    }
    if (top == SIMD_BASE)
        GTEST_LOG_(INFO) << "this CPU has only the baseline path: nothing to compare";
}

TEST(SimdPaths, CapNeverExceedsTheCpu)
{
    const int old = simd_set_cap(SIMD_BASE);
    EXPECT_EQ(simd_level(), SIMD_BASE);
    simd_set_cap(SIMD_AVX2);
    const int two = simd_level();
    simd_set_cap(SIMD_AVX512);
    const int top = simd_level();
    EXPECT_LE(two, SIMD_AVX2);
    EXPECT_GE(top, two);  // raising the cap never lowers the level
    if (two < SIMD_AVX2) // a CPU without AVX2 has no AVX-512 either
        EXPECT_EQ(top, two);
    simd_set_cap(old);
}

// Graphics scheme, 3D and 2D: summed density (it writes the mask), the force pass's fast
// path from the mask; XSPH on in 3D.
TEST(SimdPaths, GraphicsScenesGiveTheSameBits)
{
    expect_same_bits_on_every_path("dam_break_3d", {{"physics.xsph", "true"}}, 6);
    expect_same_bits_on_every_path("dam_break_2d", {}, 6);
}

// Graphics with a wide support: more candidates than the mask holds, so the force pass runs
// its own distance test; and the general (non-fast) loop with internal energy.
TEST(SimdPaths, GraphicsWithoutTheMaskAndTheGeneralLoopGiveTheSameBits)
{
    expect_same_bits_on_every_path("dam_break_3d", {{"kernel.h_factor", "3.2"}}, 3);
    expect_same_bits_on_every_path("dam_break_3d", {{"physics.internal_energy", "true"}}, 3);
}

// wcsph: 3D with walls (continuity density, delta-SPH, artificial viscosity; the continuity
// kick through the vector selection) and 2D.
TEST(SimdPaths, WcsphScenesGiveTheSameBits)
{
    expect_same_bits_on_every_path("spheric_test2", {{"fluid.spacing", "0.05"}}, 4);
    expect_same_bits_on_every_path("dam_break_2d_wcsph", {}, 6);
}

// The row clusters (physics/cluster_loop.inc: the summed density with the poly6 kernel, the
// graphics force pass's fast path) against the cell loops they replace, on the widest path
// the CPU has and on the baseline: the same bits. The general force loop with internal
// energy reads the mask the clustered density pass writes; a wide support gives more
// candidates than the mask holds; XSPH on in 3D; the seed's box scene has rho_0 = 0.
void expect_clusters_match_cells(const std::string &scene,
                                 const std::vector<std::pair<std::string, std::string>> &sets,
                                 int steps)
{
    const int old = simd_set_cap(SIMD_AVX512);
    const int top = simd_level();
    simd_set_cap(old);
    for (int lv : {SIMD_BASE, top}) {
        const std::vector<double> cells = run_at(lv, scene, sets, steps, true);
        const std::vector<double> rows = run_at(lv, scene, sets, steps, false);
        ASSERT_FALSE(cells.empty()) << scene;
        ASSERT_EQ(rows.size(), cells.size()) << scene;
        EXPECT_EQ(std::memcmp(rows.data(), cells.data(), cells.size() * sizeof(double)), 0)
            << scene << " at " << simd_level_name(lv) << ": the row clusters differ from the cells";
    }
}

TEST(RowClusters, GiveTheCellLoopsBits)
{
    expect_clusters_match_cells("dam_break_3d", {{"physics.xsph", "true"}}, 6);
    expect_clusters_match_cells("dam_break_2d", {}, 6);
    expect_clusters_match_cells("block_in_box", {}, 6);
    expect_clusters_match_cells("dam_break_3d", {{"physics.internal_energy", "true"}}, 3);
    expect_clusters_match_cells("dam_break_3d", {{"kernel.h_factor", "3.2"}}, 3);
}

} // namespace

// The seed's energy claims (3.4.5, Figs. 3.5, 3.8) on its shipped stress scenes, through the
// sph program and its energy CSV: under the mass stress plain Euler gains much energy, while
// the energy-bounded integrator's mechanical energy K+P never exceeds its start plus what the
// log says entered or left the system (scheduled-force work in, wall losses out).
//
// Not asserted here for the graphics scheme, because they do not hold with the shipped scenes (see
// bench/validation/seed_energy.py, which measures them): the reference run's "alpha stays near
// 1 and Euler and energy-bounded agree" (mean alpha is about 0.45 and K+P differs by about 15 %
// of the start energy), and the dt stress's "mean alpha falls below 0.2" (it is about 0.8).
// With stiffness <= 1 the first holds; with stiffness >= 30 the second; no stiffness, h_factor
// or particle count tried makes both hold.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "test_util.h"

using namespace sphtest;

namespace {

std::string scene_path(const std::string &name) { return source_dir() + "/drivers/scenes/" + name; }

// The energy CSV as columns by header name.
std::map<std::string, std::vector<double>> read_energy_csv(const std::string &path)
{
    std::map<std::string, std::vector<double>> cols;
    std::stringstream in(read_file(path));
    std::string line, cell;
    std::vector<std::string> names;
    if (!std::getline(in, line))
        return cols;
    std::stringstream h(line);
    while (std::getline(h, cell, ','))
        names.push_back(cell);
    while (std::getline(in, line)) {
        if (line.empty())
            continue;
        std::stringstream r(line);
        for (size_t k = 0; k < names.size() && std::getline(r, cell, ','); k++)
            cols[names[k]].push_back(std::stod(cell));
    }
    return cols;
}

// Runs a shipped scene for its full length with the given integrator; returns its energy log.
std::map<std::string, std::vector<double>> run_scene(const std::string &scene,
                                                     const std::string &integrator,
                                                     const std::string &sets = "")
{
    std::string d = make_temp_dir("seed_claims"), out;
    std::string stem = scene.substr(0, scene.rfind('.'));
    int rc = run("OMP_NUM_THREADS=2 " + sph_exe() + " run " + scene_path(scene) + sets +
                     " --set integrator.name=" + integrator +
                     // Euler's energy gain is the claim under test, not a blow-up to stop.
                     " --set checks.speed_factor=0 --set checks.step_distance=0"
                     " --set output.interval=0 --quiet --out " + d,
                 &out);
    EXPECT_EQ(rc, 0) << scene << " " << integrator << "\n" << out;
    return read_energy_csv(d + "/" + stem + "_energy.csv");
}

// max over steps of K+P - start - cumulative(forced_work - wall_loss), over the start energy.
double max_bound_excess(const std::map<std::string, std::vector<double>> &e)
{
    const std::vector<double> &k = e.at("kinetic"), &p = e.at("potential");
    const std::vector<double> &wl = e.at("wall_loss"), &fw = e.at("forced_work");
    const double start = k[0] + p[0];
    double allowed = 0.0, worst = -1e300;
    for (size_t i = 1; i < k.size(); i++) {
        allowed += fw[i] - wl[i];
        worst = std::max(worst, (k[i] + p[i] - start - allowed) / start);
    }
    return worst;
}

// Mean over the steps (the start row excluded) of the logged mean alpha.
double mean_alpha(const std::map<std::string, std::vector<double>> &e)
{
    const std::vector<double> &am = e.at("alpha_mean");
    double mean = 0.0;
    for (size_t i = 1; i < am.size(); i++)
        mean += am[i];
    return mean / (double)(am.size() - 1);
}

TEST(SeedClaims, MassStressEulerGainsMuchEnergy)
{
    auto e = run_scene("block_in_box_mass_stress.yaml", "euler");
    ASSERT_EQ(e["step"].size(), 1001u) << "the scene runs 1000 steps";
    const std::vector<double> &total = e["total"];
    ASSERT_GT(total[0], 0.0);
    // Measured: the total energy peaks at about 258 times its start (4.71 J) within 1000
    // steps; asserted with a wide margin.
    double peak = *std::max_element(total.begin(), total.end());
    EXPECT_GT(peak / total[0], 20.0) << "peak " << peak << " J, start " << total[0] << " J";
}

TEST(SeedClaims, MassStressEnergyBoundedStaysWithinItsBound)
{
    auto e = run_scene("block_in_box_mass_stress.yaml", "energy-bounded");
    ASSERT_EQ(e["step"].size(), 1001u) << "the scene runs 1000 steps";
    const std::vector<double> &k = e["kinetic"], &p = e["potential"];
    EXPECT_LE(max_bound_excess(e), 1e-9);
    // Never above the start, and decaying over the run (measured: 4.71 J to 4.06 J).
    double peak = 0.0;
    for (size_t i = 0; i < k.size(); i++)
        peak = std::max(peak, k[i] + p[i]);
    EXPECT_LE(peak, (k[0] + p[0]) * (1.0 + 1e-9));
    EXPECT_LT(k.back() + p.back(), k[0] + p[0]);
    // The bound is what holds it: alpha really is constrained (measured mean about 0.19).
    EXPECT_LT(mean_alpha(e), 0.5);
}

TEST(SeedClaims, DtStressEnergyBoundedStaysWithinItsBound)
{
    auto e = run_scene("block_in_box_dt_stress.yaml", "energy-bounded");
    ASSERT_EQ(e["step"].size(), 201u) << "the scene runs 200 steps";
    EXPECT_LE(max_bound_excess(e), 1e-9);
}

// The reference scene with the weakly-compressible scheme (rho_0 = the block's lattice
// density 1250 kg/m^2, c_0 = 15 m/s, Adami walls, dt = 5e-4 for the acoustic limit): the
// fluid now has a rest state, the pressure no longer drives it apart, and the seed's
// reference claim holds: alpha stays near 1 (measured mean 0.97) and the two integrators
// end the run with nearly the same mechanical energy (measured 0.185 and 0.184 of the start;
// mid-run, while the block splashes, they differ by up to 23 % of the start).
const char *kWcsphReference =
    " --set scheme.name=wcsph --set fluid.rest_density=1250 --set kernel.h_factor=1.3"
    " --set scheme.sound_speed=15 --set scheme.artificial_viscosity=0.1"
    " --set boundary.particles=adami --set physics.xsph=false --set integrator.dt=5e-4";

TEST(SeedClaims, ReferenceAlphaStaysNearOneWithTheWeaklyCompressibleScheme)
{
    auto eb = run_scene("block_in_box.yaml", "energy-bounded", kWcsphReference);
    auto eu = run_scene("block_in_box.yaml", "euler", kWcsphReference);
    ASSERT_EQ(eb["step"].size(), 8001u);
    ASSERT_EQ(eu["step"].size(), 8001u);
    EXPECT_GT(mean_alpha(eb), 0.9);
    EXPECT_LE(max_bound_excess(eb), 1e-9);
    const double start = eb["kinetic"][0] + eb["potential"][0];
    const double end_b = eb["kinetic"].back() + eb["potential"].back();
    const double end_e = eu["kinetic"].back() + eu["potential"].back();
    EXPECT_NEAR(end_b / start, end_e / start, 0.03);
}

} // namespace

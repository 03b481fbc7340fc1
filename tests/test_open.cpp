// open boundaries: velocity inlets and outlets (boundary.inlets, boundary.outlets) in whole
// runs of the `sph` program. The inlet's rate against the lattice arithmetic it follows
// (the face's lattice points times |u| / spacing), the outlet's removed mass and energy
// against what the fluid held, the mass budget step by step, and restart bit-identity. The
// 1-4 rank equivalence is mpi.equivalence_open (tests/mpi/mpi_tests.sh).
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "test_util.h"

namespace {

using namespace sphtest;

typedef std::vector<std::map<std::string, double>> table;

table read_csv(const std::string &path)
{
    std::istringstream in(read_file(path));
    std::string line, cell;
    std::vector<std::string> head;
    table rows;
    if (std::getline(in, line)) {
        std::istringstream h(line);
        while (std::getline(h, cell, ','))
            head.push_back(cell);
    }
    while (std::getline(in, line)) {
        std::istringstream l(line);
        std::map<std::string, double> row;
        for (size_t k = 0; k < head.size() && std::getline(l, cell, ','); k++)
            row[head[k]] = std::stod(cell);
        rows.push_back(row);
    }
    return rows;
}

int sph(const std::string &args, std::string *out)
{
    return run("OMP_NUM_THREADS=1 timeout 120 " + sph_exe() + " " + args, out);
}

std::string scene(const std::string &name) { return source_dir() + "/drivers/scenes/" + name; }

// A plain stream into an open box (graphics scheme, no gravity, no walls acting on it, a
// pressure too weak to matter): nothing but the inlet's arithmetic decides how many
// particles are in it.
const char *kStream = "scene: {name: stream, dimension: 2}\n"
                      "domain: {lo: [0, 0], hi: [1, 0.5]}\n"
                      "walls: {box: false}\n"
                      "fluid: {spacing: 0.02, rest_density: 0, stiffness: 1e-9}\n"
                      "physics: {gravity: [0, 0], viscosity: false, xsph: false}\n"
                      "boundary:\n"
                      "  inlets: [{lo: [0.1, 0.1], hi: [0.1, 0.3], velocity: [0.4, 0], "
                      "start: 0.05}]\n"
                      "  outlets: [{face: x+}]\n"
                      "integrator: {name: euler, dt: 0.005}\n"
                      "run: {end_time: 3}\n"
                      "checks: {domain: true}\n"
                      "output: {interval: 0}\n";

TEST(Open, InletRateIsTheFacesLatticeTimesSpeedOverSpacing)
{
    const std::string d = make_temp_dir("open_rate"), f = d + "/stream.yaml";
    ASSERT_EQ(run("printf '%s' '" + std::string(kStream) + "' > " + f), 0);
    std::string out;
    ASSERT_EQ(sph("run " + f + " --quiet --out " + d + "/o", &out), 0) << out;
    const table rows = read_csv(d + "/o/stream_energy.csv");
    ASSERT_GT(rows.size(), 100u);
    // Face 0.2 m / 0.02 m = 10 lattice points; a layer each 0.02 / 0.4 = 0.05 s from
    // t = 0.05; particles of mass rho s^2 with the scene's derived mass (from the log of a
    // layer: the first inflow row is one layer).
    const int per_layer = 10;
    double layer_mass = 0.0, in = 0.0, out_mass = 0.0, t = 0.0;
    for (const auto &r : rows) {
        if (layer_mass == 0.0 && r.at("inflow_mass") > 0.0)
            layer_mass = r.at("inflow_mass");
        in += r.at("inflow_mass");
        out_mass += r.at("outflow_mass");
        // Layers due by the step's start time t (the previous row's time, as the run's
        // clock holds it): one at 0.05 s, then one every 0.02 / 0.4 s.
        const long due = t < 0.05 ? 0 : (long)std::floor((t - 0.05) * 0.4 / 0.02) + 1;
        t = r.at("time");
        // Particles in the box: the layers let in less those that left (x > 1 after
        // travelling 0.9 - 0.01 m from their entry at x = 0.11).
        const double mass_here = in - out_mass;
        if (layer_mass > 0.0)
            EXPECT_NEAR(mass_here / (layer_mass / per_layer), r.at("particles"), 1e-6)
                << "at t = " << r.at("time");
        EXPECT_NEAR(in, due * layer_mass, 1e-9 * (1.0 + in)) << "at t = " << r.at("time");
    }
    ASSERT_GT(layer_mass, 0.0);
    // Every layer that entered by 3 - (0.89 / 0.4) s has left through the outlet.
    const double transit = 0.89 / 0.4;
    const long left = (long)std::floor((3.0 - transit - 0.05) / 0.05) + 1;
    EXPECT_NEAR(out_mass / layer_mass, (double)left, 1.0) << "layers out";
}

TEST(Open, OutletRemovesABlockWithItsMassAndEnergy)
{
    // A block moving at 2 m/s towards the x+ outlet, no other force: it leaves whole; the
    // outflow columns sum to its mass and kinetic energy (1/2 m v^2 each particle).
    const std::string d = make_temp_dir("open_out"), f = d + "/out.yaml";
    const std::string text = "scene: {name: out, dimension: 2}\n"
                             "domain: {lo: [0, 0], hi: [1, 0.5]}\n"
                             "walls: {box: false}\n"
                             "fluid: {spacing: 0.02, rest_density: 0, stiffness: 1e-9, mass: 0.3,\n"
                             "  blocks: [{lo: [0.5, 0.1], hi: [0.7, 0.3], velocity: [2, 0]}]}\n"
                             "physics: {gravity: [0, 0], viscosity: false, xsph: false}\n"
                             "boundary: {outlets: [{face: x+}]}\n"
                             "integrator: {name: euler, dt: 0.005}\n"
                             "run: {end_time: 0.5}\n"
                             "output: {interval: 0}\n";
    ASSERT_EQ(run("printf '%s' '" + text + "' > " + f), 0);
    std::string out;
    ASSERT_EQ(sph("run " + f + " --quiet --out " + d + "/o", &out), 0) << out;
    const table rows = read_csv(d + "/o/out_energy.csv");
    ASSERT_FALSE(rows.empty());
    const int n = 10 * 10; // 0.2 / 0.02 per axis
    double m = 0.0, e = 0.0;
    for (const auto &r : rows) {
        m += r.at("outflow_mass");
        e += r.at("outflow_energy");
        EXPECT_EQ(r.at("inflow_mass"), 0.0);
    }
    EXPECT_NEAR(m, n * 0.3, 1e-12);
    EXPECT_NEAR(e, n * 0.5 * 0.3 * 2.0 * 2.0, 1e-6 * e); // (the 1e-9 stiffness's push)
    EXPECT_EQ(rows.back().at("particles"), 0.0);
    EXPECT_EQ(rows.back().at("kinetic"), 0.0);
}

TEST(Open, ChannelBudgetClosesAndRestartIsBitIdentical)
{
    const std::string d = make_temp_dir("open_channel");
    std::string out;
    const std::string base = "run " + scene("channel_inflow_2d.yaml") + " --quiet --steps 2400";
    ASSERT_EQ(sph(base + " --snapshot-every 1200 --out " + d + "/a", &out), 0) << out;
    // The budget: fluid mass now = what came in less what went out (the walls hold still).
    const table rows = read_csv(d + "/a/channel_inflow_2d_energy.csv");
    ASSERT_EQ(rows.size(), 2401u); // step 0 and 2400 steps
    double in = 0.0, gone = 0.0;
    for (const auto &r : rows) {
        in += r.at("inflow_mass");
        gone += r.at("outflow_mass");
    }
    EXPECT_GT(in, 0.0);
    EXPECT_GT(gone, 0.0) << "2400 steps reach the outlet";
    // Every step: the change of the particle count is what entered less what left, in
    // particles of the inlet's mass (a fifth of the first layer: 5 lattice points).
    double mp = 0.0;
    for (const auto &r : rows)
        if (mp == 0.0 && r.at("inflow_mass") > 0.0)
            mp = r.at("inflow_mass") / 5.0;
    ASSERT_GT(mp, 0.0);
    double net = 0.0;
    for (size_t i = 1; i < rows.size(); i++) {
        net += rows[i].at("inflow_mass") - rows[i].at("outflow_mass");
        EXPECT_NEAR(rows[i].at("particles") - rows[0].at("particles"), net / mp, 1e-6)
            << "row " << i;
    }
    // Restart from step 1200 to 2400: the same snapshot, the same log lines.
    ASSERT_EQ(sph("run --restart " + d + "/a/channel_inflow_2d_001200.h5 --steps 1200 --out " + d +
                      "/a --snapshot-every 1200",
                  &out),
              0)
        << out;
    ASSERT_EQ(sph(base + " --snapshot-every 2400 --out " + d + "/b", &out), 0) << out;
    EXPECT_EQ(run("h5diff -q " + d + "/a/channel_inflow_2d_002400.h5 " + d +
                  "/b/channel_inflow_2d_002400.h5"),
              0);
    const table again = read_csv(d + "/a/channel_inflow_2d_energy.csv");
    const table plain = read_csv(d + "/b/channel_inflow_2d_energy.csv");
    ASSERT_EQ(again.size(), plain.size());
    for (size_t i = 0; i < again.size(); i++)
        for (const char *k : {"total", "inflow_mass", "outflow_mass", "particles"})
            EXPECT_EQ(again[i].at(k), plain[i].at(k)) << k << " row " << i;
}

} // namespace

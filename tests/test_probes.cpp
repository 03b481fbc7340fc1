// The probes (probes.* keys, measure/probes): a point probe in a uniform lattice at rest
// gives the lattice density exactly (Shepard), a point probe's pressure in a column at rest
// against rho g h, the force on a submerged obstacle against Archimedes' buoyancy rho g V,
// the flow rate of a uniformly moving block through a plane against rho u A, the CSV the
// same bytes for 1 and 2 threads, a restart that continues the CSV bit-identically, and no
// probe leaving the run unchanged, the 3D force and moment columns, and the CSV writer on
// restart and on a full disk. (1 to 4 ranks: tests/mpi/mpi_tests.sh, case probes.)
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "io/probe_log.h"
#include "test_util.h"

using namespace sphtest;

namespace {

struct Csv {
    std::vector<std::string> cols;
    std::vector<std::vector<double>> rows;
    int col(const std::string &name) const
    {
        for (size_t i = 0; i < cols.size(); i++)
            if (cols[i] == name)
                return (int)i;
        return -1;
    }
};

Csv read_csv(const std::string &path)
{
    Csv c;
    std::istringstream in(read_file(path));
    std::string line;
    if (std::getline(in, line)) {
        std::istringstream h(line);
        std::string f;
        while (std::getline(h, f, ','))
            c.cols.push_back(f);
    }
    while (std::getline(in, line)) {
        std::vector<double> r;
        std::istringstream l(line);
        std::string f;
        while (std::getline(l, f, ','))
            r.push_back(std::strtod(f.c_str(), nullptr));
        c.rows.push_back(r);
    }
    return c;
}

void write(const std::string &path, const std::string &text)
{
    std::ofstream(path) << text;
}

// A 2D tank 1 m wide with water at rest to kDepth under g = 1, Adami walls, the hydrostatic
// start (the test_wcsph column), with a submerged box obstacle and the given probes.
const double kDepth = 0.5, kRho = 1000.0, kG = 1.0;
const double kBoxLo[2] = {0.4, 0.14}, kBoxHi[2] = {0.6, 0.26};

std::string tank_scene(const std::string &name, double end, const std::string &probes,
                       double spacing = 0.02)
{
    std::ostringstream s;
    const double c0 = 10.0 * std::sqrt(kG * kDepth), h = 1.5 * spacing;
    s << "scene: {name: " << name << ", dimension: 2}\n"
      << "domain: {lo: [0, 0], hi: [1, 1]}\n"
      << "walls: {open_top: true}\n"
      << "fluid:\n  spacing: " << spacing << "\n  rest_density: " << kRho << "\n"
      << "  blocks: [{lo: [0, 0], hi: [1, " << kDepth << "]}]\n"
      << "scheme: {name: wcsph, sound_speed: " << c0
      << ", artificial_viscosity: 0.1, hydrostatic_start: true}\n"
      << "boundary:\n  particles: adami\n"
      << "  obstacles: [{lo: [" << kBoxLo[0] << ", " << kBoxLo[1] << "], hi: [" << kBoxHi[0]
      << ", " << kBoxHi[1] << "]}]\n"
      << "kernel: {h_factor: 1.5}\n"
      << "physics: {gravity: [0, " << -kG << "]}\n"
      << "integrator: {name: euler, dt: " << 0.16 * h / c0 << "}\n"
      << "run: {end_time: " << end << "}\n"
      << "output: {interval: 0}\n"
      << probes;
    return s.str();
}

const char *kTankProbes = "probes:\n  interval: 0.05\n  list:\n"
                          "    - {name: p1, kind: point, point: [0.2, 0.25]}\n"
                          "    - {name: g1, kind: gauge, point: [0.2, 0.01], end: [0.2, 0.99]}\n"
                          "    - {name: box, kind: force, obstacle: 0, point: [0.5, 0.2]}\n"
                          "    - {name: q1, kind: flow, point: [0.5, 0.4], normal: [1, 0]}\n";

std::string run_scene(const std::string &tag, const std::string &text, const std::string &args,
                      const std::string &env = "")
{
    std::string d = make_temp_dir(tag), out;
    write(d + "/s.yaml", text);
    int rc = run(env + " " + sph_exe() + " run " + d + "/s.yaml --quiet --out " + d + "/o " + args,
                 &out);
    EXPECT_EQ(rc, 0) << out;
    return d + "/o";
}

double mean_after(const Csv &c, int col, double t0)
{
    double s = 0.0;
    int n = 0;
    for (const auto &r : c.rows)
        if (r[0] >= t0) {
            s += r[(size_t)col];
            n++;
        }
    return n ? s / n : NAN;
}

} // namespace

// A block at rest with continuity density (every rho = rho_0 exactly): the Shepard
// interpolation gives rho_0 at any point the kernel reaches fluid, also half a spacing
// outside the block, where the plain kernel sum is far short of it.
TEST(Probes, PointInUniformLatticeGivesItsDensity)
{
    const std::string scene =
        "scene: {name: lattice, dimension: 2}\n"
        "domain: {lo: [0, 0], hi: [1, 1]}\n"
        "walls: {box: false}\n"
        "physics: {gravity: [0, 0]}\n"
        "fluid: {spacing: 0.05, rest_density: 1000, blocks: [{lo: [0.2, 0.2], hi: [0.8, 0.8]}]}\n"
        "scheme: {name: wcsph, sound_speed: 10}\n"
        "integrator: {dt: 1e-3}\n"
        "run: {end_time: 1e-3}\n"
        "probes:\n  list:\n"
        "    - {name: mid, kind: point, point: [0.513, 0.487]}\n"
        "    - {name: edge, kind: point, point: [0.8, 0.5]}\n"
        "    - {name: corner, kind: point, point: [0.81, 0.81]}\n";
    Csv c = read_csv(run_scene("probe_lattice", scene, "") + "/lattice_probes.csv");
    ASSERT_EQ(c.rows.size(), 2u); // t = 0 and the one step
    for (const char *p : {"mid", "edge", "corner"}) {
        const int rc = c.col(std::string(p) + ".density[kg/m^3]");
        const int pc = c.col(std::string(p) + ".pressure[Pa]");
        ASSERT_GE(rc, 0) << p;
        EXPECT_NEAR(c.rows[0][(size_t)rc], 1000.0, 1000.0 * 1e-13) << p;
        EXPECT_EQ(c.rows[0][(size_t)pc], 0.0) << p;
    }
}

// The column at rest: a point probe's pressure against rho g (H - z) and the force of the
// fluid on the submerged box against rho g V (upward, no sideways part), averaged over the
// rows after the start-up; the gauge finds the surface at H.
TEST(Probes, HydrostaticPressureBuoyancyAndLevel)
{
    Csv c = read_csv(run_scene("probe_tank", tank_scene("tank", 1.0, kTankProbes), "") +
                     "/tank_probes.csv");
    ASSERT_GE(c.rows.size(), 20u);
    const int pc = c.col("p1.pressure[Pa]"), fx = c.col("box.fx[N/m]"), fy = c.col("box.fy[N/m]");
    const int mz = c.col("box.mz[N]"), lv = c.col("g1.level[m]"), q = c.col("q1.mass_flow[kg/(m s)]");
    ASSERT_TRUE(pc > 0 && fx > 0 && fy > 0 && mz > 0 && lv > 0 && q > 0);
    const double p_exact = kRho * kG * (kDepth - 0.25);
    const double v = (kBoxHi[0] - kBoxLo[0]) * (kBoxHi[1] - kBoxLo[1]);
    const double b = kRho * kG * v;
    EXPECT_NEAR(mean_after(c, pc, 0.3), p_exact, 0.03 * p_exact);
    EXPECT_NEAR(mean_after(c, fy, 0.3), b, 0.03 * b);
    for (const auto &r : c.rows) {
        EXPECT_LT(std::fabs(r[(size_t)fx]), 1e-6 * b); // a symmetric tank: no sideways force
        EXPECT_LT(std::fabs(r[(size_t)mz]), 1e-6 * b * 0.1);
        EXPECT_NEAR(r[(size_t)lv], kDepth, 0.01);
        EXPECT_LT(std::fabs(r[(size_t)q]), 1e-9); // nothing crosses a plane in still water
    }
}

// A block moving uniformly with no walls, gravity or pressure (every rho = rho_0): the mass
// flow rate through a plane across it is rho u A, positive along the normal, negative
// against it, and rho u (2 r) for a plane limited to radius r.
TEST(Probes, FlowRateOfAMovingBlock)
{
    const double u = 1.0, rho = 1000.0, H = 0.3;
    const std::string scene =
        "scene: {name: moving, dimension: 2}\n"
        "domain: {lo: [0, 0], hi: [2, 1]}\n"
        "walls: {box: false}\n"
        "physics: {gravity: [0, 0]}\n"
        "fluid:\n  spacing: 0.01\n  rest_density: 1000\n"
        "  blocks: [{lo: [0.1, 0.2], hi: [0.9, 0.5], velocity: [1, 0]}]\n"
        "scheme: {name: wcsph, sound_speed: 10}\n"
        "integrator: {dt: 1e-3}\n"
        "run: {end_time: 0.3}\n"
        "output: {interval: 0}\n"
        "probes:\n  interval: 0.02\n  list:\n"
        "    - {name: a, kind: flow, point: [1, 0.5], normal: [1, 0]}\n"
        "    - {name: b, kind: flow, point: [1, 0.5], normal: [-2, 0]}\n"
        "    - {name: c, kind: flow, point: [1, 0.35], normal: [1, 0], radius: 0.1}\n";
    Csv c = read_csv(run_scene("probe_flow", scene, "") + "/moving_probes.csv");
    ASSERT_EQ(c.rows.size(), 16u);
    EXPECT_EQ(c.rows[0][1], 0.0);
    // the front reaches x = 1 at t = 0.1 and the back leaves it at t = 0.9: rows from 0.14
    int n = 0;
    for (const auto &r : c.rows) {
        if (r[0] < 0.13)
            continue;
        n++;
        EXPECT_NEAR(r[1], rho * u * H, 1e-6 * rho * u * H) << "t = " << r[0];
        EXPECT_NEAR(r[2], -rho * u * H, 1e-6 * rho * u * H) << "t = " << r[0];
        EXPECT_NEAR(r[3], rho * u * 0.2, 1e-6 * rho * u * H) << "t = " << r[0];
    }
    EXPECT_GE(n, 8);
    for (const auto &r : c.rows) {
        if (r[0] < 0.09) {
            EXPECT_EQ(r[1], 0.0) << "t = " << r[0];
        }
    }
}

// The same bytes with 1 and 2 threads.
TEST(Probes, CsvSameForOneAndTwoThreads)
{
    const std::string text = tank_scene("tank", 0.1, kTankProbes, 0.01);
    std::string a = run_scene("probe_t1", text, "", "OMP_NUM_THREADS=1");
    std::string b = run_scene("probe_t2", text, "", "OMP_NUM_THREADS=2");
    const std::string ca = read_file(a + "/tank_probes.csv"), cb = read_file(b + "/tank_probes.csv");
    EXPECT_GT(ca.size(), 500u);
    EXPECT_EQ(ca, cb);
}

// A restart from the snapshot of step 100 continues the CSV to the same bytes as the run
// without interruption (the rows after the restart's time are dropped and written again).
TEST(Probes, RestartContinuesCsvBitIdentically)
{
    const std::string text = tank_scene("tank", 1.0, kTankProbes);
    std::string a = run_scene("probe_full", text, "--steps 200");
    std::string d = make_temp_dir("probe_restart"), out;
    write(d + "/s.yaml", text);
    ASSERT_EQ(run(sph_exe() + " run " + d + "/s.yaml --quiet --out " + d +
                      "/o --steps 160 --snapshot-every 100",
                  &out),
              0)
        << out;
    ASSERT_EQ(run(sph_exe() + " run --quiet --out " + d + "/o --restart " + d +
                      "/o/tank_000100.h5 --steps 100",
                  &out),
              0)
        << out;
    const std::string ca = read_file(a + "/tank_probes.csv");
    EXPECT_GT(ca.size(), 500u);
    EXPECT_EQ(ca, read_file(d + "/o/tank_probes.csv"));
}

// Probes read the state and change none of it: the energy log (less its wall-clock column)
// is the same with and without them, and without them no CSV is written.
TEST(Probes, NoEffectOnTheRunAndNoFileWithoutProbes)
{
    auto strip = [](const std::string &text) {
        std::istringstream in(text);
        std::string line, out;
        while (std::getline(in, line))
            out += line.substr(0, line.rfind(',')) + "\n";
        return out;
    };
    std::string a = run_scene("probe_on", tank_scene("tank", 1.0, kTankProbes), "--steps 60");
    std::string b = run_scene("probe_off", tank_scene("tank", 1.0, ""), "--steps 60");
    EXPECT_TRUE(file_exists(a + "/tank_probes.csv"));
    EXPECT_FALSE(file_exists(b + "/tank_probes.csv"));
    EXPECT_EQ(strip(read_file(a + "/tank_energy.csv")), strip(read_file(b + "/tank_energy.csv")));
}

// The CSV writer on reopening for a restart: the header is written afresh, rows up to the
// restart time stay, later rows and a torn last line go.
TEST(ProbeLog, RestartKeepsRowsUpToItsTime)
{
    std::string d = make_temp_dir("probe_log");
    write(d + "/r_probes.csv", "time,a[m]\n0,1\n0.5,2\n1,3\n1.5,4\n2,5");
    io_probe_log log;
    sph_error err = {{0}};
    ASSERT_EQ(io_probe_open(&log, d.c_str(), "r", "time,a[m]\n", 1, 1.0, &err), SPH_OK) << err.msg;
    const double v = 7.0;
    ASSERT_EQ(io_probe_write(&log, 1.25, &v, 1, &err), SPH_OK) << err.msg;
    io_probe_close(&log);
    EXPECT_EQ(read_file(d + "/r_probes.csv"), "time,a[m]\n0,1\n0.5,2\n1,3\n1.25,7\n");
}

// A full disk: the failing row is cut off again, the file ends with a whole line, and the
// message names the file system's error.
TEST(ProbeLog, DiskFullCutsBackToTheLastWholeLine)
{
    std::string dir = make_temp_dir("probe_full"), out;
    if (run("mount -t tmpfs -o size=1m tmpfs " + dir, &out) != 0)
        GTEST_SKIP() << "cannot mount a tmpfs here (needs root): " << out;
    io_probe_log log;
    sph_error err = {{0}};
    ASSERT_EQ(io_probe_open(&log, dir.c_str(), "full", "time,a,b,c\n", 0, 0.0, &err), SPH_OK)
        << err.msg;
    run("dd if=/dev/zero of=" + dir + "/filler bs=4k 2>/dev/null", &out);
    const double v[3] = {1.0 / 3.0, 2.0 / 3.0, 1e-300};
    sph_status st = SPH_OK;
    for (long i = 0; i < 1000000 && st == SPH_OK; i++)
        st = io_probe_write(&log, (double)i / 7.0, v, 3, &err);
    io_probe_close(&log);
    const std::string text = read_file(dir + "/full_probes.csv");
    run("umount " + dir);
    EXPECT_EQ(st, SPH_ERR_RUNTIME);
    EXPECT_NE(std::string(err.msg).find("No space left on device"), std::string::npos) << err.msg;
    EXPECT_NE(std::string(err.msg).find("last whole line"), std::string::npos) << err.msg;
    ASSERT_FALSE(text.empty());
    EXPECT_EQ(text.back(), '\n');
}

// 3D: a box in a column at its hydrostatic start (the first row and one step): the force's
// vertical part against rho g V, no sideways force and no moment about the box's centre
// (a set-up symmetric about it), and the 3D columns.
TEST(Probes, ForceAndMomentOfASubmergedBoxIn3D)
{
    const std::string scene =
        "scene: {name: t3, dimension: 3}\n"
        "domain: {lo: [0, 0, 0], hi: [0.6, 0.6, 0.8]}\n"
        "walls: {open_top: true}\n"
        "fluid: {spacing: 0.04, rest_density: 1000, blocks: [{lo: [0, 0, 0], hi: [0.6, 0.6, 0.6]}]}\n"
        "scheme: {name: wcsph, sound_speed: 7.75, artificial_viscosity: 0.1, "
        "hydrostatic_start: true}\n"
        "boundary:\n  particles: adami\n"
        "  obstacles: [{lo: [0.2, 0.2, 0.2], hi: [0.4, 0.4, 0.36]}]\n"
        "kernel: {h_factor: 1.5}\n"
        "physics: {gravity: [0, 0, -1]}\n"
        "integrator: {dt: 1.2e-3}\n"
        "run: {end_time: 1.2e-3}\n"
        "probes:\n  list:\n"
        "    - {name: b, kind: force, obstacle: 0, point: [0.3, 0.3, 0.28]}\n"
        "    - {name: p, kind: point, point: [0.1, 0.1, 0.3]}\n";
    Csv c = read_csv(run_scene("probe_3d", scene, "") + "/t3_probes.csv");
    ASSERT_EQ(c.rows.size(), 2u);
    const std::vector<std::string> want = {"time", "b.fx[N]", "b.fy[N]", "b.fz[N]", "b.mx[N m]",
                                           "b.my[N m]", "b.mz[N m]", "p.pressure[Pa]",
                                           "p.density[kg/m^3]", "p.vx[m/s]", "p.vy[m/s]",
                                           "p.vz[m/s]"};
    EXPECT_EQ(c.cols, want);
    const double b = 1000.0 * 1.0 * 0.2 * 0.2 * 0.16;
    for (const auto &r : c.rows) {
        EXPECT_NEAR(r[3], b, 0.05 * b);
        EXPECT_LT(std::fabs(r[1]) + std::fabs(r[2]), 1e-9 * b);
        for (int k = 4; k < 7; k++)
            EXPECT_LT(std::fabs(r[(size_t)k]), 1e-9 * b * 0.1);
        EXPECT_NEAR(r[7], 1000.0 * 0.3, 0.03 * 300.0);
    }
}

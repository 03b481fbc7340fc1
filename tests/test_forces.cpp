// Scheduled body forces with time functions (physics.forces kind: constant, sine, ramp): a
// lone particle with no other force gains the velocity the time function's integral gives,
// and the logged forced work adds up to its kinetic energy.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <string>

#include "test_util.h"

namespace {

using namespace sphtest;

// The last line's kinetic energy and the sum of forced_work over the log.
void energy_of(const std::string &csv, double *kinetic, double *work)
{
    std::istringstream in(read_file(csv));
    std::string line, cell;
    std::getline(in, line);
    int ik = -1, iw = -1, k = 0;
    std::istringstream h(line);
    while (std::getline(h, cell, ',')) {
        if (cell == "kinetic")
            ik = k;
        if (cell == "forced_work")
            iw = k;
        k++;
    }
    *work = 0.0;
    while (std::getline(in, line)) {
        std::istringstream l(line);
        for (k = 0; std::getline(l, cell, ','); k++) {
            if (k == ik)
                *kinetic = std::stod(cell);
            if (k == iw)
                *work += std::stod(cell);
        }
    }
}

// One particle of 1 kg at rest in an empty 2D box, the force `force` (a YAML map), run to T.
void run_force(const std::string &tag, const std::string &force, double T, double *kinetic,
               double *work)
{
    const std::string d = make_temp_dir(tag), f = d + "/f.yaml";
    const std::string text = "scene: {name: f, dimension: 2}\n"
                             "domain: {lo: [0, 0], hi: [10, 1]}\n"
                             "walls: {box: false}\n"
                             "fluid: {spacing: 0.1, rest_density: 0, stiffness: 1e-9, mass: 1,\n"
                             "  blocks: [{lo: [4.95, 0.45], hi: [5.05, 0.55]}]}\n"
                             "physics: {gravity: [0, 0], viscosity: false, xsph: false,\n"
                             "  forces: [" + force + "]}\n"
                             "integrator: {name: euler, dt: 1e-4}\n"
                             "run: {end_time: " + std::to_string(T) + "}\n"
                             "output: {interval: 0}\n";
    ASSERT_EQ(run("printf '%s' '" + text + "' > " + f), 0);
    std::string out;
    ASSERT_EQ(run("OMP_NUM_THREADS=1 timeout 60 " + sph_exe() + " run " + f + " --quiet --out " +
                      d + "/o",
                  &out),
              0)
        << out;
    energy_of(d + "/o/f_energy.csv", kinetic, work);
}

TEST(Forces, SineGivesTheIntegralOfTheSine)
{
    // a = 2 sin(2 pi t): v(T) = 2 / (2 pi) (1 - cos(2 pi T)); at T = 0.75, v = 1 / pi.
    double k = 0, w = 0;
    run_force("force_sine", "{accel: [2, 0], start: 0, stop: 10, kind: sine, frequency: 1}", 0.75,
              &k, &w);
    const double v = 2.0 / (2.0 * M_PI) * (1.0 - std::cos(2.0 * M_PI * 0.75));
    EXPECT_NEAR(std::sqrt(2.0 * k), v, 1e-3 * v); // first order in dt = 1e-4
    // The logged work is m a . (x_{n+1} - x_n) each step; semi-implicit Euler's kinetic
    // energy trails it by (dt / 2) sum m a^2 dt = (1e-4 / 2) 4 (0.75 / 2) = 7.5e-5 J.
    EXPECT_NEAR(w - k, 7.5e-5, 2e-6);
}

TEST(Forces, SineWithPhaseStartsAtItsPhase)
{
    // a = 2 sin(2 pi t + pi / 2) = 2 cos(2 pi t): v(T) = sin(2 pi T) / pi; at T = 0.25, 1 / pi.
    double k = 0, w = 0;
    run_force("force_phase",
              "{accel: [2, 0], start: 0, stop: 10, kind: sine, frequency: 1, phase: 1.5707963267948966}",
              0.25, &k, &w);
    EXPECT_NEAR(std::sqrt(2.0 * k), 1.0 / M_PI, 1e-3 / M_PI);
}

TEST(Forces, RampReachesFullAccelAfterItsTime)
{
    // a = 3 min(1, t / 0.2): v(T) = 3 (T - 0.1) for T >= 0.2; at T = 0.5, v = 1.2.
    double k = 0, w = 0;
    run_force("force_ramp", "{accel: [3, 0], start: 0, stop: 10, kind: ramp, ramp_time: 0.2}", 0.5,
              &k, &w);
    EXPECT_NEAR(std::sqrt(2.0 * k), 1.2, 1e-3 * 1.2);
    // (dt / 2) sum m a^2 dt = (1e-4 / 2) 9 (0.2 / 3 + 0.3) = 1.65e-4 J (see above)
    EXPECT_NEAR(w - k, 1.65e-4, 2e-6);
}

TEST(Forces, ConstantIsTheDefaultKind)
{
    double k = 0, w = 0;
    run_force("force_const", "{accel: [2, 0], start: 0, stop: 10}", 0.5, &k, &w);
    EXPECT_NEAR(std::sqrt(2.0 * k), 1.0, 1e-3);
}

} // namespace

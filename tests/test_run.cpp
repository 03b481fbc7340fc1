// The program end to end: determinism across thread counts, restart equal to the
// uninterrupted run, the energy bound of the seed's integrator on its stress scenes, exit
// codes, and that bad input writes nothing.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "step/boundary.h"
#include "integrators/integrator.h"
#include "integrators/cfl.h"
#include "state.h"
#include "step/energy.h"
#include "test_util.h"

using namespace sphtest;

namespace {

std::string scene_path(const std::string &name) { return source_dir() + "/drivers/scenes/" + name; }

// h5diff compares every dataset and attribute value exactly (exit 0 = identical).
int h5diff(const std::string &a, const std::string &b, std::string *out)
{
    return run("h5diff " + a + " " + b, out);
}

TEST(Run, DeterministicAcrossThreadCounts)
{
    std::string d1 = make_temp_dir("det1"), d2 = make_temp_dir("det2"), out;
    ASSERT_EQ(run("OMP_NUM_THREADS=1 " + sph_exe() + " run --steps 50 --snapshot-every 50 --quiet --out " + d1, &out), 0) << out;
    ASSERT_EQ(run("OMP_NUM_THREADS=2 " + sph_exe() + " run --steps 50 --snapshot-every 50 --quiet --out " + d2, &out), 0) << out;
    std::string f = "/dam_break_3d_000050.h5";
    ASSERT_TRUE(file_exists(d1 + f));
    EXPECT_EQ(h5diff(d1 + f, d2 + f, &out), 0) << out;
    // The energy logs agree too, except the wall-clock column.
    std::string e1 = read_file(d1 + "/dam_break_3d_energy.csv"), e2 = read_file(d2 + "/dam_break_3d_energy.csv");
    auto strip = [](const std::string &s) {
        std::stringstream in(s), o;
        std::string line;
        while (std::getline(in, line))
            o << line.substr(0, line.rfind(',')) << "\n";
        return o.str();
    };
    EXPECT_EQ(strip(e1), strip(e2));
}

TEST(Run, RestartEqualsUninterrupted)
{
    for (const char *integ : {"euler", "leapfrog", "energy-bounded", "rk4"}) {
        std::string a = make_temp_dir("full"), b = make_temp_dir("rest"), out;
        std::string set = std::string(" --set integrator.name=") + integ;
        ASSERT_EQ(run(sph_exe() + " run " + scene_path("block_in_box.yaml") + set +
                      " --steps 40 --snapshot-every 20 --quiet --out " + a, &out), 0) << out;
        ASSERT_EQ(run(sph_exe() + " run --restart " + a + "/block_in_box_000020.h5 --steps 20 " +
                      "--snapshot-every 20 --quiet --out " + b, &out), 0) << out;
        std::string f = "/block_in_box_000040.h5";
        ASSERT_TRUE(file_exists(b + f)) << integ;
        EXPECT_EQ(h5diff(a + f, b + f, &out), 0) << integ << "\n" << out;
    }
}

TEST(Run, ExitCodesAndHelp)
{
    std::string out;
    EXPECT_EQ(run(sph_exe() + " --help", &out), 0);
    EXPECT_NE(out.find("sph run"), std::string::npos);
    EXPECT_EQ(run(sph_exe() + " --version", &out), 0);
    EXPECT_NE(out.find(SPH_VERSION_STRING), std::string::npos);
    EXPECT_EQ(run(sph_exe() + " frobnicate", &out), 2);
    EXPECT_EQ(run(sph_exe() + " run --steps", &out), 2);
    EXPECT_EQ(run(sph_exe() + " run --steps -3", &out), 2);
    EXPECT_EQ(run(sph_exe() + " run /nonexistent/scene.yaml", &out), 2);
    EXPECT_NE(out.find("/nonexistent/scene.yaml"), std::string::npos) << out;
    EXPECT_EQ(run(sph_exe() + " info /nonexistent.h5", &out), 2) << out;
}

TEST(Run, BadSetNamesKeyAndWritesNothing)
{
    std::string d = make_temp_dir("badset"), out;
    EXPECT_EQ(run(sph_exe() + " run --set integrator.dt=-1 --out " + d + "/o", &out), 2);
    EXPECT_NE(out.find("integrator.dt"), std::string::npos) << out;
    EXPECT_FALSE(file_exists(d + "/o"));
}

TEST(Run, BadScenesExit2AndWriteNothing)
{
    std::string dir = source_dir() + "/tests/bad_scenes";
    std::vector<std::string> files = list_dir(dir);
    ASSERT_GT(files.size(), 5u);
    for (const std::string &f : files) {
        if (f.size() < 5 || f.substr(f.size() - 5) != ".yaml")
            continue;
        std::string d = make_temp_dir("bad"), out;
        EXPECT_EQ(run(sph_exe() + " run " + dir + "/" + f + " --out " + d + "/o", &out), 2) << f << "\n" << out;
        EXPECT_NE(out.find(f + ":"), std::string::npos) << f << ": message must name the file: " << out;
        EXPECT_FALSE(file_exists(d + "/o")) << f << " wrote output";
        EXPECT_EQ(run(sph_exe() + " check " + dir + "/" + f, &out), 2) << f;
    }
}

TEST(Run, CheckPrintsResolvedSceneAndUsedYamlIsWritten)
{
    std::string out, d = make_temp_dir("used");
    ASSERT_EQ(run(sph_exe() + " check " + scene_path("block_in_box.yaml") + " --set integrator.dt=0.002", &out), 0) << out;
    EXPECT_NE(out.find("default"), std::string::npos);
    EXPECT_NE(out.find("0.002"), std::string::npos);
    ASSERT_EQ(run(sph_exe() + " run " + scene_path("block_in_box.yaml") + " --steps 3 --quiet --out " + d, &out), 0) << out;
    std::string used = read_file(d + "/block_in_box_used.yaml");
    EXPECT_NE(used.find("energy-bounded"), std::string::npos);
    // The used scene runs again as a scene file.
    ASSERT_EQ(run(sph_exe() + " check " + d + "/block_in_box_used.yaml", &out), 0) << out;
    ASSERT_EQ(run(sph_exe() + " info " + d + "/block_in_box_000003.h5", &out), 0) << out;
    EXPECT_NE(out.find("block_in_box"), std::string::npos) << out;
}

// Every particle of the seed's integrator ends the step within its budget (before walls),
// and the logged mechanical energy never exceeds its start plus what walls and scheduled
// forces are logged to add.
void check_bound(const std::string &scene_file, int steps)
{
    sph_sim *sim;
    ASSERT_EQ(sph_sim_create(&sim), SPH_OK);
    ASSERT_EQ(sph_sim_load_scene_file(sim, scene_file.c_str()), SPH_OK) << sph_sim_error(sim);
    ASSERT_EQ(sph_sim_set(sim, "integrator.name", "energy-bounded"), SPH_OK);
    sph_run_options o{};
    ASSERT_EQ(sph_sim_init(sim, &o, nullptr), SPH_OK) << sph_sim_error(sim);
    const int dim = sim->sc.dim;
    const double e_start = sim->energy.kinetic + sim->energy.potential;
    double added = 0.0, alpha_min = 1.0;
    size_t checked = 0;
    for (int s = 0; s < steps; s++) {
        ASSERT_EQ(integrator_step(sim), SPH_OK);
        const double *v = (const double *)fields_data(&sim->reg, sim->f.vel);
        const double *b = (const double *)fields_data(&sim->reg, energy_bounded_budget_field(sim));
        const double *al = (const double *)fields_data(&sim->reg, sim->f.alpha);
        ASSERT_EQ(sim->stats.infeasible, 0u) << "alpha = 0 is always feasible under gravity";
        const double *x = (const double *)fields_data(&sim->reg, sim->f.pos);
        const double *mass = (const double *)fields_data(&sim->reg, sim->f.mass);
        for (size_t i = 0; i < sim->reg.n; i++) {
            double e = energy_particle(sim, i, v + i * dim);
            // Relative to the size of the particle's energy terms: E is a difference of a
            // kinetic and a potential term that can each be far larger than E near the floor.
            double vv = 0, hh = 0;
            for (int k = 0; k < dim; k++) {
                vv += v[i * dim + k] * v[i * dim + k];
                hh += (x[i * dim + k] - sim->sc.floor_point[k]) * sim->model.zhat[k];
            }
            double scale = std::fabs(b[i]) + 0.5 * mass[i] * vv + mass[i] * sim->model.g * std::fabs(hh);
            ASSERT_LE(e, b[i] + 1e-12 * scale) << "particle " << i << " step " << s << " scale " << scale;
            alpha_min = std::min(alpha_min, al[i]);
            checked++;
        }
        sim->stats.wall_loss = boundary_apply(sim);
        added += -sim->stats.wall_loss + sim->stats.forced_work;
        sim->clock.time += sim->clock.dt;
        sim->clock.step++;
        // Logged energy, as the observe stage computes it.
        const double *m = (const double *)fields_data(&sim->reg, sim->f.mass);
        double emech = 0;
        for (size_t i = 0; i < sim->reg.n; i++)
            emech += energy_particle(sim, i, v + i * dim);
        (void)m;
        ASSERT_LE(emech, e_start + added + 1e-9 * std::fabs(e_start)) << "step " << s;
    }
    // The stress scenes really do constrain: some alpha falls below 1.
    EXPECT_LT(alpha_min, 0.999) << scene_file;
    EXPECT_GT(checked, 0u);
    sph_sim_destroy(sim);
}

TEST(EnergyBound, MassStressScene) { check_bound(scene_path("block_in_box_mass_stress.yaml"), 300); }
TEST(EnergyBound, DtStressScene) { check_bound(scene_path("block_in_box_dt_stress.yaml"), 150); }

} // namespace

namespace {
// The speed and step-distance checks off, for a test of another check that they would
// otherwise reach first (a particle flung out of the domain is also too fast).
#define OFF_CHECKS " --set checks.speed_factor=0 --set checks.step_distance=0"

// Each failure detector triggers on a scene built to fail: exit 1, the check named, the
// particle named, and a last snapshot left for inspection.
void expect_failure(const std::string &args, const std::string &check, const std::string &stem)
{
    std::string d = make_temp_dir("fail"), out;
    int rc = run(sph_exe() + " run " + args + " --quiet --out " + d, &out);
    EXPECT_EQ(rc, 1) << out;
    EXPECT_NE(out.find("check " + check), std::string::npos) << out;
    EXPECT_NE(out.find("particle id "), std::string::npos) << out;
    EXPECT_NE(out.find("step "), std::string::npos) << out;
    bool snapshot = false;
    for (const std::string &f : list_dir(d))
        if (f.rfind(stem + "_", 0) == 0 && f.size() > 3 && f.substr(f.size() - 3) == ".h5" &&
            f != stem + "_000000.h5" &&
            f.find("_solids.h5") == std::string::npos) // the solids (shared or per step): no snapshot
            snapshot = true;
    EXPECT_TRUE(snapshot) << "no last snapshot written for " << check;
}

TEST(FailureDetection, EnergyGrowth)
{
    // Plain Euler on the seed's mass-stress scene gains energy fast (the seed's Fig. 3.8).
    expect_failure(scene_path("block_in_box_mass_stress.yaml") +
                       " --set integrator.name=euler --set checks.energy_factor=2",
                   "energy", "block_in_box_mass_stress");
}

TEST(FailureDetection, DensityBand)
{
    // The block starts below 1300 kg/m^3 and is squeezed far above 2000 on landing.
    expect_failure(scene_path("block_in_box.yaml") + " --set checks.density_max=2000", "density",
                   "block_in_box");
}

TEST(FailureDetection, StartOutsideTheBandIsBadInput)
{
    // A start that fails a check is refused before anything is written, naming the key.
    std::string d = make_temp_dir("fail_start"), out;
    EXPECT_EQ(run(sph_exe() + " run " + scene_path("block_in_box.yaml") +
                      " --set checks.density_max=50 --quiet --out " + d + "/o",
                  &out),
              2)
        << out;
    EXPECT_NE(out.find("--set checks.density_max: the state at the start fails its checks"),
              std::string::npos)
        << out;
    EXPECT_FALSE(file_exists(d + "/o"));
}

TEST(FailureDetection, LeavesDomain)
{
    // Without walls and with a huge step, particles fly far out of the domain.
    expect_failure(scene_path("block_in_box.yaml") +
                       " --set integrator.name=euler --set integrator.dt=0.5 --set walls.box=false"
                       " --set output.interval=0.5" OFF_CHECKS,
                   "domain", "block_in_box");
}

TEST(FailureDetection, LeavesThroughTheOpenTop)
{
    // An open top lets splashes out, but a particle ten domain heights above it has left.
    expect_failure(scene_path("block_in_box.yaml") +
                       " --set walls.open_top=true --set fluid.blocks.0.velocity=[0,2000]"
                       " --set integrator.name=euler --set integrator.dt=0.01" OFF_CHECKS,
                   "domain", "block_in_box");
}

TEST(FailureDetection, NonFinite)
{
    // An absurd stiffness overflows the kinetic energy in the first step, with no walls and
    // no domain check to stop it earlier: the run must stop, not write infinities on.
    std::string d = make_temp_dir("nan_scene");
    std::ofstream(d + "/nan.yaml") << "scene: {name: nan_case, dimension: 2}\n"
                                      "domain: {lo: [0, 0], hi: [1, 1]}\n"
                                      "walls: {box: false}\n"
                                      "checks: {domain: false, speed_factor: 0, step_distance: 0}\n"
                                      "fluid:\n  spacing: 0.05\n  stiffness: 1e300\n"
                                      "  jitter: 0.3\n"
                                      "  blocks:\n    - {lo: [0.2, 0.2], hi: [0.5, 0.5]}\n"
                                      "integrator: {name: euler, dt: 0.01}\nrun: {end_time: 1}\n";
    std::string out, o = make_temp_dir("nan_out");
    int rc = run(sph_exe() + " run " + d + "/nan.yaml --quiet --out " + o, &out);
    EXPECT_EQ(rc, 1) << out;
    EXPECT_NE(out.find("check non-finite"), std::string::npos) << out;
    EXPECT_NE(out.find("step 1 "), std::string::npos) << out;
}
} // namespace

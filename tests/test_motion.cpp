// Prescribed motion (boundary.motions, scene/motion, step/moving): the kinematics against
// finite differences of the positions and the closed forms of the ramp, the forces' time
// function unchanged, the motion tables (interpolation, the row limit), a motion at rest
// bit-identical to no motion and doing no work, the energy budget E(t) - E(0) = work of the
// solids + forced work - wall losses on wcsph piston and flap runs (with the internal
// energy), the flap rigid,
// free particles struck elastically by a graphics piston (2 U each), a solid sliding
// along its own surface doing no work, and a restart of the wave
// flume bit-identical to the run straight through. (1-4 ranks: mpi.equivalence_motion.)
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <string>
#include <vector>

#include "scene/motion.h"
#include "scene/timefn.h"
#include "test_sim.h"
#include "test_util.h"

using namespace sphtest;

namespace {

scene_motion base_motion()
{
    scene_motion m{};
    m.obstacle = 0;
    m.solid = -1;
    m.axis[2] = 1.0;
    return m;
}

// x(t) of a built point, for finite differences.
void position(const scene_motion &m, double t, const double p[3], double x[3])
{
    motion_state s;
    motion_eval(&m, t, &s);
    motion_point(&s, p, x, nullptr, nullptr);
}

void expect_derivatives(const scene_motion &m, const double p[3], double t)
{
    const double h = 1e-5;
    double xm[3], x0[3], xp[3], v[3], a[3], xx[3];
    position(m, t - h, p, xm);
    position(m, t, p, x0);
    position(m, t + h, p, xp);
    motion_state s;
    motion_eval(&m, t, &s);
    motion_point(&s, p, xx, v, a);
    for (int k = 0; k < 3; k++) {
        EXPECT_NEAR(v[k], (xp[k] - xm[k]) / (2 * h), 1e-7) << "v[" << k << "] at t = " << t;
        EXPECT_NEAR(a[k], (xp[k] - 2 * x0[k] + xm[k]) / (h * h), 2e-3) << "a[" << k << "]";
    }
}

TEST(Motion, SineTranslationAndRotationVelocityAndAccelerationAreTheDerivatives)
{
    scene_motion m = base_motion();
    m.kind = MOTION_SINE;
    m.frequency = 0.7;
    m.phase = 0.4;
    m.start = 0.1;
    m.amplitude[0] = 0.05;
    m.amplitude[1] = -0.02;
    m.angle_amplitude = 0.3;
    m.pivot[0] = 0.2;
    m.pivot[1] = 0.1;
    const double p[3] = {0.5, 0.3, 0.0};
    for (double t : {0.2, 0.55, 1.3})
        expect_derivatives(m, p, t);
    // 3D, about a tilted axis
    m.axis[0] = 0.6;
    m.axis[1] = 0.0;
    m.axis[2] = 0.8;
    const double q[3] = {0.1, 0.4, -0.3};
    for (double t : {0.3, 0.9})
        expect_derivatives(m, q, t);
    // at rest in the built position at and before the start
    double x[3];
    position(m, 0.1, q, x);
    for (int k = 0; k < 3; k++)
        EXPECT_EQ(x[k], q[k]);
}

TEST(Motion, RampDisplacementIsTheClosedForm)
{
    scene_motion m = base_motion();
    m.kind = MOTION_RAMP;
    m.ramp_time = 0.5;
    m.velocity[0] = 2.0;
    const double p[3] = {1.0, 0.0, 0.0};
    double x[3];
    position(m, 0.25, p, x); // s^2 V / (2 T) = 0.0625 * 2 / 1
    EXPECT_NEAR(x[0] - 1.0, 0.125, 1e-15);
    position(m, 2.0, p, x); // V (s - T / 2) = 2 * 1.75
    EXPECT_NEAR(x[0] - 1.0, 3.5, 1e-14);
    motion_state s;
    motion_eval(&m, 0.3, &s);
    EXPECT_NEAR(s.v[0], 2.0 * 0.3 / 0.5, 1e-15);
    EXPECT_NEAR(s.a[0], 4.0, 1e-15);
    // a rotating ramp: a point at r from the pivot moves on the circle of radius r
    m.velocity[0] = 0.0;
    m.angular_speed = 1.5;
    m.pivot[1] = 0.5;
    for (double t : {0.2, 1.0, 3.0}) {
        position(m, t, p, x);
        EXPECT_NEAR(std::hypot(x[0], x[1] - 0.5), std::hypot(1.0, 0.5), 1e-14);
    }
    expect_derivatives(m, p, 0.8);
}

TEST(Motion, PoseMapsBuiltPointsAsThePointFunction)
{
    scene_motion m = base_motion();
    m.kind = MOTION_SINE;
    m.frequency = 1.0;
    m.amplitude[0] = 0.1;
    m.angle_amplitude = 0.2;
    m.pivot[0] = 0.3;
    double x0[3], R[3][3], x[3];
    const double p[3] = {0.7, 0.2, 0.0};
    motion_pose(&m, 0.37, x0, R);
    position(m, 0.37, p, x);
    for (int i = 0; i < 3; i++) {
        double y = x0[i];
        for (int k = 0; k < 3; k++)
            y += R[i][k] * p[k];
        EXPECT_NEAR(y, x[i], 1e-15);
    }
}

TEST(Motion, ForceTimeFunctionKeepsItsExpression)
{
    // the scheduled forces' time function, shared with the motions, is the expression the
    // forces always had: the same bits
    for (double s : {0.0, 0.13, 2.7}) {
        EXPECT_EQ(timefn_value(FORCE_SINE, 1.3, 0.2, 0.0, s), sin(2.0 * M_PI * 1.3 * s + 0.2));
        EXPECT_EQ(timefn_value(FORCE_RAMP, 0.0, 0.0, 0.5, s), s < 0.5 ? s / 0.5 : 1.0);
        EXPECT_EQ(timefn_value(FORCE_CONSTANT, 0.0, 0.0, 0.0, s), 1.0);
    }
}

const std::string kPiston2D = R"(scene: {name: piston, dimension: 2}
domain: {lo: [0, 0], hi: [1, 0.5]}
walls: {open_top: true}
fluid:
  spacing: 0.025
  rest_density: 1000
  blocks: [{lo: [0.125, 0], hi: [1, 0.25]}]
scheme: {name: wcsph, kernel: wendland_c2, sound_speed: 15, artificial_viscosity: 0.05,
         density: continuity, delta: 0.1, hydrostatic_start: true}
kernel: {h_factor: 1.5}
physics: {gravity: [0, -9.81], internal_energy: true}
integrator: {name: euler, dt: 6.0e-4}
run: {end_time: 0.5}
output: {interval: 0}
boundary:
  particles: adami
  obstacles: [{lo: [0.05, 0], hi: [0.125, 0.5]}]
)";

std::string with_motion(const std::string &scene, const std::string &motion)
{
    return scene + "  motions: [" + motion + "]\n";
}

struct Budget {
    double max_work = 0.0, max_resid = 0.0, work = 0.0;
    std::vector<double> mech; // kinetic + potential, step by step
};

// E(t) - E(0) - (work of the solids + forced work - wall losses), step by step.
Budget run_budget(const std::string &text)
{
    Budget b;
    Sim s;
    EXPECT_EQ(s.start(text), SPH_OK) << s.sim->err.msg;
    const double e0 = s.sim->energy.total;
    double books = 0.0;
    while (!sph_sim_done(s.sim)) {
        EXPECT_EQ(sph_sim_step(s.sim), SPH_OK) << s.sim->err.msg;
        if (::testing::Test::HasFailure())
            break;
        b.work += s.sim->motion.work;
        books += s.sim->motion.work + s.sim->stats.forced_work - s.sim->stats.wall_loss;
        b.max_work = std::max(b.max_work, std::fabs(b.work));
        b.max_resid = std::max(b.max_resid, std::fabs(s.sim->energy.total - e0 - books));
        b.mech.push_back(s.sim->energy.kinetic + s.sim->energy.potential);
    }
    return b;
}

TEST(Motion, AtRestIsBitIdenticalToNoMotionAndDoesNoWork)
{
    // A motion of zero amplitude: the same particles, the same mechanical energy at every
    // step as the scene without it, and no work. (The internal energy differs: with moving
    // solids the fluid takes the whole heat of its wall pairs.)
    Budget fixed = run_budget(kPiston2D);
    Budget rest = run_budget(with_motion(kPiston2D, "{obstacle: 0, kind: sine, frequency: 2}"));
    ASSERT_EQ(fixed.mech.size(), rest.mech.size());
    for (size_t i = 0; i < fixed.mech.size(); i++)
        ASSERT_EQ(fixed.mech[i], rest.mech[i]) << "step " << i;
    EXPECT_EQ(rest.max_work, 0.0);
}

TEST(Motion, WcsphPistonBudgetCloses)
{
    // The piston (starting at rest: phase -pi/2) does work on the water; with the viscous
    // heat in the internal energy the budget closes within 2 % of the largest work done so
    // far (0.5 % measured; an impulsive start, phase 0, leaves 7 %: its first steps' power is
    // a pressure pulse the step's first evaluation samples poorly).
    Budget b = run_budget(with_motion(kPiston2D, "{obstacle: 0, kind: sine, amplitude: [0.02, 0], "
                                                 "frequency: 2, phase: -1.5707963267948966}"));
    ASSERT_GT(b.max_work, 5.0); // J per m: the piston pushes 0.25 m of water 4 cm
    EXPECT_LT(b.max_resid, 0.02 * b.max_work) << "work " << b.max_work;
}

TEST(Motion, WcsphFlapRotatesRigidlyAndItsBudgetCloses)
{
    // A flap wave maker: the box rotating about a hinge on the floor at its water-side face.
    // Its wall particles keep their distance to the hinge (set from the pose, never
    // integrated) and the budget closes as for the piston.
    const std::string text = with_motion(kPiston2D, "{obstacle: 0, kind: sine, angle_amplitude: 0.1, "
                                                    "frequency: 2, phase: -1.5707963267948966, "
                                                    "pivot: [0.125, 0]}");
    Budget b = run_budget(text);
    ASSERT_GT(b.max_work, 1.0);
    EXPECT_LT(b.max_resid, 0.02 * b.max_work) << "work " << b.max_work;
    Sim s;
    ASSERT_EQ(s.start(text), SPH_OK) << s.sim->err.msg;
    for (int k = 0; k < 300; k++)
        ASSERT_EQ(sph_sim_step(s.sim), SPH_OK) << s.sim->err.msg;
    const uint8_t *body = s.field<uint8_t>(s.sim->motion.f_body);
    const double *x = s.field<double>(s.sim->f.pos), *ref = s.field<double>(s.sim->motion.f_ref);
    size_t moving = 0;
    for (size_t i = 0; i < s.sim->reg.n; i++) {
        if (!body[i])
            continue;
        moving++;
        EXPECT_NEAR(std::hypot(x[2 * i] - 0.125, x[2 * i + 1]),
                    std::hypot(ref[2 * i] - 0.125, ref[2 * i + 1]), 1e-14);
    }
    EXPECT_EQ(moving, 3u * 20u); // the box's lattice: 3 x 20 points at spacing 0.025
}

const std::string kGraphics2D = R"(scene: {name: gpiston, dimension: 2}
domain: {lo: [0, 0], hi: [1, 0.6]}
fluid:
  spacing: 0.02
  stiffness: 20
  viscosity: 0
  blocks: [{lo: [0.2, 0], hi: [1, 0.2]}]
physics: {gravity: [0, -9.81], viscosity: false, xsph: false}
integrator: {name: euler, dt: 5.0e-4}
run: {end_time: 0.6}
output: {interval: 0}
)";

TEST(Motion, GraphicsPistonStrikesFreeParticlesElastically)
{
    // Free particles at rest (no gravity, no pressure to speak of) struck by a box solid
    // moving at U with restitution 1: in the solid's frame each arrives at -U and leaves at
    // +U, so each leaves at 2 U, and the solid's work is 2 m U^2 per particle; the budget
    // E - E0 = work closes to rounding.
    const double U = 0.5;
    const std::string text =
        "scene: {name: strike, dimension: 2}\n"
        "domain: {lo: [0, 0], hi: [2, 0.6]}\n"
        "walls: {box: false}\n"
        "fluid: {spacing: 0.02, rest_density: 0, stiffness: 1e-9, viscosity: 0,\n"
        "        blocks: [{lo: [0.3, 0.2], hi: [0.5, 0.4]}]}\n"
        "physics: {gravity: [0, 0], viscosity: false, xsph: false}\n"
        "integrator: {name: euler, dt: 1.0e-3}\n"
        "run: {end_time: 1.0}\n"
        "output: {interval: 0}\n"
        "geometry: {shapes: [{name: p, type: box, lo: [0.1, 0], hi: [0.2, 0.6]}]}\n"
        "boundary:\n  solids: [{shape: p, restitution: 1}]\n"
        "  motions: [{solid: 0, kind: ramp, velocity: [0.5, 0], ramp_time: 1.0e-4}]\n";
    Sim s;
    ASSERT_EQ(s.start(text), SPH_OK) << s.sim->err.msg;
    const double e0 = s.sim->energy.total;
    double work = 0.0;
    ASSERT_EQ(s.run_to_end(), SPH_OK) << s.sim->err.msg;
    // the same run step by step, adding the work up
    Sim t;
    ASSERT_EQ(t.start(text), SPH_OK) << t.sim->err.msg;
    while (!sph_sim_done(t.sim)) {
        ASSERT_EQ(sph_sim_step(t.sim), SPH_OK) << t.sim->err.msg;
        work += t.sim->motion.work;
    }
    const size_t n = t.sim->reg.n;
    const double *v = t.field<double>(t.sim->f.vel), *m = t.field<double>(t.sim->f.mass);
    double expect = 0.0;
    for (size_t i = 0; i < n; i++) {
        // (the residual pressure, k = 1e-9, moves them by 1e-8 m/s over the run)
        EXPECT_NEAR(v[2 * i], 2 * U, 1e-6) << "particle " << i;
        EXPECT_NEAR(v[2 * i + 1], 0.0, 1e-6) << "particle " << i;
        expect += 2 * m[i] * U * U;
    }
    EXPECT_NEAR(work, expect, 1e-6 * expect);
    EXPECT_NEAR(t.sim->energy.total - e0, work, 1e-6 * expect);
    EXPECT_EQ(s.sim->energy.total, t.sim->energy.total);
}

TEST(Motion, SolidSlidingAlongItsSurfaceDoesNoWork)
{
    // A floor slab under the block slides along x (its surface's tangent): the collisions
    // reflect only the normal velocity, so the work is zero up to rounding; the same slab
    // moved along its normal (y) with the same amplitude does work.
    const std::string geo =
        "geometry: {shapes: [{name: f, type: box, lo: [-0.5, -0.2], hi: [1.5, 0.05]}]}\n"
        "boundary:\n  solids: [{shape: f, restitution: 0.5}]\n";
    std::string text = kGraphics2D;
    text.replace(text.find("[0.2, 0], hi: [1, 0.2]"), 22, "[0, 0.05], hi: [1, 0.25]");
    Budget slide = run_budget(text + geo +
                              "  motions: [{solid: 0, kind: sine, amplitude: [0.03, 0], frequency: 2}]\n");
    Budget lift = run_budget(text + geo +
                             "  motions: [{solid: 0, kind: sine, amplitude: [0, 0.03], frequency: 2}]\n");
    ASSERT_GT(lift.max_work, 0.01);
    EXPECT_LT(slide.max_work, 1e-9 * lift.max_work) << "lift " << lift.max_work;
}

TEST(Motion, ABodyLeavingTheDomainStopsTheRunNamingItsMotion)
{
    Sim s;
    ASSERT_EQ(s.start(with_motion(kPiston2D, "{obstacle: 0, kind: ramp, velocity: [0, 5], "
                                             "ramp_time: 0.01}")),
              SPH_OK)
        << s.sim->err.msg;
    sph_status st = SPH_OK;
    for (int k = 0; k < 400 && st == SPH_OK; k++)
        st = sph_sim_step(s.sim);
    // lifted out of the water at 5 m/s: a support (0.075 m) above the domain in 0.03 s
    EXPECT_EQ(st, SPH_ERR_INPUT);
    EXPECT_NE(std::string(s.sim->err.msg).find("boundary.motions.0 has left the domain"),
              std::string::npos)
        << s.sim->err.msg;
}

TEST(Motion, TableInterpolatesAndBoundsItsRows)
{
    const std::string d = make_temp_dir("motion_table");
    std::ofstream(d + "/m.csv") << "t,x,y,angle\n0,0,0,0\n0.5,0.1,0,0.2\n1.5,0.1,0.3,0.2\n";
    const std::string text = "scene: {name: tab, dimension: 2}\n"
                             "domain: {lo: [0, 0], hi: [1, 1]}\n"
                             "fluid: {spacing: 0.1, blocks: [{lo: [0.5, 0], hi: [1, 0.5]}]}\n"
                             "run: {end_time: 1}\n"
                             "boundary:\n  obstacles: [{lo: [0.1, 0], hi: [0.3, 0.8]}]\n"
                             "  motions: [{obstacle: 0, kind: table, file: m.csv, start: 1}]\n";
    std::ofstream(d + "/tab.yaml") << text << "  particles: adami\n";
    scene sc{};
    sph_error err{};
    ASSERT_EQ(scene_load_file(&sc, (d + "/tab.yaml").c_str(), &err), SPH_OK) << err.msg;
    ASSERT_EQ(scene_finalize(&sc, &err), SPH_OK) << err.msg;
    motion_state s;
    motion_eval(&sc.motions[0], 1.25, &s); // halfway along the first interval
    EXPECT_NEAR(s.d[0], 0.05, 1e-15);
    EXPECT_NEAR(s.theta, 0.1, 1e-15);
    EXPECT_NEAR(s.v[0], 0.2, 1e-15);
    EXPECT_NEAR(s.omega, 0.4, 1e-15);
    motion_eval(&sc.motions[0], 2.0, &s); // 1 s after start: a quarter of the second
    EXPECT_NEAR(s.d[1], 0.15, 1e-15);
    motion_eval(&sc.motions[0], 9.0, &s); // held after the last row, at rest
    EXPECT_NEAR(s.d[1], 0.3, 1e-15);
    EXPECT_EQ(s.v[1], 0.0);
    scene_free(&sc);
    // one row too many: refused naming the CSV's line
    {
        std::ofstream f(d + "/m.csv");
        for (int i = 0; i <= SCENE_MAX_MOTION_ROWS; i++)
            f << i * 0.001 << ",0,0\n";
    }
    scene sc2{};
    ASSERT_EQ(scene_load_file(&sc2, (d + "/tab.yaml").c_str(), &err), SPH_OK) << err.msg;
    EXPECT_EQ(scene_finalize(&sc2, &err), SPH_ERR_INPUT);
    const std::string want = "m.csv:" + std::to_string(SCENE_MAX_MOTION_ROWS + 1) + ": more than";
    EXPECT_NE(std::string(err.msg).find(want), std::string::npos) << err.msg;
    EXPECT_NE(std::string(err.msg).find("tab.yaml:7: key 'boundary.motions.0.file'"),
              std::string::npos)
        << err.msg;
    scene_free(&sc2);
}

TEST(Motion, FlumeRestartIsBitIdentical)
{
    const std::string d = make_temp_dir("motion_restart");
    const std::string sc = source_dir() + "/drivers/scenes/wave_flume_2d.yaml";
    const std::string sph = "OMP_NUM_THREADS=2 timeout 300 " + sph_exe() + " run ";
    std::string out;
    ASSERT_EQ(run(sph + sc + " --quiet --steps 120 --snapshot-every 60 --out " + d + "/a", &out), 0)
        << out;
    ASSERT_EQ(run(sph + "--restart " + d + "/a/wave_flume_2d_000060.h5 --quiet --steps 60 "
                  "--snapshot-every 60 --out " + d + "/b", &out),
              0)
        << out;
    EXPECT_EQ(run("h5diff -q " + d + "/a/wave_flume_2d_000120.h5 " + d + "/b/wave_flume_2d_000120.h5"),
              0);
    // the solids' work column continues the same
    auto last = [](const std::string &path) {
        std::string t = read_file(path), line;
        size_t e = t.find_last_of('\n', t.size() - 2);
        return t.substr(e + 1);
    };
    const std::string la = last(d + "/a/wave_flume_2d_energy.csv");
    const std::string lb = last(d + "/b/wave_flume_2d_energy.csv");
    EXPECT_EQ(la.substr(la.rfind(',')), lb.substr(lb.rfind(',')));
}

} // namespace

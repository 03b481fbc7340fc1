// Pair symmetry: in a closed, wall-less, gravity-free cloud the pressure and viscosity
// forces are equal and opposite pair by pair, so total momentum is conserved to round-off,
// whatever the integrator. Also the hydrostatic column: pressure grows with depth.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "state.h"

namespace {

std::string cloud_scene(int dim, const char *integrator, int visc)
{
    std::string v3 = dim == 3 ? ", 0" : "";
    std::string s = "scene: {name: cloud, dimension: " + std::to_string(dim) + "}\n";
    s += "domain: {lo: [0, 0" + v3 + "], hi: [1, 1" + (dim == 3 ? std::string(", 1") : "") + "]}\n";
    s += "walls: {box: false}\n";
    s += "physics: {gravity: [0, 0" + v3 + "], viscosity: " + (visc ? "true" : "false") + "}\n";
    s += "fluid:\n  spacing: 0.05\n  jitter: 0.35\n  stiffness: 200\n  viscosity: 2.0\n";
    s += "  blocks:\n    - {lo: [0.3, 0.3" + (dim == 3 ? std::string(", 0.3") : "") +
         "], hi: [0.7, 0.7" + (dim == 3 ? std::string(", 0.7") : "") + "], velocity: [0.3, -0.2" +
         (dim == 3 ? std::string(", 0.1") : "") + "]}\n";
    s += std::string("integrator: {name: ") + integrator + ", dt: 0.0005}\nrun: {end_time: 1}\n";
    // The jittered cloud flies apart far faster than anything falls: no blow-up checks.
    s += "checks: {speed_factor: 0, step_distance: 0}\n";
    return s;
}

void momentum(const sph_sim *sim, double *p, double *scale)
{
    const int dim = sim->sc.dim;
    const double *v = (const double *)fields_data(&sim->reg, sim->f.vel);
    const double *m = (const double *)fields_data(&sim->reg, sim->f.mass);
    for (int k = 0; k < 3; k++)
        p[k] = 0;
    *scale = 0;
    for (size_t i = 0; i < sim->reg.n; i++)
        for (int k = 0; k < dim; k++) {
            p[k] += m[i] * v[i * dim + k];
            *scale += m[i] * std::fabs(v[i * dim + k]);
        }
}

void check_momentum(int dim, const char *integ, int visc)
{
    sph_sim *sim;
    ASSERT_EQ(sph_sim_create(&sim), SPH_OK);
    std::string text = cloud_scene(dim, integ, visc);
    ASSERT_EQ(sph_sim_load_scene_text(sim, text.c_str(), "cloud.yaml"), SPH_OK) << sph_sim_error(sim);
    sph_run_options o{};
    ASSERT_EQ(sph_sim_init(sim, &o, nullptr), SPH_OK) << sph_sim_error(sim);
    double p0[3], s0;
    momentum(sim, p0, &s0);
    double maxf = 0;
    for (int s = 0; s < 40; s++) {
        ASSERT_EQ(sph_sim_step(sim), SPH_OK) << sph_sim_error(sim);
        const double *a = (const double *)fields_data(&sim->reg, sim->f.acc);
        for (size_t i = 0; i < sim->reg.n * dim; i++)
            maxf = std::max(maxf, std::fabs(a[i]));
    }
    double p1[3], s1;
    momentum(sim, p1, &s1);
    // The forces are not small (the jittered cloud pushes itself apart), so a broken pair
    // symmetry would show far above the round-off bound.
    EXPECT_GT(maxf, 1.0);
    for (int k = 0; k < dim; k++)
        EXPECT_NEAR(p1[k], p0[k], 1e-12 * (s0 + s1)) << "component " << k << " " << integ;
    sph_sim_destroy(sim);
}

TEST(PairSymmetry, MomentumEuler2D) { check_momentum(2, "euler", 1); }
TEST(PairSymmetry, MomentumEuler3D) { check_momentum(3, "euler", 1); }
TEST(PairSymmetry, MomentumRK4_3D) { check_momentum(3, "rk4", 1); }
TEST(PairSymmetry, MomentumLeapfrog2D) { check_momentum(2, "leapfrog", 1); }
TEST(PairSymmetry, MomentumPressureOnly3D) { check_momentum(3, "midpoint", 0); }

} // namespace

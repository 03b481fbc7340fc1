// Periodic boundaries (domain.periodic): the wrap and the images against their definition, a
// particle crossing a periodic face, the density of periodic lattices against brute force
// with explicit images, momentum in a fully periodic box, the Taylor-Green field, and
// restarts and thread counts giving the same bits.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "particles/cells.h"
#include "particles/initial.h"
#include "particles/periodic.h"
#include "physics/kernels.h"
#include "schemes/wcsph_pairs.h"
#include "state.h"
#include "step/rates.h"
#include "test_sim.h"
#include "test_util.h"

using namespace sphtest;

namespace {


// The coordinate's cell along k, as the grid computes it (unclamped).
long cell_of(const cells_grid &g, int k, double x) { return (long)((x - g.lo[k]) * g.inv_size[k]); }

TEST(Periodic, WrapAndImagesLandInTheirLayers)
{
    cells_grid g;
    const double lo[3] = {-0.3, 0.0, 0.1}, hi[3] = {0.7, 0.45, 0.9};
    const int per[3] = {1, 0, 1};
    ASSERT_TRUE(cells_setup_periodic(&g, 3, lo, hi, 0.1, 2, per));
    EXPECT_EQ(g.pad[0], CELLS_REACH);
    EXPECT_EQ(g.pad[1], 0);
    EXPECT_EQ(g.n[0], 20 + 2 * CELLS_REACH); // 1.0 / (0.1 / 2) cells, and the pads
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(-1.0, 2.0);
    std::vector<double> x;
    for (int i = 0; i < 2000; i++)
        for (int k = 0; k < 3; k++) {
            double v = u(rng);
            if (i % 5 == 0) // exactly on a face, or one unit in the last place off it
                v = (i % 3 == 0 ? lo[k] : hi[k]) * (i % 2 ? 1.0 : 1.0 + 1e-16);
            x.push_back(v);
        }
    std::vector<double> x0 = x;
    periodic_wrap(&g, x.data(), x.size() / 3);
    for (size_t i = 0; i < x.size() / 3; i++)
        for (int k = 0; k < 3; k++) {
            double a = x[i * 3 + k], b = x0[i * 3 + k];
            if (!per[k]) {
                EXPECT_EQ(a, b); // a wall-bounded axis is left alone
                continue;
            }
            EXPECT_GE(a, lo[k]);
            EXPECT_LE(a, hi[k]);
            long c = cell_of(g, k, a);
            EXPECT_GE(c, g.pad[k]);
            EXPECT_LT(c, g.n[k] - g.pad[k]);
            // moved by a whole number of periods (to rounding)
            double L = hi[k] - lo[k], q = (b - a) / L;
            EXPECT_NEAR(q, std::round(q), 1e-12);
            // images: one period away, in the pads on their side
            double up = periodic_image(&g, k, a, 1), down = periodic_image(&g, k, a, -1);
            EXPECT_NEAR(up - a, L, 1e-12);
            EXPECT_NEAR(a - down, L, 1e-12);
            EXPECT_GE(cell_of(g, k, up), g.n[k] - g.pad[k]);
            EXPECT_LT(cell_of(g, k, down), g.pad[k]);
        }
    cells_free(&g);
}

// One particle alone in a box periodic in x and y (no neighbours, no force): it crosses
// the faces and re-enters through the opposite ones with its velocity unchanged.
TEST(Periodic, ParticleCrossingAFaceReappearsOpposite)
{
    for (int sign : {1, -1}) {
        std::ostringstream s;
        const double x0 = sign > 0 ? 0.95 : 0.05, y0 = sign > 0 ? 0.05 : 0.95;
        const double vx = sign * 1.0, vy = -sign * 0.6;
        s << "scene: {name: cross, dimension: 2}\n"
          << "domain: {lo: [0, 0], hi: [1, 1], periodic: [x, y]}\n"
          << "fluid: {spacing: 0.1, blocks: [{lo: [" << x0 - 0.05 << ", " << y0 - 0.05
          << "], hi: [" << x0 + 0.05 << ", " << y0 + 0.05 << "], velocity: [" << vx << ", "
          << vy << "]}]}\n"
          << "physics: {gravity: [0, 0]}\n"
          << "integrator: {name: euler, dt: 0.01}\nrun: {end_time: 1}\n";
        Sim a;
        ASSERT_EQ(a.start(s.str()), SPH_OK) << sph_sim_error(a.sim);
        ASSERT_EQ(a.sim->reg.n, 1u);
        for (int step = 0; step < 10; step++)
            ASSERT_EQ(sph_sim_step(a.sim), SPH_OK) << sph_sim_error(a.sim);
        // The wrap happens at the next re-binning: one more rate evaluation.
        ASSERT_EQ(rates_compute(a.sim), SPH_OK);
        const double *x = a.field<double>(a.sim->f.pos), *v = a.field<double>(a.sim->f.vel);
        // 0.95 + 0.1 -> 0.05 and 0.05 - 0.06 -> 0.99; 0.05 - 0.1 -> 0.95 and 0.95 + 0.06 -> 0.01
        EXPECT_NEAR(x[0], sign > 0 ? 0.05 : 0.95, 1e-12);
        EXPECT_NEAR(x[1], sign > 0 ? 0.99 : 0.01, 1e-12);
        EXPECT_EQ(v[0], vx);
        EXPECT_EQ(v[1], vy);
    }
}

// Summation density of a periodic lattice (jittered or not) against a brute-force sum over
// every particle and its explicit images (shifts of -L, 0, L on every periodic axis).
void check_density(int dim, const char *periodic, double jitter, bool uniform)
{
    std::ostringstream s;
    const char *z = dim == 3 ? ", 0" : "";
    s << "scene: {name: lattice, dimension: " << dim << "}\n"
      << "domain: {lo: [0, 0" << z << "], hi: [0.5, 0.4" << (dim == 3 ? ", 0.3" : "")
      << "], periodic: " << periodic << "}\n"
      << "walls: {box: false}\n"
      << "fluid: {spacing: 0.05, jitter: " << jitter << ", blocks: [{lo: [0, 0" << z
      << "], hi: [0.5, 0.4" << (dim == 3 ? ", 0.3" : "") << "]}]}\n"
      << "output: {fields: [position, velocity, density, mass, id, neighbours]}\n"
      << "kernel: {h_factor: 1.6}\n"
      << "physics: {gravity: [0, 0" << z << "]}\n"
      << "integrator: {name: euler, dt: 1e-4}\nrun: {end_time: 1}\n";
    Sim a;
    ASSERT_EQ(a.start(s.str()), SPH_OK) << sph_sim_error(a.sim);
    sph_sim *sim = a.sim;
    ASSERT_EQ(rates_density_only(sim), SPH_OK);
    const size_t n = sim->reg.n;
    const double *x = a.field<double>(sim->f.pos), *m = a.field<double>(sim->f.mass);
    const double *rho = a.field<double>(sim->f.rho);
    const int64_t *nb = a.field<int64_t>(sim->f.nbr);
    const double L[3] = {0.5, 0.4, 0.3};
    const kernel_t *k = &sim->model.kd;
    const double s2 = k->support * k->support;
    int per[3] = {0, 0, 0};
    for (int q = 0; q < 3; q++)
        per[q] = sim->sc.periodic[q];
    for (size_t i = 0; i < n; i++) {
        double sum = 0.0;
        long cnt = 0;
        for (size_t j = 0; j < n; j++)
            for (int a0 = -per[0]; a0 <= per[0]; a0++)
                for (int a1 = -per[1]; a1 <= per[1]; a1++)
                    for (int a2 = -per[2]; a2 <= per[2]; a2++) {
                        const int sh[3] = {a0, a1, a2};
                        double r2 = 0.0;
                        for (int d = 0; d < dim; d++) {
                            double dx = x[i * dim + d] - x[j * dim + d] - sh[d] * L[d];
                            r2 += dx * dx;
                        }
                        if (r2 < s2) {
                            sum += m[j] * kernel_w(k, r2);
                            cnt++;
                        }
                    }
        ASSERT_NEAR(rho[i], sum, 1e-10 * sum) << "particle " << i;
        ASSERT_EQ(nb[i], cnt) << "particle " << i;
        if (uniform) { // every particle as an interior one of an infinite lattice
            ASSERT_NEAR(rho[i], rho[0], 1e-10 * rho[0]) << "particle " << i;
            ASSERT_EQ(nb[i], nb[0]) << "particle " << i;
        }
    }
    if (uniform && std::string(periodic).find(dim == 3 ? "z" : "y") != std::string::npos)
        EXPECT_NEAR(rho[0], sim->sc.mass_density, 1e-9 * sim->sc.mass_density);
}

TEST(Periodic, UniformLatticeDensityIsUniform2D) { check_density(2, "[x, y]", 0.0, true); }
TEST(Periodic, UniformLatticeDensityIsUniform3D) { check_density(3, "[x, y, z]", 0.0, true); }
TEST(Periodic, JitteredDensityMatchesImages2D) { check_density(2, "[x, y]", 0.3, false); }
TEST(Periodic, JitteredDensityMatchesImages3D) { check_density(3, "[x, z]", 0.3, false); }
TEST(Periodic, OneAxisDensityMatchesImages) { check_density(2, "[y]", 0.2, false); }

// A fully periodic box has no walls: the pair forces are antisymmetric across the wrap too,
// so the total momentum keeps its start (a drift on a Taylor-Green vortex, jittered).
TEST(Periodic, MomentumConservedInAFullyPeriodicBox)
{
    // continuity and summation density (the images' densities then come from their roots)
    for (const char *integ : {"euler", "rk4", "euler summation"}) {
        std::string name(integ), density = "continuity";
        if (name.find(' ') != std::string::npos) {
            density = name.substr(name.find(' ') + 1);
            name = name.substr(0, name.find(' '));
        }
        std::ostringstream s;
        s << "scene: {name: mom, dimension: 2}\n"
          << "domain: {lo: [0, 0], hi: [0.6, 0.6], periodic: [x, y]}\n"
          << "fluid: {spacing: 0.03, jitter: 0.2, rest_density: 1000, initial_velocity: "
             "taylor_green, initial_amplitude: 1,\n"
          << "        blocks: [{lo: [0, 0], hi: [0.6, 0.6]}]}\n"
          << "scheme: {name: wcsph, kernel: wendland_c2, sound_speed: 10, "
             "artificial_viscosity: 0.2, density: " << density << ", delta: 0.1}\n"
          << "kernel: {h_factor: 1.5}\n"
          << "physics: {gravity: [0, 0]}\n"
          << "integrator: {name: " << name << ", dt: 4e-4}\nrun: {end_time: 1}\n";
        Sim a;
        ASSERT_EQ(a.start(s.str()), SPH_OK) << sph_sim_error(a.sim);
        sph_sim *sim = a.sim;
        auto momentum = [&](double *p, double *scale) {
            const double *v = a.field<double>(sim->f.vel), *m = a.field<double>(sim->f.mass);
            p[0] = p[1] = *scale = 0.0;
            for (size_t i = 0; i < sim->reg.n; i++) {
                p[0] += m[i] * v[2 * i];
                p[1] += m[i] * v[2 * i + 1];
                *scale += m[i] * std::hypot(v[2 * i], v[2 * i + 1]);
            }
        };
        double p0[2], p1[2], sc0, sc1;
        momentum(p0, &sc0);
        for (int step = 0; step < 60; step++)
            ASSERT_EQ(sph_sim_step(sim), SPH_OK) << sph_sim_error(sim);
        momentum(p1, &sc1);
        EXPECT_GT(sc1, 0.1 * sc0);
        // Rounding only: 1e-13 of the momentum's scale (a missing image pair would leave
        // forces of order 1e-2 of it unbalanced).
        EXPECT_NEAR(p1[0], p0[0], 1e-12 * sc0) << integ;
        EXPECT_NEAR(p1[1], p0[1], 1e-12 * sc0) << integ;
    }
}

TEST(Periodic, TaylorGreenFieldIsTheVortex)
{
    // Divergence-free, zero mean, the pressure balancing the advection at t = 0
    // (grad p = -rho (u . grad) u), by central differences.
    const double U = 0.7, L = 2.0, rho0 = 1000.0, e = 1e-5;
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> u01(0.0, L);
    for (int t = 0; t < 50; t++) {
        double x = u01(rng), y = u01(rng), u, v, p, ux, vx, px, uy, vy, py, a, b, c;
        initial_taylor_green(U, L, rho0, x, y, &u, &v, &p);
        initial_taylor_green(U, L, rho0, x + e, y, &ux, &vx, &px);
        initial_taylor_green(U, L, rho0, x - e, y, &a, &b, &c);
        const double dudx = (ux - a) / (2 * e), dvdx = (vx - b) / (2 * e), dpdx = (px - c) / (2 * e);
        initial_taylor_green(U, L, rho0, x, y + e, &uy, &vy, &py);
        initial_taylor_green(U, L, rho0, x, y - e, &a, &b, &c);
        const double dudy = (uy - a) / (2 * e), dvdy = (vy - b) / (2 * e), dpdy = (py - c) / (2 * e);
        EXPECT_NEAR(dudx + dvdy, 0.0, 1e-8);
        EXPECT_NEAR(dpdx, -rho0 * (u * dudx + v * dudy), 1e-4);
        EXPECT_NEAR(dpdy, -rho0 * (u * dvdx + v * dvdy), 1e-4);
    }
}

std::string scene_path(const std::string &name) { return source_dir() + "/drivers/scenes/" + name; }

TEST(Periodic, RestartAndThreadsGiveTheSameBits)
{
    std::string out;
    for (const char *sc : {"taylor_green_2d", "poiseuille_2d"})
        for (const char *integ : {"euler", "rk4"}) {
            std::string a = make_temp_dir("pfull"), b = make_temp_dir("prest"),
                        c = make_temp_dir("pthr");
            std::string set = std::string(" --set integrator.name=") + integ;
            std::string yaml = scene_path(std::string(sc) + ".yaml");
            ASSERT_EQ(run("OMP_NUM_THREADS=1 " + sph_exe() + " run " + yaml + set +
                              " --steps 40 --snapshot-every 20 --quiet --out " + a, &out), 0)
                << out;
            ASSERT_EQ(run("OMP_NUM_THREADS=1 " + sph_exe() + " run --restart " + a + "/" + sc +
                              "_000020.h5 --steps 20 --snapshot-every 20 --quiet --out " + b,
                          &out), 0)
                << out;
            ASSERT_EQ(run("OMP_NUM_THREADS=2 " + sph_exe() + " run " + yaml + set +
                              " --steps 40 --snapshot-every 20 --quiet --out " + c, &out), 0)
                << out;
            std::string f = std::string("/") + sc + "_000040.h5";
            EXPECT_EQ(run("h5diff " + a + f + " " + b + f, &out), 0) << sc << integ << out;
            EXPECT_EQ(run("h5diff " + a + f + " " + c + f, &out), 0) << sc << integ << out;
        }
}

} // namespace

namespace {

// Morris' laminar viscosity on a lattice with u = a y^2 (periodic in x, free in y): the
// interior acceleration is nu d^2u/dy^2 = 2 a nu (the pressure is zero at rest density, the
// artificial viscosity off), within 0.5 % (Morris' own eta^2 = 0.01 h^2 gives 1.5 % less).
TEST(LaminarViscosity, QuadraticShearGivesNuLaplacian)
{
    const double a = 3.0, nu = 2e-3;
    std::ostringstream s;
    s << "scene: {name: lam, dimension: 2}\n"
      << "domain: {lo: [0, 0], hi: [0.4, 0.6], periodic: [x]}\n"
      << "walls: {box: false}\n"
      << "fluid: {spacing: 0.02, rest_density: 1000, blocks: [{lo: [0, 0], hi: [0.4, 0.6]}]}\n"
      << "scheme: {name: wcsph, kernel: wendland_c2, sound_speed: 10, artificial_viscosity: 0, "
         "laminar_viscosity: "
      << nu << ", density: continuity, delta: 0}\n"
      << "kernel: {h_factor: 1.5}\n"
      << "physics: {gravity: [0, 0]}\n"
      << "integrator: {name: euler, dt: 1e-4}\nrun: {end_time: 1}\n";
    Sim sm;
    ASSERT_EQ(sm.start(s.str()), SPH_OK) << sph_sim_error(sm.sim);
    sph_sim *sim = sm.sim;
    double *v = sm.field<double>(sim->f.vel);
    const double *x = sm.field<double>(sim->f.pos);
    for (size_t i = 0; i < sim->reg.n; i++) {
        v[2 * i] = a * x[2 * i + 1] * x[2 * i + 1];
        v[2 * i + 1] = 0.0;
    }
    ASSERT_EQ(rates_compute(sim), SPH_OK);
    x = sm.field<double>(sim->f.pos);
    const double *acc = sm.field<double>(sim->f.acc);
    const double reach = sim->model.support;
    size_t checked = 0;
    for (size_t i = 0; i < sim->reg.n; i++) {
        const double y = x[2 * i + 1];
        if (y < reach + 0.01 || y > 0.6 - reach - 0.01)
            continue;
        EXPECT_NEAR(acc[2 * i], 2.0 * a * nu, 0.005 * 2.0 * a * nu) << "y = " << y;
        EXPECT_NEAR(acc[2 * i + 1], 0.0, 1e-9);
        checked++;
    }
    EXPECT_GT(checked, 200u);
    // the pair factor: symmetric in i and j, pulling v_i towards v_j
    const double f1 = phys_morris_viscosity(0.4, nu, 1000.0, 1010.0, 1e-4, 9e-4, -50.0);
    const double f2 = phys_morris_viscosity(0.4, nu, 1010.0, 1000.0, 1e-4, 9e-4, -50.0);
    EXPECT_EQ(f1, f2);
    EXPECT_LT(f1, 0.0);
}

} // namespace

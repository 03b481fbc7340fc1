// The wcsph tension limit (fluid.pressure_floor, fluid.clamp_region): on a constructed state
// (a square block at rest whose densities are set by hand, some in tension, some
// compressed) the pressure is Tait's where no clamp acts and max(floor, Tait) where it does;
// the region "surface" is the free-surface particles of a brute-force O(N^2) renormalisation
// matrix (and, independently of it, the block's outer layer is in it and nothing deeper
// than the kernel's support is), "band" adds their fluid neighbours; off, the clamp is the
// old one at 0. Then thread-count and restart identity of a dam break with the band.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "schemes/wcsph_renorm_pairs.h"
#include "state.h"
#include "step/rates.h"
#include "test_sim.h"
#include "test_util.h"

using namespace sphtest;

namespace {

const double kLo = 0.2, kHi = 0.6, kSpacing = 0.02, kRho0 = 1000.0, kC0 = 20.0;

// A 20 x 20 (or 20 x 20 x 20) block at rest, no wall particles, the clamp with `fluid`.
std::string block_scene(int dim, const std::string &fluid)
{
    const bool d3 = dim == 3;
    std::ostringstream s;
    s << "scene: {name: clamp, dimension: " << dim << "}\n"
      << "domain: {lo: [0, 0" << (d3 ? ", 0" : "") << "], hi: [1, 1" << (d3 ? ", 1" : "")
      << "]}\n"
      << "fluid:\n  spacing: " << kSpacing << "\n  rest_density: " << kRho0 << "\n" << fluid
      << "  blocks: [{lo: [" << kLo << ", " << kLo << (d3 ? ", 0.2" : "") << "], hi: [" << kHi
      << ", " << kHi << (d3 ? ", 0.6" : "") << "]}]\n"
      << "scheme: {name: wcsph, sound_speed: " << kC0 << ", density: continuity}\n"
      << "physics: {gravity: [0, " << (d3 ? "0, " : "") << "-9.81]}\n"
      << "integrator: {name: euler, dt: 1e-4}\nrun: {end_time: 1}\n";
    return s.str();
}

double tait(double rho) // B ((rho / rho_0)^7 - 1), B = c_0^2 rho_0 / 7
{
    return kC0 * kC0 * kRho0 / 7.0 * (std::pow(rho / kRho0, 7.0) - 1.0);
}

struct State {
    std::vector<double> x, p, rho;
    std::vector<int> surf, band;
    double support2 = 0.0;
    size_t n = 0;
};

// Start the scene, set rho_i from the particle's id (a mix of tension down to -560 Pa and
// compression), evaluate the EOS, and return the state with the brute-force region.
State evaluate(int dim, const std::string &fluid)
{
    State st;
    Sim a;
    EXPECT_EQ(a.start(block_scene(dim, fluid)), SPH_OK) << sph_sim_error(a.sim);
    if (!a.sim || a.sim->reg.n == 0)
        return st;
    sph_sim *sim = a.sim;
    st.n = sim->reg.n;
    const int64_t *id = a.field<int64_t>(sim->f.id);
    double *rho = a.field<double>(sim->f.rho);
    for (size_t i = 0; i < st.n; i++) // -1 % ... +0.2 %: Tait -1 120 ... +236 Pa
        rho[i] = kRho0 * (1.0 + 0.002 * (double)(id[i] % 7 - 5));
    EXPECT_EQ(rates_density_only(sim), SPH_OK);
    EXPECT_EQ(sim->reg.n, st.n);
    const double *x = a.field<double>(sim->f.pos), *p = a.field<double>(sim->f.p);
    const double *m = a.field<double>(sim->f.mass);
    rho = a.field<double>(sim->f.rho);
    st.x.assign(x, x + st.n * dim);
    st.p.assign(p, p + st.n);
    st.rho.assign(rho, rho + st.n);
    const kernel_t k = sim->model.kp;
    st.support2 = k.support2;
    std::vector<double> lam(st.n);
    for (size_t i = 0; i < st.n; i++) {
        double mm[9] = {0};
        for (size_t j = 0; j < st.n; j++) {
            double dx[3] = {0, 0, 0}, r2 = 0.0;
            for (int c = 0; c < dim; c++) {
                dx[c] = x[i * dim + c] - x[j * dim + c];
                r2 += dx[c] * dx[c];
            }
            if (j == i || r2 >= k.support2 || r2 == 0.0)
                continue;
            const double rr = std::sqrt(r2);
            phys_renorm_matrix_add(dim, mm, m[j] / kRho0, kernel_dwdr(&k, rr) / rr, dx);
        }
        lam[i] = phys_renorm_lambda_min(dim, mm);
    }
    st.surf.assign(st.n, 0);
    st.band.assign(st.n, 0);
    for (size_t i = 0; i < st.n; i++)
        st.surf[i] = lam[i] < 0.55;
    for (size_t i = 0; i < st.n; i++)
        for (size_t j = 0; j < st.n && !st.band[i]; j++) {
            double r2 = 0.0;
            for (int c = 0; c < dim; c++)
                r2 += (x[i * dim + c] - x[j * dim + c]) * (x[i * dim + c] - x[j * dim + c]);
            st.band[i] = st.surf[i] || (j != i && r2 < k.support2 && st.surf[j]);
        }
    return st;
}

// Distance of particle i to the block's boundary.
double depth(const State &st, int dim, size_t i)
{
    double d = 1e9;
    for (int c = 0; c < dim; c++)
        d = std::min(d, std::min(st.x[i * dim + c] - kLo, kHi - st.x[i * dim + c]));
    return d;
}

// p_i = max(floor, Tait) where in[i], Tait elsewhere; and both kinds present in tension.
void expect_pressures(const State &st, double floor, const std::vector<int> &in)
{
    size_t clamped = 0, tension_kept = 0;
    for (size_t i = 0; i < st.n; i++) {
        const double pt = tait(st.rho[i]);
        if (in[i] && pt < floor) {
            EXPECT_EQ(st.p[i], floor) << "particle " << i;
            clamped++;
        } else {
            EXPECT_NEAR(st.p[i], pt, 1e-9 * std::fabs(pt) + 1e-9) << "particle " << i;
            tension_kept += pt < floor;
        }
    }
    EXPECT_GT(clamped, 0u);
    if (std::count(in.begin(), in.end(), 0) > 0)
        EXPECT_GT(tension_kept, 0u);
}

void check_region(int dim, const char *region)
{
    const double floor = -300.0;
    const State st = evaluate(dim, "  clamp_negative_pressure: true\n  pressure_floor: -300\n"
                                   "  clamp_region: " + std::string(region) + "\n");
    ASSERT_GT(st.n, 0u);
    const bool band = std::string(region) == "band";
    const std::vector<int> &in = band ? st.band : st.surf;
    expect_pressures(st, floor, in);
    // independent of the matrix: the outer layer is the surface, nothing deeper than the
    // support (the band: twice the support) is clamped
    const double reach = std::sqrt(st.support2) * (band ? 2.0 : 1.0);
    size_t outer = 0, deep = 0;
    for (size_t i = 0; i < st.n; i++) {
        const double d = depth(st, dim, i);
        if (d < 0.75 * kSpacing) {
            EXPECT_TRUE(st.surf[i]) << "outer particle " << i;
            outer++;
        }
        if (d > reach) {
            EXPECT_FALSE(in[i]) << "deep particle " << i;
            deep++;
        }
    }
    EXPECT_GT(outer, 0u);
    EXPECT_GT(deep, 0u);
    if (band) // the band is wider than the surface
        EXPECT_GT(std::count(st.band.begin(), st.band.end(), 1),
                  std::count(st.surf.begin(), st.surf.end(), 1));
}

} // namespace

TEST(WcsphClamp, OffIsTheClampAtZeroOnEveryParticle)
{
    const State st = evaluate(2, "  clamp_negative_pressure: true\n");
    ASSERT_GT(st.n, 0u);
    expect_pressures(st, 0.0, std::vector<int>(st.n, 1));
    const State none = evaluate(2, "");
    for (size_t i = 0; i < none.n; i++) // no clamp: Tait everywhere
        EXPECT_NEAR(none.p[i], tait(none.rho[i]), 1e-9 * std::fabs(tait(none.rho[i])) + 1e-9);
}

TEST(WcsphClamp, FloorOnEveryParticle)
{
    const State st = evaluate(2, "  clamp_negative_pressure: true\n  pressure_floor: -300\n");
    ASSERT_GT(st.n, 0u);
    expect_pressures(st, -300.0, std::vector<int>(st.n, 1));
}

TEST(WcsphClamp, SurfaceRegion2D) { check_region(2, "surface"); }
TEST(WcsphClamp, SurfaceRegion3D) { check_region(3, "surface"); }
TEST(WcsphClamp, BandRegion2D) { check_region(2, "band"); }
TEST(WcsphClamp, BandRegion3D) { check_region(3, "band"); }

TEST(WcsphClamp, SceneChecks)
{
    Sim a;
    EXPECT_NE(a.start(block_scene(2, "  pressure_floor: -10\n")), SPH_OK);
    EXPECT_NE(std::string(sph_sim_error(a.sim)).find("fluid.pressure_floor"), std::string::npos)
        << sph_sim_error(a.sim);
    Sim b;
    EXPECT_NE(b.start(block_scene(2, "  clamp_negative_pressure: true\n  pressure_floor: -2e9\n")),
              SPH_OK);
    EXPECT_NE(std::string(sph_sim_error(b.sim)).find("fluid.pressure_floor"), std::string::npos);
    // the graphics scheme has no such clamp; the total energy bound knows only the clamp at 0
    std::string g = block_scene(2, "  clamp_negative_pressure: true\n  clamp_region: band\n");
    g.replace(g.find("name: wcsph"), 11, "name: graphics");
    Sim c;
    EXPECT_NE(c.start(g), SPH_OK);
    EXPECT_NE(std::string(sph_sim_error(c.sim)).find("needs scheme.name: wcsph"), std::string::npos)
        << sph_sim_error(c.sim);
    std::string e = block_scene(2, "  clamp_negative_pressure: true\n  pressure_floor: -10\n");
    e.replace(e.find("name: euler"), 11, "name: energy-bounded, energy_bound: total");
    Sim d;
    EXPECT_NE(d.start(e), SPH_OK);
    EXPECT_NE(std::string(sph_sim_error(d.sim)).find("energy_bound: total"), std::string::npos)
        << sph_sim_error(d.sim);
}

TEST(WcsphClamp, RestartEqualsUninterruptedAndThreadsAgree)
{
    // The region is found from each evaluation's positions: nothing crosses a step, so a
    // restart continues bit for bit; 1 and 2 threads agree; and the option changes the run.
    const std::string scene = source_dir() + "/drivers/scenes/dam_break_2d_wcsph.yaml";
    for (const char *v : {"fluid.clamp_region=band", "fluid.clamp_region=surface"}) {
        SCOPED_TRACE(v);
        std::string a = make_temp_dir("cfull"), b = make_temp_dir("crest"),
                    c = make_temp_dir("cthr"), d = make_temp_dir("cdef"), out;
        const std::string base = " --set fluid.spacing=0.00286 --set "
                                 "fluid.clamp_negative_pressure=true";
        const std::string set = base + " --set fluid.pressure_floor=-50 --set " + v;
        ASSERT_EQ(run("OMP_NUM_THREADS=2 " + sph_exe() + " run " + scene + set +
                      " --steps 40 --snapshot-every 20 --quiet --out " + a, &out), 0) << out;
        ASSERT_EQ(run("OMP_NUM_THREADS=1 " + sph_exe() + " run " + scene + set +
                      " --steps 40 --snapshot-every 20 --quiet --out " + c, &out), 0) << out;
        ASSERT_EQ(run(sph_exe() + " run --restart " + a + "/dam_break_2d_wcsph_000020.h5 " +
                      "--steps 20 --snapshot-every 20 --quiet --out " + b, &out), 0) << out;
        const std::string f = "/dam_break_2d_wcsph_000040.h5";
        ASSERT_TRUE(file_exists(b + f));
        EXPECT_EQ(run("h5diff " + a + f + " " + b + f, &out), 0) << out;
        EXPECT_EQ(run("h5diff " + a + f + " " + c + f, &out), 0) << out;
        ASSERT_EQ(run(sph_exe() + " run " + scene + base +
                      " --steps 40 --snapshot-every 20 --quiet --out " + d, &out), 0) << out;
        EXPECT_NE(run("h5diff -q " + a + f + " " + d + f, &out), 0);
    }
}

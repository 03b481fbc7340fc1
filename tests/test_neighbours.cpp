// Neighbour search and the density loop against brute-force O(N^2) sums: random particles,
// particles exactly on cell edges, and particles on and beyond the domain edges.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <set>
#include <vector>

#include "particles/cells.h"
#include "physics/kernels.h"
#include "state.h"
#include "step/rates.h"

namespace {

struct Cloud {
    int dim;
    std::vector<double> x;
    std::vector<int64_t> id;
};

Cloud make_cloud(int dim, size_t n, double lo, double hi, double cell, unsigned seed)
{
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(lo, hi);
    Cloud c{dim, {}, {}};
    for (size_t i = 0; i < n; i++) {
        for (int k = 0; k < dim; k++) {
            double v = u(rng);
            // A quarter of the coordinates snapped onto cell edges, some onto and beyond the
            // domain edges, where binning is most likely to go wrong.
            int r = (int)(rng() % 8);
            if (r == 0)
                v = lo + cell * std::floor((v - lo) / cell);
            else if (r == 1)
                v = (rng() % 2) ? lo : hi;
            else if (r == 2)
                v = (rng() % 2) ? lo - 0.3 * cell : hi + 0.7 * cell;
            c.x.push_back(v);
        }
        c.id.push_back((int64_t)((i * 7919) % n)); // ids not in storage order
    }
    return c;
}

void check_search(int dim, double support, unsigned seed, int slab_axis = -1)
{
    const double lo = 0.0, hi = 1.0;
    double dlo[3] = {lo, lo, lo}, dhi[3] = {hi, hi, hi};
    cells_grid g;
    if (slab_axis < 0)
        slab_axis = dim - 1;
    ASSERT_TRUE(cells_setup_axis(&g, dim, dlo, dhi, support, slab_axis));
    Cloud c = make_cloud(dim, 3000, lo, hi, g.size[0], seed);
    const size_t n = c.id.size();
    ASSERT_TRUE(cells_sort(&g, c.x.data(), c.id.data(), n));
    // Apply the permutation ourselves and check the (cell, id) order.
    std::vector<double> xs(n * dim);
    std::vector<int64_t> ids(n);
    for (size_t i = 0; i < n; i++) {
        ids[i] = c.id[g.perm[i]];
        for (int k = 0; k < dim; k++)
            xs[i * dim + k] = c.x[g.perm[i] * dim + k];
    }
    for (size_t i = 1; i < n; i++) {
        ASSERT_LE(g.cell[i - 1], g.cell[i]);
        if (g.cell[i - 1] == g.cell[i])
            ASSERT_LT(ids[i - 1], ids[i]);
    }
    for (size_t c2 = 0; c2 < g.ncells; c2++)
        for (uint32_t i = g.start[c2]; i < g.start[c2 + 1]; i++)
            ASSERT_EQ(g.cell[i], c2);
    const double s2 = support * support;
    size_t pairs = 0;
    for (size_t i = 0; i < n; i++) {
        std::set<size_t> found, brute;
        uint32_t b[CELLS_MAX_RANGES], e[CELLS_MAX_RANGES];
        int nr = cells_neighbour_ranges(&g, g.cell[i], b, e);
        for (int r = 0; r < nr; r++)
            for (uint32_t j = b[r]; j < e[r]; j++) {
                double r2 = 0;
                for (int k = 0; k < dim; k++)
                    r2 += (xs[i * dim + k] - xs[j * dim + k]) * (xs[i * dim + k] - xs[j * dim + k]);
                if (r2 < s2) {
                    EXPECT_TRUE(found.insert(j).second) << "pair visited twice";
                }
            }
        for (size_t j = 0; j < n; j++) {
            double r2 = 0;
            for (int k = 0; k < dim; k++)
                r2 += (xs[i * dim + k] - xs[j * dim + k]) * (xs[i * dim + k] - xs[j * dim + k]);
            if (r2 < s2)
                brute.insert(j);
        }
        ASSERT_EQ(found, brute) << "particle " << i << " dim " << dim;
        pairs += brute.size();
    }
    EXPECT_GT(pairs, n); // the cloud is dense enough to have real neighbours
    cells_free(&g);
}

TEST(Neighbours, BruteForce2D) { check_search(2, 0.07, 1); }
TEST(Neighbours, BruteForce3D) { check_search(3, 0.13, 2); }
TEST(Neighbours, CellLargerThanHalfDomain) { check_search(3, 0.6, 3); }
// The slab axis (numbered slowest) may be any axis; the search must not depend on it.
TEST(Neighbours, SlabAxisX3D) { check_search(3, 0.13, 4, 0); }
TEST(Neighbours, SlabAxisY3D) { check_search(3, 0.13, 5, 1); }
TEST(Neighbours, SlabAxisX2D) { check_search(2, 0.07, 6, 0); }

TEST(Neighbours, OrderIndependentOfInputOrder)
{
    // The same particles given in two storage orders end in the same (cell, id) order.
    double lo[3] = {0, 0, 0}, hi[3] = {1, 1, 1};
    cells_grid g1, g2;
    ASSERT_TRUE(cells_setup(&g1, 3, lo, hi, 0.1));
    ASSERT_TRUE(cells_setup(&g2, 3, lo, hi, 0.1));
    Cloud c = make_cloud(3, 2000, 0, 1, 0.1, 9);
    std::vector<size_t> rev(c.id.size());
    for (size_t i = 0; i < rev.size(); i++)
        rev[i] = rev.size() - 1 - i;
    Cloud r{3, {}, {}};
    for (size_t i : rev) {
        r.id.push_back(c.id[i]);
        for (int k = 0; k < 3; k++)
            r.x.push_back(c.x[i * 3 + k]);
    }
    ASSERT_TRUE(cells_sort(&g1, c.x.data(), c.id.data(), c.id.size()));
    ASSERT_TRUE(cells_sort(&g2, r.x.data(), r.id.data(), r.id.size()));
    for (size_t i = 0; i < c.id.size(); i++)
        ASSERT_EQ(c.id[g1.perm[i]], r.id[g2.perm[i]]);
    cells_free(&g1);
    cells_free(&g2);
}

// The density loop of a real simulation against the brute-force sum of the same kernel.
// The jittered lattices push themselves apart violently: the scenes turn the blow-up
// checks off.
void check_density(const char *scene_text)
{
    sph_sim *sim;
    ASSERT_EQ(sph_sim_create(&sim), SPH_OK);
    ASSERT_EQ(sph_sim_load_scene_text(sim, scene_text, "density_test.yaml"), SPH_OK)
        << sph_sim_error(sim);
    sph_run_options o{};
    o.write_outputs = 0;
    ASSERT_EQ(sph_sim_init(sim, &o, nullptr), SPH_OK) << sph_sim_error(sim);
    for (int s = 0; s < 3; s++)
        ASSERT_EQ(sph_sim_step(sim), SPH_OK) << sph_sim_error(sim);
    ASSERT_EQ(rates_density_only(sim), SPH_OK);
    const int dim = sph_sim_dimension(sim);
    const size_t n = sph_sim_particle_count(sim);
    const double *x = (const double *)fields_data(&sim->reg, sim->f.pos);
    const double *m = (const double *)fields_data(&sim->reg, sim->f.mass);
    const double *rho = (const double *)fields_data(&sim->reg, sim->f.rho);
    double worst = 0;
    for (size_t i = 0; i < n; i++) {
        long double sum = 0;
        for (size_t j = 0; j < n; j++) {
            double r2 = 0;
            for (int k = 0; k < dim; k++)
                r2 += (x[i * dim + k] - x[j * dim + k]) * (x[i * dim + k] - x[j * dim + k]);
            sum += m[j] * kernel_w(&sim->model.kd, r2);
        }
        worst = std::max(worst, std::fabs((double)(rho[i] - sum)) / (double)sum);
    }
    EXPECT_LT(worst, 1e-12);
    sph_sim_destroy(sim);
}

TEST(Neighbours, DensityLoopMatchesBruteForce3D)
{
    check_density("scene: {name: dens3, dimension: 3}\n"
                  "domain: {lo: [0, 0, 0], hi: [0.5, 0.4, 0.4]}\n"
                  "fluid:\n  spacing: 0.04\n  jitter: 0.3\n  blocks:\n"
                  "    - {lo: [0, 0, 0], hi: [0.5, 0.4, 0.24]}\n"
                  "integrator: {name: euler, dt: 0.0005}\nrun: {end_time: 1}\n"
                  "checks: {speed_factor: 0, step_distance: 0}\n");
}

TEST(Neighbours, DensityLoopMatchesBruteForce2D)
{
    check_density("scene: {name: dens2, dimension: 2}\n"
                  "domain: {lo: [0, 0], hi: [1, 0.6]}\n"
                  "fluid:\n  spacing: 0.02\n  jitter: 0.3\n  blocks:\n"
                  "    - {lo: [0, 0], hi: [1, 0.3]}\n"
                  "kernel: {density: wendland_c2, h_factor: 1.3}\n"
                  "integrator: {name: euler, dt: 0.0002}\nrun: {end_time: 1}\n"
                  "checks: {speed_factor: 0, step_distance: 0}\n");
}

} // namespace

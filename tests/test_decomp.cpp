// The slab split of the load balancer: every rank gets at least the stencil's reach in
// layers, the bounds are ordered, and each rank's count is within what cell layers allow of
// the ideal N / P (a cut can miss its target by at most one layer's count at each end).
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <vector>

#include "particles/decomp.h"

namespace {

void check_split(const std::vector<int64_t> &hist, int P, int min_layers)
{
    std::vector<int> b(P + 1);
    ASSERT_EQ(decomp_split(hist.data(), (int)hist.size(), P, min_layers, b.data()), 1);
    ASSERT_EQ(b[0], 0);
    ASSERT_EQ(b[P], (int)hist.size());
    int64_t total = 0, hmax = 0;
    for (int64_t h : hist) {
        total += h;
        hmax = std::max(hmax, h);
    }
    for (int r = 0; r < P; r++) {
        ASSERT_GE(b[r + 1] - b[r], min_layers) << "rank " << r;
        int64_t c = 0;
        for (int l = b[r]; l < b[r + 1]; l++)
            c += hist[l];
        // A rank forced to its minimum width may hold more; otherwise the cut error bound.
        if (b[r + 1] - b[r] > min_layers)
            EXPECT_LE(std::llabs(c * P - total), 2 * hmax * P) << "rank " << r << " holds " << c;
    }
}

TEST(DecompSplit, UniformIsExact)
{
    std::vector<int64_t> h(40, 100);
    std::vector<int> b(5);
    ASSERT_EQ(decomp_split(h.data(), 40, 4, 2, b.data()), 1);
    EXPECT_EQ(b, (std::vector<int>{0, 10, 20, 30, 40}));
}

TEST(DecompSplit, DamBreakLikeFluidAtOneEnd)
{
    // All fluid in the first eighth of the layers, as in a dam break at its start.
    std::vector<int64_t> h(160, 0);
    for (int l = 0; l < 20; l++)
        h[l] = 1000;
    for (int P = 2; P <= 8; P++)
        check_split(h, P, 2);
}

TEST(DecompSplit, RandomHistograms)
{
    std::mt19937_64 rng(7);
    for (int t = 0; t < 200; t++) {
        int L = 8 + (int)(rng() % 200), P = 1 + (int)(rng() % std::min(8, L / 2));
        std::vector<int64_t> h(L);
        for (auto &x : h)
            x = (rng() % 3 == 0) ? 0 : (int64_t)(rng() % 500);
        check_split(h, P, 2);
    }
}

TEST(DecompSplit, TooFewLayersIsRefused)
{
    std::vector<int64_t> h(7, 1);
    std::vector<int> b(5);
    EXPECT_EQ(decomp_split(h.data(), 7, 4, 2, b.data()), 0);
    EXPECT_EQ(decomp_split(h.data(), 7, 3, 2, b.data()), 1);
}

} // namespace

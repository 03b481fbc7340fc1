// exact_sum (base/exact_sum.h): the one sum every log and check uses. Cancellation that a
// double sum loses, independence of the order, and the result against the definition
// (each value scaled by the power of two that puts the largest magnitude in [2^69, 2^70),
// truncated to 128 bits, summed as integers) written here with the compiler's own 128-bit
// conversion, over values on both sides of the 2^62 the library's conversion splits at.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>
#include <vector>

#include "base/exact_sum.h"

namespace {

double by_definition(const std::vector<double> &x)
{
    double amax = 0.0;
    for (double v : x)
        amax = std::max(amax, std::fabs(v));
    if (amax == 0.0)
        return 0.0;
    int e;
    std::frexp(amax, &e);
    const double up = std::ldexp(1.0, 70 - e);
    __int128 total = 0;
    for (double v : x)
        total += (__int128)(v * up);
    return (double)total / up;
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

TEST(ExactSum, KeepsWhatADoubleSumCancels)
{
    const std::vector<double> x = {1e16, 1.0, -1e16, 0.5};
    EXPECT_EQ((1e16 + 1.0) - 1e16 + 0.5, 0.5); // the double sum loses the 1
    EXPECT_EQ(exact_sum(x.data(), x.size()), 1.5);
}

TEST(ExactSum, MatchesTheDefinitionOnBothSidesOfTheSplit)
{
    std::mt19937_64 rng(12345);
    std::uniform_real_distribution<double> mant(0.5, 1.0);
    std::uniform_int_distribution<int> expo(-12, 0);
    for (int trial = 0; trial < 200; trial++) {
        std::vector<double> x(257);
        for (double &v : x) // magnitudes within 2^-12 of the largest: scaled, 2^57 .. 2^70
            v = std::ldexp(mant(rng), expo(rng)) * (rng() & 1 ? -1.0 : 1.0);
        x[trial % x.size()] = 1.0; // the largest: 2^69 after scaling
        x[(trial + 1) % x.size()] = std::ldexp(1.0, -7);   // exactly 2^62 after scaling
        x[(trial + 2) % x.size()] = -std::nextafter(std::ldexp(1.0, -7), 0.0); // just below
        const double got = exact_sum(x.data(), x.size());
        ASSERT_TRUE(same_bits(got, by_definition(x))) << "trial " << trial;
        std::shuffle(x.begin(), x.end(), rng);
        ASSERT_TRUE(same_bits(exact_sum(x.data(), x.size()), got)) << "order, trial " << trial;
    }
}

TEST(ExactSum, NonFiniteValuesAndZeros)
{
    const std::vector<double> z = {0.0, -0.0, 0.0};
    EXPECT_EQ(exact_sum(z.data(), z.size()), 0.0);
    const std::vector<double> inf = {1.0, INFINITY, 2.0};
    EXPECT_TRUE(std::isinf(exact_sum(inf.data(), inf.size())));
    const std::vector<double> nan = {1.0, NAN, INFINITY};
    EXPECT_TRUE(std::isnan(exact_sum(nan.data(), nan.size())));
}

} // namespace

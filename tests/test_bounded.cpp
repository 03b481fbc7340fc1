// The energy-bounded two-step Euler (docs/METHOD.md "The energy-bounded two-step Euler"): the
// energy quadratic, the alpha rules, and the hand-on scan in fixed point.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "integrators/bounded.h"

namespace {

// E^{t+1} evaluated directly from the state: v^{t+1} = u + alpha w, x^{t+1} = x + dt v^{t+1},
// so h^{t+1} = h + dt v^{t+1} . z_hat, E = m g h^{t+1} + 1/2 m |v^{t+1}|^2.
double direct_energy(int dim, double m, double g, const double *z, double height, double dt,
                     const double *u, const double *w, double alpha)
{
    double v[3], vv = 0, vz = 0;
    for (int k = 0; k < dim; k++) {
        v[k] = u[k] + alpha * w[k];
        vv += v[k] * v[k];
        vz += v[k] * z[k];
    }
    double h1 = height + dt * vz;
    return m * g * h1 + 0.5 * m * vv;
}

// One hand-built particle: gravity along -z, g = 10, dt = 0.1, m = 1, height 0.5, so
// E(alpha) = 1/2 |w|^2 alpha^2 + (u.w + w_z) alpha + 1/2 |u|^2 + 5 + u_z.
struct Particle {
    int dim;
    double m, g, z[3], height, dt, u[3], w[3];
};
Particle particle2d(double ux, double uy, double wx, double wy)
{
    return Particle{2, 1.0, 10.0, {0.0, 1.0, 0.0}, 0.5, 0.1, {ux, uy, 0.0}, {wx, wy, 0.0}};
}
bounded_quad quad_of(const Particle &p)
{
    return bounded_energy_quad(p.dim, p.m, p.g, p.z, p.height, p.dt, p.u, p.w);
}
double energy_of(const Particle &p, double alpha)
{
    return direct_energy(p.dim, p.m, p.g, p.z, p.height, p.dt, p.u, p.w, alpha);
}

TEST(BoundedAlpha, OneWhenAllowed)
{
    // u = (1, 0), w = (-0.5, 0): E(alpha) = 1/2 (1 - alpha/2)^2 + 5, E(1) = 5.125 exactly.
    Particle p = particle2d(1.0, 0.0, -0.5, 0.0);
    bounded_quad q = quad_of(p);
    ASSERT_DOUBLE_EQ(bounded_eval(q, 1.0), 5.125);
    for (double B : {5.125, 5.5, 100.0}) { // E(1) <= B, including equality
        bounded_case why = BOUNDED_ROOT;
        EXPECT_EQ(bounded_alpha(q, B, &why), 1.0) << B;
        EXPECT_EQ(why, BOUNDED_FREE) << B;
    }
    // Also when alpha = 1 lowers the energy below E(0) = 5.5 and B lies between them.
    EXPECT_EQ(bounded_alpha(q, 5.2, nullptr), 1.0);
}

TEST(BoundedAlpha, RootInsideTheUnitIntervalNearerToOne)
{
    // u = 0, w = (0, -2): qa = 2, qb = w_z = -2, qc = 5. With B = 4.625,
    // E - B = 2 alpha^2 - 2 alpha + 0.375 = 2 (alpha - 0.25)(alpha - 0.75); E(1) = 5 > B.
    // Both roots lie in [0, 1]; the one nearer 1 is 0.75.
    Particle p = particle2d(0.0, 0.0, 0.0, -2.0);
    bounded_quad q = quad_of(p);
    const double B = 4.625;
    ASSERT_GT(energy_of(p, 1.0), B);
    bounded_case why = BOUNDED_FREE;
    double alpha = bounded_alpha(q, B, &why);
    EXPECT_EQ(why, BOUNDED_ROOT);
    EXPECT_NEAR(alpha, 0.75, 1e-14);
    EXPECT_NEAR(energy_of(p, alpha), B, 1e-12 * B);
    EXPECT_NEAR(bounded_eval(q, alpha), B, 1e-12 * B);
}

TEST(BoundedAlpha, RootsOfOppositeSignTakeThePositiveOne)
{
    // 3D, u = (1, 0, 0), w = (0, 2, 0) orthogonal to u and z: qa = 2, qb = 0,
    // qc = 1/2 + 5 = 5.5. With B = 6, E - B = 2 (alpha^2 - 1/4): roots -0.5 and 0.5,
    // E(1) = 7.5 > B, the root nearer 1 is 0.5.
    Particle p{3, 1.0, 10.0, {0.0, 0.0, 1.0}, 0.5, 0.1, {1.0, 0.0, 0.0}, {0.0, 2.0, 0.0}};
    bounded_quad q = quad_of(p);
    const double B = 6.0;
    bounded_case why = BOUNDED_FREE;
    double alpha = bounded_alpha(q, B, &why);
    EXPECT_EQ(why, BOUNDED_ROOT);
    EXPECT_NEAR(alpha, 0.5, 1e-14);
    EXPECT_NEAR(energy_of(p, alpha), B, 1e-12 * B);
}

TEST(BoundedAlpha, NearestRootBelowZeroGivesZero)
{
    // u = (1, 0), w = (2, 0): qa = 2, qb = u.w = 2, qc = 5.5. With B = 5.125,
    // E - B = 2 alpha^2 + 2 alpha + 0.375 = 2 (alpha + 0.25)(alpha + 0.75): both roots are
    // negative, the nearer to 1 is -0.25 < 0, so alpha = 0 (the energy rises to 5.5).
    Particle p = particle2d(1.0, 0.0, 2.0, 0.0);
    bounded_quad q = quad_of(p);
    bounded_case why = BOUNDED_FREE;
    EXPECT_EQ(bounded_alpha(q, 5.125, &why), 0.0);
    EXPECT_EQ(why, BOUNDED_CLAMPED0);
}

TEST(BoundedAlpha, NearestRootAboveOneGivesOne)
{
    // u = (-3, 0), w = (2, 0): qa = 2, qb = -6, qc = 9.5. With B = 5.125,
    // E - B = 2 (alpha^2 - 3 alpha + 2.1875) = 2 (alpha - 1.25)(alpha - 1.75): E(1) = 5.5 > B,
    // both roots above 1, alpha clamps to 1 (also the minimiser of E on [0, 1]).
    Particle p = particle2d(-3.0, 0.0, 2.0, 0.0);
    bounded_quad q = quad_of(p);
    bounded_case why = BOUNDED_FREE;
    EXPECT_EQ(bounded_alpha(q, 5.125, &why), 1.0);
    EXPECT_EQ(why, BOUNDED_ABOVE1);
}

TEST(BoundedAlpha, NoRealRootTakesTheMinimiser)
{
    // w = (2, 0), qa = 2, qb = 2 u_x, vertex alpha* = -u_x / 2, minimum E* = qc - u_x^2 / 2
    // = 5 (qc = u_x^2 / 2 + 5). With B = 4.9 < 5 there is no real root of E = B, and
    // alpha = clamp(alpha*, 0, 1).
    struct Row {
        double ux, expected;
    } rows[] = {{-0.6, 0.3}, {-3.4, 1.0}, {0.8, 0.0}};
    for (const Row &row : rows) {
        Particle p = particle2d(row.ux, 0.0, 2.0, 0.0);
        bounded_quad q = quad_of(p);
        bounded_case why = BOUNDED_FREE;
        double alpha = bounded_alpha(q, 4.9, &why);
        EXPECT_EQ(why, BOUNDED_NOROOT) << row.ux;
        EXPECT_NEAR(alpha, row.expected, 1e-15) << row.ux;
    }
}

TEST(BoundedAlpha, NoInternalForceGivesOne)
{
    // w = 0: E does not depend on alpha (qa = qb = 0); alpha = 1 whatever the budget.
    Particle p = particle2d(1.0, -2.0, 0.0, 0.0);
    bounded_quad q = quad_of(p);
    EXPECT_EQ(q.qa, 0.0);
    EXPECT_EQ(q.qb, 0.0);
    for (double B : {0.0, 1.0, 1e6}) {
        bounded_case why = BOUNDED_ROOT;
        EXPECT_EQ(bounded_alpha(q, B, &why), 1.0) << B;
        EXPECT_EQ(why, BOUNDED_FREE) << B;
    }
    Particle p3{3, 2.0, 9.81, {0.0, 0.0, 1.0}, 1.0, 0.01, {0.3, 0.1, -2.0}, {0.0, 0.0, 0.0}};
    EXPECT_EQ(bounded_alpha(quad_of(p3), 0.0, nullptr), 1.0);
}

// Random particle states. Heights and step sizes keep h^{t+1} > 0, so every term of E is
// positive and a relative comparison is meaningful.
struct RandomParticle {
    std::mt19937_64 rng{20080101};
    double uni(double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); }
    Particle next(int dim)
    {
        Particle p{};
        p.dim = dim;
        p.m = std::exp(uni(std::log(1e-3), std::log(10.0)));
        p.g = uni(0.5, 20.0);
        double n = 0;
        for (int k = 0; k < dim; k++) {
            p.z[k] = uni(-1, 1);
            n += p.z[k] * p.z[k];
        }
        n = std::sqrt(n);
        for (int k = 0; k < dim; k++)
            p.z[k] /= n;
        p.height = uni(0.5, 3.0);
        p.dt = std::exp(uni(std::log(1e-4), std::log(0.05)));
        double ws = std::exp(uni(std::log(1e-3), std::log(10.0)));
        for (int k = 0; k < dim; k++) {
            p.u[k] = uni(-4, 4);
            p.w[k] = ws * uni(-1, 1);
        }
        return p;
    }
};

TEST(BoundedEnergyQuad, MatchesDirectEvaluation)
{
    RandomParticle gen;
    for (int dim : {2, 3})
        for (int trial = 0; trial < 2000; trial++) {
            Particle p = gen.next(dim);
            bounded_quad q = quad_of(p);
            EXPECT_GE(q.qa, 0.0);
            for (double alpha : {0.0, 0.25, 0.5, 1.0, gen.uni(0, 1)}) {
                double e = energy_of(p, alpha);
                ASSERT_GT(e, 0.0);
                EXPECT_NEAR(bounded_eval(q, alpha), e, 1e-12 * e)
                    << "dim=" << dim << " trial=" << trial << " alpha=" << alpha;
            }
        }
}

// Over [0, 1] the convex E has its minimum at clamp(-qb / 2qa, 0, 1).
double min_energy_on_unit(const Particle &p, const bounded_quad &q)
{
    double a = q.qa > 0 ? std::clamp(-q.qb / (2 * q.qa), 0.0, 1.0) : 1.0;
    return std::min({energy_of(p, a), energy_of(p, 0.0), energy_of(p, 1.0)});
}

TEST(BoundedAlpha, PropertyBudgetRespectedWhenFeasible)
{
    RandomParticle gen;
    int feasible = 0, infeasible = 0, counts[5] = {0, 0, 0, 0, 0};
    for (int dim : {2, 3})
        for (int trial = 0; trial < 20000; trial++) {
            Particle p = gen.next(dim);
            bounded_quad q = quad_of(p);
            double e0 = energy_of(p, 0.0), e1 = energy_of(p, 1.0);
            double lo = std::min(e0, e1), hi = std::max(e0, e1);
            // Budgets around the range E takes on [0, 1], so every rule is exercised.
            double B = gen.uni(lo - 0.3 * (hi - lo), hi + 0.1 * (hi - lo));
            if (B < 0)
                B = 0;
            bounded_case why = BOUNDED_FREE;
            double alpha = bounded_alpha(q, B, &why);
            ASSERT_GE(alpha, 0.0);
            ASSERT_LE(alpha, 1.0);
            counts[why]++;
            double ea = energy_of(p, alpha), emin = min_energy_on_unit(p, q);
            if (emin <= B) {
                feasible++;
                EXPECT_LE(ea, B * (1 + 1e-12) + 1e-300)
                    << "dim=" << dim << " trial=" << trial << " case=" << why;
                if (e1 <= B) {
                    EXPECT_EQ(alpha, 1.0);
                } else {
                    // The largest feasible alpha: E(alpha) = B, on E's rising side.
                    EXPECT_NEAR(ea, B, 1e-11 * B) << "dim=" << dim << " trial=" << trial;
                    EXPECT_GE(alpha, -q.qb / (2 * q.qa) - 1e-6) << "dim=" << dim << " trial=" << trial;
                }
            } else {
                // No alpha keeps E <= B: every rule (root below 0, root above 1, no root)
                // then lands on the minimiser of E over [0, 1].
                infeasible++;
                EXPECT_LE(ea, emin * (1 + 1e-12)) << "dim=" << dim << " trial=" << trial << " case=" << why;
            }
        }
    EXPECT_GT(feasible, 1000);
    EXPECT_GT(infeasible, 1000);
    for (int c = 0; c < 5; c++)
        EXPECT_GT(counts[c], 10) << "case " << c << " never exercised";
}

// ---- The hand-on scan -------------------------------------------------------------------

std::vector<int64_t> random_d(size_t n, uint64_t seed, int64_t neg, int64_t pos)
{
    std::mt19937_64 rng(seed);
    std::uniform_int_distribution<int64_t> dist(-neg, pos);
    std::vector<int64_t> d(n);
    for (auto &x : d)
        x = dist(rng);
    return d;
}

void set_threads(int t)
{
#ifdef _OPENMP
    omp_set_num_threads(t);
#else
    (void)t;
#endif
}

TEST(BoundedScan, ParallelEqualsSerial)
{
#ifdef _OPENMP
    const int saved = omp_get_max_threads();
#endif
    const size_t sizes[] = {0, 1, 4095, 4096, 100003};
    // (neg, pos) ranges: balanced, mostly draining (carry often clamps at 0), mostly growing.
    const int64_t ranges[][2] = {{1000000, 1000000}, {1000000000, 300000000}, {1000, 100000}};
    for (int threads : {1, 2, 4}) {
        set_threads(threads);
        for (size_t n : sizes)
            for (const auto &rg : ranges)
                for (int64_t carry0 : {INT64_C(0), INT64_C(12345), INT64_C(5000000000)}) {
                    std::vector<int64_t> d = random_d(n, 7 + n + (uint64_t)rg[0], rg[0], rg[1]);
                    std::vector<int64_t> cs(n, -1), cp(n, -2);
                    int64_t ls = bounded_scan_serial(d.data(), cs.data(), n, carry0);
                    int64_t lp = bounded_scan(d.data(), cp.data(), n, carry0);
                    EXPECT_EQ(lp, ls) << "threads=" << threads << " n=" << n << " carry0=" << carry0;
                    EXPECT_TRUE(cp == cs) << "threads=" << threads << " n=" << n << " carry0=" << carry0;
                    if (n == 0) {
                        EXPECT_EQ(ls, carry0);
                    }
                }
    }
#ifdef _OPENMP
    omp_set_num_threads(saved);
#endif
}

TEST(BoundedScan, SerialMatchesDefinition)
{
    // c_{-1} = carry0, carry_in[i] = c_{i-1}, c_i = max(0, c_{i-1} + d_i), computed in
    // long double (64-bit significand: exact for these integers).
    for (size_t n : {size_t(1), size_t(17), size_t(4096), size_t(100003)}) {
        std::vector<int64_t> d = random_d(n, 99 + n, 5000000, 4000000);
        std::vector<int64_t> c(n);
        int64_t last = bounded_scan_serial(d.data(), c.data(), n, 777);
        long double ref = 777.0L;
        int clamped = 0;
        for (size_t i = 0; i < n; i++) {
            ASSERT_EQ((long double)c[i], ref) << "i=" << i;
            ASSERT_GE(c[i], 0);
            ref = std::max(0.0L, ref + (long double)d[i]);
            clamped += ref == 0.0L;
        }
        EXPECT_EQ((long double)last, ref);
        if (n > 1000) {
            EXPECT_GT(clamped, 0); // the max(0, .) branch was taken
        }
    }
}

TEST(BoundedScan, FixedPointFollowsTheEnergyDefinition)
{
    // Energies d_i = E_i^t - E_i(1) in joules, the scan run on their fixed-point values and
    // the definition run in double on the joules: they differ by at most the rounding to
    // the quantum, half a quantum per element.
    const double e_ref = 3.0;
    bounded_scan_scale s = bounded_scale_for(e_ref);
    std::mt19937_64 rng(4242);
    std::uniform_real_distribution<double> dist(-0.6 * e_ref, 0.5 * e_ref);
    const size_t n = 100003;
    std::vector<double> dj(n);
    std::vector<int64_t> d(n), c(n);
    for (size_t i = 0; i < n; i++) {
        dj[i] = dist(rng);
        d[i] = bounded_to_fixed(s, dj[i]);
    }
#ifdef _OPENMP
    const int saved = omp_get_max_threads();
#endif
    set_threads(4);
    int64_t last = bounded_scan(d.data(), c.data(), n, 0);
#ifdef _OPENMP
    omp_set_num_threads(saved);
#endif
    double ref = 0.0;
    int positive = 0;
    for (size_t i = 0; i < n; i++) {
        double got = bounded_from_fixed(s, c[i]);
        ASSERT_NEAR(got, ref, (double)(i + 1) * s.quantum + 1e-13 * std::fabs(ref)) << "i=" << i;
        ref = std::max(0.0, ref + dj[i]);
        positive += ref > 0;
    }
    EXPECT_NEAR(bounded_from_fixed(s, last), ref, (double)(n + 1) * s.quantum + 1e-13 * ref);
    EXPECT_GT(positive, 100);
}

TEST(BoundedScan, OperatorCompositionIsAssociative)
{
    std::mt19937_64 rng(31337);
    std::uniform_int_distribution<int64_t> dist(-(INT64_C(1) << 40), INT64_C(1) << 40);
    for (int trial = 0; trial < 100000; trial++) {
        bounded_op f{dist(rng), dist(rng)}, g{dist(rng), dist(rng)}, h{dist(rng), dist(rng)};
        bounded_op l = bounded_op_then(bounded_op_then(f, g), h);
        bounded_op r = bounded_op_then(f, bounded_op_then(g, h));
        ASSERT_EQ(l.a, r.a) << trial;
        ASSERT_EQ(l.b, r.b) << trial;
        // then(f, g) means "f first, then g": apply(then(f, g), c) = g(f(c)).
        int64_t c = dist(rng);
        ASSERT_EQ(bounded_op_apply(bounded_op_then(f, g), c),
                  bounded_op_apply(g, bounded_op_apply(f, c)))
            << trial;
        int64_t direct = std::max(h.a, std::max(g.a, std::max(f.a, c + f.b) + g.b) + h.b);
        ASSERT_EQ(bounded_op_apply(l, c), direct) << trial;
    }
}

TEST(BoundedScan, SegmentOperatorReproducesTheScan)
{
    std::vector<int64_t> d = random_d(5000, 5, 100000, 90000);
    for (size_t split : {size_t(0), size_t(1), size_t(2500), size_t(4999), size_t(5000)}) {
        bounded_op f1 = bounded_op_segment(d.data(), split);
        bounded_op f2 = bounded_op_segment(d.data() + split, d.size() - split);
        bounded_op f = bounded_op_then(f1, f2);
        for (int64_t c0 : {INT64_C(0), INT64_C(1), INT64_C(123456789)}) {
            std::vector<int64_t> tmp(d.size());
            int64_t expect = bounded_scan_serial(d.data(), tmp.data(), d.size(), c0);
            EXPECT_EQ(bounded_op_apply(f, c0), expect) << "split=" << split << " c0=" << c0;
            EXPECT_EQ(bounded_op_apply(f2, bounded_op_apply(f1, c0)), expect)
                << "split=" << split << " c0=" << c0;
        }
    }
    // The empty segment is the identity on carries (which are >= 0).
    bounded_op id = bounded_op_segment(d.data(), 0);
    for (int64_t c : {INT64_C(0), INT64_C(42), INT64_C(1) << 50})
        EXPECT_EQ(bounded_op_apply(id, c), c);
}

TEST(BoundedFixed, RoundTripWithinOneQuantum)
{
    std::mt19937_64 rng(2718);
    for (double e_ref : {1.0, 3.0, 1e-7, 2.5e4, -8.0}) {
        bounded_scan_scale s = bounded_scale_for(e_ref);
        // 2^31 units span |e_ref| (bounded.h).
        EXPECT_DOUBLE_EQ(std::ldexp(s.quantum, 31), std::fabs(e_ref));
        std::uniform_real_distribution<double> dist(-1000 * std::fabs(e_ref), 1000 * std::fabs(e_ref));
        for (int i = 0; i < 100000; i++) {
            double x = dist(rng);
            int64_t v = bounded_to_fixed(s, x);
            ASSERT_LE(std::fabs(bounded_from_fixed(s, v) - x), s.quantum) << "e_ref=" << e_ref << " x=" << x;
        }
        EXPECT_EQ(bounded_to_fixed(s, 0.0), 0);
        EXPECT_EQ(bounded_to_fixed(s, 5 * s.quantum), 5);
        EXPECT_EQ(bounded_to_fixed(s, -7 * s.quantum), -7);
        EXPECT_EQ(bounded_from_fixed(s, 1), s.quantum);
    }
    for (double bad : {0.0, (double)NAN, (double)INFINITY}) {
        bounded_scan_scale s = bounded_scale_for(bad);
        EXPECT_TRUE(std::isfinite(s.quantum) && s.quantum > 0) << bad;
    }
}

} // namespace

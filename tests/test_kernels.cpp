// Kernels (docs/METHOD.md "Kernels"): unit integral, derivative and laplacian against finite
// differences of W, compact support, and the closed-form constants.
#include <gtest/gtest.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>

#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "physics/kernels.h"

namespace {

const double kPi = 3.14159265358979323846;

struct KernelCase {
    kernel_kind kind;
    const char *name;
    double support_over_h; // kappa
};

const KernelCase kKernels[] = {
    {KERNEL_POLY6, "poly6", 1.0},   {KERNEL_SPIKY, "spiky", 1.0},
    {KERNEL_VISCOSITY, "viscosity", 1.0}, {KERNEL_LUCY, "lucy", 1.0},
    {KERNEL_CUBIC, "cubic_spline", 2.0},  {KERNEL_WENDLAND, "wendland_c2", 2.0},
};
const int kDims[] = {2, 3};
const double kHs[] = {0.01, 0.37, 1.0, 2.5};

std::string label(const KernelCase &kc, int dim, double h)
{
    return std::string(kc.name) + " dim=" + std::to_string(dim) + " h=" + std::to_string(h);
}

kernel_t make_kernel(kernel_kind kind, int dim, double h)
{
    kernel_t k;
    EXPECT_EQ(kernel_setup(&k, kind, dim, h), 1);
    return k;
}

double W(const kernel_t &k, double r) { return kernel_w(&k, r * r); }

// Adaptive quadrature of f over [a, b] (QAGS: handles the integrable endpoint singularity
// of the viscosity kernel). Relative target far below the 1e-6 the tests ask for.
double integrate(const std::function<double(double)> &f, double a, double b)
{
    gsl_set_error_handler_off();
    gsl_integration_workspace *ws = gsl_integration_workspace_alloc(2000);
    gsl_function F;
    F.function = [](double x, void *p) { return (*static_cast<std::function<double(double)> *>(p))(x); };
    F.params = const_cast<std::function<double(double)> *>(&f);
    double result = 0, abserr = 0;
    int status = gsl_integration_qags(&F, a, b, 0.0, 1e-11, 2000, ws, &result, &abserr);
    gsl_integration_workspace_free(ws);
    EXPECT_EQ(status, GSL_SUCCESS) << gsl_strerror(status);
    return result;
}

// Integral over the support of f(r) dV, dV = 2 pi r dr (2D) or 4 pi r^2 dr (3D). The cubic
// spline's knot at r = h is a break point of the integration.
double radial_integral(const kernel_t &k, const std::function<double(double)> &f)
{
    auto g = [&](double r) {
        double shell = k.dim == 2 ? 2.0 * kPi * r : 4.0 * kPi * r * r;
        return shell * f(r);
    };
    if (k.kind == KERNEL_CUBIC)
        return integrate(g, 0.0, k.h) + integrate(g, k.h, k.support);
    return integrate(g, 0.0, k.support);
}

// Five-point central differences of W (truncation O((s/r)^4) for the viscosity kernel's
// 1/r term, O((s/h)^4) otherwise, so s = 1e-3 min(r, h) leaves ~1e-12).
double fd_dwdr(const kernel_t &k, double r)
{
    double s = 1e-3 * std::fmin(r, k.h);
    return (-W(k, r + 2 * s) + 8 * W(k, r + s) - 8 * W(k, r - s) + W(k, r - 2 * s)) / (12 * s);
}
double fd_d2wdr2(const kernel_t &k, double r)
{
    double s = 1e-3 * std::fmin(r, k.h);
    return (-W(k, r + 2 * s) + 16 * W(k, r + s) - 30 * W(k, r) + 16 * W(k, r - s) -
            W(k, r - 2 * s)) /
           (12 * s * s);
}
double fd_lap(const kernel_t &k, double r) { return fd_d2wdr2(k, r) + (k.dim - 1) * fd_dwdr(k, r) / r; }
// 3D laplacian of a radial function in the form (r W)'' / r, the same quantity as
// W'' + 2 W'/r without its cancellation: for the viscosity kernel r W is a polynomial while
// W'' and 2W'/r are each ~ 1/r^3 and cancel to a linear function. The stencil is exact for
// quartics, so a wider step (less rounding) costs no truncation for that kernel.
double fd_lap3_rw(const kernel_t &k, double r)
{
    double s = 1e-2 * std::fmin(r, k.h);
    auto g = [&](double x) { return x * W(k, x); };
    return (-g(r + 2 * s) + 16 * g(r + s) - 30 * g(r) + 16 * g(r - s) - g(r - 2 * s)) /
           (12 * s * s) / r;
}

// Sample radii strictly inside the support, away from r = 0, from the support edge and
// (cubic spline) from the knot r = h, where W'' jumps.
std::vector<double> interior_radii(const kernel_t &k)
{
    std::vector<double> rs;
    for (int i = 1; i < 40; i++) {
        double r = k.support * (0.025 * i);
        if (r < 0.05 * k.h || r > k.support - 0.05 * k.h)
            continue;
        if (k.kind == KERNEL_CUBIC && std::fabs(r - k.h) < 0.05 * k.h)
            continue;
        rs.push_back(r);
    }
    return rs;
}

TEST(Kernels, SetupRejectsBadArguments)
{
    kernel_t k;
    EXPECT_EQ(kernel_setup(&k, KERNEL_POLY6, 1, 1.0), 0);
    EXPECT_EQ(kernel_setup(&k, KERNEL_POLY6, 4, 1.0), 0);
    EXPECT_EQ(kernel_setup(&k, KERNEL_POLY6, 3, 0.0), 0);
    EXPECT_EQ(kernel_setup(&k, KERNEL_POLY6, 3, -1.0), 0);
    EXPECT_EQ(kernel_setup(&k, KERNEL_POLY6, 3, NAN), 0);
    EXPECT_EQ(kernel_setup(&k, KERNEL_COUNT, 3, 1.0), 0);
}

TEST(Kernels, UnitIntegral)
{
    for (const auto &kc : kKernels)
        for (int dim : kDims)
            for (double h : kHs) {
                kernel_t k = make_kernel(kc.kind, dim, h);
                double I = radial_integral(k, [&](double r) { return W(k, r); });
                EXPECT_NEAR(I, 1.0, 1e-6) << label(kc, dim, h);
            }
}

TEST(Kernels, DerivativeMatchesFiniteDifference)
{
    for (const auto &kc : kKernels)
        for (int dim : kDims)
            for (double h : kHs) {
                kernel_t k = make_kernel(kc.kind, dim, h);
                for (double r : interior_radii(k)) {
                    double an = kernel_dwdr(&k, r), fd = fd_dwdr(k, r);
                    EXPECT_NEAR(an, fd, 1e-6 * std::fabs(fd))
                        << label(kc, dim, h) << " r/h=" << r / h;
                }
            }
}

TEST(Kernels, CompactSupport)
{
    for (const auto &kc : kKernels)
        for (int dim : kDims)
            for (double h : kHs) {
                kernel_t k = make_kernel(kc.kind, dim, h);
                std::string L = label(kc, dim, h);
                EXPECT_DOUBLE_EQ(k.support, kc.support_over_h * h) << L;
                EXPECT_DOUBLE_EQ(k.support2, k.support * k.support) << L;
                for (double f : {1.0, 1.0 + 1e-12, 1.001, 1.5, 3.0, 100.0}) {
                    double r = k.support * f;
                    EXPECT_EQ(kernel_w(&k, r * r), 0.0) << L << " r/support=" << f;
                    EXPECT_EQ(kernel_dwdr(&k, r), 0.0) << L << " r/support=" << f;
                    EXPECT_EQ(kernel_lap(&k, r), 0.0) << L << " r/support=" << f;
                }
                // W is continuous at the edge: it tends to 0 from inside.
                double wmid = W(k, 0.5 * k.support);
                EXPECT_GT(wmid, 0.0) << L;
                EXPECT_LT(std::fabs(W(k, k.support * (1 - 1e-6))), 1e-9 * wmid) << L;
                for (int i = 1; i < 1000; i++) {
                    double r = k.support * i / 1000.0;
                    double w = W(k, r);
                    if (kc.kind == KERNEL_VISCOSITY) {
                        EXPECT_GT(w, 0.0) << L << " r/h=" << r / h;
                    } else {
                        EXPECT_GE(w, 0.0) << L << " r/h=" << r / h;
                    }
                }
                if (kc.kind != KERNEL_VISCOSITY) {
                    EXPECT_GT(W(k, 0.0), 0.0) << L;
                }
            }
}

TEST(Kernels, LaplacianMatchesFiniteDifference)
{
    for (const auto &kc : kKernels) {
        if (kc.kind == KERNEL_VISCOSITY)
            continue;
        for (int dim : kDims)
            for (double h : kHs) {
                kernel_t k = make_kernel(kc.kind, dim, h);
                std::vector<double> rs = interior_radii(k);
                // The laplacian crosses zero inside the support: scale the tolerance by
                // its magnitude at the point plus a small fraction of its largest value.
                double lmax = 0;
                for (double r : rs)
                    lmax = std::fmax(lmax, std::fabs(fd_lap(k, r)));
                for (double r : rs) {
                    double an = kernel_lap(&k, r), fd = fd_lap(k, r);
                    EXPECT_NEAR(an, fd, 1e-6 * std::fabs(fd) + 1e-8 * lmax)
                        << label(kc, dim, h) << " r/h=" << r / h;
                }
            }
    }
}

// 3D: Müller's laplacian 45/(pi h^6)(h - r) is the exact laplacian of W away from 0.
TEST(Kernels, ViscosityLaplacian3D)
{
    for (double h : kHs) {
        kernel_t k = make_kernel(KERNEL_VISCOSITY, 3, h);
        for (double r : interior_radii(k)) {
            double an = kernel_lap(&k, r);
            double closed = 45.0 / (kPi * std::pow(h, 6)) * (h - r);
            EXPECT_NEAR(an, closed, 1e-12 * std::fabs(closed)) << "h=" << h << " r/h=" << r / h;
            double fd = fd_lap3_rw(k, r);
            EXPECT_NEAR(an, fd, 1e-6 * std::fabs(fd)) << "h=" << h << " r/h=" << r / h;
            if (r >= 0.3 * h) { // where W'' + 2W'/r by differences is well conditioned
                double fd2 = fd_lap(k, r);
                EXPECT_NEAR(an, fd2, 1e-6 * std::fabs(fd2)) << "h=" << h << " r/h=" << r / h;
            }
        }
    }
}

// 2D: the linear form 40/(pi h^5)(h - r), positive inside.
TEST(Kernels, ViscosityLaplacian2DLinearForm)
{
    for (double h : kHs) {
        kernel_t k = make_kernel(KERNEL_VISCOSITY, 2, h);
        for (int i = 1; i < 1000; i++) {
            double r = h * i / 1000.0;
            double an = kernel_lap(&k, r);
            double closed = 40.0 / (kPi * std::pow(h, 5)) * (h - r);
            EXPECT_NEAR(an, closed, 1e-12 * std::fabs(closed)) << "h=" << h << " r/h=" << r / h;
            EXPECT_GT(an, 0.0) << "h=" << h << " r/h=" << r / h;
        }
    }
}

// The defining property of kernels.h: integral of r^2 lapW dV over the support = 2 dim,
// which makes sum_j m_j/rho_j (v_j - v_i) lapW a consistent estimate of lap v. It is the
// second-moment identity int r^2 lap W dV = 2 dim int W dV for a smooth unit kernel.
TEST(Kernels, ViscosityLaplacianSecondMoment)
{
    for (int dim : kDims)
        for (double h : kHs) {
            kernel_t k = make_kernel(KERNEL_VISCOSITY, dim, h);
            double I = radial_integral(k, [&](double r) { return r * r * kernel_lap(&k, r); });
            EXPECT_NEAR(I, 2.0 * dim, 1e-6 * 2.0 * dim) << "dim=" << dim << " h=" << h;
            for (int i = 1; i < 200; i++)
                EXPECT_GT(kernel_lap(&k, h * i / 200.0), 0.0) << "dim=" << dim << " h=" << h;
        }
}

// The same identity holds for the other kernels with their exact laplacian (Green's identity
// on the support; W and W' vanish at its edge, and the terms at r -> 0 vanish even for the
// spiky kernel's cusp): a check of kernel_lap independent of finite differences.
TEST(Kernels, SmoothKernelsLaplacianSecondMoment)
{
    for (const auto &kc : kKernels) {
        if (kc.kind == KERNEL_VISCOSITY)
            continue;
        for (int dim : kDims)
            for (double h : kHs) {
                kernel_t k = make_kernel(kc.kind, dim, h);
                double I = radial_integral(k, [&](double r) { return r * r * kernel_lap(&k, r); });
                EXPECT_NEAR(I, 2.0 * dim, 1e-6 * 2.0 * dim) << label(kc, dim, h);
            }
    }
}

TEST(Kernels, Poly6Constants)
{
    for (double h : kHs) {
        kernel_t k2 = make_kernel(KERNEL_POLY6, 2, h);
        kernel_t k3 = make_kernel(KERNEL_POLY6, 3, h);
        // W(0) = C h^6.
        double c2 = 4.0 / (kPi * std::pow(h, 8)), c3 = 315.0 / (64.0 * kPi * std::pow(h, 9));
        EXPECT_NEAR(kernel_w(&k2, 0.0), c2 * std::pow(h, 6), 1e-13 * c2 * std::pow(h, 6)) << h;
        EXPECT_NEAR(kernel_w(&k3, 0.0), c3 * std::pow(h, 6), 1e-13 * c3 * std::pow(h, 6)) << h;
        // And the shape C (h^2 - r^2)^3 at an interior point.
        double r = 0.3 * h, d = h * h - r * r;
        EXPECT_NEAR(kernel_w(&k3, r * r), c3 * d * d * d, 1e-12 * c3 * d * d * d) << h;
    }
}

// Spot checks of the other closed forms of docs/METHOD.md at one interior point.
TEST(Kernels, ClosedFormsOfMethod)
{
    const double h = 0.8, r = 0.35 * h, R = r / h;
    struct Row {
        kernel_kind kind;
        int dim;
        double expected;
    };
    const double spiky3 = 15.0 / (kPi * std::pow(h, 6)), spiky2 = 10.0 / (kPi * std::pow(h, 5));
    const double visc3 = 15.0 / (2.0 * kPi * std::pow(h, 3));
    const double vshape = -R * R * R / 2.0 + R * R + 1.0 / (2.0 * R) - 1.0;
    const double lshape = (1 + 3 * R) * std::pow(1 - R, 3);
    const double cshape = 2.0 / 3.0 - R * R + R * R * R / 2.0;
    const double R2 = 1.6, cshape2 = std::pow(2 - R2, 3) / 6.0;
    Row rows[] = {
        {KERNEL_SPIKY, 3, spiky3 * std::pow(h - r, 3)},
        {KERNEL_SPIKY, 2, spiky2 * std::pow(h - r, 3)},
        {KERNEL_VISCOSITY, 3, visc3 * vshape},
        {KERNEL_LUCY, 2, 5.0 / (kPi * h * h) * lshape},
        {KERNEL_LUCY, 3, 105.0 / (16.0 * kPi * h * h * h) * lshape},
        {KERNEL_CUBIC, 2, 15.0 / (7.0 * kPi * h * h) * cshape},
        {KERNEL_CUBIC, 3, 3.0 / (2.0 * kPi * h * h * h) * cshape},
    };
    for (const Row &row : rows) {
        kernel_t k = make_kernel(row.kind, row.dim, h);
        EXPECT_NEAR(W(k, r), row.expected, 1e-12 * row.expected) << row.kind << " " << row.dim;
    }
    kernel_t kc = make_kernel(KERNEL_CUBIC, 3, h);
    double e = 3.0 / (2.0 * kPi * h * h * h) * cshape2;
    EXPECT_NEAR(W(kc, R2 * h), e, 1e-12 * e);
    // Spiky gradient magnitude -3 C (h - r)^2.
    kernel_t ks = make_kernel(KERNEL_SPIKY, 3, h);
    double g = -3.0 * spiky3 * (h - r) * (h - r);
    EXPECT_NEAR(kernel_dwdr(&ks, r), g, 1e-12 * std::fabs(g));
}

} // namespace

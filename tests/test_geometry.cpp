// Shapes and STL geometry (geometry/shape.h, scene/shapes.c): inside and signed distance of
// every primitive against analytic values, lattice volumes against analytic volumes, an STL
// box (ASCII and binary) against the equal box, the closure check, CSG identities, the mesh
// distance against brute force, and in runs: a particle thrown at a solid sphere, fluid
// never inside a solid, a solid's wall particles against a brute-force count, the initial
// velocity of a rotating and a sheared block, thread-count and restart bit-identity.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include "geometry/shape.h"
#include "model.h"
#include "state.h"
#include "test_sim.h"
#include "test_util.h"

using namespace sphtest;

namespace {

const double kPi = 3.14159265358979323846;

// A set of n shapes (freed on scope exit).
struct Set {
    geom_set *g;
    Set(int dim, int n) : g(geom_set_new(dim, n)) {}
    ~Set() { geom_set_free(g); }
    geom_shape &operator[](int i) { return g->shapes[i]; }
};

void set_box(geom_shape &s, const double *lo, const double *hi)
{
    s.kind = GEOM_BOX;
    std::memcpy(s.a, lo, sizeof s.a);
    std::memcpy(s.b, hi, sizeof s.b);
}

void set_sphere(geom_shape &s, double cx, double cy, double cz, double r)
{
    s.kind = GEOM_SPHERE;
    s.a[0] = cx, s.a[1] = cy, s.a[2] = cz;
    s.r = r;
}

// Lattice points x = lo + (i + 1/2) sp of a box [lo, hi] (dim components) inside shape s.
long lattice_inside(const geom_set *g, int s, const double *lo, const double *hi, double sp,
                    std::vector<char> *mask = nullptr)
{
    long n[3] = {1, 1, 1}, cnt = 0;
    for (int k = 0; k < g->dim; k++)
        n[k] = (long)std::floor((hi[k] - lo[k]) / sp + 1e-9);
    for (long iz = 0; iz < n[2]; iz++)
        for (long iy = 0; iy < n[1]; iy++)
            for (long ix = 0; ix < n[0]; ix++) {
                double x[3] = {lo[0] + (ix + 0.5) * sp, lo[1] + (iy + 0.5) * sp,
                               g->dim == 3 ? lo[2] + (iz + 0.5) * sp : 0.0};
                int in = geom_inside(g, s, x);
                cnt += in;
                if (mask)
                    mask->push_back((char)in);
            }
    return cnt;
}

// ---- primitives ------------------------------------------------------------------------

TEST(Geometry, BoxInsideDistanceNormal)
{
    Set s(3, 1);
    const double lo[3] = {0, 0, 0}, hi[3] = {1, 2, 3};
    set_box(s[0], lo, hi);
    double p[3], n[3];
    // inside, nearest the face x = 1 (0.2 away; the others are further)
    const double a[3] = {0.8, 1.0, 1.5};
    EXPECT_TRUE(geom_inside(s.g, 0, a));
    EXPECT_DOUBLE_EQ(geom_distance(s.g, 0, a, p, n), -0.2);
    EXPECT_DOUBLE_EQ(p[0], 1.0);
    EXPECT_DOUBLE_EQ(p[1], 1.0);
    EXPECT_EQ(n[0], 1.0);
    EXPECT_EQ(n[1], 0.0);
    // outside past an edge: distance to the edge (x = 1, y = 2) is sqrt(0.3^2 + 0.4^2)
    const double b[3] = {1.3, 2.4, 1.0};
    EXPECT_FALSE(geom_inside(s.g, 0, b));
    EXPECT_NEAR(geom_distance(s.g, 0, b, p, n), 0.5, 1e-15);
    EXPECT_NEAR(n[0], 0.6, 1e-15);
    EXPECT_NEAR(n[1], 0.8, 1e-15);
    EXPECT_DOUBLE_EQ(p[2], 1.0);
    // outside below one face
    const double c[3] = {0.5, 1.0, -0.25};
    EXPECT_DOUBLE_EQ(geom_distance(s.g, 0, c, p, n), 0.25);
    EXPECT_EQ(n[2], -1.0);
}

TEST(Geometry, SphereAndDisc)
{
    Set s(3, 1);
    set_sphere(s[0], 1, 2, 3, 0.5);
    double p[3], n[3];
    const double x[3] = {1.3, 2.4, 3.0}; // 0.5 from the centre: on the surface
    EXPECT_TRUE(geom_inside(s.g, 0, x));
    EXPECT_NEAR(geom_distance(s.g, 0, x, p, n), 0.0, 1e-15);
    const double y[3] = {1.0, 2.0, 4.0};
    EXPECT_FALSE(geom_inside(s.g, 0, y));
    EXPECT_DOUBLE_EQ(geom_distance(s.g, 0, y, p, n), 0.5);
    EXPECT_DOUBLE_EQ(p[2], 3.5);
    EXPECT_EQ(n[2], 1.0);
    const double z[3] = {1.0, 2.1, 3.0};
    EXPECT_NEAR(geom_distance(s.g, 0, z, p, n), -0.4, 1e-15);
    EXPECT_NEAR(p[1], 2.5, 1e-15);
    // In 2D the same shape is a disc: the third component plays no part.
    Set d(2, 1);
    set_sphere(d[0], 0, 0, 0, 1);
    const double q[3] = {0.6, 0.8, 123.0};
    EXPECT_NEAR(geom_distance(d.g, 0, q, p, n), 0.0, 1e-15);
    const double r[3] = {3.0, 4.0, -7.0};
    EXPECT_DOUBLE_EQ(geom_distance(d.g, 0, r, p, n), 4.0);
    EXPECT_DOUBLE_EQ(n[0], 0.6);
}

TEST(Geometry, CylinderSideCapsAndRim)
{
    Set s(3, 1);
    geom_shape &c = s[0];
    c.kind = GEOM_CYLINDER;
    c.a[0] = c.a[1] = c.a[2] = 0.0;
    const double ax[3] = {1 / std::sqrt(2.0), 1 / std::sqrt(2.0), 0.0}; // along x = y
    std::memcpy(c.b, ax, sizeof c.b);
    c.r = 1.0;
    c.half = 2.0;
    double p[3], n[3];
    // along the axis 1.5 from the centre, 0.5 off it (along z): inside, 0.5 from the side
    const double x[3] = {1.5 * ax[0], 1.5 * ax[1], 0.5};
    EXPECT_TRUE(geom_inside(s.g, 0, x));
    EXPECT_NEAR(geom_distance(s.g, 0, x, p, n), -0.5, 1e-14);
    EXPECT_NEAR(n[2], 1.0, 1e-14);
    // 1.9 along the axis on it: 0.1 from the cap
    const double y[3] = {1.9 * ax[0], 1.9 * ax[1], 0.0};
    EXPECT_NEAR(geom_distance(s.g, 0, y, p, n), -0.1, 1e-14);
    EXPECT_NEAR(n[0], ax[0], 1e-14);
    // beyond the cap and the side: distance to the rim circle sqrt(0.3^2 + 0.4^2)
    const double z[3] = {2.3 * ax[0], 2.3 * ax[1], 1.4};
    EXPECT_FALSE(geom_inside(s.g, 0, z));
    EXPECT_NEAR(geom_distance(s.g, 0, z, p, n), 0.5, 1e-14);
    EXPECT_NEAR(p[2], 1.0, 1e-14);
    // beside the side, within the length: radial distance
    const double w[3] = {0.0, 0.0, 3.0};
    EXPECT_NEAR(geom_distance(s.g, 0, w, p, n), 2.0, 1e-14);
}

TEST(Geometry, HalfSpace)
{
    Set s(3, 1);
    geom_shape &h = s[0];
    h.kind = GEOM_HALFSPACE;
    h.a[0] = 0, h.a[1] = 0, h.a[2] = 1;
    h.b[0] = 0, h.b[1] = 0.6, h.b[2] = 0.8;
    double p[3], n[3];
    const double x[3] = {5, 0, 0}; // (x - a) . n = -0.8
    EXPECT_TRUE(geom_inside(s.g, 0, x));
    EXPECT_NEAR(geom_distance(s.g, 0, x, p, n), -0.8, 1e-15);
    EXPECT_NEAR(p[1], 0.48, 1e-15);
    EXPECT_NEAR(p[2], 0.64, 1e-15);
    const double y[3] = {0, 1, 1};
    EXPECT_FALSE(geom_inside(s.g, 0, y));
}

// ---- volumes ---------------------------------------------------------------------------

TEST(Geometry, LatticeVolumesConvergeToAnalytic)
{
    std::vector<std::vector<double>> errs;
    const double sps[4] = {0.2, 0.1, 0.05, 0.025};
    for (double sp : sps) {
        Set s3(3, 2), s2(2, 1);
        set_sphere(s3[0], 0.0137, -0.021, 0.0093, 1.0); // off the lattice's symmetry
        geom_shape &c = s3[1];
        c.kind = GEOM_CYLINDER;
        c.a[0] = 0.011, c.a[1] = 0.003, c.a[2] = -0.017;
        c.b[0] = 0.0, c.b[1] = 0.6, c.b[2] = 0.8;
        c.r = 0.7;
        c.half = 0.9;
        set_sphere(s2[0], 0.0137, -0.021, 0, 1.0);
        const double lo[3] = {-2, -2, -2}, hi[3] = {2, 2, 2};
        double cell3 = sp * sp * sp, cell2 = sp * sp;
        double vs = lattice_inside(s3.g, 0, lo, hi, sp) * cell3;
        double vc = lattice_inside(s3.g, 1, lo, hi, sp) * cell3;
        double vd = lattice_inside(s2.g, 0, lo, hi, sp) * cell2;
        std::vector<double> err = {std::fabs(vs / (4.0 / 3.0 * kPi) - 1.0),
                                   std::fabs(vc / (kPi * 0.49 * 1.8) - 1.0),
                                   std::fabs(vd / kPi - 1.0)};
        // a surface-layer error: of the order of the spacing over the size
        for (int q = 0; q < 3; q++)
            EXPECT_LT(err[q], 3.0 * sp) << "shape " << q << " spacing " << sp;
        errs.push_back(err);
    }
    // over two halvings of the spacing the error has fallen
    for (int q = 0; q < 3; q++)
        for (int l = 0; l + 2 < 4; l++)
            EXPECT_LT(errs[l + 2][q], errs[l][q]) << "shape " << q << " spacing " << sps[l + 2];
}

// ---- meshes ----------------------------------------------------------------------------

// The 12 triangles of the box [lo, hi], outward-facing.
std::vector<double> box_triangles(const double *lo, const double *hi)
{
    std::vector<double> v;
    auto P = [&](int i) {
        return std::vector<double>{(i & 1) ? hi[0] : lo[0], (i & 2) ? hi[1] : lo[1],
                                   (i & 4) ? hi[2] : lo[2]};
    };
    const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                             {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
    for (const auto &q : quads) {
        const int tris[2][3] = {{q[0], q[1], q[2]}, {q[0], q[2], q[3]}};
        for (const auto &t : tris)
            for (int k = 0; k < 3; k++) {
                auto p = P(t[k]);
                v.insert(v.end(), p.begin(), p.end());
            }
    }
    return v;
}

void write_ascii_stl(const std::string &path, const std::vector<double> &v, size_t skip = ~size_t(0))
{
    std::FILE *f = std::fopen(path.c_str(), "w");
    ASSERT_NE(f, nullptr);
    std::fprintf(f, "solid test\n");
    for (size_t t = 0; t < v.size() / 9; t++) {
        if (t == skip)
            continue;
        std::fprintf(f, " facet normal 0 0 0\n  outer loop\n");
        for (int q = 0; q < 3; q++)
            std::fprintf(f, "   vertex %.9g %.9g %.9g\n", v[9 * t + 3 * q], v[9 * t + 3 * q + 1],
                         v[9 * t + 3 * q + 2]);
        std::fprintf(f, "  endloop\n endfacet\n");
    }
    std::fprintf(f, "endsolid test\n");
    std::fclose(f);
}

void write_binary_stl(const std::string &path, const std::vector<double> &v)
{
    std::FILE *f = std::fopen(path.c_str(), "wb");
    ASSERT_NE(f, nullptr);
    char header[80] = "binary test mesh";
    std::fwrite(header, 1, 80, f);
    uint32_t n = (uint32_t)(v.size() / 9);
    std::fwrite(&n, 4, 1, f);
    for (uint32_t t = 0; t < n; t++) {
        float rec[12] = {0, 0, 0};
        for (int k = 0; k < 9; k++)
            rec[3 + k] = (float)v[9 * t + k];
        std::fwrite(rec, 4, 12, f);
        uint16_t attr = 0;
        std::fwrite(&attr, 2, 1, f);
    }
    std::fclose(f);
}

TEST(Geometry, StlBoxFillsExactlyTheBoxLattice)
{
    // Corners exact in float (what STL stores), between lattice points.
    const double lo[3] = {0.25, -0.5, 0.125}, hi[3] = {1.5, 0.75, 0.875};
    std::vector<double> v = box_triangles(lo, hi);
    std::string dir = make_temp_dir("stl_box");
    write_ascii_stl(dir + "/box_ascii.stl", v);
    write_binary_stl(dir + "/box_binary.stl", v);
    for (const char *name : {"box_ascii.stl", "box_binary.stl"}) {
        SCOPED_TRACE(name);
        char msg[512] = "";
        const double off[3] = {0, 0, 0};
        geom_mesh *m = geom_mesh_read_stl((dir + "/" + name).c_str(), 1.0, off, 1000, 1 << 20,
                                          msg, sizeof msg);
        ASSERT_NE(m, nullptr) << msg;
        EXPECT_EQ(m->ntri, 12u);
        Set s(3, 2);
        set_box(s[0], lo, hi);
        s[1].kind = GEOM_MESH;
        s[1].mesh = m;
        s.g->meshes[1] = m;
        const double llo[3] = {-0.01, -0.61, 0.0}, lhi[3] = {1.69, 0.99, 1.1};
        for (double sp : {0.1, 0.02}) {
            std::vector<char> a, b;
            long na = lattice_inside(s.g, 0, llo, lhi, sp, &a);
            long nb = lattice_inside(s.g, 1, llo, lhi, sp, &b);
            EXPECT_GT(na, 0);
            EXPECT_EQ(na, nb) << sp;
            EXPECT_TRUE(a == b) << sp;
        }
        // distances inside and outside agree with the box's
        for (const auto &x : {std::vector<double>{0.3, 0.1, 0.5}, std::vector<double>{2.0, 1.0, 1.5},
                              std::vector<double>{1.0, 0.0, 0.2}}) {
            double pb[3], nbv[3], pm[3], nm[3];
            double db = geom_distance(s.g, 0, x.data(), pb, nbv);
            double dm = geom_distance(s.g, 1, x.data(), pm, nm);
            EXPECT_NEAR(db, dm, 1e-12);
            for (int k = 0; k < 3; k++) {
                EXPECT_NEAR(pb[k], pm[k], 1e-12);
                EXPECT_NEAR(nbv[k], nm[k], 1e-12);
            }
        }
    }
}

TEST(Geometry, OpenStlIsRefusedNamingTheEdge)
{
    const double lo[3] = {0, 0, 0}, hi[3] = {1, 2, 4};
    std::vector<double> v = box_triangles(lo, hi);
    std::string dir = make_temp_dir("stl_open");
    // drop triangle 0 (a face z = 0: vertices (0,0,0), (0,2,0), (1,2,0)): its edges are open
    write_ascii_stl(dir + "/open.stl", v, 0);
    char msg[512] = "";
    const double off[3] = {0, 0, 0};
    geom_mesh *m = geom_mesh_read_stl((dir + "/open.stl").c_str(), 1.0, off, 1000, 1 << 20, msg,
                                      sizeof msg);
    EXPECT_EQ(m, nullptr);
    std::string s = msg;
    EXPECT_NE(s.find("open.stl"), std::string::npos) << s;
    EXPECT_NE(s.find("not closed"), std::string::npos) << s;
    // The first triangle left is the face's other half (0,0,0), (1,2,0), (1,0,0): its first
    // edge (0,0,0)-(1,2,0) was shared with the dropped one.
    EXPECT_NE(s.find("(0, 0, 0)-(1, 2, 0)"), std::string::npos) << s;
    // The closure check alone, on the triangles
    double e0[3], e1[3];
    EXPECT_EQ(geom_mesh_open_edge(v.data(), 12, e0, e1), 0);
    std::vector<double> w(v.begin() + 9, v.end());
    EXPECT_EQ(geom_mesh_open_edge(w.data(), 11, e0, e1), 1);
    // missing or unreadable files
    m = geom_mesh_read_stl((dir + "/none.stl").c_str(), 1.0, off, 1000, 1 << 20, msg, sizeof msg);
    EXPECT_EQ(m, nullptr);
    EXPECT_NE(std::string(msg).find("cannot open"), std::string::npos) << msg;
    {
        std::ofstream(dir + "/junk.stl") << "this is not an STL file at all, only words\n";
    }
    m = geom_mesh_read_stl((dir + "/junk.stl").c_str(), 1.0, off, 1000, 1 << 20, msg, sizeof msg);
    EXPECT_EQ(m, nullptr);
    // the triangle limit
    write_ascii_stl(dir + "/box.stl", v);
    m = geom_mesh_read_stl((dir + "/box.stl").c_str(), 1.0, off, 11, 1 << 20, msg, sizeof msg);
    EXPECT_EQ(m, nullptr);
    EXPECT_NE(std::string(msg).find("limit"), std::string::npos) << msg;
}

// A closed mesh of a sphere (an octahedron refined 3 times, 512 triangles): the hierarchy's
// nearest distance equals the brute-force minimum over every triangle, and inside agrees with
// the sign.
TEST(Geometry, MeshDistanceEqualsBruteForce)
{
    std::vector<double> v;
    const double oct[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
    const int of[8][3] = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4},
                          {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
    for (const auto &f : of)
        for (int k = 0; k < 3; k++)
            v.insert(v.end(), oct[f[k]], oct[f[k]] + 3);
    for (int level = 0; level < 3; level++) {
        std::vector<double> w;
        auto mid = [](const double *a, const double *b, double *o) {
            double s = 0;
            for (int k = 0; k < 3; k++) {
                o[k] = 0.5 * (a[k] + b[k]);
                s += o[k] * o[k];
            }
            for (int k = 0; k < 3; k++)
                o[k] /= std::sqrt(s);
        };
        for (size_t t = 0; t < v.size() / 9; t++) {
            const double *a = &v[9 * t], *b = a + 3, *c = a + 6;
            double ab[3], bc[3], ca[3];
            mid(a, b, ab);
            mid(b, c, bc);
            mid(c, a, ca);
            const double *tris[4][3] = {{a, ab, ca}, {ab, b, bc}, {ca, bc, c}, {ab, bc, ca}};
            for (const auto &tr : tris)
                for (int k = 0; k < 3; k++)
                    w.insert(w.end(), tr[k], tr[k] + 3);
        }
        v.swap(w);
    }
    double e0[3], e1[3];
    ASSERT_EQ(geom_mesh_open_edge(v.data(), v.size() / 9, e0, e1), 0);
    geom_mesh *m = geom_mesh_new(v.data(), v.size() / 9);
    ASSERT_NE(m, nullptr);
    // brute force: the minimum over triangles of a dense sampling would be inexact; use the
    // same exact closest point through one-triangle meshes instead.
    std::vector<geom_mesh *> one;
    for (size_t t = 0; t < v.size() / 9; t++)
        one.push_back(geom_mesh_new(&v[9 * t], 1));
    uint64_t state = 12345;
    auto rnd = [&]() {
        state = state * 6364136223846793005ull + 1442695040888963407ull;
        return (double)(state >> 11) / 9007199254740992.0;
    };
    for (int q = 0; q < 200; q++) {
        double x[3] = {3 * rnd() - 1.5, 3 * rnd() - 1.5, 3 * rnd() - 1.5};
        double best = HUGE_VAL;
        for (geom_mesh *o : one) {
            double p[3], n[3];
            best = std::fmin(best, std::fabs(geom_mesh_distance(o, x, p, n)));
        }
        double p[3], n[3];
        double d = geom_mesh_distance(m, x, p, n);
        EXPECT_NEAR(std::fabs(d), best, 1e-14);
        double r = std::sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
        if (r < 0.9) // well inside the inscribed surface
            EXPECT_LT(d, 0.0);
        if (r > 1.01)
            EXPECT_GT(d, 0.0);
        EXPECT_EQ(geom_mesh_inside(m, x), d < 0.0);
    }
    for (geom_mesh *o : one)
        geom_mesh_free(o);
    geom_mesh_free(m);
}

// ---- combinations ----------------------------------------------------------------------

TEST(Geometry, CsgIdentities)
{
    // 0: sphere A, 1: box B, 2: A - A, 3: A u A, 4: A n A, 5: A u B, 6: B u A,
    // 7: A n B, 8: A - B, 9: (A - B) u (A n B), 10: A n B - B
    Set s(3, 11);
    set_sphere(s[0], 0.5, 0.5, 0.5, 0.4);
    const double lo[3] = {0.45, 0.2, 0.0}, hi[3] = {1.0, 0.8, 0.7};
    set_box(s[1], lo, hi);
    auto comb = [&](int i, geom_kind k, std::vector<int> of) {
        s[i].kind = k;
        s[i].nof = (int)of.size();
        for (size_t j = 0; j < of.size(); j++)
            s[i].of[j] = of[j];
    };
    comb(2, GEOM_DIFFERENCE, {0, 0});
    comb(3, GEOM_UNION, {0, 0});
    comb(4, GEOM_INTERSECTION, {0, 0});
    comb(5, GEOM_UNION, {0, 1});
    comb(6, GEOM_UNION, {1, 0});
    comb(7, GEOM_INTERSECTION, {0, 1});
    comb(8, GEOM_DIFFERENCE, {0, 1});
    comb(9, GEOM_UNION, {8, 7});
    comb(10, GEOM_DIFFERENCE, {7, 1});
    EXPECT_EQ(geom_set_find_cycle(s.g), -1);
    const double llo[3] = {-0.1, -0.1, -0.1}, lhi[3] = {1.1, 1.1, 1.1};
    std::vector<char> m[11];
    long n[11];
    for (int i = 0; i < 11; i++)
        n[i] = lattice_inside(s.g, i, llo, lhi, 0.02, &m[i]);
    EXPECT_GT(n[0], 0);
    EXPECT_EQ(n[2], 0);          // A - A is empty
    EXPECT_TRUE(m[3] == m[0]);   // A u A = A
    EXPECT_TRUE(m[4] == m[0]);   // A n A = A
    EXPECT_TRUE(m[5] == m[6]);   // union commutes
    EXPECT_TRUE(m[9] == m[0]);   // (A - B) u (A n B) = A
    EXPECT_EQ(n[10], 0);         // (A n B) - B is empty
    EXPECT_EQ(n[5], n[0] + n[1] - n[7]); // inclusion-exclusion
    EXPECT_EQ(n[8], n[0] - n[7]);
    // A - A has no inside at all: its distance is never negative
    const double c[3] = {0.5, 0.5, 0.5};
    EXPECT_GE(geom_distance(s.g, 2, c, nullptr, nullptr), 0.0);
    // distance of a union at a point outside both = the smaller one
    const double x[3] = {-0.5, 0.5, 0.5};
    EXPECT_DOUBLE_EQ(geom_distance(s.g, 5, x, nullptr, nullptr),
                     std::fmin(geom_distance(s.g, 0, x, nullptr, nullptr),
                               geom_distance(s.g, 1, x, nullptr, nullptr)));
    // a cycle is found
    comb(3, GEOM_UNION, {0, 9});
    comb(9, GEOM_UNION, {8, 3});
    EXPECT_GE(geom_set_find_cycle(s.g), 0);
}

// ---- runs ------------------------------------------------------------------------------


// A single particle (no neighbours, no gravity, no viscosity: it flies straight) thrown at a
// solid sphere off its centre line: after the collision it sits on the surface, its normal
// velocity is -lambda times the normal velocity it arrived with, its tangential velocity is
// unchanged.
TEST(GeometryRun, ParticleReboundsFromSolidSphereWithRestitution)
{
    for (double lambda : {0.0, 0.5, 1.0}) {
        SCOPED_TRACE(lambda);
        char text[2048];
        std::snprintf(text, sizeof text, R"(scene: {name: throw, dimension: 3}
domain: {lo: [0, 0, 0], hi: [2, 2, 2]}
geometry:
  shapes: [{name: ball, type: sphere, centre: [1.2, 1, 1], radius: 0.3}]
boundary:
  solids: [{shape: ball, restitution: %g}]
fluid:
  spacing: 0.1
  rest_density: 0
  blocks: [{lo: [0.2, 1.05, 0.95], hi: [0.3, 1.15, 1.05], velocity: [2, 0, 0]}]
physics: {gravity: [0, 0, 0], viscosity: false}
integrator: {dt: 1.0e-3}
run: {end_time: 1}
checks: {speed_factor: 0}
)", lambda);
        Sim s;
        ASSERT_EQ(s.start(text), SPH_OK) << sph_sim_error(s.sim);
        size_t n = 0;
        ASSERT_EQ(sph_sim_particle_count(s.sim), 1u);
        const double c[3] = {1.2, 1.0, 1.0}, r = 0.3;
        double vin[3] = {2, 0, 0};
        bool hit = false;
        for (int step = 0; step < 400 && !hit; step++) {
            ASSERT_EQ(sph_sim_step(s.sim), SPH_OK) << sph_sim_error(s.sim);
            const double *v = s.field("velocity", &n);
            hit = v[0] != 2.0;
        }
        ASSERT_TRUE(hit);
        const double *x = s.field("position", &n), *v = s.field("velocity", &n);
        double d[3], dl = 0;
        for (int k = 0; k < 3; k++) {
            d[k] = x[k] - c[k];
            dl += d[k] * d[k];
        }
        dl = std::sqrt(dl);
        EXPECT_NEAR(dl, r, 1e-12); // put back on the surface
        double nrm[3] = {d[0] / dl, d[1] / dl, d[2] / dl};
        double vn_in = 0, vn_out = 0, vt_in[3], vt_out[3];
        for (int k = 0; k < 3; k++) {
            vn_in += vin[k] * nrm[k];
            vn_out += v[k] * nrm[k];
        }
        for (int k = 0; k < 3; k++) {
            vt_in[k] = vin[k] - vn_in * nrm[k];
            vt_out[k] = v[k] - vn_out * nrm[k];
        }
        EXPECT_LT(vn_in, -1.0); // it hit head-on enough to matter
        EXPECT_NEAR(vn_out, -lambda * vn_in, 1e-12);
        for (int k = 0; k < 3; k++)
            EXPECT_NEAR(vt_out[k], vt_in[k], 1e-12);
    }
}

const char *kSolidTank = R"(scene: {name: solidtank, dimension: 3}
domain: {lo: [0, 0, 0], hi: [0.6, 0.4, 0.5]}
geometry:
  shapes:
    - {name: ball, type: sphere, centre: [0.3, 0.2, 0.15], radius: 0.08}
    - {name: post, type: cylinder, centre: [0.45, 0.2, 0.1], axis: [0, 0, 1], radius: 0.04, length: 0.2}
    - {name: both, type: union, of: [ball, post]}
boundary:
  particles: dynamic
  solids: [{shape: both}]
fluid:
  spacing: 0.02
  rest_density: 1000
  blocks: [{lo: [0, 0, 0], hi: [0.6, 0.4, 0.3]}]
scheme: {name: wcsph}
integrator: {dt: 1.0e-4}
run: {end_time: 0.01}
)";

// Fluid never fills a solid, and the fluid left out is exactly the lattice inside it; the
// solid's wall particles are exactly the domain lattice points inside it within the wall
// layers' depth of its surface (brute force over the whole lattice).
TEST(GeometryRun, FluidNeverInsideSolidAndWallParticlesFillItsSkin)
{
    Sim s;
    ASSERT_EQ(s.start(kSolidTank), SPH_OK) << sph_sim_error(s.sim);
    const scene &sc = s.sim->sc;
    ASSERT_NE(sc.geom, nullptr);
    const int solid = sc.solids[0].shape_index;
    const double depth = s.sim->model.wall_layers * sc.spacing;
    ASSERT_GT(depth, 0.0);
    size_t n = 0;
    const double *x = s.field("position", &n);
    const void *wd;
    size_t nw;
    int comp;
    char type;
    ASSERT_EQ(sph_sim_field(s.sim, "boundary", &wd, &nw, &comp, &type), SPH_OK);
    const uint8_t *wall = (const uint8_t *)wd;
    long fluid = 0, walls_in_solid = 0;
    for (size_t i = 0; i < n; i++) {
        const double *xi = x + 3 * i;
        bool in = geom_inside(sc.geom, solid, xi);
        bool in_domain = true;
        for (int k = 0; k < 3; k++)
            in_domain &= xi[k] > sc.domain.lo[k] && xi[k] < sc.domain.hi[k];
        if (!wall[i]) {
            fluid++;
            EXPECT_FALSE(in) << "fluid particle " << i << " inside the solid";
        } else if (in_domain) {
            walls_in_solid++;
            EXPECT_TRUE(in);
            EXPECT_GT(geom_distance(sc.geom, solid, xi, nullptr, nullptr), -depth);
        }
    }
    long lattice_fluid = 0, lattice_skin = 0;
    for (int iz = 0; iz < 25; iz++)
        for (int iy = 0; iy < 20; iy++)
            for (int ix = 0; ix < 30; ix++) {
                double p[3] = {(ix + 0.5) * 0.02, (iy + 0.5) * 0.02, (iz + 0.5) * 0.02};
                bool in = geom_inside(sc.geom, solid, p);
                if (iz < 15 && !in)
                    lattice_fluid++;
                if (in && geom_distance(sc.geom, solid, p, nullptr, nullptr) > -depth)
                    lattice_skin++;
            }
    EXPECT_EQ(fluid, lattice_fluid);
    EXPECT_EQ(walls_in_solid, lattice_skin);
    EXPECT_GT(lattice_skin, 100);
}

// A rotating 2D disc of fluid and a sheared 3D block start with v = omega e_z x (x - c) and
// v = v0 + G (x - c).
TEST(GeometryRun, RotatingAndShearedBlocksStartWithTheirVelocityField)
{
    {
        Sim s;
        ASSERT_EQ(s.start(R"(scene: {name: spin, dimension: 2}
domain: {lo: [0, 0], hi: [1, 1]}
geometry: {shapes: [{name: disc, type: sphere, centre: [0.5, 0.5], radius: 0.2}]}
fluid:
  spacing: 0.02
  blocks: [{lo: [0.3, 0.3], hi: [0.7, 0.7], shape: disc, velocity_centre: [0.5, 0.5],
            angular_speed: 3}]
physics: {gravity: [0, 0]}
run: {end_time: 1}
)"), SPH_OK) << sph_sim_error(s.sim);
        size_t n = 0;
        const double *x = s.field("position", &n), *v = s.field("velocity", &n);
        ASSERT_GT(n, 300u);
        for (size_t i = 0; i < n; i++) {
            double rx = x[2 * i] - 0.5, ry = x[2 * i + 1] - 0.5;
            EXPECT_LE(rx * rx + ry * ry, 0.04 * (1 + 1e-12));
            EXPECT_NEAR(v[2 * i], -3 * ry, 1e-14);
            EXPECT_NEAR(v[2 * i + 1], 3 * rx, 1e-14);
        }
    }
    {
        Sim s;
        ASSERT_EQ(s.start(R"(scene: {name: shear, dimension: 3}
domain: {lo: [0, 0, 0], hi: [1, 1, 1]}
fluid:
  spacing: 0.1
  blocks: [{lo: [0, 0, 0], hi: [0.5, 0.5, 0.5], velocity: [1, 0, 0], velocity_centre: [0.25, 0, 0],
            dv_dz: [2, 0, 0], dv_dx: [0, 0, -0.5]}]
physics: {gravity: [0, 0, 0]}
run: {end_time: 1}
)"), SPH_OK) << sph_sim_error(s.sim);
        size_t n = 0;
        const double *x = s.field("position", &n), *v = s.field("velocity", &n);
        ASSERT_EQ(n, 125u);
        for (size_t i = 0; i < n; i++) {
            EXPECT_NEAR(v[3 * i], 1 + 2 * x[3 * i + 2], 1e-14);
            EXPECT_EQ(v[3 * i + 1], 0.0);
            EXPECT_NEAR(v[3 * i + 2], -0.5 * (x[3 * i] - 0.25), 1e-14);
        }
    }
}

// A block whose shape leaves none of its lattice points is refused at the start, naming the
// block's shape key; so is a shape with a point on the lattice only when the rounding says so.
TEST(GeometryRun, BlockWhoseShapeFillsNothingIsRefused)
{
    Sim s;
    sph_status st = s.start(R"(scene: {name: empty, dimension: 2}
domain: {lo: [0, 0], hi: [1, 1]}
geometry: {shapes: [{name: far, type: sphere, centre: [0.8, 0.8], radius: 0.05}]}
fluid:
  spacing: 0.05
  blocks: [{lo: [0, 0], hi: [0.5, 0.5], shape: far}]
run: {end_time: 1}
)");
    EXPECT_EQ(st, SPH_ERR_INPUT);
    EXPECT_NE(std::string(sph_sim_error(s.sim)).find("fluid.blocks.0.shape"), std::string::npos)
        << sph_sim_error(s.sim);
}

std::string scene_path(const std::string &name) { return source_dir() + "/drivers/scenes/" + name; }

// The shipped scenes with shapes give the same bits on 1 and 2 threads, and a restart from
// the middle equals the uninterrupted run: the disc's wall particles, and the STL pillar
// with a block thrown at it from beside it (so that particles hit it within the steps).
TEST(GeometryRun, ThreadsAndRestartAreBitIdentical)
{
    const std::vector<std::pair<std::string, std::string>> cases = {
        {"cylinder_in_tank_2d", ""},
        {"stl_obstacle_3d", " --set 'fluid.blocks.0.lo=[0.6,0.05,0]' --set 'fluid.blocks.0.hi=[0.8,0.35,0.2]'"
                            " --set 'fluid.blocks.0.velocity=[3,0,0]'"}};
    for (const auto &cs : cases) {
        const char *name = cs.first.c_str();
        SCOPED_TRACE(name);
        std::string f = scene_path(cs.first + ".yaml") + cs.second, out;
        std::string a = make_temp_dir("shp1"), b = make_temp_dir("shp2"), c = make_temp_dir("shpr");
        ASSERT_EQ(run("OMP_NUM_THREADS=1 " + sph_exe() + " run " + f +
                      " --steps 40 --snapshot-every 20 --quiet --out " + a, &out), 0) << out;
        ASSERT_EQ(run("OMP_NUM_THREADS=2 " + sph_exe() + " run " + f +
                      " --steps 40 --snapshot-every 20 --quiet --out " + b, &out), 0) << out;
        ASSERT_EQ(run("OMP_NUM_THREADS=2 " + sph_exe() + " run " + f + " --restart " + a + "/" +
                      name + "_000020.h5 --steps 20 --snapshot-every 20 --quiet --out " + c, &out), 0)
            << out;
        std::string last = std::string("/") + name + "_000040.h5";
        EXPECT_EQ(run("h5diff " + a + last + " " + b + last, &out), 0) << out;
        EXPECT_EQ(run("h5diff " + a + last + " " + c + last, &out), 0) << out;
    }
}

} // namespace

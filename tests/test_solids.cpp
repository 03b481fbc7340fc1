// The solids' surfaces (geometry/tess.h) and their file (io/solids.h): triangle counts and
// areas of box faces, clipped planes, spheres, discs and cylinders against the analytic
// values (exact polygon formulas where the tessellation is a regular polygon, the stated
// tessellation error for the sphere and the level sets), closure of every closed surface
// under an exact vertex comparison, outward orientation (the enclosed volume by the
// divergence theorem), the solid ids of a scene, the file's content and a moved solid.
#include <gtest/gtest.h>

#include <hdf5.h>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <map>
#include <string>
#include <vector>
#include <unistd.h>

#include "geometry/shape.h"
#include "geometry/tess.h"
#include "io/solids.h"
#include "state.h"
#include "test_sim.h"
#include "test_util.h"

using namespace sphtest;

namespace {

const double kPi = 3.14159265358979323846;

struct Mesh {
    tess_mesh m;
    explicit Mesh(int dim) { tess_init(&m, dim); }
    ~Mesh() { tess_free(&m); }
    Mesh(const Mesh &) = delete;
    Mesh &operator=(const Mesh &) = delete;
};

// 3D: every edge in exactly two triangles (geom_mesh_open_edge, exact comparison).
// 2D: every point in exactly two segments.
bool closed(const tess_mesh &m)
{
    if (m.ncells == 0)
        return false;
    if (m.dim == 3) {
        double e0[3], e1[3];
        return geom_mesh_open_edge(m.pts, m.ncells, e0, e1) == 0;
    }
    std::map<std::pair<double, double>, int> uses;
    for (size_t c = 0; c < m.ncells; c++)
        for (int k = 0; k < 2; k++)
            uses[{m.pts[6 * c + 3 * k], m.pts[6 * c + 3 * k + 1]}]++;
    for (const auto &u : uses)
        if (u.second != 2)
            return false;
    return true;
}

// Every triangle's normal has a positive component along n.
bool faces_along(const tess_mesh &m, const double *n)
{
    for (size_t c = 0; c < m.ncells; c++) {
        const double *p = m.pts + 9 * c;
        double a[3], b[3];
        for (int k = 0; k < 3; k++)
            a[k] = p[3 + k] - p[k], b[k] = p[6 + k] - p[k];
        double x[3] = {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2],
                       a[0] * b[1] - a[1] * b[0]};
        if (x[0] * n[0] + x[1] * n[1] + x[2] * n[2] <= 0.0)
            return false;
    }
    return true;
}

void bounds(const tess_mesh &m, double *lo, double *hi)
{
    for (int k = 0; k < 3; k++)
        lo[k] = HUGE_VAL, hi[k] = -HUGE_VAL;
    const size_t np = m.ncells * (size_t)tess_nv(&m);
    for (size_t i = 0; i < np; i++)
        for (int k = 0; k < 3; k++) {
            lo[k] = std::fmin(lo[k], m.pts[3 * i + k]);
            hi[k] = std::fmax(hi[k], m.pts[3 * i + k]);
        }
}

} // namespace

TEST(SolidsTess, BoxFacesAreTwelveTrianglesWithTheBoxArea)
{
    const double lo[3] = {0, 0, 0}, hi[3] = {1, 2, 3};
    Mesh b(3);
    tess_box(&b.m, lo, hi, nullptr, 7);
    EXPECT_EQ(b.m.ncells, 12u);
    EXPECT_NEAR(tess_area(&b.m), 2 * (1 * 2 + 2 * 3 + 1 * 3), 1e-12);
    EXPECT_TRUE(closed(b.m));
    EXPECT_NEAR(tess_volume(&b.m), 6.0, 1e-12); // outward: the volume is positive
    for (size_t c = 0; c < b.m.ncells; c++)
        EXPECT_EQ(b.m.solid[c], 7);

    // The open top (z+) left out: 10 triangles, the top's area less, no longer closed.
    int skip[3][2] = {{0, 0}, {0, 0}, {0, 1}};
    Mesh o(3);
    tess_box(&o.m, lo, hi, (const int(*)[2])skip, 0);
    EXPECT_EQ(o.m.ncells, 10u);
    EXPECT_NEAR(tess_area(&o.m), 22.0 - 2.0, 1e-12);
    EXPECT_FALSE(closed(o.m));
}

TEST(SolidsTess, RectangleSidesAreFourSegments)
{
    const double lo[3] = {-1, 0.5, 0}, hi[3] = {2, 1.5, 0};
    Mesh b(2);
    tess_box(&b.m, lo, hi, nullptr, 0);
    EXPECT_EQ(b.m.ncells, 4u);
    EXPECT_NEAR(tess_area(&b.m), 2 * (3 + 1), 1e-12);
    EXPECT_TRUE(closed(b.m));
    EXPECT_NEAR(tess_volume(&b.m), 3.0, 1e-12); // counter-clockwise: outward normals
    int skip[3][2] = {{0, 0}, {0, 1}, {0, 0}};
    Mesh o(2);
    tess_box(&o.m, lo, hi, (const int(*)[2])skip, 0);
    EXPECT_EQ(o.m.ncells, 3u);
    EXPECT_NEAR(tess_area(&o.m), 8.0 - 3.0, 1e-12);
}

TEST(SolidsTess, PlaneClippedToABoxIsItsPolygon)
{
    const double lo[3] = {0, 0, 0}, hi[3] = {1, 1, 1};
    const double s3 = 1.0 / std::sqrt(3.0);
    // Through the centre along the diagonal: the regular hexagon of side sqrt(2)/2.
    {
        const double p[3] = {0.5, 0.5, 0.5}, n[3] = {s3, s3, s3};
        Mesh m(3);
        tess_plane_in_box(&m.m, p, n, lo, hi, 0);
        EXPECT_EQ(m.m.ncells, 4u); // a hexagon fanned from a vertex
        EXPECT_NEAR(tess_area(&m.m), 3.0 * std::sqrt(3.0) / 4.0, 1e-12);
        EXPECT_TRUE(faces_along(m.m, n));
    }
    // x + y + z = 1/2: the corner triangle with legs 1/2, area sqrt(3)/8.
    {
        const double p[3] = {0.5, 0, 0}, n[3] = {-s3, -s3, -s3};
        Mesh m(3);
        tess_plane_in_box(&m.m, p, n, lo, hi, 0);
        EXPECT_EQ(m.m.ncells, 1u);
        EXPECT_NEAR(tess_area(&m.m), std::sqrt(3.0) / 8.0, 1e-12);
        EXPECT_TRUE(faces_along(m.m, n));
    }
    // Across a 2 x 3 x 1 box at z = 0.3: the 2 x 3 rectangle; on a face: the face.
    {
        const double bh[3] = {2, 3, 1}, p[3] = {0, 0, 0.3}, n[3] = {0, 0, 1};
        Mesh m(3);
        tess_plane_in_box(&m.m, p, n, lo, bh, 0);
        EXPECT_NEAR(tess_area(&m.m), 6.0, 1e-12);
        const double f[3] = {0, 0, 0}, nx[3] = {1, 0, 0};
        Mesh face(3);
        tess_plane_in_box(&face.m, f, nx, lo, bh, 0);
        EXPECT_NEAR(tess_area(&face.m), 3.0, 1e-12);
        EXPECT_TRUE(faces_along(face.m, nx));
    }
    // Missing the box, or touching only its corner: nothing.
    {
        const double p[3] = {3, 3, 3}, q[3] = {1, 1, 1}, n[3] = {s3, s3, s3};
        Mesh m(3);
        tess_plane_in_box(&m.m, p, n, lo, hi, 0);
        tess_plane_in_box(&m.m, q, n, lo, hi, 0);
        EXPECT_EQ(m.m.ncells, 0u);
    }
    // 2D: the line x + y = 1 across the unit square is its diagonal; through a corner only,
    // nothing.
    {
        const double s2 = 1.0 / std::sqrt(2.0);
        const double p[3] = {1, 0, 0}, n[3] = {s2, s2, 0}, c[3] = {1, 1, 0};
        Mesh m(2);
        tess_plane_in_box(&m.m, p, n, lo, hi, 0);
        ASSERT_EQ(m.m.ncells, 1u);
        EXPECT_NEAR(tess_area(&m.m), std::sqrt(2.0), 1e-12);
        // (dy, -dx) points along the normal
        const double *q = m.m.pts;
        EXPECT_GT((q[4] - q[1]) * n[0] - (q[3] - q[0]) * n[1], 0.0);
        Mesh t(2);
        tess_plane_in_box(&t.m, c, n, lo, hi, 0);
        EXPECT_EQ(t.m.ncells, 0u);
    }
}

TEST(SolidsTess, SphereAreaWithinTheStatedErrorAndClosed)
{
    const double c[3] = {0.3, -0.2, 1.1}, r = 0.7;
    for (int n : {16, 32, 64}) {
        Mesh m(3);
        tess_sphere(&m.m, c, r, n, 3);
        // n meridians and n/2 bands, the two polar bands one triangle a meridian
        EXPECT_EQ(m.m.ncells, (size_t)(n * (n - 2)));
        EXPECT_TRUE(closed(m.m)) << n;
        // Inscribed (every vertex on the sphere, convex): below the sphere's area and
        // volume, by less than (2 pi / n)^2 relative.
        const double A = 4 * kPi * r * r, V = 4.0 / 3.0 * kPi * r * r * r;
        const double e = std::pow(2 * kPi / n, 2);
        EXPECT_LT(tess_area(&m.m), A);
        EXPECT_GT(tess_area(&m.m), A * (1 - e)) << n;
        EXPECT_LT(tess_volume(&m.m), V);
        EXPECT_GT(tess_volume(&m.m), V * (1 - e)) << n;
        double lo[3], hi[3];
        bounds(m.m, lo, hi);
        for (int k = 0; k < 3; k++) {
            EXPECT_NEAR(lo[k], c[k] - r, 1e-12);
            EXPECT_NEAR(hi[k], c[k] + r, 1e-12);
        }
    }
}

TEST(SolidsTess, DiscAndCylinderAreTheirRegularPolygons)
{
    const double c[3] = {0.2, 0.12, 0}, r = 0.05;
    const int n = 40;
    Mesh d(2);
    tess_sphere(&d.m, c, r, n, 1);
    ASSERT_EQ(d.m.ncells, (size_t)n);
    EXPECT_TRUE(closed(d.m));
    EXPECT_NEAR(tess_area(&d.m), n * 2 * r * std::sin(kPi / n), 1e-14);
    EXPECT_NEAR(tess_volume(&d.m), 0.5 * n * r * r * std::sin(2 * kPi / n), 1e-14);

    const double cc[3] = {1, 2, 3}, ax[3] = {0, 0.6, 0.8}, R = 0.5, half = 1.5;
    Mesh y(3);
    tess_cylinder(&y.m, cc, ax, R, half, n, 2);
    EXPECT_EQ(y.m.ncells, (size_t)(4 * n));
    EXPECT_TRUE(closed(y.m));
    const double cap = 0.5 * n * R * R * std::sin(2 * kPi / n);
    const double side = n * 2 * R * std::sin(kPi / n) * 2 * half;
    EXPECT_NEAR(tess_area(&y.m), 2 * cap + side, 1e-12);
    EXPECT_NEAR(tess_volume(&y.m), cap * 2 * half, 1e-12);
}

TEST(SolidsTess, LevelSetOfCombinationsIsClosedWithTheirVolume)
{
    // Two overlapping spheres (r = 1, centres 1 apart): the union's volume is twice a
    // sphere's less the lens, pi (4r + d)(2r - d)^2 / 12.
    geom_set *g = geom_set_new(3, 3);
    ASSERT_NE(g, nullptr);
    for (int i = 0; i < 2; i++) {
        g->shapes[i].kind = GEOM_SPHERE;
        g->shapes[i].a[0] = (double)i;
        g->shapes[i].r = 1.0;
    }
    g->shapes[2].kind = GEOM_UNION;
    g->shapes[2].nof = 2;
    g->shapes[2].of[0] = 0, g->shapes[2].of[1] = 1;
    const double d = 1.0, r = 1.0;
    const double V = 2 * 4.0 / 3.0 * kPi - kPi * (4 * r + d) * (2 * r - d) * (2 * r - d) / 12;
    const double dom_lo[3] = {-5, -5, -5}, dom_hi[3] = {5, 5, 5};
    Mesh m(3);
    tess_shape(&m.m, g, 2, dom_lo, dom_hi, 0.05, 4);
    EXPECT_TRUE(closed(m.m));
    // Marching tetrahedra on a grid of h = r / 20: within 1 % (docs/METHOD.md).
    EXPECT_NEAR(tess_volume(&m.m), V, 0.01 * V);
    double lo[3], hi[3];
    bounds(m.m, lo, hi);
    EXPECT_NEAR(lo[0], -1.0, 0.05);
    EXPECT_NEAR(hi[0], 2.0, 0.05);
    for (size_t c = 0; c < m.m.ncells; c++)
        ASSERT_EQ(m.m.solid[c], 4);
    geom_set_free(g);

    // 2D: a disc less a disc (a crescent), area pi r^2 - the lens of two unit circles.
    geom_set *g2 = geom_set_new(2, 3);
    for (int i = 0; i < 2; i++) {
        g2->shapes[i].kind = GEOM_SPHERE;
        g2->shapes[i].a[0] = (double)i;
        g2->shapes[i].r = 1.0;
    }
    g2->shapes[2].kind = GEOM_DIFFERENCE;
    g2->shapes[2].nof = 2;
    g2->shapes[2].of[0] = 0, g2->shapes[2].of[1] = 1;
    // lens of two unit circles at distance 1: 2 acos(d/2) - (d/2) sqrt(4 - d^2)
    const double lens = 2 * std::acos(0.5) - 0.5 * std::sqrt(3.0);
    Mesh c2(2);
    tess_shape(&c2.m, g2, 2, dom_lo, dom_hi, 0.02, 1);
    EXPECT_TRUE(closed(c2.m));
    EXPECT_NEAR(tess_volume(&c2.m), kPi - lens, 0.01 * (kPi - lens));
    geom_set_free(g2);
}

TEST(SolidsTess, HalfSpaceIsClippedToTheDomainAndGridWorkIsBounded)
{
    geom_set *g = geom_set_new(3, 2);
    g->shapes[0].kind = GEOM_HALFSPACE;
    g->shapes[0].a[2] = 0.25;
    g->shapes[0].b[2] = 1.0;
    g->shapes[1].kind = GEOM_INTERSECTION; // the same half-space through the level set
    g->shapes[1].nof = 1;
    g->shapes[1].of[0] = 0;
    const double lo[3] = {0, 0, 0}, hi[3] = {2, 1, 1};
    Mesh m(3);
    tess_shape(&m.m, g, 0, lo, hi, 0.1, 1);
    EXPECT_NEAR(tess_area(&m.m), 2.0, 1e-12);
    // A spacing far too fine for the domain: the grid is coarsened, not allocated whole.
    Mesh f(3);
    tess_shape(&f.m, g, 1, lo, hi, 1e-6, 1);
    EXPECT_FALSE(f.m.failed);
    EXPECT_GT(f.m.ncells, 0u);
    // the plane's area over the (one spacing wider) grid of the level set
    EXPECT_GT(tess_area(&f.m), 2.0);
    geom_set_free(g);
}

TEST(SolidsScene, IdsFollowTheParticlesNumbering)
{
    const std::string text = R"(scene: {name: ids, dimension: 3}
domain: {lo: [0, 0, 0], hi: [1, 0.5, 0.6]}
walls: {box: true, open_top: true}
fluid:
  spacing: 0.05
  blocks:
    - {lo: [0, 0, 0], hi: [0.3, 0.5, 0.3]}
geometry:
  shapes:
    - {name: ball, type: sphere, centre: [0.7, 0.25, 0.2], radius: 0.1}
boundary:
  obstacles:
    - {lo: [0.4, 0.1, 0], hi: [0.5, 0.2, 0.1]}
  particles: dynamic
  solids:
    - {shape: ball}
probes:
  list:
    - {name: f, kind: force, obstacle: 0}
scheme: {name: wcsph, kernel: wendland_c2}
physics: {gravity: [0, 0, -9.81]}
integrator: {name: euler, dt: 1.0e-4}
run: {end_time: 0.001}
)";
    Sim s;
    ASSERT_EQ(s.start(text), SPH_OK) << sph_sim_error(s.sim);
    tess_mesh m;
    sph_error err{};
    ASSERT_EQ(io_solids_build(&s.sim->sc, (const int(*)[2])s.sim->model.face_open, &m, &err),
              SPH_OK);
    std::map<int64_t, size_t> count;
    for (size_t c = 0; c < m.ncells; c++)
        count[m.solid[c]]++;
    ASSERT_EQ(count.size(), 3u);
    EXPECT_EQ(count[0], 10u); // the container less its open top
    EXPECT_EQ(count[1], 12u); // obstacle 0
    const int ns = (tess_segments(0.1, 0.05) + 3) / 4 * 4; // rounded up to a multiple of 4
    EXPECT_EQ(count[2], (size_t)(ns * (ns - 2))); // nobstacles + 1 + solid 0
    // The wall particles (particles/build) carry the same ids.
    ASSERT_GE(s.sim->f.solid, 0);
    ASSERT_GE(s.sim->f.wall, 0);
    std::map<int64_t, size_t> particles;
    const int64_t *ps = s.field<int64_t>(s.sim->f.solid);
    const uint8_t *wall = s.field<uint8_t>(s.sim->f.wall);
    for (size_t i = 0; i < s.sim->reg.n; i++)
        if (wall[i])
            particles[ps[i]]++;
    ASSERT_EQ(particles.size(), count.size());
    for (const auto &p : particles)
        EXPECT_EQ(count.count(p.first), 1u) << "particles of solid " << p.first;
    // The obstacle's cells alone: a closed box of the obstacle's area.
    Mesh ob(3);
    for (size_t c = 0; c < m.ncells; c++)
        if (m.solid[c] == 1)
            tess_add(&ob.m, m.pts + 9 * c, 1);
    EXPECT_TRUE(closed(ob.m));
    EXPECT_NEAR(tess_area(&ob.m), 2 * (0.1 * 0.1 + 0.1 * 0.1 + 0.1 * 0.1), 1e-12);
    tess_free(&m);
}

TEST(SolidsScene, NoSolidNoCells)
{
    const std::string text = R"(scene: {name: none, dimension: 2}
domain: {lo: [0, 0], hi: [1, 1]}
walls: {box: false}
fluid:
  spacing: 0.05
  blocks:
    - {lo: [0.2, 0.2], hi: [0.5, 0.5]}
physics: {gravity: [0, 0]}
integrator: {name: euler, dt: 1.0e-4}
run: {end_time: 0.001}
)";
    Sim s;
    ASSERT_EQ(s.start(text), SPH_OK) << sph_sim_error(s.sim);
    tess_mesh m;
    sph_error err{};
    ASSERT_EQ(io_solids_build(&s.sim->sc, nullptr, &m, &err), SPH_OK);
    EXPECT_EQ(m.ncells, 0u);
    tess_free(&m);
}

namespace {
std::vector<double> read_d(hid_t f, const char *name, hsize_t *dims)
{
    hid_t d = H5Dopen2(f, name, H5P_DEFAULT);
    hid_t sp = H5Dget_space(d);
    dims[0] = dims[1] = 1;
    H5Sget_simple_extent_dims(sp, dims, nullptr);
    std::vector<double> v(dims[0] * dims[1]);
    if (!v.empty())
        H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
    H5Sclose(sp);
    H5Dclose(d);
    return v;
}
} // namespace

TEST(SolidsFile, HoldsTheCellsAndMovesOnlyThePosedSolid)
{
    const std::string dir = make_temp_dir("solids_file");
    Mesh m(3);
    const double lo[3] = {0, 0, 0}, hi[3] = {1, 1, 1}, olo[3] = {0.2, 0.2, 0}, ohi[3] = {0.4, 0.3, 0.1};
    tess_box(&m.m, lo, hi, nullptr, 0);
    tess_box(&m.m, olo, ohi, nullptr, 1);
    // Solid 1 turned by 90 degrees about z around (0.3, 0.25, 0) and moved by (0, 0, 0.5).
    tess_pose pose[2];
    std::memset(pose, 0, sizeof pose);
    for (int p = 0; p < 2; p++)
        pose[p].rot[0] = pose[p].rot[4] = pose[p].rot[8] = 1.0;
    pose[1].rot[0] = pose[1].rot[4] = 0.0;
    pose[1].rot[1] = -1.0, pose[1].rot[3] = 1.0;
    pose[1].centre[0] = 0.3, pose[1].centre[1] = 0.25;
    pose[1].shift[2] = 0.5;
    sph_error err{};
    ASSERT_EQ(io_solids_write(dir.c_str(), "a_solids.h5", &m.m, nullptr, 0, &err), SPH_OK)
        << err.msg;
    ASSERT_EQ(io_solids_write(dir.c_str(), "b_solids.h5", &m.m, pose, 2, &err), SPH_OK)
        << err.msg;
    EXPECT_NE(access((dir + "/a_solids.h5.tmp").c_str(), F_OK), 0); // no temporary left
    hid_t a = H5Fopen((dir + "/a_solids.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    hid_t b = H5Fopen((dir + "/b_solids.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    ASSERT_GE(a, 0);
    ASSERT_GE(b, 0);
    hsize_t dp[2], dc[2], ds[2];
    std::vector<double> pa = read_d(a, "/solids/points", dp), pb = read_d(b, "/solids/points", dp);
    std::vector<double> conn = read_d(a, "/solids/connectivity", dc);
    std::vector<double> sid = read_d(a, "/solids/solid", ds);
    EXPECT_EQ(dp[0], 72u);
    EXPECT_EQ(dp[1], 3u);
    EXPECT_EQ(dc[0], 24u);
    EXPECT_EQ(dc[1], 3u);
    ASSERT_EQ(ds[0], 24u);
    for (size_t i = 0; i < conn.size(); i++)
        EXPECT_EQ(conn[i], (double)i);
    for (size_t c = 0; c < 24; c++) {
        EXPECT_EQ(sid[c], c < 12 ? 0.0 : 1.0);
        for (int k = 0; k < 3; k++) {
            const double *x = &pa[9 * c + 3 * k], *y = &pb[9 * c + 3 * k];
            if (c < 12) {
                for (int i = 0; i < 3; i++)
                    EXPECT_EQ(x[i], y[i]);
            } else { // (x, y) -> centre + (-(y - cy), x - cx), z + 0.5
                EXPECT_NEAR(y[0], 0.3 - (x[1] - 0.25), 1e-15);
                EXPECT_NEAR(y[1], 0.25 + (x[0] - 0.3), 1e-15);
                EXPECT_NEAR(y[2], x[2] + 0.5, 1e-15);
            }
        }
    }
    int64_t dim = 0, cells = 0;
    hid_t at = H5Aopen(a, "dimension", H5P_DEFAULT);
    H5Aread(at, H5T_NATIVE_INT64, &dim);
    H5Aclose(at);
    at = H5Aopen(a, "cell_count", H5P_DEFAULT);
    H5Aread(at, H5T_NATIVE_INT64, &cells);
    H5Aclose(at);
    EXPECT_EQ(dim, 3);
    EXPECT_EQ(cells, 24);
    H5Fclose(a);
    H5Fclose(b);
}

namespace {
int run_sph(const std::string &args)
{
    const std::string cmd = std::string(SPH_EXE) + " " + args + " > /dev/null 2>&1";
    return std::system(cmd.c_str());
}
size_t count_of(const std::string &text, const std::string &what)
{
    size_t n = 0;
    for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1))
        n++;
    return n;
}
} // namespace

TEST(SolidsRun, EveryTimeStepShowsTheSolidsAndARestartKeepsThem)
{
    const std::string dir = make_temp_dir("solids_run");
    const std::string scene = std::string(SPH_SOURCE_DIR) + "/drivers/scenes/cylinder_in_tank_2d.yaml";
    ASSERT_EQ(run_sph("run " + scene + " --steps 4 --snapshot-every 2 --out " + dir), 0);
    const std::string solids = read_file(dir + "/cylinder_in_tank_2d_solids.h5");
    const std::string xdmf = read_file(dir + "/cylinder_in_tank_2d.xdmf");
    ASSERT_FALSE(solids.empty());
    // three time steps (0, 2, 4), each a spatial collection naming the solids' grid
    EXPECT_EQ(count_of(xdmf, "CollectionType=\"Spatial\""), 3u);
    EXPECT_EQ(count_of(xdmf, "cylinder_in_tank_2d_solids.h5:/solids/points"), 3u);
    EXPECT_EQ(count_of(xdmf, "TopologyType=\"Polyline\""), 3u);

    // A restart from step 2 rebuilds the series from the snapshots: the solids stay in every
    // time step, and their file is written again with the same bytes.
    ASSERT_EQ(run_sph("run " + scene + " --restart " + dir +
                      "/cylinder_in_tank_2d_000002.h5 --steps 4 --snapshot-every 2 --out " + dir),
              0);
    const std::string again = read_file(dir + "/cylinder_in_tank_2d.xdmf");
    EXPECT_EQ(count_of(again, "CollectionType=\"Spatial\""), 4u); // 0, 2, 4, 6
    EXPECT_EQ(count_of(again, "cylinder_in_tank_2d_solids.h5:/solids/points"), 4u);
    EXPECT_EQ(read_file(dir + "/cylinder_in_tank_2d_solids.h5"), solids);
}

TEST(SolidsRun, NoWallNoSolidsFileAndThePlainSeries)
{
    // Periodic on both axes and no walls on any face: nothing to draw.
    const std::string dir = make_temp_dir("solids_none");
    const std::string scene = std::string(SPH_SOURCE_DIR) + "/drivers/scenes/taylor_green_2d.yaml";
    ASSERT_EQ(run_sph("run " + scene + " --steps 2 --snapshot-every 1 --out " + dir), 0);
    EXPECT_NE(access((dir + "/taylor_green_2d_solids.h5").c_str(), F_OK), 0);
    const std::string xdmf = read_file(dir + "/taylor_green_2d.xdmf");
    EXPECT_EQ(count_of(xdmf, "Spatial"), 0u);
    EXPECT_EQ(count_of(xdmf, "GridType=\"Uniform\""), 3u);
    EXPECT_EQ(count_of(xdmf, "solids"), 0u);
}

// io: HDF5 snapshots (bit-exact round trip, atomic write, restart checks), the XDMF series
// text, the series scan, and the energy log's restart truncation.
#include <gtest/gtest.h>

#include <sys/stat.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "particles/fields.h"
#include "io/energy_log.h"
#include "io/files.h"
#include "io/snapshot.h"
#include "io/xdmf.h"
#include "test_util.h"

namespace {

using sphtest::file_exists;
using sphtest::list_dir;
using sphtest::make_temp_dir;
using sphtest::read_file;

const unsigned kRW = FIELD_OUTPUT | FIELD_RESTART;

struct Registry {
    fields_registry r;
    Registry() { fields_init(&r); }
    ~Registry() { fields_free(&r); }
    Registry(const Registry &) = delete;
    Registry &operator=(const Registry &) = delete;
};

size_t elem_bytes(const fields_desc &d) { return fields_type_size(d.type) * (size_t)d.ncomp; }

// Fills every field with random bits (doubles: random values plus the awkward ones).
void fill_random(fields_registry *r, unsigned seed)
{
    std::mt19937_64 rng(seed);
    for (int k = 0; k < r->count; k++) {
        fields_desc &d = r->f[k];
        const size_t count = r->n * (size_t)d.ncomp;
        if (d.type == FIELD_F64) {
            double *v = static_cast<double *>(d.data);
            std::uniform_real_distribution<double> u(-1e3, 1e3);
            const double special[] = {-0.0, std::numeric_limits<double>::denorm_min(),
                                      std::numeric_limits<double>::max(), 1.0 / 3.0,
                                      std::numeric_limits<double>::infinity()};
            for (size_t i = 0; i < count; i++)
                v[i] = i < 5 ? special[i] : u(rng);
        } else if (d.type == FIELD_I64) {
            int64_t *v = static_cast<int64_t *>(d.data);
            for (size_t i = 0; i < count; i++)
                v[i] = (int64_t)rng();
            if (count > 1) {
                v[0] = std::numeric_limits<int64_t>::min();
                v[1] = std::numeric_limits<int64_t>::max();
            }
        } else {
            uint8_t *v = static_cast<uint8_t *>(d.data);
            for (size_t i = 0; i < count; i++)
                v[i] = (uint8_t)rng();
        }
    }
}

io_meta make_meta(long step, int dim, const char *name, const char *text)
{
    io_meta m;
    std::memset(&m, 0, sizeof m);
    m.time = 0.1 * (double)step + 1.0 / 3.0;
    m.dt = 1.0 / 7.0;
    m.step = step;
    m.dim = dim;
    m.scene_name = name;
    m.scene_text = text;
    return m;
}

// One registry of every type with 1, 2 and 3 components.
void add_all_kinds(fields_registry *r, unsigned flags)
{
    const fields_type types[] = {FIELD_F64, FIELD_I64, FIELD_U8};
    const char *tn[] = {"f64", "i64", "u8"};
    for (int t = 0; t < 3; t++)
        for (int c = 1; c <= 3; c++) {
            std::string name = std::string(tn[t]) + "_" + std::to_string(c);
            ASSERT_GE(fields_add(r, name.c_str(), "m/s", types[t], c, flags), 0);
        }
}

std::string write_one(const std::string &dir, const char *name, const fields_registry *r,
                      const io_meta &m)
{
    char file[1024] = "";
    sph_error err = {{0}};
    EXPECT_EQ(io_write_snapshot(dir.c_str(), name, r, &m, file, &err), SPH_OK) << err.msg;
    return file;
}

size_t count_of(const std::string &hay, const std::string &needle)
{
    size_t n = 0;
    for (size_t p = hay.find(needle); p != std::string::npos; p = hay.find(needle, p + 1))
        n++;
    return n;
}

// A minimal 3D (or 2D) particle registry as the simulation would output it.
void add_particles(fields_registry *r, int dim, size_t n)
{
    ASSERT_GE(fields_add(r, "position", "m", FIELD_F64, dim, kRW | FIELD_SORT), 0);
    ASSERT_GE(fields_add(r, "velocity", "m/s", FIELD_F64, dim, kRW | FIELD_SORT), 0);
    ASSERT_GE(fields_add(r, "density", "kg/m^3", FIELD_F64, 1, FIELD_OUTPUT), 0);
    ASSERT_GE(fields_add(r, "id", "1", FIELD_I64, 1, kRW), 0);
    ASSERT_GE(fields_add(r, "surface", "1", FIELD_U8, 1, FIELD_OUTPUT), 0);
    ASSERT_TRUE(fields_resize(r, n));
    fill_random(r, 7);
}

} // namespace

TEST(IoSnapshot, RoundTripIsBitExactForEveryTypeAndWidth)
{
    std::string dir = make_temp_dir("io_roundtrip");
    ASSERT_FALSE(dir.empty());
    Registry w;
    add_all_kinds(&w.r, kRW);
    ASSERT_GE(fields_add(&w.r, "output_only", "Pa", FIELD_F64, 1, FIELD_OUTPUT), 0);
    ASSERT_GE(fields_add(&w.r, "internal", "1", FIELD_F64, 1, FIELD_SORT), 0);
    ASSERT_TRUE(fields_resize(&w.r, 1237));
    fill_random(&w.r, 42);

    // A scene text well beyond the 64 KiB attribute limit of HDF5's compact storage.
    std::string text;
    while (text.size() < 150000)
        text += "fluid:\n  spacing: 0.02  # Müller's poly6 & <kernels>\n";
    io_meta m = make_meta(100, 3, "round_trip", text.c_str());
    const double carry[3] = {1.5, -0.0, 1e-300};
    const int64_t rng_state[16] = {1, -2, 3, INT64_MIN, INT64_MAX, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16};
    const int64_t one = 77;
    io_meta_put_d(&m, "carry", carry, 3);
    io_meta_put_l(&m, "rng_state", rng_state, 16);
    io_meta_put_l(&m, "next_id", &one, 1);
    io_meta_put_s(&m, "kernel_density", "poly6");
    double h = 0.04;
    io_meta_put_d(&m, "smoothing_length", &h, 1);

    std::string file = write_one(dir, "round_trip", &w.r, m);
    EXPECT_EQ(file, "round_trip_000100.h5");

    Registry rd;
    add_all_kinds(&rd.r, kRW);
    ASSERT_GE(fields_add(&rd.r, "output_only", "Pa", FIELD_F64, 1, FIELD_OUTPUT), 0);
    io_meta got;
    char *strings = nullptr;
    sph_error err = {{0}};
    ASSERT_EQ(io_read_snapshot((dir + "/" + file).c_str(), &rd.r, &got, &strings, &err), SPH_OK)
        << err.msg;
    ASSERT_EQ(rd.r.n, w.r.n);
    for (int k = 0; k < 9; k++) {
        SCOPED_TRACE(w.r.f[k].name);
        ASSERT_STREQ(rd.r.f[k].name, w.r.f[k].name);
        EXPECT_EQ(std::memcmp(rd.r.f[k].data, w.r.f[k].data, w.r.n * elem_bytes(w.r.f[k])), 0);
    }
    // Not RESTART: not read back (zero after the resize).
    const double *oo = static_cast<const double *>(rd.r.f[9].data);
    for (size_t i = 0; i < rd.r.n; i++)
        ASSERT_EQ(oo[i], 0.0);

    EXPECT_EQ(std::memcmp(&got.time, &m.time, sizeof m.time), 0);
    EXPECT_EQ(std::memcmp(&got.dt, &m.dt, sizeof m.dt), 0);
    EXPECT_EQ(got.step, 100);
    EXPECT_EQ(got.dim, 3);
    EXPECT_STREQ(got.scene_name, "round_trip");
    EXPECT_EQ(std::string(got.scene_text), text);
    const io_attr *a = io_meta_get(&got, "carry");
    ASSERT_NE(a, nullptr);
    EXPECT_EQ(a->is_int, IO_ATTR_DOUBLE);
    ASSERT_EQ(a->count, 3);
    EXPECT_EQ(std::memcmp(a->d, carry, sizeof carry), 0);
    a = io_meta_get(&got, "rng_state");
    ASSERT_NE(a, nullptr);
    EXPECT_EQ(a->is_int, IO_ATTR_INT);
    ASSERT_EQ(a->count, 16);
    EXPECT_EQ(std::memcmp(a->l, rng_state, sizeof rng_state), 0);
    a = io_meta_get(&got, "next_id");
    ASSERT_NE(a, nullptr);
    EXPECT_EQ(a->count, 1);
    EXPECT_EQ(a->l[0], 77);
    a = io_meta_get(&got, "kernel_density");
    ASSERT_NE(a, nullptr);
    EXPECT_EQ(a->is_int, IO_ATTR_STRING);
    EXPECT_STREQ(a->s, "poly6");
    a = io_meta_get(&got, "smoothing_length");
    ASSERT_NE(a, nullptr);
    EXPECT_EQ(a->d[0], 0.04);
    // The fixed attributes are not duplicated into attrs.
    EXPECT_EQ(io_meta_get(&got, "time"), nullptr);
    EXPECT_EQ(io_meta_get(&got, "particle_count"), nullptr);
    EXPECT_EQ(io_meta_get(&got, "version"), nullptr);
    free(strings);
}

TEST(IoSnapshot, InfoNamesTypesShapesAndUnits)
{
    std::string dir = make_temp_dir("io_info");
    Registry w;
    add_all_kinds(&w.r, kRW);
    ASSERT_TRUE(fields_resize(&w.r, 10));
    io_meta m = make_meta(3, 2, "info", "x: 1\n");
    std::string file = write_one(dir, "info", &w.r, m);
    char *text = nullptr;
    sph_error err = {{0}};
    ASSERT_EQ(io_snapshot_info((dir + "/" + file).c_str(), &text, &err), SPH_OK) << err.msg;
    std::string s(text);
    free(text);
    EXPECT_NE(s.find("particles: 10"), std::string::npos) << s;
    EXPECT_NE(s.find("dimension: 2"), std::string::npos) << s;
    EXPECT_NE(s.find("version: " SPH_VERSION_STRING), std::string::npos) << s;
    EXPECT_NE(s.find("scene: info"), std::string::npos) << s;
    // Stored types: F64LE, I64, U8, and shapes N or N x c, each with its unit.
    EXPECT_NE(s.find("/particles/f64_1"), std::string::npos) << s;
    EXPECT_NE(s.find("float64  10  [m/s]"), std::string::npos) << s;
    EXPECT_NE(s.find("float64  10 x 3  [m/s]"), std::string::npos) << s;
    EXPECT_NE(s.find("int64    10 x 2  [m/s]"), std::string::npos) << s;
    EXPECT_NE(s.find("uint8    10 x 3  [m/s]"), std::string::npos) << s;
    EXPECT_NE(s.find("/particles/index"), std::string::npos) << s;
}

TEST(IoSnapshot, TemporaryIsGoneAndFinalFileExists)
{
    std::string dir = make_temp_dir("io_atomic");
    Registry w;
    add_particles(&w.r, 3, 50);
    io_meta m = make_meta(20, 3, "atomic", "");
    std::string file = write_one(dir, "atomic", &w.r, m);
    EXPECT_TRUE(file_exists(dir + "/" + file));
    EXPECT_FALSE(file_exists(dir + "/" + file + ".tmp"));
    std::vector<std::string> names = list_dir(dir);
    ASSERT_EQ(names.size(), 1u);
    EXPECT_EQ(names[0], "atomic_000020.h5");
}

TEST(IoSnapshot, MissingRestartFieldIsAnInputErrorNamingTheDataset)
{
    std::string dir = make_temp_dir("io_missing");
    Registry w;
    ASSERT_GE(fields_add(&w.r, "position", "m", FIELD_F64, 3, kRW), 0);
    ASSERT_TRUE(fields_resize(&w.r, 20));
    io_meta m = make_meta(0, 3, "missing", "");
    std::string path = dir + "/" + write_one(dir, "missing", &w.r, m);

    Registry rd;
    ASSERT_GE(fields_add(&rd.r, "position", "m", FIELD_F64, 3, kRW), 0);
    ASSERT_GE(fields_add(&rd.r, "velocity", "m/s", FIELD_F64, 3, kRW), 0);
    io_meta got;
    char *strings = nullptr;
    sph_error err = {{0}};
    EXPECT_EQ(io_read_snapshot(path.c_str(), &rd.r, &got, &strings, &err), SPH_ERR_INPUT);
    EXPECT_NE(std::string(err.msg).find(path), std::string::npos) << err.msg;
    EXPECT_NE(std::string(err.msg).find("dataset /particles/velocity missing"), std::string::npos)
        << err.msg;
    EXPECT_EQ(strings, nullptr);
    EXPECT_EQ(rd.r.n, 0u); // nothing read before every dataset passed
}

TEST(IoSnapshot, WrongComponentsOrTypeIsAShapeOrTypeMismatch)
{
    std::string dir = make_temp_dir("io_shape");
    Registry w;
    ASSERT_GE(fields_add(&w.r, "velocity", "m/s", FIELD_F64, 2, kRW), 0);
    ASSERT_GE(fields_add(&w.r, "id", "1", FIELD_F64, 1, kRW), 0);
    ASSERT_TRUE(fields_resize(&w.r, 5));
    io_meta m = make_meta(0, 2, "shape", "");
    std::string path = dir + "/" + write_one(dir, "shape", &w.r, m);

    io_meta got;
    char *strings = nullptr;
    sph_error err = {{0}};
    {
        Registry rd;
        ASSERT_GE(fields_add(&rd.r, "velocity", "m/s", FIELD_F64, 3, kRW), 0);
        EXPECT_EQ(io_read_snapshot(path.c_str(), &rd.r, &got, &strings, &err), SPH_ERR_INPUT);
        EXPECT_NE(std::string(err.msg).find("/particles/velocity shape mismatch"),
                  std::string::npos)
            << err.msg;
    }
    {
        Registry rd;
        ASSERT_GE(fields_add(&rd.r, "id", "1", FIELD_I64, 1, kRW), 0);
        EXPECT_EQ(io_read_snapshot(path.c_str(), &rd.r, &got, &strings, &err), SPH_ERR_INPUT);
        EXPECT_NE(std::string(err.msg).find("/particles/id type mismatch"), std::string::npos)
            << err.msg;
    }
}

TEST(IoSnapshot, AFileWithoutASealIsRefusedNamingIt)
{
    std::string dir = make_temp_dir("io_unreadable");
    std::string path = dir + "/not_a_snapshot.h5";
    ASSERT_EQ(io_write_text_atomic(path.c_str(), "plain text\n", nullptr), SPH_OK);
    Registry rd;
    io_meta got;
    char *strings = nullptr;
    sph_error err = {{0}};
    EXPECT_EQ(io_read_snapshot(path.c_str(), &rd.r, &got, &strings, &err), SPH_ERR_INPUT);
    EXPECT_NE(std::string(err.msg).find(path + ": no libsph seal in its first 512 bytes"),
              std::string::npos)
        << err.msg;
}

TEST(IoSnapshot, NonexistentDirectoryFailsWithMessageAndLeavesNothing)
{
    std::string dir = make_temp_dir("io_nodir");
    std::string target = dir + "/no/such/dir";
    Registry w;
    add_particles(&w.r, 3, 10);
    io_meta m = make_meta(100, 3, "dam", "");
    char file[1024] = "unchanged";
    sph_error err = {{0}};
    EXPECT_EQ(io_write_snapshot(target.c_str(), "dam", &w.r, &m, file, &err), SPH_ERR_RUNTIME);
    // The serial writer makes the file in memory and writes its image itself.
    EXPECT_NE(std::string(err.msg).find("cannot create " + target + "/dam_000100.h5.tmp: No such"),
              std::string::npos)
        << err.msg;
    EXPECT_STREQ(file, "unchanged");
    EXPECT_TRUE(list_dir(dir).empty());
}

TEST(IoSnapshot, ReservedAttributeNamesAreRejected)
{
    std::string dir = make_temp_dir("io_reserved");
    Registry w;
    add_particles(&w.r, 3, 4);
    io_meta m = make_meta(1, 3, "res", "");
    const double t = 1;
    io_meta_put_d(&m, "time", &t, 1);
    sph_error err = {{0}};
    EXPECT_EQ(io_write_snapshot(dir.c_str(), "res", &w.r, &m, nullptr, &err), SPH_ERR_INPUT);
    EXPECT_NE(std::string(err.msg).find("'time'"), std::string::npos) << err.msg;
    EXPECT_TRUE(list_dir(dir).empty());
}

TEST(IoSnapshot, EmptyRegistryWritesAndReads)
{
    std::string dir = make_temp_dir("io_empty");
    Registry w;
    add_particles(&w.r, 3, 0);
    io_meta m = make_meta(0, 3, "empty", "");
    std::string path = dir + "/" + write_one(dir, "empty", &w.r, m);
    Registry rd;
    add_particles(&rd.r, 3, 3);
    io_meta got;
    char *strings = nullptr;
    sph_error err = {{0}};
    ASSERT_EQ(io_read_snapshot(path.c_str(), &rd.r, &got, &strings, &err), SPH_OK) << err.msg;
    EXPECT_EQ(rd.r.n, 0u);
    free(strings);
}

namespace {
// Writes snapshots at `steps` and adds each to a series; returns the xdmf text.
std::string write_series(const std::string &dir, const char *name, int dim, size_t n,
                         const std::vector<long> &steps, io_series *s)
{
    Registry w;
    add_particles(&w.r, dim, n);
    for (long step : steps) {
        io_meta m = make_meta(step, dim, name, "");
        std::string file = write_one(dir, name, &w.r, m);
        sph_error err = {{0}};
        EXPECT_EQ(io_series_add(s, dir.c_str(), name, m.time, step, n, file.c_str(), &err),
                  SPH_OK)
            << err.msg;
    }
    return read_file(dir + "/" + name + ".xdmf");
}
} // namespace

TEST(IoSeries, XdmfIsATemporalCollectionOfPolyvertexGrids)
{
    std::string dir = make_temp_dir("io_xdmf3");
    io_series s;
    std::memset(&s, 0, sizeof s);
    std::string x = write_series(dir, "dam", 3, 37, {0, 10, 20}, &s);
    EXPECT_NE(x.find("Version=\"3.0\""), std::string::npos);
    EXPECT_EQ(count_of(x, "CollectionType=\"Temporal\""), 1u);
    EXPECT_EQ(count_of(x, "GridType=\"Uniform\""), 3u);
    EXPECT_EQ(count_of(x, "<Time Value="), 3u);
    EXPECT_EQ(x.find("TimeType"), std::string::npos);
    EXPECT_EQ(count_of(x, "TopologyType=\"Polyvertex\" NumberOfElements=\"37\" "
                          "NodesPerElement=\"1\""),
              3u);
    // Explicit connectivity, 8-byte integers.
    EXPECT_EQ(count_of(x, "<DataItem Dimensions=\"37\" NumberType=\"Int\" Precision=\"8\" "
                          "Format=\"HDF\">dam_000010.h5:/particles/index</DataItem>"),
              1u);
    EXPECT_EQ(count_of(x, "GeometryType=\"XYZ\""), 3u);
    EXPECT_EQ(count_of(x, "<DataItem Dimensions=\"37 3\" NumberType=\"Float\" Precision=\"8\" "
                          "Format=\"HDF\">dam_000020.h5:/particles/position</DataItem>"),
              1u);
    // Fields taken from the first snapshot: every dataset but position and index.
    EXPECT_EQ(count_of(x, "<Attribute Name=\"velocity\" AttributeType=\"Vector\""), 3u);
    EXPECT_EQ(count_of(x, "<Attribute Name=\"density\" AttributeType=\"Scalar\""), 3u);
    EXPECT_EQ(count_of(x, "<Attribute Name=\"id\""), 3u);
    EXPECT_EQ(count_of(x, "NumberType=\"UChar\" Precision=\"1\""), 3u);
    EXPECT_EQ(count_of(x, "Name=\"index\""), 0u);
    // Every 8-byte item says so.
    EXPECT_EQ(count_of(x, "Precision=\"8\""), 3u * 5u);
    // Relative paths only.
    EXPECT_EQ(x.find(dir), std::string::npos);
    const std::string hdf = "Format=\"HDF\">";
    size_t items = 0;
    for (size_t p = x.find(hdf); p != std::string::npos; p = x.find(hdf, p + 1), items++) {
        std::string ref = x.substr(p + hdf.size(), x.find(':', p + hdf.size()) - p - hdf.size());
        EXPECT_EQ(ref.find('/'), std::string::npos) << ref;
        EXPECT_EQ(ref.rfind("dam_", 0), 0u) << ref;
    }
    EXPECT_EQ(items, 3u * 6u);
    EXPECT_FALSE(file_exists(dir + "/dam.xdmf.tmp"));
    // Times in grid order, readable.
    EXPECT_LT(x.find("dam_000000\""), x.find("dam_000010\""));
    EXPECT_NE(x.find("<Time Value=\"0.3333333333333333\"/>"), std::string::npos) << x;
    io_series_free(&s);
}

TEST(IoSeries, TwoDimensionalSeriesUsesXYGeometry)
{
    std::string dir = make_temp_dir("io_xdmf2");
    io_series s;
    std::memset(&s, 0, sizeof s);
    std::string x = write_series(dir, "flat", 2, 12, {0, 5}, &s);
    EXPECT_EQ(s.dim, 2);
    EXPECT_EQ(count_of(x, "GeometryType=\"XY\""), 2u);
    EXPECT_EQ(x.find("XYZ"), std::string::npos);
    EXPECT_EQ(count_of(x, "Dimensions=\"12 2\" NumberType=\"Float\" Precision=\"8\" "
                          "Format=\"HDF\">flat_000005.h5:/particles/position"),
              1u);
    EXPECT_EQ(count_of(x, "<Attribute Name=\"velocity\" AttributeType=\"Vector\""), 2u);
    io_series_free(&s);
}

TEST(IoSeries, CallerFieldListIsUsedAsGiven)
{
    std::string dir = make_temp_dir("io_xdmf_fields");
    io_series s;
    std::memset(&s, 0, sizeof s);
    s.dim = 3;
    s.nfields = 1;
    std::strcpy(s.field_name[0], "density");
    s.field_ncomp[0] = 1;
    s.field_type[0] = 'd';
    std::string x = write_series(dir, "f", 3, 4, {0}, &s);
    EXPECT_EQ(count_of(x, "<Attribute "), 1u);
    EXPECT_EQ(count_of(x, "<Attribute Name=\"density\""), 1u);
    io_series_free(&s);
}

TEST(IoSeries, ScanRebuildsSortedEntriesUpToMaxStepAndRestartDropsLaterOnes)
{
    std::string dir = make_temp_dir("io_scan");
    io_series s;
    std::memset(&s, 0, sizeof s);
    write_series(dir, "run", 3, 9, {0, 10, 20, 30}, &s);
    io_series_free(&s);
    // Things that are not snapshots of this series.
    ASSERT_EQ(io_write_text_atomic((dir + "/run_energy.csv").c_str(), "x\n", nullptr), SPH_OK);
    ASSERT_EQ(io_write_text_atomic((dir + "/run_000040.h5.tmp").c_str(), "x\n", nullptr), SPH_OK);
    ASSERT_EQ(io_write_text_atomic((dir + "/run_000050.h5").c_str(), "torn\n", nullptr), SPH_OK);

    io_series r;
    std::memset(&r, 0, sizeof r);
    sph_error err = {{0}};
    ASSERT_EQ(io_series_scan(&r, dir.c_str(), "run", 20, &err), SPH_OK) << err.msg;
    ASSERT_EQ(r.count, 3);
    for (int i = 0; i < 3; i++) {
        EXPECT_EQ(r.e[i].step, 10L * i);
        EXPECT_EQ(r.e[i].n, 9u);
        EXPECT_EQ(r.e[i].time, 0.1 * (double)(10 * i) + 1.0 / 3.0);
        EXPECT_EQ(std::string(r.e[i].file), "run_" + std::string(i == 0 ? "000000" : i == 1 ? "000010" : "000020") + ".h5");
    }
    EXPECT_EQ(r.dim, 3);
    EXPECT_GT(r.nfields, 0);

    // A restarted run writes step 20 again: the old 20 and 30 are gone from the series.
    ASSERT_EQ(io_series_add(&r, dir.c_str(), "run", 5.0, 20, 9, "run_000020.h5", &err), SPH_OK)
        << err.msg;
    ASSERT_EQ(r.count, 3);
    std::string x = read_file(dir + "/run.xdmf");
    EXPECT_EQ(count_of(x, "<Time Value="), 3u);
    EXPECT_EQ(x.find("run_000030.h5"), std::string::npos);
    EXPECT_NE(x.find("<Time Value=\"5\"/>"), std::string::npos);
    io_series_free(&r);
}

namespace {
io_energy_row row_for(long step)
{
    io_energy_row r;
    std::memset(&r, 0, sizeof r);
    r.step = step;
    r.time = step / 3.0;
    r.dt = 1.0 / 3.0;
    r.kinetic = 0.1 * step;
    r.potential = -1e-17 * step;
    r.internal = std::nextafter(1.0, 2.0);
    r.total = r.kinetic + r.potential + r.internal;
    r.wall_loss = 1e-300;
    r.alpha_mean = 0.999;
    r.alpha_min = 0.5;
    r.alpha_clamped_fraction = 0.25;
    r.carry_left = -0.0;
    r.forced_work = 2.0 / 3.0;
    r.particles = 1000 + (size_t)step;
    r.ranks = 3;
    r.imbalance = 1.0625;
    r.wall_seconds = 0.125;
    return r;
}

std::vector<std::string> lines_of(const std::string &text)
{
    std::vector<std::string> out;
    std::stringstream ss(text);
    std::string l;
    while (std::getline(ss, l))
        out.push_back(l);
    return out;
}

const char *kHeader = "step,time,dt,kinetic,potential,internal,total,wall_loss,alpha_mean,"
                      "alpha_min,alpha_clamped_fraction,carry_left,forced_work,particles,"
                      "ranks,imbalance,wall_seconds";
} // namespace

TEST(IoEnergy, HeaderThenRoundTrippableLines)
{
    std::string dir = make_temp_dir("io_energy");
    io_energy_log log;
    sph_error err = {{0}};
    ASSERT_EQ(io_energy_open(&log, dir.c_str(), "e", 0, 0, 0, &err), SPH_OK) << err.msg;
    for (long s = 0; s < 3; s++) {
        io_energy_row r = row_for(s);
        ASSERT_EQ(io_energy_write(&log, &r, &err), SPH_OK) << err.msg;
    }
    // Flushed per line: readable before close.
    std::vector<std::string> l = lines_of(read_file(dir + "/e_energy.csv"));
    ASSERT_EQ(l.size(), 4u);
    io_energy_close(&log);
    EXPECT_EQ(l[0], kHeader);
    io_energy_row want = row_for(2);
    std::vector<double> v;
    std::stringstream ss(l[3]);
    std::string cell;
    while (std::getline(ss, cell, ','))
        v.push_back(std::strtod(cell.c_str(), nullptr));
    ASSERT_EQ(v.size(), 17u);
    EXPECT_EQ(v[0], 2.0);
    EXPECT_EQ(v[1], want.time);
    EXPECT_EQ(v[2], want.dt);
    EXPECT_EQ(v[4], want.potential);
    EXPECT_EQ(v[5], want.internal);
    EXPECT_EQ(v[6], want.total);
    EXPECT_EQ(v[7], want.wall_loss);
    EXPECT_EQ(v[12], want.forced_work);
    EXPECT_EQ(v[13], 1002.0);
    EXPECT_EQ(v[14], 3.0);
    EXPECT_EQ(v[15], want.imbalance);
    EXPECT_EQ(v[16], want.wall_seconds);
}

TEST(IoEnergy, RestartKeepsEarlierStepsAndAppends)
{
    std::string dir = make_temp_dir("io_energy_restart");
    io_energy_log log;
    sph_error err = {{0}};
    ASSERT_EQ(io_energy_open(&log, dir.c_str(), "e", 0, 0, 0, &err), SPH_OK) << err.msg;
    for (long s = 0; s < 10; s++) {
        io_energy_row r = row_for(s);
        ASSERT_EQ(io_energy_write(&log, &r, &err), SPH_OK);
    }
    io_energy_close(&log);
    // A killed run leaves a torn last line.
    std::string path = dir + "/e_energy.csv";
    FILE *fp = std::fopen(path.c_str(), "a");
    ASSERT_NE(fp, nullptr);
    std::fputs("10,3.3333", fp);
    std::fclose(fp);

    ASSERT_EQ(io_energy_open(&log, dir.c_str(), "e", 1, 5, 0, &err), SPH_OK) << err.msg;
    for (long s = 5; s < 8; s++) {
        io_energy_row r = row_for(s);
        ASSERT_EQ(io_energy_write(&log, &r, &err), SPH_OK);
    }
    io_energy_close(&log);
    std::vector<std::string> l = lines_of(read_file(path));
    ASSERT_EQ(l.size(), 9u);
    EXPECT_EQ(l[0], kHeader);
    for (long s = 0; s < 8; s++)
        EXPECT_EQ(std::strtol(l[(size_t)s + 1].c_str(), nullptr, 10), s) << l[(size_t)s + 1];
    EXPECT_FALSE(file_exists(path + ".tmp"));

    // Appending to a log that does not exist starts one.
    ASSERT_EQ(io_energy_open(&log, dir.c_str(), "fresh", 1, 100, 0, &err), SPH_OK) << err.msg;
    io_energy_close(&log);
    EXPECT_EQ(read_file(dir + "/fresh_energy.csv"), std::string(kHeader) + "\n");
}

TEST(IoEnergy, UnwritableDirectoryFails)
{
    std::string dir = make_temp_dir("io_energy_nodir");
    io_energy_log log;
    sph_error err = {{0}};
    EXPECT_EQ(io_energy_open(&log, (dir + "/missing").c_str(), "e", 0, 0, 0, &err), SPH_ERR_RUNTIME);
    EXPECT_NE(std::string(err.msg).find(dir + "/missing/e_energy.csv"), std::string::npos)
        << err.msg;
    EXPECT_EQ(log.fp, nullptr);
}

TEST(IoText, AtomicWriteReplacesWholeFile)
{
    std::string dir = make_temp_dir("io_text");
    std::string path = dir + "/used.yaml";
    sph_error err = {{0}};
    ASSERT_EQ(io_write_text_atomic(path.c_str(), "a: 1\nb: 2\n", &err), SPH_OK) << err.msg;
    ASSERT_EQ(io_write_text_atomic(path.c_str(), "c: 3\n", &err), SPH_OK) << err.msg;
    EXPECT_EQ(read_file(path), "c: 3\n");
    EXPECT_EQ(list_dir(dir).size(), 1u);
    EXPECT_EQ(io_write_text_atomic((dir + "/no/x.yaml").c_str(), "x", &err), SPH_ERR_RUNTIME);
    EXPECT_NE(std::string(err.msg).find(dir + "/no/x.yaml.tmp"), std::string::npos) << err.msg;
}

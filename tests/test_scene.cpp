// Scene files: defaults from the key table, error messages (file:line and key) for every
// malformed scene in tests/bad_scenes, --set overrides, the resolved dump and its
// provenance comments, and the shipped scenes in drivers/scenes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <string>
#include <vector>

#include "model.h"
#include "scene/scene.h"
#include "test_util.h"

// Defined in scene/keys.c next to the key table (the README's table is generated from it).

namespace {

const std::string kScenesDir = std::string(SPH_SOURCE_DIR) + "/drivers/scenes";
const std::string kBadDir = std::string(SPH_SOURCE_DIR) + "/tests/bad_scenes";

const char *kMinimal3D = R"(scene:
  name: mini
domain:
  lo: [0, 0, 0]
  hi: [1, 2, 3]
fluid:
  spacing: 0.1
  blocks:
    - lo: [0, 0, 0]
      hi: [0.5, 0.5, 0.5]
run:
  end_time: 1
)";

const char *kMinimal2D = R"(scene:
  name: mini2
  dimension: 2
domain:
  lo: [-1, 0]
  hi: [1, 1]
fluid:
  spacing: 0.05
  blocks:
    - lo: [-0.5, 0]
      hi: [0.5, 0.5]
run:
  end_time: 1
)";

// Owns a scene and its error slot; frees the scene whatever happened.
struct Scene {
    scene s;
    sph_error err;
    Scene()
    {
        std::memset(&s, 0, sizeof s);
        std::memset(&err, 0, sizeof err);
    }
    ~Scene() { scene_free(&s); }
    Scene(const Scene &) = delete;
    Scene &operator=(const Scene &) = delete;
    sph_status parse(const std::string &text, const char *file = "test.yaml")
    {
        scene_free(&s);
        return scene_parse(&s, text.c_str(), file, &err);
    }
    sph_status load(const std::string &path)
    {
        scene_free(&s);
        return scene_load_file(&s, path.c_str(), &err);
    }
    sph_status set(const char *key, const char *value) { return scene_set(&s, key, value, &err); }
    sph_status finalize() { return model_finalize_scene(&s, 0, 0, &err); }
    std::string dump() const
    {
        char *d = scene_dump(&s);
        std::string out = d ? d : "";
        std::free(d);
        return out;
    }
    std::string msg() const { return err.msg; }
};

bool contains(const std::string &hay, const std::string &needle)
{
    return hay.find(needle) != std::string::npos;
}

bool ends_with(const std::string &s, const std::string &tail)
{
    return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

// Byte-wise equality of two scenes apart from where they came from (file, text, priv).
// Both were zero-filled by scene_parse, so padding compares equal.
bool same_values(const scene &a, const scene &b)
{
    scene x, y;
    std::memcpy(&x, &a, sizeof x);
    std::memcpy(&y, &b, sizeof y);
    std::memset(x.file, 0, sizeof x.file);
    std::memset(y.file, 0, sizeof y.file);
    x.text = y.text = nullptr;
    x.priv = y.priv = nullptr;
    x.geom = y.geom = nullptr; // the shapes built from the keys: compared through them
    return std::memcmp(&x, &y, sizeof x) == 0;
}

// The dump without its comments: what two equal scenes must share.
std::string strip_comments(const std::string &dump)
{
    std::istringstream in(dump);
    std::string line, out;
    while (std::getline(in, line)) {
        if (!line.empty() && line[0] == '#')
            continue;
        size_t c = line.find("  # ");
        out += line.substr(0, c) + "\n";
    }
    return out;
}

std::vector<std::string> yaml_files(const std::string &dir)
{
    std::vector<std::string> out;
    for (const std::string &n : sphtest::list_dir(dir))
        if (ends_with(n, ".yaml"))
            out.push_back(n);
    std::sort(out.begin(), out.end());
    return out;
}

// Particles a scene starts with or emits, assuming lattice points spacing apart filling each
// box: a size estimate for "cheap" and "large" checks, not the simulation's exact count.
double particle_estimate(const scene &s)
{
    double total = 0.0;
    for (int k = 0; k < s.nblocks; k++) {
        const scene_block &b = s.blocks[k];
        double sp = b.spacing > 0 ? b.spacing : s.spacing, n = 1.0;
        for (int a = 0; a < s.dim; a++)
            n *= std::floor((b.box.hi[a] - b.box.lo[a]) / sp + 1e-9);
        total += n;
    }
    for (int k = 0; k < s.nemitters; k++) {
        const scene_emitter &e = s.emitters[k];
        double stop = e.stop >= 0 ? std::min(e.stop, s.t_end) : s.t_end;
        total += e.rate * std::max(0.0, stop - e.start);
    }
    for (int k = 0; k < s.ninlets; k++) { // every lattice layer let in by the end (upper bound)
        const scene_inlet &in = s.inlets[k];
        double sp = in.spacing > 0 ? in.spacing : s.spacing, across = 1.0, u = 0.0;
        for (int a = 0; a < s.dim; a++) {
            if (in.box.lo[a] == in.box.hi[a])
                u = std::fabs(in.velocity[a]);
            else
                across *= std::floor((in.box.hi[a] - in.box.lo[a]) / sp + 1e-9);
        }
        double stop = in.stop >= 0 ? std::min(in.stop, s.t_end) : s.t_end;
        total += across * (std::floor(std::max(0.0, stop - in.start) * u / sp) + 1.0);
    }
    return total;
}

// Every key path of the table, from the generated Markdown (first column).
std::vector<std::string> table_keys()
{
    char *md = scene_keys_markdown();
    std::vector<std::string> keys;
    if (!md)
        return keys;
    std::istringstream in(md);
    std::free(md);
    std::string line;
    while (std::getline(in, line)) {
        size_t a = line.find("| `");
        if (a != 0)
            continue;
        size_t b = line.find('`', 3);
        keys.push_back(line.substr(3, b - 3));
    }
    return keys;
}

// The dump line of section.key (top-level keys only), or "" if absent.
std::string dump_line(const std::string &dump, const std::string &path)
{
    size_t dot = path.find('.');
    std::string sec = path.substr(0, dot), key = path.substr(dot + 1);
    size_t at = dump.find("\n" + sec + ":\n");
    if (at == std::string::npos)
        return "";
    std::istringstream in(dump.substr(at + sec.size() + 3));
    std::string line;
    while (std::getline(in, line)) {
        if (line.empty() || line[0] != ' ')
            break; // next section
        if (line.rfind("  " + key + ":", 0) == 0)
            return line;
    }
    return "";
}

} // namespace

// ------------------------------------------------------------------------------------
// Defaults

TEST(SceneDefaults, MinimalSceneTakesEveryDefaultFromTheTable)
{
    Scene sc;
    ASSERT_EQ(sc.parse(kMinimal3D), SPH_OK) << sc.msg();
    const scene &s = sc.s;
    EXPECT_STREQ(s.name, "mini");
    EXPECT_STREQ(s.file, "test.yaml");
    ASSERT_NE(s.text, nullptr);
    EXPECT_STREQ(s.text, kMinimal3D);
    EXPECT_EQ(s.dim, 3);
    EXPECT_EQ(s.box_walls, 1);
    EXPECT_EQ(s.box_open_top, 0);
    EXPECT_DOUBLE_EQ(s.box_restitution, 0.01);
    EXPECT_EQ(s.nplanes, 0);
    EXPECT_DOUBLE_EQ(s.spacing, 0.1);
    EXPECT_DOUBLE_EQ(s.rest_density, 1000.0);
    EXPECT_DOUBLE_EQ(s.stiffness, 1000.0);
    EXPECT_DOUBLE_EQ(s.viscosity, 0.1);
    EXPECT_EQ(s.mass, 0.0);
    EXPECT_DOUBLE_EQ(s.mass_density, 1000.0);
    EXPECT_EQ(s.jitter, 0.0);
    EXPECT_EQ(s.seed, 1UL);
    EXPECT_EQ(s.h, 0.0);
    EXPECT_DOUBLE_EQ(s.h_factor, 2.0);
    EXPECT_EQ(s.k_density, KERNEL_POLY6);
    EXPECT_EQ(s.k_pressure, KERNEL_SPIKY);
    EXPECT_EQ(s.k_viscosity, KERNEL_VISCOSITY);
    EXPECT_EQ(s.k_colour, KERNEL_POLY6);
    ASSERT_EQ(s.nblocks, 1);
    EXPECT_EQ(s.blocks[0].spacing, 0.0);
    for (int a = 0; a < 3; a++)
        EXPECT_EQ(s.blocks[0].velocity[a], 0.0);
    EXPECT_EQ(s.nemitters, 0);
    EXPECT_EQ(s.use_viscosity, 1);
    EXPECT_EQ(s.use_xsph, 0);
    EXPECT_DOUBLE_EQ(s.xsph_eps, 0.4);
    EXPECT_EQ(s.use_internal_energy, 0);
    EXPECT_EQ(s.use_surface, 0);
    EXPECT_DOUBLE_EQ(s.surface_threshold, 7.0);
    EXPECT_EQ(s.gravity[0], 0.0);
    EXPECT_EQ(s.gravity[1], 0.0);
    EXPECT_DOUBLE_EQ(s.gravity[2], -9.81);
    EXPECT_EQ(s.nforces, 0);
    EXPECT_EQ(s.integrator, INTEG_EULER);
    EXPECT_DOUBLE_EQ(s.dt, 1e-3);
    EXPECT_EQ(s.adaptive, 0);
    EXPECT_DOUBLE_EQ(s.cfl, 0.4);
    EXPECT_EQ(s.hand_on, 1);
    EXPECT_DOUBLE_EQ(s.t_end, 1.0);
    EXPECT_EQ(s.max_steps, 0L);
    EXPECT_DOUBLE_EQ(s.output_interval, 0.05);
    EXPECT_EQ(s.nfields, 0);

    ASSERT_EQ(sc.finalize(), SPH_OK) << sc.msg();
    EXPECT_DOUBLE_EQ(s.h, 0.2); // h_factor * spacing
    EXPECT_EQ(s.mass, 0.0);     // derived by the simulation, not here
    for (int a = 0; a < 3; a++)
        EXPECT_EQ(s.floor_point[a], s.domain.lo[a]);
    EXPECT_DOUBLE_EQ(s.alpha_clamp_tol, 1e-9);
}

TEST(SceneDefaults, TwoDimensionalScenesHaveTwoComponentVectors)
{
    Scene sc;
    ASSERT_EQ(sc.parse(kMinimal2D), SPH_OK) << sc.msg();
    const scene &s = sc.s;
    EXPECT_EQ(s.dim, 2);
    EXPECT_EQ(s.gravity[0], 0.0);
    EXPECT_DOUBLE_EQ(s.gravity[1], -9.81);
    EXPECT_EQ(s.gravity[2], 0.0); // unused third components are 0
    EXPECT_EQ(s.domain.lo[2], 0.0);
    EXPECT_EQ(s.domain.hi[2], 0.0);
    EXPECT_EQ(s.blocks[0].box.hi[2], 0.0);
    ASSERT_EQ(sc.finalize(), SPH_OK) << sc.msg();
    EXPECT_DOUBLE_EQ(s.h, 0.1);
    EXPECT_EQ(s.floor_point[0], -1.0);
    EXPECT_EQ(s.floor_point[1], 0.0);
    EXPECT_EQ(s.floor_point[2], 0.0);
}

TEST(SceneDefaults, BuiltInDefaultIsTheShippedDamBreak)
{
    EXPECT_EQ(std::string(scene_default_text()),
              sphtest::read_file(kScenesDir + "/dam_break_3d.yaml"));
    Scene sc;
    ASSERT_EQ(sc.parse(scene_default_text(), "<built-in>"), SPH_OK) << sc.msg();
    ASSERT_EQ(sc.finalize(), SPH_OK) << sc.msg();
    const scene &s = sc.s;
    EXPECT_STREQ(s.name, "dam_break_3d");
    EXPECT_EQ(s.dim, 3);
    EXPECT_DOUBLE_EQ(s.domain.hi[0], 1.6);
    EXPECT_DOUBLE_EQ(s.domain.hi[1], 0.4);
    EXPECT_DOUBLE_EQ(s.domain.hi[2], 0.8);
    ASSERT_EQ(s.nblocks, 1);
    EXPECT_DOUBLE_EQ(s.blocks[0].box.hi[2], 0.6);
    EXPECT_NEAR(particle_estimate(s), 24696.0, 1.0);
    EXPECT_DOUBLE_EQ(s.gravity[2], -9.81);
    EXPECT_DOUBLE_EQ(s.viscosity, 0.5);
    EXPECT_NEAR(s.h, 0.028, 1e-15);
    EXPECT_EQ(s.integrator, INTEG_EULER);
    EXPECT_DOUBLE_EQ(s.dt, 2.8e-4);
    EXPECT_DOUBLE_EQ(s.t_end, 1.0);
    EXPECT_EQ(s.use_xsph, 1);
    EXPECT_DOUBLE_EQ(s.xsph_eps, 0.1);
}

// ------------------------------------------------------------------------------------
// Shipped scenes

TEST(SceneShipped, EveryShippedSceneParsesFinalizesAndIsSized)
{
    std::vector<std::string> files = yaml_files(kScenesDir);
    ASSERT_GE(files.size(), 11u);
    for (const std::string &f : files) {
        SCOPED_TRACE(f);
        Scene sc;
        ASSERT_EQ(sc.load(kScenesDir + "/" + f), SPH_OK) << sc.msg();
        ASSERT_EQ(sc.finalize(), SPH_OK) << sc.msg();
        const scene &s = sc.s;
        // The name is the output stem: keep it equal to the file's.
        EXPECT_EQ(std::string(s.name) + ".yaml", f);
        double n = particle_estimate(s), steps = s.t_end / s.dt;
        EXPECT_GT(n, 0.0);
        // The 2D validation scenes (dam breaks, hydrostatic tanks, the wave flume) may take
        // longer; the rest run in seconds.
        const bool validation = f.rfind("dam_break_2d", 0) == 0 || f.rfind("hydrostatic", 0) == 0 ||
                                f == "wave_flume_2d.yaml";
        if (s.dim == 2 && !validation) {
            EXPECT_LT(n * steps, 1e7) << "2D scenes other than dam_break_2d must stay cheap";
        }
        if (f == "dam_break_3d_large.yaml") {
            EXPECT_GE(n, 1e5);
        }
    }
}

TEST(SceneShipped, SeedExperimentsUseThePrintedParameters)
{
    Scene ref, mass, dt;
    ASSERT_EQ(ref.load(kScenesDir + "/block_in_box.yaml"), SPH_OK) << ref.msg();
    ASSERT_EQ(mass.load(kScenesDir + "/block_in_box_mass_stress.yaml"), SPH_OK) << mass.msg();
    ASSERT_EQ(dt.load(kScenesDir + "/block_in_box_dt_stress.yaml"), SPH_OK) << dt.msg();
    ASSERT_EQ(ref.finalize(), SPH_OK);
    ASSERT_EQ(mass.finalize(), SPH_OK);
    ASSERT_EQ(dt.finalize(), SPH_OK);
    const scene &s = ref.s;
    EXPECT_EQ(s.dim, 2);
    EXPECT_DOUBLE_EQ(s.domain.hi[0] - s.domain.lo[0], 1.2);
    EXPECT_NEAR(particle_estimate(s), 400.0, 0.5);
    EXPECT_EQ(s.rest_density, 0.0);
    EXPECT_DOUBLE_EQ(s.mass, 1.125);
    EXPECT_DOUBLE_EQ(s.viscosity, 1.0);
    EXPECT_EQ(s.use_xsph, 1);
    EXPECT_DOUBLE_EQ(s.xsph_eps, 0.4);
    EXPECT_DOUBLE_EQ(s.box_restitution, 0.01);
    EXPECT_DOUBLE_EQ(s.dt, 4e-3);
    EXPECT_EQ(s.integrator, INTEG_BOUNDED);
    EXPECT_DOUBLE_EQ(s.t_end, 4.0);
    EXPECT_DOUBLE_EQ(mass.s.mass, 1.5e-3);
    EXPECT_DOUBLE_EQ(dt.s.dt, 0.02);

    // The stress runs differ from the reference in that one key (and the name).
    scene m;
    std::memcpy(&m, &mass.s, sizeof m);
    m.mass = s.mass;
    std::memcpy(m.name, s.name, sizeof m.name);
    EXPECT_TRUE(same_values(m, s));
    std::memcpy(&m, &dt.s, sizeof m);
    m.dt = s.dt;
    std::memcpy(m.name, s.name, sizeof m.name);
    EXPECT_TRUE(same_values(m, s));
}

TEST(SceneShipped, ReadmeKeyTableIsGeneratedFromTheKeyTable)
{
    char *md = scene_keys_markdown();
    ASSERT_NE(md, nullptr);
    std::string table = md;
    std::free(md);
    std::string readme = sphtest::read_file(kScenesDir + "/README.md");
    const std::string begin = "<!-- keys:begin -->\n", end = "<!-- keys:end -->";
    size_t a = readme.find(begin), b = readme.find(end);
    ASSERT_NE(a, std::string::npos);
    ASSERT_NE(b, std::string::npos);
    const std::string written = readme.substr(a + begin.size(), b - a - begin.size());
    if (written != table) {
        // The table the key table generates, for the developer to paste between the markers.
        const std::string fresh = std::string(SPH_BINARY_DIR) + "/scene_keys.md";
        FILE *f = std::fopen(fresh.c_str(), "w");
        if (f) {
            std::fputs(table.c_str(), f);
            std::fclose(f);
        }
        ADD_FAILURE() << "drivers/scenes/README.md is out of date: replace the lines between "
                         "<!-- keys:begin --> and <!-- keys:end --> by " << fresh;
    }
    // Every shipped scene is listed in the README.
    for (const std::string &f : yaml_files(kScenesDir))
        EXPECT_TRUE(contains(readme, "`" + f + "`")) << f;
}

// ------------------------------------------------------------------------------------
// Malformed scenes

TEST(SceneBad, EveryBadSceneFailsNamingFileLineAndKey)
{
    std::vector<std::string> files = yaml_files(kBadDir);
    ASSERT_GE(files.size(), 30u);
    for (const std::string &f : files) {
        SCOPED_TRACE(f);
        std::string path = kBadDir + "/" + f;
        std::string text = sphtest::read_file(path);
        const std::string tag = "# expect: ";
        ASSERT_EQ(text.rfind(tag, 0), 0u) << "first line must be '# expect: <substring>'";
        std::string expect = text.substr(tag.size(), text.find('\n') - tag.size());
        ASSERT_FALSE(expect.empty());
        Scene sc;
        sph_status st = sc.load(path);
        if (st == SPH_OK)
            st = sc.finalize();
        EXPECT_EQ(st, SPH_ERR_INPUT);
        EXPECT_TRUE(contains(sc.msg(), expect)) << "message: " << sc.msg() << "\nexpected: "
                                                << expect;
        // Messages about a file start with the file's name as given.
        EXPECT_EQ(sc.msg().rfind(path + ":", 0), 0u) << sc.msg();
    }
}

TEST(SceneBad, FailedParseLeavesNothingToFree)
{
    Scene sc;
    EXPECT_EQ(sc.parse("scene: [unclosed\n", "x.yaml"), SPH_ERR_INPUT);
    EXPECT_TRUE(contains(sc.msg(), "x.yaml:")) << sc.msg();
    EXPECT_TRUE(contains(sc.msg(), "malformed YAML")) << sc.msg();
    EXPECT_EQ(sc.s.priv, nullptr);
    EXPECT_EQ(sc.s.text, nullptr);
    EXPECT_EQ(scene_dump(&sc.s), nullptr);
    EXPECT_EQ(sc.set("integrator.dt", "1"), SPH_ERR_INPUT);
}

TEST(SceneBad, UnreadableFileIsNamed)
{
    Scene sc;
    std::string path = kBadDir + "/no_such_scene.yaml";
    EXPECT_EQ(sc.load(path), SPH_ERR_INPUT);
    EXPECT_EQ(sc.msg().rfind(path + ": cannot open", 0), 0u) << sc.msg();
}

TEST(SceneBad, MessagesNameTheValueAndTheLimit)
{
    std::string text = kMinimal3D;
    text += "integrator:\n  dt: -0.001\n";
    Scene sc;
    EXPECT_EQ(sc.parse(text, "scenes/x.yaml"), SPH_ERR_INPUT);
    EXPECT_EQ(sc.msg(), "scenes/x.yaml:14: key 'integrator.dt': value -0.001 is below the "
                        "minimum 0 (exclusive)");
}

// ------------------------------------------------------------------------------------
// Overrides

TEST(SceneSet, OverridesTopLevelKeysOfEveryType)
{
    Scene sc;
    ASSERT_EQ(sc.parse(kMinimal3D), SPH_OK) << sc.msg();
    EXPECT_EQ(sc.set("integrator.dt", "2.5e-4"), SPH_OK) << sc.msg();
    EXPECT_EQ(sc.set("integrator.name", "energy-bounded"), SPH_OK) << sc.msg();
    EXPECT_EQ(sc.set("physics.xsph", "true"), SPH_OK) << sc.msg();
    EXPECT_EQ(sc.set("run.max_steps", "25"), SPH_OK) << sc.msg();
    EXPECT_EQ(sc.set("fluid.seed", "4294967295"), SPH_OK) << sc.msg();
    EXPECT_EQ(sc.set("scene.name", "other-name_2"), SPH_OK) << sc.msg();
    EXPECT_EQ(sc.set("physics.gravity", "[1, 0, -1]"), SPH_OK) << sc.msg();
    EXPECT_EQ(sc.set("kernel.pressure", "wendland_c2"), SPH_OK) << sc.msg();
    EXPECT_EQ(sc.set("output.fields", "[position, alpha]"), SPH_OK) << sc.msg();
    EXPECT_EQ(sc.set("scene.dimension", "3"), SPH_OK) << sc.msg(); // unchanged is fine
    const scene &s = sc.s;
    EXPECT_DOUBLE_EQ(s.dt, 2.5e-4);
    EXPECT_EQ(s.integrator, INTEG_BOUNDED);
    EXPECT_EQ(s.use_xsph, 1);
    EXPECT_EQ(s.max_steps, 25L);
    EXPECT_EQ(s.seed, 4294967295UL);
    EXPECT_STREQ(s.name, "other-name_2");
    EXPECT_EQ(s.gravity[0], 1.0);
    EXPECT_EQ(s.gravity[2], -1.0);
    EXPECT_EQ(s.k_pressure, KERNEL_WENDLAND);
    ASSERT_EQ(s.nfields, 2);
    EXPECT_STREQ(s.fields[0], "position");
    EXPECT_STREQ(s.fields[1], "alpha");
    EXPECT_EQ(sc.finalize(), SPH_OK) << sc.msg();
}

TEST(SceneSet, ListItemsAreAddressedByIndexAndOnePastTheEndAppends)
{
    Scene sc;
    ASSERT_EQ(sc.parse(kMinimal3D), SPH_OK) << sc.msg();
    EXPECT_EQ(sc.set("fluid.blocks.0.hi", "[0.4, 0.5, 0.6]"), SPH_OK) << sc.msg();
    EXPECT_DOUBLE_EQ(sc.s.blocks[0].box.hi[2], 0.6);
    EXPECT_EQ(sc.set("fluid.blocks.1.lo", "[0.6, 0, 0]"), SPH_OK) << sc.msg();
    EXPECT_EQ(sc.s.nblocks, 2);
    EXPECT_EQ(sc.set("fluid.blocks.1.hi", "[0.9, 0.5, 0.5]"), SPH_OK) << sc.msg();
    EXPECT_EQ(sc.set("fluid.blocks.1.velocity", "[0, 0, -1]"), SPH_OK) << sc.msg();
    EXPECT_EQ(sc.s.nblocks, 2);
    EXPECT_EQ(sc.s.blocks[1].spacing, 0.0); // defaults fill the new item
    EXPECT_EQ(sc.s.blocks[1].velocity[2], -1.0);
    EXPECT_EQ(sc.set("physics.forces.0.accel", "[1, 0, 0]"), SPH_OK) << sc.msg();
    EXPECT_EQ(sc.set("physics.forces.0.stop", "0.5"), SPH_OK) << sc.msg();
    EXPECT_EQ(sc.set("walls.planes.0.point", "[0, 0, 0]"), SPH_OK) << sc.msg();
    EXPECT_EQ(sc.set("walls.planes.0.normal", "[0, 0, 2]"), SPH_OK) << sc.msg();
    EXPECT_EQ(sc.set("fluid.emitters.0.lo", "[0.6, 0.6, 0.6]"), SPH_OK) << sc.msg();
    EXPECT_EQ(sc.set("fluid.emitters.0.hi", "[0.7, 0.7, 0.7]"), SPH_OK) << sc.msg();
    EXPECT_EQ(sc.set("fluid.emitters.0.rate", "100"), SPH_OK) << sc.msg();
    ASSERT_EQ(sc.finalize(), SPH_OK) << sc.msg();
    EXPECT_EQ(sc.s.nforces, 1);
    EXPECT_DOUBLE_EQ(sc.s.forces[0].stop, 0.5);
    EXPECT_EQ(sc.s.nplanes, 1);
    EXPECT_EQ(sc.s.planes[0].normal[2], 1.0); // normalised
    EXPECT_DOUBLE_EQ(sc.s.planes[0].restitution, 0.01);
    EXPECT_EQ(sc.s.nemitters, 1);
    EXPECT_DOUBLE_EQ(sc.s.emitters[0].stop, -1.0);
}

TEST(SceneSet, BadOverridesNameTheKeyAndLeaveTheSceneAsItWas)
{
    Scene sc;
    ASSERT_EQ(sc.parse(kMinimal3D), SPH_OK) << sc.msg();
    const std::string before = sc.dump();
    struct Case {
        const char *key, *value, *expect;
    } cases[] = {
        {"integrator.dt", "-1", "--set integrator.dt: value -1 is below the minimum 0 (exclusive)"},
        {"integrator.dt", "0", "--set integrator.dt: value 0 is at the minimum 0 (exclusive)"},
        {"integrator.dt", "fast", "--set integrator.dt: value 'fast' is not a number"},
        {"integrator.dt", "", "--set integrator.dt: no value given"},
        {"integrator.dt", "[1, 2", "--set integrator.dt: malformed value '[1, 2'"},
        {"integrator.name", "verlet", "--set integrator.name: value 'verlet' is not an integrator name"},
        {"kernel.density", "2", "names, not numbers"},
        {"physics.xsph", "maybe", "--set physics.xsph: value 'maybe' is not a boolean"},
        {"physics.gravity", "[0, -9.81]", "--set physics.gravity: expected 3 components (scene.dimension is 3), got 2"},
        {"physics.xsph_eps", "1.5", "--set physics.xsph_eps: value 1.5 is above the maximum 1"},
        {"fluid.jitter", "0.5", "--set fluid.jitter: value 0.5 is at the maximum 0.5 (exclusive)"},
        {"run.max_steps", "2.5", "--set run.max_steps: value 2.5 is not an integer"},
        {"scene.name", "a b", "--set scene.name: value 'a b' has the character ' '"},
        {"scene.dimension", "2", "--set scene.dimension: cannot change the dimension"},
        {"fluid.viscosty", "1", "--set fluid.viscosty: unknown key (did you mean 'fluid.viscosity'?)"},
        {"fluid.dt", "1", "(did you mean 'integrator.dt'?)"},
        {"nosuch.key", "1", "--set nosuch.key: unknown key"},
        {"fluid.blocks", "[]", "--set fluid.blocks: is a list"},
        {"fluid", "1", "--set fluid: is a section"},
        {"fluid.blocks.2.lo", "[0, 0, 0]", "--set fluid.blocks.2.lo: index 2 is past the end: fluid.blocks has 1 item (use index 1 to add one)"},
        {"fluid.blocks.x.lo", "[0, 0, 0]", "--set fluid.blocks.x.lo: expected an item index"},
        {"fluid.blocks.0", "[0, 0, 0]", "--set fluid.blocks.0: set one key of the block"},
        {"fluid.blocks.0.hl", "[0, 0, 0]", "--set fluid.blocks.0.hl: unknown key (did you mean 'fluid.blocks.0.hi'?)"},
        {"fluid.blocks.0.lo", "[0, 0]", "--set fluid.blocks.0.lo: expected 3 components"},
        {"fluid.blocks.1.lo", "[0, x, 0]", "--set fluid.blocks.1.lo: component 2: value 'x' is not a number"},
        {"output.fields", "[position, temperature]", "--set output.fields: value 'temperature' is not an output field name"},
        {"fluid.spacing", "'0.1'", "--set fluid.spacing: expected a number, got the quoted string '0.1'"},
    };
    for (const Case &c : cases) {
        SCOPED_TRACE(std::string(c.key) + "=" + c.value);
        EXPECT_EQ(sc.set(c.key, c.value), SPH_ERR_INPUT);
        EXPECT_TRUE(contains(sc.msg(), c.expect)) << "message: " << sc.msg();
        EXPECT_EQ(sc.msg().rfind("--set ", 0), 0u) << sc.msg();
    }
    EXPECT_EQ(sc.s.nblocks, 1); // a failed append adds nothing
    EXPECT_EQ(sc.dump(), before);
    EXPECT_EQ(sc.finalize(), SPH_OK) << sc.msg();
}

TEST(SceneSet, AnAppendedItemMustGetItsRequiredKeys)
{
    Scene sc;
    ASSERT_EQ(sc.parse(kMinimal3D), SPH_OK) << sc.msg();
    ASSERT_EQ(sc.set("fluid.blocks.1.lo", "[0, 0, 0]"), SPH_OK) << sc.msg();
    EXPECT_EQ(sc.finalize(), SPH_ERR_INPUT);
    EXPECT_TRUE(contains(sc.msg(), "key 'fluid.blocks.1.hi': required key is missing")) << sc.msg();
    EXPECT_EQ(sc.msg().rfind("--set fluid.blocks.1", 0), 0u) << sc.msg();
}

TEST(SceneSet, CrossKeyErrorsAfterOverridesNameTheOverride)
{
    Scene sc;
    ASSERT_EQ(sc.parse(kMinimal3D), SPH_OK) << sc.msg();
    ASSERT_EQ(sc.set("fluid.blocks.0.hi", "[0.5, 0.5, 4]"), SPH_OK) << sc.msg();
    EXPECT_EQ(sc.finalize(), SPH_ERR_INPUT);
    EXPECT_EQ(sc.msg(), "--set fluid.blocks.0.hi: component z: hi 4 lies outside the domain "
                        "(domain.hi z = 3)");
    ASSERT_EQ(sc.set("fluid.blocks.0.hi", "[0.5, 0.5, 0.5]"), SPH_OK) << sc.msg();
    ASSERT_EQ(sc.set("physics.forces.0.accel", "[1, 0, 0]"), SPH_OK) << sc.msg();
    ASSERT_EQ(sc.set("physics.forces.0.start", "2"), SPH_OK) << sc.msg();
    ASSERT_EQ(sc.set("physics.forces.0.stop", "1"), SPH_OK) << sc.msg();
    EXPECT_EQ(sc.finalize(), SPH_ERR_INPUT);
    EXPECT_EQ(sc.msg(), "--set physics.forces.0.stop: value 1 is not above start 2");
}

// ------------------------------------------------------------------------------------
// Finalize

TEST(SceneFinalize, DerivedValuesFollowLaterOverridesAndFinalizeIsIdempotent)
{
    Scene sc;
    ASSERT_EQ(sc.parse(kMinimal3D), SPH_OK) << sc.msg();
    ASSERT_EQ(sc.finalize(), SPH_OK) << sc.msg();
    EXPECT_DOUBLE_EQ(sc.s.h, 0.2);
    scene once;
    std::memcpy(&once, &sc.s, sizeof once);
    ASSERT_EQ(sc.finalize(), SPH_OK) << sc.msg();
    EXPECT_TRUE(same_values(once, sc.s));

    ASSERT_EQ(sc.set("fluid.spacing", "0.05"), SPH_OK) << sc.msg();
    ASSERT_EQ(sc.set("domain.lo", "[-1, -1, -1]"), SPH_OK) << sc.msg();
    ASSERT_EQ(sc.finalize(), SPH_OK) << sc.msg();
    EXPECT_DOUBLE_EQ(sc.s.h, 0.1);
    EXPECT_EQ(sc.s.floor_point[2], -1.0);

    ASSERT_EQ(sc.set("kernel.h", "0.3"), SPH_OK) << sc.msg();
    ASSERT_EQ(sc.set("energy.floor_point", "[0, 0, 0.25]"), SPH_OK) << sc.msg();
    ASSERT_EQ(sc.finalize(), SPH_OK) << sc.msg();
    EXPECT_DOUBLE_EQ(sc.s.h, 0.3);
    EXPECT_EQ(sc.s.floor_point[2], 0.25);
}

TEST(SceneFinalize, PlaneNormalsAreNormalisedOnce)
{
    Scene sc;
    ASSERT_EQ(sc.load(kScenesDir + "/cup.yaml"), SPH_OK) << sc.msg();
    ASSERT_EQ(sc.finalize(), SPH_OK) << sc.msg();
    ASSERT_EQ(sc.s.nplanes, 2);
    for (int p = 0; p < 2; p++) {
        const double *n = sc.s.planes[p].normal;
        EXPECT_NEAR(n[0] * n[0] + n[1] * n[1], 1.0, 1e-15);
        EXPECT_NEAR(std::fabs(n[0]), 2.0 / std::sqrt(5.0), 1e-15);
    }
    scene once;
    std::memcpy(&once, &sc.s, sizeof once);
    ASSERT_EQ(sc.finalize(), SPH_OK);
    EXPECT_TRUE(same_values(once, sc.s));
}

// ------------------------------------------------------------------------------------
// Dump

TEST(SceneDump, ListsEveryKeyWithItsProvenance)
{
    Scene sc;
    ASSERT_EQ(sc.parse(kMinimal3D, "mini.yaml"), SPH_OK) << sc.msg();
    ASSERT_EQ(sc.set("integrator.dt", "2e-4"), SPH_OK) << sc.msg();
    ASSERT_EQ(sc.set("fluid.blocks.0.velocity", "[0, 0, 1]"), SPH_OK) << sc.msg();
    ASSERT_EQ(sc.finalize(), SPH_OK) << sc.msg();
    std::string d = sc.dump();

    std::vector<std::string> keys = table_keys();
    ASSERT_GT(keys.size(), 40u);
    for (const std::string &k : keys) {
        if (contains(k, ".N."))
            continue; // item keys: checked below
        SCOPED_TRACE(k);
        EXPECT_EQ(std::count(k.begin(), k.end(), '.'), 1) << "the dump writes section.key";
        std::string line = dump_line(d, k);
        ASSERT_FALSE(line.empty()) << d;
        EXPECT_TRUE(contains(line, "  # file:") || contains(line, "  # default") ||
                    contains(line, "  # set"))
            << line;
    }
    EXPECT_EQ(dump_line(d, "scene.name"), "  name: \"mini\"  # file:2");
    EXPECT_EQ(dump_line(d, "fluid.spacing"), "  spacing: 0.1  # file:7");
    EXPECT_EQ(dump_line(d, "fluid.rest_density"), "  rest_density: 1000  # default");
    EXPECT_EQ(dump_line(d, "integrator.dt"), "  dt: 0.0002  # set");
    EXPECT_EQ(dump_line(d, "physics.gravity"), "  gravity: [0, 0, -9.81]  # default");
    EXPECT_EQ(dump_line(d, "kernel.h"), "  h: 0.2  # default, derived");
    EXPECT_EQ(dump_line(d, "walls.planes"), "  planes: []  # default");
    EXPECT_EQ(dump_line(d, "fluid.blocks"), "  blocks:  # file:8");
    EXPECT_TRUE(contains(d, "\n    - lo: [0, 0, 0]  # file:9\n"
                            "      hi: [0.5, 0.5, 0.5]  # file:10\n"
                            "      spacing: 0  # default\n"
                            "      velocity: [0, 0, 1]  # set\n"))
        << d;
}

TEST(SceneDump, ReparsesToAnIdenticalScene)
{
    std::vector<std::string> files = yaml_files(kScenesDir);
    for (const std::string &f : files) {
        for (int finalized = 0; finalized < 2; finalized++) {
            SCOPED_TRACE(f + (finalized ? " (finalized)" : ""));
            Scene a, b;
            ASSERT_EQ(a.load(kScenesDir + "/" + f), SPH_OK) << a.msg();
            if (finalized) {
                ASSERT_EQ(a.finalize(), SPH_OK) << a.msg();
            }
            std::string d = a.dump();
            ASSERT_EQ(b.parse(d, "dump.yaml"), SPH_OK) << b.msg() << "\n" << d;
            if (finalized) {
                ASSERT_EQ(b.finalize(), SPH_OK) << b.msg();
            }
            EXPECT_TRUE(same_values(a.s, b.s)) << d << "\n---\n" << b.dump();
            EXPECT_EQ(strip_comments(d), strip_comments(b.dump()));
        }
    }
    // Overrides, appended items and a 2D scene with lists of every kind.
    Scene a, b;
    ASSERT_EQ(a.parse(kMinimal2D), SPH_OK) << a.msg();
    ASSERT_EQ(a.set("fluid.blocks.1.lo", "[0.6, 0.5]"), SPH_OK) << a.msg();
    ASSERT_EQ(a.set("fluid.blocks.1.hi", "[0.9, 0.95]"), SPH_OK) << a.msg();
    ASSERT_EQ(a.set("walls.planes.0.point", "[0, 0]"), SPH_OK) << a.msg();
    ASSERT_EQ(a.set("walls.planes.0.normal", "[0.3, 1]"), SPH_OK) << a.msg();
    ASSERT_EQ(a.set("fluid.blocks.0.lo", "[-0.5, 0.2]"), SPH_OK) << a.msg();
    ASSERT_EQ(a.set("fluid.emitters.0.lo", "[0, 0.8]"), SPH_OK) << a.msg();
    ASSERT_EQ(a.set("fluid.emitters.0.hi", "[0.1, 0.9]"), SPH_OK) << a.msg();
    ASSERT_EQ(a.set("fluid.emitters.0.rate", "12.5"), SPH_OK) << a.msg();
    ASSERT_EQ(a.set("physics.forces.0.accel", "[0.1, 0]"), SPH_OK) << a.msg();
    ASSERT_EQ(a.set("physics.forces.0.stop", "0.3333333333333333"), SPH_OK) << a.msg();
    ASSERT_EQ(a.set("output.fields", "[density, id]"), SPH_OK) << a.msg();
    ASSERT_EQ(a.set("fluid.seed", "123456789"), SPH_OK) << a.msg();
    ASSERT_EQ(a.finalize(), SPH_OK) << a.msg();
    std::string d = a.dump();
    ASSERT_EQ(b.parse(d, "dump.yaml"), SPH_OK) << b.msg() << "\n" << d;
    ASSERT_EQ(b.finalize(), SPH_OK) << b.msg();
    EXPECT_TRUE(same_values(a.s, b.s)) << d;
    EXPECT_TRUE(contains(d, "  fields: [density, id]  # set")) << d;
    EXPECT_TRUE(contains(d, "stop: 0.3333333333333333  # set")) << d;
}

TEST(SceneDump, AControlCharacterInTheFileNameDoesNotBreakTheDump)
{
    Scene a, b;
    ASSERT_EQ(a.parse(kMinimal3D, "odd\nname.yaml"), SPH_OK) << a.msg();
    std::string d = a.dump();
    ASSERT_EQ(b.parse(d, "dump.yaml"), SPH_OK) << b.msg() << "\n" << d;
    EXPECT_TRUE(same_values(a.s, b.s));
}

// ------------------------------------------------------------------------------------
// Names

TEST(SceneNames, EnumNamesMatchTheYamlSpelling)
{
    EXPECT_STREQ(scene_kernel_name(KERNEL_POLY6), "poly6");
    EXPECT_STREQ(scene_kernel_name(KERNEL_SPIKY), "spiky");
    EXPECT_STREQ(scene_kernel_name(KERNEL_VISCOSITY), "viscosity");
    EXPECT_STREQ(scene_kernel_name(KERNEL_LUCY), "lucy");
    EXPECT_STREQ(scene_kernel_name(KERNEL_CUBIC), "cubic_spline");
    EXPECT_STREQ(scene_kernel_name(KERNEL_WENDLAND), "wendland_c2");
    EXPECT_STREQ(scene_kernel_name(KERNEL_COUNT), "unknown");
    EXPECT_STREQ(scene_integrator_name(INTEG_EULER), "euler");
    EXPECT_STREQ(scene_integrator_name(INTEG_MODEULER), "modified-euler");
    EXPECT_STREQ(scene_integrator_name(INTEG_MIDPOINT), "midpoint");
    EXPECT_STREQ(scene_integrator_name(INTEG_RK4), "rk4");
    EXPECT_STREQ(scene_integrator_name(INTEG_LEAPFROG), "leapfrog");
    EXPECT_STREQ(scene_integrator_name(INTEG_BOUNDED), "energy-bounded");
    EXPECT_STREQ(scene_integrator_name(INTEG_COUNT), "unknown");

    // Every name reads back as its enum.
    for (int k = 0; k < KERNEL_COUNT; k++) {
        Scene sc;
        ASSERT_EQ(sc.parse(kMinimal3D), SPH_OK);
        ASSERT_EQ(sc.set("kernel.colour", scene_kernel_name((kernel_kind)k)), SPH_OK) << sc.msg();
        EXPECT_EQ(sc.s.k_colour, (kernel_kind)k);
    }
    for (int i = 0; i < INTEG_COUNT; i++) {
        Scene sc;
        ASSERT_EQ(sc.parse(kMinimal3D), SPH_OK);
        ASSERT_EQ(sc.set("integrator.name", scene_integrator_name((scene_integrator)i)), SPH_OK)
            << sc.msg();
        EXPECT_EQ(sc.s.integrator, (scene_integrator)i);
    }
}

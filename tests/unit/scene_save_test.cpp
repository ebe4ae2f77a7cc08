// SPDX-License-Identifier: MIT
//
// Tests of the scene writer (scene/save.h): the canonical text is stable across
// load → save → load → save, loading it gives back the same description (annotations
// included), numbers survive exactly, and saveScene is atomic: a failed save leaves the
// old file as it was and no temporary file behind.
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>

#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>

#include "file_size_limit.h"
#include "scene/load.h"
#include "scene/save.h"
#include "util/error.h"

namespace fs = std::filesystem;
using namespace irt;

namespace {

const fs::path kData = IRT_TEST_DATA_DIR;
const fs::path kGood = kData / "good_scenes";

std::string readFile(const fs::path& p) {
    std::ifstream f(p, std::ios::binary);
    std::stringstream ss;
    ss << f.rdbuf();
    return ss.str();
}

void writeFile(const fs::path& p, const std::string& text) {
    std::ofstream f(p, std::ios::binary);
    f << text;
}

class TempDir {
public:
    TempDir() {
        path_ = fs::temp_directory_path() /
                ("irt-save-test-" + std::to_string(::getpid()) + "-" + std::to_string(next_++));
        fs::remove_all(path_);
        fs::create_directories(path_);
    }
    ~TempDir() {
        std::error_code ec;
        fs::permissions(path_, fs::perms::owner_all, fs::perm_options::add, ec);
        fs::remove_all(path_, ec);
    }
    const fs::path& path() const { return path_; }
    std::size_t entries() const {
        return static_cast<std::size_t>(std::distance(fs::directory_iterator(path_), {}));
    }

private:
    static inline int next_ = 0;
    fs::path path_;
};

/// A scene built in code that uses every section, shape and optional key.
SceneDescription everything() {
    SceneDescription s;
    s.camera = {{1, 2, 3}, {0, 0.25, 0}, {0, 0, 1}, 33.3};
    s.views.push_back({"side", {{9, 0, 0}, {0, 0, 0}, {0, 1, 0}, 20}});
    s.settings.width = 99;
    s.settings.maxDepth = 0;
    s.settings.background = {0.5, 0.25, 0.125};
    TextureDesc checker;
    checker.checkerColors = {Color(0.2), Color(0.9, 0.8, 0.7)};
    checker.checkerScale = 3.5;
    s.textures["check"] = checker;
    MaterialDesc m;
    m.diffuse = {0.1, 0.2, 0.3};
    m.specular = Color(0.4);
    m.roughness = 0.2;
    m.reflect = Color(0.5);
    m.transmit = Color(0.6);
    m.ior = 1.33;
    m.texture = "check";
    s.materials["all"] = m;
    s.materials["plain"] = MaterialDesc{};
    LightDesc point;
    point.name = "p";
    point.position = {1, 5, 1};
    point.color = {2, 2, 2};
    point.falloff = LightDesc::Falloff::InverseSquare;
    LightDesc sun;
    sun.name = "sun";
    sun.type = LightDesc::Type::Directional;
    sun.direction = {0.1, -1, 0};
    sun.color = Color(0.5);
    s.lights = {point, sun};

    auto prim = [](ShapeDesc shape, std::string material = "") {
        ObjectDesc o;
        o.shape = std::move(shape);
        o.material = std::move(material);
        return o;
    };
    ObjectDesc sphere = prim(SphereDesc{{0, 1, 0}, 0.5}, "all");
    sphere.name = "ball";
    sphere.transform = TransformDesc{{1, 0, 0}, {10, 20, 30}, {1, -2, 3}};
    ObjectDesc csg = prim(CsgDesc{CsgOp::Intersection}, "plain");
    csg.children = {prim(BoxDesc{{-1, -1, -1}, {1, 1, 1}}),
                    prim(CylinderDesc{{0, -2, 0}, {0, 2, 0}, 0.5})};
    ObjectDesc inner = prim(CsgDesc{CsgOp::Union});
    inner.children = {prim(ConeDesc{{0, 0, 0}, {0, 1, 0}, 1, 0.25}),
                      prim(ConeDesc{{0, 0, 0}, {0, -1, 0}, 1, 0})};
    csg.children.push_back(inner);
    ObjectDesc group = prim(GroupDesc{}, "all");
    group.name = "g";
    group.transform = TransformDesc{};  // present but empty
    group.children = {prim(DiskDesc{{0, 0, 0}, {0, 0, 1}, 2}),
                      prim(PolygonDesc{{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}}}, "plain"),
                      prim(GroupDesc{})};
    s.objects = {sphere, csg, group};

    AnnotationDesc a1{"n1",  "Look at \"this\"\nline two ✓", "ball", std::nullopt, "side",
                      "ana", "2024-01-02T03:04:05+01:00"};
    AnnotationDesc a2{"n2", "", "", Vec3(1, 2, 3), "", "", ""};
    s.annotations = {a1, a2};
    // Its first keyframe takes the camera's up, (0, 0, 1): it looks along y.
    PathDesc path{
        "fly",
        {{0, {0, 5, 0}, {0, 0, 0}, std::nullopt}, {2.5, {5, 0, 0}, {0, 0, 0}, Vec3(0, 1, 0)}}};
    s.paths = {path};
    return s;
}

}  // namespace

TEST(SceneSave, FullSceneRoundTripsByteStable) {
    fs::path file = kGood / "full.json";
    SceneDescription a = loadScene(file);
    std::string t1 = sceneToJson(a);
    SceneDescription b = parseScene(t1, file);
    std::string t2 = sceneToJson(b);
    EXPECT_EQ(t1, t2);
    EXPECT_EQ(a, b);
    EXPECT_EQ(b.annotations, a.annotations);
    ASSERT_FALSE(t1.empty());
    EXPECT_EQ(t1.back(), '\n');
    EXPECT_EQ(t1.rfind("{\n  \"format\": \"irt-scene\",\n  \"version\": 1,\n  \"camera\": {\n", 0),
              0u);
}

TEST(SceneSave, SceneBuiltInCodeRoundTrips) {
    SceneDescription s = everything();
    std::string t1 = sceneToJson(s);
    SceneDescription back = parseScene(t1, "mem.json");
    back.sourceFile.clear();
    EXPECT_EQ(back, s) << t1;
    EXPECT_EQ(sceneToJson(back), t1);
    EXPECT_TRUE(back.objects[2].transform.has_value());  // an empty transform stays present
    EXPECT_NE(t1.find("\"transform\": {}"), std::string::npos);
    EXPECT_NE(t1.find("\"scale\": [\n"), std::string::npos);  // non-uniform scale as a list
}

TEST(SceneSave, SectionsComeInTheFixedOrder) {
    std::string t = sceneToJson(everything());
    std::vector<std::string> keys = {"\"format\"",      "\"version\"",  "\"camera\"",
                                     "\"views\"",       "\"settings\"", "\"textures\"",
                                     "\"materials\"",   "\"lights\"",   "\"objects\"",
                                     "\"annotations\"", "\"paths\""};
    std::size_t last = 0;
    for (const std::string& k : keys) {
        std::size_t at = t.find("\n  " + k + ":");
        ASSERT_NE(at, std::string::npos) << k;
        EXPECT_GT(at + 1, last) << k;
        last = at + 1;
    }
    EXPECT_LT(t.find("\"all\""), t.find("\"plain\""));  // maps in name order
}

TEST(SceneSave, DefaultsAreLeftOut) {
    SceneDescription s;
    s.materials["m"] = MaterialDesc{};
    ObjectDesc o;
    o.material = "m";
    o.shape = ConeDesc{};
    s.objects.push_back(o);
    EXPECT_EQ(sceneToJson(s),
              "{\n"
              "  \"format\": \"irt-scene\",\n"
              "  \"version\": 1,\n"
              "  \"camera\": {\n"
              "    \"eye\": [\n      0.0,\n      0.0,\n      5.0\n    ],\n"
              "    \"target\": [\n      0.0,\n      0.0,\n      0.0\n    ],\n"
              "    \"fov_y_deg\": 45.0\n"
              "  },\n"
              "  \"materials\": {\n    \"m\": {}\n  },\n"
              "  \"objects\": [\n"
              "    {\n"
              "      \"type\": \"cone\",\n"
              "      \"material\": \"m\",\n"
              "      \"base\": [\n        0.0,\n        0.0,\n        0.0\n      ],\n"
              "      \"top\": [\n        0.0,\n        1.0,\n        0.0\n      ],\n"
              "      \"radius\": 1.0\n"
              "    }\n"
              "  ]\n"
              "}\n");
}

TEST(SceneSave, NumbersRoundTripExactly) {
    const double values[] = {0.1,
                             1.0 / 3.0,
                             -0.0,
                             123456789.123456789,
                             1e-300,
                             std::numeric_limits<double>::denorm_min(),
                             std::numeric_limits<double>::max(),
                             5e-324 * 3,
                             0.30000000000000004};
    for (double v : values) {
        SceneDescription s;
        LightDesc l;
        l.name = "l";
        l.position = {v, 1, 2};
        s.lights.push_back(l);
        const double e = std::abs(v);  // where the format takes it (1/3 and 0.30000000000000004)
        s.settings.epsilon = e >= kMinEpsilon && e <= kMaxEpsilon ? e : 0.5;
        SceneDescription back = parseScene(sceneToJson(s), "x.json");
        ASSERT_EQ(back.lights.size(), 1u);
        EXPECT_EQ(std::memcmp(&back.lights[0].position.x, &v, sizeof v), 0) << v;  // bit for bit
        EXPECT_EQ(back.settings.epsilon, s.settings.epsilon);
    }
}

TEST(SceneSave, NonFiniteNumbersAreRefused) {
    SceneDescription s;
    s.settings.epsilon = std::numeric_limits<double>::quiet_NaN();
    EXPECT_THROW(sceneToJson(s), Error);
    s = SceneDescription{};
    ObjectDesc o;
    o.shape = SphereDesc{{0, std::numeric_limits<double>::infinity(), 0}, 1};
    s.objects.push_back(o);
    EXPECT_THROW(sceneToJson(s), Error);
}

TEST(SceneSave, InvalidUtf8IsAnError) {
    SceneDescription s;
    s.materials["bad\xff"] = MaterialDesc{};
    EXPECT_THROW(sceneToJson(s), Error);
}

TEST(SceneSave, SaveWritesTheCanonicalText) {
    TempDir dir;
    fs::path file = dir.path() / "scene.json";
    SceneDescription s = everything();
    saveScene(s, file);
    EXPECT_EQ(readFile(file), sceneToJson(s));
    SceneDescription back = loadScene(file);
    back.sourceFile.clear();
    EXPECT_EQ(back, s);
    EXPECT_EQ(dir.entries(), 1u);  // no temporary file left
    // Saving again over it replaces it and keeps its permissions.
    fs::permissions(file, fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read);
    s.settings.width = 7;
    saveScene(s, file);
    EXPECT_EQ(loadScene(file).settings.width, 7);
    EXPECT_EQ(fs::status(file).permissions(),
              fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read);
    EXPECT_EQ(dir.entries(), 1u);
}

TEST(SceneSave, MissingParentFolderThrowsNamingTheFile) {
    TempDir dir;
    fs::path file = dir.path() / "no" / "such" / "scene.json";
    try {
        saveScene(everything(), file);
        FAIL() << "did not throw";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find(file.string()), std::string::npos) << e.what();
    }
    EXPECT_EQ(dir.entries(), 0u);
}

TEST(SceneSave, FailedWriteLeavesTheOldFileIntact) {
    // RLIMIT_FSIZE makes write() fail part-way (EFBIG), even for root: a real I/O failure
    // after the temporary file was created.
    TempDir dir;
    fs::path file = dir.path() / "scene.json";
    const std::string old = "old contents\n";
    writeFile(file, old);

    bool threw = false;
    std::string what;
    irt::testing::withFileSizeLimit(64, [&] {
        try {
            saveScene(everything(), file);
        } catch (const Error& e) {
            threw = true;
            what = e.what();
        }
    });

    EXPECT_TRUE(threw);
    EXPECT_NE(what.find(file.string()), std::string::npos) << what;
    EXPECT_EQ(readFile(file), old);
    EXPECT_EQ(dir.entries(), 1u);  // the temporary file was removed
}

TEST(SceneSave, UnwritableFolderLeavesTheOldFileIntact) {
    if (::geteuid() == 0)
        GTEST_SKIP() << "root writes into read-only folders";
    TempDir dir;
    fs::path file = dir.path() / "scene.json";
    writeFile(file, "old\n");
    fs::permissions(dir.path(), fs::perms::owner_read | fs::perms::owner_exec);
    EXPECT_THROW(saveScene(everything(), file), Error);
    fs::permissions(dir.path(), fs::perms::owner_all);
    EXPECT_EQ(readFile(file), "old\n");
    EXPECT_EQ(dir.entries(), 1u);
}

TEST(SceneSave, TargetThatIsAFolderIsNotReplaced) {
    TempDir dir;
    fs::path target = dir.path() / "scene.json";
    fs::create_directory(target);
    writeFile(target / "keep.txt", "keep");
    EXPECT_THROW(saveScene(everything(), target), Error);
    EXPECT_TRUE(fs::is_directory(target));
    EXPECT_EQ(readFile(target / "keep.txt"), "keep");
    EXPECT_EQ(dir.entries(), 1u);
}

TEST(SceneSave, UnwritableSceneLeavesTheOldFileIntact) {
    TempDir dir;
    fs::path file = dir.path() / "scene.json";
    writeFile(file, "old\n");
    SceneDescription s;
    s.camera.fovYDeg = std::numeric_limits<double>::quiet_NaN();
    EXPECT_THROW(saveScene(s, file), Error);
    EXPECT_EQ(readFile(file), "old\n");
    EXPECT_EQ(dir.entries(), 1u);
}

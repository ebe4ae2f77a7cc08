// SPDX-License-Identifier: MIT
//
// Tests of the scene loader (scene/load.h): a full scene loads with the values written in
// it, limits, sandboxing and inheritance hold (the bad-scene corpus is scene_corpus_test.cpp).
// File-system cases (oversized files, symlinks) are built in temporary folders here rather
// than committed.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <sstream>

#include "scene/load.h"
#include "scene_test_util.h"
#include "util/error.h"

namespace fs = std::filesystem;
using namespace irt;
using irt::testing::sceneErrorOf;

namespace {

const fs::path kData = IRT_TEST_DATA_DIR;
const fs::path kBad = kData / "bad_scenes";
const fs::path kGood = kData / "good_scenes";

/// A fresh empty folder under the system temp folder, removed at the end of the test.
class TempDir {
public:
    TempDir() {
        path_ = fs::temp_directory_path() /
                ("irt-scene-test-" + std::to_string(::getpid()) + "-" + std::to_string(next_++));
        fs::remove_all(path_);
        fs::create_directories(path_);
    }
    ~TempDir() {
        std::error_code ec;
        fs::remove_all(path_, ec);
    }
    const fs::path& path() const { return path_; }

private:
    static inline int next_ = 0;
    fs::path path_;
};

void writeFile(const fs::path& p, const std::string& text) {
    std::ofstream f(p, std::ios::binary);
    f << text;
}

std::string header() {
    return "{\"format\": \"irt-scene\", \"version\": 1";
}

}  // namespace

TEST(SceneLoad, FullSceneHasTheValuesWritten) {
    fs::path file = kGood / "full.json";
    SceneDescription s = loadScene(file);
    EXPECT_EQ(s.sourceFile, file);

    EXPECT_EQ(s.camera.eye, Vec3(0, 2, 8));
    EXPECT_EQ(s.camera.target, Vec3(0, 0.5, 0));
    EXPECT_EQ(s.camera.up, Vec3(0, 1, 0));  // the default
    EXPECT_EQ(s.camera.fovYDeg, 40.0);

    ASSERT_EQ(s.views.size(), 2u);
    EXPECT_EQ(s.views[1].name, "top");
    EXPECT_EQ(s.views[1].camera.up, Vec3(0, 0, -1));
    EXPECT_EQ(s.views[1].camera.fovYDeg, 30.5);
    ASSERT_NE(s.findView("front"), nullptr);
    EXPECT_EQ(s.findView("front")->camera.eye, Vec3(0, 1, 6));
    EXPECT_EQ(s.findView("side"), nullptr);

    EXPECT_EQ(s.settings.width, 320);
    EXPECT_EQ(s.settings.height, 240);
    EXPECT_EQ(s.settings.epsilon, 0.05);
    EXPECT_EQ(s.settings.maxDepth, 3);
    EXPECT_EQ(s.settings.background, Color(0.1, 0.1, 0.2));
    EXPECT_EQ(s.settings.ambient, Color(0.05));

    ASSERT_EQ(s.textures.size(), 2u);
    const TextureDesc& wood = s.textures.at("wood");
    EXPECT_EQ(wood.kind, TextureDesc::Kind::File);
    EXPECT_EQ(wood.file, "textures/wood.png");
    EXPECT_EQ(wood.resolvedPath, fs::canonical(kGood / "textures/wood.png"));
    EXPECT_TRUE(wood.resolvedPath.is_absolute());
    const TextureDesc& checks = s.textures.at("checks");
    EXPECT_EQ(checks.kind, TextureDesc::Kind::Checker);
    EXPECT_EQ(checks.checkerScale, 4.0);
    EXPECT_EQ(checks.checkerColors[1], Color(1.0));
    EXPECT_TRUE(checks.resolvedPath.empty());

    ASSERT_EQ(s.materials.size(), 4u);
    const MaterialDesc& glass = s.materials.at("glass");
    EXPECT_EQ(glass.diffuse, Color(0.0));
    EXPECT_EQ(glass.specular, Color(0.2));
    EXPECT_EQ(glass.roughness, 0.05);
    EXPECT_EQ(glass.reflect, Color(0.1));
    EXPECT_EQ(glass.transmit, Color(0.9));
    EXPECT_EQ(glass.ior, 1.5);
    EXPECT_EQ(s.materials.at("floor").texture, "checks");
    EXPECT_EQ(s.materials.at("wooden").diffuse, MaterialDesc{}.diffuse);  // the default

    ASSERT_EQ(s.lights.size(), 2u);
    EXPECT_EQ(s.lights[0].type, LightDesc::Type::Point);
    EXPECT_EQ(s.lights[0].position, Vec3(5, 8, 5));
    EXPECT_EQ(s.lights[0].falloff, LightDesc::Falloff::InverseSquare);
    EXPECT_EQ(s.lights[1].type, LightDesc::Type::Directional);
    EXPECT_EQ(s.lights[1].direction, Vec3(-1, -2, -1));  // as written, not normalised
    EXPECT_EQ(s.lights[1].color, Color(0.3, 0.3, 0.25));

    ASSERT_EQ(s.objects.size(), 4u);
    const ObjectDesc& floor = s.objects[0];
    ASSERT_TRUE(std::holds_alternative<PolygonDesc>(floor.shape));
    EXPECT_EQ(std::get<PolygonDesc>(floor.shape).vertices.size(), 4u);
    EXPECT_FALSE(floor.transform.has_value());

    const ObjectDesc& ball = s.objects[1];
    EXPECT_EQ(ball.name, "ball");
    EXPECT_EQ(ball.material, "glass");
    ASSERT_TRUE(ball.transform.has_value());
    EXPECT_EQ(ball.transform->translate, Vec3(1, 0, 0));
    EXPECT_EQ(ball.transform->rotateDeg, Vec3(0, 45, 0));
    EXPECT_EQ(ball.transform->scale, Vec3(2.0));  // a number scales every axis
    EXPECT_EQ(std::get<SphereDesc>(ball.shape).center, Vec3(0, 1, 0));

    const ObjectDesc& table = s.objects[2];
    EXPECT_TRUE(table.isGroup());
    EXPECT_EQ(table.transform->scale, Vec3(1, 2, 1));
    ASSERT_EQ(table.children.size(), 5u);
    EXPECT_EQ(table.children[0].material, "");  // inherits "wooden" from the group
    EXPECT_EQ(std::get<BoxDesc>(table.children[0].shape).min, Vec3(-1, 0.9, -1));
    EXPECT_EQ(std::get<CylinderDesc>(table.children[1].shape).radius, 0.1);
    const ConeDesc& lamp = std::get<ConeDesc>(table.children[2].shape);
    EXPECT_EQ(lamp.radius, 0.3);
    EXPECT_EQ(lamp.topRadius, 0.1);
    EXPECT_EQ(table.children[2].material, "red");
    EXPECT_EQ(std::get<DiskDesc>(table.children[3].shape).normal, Vec3(0, 1, 0));
    EXPECT_TRUE(table.children[4].isGroup());
    EXPECT_TRUE(table.children[4].children.empty());

    const ObjectDesc& lens = s.objects[3];
    ASSERT_TRUE(lens.isCsg());
    EXPECT_EQ(std::get<CsgDesc>(lens.shape).op, CsgOp::Intersection);
    ASSERT_EQ(lens.children.size(), 2u);
    EXPECT_EQ(std::get<CsgDesc>(lens.children[1].shape).op, CsgOp::Union);
    EXPECT_EQ(std::get<ConeDesc>(lens.children[1].children[1].shape).topRadius, 0.0);

    ASSERT_EQ(s.annotations.size(), 2u);
    EXPECT_EQ(s.annotations[0].object, "ball");
    EXPECT_EQ(s.annotations[0].view, "front");
    EXPECT_EQ(s.annotations[0].author, "mira");
    EXPECT_EQ(s.annotations[0].created, "2024-05-01T10:00:00Z");
    EXPECT_FALSE(s.annotations[0].position.has_value());
    EXPECT_EQ(s.annotations[1].position, Vec3(0, 0, 4.5));
    EXPECT_TRUE(s.annotations[1].object.empty());

    ASSERT_EQ(s.paths.size(), 1u);
    const PathDesc* walk = s.findPath("walk");
    ASSERT_NE(walk, nullptr);
    EXPECT_EQ(s.findPath("run"), nullptr);
    ASSERT_EQ(walk->keyframes.size(), 3u);
    EXPECT_EQ(walk->keyframes[2].frame, 60.5);
    EXPECT_FALSE(walk->keyframes[0].up.has_value());
    EXPECT_EQ(walk->keyframes[1].up, Vec3(0, 1, 0));
}

TEST(SceneLoad, MinimalSceneGetsTheDefaults) {
    SceneDescription s = loadScene(kGood / "minimal.json");
    EXPECT_EQ(s.camera, CameraDesc{});
    EXPECT_EQ(s.settings, SettingsDesc{});
    EXPECT_TRUE(s.objects.empty());
    EXPECT_TRUE(s.materials.empty());
}

TEST(SceneLoad, MissingFileNamesTheFile) {
    fs::path file = kGood / "no-such-scene.json";
    SceneError e = sceneErrorOf([&] { loadScene(file); });
    EXPECT_EQ(e.file(), file);
    EXPECT_NE(std::string(e.what()).find(file.string()), std::string::npos);
    EXPECT_NE(e.message().find("cannot open scene file"), std::string::npos);
}

TEST(SceneLoad, DirectoryIsNotASceneFile) {
    SceneError e = sceneErrorOf([&] { loadScene(kGood); });
    EXPECT_NE(e.message().find("not a regular file"), std::string::npos) << e.what();
}

TEST(SceneLoad, OversizedFileIsRefusedBeforeReading) {
    TempDir dir;
    fs::path file = dir.path() / "huge.json";
    writeFile(file, header() + "}");
    fs::resize_file(file, (64u << 20) + 1);  // sparse: costs no disk
    SceneError e = sceneErrorOf([&] { loadScene(file); });
    EXPECT_NE(e.message().find("67108865 bytes, more than the limit of 67108864"),
              std::string::npos)
        << e.what();
    EXPECT_EQ(e.file(), file);

    LoadOptions small;
    small.maxFileBytes = 10;
    e = sceneErrorOf([&] { parseScene(header() + "}", "x.json", small); });
    EXPECT_NE(e.message().find("more than the limit of 10 bytes"), std::string::npos);
}

TEST(SceneLoad, VeryDeepNestingIsRefusedWithoutRecursion) {
    // Far deeper than any recursive parser's stack would survive.
    std::string text = header() + ", \"objects\": " + std::string(1'000'000, '[') +
                       std::string(1'000'000, ']') + "}";
    SceneError e = sceneErrorOf([&] { parseScene(text, "deep.json"); });
    EXPECT_NE(e.message().find("nested deeper than 64 levels"), std::string::npos);
    EXPECT_EQ(e.line(), 1);
    EXPECT_EQ(e.column(), static_cast<int>(header().size() + 14 + 63));

    LoadOptions shallow;
    shallow.maxJsonDepth = 3;
    std::string ok = header() + ", \"objects\": []}";
    EXPECT_NO_THROW(parseScene(ok, "x.json", shallow));
    std::string three = header() +
                        ", \"camera\": {\"eye\": [0, 0, 1], \"target\": [0, 0, 0], "
                        "\"fov_y_deg\": 45}, \"objects\": [[[]]]}";
    e = sceneErrorOf([&] { parseScene(three, "x.json", shallow); });
    EXPECT_NE(e.message().find("nested deeper than 3 levels"), std::string::npos);
}

TEST(SceneLoad, ObjectDepthLimitCountsGroupAndCsgLevels) {
    auto nested = [](int levels) {
        std::string s = header() + ", \"materials\": {\"m\": {}}, \"objects\": [";
        for (int i = 1; i < levels; ++i) s += "{\"type\": \"group\", \"children\": [";
        s += "{\"type\": \"sphere\", \"material\": \"m\", \"center\": [0, 0, 0], \"radius\": 1}";
        for (int i = 1; i < levels; ++i) s += "]}";
        return s + "]}";
    };
    LoadOptions o;
    o.maxObjectDepth = 5;
    EXPECT_NO_THROW(parseScene(nested(5), "x.json", o));
    SceneError e = sceneErrorOf([&] { parseScene(nested(6), "x.json", o); });
    EXPECT_NE(e.message().find("nested deeper than 5 levels"), std::string::npos);
    EXPECT_EQ(e.jsonPath(),
              "objects[0].children[0].children[0].children[0].children[0].children[0]");
}

TEST(SceneLoad, TheDefaultObjectDepthLimitIsTheOneADeepTreeMeets) {
    // A polygon (its vertices the deepest JSON an object holds) under groups with
    // transforms: at the default limit it loads; one level more names the object limit,
    // not the JSON nesting limit that would otherwise be met first.
    auto nested = [](int levels) {
        std::string s = header() + R"(, "materials": {"m": {}}, "objects": [)";
        for (int i = 1; i < levels; ++i)
            s += R"({"type": "group", "transform": {"scale": [1, 1, 1]}, "children": [)";
        s += R"({"type": "polygon", "material": "m", )"
             R"("vertices": [[0, 0, 0], [1, 0, 0], [0, 1, 0]]})";
        for (int i = 1; i < levels; ++i) s += "]}";
        return s + "]}";
    };
    const int limit = LoadOptions{}.maxObjectDepth;
    EXPECT_NO_THROW(parseScene(nested(limit), "x.json"));
    SceneError e = sceneErrorOf([&] { parseScene(nested(limit + 1), "x.json"); });
    EXPECT_NE(e.message().find("objects nested deeper than " + std::to_string(limit)),
              std::string::npos)
        << e.message();
}

TEST(SceneLoad, OutsidePathsLoadWhenAllowed) {
    LoadOptions o;
    o.allowOutsidePaths = true;
    SceneDescription s = loadScene(kBad / "texture_escape_dotdot.json", o);
    EXPECT_EQ(s.textures.at("wood").resolvedPath, fs::canonical(kGood / "textures/wood.png"));
    // Allowed outside, the file must still exist.
    SceneError e = sceneErrorOf([&] { loadScene(kBad / "texture_missing_file.json", o); });
    EXPECT_NE(e.message().find("not found"), std::string::npos);
}

TEST(SceneLoad, SymlinkOutOfTheSceneFolderIsRefused) {
    TempDir outside;
    TempDir dir;
    writeFile(outside.path() / "secret.png", "x");
    fs::create_directories(dir.path() / "tex");
    writeFile(dir.path() / "tex/inside.png", "x");
    fs::create_symlink(outside.path() / "secret.png", dir.path() / "tex/escape.png");
    fs::create_symlink(dir.path() / "tex/inside.png", dir.path() / "ok.png");
    fs::create_directory_symlink(outside.path(), dir.path() / "elsewhere");

    auto scene = [&](const std::string& file) {
        fs::path p = dir.path() / "scene.json";
        writeFile(p, header() + ",\n  \"textures\": {\"t\": {\"file\": \"" + file + "\"}}\n}\n");
        return p;
    };
    for (const char* escape :
         {"tex/escape.png", "elsewhere/secret.png", "tex/../elsewhere/secret.png"}) {
        SceneError e = sceneErrorOf([&] { loadScene(scene(escape)); });
        EXPECT_NE(e.message().find("resolves outside the scene folder"), std::string::npos)
            << escape << ": " << e.what();
        EXPECT_NE(e.message().find("--allow-outside-paths"), std::string::npos);
        EXPECT_EQ(e.jsonPath(), "textures.t.file");
        EXPECT_EQ(e.line(), 2);
        EXPECT_EQ(e.column(), 30);
    }
    SceneDescription s = loadScene(scene("ok.png"));
    EXPECT_EQ(s.textures.at("t").resolvedPath, fs::canonical(dir.path() / "tex/inside.png"));
    // An absolute path that stays inside the folder is fine.
    s = loadScene(scene((fs::canonical(dir.path()) / "tex/inside.png").string()));
    EXPECT_EQ(s.textures.at("t").resolvedPath, fs::canonical(dir.path() / "tex/inside.png"));

    LoadOptions allow;
    allow.allowOutsidePaths = true;
    s = loadScene(scene("tex/escape.png"), allow);
    EXPECT_EQ(s.textures.at("t").resolvedPath, fs::canonical(outside.path() / "secret.png"));
}

TEST(SceneLoad, LoadingWritesNothing) {
    TempDir dir;
    fs::path scene = dir.path() / "scene.json";
    fs::copy_file(kGood / "minimal.json", scene);
    loadScene(scene);
    EXPECT_THROW(loadScene(dir.path() / "missing.json"), SceneError);
    std::size_t entries = std::distance(fs::directory_iterator(dir.path()), {});
    EXPECT_EQ(entries, 1u);
}

TEST(SceneLoad, MaterialIsInheritedFromTheNearestAncestor) {
    std::string text = header() + R"(, "materials": {"a": {}, "b": {}}, "objects": [
        {"type": "group", "material": "a", "children": [
            {"type": "union", "material": "b", "children": [
                {"type": "sphere", "center": [0, 0, 0], "radius": 1},
                {"type": "box", "min": [0, 0, 0], "max": [1, 1, 1]}]},
            {"type": "disk", "center": [0, 0, 0], "normal": [0, 0, 1], "radius": 2}]}]})";
    SceneDescription s = parseScene(text, "x.json");
    EXPECT_EQ(s.objects[0].material, "a");
    EXPECT_EQ(s.objects[0].children[0].material, "b");
    EXPECT_EQ(s.objects[0].children[0].children[0].material, "");
    // A group or CSG node with no material anywhere is fine as long as its leaves have one.
    std::string leaves = header() + R"(, "materials": {"a": {}}, "objects": [
        {"type": "union", "children": [
            {"type": "sphere", "material": "a", "center": [0, 0, 0], "radius": 1},
            {"type": "sphere", "material": "a", "center": [1, 0, 0], "radius": 1}]},
        {"type": "group", "children": []}]})";
    EXPECT_NO_THROW(parseScene(leaves, "x.json"));
}

TEST(SceneLoad, PolygonToleranceIsRelativeToItsSize) {
    auto polygon = [](double z, double size) {
        std::string v;
        auto pt = [&](double x, double y, double zz) {
            char buf[128];
            std::snprintf(buf, sizeof buf, "[%.17g, %.17g, %.17g]", x * size, y * size, zz * size);
            return std::string(buf);
        };
        v = pt(0, 0, 0) + ", " + pt(1, 0, 0) + ", " + pt(1, 1, z) + ", " + pt(0, 1, 0);
        return header() +
               R"(, "materials": {"m": {}}, "objects": [{"type": "polygon", )"
               R"("material": "m", "vertices": [)" +
               v + "]}]}";
    };
    for (double size : {1e-3, 1.0, 1e4}) {
        EXPECT_NO_THROW(parseScene(polygon(1e-8, size), "x.json")) << size;
        EXPECT_THROW(parseScene(polygon(1e-4, size), "x.json"), SceneError) << size;
    }
    // Triangles wound either way are convex.
    std::string cw = header() + R"(, "materials": {"m": {}}, "objects": [{"type": "polygon",
        "material": "m", "vertices": [[0, 0, 0], [0, 1, 0], [1, 0, 0]]}]})";
    EXPECT_NO_THROW(parseScene(cw, "x.json"));
}

TEST(SceneLoad, ErrorMessageFormat) {
    std::string text =
        "{\"format\": \"irt-scene\",\n \"version\": 1,\n \"settings\": {\"width\": -3}}";
    SceneError e = sceneErrorOf([&] { parseScene(text, "dir/s.json"); });
    EXPECT_STREQ(e.what(),
                 "dir/s.json:3:24: settings.width: expected an integer from 1 to 16384, got -3");
    EXPECT_EQ(e.message(), "expected an integer from 1 to 16384, got -3");
}

TEST(SceneLoad, ParseErrorLineMatchesNlohmann) {
    std::string text = "{\n\"format\": \"irt-scene\",\n\n  \"version\": 1 2\n}";
    SceneError e = sceneErrorOf([&] { parseScene(text, "s.json"); });
    EXPECT_EQ(e.line(), 4);
    EXPECT_EQ(e.column(), 16);
    EXPECT_NE(e.message().find("invalid JSON: syntax error"), std::string::npos) << e.what();
    EXPECT_EQ(e.message().find("[json.exception"), std::string::npos) << e.what();
}

TEST(SceneLoad, TheFormatDocumentsExampleLoads) {
    std::ifstream f(fs::path(IRT_SOURCE_DIR) / "docs/scene-format.md");
    std::stringstream ss;
    ss << f.rdbuf();
    std::string doc = ss.str();
    std::size_t start = doc.rfind("```json\n");
    ASSERT_NE(start, std::string::npos);
    start += 8;
    std::size_t end = doc.find("```", start);
    ASSERT_NE(end, std::string::npos);
    SceneDescription s = parseScene(doc.substr(start, end - start), "example.json");
    EXPECT_EQ(s.objects.size(), 3u);
    EXPECT_EQ(s.annotations.at(0).object, "ball");
    EXPECT_EQ(s.paths.at(0).keyframes.size(), 2u);
}

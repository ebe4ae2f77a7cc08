// SPDX-License-Identifier: MIT
//
// Tests of the scene loader (scene/load.h): a full scene loads with the values written in
// it, and every file of the bad-scene corpus (tests/data/bad_scenes, described in its
// README.md) fails with the expected message, JSON path, line and column. File-system cases
// (oversized files, symlinks) are built in temporary folders here rather than committed.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <set>
#include <sstream>

#include "scene/load.h"
#include "util/error.h"

namespace fs = std::filesystem;
using namespace irt;

namespace {

const fs::path kData = IRT_TEST_DATA_DIR;
const fs::path kBad = kData / "bad_scenes";
const fs::path kGood = kData / "good_scenes";

/// One file of the bad-scene corpus and the error it must give. line and column were
/// placed by hand (a marker in the generating text at the offending value, or at the
/// enclosing object for a missing key).
struct BadScene {
    const char* name;
    const char* fragment;  ///< must occur in what()
    const char* jsonPath;
    int line;
    int column;
    const char* options;  ///< "" for the defaults
};

const BadScene kBadScenes[] = {
    {"unknown_key_top", "unknown key \"lightz\" at the top level; allowed keys: format, version",
     "lightz", 5, 3, ""},
    {"unknown_key_material", "unknown key \"difuse\" in a material", "materials.m.difuse", 5, 45,
     ""},
    {"unknown_key_object",
     "unknown key \"radious\" for a sphere; allowed keys: name, type, material, transform, center, "
     "radius",
     "objects[0].radious", 7, 75, ""},
    {"unknown_key_nested_child", "unknown key \"colour\" for a sphere",
     "objects[0].children[0].children[0].colour", 9, 79, ""},
    {"unknown_key_transform",
     "unknown key \"rotate\" in a transform; allowed keys: translate, rotate_deg, scale",
     "objects[0].transform.rotate", 7, 89, ""},
    {"unknown_key_keyframe", "unknown key \"fov\" in a keyframe", "paths[0].keyframes[1].fov", 8,
     57, ""},
    {"unknown_key_primitive_children", "unknown key \"children\" for a sphere",
     "objects[0].children", 7, 75, ""},
    {"unknown_key_light_falloff_directional", "unknown key \"falloff\" for a directional light",
     "lights[0].falloff", 5, 98, ""},
    {"unknown_key_camera", "unknown key \"fov\" in a camera", "camera.fov", 4, 70, ""},
    {"wrong_type_radius_string", "expected a positive number, got \"1\"", "objects[0].radius", 7,
     72, ""},
    {"wrong_type_width_float", "expected an integer from 1 to 16384, got 640.5", "settings.width",
     5, 25, ""},
    {"wrong_type_objects_object", "expected a list of objects (a JSON array), got an empty object",
     "objects", 4, 14, ""},
    {"wrong_type_top_level", "expected a JSON object at the top level, got [1,2,3]", "", 1, 1, ""},
    {"wrong_type_vec_length", "expected an array of 3 numbers, got [0,0]", "objects[0].center", 7,
     51, ""},
    {"wrong_type_vec_element", "expected a number, got null", "objects[0].center[1]", 7, 55, ""},
    {"wrong_type_name", "expected a non-empty name (a string), got 7", "objects[0].name", 7, 14,
     ""},
    {"wrong_format", "expected \"irt-scene\", got \"pbrt-v4\"", "format", 2, 13, ""},
    {"wrong_version", "expected 1 (the only version this build reads), got 2", "version", 3, 14,
     ""},
    {"unknown_object_type",
     "expected an object type (sphere, box, cylinder, cone, disk, polygon, union, intersection, "
     "group), got \"torus\"",
     "objects[0].type", 7, 14, ""},
    {"light_bad_type", "expected \"point\" or \"directional\", got \"spot\"", "lights[0].type", 5,
     36, ""},
    {"light_bad_falloff", "expected \"none\" or \"inverse_square\", got \"linear\"",
     "lights[0].falloff", 5, 99, ""},
    {"missing_format", "missing required key \"format\"", "format", 1, 1, ""},
    {"missing_radius", "missing required key \"radius\"", "objects[0].radius", 7, 5, ""},
    {"missing_camera_eye", "missing required key \"eye\"", "camera.eye", 4, 13, ""},
    {"missing_material",
     "missing required key \"material\" (a sphere needs one, on itself or on an enclosing group",
     "objects[0].material", 5, 5, ""},
    {"missing_material_in_group", "missing required key \"material\" (a disk needs one",
     "objects[0].children[1].material", 9, 7, ""},
    {"missing_light_color", "missing required key \"color\"", "lights[0].color", 5, 14, ""},
    {"missing_csg_children", "missing required key \"children\"", "objects[0].children", 7, 5, ""},
    {"dangling_material", "expected the name of a material, got \"gold\" (defined: m)",
     "objects[0].material", 7, 36, ""},
    {"dangling_texture", "expected the name of a texture, got \"marble\" (defined: wood)",
     "materials.m.texture", 5, 34, ""},
    {"dangling_view", "expected the name of a view, got \"side\" (none are defined)",
     "annotations[0].view", 9, 70, ""},
    {"dangling_object", "expected the name of an object, got \"teapot\" (defined: ball)",
     "annotations[0].object", 9, 54, ""},
    {"polygon_collinear", "expected a strictly convex polygon, got vertices 0, 1, 2 on one line",
     "objects[0].vertices[1]", 7, 66, ""},
    {"polygon_zero_area", "expected a polygon with non-zero area", "objects[0].vertices", 7, 54,
     ""},
    {"polygon_nonconvex", "expected a convex polygon, got a reflex corner at vertex 3",
     "objects[0].vertices[3]", 7, 88, ""},
    {"polygon_nonplanar", "expected a planar polygon, got vertices up to ", "objects[0].vertices",
     7, 54, ""},
    {"polygon_two_vertices", "expected at least 3 vertices, got 2", "objects[0].vertices", 7, 54,
     ""},
    {"polygon_self_intersecting", "winds around 2 times (it crosses itself)", "objects[0].vertices",
     7, 54, ""},
    {"polygon_repeated_vertex",
     "expected distinct consecutive vertices, got vertex 2 equal to vertex 1",
     "objects[0].vertices[2]", 7, 77, ""},
    {"negative_radius", "expected a positive number, got -1", "objects[0].radius", 7, 72, ""},
    {"zero_scale", "expected a non-zero scale, got 0", "objects[0].transform.scale", 7, 98, ""},
    {"zero_scale_component", "expected a non-zero scale, got 0.0", "objects[0].transform.scale[1]",
     7, 102, ""},
    {"negative_colour", "expected a non-negative colour component, got -0.1",
     "materials.m.diffuse[1]", 4, 40, ""},
    {"infinite_number", "expected a finite number, got 1e999 (out of the range of a double)", "", 7,
     72, ""},
    {"box_inverted", "expected max.y > min.y, got min.y = 0.0 and max.y = 0.0", "objects[0].max[1]",
     7, 67, ""},
    {"cylinder_same_points", "expected top different from base, got the same point",
     "objects[0].top", 7, 69, ""},
    {"cone_negative_top_radius", "expected a non-negative number, got -0.5",
     "objects[0].top_radius", 7, 103, ""},
    {"disk_zero_normal", "expected a non-zero vector, got [0,0,0]", "objects[0].normal", 7, 70, ""},
    {"light_zero_direction", "expected a non-zero vector", "lights[0].direction", 5, 66, ""},
    {"fov_out_of_range", "expected a number between 0 and 180 (exclusive), got 180",
     "camera.fov_y_deg", 4, 66, ""},
    {"camera_eye_is_target", "expected a target different from the eye", "camera.target", 4, 42,
     ""},
    {"camera_up_parallel", "expected an up vector not parallel to the view direction", "camera.up",
     4, 59, ""},
    {"settings_max_depth", "expected an integer from 0 to 64, got 65", "settings.max_depth", 5, 29,
     ""},
    {"settings_zero_epsilon", "expected a positive number, got 0", "settings.epsilon", 5, 27, ""},
    {"checker_scale_zero", "expected a positive number, got 0", "textures.t.checker.scale", 4, 43,
     ""},
    {"checker_one_colour", "expected an array of 2 colours", "textures.t.checker.colors", 4, 44,
     ""},
    {"texture_both_kinds", "a texture has either \"file\" or \"checker\", not both",
     "textures.t.checker", 4, 22, ""},
    {"csg_empty", "expected at least 2 children for a union, got 0", "objects[0].children", 7, 52,
     ""},
    {"csg_one_child", "expected at least 2 children for an intersection, got 1",
     "objects[0].children", 7, 59, ""},
    {"csg_disk_child", "a disk cannot be a CSG operand", "objects[0].children[1].type", 9, 16, ""},
    {"csg_group_child", "a group cannot be a CSG operand", "objects[0].children[0].type", 8, 16,
     ""},
    {"csg_nested_polygon", "a polygon cannot be a CSG operand",
     "objects[0].children[1].children[1].type", 11, 18, ""},
    {"duplicate_object_name", "duplicate object name \"a\" (first used at objects[0].name)",
     "objects[1].children[0].name", 9, 16, ""},
    {"duplicate_light_name", "duplicate light name \"l\" (first used at lights[0].name)",
     "lights[1].name", 7, 14, ""},
    {"duplicate_view_name", "duplicate view name \"v\"", "views[1].name", 7, 14, ""},
    {"duplicate_annotation_id", "duplicate annotation id name \"n1\"", "annotations[1].id", 7, 12,
     ""},
    {"duplicate_path_name", "duplicate path name \"p\"", "paths[1].name", 7, 14, ""},
    {"duplicate_json_key", "duplicate key \"radius\"", "objects[0].radius", 7, 75, ""},
    {"annotation_object_and_position", "pinned to either \"object\" or \"position\", not both",
     "annotations[0].position", 9, 62, ""},
    {"annotation_unpinned", "missing required key \"object\" or \"position\"",
     "annotations[0].object", 5, 19, ""},
    {"path_frames_not_increasing", "expected a frame after the previous keyframe's 10.0, got 10",
     "paths[0].keyframes[2].frame", 8, 15, ""},
    {"path_eye_through_target",
     "expected the eye to stay off the target since the previous keyframe, but it passes "
     "through it at frame 0.25",
     "paths[0].keyframes[1].eye", 7, 25, ""},
    // Vectors and distances judged by their length, as the build normalises them (found by
    // a bad-input hunt: these loaded, then failed to build with no location).
    {"cylinder_top_rounds_to_base", "expected top farther from base (their distance rounds to 0)",
     "objects[0].top", 7, 69, ""},
    {"disk_normal_underflows",
     "expected a non-zero vector (its length rounds to 0), got [0,0,1e-320]", "objects[0].normal",
     7, 70, ""},
    {"camera_eye_rounds_to_target",
     "expected a target farther from the eye (their distance rounds to 0)", "camera.target", 4, 47,
     ""},
    // Keyframes get the camera's range checks (an eye of 1e155 made Embree abort a walk).
    {"keyframe_eye_too_far", "expected coordinates small enough to compute the view direction",
     "paths[0].keyframes[1].eye", 7, 25, ""},
    {"keyframe_frame_too_large", "expected a frame between -1e9 and 1e9, got -1e+308",
     "paths[0].keyframes[0].frame", 6, 15, ""},
    {"path_no_keyframes", "expected at least 1 keyframe, got an empty array", "paths[0].keyframes",
     5, 40, ""},
    {"texture_escape_dotdot", "resolves outside the scene folder", "textures.wood.file", 4, 33, ""},
    {"texture_escape_absolute", "resolves outside the scene folder", "textures.pw.file", 4, 31, ""},
    {"texture_missing_file", "texture file \"textures/none.png\" not found", "textures.wood.file",
     4, 33, ""},
    {"texture_is_directory", "is not a regular file", "textures.here.file", 4, 33, ""},
    {"too_deep_json", "JSON nested deeper than 64 levels", "", 4, 77, ""},
    {"too_deep_objects", "objects nested deeper than 4 levels of groups and CSG nodes",
     "objects[0].children[0].children[0].children[0].children[0]", 7, 129, "maxObjectDepth4"},
    {"syntax_missing_comma", "invalid JSON: syntax error while parsing object", "", 7, 47, ""},
    {"syntax_trailing_comma", "invalid JSON", "", 6, 3, ""},
    {"syntax_nan_literal", "invalid JSON", "", 4, 27, ""},
    {"syntax_comment", "invalid JSON", "", 2, 26, ""},
    {"syntax_unterminated", "invalid JSON", "", 5, 1, ""},
    {"empty_file", "invalid JSON", "", 1, 1, ""},
    {"syntax_not_utf8", "ill-formed UTF-8 byte", "", 4, 22, ""},
};

LoadOptions optionsFor(const std::string& name) {
    LoadOptions o;
    if (name == "maxObjectDepth4")
        o.maxObjectDepth = 4;
    return o;
}

/// Runs f, which must throw SceneError, and returns the error.
template <class F>
SceneError sceneErrorOf(F&& f) {
    try {
        f();
    } catch (const SceneError& e) {
        return e;
    } catch (const std::exception& e) {
        ADD_FAILURE() << "threw something other than SceneError: " << e.what();
        throw;
    }
    ADD_FAILURE() << "did not throw";
    return SceneError({}, "", 0, 0, "did not throw");
}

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

class BadSceneTest : public testing::TestWithParam<BadScene> {};

TEST_P(BadSceneTest, FailsWithExpectedError) {
    const BadScene& c = GetParam();
    fs::path file = kBad / (std::string(c.name) + ".json");
    ASSERT_TRUE(fs::exists(file)) << file;
    SceneError e = sceneErrorOf([&] { loadScene(file, optionsFor(c.options)); });
    EXPECT_NE(std::string(e.what()).find(c.fragment), std::string::npos)
        << "what(): " << e.what() << "\nexpected to contain: " << c.fragment;
    EXPECT_EQ(e.jsonPath(), c.jsonPath) << e.what();
    EXPECT_EQ(e.line(), c.line) << e.what();
    EXPECT_EQ(e.column(), c.column) << e.what();
    EXPECT_EQ(e.file(), file);
    EXPECT_EQ(std::string(e.what()).rfind(file.string() + ":", 0), 0u) << e.what();
}

INSTANTIATE_TEST_SUITE_P(Corpus, BadSceneTest, testing::ValuesIn(kBadScenes),
                         [](const testing::TestParamInfo<BadScene>& p) {
                             return std::string(p.param.name);
                         });

TEST(SceneLoad, EveryCorpusFileHasAnExpectation) {
    std::set<std::string> expected;
    for (const BadScene& c : kBadScenes) expected.insert(std::string(c.name) + ".json");
    std::size_t files = 0;
    for (const auto& entry : fs::directory_iterator(kBad)) {
        if (entry.path().extension() != ".json")
            continue;
        ++files;
        EXPECT_TRUE(expected.count(entry.path().filename().string()))
            << entry.path() << " has no entry in kBadScenes";
    }
    EXPECT_EQ(files, expected.size());
    EXPECT_GE(files, 40u);
}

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

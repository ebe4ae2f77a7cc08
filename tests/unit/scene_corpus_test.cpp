// SPDX-License-Identifier: MIT
//
// The bad-scene corpus (tests/data/bad_scenes, described in its README.md): every file
// fails to load with the expected message, JSON path, line and column, and every file has
// an expectation here.
#include <gtest/gtest.h>

#include <filesystem>
#include <set>
#include <string>

#include "scene/load.h"
#include "scene_test_util.h"
#include "util/error.h"

namespace fs = std::filesystem;
using namespace irt;
using irt::testing::sceneErrorOf;

namespace {

const fs::path kBad = fs::path(IRT_TEST_DATA_DIR) / "bad_scenes";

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
    {"colour_too_large", "expected a colour component of at most 1e15, got 1e+16",
     "lights[0].color[1]", 4, 81, ""},
    // Found by fuzzing: σ = 1e-300 made the Ward lobe 0/0 (NaN pixels), and k_r = 1e15 at
    // 64 bounces overflowed to Inf.
    {"roughness_too_small", "expected a roughness of at least 0.001, got 1e-300",
     "materials.m.roughness", 4, 59, ""},
    {"reflect_above_one", "expected a component from 0 to 1, got 1.5", "materials.m.reflect[1]", 4,
     40, ""},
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
    {"settings_zero_epsilon", "expected an epsilon from 0.001 to 10, got 0", "settings.epsilon", 5,
     27, ""},
    {"settings_tiny_epsilon", "expected an epsilon from 0.001 to 10, got 1e-322",
     "settings.epsilon", 5, 27, ""},
    {"polygon_too_many_vertices", "expected at most 1024 vertices, got 1025", "objects[0].vertices",
     2, 57, ""},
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
    {"object_name_of_a_place", "an object name may not begin with \"objects[\"", "objects[1].name",
     7, 14, ""},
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
    {"path_up_parallel", "the scene camera's up, which this keyframe takes, is parallel",
     "paths[0].keyframes[0]", 8, 5, ""},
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
    // The far one of the two is named (the eye was, whichever it was).
    {"camera_target_too_far", "expected coordinates small enough to compute the view direction",
     "camera.target", 4, 42, ""},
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
    {"too_deep_objects", "objects nested deeper than 4 levels (a top-level object is level 1)",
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

}  // namespace

class BadSceneTest : public ::testing::TestWithParam<BadScene> {};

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

INSTANTIATE_TEST_SUITE_P(Corpus, BadSceneTest, ::testing::ValuesIn(kBadScenes),
                         [](const ::testing::TestParamInfo<BadScene>& p) {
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

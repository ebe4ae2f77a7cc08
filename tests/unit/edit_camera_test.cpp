// SPDX-License-Identifier: MIT
//
// A camera-only edit re-validates the camera alone (SceneDocument::applyToCamera). It must
// give exactly what re-validating the whole scene gives: the same description, the same
// canonical text, the same forward and inverse patches, and for a camera the loader
// refuses, the same error at the same place, with the document left as it was.
#include <gtest/gtest.h>

#include <filesystem>
#include <random>

#include "edit/scene_document.h"
#include "edit/scene_edits.h"
#include "scene/load.h"
#include "scene/save.h"
#include "util/error.h"

namespace irt {
namespace {

/// What apply() did before the camera's own path: the whole scene patched and parsed.
SceneDescription reparsed(const SceneDocument& doc, const Json& patch) {
    return parseScene(doc.json().patch(patch).dump(2), doc.sourceFile());
}

std::vector<std::filesystem::path> shippedScenes() {
    std::vector<std::filesystem::path> out;
    for (const auto& e : std::filesystem::directory_iterator(IRT_SOURCE_DIR "/scenes"))
        if (e.path().extension() == ".json")
            out.push_back(e.path());
    std::sort(out.begin(), out.end());
    return out;
}

TEST(EditCamera, MovesMatchAWholeSceneReparseOnEveryShippedScene) {
    std::mt19937 rng(20261216);
    std::uniform_real_distribution<double> u(-3.0, 3.0);
    const auto scenes = shippedScenes();
    ASSERT_GE(scenes.size(), 10u);
    for (const auto& path : scenes) {
        SCOPED_TRACE(path.filename().string());
        SceneDocument doc = SceneDocument::load(path);
        for (int trial = 0; trial < 8; ++trial) {
            CameraDesc c = doc.description().camera;
            c.eye += Vec3(u(rng), u(rng), u(rng));
            c.fovYDeg = std::clamp(c.fovYDeg + u(rng), 10.0, 120.0);
            // The patches the studio makes: the whole camera, or one key of it.
            Json patch = trial % 3 == 0 ? setValuePatch(doc.json(), "/camera", cameraJson(c))
                         : trial % 3 == 1
                             ? setValuePatch(doc.json(), "/camera/eye", vec3Json(c.eye))
                             : removeValuePatch(doc.json(), "/camera/up");
            const Json before = doc.json();
            const SceneDescription expected = reparsed(doc, patch);
            const Json expectedJson = Json::parse(sceneToJson(expected));
            AppliedEdit edit = doc.apply(patch);
            EXPECT_TRUE(doc.description() == expected);
            EXPECT_EQ(doc.json(), expectedJson);
            EXPECT_EQ(doc.text(), sceneToJson(expected));
            EXPECT_EQ(edit.forward, Json::diff(before, expectedJson));
            EXPECT_EQ(edit.inverse, Json::diff(expectedJson, before));
            EXPECT_EQ(edit.cameraOnly, !edit.forward.empty());
            EXPECT_EQ(before.patch(edit.forward), doc.json());
            EXPECT_EQ(doc.json().patch(edit.inverse), before);
        }
    }
}

TEST(EditCamera, RefusedCamerasFailWhereTheWholeSceneWouldAndChangeNothing) {
    SceneDocument doc = SceneDocument::load(IRT_SOURCE_DIR "/scenes/museum.json");
    const std::string text = doc.text();
    const CameraDesc camera = doc.description().camera;
    const Json refused[] = {
        setValuePatch(doc.json(), "/camera/fov_y_deg", 0.0),
        setValuePatch(doc.json(), "/camera/target", vec3Json(camera.eye)),
        setValuePatch(doc.json(), "/camera/up", vec3Json(camera.target - camera.eye)),
        setValuePatch(doc.json(), "/camera/eye", "here"),
        setValuePatch(doc.json(), "/camera/zoom", 2.0),
        removeValuePatch(doc.json(), "/camera/eye"),
        setValuePatch(doc.json(), "/camera", Json::array()),
    };
    for (const Json& patch : refused) {
        SCOPED_TRACE(patch.dump());
        std::string expectedPath, expectedMessage;
        try {
            reparsed(doc, patch);
            ADD_FAILURE() << "the whole scene takes this camera";
        } catch (const SceneError& e) {
            expectedPath = e.jsonPath();
            expectedMessage = e.message();
        }
        try {
            doc.apply(patch);
            ADD_FAILURE() << "the camera's own path took it";
        } catch (const SceneError& e) {
            EXPECT_EQ(e.jsonPath(), expectedPath);
            EXPECT_EQ(e.message(), expectedMessage);
            EXPECT_EQ(e.file(), doc.sourceFile());
        }
        EXPECT_EQ(doc.text(), text);
        EXPECT_TRUE(doc.description().camera == camera);
    }
    // A pointer below /camera that does not exist: the patch itself fails, as before.
    EXPECT_THROW(doc.apply(Json::array({{{"op", "remove"}, {"path", "/camera/eye/7"}}})),
                 SceneError);
    EXPECT_EQ(doc.text(), text);
}

TEST(EditCamera, AnUnchangedCameraIsAnEmptyEdit) {
    SceneDocument doc = SceneDocument::load(IRT_SOURCE_DIR "/scenes/sphere.json");
    const AppliedEdit edit =
        doc.apply(setValuePatch(doc.json(), "/camera", cameraJson(doc.description().camera)));
    EXPECT_TRUE(edit.empty());
    EXPECT_FALSE(edit.cameraOnly);
}

}  // namespace
}  // namespace irt

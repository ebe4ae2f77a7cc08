// SPDX-License-Identifier: MIT
//
// SceneDocument: patches apply, validate and invert exactly; failing edits change nothing.
#include <gtest/gtest.h>

#include "edit/scene_document.h"
#include "edit/scene_edits.h"
#include "util/error.h"

namespace irt {
namespace {

const char* kScene = R"({
  "format": "irt-scene", "version": 1,
  "camera": {"eye": [0, 0, 5], "target": [0, 0, 0], "fov_y_deg": 45},
  "materials": {"red": {"diffuse": [0.8, 0.1, 0.1]}},
  "lights": [{"name": "lamp", "type": "point", "position": [1, 2, 3], "color": [1, 1, 1]}],
  "objects": [{"name": "ball", "type": "sphere", "material": "red", "center": [0, 0, 0], "radius": 1}]
})";

SceneDocument makeDoc() {
    return SceneDocument::parse(kScene, "scene.json");
}

TEST(EditDocument, ParseIsCanonical) {
    SceneDocument doc = makeDoc();
    SceneDocument again = SceneDocument::parse(doc.text(), "scene.json");
    EXPECT_EQ(doc.text(), again.text());
    EXPECT_EQ(doc.json(), again.json());
    EXPECT_EQ(doc.description().materials.at("red").diffuse, Color(0.8, 0.1, 0.1));
}

TEST(EditDocument, ApplyChangesDescriptionAndInverseRestores) {
    SceneDocument doc = makeDoc();
    const std::string before = doc.text();
    AppliedEdit edit = doc.apply(setValuePatch(doc.json(), "/materials/red/roughness", 0.4));
    EXPECT_DOUBLE_EQ(doc.description().materials.at("red").roughness, 0.4);
    EXPECT_FALSE(edit.empty());
    EXPECT_FALSE(edit.cameraOnly);
    doc.apply(edit.inverse);
    EXPECT_EQ(doc.text(), before);
    doc.apply(edit.forward);
    EXPECT_DOUBLE_EQ(doc.description().materials.at("red").roughness, 0.4);
}

TEST(EditDocument, InvalidResultThrowsAndLeavesDocument) {
    SceneDocument doc = makeDoc();
    const std::string before = doc.text();
    auto snapshot = doc.snapshot();
    EXPECT_THROW(doc.apply(setValuePatch(doc.json(), "/objects/0/radius", -1.0)), SceneError);
    EXPECT_EQ(doc.text(), before);
    EXPECT_EQ(doc.snapshot(), snapshot);
    // The error names the value, not a line: lines of the edited document are in no file.
    try {
        doc.apply(setValuePatch(doc.json(), "/objects/0/radius", -1.0));
    } catch (const SceneError& e) {
        EXPECT_EQ(e.line(), 0);
        EXPECT_EQ(e.column(), 0);
        EXPECT_NE(e.jsonPath().find("radius"), std::string::npos) << e.what();
        EXPECT_EQ(std::string(e.what()).rfind(doc.description().sourceFile.string() + ": ", 0), 0u)
            << e.what();
    }
    // A dangling material reference is refused by the loader too.
    EXPECT_THROW(doc.apply(setValuePatch(doc.json(), "/objects/0/material", "nope")), SceneError);
    EXPECT_EQ(doc.text(), before);
}

TEST(EditDocument, PatchThatDoesNotApplyThrowsSceneError) {
    SceneDocument doc = makeDoc();
    Json bad = Json::array({{{"op", "replace"}, {"path", "/objects/7/radius"}, {"value", 1}}});
    try {
        doc.apply(bad);
        FAIL() << "no throw";
    } catch (const SceneError& e) {
        EXPECT_EQ(e.jsonPath(), "objects[7].radius");
    }
}

TEST(EditDocument, APatchThatFailsNamesTheOperationThatFailed) {
    // The first operation applies; the error is the second's, at its place.
    SceneDocument doc = makeDoc();
    const std::string text = doc.text();
    Json bad = Json::array({{{"op", "replace"}, {"path", "/objects/0/radius"}, {"value", 2}},
                            {{"op", "remove"}, {"path", "/lights/3"}}});
    try {
        doc.apply(bad);
        FAIL() << "no throw";
    } catch (const SceneError& e) {
        EXPECT_EQ(e.jsonPath(), "lights[3]");
        EXPECT_NE(e.message().find("operation 2 (\"remove\")"), std::string::npos) << e.message();
    }
    EXPECT_EQ(doc.text(), text);
}

TEST(EditDocument, APatchUnderANumberOrOfNothingIsRefusedAsTheRfcSays) {
    // nlohmann's patch added under a number or a string as if nothing were there, so a move
    // into one lost the name it moved, and removed what was not there (the fuzz review).
    for (const char* bad : {R"([{"op": "move", "from": "/objects/0/name", "path": "/version/a"}])",
                            R"([{"op": "add", "path": "/objects/0/radius/foo", "value": 1}])",
                            R"([{"op": "copy", "from": "/objects/0/name", "path": "/format/x"}])",
                            R"([{"op": "remove", "path": "/camera/fov_y_deg/x"}])",
                            R"([{"op": "remove", "path": "/objects/0/no_such_key"}])"}) {
        SCOPED_TRACE(bad);
        SceneDocument doc = makeDoc();
        const std::string text = doc.text();
        try {
            doc.apply(Json::parse(bad));
            ADD_FAILURE() << "applied";
        } catch (const SceneError& e) {
            EXPECT_NE(e.message().find("operation 1"), std::string::npos) << e.message();
        }
        EXPECT_EQ(doc.text(), text);
    }
}

TEST(EditDocument, AMoveIntoItselfSaysSo) {
    // RFC 6902 forbids "from" as a proper prefix of "path"; nlohmann removed "from" first and
    // then said the path's first key was not found (the bound hunt of 2026-12-18).
    SceneDocument doc = makeDoc();
    const std::string text = doc.text();
    try {
        doc.apply(Json::parse(R"([{"op": "move", "from": "/objects", "path": "/objects/0"}])"));
        ADD_FAILURE() << "applied";
    } catch (const SceneError& e) {
        EXPECT_NE(e.message().find("operation 1 (\"move\"): it moves /objects into itself, to "
                                   "/objects/0"),
                  std::string::npos)
            << e.message();
    }
    EXPECT_EQ(doc.text(), text);
}

TEST(EditDocument, AScriptMayAddToASectionThatIsEmpty) {
    // Canonical JSON leaves empty sections out; a patch written against the file may still
    // add to a section an earlier edit emptied, or one the file never had.
    SceneDocument doc = makeDoc();
    doc.apply(Json::array({{{"op", "replace"}, {"path", "/lights"}, {"value", Json::array()}}}));
    ASSERT_TRUE(doc.description().lights.empty());
    ASSERT_FALSE(doc.json().contains("lights"));
    doc.apply(Json::array({{{"op", "add"},
                            {"path", "/lights/-"},
                            {"value",
                             {{"name", "again"},
                              {"type", "point"},
                              {"position", {0, 3, 0}},
                              {"color", {1, 1, 1}}}}}}));
    ASSERT_EQ(doc.description().lights.size(), 1u);
    EXPECT_EQ(doc.description().lights[0].name, "again");
    ASSERT_FALSE(doc.json().contains("settings"));
    const AppliedEdit edit =
        doc.apply(Json::array({{{"op", "add"}, {"path", "/settings/epsilon"}, {"value", 0.25}}}));
    EXPECT_EQ(doc.description().settings.epsilon, 0.25);
    // The edit's own patches are the canonical documents' difference, and they invert.
    EXPECT_EQ(doc.json().patch(edit.inverse).contains("settings"), false);
    // A section still empty after the edit stays out of the document.
    doc.apply(Json::array({{{"op", "add"}, {"path", "/camera/fov_y_deg"}, {"value", 50}},
                           {{"op", "test"}, {"path", "/annotations"}, {"value", Json::array()}}}));
    EXPECT_FALSE(doc.json().contains("annotations"));
    EXPECT_EQ(doc.json(), Json::parse(doc.text()));
}

TEST(EditDocument, CameraOnlyEditsAreFlagged) {
    SceneDocument doc = makeDoc();
    CameraDesc cam = doc.description().camera;
    cam.eye = Vec3(1, 2, 6);
    AppliedEdit edit = doc.apply(setValuePatch(doc.json(), "/camera", cameraJson(cam)));
    EXPECT_TRUE(edit.cameraOnly);
    EXPECT_EQ(doc.description().camera.eye, Vec3(1, 2, 6));
    AppliedEdit light =
        doc.apply(setValuePatch(doc.json(), "/lights/0/color", vec3Json(Vec3(0.5))));
    EXPECT_FALSE(light.cameraOnly);
    EXPECT_EQ(doc.description().lights[0].color, Color(0.5));
}

TEST(EditDocument, PointerTokensAreEscaped) {
    EXPECT_EQ(pointerToken("a/b~c"), "a~1b~0c");
    SceneDocument doc = makeDoc();
    Json add = setValuePatch(doc.json(), "/materials/" + pointerToken("odd/name"), Json::object());
    doc.apply(add);
    EXPECT_EQ(doc.description().materials.count("odd/name"), 1u);
}

TEST(EditDocument, SetValueCreatesMissingSections) {
    SceneDocument doc = makeDoc();
    ASSERT_FALSE(doc.json().contains("textures"));
    doc.apply(setValuePatch(doc.json(), "/textures/check",
                            Json{{"checker", {{"colors", {{0, 0, 0}, {1, 1, 1}}}}}}));
    EXPECT_EQ(doc.description().textures.count("check"), 1u);
    ASSERT_FALSE(doc.json().contains("annotations"));
    doc.apply(appendPatch(doc.json(), "/annotations",
                          Json{{"id", "n"}, {"text", "t"}, {"object", "ball"}}));
    doc.apply(appendPatch(doc.json(), "/annotations",
                          Json{{"id", "m"}, {"text", "u"}, {"position", {0, 1, 0}}}));
    ASSERT_EQ(doc.description().annotations.size(), 2u);
    EXPECT_EQ(doc.description().annotations[1].position, Vec3(0, 1, 0));
}

TEST(EditDocument, NoOpEditIsEmpty) {
    SceneDocument doc = makeDoc();
    AppliedEdit edit = doc.apply(setValuePatch(doc.json(), "/objects/0/radius", 1.0));
    EXPECT_TRUE(edit.empty());
}

TEST(EditDocument, SetSourceFileKeepsContent) {
    SceneDocument doc = makeDoc();
    const std::string before = doc.text();
    doc.setSourceFile("/tmp/elsewhere/scene.json");
    EXPECT_EQ(doc.sourceFile(), std::filesystem::path("/tmp/elsewhere/scene.json"));
    EXPECT_EQ(doc.text(), before);
}

TEST(EditDocument, LoadsEveryShippedScene) {
    for (const char* name : {"museum.json", "csg.json", "textures.json"}) {
        SceneDocument doc =
            SceneDocument::load(std::filesystem::path(IRT_SOURCE_DIR) / "scenes" / name);
        EXPECT_FALSE(doc.description().objects.empty()) << name;
        EXPECT_EQ(SceneDocument::parse(doc.text(), doc.sourceFile()).text(), doc.text()) << name;
    }
}

}  // namespace
}  // namespace irt

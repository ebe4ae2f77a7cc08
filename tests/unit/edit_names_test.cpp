// SPDX-License-Identifier: MIT
//
// Renaming and deleting materials, textures and saved views keeps every reference to them
// consistent, refuses what would leave a dangling one, and undoes exactly.
#include <gtest/gtest.h>

#include "edit/scene_document.h"
#include "edit/scene_edits.h"
#include "util/error.h"

namespace irt {
namespace {

const char* kScene = R"({
  "format": "irt-scene", "version": 1,
  "camera": {"eye": [0, 0, 5], "target": [0, 0, 0], "fov_y_deg": 45},
  "views": [{"name": "front", "camera": {"eye": [0, 0, 5], "target": [0, 0, 0], "fov_y_deg": 40}},
            {"name": "side", "camera": {"eye": [5, 0, 0], "target": [0, 0, 0], "fov_y_deg": 40}}],
  "textures": {"checks": {"checker": {}}, "spare": {"checker": {"scale": 2}}},
  "materials": {"m": {"texture": "checks"}, "n": {"texture": "checks"}, "plain": {}},
  "objects": [
    {"name": "g", "type": "group", "material": "m", "children": [
      {"name": "a", "type": "sphere", "center": [0, 0, 0], "radius": 1},
      {"name": "b", "type": "box", "material": "m", "min": [0, 0, 0], "max": [1, 1, 1]},
      {"name": "k", "type": "intersection", "material": "n", "children": [
        {"type": "sphere", "material": "m", "center": [0, 0, 0], "radius": 1},
        {"type": "sphere", "material": "plain", "center": [0, 0, 1], "radius": 1}
      ]}
    ]},
    {"name": "c", "type": "sphere", "material": "m", "center": [3, 0, 0], "radius": 1}
  ],
  "annotations": [{"id": "n1", "text": "look", "object": "a", "view": "side"},
                  {"id": "n2", "text": "here", "position": [0, 1, 0], "view": "side"},
                  {"id": "n3", "text": "there", "object": "c", "view": "front"}]
})";

SceneDocument makeDoc() {
    return SceneDocument::parse(kScene, "scene.json");
}

TEST(EditNames, RenameMaterialRepointsEveryObjectThatNamesIt) {
    SceneDocument doc = makeDoc();
    AppliedEdit e = doc.apply(renameMaterialPatch(doc, "m", "marble"));
    const SceneDescription& s = doc.description();
    EXPECT_FALSE(s.materials.count("m"));
    ASSERT_TRUE(s.materials.count("marble"));
    EXPECT_EQ(s.materials.at("marble").texture, "checks");  // the material's keys came along
    EXPECT_EQ(s.objects[0].material, "marble");
    EXPECT_EQ(s.objects[0].children[1].material, "marble");
    EXPECT_EQ(s.objects[0].children[2].material, "n");                   // another material
    EXPECT_EQ(s.objects[0].children[2].children[0].material, "marble");  // inside a CSG node
    EXPECT_EQ(s.objects[0].children[2].children[1].material, "plain");
    EXPECT_EQ(s.objects[1].material, "marble");
    doc.apply(e.inverse);
    EXPECT_EQ(doc.text(), makeDoc().text());
}

TEST(EditNames, RenameRefusesMissingTakenAndEmptyNames) {
    SceneDocument doc = makeDoc();
    EXPECT_THROW(renameMaterialPatch(doc, "zz", "q"), Error);
    EXPECT_THROW(renameMaterialPatch(doc, "m", "n"), Error);  // a move would drop n
    EXPECT_THROW(renameMaterialPatch(doc, "m", ""), Error);
    EXPECT_THROW(renameTexturePatch(doc, "checks", "spare"), Error);
    EXPECT_THROW(renameViewPatch(doc, "front", "side"), Error);
    EXPECT_THROW(renameViewPatch(doc, "back", "q"), Error);
    // The same name is no edit at all.
    EXPECT_TRUE(renameMaterialPatch(doc, "m", "m").empty());
    EXPECT_TRUE(renameViewPatch(doc, "side", "side").empty());
}

TEST(EditNames, NamesWithPointerCharactersAreEscaped) {
    SceneDocument doc = makeDoc();
    doc.apply(renameMaterialPatch(doc, "m", "a/b~c"));
    EXPECT_EQ(doc.description().objects[1].material, "a/b~c");
    doc.apply(renameMaterialPatch(doc, "a/b~c", "m"));
    EXPECT_EQ(doc.text(), makeDoc().text());
}

TEST(EditNames, DeleteMaterialOnlyWhenNoObjectUsesIt) {
    SceneDocument doc = makeDoc();
    try {
        deleteMaterialPatch(doc, "m");
        FAIL() << "a used material was deleted";
    } catch (const Error& e) {
        // g, b, c and the first sphere of k use it: three named, the rest counted.
        EXPECT_NE(std::string(e.what()).find("used by objects 'g', 'b', "), std::string::npos)
            << e.what();
        EXPECT_NE(std::string(e.what()).find(" and 1 more"), std::string::npos) << e.what();
    }
    try {
        deleteMaterialPatch(doc, "plain");
        FAIL() << "a used material was deleted";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("used by object 'objects[0].children[2].children[1]'"),
                  std::string::npos)
            << e.what();
    }
    EXPECT_THROW(deleteMaterialPatch(doc, "zz"), Error);
    doc.apply(setValuePatch(doc.json(), "/materials/spare", Json::object()));
    AppliedEdit e = doc.apply(deleteMaterialPatch(doc, "spare"));
    EXPECT_FALSE(doc.description().materials.count("spare"));
    doc.apply(e.inverse);
    EXPECT_TRUE(doc.description().materials.count("spare"));
}

TEST(EditNames, RenameTextureRepointsMaterials) {
    SceneDocument doc = makeDoc();
    AppliedEdit e = doc.apply(renameTexturePatch(doc, "checks", "tiles"));
    const SceneDescription& s = doc.description();
    EXPECT_FALSE(s.textures.count("checks"));
    EXPECT_TRUE(s.textures.count("tiles"));
    EXPECT_EQ(s.materials.at("m").texture, "tiles");
    EXPECT_EQ(s.materials.at("n").texture, "tiles");
    EXPECT_EQ(s.materials.at("plain").texture, "");
    doc.apply(e.inverse);
    EXPECT_EQ(doc.text(), makeDoc().text());
}

TEST(EditNames, DeleteTextureOnlyWhenNoMaterialUsesIt) {
    SceneDocument doc = makeDoc();
    try {
        deleteTexturePatch(doc, "checks");
        FAIL() << "a used texture was deleted";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("'m', 'n'"), std::string::npos) << e.what();
    }
    AppliedEdit e = doc.apply(deleteTexturePatch(doc, "spare"));
    EXPECT_FALSE(doc.description().textures.count("spare"));
    EXPECT_THROW(deleteTexturePatch(doc, "spare"), Error);
    doc.apply(e.inverse);
    EXPECT_EQ(doc.text(), makeDoc().text());
}

TEST(EditNames, AddedTexturesAndViewsGetNamesNotTaken) {
    SceneDocument doc = makeDoc();
    std::string name;
    doc.apply(addTexturePatch(doc, "checks", Json{{"checker", Json::object()}}, &name));
    EXPECT_EQ(name, "checks_2");
    EXPECT_TRUE(doc.description().textures.count("checks_2"));
    CameraDesc camera = doc.description().camera;
    camera.fovYDeg = 30.0;
    doc.apply(addViewPatch(doc, camera, &name));
    EXPECT_EQ(name, "view");
    doc.apply(addViewPatch(doc, camera, &name));
    EXPECT_EQ(name, "view_2");
    ASSERT_EQ(doc.description().views.size(), 4u);
    EXPECT_EQ(doc.description().views[3].camera.fovYDeg, 30.0);
}

TEST(EditNames, RenameViewRepointsNotes) {
    SceneDocument doc = makeDoc();
    AppliedEdit e = doc.apply(renameViewPatch(doc, "side", "profile"));
    const SceneDescription& s = doc.description();
    EXPECT_EQ(s.views[1].name, "profile");
    EXPECT_EQ(s.annotations[0].view, "profile");
    EXPECT_EQ(s.annotations[1].view, "profile");
    EXPECT_EQ(s.annotations[2].view, "front");
    doc.apply(e.inverse);
    EXPECT_EQ(doc.text(), makeDoc().text());
}

TEST(EditNames, DeleteViewKeepsItsNotesWithoutTheView) {
    SceneDocument doc = makeDoc();
    AppliedEdit e = doc.apply(deleteViewPatch(doc, "side"));
    const SceneDescription& s = doc.description();
    ASSERT_EQ(s.views.size(), 1u);
    EXPECT_EQ(s.views[0].name, "front");
    ASSERT_EQ(s.annotations.size(), 3u);
    EXPECT_EQ(s.annotations[0].view, "");
    EXPECT_EQ(s.annotations[0].text, "look");
    EXPECT_EQ(s.annotations[1].view, "");
    EXPECT_EQ(s.annotations[2].view, "front");
    EXPECT_THROW(deleteViewPatch(doc, "side"), Error);
    doc.apply(e.inverse);
    EXPECT_EQ(doc.text(), makeDoc().text());
}

}  // namespace
}  // namespace irt

// SPDX-License-Identifier: MIT
//
// The object-tree edits: add, duplicate, delete, rename and move keep the tree and the
// annotations consistent, and each one undoes exactly.
#include <gtest/gtest.h>

#include "edit/scene_document.h"
#include "edit/scene_edits.h"
#include "util/error.h"

namespace irt {
namespace {

const char* kScene = R"({
  "format": "irt-scene", "version": 1,
  "camera": {"eye": [0, 0, 5], "target": [0, 0, 0], "fov_y_deg": 45},
  "materials": {"m": {}},
  "objects": [
    {"name": "g", "type": "group", "material": "m", "children": [
      {"name": "a", "type": "sphere", "center": [0, 0, 0], "radius": 1},
      {"name": "b", "type": "box", "material": "m", "min": [0, 0, 0], "max": [1, 1, 1]}
    ]},
    {"name": "c", "type": "sphere", "material": "m", "center": [3, 0, 0], "radius": 1},
    {"name": "empty", "type": "group", "children": []}
  ],
  "annotations": [{"id": "n1", "text": "look", "object": "a"}]
})";

SceneDocument makeDoc() {
    return SceneDocument::parse(kScene, "scene.json");
}

std::string nameAt(const SceneDocument& doc, const ObjectPath& p) {
    const ObjectDesc* o = findObject(doc.description(), p);
    return o ? o->name : std::string("<none>");
}

TEST(EditObjects, PathsAndNames) {
    SceneDocument doc = makeDoc();
    EXPECT_EQ(objectPointer({0, 1}), "/objects/0/children/1");
    EXPECT_EQ(childrenPointer({}), "/objects");
    EXPECT_EQ(nameAt(doc, {0, 1}), "b");
    EXPECT_EQ(findObjectByName(doc.description(), "b"), (ObjectPath{0, 1}));
    EXPECT_FALSE(findObjectByName(doc.description(), "zz"));
    EXPECT_EQ(uniqueName("a", objectNames(doc.description())), "a_2");
    EXPECT_EQ(uniqueName("q", objectNames(doc.description())), "q");
    EXPECT_EQ(objectDisplayName(doc.description(), {0, 0}), "a");
}

TEST(EditObjects, AnUnnamedObjectIsFoundByItsRenderName) {
    SceneDocument doc = makeDoc();
    doc.apply(renameObjectPatch(doc, {0, 1}, ""));
    const SceneDescription& scene = doc.description();
    ASSERT_EQ(objectDisplayName(scene, {0, 1}), "objects[0].children[1]");
    EXPECT_EQ(findObjectByDisplayName(scene, "objects[0].children[1]"), (ObjectPath{0, 1}));
    EXPECT_EQ(findObjectByDisplayName(scene, "c"), (ObjectPath{1}));
    // A named object goes by its name only; a path that is not there, or not one, finds none.
    EXPECT_FALSE(findObjectByDisplayName(scene, "objects[1]"));
    EXPECT_FALSE(findObjectByDisplayName(scene, "objects[0].children[7]"));
    EXPECT_FALSE(findObjectByDisplayName(scene, "objects[9]"));
    for (const char* bad : {"objects[", "objects[0", "objects[0]x", "objects[-1]",
                            "objects[0].children", "objects[0].children[1]]", "objects[]"})
        EXPECT_FALSE(findObjectByDisplayName(scene, bad)) << bad;
}

TEST(EditObjects, DuplicateRenamesCopy) {
    SceneDocument doc = makeDoc();
    AppliedEdit e = doc.apply(duplicateObjectPatch(doc, {0}));
    EXPECT_EQ(doc.description().objects.size(), 4u);
    EXPECT_EQ(nameAt(doc, {1}), "g_copy");
    EXPECT_EQ(nameAt(doc, {1, 0}), "a_copy");
    EXPECT_EQ(nameAt(doc, {2}), "c");
    doc.apply(e.inverse);
    EXPECT_EQ(doc.text(), makeDoc().text());
}

TEST(EditObjects, DeleteRemovesPinnedAnnotations) {
    SceneDocument doc = makeDoc();
    AppliedEdit e = doc.apply(deleteObjectPatch(doc, {0}));
    EXPECT_EQ(doc.description().objects.size(), 2u);
    EXPECT_TRUE(doc.description().annotations.empty());
    doc.apply(e.inverse);
    EXPECT_EQ(doc.description().annotations.size(), 1u);
    EXPECT_EQ(doc.text(), makeDoc().text());
}

TEST(EditObjects, RenameRepointsAnnotations) {
    SceneDocument doc = makeDoc();
    doc.apply(renameObjectPatch(doc, {0, 0}, "alpha"));
    EXPECT_EQ(nameAt(doc, {0, 0}), "alpha");
    EXPECT_EQ(doc.description().annotations[0].object, "alpha");
    // A duplicate name is refused by validation.
    EXPECT_THROW(doc.apply(renameObjectPatch(doc, {0, 0}, "c")), SceneError);
    EXPECT_THROW(renameObjectPatch(doc, {0, 0}, ""), Error);
    EXPECT_EQ(nameAt(doc, {0, 0}), "alpha");
}

TEST(EditObjects, MoveWithinAndAcrossParents) {
    SceneDocument doc = makeDoc();
    // c to the front of the top level.
    doc.apply(moveObjectPatch(doc.json(), {1}, {}, 0));
    EXPECT_EQ(nameAt(doc, {0}), "c");
    EXPECT_EQ(nameAt(doc, {1}), "g");
    // b (now {1,1}) into the empty group at {2}.
    AppliedEdit e = doc.apply(moveObjectPatch(doc.json(), {1, 1}, {2}, -1));
    EXPECT_EQ(nameAt(doc, {2, 0}), "b");
    EXPECT_EQ(findObject(doc.description(), {1})->children.size(), 1u);
    doc.apply(e.inverse);
    EXPECT_EQ(nameAt(doc, {1, 1}), "b");
    // Moving down within a list counts the row before the move.
    doc.apply(moveObjectPatch(doc.json(), {0}, {}, 2));
    EXPECT_EQ(nameAt(doc, {0}), "g");
    EXPECT_EQ(nameAt(doc, {1}), "c");
    // Moving a group into a later sibling's subtree shifts the target path.
    doc.apply(moveObjectPatch(doc.json(), {0}, {2}, -1));
    EXPECT_EQ(nameAt(doc, {0}), "c");
    EXPECT_EQ(nameAt(doc, {1, 0}), "g");
    EXPECT_EQ(nameAt(doc, {1, 0, 0}), "a");
}

TEST(EditObjects, MoveIntoOwnSubtreeIsRefused) {
    SceneDocument doc = makeDoc();
    EXPECT_THROW(moveObjectPatch(doc.json(), {0}, {0}, -1), Error);
    EXPECT_THROW(moveObjectPatch(doc.json(), {0}, {0, 1}, -1), Error);
    EXPECT_TRUE(moveObjectPatch(doc.json(), {1}, {}, 1).empty());
}

TEST(EditObjects, AddObjectAppends) {
    SceneDocument doc = makeDoc();
    Json ball = {{"name", "d"}, {"type", "sphere"}, {"center", {0, 2, 0}}, {"radius", 0.5}};
    doc.apply(addObjectPatch(doc.json(), {0}, ball));
    EXPECT_EQ(nameAt(doc, {0, 2}), "d");
    Json e = ball;
    e["name"] = "e";
    // The empty group names no material, so a bare primitive there is refused...
    EXPECT_THROW(doc.apply(addObjectPatch(doc.json(), {2}, e)), SceneError);
    // ...and accepted with one.
    e["material"] = "m";
    doc.apply(addObjectPatch(doc.json(), {2}, e));
    EXPECT_EQ(nameAt(doc, {2, 0}), "e");
}

}  // namespace
}  // namespace irt

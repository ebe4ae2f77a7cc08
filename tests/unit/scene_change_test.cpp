// SPDX-License-Identifier: MIT
// What diffScenes reports for each kind of edit (SPEC 8): camera, material, light colour
// and position, objects removed and changed; a CSG leaf's edit gives only that leaf's boxes;
// a texture file rewritten on disk changes its texture's materials though no description
// changed; objects that swap places in the list change where they overlap.
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <memory>

#include <gtest/gtest.h>

#include "edit/scene_change.h"
#include "edit/scene_document.h"
#include "edit_test_util.h"
#include "image/image.h"

namespace irt {
namespace {

using testing::removeMirror;
using testing::replace;

TEST(SceneChange, TellsEachKindOfEditApart) {
    SceneDocument doc = SceneDocument::load(IRT_SOURCE_DIR "/scenes/shadows.json");
    const SceneDescription a = doc.description();
    const Scene sa(a);
    auto diff = [&](const Json& patch) {
        SceneDocument d = doc;
        d.apply(patch);
        const Scene sb(d.description());
        return diffScenes(a, sa, d.description(), sb);
    };
    const SceneChange camera = diff(replace("/camera/eye", {0.0, 3.5, 6.0}));
    EXPECT_FALSE(camera.any());
    const SceneChange material = diff(replace("/materials/red/diffuse", {0.1, 0.6, 0.1}));
    EXPECT_TRUE(material.any());
    EXPECT_EQ(material.materialsChanged, 1);
    EXPECT_TRUE(material.regions.empty());
    // The red cone, the red pebble and the table's red top; not the floor.
    EXPECT_EQ(std::count(material.shadingChanged.begin(), material.shadingChanged.end(), true), 3);
    EXPECT_FALSE(material.shadingChanged[0]);
    const SceneChange colour = diff(replace("/lights/0/color", {0.9, 0.2, 0.2}));
    EXPECT_FALSE(colour.resetsEverything());
    EXPECT_EQ(colour.lights[0], SceneChange::LightChange::Power);
    EXPECT_EQ(colour.lights[1], SceneChange::LightChange::None);
    EXPECT_FALSE(colour.onlyLights);
    const SceneChange moved = diff(replace("/lights/0/position", {-1.0, 3.0, 2.0}));
    EXPECT_TRUE(moved.resetsEverything());
    EXPECT_TRUE(moved.onlyLights);
    EXPECT_EQ(moved.lights[0], SceneChange::LightChange::Geometry);
    EXPECT_EQ(moved.kind(), "light moved");
    // The ambient and background colours are said apart; the recursion depth changed with
    // a light: nothing is kept, whatever the order of the checks.
    const SceneChange movedAndAmbient = diff(Json::array(
        {{{"op", "replace"}, {"path", "/lights/0/position"}, {"value", {-1.0, 3.0, 2.0}}},
         {{"op", "replace"}, {"path", "/settings/ambient"}, {"value", {0.2, 0.2, 0.2}}}}));
    EXPECT_TRUE(movedAndAmbient.resetsEverything());
    EXPECT_TRUE(movedAndAmbient.onlyLights);
    EXPECT_TRUE(movedAndAmbient.ambientChanged);
    EXPECT_FALSE(movedAndAmbient.backgroundChanged);
    EXPECT_EQ(movedAndAmbient.kind(), "light moved, ambient");
    const SceneChange background = diff(replace("/settings/background", {0.1, 0.1, 0.3}));
    EXPECT_TRUE(background.any());
    EXPECT_FALSE(background.resetsEverything());
    EXPECT_TRUE(background.backgroundChanged);
    EXPECT_FALSE(background.ambientChanged);
    EXPECT_EQ(background.kind(), "background");
    const SceneChange movedAndDepth = diff(Json::array(
        {{{"op", "replace"}, {"path", "/lights/0/position"}, {"value", {-1.0, 3.0, 2.0}}},
         {{"op", "replace"}, {"path", "/settings/max_depth"}, {"value", 2}}}));
    EXPECT_TRUE(movedAndDepth.resetsEverything());
    EXPECT_FALSE(movedAndDepth.onlyLights);
    EXPECT_EQ(movedAndDepth.kind(), "recursion depth");
    // Lights added or removed are matched by name: the others keep their parts.
    const SceneChange lampFirst = diff(Json::array({{{"op", "add"},
                                                     {"path", "/lights/0"},
                                                     {"value",
                                                      {{"name", "lamp"},
                                                       {"type", "point"},
                                                       {"position", {0, 3, 0}},
                                                       {"color", {1, 1, 1}}}}}}));
    EXPECT_TRUE(lampFirst.resetsEverything());
    EXPECT_TRUE(lampFirst.onlyLights);
    EXPECT_EQ(lampFirst.kind(), "light added");
    EXPECT_EQ(lampFirst.lightMap, (std::vector<int>{1, 2}));
    EXPECT_EQ(lampFirst.lights[0], SceneChange::LightChange::None);
    const SceneChange bulbGone = diff(Json::array(
        {{{"op", "remove"}, {"path", "/lights/0"}},
         {{"op", "replace"}, {"path", "/lights/0/direction"}, {"value", {0.0, -1.0, 0.0}}}}));
    EXPECT_TRUE(bulbGone.onlyLights);
    EXPECT_EQ(bulbGone.kind(), "light removed");
    EXPECT_EQ(bulbGone.lightMap, (std::vector<int>{-1, 0}));
    EXPECT_EQ(bulbGone.lights[1], SceneChange::LightChange::Geometry);  // the sun turned too
    // As many lights as before: matched by index, so a rename is only a colour edit.
    const SceneChange renamed = diff(replace("/lights/0/name", "lamp"));
    EXPECT_FALSE(renamed.resetsEverything());
    EXPECT_EQ(renamed.lightMap, (std::vector<int>{0, 1}));
    const SceneChange removed = diff(removeMirror());
    EXPECT_EQ(removed.objectsDeleted, 1);
    EXPECT_EQ(removed.objectMap[1], -1);
    EXPECT_EQ(removed.objectMap[0], 0);
    EXPECT_EQ(removed.objectMap[2], 1);  // shifted down, unchanged
    EXPECT_EQ(removed.regions.size(), 1u);
    const SceneChange box = diff(replace("/objects/8/max", {0.5, 1.5, 0.5}));
    EXPECT_EQ(box.objectsChanged, 1);
    EXPECT_EQ(box.regions.size(), 2u);  // old and new bounds
    EXPECT_EQ(box.kind(), "object changed");
}

TEST(SceneChange, ATextureFileRewrittenOnDiskChangesItsMaterials) {
    namespace fs = std::filesystem;
    const fs::path dir =
        fs::temp_directory_path() / ("irt-test-texture-file-" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    fs::copy(IRT_SOURCE_DIR "/scenes/textures.json", dir / "textures.json");
    fs::copy(IRT_SOURCE_DIR "/scenes/textures", dir / "textures");
    const SceneDocument doc = SceneDocument::load(dir / "textures.json");
    const SceneDescription& desc = doc.description();
    const Scene before(desc);
    // Built again from unchanged files: nothing changed.
    EXPECT_FALSE(diffScenes(desc, before, desc, Scene(desc)).any());

    // Of the same size, so that only the texels tell the files apart.
    Image red = readImage(dir / "textures" / "wood.png");
    for (auto& p : red.pixels()) p = {0.9f, 0.1f, 0.1f};
    writeImage(red, dir / "textures" / "wood.png");
    const Scene after(desc);
    const SceneChange c = diffScenes(desc, before, desc, after);
    EXPECT_TRUE(c.any());
    EXPECT_EQ(c.texturesChanged, 1);
    // The textures are indexed in name order: wood is the last of six.
    ASSERT_EQ(c.textureMap.size(), 6u);
    EXPECT_EQ(c.textureMap[5], -1);
    EXPECT_EQ(std::count(c.textureMap.begin(), c.textureMap.end(), -1), 1);
    // Only the objects whose material is textured with wood are shaded differently.
    int wooden = 0;
    ASSERT_EQ(c.shadingChanged.size(), desc.objects.size());
    for (size_t i = 0; i < desc.objects.size(); ++i) {
        const bool usesWood = desc.materials.at(desc.objects[i].material).texture == "wood";
        wooden += usesWood;
        EXPECT_EQ(c.shadingChanged[i], usesWood) << desc.objects[i].name;
    }
    EXPECT_GT(wooden, 0);
    fs::remove_all(dir);
}

TEST(SceneChange, ACsgLeafEditChangesOnlyThatLeafsBoxes) {
    SceneDocument doc = SceneDocument::load(IRT_SOURCE_DIR "/scenes/csg.json");
    const SceneDescription a = doc.description();
    const Scene sa(a);
    auto diff = [&](const Json& patch, std::unique_ptr<Scene>* edited) {
        SceneDocument d = doc;
        d.apply(patch);
        *edited = std::make_unique<Scene>(d.description());
        return diffScenes(a, sa, d.description(), **edited);
    };
    auto contains = [](const Bounds3& outer, const Bounds3& inner) {  // up to the padding
        return glm::all(glm::lessThanEqual(outer.lo - 1e-6, inner.lo)) &&
               glm::all(glm::greaterThanEqual(outer.hi + 1e-6, inner.hi));
    };
    auto volume = [](const Bounds3& b) {
        const Vec3 d = b.hi - b.lo;
        return d.x * d.y * d.z;
    };
    // The capsule (object 4) is a union of a cylinder and two spheres: grow one sphere.
    std::unique_ptr<Scene> sb;
    const SceneChange leaf = diff(replace("/objects/4/children/1/radius", 0.45), &sb);
    EXPECT_EQ(leaf.objectsChanged, 1);
    EXPECT_EQ(leaf.objectMap[4], -1);  // still changed: what it cached goes
    ASSERT_EQ(leaf.regions.size(), 2u);
    // The sphere's old and new boxes, within the capsule's: a fraction of its volume.
    Bounds3 hull = sa.objects()[4].bounds();
    hull.extend(sb->objects()[4].bounds());
    const Bounds3 was = std::get<CsgTree>(sa.objects()[4].geometry).leaf(1).worldBounds();
    const Bounds3 is = std::get<CsgTree>(sb->objects()[4].geometry).leaf(1).worldBounds();
    EXPECT_TRUE(contains(leaf.regions[0], was));
    EXPECT_TRUE(contains(leaf.regions[1], is));
    for (const Bounds3& r : leaf.regions) {
        EXPECT_TRUE(contains(hull, r));
        EXPECT_LT(volume(r), 0.5 * volume(hull));
    }
    EXPECT_EQ(leaf.kind(), "object changed");

    // Anything but a leaf: an operation, an inner transform, an operand removed. The
    // regions are the whole object's boxes.
    for (const Json& patch :
         {replace("/objects/5/type", "union"),
          replace("/objects/2/transform/rotate_deg", {0.0, 60.0, 0.0}),
          Json::array({{{"op", "remove"}, {"path", "/objects/4/children/1"}}})}) {
        SCOPED_TRACE(patch.dump());
        const SceneChange whole = diff(patch, &sb);
        EXPECT_EQ(whole.objectsChanged, 1);
        ASSERT_EQ(whole.regions.size(), 2u);
        int object = -1;
        for (int i = 0; i < int(sa.objects().size()); ++i)
            if (whole.objectMap[size_t(i)] < 0)
                object = i;
        ASSERT_GE(object, 0);
        EXPECT_TRUE(contains(whole.regions[0], sa.objects()[size_t(object)].bounds()));
        EXPECT_TRUE(contains(whole.regions[1], sb->objects()[size_t(object)].bounds()));
    }
}

TEST(SceneChange, ObjectsThatSwapPlacesChangeWhereTheyTouch) {
    // Of two surfaces at one distance the earlier object in the list is seen, so a reorder
    // alone (an outliner drag) changes radiance where two objects that swapped places
    // overlap: a region there, and only there. The review found the pixel cache keeping
    // the coplanar faces' old colour (tests/data/edits/reorder_coplanar.json replays it).
    SceneDocument doc =
        SceneDocument::load(IRT_SOURCE_DIR "/tests/data/good_scenes/coplanar_blocks.json");
    auto diffFrom = [](const SceneDocument& from, const Json& patch) {
        SceneDocument d = from;
        d.apply(patch);
        const Scene sa(from.description()), sb(d.description());
        return diffScenes(from.description(), sa, d.description(), sb);
    };
    const Json redLast =
        Json::array({{{"op", "move"}, {"from", "/objects/1"}, {"path", "/objects/-"}}});
    const SceneChange swapped = diffFrom(doc, redLast);
    EXPECT_TRUE(swapped.any());
    EXPECT_EQ(swapped.kind(), "objects reordered");
    EXPECT_EQ(swapped.objectMap, (std::vector<int>{0, 2, 1}));
    EXPECT_EQ(swapped.objectsChanged + swapped.objectsAdded + swapped.objectsDeleted, 0);
    ASSERT_EQ(swapped.regions.size(), 1u);  // red and blue; the floor kept its place
    EXPECT_TRUE(swapped.regions[0].contains(Vec3(0.75, 1.0, 1.0)));   // both top and front faces
    EXPECT_FALSE(swapped.regions[0].contains(Vec3(0.25, 1.0, 0.5)));  // red's own
    EXPECT_FALSE(swapped.regions[0].contains(Vec3(1.25, 1.0, 0.5)));  // blue's own

    const Json floorLast =
        Json::array({{{"op", "move"}, {"from", "/objects/0"}, {"path", "/objects/-"}}});
    const SceneChange under = diffFrom(doc, floorLast);
    ASSERT_EQ(under.regions.size(), 2u);  // the floor under each block
    for (const Bounds3& r : under.regions) EXPECT_LT(r.diagonal().y, 1e-6);

    // Blocks apart: they never meet, and the same reorder changes nothing.
    SceneDocument apart = doc;
    apart.apply(
        Json::array({{{"op", "replace"}, {"path", "/objects/2/min"}, {"value", {3.0, 0.0, 0.0}}},
                     {{"op", "replace"}, {"path", "/objects/2/max"}, {"value", {4.0, 1.0, 1.0}}}}));
    const SceneChange none = diffFrom(apart, redLast);
    EXPECT_FALSE(none.any());
    EXPECT_EQ(none.kind(), "none");
    EXPECT_EQ(none.objectMap, (std::vector<int>{0, 2, 1}));
}

}  // namespace
}  // namespace irt

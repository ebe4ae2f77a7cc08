// SPDX-License-Identifier: MIT
//
// An edit confined to the camera, to one material, to the lights or to one object (at any
// depth) re-validates that part alone (SceneDocument::applyToPart). It must give exactly what
// re-validating the whole scene gives: the same description, the same canonical text, the same
// forward and inverse patches, and for a value the loader refuses, the same error at the same
// place, with the document left as it was. (By design the camera's and the lights' edits do not
// look at the texture files on disk again; these tests keep the files as they are.)
#include <gtest/gtest.h>

#include <filesystem>
#include <functional>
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

/// Applies `patch` and checks it against a whole-scene reparse.
void expectSameAsWholeScene(SceneDocument& doc, const Json& patch) {
    SCOPED_TRACE(patch.dump());
    const Json before = doc.json();
    const SceneDescription expected = reparsed(doc, patch);
    const Json expectedJson = Json::parse(sceneToJson(expected));
    AppliedEdit edit = doc.apply(patch);
    EXPECT_TRUE(doc.description() == expected);
    EXPECT_EQ(doc.json(), expectedJson);
    EXPECT_EQ(doc.text(), sceneToJson(expected));
    EXPECT_EQ(edit.forward, Json::diff(before, expectedJson));
    EXPECT_EQ(edit.inverse, Json::diff(expectedJson, before));
    EXPECT_EQ(edit.cameraOnly, !edit.forward.empty() && patchTouchesOnlyCamera(edit.forward));
    EXPECT_EQ(before.patch(edit.forward), doc.json());
    EXPECT_EQ(doc.json().patch(edit.inverse), before);
}

/// Expects `patch` refused with the whole scene's error, and the document unchanged.
void expectRefusedAsWholeScene(SceneDocument& doc, const Json& patch) {
    SCOPED_TRACE(patch.dump());
    const std::string text = doc.text();
    const SceneDescription description = doc.description();
    std::string expectedPath, expectedMessage;
    try {
        reparsed(doc, patch);
        ADD_FAILURE() << "the whole scene takes this edit";
    } catch (const SceneError& e) {
        expectedPath = e.jsonPath();
        expectedMessage = e.message();
    } catch (const nlohmann::json::exception&) {
        expectedPath = "(does not apply)";  // the patch itself fails; apply says so too
    }
    try {
        doc.apply(patch);
        ADD_FAILURE() << "the part's own path took it";
    } catch (const SceneError& e) {
        if (expectedPath != "(does not apply)") {
            EXPECT_EQ(e.jsonPath(), expectedPath);
            EXPECT_EQ(e.message(), expectedMessage);
        }
        EXPECT_EQ(e.file(), doc.sourceFile());
    }
    EXPECT_EQ(doc.text(), text);
    EXPECT_TRUE(doc.description() == description);
}

/// Whether the whole scene takes the removal of `pointer`.
bool reparsesWithout(const SceneDocument& doc, const std::string& pointer) {
    try {
        reparsed(doc, removeValuePatch(doc.json(), pointer));
        return true;
    } catch (const SceneError&) {
        return false;
    }
}

/// Either of the two above, as the whole scene takes or refuses `patch`.
void expectAsWholeScene(SceneDocument& doc, const Json& patch) {
    bool refused = false;
    try {
        reparsed(doc, patch);
    } catch (const SceneError&) {
        refused = true;
    }
    if (refused)
        expectRefusedAsWholeScene(doc, patch);
    else
        expectSameAsWholeScene(doc, patch);
}

TEST(EditParts, EditsMatchAWholeSceneReparseOnEveryShippedScene) {
    std::mt19937 rng(20261216);
    std::uniform_real_distribution<double> u(-3.0, 3.0), unit(0.0, 1.0);
    const auto scenes = shippedScenes();
    ASSERT_GE(scenes.size(), 10u);
    int materials = 0, lights = 0;
    for (const auto& path : scenes) {
        SCOPED_TRACE(path.filename().string());
        SceneDocument doc = SceneDocument::load(path);
        for (int trial = 0; trial < 8; ++trial) {
            CameraDesc c = doc.description().camera;
            c.eye += Vec3(u(rng), u(rng), u(rng));
            c.fovYDeg = std::clamp(c.fovYDeg + u(rng), 10.0, 120.0);
            // The patches the studio makes: the whole camera, or one key of it.
            expectSameAsWholeScene(
                doc, trial % 3 == 0   ? setValuePatch(doc.json(), "/camera", cameraJson(c))
                     : trial % 3 == 1 ? setValuePatch(doc.json(), "/camera/eye", vec3Json(c.eye))
                                      : removeValuePatch(doc.json(), "/camera/up"));
        }
        // The first materials' keys, as the Materials panel sets and clears them (six a
        // scene: each check reparses the whole scene, which the sanitizer builds feel).
        std::vector<std::string> names;
        for (const auto& [name, m] : doc.description().materials)
            if (names.size() < 6)
                names.push_back(name);
        for (const std::string& name : names) {
            const std::string at = "/materials/" + pointerToken(name) + "/";
            const Vec3 colour(unit(rng), unit(rng), unit(rng));
            expectSameAsWholeScene(doc,
                                   setValuePatch(doc.json(), at + "diffuse", vec3Json(colour)));
            expectSameAsWholeScene(doc,
                                   setValuePatch(doc.json(), at + "roughness", 0.05 + unit(rng)));
            expectSameAsWholeScene(doc, removeValuePatch(doc.json(), at + "specular"));
            if (!doc.description().textures.empty())
                expectSameAsWholeScene(doc,
                                       setValuePatch(doc.json(), at + "texture",
                                                     doc.description().textures.begin()->first));
            expectSameAsWholeScene(doc, removeValuePatch(doc.json(), at + "texture"));
            ++materials;
        }
        // Each light's colour and place, and a rename, as the Lights panel makes them.
        for (size_t i = 0; i < doc.description().lights.size(); ++i) {
            const std::string at = "/lights/" + std::to_string(i) + "/";
            const LightDesc light = doc.description().lights[i];
            expectSameAsWholeScene(
                doc, setValuePatch(doc.json(), at + "color", vec3Json(Vec3(unit(rng), 1.0, 2.0))));
            expectSameAsWholeScene(
                doc, setValuePatch(
                         doc.json(),
                         at + (light.type == LightDesc::Type::Point ? "position" : "direction"),
                         vec3Json(Vec3(u(rng), 1.0 + unit(rng), u(rng)))));
            expectSameAsWholeScene(doc,
                                   setValuePatch(doc.json(), at + "name", light.name + "_renamed"));
            ++lights;
        }
    }
    EXPECT_GT(materials, 20);
    EXPECT_GT(lights, 10);
}

/// The first value of `object` or of the objects below it that has `key`, as a pointer below
/// `at`; empty if none does.
std::string firstWith(const Json& object, const std::string& at, const std::string& key) {
    if (object.contains(key))
        return at + "/" + key;
    if (object.contains("children"))
        for (size_t i = 0; i < object["children"].size(); ++i)
            if (std::string p =
                    firstWith(object["children"][i], at + "/children/" + std::to_string(i), key);
                !p.empty())
                return p;
    return {};
}

TEST(EditParts, ObjectEditsMatchAWholeSceneReparseOnEveryShippedScene) {
    // The Properties panel's edits, on the first top-level objects of every scene: a move,
    // a material, a shape's size at any depth (CSG leaves and group children included), a
    // transform removed, and a rename, which changes a name and so takes the whole path.
    std::mt19937 rng(20261217);
    std::uniform_real_distribution<double> u(-1.0, 1.0), unit(0.1, 2.0);
    int objects = 0, nested = 0;
    for (const auto& path : shippedScenes()) {
        SCOPED_TRACE(path.filename().string());
        SceneDocument doc = SceneDocument::load(path);
        const std::vector<std::string> materials = [&] {
            std::vector<std::string> m;
            for (const auto& [name, material] : doc.description().materials) m.push_back(name);
            return m;
        }();
        for (size_t i = 0; i < std::min<size_t>(4, doc.description().objects.size()); ++i) {
            const std::string at = "/objects/" + std::to_string(i);
            expectSameAsWholeScene(doc, setValuePatch(doc.json(), at + "/transform/translate",
                                                      vec3Json(Vec3(u(rng), u(rng), u(rng)))));
            if (!materials.empty())
                expectSameAsWholeScene(
                    doc, setValuePatch(doc.json(), at + "/material",
                                       materials[std::uniform_int_distribution<size_t>(
                                           0, materials.size() - 1)(rng)]));
            for (const char* key : {"radius", "center", "max", "top"}) {
                const std::string p = firstWith(doc.json().at(Json::json_pointer(at)), at, key);
                if (p.empty())
                    continue;
                nested += p.find("/children/") != std::string::npos;
                const Json old = doc.json().at(Json::json_pointer(p));
                expectSameAsWholeScene(
                    doc, setValuePatch(doc.json(), p,
                                       old.is_number()
                                           ? Json(old.get<double>() * unit(rng))
                                           : vec3Json(Vec3(old[0].get<double>() + unit(rng),
                                                           old[1].get<double>() + unit(rng),
                                                           old[2].get<double>() + unit(rng)))));
            }
            expectSameAsWholeScene(doc, removeValuePatch(doc.json(), at + "/transform"));
            expectSameAsWholeScene(
                doc, renameObjectPatch(doc, {static_cast<int>(i)}, "renamed_" + std::to_string(i)));
            ++objects;
        }
    }
    EXPECT_GT(objects, 30);
    EXPECT_GT(nested, 3);
}

TEST(EditParts, NestedObjectEditsMatchAWholeSceneReparse) {
    // An object below others is read under what it inherits: its depth, a material from
    // above, and whether it is a CSG operand. Edits that lean on each, on the first nested
    // objects of every scene; those the whole scene refuses must be refused alike.
    std::mt19937 rng(20261218);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    int edited = 0, operands = 0, inheriting = 0, uninherited = 0;
    for (const auto& path : shippedScenes()) {
        SCOPED_TRACE(path.filename().string());
        SceneDocument doc = SceneDocument::load(path);
        struct Nested {
            std::string pointer;
            bool operand;   // its parent is a CSG node
            bool inherits;  // an ancestor names a material
            bool ownMaterial;
        };
        std::vector<Nested> nested;
        std::function<void(const ObjectDesc&, const std::string&, bool)> walk =
            [&](const ObjectDesc& o, const std::string& at, bool above) {
                above = above || !o.material.empty();
                for (size_t c = 0; c < o.children.size(); ++c) {
                    const std::string child = at + "/children/" + std::to_string(c);
                    nested.push_back({child, std::holds_alternative<CsgDesc>(o.shape), above,
                                      !o.children[c].material.empty()});
                    walk(o.children[c], child, above);
                }
            };
        for (size_t i = 0; i < doc.description().objects.size(); ++i)
            walk(doc.description().objects[i], "/objects/" + std::to_string(i), false);
        // Spread over the tree (every k-th, 8 a scene), and the first 4 that have a
        // material of their own with one above them and without.
        std::vector<std::pair<std::string, bool>> picked;  // pointer, is a CSG operand
        const size_t step = std::max<size_t>(1, nested.size() / 8);
        int withAbove = 0, withoutAbove = 0;
        for (size_t k = 0; k < nested.size(); ++k) {
            const Nested& n = nested[k];
            int* own = n.ownMaterial ? (n.inherits ? &withAbove : &withoutAbove) : nullptr;
            if (k % step == 0 || (own && *own < 4)) {
                picked.emplace_back(n.pointer, n.operand);
                if (own)
                    ++*own;
            }
        }
        for (const auto& [at, operand] : picked) {
            SCOPED_TRACE(at);
            if (!doc.json().contains(Json::json_pointer(at)))
                continue;  // below a child replaced by a sphere earlier on
            const Json object = doc.json().at(Json::json_pointer(at));
            expectSameAsWholeScene(doc, setValuePatch(doc.json(), at + "/transform/translate",
                                                      vec3Json(Vec3(u(rng), u(rng), u(rng)))));
            if (object.contains("material")) {
                (reparsesWithout(doc, at + "/material") ? inheriting : uninherited) += 1;
                expectAsWholeScene(doc, removeValuePatch(doc.json(), at + "/material"));
            }
            if (operand) {
                ++operands;
                expectAsWholeScene(doc, setValuePatch(doc.json(), at + "/type", "disk"));
            }
            if (object.contains("children"))  // a whole child replaced by an unnamed sphere
                expectAsWholeScene(doc, setValuePatch(doc.json(), at + "/children/0",
                                                      Json{{"type", "sphere"},
                                                           {"center", Json::array({0.0, 0.0, 0.0})},
                                                           {"radius", 0.5}}));
            ++edited;
        }
    }
    EXPECT_GE(edited, 35);
    EXPECT_GT(operands, 3);
    EXPECT_GT(inheriting, 3);   // taken: the material above applies
    EXPECT_GE(uninherited, 3);  // refused: a leaf then has none
}

TEST(EditParts, RefusedValuesFailWhereTheWholeSceneWouldAndChangeNothing) {
    SceneDocument doc = SceneDocument::load(IRT_SOURCE_DIR "/scenes/museum.json");
    const CameraDesc camera = doc.description().camera;
    ASSERT_GE(doc.description().lights.size(), 2u);
    const std::string second = doc.description().lights[1].name;
    // A named sphere, a CSG node of two with a sphere first (each below a top-level
    // object past the first, so that its index shows in the error's place), and an object
    // that a note is pinned to.
    const auto find = [&](auto&& pred) {
        std::string found;
        std::function<void(const ObjectDesc&, const std::string&)> walk =
            [&](const ObjectDesc& o, const std::string& at) {
                if (found.empty() && pred(o))
                    found = at;
                for (size_t c = 0; c < o.children.size(); ++c)
                    walk(o.children[c], at + "/children/" + std::to_string(c));
            };
        const auto& objects = doc.description().objects;
        for (size_t i = 1; i < objects.size(); ++i)
            walk(objects[i], "/objects/" + std::to_string(i));
        EXPECT_FALSE(found.empty()) << "the museum has no such object";
        return found.empty() ? std::string("/objects/0") : found;
    };
    const std::string sphere = find([](const ObjectDesc& o) {
        return std::holds_alternative<SphereDesc>(o.shape) && !o.name.empty();
    });
    const std::string csg = find([](const ObjectDesc& o) {
        return std::holds_alternative<CsgDesc>(o.shape) && o.children.size() == 2 &&
               std::holds_alternative<SphereDesc>(o.children[0].shape);
    });
    const std::string csgLeaf = csg + "/children/0";
    const std::string pinned = [&] {
        for (const AnnotationDesc& a : doc.description().annotations)
            if (const auto p = findObjectByName(doc.description(), a.object); p && p->size() == 1)
                return objectPointer(*p);
        ADD_FAILURE() << "no note is pinned to a top-level object";
        return std::string("/objects/0");
    }();
    const std::string otherName = doc.description().objects[0].name;
    ASSERT_FALSE(otherName.empty());
    const Json refused[] = {
        setValuePatch(doc.json(), "/camera/fov_y_deg", 0.0),
        setValuePatch(doc.json(), "/camera/target", vec3Json(camera.eye)),
        setValuePatch(doc.json(), "/camera/up", vec3Json(camera.target - camera.eye)),
        setValuePatch(doc.json(), "/camera/eye", "here"),
        setValuePatch(doc.json(), "/camera/zoom", 2.0),
        removeValuePatch(doc.json(), "/camera/eye"),
        setValuePatch(doc.json(), "/camera", Json::array()),
        setValuePatch(doc.json(), "/materials/floor/roughness", -1.0),
        setValuePatch(doc.json(), "/materials/floor/texture", "no_such_texture"),
        setValuePatch(doc.json(), "/materials/floor/shininess", 3.0),
        setValuePatch(doc.json(), "/materials/floor/diffuse", Json::array({1, 2})),
        setValuePatch(doc.json(), "/lights/0/name", second),  // names are unique
        setValuePatch(doc.json(), "/lights/0/color", "white"),
        setValuePatch(doc.json(), "/lights/0/falloff", "cubic"),
        setValuePatch(doc.json(), "/lights/0/type", "area"),
        Json::array({{{"op", "remove"}, {"path", "/camera/eye/7"}}}),
        Json::array({{{"op", "remove"}, {"path", "/materials/floor/ior"}}}),
        // Objects: the place is the object's index in the whole list, at any depth.
        setValuePatch(doc.json(), sphere + "/radius", -1.0),
        setValuePatch(doc.json(), sphere + "/material", "no_such_material"),
        setValuePatch(doc.json(), sphere + "/type", "torus"),
        setValuePatch(doc.json(), sphere + "/transform/scale", 0.0),
        setValuePatch(doc.json(), sphere + "/transform/skew", 1.0),
        removeValuePatch(doc.json(), sphere + "/center"),
        setValuePatch(doc.json(), csgLeaf + "/type", "disk"),  // a CSG operand must be solid
        setValuePatch(doc.json(), csgLeaf + "/radius", "wide"),
        removeValuePatch(doc.json(), csg + "/children/1"),       // a union needs two
        setValuePatch(doc.json(), sphere + "/name", otherName),  // names are unique
        setValuePatch(doc.json(), csgLeaf + "/name", otherName),
        removeValuePatch(doc.json(), pinned + "/name"),  // an annotation is pinned to it
        Json::array({{{"op", "remove"}, {"path", sphere + "/no_such_key"}}}),
        Json::array({{{"op", "remove"}, {"path", "/objects/0" + sphere.substr(9) + "/radius"}}}),
        Json::array({{{"op", "move"}, {"from", sphere + "/radius"}, {"path", csgLeaf + "/radius"}},
                     {{"op", "remove"}, {"path", sphere + "/center"}}}),
    };
    for (const Json& patch : refused) expectRefusedAsWholeScene(doc, patch);
}

TEST(EditParts, WhatReachesBeyondAPartTakesTheWholeScenesPath) {
    // A new material, a removed light, a move between parts: each changes what the rest
    // refers to or counts, so the whole scene is validated (and refuses what it must).
    SceneDocument doc = SceneDocument::load(IRT_SOURCE_DIR "/scenes/museum.json");
    expectRefusedAsWholeScene(doc, removeValuePatch(doc.json(), "/materials/floor"));
    expectSameAsWholeScene(doc, setValuePatch(doc.json(), "/materials/new_one", Json::object()));
    expectSameAsWholeScene(doc, removeValuePatch(doc.json(), "/lights/0"));
    expectSameAsWholeScene(
        doc,
        Json::array(
            {{{"op", "copy"}, {"from", "/materials/floor/diffuse"}, {"path", "/lights/0/color"}}}));
}

TEST(EditParts, AnEditThatTakesTheSceneOverTheSizeLimitIsRefusedAsBefore) {
    // The loader's limit is on the whole text: a long light name within the part's own
    // document can still take the scene past it.
    const std::filesystem::path path = IRT_SOURCE_DIR "/scenes/sphere.json";
    const std::uintmax_t bytes = std::max<std::uintmax_t>(
        std::filesystem::file_size(path), SceneDocument::load(path).json().dump(2).size());
    LoadOptions options;
    options.maxFileBytes = bytes + 100;
    SceneDocument doc = SceneDocument::load(path, options);
    ASSERT_FALSE(doc.description().lights.empty());
    const std::string text = doc.text();
    for (size_t length : {50u, 150u}) {
        SCOPED_TRACE(length);
        const Json patch = setValuePatch(doc.json(), "/lights/0/name", std::string(length, 'x'));
        std::string expected;
        try {
            parseScene(doc.json().patch(patch).dump(2), doc.sourceFile(), options);
        } catch (const SceneError& e) {
            expected = e.message();
        }
        if (length == 50u) {
            EXPECT_EQ(expected, "");  // within the limit: taken
            doc.apply(patch);
            EXPECT_EQ(doc.description().lights[0].name, std::string(length, 'x'));
            continue;
        }
        ASSERT_NE(expected.find("more than the limit"), std::string::npos) << expected;
        try {
            doc.apply(patch);
            ADD_FAILURE() << "an edit past the size limit was taken";
        } catch (const SceneError& e) {
            EXPECT_EQ(e.message(), expected);
        }
    }
    EXPECT_NE(doc.text(), text);  // the first, shorter name stays
}

TEST(EditParts, AnUnchangedCameraIsAnEmptyEdit) {
    SceneDocument doc = SceneDocument::load(IRT_SOURCE_DIR "/scenes/sphere.json");
    const AppliedEdit edit =
        doc.apply(setValuePatch(doc.json(), "/camera", cameraJson(doc.description().camera)));
    EXPECT_TRUE(edit.empty());
    EXPECT_FALSE(edit.cameraOnly);
}

TEST(EditParts, MinusZeroOverZeroChangesNothingOnEitherPath) {
    // JSON's diff sees -0.0 equal to 0.0, so the edit is empty; the document must then stay
    // as it was, text included, whether the part's path or the whole scene's takes it (a
    // test of /format sends the same patch the whole way).
    SceneDocument doc = SceneDocument::load(IRT_SOURCE_DIR "/scenes/csg.json");
    ASSERT_EQ(doc.json().at(Json::json_pointer("/objects/0/max/1")), 0.0);
    const std::string text = doc.text();
    const Json patch =
        Json::array({{{"op", "replace"}, {"path", "/objects/0/max/1"}, {"value", -0.0}}});
    Json whole = patch;
    whole.push_back({{"op", "test"}, {"path", "/format"}, {"value", "irt-scene"}});
    for (const Json& p : {patch, whole}) {
        SCOPED_TRACE(p.dump());
        EXPECT_TRUE(doc.apply(p).empty());
        EXPECT_EQ(doc.text(), text);
        EXPECT_EQ(doc.json().dump(), Json::parse(text).dump());
    }
}

}  // namespace
}  // namespace irt

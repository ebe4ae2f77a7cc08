// SPDX-License-Identifier: MIT
//
// Editing (SPEC 8) on edits nobody chose: random sequences of edits on every bundled scene,
// as the studio makes them (pixel cache on, the fast path through the GL id buffer where a
// context can be had), each frame checked against a fresh base render of the edited scene.
// The edits move objects and point lights, turn directional lights, add and remove lights,
// change materials, light colours and the ambient and background colours, delete objects
// and move the camera, so that kept interpolants, kept (and relit) pixels and the last
// frame's cells all meet edits they must or must not see; every second sequence also under
// a tight memory cap. IRT_RANDOM_EDITS=N runs N sequences per scene instead of the two
// CTest runs.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <random>
#include <string>

#include "edit_test_util.h"
#include "gl/id_buffer.h"

namespace irt {
namespace {

using testing::replace;

/// One random edit of the document's current state, as a JSON patch (null: none possible).
/// `settings`: the ambient and background colours may change too, and objects may change
/// places in the list (without, the draws are those the sequences pinned below were found
/// with).
Json randomEdit(const SceneDocument& doc, std::mt19937_64& rng, double size, bool settings) {
    std::uniform_real_distribution<double> u(-1.0, 1.0), unit(0.0, 1.0);
    const Json& j = doc.json();
    auto vec3 = [](const Json& v) {
        return Vec3(v[0].get<double>(), v[1].get<double>(), v[2].get<double>());
    };
    auto json3 = [](const Vec3& v) { return Json::array({v.x, v.y, v.z}); };
    auto pick = [&](std::size_t n) { return std::size_t(unit(rng) * double(n)) % n; };
    const std::size_t objects = j.contains("objects") ? j["objects"].size() : 0;
    const std::size_t lights = j.contains("lights") ? j["lights"].size() : 0;
    for (int attempt = 0; attempt < 8; ++attempt) {
        switch (int(unit(rng) * (settings ? 10 : 8))) {
            case 0:  // move an object
                if (objects > 0) {
                    const std::size_t o = pick(objects);
                    const Json& object = j["objects"][o];
                    Vec3 t(0.0);
                    if (object.contains("transform") && object["transform"].contains("translate"))
                        t = vec3(object["transform"]["translate"]);
                    t += Vec3{u(rng), u(rng), u(rng)} * (0.05 * size);
                    if (!object.contains("transform"))
                        return Json::array(
                            {{{"op", "add"},
                              {"path", "/objects/" + std::to_string(o) + "/transform"},
                              {"value", {{"translate", json3(t)}}}}});
                    return Json::array(
                        {{{"op", "add"},
                          {"path", "/objects/" + std::to_string(o) + "/transform/translate"},
                          {"value", json3(t)}}});
                }
                break;
            case 1:  // a material's diffuse colour
                if (j.contains("materials") && !j["materials"].empty()) {
                    auto it = j["materials"].begin();
                    std::advance(it, pick(j["materials"].size()));
                    return Json::array(
                        {{{"op", "add"},
                          {"path", "/materials/" + it.key() + "/diffuse"},
                          // Black at times: a light's part that falls to nothing in a retint.
                          {"value",
                           json3(rng() % 4 == 0 ? Vec3(0.0)
                                                : Vec3{unit(rng), unit(rng), unit(rng)} * 0.9)}}});
                }
                break;
            case 2:  // a light's colour
                if (lights > 0)
                    // At times 10 to 10^5 times brighter: what a part's rounding is multiplied by.
                    return replace(
                        "/lights/" + std::to_string(pick(lights)) + "/color",
                        json3(Vec3{unit(rng), unit(rng), unit(rng)} *
                              (rng() % 4 == 0 ? std::pow(10.0, 1 + int(rng() % 5)) : 1.5)));
                break;
            case 3:  // move a point light, or turn a directional one
                if (lights > 0) {
                    const std::size_t l = pick(lights);
                    const Json& light = j["lights"][l];
                    if (light["type"] == "point")
                        return replace("/lights/" + std::to_string(l) + "/position",
                                       json3(vec3(light["position"]) +
                                             Vec3{u(rng), u(rng), u(rng)} * (0.05 * size)));
                    const Vec3 d = glm::normalize(vec3(light["direction"]));
                    return replace("/lights/" + std::to_string(l) + "/direction",
                                   json3(d + Vec3{u(rng), u(rng), u(rng)} * 0.2));
                }
                break;
            case 4:  // delete an object (keeping at least one)
                if (objects > 1)
                    return Json::array({{{"op", "remove"},
                                         {"path", "/objects/" + std::to_string(pick(objects))}}});
                break;
            case 5:  // add a light: a copy of one, moved or turned, at any index
                if (lights > 0 && lights < 8) {
                    Json light = j["lights"][pick(lights)];
                    std::string name;
                    for (int k = 0;; ++k) {
                        name = "random_light_" + std::to_string(k);
                        if (std::none_of(j["lights"].begin(), j["lights"].end(),
                                         [&](const Json& l) { return l["name"] == name; }))
                            break;
                    }
                    light["name"] = name;
                    if (light["type"] == "point")
                        light["position"] = json3(vec3(light["position"]) +
                                                  Vec3{u(rng), u(rng), u(rng)} * (0.1 * size));
                    else
                        light["direction"] = json3(glm::normalize(vec3(light["direction"])) +
                                                   Vec3{u(rng), u(rng), u(rng)} * 0.3);
                    light["color"] = json3(Vec3{unit(rng), unit(rng), unit(rng)} * 0.8);
                    return Json::array({{{"op", "add"},
                                         {"path", "/lights/" + std::to_string(pick(lights + 1))},
                                         {"value", light}}});
                }
                break;
            case 6:  // remove a light (the last one too)
                if (lights > 0)
                    return Json::array(
                        {{{"op", "remove"}, {"path", "/lights/" + std::to_string(pick(lights))}}});
                break;
            case 8:  // the ambient or the background colour (7: the camera, below)
                if (j.contains("settings"))
                    return Json::array(
                        {{{"op", "add"},
                          {"path", unit(rng) < 0.5 ? "/settings/ambient" : "/settings/background"},
                          {"value", json3(Vec3{unit(rng), unit(rng), unit(rng)} * 0.3)}}});
                break;
            case 9:  // an object to another place in the list (an outliner drag)
                if (objects > 1) {
                    const std::size_t from = pick(objects), to = pick(objects);
                    if (from != to)
                        return Json::array({{{"op", "move"},
                                             {"path", "/objects/" + std::to_string(to)},
                                             {"from", "/objects/" + std::to_string(from)}}});
                }
                break;
            default:  // move the camera
                return replace("/camera/eye", json3(vec3(j["camera"]["eye"]) +
                                                    Vec3{u(rng), u(rng), u(rng)} * (0.01 * size)));
        }
    }
    return nullptr;
}

struct SequenceOutcome {
    int edits = 0, refused = 0;
    std::uint64_t evicted = 0;
};

/// Random sequence s of six edits on scenes/`file`, each frame checked against base: ε 0.1,
/// or for odd s ε 0.5 under a tight memory cap. `settings` as for randomEdit.
SequenceOutcome editSequence(const std::string& file, int s, IdRasterizer* gl,
                             bool settings = true) {
    SequenceOutcome out;
    const std::uint64_t seed = 20261215u + 104729u * std::uint64_t(s);
    std::mt19937_64 rng(seed);
    InterpOptions o = smallImageOptions();
    o.epsilon = s % 2 ? 0.5 : 0.1;
    o.reusePixels = true;
    if (s % 2) {
        // SPEC 7 too: a cap far below a frame's needs evicts between the frames.
        o.memoryLimitBytes = 64 * 1024;
        o.evictAge = 1;
    }
    testing::Session session(file, o, 64, 48);
    if (gl)
        session.setIdRasterizer(std::make_unique<BorrowedRasterizer>(*gl));
    const double size = glm::length(session.scene().bounds().diagonal());
    session.renderAndVerify((file + ", as loaded").c_str());
    for (int k = 0; k < 6; ++k) {
        const Json patch = randomEdit(session.doc(), rng, size, settings);
        if (patch.is_null())
            break;
        try {
            session.edit(patch);
        } catch (const SceneError&) {
            ++out.refused;  // e.g. the camera moved onto its target: the document refuses
            continue;
        }
        ++out.edits;
        const std::string what = file + ", sequence " + std::to_string(s) + " (seed " +
                                 std::to_string(seed) + "), edit " + std::to_string(k) + ": " +
                                 patch.dump();
        out.evicted += session.renderAndVerify(what.c_str()).memory.evictedCells;
    }
    return out;
}

TEST(EditRandom, EveryBundledSceneStaysWithinEpsilonAfterEveryEdit) {
    const char* env = std::getenv("IRT_RANDOM_EDITS");
    const int sequences = env ? std::max(1, std::atoi(env)) : 2;
    std::string why;
    const std::unique_ptr<IdRasterizer> gl = createHeadlessIdRasterizer(&why);
    int scenes = 0;
    SequenceOutcome all;
    for (const auto& entry : std::filesystem::directory_iterator(IRT_SOURCE_DIR "/scenes")) {
        if (entry.path().extension() != ".json")
            continue;
        ++scenes;
        for (int s = 0; s < sequences; ++s) {
            const SequenceOutcome o = editSequence(entry.path().filename().string(), s, gl.get());
            all.edits += o.edits;
            all.refused += o.refused;
            all.evicted += o.evicted;
        }
    }
    EXPECT_GT(scenes, 20);
    EXPECT_GT(all.edits, 5 * scenes * sequences);
    if (sequences > 1) {
        EXPECT_GT(all.evicted, 0u);  // the capped sequences did evict
    }
    RecordProperty("edits", all.edits);
    RecordProperty("refused", all.refused);
}

// Found by IRT_RANDOM_EDITS=200: in shadows.json the table top and the cap of its leg are
// coplanar. A pixel on both, traced before the floor moved, was kept by the pixel cache;
// after the move the rebuilt BVH visited the other surface first, and base's pixel changed
// (ratio 15). Ties now go to the lower object index (render/scene.cpp).
TEST(EditRandom, ACoplanarPixelKeptAcrossAnEditIsBasesPixel) {
    std::string why;
    const std::unique_ptr<IdRasterizer> gl = createHeadlessIdRasterizer(&why);
    EXPECT_GT(editSequence("shadows.json", 139, gl.get(), false).edits, 0);
}

// Found by IRT_RANDOM_EDITS=600: in attack_far_away.json (coordinates of 3·10^4) the
// boxes the BVH culls by were padded less than the float ray's rounding there (10^-3).
// Deleting the ball rebuilt the BVH, and base then hit the box near its edge where it had
// missed before; the pixel cache kept the background (ratio 9.2). The pad now covers it.
TEST(EditRandom, AFarAwayBoxEdgeIsHitWhateverTheBvh) {
    std::string why;
    const std::unique_ptr<IdRasterizer> gl = createHeadlessIdRasterizer(&why);
    EXPECT_GT(editSequence("attack_far_away.json", 558, gl.get(), false).edits, 0);
}

}  // namespace
}  // namespace irt

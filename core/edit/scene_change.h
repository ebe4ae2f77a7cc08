// SPDX-License-Identifier: MIT
//
// What an edit changed, worked out by comparing two scene descriptions (SPEC 8). The
// renderer is never told what the user did: it gets the scene before and after, and this
// says, in the render scenes' terms (object, material, light and texture indices), what
// differs and where.
//
// Objects are matched by their render name (the file's name, or "objects[2].children[0]"
// for an unnamed one) and compared by everything that makes their geometry: the object's
// own JSON (shape, transform, CSG children and their materials), the transforms of the
// groups above it and the material it inherits. An object whose JSON differs in any way is
// "changed": its old bounds and its new bounds are both regions where geometry changed;
// for a CSG object that differs only in some leaves (the same operations, transforms and
// materials above them), those leaves' old and new bounds are, since the solid can differ
// only where one of them does. A
// material is changed when its JSON or its texture's JSON differs; a light when its JSON
// does (Power when only its colour differs, Geometry otherwise). The camera, views,
// annotations, paths and the image settings (size, ε) change nothing. The ambient colour
// changes every hit's local shading and the background colour every ray that leaves the
// scene (ambientChanged, backgroundChanged); the recursion depth, and a light moved, added
// or removed, change everything (but see onlyLights).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "geometry/ray.h"
#include "render/scene.h"
#include "scene/description.h"

namespace irt {

struct SceneChange {
    enum class LightChange : std::uint8_t { None, Power, Geometry };

    /// Nothing of the old radiance can be kept: why (empty when something can).
    std::string everything;
    /// Whether `everything` is only that lights moved (LightChange::Geometry), were added or
    /// were removed: every ray tree records every light, so no interpolant is kept, but a
    /// traced pixel keeps the other lights' parts, and the pixel cache shades the moved and
    /// added lights afresh at its hit.
    bool onlyLights = false;
    /// The ambient colour changed: every local shading (ambient·ρ_d) differs. Radiance is
    /// linear in it, so interpolants are re-weighted as for a light's colour; a traced pixel
    /// without reflected or refracted rays is moved to the new ambient part at its hit, and
    /// a pixel that saw only the background is kept.
    bool ambientChanged = false;
    /// The background colour changed: the radiance differs only along rays that leave the
    /// scene, so what never saw the background (interpolants and pixels alike) is kept.
    bool backgroundChanged = false;
    /// Old object → its new index, or −1 when it changed or was deleted.
    std::vector<int> objectMap;
    /// Old objects whose shading changed: one of their materials (or its texture) differs.
    std::vector<bool> shadingChanged;
    /// Of those, the ones whose materials changed only in the diffuse reflectance ρ_d: the
    /// diffuse colour, which texture, or the texture's content. A traced pixel's radiance is
    /// linear in ρ_d at its hit, so it can be moved to the new ρ_d without a ray.
    std::vector<bool> diffuseOnly;
    /// Of those, the ones whose materials changed only in their local shading: ρ_d (as
    /// above), the specular colour and the roughness. A traced pixel without reflected or
    /// refracted rays sees the same lights lit at the same hit, so it can be shaded there
    /// again without a ray. (diffuseOnly implies it.)
    std::vector<bool> localOnly;
    /// Old material → its new index (matched by name), −1 when it is gone.
    std::vector<int> materialMap;
    /// Per old light: how its match in the new scene differs (None for a removed one).
    std::vector<LightChange> lights;
    /// Old light → its new index, −1 when it was removed. With as many lights before as
    /// after, light l is light l (a rename is a colour edit); otherwise lights are matched by
    /// their names, which are unique. A new light no old one maps to was added.
    std::vector<int> lightMap;
    /// Old texture → its new index (−1: gone or changed).
    std::vector<int> textureMap;
    /// World boxes where geometry changed: the old bounds of changed and deleted objects, the
    /// new bounds of changed and added ones (of a CSG object's changed leaves only, see
    /// above), and where two kept objects that swapped places in the list overlap (of two
    /// surfaces at one distance the earlier object is seen).
    std::vector<Bounds3> regions;

    // What kind of edit it was, for the statistics.
    int objectsChanged = 0, objectsAdded = 0, objectsDeleted = 0, objectsReordered = 0;
    int materialsChanged = 0, texturesChanged = 0, lightsChanged = 0;

    bool resetsEverything() const { return !everything.empty(); }
    /// Whether the radiance of any ray may differ.
    bool any() const;
    /// A short description ("material", "light colour", "object moved", ...) for the stats.
    std::string kind() const;
};

/// The change from `before` (built as `beforeScene`) to `after` (built as `afterScene`).
SceneChange diffScenes(const SceneDescription& before, const Scene& beforeScene,
                       const SceneDescription& after, const Scene& afterScene);
/// The same, given each description's canonical JSON as well (SceneDocument::json), which
/// saves writing and parsing both.
SceneChange diffScenes(const nlohmann::json& beforeJson, const SceneDescription& before,
                       const Scene& beforeScene, const nlohmann::json& afterJson,
                       const SceneDescription& after, const Scene& afterScene);

}  // namespace irt

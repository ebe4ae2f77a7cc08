// SPDX-License-Identifier: MIT
#include "edit/scene_change.h"

#include <algorithm>
#include <map>

#include <nlohmann/json.hpp>

#include "scene/save.h"
#include "util/error.h"

namespace irt {
namespace {

using Json = nlohmann::json;

/// One render object as the description makes it: its render name and what its geometry
/// is made of (see scene_change.h).
struct ObjectSignature {
    std::string name;
    std::string geometry;
    const Json* object = nullptr;  ///< its JSON, in the document diffScenes was given
    std::string context;           ///< the transforms above it and the material it inherits
};

/// The render objects of `desc` in Scene's order (Scene::addObject: depth first, groups
/// flattened, a CSG one object).
void signatures(const ObjectDesc& obj, const Json& j, const Json& parents,
                const std::string& material, const std::string& path,
                std::vector<ObjectSignature>* out) {
    const std::string mat = obj.material.empty() ? material : obj.material;
    if (obj.isGroup()) {
        Json chain = parents;
        chain.push_back(j.contains("transform") ? j["transform"] : Json());
        const Json& children = j.at("children");
        for (size_t i = 0; i < obj.children.size(); ++i)
            signatures(obj.children[i], children.at(i), chain, mat,
                       path + ".children[" + std::to_string(i) + "]", out);
        return;
    }
    Json context = Json::object();
    context["parents"] = parents;
    context["material"] = mat;
    Json sig = context;
    sig["object"] = j;
    out->push_back({obj.name.empty() ? path : obj.name, sig.dump(), &j, context.dump()});
}

std::vector<ObjectSignature> signatures(const SceneDescription& desc, const Json& doc) {
    std::vector<ObjectSignature> out;
    static const Json none = Json::array();
    // Not a ?: of doc["objects"] and a temporary, which copies: `out` points into `doc`.
    const Json& objects = doc.contains("objects") ? doc["objects"] : none;
    for (size_t i = 0; i < desc.objects.size(); ++i)
        signatures(desc.objects[i], objects.at(i), Json::array(), "",
                   "objects[" + std::to_string(i) + "]", &out);
    return out;
}

const Json& section(const Json& doc, const char* key, const std::string& name) {
    static const Json none;
    if (!doc.contains(key) || !doc[key].contains(name))
        return none;
    return doc[key][name];
}

/// Outward by the coordinates' magnitude, as the object BVH pads its boxes.
Bounds3 padded(const Bounds3& b) {
    const Vec3 pad = 1e-9 * (glm::abs(b.lo) + glm::abs(b.hi)) + Vec3(1e-12);
    return {b.lo - pad, b.hi + pad};
}

/// Regions where kept objects changed places with one another in the object list. Two
/// surfaces at exactly one distance go to the lower index (Scene::intersect), so where two
/// such objects touch (coplanar faces, within both boxes) the other one may now be seen.
/// Many such boxes (a long list reversed) become their hull, one region.
void addReorderRegions(const Scene& beforeScene, SceneChange& c) {
    std::vector<std::pair<int, int>> kept;  // (old index, new index), by old index
    for (size_t i = 0; i < c.objectMap.size(); ++i)
        if (c.objectMap[i] >= 0)
            kept.emplace_back(int(i), c.objectMap[i]);
    const bool inOrder = std::is_sorted(
        kept.begin(), kept.end(), [](const auto& x, const auto& y) { return x.second < y.second; });
    if (inOrder)
        return;
    constexpr size_t kMaxReorderRegions = 64;
    std::vector<Bounds3> touching;  // kept only up to the cap; the hull of all of them
    Bounds3 hull;
    std::size_t pairs = 0;
    for (size_t x = 0; x < kept.size(); ++x)
        for (size_t y = x + 1; y < kept.size(); ++y) {
            if (kept[x].second < kept[y].second)
                continue;
            const Bounds3& a = beforeScene.objects()[size_t(kept[x].first)].bounds();
            const Bounds3& b = beforeScene.objects()[size_t(kept[y].first)].bounds();
            if (!a.overlaps(b))
                continue;
            const Bounds3 both = padded(Bounds3(glm::max(a.lo, b.lo), glm::min(a.hi, b.hi)));
            hull.extend(both);
            if (++pairs <= kMaxReorderRegions)
                touching.push_back(both);
        }
    if (pairs > kMaxReorderRegions)
        touching.assign(1, hull);
    c.regions.insert(c.regions.end(), touching.begin(), touching.end());
    c.objectsReordered += pairs > 0 ? 1 : 0;
}

/// Walks two CSG descriptions side by side, numbering leaves depth-first as CsgTree does:
/// appends the leaves that differ to `changed`; false when anything but leaves differs (an
/// operation, a transform or material of an inner node, the number of children).
bool changedCsgLeaves(const Json& a, const Json& b, int* leaf, std::vector<int>* changed) {
    const bool innerA = a.contains("children"), innerB = b.contains("children");
    if (innerA != innerB)
        return false;
    if (!innerA) {
        if (a != b)
            changed->push_back(*leaf);
        ++*leaf;
        return true;
    }
    const Json &ca = a["children"], &cb = b["children"];
    if (!ca.is_array() || !cb.is_array() || ca.size() != cb.size())
        return false;
    Json ra = a, rb = b;
    ra.erase("children");
    rb.erase("children");
    if (ra != rb)
        return false;
    for (size_t k = 0; k < ca.size(); ++k)
        if (!changedCsgLeaves(ca[k], cb[k], leaf, changed))
            return false;
    return true;
}

}  // namespace

bool SceneChange::any() const {
    if (resetsEverything() || ambientChanged || backgroundChanged || !regions.empty())
        return true;
    for (bool s : shadingChanged)
        if (s)
            return true;
    return std::any_of(lights.begin(), lights.end(),
                       [](LightChange c) { return c != LightChange::None; });
}

std::string SceneChange::kind() const {
    std::vector<std::string> parts;
    if (resetsEverything())
        parts.push_back(everything);
    if (ambientChanged)
        parts.push_back("ambient");
    if (backgroundChanged)
        parts.push_back("background");
    if (objectsChanged)
        parts.push_back("object changed");
    if (objectsAdded)
        parts.push_back("object added");
    if (objectsDeleted)
        parts.push_back("object deleted");
    if (materialsChanged)
        parts.push_back("material");
    if (texturesChanged)
        parts.push_back("texture");
    if (objectsReordered)
        parts.push_back("objects reordered");
    if (lightsChanged && !resetsEverything())
        parts.push_back("light colour");
    if (parts.empty())
        return "none";
    std::string s = parts[0];
    for (size_t i = 1; i < parts.size(); ++i) s += ", " + parts[i];
    return s;
}

SceneChange diffScenes(const SceneDescription& before, const Scene& beforeScene,
                       const SceneDescription& after, const Scene& afterScene) {
    return diffScenes(Json::parse(sceneToJson(before)), before, beforeScene,
                      Json::parse(sceneToJson(after)), after, afterScene);
}

SceneChange diffScenes(const Json& a, const SceneDescription& before, const Scene& beforeScene,
                       const Json& b, const SceneDescription& after, const Scene& afterScene) {
    SceneChange c;

    // Radiance settings and the set of lights: every ray tree records every light, so a
    // light added, removed or moved leaves no interpolant provably unchanged; nor does a new
    // recursion depth, which may end or extend any ray tree.
    const SettingsDesc &sa = before.settings, &sb = after.settings;
    c.ambientChanged = sa.ambient != sb.ambient;
    c.backgroundChanged = sa.background != sb.background;
    c.lights.assign(before.lights.size(), SceneChange::LightChange::None);
    c.lightMap.assign(before.lights.size(), -1);
    if (before.lights.size() == after.lights.size()) {
        for (size_t l = 0; l < before.lights.size(); ++l) c.lightMap[l] = int(l);
    } else {
        std::map<std::string, int> newLight;
        for (size_t l = 0; l < after.lights.size(); ++l) newLight[after.lights[l].name] = int(l);
        for (size_t l = 0; l < before.lights.size(); ++l) {
            const auto it = newLight.find(before.lights[l].name);
            c.lightMap[l] = it != newLight.end() ? it->second : -1;
        }
        c.everything = before.lights.size() < after.lights.size() ? "light added" : "light removed";
        c.onlyLights = true;
        c.lightsChanged = int(std::max(before.lights.size(), after.lights.size()) -
                              std::min(before.lights.size(), after.lights.size()));
    }
    for (size_t l = 0; l < before.lights.size(); ++l) {
        if (c.lightMap[l] < 0)
            continue;
        LightDesc la = before.lights[l], lb = after.lights[size_t(c.lightMap[l])];
        if (la == lb)
            continue;
        ++c.lightsChanged;
        la.color = lb.color;
        la.name = lb.name;
        if (la == lb) {
            c.lights[l] = SceneChange::LightChange::Power;
        } else {
            c.lights[l] = SceneChange::LightChange::Geometry;
            if (c.everything.empty())
                c.everything = "light moved";
            c.onlyLights = true;
        }
    }
    if (sa.maxDepth != sb.maxDepth) {
        c.everything = "recursion depth";
        c.onlyLights = false;
    }

    // Textures and materials, matched by name (the scenes index them in name order).
    std::vector<std::string> textureNames;
    for (const auto& [name, t] : before.textures) {
        (void)t;
        textureNames.push_back(name);
    }
    std::map<std::string, int> newTexture;
    {
        int i = 0;
        for (const auto& [name, t] : after.textures) {
            (void)t;
            newTexture[name] = i++;
        }
    }
    if (beforeScene.textures().size() != before.textures.size() ||
        afterScene.textures().size() != after.textures.size())
        throw Error("diffScenes: the scenes were not built from these descriptions");
    std::map<std::string, bool> textureChanged;
    for (size_t i = 0; i < textureNames.size(); ++i) {
        const std::string& name = textureNames[i];
        auto it = newTexture.find(name);
        // The file's content too: a texture rewritten on disk keeps its description.
        const bool same =
            it != newTexture.end() &&
            section(a, "textures", name) == section(b, "textures", name) &&
            before.textures.at(name).resolvedPath == after.textures.at(name).resolvedPath &&
            beforeScene.textures()[i].sameContent(afterScene.textures()[size_t(it->second)]);
        textureChanged[name] = !same;
        c.textureMap.push_back(same ? it->second : -1);
        c.texturesChanged += same ? 0 : 1;
    }
    std::map<std::string, int> newMaterial;
    {
        int i = 0;
        for (const auto& [name, m] : after.materials) {
            (void)m;
            newMaterial[name] = i++;
        }
    }
    std::vector<bool> materialChanged, diffuseOnly, localOnly;
    for (const auto& [name, m] : before.materials) {
        const Json &ma = section(a, "materials", name), &mb = section(b, "materials", name);
        bool changed = ma != mb;
        if (!m.texture.empty() && textureChanged.count(m.texture) && textureChanged[m.texture])
            changed = true;
        materialChanged.push_back(changed);
        c.materialsChanged += changed ? 1 : 0;
        const auto it = newMaterial.find(name);
        c.materialMap.push_back(it != newMaterial.end() ? it->second : -1);
        // Only ρ_d: the diffuse colour, which texture, or the texture's content; only the
        // local shading: those, the specular colour and the roughness.
        bool diffuse = !changed, local = !changed;
        if (changed && it != newMaterial.end() && ma.is_object() && mb.is_object()) {
            Json ra = ma, rb = mb;
            for (Json* r : {&ra, &rb}) {
                r->erase("diffuse");
                r->erase("texture");
            }
            diffuse = ra == rb;
            for (Json* r : {&ra, &rb}) {
                r->erase("specular");
                r->erase("roughness");
            }
            local = ra == rb;
        }
        diffuseOnly.push_back(diffuse);
        localOnly.push_back(local);
    }

    // Objects, matched by render name and compared by their geometry's description.
    const auto oldObjects = signatures(before, a), newObjects = signatures(after, b);
    if (oldObjects.size() != beforeScene.objects().size() ||
        newObjects.size() != afterScene.objects().size())
        throw Error("diffScenes: the scenes were not built from these descriptions");
    std::multimap<std::string, int> oldByName;
    for (size_t i = 0; i < oldObjects.size(); ++i) oldByName.emplace(oldObjects[i].name, int(i));
    c.objectMap.assign(oldObjects.size(), -1);
    std::vector<bool> newMatched(newObjects.size(), false);
    for (size_t j = 0; j < newObjects.size(); ++j) {
        auto [lo, hi] = oldByName.equal_range(newObjects[j].name);
        for (auto it = lo; it != hi; ++it) {
            const int i = it->second;
            if (c.objectMap[i] < 0 && oldObjects[i].geometry == newObjects[j].geometry) {
                c.objectMap[i] = int(j);
                newMatched[j] = true;
                break;
            }
        }
    }
    // Then by geometry alone: an unnamed object's render name is its path, which shifts when
    // an earlier sibling goes; identical geometry and material make identical radiance.
    std::multimap<std::string, int> oldByGeometry;
    for (size_t i = 0; i < oldObjects.size(); ++i)
        if (c.objectMap[i] < 0)
            oldByGeometry.emplace(oldObjects[i].geometry, int(i));
    for (size_t j = 0; j < newObjects.size(); ++j) {
        if (newMatched[j])
            continue;
        auto it = oldByGeometry.find(newObjects[j].geometry);
        if (it == oldByGeometry.end())
            continue;
        c.objectMap[it->second] = int(j);
        newMatched[j] = true;
        oldByGeometry.erase(it);
    }
    std::multimap<std::string, int> newByName;
    for (size_t j = 0; j < newObjects.size(); ++j) newByName.emplace(newObjects[j].name, int(j));
    // A CSG object changed in some leaves only (the same operations, and the same transforms
    // and materials above the leaves): whether a point is inside the solid can change only
    // where it changed for one of those leaves, inside their old or new boxes, so a segment
    // that misses those boxes meets the solid as before. Those boxes are the regions, not
    // the whole object's (the sculpture's foot, not the sculpture). The object itself is
    // still changed: what it cached, and what cached a hit on it, goes.
    std::vector<bool> newCovered(newObjects.size(), false);
    auto csgLeafRegions = [&](size_t i) {
        const SceneObject& oldObject = beforeScene.objects()[i];
        if (!oldObject.isCsg())
            return false;
        auto [lo, hi] = newByName.equal_range(oldObjects[i].name);
        for (auto it = lo; it != hi; ++it) {
            const size_t j = size_t(it->second);
            const SceneObject& newObject = afterScene.objects()[j];
            if (newMatched[j] || newCovered[j] || !newObject.isCsg() ||
                oldObjects[i].context != newObjects[j].context)
                continue;
            int leaf = 0;
            std::vector<int> leaves;
            if (!changedCsgLeaves(*oldObjects[i].object, *newObjects[j].object, &leaf, &leaves))
                continue;
            const CsgTree& was = std::get<CsgTree>(oldObject.geometry);
            const CsgTree& is = std::get<CsgTree>(newObject.geometry);
            if (was.leafCount() != leaf || is.leafCount() != leaf)
                continue;
            // A changed point lies in the solid before or after, so in one of the object's
            // boxes too (a leaf's box may be the looser of the two).
            Bounds3 hull = oldObject.bounds();
            hull.extend(newObject.bounds());
            for (int k : leaves)
                for (const Bounds3& box : {was.leaf(k).worldBounds(), is.leaf(k).worldBounds()})
                    if (box.overlaps(hull))  // (the constructor orders its corners)
                        c.regions.push_back(
                            padded(Bounds3(glm::max(box.lo, hull.lo), glm::min(box.hi, hull.hi))));
            newCovered[j] = true;
            return true;
        }
        return false;
    };
    for (size_t i = 0; i < oldObjects.size(); ++i) {
        if (c.objectMap[i] >= 0)
            continue;
        if (csgLeafRegions(i)) {
            ++c.objectsChanged;
            continue;
        }
        c.regions.push_back(padded(beforeScene.objects()[i].bounds()));
        ++(newByName.count(oldObjects[i].name) ? c.objectsChanged : c.objectsDeleted);
    }
    for (size_t j = 0; j < newObjects.size(); ++j) {
        if (newMatched[j] || newCovered[j])
            continue;
        c.regions.push_back(padded(afterScene.objects()[j].bounds()));
        if (!oldByName.count(newObjects[j].name))
            ++c.objectsAdded;
    }
    addReorderRegions(beforeScene, c);

    c.shadingChanged.assign(oldObjects.size(), false);
    c.diffuseOnly.assign(oldObjects.size(), false);
    c.localOnly.assign(oldObjects.size(), false);
    for (size_t i = 0; i < oldObjects.size(); ++i) {
        bool diffuse = true, local = true;
        for (int m : beforeScene.objects()[i].materials)
            if (m >= 0 && size_t(m) < materialChanged.size() && materialChanged[m]) {
                c.shadingChanged[i] = true;
                diffuse = diffuse && diffuseOnly[m];
                local = local && localOnly[m];
            }
        c.diffuseOnly[i] = c.shadingChanged[i] && diffuse;
        c.localOnly[i] = c.shadingChanged[i] && local;
    }
    return c;
}

}  // namespace irt

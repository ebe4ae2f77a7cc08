// SPDX-License-Identifier: MIT
#include "edit/scene_edits.h"

#include <algorithm>
#include <charconv>
#include <string_view>

#include "util/error.h"

namespace irt {

namespace {

void collectNames(const std::vector<ObjectDesc>& objects, std::set<std::string>* names) {
    for (const ObjectDesc& o : objects) {
        if (!o.name.empty())
            names->insert(o.name);
        collectNames(o.children, names);
    }
}

bool findByName(const std::vector<ObjectDesc>& objects, const std::string& name, ObjectPath* path) {
    for (size_t i = 0; i < objects.size(); ++i) {
        path->push_back(int(i));
        if (objects[i].name == name || findByName(objects[i].children, name, path))
            return true;
        path->pop_back();
    }
    return false;
}

/// Renames every named node of a copied subtree so that no name is taken twice.
void renameCopy(Json& object, std::set<std::string>* taken) {
    if (object.contains("name")) {
        std::string name = uniqueName(object["name"].get<std::string>() + "_copy", *taken);
        taken->insert(name);
        object["name"] = name;
    }
    if (object.contains("children"))
        for (Json& child : object["children"]) renameCopy(child, taken);
}

/// Patch operations that remove the annotations whose `object` is in `names`, last first
/// so that earlier indices stay valid.
void removeAnnotationsOf(const SceneDescription& scene, const std::set<std::string>& names,
                         Json* patch) {
    for (size_t i = scene.annotations.size(); i-- > 0;)
        if (!scene.annotations[i].object.empty() && names.count(scene.annotations[i].object))
            patch->push_back({{"op", "remove"}, {"path", "/annotations/" + std::to_string(i)}});
}

/// Replace operations that set `key` to `to` in every object of the tree below `pointer`
/// (a list of objects) whose `key` is `from`.
void repointObjects(const Json& objects, const std::string& pointer, const char* key,
                    const std::string& from, const std::string& to, Json* patch) {
    for (size_t i = 0; i < objects.size(); ++i) {
        const Json& o = objects[i];
        const std::string at = pointer + "/" + std::to_string(i);
        if (o.contains(key) && o[key] == from)
            patch->push_back({{"op", "replace"}, {"path", at + "/" + key}, {"value", to}});
        if (o.contains("children"))
            repointObjects(o["children"], at + "/children", key, from, to, patch);
    }
}

/// Checks a rename of `what` from `from` to `to` among `taken`; throws Error if it cannot be.
void checkRename(const char* what, const std::string& from, const std::string& to,
                 const std::set<std::string>& taken) {
    if (!taken.count(from))
        throw Error(std::string("there is no ") + what + " '" + from + "'");
    if (to.empty())
        throw Error(std::string("a ") + what + " needs a name");
    if (to != from && taken.count(to))
        throw Error(std::string("there is already a ") + what + " '" + to + "'");
}

template <typename Map>
std::set<std::string> keysOf(const Map& map) {
    std::set<std::string> keys;
    for (const auto& [k, _] : map) keys.insert(k);
    return keys;
}

/// A move of `section`'s key `from` to `to` (a map in the canonical JSON).
Json moveKeyOp(const char* section, const std::string& from, const std::string& to) {
    const std::string base = std::string("/") + section + "/";
    return {{"op", "move"}, {"from", base + pointerToken(from)}, {"path", base + pointerToken(to)}};
}

}  // namespace

std::string childrenPointer(const ObjectPath& parent) {
    return parent.empty() ? std::string("/objects") : objectPointer(parent) + "/children";
}

std::string objectPointer(const ObjectPath& path) {
    std::string p = "/objects";
    for (size_t i = 0; i < path.size(); ++i) {
        if (i > 0)
            p += "/children";
        p += '/';  // appended apart: GCC 12 warns falsely (-Wrestrict) on "/" + to_string()
        p += std::to_string(path[i]);
    }
    return p;
}

const ObjectDesc* findObject(const SceneDescription& scene, const ObjectPath& path) {
    const std::vector<ObjectDesc>* list = &scene.objects;
    const ObjectDesc* object = nullptr;
    for (int index : path) {
        if (index < 0 || size_t(index) >= list->size())
            return nullptr;
        object = &(*list)[size_t(index)];
        list = &object->children;
    }
    return object;
}

std::optional<ObjectPath> findObjectByName(const SceneDescription& scene, const std::string& name) {
    ObjectPath path;
    if (!name.empty() && findByName(scene.objects, name, &path))
        return path;
    return std::nullopt;
}

std::string objectDisplayName(const SceneDescription& scene, const ObjectPath& path) {
    if (const ObjectDesc* o = findObject(scene, path); o && !o->name.empty())
        return o->name;
    std::string s = "objects";
    for (size_t i = 0; i < path.size(); ++i)
        s += (i > 0 ? ".children[" : "[") + std::to_string(path[i]) + "]";
    return s;
}

std::optional<ObjectPath> findObjectByDisplayName(const SceneDescription& scene,
                                                  const std::string& name) {
    if (std::optional<ObjectPath> path = findObjectByName(scene, name))
        return path;
    // objects[2].children[0]: each index, then ".children[" before the next.
    constexpr std::string_view kFirst = "objects[", kChild = ".children[";
    std::string_view rest = name;
    if (!rest.starts_with(kFirst))
        return std::nullopt;
    rest.remove_prefix(kFirst.size());
    ObjectPath path;
    for (;;) {
        int index = 0;
        const auto [at, error] = std::from_chars(rest.data(), rest.data() + rest.size(), index);
        if (error != std::errc() || at == rest.data() + rest.size() || *at != ']')
            return std::nullopt;
        path.push_back(index);
        rest.remove_prefix(std::size_t(at - rest.data()) + 1);
        if (rest.empty())
            break;
        if (!rest.starts_with(kChild))
            return std::nullopt;
        rest.remove_prefix(kChild.size());
    }
    const ObjectDesc* object = findObject(scene, path);
    if (!object || !object->name.empty())
        return std::nullopt;
    return path;
}

std::set<std::string> objectNames(const SceneDescription& scene) {
    std::set<std::string> names;
    collectNames(scene.objects, &names);
    return names;
}

std::string uniqueName(const std::string& base, const std::set<std::string>& taken) {
    if (!taken.count(base))
        return base;
    for (int i = 2;; ++i) {
        std::string name = base + "_" + std::to_string(i);
        if (!taken.count(name))
            return name;
    }
}

std::string pointerToken(const std::string& token) {
    std::string out;
    for (char c : token) {
        if (c == '~')
            out += "~0";
        else if (c == '/')
            out += "~1";
        else
            out += c;
    }
    return out;
}

Json setValuePatch(const Json& doc, const std::string& pointer, const Json& value) {
    Json::json_pointer ptr(pointer);
    if (doc.contains(ptr))
        return Json::array({{{"op", "replace"}, {"path", pointer}, {"value", value}}});
    // Canonical JSON leaves out empty sections: create the missing objects on the way.
    Json nested = value;
    while (!ptr.empty() && !ptr.parent_pointer().empty() && !doc.contains(ptr.parent_pointer())) {
        nested = Json{{ptr.back(), nested}};
        ptr = ptr.parent_pointer();
    }
    return Json::array({{{"op", "add"}, {"path", ptr.to_string()}, {"value", nested}}});
}

Json appendPatch(const Json& doc, const std::string& listPointer, const Json& value) {
    if (!doc.contains(Json::json_pointer(listPointer)))
        return Json::array(
            {{{"op", "add"}, {"path", listPointer}, {"value", Json::array({value})}}});
    return Json::array({{{"op", "add"}, {"path", listPointer + "/-"}, {"value", value}}});
}

Json removeValuePatch(const Json& doc, const std::string& pointer) {
    if (!doc.contains(Json::json_pointer(pointer)))
        return Json::array();
    return Json::array({{{"op", "remove"}, {"path", pointer}}});
}

Json addObjectPatch(const Json& doc, const ObjectPath& parent, const Json& object) {
    return appendPatch(doc, childrenPointer(parent), object);
}

Json duplicateObjectPatch(const SceneDocument& doc, const ObjectPath& path) {
    if (path.empty() || !findObject(doc.description(), path))
        throw Error("duplicate: no object at " + objectPointer(path));
    Json copy = doc.json().at(Json::json_pointer(objectPointer(path)));
    std::set<std::string> taken = objectNames(doc.description());
    renameCopy(copy, &taken);
    ObjectPath after = path;
    after.back() += 1;
    return Json::array({{{"op", "add"}, {"path", objectPointer(after)}, {"value", copy}}});
}

Json deleteObjectPatch(const SceneDocument& doc, const ObjectPath& path) {
    const ObjectDesc* object = findObject(doc.description(), path);
    if (path.empty() || !object)
        throw Error("delete: no object at " + objectPointer(path));
    std::set<std::string> names;
    if (!object->name.empty())
        names.insert(object->name);
    collectNames(object->children, &names);
    Json patch = Json::array();
    removeAnnotationsOf(doc.description(), names, &patch);
    patch.push_back({{"op", "remove"}, {"path", objectPointer(path)}});
    return patch;
}

Json renameObjectPatch(const SceneDocument& doc, const ObjectPath& path, const std::string& name) {
    const ObjectDesc* object = findObject(doc.description(), path);
    if (path.empty() || !object)
        throw Error("rename: no object at " + objectPointer(path));
    std::string pointer = objectPointer(path) + "/name";
    Json patch = name.empty() ? removeValuePatch(doc.json(), pointer)
                              : setValuePatch(doc.json(), pointer, name);
    if (!object->name.empty()) {
        const auto& annotations = doc.description().annotations;
        for (size_t i = 0; i < annotations.size(); ++i) {
            if (annotations[i].object != object->name)
                continue;
            std::string at = "/annotations/" + std::to_string(i);
            if (name.empty())
                throw Error("rename: annotation '" + annotations[i].id + "' is pinned to '" +
                            object->name + "', so it needs a name");
            patch.push_back({{"op", "replace"}, {"path", at + "/object"}, {"value", name}});
        }
    }
    return patch;
}

Json moveObjectPatch(const Json& doc, const ObjectPath& from, const ObjectPath& newParent,
                     int row) {
    if (from.empty())
        throw Error("move: no object given");
    const size_t k = from.size() - 1;
    bool samePrefix =
        newParent.size() >= k && std::equal(from.begin(), from.begin() + k, newParent.begin());
    if (samePrefix && newParent.size() > k && newParent[k] == from[k])
        throw Error("move: an object cannot become its own descendant");
    // Paths after `from` is removed: a later sibling of `from` on the way down shifts up.
    ObjectPath parent = newParent;
    if (samePrefix && parent.size() > k && parent[k] > from[k])
        parent[k] -= 1;
    bool sameParent = samePrefix && newParent.size() == k;
    if (sameParent && row >= 0 && row > from[k])
        row -= 1;
    if (sameParent && row == from[k])
        return Json::array();
    Json patch = Json::array();
    if (!doc.contains(Json::json_pointer(childrenPointer(newParent))))
        patch.push_back(
            {{"op", "add"}, {"path", childrenPointer(newParent)}, {"value", Json::array()}});
    std::string target = childrenPointer(parent) + "/" + (row < 0 ? "-" : std::to_string(row));
    patch.push_back({{"op", "move"}, {"from", objectPointer(from)}, {"path", target}});
    return patch;
}

Json renameMaterialPatch(const SceneDocument& doc, const std::string& from, const std::string& to) {
    checkRename("material", from, to, keysOf(doc.description().materials));
    Json patch = Json::array();
    if (to == from)
        return patch;
    patch.push_back(moveKeyOp("materials", from, to));
    if (doc.json().contains("objects"))
        repointObjects(doc.json()["objects"], "/objects", "material", from, to, &patch);
    return patch;
}

namespace {

void collectUsers(const std::vector<ObjectDesc>& objects, const std::string& material,
                  const SceneDescription& scene, ObjectPath* path,
                  std::vector<std::string>* users) {
    for (size_t i = 0; i < objects.size(); ++i) {
        path->push_back(int(i));
        if (objects[i].material == material)
            users->push_back(objectDisplayName(scene, *path));
        collectUsers(objects[i].children, material, scene, path, users);
        path->pop_back();
    }
}

}  // namespace

Json deleteMaterialPatch(const SceneDocument& doc, const std::string& name) {
    if (!doc.description().materials.count(name))
        throw Error("there is no material '" + name + "'");
    std::vector<std::string> users;
    ObjectPath path;
    collectUsers(doc.description().objects, name, doc.description(), &path, &users);
    if (!users.empty()) {
        std::string list;
        const size_t shown = std::min<size_t>(users.size(), 3);
        for (size_t i = 0; i < shown; ++i) list += (i ? ", '" : "'") + users[i] + "'";
        if (users.size() > shown)
            list += " and " + std::to_string(users.size() - shown) + " more";
        throw Error("material '" + name + "' is used by " +
                    (users.size() == 1 ? "object " : "objects ") + list +
                    "; give them another material first");
    }
    return Json::array({{{"op", "remove"}, {"path", "/materials/" + pointerToken(name)}}});
}

Json renameTexturePatch(const SceneDocument& doc, const std::string& from, const std::string& to) {
    checkRename("texture", from, to, keysOf(doc.description().textures));
    Json patch = Json::array();
    if (to == from)
        return patch;
    patch.push_back(moveKeyOp("textures", from, to));
    for (const auto& [name, m] : doc.description().materials)
        if (m.texture == from)
            patch.push_back({{"op", "replace"},
                             {"path", "/materials/" + pointerToken(name) + "/texture"},
                             {"value", to}});
    return patch;
}

Json deleteTexturePatch(const SceneDocument& doc, const std::string& name) {
    if (!doc.description().textures.count(name))
        throw Error("there is no texture '" + name + "'");
    std::string users;
    for (const auto& [m, desc] : doc.description().materials)
        if (desc.texture == name)
            users += (users.empty() ? "'" : ", '") + m + "'";
    if (!users.empty())
        throw Error("texture '" + name + "' is used by material " + users);
    return Json::array({{{"op", "remove"}, {"path", "/textures/" + pointerToken(name)}}});
}

namespace {

std::optional<size_t> viewIndex(const SceneDescription& scene, const std::string& name) {
    const ViewDesc* v = scene.findView(name);
    return v ? std::optional<size_t>(size_t(v - scene.views.data())) : std::nullopt;
}

std::set<std::string> viewNames(const SceneDescription& scene) {
    std::set<std::string> names;
    for (const ViewDesc& v : scene.views) names.insert(v.name);
    return names;
}

}  // namespace

Json addTexturePatch(const SceneDocument& doc, const std::string& base, const Json& texture,
                     std::string* name) {
    *name = uniqueName(base, keysOf(doc.description().textures));
    return setValuePatch(doc.json(), "/textures/" + pointerToken(*name), texture);
}

Json addViewPatch(const SceneDocument& doc, const CameraDesc& camera, std::string* name) {
    *name = uniqueName("view", viewNames(doc.description()));
    return appendPatch(doc.json(), "/views", Json{{"name", *name}, {"camera", cameraJson(camera)}});
}

Json renameViewPatch(const SceneDocument& doc, const std::string& from, const std::string& to) {
    checkRename("view", from, to, viewNames(doc.description()));
    Json patch = Json::array();
    if (to == from)
        return patch;
    patch.push_back(
        {{"op", "replace"},
         {"path", "/views/" + std::to_string(*viewIndex(doc.description(), from)) + "/name"},
         {"value", to}});
    const auto& notes = doc.description().annotations;
    for (size_t i = 0; i < notes.size(); ++i)
        if (notes[i].view == from)
            patch.push_back({{"op", "replace"},
                             {"path", "/annotations/" + std::to_string(i) + "/view"},
                             {"value", to}});
    return patch;
}

Json deleteViewPatch(const SceneDocument& doc, const std::string& name) {
    const std::optional<size_t> index = viewIndex(doc.description(), name);
    if (!index)
        throw Error("there is no view '" + name + "'");
    Json patch = Json::array();
    const auto& notes = doc.description().annotations;
    for (size_t i = 0; i < notes.size(); ++i)
        if (notes[i].view == name)
            patch.push_back(
                {{"op", "remove"}, {"path", "/annotations/" + std::to_string(i) + "/view"}});
    patch.push_back({{"op", "remove"}, {"path", "/views/" + std::to_string(*index)}});
    return patch;
}

Json vec3Json(const Vec3& v) {
    return Json::array({v.x, v.y, v.z});
}

Json cameraJson(const CameraDesc& camera) {
    return {{"eye", vec3Json(camera.eye)},
            {"target", vec3Json(camera.target)},
            {"up", vec3Json(camera.up)},
            {"fov_y_deg", camera.fovYDeg}};
}

}  // namespace irt

// SPDX-License-Identifier: MIT
//
// Builders for the edits the studio makes, each returning an RFC 6902 JSON Patch against a
// document's canonical JSON (edit/scene_document.h). They only compose patches; whether the
// result is a valid scene is for SceneDocument::apply to decide. Objects are addressed by
// an ObjectPath, the child indices from the top-level `objects` list down the tree.
// Edits that change names keep references consistent: renaming an object re-points the
// annotations pinned to it, deleting one removes them; renaming a material, texture or view
// re-points the objects, materials or notes that name it.
#pragma once

#include <optional>
#include <set>
#include <string>
#include <vector>

#include "edit/scene_document.h"

namespace irt {

/// Child indices from the top-level `objects` list down: {2, 0} is objects[2].children[0].
using ObjectPath = std::vector<int>;

/// "/objects/2/children/0" for {2, 0}; "/objects" for {}.
std::string objectPointer(const ObjectPath& path);
/// The JSON pointer of a path's children list: "/objects" for {}, ".../children" otherwise.
std::string childrenPointer(const ObjectPath& parent);
/// The object at `path`, or nullptr.
const ObjectDesc* findObject(const SceneDescription& scene, const ObjectPath& path);
/// The path of the object named `name` (depth-first), if any.
std::optional<ObjectPath> findObjectByName(const SceneDescription& scene, const std::string& name);
/// The object's name, or the render scene's name for an unnamed one ("objects[2].children[0]").
std::string objectDisplayName(const SceneDescription& scene, const ObjectPath& path);
/// The path of the object whose objectDisplayName is `name`: a named one by its name, an
/// unnamed one by its render name. None for a render name of a named or missing object.
std::optional<ObjectPath> findObjectByDisplayName(const SceneDescription& scene,
                                                  const std::string& name);
/// Every object name in the tree.
std::set<std::string> objectNames(const SceneDescription& scene);
/// `base` if unused in `taken`, else base_2, base_3, ...
std::string uniqueName(const std::string& base, const std::set<std::string>& taken);

/// `token` escaped for use as one JSON pointer step ("~" → "~0", "/" → "~1").
std::string pointerToken(const std::string& token);

/// Sets the value at `pointer` (replace where it exists, add where it does not, creating
/// missing parent objects: canonical JSON leaves empty sections out).
Json setValuePatch(const Json& doc, const std::string& pointer, const Json& value);
/// Appends `value` to the list at `listPointer`, creating the list where it is missing.
Json appendPatch(const Json& doc, const std::string& listPointer, const Json& value);
/// Removes the value at `pointer` if it exists (an empty patch otherwise).
Json removeValuePatch(const Json& doc, const std::string& pointer);

/// Appends `object` (JSON in the scene format) to the children of `parent` ({} = top level).
Json addObjectPatch(const Json& doc, const ObjectPath& parent, const Json& object);
/// Inserts a copy of the object at `path` right after it, every name in the copy made unique.
Json duplicateObjectPatch(const SceneDocument& doc, const ObjectPath& path);
/// Removes the object at `path` and the annotations pinned to it or to its descendants.
Json deleteObjectPatch(const SceneDocument& doc, const ObjectPath& path);
/// Renames the object at `path` (an empty name removes it) and re-points its annotations.
Json renameObjectPatch(const SceneDocument& doc, const ObjectPath& path, const std::string& name);
/// Moves the object at `from` to be child number `row` of `newParent` (row counted before
/// the move, as a drop target sees it; −1 appends). Throws Error when `newParent` is
/// `from` or below it.
Json moveObjectPatch(const Json& doc, const ObjectPath& from, const ObjectPath& newParent, int row);

/// Renames material `from` to `to` and re-points every object that names it, at any depth.
/// Throws Error when `from` does not exist, or `to` is empty or already a material.
Json renameMaterialPatch(const SceneDocument& doc, const std::string& from, const std::string& to);
/// Removes material `name`. Throws Error naming the objects that use it, if any (the first
/// few, and how many more): they would be left pointing at nothing.
Json deleteMaterialPatch(const SceneDocument& doc, const std::string& name);
/// Renames texture `from` to `to` and re-points the materials that name it. Throws Error as
/// renameMaterialPatch does.
Json renameTexturePatch(const SceneDocument& doc, const std::string& from, const std::string& to);
/// Removes texture `name`. Throws Error naming the materials that use it, if any: they
/// would be left pointing at nothing.
Json deleteTexturePatch(const SceneDocument& doc, const std::string& name);
/// Adds a texture named `base` (base_2, ... when taken), `texture` in the scene format;
/// `name` receives the name it got.
Json addTexturePatch(const SceneDocument& doc, const std::string& base, const Json& texture,
                     std::string* name);
/// Adds a saved view of `camera` named view, view_2, ...; `name` receives the name it got.
Json addViewPatch(const SceneDocument& doc, const CameraDesc& camera, std::string* name);
/// Renames saved view `from` to `to` and re-points the notes that show it. Throws Error as
/// renameMaterialPatch does.
Json renameViewPatch(const SceneDocument& doc, const std::string& from, const std::string& to);
/// Removes saved view `name`; the notes that showed it keep their text and lose the view.
Json deleteViewPatch(const SceneDocument& doc, const std::string& name);

/// The scene format's JSON for a camera.
Json cameraJson(const CameraDesc& camera);
/// The scene format's JSON for a vector.
Json vec3Json(const Vec3& v);

}  // namespace irt

// SPDX-License-Identifier: MIT
//
// Where the objects of a scene's tree go through an edit. A JSON Patch names objects by
// position (/objects/2/children/0), so after an add, a delete or a move above it an
// object's path is another object's. followObjects() replays the patch's operations on the
// tree's shape, with an identity per object, and tells where each object went and which
// ones are new: what a tree view needs to keep its selection and its open groups on the
// same objects across the edit, its undo and its redo.
#pragma once

#include <map>
#include <optional>
#include <vector>

#include "edit/scene_edits.h"
#include "scene/description.h"

namespace irt {

/// The shape of an object tree: each object's children, nothing else.
struct ObjectShape {
    std::vector<ObjectShape> children;
};

std::vector<ObjectShape> shapeOf(const std::vector<ObjectDesc>& objects);

struct ObjectFollow {
    /// Each object's path before the patch → its path after, or nullopt if it was removed.
    std::map<ObjectPath, std::optional<ObjectPath>> after;
    /// The objects the patch added (add, copy), each the root of what was added, by its
    /// path after the patch; objects only moved are not among them.
    std::vector<ObjectPath> added;
    /// Every object the patch added: the roots in `added` and the objects inside them.
    std::vector<ObjectPath> fresh;
};

/// Follows the objects of `before` (the tree's shape before `patch`) through `patch`, an
/// RFC 6902 patch of the scene's JSON as the edit builders (edit/scene_edits.h) make it.
/// Operations on anything but the object tree move nothing. Nullopt if the patch does not
/// apply to the shape (it was not made for it).
///
/// The patches SceneDocument::apply records are diffs, which replace list entries in
/// place rather than move them: follow the patch the edit was asked with, and undo with
/// inverted() of that.
std::optional<ObjectFollow> followObjects(const std::vector<ObjectShape>& before,
                                          const Json& patch);

/// The follow of the edit undone: each kept object back where it was, the added ones
/// gone, the removed ones added again.
ObjectFollow inverted(const ObjectFollow& follow);

/// Whether `patch` may add, remove or move objects (an operation on the object tree
/// itself, not only on an object's keys): whether followObjects can tell anything.
bool movesObjects(const Json& patch);

}  // namespace irt

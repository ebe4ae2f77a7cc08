// SPDX-License-Identifier: MIT
//
// Look-ups on a SceneDescription by name.
#include "scene/description.h"

#include <algorithm>

namespace irt {

const ViewDesc* SceneDescription::findView(const std::string& name) const {
    auto it =
        std::find_if(views.begin(), views.end(), [&](const ViewDesc& v) { return v.name == name; });
    return it == views.end() ? nullptr : &*it;
}

const PathDesc* SceneDescription::findPath(const std::string& name) const {
    auto it =
        std::find_if(paths.begin(), paths.end(), [&](const PathDesc& p) { return p.name == name; });
    return it == paths.end() ? nullptr : &*it;
}

}  // namespace irt

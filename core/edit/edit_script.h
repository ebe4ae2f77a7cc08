// SPDX-License-Identifier: MIT
//
// Edit scripts (`irt replay`, SPEC 8): a list of edits to replay on a scene, one rendered
// frame after each. The file is JSON, `{"steps": [...]}`, and each step is one of
//   {"patch": [...]}                          an RFC 6902 JSON Patch on the scene document
//   {"camera": {"eye", "target", "up"?}}      a new eye, target and (optionally) up
// with an optional "name" for the statistics. A camera step replaces the scene camera's
// eye and target, and its up when given (else the camera keeps its up); the field of view
// is kept. Steps are applied through SceneDocument, so every step's result is validated by
// the scene loader, and a step that fails names the script file, the step and, inside it,
// what the scene loader said. Errors are SceneErrors naming the script file, the JSON path
// of the bad value (`steps[2].camera.eye`) and its line and column.
#pragma once

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "edit/scene_document.h"
#include "scene/description.h"

namespace irt {

struct EditStep {
    enum class Kind { Patch, Camera };
    Kind kind = Kind::Patch;
    std::string name;                                ///< the step's "name" ("" when it has none)
    nlohmann::json patch = nlohmann::json::array();  ///< Patch: the operations
    Vec3 eye{0.0}, target{0.0};                      ///< Camera
    std::optional<Vec3> up;                          ///< Camera: absent keeps the camera's up
    std::string where;                               ///< the step's JSON path, `steps[3]`
    int line = 0, column = 0;                        ///< where the step starts in the file
};

struct EditScript {
    std::filesystem::path file;  ///< where it was read from (for messages)
    std::vector<EditStep> steps;
};

/// Reads and checks an edit script. Throws SceneError naming the file (missing, not JSON,
/// or a step that is not one of the two forms, with its JSON path, line and column).
EditScript loadEditScript(const std::filesystem::path& file);

/// Parses script text as if read from `fileForErrors`. Throws SceneError.
EditScript parseEditScript(std::string_view text, const std::filesystem::path& fileForErrors);

/// The JSON Patch that a step makes of `scene`'s document: the step's own patch, or for a
/// camera step the replacement of /camera/eye, /camera/target and (if given) /camera/up.
nlohmann::json stepPatch(const EditStep& step);

/// Applies step `index` of `script` to `doc` (SceneDocument::apply of stepPatch). Throws
/// SceneError naming the script file, the step (number, name and JSON path, with its line)
/// and what the scene loader said; `doc` is then unchanged.
AppliedEdit applyEditStep(SceneDocument& doc, const EditScript& script, std::size_t index);

/// "step 3" or `step 3 ("move the box")`, steps counted from 1 (frame k follows step k).
std::string stepLabel(const EditScript& script, std::size_t index);

}  // namespace irt

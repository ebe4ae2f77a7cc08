// SPDX-License-Identifier: MIT
//
// Writing a SceneDescription back to the scene format (docs/scene-format.md). The text is
// canonical: sections in a fixed order, maps in name order, 2-space indent, optional keys
// only where they differ from their defaults, numbers written so they read back exactly.
// So load → save → load → save gives the same bytes twice, and loading what was saved
// gives back the same description. Saving is atomic, like QSaveFile: a temporary file in
// the target's folder is written, flushed to disk and renamed over the target.
#pragma once

#include <filesystem>
#include <string>

#include "scene/description.h"

namespace irt {

/// The scene as canonical JSON text ending in a newline. Throws irt::Error for a value the
/// format cannot hold (a non-finite number, a string that is not UTF-8).
std::string sceneToJson(const SceneDescription& scene);

/// Writes sceneToJson(scene) to `file` atomically: on any failure an existing `file` is
/// left untouched, no temporary file is left behind, and irt::Error names the file.
void saveScene(const SceneDescription& scene, const std::filesystem::path& file);

}  // namespace irt

// SPDX-License-Identifier: MIT
//
// JSON text to a DOM for the files irt reads (scenes, edit scripts), with a nesting limit,
// every failure a SceneError that names the file and, where the text shows it, the line
// and column.
#pragma once

#include <filesystem>
#include <string_view>

#include <nlohmann/json.hpp>

namespace irt {

/// Parses `text`, refusing nesting deeper than `maxDepth` (the top-level value is level 1)
/// before the parser recurses into it. A syntax error, the bracket that nests too deeply
/// and a number beyond a double's range are each placed at their line and column.
nlohmann::json parseJsonText(std::string_view text, const std::filesystem::path& file,
                             int maxDepth);

}  // namespace irt

// SPDX-License-Identifier: MIT
//
// Positions in raw JSON text, for error messages. nlohmann::json keeps no source positions
// for values, so the scene loader names the offending value by its JSON path
// (`objects[12].children[0].radius`) and this small scanner walks the original text along
// that path to find the value's byte offset, and from it a line and column.
//
// The scanner also finds the two things nlohmann's DOM silently hides: a key repeated in
// one object (the DOM keeps the last) and the first bracket that nests too deeply. It
// never recurses, checks every index against the text's end, and gives up (returns
// nullopt) on text that is not valid JSON rather than guessing.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace irt {

/// A path into a JSON document: a list of object keys and array indices.
class JsonPath {
public:
    using Step = std::variant<std::string, std::size_t>;

    JsonPath() = default;

    JsonPath key(std::string k) const;
    JsonPath index(std::size_t i) const;
    const std::vector<Step>& steps() const { return steps_; }
    bool empty() const { return steps_.empty(); }

    /// `objects[12].children[0].radius`; a key that is not a plain identifier is written
    /// `["like this"]`.
    std::string str() const;

    bool operator==(const JsonPath&) const = default;

private:
    std::vector<Step> steps_;
};

/// Where a path was found in the text.
struct JsonLocation {
    std::size_t valueOffset = 0;  ///< first byte of the value
    std::optional<std::size_t>
        keyOffset;               ///< opening quote of the key, when the last step is a key
    std::size_t stepsFound = 0;  ///< how many leading steps of the path exist
};

/// Walks `text` along `path`. Where the whole path does not exist, the location is that of
/// the longest prefix that does (stepsFound < path.steps().size()). For a key repeated
/// in one object the last occurrence counts, as in nlohmann::json. nullopt when the text
/// is not a JSON document the scanner can read.
std::optional<JsonLocation> locateJsonPath(std::string_view text, const JsonPath& path);

/// A key that occurs twice in one object.
struct DuplicateKey {
    JsonPath path;          ///< path of the key (its second occurrence)
    std::size_t keyOffset;  ///< opening quote of the second occurrence
};

/// The first repeated key in document order, if any (keys compared after unescaping).
std::optional<DuplicateKey> findDuplicateKey(std::string_view text);

/// Offset of the first `[` or `{` that opens nesting level maxDepth + 1 (the top-level
/// value is level 1), if any.
std::optional<std::size_t> findNestingBeyond(std::string_view text, int maxDepth);

/// Offset of the first number that overflows a double (nlohmann refuses those without
/// saying where), if any.
std::optional<std::size_t> findOverflowingNumber(std::string_view text);

/// 1-based line and column of a byte offset (columns count UTF-8 code points).
struct LineColumn {
    int line = 0;
    int column = 0;
};
LineColumn lineColumnAt(std::string_view text, std::size_t offset);

}  // namespace irt

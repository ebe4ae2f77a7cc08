// SPDX-License-Identifier: MIT
#include "scene/json_parse.h"

#include <algorithm>
#include <string>

#include "scene/json_locate.h"
#include "util/error.h"

namespace irt {
namespace {

using Json = nlohmann::json;

}  // namespace

Json parseJsonText(std::string_view text, const std::filesystem::path& file, int maxDepth) {
    // The nesting is measured by a scan of its own, before the parse: a parse callback
    // that counts it makes nlohmann look through an object's members at the end of each
    // member object (for discarded values), which took 15 s for 40 000 materials.
    if (auto at = findNestingBeyond(text, maxDepth)) {
        const LineColumn lc = lineColumnAt(text, *at);
        throw SceneError(file, "", lc.line, lc.column,
                         "JSON nested deeper than " + std::to_string(maxDepth) + " levels");
    }
    try {
        return Json::parse(text.begin(), text.end());
    } catch (const Json::parse_error& e) {
        std::size_t offset = e.byte > 0 ? e.byte - 1 : 0;
        LineColumn lc = lineColumnAt(text, offset);
        std::string what = e.what();
        auto at = what.find("parse error");
        auto colon = at == std::string::npos ? at : what.find(": ", at);
        std::string reason = colon == std::string::npos ? what : what.substr(colon + 2);
        throw SceneError(file, "", lc.line, lc.column, "invalid JSON: " + reason);
    } catch (const Json::out_of_range& e) {
        if (auto at = findOverflowingNumber(text)) {
            LineColumn lc = lineColumnAt(text, *at);
            std::size_t end = text.find_first_of(",]} \t\r\n", *at);
            std::string token(text.substr(*at, std::min<std::size_t>(end - *at, 40)));
            throw SceneError(
                file, "", lc.line, lc.column,
                "expected a finite number, got " + token + " (out of the range of a double)");
        }
        throw SceneError(file, "", 0, 0, std::string("invalid JSON: ") + e.what());
    } catch (const Json::exception& e) {
        throw SceneError(file, "", 0, 0, std::string("invalid JSON: ") + e.what());
    }
}

}  // namespace irt

// SPDX-License-Identifier: MIT
#include "scene/json_parse.h"

#include <algorithm>
#include <string>

#include "scene/json_locate.h"
#include "util/error.h"

namespace irt {
namespace {

using Json = nlohmann::json;

/// Thrown by the parse callback when nesting exceeds the limit.
struct DepthExceeded {};

}  // namespace

Json parseJsonText(std::string_view text, const std::filesystem::path& file, int maxDepth) {
    Json::parser_callback_t limitDepth = [maxDepth](int depth, Json::parse_event_t event, Json&) {
        if ((event == Json::parse_event_t::object_start ||
             event == Json::parse_event_t::array_start) &&
            depth >= maxDepth)
            throw DepthExceeded{};
        return true;
    };
    try {
        return Json::parse(text.begin(), text.end(), limitDepth);
    } catch (const DepthExceeded&) {
        int line = 0, column = 0;
        if (auto at = findNestingBeyond(text, maxDepth)) {
            LineColumn lc = lineColumnAt(text, *at);
            line = lc.line;
            column = lc.column;
        }
        throw SceneError(file, "", line, column,
                         "JSON nested deeper than " + std::to_string(maxDepth) + " levels");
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

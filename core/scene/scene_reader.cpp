// SPDX-License-Identifier: MIT
//
// SceneReader's typed value readers (numbers, names, vectors, colours, keys) and its error
// path: fail() turns a JSON path into a line and column with the scanner of
// scene/json_locate.h and throws the one SceneError of the file.
#include "scene/scene_reader.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#include "util/error.h"

namespace irt::detail {

std::string quote(const std::string& s) {
    constexpr std::size_t kMax = 60;
    std::string shown = s.size() > kMax ? s.substr(0, kMax) : s;
    std::string q = Json(shown).dump(-1, ' ', false, Json::error_handler_t::replace);
    if (s.size() > kMax)
        q.insert(q.size() - 1, "...");
    return q;
}

std::string formatNumber(double d) {
    return Json(d).dump();
}

std::string describe(const Json& v) {
    switch (v.type()) {
        case Json::value_t::null:
            return "null";
        case Json::value_t::boolean:
            return v.get<bool>() ? "true" : "false";
        case Json::value_t::number_integer:
        case Json::value_t::number_unsigned:
            return v.dump();
        case Json::value_t::number_float:
            return std::isfinite(v.get<double>()) ? v.dump() : "a number out of range";
        case Json::value_t::string:
            return quote(v.get_ref<const std::string&>());
        case Json::value_t::array: {
            if (v.empty())
                return "an empty array";
            bool small = v.size() <= 4 && std::all_of(v.begin(), v.end(), [](const Json& e) {
                             return e.is_primitive() && !e.is_string();
                         });
            if (small)
                return v.dump();
            return "an array of " + std::to_string(v.size()) +
                   (v.size() == 1 ? " element" : " elements");
        }
        case Json::value_t::object:
            return v.empty() ? "an empty object" : "an object";
        default:
            return "a value of an unsupported kind";
    }
}

std::string joinNames(const std::vector<std::string>& names) {
    constexpr std::size_t kShown = 12;
    std::string s;
    for (std::size_t i = 0; i < names.size() && i < kShown; ++i) s += (i ? ", " : "") + names[i];
    if (names.size() > kShown)
        s += ", ...";
    return s;
}

bool isInside(const fs::path& p, const fs::path& root) {
    auto pi = p.begin();
    for (auto ri = root.begin(); ri != root.end(); ++ri, ++pi) {
        if (ri->empty())
            continue;  // a trailing separator
        if (pi == p.end() || *pi != *ri)
            return false;
    }
    return true;
}

void SceneReader::fail(const JsonPath& at, const std::string& message, Anchor anchor) const {
    int line = 0, column = 0;
    if (auto loc = locateJsonPath(text_, at)) {
        bool whole = loc->stepsFound == at.steps().size();
        std::size_t offset =
            anchor == Anchor::Key && whole && loc->keyOffset ? *loc->keyOffset : loc->valueOffset;
        LineColumn lc = lineColumnAt(text_, offset);
        line = lc.line;
        column = lc.column;
    }
    throw SceneError(file_, at.str(), line, column, message);
}

void SceneReader::requireObject(const Value& v, const std::string& what) const {
    if (!v.j.is_object())
        fail(v.path, "expected " + what + " (a JSON object), got " + describe(v.j));
}

void SceneReader::requireArray(const Value& v, const std::string& what) const {
    if (!v.j.is_array())
        fail(v.path, "expected " + what + " (a JSON array), got " + describe(v.j));
}

void SceneReader::allowKeys(const Value& obj, const std::vector<std::string_view>& keys,
                            const std::string& where) const {
    for (const auto& [key, value] : obj.j.items()) {
        if (std::find(keys.begin(), keys.end(), key) != keys.end())
            continue;
        std::string allowed;
        for (std::string_view k : keys) allowed += (allowed.empty() ? "" : ", ") + std::string(k);
        fail(obj.path.key(key),
             "unknown key " + quote(key) + " " + where + "; allowed keys: " + allowed, Anchor::Key);
    }
}

std::optional<Value> SceneReader::optional(const Value& obj, const char* key) const {
    auto it = obj.j.find(key);
    if (it == obj.j.end())
        return std::nullopt;
    return Value{*it, obj.path.key(key)};
}

Value SceneReader::required(const Value& obj, const char* key) const {
    auto it = obj.j.find(key);
    if (it == obj.j.end())
        fail(obj.path.key(key), "missing required key " + quote(key));
    return Value{*it, obj.path.key(key)};
}

double SceneReader::number(const Value& v) const {
    if (!v.j.is_number())
        fail(v.path, "expected a number, got " + describe(v.j));
    double d = v.j.get<double>();
    if (!std::isfinite(d))
        fail(v.path, "expected a finite number, got " + describe(v.j));
    return d;
}

double SceneReader::positive(const Value& v) const {
    if (!v.j.is_number())
        fail(v.path, "expected a positive number, got " + describe(v.j));
    double d = number(v);
    if (!(d > 0.0))
        fail(v.path, "expected a positive number, got " + describe(v.j));
    return d;
}

double SceneReader::nonNegative(const Value& v) const {
    if (!v.j.is_number())
        fail(v.path, "expected a non-negative number, got " + describe(v.j));
    double d = number(v);
    if (d < 0.0)
        fail(v.path, "expected a non-negative number, got " + describe(v.j));
    return d;
}

int SceneReader::integer(const Value& v, int lo, int hi) const {
    std::string expected = "expected an integer from " + std::to_string(lo) + " to " +
                           std::to_string(hi) + ", got " + describe(v.j);
    if (!v.j.is_number_integer())
        fail(v.path, expected);
    std::int64_t x = 0;
    if (v.j.is_number_unsigned()) {
        std::uint64_t u = v.j.get<std::uint64_t>();
        if (u > static_cast<std::uint64_t>(hi))
            fail(v.path, expected);
        x = static_cast<std::int64_t>(u);
    } else {
        x = v.j.get<std::int64_t>();
    }
    if (x < lo || x > hi)
        fail(v.path, expected);
    return static_cast<int>(x);
}

std::string SceneReader::string(const Value& v) const {
    if (!v.j.is_string())
        fail(v.path, "expected a string, got " + describe(v.j));
    return v.j.get<std::string>();
}

std::string SceneReader::name(const Value& v) const {
    if (!v.j.is_string() || v.j.get_ref<const std::string&>().empty())
        fail(v.path, "expected a non-empty name (a string), got " + describe(v.j));
    return v.j.get<std::string>();
}

Vec3 SceneReader::vec3(const Value& v) const {
    if (!v.j.is_array() || v.j.size() != 3)
        fail(v.path, "expected an array of 3 numbers, got " + describe(v.j));
    return {number(element(v, 0)), number(element(v, 1)), number(element(v, 2))};
}

Vec3 SceneReader::nonZeroVec3(const Value& v) const {
    Vec3 r = vec3(v);
    // By its length, as the build normalises it: [0, 0, 1e-320] is zero there.
    const double length = glm::length(r);
    if (!(length > 0.0))
        fail(v.path, std::string(r == Vec3(0.0) ? "expected a non-zero vector, got "
                                                : "expected a non-zero vector (its length "
                                                  "rounds to 0), got ") +
                         describe(v.j));
    if (!std::isfinite(length))
        fail(v.path, "expected a vector short enough to normalise, got " + describe(v.j));
    return r;
}

Color SceneReader::color(const Value& v) const {
    Color c = vec3(v);
    for (std::size_t i = 0; i < 3; ++i) {
        if (c[static_cast<int>(i)] < 0.0)
            fail(v.path.index(i),
                 "expected a non-negative colour component, got " + describe(v.j[i]));
        if (c[static_cast<int>(i)] > kMaxColor)
            fail(v.path.index(i),
                 "expected a colour component of at most 1e15, got " + describe(v.j[i]));
    }
    return c;
}

Color SceneReader::fraction(const Value& v) const {
    Color c = vec3(v);
    for (std::size_t i = 0; i < 3; ++i)
        if (!(c[static_cast<int>(i)] >= 0.0 && c[static_cast<int>(i)] <= 1.0))
            fail(v.path.index(i), "expected a component from 0 to 1, got " + describe(v.j[i]));
    return c;
}

void SceneReader::unique(std::map<std::string, std::string>* seen, const Value& v,
                         const std::string& n, const char* what) const {
    auto [it, inserted] = seen->emplace(n, v.path.str());
    if (!inserted)
        fail(v.path, std::string("duplicate ") + what + " name " + quote(n) + " (first used at " +
                         it->second + ")");
}

void SceneReader::mustName(const Value& v, const std::string& n, bool defined, const char* what,
                           const std::vector<std::string>& names) const {
    if (defined)
        return;
    fail(v.path,
         std::string("expected the name of ") + what + ", got " + quote(n) +
             (names.empty() ? " (none are defined)" : " (defined: " + joinNames(names) + ")"));
}

}  // namespace irt::detail

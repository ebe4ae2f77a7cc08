// SPDX-License-Identifier: MIT
//
// SceneReader, the loader's walk over the JSON DOM (scene/load.cpp holds the sections,
// scene/scene_reader.cpp the typed value readers every section uses and the error path).
// Internal to the loader: not for other modules.
#pragma once

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "scene/json_locate.h"
#include "scene/load.h"

namespace irt::detail {

namespace fs = std::filesystem;
using Json = nlohmann::json;

/// A JSON value and where it sits in the document.
struct Value {
    const Json& j;
    JsonPath path;
};

/// Which byte of a located member an error points at.
enum class Anchor { Value, Key };

/// A string as a message shows it: JSON-quoted, cut after 60 characters.
std::string quote(const std::string& s);
std::string formatNumber(double d);
/// How a found value reads in a message after "got ".
std::string describe(const Json& v);
/// Up to 12 names, comma-separated.
std::string joinNames(const std::vector<std::string>& names);
/// Whether `p` lies in the folder tree rooted at `root` (both weakly canonical).
bool isInside(const fs::path& p, const fs::path& root);

template <class Map>
std::vector<std::string> keysOf(const Map& m) {
    std::vector<std::string> k;
    for (const auto& [name, value] : m) k.push_back(name);
    return k;
}

class SceneReader {
public:
    SceneReader(std::string_view text, const fs::path& file, const LoadOptions& options)
        : text_(text), file_(file), options_(options) {}

    SceneDescription read(const Json& root);

private:
    [[noreturn]] void fail(const JsonPath& at, const std::string& message,
                           Anchor anchor = Anchor::Value) const;

    void requireObject(const Value& v, const std::string& what) const;
    void requireArray(const Value& v, const std::string& what) const;
    void allowKeys(const Value& obj, const std::vector<std::string_view>& keys,
                   const std::string& where) const;
    std::optional<Value> optional(const Value& obj, const char* key) const;
    Value required(const Value& obj, const char* key) const;
    Value element(const Value& arr, std::size_t i) const { return {arr.j[i], arr.path.index(i)}; }

    double number(const Value& v) const;
    double positive(const Value& v) const;
    double nonNegative(const Value& v) const;
    int integer(const Value& v, int lo, int hi) const;
    std::string string(const Value& v) const;
    std::string name(const Value& v) const;
    Vec3 vec3(const Value& v) const;
    Vec3 nonZeroVec3(const Value& v) const;
    Color color(const Value& v) const;
    /// A colour whose components lie in [0, 1]: a fraction of the light that goes on (k_r,
    /// k_t). More than 1 would gain energy at every bounce, and 64 bounces overflow.
    Color fraction(const Value& v) const;
    void unique(std::map<std::string, std::string>* seen, const Value& v, const std::string& name,
                const char* what) const;
    void mustName(const Value& v, const std::string& name, bool defined, const char* what,
                  const std::vector<std::string>& names) const;

    CameraDesc camera(const Value& v) const;
    void checkView(const Value& v, const Vec3& eye, const Vec3& target,
                   const std::optional<Vec3>& up) const;
    /// Refuses a path segment from keyframe `a` to `b` whose eye passes through its target.
    void checkSegment(const Value& v, const KeyframeDesc& a, const KeyframeDesc& b) const;
    SettingsDesc settings(const Value& v) const;
    TextureDesc texture(const Value& v) const;
    fs::path resolveTextureFile(const Value& v, const std::string& file) const;
    MaterialDesc material(const Value& v) const;
    LightDesc light(const Value& v) const;
    ObjectDesc object(const Value& v, int depth, bool materialAbove, bool inCsg);
    TransformDesc transform(const Value& v) const;
    PolygonDesc polygon(const Value& v) const;
    AnnotationDesc annotation(const Value& v) const;
    PathDesc path(const Value& v) const;

    std::string_view text_;
    fs::path file_;
    LoadOptions options_;
    fs::path folder_;  ///< the sandbox root: the scene file's folder, weakly canonical
    SceneDescription scene_;
    std::map<std::string, std::string> objectNames_;  ///< name → where it was first given
};

}  // namespace irt::detail

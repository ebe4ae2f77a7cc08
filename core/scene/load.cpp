// SPDX-License-Identifier: MIT
//
// The scene loader: JSON text → nlohmann::json (syntax, nesting depth, duplicate keys) →
// SceneDescription (every key checked against docs/scene-format.md). SceneReader walks the
// DOM section by section in a fixed order and throws at the first problem; fail() turns a
// JSON path into a line and column with the scanner of scene/json_locate.h.
#include "scene/load.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <numbers>
#include <string>

#include <glm/geometric.hpp>
#include <nlohmann/json.hpp>

#include "scene/json_locate.h"
#include "util/error.h"

namespace irt {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;

constexpr int kMaxImageSize = 16384;
constexpr int kMaxTraceDepth = 64;

/// A JSON value and where it sits in the document.
struct Value {
    const Json& j;
    JsonPath path;
};

/// Which byte of a located member an error points at.
enum class Anchor { Value, Key };

/// Thrown by the parse callback when nesting exceeds LoadOptions::maxJsonDepth.
struct DepthExceeded {};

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

/// How a found value reads in a message after "got ".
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

template <class Map>
std::vector<std::string> keysOf(const Map& m) {
    std::vector<std::string> k;
    for (const auto& [name, value] : m) k.push_back(name);
    return k;
}

/// Whether `p` lies in the folder tree rooted at `root` (both weakly canonical).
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
    void unique(std::map<std::string, std::string>* seen, const Value& v, const std::string& name,
                const char* what) const;
    void mustName(const Value& v, const std::string& name, bool defined, const char* what,
                  const std::vector<std::string>& names) const;

    CameraDesc camera(const Value& v) const;
    void checkView(const Value& v, const Vec3& eye, const Vec3& target,
                   const std::optional<Vec3>& up) const;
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
    if (r == Vec3(0.0))
        fail(v.path, "expected a non-zero vector, got " + describe(v.j));
    return r;
}

Color SceneReader::color(const Value& v) const {
    Color c = vec3(v);
    for (std::size_t i = 0; i < 3; ++i) {
        if (c[static_cast<int>(i)] < 0.0)
            fail(v.path.index(i),
                 "expected a non-negative colour component, got " + describe(v.j[i]));
    }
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

SceneDescription SceneReader::read(const Json& root) {
    Value top{root, {}};
    if (!root.is_object())
        fail(top.path, "expected a JSON object at the top level, got " + describe(root));
    if (!root.contains("format"))
        fail(top.path.key("format"),
             "missing required key \"format\" (an irt scene starts with "
             "\"format\": \"irt-scene\", \"version\": 1)");
    Value format = required(top, "format");
    if (!format.j.is_string() || format.j.get_ref<const std::string&>() != "irt-scene")
        fail(format.path, "expected \"irt-scene\", got " + describe(format.j));
    Value version = required(top, "version");
    if (!version.j.is_number_integer() || version.j.get<std::int64_t>() != 1)
        fail(version.path,
             "expected 1 (the only version this build reads), got " + describe(version.j));
    allowKeys(top,
              {"format", "version", "camera", "views", "settings", "textures", "materials",
               "lights", "objects", "annotations", "paths"},
              "at the top level");

    std::error_code ec;
    fs::path folder = file_.parent_path();
    if (folder.empty())
        folder = fs::current_path(ec);
    folder_ = fs::weakly_canonical(fs::absolute(folder, ec), ec);
    if (ec)
        folder_ = fs::absolute(folder, ec).lexically_normal();

    if (auto v = optional(top, "camera"))
        scene_.camera = camera(*v);

    if (auto v = optional(top, "views")) {
        requireArray(*v, "a list of views");
        std::map<std::string, std::string> seen;
        for (std::size_t i = 0; i < v->j.size(); ++i) {
            Value e = element(*v, i);
            requireObject(e, "a view");
            allowKeys(e, {"name", "camera"}, "in a view");
            Value n = required(e, "name");
            ViewDesc view;
            view.name = name(n);
            unique(&seen, n, view.name, "view");
            view.camera = camera(required(e, "camera"));
            scene_.views.push_back(std::move(view));
        }
    }

    if (auto v = optional(top, "settings"))
        scene_.settings = settings(*v);

    if (auto v = optional(top, "textures")) {
        requireObject(*v, "a map of texture names to textures");
        for (const auto& [key, value] : v->j.items()) {
            Value e{value, v->path.key(key)};
            if (key.empty())
                fail(e.path, "expected a non-empty texture name", Anchor::Key);
            scene_.textures.emplace(key, texture(e));
        }
    }

    if (auto v = optional(top, "materials")) {
        requireObject(*v, "a map of material names to materials");
        for (const auto& [key, value] : v->j.items()) {
            Value e{value, v->path.key(key)};
            if (key.empty())
                fail(e.path, "expected a non-empty material name", Anchor::Key);
            scene_.materials.emplace(key, material(e));
        }
    }

    if (auto v = optional(top, "lights")) {
        requireArray(*v, "a list of lights");
        std::map<std::string, std::string> seen;
        for (std::size_t i = 0; i < v->j.size(); ++i) {
            Value e = element(*v, i);
            LightDesc l = light(e);
            unique(&seen, Value{e.j.at("name"), e.path.key("name")}, l.name, "light");
            scene_.lights.push_back(std::move(l));
        }
    }

    if (auto v = optional(top, "objects")) {
        requireArray(*v, "a list of objects");
        for (std::size_t i = 0; i < v->j.size(); ++i)
            scene_.objects.push_back(object(element(*v, i), 1, false, false));
    }

    if (auto v = optional(top, "annotations")) {
        requireArray(*v, "a list of annotations");
        std::map<std::string, std::string> seen;
        for (std::size_t i = 0; i < v->j.size(); ++i) {
            Value e = element(*v, i);
            AnnotationDesc a = annotation(e);
            unique(&seen, Value{e.j.at("id"), e.path.key("id")}, a.id, "annotation id");
            scene_.annotations.push_back(std::move(a));
        }
    }

    if (auto v = optional(top, "paths")) {
        requireArray(*v, "a list of camera paths");
        std::map<std::string, std::string> seen;
        for (std::size_t i = 0; i < v->j.size(); ++i) {
            Value e = element(*v, i);
            PathDesc p = path(e);
            unique(&seen, Value{e.j.at("name"), e.path.key("name")}, p.name, "path");
            scene_.paths.push_back(std::move(p));
        }
    }

    scene_.sourceFile = file_;
    return std::move(scene_);
}

CameraDesc SceneReader::camera(const Value& v) const {
    requireObject(v, "a camera");
    allowKeys(v, {"eye", "target", "up", "fov_y_deg"}, "in a camera");
    CameraDesc c;
    c.eye = vec3(required(v, "eye"));
    c.target = vec3(required(v, "target"));
    if (auto u = optional(v, "up"))
        c.up = nonZeroVec3(*u);
    Value fov = required(v, "fov_y_deg");
    c.fovYDeg = number(fov);
    if (!(c.fovYDeg > 0.0 && c.fovYDeg < 180.0))
        fail(fov.path, "expected a number between 0 and 180 (exclusive), got " + describe(fov.j));
    checkView(v, c.eye, c.target, c.up);
    return c;
}

/// A camera or keyframe needs a view direction and an up vector not parallel to it.
void SceneReader::checkView(const Value& v, const Vec3& eye, const Vec3& target,
                            const std::optional<Vec3>& up) const {
    Vec3 w = eye - target;
    if (w == Vec3(0.0))
        fail(v.path.key("target"), "expected a target different from the eye, got the same point");
    if (!up)
        return;
    double lw = glm::length(w), lu = glm::length(*up);
    if (!std::isfinite(lw) || !std::isfinite(lu))
        fail(v.path.key("eye"), "expected coordinates small enough to compute the view direction");
    if (glm::length(glm::cross(*up / lu, w / lw)) <= 1e-9)
        fail(v.path.key("up"),
             "expected an up vector not parallel to the view direction (eye - target)");
}

SettingsDesc SceneReader::settings(const Value& v) const {
    requireObject(v, "the render settings");
    allowKeys(v, {"width", "height", "epsilon", "max_depth", "background", "ambient"},
              "in settings");
    SettingsDesc s;
    if (auto e = optional(v, "width"))
        s.width = integer(*e, 1, kMaxImageSize);
    if (auto e = optional(v, "height"))
        s.height = integer(*e, 1, kMaxImageSize);
    if (auto e = optional(v, "epsilon"))
        s.epsilon = positive(*e);
    if (auto e = optional(v, "max_depth"))
        s.maxDepth = integer(*e, 0, kMaxTraceDepth);
    if (auto e = optional(v, "background"))
        s.background = color(*e);
    if (auto e = optional(v, "ambient"))
        s.ambient = color(*e);
    return s;
}

TextureDesc SceneReader::texture(const Value& v) const {
    requireObject(v, "a texture");
    allowKeys(v, {"file", "checker"}, "in a texture");
    auto file = optional(v, "file");
    auto checker = optional(v, "checker");
    if (file && checker)
        fail(checker->path, "a texture has either \"file\" or \"checker\", not both", Anchor::Key);
    if (!file && !checker)
        fail(v.path,
             "expected a texture with a \"file\" or a \"checker\" key, got " + describe(v.j));
    TextureDesc t;
    if (file) {
        t.kind = TextureDesc::Kind::File;
        t.file = string(*file);
        if (t.file.empty())
            fail(file->path, "expected a file name, got \"\"");
        t.resolvedPath = resolveTextureFile(*file, t.file);
        return t;
    }
    t.kind = TextureDesc::Kind::Checker;
    requireObject(*checker, "a checker pattern");
    allowKeys(*checker, {"colors", "scale"}, "in a checker texture");
    if (auto c = optional(*checker, "colors")) {
        if (!c->j.is_array() || c->j.size() != 2)
            fail(c->path, "expected an array of 2 colours, got " + describe(c->j));
        t.checkerColors = {color(element(*c, 0)), color(element(*c, 1))};
    }
    if (auto s = optional(*checker, "scale"))
        t.checkerScale = positive(*s);
    return t;
}

/// The sandbox rule of docs/scene-format.md: relative to the scene's folder, symlinks
/// resolved, inside the folder tree unless allowOutsidePaths, an existing regular file.
fs::path SceneReader::resolveTextureFile(const Value& v, const std::string& file) const {
    if (file.find('\0') != std::string::npos)
        fail(v.path, "expected a file name, got a string holding a NUL character");
    std::error_code ec;
    fs::path resolved = fs::weakly_canonical(folder_ / fs::path(file), ec);
    if (ec)
        fail(v.path, "cannot resolve texture file " + quote(file) + ": " + ec.message());
    if (!options_.allowOutsidePaths && !isInside(resolved, folder_))
        fail(v.path, "texture file " + quote(file) + " resolves outside the scene folder (to " +
                         resolved.string() + ", not under " + folder_.string() +
                         "); pass --allow-outside-paths to permit");
    fs::file_status st = fs::status(resolved, ec);
    if (ec || !fs::exists(st))
        fail(v.path,
             "texture file " + quote(file) + " not found (looked for " + resolved.string() + ")");
    if (!fs::is_regular_file(st))
        fail(v.path,
             "texture file " + quote(file) + " is not a regular file (" + resolved.string() + ")");
    return resolved;
}

MaterialDesc SceneReader::material(const Value& v) const {
    requireObject(v, "a material");
    allowKeys(v, {"diffuse", "specular", "roughness", "reflect", "transmit", "ior", "texture"},
              "in a material");
    MaterialDesc m;
    if (auto e = optional(v, "diffuse"))
        m.diffuse = color(*e);
    if (auto e = optional(v, "specular"))
        m.specular = color(*e);
    if (auto e = optional(v, "roughness"))
        m.roughness = positive(*e);
    if (auto e = optional(v, "reflect"))
        m.reflect = color(*e);
    if (auto e = optional(v, "transmit"))
        m.transmit = color(*e);
    if (auto e = optional(v, "ior"))
        m.ior = positive(*e);
    if (auto e = optional(v, "texture")) {
        m.texture = name(*e);
        mustName(*e, m.texture, scene_.textures.count(m.texture) > 0, "a texture",
                 keysOf(scene_.textures));
    }
    return m;
}

LightDesc SceneReader::light(const Value& v) const {
    requireObject(v, "a light");
    Value type = required(v, "type");
    LightDesc l;
    if (type.j == "point") {
        l.type = LightDesc::Type::Point;
        allowKeys(v, {"name", "type", "position", "color", "falloff"}, "for a point light");
    } else if (type.j == "directional") {
        l.type = LightDesc::Type::Directional;
        allowKeys(v, {"name", "type", "direction", "color"}, "for a directional light");
    } else {
        fail(type.path, "expected \"point\" or \"directional\", got " + describe(type.j));
    }
    l.name = name(required(v, "name"));
    if (l.type == LightDesc::Type::Point)
        l.position = vec3(required(v, "position"));
    else
        l.direction = nonZeroVec3(required(v, "direction"));
    l.color = color(required(v, "color"));
    if (auto f = optional(v, "falloff")) {
        if (f->j == "none")
            l.falloff = LightDesc::Falloff::None;
        else if (f->j == "inverse_square")
            l.falloff = LightDesc::Falloff::InverseSquare;
        else
            fail(f->path, "expected \"none\" or \"inverse_square\", got " + describe(f->j));
    }
    return l;
}

TransformDesc SceneReader::transform(const Value& v) const {
    requireObject(v, "a transform");
    allowKeys(v, {"translate", "rotate_deg", "scale"}, "in a transform");
    TransformDesc t;
    if (auto e = optional(v, "translate"))
        t.translate = vec3(*e);
    if (auto e = optional(v, "rotate_deg"))
        t.rotateDeg = vec3(*e);
    if (auto e = optional(v, "scale")) {
        if (e->j.is_number()) {
            t.scale = Vec3(number(*e));
            if (t.scale.x == 0.0)
                fail(e->path, "expected a non-zero scale, got " + describe(e->j));
        } else if (e->j.is_array()) {
            t.scale = vec3(*e);
            for (std::size_t i = 0; i < 3; ++i) {
                if (t.scale[static_cast<int>(i)] == 0.0)
                    fail(e->path.index(i), "expected a non-zero scale, got " + describe(e->j[i]));
            }
        } else {
            fail(e->path, "expected a number or an array of 3 numbers, got " + describe(e->j));
        }
    }
    return t;
}

ObjectDesc SceneReader::object(const Value& v, int depth, bool materialAbove, bool inCsg) {
    requireObject(v, "an object");
    if (depth > options_.maxObjectDepth)
        fail(v.path, "objects nested deeper than " + std::to_string(options_.maxObjectDepth) +
                         " levels of groups and CSG nodes");
    Value typeV = required(v, "type");
    static const std::vector<std::string> kTypes = {
        "sphere", "box", "cylinder", "cone", "disk", "polygon", "union", "intersection", "group"};
    if (!typeV.j.is_string() || std::find(kTypes.begin(), kTypes.end(),
                                          typeV.j.get_ref<const std::string&>()) == kTypes.end())
        fail(typeV.path,
             "expected an object type (" + joinNames(kTypes) + "), got " + describe(typeV.j));
    const std::string& type = typeV.j.get_ref<const std::string&>();
    bool csg = type == "union" || type == "intersection";
    bool group = type == "group";
    bool solid = type != "disk" && type != "polygon" && !group;
    if (inCsg && !solid)
        fail(typeV.path, "a " + type +
                             " cannot be a CSG operand: children of union and intersection must "
                             "be solids (sphere, box, cylinder, cone, union or intersection)");

    std::vector<std::string_view> keys = {"name", "type", "material", "transform"};
    if (type == "sphere")
        keys.insert(keys.end(), {"center", "radius"});
    if (type == "box")
        keys.insert(keys.end(), {"min", "max"});
    if (type == "cylinder")
        keys.insert(keys.end(), {"base", "top", "radius"});
    if (type == "cone")
        keys.insert(keys.end(), {"base", "top", "radius", "top_radius"});
    if (type == "disk")
        keys.insert(keys.end(), {"center", "normal", "radius"});
    if (type == "polygon")
        keys.push_back("vertices");
    if (csg || group)
        keys.push_back("children");
    allowKeys(v, keys, "for a " + type);

    ObjectDesc o;
    if (auto n = optional(v, "name")) {
        o.name = name(*n);
        auto [it, inserted] = objectNames_.emplace(o.name, n->path.str());
        if (!inserted)
            fail(n->path,
                 "duplicate object name " + quote(o.name) + " (first used at " + it->second + ")");
    }
    if (auto m = optional(v, "material")) {
        o.material = name(*m);
        mustName(*m, o.material, scene_.materials.count(o.material) > 0, "a material",
                 keysOf(scene_.materials));
    }
    if (!csg && !group && o.material.empty() && !materialAbove)
        fail(v.path.key("material"), "missing required key \"material\" (a " + type +
                                         " needs one, on itself or on an enclosing group or "
                                         "CSG node)");
    if (auto t = optional(v, "transform"))
        o.transform = transform(*t);

    if (type == "sphere") {
        SphereDesc s;
        s.center = vec3(required(v, "center"));
        s.radius = positive(required(v, "radius"));
        o.shape = s;
    } else if (type == "box") {
        BoxDesc b;
        b.min = vec3(required(v, "min"));
        Value maxV = required(v, "max");
        b.max = vec3(maxV);
        for (int a = 0; a < 3; ++a) {
            if (!(b.min[a] < b.max[a])) {
                std::string axis(1, "xyz"[a]);
                fail(maxV.path.index(static_cast<std::size_t>(a)),
                     "expected max." + axis + " > min." + axis + ", got min." + axis + " = " +
                         formatNumber(b.min[a]) + " and max." + axis + " = " +
                         formatNumber(b.max[a]));
            }
        }
        o.shape = b;
    } else if (type == "cylinder" || type == "cone") {
        Vec3 base = vec3(required(v, "base"));
        Value topV = required(v, "top");
        Vec3 top = vec3(topV);
        if (base == top)
            fail(topV.path, "expected top different from base, got the same point");
        double radius = positive(required(v, "radius"));
        if (type == "cylinder") {
            o.shape = CylinderDesc{base, top, radius};
        } else {
            double topRadius = 0.0;
            if (auto tr = optional(v, "top_radius"))
                topRadius = nonNegative(*tr);
            o.shape = ConeDesc{base, top, radius, topRadius};
        }
    } else if (type == "disk") {
        DiskDesc d;
        d.center = vec3(required(v, "center"));
        d.normal = nonZeroVec3(required(v, "normal"));
        d.radius = positive(required(v, "radius"));
        o.shape = d;
    } else if (type == "polygon") {
        o.shape = polygon(v);
    } else if (csg) {
        o.shape = CsgDesc{type == "union" ? CsgOp::Union : CsgOp::Intersection};
    } else {
        o.shape = GroupDesc{};
    }

    if (csg || group) {
        Value children = required(v, "children");
        requireArray(children, "a list of child objects");
        if (csg && children.j.size() < 2)
            fail(children.path, "expected at least 2 children for " +
                                    std::string(type == "union" ? "a union" : "an intersection") +
                                    ", got " + std::to_string(children.j.size()));
        bool material = materialAbove || !o.material.empty();
        for (std::size_t i = 0; i < children.j.size(); ++i)
            o.children.push_back(object(element(children, i), depth + 1, material, csg));
    }
    return o;
}

/// At least 3 distinct vertices, planar within 1e-6 of the polygon's size, a non-zero area
/// and strictly convex: every corner turns the same way, none is straight, and the
/// boundary goes around once.
PolygonDesc SceneReader::polygon(const Value& obj) const {
    Value vs = required(obj, "vertices");
    requireArray(vs, "a list of vertices");
    if (vs.j.size() < 3)
        fail(vs.path, "expected at least 3 vertices, got " + std::to_string(vs.j.size()));
    PolygonDesc p;
    for (std::size_t i = 0; i < vs.j.size(); ++i) p.vertices.push_back(vec3(element(vs, i)));
    const std::vector<Vec3>& v = p.vertices;
    const std::size_t n = v.size();

    Vec3 lo = v[0], hi = v[0], centroid(0.0);
    for (const Vec3& q : v) {
        lo = glm::min(lo, q);
        hi = glm::max(hi, q);
        centroid += q / static_cast<double>(n);
    }
    double size = glm::length(hi - lo);
    if (!std::isfinite(size))
        fail(vs.path, "expected vertex coordinates small enough to measure the polygon");
    for (std::size_t i = 0; i < n; ++i) {
        std::size_t j = (i + 1) % n;
        if (glm::length(v[j] - v[i]) <= 1e-12 * size || size == 0.0)
            fail(vs.path.index(j), "expected distinct consecutive vertices, got vertex " +
                                       std::to_string(j) + " equal to vertex " + std::to_string(i));
    }
    Vec3 normal(0.0);  // Newell's method, about the centroid for precision
    for (std::size_t i = 0; i < n; ++i)
        normal += glm::cross(v[i] - centroid, v[(i + 1) % n] - centroid);
    double twiceArea = glm::length(normal);
    if (!(twiceArea > 1e-12 * size * size))
        fail(vs.path,
             "expected a polygon with non-zero area, got one whose vertices lie on a line");
    normal /= twiceArea;
    double worst = 0.0;
    for (const Vec3& q : v) worst = std::max(worst, std::abs(glm::dot(q - centroid, normal)));
    if (worst > 1e-6 * size)
        fail(vs.path, "expected a planar polygon, got vertices up to " + formatNumber(worst) +
                          " away from their mean plane (tolerance " + formatNumber(1e-6 * size) +
                          ", 1e-6 of the polygon's size)");
    double turning = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
        Vec3 e1 = v[i] - v[(i + n - 1) % n];
        Vec3 e2 = v[(i + 1) % n] - v[i];
        double cr = glm::dot(glm::cross(e1, e2), normal);
        double sine = cr / (glm::length(e1) * glm::length(e2));
        if (std::abs(sine) <= 1e-9)
            fail(vs.path.index(i), "expected a strictly convex polygon, got vertices " +
                                       std::to_string((i + n - 1) % n) + ", " + std::to_string(i) +
                                       ", " + std::to_string((i + 1) % n) + " on one line");
        if (sine < 0.0)
            fail(vs.path.index(i), "expected a convex polygon, got a reflex corner at vertex " +
                                       std::to_string(i) + " (vertices must wind one way)");
        turning += std::atan2(cr, glm::dot(e1, e2));
    }
    if (turning > 3.0 * std::numbers::pi)
        fail(vs.path,
             "expected a convex polygon, got a boundary that winds around " +
                 std::to_string(static_cast<int>(std::lround(turning / (2.0 * std::numbers::pi)))) +
                 " times (it crosses itself)");
    return p;
}

AnnotationDesc SceneReader::annotation(const Value& v) const {
    requireObject(v, "an annotation");
    allowKeys(v, {"id", "text", "object", "position", "view", "author", "created"},
              "in an annotation");
    AnnotationDesc a;
    a.id = name(required(v, "id"));
    a.text = string(required(v, "text"));
    auto object = optional(v, "object");
    auto position = optional(v, "position");
    if (object && position)
        fail(position->path,
             "an annotation is pinned to either \"object\" or \"position\", not both", Anchor::Key);
    if (!object && !position)
        fail(v.path.key("object"),
             "missing required key \"object\" or \"position\" (an annotation is pinned to one)");
    if (object) {
        a.object = name(*object);
        mustName(*object, a.object, objectNames_.count(a.object) > 0, "an object",
                 keysOf(objectNames_));
    } else {
        a.position = vec3(*position);
    }
    if (auto e = optional(v, "view")) {
        a.view = name(*e);
        std::vector<std::string> names;
        for (const ViewDesc& view : scene_.views) names.push_back(view.name);
        mustName(*e, a.view, scene_.findView(a.view) != nullptr, "a view", names);
    }
    if (auto e = optional(v, "author"))
        a.author = string(*e);
    if (auto e = optional(v, "created"))
        a.created = string(*e);
    return a;
}

PathDesc SceneReader::path(const Value& v) const {
    requireObject(v, "a camera path");
    allowKeys(v, {"name", "keyframes"}, "in a camera path");
    PathDesc p;
    p.name = name(required(v, "name"));
    Value keys = required(v, "keyframes");
    requireArray(keys, "a list of keyframes");
    if (keys.j.empty())
        fail(keys.path, "expected at least 1 keyframe, got an empty array");
    for (std::size_t i = 0; i < keys.j.size(); ++i) {
        Value e = element(keys, i);
        requireObject(e, "a keyframe");
        allowKeys(e, {"frame", "eye", "target", "up"}, "in a keyframe");
        KeyframeDesc k;
        Value frame = required(e, "frame");
        k.frame = number(frame);
        if (i > 0 && !(k.frame > p.keyframes.back().frame))
            fail(frame.path, "expected a frame after the previous keyframe's " +
                                 formatNumber(p.keyframes.back().frame) + ", got " +
                                 describe(frame.j));
        k.eye = vec3(required(e, "eye"));
        k.target = vec3(required(e, "target"));
        if (auto u = optional(e, "up"))
            k.up = nonZeroVec3(*u);
        checkView(e, k.eye, k.target, k.up);
        p.keyframes.push_back(k);
    }
    return p;
}

Json parseJson(std::string_view text, const fs::path& file, const LoadOptions& options) {
    if (text.size() > options.maxFileBytes)
        throw SceneError(file, "", 0, 0,
                         "scene file is " + std::to_string(text.size()) +
                             " bytes, more than the limit of " +
                             std::to_string(options.maxFileBytes) + " bytes");
    const int maxDepth = options.maxJsonDepth;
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

}  // namespace

SceneDescription parseScene(std::string_view text, const fs::path& fileForErrorsAndPaths,
                            const LoadOptions& options) {
    Json root = parseJson(text, fileForErrorsAndPaths, options);
    if (auto dup = findDuplicateKey(text)) {
        LineColumn lc = lineColumnAt(text, dup->keyOffset);
        const auto& last = dup->path.steps().back();
        throw SceneError(fileForErrorsAndPaths, dup->path.str(), lc.line, lc.column,
                         "duplicate key " + quote(std::get<std::string>(last)) +
                             " (each key may appear once in an object)");
    }
    return SceneReader(text, fileForErrorsAndPaths, options).read(root);
}

SceneDescription loadScene(const fs::path& file, const LoadOptions& options) {
    std::error_code ec;
    fs::file_status st = fs::status(file, ec);
    if (ec || !fs::exists(st))
        throw SceneError(
            file, "", 0, 0,
            "cannot open scene file: " + (ec ? ec.message() : std::string("no such file")));
    if (!fs::is_regular_file(st))
        throw SceneError(file, "", 0, 0, "cannot open scene file: not a regular file");
    std::uintmax_t size = fs::file_size(file, ec);
    if (!ec && size > options.maxFileBytes)
        throw SceneError(file, "", 0, 0,
                         "scene file is " + std::to_string(size) +
                             " bytes, more than the limit of " +
                             std::to_string(options.maxFileBytes) + " bytes");

    std::FILE* f = std::fopen(file.c_str(), "rb");
    if (!f)
        throw SceneError(file, "", 0, 0,
                         std::string("cannot open scene file: ") + std::strerror(errno));
    std::string text;
    char buffer[1 << 16];
    std::size_t got = 0;
    while ((got = std::fread(buffer, 1, sizeof buffer, f)) > 0) {
        text.append(buffer, got);
        if (text.size() > options.maxFileBytes)
            break;  // the file grew while we read it
    }
    bool failed = std::ferror(f) != 0;
    std::fclose(f);
    if (failed)
        throw SceneError(file, "", 0, 0, "cannot read scene file: read error");
    return parseScene(text, file, options);
}

}  // namespace irt

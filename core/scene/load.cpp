// SPDX-License-Identifier: MIT
//
// The scene loader: JSON text → nlohmann::json (syntax, nesting depth, duplicate keys) →
// SceneDescription (every key checked against docs/scene-format.md). detail::SceneReader
// (scene/scene_reader.h) walks the DOM section by section in a fixed order and throws at the
// first problem; this file holds the sections but `objects` (scene/load_objects.cpp).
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
#include "scene/json_parse.h"
#include "scene/scene_reader.h"
#include "util/error.h"

namespace irt {
namespace detail {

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
    const Vec3 w = eye - target;
    const double lw = glm::length(w);
    if (!(lw > 0.0))  // by length, as the camera normalises it
        fail(v.path.key("target"),
             w == Vec3(0.0) ? "expected a target different from the eye, got the same point"
                            : "expected a target farther from the eye (their distance "
                              "rounds to 0)");
    if (!std::isfinite(lw)) {  // the larger of the two is the one to blame
        auto largest = [](const Vec3& p) {
            return std::max({std::abs(p.x), std::abs(p.y), std::abs(p.z)});
        };
        fail(v.path.key(largest(target) > largest(eye) ? "target" : "eye"),
             "expected coordinates small enough to compute the view direction");
    }
    if (!up)
        return;
    const double lu = glm::length(*up);  // nonZeroVec3: positive and finite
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
    if (auto e = optional(v, "epsilon")) {
        s.epsilon = number(*e);
        if (!(s.epsilon >= kMinEpsilon && s.epsilon <= kMaxEpsilon))
            fail(e->path, "expected an epsilon from 0.001 to 10, got " + describe(e->j));
    }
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
    if (auto e = optional(v, "roughness")) {
        m.roughness = positive(*e);
        if (m.roughness < kMinRoughness)
            fail(e->path, "expected a roughness of at least 0.001, got " + describe(e->j));
    }
    if (auto e = optional(v, "reflect"))
        m.reflect = fraction(*e);
    if (auto e = optional(v, "transmit"))
        m.transmit = fraction(*e);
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
/// Between keyframes eye − target moves linearly, from d0 to d1: it passes through zero,
/// the eye through the target, where d1 points straight against d0. No frame there has a
/// view direction, and the frames around it turn half a circle, so the path is refused.
void SceneReader::checkSegment(const Value& v, const KeyframeDesc& a, const KeyframeDesc& b) const {
    const Vec3 d0 = a.eye - a.target, d1 = b.eye - b.target;
    const double l0 = glm::length(d0), l1 = glm::length(d1);
    if (glm::dot(d0, d1) < 0.0 && glm::length(glm::cross(d0 / l0, d1 / l1)) <= 1e-9) {
        const double frame = a.frame + (b.frame - a.frame) * l0 / (l0 + l1);
        fail(v.path.key("eye"),
             "expected the eye to stay off the target since the previous "
             "keyframe, but it passes through it at frame " +
                 formatNumber(frame));
    }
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
        if (!(std::fabs(k.frame) <= kMaxKeyframe))
            fail(frame.path, "expected a frame between -1e9 and 1e9, got " + describe(frame.j));
        if (i > 0 && !(k.frame > p.keyframes.back().frame))
            fail(frame.path, "expected a frame after the previous keyframe's " +
                                 formatNumber(p.keyframes.back().frame) + ", got " +
                                 describe(frame.j));
        k.eye = vec3(required(e, "eye"));
        k.target = vec3(required(e, "target"));
        if (auto u = optional(e, "up"))
            k.up = nonZeroVec3(*u);
        checkView(e, k.eye, k.target, k.up);
        if (!k.up) {  // the scene camera's up stands in, as irt walk takes it
            const Vec3 w = glm::normalize(k.eye - k.target);
            const Vec3 up = glm::normalize(scene_.camera.up);
            if (glm::length(glm::cross(up, w)) <= 1e-9)
                fail(e.path,
                     "the scene camera's up, which this keyframe takes, is parallel to "
                     "its view direction (eye - target); give the keyframe an \"up\"");
        }
        if (i > 0)
            checkSegment(e, p.keyframes.back(), k);
        p.keyframes.push_back(k);
    }
    return p;
}

}  // namespace detail

namespace {

using detail::Json;
namespace fs = std::filesystem;

Json parseJson(std::string_view text, const fs::path& file, const LoadOptions& options) {
    if (text.size() > options.maxFileBytes)
        throw SceneError(file, "", 0, 0,
                         "scene file is " + std::to_string(text.size()) +
                             " bytes, more than the limit of " +
                             std::to_string(options.maxFileBytes) + " bytes");
    return parseJsonText(text, file, options.maxJsonDepth);
}

}  // namespace

SceneDescription parseScene(std::string_view text, const fs::path& fileForErrorsAndPaths,
                            const LoadOptions& options) {
    Json root = parseJson(text, fileForErrorsAndPaths, options);
    if (auto dup = findDuplicateKey(text)) {
        LineColumn lc = lineColumnAt(text, dup->keyOffset);
        const auto& last = dup->path.steps().back();
        throw SceneError(fileForErrorsAndPaths, dup->path.str(), lc.line, lc.column,
                         "duplicate key " + detail::quote(std::get<std::string>(last)) +
                             " (each key may appear once in an object)");
    }
    return detail::SceneReader(text, fileForErrorsAndPaths, options).read(root);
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

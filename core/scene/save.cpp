// SPDX-License-Identifier: MIT
//
// The scene writer. Each section is built as a nlohmann::ordered_json so keys come out in
// the order of docs/scene-format.md; the rule for optional keys is "write it when it
// differs from the default the loader would fill in", so a loaded scene and its saved
// text describe exactly the same value.
#include "scene/save.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstring>

#include <nlohmann/json.hpp>

#include "util/error.h"

namespace irt {
namespace {

namespace fs = std::filesystem;
using OJson = nlohmann::ordered_json;

OJson num(double d) {
    if (!std::isfinite(d))
        throw Error("cannot write the scene: it holds a non-finite number (NaN or infinity)");
    return OJson(d);
}

OJson vec(const Vec3& v) {
    return OJson::array({num(v.x), num(v.y), num(v.z)});
}

OJson camera(const CameraDesc& c) {
    OJson j = OJson::object();
    j["eye"] = vec(c.eye);
    j["target"] = vec(c.target);
    if (c.up != CameraDesc{}.up)
        j["up"] = vec(c.up);
    j["fov_y_deg"] = num(c.fovYDeg);
    return j;
}

OJson settings(const SettingsDesc& s) {
    const SettingsDesc d;
    OJson j = OJson::object();
    if (s.width != d.width)
        j["width"] = s.width;
    if (s.height != d.height)
        j["height"] = s.height;
    if (s.epsilon != d.epsilon)
        j["epsilon"] = num(s.epsilon);
    if (s.maxDepth != d.maxDepth)
        j["max_depth"] = s.maxDepth;
    if (s.background != d.background)
        j["background"] = vec(s.background);
    if (s.ambient != d.ambient)
        j["ambient"] = vec(s.ambient);
    return j;
}

OJson texture(const TextureDesc& t) {
    OJson j = OJson::object();
    if (t.kind == TextureDesc::Kind::File) {
        j["file"] = t.file;
        return j;
    }
    const TextureDesc d;
    OJson c = OJson::object();
    if (t.checkerColors != d.checkerColors)
        c["colors"] = OJson::array({vec(t.checkerColors[0]), vec(t.checkerColors[1])});
    if (t.checkerScale != d.checkerScale)
        c["scale"] = num(t.checkerScale);
    j["checker"] = c;
    return j;
}

OJson material(const MaterialDesc& m) {
    const MaterialDesc d;
    OJson j = OJson::object();
    if (m.diffuse != d.diffuse)
        j["diffuse"] = vec(m.diffuse);
    if (m.specular != d.specular)
        j["specular"] = vec(m.specular);
    if (m.roughness != d.roughness)
        j["roughness"] = num(m.roughness);
    if (m.reflect != d.reflect)
        j["reflect"] = vec(m.reflect);
    if (m.transmit != d.transmit)
        j["transmit"] = vec(m.transmit);
    if (m.ior != d.ior)
        j["ior"] = num(m.ior);
    if (!m.texture.empty())
        j["texture"] = m.texture;
    return j;
}

OJson light(const LightDesc& l) {
    OJson j = OJson::object();
    j["name"] = l.name;
    if (l.type == LightDesc::Type::Point) {
        j["type"] = "point";
        j["position"] = vec(l.position);
    } else {
        j["type"] = "directional";
        j["direction"] = vec(l.direction);
    }
    j["color"] = vec(l.color);
    if (l.type == LightDesc::Type::Point && l.falloff == LightDesc::Falloff::InverseSquare)
        j["falloff"] = "inverse_square";
    return j;
}

OJson transform(const TransformDesc& t) {
    const TransformDesc d;
    OJson j = OJson::object();
    if (t.translate != d.translate)
        j["translate"] = vec(t.translate);
    if (t.rotateDeg != d.rotateDeg)
        j["rotate_deg"] = vec(t.rotateDeg);
    if (t.scale != d.scale) {
        if (t.scale.x == t.scale.y && t.scale.y == t.scale.z)
            j["scale"] = num(t.scale.x);
        else
            j["scale"] = vec(t.scale);
    }
    return j;
}

/// Writes the shape's own keys into j (after name, type, material and transform).
struct ShapeWriter {
    OJson& j;
    void operator()(const SphereDesc& s) const {
        j["type"] = "sphere";
        j["center"] = vec(s.center);
        j["radius"] = num(s.radius);
    }
    void operator()(const BoxDesc& b) const {
        j["type"] = "box";
        j["min"] = vec(b.min);
        j["max"] = vec(b.max);
    }
    void operator()(const CylinderDesc& c) const {
        j["type"] = "cylinder";
        j["base"] = vec(c.base);
        j["top"] = vec(c.top);
        j["radius"] = num(c.radius);
    }
    void operator()(const ConeDesc& c) const {
        j["type"] = "cone";
        j["base"] = vec(c.base);
        j["top"] = vec(c.top);
        j["radius"] = num(c.radius);
        if (c.topRadius != 0.0)
            j["top_radius"] = num(c.topRadius);
    }
    void operator()(const DiskDesc& d) const {
        j["type"] = "disk";
        j["center"] = vec(d.center);
        j["normal"] = vec(d.normal);
        j["radius"] = num(d.radius);
    }
    void operator()(const PolygonDesc& p) const {
        j["type"] = "polygon";
        OJson vs = OJson::array();
        for (const Vec3& v : p.vertices) vs.push_back(vec(v));
        j["vertices"] = vs;
    }
    void operator()(const CsgDesc& c) const {
        j["type"] = c.op == CsgOp::Union ? "union" : "intersection";
    }
    void operator()(const GroupDesc&) const { j["type"] = "group"; }
};

OJson object(const ObjectDesc& o) {
    OJson j = OJson::object();
    if (!o.name.empty())
        j["name"] = o.name;
    j["type"] = nullptr;  // fixes the key's place; ShapeWriter fills it in
    if (!o.material.empty())
        j["material"] = o.material;
    if (o.transform)
        j["transform"] = transform(*o.transform);
    std::visit(ShapeWriter{j}, o.shape);
    if (!o.isPrimitive()) {
        OJson children = OJson::array();
        for (const ObjectDesc& c : o.children) children.push_back(object(c));
        j["children"] = children;
    }
    return j;
}

OJson annotation(const AnnotationDesc& a) {
    OJson j = OJson::object();
    j["id"] = a.id;
    j["text"] = a.text;
    if (!a.object.empty())
        j["object"] = a.object;
    else if (a.position)
        j["position"] = vec(*a.position);
    if (!a.view.empty())
        j["view"] = a.view;
    if (!a.author.empty())
        j["author"] = a.author;
    if (!a.created.empty())
        j["created"] = a.created;
    return j;
}

OJson path(const PathDesc& p) {
    OJson j = OJson::object();
    j["name"] = p.name;
    OJson keys = OJson::array();
    for (const KeyframeDesc& k : p.keyframes) {
        OJson kj = OJson::object();
        kj["frame"] = num(k.frame);
        kj["eye"] = vec(k.eye);
        kj["target"] = vec(k.target);
        if (k.up)
            kj["up"] = vec(*k.up);
        keys.push_back(kj);
    }
    j["keyframes"] = keys;
    return j;
}

}  // namespace

std::string sceneToJson(const SceneDescription& scene) {
    OJson root = OJson::object();
    root["format"] = "irt-scene";
    root["version"] = 1;
    root["camera"] = camera(scene.camera);
    if (!scene.views.empty()) {
        OJson views = OJson::array();
        for (const ViewDesc& v : scene.views)
            views.push_back(OJson{{"name", v.name}, {"camera", camera(v.camera)}});
        root["views"] = views;
    }
    if (OJson s = settings(scene.settings); !s.empty())
        root["settings"] = s;
    if (!scene.textures.empty()) {
        OJson textures = OJson::object();
        for (const auto& [name, t] : scene.textures) textures[name] = texture(t);
        root["textures"] = textures;
    }
    if (!scene.materials.empty()) {
        OJson materials = OJson::object();
        for (const auto& [name, m] : scene.materials) materials[name] = material(m);
        root["materials"] = materials;
    }
    if (!scene.lights.empty()) {
        OJson lights = OJson::array();
        for (const LightDesc& l : scene.lights) lights.push_back(light(l));
        root["lights"] = lights;
    }
    OJson objects = OJson::array();
    for (const ObjectDesc& o : scene.objects) objects.push_back(object(o));
    root["objects"] = objects;
    if (!scene.annotations.empty()) {
        OJson annotations = OJson::array();
        for (const AnnotationDesc& a : scene.annotations) annotations.push_back(annotation(a));
        root["annotations"] = annotations;
    }
    if (!scene.paths.empty()) {
        OJson paths = OJson::array();
        for (const PathDesc& p : scene.paths) paths.push_back(path(p));
        root["paths"] = paths;
    }
    try {
        return root.dump(2) + "\n";
    } catch (const OJson::exception& e) {
        throw Error(std::string("cannot write the scene: a name or text is not valid UTF-8 (") +
                    e.what() + ")");
    }
}

void saveScene(const SceneDescription& scene, const fs::path& file) {
    auto fail = [&](const std::string& why) {
        throw Error("cannot save scene to " + file.string() + ": " + why);
    };
    std::string text;
    try {
        text = sceneToJson(scene);
    } catch (const Error& e) {
        fail(e.what());
    }
    if (file.filename().empty())
        fail("not a file name");
    fs::path dir = file.parent_path();
    if (dir.empty())
        dir = ".";

    static std::atomic<unsigned> counter{0};
    fs::path tmp;
    int fd = -1;
    for (int attempt = 0; attempt < 100 && fd < 0; ++attempt) {
        std::string name = ".";
        name += file.filename().string();
        name += ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(counter++);
        tmp = dir / name;
        fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
        if (fd < 0 && errno != EEXIST)
            fail(std::string("cannot create a temporary file: ") + std::strerror(errno));
    }
    if (fd < 0)
        fail("cannot create a temporary file");

    auto abandon = [&](const char* step) {
        std::string why = std::string(step) + ": " + std::strerror(errno);
        if (fd >= 0)
            ::close(fd);
        ::unlink(tmp.c_str());
        fail(why);
    };
    struct stat old {};
    if (::stat(file.c_str(), &old) == 0 && S_ISREG(old.st_mode))
        (void)::fchmod(fd, old.st_mode & 07777);  // keep the old file's permissions
    std::size_t written = 0;
    while (written < text.size()) {
        ssize_t n = ::write(fd, text.data() + written, text.size() - written);
        if (n < 0 && errno == EINTR)
            continue;
        if (n <= 0) {
            if (n == 0)
                errno = EIO;
            abandon("cannot write");
        }
        written += static_cast<std::size_t>(n);
    }
    if (::fsync(fd) != 0)
        abandon("cannot flush to disk");
    int closed = ::close(fd);
    fd = -1;
    if (closed != 0)
        abandon("cannot close");
    if (::rename(tmp.c_str(), file.c_str()) != 0)
        abandon("cannot replace the file");
    int dirFd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (dirFd >= 0) {  // make the rename itself durable; best effort
        (void)::fsync(dirFd);
        ::close(dirFd);
    }
}

}  // namespace irt

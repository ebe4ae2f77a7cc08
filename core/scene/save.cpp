// SPDX-License-Identifier: MIT
//
// The scene writer. Each section is built as a nlohmann::ordered_json so keys come out in
// the order of docs/scene-format.md; the rule for optional keys is "write it when it
// differs from the default the loader would fill in", so a loaded scene and its saved
// text describe exactly the same value.
#include "scene/save.h"

#include <cmath>
#include <cstring>

#include <nlohmann/json.hpp>

#include "util/atomic_file.h"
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
    std::string text;
    try {
        text = sceneToJson(scene);
    } catch (const Error& e) {
        throw Error("cannot save scene to " + file.string() + ": " + e.what());
    }
    writeFileAtomic(file, text);  // its errors name the file
}

}  // namespace irt

// SPDX-License-Identifier: MIT
//
// The render Scene: what a SceneDescription builds into (Mitsuba's "instantiate" stage).
// It flattens groups, resolves material and texture names to indices, loads textures,
// builds each object (a primitive or a whole CSG tree: the objects of SPEC 2) and an
// Embree BVH over the objects.
//
// Embree only traverses: the objects are one user geometry whose callbacks intersect in
// double precision against the double ray carried in an extended RTCIntersectContext.
// A built Scene is immutable, so any number of threads may trace it at once.
#pragma once

#include <memory>
#include <string>
#include <variant>
#include <vector>

#include "geometry/shape.h"
#include "render/texture.h"
#include "scene/description.h"

namespace irt {

struct Material {
    Color diffuse{0.8};
    Color specular{0.0};
    double roughness = 0.1;
    Color reflect{0.0};
    Color transmit{0.0};
    double ior = 1.5;
    int texture = -1;  ///< index into Scene::textures(), or -1
};

struct Light {
    LightDesc::Type type = LightDesc::Type::Point;
    Vec3 position{0.0};
    Vec3 toLight{0.0, 1.0, 0.0};  ///< directional: unit vector towards the light (−direction)
    Color color{1.0};
    bool inverseSquare = false;
};

/// One object of the scene: a primitive or a CSG tree, with its material(s).
struct SceneObject {
    std::string name;  ///< as in the file, or "objects[3].children[1]" if unnamed
    std::variant<Shape, CsgTree> geometry;
    std::vector<int> materials;  ///< one per CSG leaf (one entry for a primitive)

    int faceCount() const;
    Bounds3 bounds() const;
    bool isCsg() const { return std::holds_alternative<CsgTree>(geometry); }
};

/// The nearest hit of a ray, finished (point, normal, uv) and resolved to a material.
struct Hit {
    int object = -1;  ///< index into Scene::objects()
    int face = -1;    ///< face index within the object (SPEC 1)
    int material = -1;
    SurfaceHit surface;
};

class Scene {
public:
    /// Coordinates of objects beyond this are refused: Embree traverses in floats (up to
    /// 1.8·10¹⁸), and at 10¹⁵ a double resolves only 1/8.
    static constexpr double kMaxCoordinate = 1e15;

    /// Builds the render structures. What the loader cannot check without building (a
    /// texture file that does not decode, a shape that rounds to nothing, an object
    /// beyond kMaxCoordinate) throws a SceneError naming desc.sourceFile and the JSON path
    /// of the texture, light or object (no line: the description may be ahead of the file).
    explicit Scene(const SceneDescription& desc);
    ~Scene();
    Scene(const Scene&) = delete;
    Scene& operator=(const Scene&) = delete;

    /// Nearest hit with tmin < t < tmax; false on a miss.
    bool intersect(const Ray& ray, double tmin, double tmax, Hit* hit) const;
    /// Whether anything blocks the ray with tmin < t < tmax.
    bool occluded(const Ray& ray, double tmin, double tmax) const {
        return occluder(ray, tmin, tmax) >= 0;
    }
    /// An object that blocks the ray with tmin < t < tmax (the first one traversal finds,
    /// the same for the same ray every time), or −1.
    int occluder(const Ray& ray, double tmin, double tmax) const;

    const std::vector<SceneObject>& objects() const { return objects_; }
    const std::vector<Material>& materials() const { return materials_; }
    const std::vector<Light>& lights() const { return lights_; }
    const std::vector<Texture>& textures() const { return textures_; }
    const SettingsDesc& settings() const { return settings_; }
    Bounds3 bounds() const { return bounds_; }
    /// Leaf primitives, CSG leaves counted one by one.
    int primitiveCount() const { return primitiveCount_; }

private:
    struct EmbreeState;

    /// Where along `ray` Embree's float ray starts (0 from inside the objects' box), or
    /// +inf when no object can be hit before tmax.
    double traceShift(const Ray& ray, double tmax) const;

    void addObject(const ObjectDesc& obj, const Transform& parent, const std::string& material,
                   const std::string& path, const std::map<std::string, int>& materialIndex);
    /// Runs `build`, turning an Error it throws into a SceneError at `jsonPath`.
    template <typename F>
    auto located(const std::string& jsonPath, F&& build) const;

    std::filesystem::path sourceFile_;  ///< for SceneErrors while building

    std::vector<SceneObject> objects_;
    std::vector<Material> materials_;
    std::vector<Light> lights_;
    std::vector<Texture> textures_;
    SettingsDesc settings_;
    Bounds3 bounds_;
    int primitiveCount_ = 0;
    std::unique_ptr<EmbreeState> embree_;
};

}  // namespace irt

// SPDX-License-Identifier: MIT
//
// SceneDescription: the value a scene file parses into.
//
// Three stages, after Mitsuba's parser: the JSON file is parsed and validated into a
// SceneDescription (scene/load.h); the editor edits this value and its undo stack records
// it; a build step (render/scene.h) turns it into render structures (Embree BVH, shapes,
// materials, textures). Edits are made here, never on render structures.
//
// Every field mirrors a key of the file format documented in docs/scene-format.md; the
// names of the file are the contract, the C++ names follow them.
#pragma once

#include <array>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include <glm/vec3.hpp>

namespace irt {

using Vec3 = glm::dvec3;
using Color = glm::dvec3;  ///< linear RGB, 1.0 = display white

/// `transform`: applied as scale, then rotate X, Y, Z (degrees), then translate:
/// M = T · Rz · Ry · Rx · S.
struct TransformDesc {
    Vec3 translate{0.0};
    Vec3 rotateDeg{0.0};
    Vec3 scale{1.0};
    bool operator==(const TransformDesc&) const = default;
};

struct CameraDesc {
    Vec3 eye{0.0, 0.0, 5.0};
    Vec3 target{0.0};
    Vec3 up{0.0, 1.0, 0.0};
    double fovYDeg = 45.0;  ///< full vertical field of view
    bool operator==(const CameraDesc&) const = default;
};

struct ViewDesc {
    std::string name;
    CameraDesc camera;
    bool operator==(const ViewDesc&) const = default;
};

struct SettingsDesc {
    int width = 640;
    int height = 480;
    double epsilon = 0.1;
    int maxDepth = 5;  ///< number of reflection/refraction bounces below the eye ray
    Color background{0.0};
    Color ambient{0.0};
    bool operator==(const SettingsDesc&) const = default;
};

struct TextureDesc {
    enum class Kind { File, Checker };
    Kind kind = Kind::Checker;
    std::string file;                    ///< as written in the scene (Kind::File)
    std::filesystem::path resolvedPath;  ///< absolute, checked against the sandbox rule
    std::array<Color, 2> checkerColors{Color{0.0}, Color{1.0}};
    double checkerScale = 8.0;  ///< checks per unit of (u,v)
    bool operator==(const TextureDesc&) const = default;
};

/// The smallest Ward σ a material may have. The lobe's peak grows as 1/σ²: at 10⁻³ it is
/// 2.5·10⁵, which keeps a highlight of the largest colours (10¹⁵ each) inside a float image,
/// and below about 10⁻¹⁵⁴ σ² rounds to 0 and the lobe is 0/0.
constexpr double kMinRoughness = 1e-3;

struct MaterialDesc {
    Color diffuse{0.8};      ///< ρ_d
    Color specular{0.0};     ///< ρ_s (Ward, 1/π folded in)
    double roughness = 0.1;  ///< Ward σ, at least kMinRoughness
    Color reflect{0.0};      ///< k_r, each component in [0, 1]
    Color transmit{0.0};     ///< k_t, each component in [0, 1]
    double ior = 1.5;        ///< η
    std::string texture;     ///< optional name into SceneDescription::textures; multiplies ρ_d
    bool operator==(const MaterialDesc&) const = default;
};

struct LightDesc {
    enum class Type { Point, Directional };
    enum class Falloff { None, InverseSquare };
    std::string name;
    Type type = Type::Point;
    Vec3 position{0.0};              ///< Type::Point
    Vec3 direction{0.0, -1.0, 0.0};  ///< Type::Directional: the way the light travels
    Color color{1.0};
    Falloff falloff = Falloff::None;  ///< Type::Point only
    bool operator==(const LightDesc&) const = default;
};

struct SphereDesc {
    Vec3 center{0.0};
    double radius = 1.0;
    bool operator==(const SphereDesc&) const = default;
};
struct BoxDesc {
    Vec3 min{-1.0};
    Vec3 max{1.0};
    bool operator==(const BoxDesc&) const = default;
};
struct CylinderDesc {
    Vec3 base{0.0};
    Vec3 top{0.0, 1.0, 0.0};
    double radius = 1.0;
    bool operator==(const CylinderDesc&) const = default;
};
struct ConeDesc {
    Vec3 base{0.0};
    Vec3 top{0.0, 1.0, 0.0};
    double radius = 1.0;     ///< radius at `base`
    double topRadius = 0.0;  ///< radius at `top`; > 0 makes a truncated cone (3 faces)
    bool operator==(const ConeDesc&) const = default;
};
struct DiskDesc {
    Vec3 center{0.0};
    Vec3 normal{0.0, 1.0, 0.0};
    double radius = 1.0;
    bool operator==(const DiskDesc&) const = default;
};
struct PolygonDesc {
    std::vector<Vec3> vertices;  ///< convex, planar, at least 3, in order
    bool operator==(const PolygonDesc&) const = default;
};
enum class CsgOp { Union, Intersection };
struct CsgDesc {
    CsgOp op = CsgOp::Union;
    bool operator==(const CsgDesc&) const = default;
};
struct GroupDesc {
    bool operator==(const GroupDesc&) const = default;
};

using ShapeDesc = std::variant<SphereDesc, BoxDesc, CylinderDesc, ConeDesc, DiskDesc, PolygonDesc,
                               CsgDesc, GroupDesc>;

/// One entry of `objects`. CsgDesc and GroupDesc hold `children`; primitives hold none.
/// `material` may be empty where an ancestor (group or CSG node) names one: children
/// inherit the nearest ancestor's material. A primitive with no material anywhere on its
/// ancestor chain is a validation error.
struct ObjectDesc {
    std::string name;
    std::string material;
    std::optional<TransformDesc> transform;
    ShapeDesc shape;
    std::vector<ObjectDesc> children;

    bool isPrimitive() const {
        return !std::holds_alternative<CsgDesc>(shape) && !std::holds_alternative<GroupDesc>(shape);
    }
    bool isCsg() const { return std::holds_alternative<CsgDesc>(shape); }
    bool isGroup() const { return std::holds_alternative<GroupDesc>(shape); }
    bool operator==(const ObjectDesc&) const = default;
};

/// A note pinned to an object (by name) or to a world position.
struct AnnotationDesc {
    std::string id;
    std::string text;
    std::string object;  ///< empty when pinned to `position`
    std::optional<Vec3> position;
    std::string view;  ///< optional name into `views`
    std::string author;
    std::string created;  ///< ISO 8601, kept as written
    bool operator==(const AnnotationDesc&) const = default;
};

struct KeyframeDesc {
    double frame = 0.0;
    Vec3 eye{0.0};
    Vec3 target{0.0, 0.0, -1.0};
    std::optional<Vec3> up;
    bool operator==(const KeyframeDesc&) const = default;
};

struct PathDesc {
    std::string name;
    std::vector<KeyframeDesc> keyframes;  ///< strictly increasing `frame`
    bool operator==(const PathDesc&) const = default;
};

struct SceneDescription {
    CameraDesc camera;
    std::vector<ViewDesc> views;
    SettingsDesc settings;
    std::map<std::string, TextureDesc> textures;
    std::map<std::string, MaterialDesc> materials;
    std::vector<LightDesc> lights;
    std::vector<ObjectDesc> objects;
    std::vector<AnnotationDesc> annotations;
    std::vector<PathDesc> paths;

    /// Where the description was loaded from (empty for a scene built in code). Texture
    /// files resolve relative to its folder.
    std::filesystem::path sourceFile;

    const ViewDesc* findView(const std::string& name) const;
    const PathDesc* findPath(const std::string& name) const;

    bool operator==(const SceneDescription&) const = default;  ///< sourceFile included
};

}  // namespace irt

// SPDX-License-Identifier: MIT
//
// The `objects` section of a scene file: transforms, every primitive's keys and ranges,
// planar convex polygons, CSG operands that are solids, groups, unique names and the
// inherited material (docs/scene-format.md, "objects").
#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#include "scene/scene_reader.h"

namespace irt::detail {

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
                         " levels (a top-level object is level 1)");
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
        // The studio, irt-studio --select and the notes name an unnamed object by its place.
        if (o.name.starts_with("objects["))
            fail(n->path,
                 "an object name may not begin with \"objects[\", which names an "
                 "unnamed object by its place (objects[2].children[0])");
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
        if (!(glm::length(top - base) > 0.0))  // by length, as the build normalises it
            fail(topV.path, base == top ? "expected top different from base, got the same point"
                                        : "expected top farther from base (their distance "
                                          "rounds to 0)");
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

/// At least 3 distinct vertices and at most kMaxPolygonVertices, planar within 1e-6 of the
/// polygon's size, a non-zero area and strictly convex: every corner turns the same way,
/// none is straight, and the boundary goes around once.
PolygonDesc SceneReader::polygon(const Value& obj) const {
    Value vs = required(obj, "vertices");
    requireArray(vs, "a list of vertices");
    if (vs.j.size() < 3)
        fail(vs.path, "expected at least 3 vertices, got " + std::to_string(vs.j.size()));
    if (vs.j.size() > kMaxPolygonVertices)
        fail(vs.path, "expected at most " + std::to_string(kMaxPolygonVertices) +
                          " vertices, got " + std::to_string(vs.j.size()) +
                          " (a disk makes a round face)");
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

}  // namespace irt::detail

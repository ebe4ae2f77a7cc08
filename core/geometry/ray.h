// SPDX-License-Identifier: MIT
//
// Rays and bounding boxes in world or object space, in double precision. Embree only
// provides the BVH traversal; every hit is computed here in double.
#pragma once

#include <algorithm>
#include <limits>

#include <glm/geometric.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

namespace irt {

using Vec2 = glm::dvec2;
using Vec3 = glm::dvec3;

constexpr double kInfinity = std::numeric_limits<double>::infinity();

/// origin + t·dir; dir need not be unit length (transforms keep t unchanged).
struct Ray {
    Vec3 origin{0.0};
    Vec3 dir{0.0, 0.0, 1.0};
    Vec3 at(double t) const { return origin + t * dir; }
};

struct Bounds3 {
    Vec3 lo{kInfinity};
    Vec3 hi{-kInfinity};

    Bounds3() = default;
    Bounds3(const Vec3& a, const Vec3& b) : lo(glm::min(a, b)), hi(glm::max(a, b)) {}

    bool isEmpty() const { return lo.x > hi.x || lo.y > hi.y || lo.z > hi.z; }
    /// Whether the two boxes share a point (closed boxes; false if either is empty).
    bool overlaps(const Bounds3& b) const {
        return lo.x <= b.hi.x && b.lo.x <= hi.x && lo.y <= b.hi.y && b.lo.y <= hi.y &&
               lo.z <= b.hi.z && b.lo.z <= hi.z;
    }
    void extend(const Vec3& p) {
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
    }
    void extend(const Bounds3& b) {
        lo = glm::min(lo, b.lo);
        hi = glm::max(hi, b.hi);
    }
    Vec3 diagonal() const { return hi - lo; }
    Vec3 center() const { return 0.5 * (lo + hi); }
    Vec3 corner(int i) const {
        return {(i & 1) ? hi.x : lo.x, (i & 2) ? hi.y : lo.y, (i & 4) ? hi.z : lo.z};
    }
    bool contains(const Vec3& p) const {
        return p.x >= lo.x && p.x <= hi.x && p.y >= lo.y && p.y <= hi.y && p.z >= lo.z &&
               p.z <= hi.z;
    }
};

}  // namespace irt

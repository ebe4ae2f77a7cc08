// SPDX-License-Identifier: MIT
//
// An independent description of each primitive for the geometry tests: a signed implicit
// function in object space (the largest of the solid's constraint distances, < 0 inside),
// random surface points with their face and outward normal, and random shapes and
// placements. Written from the shape descriptions alone, without the canonical local
// spaces of the implementation, so the two can be compared.
#pragma once

#include <cmath>
#include <numbers>

#include <glm/matrix.hpp>

#include "geometry_test_util.h"

namespace irt::test {

/// A unit vector normal to unit a.
inline Vec3 perpendicular(const Vec3& a) {
    const Vec3 other = std::abs(a.x) < 0.6 ? Vec3(1, 0, 0) : Vec3(0, 1, 0);
    return glm::normalize(glm::cross(a, other));
}

struct SurfaceSample {
    Vec3 p;  ///< world
    Vec3 n;  ///< world, unit, outward (the given plane normal for flat shapes)
    int face = 0;
};

class Reference {
public:
    Reference(ShapeDesc desc, const Transform& placement)
        : desc_(std::move(desc)),
          m_(placement.matrix()),
          inv_(glm::inverse(placement.matrix())),
          normalMatrix_(glm::transpose(glm::inverse(glm::dmat3(placement.matrix())))),
          placement_(placement) {}

    Shape shape() const { return Shape::make(desc_, placement_); }
    bool solid() const {
        return !std::holds_alternative<DiskDesc>(desc_) &&
               !std::holds_alternative<PolygonDesc>(desc_);
    }
    Vec3 toObject(const Vec3& p) const { return Vec3(inv_ * glm::dvec4(p, 1.0)); }
    Vec3 toWorld(const Vec3& q) const { return Vec3(m_ * glm::dvec4(q, 1.0)); }
    Vec3 worldNormal(const Vec3& n) const { return glm::normalize(normalMatrix_ * n); }

    /// Solids: the signed implicit value at world point p (object units, < 0 inside).
    /// Flat shapes: the distance from the plane when p projects inside the shape, else +∞.
    double implicit(const Vec3& worldP) const {
        const Vec3 q = toObject(worldP);
        if (const auto* s = std::get_if<SphereDesc>(&desc_))
            return glm::length(q - s->center) - s->radius;
        if (const auto* b = std::get_if<BoxDesc>(&desc_)) {
            const Vec3 f = glm::max(b->min - q, q - b->max);
            return std::max({f.x, f.y, f.z});
        }
        if (const auto* c = std::get_if<CylinderDesc>(&desc_))
            return axial(q, c->base, c->top, c->radius, c->radius);
        if (const auto* co = std::get_if<ConeDesc>(&desc_))
            return axial(q, co->base, co->top, co->radius, co->topRadius);
        if (const auto* d = std::get_if<DiskDesc>(&desc_)) {
            const Vec3 n = glm::normalize(d->normal);
            const double h = glm::dot(q - d->center, n);
            return glm::length(q - d->center - h * n) <= d->radius ? std::abs(h) : kInfinity;
        }
        const auto& v = std::get<PolygonDesc>(desc_).vertices;
        const Vec3 n = polygonNormal();
        for (size_t i = 0; i < v.size(); ++i)
            if (glm::dot(glm::cross(v[(i + 1) % v.size()] - v[i], q - v[i]), n) < 0.0)
                return kInfinity;
        return std::abs(glm::dot(q - v[0], n));
    }

    /// A random point on the surface (away from the apex of a full cone).
    SurfaceSample sample(std::mt19937_64& rng) const {
        SurfaceSample s;
        Vec3 q, n;
        if (const auto* sp = std::get_if<SphereDesc>(&desc_)) {
            n = unitVec(rng);
            q = sp->center + sp->radius * n;
        } else if (const auto* b = std::get_if<BoxDesc>(&desc_)) {
            s.face = static_cast<int>(rng() % 6);
            const int axis = s.face / 2;
            q = b->min + (b->max - b->min) * uniformVec(rng, 0.0, 1.0);
            q[axis] = (s.face & 1) ? b->max[axis] : b->min[axis];
            n = Vec3(0.0);
            n[axis] = (s.face & 1) ? 1.0 : -1.0;
        } else if (const auto* c = std::get_if<CylinderDesc>(&desc_)) {
            s.face = sampleAxial(rng, c->base, c->top, c->radius, c->radius, &q, &n);
        } else if (const auto* co = std::get_if<ConeDesc>(&desc_)) {
            s.face = sampleAxial(rng, co->base, co->top, co->radius, co->topRadius, &q, &n);
        } else if (const auto* d = std::get_if<DiskDesc>(&desc_)) {
            n = glm::normalize(d->normal);
            const Vec3 e1 = perpendicular(n), e2 = glm::cross(n, e1);
            const double rho = d->radius * std::sqrt(uniform(rng, 0.0, 1.0));
            const double phi = uniform(rng, 0.0, 2.0 * std::numbers::pi);
            q = d->center + rho * (std::cos(phi) * e1 + std::sin(phi) * e2);
        } else {
            // Uniform over the fan of triangles (v0, vᵢ, vᵢ₊₁), by area.
            const auto& v = std::get<PolygonDesc>(desc_).vertices;
            double total = 0.0;
            for (size_t i = 1; i + 1 < v.size(); ++i)
                total += glm::length(glm::cross(v[i] - v[0], v[i + 1] - v[0]));
            double pick = uniform(rng, 0.0, total);
            size_t i = 1;
            for (; i + 2 < v.size(); ++i) {
                const double area = glm::length(glm::cross(v[i] - v[0], v[i + 1] - v[0]));
                if (pick < area)
                    break;
                pick -= area;
            }
            double b1 = uniform(rng, 0.0, 1.0), b2 = uniform(rng, 0.0, 1.0);
            if (b1 + b2 > 1.0) {
                b1 = 1.0 - b1;
                b2 = 1.0 - b2;
            }
            q = v[0] + b1 * (v[i] - v[0]) + b2 * (v[i + 1] - v[0]);
            n = polygonNormal();
        }
        s.p = toWorld(q);
        s.n = worldNormal(n);
        return s;
    }

    /// A length on the order of the shape's size in world units.
    double worldScale() const {
        const Bounds3 b = shape().worldBounds();
        return glm::length(b.diagonal());
    }

    const ShapeDesc& desc() const { return desc_; }
    const glm::dmat4& inverseMatrix() const { return inv_; }

private:
    /// Cylinder or cone: the largest of the distances past the side line and the caps.
    static double axial(const Vec3& q, const Vec3& base, const Vec3& top, double r0, double r1) {
        const double h = glm::length(top - base);
        const Vec3 a = (top - base) / h;
        const double s = glm::dot(q - base, a);
        const double rho = glm::length(q - base - s * a);
        const double slope = (r1 - r0) / h;
        const double side = (rho - (r0 + slope * s)) / std::sqrt(1.0 + slope * slope);
        return std::max({side, -s, s - h});
    }

    static int sampleAxial(std::mt19937_64& rng, const Vec3& base, const Vec3& top, double r0,
                           double r1, Vec3* q, Vec3* n) {
        const double h = glm::length(top - base);
        const Vec3 a = (top - base) / h;
        const Vec3 e1 = perpendicular(a), e2 = glm::cross(a, e1);
        const double phi = uniform(rng, 0.0, 2.0 * std::numbers::pi);
        const Vec3 radial = std::cos(phi) * e1 + std::sin(phi) * e2;
        const double pick = uniform(rng, 0.0, 1.0);
        if (pick < 0.2 || (pick < 0.4 && r1 > 0.0)) {
            const bool atBase = pick < 0.2;
            const double r = atBase ? r0 : r1;
            *q = (atBase ? base : top) + r * std::sqrt(uniform(rng, 0.0, 1.0)) * radial;
            *n = atBase ? -a : a;
            return atBase ? 1 : 2;
        }
        const double s = uniform(rng, 0.0, r1 > 0.0 ? h : 0.98 * h);
        const double slope = (r1 - r0) / h;
        *q = base + s * a + (r0 + slope * s) * radial;
        *n = glm::normalize(radial - slope * a);
        return 0;
    }

    Vec3 polygonNormal() const {
        const auto& v = std::get<PolygonDesc>(desc_).vertices;
        return glm::normalize(glm::cross(v[1] - v[0], v[2] - v[0]));
    }

    ShapeDesc desc_;
    glm::dmat4 m_, inv_;
    glm::dmat3 normalMatrix_;
    Transform placement_;
};

/// A random placement: translation, rotation, non-uniform scale, sometimes mirrored.
inline Transform randomPlacement(std::mt19937_64& rng) {
    Vec3 scale = uniformVec(rng, 0.3, 3.0);
    for (int i = 0; i < 3; ++i)
        if (rng() % 8 == 0)
            scale[i] = -scale[i];
    return transformOf(uniformVec(rng, -3, 3), uniformVec(rng, -180, 180), scale);
}

/// A random shape of kind k (0 sphere, 1 box, 2 cylinder, 3 cone, 4 disk, 5 polygon).
inline ShapeDesc randomShape(std::mt19937_64& rng, int k) {
    switch (k) {
        case 0:
            return SphereDesc{uniformVec(rng, -1, 1), uniform(rng, 0.5, 2.0)};
        case 1: {
            const Vec3 lo = uniformVec(rng, -2, 0);
            return BoxDesc{lo, lo + uniformVec(rng, 0.3, 3.0)};
        }
        case 2: {
            const Vec3 base = uniformVec(rng, -1, 1);
            return CylinderDesc{base, base + uniform(rng, 0.5, 3.0) * unitVec(rng),
                                uniform(rng, 0.2, 1.5)};
        }
        case 3: {
            const Vec3 base = uniformVec(rng, -1, 1);
            const double top = rng() % 2 ? 0.0 : uniform(rng, 0.1, 2.0);
            return ConeDesc{base, base + uniform(rng, 0.5, 3.0) * unitVec(rng),
                            uniform(rng, 0.2, 1.5), top};
        }
        case 4:
            return DiskDesc{uniformVec(rng, -1, 1), uniform(rng, 0.5, 2.0) * unitVec(rng),
                            uniform(rng, 0.3, 2.0)};
        default: {
            // Points in angular order on an ellipse: a convex polygon.
            const Vec3 c = uniformVec(rng, -1, 1), n = unitVec(rng);
            const Vec3 a = perpendicular(n), b = glm::cross(n, a);
            const double ra = uniform(rng, 0.3, 2.0), rb = uniform(rng, 0.3, 2.0);
            const int count = 3 + static_cast<int>(rng() % 5);
            PolygonDesc p;
            for (int i = 0; i < count; ++i) {
                const double ang = 2.0 * std::numbers::pi * (i + uniform(rng, -0.3, 0.3)) / count;
                p.vertices.push_back(c + ra * std::cos(ang) * a + rb * std::sin(ang) * b);
            }
            return p;
        }
    }
}

}  // namespace irt::test

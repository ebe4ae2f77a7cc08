// SPDX-License-Identifier: MIT
//
// Small helpers shared by the geometry tests: building shapes from descriptions, tracing
// one ray to a finished hit, and comparing vectors.
#pragma once

#include <optional>
#include <random>

#include <gtest/gtest.h>

#include "geometry/shape.h"

namespace irt::test {

inline Shape makeShape(const ShapeDesc& desc, const Transform& toWorld = Transform()) {
    return Shape::make(desc, toWorld);
}

/// The finished nearest hit of `shape` along origin + t·dir with tmin < t < tmax.
template <class S>
std::optional<SurfaceHit> trace(const S& shape, const Vec3& origin, const Vec3& dir,
                                double tmin = 0.0, double tmax = kInfinity) {
    const Ray ray{origin, dir};
    SurfaceHit hit;
    if (!shape.intersect(ray, tmin, tmax, &hit))
        return std::nullopt;
    shape.finishHit(ray, &hit);
    return hit;
}

inline Transform transformOf(Vec3 translate, Vec3 rotateDeg, Vec3 scale) {
    TransformDesc d;
    d.translate = translate;
    d.rotateDeg = rotateDeg;
    d.scale = scale;
    return Transform::fromDesc(d);
}

/// Uniform in [lo, hi).
inline double uniform(std::mt19937_64& rng, double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng);
}
inline Vec3 uniformVec(std::mt19937_64& rng, double lo, double hi) {
    return {uniform(rng, lo, hi), uniform(rng, lo, hi), uniform(rng, lo, hi)};
}
/// Uniform on the unit sphere.
inline Vec3 unitVec(std::mt19937_64& rng) {
    std::normal_distribution<double> n;
    for (;;) {
        const Vec3 v(n(rng), n(rng), n(rng));
        const double len = glm::length(v);
        if (len > 1e-6)
            return v / len;
    }
}

}  // namespace irt::test

#define EXPECT_VEC_NEAR(a, b, tol)                                                           \
    do {                                                                                     \
        const ::irt::Vec3 va_ = (a), vb_ = (b);                                              \
        EXPECT_LE(glm::length(va_ - vb_), (tol))                                             \
            << "got (" << va_.x << ", " << va_.y << ", " << va_.z << ") expected (" << vb_.x \
            << ", " << vb_.y << ", " << vb_.z << ")";                                        \
    } while (0)

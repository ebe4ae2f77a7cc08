// SPDX-License-Identifier: MIT
//
// Affine transforms with their inverse, and the three ways to apply them: to points, to
// vectors and to normals (by the inverse transpose). Named functions keep a normal from
// being transformed like a point.
#pragma once

#include <glm/mat4x4.hpp>

#include "geometry/ray.h"
#include "scene/description.h"

namespace irt {

class Transform {
public:
    Transform() = default;  ///< identity
    /// m must be affine and invertible.
    explicit Transform(const glm::dmat4& m);
    Transform(const glm::dmat4& m, const glm::dmat4& inverse) : m_(m), inv_(inverse) {}

    /// The scene file's transform: M = T · Rz · Ry · Rx · S.
    static Transform fromDesc(const TransformDesc& d);
    static Transform translate(const Vec3& t);

    Transform operator*(const Transform& rhs) const;  ///< this applied after rhs
    Transform inverse() const { return Transform(inv_, m_); }

    Vec3 point(const Vec3& p) const;
    Vec3 vector(const Vec3& v) const;
    Vec3 normal(const Vec3& n) const;  ///< not normalised
    Ray ray(const Ray& r) const { return {point(r.origin), vector(r.dir)}; }
    /// A box around the image of b (the 8 transformed corners).
    Bounds3 bounds(const Bounds3& b) const;

    const glm::dmat4& matrix() const { return m_; }
    const glm::dmat4& inverseMatrix() const { return inv_; }
    bool isIdentity() const { return m_ == glm::dmat4(1.0); }
    /// Both matrices finite: a product of finite transforms may not be (1e200 twice), nor
    /// the inverse of one that scales to nothing (1e-200 twice).
    bool finite() const;

private:
    glm::dmat4 m_{1.0};
    glm::dmat4 inv_{1.0};
};

}  // namespace irt

// SPDX-License-Identifier: MIT
//
// Affine transforms (geometry/transform.h). fromDesc builds the scene file's
// T · Rz · Ry · Rx · S together with its exact inverse S⁻¹ · Rxᵀ · Ryᵀ · Rzᵀ · T⁻¹, so the
// inverse carries no error from a general 4×4 inversion.
#include "geometry/transform.h"

#include <cmath>
#include <numbers>

#include <glm/matrix.hpp>

#include "util/error.h"

namespace irt {

namespace {

/// Rotation by `deg` degrees about coordinate axis `axis` (0 = x, 1 = y, 2 = z).
glm::dmat4 rotation(int axis, double deg) {
    // A whole number of turns first: 10³⁰⁸° is an angle, but its product with π overflows.
    const double rad = std::fmod(deg, 360.0) * std::numbers::pi / 180.0;
    const double c = std::cos(rad), s = std::sin(rad);
    const int i = (axis + 1) % 3, j = (axis + 2) % 3;
    glm::dmat4 r(1.0);  // column-major: r[col][row]
    r[i][i] = c;
    r[j][i] = -s;
    r[i][j] = s;
    r[j][j] = c;
    return r;
}

bool isFinite(const glm::dmat4& m) {
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r)
            if (!std::isfinite(m[c][r]))
                return false;
    return true;
}

}  // namespace

Transform::Transform(const glm::dmat4& m) : m_(m) {
    const double det = glm::determinant(glm::dmat3(m));
    if (!isFinite(m) || det == 0.0 || !std::isfinite(det))
        throw Error("transform is not invertible");
    inv_ = glm::inverse(m);
    if (!isFinite(inv_))
        throw Error("transform is not invertible");
}

Transform Transform::fromDesc(const TransformDesc& d) {
    for (int i = 0; i < 3; ++i) {
        if (!std::isfinite(d.translate[i]) || !std::isfinite(d.rotateDeg[i]) ||
            !std::isfinite(d.scale[i]))
            throw Error("transform has a non-finite value");
        if (d.scale[i] == 0.0)
            throw Error("transform scale must not be zero");
    }
    glm::dmat4 s(1.0), sInv(1.0), t(1.0), tInv(1.0);
    for (int i = 0; i < 3; ++i) {
        s[i][i] = d.scale[i];
        sInv[i][i] = 1.0 / d.scale[i];
        t[3][i] = d.translate[i];
        tInv[3][i] = -d.translate[i];
    }
    const glm::dmat4 rx = rotation(0, d.rotateDeg.x);
    const glm::dmat4 ry = rotation(1, d.rotateDeg.y);
    const glm::dmat4 rz = rotation(2, d.rotateDeg.z);
    const glm::dmat4 m = t * rz * ry * rx * s;
    const glm::dmat4 inv =
        sInv * glm::transpose(rx) * glm::transpose(ry) * glm::transpose(rz) * tInv;
    if (!isFinite(m) || !isFinite(inv))
        throw Error("transform overflows");
    return Transform(m, inv);
}

Transform Transform::translate(const Vec3& t) {
    glm::dmat4 m(1.0), inv(1.0);
    m[3] = glm::dvec4(t, 1.0);
    inv[3] = glm::dvec4(-t, 1.0);
    return Transform(m, inv);
}

bool Transform::finite() const {
    return isFinite(m_) && isFinite(inv_);
}

Transform Transform::operator*(const Transform& rhs) const {
    return Transform(m_ * rhs.m_, rhs.inv_ * inv_);
}

Vec3 Transform::point(const Vec3& p) const {
    return Vec3(m_[0]) * p.x + Vec3(m_[1]) * p.y + Vec3(m_[2]) * p.z + Vec3(m_[3]);
}

Vec3 Transform::vector(const Vec3& v) const {
    return Vec3(m_[0]) * v.x + Vec3(m_[1]) * v.y + Vec3(m_[2]) * v.z;
}

Vec3 Transform::normal(const Vec3& n) const {
    // (M⁻¹)ᵀ n: row i of the result is column i of M⁻¹ dotted with n.
    return {glm::dot(Vec3(inv_[0]), n), glm::dot(Vec3(inv_[1]), n), glm::dot(Vec3(inv_[2]), n)};
}

Bounds3 Transform::bounds(const Bounds3& b) const {
    Bounds3 out;
    if (b.isEmpty())
        return out;
    for (int i = 0; i < 8; ++i) out.extend(point(b.corner(i)));
    return out;
}

}  // namespace irt

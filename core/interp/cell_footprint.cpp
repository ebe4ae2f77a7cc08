// SPDX-License-Identifier: MIT
#include "interp/cell_footprint.h"

#include <array>

#include "geometry/polygon_clip.h"

namespace irt {

bool eyeBeforeBack(const FacePair& fp, const Vec3& eye) {
    return fp.sign > 0 ? eye[fp.axis] < fp.back : eye[fp.axis] > fp.back;
}

std::optional<std::array<Vec3, 4>> clippedBackFace(const FacePair& fp, const RayCoords& lo,
                                                   const RayCoords& hi, const Vec3& eye) {
    if (!eyeBeforeBack(fp, eye))
        return std::nullopt;
    const double ek = eye[fp.axis];
    double u0, u1, v0, v1;
    if (ek == fp.front) {
        // Every line through the eye crosses the front plane at the eye itself.
        if (!(eye[fp.u] >= lo[0] && eye[fp.u] <= hi[0] && eye[fp.v] >= lo[1] && eye[fp.v] <= hi[1]))
            return std::nullopt;
        u0 = -kInfinity, u1 = kInfinity, v0 = -kInfinity, v1 = kInfinity;
    } else {
        // A line through the eye and the front-plane point q meets the back plane at
        // eye + (q − eye)·s; s < 0 when the eye lies between the planes (the map flips).
        const double s = (fp.back - ek) / (fp.front - ek);
        u0 = eye[fp.u] + (lo[0] - eye[fp.u]) * s, u1 = eye[fp.u] + (hi[0] - eye[fp.u]) * s;
        v0 = eye[fp.v] + (lo[1] - eye[fp.v]) * s, v1 = eye[fp.v] + (hi[1] - eye[fp.v]) * s;
        if (s < 0) {
            std::swap(u0, u1);
            std::swap(v0, v1);
        }
    }
    u0 = std::max(u0, lo[2]);
    u1 = std::min(u1, hi[2]);
    v0 = std::max(v0, lo[3]);
    v1 = std::min(v1, hi[3]);
    if (!(u0 < u1 && v0 < v1))
        return std::nullopt;
    std::array<Vec3, 4> q;
    const double uv[4][2] = {{u0, v0}, {u1, v0}, {u1, v1}, {u0, v1}};
    for (int i = 0; i < 4; ++i) {
        q[i][fp.axis] = fp.back;
        q[i][fp.u] = uv[i][0];
        q[i][fp.v] = uv[i][1];
    }
    return q;
}

double footprintPixels(const FacePair& fp, const RayCoords& lo, const RayCoords& hi,
                       const Camera& camera) {
    const auto face = clippedBackFace(fp, lo, hi, camera.eye());
    if (!face)
        return 0.0;
    std::array<Vec2, 8> v;  // a quad clipped by the 4 image edges
    for (int i = 0; i < 4; ++i)
        if (!camera.project((*face)[i], &v[i]))
            return kInfinity;
    const int n = clipToRect(v, 4, 0, 0, camera.width(), camera.height());
    double area = 0.0;
    for (int i = 0; i < n; ++i) {
        const Vec2& p = v[i];
        const Vec2& q = v[(i + 1) % n];
        area += p.x * q.y - q.x * p.y;
    }
    return 0.5 * std::abs(area);
}

}  // namespace irt

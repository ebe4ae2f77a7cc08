// SPDX-License-Identifier: MIT
#include "interp/cell_footprint.h"

#include <array>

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

namespace {

/// A convex polygon of at most 8 vertices: a quad clipped by the 4 image edges.
struct SmallPolygon {
    std::array<Vec2, 8> v;
    int n = 0;
};

/// Sutherland–Hodgman against one half-plane a·x + b·y <= c.
SmallPolygon clip(const SmallPolygon& poly, double a, double b, double c) {
    SmallPolygon out;
    for (int i = 0; i < poly.n; ++i) {
        const Vec2& p = poly.v[i];
        const Vec2& q = poly.v[(i + 1) % poly.n];
        const double dp = a * p.x + b * p.y - c, dq = a * q.x + b * q.y - c;
        const bool inP = dp <= 0, inQ = dq <= 0;
        if (inP && out.n < 8)
            out.v[out.n++] = p;
        if (inP != inQ && out.n < 8)
            out.v[out.n++] = p + (q - p) * (dp / (dp - dq));
    }
    return out;
}

}  // namespace

double footprintPixels(const FacePair& fp, const RayCoords& lo, const RayCoords& hi,
                       const Camera& camera) {
    const auto face = clippedBackFace(fp, lo, hi, camera.eye());
    if (!face)
        return 0.0;
    SmallPolygon poly;
    poly.n = 4;
    for (int i = 0; i < 4; ++i)
        if (!camera.project((*face)[i], &poly.v[i]))
            return kInfinity;
    poly = clip(poly, -1, 0, 0);
    poly = clip(poly, 1, 0, camera.width());
    poly = clip(poly, 0, -1, 0);
    poly = clip(poly, 0, 1, camera.height());
    double area = 0.0;
    for (int i = 0; i < poly.n; ++i) {
        const Vec2& p = poly.v[i];
        const Vec2& q = poly.v[(i + 1) % poly.n];
        area += p.x * q.y - q.x * p.y;
    }
    return 0.5 * std::abs(area);
}

}  // namespace irt

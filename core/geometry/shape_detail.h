// SPDX-License-Identifier: MIT
//
// Internals of geometry/shape.h shared by its source files: each primitive's span of a
// line in its canonical local space and its local normal and (u,v). Not for other modules.
//
// Every function here takes the ray in local space with its direction as transformed (not
// normalised), so a t found here is the t of the world ray too.
#pragma once

#include <vector>

#include "geometry/ray.h"

namespace irt::detail {

/// Part of a line origin + t·dir inside a convex set, with the face at each end
/// (-1 where the end is at infinity).
struct LineSpan {
    double t0 = -kInfinity;
    double t1 = kInfinity;
    int f0 = -1;
    int f1 = -1;

    bool isEmpty() const { return !(t0 <= t1); }
    /// Intersects with [lo, hi]; on a tie the end already there keeps its face.
    void clip(double lo, int faceLo, double hi, int faceHi) {
        if (lo > t0) {
            t0 = lo;
            f0 = faceLo;
        }
        if (hi < t1) {
            t1 = hi;
            f1 = faceHi;
        }
    }
    /// Intersects with the slab lo <= o + t·d <= hi of one coordinate; false once empty.
    bool clipSlab(double o, double d, double lo, double hi, int faceLo, int faceHi) {
        if (d == 0.0) {
            if (o < lo || o > hi) {
                t0 = kInfinity;
                t1 = -kInfinity;
            }
        } else {
            const double tLo = (lo - o) / d, tHi = (hi - o) / d;
            if (d > 0.0)
                clip(tLo, faceLo, tHi, faceHi);
            else
                clip(tHi, faceHi, tLo, faceLo);
        }
        return !isEmpty();
    }
};

/// Unit sphere at the origin; face 0.
bool sphereSpan(const Vec3& o, const Vec3& d, LineSpan* s);
/// Axis-aligned box; faces 0..5 = −x, +x, −y, +y, −z, +z.
bool boxSpan(const Bounds3& box, const Vec3& o, const Vec3& d, LineSpan* s);
/// Closed cone x² + y² <= (1 + (k − 1)z)², 0 <= z <= 1 (k = 1: the unit cylinder); faces
/// 0 side, 1 cap z = 0, 2 cap z = 1 (reported as 0 when k = 0, where z = 1 is the apex).
bool coneSpan(double k, const Vec3& o, const Vec3& d, LineSpan* s);

/// Plane z = 0 crossing strictly inside (tmin, tmax), or false.
bool planeHit(const Vec3& o, const Vec3& d, double tmin, double tmax, double* t);
/// Whether (x, y) lies in the convex polygon `v` (counter-clockwise, z ignored), edges
/// included.
bool insidePolygon(const std::vector<Vec3>& v, double x, double y);

/// Outward local normal (not normalised) and (u,v) of each primitive at local point p.
void sphereSurface(const Vec3& p, Vec3* n, Vec2* uv);
void boxSurface(const Bounds3& box, int face, const Vec3& p, Vec3* n, Vec2* uv);
void coneSurface(double k, int face, const Vec3& p, Vec3* n, Vec2* uv);

}  // namespace irt::detail

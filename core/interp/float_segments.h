// SPDX-License-Identifier: MIT
//
// Conservative segment–box tests for points kept as floats (the pixel cache, SPEC 8): a
// pixel is redone after an edit whenever a changed region may meet one of its segments,
// and those segments run between hit points that were rounded to float.
#pragma once

#include <algorithm>
#include <array>
#include <utility>

#include "geometry/ray.h"

namespace irt {

/// A point kept as floats, and back (the pixel cache's records).
inline std::array<float, 3> toFloats(const Vec3& v) {
    return {float(v.x), float(v.y), float(v.z)};
}
inline Vec3 toVec(const std::array<float, 3>& f) {
    return {f[0], f[1], f[2]};
}

/// Whether the segment a + t·(b − a), t ∈ [0, tmax] (tmax = ∞ for a ray), may meet box.
inline bool segmentMayMeet(const Vec3& a, const Vec3& d, double tmax, const Bounds3& box) {
    double t0 = 0.0, t1 = tmax;
    for (int k = 0; k < 3; ++k) {
        if (d[k] == 0.0) {
            if (a[k] < box.lo[k] || a[k] > box.hi[k])
                return false;
            continue;
        }
        double ta = (box.lo[k] - a[k]) / d[k], tb = (box.hi[k] - a[k]) / d[k];
        if (ta > tb)
            std::swap(ta, tb);
        t0 = std::max(t0, ta);
        t1 = std::min(t1, tb);
        if (t0 > t1 * (1.0 + 1e-12) + 1e-300)
            return false;
    }
    return true;
}

/// How far, per axis, a float point may lie from the double it was rounded from: 2^-24 of
/// its magnitude, taken twice. A segment between two such points lies within the larger
/// slack of its ends from the segment between the floats, so a box grown by it is met
/// whenever the true segment may meet the box. The slack scales with the points, not with
/// the box: a hit 100 m from the origin may have moved by 6·10^-6 m, on a segment that
/// passes a unit box at the origin.
inline Vec3 floatSlack(const Vec3& p) {
    return 0x1p-23 * glm::abs(p);
}

inline Bounds3 grown(const Bounds3& b, const Vec3& slack) {
    return {b.lo - slack, b.hi + slack};
}

}  // namespace irt

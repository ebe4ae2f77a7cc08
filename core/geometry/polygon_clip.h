// SPDX-License-Identifier: MIT
//
// Clipping a convex polygon in the image plane (Sutherland–Hodgman), for the cost model's
// cell footprints and the id buffer's polygons.
#pragma once

#include <array>
#include <cstddef>

#include "geometry/ray.h"

namespace irt {

/// Clips the convex polygon v[0..n) to the half-plane a·x + b·y ≤ c, in place; returns the
/// new vertex count. Vertices past the array's N are dropped (a quad clipped by four lines
/// has at most 8).
template <std::size_t N>
int clipToHalfPlane(std::array<Vec2, N>& v, int n, double a, double b, double c) {
    std::array<Vec2, N> out;
    int m = 0;
    for (int i = 0; i < n; ++i) {
        const Vec2& p = v[i];
        const Vec2& q = v[(i + 1) % n];
        const double dp = a * p.x + b * p.y - c, dq = a * q.x + b * q.y - c;
        if (dp <= 0 && m < int(N))
            out[m++] = p;
        if ((dp <= 0) != (dq <= 0) && m < int(N))
            out[m++] = p + (q - p) * (dp / (dp - dq));
    }
    v = out;
    return m;
}

/// Clips the convex polygon v[0..n) to the rectangle [x0, x1] × [y0, y1], in place; returns
/// the new vertex count.
template <std::size_t N>
int clipToRect(std::array<Vec2, N>& v, int n, double x0, double y0, double x1, double y1) {
    n = clipToHalfPlane(v, n, -1, 0, -x0);
    n = clipToHalfPlane(v, n, 1, 0, x1);
    n = clipToHalfPlane(v, n, 0, -1, -y0);
    return clipToHalfPlane(v, n, 0, 1, y1);
}

}  // namespace irt

// SPDX-License-Identifier: MIT
//
// Conservative shafts (Haines & Wallace 1994, "Shaft culling for efficient ray-cast
// radiosity"), the volume tests of SPEC 4.1 and 5: a shaft contains every segment between
// two regions, here two axis-aligned boxes (the bounded set of a cell's hit points and a
// light, or the hit points of a child bundle). An object whose bounding box the shaft
// cannot rule out may block part of the cell, so the interpolant is not trusted.
//
// Representation, as in Haines & Wallace: the bounding box of both boxes, cut by the
// planes through pairs of corresponding edges where the boxes' extents differ. Each such
// plane contains one coordinate axis, so the shaft is the intersection of the three
// axis-parallel prisms over the 2D convex hulls of the boxes' projections. That is the
// exact 3D convex hull: a face of the hull needs three points, so it touches one of the
// boxes in at least an edge, which is axis-parallel. The only looseness is an outward
// slack of about 1e-11 of the coordinates' magnitude, so that rounding never culls a box
// that touches the hull.
//
// A Shaft is a small value (no allocation); mayIntersect costs one box overlap test and at
// most 12 plane tests, so the renderer can afford several per linetree cell.
#pragma once

#include <array>

#include "geometry/ray.h"

namespace irt {

class Shaft {
public:
    /// The empty shaft: mayIntersect is always false.
    Shaft() = default;

    /// The convex hull of a and b (conservatively). Either box may be flat or a point;
    /// an empty box contributes nothing (between(empty, b) is b itself).
    static Shaft between(const Bounds3& a, const Bounds3& b);
    /// Every segment from a point of a to the point light p.
    static Shaft towardsPoint(const Bounds3& a, const Vec3& p);
    /// The region swept by a moving along the unit vector towardsLight until it leaves
    /// clip (the scene's bounds): every ray from a point of a towards a directional light,
    /// as far as anything in clip can block it. Built as between(a, a translated past clip),
    /// which is exact for a sweep (a box swept along a segment is the hull of its two
    /// ends), then clipped to the bounds of a and clip.
    static Shaft alongDirection(const Bounds3& a, const Vec3& towardsLight, const Bounds3& clip);

    /// False only when box certainly misses the shaft: it lies outside the overall bounds
    /// or wholly outside one of the planes. Touching boxes and flat boxes are reported.
    bool mayIntersect(const Bounds3& box) const;
    /// Whether p may lie in the shaft (mayIntersect of the point box).
    bool mayContain(const Vec3& p) const { return mayIntersect(Bounds3(p, p)); }

    bool isEmpty() const { return bounds_.isEmpty(); }
    /// The bounding box of the shaft.
    const Bounds3& bounds() const { return bounds_; }
    /// How many separating planes cut the bounding box (0 to 12).
    int planeCount() const { return planeCount_; }

private:
    /// n·x ≤ d inside; n has a zero component along the axis the plane contains, and d
    /// already includes the outward rounding tolerance.
    struct Plane {
        Vec3 n{0.0};
        double d = 0.0;
    };

    Bounds3 bounds_;
    std::array<Plane, 12> planes_{};
    int planeCount_ = 0;
};

}  // namespace irt

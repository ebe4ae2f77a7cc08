// SPDX-License-Identifier: MIT
//
// Ray space (SPEC 2). Each object has six face pairs, one per principal direction ±x, ±y,
// ±z. For direction +z, the front face is the plane z = near z of the object's bounding
// box (the one the direction enters), the back face z = far z; both are expanded on all
// four sides by the distance between them, so every ray whose dominant direction is +z
// and that hits the object crosses both faces inside their bounds. A ray of the pair has
// coordinates (a, b) where it crosses the front face and (c, d) where it crosses the back
// face, in the face pair's two transverse axes (u, v).
#pragma once

#include <array>

#include "geometry/ray.h"

namespace irt {

/// (a, b, c, d): the front-face intercept (a, b) and the back-face intercept (c, d).
using RayCoords = std::array<double, 4>;

struct FacePair {
    int index = 0;     ///< 0..5: +x, −x, +y, −y, +z, −z (2·axis + (sign < 0))
    int axis = 2;      ///< principal axis k
    int sign = 1;      ///< +1: rays travel towards +k
    int u = 0, v = 1;  ///< transverse axes: (k+1) % 3 and (k+2) % 3
    double front = 0;  ///< plane coordinate (along k) of the front face
    double back = 1;   ///< plane coordinate of the back face
    /// Extents of the (expanded) faces along u and v: lo[0..1] = (u, v) of the front face,
    /// lo[2..3] = (u, v) of the back face; the same for hi. The linetree's root cell.
    RayCoords lo{}, hi{};
};

/// The face pair index (0..5) of a ray direction: its dominant component and sign. Ties
/// go to the lowest axis.
int facePairIndex(const Vec3& dir);

/// The six face pairs of an object with bounds `b`. A box thinner than `minThickness` on
/// an axis (a disk, a polygon) is first thickened to it, centred, so that no pair has
/// coinciding faces.
std::array<FacePair, 6> makeFacePairs(const Bounds3& b, double minThickness);

/// The coordinates of the line through `ray` in face pair `fp` (the ray's direction must
/// not be parallel to the faces).
RayCoords toCoords(const FacePair& fp, const Ray& ray);

/// The line of coordinates x: origin on the front face, direction to the back-face point
/// (not normalised; its component along the axis is sign · |back − front|).
Ray fromCoords(const FacePair& fp, const RayCoords& x);

}  // namespace irt

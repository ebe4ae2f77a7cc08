// SPDX-License-Identifier: MIT
//
// A world-space description of one face of an object, for the interval machinery that
// proves what every ray of a linetree cell hits (SPEC 4.1, face coverage) and bounds how
// its radiance varies (SPEC 4.2). Only the faces whose world shape is simple enough to
// bound are described; for the rest the description is empty and the caller must treat
// the cell as invalid (it is ray-traced, never interpolated unbounded).
#pragma once

#include <optional>
#include <vector>

#include "geometry/ray.h"

namespace irt {

struct FaceGeometry {
    enum class Kind { ConvexPolygon, Disk, Sphere };
    Kind kind = Kind::ConvexPolygon;
    /// ConvexPolygon: world vertices in order, counter-clockwise seen from the side the
    /// outward normal points to (box faces are parallelograms; polygons as given).
    std::vector<Vec3> vertices;
    /// ConvexPolygon and Disk: the unit normal (outward for box faces; for polygons and
    /// disks the plane normal as the renderer reports it). Disk: its centre and radius
    /// (only when the world shape is a circle).
    Vec3 normal{0.0};
    Vec3 center{0.0};
    double radius = 0.0;  ///< Disk, Sphere (a sphere only when the world shape is round)
    /// ConvexPolygon and Disk: the face bounds a convex solid (a box face, a cylinder or cone
    /// cap) and `normal` points out of it. Rays then cover the face only when entering
    /// (normal·I < 0), which also makes it the solid's first hit (interp/coverage.h).
    bool solidFace = false;
};

}  // namespace irt

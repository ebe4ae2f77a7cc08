// SPDX-License-Identifier: MIT
//
// A description of one face of an object, for the interval machinery that proves what
// every ray of a linetree cell hits (SPEC 4.1, face coverage) and bounds how its radiance
// varies (SPEC 4.2). Planar faces and round spheres are described in world space; the
// quadric surfaces of spheres, cylinders and cones under any affine transform (ellipsoids,
// elliptic cylinders, the curved sides) in their object's local space, with the affine map
// that places them (interp/lia_quadrics.h). Only the faces whose shape is simple enough to
// bound are described; for the rest the description is empty and the caller must treat the
// cell as invalid (it is ray-traced, never interpolated unbounded).
#pragma once

#include <optional>
#include <vector>

#include "geometry/ray.h"
#include "geometry/transform.h"

namespace irt {

struct FaceGeometry {
    /// ConvexPolygon, Disk, Ellipse: planar. Sphere: a round sphere in world space.
    /// LocalQuadric: a unit sphere, or the side of the unit cylinder or of a cone, in local
    /// space, placed by `toWorld`.
    enum class Kind { ConvexPolygon, Disk, Sphere, Ellipse, LocalQuadric };
    /// The local surface of a LocalQuadric: Sphere x² + y² + z² = 1; Cylinder x² + y² = 1
    /// with 0 < z < 1; Cone x² + y² = (1 + (coneParam − 1)·z)² with 0 < z < 1 (the side of
    /// the solid cone of geometry/shape_detail.h coneSpan, radius 1 at z = 0).
    enum class Quadric { Sphere, Cylinder, Cone };
    Kind kind = Kind::ConvexPolygon;
    /// ConvexPolygon: world vertices in order, counter-clockwise seen from the side the
    /// outward normal points to (box faces are parallelograms; polygons as given).
    std::vector<Vec3> vertices;
    /// ConvexPolygon, Disk and Ellipse: the unit normal (outward for box faces and caps; for
    /// polygons and disks the plane normal as the renderer reports it). Disk, Ellipse: the
    /// centre.
    Vec3 normal{0.0};
    Vec3 center{0.0};
    /// Disk, Sphere: the world radius (a disk or sphere only when the world shape is round).
    /// Ellipse: its largest semi-axis (an upper bound), a size for margins.
    double radius = 0.0;
    /// ConvexPolygon, Disk and Ellipse: the face bounds a convex solid (a box face, a
    /// cylinder or cone cap) and `normal` points out of it. Rays then cover the face only when
    /// entering (normal·I < 0), which also makes it the solid's first hit (interp/coverage.h).
    bool solidFace = false;

    /// LocalQuadric: which local surface.
    Quadric quadric = Quadric::Sphere;
    /// LocalQuadric Cone: the local radius at z = 1 (≥ 0; 0 is a pointed cone).
    double coneParam = 1.0;
    /// Ellipse: the local circle x² + y² = localRadius² in the plane z = localZ.
    double localRadius = 0.0;
    double localZ = 0.0;
    /// Ellipse, LocalQuadric: local → world, the shape's own transform. Points and vectors
    /// are taken to local space by its inverse matrix, as Shape::intersect does, and normals
    /// to world space by Transform::normal (the inverse transpose), as Shape::finishHit does.
    Transform toWorld;
    /// Every kind: the world bounds of the face's whole shape, as Shape::worldBounds computes
    /// them (the box the object's face pairs are built from; not padded for rounding).
    Bounds3 bounds;

    /// Whether the face lies in one plane (normal and center describe it).
    bool isPlanar() const {
        return kind == Kind::ConvexPolygon || kind == Kind::Disk || kind == Kind::Ellipse;
    }
};

}  // namespace irt

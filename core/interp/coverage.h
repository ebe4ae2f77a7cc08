// SPDX-License-Identifier: MIT
//
// Face coverage (SPEC 4.1, last bullet): the proof that every ray of a linetree cell hits one
// face of its object, so that a silhouette or an edge between the 16 extremal rays cannot
// hide inside the cell. The renderer first checks that the 16 corner rays hit the face in
// their ray trees; proveCoverage() extends that to the whole 4D box of rays, or refuses
// (the cell is then ray-traced, never interpolated).
//
// The cell's rays are lines of a face pair (linetree/face_pair.h): with absolute coordinates
// (a, b, c, d), the line from the front-face point o (axis k at fp.front, u = a, v = b) to
// the back-face point q (k at fp.back, u = c, v = d), direction I = q − o. Both o and I are
// affine in (a, b, c, d), which is what the proofs below rest on.
#pragma once

#include "geometry/face_geometry.h"
#include "interval/linear_interval.h"
#include "linetree/face_pair.h"

namespace irt {

class CsgTree;

/// The rays of one linetree cell: coordinate i ranges over [centre_i − delta_i,
/// centre_i + delta_i] (SPEC 4.2 centres them: x = coords − centre, x_i ∈ [−Δ_i, Δ_i]).
struct CellRays {
    FacePair fp;
    RayCoords centre{};
    RayCoords delta{};  ///< half-widths Δ_i ≥ 0
};

/// The absolute coordinates of corner `i` (0..15) of the cell: bit j of i picks
/// centre_j + delta_j (set) or centre_j − delta_j (clear), rounded to nearest.
RayCoords cellCorner(const CellRays& cell, int i);

/// A well-formed face pair (three distinct axes, distinct finite planes), a finite centre
/// and finite Δ ≥ 0: what every proof and bound over the cell requires first.
bool isValidCell(const CellRays& cell);

/// The box of the 16 exact corner hits on a planar face's plane, padded for rounding. When
/// n·I keeps one strict sign over the cell (proveCoverage checks it), every hit of the cell
/// lies in their convex hull, so in this box.
Bounds3 planarCornerHitBox(const CellRays& cell, const FaceGeometry& face);

/// A box holding every point of the face (padded for rounding): the polygon's vertices, the
/// disk's or sphere's centre ± radius, the shape's bounds for ellipses and local quadrics.
Bounds3 faceHitBox(const FaceGeometry& face);

/// A box padded outward by 1e-9 of its coordinates' magnitude: room for the rounding of
/// points computed in double (fromCoords, plane intersections).
Bounds3 paddedForRounding(const Bounds3& box);

/// Whether every ray of the cell provably hits `face`, and hits it where its line first
/// meets the object from outside (the face is its entry point):
/// - ConvexPolygon, Disk: normal·I keeps one strict sign over the cell (negative, entering,
///   when `solidFace`) and the 16 corner rays hit the plane strictly inside the face;
/// - Ellipse (a cap under a non-similarity): as a disk, tested in the cap's local space;
/// - Sphere: the discriminant of the ray–sphere quadratic stays > 0 over the cell and the
///   near root lies at or after the front face (t ≥ 0);
/// - LocalQuadric (an ellipsoid, or the side of a cylinder or cone under any affine map):
///   the same in local space, and for a side the entering root's local z stays inside
///   (0, 1), which makes it the solid's first hit (interp/lia_quadrics.h).
/// Precondition: the face belongs to a convex object (a primitive: a lone polygon or disk,
/// a face of a box, cylinder or cone, a sphere); for a CSG object other parts could block
/// the face and the caller must not rely on this test alone. False for an empty or
/// malformed description, or a non-finite or negative Δ.
bool proveCoverage(const CellRays& cell, const FaceGeometry& face);

/// Whether every ray of the cell provably meets the CSG solid `csg` first at face `face`
/// (the leaf's own index) of leaf `leaf`, i.e. at CSG face csg.leafFaceOffset(leaf) + face.
/// Conservative (coverage.cpp gives the argument): the rays must cover the leaf's face
/// (proveCoverage); every other leaf must either keep clear of the whole region swept from
/// the cell's front rectangle to its hit points (the shaft between the two boxes misses the
/// leaf's bounds) or contain every hit point strictly (the hit box's corners lie inside
/// it); and the exact corner ray 0 must meet the CSG first at that face. False otherwise,
/// for instance wherever another leaf's bounds reach between the front face and the hits
/// without containing them. hitBox, when given, receives a box holding every hit point.
bool proveCsgCoverage(const CellRays& cell, const CsgTree& csg, int leaf, int face,
                      Bounds3* hitBox = nullptr);

}  // namespace irt

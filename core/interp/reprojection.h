// SPDX-License-Identifier: MIT
//
// Reprojection (SPEC 5): which pixels of a new frame the linetree cells of the last frame
// cover, and which of those cells no other object can hide.
//
// Geometry. From an eye strictly on the outer side of a cell's front face, the eye rays in
// the cell are those through its clipped back face (interp/cell_footprint.h); optionally
// also from an eye between the planes, with one more shaft test (behindEye). That face is
// clipped to the camera's near side in 3D, projected with Camera::project in double
// precision and clipped to the image: the polygon's pixel centres are exactly the pixels
// whose eye rays lie in the cell, up to rounding on its edges (which the renderer absorbs
// by testing each fast pixel's own ray coordinates against the cell).
//
// Visibility (adaptive shaft culling). An eye ray of the cell hits the cell's object o
// before it reaches the back plane (every ray of a cell with a valid interpolant hits o, and
// o lies between the planes), so whatever could hit it first lies in the convex hull of the
// eye and the clipped back face. A cell is kept only if no other object's box may meet that
// shaft. The cells of one object are tried as one cluster first (the shaft of the eye and
// the box of all their faces), then per face pair, then split in two at the median along
// the wider of the face pair's two transverse axes, recursively down to single cells; every
// shaft test is counted (the paper: clustering cut its culls about 4×). A single cell that
// still fails may have its face halved a few more times (CullPiece): an occluder in front
// of part of a cell no longer costs the whole cell.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "gl/id_buffer.h"
#include "interp/object_bvh.h"
#include "linetree/face_pair.h"
#include "render/camera.h"

namespace irt {

/// Whether `eye` lies strictly on the outer side of the face pair's front face, the eyes
/// SPEC 5 reprojects.
bool eyeOutsideFront(const FacePair& fp, const Vec3& eye);

/// The clipped back face of cell lo..hi seen from `eye`, for reprojection: nullopt when it
/// is empty, or unless the eye is outside the front face (or, with `betweenPlanes`, before
/// the back face; see behindEye).
std::optional<std::array<Vec3, 4>> reprojectedFace(const FacePair& fp, const RayCoords& lo,
                                                   const RayCoords& hi, const Vec3& eye,
                                                   bool betweenPlanes = false);

/// For an eye between the planes (decision, beyond SPEC 5): the box of the points where the
/// cell's lines through the eye cross the front plane, behind the eye, given the clipped
/// back face; nullopt for an eye outside the front face (nothing of the lines lies behind
/// it). A cell whose object's box keeps clear of the hull of the eye and this box has no
/// hit behind the eye on any of those lines, so each such line's first hit on the object,
/// which the interpolant is valid for, is the eye ray's first hit (and the eye is outside
/// the object): the same guarantee an eye outside the front face gives.
std::optional<Bounds3> behindEye(const FacePair& fp, const std::array<Vec3, 4>& face,
                                 const Vec3& eye);

/// Where the shaft of a reprojected face ends (decision, tighter than SPEC 5's shaft to the
/// back face): the eye rays of a cell with a valid interpolant hit the object before they
/// pass `plane` along the pair's axis (the cell's Interpolant::hitPlane), so whatever could
/// hide a hit lies in the hull of the eye and the pyramid's section there, the back face
/// scaled about the eye by `scale`. The part of the pair beyond the hits, where boxes of
/// neighbouring objects often reach (a wall's floor and its neighbour walls, a panel's
/// neighbours, a pedestal's stacked boxes), needs no test.
struct CullSection {
    Bounds3 box;         ///< the section's box, grown for rounding
    double scale = 1.0;  ///< section point = eye + (back-face point − eye)·scale
};

/// The section of the eye's pyramid through `face` at `plane`; the face's own box (scale
/// 1) when the plane is not strictly between the eye and the back plane.
CullSection cullSection(const FacePair& fp, const std::array<Vec3, 4>& face, const Vec3& eye,
                        double plane);

/// The clipped back face as the camera sees it: clipped to the camera's front half-space,
/// projected to pixels and clipped to the image (grown by one pixel); count = 0 when none
/// of it is in view.
IdPolygon pixelPolygon(const std::array<Vec3, 4>& face, const Camera& camera, std::uint32_t id);

/// Whether pixel centre (x, y) lies inside the convex polygon (the id buffer's coverage,
/// computed on the CPU; points on an edge count as inside).
bool polygonContains(const IdPolygon& polygon, const Vec2& p);

/// Whether the convex hull of point p and box q may meet box r: the separating-axis test
/// over every axis two such polytopes can be separated by (the coordinate axes and the
/// cross products of p's edges to q's corners with them), so exact up to a relative slack
/// of 1e-9 that rounding never culls through. Shaft::mayIntersect answers the same more
/// loosely (its planes alone cannot separate every box), and prefilters this one.
bool hullMayMeetBox(const Vec3& p, const Bounds3& q, const Bounds3& r);

/// One reprojected face for culling: its object, face pair and box (flat along the pair's
/// axis).
struct CullItem {
    int object = 0;
    const FacePair* facePair = nullptr;
    Bounds3 box;
};

struct CullStats {
    std::uint64_t shaftTests = 0;  ///< shafts tested (the paper's "culls")
    std::uint64_t boxTests = 0;    ///< BVH box tests inside them
    std::uint64_t accepted = 0;    ///< items no other object can hide
    std::uint64_t rejected = 0;    ///< items not kept whole (some of their pieces may be)
    std::uint64_t pieces = 0;      ///< clear pieces of items not kept whole
};

/// A clear part of a face whose whole shaft is blocked: item's face cut to `box`.
struct CullPiece {
    int item = 0;
    Bounds3 box;
};

/// Adaptive shaft culling of `items` against `eye`: keep[i] is true when no object's box but
/// items[i].object's may meet the hull of the eye and items[i].box (the BVH with a Shaft,
/// then hullMayMeetBox per candidate). Items must be sorted by
/// object, then face pair index; the answer (and the count of tests) depends only on the
/// items and their order. With `pieces`, an item whose own shaft is blocked is halved along
/// its wider transverse axis, up to `pieceDepth` times, and its clear pieces are added there.
std::vector<char> cullAdaptive(const ObjectBvh& bvh, const Vec3& eye,
                               std::span<const CullItem> items, CullStats* stats,
                               std::vector<CullPiece>* pieces = nullptr, int pieceDepth = 0);

/// The same per item, without clustering (for comparison: one shaft test per item).
std::vector<char> cullEach(const ObjectBvh& bvh, const Vec3& eye, std::span<const CullItem> items,
                           CullStats* stats);

}  // namespace irt

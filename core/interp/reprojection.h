// SPDX-License-Identifier: MIT
//
// Reprojection (SPEC 5): which pixels of a new frame the linetree cells of the last frame
// cover, and which of those cells no other object can hide.
//
// Geometry. From an eye strictly on the outer side of a cell's front face, the eye rays in
// the cell are those through its clipped back face (interp/cell_footprint.h). That face is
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
// shaft test is counted (the paper: clustering cut its culls about 4×).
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

/// Whether `eye` lies strictly on the outer side of the face pair's front face, the only
/// eyes that reproject (SPEC 5).
bool eyeOutsideFront(const FacePair& fp, const Vec3& eye);

/// The clipped back face of cell lo..hi seen from `eye`, for reprojection: nullopt unless
/// the eye is outside the front face and the face is not empty.
std::optional<std::array<Vec3, 4>> reprojectedFace(const FacePair& fp, const RayCoords& lo,
                                                   const RayCoords& hi, const Vec3& eye);

/// The clipped back face as the camera sees it: clipped to the camera's front half-space,
/// projected to pixels and clipped to the image (grown by one pixel); count = 0 when none
/// of it is in view.
IdPolygon pixelPolygon(const std::array<Vec3, 4>& face, const Camera& camera, std::uint32_t id);

/// Whether pixel centre (x, y) lies inside the convex polygon (the id buffer's coverage,
/// computed on the CPU; points on an edge count as inside).
bool polygonContains(const IdPolygon& polygon, const Vec2& p);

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
    std::uint64_t rejected = 0;    ///< single items whose shaft meets another object
};

/// Adaptive shaft culling of `items` against `eye`: keep[i] is true when no object but
/// items[i].object may meet the hull of the eye and items[i].box. Items must be sorted by
/// object, then face pair index; the answer (and the count of tests) depends only on the
/// items and their order.
std::vector<char> cullAdaptive(const ObjectBvh& bvh, const Vec3& eye,
                               std::span<const CullItem> items, CullStats* stats);

/// The same per item, without clustering (for comparison: one shaft test per item).
std::vector<char> cullEach(const ObjectBvh& bvh, const Vec3& eye, std::span<const CullItem> items,
                           CullStats* stats);

}  // namespace irt

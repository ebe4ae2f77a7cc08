// SPDX-License-Identifier: MIT
//
// Which pixels a linetree cell covers from an eye (SPEC 5, and the cost model of SPEC 6):
// project the cell's front rectangle from the eye onto its back plane (a central projection
// of an axis-aligned rectangle onto a parallel plane is an axis-aligned rectangle) and clip
// it against the back rectangle; the eye rays through that clipped back face are exactly
// the eye rays that lie in the cell. SPEC 5's reprojection uses this only for eyes on the
// outer side of the front face; the cost model, and reprojection by default
// (InterpOptions::reprojectBetweenPlanes), also for eyes between the two faces, where the
// projection flips but still gives the cell's eye rays.
#pragma once

#include <optional>

#include "linetree/face_pair.h"
#include "render/camera.h"

namespace irt {

/// Whether `eye` is before the back face, so that eye rays of this face pair can start there.
bool eyeBeforeBack(const FacePair& fp, const Vec3& eye);

/// The clipped back face of the cell lo..hi (ray coordinates) seen from `eye`: its four
/// corners on the back plane, counter-clockwise in (u, v); nullopt when empty or when the
/// eye is not before the back face.
std::optional<std::array<Vec3, 4>> clippedBackFace(const FacePair& fp, const RayCoords& lo,
                                                   const RayCoords& hi, const Vec3& eye);

/// The area in pixels, within the image, of the cell's clipped back face as the camera
/// sees it: the number of pixels whose eye rays pass through the cell, up to the pixel
/// grid. Infinite when part of the face is behind the camera.
double footprintPixels(const FacePair& fp, const RayCoords& lo, const RayCoords& hi,
                       const Camera& camera);

}  // namespace irt

// SPDX-License-Identifier: MIT
//
// Camera navigation of the viewport as pure functions on a CameraDesc, so that the mouse
// and key handling stays thin and the motions can be tested without a window. Orbit, pan
// and dolly move the eye about the target (the turntable of Blender and appleseed.studio);
// walk and look move the eye and the target together, first-person. `speed` is the
// navigation speed of the preferences (1 = default).
#pragma once

#include "scene/description.h"

namespace irt::ui {

/// Turns the eye about the target: dx pixels yaw about `up`, dy pixels pitch about the
/// camera's right axis. The pitch stops short of the poles, so the view never flips.
CameraDesc orbit(const CameraDesc& c, double dx, double dy, double speed);

/// Slides eye and target in the image plane so that the point at the target's depth
/// follows the mouse: dx, dy in pixels of a view `viewHeight` pixels high.
CameraDesc pan(const CameraDesc& c, double dx, double dy, int viewHeight, double speed);

/// Moves the eye towards the target (steps > 0) or away, by a factor per wheel step.
CameraDesc dolly(const CameraDesc& c, double steps, double speed);

/// First-person motion: forward, right and up in units of `distance` (scene-sized).
CameraDesc walk(const CameraDesc& c, double forward, double right, double up, double distance);

/// First-person look: turns the view direction about the eye by dx, dy pixels.
CameraDesc look(const CameraDesc& c, double dx, double dy, double speed);

/// The camera a fraction t ∈ [0, 1] of the way from a to b (eased; fly-to animation).
CameraDesc interpolateCamera(const CameraDesc& a, const CameraDesc& b, double t);

}  // namespace irt::ui

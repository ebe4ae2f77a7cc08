// SPDX-License-Identifier: MIT
//
// Camera paths of walkthroughs (docs/scene-format.md, `paths`): the camera at a time along a
// path, interpolated linearly between the two keyframes around it (eye, target and, where
// both give one, up); before the first keyframe the first, after the last the last. Field
// of view and, where a keyframe gives none, up come from the scene's camera. Where the
// view between two keyframes runs along that up (the eye passes over the target), the
// screen's up of the keyframe before it (or after it) is used instead.
#pragma once

#include "scene/description.h"

namespace irt {

/// The most frames a walkthrough of a path renders (`irt walk --frames`, the studio's
/// playback).
constexpr int kMaxPathFrames = 100000;

/// The camera at path time `frame` (in the keyframes' `frame` units).
CameraDesc cameraOnPath(const PathDesc& path, const CameraDesc& base, double frame);

/// The path time of frame k of n frames that sample the whole path evenly, first and last
/// keyframe included (n = 1: the first keyframe).
double pathTime(const PathDesc& path, int k, int n);

/// How many frames sample the path at one frame per unit of its `frame` keys.
int defaultFrameCount(const PathDesc& path);

}  // namespace irt

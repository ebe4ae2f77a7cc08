// SPDX-License-Identifier: MIT
#include "render/camera_path.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include <glm/geometric.hpp>

#include "util/error.h"

namespace irt {
namespace {

/// Whether `up` gives no side vector for a camera looking along `back` (eye − target).
bool parallel(const Vec3& up, const Vec3& back) {
    return glm::length(glm::cross(up, back)) <= 1e-12 * glm::length(up) * glm::length(back);
}

/// The screen's up direction of a keyframe's camera (null when it has none).
std::optional<Vec3> screenUp(const CameraDesc& c) {
    const Vec3 back = c.eye - c.target;
    if (glm::length(back) == 0.0 || parallel(c.up, back))
        return std::nullopt;
    const Vec3 w = glm::normalize(back);
    return glm::cross(w, glm::normalize(glm::cross(c.up, w)));
}

}  // namespace

CameraDesc cameraOnPath(const PathDesc& path, const CameraDesc& base, double frame) {
    if (path.keyframes.empty())
        throw Error("camera path '" + path.name + "' has no keyframes");
    const auto& keys = path.keyframes;
    auto camera = [&](const KeyframeDesc& k) {
        CameraDesc c = base;
        c.eye = k.eye;
        c.target = k.target;
        if (k.up)
            c.up = *k.up;
        return c;
    };
    if (frame <= keys.front().frame)
        return camera(keys.front());
    if (frame >= keys.back().frame)
        return camera(keys.back());
    size_t i = 1;
    while (keys[i].frame < frame) ++i;
    const KeyframeDesc& a = keys[i - 1];
    const KeyframeDesc& b = keys[i];
    const double t = (frame - a.frame) / (b.frame - a.frame);
    const CameraDesc ca = camera(a), cb = camera(b);
    CameraDesc c = ca;
    c.eye = a.eye + (b.eye - a.eye) * t;
    c.target = a.target + (b.target - a.target) * t;
    // Each keyframe's up (the scene camera's where it gives none), so that the roll turns
    // smoothly into the next keyframe's instead of jumping on reaching it.
    c.up = ca.up + (cb.up - ca.up) * t;
    // Between two valid keyframes the view can still pass along up (an eye that moves over
    // the target): then the screen's up of the keyframe before (or after) stands in, which
    // is also the up that the frames around it turn towards.
    const Vec3 back = c.eye - c.target;
    if (glm::length(back) > 0.0 && parallel(c.up, back))
        for (const CameraDesc* k : {&ca, &cb})
            if (const std::optional<Vec3> up = screenUp(*k); up && !parallel(*up, back)) {
                c.up = *up;
                break;
            }
    return c;
}

double pathTime(const PathDesc& path, int k, int n) {
    if (path.keyframes.empty())
        throw Error("camera path '" + path.name + "' has no keyframes");
    const double f0 = path.keyframes.front().frame, f1 = path.keyframes.back().frame;
    return n <= 1 ? f0 : f0 + (f1 - f0) * double(k) / double(n - 1);
}

int defaultFrameCount(const PathDesc& path) {
    if (path.keyframes.empty())
        return 0;
    // The loader bounds keyframes by ±1e9, so the span fits a long; the count is clamped to
    // an int for the caller to refuse.
    const long span = std::lround(path.keyframes.back().frame - path.keyframes.front().frame);
    return int(std::min(span + 1, long(std::numeric_limits<int>::max())));
}

}  // namespace irt

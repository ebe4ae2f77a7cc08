// SPDX-License-Identifier: MIT
#include "render/camera_path.h"

#include <cmath>

#include "util/error.h"

namespace irt {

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
    CameraDesc c = camera(a);
    c.eye = a.eye + (b.eye - a.eye) * t;
    c.target = a.target + (b.target - a.target) * t;
    if (a.up && b.up)
        c.up = *a.up + (*b.up - *a.up) * t;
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
    return int(std::lround(path.keyframes.back().frame - path.keyframes.front().frame)) + 1;
}

}  // namespace irt

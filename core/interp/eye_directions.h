// SPDX-License-Identifier: MIT
//
// A camera's eye directions as an affine map of the image point, for span filling (SPEC 5)
// and for telling whether two cameras give the same eye rays (the pixel cache).
#pragma once

#include "render/camera.h"

namespace irt {

/// The eye-ray directions of a camera as an affine map of the image point: every eye
/// direction, unnormalised, is −w + sx·u + sy·v with sx, sy affine in (x, y), so
/// d(x, y) = d00 + x·dx + y·dy. Dividing each normalised direction by its component along
/// the view direction recovers that scale; toCoords needs only ratios of components, so
/// the ray coordinates of a pixel follow from d without a square root (SPEC 5: exact
/// (a, b, c, d) per pixel, computed incrementally along a span).
struct EyeDirections {
    Vec3 d00, dx, dy;

    explicit EyeDirections(const Camera& camera) {
        const double w = camera.width(), h = camera.height();
        const Vec3 forward = camera.eyeRay(0.5 * w, 0.5 * h).dir;
        auto at = [&](double x, double y) {
            const Vec3 d = camera.eyeRay(x, y).dir;
            return d / glm::dot(d, forward);
        };
        d00 = at(0.0, 0.0);
        dx = (at(w, 0.0) - d00) / w;
        dy = (at(0.0, h) - d00) / h;
    }
    /// The direction through the centre of pixel (i, j).
    Vec3 operator()(int i, int j) const { return d00 + (i + 0.5) * dx + (j + 0.5) * dy; }
};

}  // namespace irt

// SPDX-License-Identifier: MIT
#include "interp/interpolant.h"

#include <algorithm>
#include <cmath>

#include "render/texture.h"

namespace irt {

namespace {

/// The bilinear weights of the four corners of a square at (s, r): bit 0 of the index set
/// means the upper end of s, bit 1 that of r.
std::array<double, 4> bilinear(double s, double r) {
    return {(1.0 - s) * (1.0 - r), s * (1.0 - r), (1.0 - s) * r, s * r};
}

/// Σ_k w_k·value[k] with w_k = ab[k & 3]·cd[k >> 2]: blended along (c,d) at each (a,b)
/// corner, then along (a,b), each as a tree of sums. The same weights as one product per
/// corner, but four short independent chains of adds in place of one chain of 16, which
/// is what bounded a pixel's time.
Color blend(const std::array<double, 4>& ab, const std::array<double, 4>& cd,
            const std::array<Color, 16>& value) {
    std::array<Color, 4> part;
    for (int i = 0; i < 4; ++i)
        part[i] = (cd[0] * value[i] + cd[1] * value[i + 4]) +
                  (cd[2] * value[i + 8] + cd[3] * value[i + 12]);
    return (ab[0] * part[0] + ab[1] * part[1]) + (ab[2] * part[2] + ab[3] * part[3]);
}

}  // namespace

Color Interpolant::at(const RayCoords& lo, const RayCoords& hi, const RayCoords& x,
                      const Vec2& uv) const {
    double t[4];
    for (int i = 0; i < 4; ++i) t[i] = std::clamp((x[i] - lo[i]) / (hi[i] - lo[i]), 0.0, 1.0);
    // Corner k's weight is the product over the axes of t_i where bit i of k is set and
    // 1 − t_i where it is not. The weights lie in [0, 1] and sum to 1 up to rounding, so the
    // result is a convex combination of the samples, as the bound assumes (SPEC 4.2).
    const std::array<double, 4> ab = bilinear(t[0], t[1]), cd = bilinear(t[2], t[3]);
    if (!textured)
        return blend(ab, cd, radiance);
    return textured->texture->lookup(uv) * textured->tint * blend(ab, cd, textured->weight) +
           blend(ab, cd, textured->rest);
}

std::optional<Vec2> TexturedSamples::uvAlong(const Vec3& origin, const Vec3& dir) const {
    const double nd = glm::dot(map.normal, dir);
    if (!(std::abs(nd) > 0.0))
        return std::nullopt;
    const Vec2 own = map(origin + (glm::dot(map.normal, map.c - origin) / nd) * dir);
    if (!std::isfinite(own.x) || !std::isfinite(own.y))
        return std::nullopt;
    // The base tracer's hit differs from this one, and the fitted map from the shape's own,
    // by rounding.
    if (texture->isChecker() && !checkAround(*texture, own))
        return std::nullopt;
    return own;
}

const char* pixelPathName(PixelPath p) {
    switch (p) {
        case PixelPath::Background:
            return "background";
        case PixelPath::Interpolate:
            return "interpolate";
        case PixelPath::Slow:
            return "slow";
        case PixelPath::Fast:
            return "fast";
        case PixelPath::Count:
            break;
    }
    return "?";
}

const char* slowReasonName(SlowReason r) {
    switch (r) {
        case SlowReason::None:
            return "none";
        case SlowReason::Shadow:
            return "occluder_or_shadow";
        case SlowReason::Silhouette:
            return "silhouette";
        case SlowReason::Nonlinearity:
            return "nonlinearity";
        case SlowReason::Tir:
            return "tir";
        case SlowReason::CostModel:
            return "cost_model";
        case SlowReason::Unbounded:
            return "no_interpolant";
        case SlowReason::EyeInside:
            return "eye_inside";
        case SlowReason::Count:
            break;
    }
    return "?";
}

}  // namespace irt

namespace irt {

std::size_t LightSplit::bytes() const {
    std::size_t n = sizeof(LightSplit) + lights.capacity() * sizeof(int) +
                    parts.capacity() * sizeof(Part) + unit.capacity() * sizeof(unit[0]);
    if (weight)
        n += weight->parts.capacity() * sizeof(WeightPart) +
             weight->unit.capacity() * sizeof(weight->unit[0]);
    return n;
}

}  // namespace irt

// SPDX-License-Identifier: MIT
#include "interp/interpolant.h"

#include <algorithm>
#include <cmath>

#include "render/texture.h"

namespace irt {

Color Interpolant::texturedAt(const std::array<double, 4>& ab, const std::array<double, 4>& cd,
                              const Vec2& uv) const {
    return textured->texture->lookup(uv) * textured->tint *
               detail::blend(ab, cd, textured->weight) +
           detail::blend(ab, cd, textured->rest);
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

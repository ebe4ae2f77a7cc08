// SPDX-License-Identifier: MIT
#include "interp/debug_views.h"

#include <algorithm>

#include "interp/verify.h"
#include "util/error.h"

namespace irt {
namespace {

/// A well-spread colour for id k (0 is black).
glm::vec3 falseColour(std::uint32_t k) {
    if (k == 0)
        return glm::vec3(0.0f);
    std::uint32_t x = k * 2654435761u;
    x ^= x >> 15;
    x *= 2246822519u;
    x ^= x >> 13;
    return {0.25f + 0.75f * float(x & 255) / 255.0f, 0.25f + 0.75f * float((x >> 8) & 255) / 255.0f,
            0.25f + 0.75f * float((x >> 16) & 255) / 255.0f};
}

}  // namespace

const std::vector<std::string>& singleFrameDebugViewNames() {
    static const std::vector<std::string> names{"paths", "error", "bound"};
    return names;
}

const std::vector<std::string>& debugViewNames() {
    // Then the fast path's, which need a last frame to reproject.
    static const std::vector<std::string> names = [] {
        std::vector<std::string> all = singleFrameDebugViewNames();
        all.insert(all.end(), {"reprojection", "spans"});
        return all;
    }();
    return names;
}

glm::vec3 pathColour(PixelPath path, SlowReason reason) {
    if (path == PixelPath::Background)
        return {0.0f, 0.0f, 0.0f};
    if (path == PixelPath::Interpolate)
        return {0.45f, 0.5f, 0.65f};
    if (path == PixelPath::Fast)
        return {0.6f, 0.2f, 0.85f};
    switch (reason) {
        case SlowReason::Shadow:
            return {0.1f, 0.75f, 0.2f};
        case SlowReason::Silhouette:
            return {0.95f, 0.85f, 0.1f};
        case SlowReason::Nonlinearity:
            return {1.0f, 0.5f, 0.75f};
        case SlowReason::Tir:
            return {1.0f, 0.55f, 0.0f};
        case SlowReason::CostModel:
            return {0.25f, 0.25f, 0.25f};
        case SlowReason::Unbounded:
            return {0.8f, 0.1f, 0.1f};
        case SlowReason::EyeInside:
            return {0.1f, 0.85f, 0.9f};
        default:
            return {1.0f, 1.0f, 1.0f};
    }
}

Image debugView(const std::string& name, const InterpFrame& frame, const Image* base,
                double epsilon) {
    const Image& img = frame.frame.image;
    Image out(img.width(), img.height());
    const int w = img.width();
    if (name == "reprojection") {
        for (size_t p = 0; p < frame.ids.size(); ++p) out.pixels()[p] = falseColour(frame.ids[p]);
        return out;
    }
    if (name == "spans") {
        auto fast = [&](size_t p) { return frame.pixels[p].path == PixelPath::Fast; };
        auto sameSpan = [&](size_t p, size_t q) {
            return fast(q) && !frame.ids.empty() && frame.ids[p] == frame.ids[q];
        };
        for (size_t p = 0; p < out.pixels().size(); ++p) {
            if (!fast(p)) {
                out.pixels()[p] = 0.25f * img.pixels()[p];
                continue;
            }
            const int i = int(p % size_t(w));
            const bool first = i == 0 || !sameSpan(p, p - 1);
            const bool last = i == w - 1 || !sameSpan(p, p + 1);
            out.pixels()[p] = first && last ? glm::vec3(1.0f, 0.9f, 0.1f)
                              : first       ? glm::vec3(0.1f, 0.9f, 0.2f)
                              : last        ? glm::vec3(0.95f, 0.15f, 0.1f)
                                            : pathColour(PixelPath::Fast, SlowReason::None);
        }
        return out;
    }
    for (size_t p = 0; p < out.pixels().size(); ++p) {
        const PixelInfo& info = frame.pixels[p];
        if (name == "paths") {
            out.pixels()[p] = pathColour(info.path, info.reason);
        } else if (name == "error") {
            if (!base)
                throw Error("debug view 'error' needs the base frame");
            float worst = 0.0f;
            for (int k = 0; k < 3; ++k) {
                const float b = base->pixels()[p][k];
                worst = std::max(worst, std::abs(img.pixels()[p][k] - b) /
                                            float(epsilon * std::max<double>(b, kErrorFloor)));
            }
            out.pixels()[p] = glm::vec3(std::min(worst, 1.0f));
        } else if (name == "bound") {
            if (info.path != PixelPath::Interpolate && info.path != PixelPath::Fast)
                continue;
            const glm::vec3 c = img.pixels()[p];
            const float l = std::max({c.x, c.y, c.z, float(kErrorFloor)});
            out.pixels()[p] = glm::vec3(std::min(1.0f, info.bound / float(epsilon * l)));
        } else {
            throw Error("unknown debug view '" + name + "'");
        }
    }
    return out;
}

}  // namespace irt

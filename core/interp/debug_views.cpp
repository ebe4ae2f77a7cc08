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

// The spans view's marks.
constexpr glm::vec3 kSpanFirst{0.1f, 0.9f, 0.2f}, kSpanLast{0.95f, 0.15f, 0.1f},
    kSpanSingle{1.0f, 0.9f, 0.1f};
constexpr float kSpanDim = 0.25f;  ///< the image's brightness under pixels not on the fast path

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

std::vector<LegendEntry> debugViewLegend(const std::string& name, const InterpFrame& frame) {
    const glm::vec3 black(0.0f), white(1.0f);
    if (name == "paths") {
        std::uint64_t total = 0;
        for (std::uint64_t n : frame.paths) total += n;
        std::vector<LegendEntry> rows;
        auto add = [&](PixelPath path, SlowReason reason, std::uint64_t n, const char* label) {
            if (n > 0)
                rows.push_back({pathColour(path, reason), label, double(n) / double(total)});
        };
        add(PixelPath::Fast, SlowReason::None, frame.paths[size_t(PixelPath::Fast)],
            "fast path (reprojected)");
        add(PixelPath::Interpolate, SlowReason::None, frame.paths[size_t(PixelPath::Interpolate)],
            "interpolated");
        static constexpr std::pair<SlowReason, const char*> kSlow[] = {
            {SlowReason::Shadow, "slow: shadow or occluder"},
            {SlowReason::Silhouette, "slow: silhouette or coverage"},
            {SlowReason::Nonlinearity, "slow: too nonlinear for ε"},
            {SlowReason::Tir, "slow: total internal reflection"},
            {SlowReason::CostModel, "slow: cell too small to build"},
            {SlowReason::Unbounded, "slow: not bounded yet"},
            {SlowReason::EyeInside, "slow: eye inside the object"},
        };
        std::uint64_t named = 0;
        for (const auto& [reason, label] : kSlow) {
            add(PixelPath::Slow, reason, frame.reasons[size_t(reason)], label);
            named += frame.reasons[size_t(reason)];
        }
        // Slow pixels without a reason (none today) still count, in pathColour's white.
        const std::uint64_t slow = frame.paths[size_t(PixelPath::Slow)];
        add(PixelPath::Slow, SlowReason::None, slow > named ? slow - named : 0, "slow: other");
        add(PixelPath::Background, SlowReason::None, frame.paths[size_t(PixelPath::Background)],
            "background");
        std::stable_sort(rows.begin(), rows.end(), [](const LegendEntry& a, const LegendEntry& b) {
            return a.fraction > b.fraction;
        });
        return rows;
    }
    if (name == "error")
        return {{black, "no error"},
                {glm::vec3(0.5f), "half the bound ε·max(L, τ)"},
                {white, "at the bound, or over it"}};
    if (name == "bound")
        return {{black, "bound 0, or traced"},
                {glm::vec3(0.5f), "half of ε·max(L, τ)"},
                {white, "bound at ε·max(L, τ)"}};
    if (name == "reprojection")
        return {{falseColour(1), "one colour per reprojected cell"},
                {black, "no cell reprojected"}};
    if (name == "spans")
        return {{pathColour(PixelPath::Fast, SlowReason::None), "fast path"},
                {kSpanFirst, "first pixel of a span"},
                {kSpanLast, "last pixel of a span"},
                {kSpanSingle, "a one-pixel span"},
                {glm::vec3(kSpanDim), "not fast (the image, dimmed)"}};
    throw Error("unknown debug view '" + name + "'");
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
                out.pixels()[p] = kSpanDim * img.pixels()[p];
                continue;
            }
            const int i = int(p % size_t(w));
            const bool first = i == 0 || !sameSpan(p, p - 1);
            const bool last = i == w - 1 || !sameSpan(p, p + 1);
            out.pixels()[p] = first && last ? kSpanSingle
                              : first       ? kSpanFirst
                              : last        ? kSpanLast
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
                                            float(epsilon * std::max<double>(b, kTau)));
            }
            out.pixels()[p] = glm::vec3(std::min(worst, 1.0f));
        } else if (name == "bound") {
            if (info.path != PixelPath::Interpolate && info.path != PixelPath::Fast)
                continue;
            const glm::vec3 c = img.pixels()[p];
            const float l = std::max({c.x, c.y, c.z, float(kTau)});
            out.pixels()[p] = glm::vec3(std::min(1.0f, info.bound / float(epsilon * l)));
        } else {
            throw Error("unknown debug view '" + name + "'");
        }
    }
    return out;
}

}  // namespace irt

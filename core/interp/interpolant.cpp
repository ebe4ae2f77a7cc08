// SPDX-License-Identifier: MIT
#include "interp/interpolant.h"

namespace irt {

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

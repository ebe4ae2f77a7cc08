// SPDX-License-Identifier: MIT
//
// The error metric of SPEC 9: per pixel and channel, on linear radiance before the display
// transform, a violation is |L_interp − L_base| > ε·max(L_base, τ) with τ = 1/255
// (error_metric.h). A verified frame reports the violation count (the product's promise: 0), the
// largest ratio |L_interp − L_base| / (ε·max(L_base, τ)), and the PSNR of the interpolated image
// against the base image (decision: on linear radiance, not clamped, peak 1, over all channels).
#pragma once

#include <cstdint>

#include "image/image.h"
#include "interp/error_metric.h"

namespace irt {

struct VerifyResult {
    std::uint64_t violations = 0;  ///< pixel channels over the bound
    std::uint64_t violatingPixels = 0;
    double maxRatio = 0.0;
    double psnr = 0.0;  ///< infinite for identical images, NaN where a pixel is NaN
};

/// Compares an interpolated frame with the base frame of the same size. A channel that is
/// NaN in either image is a violation, with an infinite ratio.
VerifyResult verifyFrame(const Image& interp, const Image& base, double epsilon);

}  // namespace irt
